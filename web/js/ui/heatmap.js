// A confusion matrix as a coloured table (rows: the target unit, columns: what was heard), so that it has real
// labels, reads with a screen reader, and a test can read each cell. The diagonal (heard right) is shaded grey,
// the confusions in orange to red by their share of the row's attempts; every non-zero cell prints its count.
// Cells carry data-target, data-produced and data-count.

import { t, registerStrings } from './i18n.js';
import { h } from './staff.js';
import * as strings from '../strings/heatmap.js';

registerStrings(strings);

// Orange to dark red: the confusion's share of the row, light (rare) to dark (always). Text switches to white
// where the background is dark enough that black would fall under 4.5:1.
const kWrongScale = ['#ffe3c2', '#ffc285', '#ff9a4d', '#e8632b', '#c23b16', '#8f1d0a'];
const kWhiteTextFrom = 3;
let heatmapCount = 0;

// Replaces el's content with the table of confusion {labels, counts}; caption names the matrix.
export function renderHeatmap(el, confusion, caption) {
  const { labels = [], counts = [] } = confusion || {};
  if (!labels.length) {
    el.replaceChildren(h('p', { className: 'account-empty' }, t('heatmap.empty')));
    return;
  }
  const head = h('tr', {}, h('th', { scope: 'col', className: 'fy-heat-corner' }, t('heatmap.corner')),
                 labels.map((label) => h('th', { scope: 'col', lang: 'zh-Latn-pinyin' }, label)));
  const rows = labels.map((target, r) => {
    const row = counts[r] || [];
    const total = row.reduce((a, b) => a + b, 0);
    return h('tr', {}, h('th', { scope: 'row', lang: 'zh-Latn-pinyin' }, target),
             labels.map((produced, c) => cell(target, produced, row[c] || 0, total, r === c)));
  });
  // The caption is a paragraph above the table, not a <caption>: a caption is only as wide as the table and
  // would wrap word by word above a matrix of two columns.
  const id = `fy-heat-${++heatmapCount}`;
  const table = h('table', { className: 'fy-heat', 'aria-labelledby': id }, h('thead', {}, head), h('tbody', {}, rows));
  el.replaceChildren(h('p', { className: 'fy-heat-caption', id }, caption), h('div', { className: 'fy-heat-wrap' }, table), legend());
}

function cell(target, produced, count, rowTotal, diagonal) {
  const td = h('td', { dataset: { target, produced, count: String(count) } }, count ? String(count) : '');
  if (!count) {
    td.className = 'fy-heat-zero';
    return td;
  }
  const vars = { target, produced, count };
  td.title = t(diagonal ? 'heatmap.cellRight' : 'heatmap.cell', vars);
  td.setAttribute('aria-label', td.title);
  if (diagonal) {
    td.className = 'fy-heat-right';
    return td;
  }
  const share = count / Math.max(1, rowTotal);
  const level = Math.min(kWrongScale.length - 1, Math.floor(share * kWrongScale.length));
  td.className = 'fy-heat-wrong';
  td.style.background = kWrongScale[level];
  if (level >= kWhiteTextFrom) td.style.color = '#fff';
  return td;
}

function legend() {
  return h('p', { className: 'fy-heat-legend' },
           h('span', { className: 'fy-heat-swatch fy-heat-right', 'aria-hidden': 'true' }), ' ', t('heatmap.legendRight'), ' ',
           h('span', { className: 'fy-heat-swatch', style: `background:${kWrongScale[3]}`, 'aria-hidden': 'true' }), ' ',
           t('heatmap.legendWrong'));
}
