// The drills page (drills.html): the teacher's drills, and the drill editor: a name and an ordered list of items
// (a text, or a pair of texts to compare), each repeated; items come from the library (GET /api/v1/library) or
// are typed; they move up and down or go; the drill is saved (POST, or PUT when editing) or deleted (409 while
// assigned). Preview plays an item on one talking head on this page; a pair plays its two texts one after the
// other on that head, the one playing named, as child mode shows pairs.
//
// Where the editor starts: ?drill=ID that drill; ?proposed=CHILD the drill proposed from that child's errors
// (GET /api/v1/children/{id}/proposed-drill, not stored until saved); ?child=CHILD a new drill for that child;
// otherwise the draft of this tab (sessionStorage), so that a reload loses nothing. After saving a drill made
// for a child, a link assigns it to that child.

import './ui/header.js';
import './ui/markup.js';
import { Player, keyFrameIndex, keyFrames } from './player.js';
import { groupName } from './ui/library.js';
import { chipSection, loadLibraryFor, pairChip, textChip, wordChip } from './ui/library_chips.js';
import { getLang, registerStrings, t, onLangChange } from './ui/i18n.js';
import { ApiError, apiRequest } from './ui/session.js';
import { clearMessage, confirmingButton, errorText, h, kStaffRoles, localDateTime, showEmptyRow, showMessage, startStaffPage } from './ui/staff.js';
import { markedText, readableText } from './ui/analysis.js';
import * as strings from './strings/drills.js';

registerStrings(strings);

// The server's limits (docs/records.md): the inputs stop there, the server decides.
const kMaxItems = 100;
const kMaxRepetitions = 20;
const kDraftKey = 'fayin.drillDraft';
const kPreviewSpeed = 0.5;
const kPairGapMs = 700;      // as child mode: the two texts of a pair read as two, not one word
const kEndSlackMs = 4000;    // stop waiting for 'ended' after the clip's duration + this (a lost connection)
const kSheetTexts = 4;       // texts in one thumbnail, as in one sheet of the printed report (server/api/report_html.hpp)
const kSheetsAtOnce = 2;     // thumbnails asked for at a time: the server's render queue (16) serves every user

const $ = (id) => document.getElementById(id);
const ui = {
  status: $('page-status'), message: $('page-message'), forbidden: $('forbidden'), content: $('content'),
  sessionBar: $('session-bar'), nav: $('staff-nav'),
  drillsTitle: $('drills-title'), drillsBody: document.querySelector('#drills-table tbody'), drillsMessage: $('drills-message'),
  newDrill: $('new-drill'), editorTitle: $('editor-title'), origin: $('editor-origin'),
  form: $('drill-form'), name: $('drill-name'), items: $('drill-items'), addItem: $('add-item'), addPair: $('add-pair'),
  drillMessage: $('drill-message'), drillStatus: $('drill-status'), save: $('drill-save'), discard: $('drill-discard'),
  previewLabel: $('preview-label'), previewViews: $('preview-views'), previewStop: $('preview-stop'), previewKeyPrev: $('preview-key-prev'),
  previewKeyNext: $('preview-key-next'),
  previewMessage: $('preview-message'), libraryGroups: $('library-groups'), libraryMessage: $('library-message'),
};

const query = new URLSearchParams(location.search);
const state = {
  session: null, drills: [], library: null,
  // The draft: id null for a drill not saved yet; items as editable() makes them.
  draft: emptyDraft(),
  child: null,         // {id, pseudonym} when the drill is made for a child
  origin: null,        // () => words under the editor's title
  preview: { player: null, ready: null, generation: 0, cancel: null, at: -1, text: '' },
};

function emptyDraft() {
  return { id: null, name: '', source: 'hand', items: [] };
}

// A drill item as the editor holds it: `pair` says whether it has a second text (which may still be empty). The
// server keeps texts tone-numbered ("zhi1"), and as typed when they had Hanzi (`hanzi`, `pair_hanzi`); the editor
// shows a text typed in Hanzi as typed (saving it again keeps the characters), else with tone marks, which the server
// reads alike. `reading`/`pair_reading`: the tone-marked pinyin the server read a Hanzi text as, shown beside it until
// it is changed.
function editable(item, fromLibrary) {
  const pair = item.pair_with ? (item.pair_hanzi || markedText(item.pair_with)) : '';
  return { text: item.hanzi || markedText(item.text), pair_with: pair, pair: Boolean(item.pair_with),
           reading: item.hanzi ? markedText(item.text) : '', pair_reading: item.pair_hanzi ? markedText(item.pair_with) : '',
           repetitions: item.repetitions || 1, fromLibrary };
}

