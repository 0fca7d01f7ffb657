// One child's page (record.html?child=ID): details (editable) and consent; the error records with a form to
// record an attempt (and its WAV), delete one, play its recording; the child's spoken attempts from its tablet, each
// played and made into an error record (with its recording) in one step; the analysis (heatmap, fallible texts,
// confusable pairs) and the weekly trends; assignments with their progress, a drill proposed from the errors;
// child codes; export as JSON and erasure after typing the pseudonym. Every answer of the server that refuses
// something is shown as it came (its `detail`).

import './ui/header.js';
import './ui/markup.js';
import { t, registerStrings, applyI18n, onLangChange } from './ui/i18n.js';
import { ApiError, apiRequest, describeError, renderSessionBar, requireSession } from './ui/session.js';
import {
  clearMessage, confirmingButton, errorText, h, hearingName, kHearings, kStaffRoles, localDate, localDateTime,
  renderStaffNav, showEmptyRow, showMessage, userName,
} from './ui/staff.js';
import { createAnalysisPanel, markedText, readableNodes, readableText } from './ui/analysis.js';
import { createTrendsPanel } from './ui/trends.js';
import * as strings from './strings/record.js';
import { renderSVG } from 'uqr';

registerStrings(strings);

// The server's limit (docs/records.md, kMaxAudioBytes), checked here first so nobody waits for a refusal.
const kMaxAudioBytes = 1_000_000;
const kWavTypes = new Set(['audio/wav', 'audio/x-wav', 'audio/wave', 'audio/vnd.wave']);
const kDefaultDueDays = 7;
// Records are read a page at a time, newest first (docs/records.md, "Paging"); older pages on request.
const kRecordsPage = 50;

const $ = (id) => document.getElementById(id);
const ui = {
  status: $('page-status'), message: $('page-message'), forbidden: $('forbidden'), content: $('content'),
  sessionBar: $('session-bar'), nav: $('staff-nav'), title: $('page-title'),
  detailsMessage: $('details-message'), detailsView: $('details-view'), detailsForm: $('details-form'),
  editPseudonym: $('edit-pseudonym'), editBirthYear: $('edit-birth-year'), editHearing: $('edit-hearing'),
  editNotes: $('edit-notes'), detailsEdit: $('details-edit'), detailsSave: $('details-save'), detailsCancel: $('details-cancel'),
  recordForm: $('record-form'), target: $('record-target'), produced: $('record-produced'), date: $('record-date'),
  note: $('record-note'), audio: $('record-audio'), audioCheck: $('record-audio-check'),
  recordMessage: $('record-message'), recordStatus: $('record-status'), recordSubmit: $('record-submit'),
  recordsMessage: $('records-message'), recordsBody: document.querySelector('#records-table tbody'),
  recordsMoreRow: $('records-more-row'), recordsShown: $('records-shown'), recordsMore: $('records-more'),
  attemptsMessage: $('attempts-message'), attemptsStatus: $('attempts-status'), attemptsBody: document.querySelector('#attempts-table tbody'),
  analysisMessage: $('analysis-message'), trendsMessage: $('trends-message'),
  assignForm: $('assign-form'), assignDrill: $('assign-drill'), assignDue: $('assign-due'),
  assignMessage: $('assign-message'), assignmentsBody: document.querySelector('#assignments-table tbody'),
  propose: $('propose'), newDrill: $('new-drill'),
  codesMessage: $('codes-message'), codesStatus: $('codes-status'), issue: $('issue-code'), revoke: $('revoke-codes'),
  codePanel: $('code-panel'), codeValue: $('code-value'), codeQr: $('code-qr'), codeLink: $('code-link'), codeExpires: $('code-expires'), codeDone: $('code-done'),
  exportButton: $('export'), exportMessage: $('export-message'), reportLink: $('report-link'),
  eraseForm: $('erase-form'), eraseLabel: $('erase-label'), eraseConfirm: $('erase-confirm'),
  eraseMessage: $('erase-message'), eraseSubmit: $('erase-submit'),
  openRoom: $('open-room'), openRooms: $('open-rooms'), roomMessage: $('room-message'),
};

const query = new URLSearchParams(location.search);
const childId = /^\d+$/.test(query.get('child') || '') ? Number(query.get('child')) : null;
const base = `/api/v1/children/${childId}`;
const state = {
  session: null, child: null, records: [], recordsNext: null, attempts: [], assignments: [], drills: [], names: null,
  // Records that attempts were made into, read one by one (GET .../records/{id}) when no loaded page holds them: id →
  // the record, null while it is being read, false when it could not be.
  madeRecords: new Map(),
  code: null, analysis: null, trends: null, rooms: [],
};

