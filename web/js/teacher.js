// The teacher's page (teacher.html): the caller's children (an administrator sees all) with each one's open
// assignments and the date of its last error record, a form to add a child (consent required), and the
// analysis of the whole group. Not signed in: to sign-in and back; a rater or a child is told the page is not
// for them.

import './ui/header.js';
import './ui/markup.js';
import { registerStrings, t, onLangChange } from './ui/i18n.js';
import { apiRequest, describeError } from './ui/session.js';
import { clearMessage, errorText, h, hearingName, kHearings, kStaffRoles, localDate, showEmptyRow, showMessage, startStaffPage } from './ui/staff.js';
import { createAnalysisPanel } from './ui/analysis.js';
import * as strings from './strings/teacher.js';

registerStrings(strings);

// Per-child summaries are two requests each; a few at a time keep a big class from flooding the server.
const kSummaryConcurrency = 4;

const $ = (id) => document.getElementById(id);
const ui = {
  status: $('page-status'), message: $('page-message'), forbidden: $('forbidden'), content: $('content'),
  sessionBar: $('session-bar'), nav: $('staff-nav'),
  childrenTitle: $('children-title'), childrenBody: document.querySelector('#children-table tbody'),
  childrenStatus: $('children-status'), childrenMessage: $('children-message'),
  form: $('add-child-form'), pseudonym: $('child-pseudonym'), birthYear: $('child-birth-year'),
  hearing: $('child-hearing'), notes: $('child-notes'), givenBy: $('consent-given-by'), consentDate: $('consent-date'),
  teachers: $('child-teachers'), teachersList: $('child-teachers-list'),
  addMessage: $('add-child-message'), addSubmit: $('add-child-submit'),
  groupTitle: $('group-title'), groupMessage: $('group-message'), group: $('group-analysis'),
};

const state = { session: null, children: [], summaries: new Map(), teacherUsers: [], analysis: null };

// ---- children ----

async function loadChildren() {
  try {
    const { children } = await apiRequest('/api/v1/children');
    state.children = children;
    clearMessage(ui.childrenMessage);
  } catch (e) {
    showMessage(ui.childrenMessage, () => errorText(e));
    return;
  }
  renderChildren();
  await loadSummaries();
}

// Open assignments and the last record's date of every child, a few children at a time.
async function loadSummaries() {
  const table = ui.childrenBody.closest('table');
  table.dataset.summaries = 'loading';
  const queue = [...state.children];
  const worker = async () => {
    for (let child = queue.shift(); child; child = queue.shift()) {
      try {
        const [{ assignments }, { records }] = await Promise.all([
          apiRequest(`/api/v1/children/${child.id}/assignments`),
          apiRequest(`/api/v1/children/${child.id}/records?limit=1`),  // newest first: the last record's date
        ]);
        state.summaries.set(child.id, {
          open: assignments.filter((a) => !a.completed_s).length,
          last: records[0]?.date ?? '',
        });
      } catch (e) {
        state.summaries.set(child.id, { error: describeError(e) });
      }
      renderChildren();
    }
  };
  await Promise.all(Array.from({ length: kSummaryConcurrency }, worker));
  table.dataset.summaries = 'loaded';
}

function renderChildren() {
  ui.childrenTitle.textContent = t(state.session.user.role === 'admin' ? 'teacher.allChildren' : 'teacher.children');
  if (!state.children.length) {
    showEmptyRow(ui.childrenBody, t('teacher.noChildren'));
    return;
  }
  ui.childrenBody.replaceChildren(...state.children.map((child) => {
    const summary = state.summaries.get(child.id);
    const pending = () => h('span', { className: 'account-empty' }, '…');
    const open = !summary ? pending() : summary.error ? summary.error : String(summary.open);
    const last = !summary ? pending() : summary.error ? '–' : summary.last || t('teacher.noRecord');
    return h('tr', { dataset: { childId: String(child.id) } },
      h('td', { className: 'account-name' },
        h('a', { href: `/record.html?child=${child.id}`, 'aria-label': t('teacher.open', { name: child.pseudonym }) },
          child.pseudonym),
        child.disabled ? h('span', { className: 'account-hint' }, ' ', t('teacher.disabled')) : null),
      h('td', {}, String(child.birth_year)), h('td', {}, hearingName(child.hearing)),
      h('td', { dataset: { open: summary && !summary.error ? String(summary.open) : '' } }, open),
      h('td', { className: 'account-time' }, last));
  }));
}

