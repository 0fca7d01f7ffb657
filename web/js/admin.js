// The administration page (admin.html): the users (add one with a one-time password, disable or enable one)
// and the audit log, newest first, paged with "older". Only administrators get the content; anyone else who
// is signed in is told the page is for administrators; nobody signed in is sent to sign in. ?limit=N sets
// the audit page size (default 100).

import { t, registerStrings, applyI18n, wireLanguageToggle } from './ui/i18n.js';
import { ApiError, apiRequest, describeError, goToSignIn, renderSessionBar, requireSession, roleName } from './ui/session.js';

const kAuditPage = 100;
const kMaxAuditPage = 1000;  // the server's kMaxAuditPage

registerStrings({
  en: {
    'admin.title': 'Administration',
    'admin.language': 'Language',
    'admin.player': 'Player',
    'admin.children': 'Children',
    'admin.loading': 'Loading…',
    'admin.forbiddenTitle': 'Administrators only',
    'admin.forbidden': 'This page is for administrators only. Sign in as an administrator to manage users and read the audit log.',
    'admin.backToPlayer': 'Back to the player',
    'admin.users': 'Users',
    'admin.colName': 'Name',
    'admin.colRole': 'Role',
    'admin.colCreated': 'Created',
    'admin.colStatus': 'Status',
    'admin.colAction': 'Action',
    'admin.enabled': 'active',
    'admin.disabledState': 'disabled',
    'admin.mustChange': 'one-time password not yet changed',
    'admin.you': '(you)',
    'admin.disable': 'Disable',
    'admin.enable': 'Enable',
    'admin.disableLabel': 'Disable {name}',
    'admin.enableLabel': 'Enable {name}',
    'admin.noUsers': 'No users.',
    'admin.addTitle': 'Add a user',
    'admin.newName': 'User name',
    'admin.newRole': 'Role',
    'admin.add': 'Add user',
    'admin.adding': 'Adding…',
    'admin.nameRule': 'A login, not a legal name: lower-case letters a–z, digits 0–9, “.”, “_” or “-” (for example ms.li).',
    'admin.nameEmpty': 'Type a user name first.',
    'admin.otpTitle': 'One-time password for {name}',
    'admin.otpOnce': 'Give this one-time password to the user. It is shown only now and cannot be read again later. It must be changed at the first sign-in.',
    'admin.copy': 'Copy',
    'admin.copied': 'Copied.',
    'admin.copyFailed': 'Copying is not allowed here; select the password and copy it by hand.',
    'admin.otpDone': 'I have noted it down',
    'admin.audit': 'Audit log',
    'admin.auditNote': 'Newest first. Ids only: the log never holds names of children, texts or recordings.',
    'admin.colTime': 'Time',
    'admin.colActor': 'Who',
    'admin.colActionDone': 'Action',
    'admin.colObject': 'Object',
    'admin.colAddress': 'Address',
    'admin.system': 'system / command line',
    'admin.unknownUser': 'user {id}',
    'admin.refresh': 'Newest entries',
    'admin.older': 'Older entries',
    'admin.auditEnd': 'No older entries.',
    'admin.auditEmpty': 'The log is empty.',
  },
  zh: {
    'admin.title': '管理',
    'admin.language': '语言',
    'admin.player': '发音演示',
    'admin.children': '儿童',
    'admin.loading': '正在加载…',
    'admin.forbiddenTitle': '仅限管理员',
    'admin.forbidden': '此页面仅供管理员使用。请以管理员身份登录，以管理用户和查看审计日志。',
    'admin.backToPlayer': '返回发音演示',
    'admin.users': '用户',
    'admin.colName': '用户名',
    'admin.colRole': '角色',
    'admin.colCreated': '创建时间',
    'admin.colStatus': '状态',
    'admin.colAction': '操作',
    'admin.enabled': '启用',
    'admin.disabledState': '已停用',
    'admin.mustChange': '尚未更改一次性密码',
    'admin.you': '（您）',
    'admin.disable': '停用',
    'admin.enable': '启用',
    'admin.disableLabel': '停用 {name}',
    'admin.enableLabel': '启用 {name}',
    'admin.noUsers': '没有用户。',
    'admin.addTitle': '添加用户',
    'admin.newName': '用户名',
    'admin.newRole': '角色',
    'admin.add': '添加用户',
    'admin.adding': '正在添加…',
    'admin.nameRule': '登录名，而非真实姓名：小写字母 a–z、数字 0–9、“.”、“_” 或 “-”（例如 ms.li）。',
    'admin.nameEmpty': '请先输入用户名。',
    'admin.otpTitle': '{name} 的一次性密码',
    'admin.otpOnce': '请把这个一次性密码交给该用户。它只在此刻显示，之后无法再次查看。首次登录时必须更改。',
    'admin.copy': '复制',
    'admin.copied': '已复制。',
    'admin.copyFailed': '此处不允许复制，请手动选中密码并复制。',
    'admin.otpDone': '我已记下',
    'admin.audit': '审计日志',
    'admin.auditNote': '最新的在前。只记录编号：日志中从不包含儿童姓名、文本或录音。',
    'admin.colTime': '时间',
    'admin.colActor': '操作者',
    'admin.colActionDone': '操作',
    'admin.colObject': '对象',
    'admin.colAddress': '地址',
    'admin.system': '系统 / 命令行',
    'admin.unknownUser': '用户 {id}',
    'admin.refresh': '最新记录',
    'admin.older': '更早的记录',
    'admin.auditEnd': '没有更早的记录。',
    'admin.auditEmpty': '日志为空。',
    // The audit log's words (docs/accounts.md); the English word stays beside the translation.
    'audit.action.login': '登录',
    'audit.action.logout': '退出登录',
    'audit.action.login_failed': '登录失败',
    'audit.action.create': '创建',
    'audit.action.read': '读取',
    'audit.action.update': '修改',
    'audit.action.change_password': '更改密码',
    'audit.action.disable': '停用',
    'audit.action.enable': '启用',
    'audit.action.delete': '删除',
    'audit.action.export': '导出',
    'audit.kind.user': '用户',
    'audit.kind.session': '会话',
    'audit.kind.child': '儿童',
    'audit.kind.record': '记录',
    'audit.kind.drill': '练习',
    'audit.kind.child_code': '儿童登录码',
  },
});