// ---- details ----

function renderDetails() {
  const c = state.child;
  if (!c) return;
  ui.title.textContent = t('record.titleOf', { name: c.pseudonym });
  document.title = `fayin · ${c.pseudonym}`;
  $('view-pseudonym').textContent = c.pseudonym;
  $('view-birth-year').textContent = String(c.birth_year);
  $('view-hearing').textContent = hearingName(c.hearing);
  $('view-notes').textContent = c.notes || t('staff.none');
  $('view-teachers').textContent = c.teacher_ids?.length
    ? c.teacher_ids.map((id) => userName(id, state.session, state.names)).join(', ') : t('staff.none');
  $('view-login').textContent = c.login_name;
  $('view-consent').textContent = t('record.consentText', {
    by: t(`consent.${c.consent.given_by}`), date: c.consent.date,
    who: userName(c.consent.recorded_by, state.session, state.names), at: localDateTime(c.consent.recorded_s),
  });
  ui.eraseLabel.textContent = t('record.eraseLabel', { name: c.pseudonym });
  updateErase();
}

function fillHearing(select, value) {
  select.replaceChildren(...kHearings.map((x) => new Option(hearingName(x), x, false, x === value)));
}

function editDetails() {
  const c = state.child;
  ui.editPseudonym.value = c.pseudonym;
  ui.editBirthYear.value = String(c.birth_year);
  fillHearing(ui.editHearing, c.hearing);
  ui.editNotes.value = c.notes;
  ui.detailsView.hidden = true;
  ui.detailsForm.hidden = false;
  ui.editPseudonym.focus();
}

function closeDetails() {
  ui.detailsForm.hidden = true;
  ui.detailsView.hidden = false;
  ui.detailsEdit.focus();
}

async function saveDetails(e) {
  e.preventDefault();
  const c = state.child;
  const patch = {};
  const pseudonym = ui.editPseudonym.value.trim();
  if (pseudonym !== c.pseudonym) patch.pseudonym = pseudonym;
  if (Number(ui.editBirthYear.value) !== c.birth_year) patch.birth_year = Number(ui.editBirthYear.value);
  if (ui.editHearing.value !== c.hearing) patch.hearing = ui.editHearing.value;
  if (ui.editNotes.value !== c.notes) patch.notes = ui.editNotes.value;
  if (!Object.keys(patch).length) return closeDetails();
  ui.detailsSave.disabled = true;
  try {
    const { child } = await apiRequest(base, { method: 'PATCH', body: patch });
    state.child = child;
    clearMessage(ui.detailsMessage);
    renderDetails();
    closeDetails();
  } catch (err) {
    showMessage(ui.detailsMessage, () => errorText(err));
  } finally {
    ui.detailsSave.disabled = false;
  }
}

// Administrators may list the users: teachers and who recorded the consent are then shown by name.
async function loadNames() {
  try {
    const { users } = await apiRequest('/api/v1/users');
    state.names = new Map(users.map((u) => [u.id, u.name]));
  } catch {
    // Without the list the ids are shown ("user 7").
  }
}

// ---- error records ----

// The newest page; state.recordsNext is the cursor of the older ones (null when there are none).
async function loadRecords() {
  try {
    const page = await apiRequest(`${base}/records?limit=${kRecordsPage}`);
    state.records = page.records;
    state.recordsNext = page.more ? page.next : null;
    clearMessage(ui.recordsMessage);
  } catch (e) {
    showMessage(ui.recordsMessage, () => errorText(e));
  }
  renderRecords();
}

async function loadOlderRecords() {
  if (!state.recordsNext) return;
  ui.recordsMore.disabled = true;
  try {
    const page = await apiRequest(`${base}/records?limit=${kRecordsPage}&before=${encodeURIComponent(state.recordsNext)}`);
    // A record made since with an old date may be on this page and already shown.
    const shown = new Set(state.records.map((r) => r.id));
    state.records.push(...page.records.filter((r) => !shown.has(r.id)));
    state.recordsNext = page.more ? page.next : null;
    clearMessage(ui.recordsMessage);
  } catch (e) {
    showMessage(ui.recordsMessage, () => errorText(e));
  } finally {
    ui.recordsMore.disabled = false;
  }
  renderRecords();
  renderAttempts();  // an attempt may name a record only now shown
}

