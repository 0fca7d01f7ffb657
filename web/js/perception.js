// The perception tests page (perception.html): the caller's tests (an administrator's: all) with their raters'
// progress, a link to each one's results and Delete (press twice: the test goes with every answer), and the
// form that configures a new test (docs/perception.md): a discrimination test of confusable pairs (Table 2) or
// a rating test of texts (Table 3), from the library (GET /api/v1/library) or typed; its views and models
// (every view × model is a condition of its own), speaker, speed, repetitions and raters.
//
// Raters: teachers and administrators alike pick them by name, grouped by role, from GET
// /api/v1/perception-raters (the enabled raters, teachers and administrators, the caller among them), so a
// teacher, who cannot list users, never needs a user id; the server checks every id when the test is created.

import './ui/header.js';
import './ui/markup.js';
import { groupName } from './ui/library.js';
import { chipSection, loadLibraryFor, pairChip, textChip, wordChip } from './ui/library_chips.js';
import { getLang, registerStrings, t, onLangChange } from './ui/i18n.js';
import { apiRequest, describeError } from './ui/session.js';
import { clearMessage, confirmingButton, errorText, h, kStaffRoles, localDateTime, showEmptyRow, showMessage, startStaffPage } from './ui/staff.js';
import {
  conditionName, kindName, kKinds, kMaxItems, kMaxRaters, kMaxTrialsPerRater, kOfferedModels, kRepetitionRange,
  kSpeedRange, kViews, kMaxViews, modelName, viewName,
} from './perception-words.js';
import * as strings from './strings/perception.js';

registerStrings(strings);

const kRaterRoles = ['rater', 'teacher', 'admin'];

const $ = (id) => document.getElementById(id);
const ui = {
  status: $('page-status'), message: $('page-message'), forbidden: $('forbidden'), content: $('content'),
  sessionBar: $('session-bar'), nav: $('staff-nav'),
  testsTitle: $('tests-title'), testsBody: document.querySelector('#tests-table tbody'), testsMessage: $('tests-message'),
  form: $('test-form'), name: $('test-name'), kinds: $('test-kinds'), itemsTitle: $('items-title'),
  itemsHint: $('items-hint'), items: $('test-items'), addItem: $('add-item'), views: $('test-views'),
  models: $('test-models'), speaker: $('test-speaker'), speed: $('test-speed'), reps: $('test-reps'),
  ratersHint: $('raters-hint'), raters: $('test-raters'), size: $('test-size'), testMessage: $('test-message'),
  testStatus: $('test-status'),
  submit: $('test-submit'), libraryGroups: $('library-groups'), libraryMessage: $('library-message'),
};

const state = {
  session: null,
  tests: [],        // GET /api/v1/perception-tests' summaries
  details: new Map(),  // test id → GET /api/v1/perception-tests/{id}'s test (its raters with names and progress)
  library: null,
  speakers: [],
  // The form: both kinds' items are kept, so switching the kind back loses nothing.
  kind: 'discrimination',
  pairs: [],        // [{a, b}]
  texts: [],        // [{text}]
  views: new Set(['mid']), // the cutaway: where the tongue, which tells the confusable sounds apart, shows
  models: new Set(['cm']),
  candidates: [],         // GET /api/v1/perception-raters' [{id, name, role}], by name: the raters one may tick
  chosen: new Set(),      // user ids ticked
};

const isAdmin = () => state.session.user.role === 'admin';

// ---- the tests ----

async function loadTests() {
  try {
    state.tests = (await apiRequest('/api/v1/perception-tests')).tests;
    clearMessage(ui.testsMessage);
  } catch (e) {
    showMessage(ui.testsMessage, () => errorText(e));
  }
  renderTests();
  await loadDetails();
}

// Each test's raters with their names and progress.
async function loadDetails() {
  await Promise.all(state.tests.map(async (summary) => {
    try {
      const { test } = await apiRequest(`/api/v1/perception-tests/${summary.id}`);
      state.details.set(summary.id, test);
    } catch (e) {
      state.details.set(summary.id, { error: describeError(e) });
    }
  }));
  renderTests();
}