// An item's texts as the list reads them: "知道 zhī dào / 资道 zī dào".
function itemLabel(item) {
  const text = readableText(item.text, item.hanzi);
  return item.pair_with ? `${text} / ${readableText(item.pair_with, item.pair_hanzi)}` : text;
}
const kListedItems = 4;  // items named under a drill's name in the list; "…" after them

// ---- list ----

async function loadDrills() {
  try {
    state.drills = (await apiRequest('/api/v1/drills')).drills;
  } catch (e) {
    showMessage(ui.drillsMessage, () => errorText(e));
  }
  renderDrills();
}

function renderDrills() {
  ui.drillsTitle.textContent = t(state.session.user.role === 'admin' ? 'drills.all' : 'drills.mine');
  sheetObserver.disconnect();  // the rows it watched are being replaced
  if (!state.drills.length) {
    showEmptyRow(ui.drillsBody, t('drills.none'));
    return;
  }
  ui.drillsBody.replaceChildren(...state.drills.map((d) => {
    const edit = h('button', { type: 'button', 'aria-label': t('drills.editLabel', { name: d.name }),
                               on: { click: () => openDrill(d) } }, t('drills.edit'));
    const remove = h('button', { type: 'button', className: 'rec-delete' });
    confirmingButton(remove, { key: 'drills.delete', armedKey: 'drills.deleteArmed', action: () => deleteDrill(d) });
    const row = h('tr', { dataset: { drillId: String(d.id) }, className: d.id === state.draft.id ? 'is-current' : '' },
      h('td', { className: 'account-name' }, d.name, listedTexts(d), sheetThumbnails(d)), h('td', {}, String(d.items.length)),
      h('td', {}, t(`source.${d.source}`)), h('td', { className: 'account-time' }, localDateTime(d.updated_s)),
      h('td', { className: 'rec-row-actions' }, edit, ' ', remove));
    // The cell is watched, not the image: a hidden image has no box to come into view.
    if (row.querySelector('img.drill-sheet')) sheetObserver.observe(row.firstChild);
    return row;
  }));
}

// The first kListedItems items under the drill's name, as a person reads them.
function listedTexts(d) {
  if (!d.items.length) return null;
  const shown = d.items.slice(0, kListedItems).map(itemLabel).join(' · ');
  return h('span', { className: 'drill-list-texts', lang: 'zh' }, d.items.length > kListedItems ? `${shown} · …` : shown);
}

// ---- thumbnails: each drill's contact sheet (GET /api/v1/clips/{id}/sheet.png), drawn on the server ----

// The drill's distinct texts (an item's text, then its pair's; distinct by their pinyin) in consecutive groups of
// kSheetTexts, each group joined by spaces, as server/api/report_html.cpp's drill_sheet_texts makes them, so that this
// list and the printed report share the clips in the server's cache. A text typed in Hanzi is given as typed, so that
// the sheet's labels read "知 zhī · zh · 0.27 s".
function sheetTexts(d) {
  return sheetGroups(d).map((g) => g.text);
}

// The same groups with the words a person reads them by (the Hanzi of texts typed in Hanzi, the tone marks), as
// drill_sheet_captions: [{text: "知道 资道", label: "知道 zhī dào · 资道 zī dào"}].
function sheetGroups(d) {
  const seen = [];
  const texts = [];
  const labels = [];
  for (const item of d.items)
    for (const [text, hanzi] of [[item.text, item.hanzi], [item.pair_with, item.pair_hanzi]])
      if (text && !seen.includes(text)) {
        seen.push(text);
        texts.push(hanzi || text);
        labels.push(readableText(text, hanzi));
      }
  const groups = [];
  for (let i = 0; i < texts.length; i += kSheetTexts)
    groups.push({ text: texts.slice(i, i + kSheetTexts).join(' '), label: labels.slice(i, i + kSheetTexts).join(' · ') });
  return groups;
}