function renderRecords() {
  ui.recordsMoreRow.hidden = !state.recordsNext;
  ui.recordsShown.textContent = t('record.recordsShown', { n: state.records.length });
  if (!state.records.length) {
    showEmptyRow(ui.recordsBody, t('record.noRecords'));
    return;
  }
  // Newest first, as the server pages them: the one just recorded is at the top, next to the form.
  const records = [...state.records].sort((a, b) => (b.date.localeCompare(a.date)) || b.id - a.id);
  ui.recordsBody.replaceChildren(...records.map(recordRow));
}

function recordRow(r) {
  const kinds = r.kinds.length ? r.kinds.map((k) => t(`kind.${k}`)).join(', ') : t('record.correct');
  const audioCell = h('td', { className: 'rec-audio-cell' });
  if (r.has_audio) {
    const play = h('button', { type: 'button', className: 'rec-play',
                               'aria-label': t('record.playLabel', { date: r.date, target: readableText(r.target, r.target_hanzi) }) },
                   t('record.play'));
    play.addEventListener('click', () => playAudio(r, audioCell));
    audioCell.append(play, h('span', { className: 'account-hint' }, ' ', t('record.bytes', { n: r.audio_bytes })));
  } else {
    audioCell.append(t('record.noAudio'));
  }
  const remove = h('button', { type: 'button', className: 'rec-delete' });
  confirmingButton(remove, { key: 'record.delete', armedKey: 'record.deleteArmed', action: () => deleteRecord(r) });
  return h('tr', { dataset: { recordId: String(r.id), kinds: r.kinds.join(' ') }, className: r.kinds.length ? '' : 'is-correct' },
    h('td', { className: 'account-time' }, r.date),
    h('td', { title: r.target }, ...readableNodes(r.target, r.target_hanzi)),
    h('td', { title: r.produced }, ...readableNodes(r.produced, r.produced_hanzi)),
    h('td', { className: 'rec-kinds' }, kinds), h('td', { className: 'rec-notes' }, r.note), audioCell, h('td', {}, remove));
}

// ---- spoken attempts ----

async function loadAttempts() {
  try {
    state.attempts = (await apiRequest(`${base}/attempts`)).attempts;
    clearMessage(ui.attemptsMessage);
  } catch (e) {
    showMessage(ui.attemptsMessage, () => errorText(e));
  }
  renderAttempts();
}

function renderAttempts() {
  if (!state.attempts.length) {
    showEmptyRow(ui.attemptsBody, t('record.noAttempts'));
    return;
  }
  ui.attemptsBody.replaceChildren(...state.attempts.map(attemptRow));
}

// One attempt: when, what the child was to say, its length, a Play button (an <audio> with controls once pressed), and
// what was heard (filled with the target, so a correct attempt is one press) with the button that makes the record.
function attemptRow(a) {
  const when = localDateTime(a.created_s);
  const target = readableText(a.text, a.hanzi);
  const audioCell = h('td', { className: 'rec-audio-cell' });
  const play = h('button', { type: 'button', className: 'rec-play', 'aria-label': t('record.playAttemptLabel', { when, target }) }, t('record.play'));
  play.addEventListener('click', () => playInRow(`${base}/attempts/${a.id}/audio`, audioCell, t('record.playAttemptLabel', { when, target })));
  audioCell.append(play);
  const heardCell = h('td', {});
  const action = h('td', {});
  if (a.record_id) {
    heardCell.append(...heardNodes(a.record_id));
    action.append(h('span', { className: 'rec-attempt-done' }, t('record.recordMade')));
  } else {
    // What was heard starts as the target as it was typed (its Hanzi, when it had them), so a correct attempt is one
    // press and its record keeps the characters.
    const heard = h('input', { type: 'text', className: 'rec-heard', value: a.hanzi || markedText(a.text), autocomplete: 'off', lang: 'zh',
                               'aria-label': t('record.heardLabel', { when, target }) });
    heard.spellcheck = false;
    const make = h('button', { type: 'button', className: 'account-primary rec-make-record' }, t('record.makeRecord'));
    make.addEventListener('click', () => recordAttempt(a, heard, make));
    heard.addEventListener('keydown', (e) => {
      if (e.key === 'Enter') make.click();
    });
    heardCell.append(heard);
    action.append(make);
  }
  const remove = h('button', { type: 'button', className: 'rec-delete rec-delete-attempt' });
  confirmingButton(remove, { key: 'record.delete', armedKey: 'record.deleteArmed', action: () => deleteAttempt(a) });
  action.append(' ', remove);
  return h('tr', { dataset: { attemptId: String(a.id) } },
    h('td', { className: 'account-time' }, when),
    h('td', { title: a.text }, ...readableNodes(a.text, a.hanzi)),
    h('td', {}, t('record.attemptSeconds', { s: (a.duration_ms / 1000).toFixed(1) })),
    audioCell, heardCell, action);
}

