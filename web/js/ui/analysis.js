// The paper's §2 analysis as the teacher reads it (GET /api/v1/children/{id}/analysis, GET /api/v1/analysis):
// totals, the confusion matrix of initials, finals or tones as a heatmap (three tabs), the fallible texts
// ranked by error rate and the confusable pairs ranked by count. Re-renders itself when the language changes.

import { t, registerStrings, onLangChange } from './i18n.js';
import { toneMarked } from './decomposition.js';
import { typedHanzi } from './typed_hanzi.js';
import { renderHeatmap } from './heatmap.js';
import { h, percent } from './staff.js';
import * as strings from '../strings/analysis.js';

registerStrings(strings);

const kTabs = ['initials', 'finals', 'tones'];
let panelCount = 0;

// "zhi1 shi4" → "zhī shì".
export function markedText(text) {
  return String(text).split(/\s+/).map(toneMarked).join(' ');
}

// A stored text as a person reads it: the characters of the text as typed when it had Hanzi (the server keeps it
// beside the numbers, docs/records.md; typedHanzi leaves out pinyin typed among them), then the tone marks: "zhi1
// dao4" typed 知道 → "知道 zhī dào", "ni3 hao3 ma5" typed 你好 ma5 → "你好 nǐ hǎo ma"; without Hanzi, "zhī dào".
export function readableText(text, hanzi = '') {
  const marked = markedText(text);
  const characters = typedHanzi(hanzi);
  return characters ? `${characters} ${marked}` : marked;
}

// The same as nodes for a cell: the Hanzi (lang zh-CN, class fy-hanzi) and the pinyin (lang zh-Latn-pinyin), so that
// each is read and drawn in its own script.
export function readableNodes(text, hanzi = '') {
  const pinyin = h('span', { lang: 'zh-Latn-pinyin', className: 'fy-pinyin' }, markedText(text));
  const characters = typedHanzi(hanzi);
  return characters ? [h('span', { lang: 'zh-CN', className: 'fy-hanzi' }, characters), ' ', pinyin] : [pinyin];
}

// Builds the panel into el; returns {update(analysis)}. The tab chosen stays across updates and languages.
export function createAnalysisPanel(el) {
  const id = `fy-analysis-${++panelCount}`;
  let data = null;
  let tab = 'initials';
  const root = h('div', { className: 'fy-analysis' });
  el.replaceChildren(root);

  function render() {
    if (!data) return;
    if (!data.attempts) {
      root.replaceChildren(h('p', { className: 'account-empty fy-analysis-summary' }, t('analysis.none')));
      return;
    }
    const summary = h('p', { className: 'fy-analysis-summary' }, t('analysis.summary', {
      attempts: data.attempts, errors: data.errors, rate: percent(data.errors / data.attempts),
    }));
    const panel = h('div', { role: 'tabpanel', id: `${id}-panel`, className: 'fy-analysis-heat', tabIndex: 0,
                             'aria-labelledby': `${id}-tab-${tab}` });
    renderHeatmap(panel, data.confusion?.[tab], t('analysis.caption', { what: t(`analysis.${tab}`) }));
    root.replaceChildren(summary, tabs(), panel,
                         h('div', { className: 'fy-analysis-lists' }, fallible(data.fallible_texts || []),
                           pairs(data.confusable_pairs || [])));
  }

  function tabs() {
    const list = h('div', { role: 'tablist', className: 'fy-tabs', 'aria-label': t('analysis.tabs') });
    for (const name of kTabs) {
      const selected = name === tab;
      list.append(h('button', {
        type: 'button', role: 'tab', id: `${id}-tab-${name}`, 'aria-selected': String(selected),
        'aria-controls': `${id}-panel`, tabIndex: selected ? 0 : -1, dataset: { tab: name },
        on: { click: () => choose(name), keydown: onTabKey },
      }, t(`analysis.${name}`)));
    }
    return list;
  }

  // Arrow keys move between the tabs (the ARIA tabs pattern); Tab goes on to the panel.
  function onTabKey(e) {
    const at = kTabs.indexOf(tab);
    let to = null;
    if (e.key === 'ArrowRight') to = kTabs[(at + 1) % kTabs.length];
    else if (e.key === 'ArrowLeft') to = kTabs[(at + kTabs.length - 1) % kTabs.length];
    else if (e.key === 'Home') to = kTabs[0];
    else if (e.key === 'End') to = kTabs.at(-1);
    if (!to) return;
    e.preventDefault();
    choose(to);
  }

  // Re-rendering replaces the tab buttons: the focus goes to the new selected tab when a tab had it.
  function choose(name) {
    const focused = document.activeElement?.getAttribute('role') === 'tab' && root.contains(document.activeElement);
    tab = name;
    render();
    if (focused) root.querySelector(`[data-tab="${name}"]`)?.focus();
  }

  onLangChange(render);
  return {
    update(analysis) {
      data = analysis;
      render();
    },
  };
}

function fallible(texts) {
  return listSection('analysis.fallible', 'analysis.noFallible', 'fy-fallible',
    ['analysis.text', 'analysis.attempts', 'analysis.errors', 'analysis.rate'],
    texts.map((x) => h('tr', { dataset: { text: x.text } },
      h('td', {}, ...readableNodes(x.text, x.hanzi)),
      h('td', {}, String(x.attempts)), h('td', {}, String(x.errors)), h('td', {}, percent(x.rate)))));
}

function pairs(list) {
  return listSection('analysis.pairs', 'analysis.noPairs', 'fy-pairs',
    ['analysis.pair', 'analysis.aAsB', 'analysis.bAsA', 'analysis.count'],
    list.map((p) => h('tr', { dataset: { a: p.a, b: p.b } },
      h('td', {}, ...readableNodes(p.a, p.a_hanzi), ' / ', ...readableNodes(p.b, p.b_hanzi)),
      h('td', {}, String(p.a_heard_as_b)), h('td', {}, String(p.b_heard_as_a)), h('td', {}, String(p.count)))));
}

// One of the lists under the heatmap: its heading, then its table (a column per key, the rows) or, with no rows,
// the note that says so.
function listSection(titleKey, emptyKey, tableClass, columnKeys, rows) {
  const section = h('section', { className: 'fy-analysis-list' }, h('h3', {}, t(titleKey)));
  if (!rows.length) {
    section.append(h('p', { className: 'account-empty' }, t(emptyKey)));
    return section;
  }
  section.append(h('div', { className: 'account-table-wrap' }, h('table', { className: `account-table ${tableClass}` },
    h('thead', {}, h('tr', {}, columnKeys.map((k) => h('th', { scope: 'col' }, t(k))))),
    h('tbody', {}, rows))));
  return section;
}
