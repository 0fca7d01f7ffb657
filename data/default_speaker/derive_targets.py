#!/usr/bin/env python3
"""Derives the default speaker's targets (targets.tsv) from VocalTractLab's MRI-fitted speaker JD3.

The numbers come from ../shared/reference/vocaltractlab/JD3.speaker (Birkholz 2013, PLoS ONE 8(4): e60603; GPL-3,
read here, never copied into the repository; see its PROVENANCE.md): the vocal-tract parameters of each of its
vowel and consonant shapes, which were fitted to MRI of one (German) speaker. Each Mandarin phoneme is mapped to the
JD3 shapes of its place of articulation by sources.tsv beside this file, which names the shapes and the Mandarin
literature that puts the phoneme there; the shapes' parameters are turned into the displacements of fayin's seven sensors by
the rules in SOURCES.md ("Derivation from JD3"). The coronal consonants' tongue-tip columns are derived from where
their apex must be on the default head (SOURCES.md, "Coronal places"), through the deformation's apex rule.

    python3 data/default_speaker/derive_targets.py            # print the derived table and each pair's separation
    python3 data/default_speaker/derive_targets.py --write    # rewrite targets.tsv's phoneme rows and jaw.tsv
    python3 data/default_speaker/derive_targets.py --check    # exit 1 if targets.tsv or jaw.tsv differs from the derivation

jaw.tsv holds each vowel's jaw opening, JD3's: the drop of the lower incisors' gum line from the closed jaw (JA 0),
which the deformation's jaw rule opens the jaw to at least (server/deform/jaw.hpp, SOURCES.md "The jaw of the vowels").

--jd3 PATH reads another copy of JD3.speaker. Without the file, --check exits 77 (the test is skipped).
"""
import argparse
import math
import os
import re
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_JD3 = os.path.normpath(os.path.join(HERE, "..", "..", "..", "shared", "reference", "vocaltractlab", "JD3.speaker"))
TARGETS = os.path.join(HERE, "targets.tsv")
JAW = os.path.join(HERE, "jaw.tsv")
SOURCES = os.path.join(HERE, "sources.tsv")

SENSORS = ["tongue_tip", "tongue_body", "tongue_root", "upper_lip", "lower_lip", "right_lip_corner", "left_lip_corner"]

# JD3's frame (cm): x forward, y up, the upper jaw fixed; fayin's x and z. Targets are displacements, so where the
# origin lies does not enter (SOURCES.md puts JD3's upper incisal edge, at (5.45, -0.8), on fayin's origin). The
# jaw turns about its fulcrum; its incisors' gum line is at jaw rest (4.55 + 0.9, -1.2).
JD3_JAW_FULCRUM = (-6.5, 2.0)
JD3_LOWER_GUM = (5.45, -1.2)

# The rest posture fayin's targets are displacements from (targets.tsv's rest row: mouth lightly closed, tongue
# relaxed): JD3's schwa for the tongue, VocalTractLab's neutral protrusion, the jaw closed (JA 0, its largest
# value) and the lips just touching.
REST_SHAPE = "@"
REST_JAW = {"JA": 0.0, "JX": 0.0, "LP": -0.07, "LD": 0.0}

# JD3 has no palatal closure: the alveolo-palatal affricates j q take its palatal fricative and aim their body
# this much higher, as a closure aims 3 mm past the roof where a fricative aims 1 mm past it (SOURCES.md).
CLOSURE_OVER_FRICATIVE_MM = 2.0
AFFRICATES_ON_A_FRICATIVE = {"j", "q"}

# A closure of the lips aims past the contact, as the coronal closures aim past the roof (SOURCES.md): JD3's
# labial closures press the lips by 0.1 cm at most, which coarticulation would keep short of contact.
LIP_CLOSURE_OVERLAP_MM = 3.0

CONTEXTS = "aiu"