// What was heard in the record made of an attempt: from the records shown, else read by its id (the list is paged,
// and the record of an old attempt may be on a page not loaded yet), the row drawn again when it comes.
function heardNodes(recordId) {
  const made = state.records.find((r) => r.id === recordId) ?? state.madeRecords.get(recordId);
  if (made === false) return ['–'];
  if (made) return [h('span', { className: 'rec-heard-made', title: `${made.date} · ${made.produced}` }, ...readableNodes(made.produced, made.produced_hanzi))];
  if (!state.madeRecords.has(recordId)) loadMadeRecord(recordId);
  return [h('span', { className: 'account-hint rec-heard-loading' }, t('record.heardLoading'))];
}

async function loadMadeRecord(recordId) {
  state.madeRecords.set(recordId, null);
  try {
    state.madeRecords.set(recordId, (await apiRequest(`${base}/records/${recordId}`)).record);
  } catch (e) {
    state.madeRecords.set(recordId, false);
    // Gone since the attempts were read (deleted elsewhere): nothing to say; anything else is said.
    if (!(e instanceof ApiError && e.status === 404)) showMessage(ui.attemptsMessage, () => errorText(e));
  }
  renderAttempts();
}

// DELETE .../attempts/{id}: the attempt and its recording go; an error record made of it stays, with its own copy.
async function deleteAttempt(a) {
  try {
    await apiRequest(`${base}/attempts/${a.id}`, { method: 'DELETE' });
    state.attempts = state.attempts.filter((x) => x.id !== a.id);
    clearMessage(ui.attemptsMessage);
    clearMessage(ui.attemptsStatus);
    renderAttempts();
  } catch (e) {
    showMessage(ui.attemptsMessage, () => errorText(e));
  }
}

// POST .../attempts/{id}/record: the error record of the attempt with its recording, in one step.
async function recordAttempt(a, input, button) {
  const produced = input.value.trim();
  if (!produced) {
    showMessage(ui.attemptsMessage, () => t('record.missing'));
    input.focus();
    return;
  }
  button.disabled = true;
  clearMessage(ui.attemptsStatus);
  let made;
  try {
    made = await apiRequest(`${base}/attempts/${a.id}/record`, { method: 'POST', body: { produced } });
  } catch (e) {
    button.disabled = false;
    showMessage(ui.attemptsMessage, () => errorText(e));
    input.focus();
    return;
  }
  clearMessage(ui.attemptsMessage);
  state.attempts = state.attempts.map((x) => (x.id === a.id ? made.attempt : x));
  state.records.push(made.record);
  const r = made.record;
  showMessage(ui.attemptsStatus, () => (r.kinds.length
    ? t('record.attemptSaved', { target: readableText(r.target, r.target_hanzi), produced: readableText(r.produced, r.produced_hanzi) })
    : t('record.attemptSavedCorrect', { target: readableText(r.target, r.target_hanzi) })));
  renderAttempts();
  renderRecords();
  await loadAnalysis();
}

// The recording plays in an <audio> with controls in the row (the browser sends the session cookie with it).
function playAudio(r, cell) {
  playInRow(`${base}/records/${r.id}/audio`, cell, t('record.playLabel', { date: r.date, target: readableText(r.target, r.target_hanzi) }));
}

function playInRow(src, cell, label) {
  let audio = cell.querySelector('audio');
  if (!audio) {
    audio = h('audio', { controls: true, preload: 'auto', src, 'aria-label': label });
    cell.replaceChildren(audio);
  }
  audio.play().catch(() => {
    // Autoplay refused or the file could not be decoded: the controls stay for the user to press.
  });
  audio.focus();
}

