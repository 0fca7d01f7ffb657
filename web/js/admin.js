// The administration page (admin.html): the users (add one with a one-time password, disable or enable one)
// and the audit log, newest first, paged with "older". Only administrators get the content; anyone else who
// is signed in is told the page is for administrators; nobody signed in is sent to sign in. ?limit=N sets
// the audit page size (default 100).

import './ui/header.js';
import './ui/markup.js';
import { t, registerStrings, applyI18n, onLangChange } from './ui/i18n.js';
import { ApiError, apiRequest, describeError, goToSignIn, renderSessionBar, requireSession, roleName } from './ui/session.js';
import { renderStaffNav, showEmptyRow } from './ui/staff.js';
import { h } from './ui/h.js';
import * as strings from './strings/admin.js';

const kAuditPage = 100;
const kMaxAuditPage = 1000;  // the server's kMaxAuditPage

registerStrings(strings);

const $ = (id) => document.getElementById(id);
const ui = {
  status: $('page-status'), message: $('page-message'), sessionBar: $('session-bar'), nav: $('staff-nav'),
  forbidden: $('forbidden'), content: $('admin-content'),
  usersBody: document.querySelector('#users-table tbody'), usersMessage: $('users-message'),
  addForm: $('add-user-form'), newName: $('new-user-name'), newRole: $('new-user-role'), addSubmit: $('add-user-submit'),
  addMessage: $('add-user-message'),
  otpPanel: $('otp-panel'), otpTitle: $('otp-title'), otpValue: $('otp-value'), otpCopy: $('otp-copy'),
  otpCopied: $('otp-copied'), otpDone: $('otp-done'),
  audit: $('audit'), auditBody: document.querySelector('#audit-table tbody'), auditMessage: $('audit-message'),
  auditRefresh: $('audit-refresh'), auditOlder: $('audit-older'), auditEnd: $('audit-end'),
  auditFilter: $('audit-filter'), auditActor: $('audit-actor'), auditAction: $('audit-action'), auditFrom: $('audit-from'),
  auditTo: $('audit-to'),
};

// The actions the server writes (docs/accounts.md), in the order the filter offers them.
const kAuditActions = ['login', 'logout', 'login_failed', 'create', 'read', 'update', 'change_password', 'disable', 'enable',
  'delete', 'export', 'open', 'close', 'invite', 'revoke', 'join'];

const state = {
  session: null,
  users: [],
  entries: [],
  auditDone: false,
  auditLoaded: false,
  auditPending: 0,      // audit requests in flight; the section is aria-busy while there are any
  otpFor: null,         // name of the user whose one-time password is on screen
  pageSize: auditPageSize(),
  messages: new Map(),  // element → () => text, re-run on a language change
};

function auditPageSize() {
  const n = Number.parseInt(new URLSearchParams(location.search).get('limit') ?? '', 10);
  return Number.isInteger(n) && n >= 1 && n <= kMaxAuditPage ? n : kAuditPage;
}

// ---- formatting ----

// Local date and time as 2026-12-13 14:58:03: one unambiguous form in both languages.
function localDateTime(seconds) {
  const d = new Date(seconds * 1000);
  const two = (n) => String(n).padStart(2, '0');
  return `${d.getFullYear()}-${two(d.getMonth() + 1)}-${two(d.getDate())} ${two(d.getHours())}:${two(d.getMinutes())}:${two(d.getSeconds())}`;
}

function userName(id) {
  if (id === 0) return t('admin.system');
  return state.users.find((u) => u.id === id)?.name ?? t('admin.unknownUser', { id });
}

// "signed in" for login, "登录" in Chinese; a word the page does not know stays the server's.
function word(group, value) {
  const key = `audit.${group}.${value}`;
  const text = t(key);
  return text === key ? value : text;
}

function cell(text, className) {
  const td = document.createElement('td');
  td.textContent = text;
  if (className) td.className = className;
  return td;
}

// ---- messages ----

function showMessage(el, render) {
  state.messages.set(el, render);
  el.textContent = render();
  el.hidden = false;
}

function clearMessage(el) {
  state.messages.delete(el);
  el.hidden = true;
  el.textContent = '';
}

// A 401 or a pending password change anywhere sends the browser to sign in; true when it did.
function leftForSignIn(e) {
  if (!(e instanceof ApiError)) return false;
  if (e.status === 401) {
    goToSignIn();
    return true;
  }
  if (e.error === 'password_change_required') {
    goToSignIn({ step: 'password' });
    return true;
  }
  if (e.error === 'forbidden') {
    showForbidden();
    return true;
  }
  return false;
}

// ---- users ----

async function loadUsers() {
  try {
    const { users } = await apiRequest('/api/v1/users');
    state.users = users;
  } catch (e) {
    if (leftForSignIn(e)) return;
    showMessage(ui.usersMessage, () => describeError(e));
  }
  renderUsers();
  if (state.auditLoaded) renderAudit();  // actor names may have become known
}