# Where the coronals' apex must be (head frame, mm; SOURCES.md "Coronal places"), and the alveolo-palatals' tip,
# which stays down behind the lower incisors (Ladefoged & Wu 1984): its sensor target is kept, not JD3's.
APEX = {
    "z": (-6.0, 7.0), "c": (-6.0, 7.0), "s": (-6.0, 6.0), "ii": (-6.5, 2.5),
    "d": (-10.0, 14.7), "t": (-10.0, 14.7), "n": (-10.0, 14.7), "l": (-11.5, 15.9),
    "zh": (-16.2, 21.2), "ch": (-16.2, 21.2), "sh": (-16.2, 19.7), "r": (-16.2, 16.7), "iii": (-15.0, 13.3),
}
LAMINAL_TIP = {"j": (0.0, 1.0), "q": (0.0, 1.0), "x": (0.0, 1.0)}

# The lip corners: JD3 has no lip-width parameter, so their forward-back component (spreading < 0, rounding > 0)
# stays the description-based estimate of ../shared/reference/mandarin_default_targets.tsv; their height follows
# the lips' midline, which JD3 gives.
CORNER_X = {
    "f": -0.5, "j": -2, "q": -2, "x": -2, "zh": 1, "ch": 1, "sh": 1, "r": 1, "z": -1, "c": -1, "s": -1,
    "a": -1, "E": -1.5, "o": 3, "e": -1, "i": -2.5, "u": 4, "v": 4, "ii": -1.5, "iii": -1.5,
}
CORNER_Y_PER_X = 0.8  # spreading moves the corners apart, rounding together (SOURCES.md)

# The apex rule of the deformation (server/deform/control_layout.hpp, Rig::apex), which the coronal rows invert.
REST_T1 = (-10.0, -1.0)
REST_T2 = (-32.0, 2.0)
APEX_FROM_TIP = (1.0, -2.5)  # server/mesh/default_head.cpp kRestApexFromTip (x, z)
APEX_GAIN = 2.0              # kApexTurnGain
APEX_MAX_TURN = 2.0          # kApexMaxTurn_rad

# The cm model's critical sensors (the reference's crit column, SOURCES.md "Critical sensors").
CRITICAL = {
    "b": "upper_lip,lower_lip", "p": "upper_lip,lower_lip", "m": "upper_lip,lower_lip", "f": "lower_lip",
    "d": "tongue_tip", "t": "tongue_tip", "n": "tongue_tip", "l": "tongue_tip",
    "g": "tongue_body,tongue_root", "k": "tongue_body,tongue_root", "h": "tongue_root",
    "j": "tongue_body", "q": "tongue_body", "x": "tongue_body",
    "zh": "tongue_tip", "ch": "tongue_tip", "sh": "tongue_tip", "r": "tongue_tip",
    "z": "tongue_tip", "c": "tongue_tip", "s": "tongue_tip",
    "a": "lower_lip,tongue_body", "A": "lower_lip,tongue_body,tongue_root", "E": "lower_lip,tongue_body",
    "o": "upper_lip,lower_lip,lip_corners,tongue_root", "e": "tongue_root,lower_lip", "@": "lower_lip",
    "i": "tongue_body,lip_corners", "u": "upper_lip,lower_lip,lip_corners,tongue_root",
    "v": "tongue_body,upper_lip,lower_lip,lip_corners", "ii": "tongue_tip,lip_corners",
    "iii": "tongue_tip,lip_corners", "er": "tongue_tip,tongue_body", "ng": "tongue_root",
}

# The vowels whose jaw opening jaw.tsv gives (SOURCES.md, "The jaw of the vowels"); a consonant's jaw stays the
# lower lip's rule, since JD3's consonant shapes open the jaw more for its dentals than for its post-alveolars.
VOWELS = ["a", "A", "E", "o", "e", "@", "i", "u", "v", "ii", "iii", "er"]