async function deleteRecord(r) {
  try {
    await apiRequest(`${base}/records/${r.id}`, { method: 'DELETE' });
    state.records = state.records.filter((x) => x.id !== r.id);
    state.madeRecords.delete(r.id);
    // The server frees an attempt made into it (record_id null): it may be made into a record again.
    state.attempts = state.attempts.map((a) => (a.record_id === r.id ? { ...a, record_id: null } : a));
    clearMessage(ui.recordsMessage);
    renderRecords();
    renderAttempts();
    ui.target.focus();
    loadAnalysis();
  } catch (e) {
    showMessage(ui.recordsMessage, () => errorText(e));
  }
}

// The chosen file's problem as a render function, or null when it looks like a WAV the server will take.
async function checkAudioFile(file) {
  if (!file) return null;
  const vars = { name: file.name, bytes: file.size.toLocaleString('en') };
  if (!/\.wav$/i.test(file.name) && !kWavTypes.has(file.type)) return () => t('record.audioType', vars);
  if (file.size === 0) return () => t('record.audioEmpty', vars);
  if (file.size > kMaxAudioBytes) return () => t('record.audioTooBig', vars);
  const head = new Uint8Array(await file.slice(0, 12).arrayBuffer());
  const ascii = (from, to) => String.fromCharCode(...head.slice(from, to));
  if (ascii(0, 4) !== 'RIFF' || ascii(8, 12) !== 'WAVE') return () => t('record.audioHeader', vars);
  return null;
}

async function onAudioChosen() {
  const file = ui.audio.files[0];
  const problem = await checkAudioFile(file);
  ui.audio.setAttribute('aria-invalid', String(Boolean(problem)));
  if (problem) {
    clearMessage(ui.recordStatus);
    showMessage(ui.recordMessage, problem);
    ui.audioCheck.textContent = '';
    return;
  }
  clearMessage(ui.recordMessage);
  ui.audioCheck.textContent = file ? t('record.audioOk', { name: file.name, bytes: file.size.toLocaleString('en') }) : '';
}

// PUT the WAV as the body (not JSON): resolves with the record, rejects with the server's ApiError.
async function putAudio(recordId, file) {
  const response = await fetch(`${base}/records/${recordId}/audio`, {
    method: 'PUT', credentials: 'same-origin', cache: 'no-store', body: file,
    headers: { 'Content-Type': 'audio/wav', Accept: 'application/json' },
  });
  const data = await response.json().catch(() => null);
  if (!response.ok) throw new ApiError(response.status, data?.error, data?.detail);
  return data.record;
}

async function submitRecord(e) {
  e.preventDefault();
  const target = ui.target.value.trim();
  const produced = ui.produced.value.trim();
  if (!target || !produced) {
    showMessage(ui.recordMessage, () => t('record.missing'));
    (target ? ui.produced : ui.target).focus();
    return;
  }
  const file = ui.audio.files[0];
  const problem = await checkAudioFile(file);
  if (problem) {
    showMessage(ui.recordMessage, problem);
    ui.audio.focus();
    return;
  }
  clearMessage(ui.recordMessage);
  clearMessage(ui.recordStatus);
  ui.recordSubmit.disabled = true;
  let record;
  try {
    const body = { target, produced, note: ui.note.value.trim() };
    if (ui.date.value) body.date = ui.date.value;
    record = (await apiRequest(`${base}/records`, { method: 'POST', body })).record;
  } catch (err) {
    showMessage(ui.recordMessage, () => errorText(err));
    ui.recordSubmit.disabled = false;
    ui.target.focus();
    return;
  }
  state.records.push(record);
  if (file) {
    showMessage(ui.recordStatus, () => t('record.uploading'));
    try {
      record = await putAudio(record.id, file);
      state.records = state.records.map((x) => (x.id === record.id ? record : x));
    } catch (err) {
      clearMessage(ui.recordStatus);
      showMessage(ui.recordMessage, () => [t('record.savedAudioFailed'), ' ', h('span', { lang: 'en' }, errorText(err))]);
    }
  }
  const saved = record;
  showMessage(ui.recordStatus, () => (saved.kinds.length
    ? t('record.saved', { target: readableText(saved.target, saved.target_hanzi), produced: readableText(saved.produced, saved.produced_hanzi) })
    : t('record.savedCorrect', { target: readableText(saved.target, saved.target_hanzi) })));
  ui.target.value = '';
  ui.produced.value = '';
  ui.note.value = '';
  ui.audio.value = '';
  ui.audioCheck.textContent = '';
  ui.recordSubmit.disabled = false;
  renderRecords();
  ui.target.focus();
  await loadAnalysis();
}

