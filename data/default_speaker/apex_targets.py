#!/usr/bin/env python3
"""The coronal consonants' tongue-tip sensor targets, from where their apex must be.

No sensor is on the apex: the deformation (server/deform/control_layout.hpp, Rig::apex) places it at its rest
offset from the tip sensor T1, turned kApexTurnGain times as far as the blade (T2 -> T1) turns from rest. This
script inverts that rule: for each phoneme below, given the apex's place (head frame, mm; the places and their
sources are in SOURCES.md, "Coronal places") and the phoneme's body-sensor target T2, it finds the T1 that puts
the apex there, and prints T1's displacement from rest (the targets.tsv row's tongue_tip.x and .z).

    python3 data/default_speaker/apex_targets.py
"""
import math

REST_T1 = (-10.0, -1.0)
REST_T2 = (-32.0, 2.0)
APEX_FROM_TIP = (1.0, -2.5)  # server/mesh/default_head.cpp kRestApexFromTip (x, z)
GAIN = 2.0                   # server/deform/control_layout.hpp kApexTurnGain
MAX_TURN = 2.0               # kApexMaxTurn_rad

# phoneme: (apex x, apex z, T2 displacement x, z from targets.tsv)
APEX = {
    "z": (-6.0, 7.0, 2, 3), "c": (-6.0, 7.0, 2, 3), "s": (-6.0, 6.0, 2, 3),
    "ii": (-6.5, 2.5, 1, 1),
    "d": (-9.0, 20.0, 1, 3), "t": (-9.0, 20.0, 1, 3), "n": (-9.0, 20.0, 1, 3),
    "l": (-10.5, 21.5, -1, 1),
    "zh": (-16.2, 26.0, -2, 4), "ch": (-16.2, 26.0, -2, 4), "sh": (-16.2, 24.5, -2, 4),
    "r": (-16.2, 21.5, -2, 3), "iii": (-15.0, 19.0, -2, 2),
}


def turned_offset(t1, t2):
    rest = (REST_T1[0] - REST_T2[0], REST_T1[1] - REST_T2[1])
    now = (t1[0] - t2[0], t1[1] - t2[1])
    turn = math.atan2(now[1], now[0]) - math.atan2(rest[1], rest[0])
    turn = max(0.0, min(MAX_TURN, GAIN * turn))
    c, s = math.cos(turn), math.sin(turn)
    d = APEX_FROM_TIP
    return (c * d[0] - s * d[1], s * d[0] + c * d[1]), turn


def tip_for(apex, t2):
    t1 = (apex[0] - APEX_FROM_TIP[0], apex[1] - APEX_FROM_TIP[1])
    for _ in range(200):
        d, turn = turned_offset(t1, t2)
        t1 = (0.5 * t1[0] + 0.5 * (apex[0] - d[0]), 0.5 * t1[1] + 0.5 * (apex[1] - d[1]))
    d, turn = turned_offset(t1, t2)
    error = math.hypot(t1[0] + d[0] - apex[0], t1[1] + d[1] - apex[1])
    return t1, turn, error


print("phoneme\ttongue_tip.x\ttongue_tip.z\t(T1 absolute)\tapex turn (deg)\tresidual (mm)")
for phoneme, (ax, az, dx2, dz2) in APEX.items():
    t2 = (REST_T2[0] + dx2, REST_T2[1] + dz2)
    t1, turn, error = tip_for((ax, az), t2)
    print(f"{phoneme}\t{t1[0] - REST_T1[0]:.1f}\t{t1[1] - REST_T1[1]:.1f}\t({t1[0]:.1f}, {t1[1]:.1f})\t{math.degrees(turn):.0f}\t{error:.2f}")