// A test's progress over all its raters: answered of raters × trials per rater. A test just created comes
// with its raters, not with the summary's totals.
function progressOf(test) {
  if (test.expected !== undefined) return { answered: test.answered, total: test.expected };
  const raters = test.raters || [];
  return { answered: raters.reduce((n, r) => n + r.answered, 0), total: raters.reduce((n, r) => n + r.total, 0) };
}

function renderTests() {
  ui.testsTitle.textContent = t(isAdmin() ? 'pt.all' : 'pt.mine');
  if (!state.tests.length) {
    showEmptyRow(ui.testsBody, t('pt.none'));
    return;
  }
  ui.testsBody.replaceChildren(...state.tests.map((summary) => {
    const detail = state.details.get(summary.id);
    const test = summary;
    const { answered, total } = progressOf(summary);
    const conditions = test.views.flatMap((view) => test.models.map((model) => conditionName({ view, model })));
    const raters = !detail ? h('span', { className: 'account-empty' }, '…') : detail.error ? detail.error
      : detail.raters.map((r) => t('pt.raterProgress', { name: r.name, answered: r.answered, total: r.total })).join(', ');
    const remove = h('button', { type: 'button', className: 'rec-delete' });
    confirmingButton(remove, { key: 'pt.delete', armedKey: 'pt.deleteArmed', action: () => deleteTest(summary) });
    const resultsUrl = `/perception-results.html?id=${summary.id}`;
    return h('tr', { dataset: { testId: String(summary.id), kind: test.kind, answered: String(answered), total: String(total) } },
      h('td', { className: 'account-name' }, h('a', { href: resultsUrl }, test.name)),
      h('td', {}, kindName(test.kind)),
      h('td', {}, String(test.item_count ?? test.items.length)),
      h('td', {}, conditions.join(', ')),
      h('td', { className: 'pt-raters-cell' }, raters),
      h('td', { className: 'pt-progress-cell' },
        h('progress', { max: Math.max(total, 1), value: answered, 'aria-label': t('pt.progressLabel', { answered, total }) }),
        ' ', t('pw.progress', { answered, total })),
      h('td', { className: 'account-time' }, localDateTime(test.created_s)),
      h('td', { className: 'rec-row-actions' },
        h('a', { href: resultsUrl, className: 'account-button', 'aria-label': t('pt.resultsOf', { name: test.name }) }, t('pt.results')),
        ' ', remove));
  }));
}

async function deleteTest(summary) {
  try {
    await apiRequest(`/api/v1/perception-tests/${summary.id}`, { method: 'DELETE' });
    state.tests = state.tests.filter((x) => x.id !== summary.id);
    state.details.delete(summary.id);
    ui.testsMessage.classList.replace('account-message', 'account-status');
    showMessage(ui.testsMessage, () => t('pt.deleted', { name: summary.name }));
    renderTests();
  } catch (e) {
    ui.testsMessage.classList.replace('account-status', 'account-message');
    showMessage(ui.testsMessage, () => errorText(e));
  }
}

// ---- the form: kind and items ----

function renderKinds() {
  ui.kinds.replaceChildren(...kKinds.map((kind) => h('label', { className: 'rec-check' },
    h('input', { type: 'radio', name: 'kind', value: kind, checked: kind === state.kind,
                 on: { change: () => { state.kind = kind; renderItems(); renderLibrary(); renderSize(); } } }),
    ' ', kindName(kind))));
}

function itemsOfKind() {
  return state.kind === 'discrimination' ? state.pairs : state.texts;
}

function textInput(value, label, onInput) {
  const input = h('input', { type: 'text', value, autocomplete: 'off', spellcheck: false, className: 'drill-text',
                             'aria-label': label, lang: 'zh-Latn-pinyin', maxLength: 200 });
  input.addEventListener('input', () => onInput(input.value));
  return input;
}

