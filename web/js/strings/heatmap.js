// The confusion heatmap's words (js/ui/heatmap.js). Chinese and English, registered with ui/i18n.js
// registerStrings(); both tables hold the same keys (tests/web/strings.test.mjs).

export const en = {
  'heatmap.corner': 'target ↓ / heard →',
  'heatmap.cell': '{target} heard as {produced}: {count}',
  'heatmap.cellRight': '{target} heard right: {count}',
  'heatmap.empty': 'No attempts yet.',
  'heatmap.legendRight': 'heard right',
  'heatmap.legendWrong': 'heard as another, times:',
};

export const zh = {
  'heatmap.corner': '目标 ↓ / 听成 →',
  'heatmap.cell': '{target} 被听成 {produced}：{count} 次',
  'heatmap.cellRight': '{target} 正确：{count} 次',
  'heatmap.empty': '还没有记录。',
  'heatmap.legendRight': '正确',
  'heatmap.legendWrong': '被听成别的，次数：',
};