# The confusable pairs whose separation the table reports (the paper's Table 2, and n / l).
PAIRS = [("z", "zh"), ("c", "ch"), ("s", "sh"), ("r", "ch"), ("n", "l"), ("x", "q"), ("g", "d"), ("i", "v"),
         ("u", "v"), ("a", "o"), ("e", "i")]


def read_jd3(path):
    text = open(path, encoding="utf-8").read()
    tract = text.split("<vocal_tract_model>")[1].split("</vocal_tract_model>")[0]
    shapes = {}
    for name, body in re.findall(r'<shape name="([^"]*)">(.*?)</shape>', tract, re.S):
        shapes[name] = {k: float(v) for k, v in re.findall(r'name="(\w+)" value="([-\d.]+)"', body)}
    return shapes


def read_mapping(path):
    """phoneme -> (JD3 shapes averaged for the tongue, JD3 shapes averaged for the lips and jaw), from sources.tsv."""
    mapping = {}
    for line in open(path, encoding="utf-8").read().splitlines():
        if not line or line.startswith("#") or line.startswith("phoneme\t"):
            continue
        fields = line.split("\t")
        mapping[fields[0]] = (fields[2], fields[3])
    return mapping


def expand(names):
    """Shape names; "name(aiu)" stands for its three vowel contexts name(a), name(i), name(u)."""
    out = []
    for name in names.split():
        out += [name[:-5] + f"({c})" for c in CONTEXTS] if name.endswith("(aiu)") else [name]
    return out


def mean_params(shapes, names):
    chosen = [shapes[n] for n in expand(names)]
    return {k: sum(s[k] for s in chosen) / len(chosen) for k in chosen[0]}


def jaw_drop_cm(ja_deg, jx_cm):
    """Where the lower incisors' gum line moves for a jaw angle and shift, relative to the jaw at 0 degrees."""
    fx, fy = JD3_JAW_FULCRUM
    px, py = JD3_LOWER_GUM[0] - fx, JD3_LOWER_GUM[1] - fy
    a = math.radians(ja_deg)
    return (fx + math.cos(a) * px - math.sin(a) * py + jx_cm - JD3_LOWER_GUM[0],
            fy + math.sin(a) * px + math.cos(a) * py - JD3_LOWER_GUM[1])


def tongue_points(p):
    """fayin's three tongue sensors in JD3's frame (cm), by the rules of SOURCES.md: the tip sensor follows the tip
    circle's centre (TT), the body sensor the blade-body junction (the mean of TB and the body's centre TC), the
    root (dorsum) sensor a point fixed on the body's circle (TC)."""
    tt = (p["TTX"], p["TTY"])
    tc = (p["TCX"], p["TCY"])
    tb = (p["TBX"], p["TBY"])
    return [tt, ((tb[0] + tc[0]) / 2, (tb[1] + tc[1]) / 2), tc]


def lip_points(p):
    """Upper and lower lip (x, z) and the lips' midline height, cm, relative to the upper incisal edge's level.
    VocalTractLab closes the lips at the midpoint of the two gum lines and opens them by LD, half up, half down;
    protrusion LP moves both forward; the jaw's shift JX moves the lower lip with the jaw."""
    dx, dy = jaw_drop_cm(p["JA"], p["JX"])
    mid = 0.5 * dy
    half = 0.5 * p["LD"]
    return (p["LP"], mid + half), (p["LP"] + dx, mid - half), mid


def turned_offset(t1, t2):
    rest = (REST_T1[0] - REST_T2[0], REST_T1[1] - REST_T2[1])
    now = (t1[0] - t2[0], t1[1] - t2[1])
    turn = math.atan2(now[1], now[0]) - math.atan2(rest[1], rest[0])
    turn = max(0.0, min(APEX_MAX_TURN, APEX_GAIN * turn))
    c, s = math.cos(turn), math.sin(turn)
    d = APEX_FROM_TIP
    return (c * d[0] - s * d[1], s * d[0] + c * d[1])


