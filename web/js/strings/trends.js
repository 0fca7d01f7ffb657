// The trends panel's words (js/ui/trends.js). Chinese and English, registered with ui/i18n.js
// registerStrings(); both tables hold the same keys (tests/web/strings.test.mjs).

export const en = {
  'trends.overall': 'Error rate per week: all attempts and by kind of error',
  'trends.units': 'Error rate per week of the units with the most errors',
  'trends.all': 'all errors',
  'trends.week': 'Week',
  'trends.none': 'No attempts recorded yet.',
  'trends.table': 'as a table',
  'trends.chartLabel': '{what}, {n} weeks',
  'trends.cell': '{rate} ({errors} of {attempts})',
};

export const zh = {
  'trends.overall': '每周错误率：全部尝试及各类错误',
  'trends.units': '错误最多的单位的每周错误率',
  'trends.all': '全部错误',
  'trends.week': '周',
  'trends.none': '还没有记录。',
  'trends.table': '表格',
  'trends.chartLabel': '{what}，共 {n} 周',
  'trends.cell': '{rate}（{attempts} 次中 {errors} 次）',
};