function renderItems() {
  const pairs = state.kind === 'discrimination';
  ui.itemsTitle.textContent = t(pairs ? 'pt.pairs' : 'pt.texts');
  ui.itemsHint.textContent = t(pairs ? 'pt.pairsHint' : 'pt.textsHint');
  ui.addItem.textContent = t(pairs ? 'pt.addPair' : 'pt.addText');
  const items = itemsOfKind();
  ui.addItem.disabled = items.length >= kMaxItems;
  if (!items.length) {
    ui.items.replaceChildren(h('li', { className: 'account-empty drill-empty' }, t(pairs ? 'pt.noPairs' : 'pt.noTexts')));
    return;
  }
  ui.items.replaceChildren(...items.map((item, i) => {
    const n = i + 1;
    const row = h('li', { className: 'drill-item', dataset: { index: String(i) } },
                  h('span', { className: 'drill-n', 'aria-hidden': 'true' }, `${n}.`));
    if (pairs) {
      row.append(textInput(item.a, t('pt.pairA', { n }), (v) => { item.a = v; }),
                 h('span', { className: 'drill-vs' }, t('pt.vs')),
                 textInput(item.b, t('pt.pairB', { n }), (v) => { item.b = v; }));
    } else {
      row.append(textInput(item.text, t('pt.textN', { n }), (v) => { item.text = v; }));
    }
    row.append(h('span', { className: 'drill-item-actions' },
      h('button', { type: 'button', 'aria-label': t('pt.removeN', { n }), on: { click: () => removeItem(i) } }, t('pt.remove'))));
    return row;
  }));
}

function addItems(newItems, { focus = false } = {}) {
  const items = itemsOfKind();
  const room = kMaxItems - items.length;
  if (newItems.length > room) showMessage(ui.testMessage, () => t('pt.fullItems'));
  if (room <= 0) return;
  items.push(...newItems.slice(0, room));
  renderItems();
  renderSize();
  if (focus) ui.items.lastElementChild?.querySelector('input')?.focus();
}

function removeItem(i) {
  itemsOfKind().splice(i, 1);
  renderItems();
  renderSize();
  const rows = ui.items.querySelectorAll('.drill-item');
  (rows[Math.min(i, rows.length - 1)]?.querySelector('input') || ui.addItem).focus();
}

// ---- the library ----

async function loadLibrary() {
  state.library = await loadLibraryFor(ui.libraryMessage, 'pt.libraryFailed');
  renderLibrary();
}

// Discrimination offers the library's pairs; rating its groups of fallible texts and the common words.
function renderLibrary() {
  if (!state.library) return;
  const { groups, pairs, words = [] } = state.library;
  if (state.kind === 'discrimination') {
    const all = pairs.map((p) => ({ a: p.a, b: p.b }));
    ui.libraryGroups.replaceChildren(chipSection('pairs', t('pt.libraryPairs'),
      pairs.map((p) => pairChip(p, t('pt.addPairOf', { a: p.a, b: p.b }), () => addItems([{ a: p.a, b: p.b }]))),
      { label: t('pt.libraryAllPairs'), onClick: () => addItems(all.map((p) => ({ ...p }))) }));
    return;
  }
  const sections = groups.map((g) => {
    const name = groupName(g, getLang());
    return chipSection(g.id, name,
      g.texts.map((text) => textChip(text, t('pt.addTextOf', { text }), () => addItems([{ text }]))),
      { label: t('pt.addAll'), ariaLabel: t('pt.addAllOf', { group: name }), onClick: () => addItems(g.texts.map((text) => ({ text }))) });
  });
  if (words.length) {
    sections.push(chipSection('words', t('pt.libraryWords'), words.map((w) =>
      wordChip(w, t('pt.addTextOf', { text: `${w.hanzi} ${w.text}` }), () => addItems([{ text: w.text }])))));
  }
  ui.libraryGroups.replaceChildren(...sections);
}

// A speaker's name, saying when its targets are estimates, once: the default speaker's name says so itself.
function speakerLabel(sp) {
  const name = sp.name || sp.id;
  if (!sp.estimated || /estimated/i.test(name)) return name;
  return t('pt.speakerEstimated', { name });
}

// ---- the form: conditions, speaker, raters ----