// ---- analysis and trends ----

async function loadAnalysis() {
  state.analysis ??= createAnalysisPanel($('child-analysis'));
  state.trends ??= createTrendsPanel($('child-trends'));
  const [analysis, progress] = await Promise.allSettled([apiRequest(`${base}/analysis`), apiRequest(`${base}/progress`)]);
  if (analysis.status === 'fulfilled') {
    state.analysis.update(analysis.value);
    clearMessage(ui.analysisMessage);
  } else {
    showMessage(ui.analysisMessage, () => errorText(analysis.reason));
  }
  if (progress.status === 'fulfilled') {
    state.trends.update(progress.value);
    state.assignments = progress.value.assignments;
    renderAssignments();
    clearMessage(ui.trendsMessage);
  } else {
    showMessage(ui.trendsMessage, () => errorText(progress.reason));
  }
}

// ---- assignments ----

async function loadDrills() {
  try {
    state.drills = (await apiRequest('/api/v1/drills')).drills;
  } catch (e) {
    showMessage(ui.assignMessage, () => errorText(e));
  }
  renderDrillChoices();
}

function renderDrillChoices() {
  const wanted = ui.assignDrill.value || query.get('drill') || '';
  if (!state.drills.length) {
    ui.assignDrill.replaceChildren(new Option(t('record.noDrills'), ''));
    return;
  }
  ui.assignDrill.replaceChildren(...[...state.drills].reverse().map((d) =>
    new Option(`${d.name} (${d.items.length})`, String(d.id), false, String(d.id) === wanted)));
}

// keepMessage: the confirmation of an assignment just made stays (the list reloading used to clear it at once).
async function loadAssignments({ keepMessage = false } = {}) {
  try {
    state.assignments = (await apiRequest(`${base}/assignments`)).assignments;
    if (!keepMessage) clearMessage(ui.assignMessage);
  } catch (e) {
    ui.assignMessage.classList.replace('account-status', 'account-message');
    showMessage(ui.assignMessage, () => errorText(e));
  }
  renderAssignments();
}

function renderAssignments() {
  if (!state.assignments.length) {
    showEmptyRow(ui.assignmentsBody, t('record.noAssignments'));
    return;
  }
  const today = localDate();
  ui.assignmentsBody.replaceChildren(...state.assignments.map((a) => {
    const remove = h('button', { type: 'button', className: 'rec-delete' });
    confirmingButton(remove, { key: 'record.delete', armedKey: 'record.deleteArmed', action: () => deleteAssignment(a) });
    const done = a.completed_s
      ? h('span', { className: 'rec-done' }, '✓ ', localDateTime(a.completed_s))
      : h('span', { className: a.due_date < today ? 'rec-overdue' : 'account-empty' },
          t(a.due_date < today ? 'record.overdue' : 'record.open'));
    return h('tr', { dataset: { assignmentId: String(a.id), completed: String(Boolean(a.completed_s)) } },
      h('td', { className: 'account-name' },
        h('a', { href: `/drills.html?drill=${a.drill_id}` }, a.drill_name)),
      h('td', { className: 'account-time' }, a.due_date),
      h('td', { dataset: { plays: String(a.plays) } }, String(a.plays)),
      h('td', { dataset: { itemsPlayed: String(a.items_played) } },
        h('progress', { max: a.item_count, value: a.items_played, 'aria-hidden': 'true' }), ' ',
        `${a.items_played} / ${a.item_count}`),
      h('td', {}, done), h('td', {}, remove));
  }));
}

async function assign(e) {
  e.preventDefault();
  const drillId = Number(ui.assignDrill.value);
  if (!drillId || !ui.assignDue.value) {
    showMessage(ui.assignMessage, () => t('record.needDrill'));
    (drillId ? ui.assignDue : ui.assignDrill).focus();
    return;
  }
  try {
    const { assignment } = await apiRequest(`${base}/assignments`, {
      method: 'POST', body: { drill_id: drillId, due_date: ui.assignDue.value },
    });
    showMessage(ui.assignMessage, () => t('record.assigned', { drill: assignment.drill_name, date: assignment.due_date }));
    ui.assignMessage.classList.replace('account-message', 'account-status');
    await loadAssignments({ keepMessage: true });
  } catch (err) {
    ui.assignMessage.classList.replace('account-status', 'account-message');
    showMessage(ui.assignMessage, () => errorText(err));
  }
}

