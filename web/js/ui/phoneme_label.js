// What a teacher reads for one of the server's phoneme ids (server/text/phoneme.cpp): the two apical vowels are
// written as pinyin textbooks write them, -i with the IPA the final stands for, and v as ü. The id itself stays
// for tooltips and machine formats.
const kLabels = {
  iii: '-i [ʅ]', // the final of zhi chi shi ri
  ii: '-i [ɿ]', // the final of zi ci si
  v: 'ü',
};

export function phonemeLabel(id) {
  return kLabels[id] ?? id;
}