// ---- add a child ----

function fillHearing() {
  const value = ui.hearing.value || 'none';
  ui.hearing.replaceChildren(...kHearings.map((x) => new Option(hearingName(x), x, false, x === value)));
}

async function loadTeacherUsers() {
  if (state.session.user.role !== 'admin') return;
  try {
    const { users } = await apiRequest('/api/v1/users');
    state.teacherUsers = users.filter((u) => u.role === 'teacher' && !u.disabled);
  } catch (e) {
    showMessage(ui.addMessage, () => errorText(e));
    return;
  }
  ui.teachersList.replaceChildren(...state.teacherUsers.map((u) => h('label', { className: 'rec-check' },
    h('input', { type: 'checkbox', value: String(u.id), name: 'teacher' }), ' ', u.name)));
  ui.teachers.hidden = !state.teacherUsers.length;
}

async function addChild(e) {
  e.preventDefault();
  const missing = [];
  const pseudonym = ui.pseudonym.value.trim();
  if (!pseudonym) missing.push([ui.pseudonym, 'teacher.pseudonym']);
  if (!ui.birthYear.value) missing.push([ui.birthYear, 'teacher.birthYear']);
  if (!ui.givenBy.value) missing.push([ui.givenBy, 'teacher.consentBy']);
  if (!ui.consentDate.value) missing.push([ui.consentDate, 'teacher.consentDate']);
  for (const el of [ui.pseudonym, ui.birthYear, ui.givenBy, ui.consentDate])
    el.setAttribute('aria-invalid', String(missing.some(([m]) => m === el)));
  if (missing.length) {
    showMessage(ui.addMessage, () => t('teacher.missing', { fields: missing.map(([, key]) => t(key)).join(', ') }));
    missing[0][0].focus();
    return;
  }
  const body = {
    pseudonym, birth_year: Number(ui.birthYear.value), hearing: ui.hearing.value, notes: ui.notes.value,
    consent: { given_by: ui.givenBy.value, date: ui.consentDate.value },
  };
  if (state.session.user.role === 'admin' && state.teacherUsers.length) {
    body.teacher_ids = [...ui.teachersList.querySelectorAll('input:checked')].map((c) => Number(c.value));
  }
  clearMessage(ui.addMessage);
  ui.addSubmit.disabled = true;
  ui.addSubmit.textContent = t('teacher.adding');
  try {
    const { child } = await apiRequest('/api/v1/children', { method: 'POST', body });
    ui.form.reset();
    fillHearing();
    ui.consentDate.max = localDate();
    state.children.push(child);
    renderChildren();
    await Promise.all([loadSummaries(), loadGroup()]);
    showMessage(ui.childrenStatus, () => [t('teacher.added', { name: child.pseudonym }), ' ',
      h('a', { href: `/record.html?child=${child.id}`, id: 'added-child-link' }, t('teacher.open', { name: child.pseudonym }))]);
    $('added-child-link').focus();
  } catch (err) {
    showMessage(ui.addMessage, () => errorText(err));
    ui.pseudonym.focus();
  } finally {
    ui.addSubmit.disabled = false;
    ui.addSubmit.textContent = t('teacher.add');
  }
}

// ---- group analysis ----

let panel = null;

async function loadGroup() {
  panel ??= createAnalysisPanel(ui.group);
  try {
    panel.update(await apiRequest('/api/v1/analysis'));
    clearMessage(ui.groupMessage);
  } catch (e) {
    showMessage(ui.groupMessage, () => errorText(e));
  }
  ui.groupTitle.textContent = t(state.session.user.role === 'admin' ? 'teacher.groupAll' : 'teacher.group');
}

// ---- page ----

async function init() {
  const session = await startStaffPage(ui, { roles: kStaffRoles, current: '/teacher.html' });
  if (!session) return;
  state.session = session;
  onLangChange(() => {
    renderChildren();
    fillHearing();
    ui.groupTitle.textContent = t(session.user.role === 'admin' ? 'teacher.groupAll' : 'teacher.group');
  });
  ui.status.hidden = true;
  if (!session.allowed) {
    ui.forbidden.hidden = false;
    return;
  }
  fillHearing();
  ui.consentDate.max = localDate();
  ui.form.addEventListener('submit', addChild);
  ui.content.hidden = false;
  await Promise.all([loadChildren(), loadTeacherUsers(), loadGroup()]);
  document.body.dataset.ready = 'true';
}

init();
