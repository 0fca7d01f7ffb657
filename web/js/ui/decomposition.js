// How the server read a text: one column per syllable with its initial, final, tone and phonemes, from the
// JSON of POST /api/v1/texts (or a clip's syllables). A therapist checks here that "zhi" was read as zh + -i[ʅ]
// and not as z + i before showing it to a child.

import { registerStrings, applyI18n } from './i18n.js';
import * as strings from '../strings/decomposition.js';
import { phonemeLabel } from './phoneme_label.js';

registerStrings(strings);

// Both names are shown whatever the UI language: therapists use the Chinese terms, English readers need the gloss.
const kTones = {
  1: { zh: '阴平', en: 'high level' },
  2: { zh: '阳平', en: 'rising' },
  3: { zh: '上声', en: 'dipping' },
  4: { zh: '去声', en: 'falling' },
  5: { zh: '轻声', en: 'neutral' },
};

const kToneMarks = {
  a: 'āáǎà', e: 'ēéěè', i: 'īíǐì', o: 'ōóǒò', u: 'ūúǔù', ü: 'ǖǘǚǜ',
};

// 'zhi1' → 'zhī', 'lv4' → 'lǜ', 'ma5' → 'ma'. The mark goes on a or e if present, on the o of "ou", else on the
// last vowel: the standard placement rule, enough for the server's normalized syllables.
export function toneMarked(numbered) {
  const match = /^([a-zü:]+?)([0-5])?$/i.exec(numbered.replace(/u:|v/g, 'ü'));
  if (!match) return numbered;
  const [, letters, toneText] = match;
  const tone = Number(toneText || 5);
  if (tone < 1 || tone > 4) return letters;
  const at = markPosition(letters);
  if (at < 0) return letters;
  const mark = kToneMarks[letters[at]][tone - 1];
  return letters.slice(0, at) + mark + letters.slice(at + 1);
}

function markPosition(letters) {
  for (const vowel of ['a', 'e']) {
    const at = letters.indexOf(vowel);
    if (at >= 0) return at;
  }
  const ou = letters.indexOf('ou');
  if (ou >= 0) return ou;
  for (let at = letters.length - 1; at >= 0; --at) {
    if ('iouü'.includes(letters[at])) return at;
  }
  return -1;
}

const kRows = [
  { key: 'decomp.pinyin', cell: (s) => toneMarked(s.pinyin), lang: 'zh-Latn-pinyin' },
  { key: 'decomp.initial', cell: initialCell },
  { key: 'decomp.final', cell: (s) => s.final },
  { key: 'decomp.tone', cell: toneCell },
  { key: 'decomp.phonemes', cell: (s) => s.phonemes.map(phonemeLabel).join(' ') },
];

// Replaces el's content with the table. textsJson is {syllables:[{source, pinyin, initial, final, tone,
// phonemes}]}; the headers follow the UI language (data-i18n, refilled by setLang).
export function renderDecomposition(el, textsJson) {
  const syllables = textsJson?.syllables || [];
  el.replaceChildren();
  if (syllables.length === 0) {
    el.append(make('p', { className: 'fy-decomp-empty', i18n: 'decomp.empty' }));
    applyI18n(el);
    return;
  }
  const table = make('table', { className: 'fy-decomp' });
  table.append(make('caption', { i18n: 'decomp.caption' }));
  table.append(headRow(syllables));
  const body = document.createElement('tbody');
  for (const row of kRows) body.append(bodyRow(row, syllables));
  table.append(body);
  el.append(table);
  applyI18n(el);
}

// The reading in one line, for a summary the table opens from: 'zh + -i[ʅ] 1 · d + ao 4' (a dash for no initial).
export function readingSummary(textsJson) {
  return (textsJson?.syllables || [])
    .map((s) => `${s.initial || '—'} + ${s.final} ${s.tone}`)
    .join(' · ');
}

// The typed text heads each column: it is what the reader recognises the syllable by.
function headRow(syllables) {
  const head = document.createElement('thead');
  const tr = document.createElement('tr');
  tr.append(make('th', { scope: 'row', i18n: 'decomp.source' }));
  for (const s of syllables) tr.append(make('th', { scope: 'col', className: 'fy-decomp-source', text: s.source }));
  head.append(tr);
  return head;
}

function bodyRow(row, syllables) {
  const tr = document.createElement('tr');
  tr.append(make('th', { scope: 'row', i18n: row.key }));
  for (const s of syllables) {
    const td = document.createElement('td');
    const content = row.cell(s);
    if (typeof content === 'string') td.textContent = content;
    else td.append(content);
    if (row.lang) td.lang = row.lang;
    tr.append(td);
  }
  return tr;
}

function initialCell(s) {
  if (s.initial) return s.initial;
  // A dash reads as "none" to the eye; the title and aria-label say it in words.
  return make('span', { className: 'fy-decomp-none', text: '—', i18nTitle: 'decomp.noInitial', i18nAria: 'decomp.noInitial' });
}

function toneCell(s) {
  const names = kTones[s.tone] || { zh: '', en: '' };
  const wrap = make('span', { className: 'fy-decomp-tone' });
  wrap.append(make('span', { className: 'fy-decomp-tone-number', text: String(s.tone) }), ' ');
  wrap.append(make('span', { lang: 'zh-CN', text: names.zh }), ' ');
  wrap.append(make('span', { lang: 'en', className: 'fy-decomp-tone-en', text: names.en }));
  return wrap;
}

function make(tag, { className, text, scope, lang, i18n, i18nTitle, i18nAria } = {}) {
  const el = document.createElement(tag);
  if (className) el.className = className;
  if (text !== undefined) el.textContent = text;
  if (scope) el.scope = scope;
  if (lang) el.lang = lang;
  if (i18n) el.dataset.i18n = i18n;
  if (i18nTitle) el.dataset.i18nTitle = i18nTitle;
  if (i18nAria) el.dataset.i18nAria = i18nAria;
  return el;
}
