// The page header's words (js/ui/header.js). Chinese and English, registered with ui/i18n.js registerStrings();
// both tables hold the same keys (tests/web/strings.test.mjs).

export const en = {
  'header.language': 'Language',
};

export const zh = {
  'header.language': '语言',
};