const $ = (id) => document.getElementById(id);
const ui = {
  status: $('admin-status'), message: $('admin-message'), sessionBar: $('session-bar'),
  forbidden: $('forbidden'), content: $('admin-content'),
  usersBody: document.querySelector('#users-table tbody'), usersMessage: $('users-message'),
  addForm: $('add-user-form'), newName: $('new-user-name'), newRole: $('new-user-role'), addSubmit: $('add-user-submit'),
  addMessage: $('add-user-message'),
  otpPanel: $('otp-panel'), otpTitle: $('otp-title'), otpValue: $('otp-value'), otpCopy: $('otp-copy'),
  otpCopied: $('otp-copied'), otpDone: $('otp-done'),
  audit: $('audit'), auditBody: document.querySelector('#audit-table tbody'), auditMessage: $('audit-message'),
  auditRefresh: $('audit-refresh'), auditOlder: $('audit-older'), auditEnd: $('audit-end'),
};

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

// "创建 create" in Chinese, "create" in English: the server's word stays searchable.
function word(group, value) {
  const key = `audit.${group}.${value}`;
  const text = t(key);
  return text === key || text === value ? value : `${text} ${value}`;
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
  const rows = state.users.map(userRow);
  if (!rows.length) {
    const tr = document.createElement('tr');
    const td = cell(t('admin.noUsers'), 'account-empty');
    td.colSpan = 5;
    tr.append(td);
    rows.push(tr);
  }
  ui.usersBody.replaceChildren(...rows);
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

async function loadAudit({ older = false } = {}) {
  const query = new URLSearchParams({ limit: String(state.pageSize) });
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
  const rows = state.entries.map(auditRow);
  if (!rows.length) {
    const tr = document.createElement('tr');
    const td = cell(t('admin.auditEmpty'), 'account-empty');
    td.colSpan = 5;
    tr.append(td);
    rows.push(tr);
  }
  ui.auditBody.replaceChildren(...rows);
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
  tr.append(cell(localDateTime(entry.at_s), 'account-time'), actor, cell(word('action', entry.action)), cell(object),
            cell(entry.address || '–', 'account-address'));
  return tr;
}

// ---- page ----

function showForbidden() {
  ui.content.hidden = true;
  ui.forbidden.hidden = false;
}

function wireLanguage() {
  wireLanguageToggle(() => {
    for (const [el, render] of state.messages) el.textContent = render();
    if (state.session?.allowed) {
      renderUsers();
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
  ui.content.hidden = false;
  await loadUsers();
  await loadAudit();
  document.body.dataset.ready = 'true';
}

init();