function renderUsers() {
  renderAuditFilter();
  if (state.users.length) ui.usersBody.replaceChildren(...state.users.map(userRow));
  else showEmptyRow(ui.usersBody, t('admin.noUsers'));
}

function userRow(user) {
  const tr = document.createElement('tr');
  tr.dataset.userId = String(user.id);
  tr.dataset.userName = user.name;
  tr.classList.toggle('is-disabled', user.disabled);
  const name = cell(user.name, 'account-name');
  if (user.id === state.session.user.id) name.append(' ', Object.assign(document.createElement('span'), { className: 'account-hint', textContent: t('admin.you') }));
  const status = cell(user.disabled ? t('admin.disabledState') : t('admin.enabled'), 'account-state');
  status.dataset.state = user.disabled ? 'disabled' : 'enabled';
  if (user.must_change_password && !user.disabled)
    status.append(Object.assign(document.createElement('span'), { className: 'account-hint account-block', textContent: t('admin.mustChange') }));
  const action = document.createElement('td');
  // Administrators do not disable themselves (the server refuses the last one anyway): their own row has no button.
  if (user.id === state.session.user.id) {
    tr.append(name, cell(roleName(user.role)), cell(localDateTime(user.created_s), 'account-time'), status, action);
    return tr;
  }
  const button = document.createElement('button');
  button.type = 'button';
  button.className = 'account-toggle';
  button.dataset.action = user.disabled ? 'enable' : 'disable';
  button.textContent = t(user.disabled ? 'admin.enable' : 'admin.disable');
  button.setAttribute('aria-label', t(user.disabled ? 'admin.enableLabel' : 'admin.disableLabel', { name: user.name }));
  button.addEventListener('click', () => setDisabled(user, !user.disabled, button));
  action.append(button);
  tr.append(name, cell(roleName(user.role)), cell(localDateTime(user.created_s), 'account-time'), status, action);
  return tr;
}

async function setDisabled(user, disabled, button) {
  button.disabled = true;
  clearMessage(ui.usersMessage);
  try {
    await apiRequest(`/api/v1/users/${user.id}`, { method: 'PATCH', body: { disabled } });
  } catch (e) {
    if (leftForSignIn(e)) return;
    // 409 for the last enabled administrator: the server's sentence says why.
    showMessage(ui.usersMessage, () => describeError(e));
  }
  await loadUsers();
  // The row was redrawn: keep the keyboard where it was.
  ui.usersBody.querySelector(`tr[data-user-id="${user.id}"] button`)?.focus();
  await loadAudit();
}

async function addUser(e) {
  e.preventDefault();
  const name = ui.newName.value.trim();
  if (!name) {
    showMessage(ui.addMessage, () => t('admin.nameEmpty'));
    ui.newName.focus();
    return;
  }
  clearMessage(ui.addMessage);
  hideOtp();
  ui.addSubmit.disabled = true;
  ui.addSubmit.textContent = t('admin.adding');
  try {
    const made = await apiRequest('/api/v1/users', { method: 'POST', body: { name, role: ui.newRole.value } });
    ui.newName.value = '';
    showOtp(made.user.name, made.one_time_password);
    await loadUsers();
    await loadAudit();
  } catch (err) {
    if (leftForSignIn(err)) return;
    showMessage(ui.addMessage, () => describeError(err));  // 409 name taken, 422 bad name: the server's words
    ui.newName.focus();
  } finally {
    ui.addSubmit.disabled = false;
    ui.addSubmit.textContent = t('admin.add');
  }
}

// ---- the one-time password, shown once ----

function showOtp(name, password) {
  state.otpFor = name;
  ui.otpTitle.textContent = t('admin.otpTitle', { name });
  ui.otpValue.textContent = password;
  ui.otpCopied.textContent = '';
  ui.otpPanel.hidden = false;
  ui.otpPanel.focus();
}

// Hiding also forgets it: the page keeps no copy.
function hideOtp() {
  state.otpFor = null;
  ui.otpValue.textContent = '';
  ui.otpCopied.textContent = '';
  ui.otpPanel.hidden = true;
}

async function copyOtp() {
  const text = ui.otpValue.textContent;
  try {
    await navigator.clipboard.writeText(text);
    ui.otpCopied.textContent = t('admin.copied');
  } catch {
    // No clipboard permission: select the text so that Ctrl+C copies it.
    const range = document.createRange();
    range.selectNodeContents(ui.otpValue);
    getSelection().removeAllRanges();
    getSelection().addRange(range);
    ui.otpCopied.textContent = t('admin.copyFailed');
  }
}

// ---- audit log ----