function renderConditions() {
  const boxes = (el, names, chosen, label) => el.replaceChildren(...names.map((name) => h('label', { className: 'rec-check' },
    h('input', { type: 'checkbox', name: el === ui.views ? 'view' : 'model', value: name, checked: chosen.has(name),
                 on: { change: (e) => { if (e.target.checked) chosen.add(name); else chosen.delete(name); renderSize(); } } }),
    ' ', label(name))));
  boxes(ui.views, kViews, state.views, viewName);
  boxes(ui.models, kOfferedModels, state.models, modelName);
}

async function loadSpeakers() {
  try {
    state.speakers = (await apiRequest('/api/v1/speakers')).speakers;
  } catch (e) {
    showMessage(ui.testMessage, () => errorText(e));
    state.speakers = [{ id: 'default', name: 'default', estimated: true }];
  }
  renderSpeakers();
}

function renderSpeakers() {
  const value = ui.speaker.value || 'default';
  ui.speaker.replaceChildren(...state.speakers.map((sp) => new Option(
    speakerLabel(sp), sp.id, false, sp.id === value)));
}

async function loadCandidates() {
  try {
    state.candidates = (await apiRequest('/api/v1/perception-raters')).raters;
  } catch (e) {
    showMessage(ui.testMessage, () => errorText(e));
  }
  renderRaters();
}

// One group of boxes per role, in the server's order (by name) within it; the caller is marked.
function renderRaters() {
  ui.ratersHint.textContent = t('pt.ratersHint');
  if (!state.candidates.length) {
    ui.raters.replaceChildren(h('span', { className: 'account-empty' }, t('pt.noRaters')));
    return;
  }
  const me = state.session.user.id;
  ui.raters.replaceChildren(...kRaterRoles.flatMap((role) => {
    const users = state.candidates.filter((u) => u.role === role);
    if (!users.length) return [];
    const title = `raters-of-${role}`;
    return [h('div', { className: 'pt-rater-group', dataset: { role } },
      h('p', { id: title, className: 'account-hint' }, t(`pt.ratersOf.${role}`)),
      h('div', { className: 'rec-checks', role: 'group', 'aria-labelledby': title }, users.map((u) => h('label', { className: 'rec-check' },
        h('input', { type: 'checkbox', name: 'rater', value: String(u.id), checked: state.chosen.has(u.id), dataset: { name: u.name },
                     on: { change: (e) => { if (e.target.checked) state.chosen.add(u.id); else state.chosen.delete(u.id); } } }),
        ' ', u.id === me ? t('pt.raterYou', { name: u.name }) : u.name))))];
  }));
}

// ---- the form: size and submit ----

function numbers() {
  return { speed: Number(ui.speed.value), repetitions: Number(ui.reps.value) };
}

function trialsPerRater() {
  const { repetitions } = numbers();
  return itemsOfKind().length * state.views.size * state.models.size * (Number.isInteger(repetitions) ? repetitions : 0);
}

function renderSize() {
  const { repetitions } = numbers();
  const trials = trialsPerRater();
  ui.size.textContent = trials > kMaxTrialsPerRater ? t('pt.tooMany', { max: kMaxTrialsPerRater })
    : t('pt.size', { items: itemsOfKind().length, conditions: state.views.size * state.models.size, reps: repetitions || 0, trials });
  ui.size.classList.toggle('pt-too-many', trials > kMaxTrialsPerRater);
}

// The first problem the form can see before anything is sent, as [element to focus, words], or null.
function problem() {
  const name = ui.name.value.trim();
  if (!name) return [ui.name, () => t('pt.needName')];
  const items = itemsOfKind();
  if (!items.length) return [ui.addItem, () => t('pt.needItems')];
  const rows = ui.items.querySelectorAll('.drill-item');
  for (const [i, item] of items.entries()) {
    const inputs = [...rows[i].querySelectorAll('input')];
    const texts = state.kind === 'discrimination' ? [item.a, item.b] : [item.text];
    const empty = texts.findIndex((x) => !x.trim());
    if (empty >= 0) return [inputs[empty], () => t('pt.needText', { n: i + 1 })];
    if (state.kind === 'discrimination' && item.a.trim() === item.b.trim()) return [inputs[1], () => t('pt.samePair', { n: i + 1 })];
  }
  if (!state.views.size) return [ui.views.querySelector('input'), () => t('pt.needViews')];
  if (state.views.size > kMaxViews) return [ui.views.querySelector('input'), () => t('pt.tooManyViews', { max: kMaxViews })];
  if (!state.models.size) return [ui.models.querySelector('input'), () => t('pt.needModels')];
  const { speed, repetitions } = numbers();
  if (!(speed >= kSpeedRange[0] && speed <= kSpeedRange[1])) return [ui.speed, () => t('pt.badSpeed')];
  if (!Number.isInteger(repetitions) || repetitions < kRepetitionRange[0] || repetitions > kRepetitionRange[1])
    return [ui.reps, () => t('pt.badReps')];
  if (trialsPerRater() > kMaxTrialsPerRater) return [ui.reps, () => t('pt.tooMany', { max: kMaxTrialsPerRater })];
  if (!state.chosen.size) return [ui.raters.querySelector('input'), () => t('pt.needRaters')];
  if (state.chosen.size > kMaxRaters) return [ui.raters.querySelector('input'), () => t('pt.fullRaters')];
  return null;
}

