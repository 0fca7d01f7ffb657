// The palate-contact grid's words (js/ui/epg_grid.js). Chinese and English, registered with ui/i18n.js
// registerStrings(); both tables hold the same keys (tests/web/strings.test.mjs).

export const en = {
  'epg.title': 'Tongue on the palate',
  'epg.front': 'teeth',
  'epg.back': 'soft palate',
  'epg.count': '{on} of 62 points touched',
};

export const zh = {
  'epg.title': '舌头碰到上腭',
  'epg.front': '牙齿',
  'epg.back': '软腭',
  'epg.count': '62 个点中碰到 {on} 个',
};