def tip_for_apex(apex, t2):
    """The tip sensor position (absolute, mm) whose apex, by the deformation's rule, lands on `apex`."""
    t1 = (apex[0] - APEX_FROM_TIP[0], apex[1] - APEX_FROM_TIP[1])
    for _ in range(200):
        d = turned_offset(t1, t2)
        t1 = (0.5 * t1[0] + 0.5 * (apex[0] - d[0]), 0.5 * t1[1] + 0.5 * (apex[1] - d[1]))
    return t1


def derive(shapes, mapping):
    rest_tongue = tongue_points(shapes[REST_SHAPE])
    rest_lips = lip_points(dict(shapes[REST_SHAPE], **REST_JAW))
    rows = {}
    for phoneme, (tongue_names, lip_names) in mapping.items():
        tongue = tongue_points(mean_params(shapes, tongue_names))
        d = [(10 * (q[0] - r[0]), 10 * (q[1] - r[1])) for q, r in zip(tongue, rest_tongue)]
        lip_params = mean_params(shapes, lip_names)
        lips = lip_points(lip_params)
        ul = (10 * (lips[0][0] - rest_lips[0][0]), 10 * (lips[0][1] - rest_lips[0][1]))
        ll = (10 * (lips[1][0] - rest_lips[1][0]), 10 * (lips[1][1] - rest_lips[1][1]))
        corner_z = 10 * (lips[2] - rest_lips[2])
        if lip_params["LD"] < 0:  # a closure: the lips aim past the contact, each half of it
            gap = ul[1] - ll[1]
            push = 0.5 * (LIP_CLOSURE_OVERLAP_MM + gap)
            ul, ll = (ul[0], ul[1] - push), (ll[0], ll[1] + push)
        if phoneme in AFFRICATES_ON_A_FRICATIVE:
            d[1] = (d[1][0], d[1][1] + CLOSURE_OVER_FRICATIVE_MM)
        if phoneme in APEX:
            t2 = (REST_T2[0] + d[1][0], REST_T2[1] + d[1][1])
            t1 = tip_for_apex(APEX[phoneme], t2)
            d[0] = (t1[0] - REST_T1[0], t1[1] - REST_T1[1])
        if phoneme in LAMINAL_TIP:
            d[0] = LAMINAL_TIP[phoneme]
        cx = CORNER_X.get(phoneme, 0.0)
        values = {
            "tongue_tip": (d[0][0], 0.0, d[0][1]), "tongue_body": (d[1][0], 0.0, d[1][1]),
            "tongue_root": (d[2][0], 0.0, d[2][1]),
            "upper_lip": (ul[0], 0.0, ul[1]), "lower_lip": (ll[0], 0.0, ll[1]),
            "right_lip_corner": (cx, CORNER_Y_PER_X * cx, corner_z),
            "left_lip_corner": (cx, -CORNER_Y_PER_X * cx, corner_z),
        }
        rows[phoneme] = {s: tuple(round(v, 1) + 0.0 for v in values[s]) for s in SENSORS}
    return rows


def jaw_rows(shapes, mapping):
    """Each vowel's jaw drop at the lower incisors (mm, > 0 open) from the closed rest jaw, from its lips' shapes."""
    rest = jaw_drop_cm(REST_JAW["JA"], REST_JAW["JX"])[1]
    rows = {}
    for phoneme in VOWELS:
        p = mean_params(shapes, mapping[phoneme][1])
        rows[phoneme] = round(10 * (rest - jaw_drop_cm(p["JA"], p["JX"])[1]), 1) + 0.0
    return rows


JAW_HEADER = [
    "# fayin default head: ENGINEERING ESTIMATES. Each vowel's jaw opening, mm: how far the lower incisors drop from the",
    "# closed jaw, VocalTractLab JD3's (MRI-fitted) for the vowel's lip and jaw shapes of sources.tsv. Written by",
    "# derive_targets.py --write; the jaw rule opens the jaw at least this far (server/deform/jaw.hpp).",
    "phoneme\tjaw_drop_mm",
]