// Clip ids by text, kept across re-renders of the list so that each text is POSTed once per page.
const sheetClips = new Map();
// The clips are made only when their row comes into view; each image is shown once it has loaded, and goes when
// the server cannot draw (503) or the clip cannot be made.
const sheetObserver = new IntersectionObserver((entries) => {
  for (const entry of entries) {
    if (!entry.isIntersecting) continue;
    sheetObserver.unobserve(entry.target);
    for (const img of entry.target.querySelectorAll('img.drill-sheet')) queueSheet(img);
  }
});

// One thumbnail per group of sheetTexts, in its order, in a strip below the drill's name; each links to its sheet
// at full size (a tab of its own), where every panel reads at print size.
function sheetThumbnails(d) {
  const groups = sheetGroups(d);
  if (!groups.length) return null;
  return h('span', { className: 'drill-sheets' }, ...groups.map(({ text, label }) => {
    // Invisible until loaded (records.css), not hidden, so that the strip keeps its place while they load.
    const img = h('img', { className: 'drill-sheet', alt: t('drills.sheetAlt', { text: label }), title: label,
                           decoding: 'async', dataset: { text } });
    const link = h('a', { className: 'drill-sheet-link', target: '_blank', rel: 'noopener' }, img);
    img.addEventListener('load', () => img.classList.add('is-loaded'));
    img.addEventListener('error', () => link.remove());
    return link;
  }));
}

// Thumbnails waiting for their turn, kSheetsAtOnce loading at a time in the order they came into view: a drill
// of many texts has many sheets, and a burst of them would fill the render queue and be refused.
const sheetsWaiting = [];
let sheetsLoading = 0;

function queueSheet(img) {
  sheetsWaiting.push(img);
  nextSheets();
}

function nextSheets() {
  while (sheetsLoading < kSheetsAtOnce && sheetsWaiting.length) {
    const img = sheetsWaiting.shift();
    if (!img.isConnected) continue;  // its row was rendered again, and the new one asks for itself
    sheetsLoading++;
    loadSheet(img).finally(() => {
      sheetsLoading--;
      nextSheets();
    });
  }
}

// Resolves when the image has loaded or failed (and gone).
async function loadSheet(img) {
  const text = img.dataset.text;
  if (!sheetClips.has(text)) sheetClips.set(text, apiRequest('/api/v1/clips', { method: 'POST', body: { text } }).then((c) => c.id));
  let id;
  try {
    id = await sheetClips.get(text);
  } catch {
    sheetClips.delete(text);
    img.closest('a')?.remove();
    return;
  }
  await new Promise((resolve) => {
    img.addEventListener('load', resolve, { once: true });
    img.addEventListener('error', resolve, { once: true });
    img.src = `/api/v1/clips/${encodeURIComponent(id)}/sheet.png`;
    img.closest('a').href = img.src;
  });
}

async function deleteDrill(d) {
  try {
    await apiRequest(`/api/v1/drills/${d.id}`, { method: 'DELETE' });
    state.drills = state.drills.filter((x) => x.id !== d.id);
    if (state.draft.id === d.id) state.draft.id = null;
    ui.drillsMessage.classList.replace('account-message', 'account-status');
    showMessage(ui.drillsMessage, () => t('drills.deleted', { name: d.name }));
    renderDrills();
    renderEditorTitle();
    saveDraft();
  } catch (e) {
    ui.drillsMessage.classList.replace('account-status', 'account-message');
    if (e instanceof ApiError && e.status === 409) showMessage(ui.drillsMessage, () => errorText(e, 'drills.stillAssigned', { name: d.name }));
    else showMessage(ui.drillsMessage, () => errorText(e));
  }
}

// ---- editor ----

function openDrill(d) {
  setDraft({ id: d.id, name: d.name, source: d.source, items: d.items.map((x) => editable(x, false)) }, null);
  ui.name.focus();
  ui.editorTitle.scrollIntoView({ block: 'start' });
}

function setDraft(draft, origin) {
  state.draft = draft;
  state.origin = origin;
  clearMessage(ui.drillMessage);
  clearMessage(ui.drillStatus);
  ui.name.value = draft.name;
  renderEditorTitle();
  renderItems();
  renderDrills();
  saveDraft();
}

function renderEditorTitle() {
  ui.editorTitle.textContent = state.draft.id ? t('drills.editTitle', { name: state.draft.name || '…' }) : t('drills.newTitle');
  ui.origin.hidden = !state.origin;
  ui.origin.textContent = state.origin ? state.origin() : '';
}