async function deleteAssignment(a) {
  try {
    await apiRequest(`${base}/assignments/${a.id}`, { method: 'DELETE' });
    clearMessage(ui.assignMessage);
    await loadAssignments();
    ui.assignDrill.focus();
  } catch (e) {
    ui.assignMessage.classList.replace('account-status', 'account-message');
    showMessage(ui.assignMessage, () => errorText(e));
  }
}

// ---- child codes ----

// "K7QMX2PD" → "K7QM-X2PD": two groups of four for reading aloud.
function groupedCode(code) {
  const plain = String(code).replace(/[^0-9A-Za-z]/g, '').toUpperCase();
  return plain.length === 8 ? `${plain.slice(0, 4)}-${plain.slice(4)}` : plain;
}

async function issueCode() {
  ui.issue.disabled = true;
  try {
    const { code, expires_s } = await apiRequest(`${base}/codes`, { method: 'POST' });
    // expires_s: a Unix time, or (should a server send it so) a lifetime in seconds.
    const expires = expires_s > 1e9 ? expires_s : Math.round(Date.now() / 1000) + expires_s;
    state.code = { code: groupedCode(code), expires };
    renderCode();
    clearMessage(ui.codesMessage);
    clearMessage(ui.codesStatus);
    ui.codePanel.hidden = false;
    ui.codePanel.focus();
  } catch (e) {
    showMessage(ui.codesMessage, () => errorText(e));
  } finally {
    ui.issue.disabled = false;
  }
}

function renderCode() {
  if (!state.code) return;
  const [first, second] = state.code.code.split('-');
  ui.codeValue.replaceChildren(h('span', {}, first), second ? h('span', { className: 'rec-code-dash' }, '-') : null,
                               second ? h('span', {}, second) : null);
  ui.codeValue.setAttribute('aria-label', [...state.code.code.replace('-', '')].join(' '));
  ui.codeExpires.textContent = t('record.codeExpires', { at: localDateTime(state.code.expires) });
  // The link's code is in the fragment, which the browser never sends to a server (child.js codeFromLink).
  const link = `${location.origin}/child.html#code=${state.code.code}`;
  ui.codeLink.href = link;
  ui.codeLink.textContent = link;
  const svg = new DOMParser().parseFromString(renderSVG(link, { border: 2 }), 'image/svg+xml').documentElement;
  ui.codeQr.replaceChildren(document.importNode(svg, true));
}

// The page keeps no copy once the teacher is done.
function hideCode() {
  state.code = null;
  ui.codeValue.replaceChildren();
  ui.codeQr.replaceChildren();
  ui.codeLink.removeAttribute('href');
  ui.codeLink.textContent = '';
  ui.codePanel.hidden = true;
  ui.issue.focus();
}

async function revokeCodes() {
  try {
    const { revoked } = await apiRequest(`${base}/codes`, { method: 'DELETE' });
    if (state.code) hideCode();
    clearMessage(ui.codesMessage);
    showMessage(ui.codesStatus, () => t('record.revoked', { n: revoked }));
  } catch (e) {
    showMessage(ui.codesMessage, () => errorText(e));
  }
}

// ---- export and erase ----

async function exportData() {
  ui.exportButton.disabled = true;
  try {
    const data = await apiRequest(`${base}/export`);
    const file = `fayin-child-${childId}-${localDate()}.json`;
    const url = URL.createObjectURL(new Blob([JSON.stringify(data, null, 2)], { type: 'application/json' }));
    const a = h('a', { href: url, download: file, hidden: true });
    document.body.append(a);
    a.click();
    a.remove();
    setTimeout(() => URL.revokeObjectURL(url), 60000);
    ui.exportMessage.classList.replace('account-message', 'account-status');
    showMessage(ui.exportMessage, () => t('record.exported', { file }));
  } catch (e) {
    ui.exportMessage.classList.replace('account-status', 'account-message');
    showMessage(ui.exportMessage, () => errorText(e));
  } finally {
    ui.exportButton.disabled = false;
  }
}

function updateErase() {
  ui.eraseSubmit.disabled = !state.child || ui.eraseConfirm.value.trim() !== state.child.pseudonym;
}