// The filter's query parameters (GET /api/v1/audit: actor, action, from, to); dates are local days, "to" inclusive.
function auditFilterQuery(query) {
  if (ui.auditActor.value !== '') query.set('actor', ui.auditActor.value);
  if (ui.auditAction.value) query.set('action', ui.auditAction.value);
  const day = (value, after) => {
    const [y, m, d] = value.split('-').map(Number);
    return String(Math.floor(new Date(y, m - 1, d + (after ? 1 : 0)).getTime() / 1000));
  };
  if (ui.auditFrom.value) query.set('from', day(ui.auditFrom.value, false));
  if (ui.auditTo.value) query.set('to', day(ui.auditTo.value, true));
}

function renderAuditFilter() {
  const option = (value, text) => h('option', { value }, text);
  const actor = ui.auditActor.value;
  ui.auditActor.replaceChildren(option('', t('admin.filterAnyone')), option('0', t('admin.system')),
    ...state.users.map((u) => option(String(u.id), u.name)));
  ui.auditActor.value = actor;
  const action = ui.auditAction.value;
  ui.auditAction.replaceChildren(option('', t('admin.filterAnyAction')), ...kAuditActions.map((a) => option(a, word('action', a))));
  ui.auditAction.value = action;
}

async function loadAudit({ older = false } = {}) {
  const query = new URLSearchParams({ limit: String(state.pageSize) });
  auditFilterQuery(query);
  if (older && state.entries.length) query.set('before', String(state.entries.at(-1).id));
  state.auditPending++;
  ui.audit.setAttribute('aria-busy', 'true');
  try {
    const { entries } = await apiRequest(`/api/v1/audit?${query}`);
    state.entries = older ? state.entries.concat(entries) : entries;
    state.auditDone = entries.length < state.pageSize;
    state.auditLoaded = true;
    clearMessage(ui.auditMessage);
  } catch (e) {
    if (leftForSignIn(e)) return;
    showMessage(ui.auditMessage, () => describeError(e));
  } finally {
    state.auditPending--;
    ui.audit.setAttribute('aria-busy', String(state.auditPending > 0));
  }
  renderAudit();
}

function renderAudit() {
  if (state.entries.length) ui.auditBody.replaceChildren(...state.entries.map(auditRow));
  else showEmptyRow(ui.auditBody, t('admin.auditEmpty'));
  ui.auditOlder.hidden = state.auditDone;
  ui.auditEnd.hidden = !state.auditDone || !state.entries.length;
}

function auditRow(entry) {
  const tr = document.createElement('tr');
  tr.dataset.entryId = String(entry.id);
  tr.dataset.action = entry.action;
  tr.dataset.objectKind = entry.object_kind;
  const actor = cell(userName(entry.actor_user_id));
  actor.dataset.userId = String(entry.actor_user_id);
  let object = `${word('kind', entry.object_kind)} ${entry.object_id}`;
  if (entry.object_kind === 'user' && entry.object_id) {
    const known = state.users.find((u) => u.id === entry.object_id);
    if (known) object += ` (${known.name})`;
  }
  const action = cell(word('action', entry.action));
  action.title = entry.action;
  // The refused sign-ins from one address in one window are one entry with their count (docs/accounts.md).
  tr.dataset.count = String(entry.count ?? 1);
  if (entry.count > 1) {
    action.append(' ', Object.assign(document.createElement('span'), { className: 'account-hint', textContent: t('admin.times', { n: entry.count }) }));
  }
  tr.append(cell(localDateTime(entry.at_s), 'account-time'), actor, action, cell(object),
            cell(entry.address || '–', 'account-address'));
  return tr;
}

// ---- page ----

function showForbidden() {
  ui.content.hidden = true;
  ui.forbidden.hidden = false;
}

function wireLanguage() {
  onLangChange(() => {
    for (const [el, render] of state.messages) el.textContent = render();
    if (state.session?.allowed) {
      renderUsers();
      renderAuditFilter();
      if (state.auditLoaded) renderAudit();
    }
    if (state.otpFor) ui.otpTitle.textContent = t('admin.otpTitle', { name: state.otpFor });
  });
}

async function init() {
  applyI18n(document);
  wireLanguage();
  let session;
  try {
    session = await requireSession({ roles: ['admin'] });
  } catch (e) {
    ui.status.hidden = true;
    showMessage(ui.message, () => describeError(e));
    return;
  }
  if (!session) return;  // on the way to the sign-in page
  state.session = session;
  renderSessionBar(ui.sessionBar, session);
  renderStaffNav(ui.nav, session, '/admin.html');
  ui.status.hidden = true;
  if (!session.allowed) return showForbidden();

  ui.addForm.addEventListener('submit', addUser);
  ui.otpCopy.addEventListener('click', copyOtp);
  ui.otpDone.addEventListener('click', () => {
    hideOtp();
    ui.newName.focus();
  });
  ui.auditOlder.addEventListener('click', () => loadAudit({ older: true }));
  ui.auditRefresh.addEventListener('click', () => loadAudit());
  ui.auditFilter.addEventListener('submit', (e) => {
    e.preventDefault();
    loadAudit();
  });
  ui.content.hidden = false;
  await loadUsers();
  await loadAudit();
  document.body.dataset.ready = 'true';
}

init();