function renderItems() {
  const items = state.draft.items;
  if (!items.length) {
    ui.items.replaceChildren(h('li', { className: 'account-empty drill-empty' }, t('drills.noItems')));
  } else {
    ui.items.replaceChildren(...items.map(itemRow));
  }
  const full = items.length >= kMaxItems;
  ui.addItem.disabled = full;
  ui.addPair.disabled = full;
}

// The pinyin the server read a saved Hanzi text as ("zhī dào" beside 知道), or null.
function readingHint(reading) {
  return reading ? h('span', { className: 'drill-reading', lang: 'zh-Latn-pinyin' }, reading) : null;
}

function itemRow(item, i) {
  const n = i + 1;
  const id = `item-${i}`;
  const text = h('input', { type: 'text', id: `${id}-text`, value: item.text, autocomplete: 'off', spellcheck: false,
                            className: 'drill-text', 'aria-label': t('drills.textN', { n }), lang: 'zh' });
  const reading = readingHint(item.reading);
  text.addEventListener('input', () => { item.text = text.value; item.fromLibrary = false; item.reading = ''; reading?.remove(); saveDraft(); });
  const row = h('li', { className: 'drill-item', dataset: { index: String(i), kind: item.pair ? 'pair' : 'text' } },
                h('span', { className: 'drill-n', 'aria-hidden': 'true' }, `${n}.`), text, reading);
  if (item.pair) {
    const other = h('input', { type: 'text', id: `${id}-pair`, value: item.pair_with, autocomplete: 'off', spellcheck: false,
                               className: 'drill-text', 'aria-label': t('drills.pairWithN', { n }), lang: 'zh' });
    const pairReading = readingHint(item.pair_reading);
    other.addEventListener('input', () => {
      item.pair_with = other.value; item.fromLibrary = false; item.pair_reading = ''; pairReading?.remove(); saveDraft();
    });
    row.append(h('span', { className: 'drill-vs' }, t('drills.pairWith')), other, pairReading);
  }
  const reps = h('input', { type: 'number', min: 1, max: kMaxRepetitions, value: String(item.repetitions), inputMode: 'numeric',
                            className: 'drill-reps', 'aria-label': t('drills.repsN', { n }) });
  reps.addEventListener('input', () => { item.repetitions = Number(reps.value); saveDraft(); });
  row.append(h('span', { className: 'drill-reps-wrap' }, '×', reps, h('span', { 'aria-hidden': 'true' }, ` ${t('drills.reps')}`)));
  const last = state.draft.items.length - 1;
  row.append(h('span', { className: 'drill-item-actions' },
    h('button', { type: 'button', className: 'drill-preview-button', 'aria-label': t('drills.previewN', { n }),
                  on: { click: () => preview(i) } }, t('drills.previewItem')),
    h('button', { type: 'button', 'aria-label': t('drills.upN', { n }), disabled: i === 0,
                  on: { click: () => move(i, -1, 'up') } }, t('drills.up')),
    h('button', { type: 'button', 'aria-label': t('drills.downN', { n }), disabled: i === last,
                  on: { click: () => move(i, 1, 'down') } }, t('drills.down')),
    h('button', { type: 'button', 'aria-label': t('drills.removeN', { n }), on: { click: () => removeItem(i) } },
      t('drills.remove'))));
  if (i === state.preview.at) row.setAttribute('aria-current', 'true');
  return row;
}

// Moves item i by delta and keeps the focus on the same button of the item where it went, so that a keyboard
// user can press it again.
function move(i, delta, which) {
  const items = state.draft.items;
  const to = i + delta;
  if (to < 0 || to >= items.length) return;
  [items[i], items[to]] = [items[to], items[i]];
  renderItems();
  saveDraft();
  const buttons = ui.items.children[to]?.querySelectorAll('.drill-item-actions button');
  if (!buttons) return;
  const [same, other] = which === 'up' ? [buttons[1], buttons[2]] : [buttons[2], buttons[1]];
  (!same.disabled ? same : !other.disabled ? other : buttons[0]).focus();
}

function removeItem(i) {
  state.draft.items.splice(i, 1);
  renderItems();
  saveDraft();
  const rows = ui.items.querySelectorAll('.drill-item');
  (rows[Math.min(i, rows.length - 1)]?.querySelector('input') || ui.addItem).focus();
}

