// A confusion matrix as a coloured table (rows: the target unit, columns: what was heard), so that it has real
// labels, reads with a screen reader, and a test can read each cell. The diagonal (heard right) is shaded grey,
// the confusions in orange to red by their count, on a scale the legend shows step by step (the same count is the
// same shade in every row and in the legend); every non-zero cell prints its count.
// Cells carry data-target, data-produced and data-count.

import { t, registerStrings } from './i18n.js';
import { h } from './staff.js';
import * as strings from '../strings/heatmap.js';

registerStrings(strings);

// Orange to dark red by count, in doubling steps: 1, 2, 3–4, 5–8, 9–16, 17 and more (records.css .fy-heat-l0 to
// .fy-heat-l5, whose text turns white from l3 on, where black would fall under 4.5:1).
const kLevels = 6;
const levelOf = (count) => Math.min(kLevels - 1, Math.ceil(Math.log2(count)));
const levelRange = (level) => {
  if (level === 0) return '1';
  if (level === 1) return '2';
  const low = 2 ** (level - 1) + 1;
  return level === kLevels - 1 ? `≥${low}` : `${low}–${2 ** level}`;
};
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
    return h('tr', {}, h('th', { scope: 'row', lang: 'zh-Latn-pinyin' }, target),
             labels.map((produced, c) => cell(target, produced, row[c] || 0, r === c)));
  });
  // The caption is a paragraph above the table, not a <caption>: a caption is only as wide as the table and
  // would wrap word by word above a matrix of two columns.
  const id = `fy-heat-${++heatmapCount}`;
  const table = h('table', { className: 'fy-heat', 'aria-labelledby': id }, h('thead', {}, head), h('tbody', {}, rows));
  const wrong = counts.flatMap((row, r) => (row || []).filter((n, c) => n > 0 && r !== c));
  const top = wrong.length ? levelOf(Math.max(...wrong)) : -1;
  el.replaceChildren(h('p', { className: 'fy-heat-caption', id }, caption), h('div', { className: 'fy-heat-wrap' }, table), legend(top));
}

function cell(target, produced, count, diagonal) {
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
  const level = levelOf(count);
  td.className = `fy-heat-wrong fy-heat-l${level}`;
  td.dataset.level = String(level);
  return td;
}

// The diagonal's grey, then every step of the scale up to the highest the table uses, each with its counts.
function legend(top) {
  const steps = [];
  for (let level = 0; level <= top; level++) {
    steps.push(' ', h('span', { className: `fy-heat-swatch fy-heat-l${level}`, dataset: { level: String(level) }, 'aria-hidden': 'true' }),
               ' ', h('span', { className: 'fy-heat-step' }, levelRange(level)));
  }
  return h('p', { className: 'fy-heat-legend' },
           h('span', { className: 'fy-heat-swatch fy-heat-right', 'aria-hidden': 'true' }), ' ', t('heatmap.legendRight'), ' · ',
           t('heatmap.legendWrong'), steps);
}