async function submit(e) {
  e.preventDefault();
  clearMessage(ui.testStatus);
  const found = problem();
  if (found) {
    showMessage(ui.testMessage, found[1]);
    found[0]?.focus();
    return;
  }
  const { speed, repetitions } = numbers();
  const body = {
    name: ui.name.value.trim(),
    kind: state.kind,
    items: state.kind === 'discrimination'
      ? state.pairs.map((p) => ({ a: p.a.trim(), b: p.b.trim() }))
      : state.texts.map((x) => ({ text: x.text.trim() })),
    // The order configured is the order of the results' conditions: keep the page's order.
    views: kViews.filter((v) => state.views.has(v)),
    models: kOfferedModels.filter((m) => state.models.has(m)),
    speaker: ui.speaker.value || 'default',
    speed,
    repetitions,
    raters: [...state.chosen].sort((x, y) => x - y),
  };
  clearMessage(ui.testMessage);
  ui.submit.disabled = true;
  ui.submit.textContent = t('pt.creating');
  try {
    const { test } = await apiRequest('/api/v1/perception-tests', { method: 'POST', body });
    // The list holds summaries: the new test's, from the test itself.
    const summary = { ...test, item_count: test.items.length, rater_count: test.raters.length,
                      answered: 0, expected: test.raters.length * test.trials_per_rater };
    state.tests = [...state.tests.filter((x) => x.id !== test.id), summary].sort((x, y) => x.id - y.id);
    state.details.set(test.id, test);
    renderTests();
    const name = test.name;
    showMessage(ui.testStatus, () => [t('pt.created', { name }), ' ',
      h('a', { id: 'created-results', href: `/perception-results.html?id=${test.id}` }, t('pt.resultsOf', { name }))]);
    ui.name.value = '';
    if (state.kind === 'discrimination') state.pairs = []; else state.texts = [];
    renderItems();
    renderSize();
    $('created-results').focus();
  } catch (err) {
    showMessage(ui.testMessage, () => errorText(err));
  } finally {
    ui.submit.disabled = false;
    ui.submit.textContent = t('pt.submit');
  }
}

// ---- page ----

async function init() {
  const session = await startStaffPage(ui, { roles: kStaffRoles, current: '/perception.html' });
  if (!session) return;
  state.session = session;
  onLangChange(() => {
    renderTests();
    renderKinds();
    renderItems();
    renderConditions();
    renderSpeakers();
    renderRaters();
    renderLibrary();
    renderSize();
  });
  ui.status.hidden = true;
  if (!session.allowed) {
    ui.forbidden.hidden = false;
    return;
  }
  renderKinds();
  renderItems();
  renderConditions();
  renderSize();
  ui.form.addEventListener('submit', submit);
  ui.addItem.addEventListener('click', () => addItems([state.kind === 'discrimination' ? { a: '', b: '' } : { text: '' }], { focus: true }));
  ui.speed.addEventListener('input', renderSize);
  ui.reps.addEventListener('input', renderSize);
  ui.content.hidden = false;
  await Promise.all([loadTests(), loadLibrary(), loadSpeakers(), loadCandidates()]);
  document.body.dataset.ready = 'true';
}

init();