function addItems(newItems, { focus = true } = {}) {
  const room = kMaxItems - state.draft.items.length;
  if (room <= 0) {
    showMessage(ui.drillMessage, () => t('drills.full'));
    return;
  }
  if (newItems.length > room) showMessage(ui.drillMessage, () => t('drills.full'));
  state.draft.items.push(...newItems.slice(0, room));
  renderItems();
  saveDraft();
  if (focus && !newItems[0].fromLibrary) ui.items.lastElementChild?.querySelector('input')?.focus();
}

// Whether every item came from the library untouched: the drill's source then says "library".
function sourceOf(draft) {
  if (draft.source === 'proposed') return 'proposed';
  return draft.items.length && draft.items.every((x) => x.fromLibrary) ? 'library' : 'hand';
}

function saveDraft() {
  state.draft.name = ui.name.value;
  try {
    sessionStorage.setItem(kDraftKey, JSON.stringify({ draft: state.draft, child: state.child }));
  } catch {
    // No storage (private mode): the draft lasts as long as the page.
  }
}

function forgetDraft() {
  try {
    sessionStorage.removeItem(kDraftKey);
  } catch {
    // nothing stored
  }
}

function restoreDraft() {
  try {
    const saved = JSON.parse(sessionStorage.getItem(kDraftKey) || 'null');
    if (!saved?.draft || !Array.isArray(saved.draft.items)) return false;
    if (!saved.draft.items.length && !saved.draft.name) return false;
    state.child = saved.child || null;
    setDraft(saved.draft, () => t('drills.draftBack'));
    return true;
  } catch {
    return false;
  }
}

async function submit(e) {
  e.preventDefault();
  const draft = state.draft;
  draft.name = ui.name.value.trim();
  if (!draft.name) {
    showMessage(ui.drillMessage, () => t('drills.needName'));
    ui.name.focus();
    return;
  }
  if (!draft.items.length) {
    showMessage(ui.drillMessage, () => t('drills.needItems'));
    ui.addItem.focus();
    return;
  }
  const empty = draft.items.findIndex((x) => !x.text.trim() || (x.pair && !x.pair_with.trim()));
  if (empty >= 0) {
    showMessage(ui.drillMessage, () => t('drills.needText', { n: empty + 1 }));
    const inputs = ui.items.children[empty].querySelectorAll('input.drill-text');
    ([...inputs].find((x) => !x.value.trim()) || inputs[0]).focus();
    return;
  }
  const body = {
    name: draft.name, source: sourceOf(draft),
    items: draft.items.map((x) => ({ text: x.text.trim(), pair_with: x.pair ? x.pair_with.trim() : '', repetitions: x.repetitions })),
  };
  clearMessage(ui.drillMessage);
  clearMessage(ui.drillStatus);
  ui.save.disabled = true;
  ui.save.textContent = t('drills.saving');
  try {
    const { drill } = draft.id
      ? await apiRequest(`/api/v1/drills/${draft.id}`, { method: 'PUT', body })
      : await apiRequest('/api/v1/drills', { method: 'POST', body });
    const others = state.drills.filter((d) => d.id !== drill.id);
    state.drills = [...others, drill].sort((a, b) => a.id - b.id);
    const child = state.child;
    // What the server stored (texts tone-numbered) is what the editor shows from now on.
    setDraft({ id: drill.id, name: drill.name, source: drill.source,
               items: drill.items.map((x) => editable(x, drill.source === 'library')) }, null);
    state.child = child;
    forgetDraft();
    showMessage(ui.drillStatus, () => [t('drills.saved', { name: drill.name }),
      child ? ' ' : null,
      child ? h('a', { id: 'assign-link', href: `/record.html?child=${child.id}&drill=${drill.id}#assignments` },
                t('drills.assignTo', { name: child.pseudonym })) : null].filter(Boolean));
    (document.getElementById('assign-link') || ui.name).focus();
  } catch (err) {
    showMessage(ui.drillMessage, () => errorText(err));
  } finally {
    ui.save.disabled = false;
    ui.save.textContent = t('drills.save');
  }
}

// ---- library ----

async function loadLibrary() {
  state.library = await loadLibraryFor(ui.libraryMessage, 'drills.libraryFailed');
  renderLibrary();
}

