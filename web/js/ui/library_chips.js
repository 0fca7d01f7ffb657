// The library as chips to add from, in the editors of drills (drills.js) and of perception tests (perception.js):
// loaded with the editor's own words for a failure, then shown as a section (.drill-group) per group of texts, for
// the minimal pairs and for the common words, each with its heading, maybe a button that adds all of it, and a
// chip (a button "+ zhī") per entry. The pages give the words (each its own string keys) and what a press adds.

import { h } from './h.js';
import { t } from './i18n.js';
import { fetchLibrary } from './library.js';
import { clearMessage, showMessage } from './staff.js';

// The library (ui/library.js fetchLibrary), or null once messageEl says it could not be read: the page's words
// (failedKey), then the reason as it came, in English.
export async function loadLibraryFor(messageEl, failedKey) {
  try {
    const library = await fetchLibrary();
    clearMessage(messageEl);
    return library;
  } catch (e) {
    showMessage(messageEl, () => [t(failedKey), ' ', h('span', { lang: 'en' }, e.message)]);
    return null;
  }
}

// addAll: {label, ariaLabel (optional), onClick}, or null for a section without that button.
export function chipSection(group, heading, chips, addAll = null) {
  const all = addAll && h('button', {
    type: 'button', className: 'drill-add-all', 'aria-label': addAll.ariaLabel, on: { click: addAll.onClick },
  }, addAll.label);
  return h('section', { className: 'drill-group', dataset: { group } },
    h('h4', {}, heading, all && [' ', all]),
    h('div', { className: 'drill-chips' }, chips));
}

export function textChip(text, ariaLabel, onClick) {
  return h('button', {
    type: 'button', className: 'drill-chip', lang: 'zh-Latn-pinyin', 'aria-label': ariaLabel,
    dataset: { text }, on: { click: onClick },
  }, `+ ${text}`);
}

export function pairChip(pair, ariaLabel, onClick) {
  return h('button', {
    type: 'button', className: 'drill-chip', lang: 'zh-Latn-pinyin', dataset: { pair: pair.id },
    'aria-label': ariaLabel, title: pair.contrast || '', on: { click: onClick },
  }, `+ ${pair.a} / ${pair.b}`);
}

// A common word: its pinyin is what is synthesized, its Hanzi shown beside it.
export function wordChip(word, ariaLabel, onClick) {
  return h('button', {
    type: 'button', className: 'drill-chip', dataset: { text: word.text },
    title: `${word.english} (${word.contains.join(', ')})`, 'aria-label': ariaLabel, on: { click: onClick },
  }, '+ ', h('span', { lang: 'zh-CN' }, word.hanzi), ' ', h('span', { lang: 'zh-Latn-pinyin' }, word.text));
}
