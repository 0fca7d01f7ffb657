// Pair mode's exaggeration words (js/ui/exaggeration.js), on the main page and in rooms. Chinese and English,
// registered with ui/i18n.js registerStrings(); both tables hold the same keys (tests/web/strings.test.mjs).

export const en = {
  'exaggeration.label': 'Exaggerate',
  'exaggeration.badge': 'the difference ×{factor}, exaggerated',
};

export const zh = {
  'exaggeration.label': '夸大',
  'exaggeration.badge': '差别已夸大 ×{factor}',
};