def jaw_lines(rows):
    return JAW_HEADER + [f"{p}\t{format_number(rows[p])}" for p in VOWELS]


def format_number(v):
    text = f"{v:.1f}".rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


def read_targets(path):
    header, rows, order = [], {}, []
    for line in open(path, encoding="utf-8").read().splitlines():
        if line.startswith("#") or line.startswith("phoneme\t") or line.startswith("rest\t") or not line:
            header.append(line)
            continue
        fields = line.split("\t")
        rows[fields[0]] = fields
        order.append(fields[0])
    return header, rows, order


def target_row(phoneme, ipa, values):
    cells = [phoneme, ipa]
    for s in SENSORS:
        cells += [format_number(v) for v in values[s]]
    return "\t".join(cells + [CRITICAL[phoneme]])


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--jd3", default=DEFAULT_JD3)
    mode = ap.add_mutually_exclusive_group()
    mode.add_argument("--write", action="store_true")
    mode.add_argument("--check", action="store_true")
    args = ap.parse_args()
    if not os.path.exists(args.jd3):
        print(f"derive_targets: {args.jd3}: not found (../shared/reference is absent): skipped", file=sys.stderr)
        return 77 if args.check else 2
    shapes = read_jd3(args.jd3)
    mapping = read_mapping(SOURCES)
    rows = derive(shapes, mapping)
    header, existing, order = read_targets(TARGETS)
    missing = [p for p in order if p not in rows] + [p for p in rows if p not in existing]
    if missing:
        print(f"derive_targets: phonemes not in both targets.tsv and sources.tsv: {' '.join(missing)}", file=sys.stderr)
        return 1
    lines = [target_row(p, existing[p][1], rows[p]) for p in order]
    jaw = jaw_lines(jaw_rows(shapes, mapping))
    if args.check:
        stored_jaw = open(JAW, encoding="utf-8").read().splitlines() if os.path.exists(JAW) else []
        if stored_jaw != jaw:
            print(f"derive_targets: jaw.tsv is\n  " + "\n  ".join(stored_jaw) + "\nbut the derivation gives\n  "
                  + "\n  ".join(jaw), file=sys.stderr)
            return 1
        wanted = {line.split("\t")[0]: line for line in lines}
        bad = [p for p in order if "\t".join(existing[p]) != wanted[p]]
        for p in bad:
            print(f"derive_targets: targets.tsv row {p} is\n  {chr(9).join(existing[p])}\nbut the derivation gives\n"
                  f"  {wanted[p]}", file=sys.stderr)
        if bad:
            return 1
        print(f"derive_targets: targets.tsv's {len(order)} phoneme rows and jaw.tsv's {len(VOWELS)} vowels match the "
              f"derivation from {args.jd3}")
        return 0
    if args.write:
        with open(TARGETS, "w", encoding="utf-8") as out:
            out.write("\n".join(header + lines) + "\n")
        with open(JAW, "w", encoding="utf-8") as out:
            out.write("\n".join(jaw) + "\n")
        print(f"derive_targets: wrote {len(lines)} rows to {TARGETS} and {len(VOWELS)} to {JAW}")
        return 0
    print("\n".join(lines))
    print("\n" + "\n".join(jaw))
    print("\nseparations (mm, the critical sensor's displacement between the two targets):")
    for a, b in PAIRS:
        for s in SENSORS[:5]:
            va, vb = rows[a][s], rows[b][s]
            dist = math.dist((va[0], va[2]), (vb[0], vb[2]))
            if s in CRITICAL[a] or s in CRITICAL[b]:
                print(f"  {a}/{b} {s}: {dist:.1f} (dx {vb[0] - va[0]:+.1f}, dz {vb[2] - va[2]:+.1f})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