async function erase(e) {
  e.preventDefault();
  updateErase();
  if (ui.eraseSubmit.disabled) return;
  ui.eraseSubmit.disabled = true;
  try {
    // apiRequest reads the 204 to its end, so leaving the page at once does not cut the request short.
    await apiRequest(base, { method: 'DELETE' });
    location.assign('/teacher.html');
  } catch (err) {
    showMessage(ui.eraseMessage, () => errorText(err));
    updateErase();
  }
}

// ---- live room ----

// POST /api/v1/rooms, then the room's page, where the teacher makes the invite links.
async function openRoom() {
  ui.openRoom.disabled = true;
  try {
    const { room } = await apiRequest('/api/v1/rooms', { method: 'POST', body: { child: childId } });
    location.assign(`/room.html?room=${encodeURIComponent(room.id)}`);
  } catch (e) {
    showMessage(ui.roomMessage, () => errorText(e));
    ui.openRoom.disabled = false;
  }
}

// This child's rooms that are still open, to go back into one instead of opening another.
async function loadRooms() {
  try {
    const { rooms } = await apiRequest('/api/v1/rooms');
    state.rooms = rooms.filter((r) => r.child?.id === childId);
  } catch {
    state.rooms = []; // the button still opens a new room
  }
  renderRooms();
}

function renderRooms() {
  ui.openRooms.replaceChildren(...(state.rooms || []).map((r) =>
    h('a', { className: 'account-button', href: `/room.html?room=${encodeURIComponent(r.id)}`, dataset: { roomId: String(r.id) } },
      t('record.enterRoom', { at: localDateTime(r.opened_s) }))));
}

// ---- page ----

function showFatal(render) {
  ui.status.hidden = true;
  ui.content.hidden = true;
  showMessage(ui.message, render);
}

function wire() {
  ui.detailsEdit.addEventListener('click', editDetails);
  ui.detailsCancel.addEventListener('click', closeDetails);
  ui.detailsForm.addEventListener('submit', saveDetails);
  ui.recordForm.addEventListener('submit', submitRecord);
  ui.audio.addEventListener('change', onAudioChosen);
  ui.recordsMore.addEventListener('click', loadOlderRecords);
  ui.assignForm.addEventListener('submit', assign);
  ui.issue.addEventListener('click', issueCode);
  ui.codeDone.addEventListener('click', hideCode);
  confirmingButton(ui.revoke, { key: 'record.revoke', armedKey: 'record.revokeArmed', action: revokeCodes });
  ui.exportButton.addEventListener('click', exportData);
  ui.openRoom.addEventListener('click', openRoom);
  ui.eraseConfirm.addEventListener('input', updateErase);
  ui.eraseForm.addEventListener('submit', erase);
  ui.propose.href = `/drills.html?proposed=${childId}`;
  ui.reportLink.href = `${base}/report.html`;  // server-made HTML, printable on its own (docs/records.md)
  ui.newDrill.href = `/drills.html?child=${childId}`;
  ui.date.value = localDate();
  ui.date.max = localDate();
  ui.assignDue.value = localDate(kDefaultDueDays);
  ui.assignDue.min = localDate();
}

async function init() {
  applyI18n(document);
  let session;
  try {
    session = await requireSession({ roles: kStaffRoles });
  } catch (e) {
    return showFatal(() => describeError(e));
  }
  if (!session) return;
  state.session = session;
  renderSessionBar(ui.sessionBar, session);
  renderStaffNav(ui.nav, session, '/record.html');
  onLangChange(() => {
    renderDetails();
    renderRecords();
    renderAttempts();
    renderAssignments();
    renderDrillChoices();
    renderCode();
    renderRooms();
  });
  if (!session.allowed) {
    ui.status.hidden = true;
    ui.forbidden.hidden = false;
    return;
  }
  if (childId === null) return showFatal(() => t('record.noChild'));
  try {
    state.child = (await apiRequest(base)).child;
  } catch (e) {
    if (e instanceof ApiError && e.status === 404) return showFatal(() => [t('record.notFound'), ' ', h('a', { href: '/teacher.html' }, t('staff.children'))]);
    return showFatal(() => errorText(e));
  }
  wire();
  if (session.user.role === 'admin') await loadNames();
  renderDetails();
  ui.status.hidden = true;
  ui.content.hidden = false;
  await Promise.all([loadRecords().then(loadAttempts), loadDrills(), loadAnalysis(), loadRooms()]);  // attempts name their records
  document.body.dataset.ready = 'true';
  if (location.hash) document.querySelector(location.hash)?.scrollIntoView();
}

init();
