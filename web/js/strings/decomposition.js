// The decomposition table's words (js/ui/decomposition.js). Chinese and English, registered with ui/i18n.js
// registerStrings(); both tables hold the same keys (tests/web/strings.test.mjs).

export const en = {
  'decomp.caption': 'Syllables',
  'decomp.source': 'Typed',
  'decomp.pinyin': 'Pinyin',
  'decomp.initial': 'Initial',
  'decomp.final': 'Final',
  'decomp.tone': 'Tone',
  'decomp.phonemes': 'Phonemes',
  'decomp.noInitial': 'no initial',
  'decomp.empty': 'No syllables.',
};

export const zh = {
  'decomp.caption': '音节',
  'decomp.source': '输入',
  'decomp.pinyin': '拼音',
  'decomp.initial': '声母',
  'decomp.final': '韵母',
  'decomp.tone': '声调',
  'decomp.phonemes': '音素',
  'decomp.noInitial': '零声母',
  'decomp.empty': '没有音节。',
};