function renderLibrary() {
  if (!state.library) return;
  const { groups, pairs } = state.library;
  const words = state.library.words || [];
  const add = (text) => ({ text, pair_with: '', pair: false, repetitions: 1, fromLibrary: true });
  const sections = groups.map((g) => {
    const name = groupName(g, getLang());
    return chipSection(g.id, name,
      g.texts.map((text) => textChip(text, t('drills.addText', { text }), () => addItems([add(text)]))),
      { label: t('drills.addAll'), ariaLabel: t('drills.addAllOf', { group: name }), onClick: () => addItems(g.texts.map(add)) });
  });
  sections.push(chipSection('pairs', t('drills.pairs'), pairs.map((p) => pairChip(p, t('drills.addPairOf', { a: p.a, b: p.b }),
    () => addItems([{ text: p.a, pair_with: p.b, pair: true, repetitions: 1, fromLibrary: true }])))));
  if (words.length) {
    sections.push(chipSection('words', t('drills.words'), words.map((w) =>
      wordChip(w, t('drills.addText', { text: `${w.hanzi} ${w.text}` }), () => addItems([add(w.text)])))));
  }
  ui.libraryGroups.replaceChildren(...sections);
}

// ---- preview ----

// The head is made on the first preview: the list and the editor need no WebGL.
async function ensurePlayer() {
  const p = state.preview;
  if (!p.ready) {
    showPreviewLabel(() => t('drills.previewLoading'));
    p.ready = Player.create(ui.previewViews, { speaker: 'default', views: ['mid', 'front'] })
      .then((player) => {
        p.player = player;
        player.addEventListener('clip', () => { ui.previewKeyPrev.disabled = ui.previewKeyNext.disabled = false; });
        clearMessage(ui.previewMessage);
        return player;
      })
      .catch((error) => {
        showMessage(ui.previewMessage, () => [t('drills.headFailed'), ' ', h('span', { lang: 'en' }, error.message)]);
        p.ready = null;  // the next Preview tries again
        return null;
      });
  }
  return p.ready;
}

function showPreviewLabel(render) {
  state.preview.label = render;
  ui.previewLabel.textContent = render();
}

function cancelPreview() {
  const p = state.preview;
  p.generation++;
  p.cancel?.();
  p.cancel = null;
  return p.generation;
}

function markPreviewing(at) {
  state.preview.at = at;
  ui.items.querySelectorAll('.drill-item').forEach((row, i) => {
    if (i === at) row.setAttribute('aria-current', 'true');
    else row.removeAttribute('aria-current');
  });
}

// Plays item i: its text, or the two texts of a pair one after the other.
async function preview(i) {
  const item = state.draft.items[i];
  const texts = [item.text, item.pair_with].map((x) => x.trim()).filter(Boolean);
  if (!texts.length) return;
  const generation = cancelPreview();
  markPreviewing(i);
  ui.previewStop.disabled = false;
  // In one column (a tablet) the head is below the editor: bring it into view.
  const box = ui.previewViews.getBoundingClientRect();
  if (box.top > innerHeight || box.bottom < 0) ui.previewViews.scrollIntoView({ block: 'nearest' });
  const player = await ensurePlayer();
  if (!player || generation !== state.preview.generation) return;
  for (const [step, text] of texts.entries()) {
    if (step > 0 && !(await pause(kPairGapMs, generation))) return;
    const label = markedText(text);
    showPreviewLabel(() => t('drills.previewPlaying', { text: label }));
    let clip;
    try {
      clip = await player.load(text);
    } catch (error) {
      if (error.name === 'AbortError' || generation !== state.preview.generation) return;
      showMessage(ui.previewMessage, () => [t('drills.previewFailed', { text: label }), ' ', h('span', { lang: 'en' }, error.message)]);
      showPreviewLabel(() => t('drills.previewHint'));
      return endPreview(generation);
    }
    if (generation !== state.preview.generation) return;
    clearMessage(ui.previewMessage);
    player.play({ speed: kPreviewSpeed, loop: false, frame: 0 });
    if (!(await ended(player, clip, generation))) return;
  }
  const all = texts.map(markedText).join(' / ');
  showPreviewLabel(() => t('drills.previewDone', { text: all }));
  endPreview(generation);
}

function endPreview(generation) {
  if (generation !== state.preview.generation) return;
  markPreviewing(-1);
  ui.previewStop.disabled = true;
}

// Stops the preview on the previous or next phoneme's key frame of the clip shown.
function stepPreviewKey(delta) {
  const player = state.preview.player;
  if (!player?.clip) return;
  const k = keyFrameIndex(player.clip, player.frameIndex, delta);
  if (k < 0) return;
  endPreview(cancelPreview());
  player.pause();
  player.seek(keyFrames(player.clip)[k]);
}

