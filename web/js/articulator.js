// Which articulator tells a minimal pair apart, from the two texts' phonemes (the inventory of
// data/default_speaker/targets.tsv): the first phoneme, silence left out, in which the two differ decides.
// A nasal against an oral consonant at the same place (n / l, n / d, m / b) is told by the velum: the tongue tip
// (or the lips) is at the same place in both, and the velum is lowered for the nasal only (docs/legibility.md:
// nǐ and lǐ put the apex 2 mm apart, on the same ridge). Other apical and laminal consonants are told by the
// tongue tip (zh / z, d / g: the tip moves most); labials and a rounding contrast (a / o) by the lips; the rest
// (g k h, j q x, the other vowels) by the tongue body. The lips are named where either sound is labial, the tip
// where either is coronal.

const kCoronal = new Set(['d', 't', 'n', 'l', 'z', 'c', 's', 'zh', 'ch', 'sh', 'r']);
const kLabial = new Set(['b', 'p', 'm', 'f']);
const kRounded = new Set(['o', 'u', 'v']);
// The oral consonants made at each nasal's place.
const kOralAtNasalPlace = { n: new Set(['d', 't', 'l']), m: new Set(['b', 'p']) };
const kVowels = new Set(['a', 'A', 'E', 'o', 'e', '@', 'i', 'u', 'v', 'ii', 'iii', 'er']);

// The head's parts each articulator is drawn with (docs/head.md).
export const kArticulatorParts = {
  tip: ['tongue'],
  body: ['tongue'],
  lips: ['upper_lip', 'lower_lip'],
  velum: ['velum'],
};

// Where on its parts an articulator is drawn (HeadView.setEmphasis): the tip only near the tongue's apex; the
// body and the lips over their whole parts.
export const kArticulatorAround = { tip: 'apex', body: null, lips: null, velum: null };

// phonemesA, phonemesB: a clip's `phonemes` (objects with `phoneme`) or plain names. Returns
// { articulator: 'tip' | 'body' | 'lips' | 'velum', parts, around, index, a, b } for the first pair of phonemes
// that differ (index counts the phonemes without silence), or null when the two say the same phonemes.
export function distinguishingArticulator(phonemesA, phonemesB) {
  const a = spoken(phonemesA);
  const b = spoken(phonemesB);
  const n = Math.max(a.length, b.length);
  for (let index = 0; index < n; index++) {
    if (a[index] === b[index]) continue;
    const pair = [a[index], b[index]].filter((p) => p !== undefined);
    const articulator = articulatorOf(pair);
    return {
      articulator, parts: kArticulatorParts[articulator], around: kArticulatorAround[articulator], index,
      a: a[index] ?? null, b: b[index] ?? null,
    };
  }
  return null;
}

function articulatorOf(pair) {
  const [p, q] = pair;
  if (kOralAtNasalPlace[p]?.has(q) || kOralAtNasalPlace[q]?.has(p)) return 'velum';
  if (pair.some((p) => kLabial.has(p))) return 'lips';
  if (pair.some((p) => kCoronal.has(p))) return 'tip';
  const roundings = pair.filter((p) => kVowels.has(p)).map((p) => kRounded.has(p));
  if (roundings.length === 2 && roundings[0] !== roundings[1]) return 'lips';
  return 'body';
}

function spoken(phonemes) {
  return phonemes.map((p) => (typeof p === 'string' ? p : p.phoneme)).filter((p) => p !== 'sil');
}
