// The phoneme timeline's words (js/ui/timeline.js). Chinese and English, registered with ui/i18n.js
// registerStrings(); both tables hold the same keys (tests/web/strings.test.mjs).

export const en = {
  'timeline.label': 'Phoneme timeline',
  'timeline.segment': '{phoneme}, {start}–{end} ms',
  'timeline.silence': 'silence, {start}–{end} ms',
};

export const zh = {
  'timeline.label': '音素时间轴',
  'timeline.segment': '{phoneme}，{start}–{end} 毫秒',
  'timeline.silence': '静音，{start}–{end} 毫秒',
};