function stopPreview() {
  const generation = cancelPreview();
  state.preview.player?.pause();
  showPreviewLabel(() => t('drills.previewHint'));
  endPreview(generation);
}

function ended(player, clip, generation) {
  const limit = clip.duration_ms / kPreviewSpeed + kEndSlackMs;
  return new Promise((resolve) => {
    const finish = (ok) => {
      player.removeEventListener('ended', onEnded);
      clearTimeout(timer);
      state.preview.cancel = null;
      resolve(ok && generation === state.preview.generation);
    };
    const onEnded = () => finish(true);
    const timer = setTimeout(() => finish(true), limit);
    player.addEventListener('ended', onEnded);
    state.preview.cancel = () => finish(false);
  });
}

function pause(ms, generation) {
  return new Promise((resolve) => {
    const timer = setTimeout(() => {
      state.preview.cancel = null;
      resolve(generation === state.preview.generation);
    }, ms);
    state.preview.cancel = () => {
      clearTimeout(timer);
      resolve(false);
    };
  });
}

// ---- where the editor starts ----

async function childOf(id) {
  const { child } = await apiRequest(`/api/v1/children/${id}`);
  return { id: child.id, pseudonym: child.pseudonym };
}

async function openStart() {
  const drillId = query.get('drill');
  const proposed = query.get('proposed');
  const forChild = query.get('child');
  try {
    if (/^\d+$/.test(drillId || '')) {
      const { drill } = await apiRequest(`/api/v1/drills/${drillId}`);
      state.child = null;
      return openDrill(drill);
    }
    if (/^\d+$/.test(proposed || '')) {
      const [child, { drill }] = await Promise.all([childOf(proposed), apiRequest(`/api/v1/children/${proposed}/proposed-drill`)]);
      state.child = child;
      if (!drill.items.length) {
        setDraft({ ...emptyDraft(), name: drill.name || '' }, () => t('drills.proposedEmpty', { name: child.pseudonym }));
        return;
      }
      setDraft({ id: null, name: drill.name, source: 'proposed',
                 items: drill.items.map((x) => editable(x, false)) },
               () => t('drills.proposedFor', { name: child.pseudonym }));
      return;
    }
    if (/^\d+$/.test(forChild || '')) {
      state.child = await childOf(forChild);
      const child = state.child;
      setDraft(emptyDraft(), () => t('drills.forChild', { name: child.pseudonym }));
      return;
    }
  } catch (e) {
    showMessage(ui.drillMessage, () => errorText(e));
  }
  if (!restoreDraft()) setDraft(emptyDraft(), null);
}

// ---- page ----

async function init() {
  const session = await startStaffPage(ui, { roles: kStaffRoles, current: '/drills.html' });
  if (!session) return;
  state.session = session;
  onLangChange(() => {
    renderDrills();
    renderEditorTitle();
    renderItems();
    renderLibrary();
    if (state.preview.label) ui.previewLabel.textContent = state.preview.label();
  });
  ui.status.hidden = true;
  if (!session.allowed) {
    ui.forbidden.hidden = false;
    return;
  }
  ui.form.addEventListener('submit', submit);
  ui.name.addEventListener('input', () => { saveDraft(); renderEditorTitle(); });
  ui.addItem.addEventListener('click', () => addItems([{ text: '', pair_with: '', pair: false, repetitions: 1, fromLibrary: false }]));
  ui.addPair.addEventListener('click', () => addItems([{ text: '', pair_with: '', pair: true, repetitions: 1, fromLibrary: false }]));
  ui.discard.addEventListener('click', () => {
    state.child = null;
    forgetDraft();
    setDraft(emptyDraft(), null);
    history.replaceState(null, '', '/drills.html');
    ui.name.focus();
  });
  ui.newDrill.addEventListener('click', () => {
    const child = state.child;
    setDraft(emptyDraft(), child ? () => t('drills.forChild', { name: child.pseudonym }) : null);
    ui.name.focus();
  });
  ui.previewStop.addEventListener('click', stopPreview);
  ui.previewKeyPrev.addEventListener('click', () => stepPreviewKey(-1));
  ui.previewKeyNext.addEventListener('click', () => stepPreviewKey(1));
  ui.content.hidden = false;
  await Promise.all([loadDrills(), loadLibrary(), openStart()]);
  document.body.dataset.ready = 'true';
}

init();
