// The sign-in page (signin.html): name and password, then, for a user whose password was a one-time one, a
// new password; then ?next= when it is a path on this server, else the user's home (/admin.html for
// administrators, /teacher.html for teachers, /rate.html for raters). ?step=password opens at the
// password step (a page sent the user here because the one-time password is still to be changed);
// ?reason=signed_out says so.

import { t, registerStrings, applyI18n, wireLanguageToggle } from './ui/i18n.js';
import { ApiError, apiRequest, currentSession, describeError, roleName, safeNext, signOut } from './ui/session.js';

// The server's rule (docs/accounts.md, kMinPasswordLength), shown while typing; the server decides.
const kMinPasswordChars = 12;

registerStrings({
  en: {
    'signin.language': 'Language',
    'signin.player': 'Back to the player',
    'signin.title': 'Sign in',
    'signin.staffOnly': 'For teachers, raters and administrators.',
    'signin.name': 'User name',
    'signin.password': 'Password',
    'signin.submit': 'Sign in',
    'signin.busy': 'Signing in…',
    'signin.empty': 'Type your user name and your password.',
    'signin.wrong': 'Wrong user name or password.',
    'signin.disabled': 'This account is disabled. Ask an administrator.',
    'signin.rateLimited': 'Too many attempts. Try again {when}.',
    'signin.inSeconds': 'in {n} seconds',
    'signin.inMinutes': 'in {n} minutes (after {time})',
    'signin.later': 'later',
    'signin.signedOut': 'You are signed out.',
    'signin.sessionEnded': 'Your session has ended; sign in again.',
    'signin.passwordTitle': 'Choose your own password',
    'signin.passwordWhy': 'The password you were given works only once. Choose a new one that only you know.',
    'signin.currentPassword': 'Current (one-time) password',
    'signin.newPassword': 'New password',
    'signin.passwordRule': 'At least 12 characters. A few unrelated words make a good password.',
    'signin.count': '{n} of at least 12 characters',
    'signin.repeatPassword': 'New password again',
    'signin.passwordSubmit': 'Save the new password',
    'signin.passwordBusy': 'Saving…',
    'signin.passwordEmpty': 'Type the current password and the new one twice.',
    'signin.mismatch': 'The two new passwords are not the same.',
    'signin.same': 'The new password must differ from the current one.',
    'signin.wrongCurrent': 'The current password is wrong.',
    'signin.alreadyTitle': 'You are signed in',
    'signin.who': '{name} ({role})',
    'signin.continue': 'Continue',
  },
  zh: {
    'signin.language': '语言',
    'signin.player': '返回发音演示',
    'signin.title': '登录',
    'signin.staffOnly': '供教师、评分员和管理员使用。',
    'signin.name': '用户名',
    'signin.password': '密码',
    'signin.submit': '登录',
    'signin.busy': '正在登录…',
    'signin.empty': '请输入用户名和密码。',
    'signin.wrong': '用户名或密码错误。',
    'signin.disabled': '此账户已停用，请联系管理员。',
    'signin.rateLimited': '尝试次数过多，请{when}再试。',
    'signin.inSeconds': '{n} 秒后',
    'signin.inMinutes': '{n} 分钟后（{time} 之后）',
    'signin.later': '稍后',
    'signin.signedOut': '已退出登录。',
    'signin.sessionEnded': '登录已过期，请重新登录。',
    'signin.passwordTitle': '设置您自己的密码',
    'signin.passwordWhy': '您收到的密码只能使用一次。请设置一个只有您知道的新密码。',
    'signin.currentPassword': '当前（一次性）密码',
    'signin.newPassword': '新密码',
    'signin.passwordRule': '至少 12 个字符。几个互不相关的词语组合就是好密码。',
    'signin.count': '已输入 {n} 个字符，至少需要 12 个',
    'signin.repeatPassword': '再次输入新密码',
    'signin.passwordSubmit': '保存新密码',
    'signin.passwordBusy': '正在保存…',
    'signin.passwordEmpty': '请输入当前密码，并输入两次新密码。',
    'signin.mismatch': '两次输入的新密码不一致。',
    'signin.same': '新密码不能与当前密码相同。',
    'signin.wrongCurrent': '当前密码错误。',
    'signin.alreadyTitle': '您已登录',
    'signin.who': '{name}（{role}）',
    'signin.continue': '继续',
  },
});

const $ = (id) => document.getElementById(id);
const ui = {
  status: $('signin-status'),
  signinStep: $('signin-step'), signinForm: $('signin-form'), name: $('name'), password: $('password'),
  signinSubmit: $('signin-submit'), signinMessage: $('signin-message'),
  passwordStep: $('password-step'), passwordForm: $('password-form'), passwordUser: $('password-user'),
  current: $('current-password'), fresh: $('new-password'), repeat: $('repeat-password'), count: $('password-count'),
  passwordSubmit: $('password-submit'), passwordMessage: $('password-message'),
  signedInStep: $('signed-in-step'), signedInWho: $('signed-in-who'), continueLink: $('continue'),
  signedInSignOut: $('signed-in-signout'),
};

const query = new URLSearchParams(location.search);
const page = { user: null, status: null, messages: new Map() };

// Each role's home page: administrators manage users, teachers their children, raters take their perception
// tests.
const kHome = { admin: '/admin.html', teacher: '/teacher.html', rater: '/rate.html' };

// Where to go once signed in: a safe ?next=, else the role's home.
function destination(user) {
  return safeNext(query.get('next')) ?? kHome[user.role] ?? '/';
}

// ---- messages (kept as functions so they follow the language) ----

function showMessage(el, render) {
  page.messages.set(el, render);
  el.replaceChildren(...render());
  el.hidden = false;
}

function clearMessage(el) {
  page.messages.delete(el);
  el.hidden = true;
  el.replaceChildren();
}

function setStatus(key) {
  page.status = key;
  ui.status.textContent = key ? t(key) : '';
  ui.status.hidden = !key;
}

// A localized sentence and, in smaller type, the server's own detail (English), so that nothing the server
// said is lost.
function sentence(key, vars, detail) {
  const parts = [document.createTextNode(t(key, vars))];
  if (detail) {
    const small = document.createElement('span');
    small.className = 'account-detail';
    small.lang = 'en';
    small.textContent = detail;
    parts.push(document.createTextNode(' '), small);
  }
  return parts;
}

function whenAgain(seconds) {
  if (seconds == null) return t('signin.later');
  if (seconds < 60) return t('signin.inSeconds', { n: seconds });
  const at = new Date(Date.now() + seconds * 1000);
  const time = `${String(at.getHours()).padStart(2, '0')}:${String(at.getMinutes()).padStart(2, '0')}`;
  return t('signin.inMinutes', { n: Math.ceil(seconds / 60), time });
}

// The words for a refused sign-in or password change.
function refusal(e, { wrongKey }) {
  if (!(e instanceof ApiError)) return () => [document.createTextNode(describeError(e))];
  if (e.status === 429) return () => sentence('signin.rateLimited', { when: whenAgain(e.retryAfter_s) }, e.detail);
  if (e.error === 'wrong_password') return () => sentence('signin.wrongCurrent', null, e.detail);
  if (e.error === 'bad_credentials') {
    if (/disabled/.test(e.detail)) return () => sentence('signin.disabled', null, e.detail);
    return () => sentence(wrongKey, null, e.detail);
  }
  return () => [document.createTextNode(describeError(e))];
}

// ---- steps ----

function show(step) {
  for (const el of [ui.signinStep, ui.passwordStep, ui.signedInStep]) el.hidden = el !== step;
}

function showSignIn() {
  show(ui.signinStep);
  ui.name.focus();
}

function showPasswordStep(user, currentPassword = '') {
  page.user = user;
  ui.passwordUser.value = user.name;
  ui.current.value = currentPassword;
  ui.fresh.value = '';
  ui.repeat.value = '';
  updateCount();
  clearMessage(ui.passwordMessage);
  show(ui.passwordStep);
  (currentPassword ? ui.fresh : ui.current).focus();
}

function showSignedIn(user) {
  page.user = user;
  renderSignedIn();
  show(ui.signedInStep);
  ui.continueLink.focus();
}

function renderSignedIn() {
  if (!page.user) return;
  ui.signedInWho.textContent = t('signin.who', { name: page.user.name, role: roleName(page.user.role) });
  ui.continueLink.href = destination(page.user);
}

function updateCount() {
  const n = [...ui.fresh.value].length;  // code points, as the server counts
  ui.count.textContent = n ? t('signin.count', { n }) : '';
  ui.count.classList.toggle('is-short', n > 0 && n < kMinPasswordChars);
}

// ---- actions ----

async function submitSignIn(e) {
  e.preventDefault();
  const name = ui.name.value.trim();
  const password = ui.password.value;
  if (!name || !password) {
    showMessage(ui.signinMessage, () => [document.createTextNode(t('signin.empty'))]);
    (name ? ui.password : ui.name).focus();
    return;
  }
  clearMessage(ui.signinMessage);
  setStatus(null);
  busy(ui.signinSubmit, true, 'signin.busy');
  try {
    const session = await apiRequest('/api/v1/session', { method: 'POST', body: { name, password } });
    if (session.user.must_change_password) return showPasswordStep(session.user, password);
    location.assign(destination(session.user));
  } catch (err) {
    showMessage(ui.signinMessage, refusal(err, { wrongKey: 'signin.wrong' }));
    ui.password.select();
    ui.password.focus();
  } finally {
    busy(ui.signinSubmit, false, 'signin.submit');
  }
}

async function submitPassword(e) {
  e.preventDefault();
  if (!ui.current.value || !ui.fresh.value || !ui.repeat.value) {
    showMessage(ui.passwordMessage, () => [document.createTextNode(t('signin.passwordEmpty'))]);
    return;
  }
  if (ui.fresh.value !== ui.repeat.value) {
    showMessage(ui.passwordMessage, () => [document.createTextNode(t('signin.mismatch'))]);
    ui.repeat.select();
    ui.repeat.focus();
    return;
  }
  if (ui.fresh.value === ui.current.value) {
    showMessage(ui.passwordMessage, () => [document.createTextNode(t('signin.same'))]);
    ui.fresh.select();
    ui.fresh.focus();
    return;
  }
  clearMessage(ui.passwordMessage);
  busy(ui.passwordSubmit, true, 'signin.passwordBusy');
  try {
    const { user } = await apiRequest('/api/v1/session/password', {
      method: 'PUT', body: { password: ui.current.value, new_password: ui.fresh.value },
    });
    location.assign(destination(user));
  } catch (err) {
    if (err instanceof ApiError && err.error === 'not_signed_in') {
      setStatus('signin.sessionEnded');
      return showSignIn();
    }
    showMessage(ui.passwordMessage, refusal(err, { wrongKey: 'signin.wrongCurrent' }));
    const field = err instanceof ApiError && err.error === 'wrong_password' ? ui.current : ui.fresh;
    field.select();
    field.focus();
  } finally {
    busy(ui.passwordSubmit, false, 'signin.passwordSubmit');
  }
}

function busy(button, on, key) {
  button.disabled = on;
  button.dataset.i18n = key;
  button.textContent = t(key);
}

// ---- language ----

function wireLanguage() {
  wireLanguageToggle(() => {
    for (const [el, render] of page.messages) el.replaceChildren(...render());
    if (page.status) setStatus(page.status);
    updateCount();
    renderSignedIn();
  });
}

async function init() {
  applyI18n(document);
  wireLanguage();
  ui.signinForm.addEventListener('submit', submitSignIn);
  ui.passwordForm.addEventListener('submit', submitPassword);
  ui.fresh.addEventListener('input', updateCount);
  ui.signedInSignOut.addEventListener('click', async () => {
    await signOut().catch(() => {});
    setStatus('signin.signedOut');
    showSignIn();
  });
  if (query.get('reason') === 'signed_out') setStatus('signin.signedOut');

  let session = null;
  try {
    session = await currentSession();
  } catch (err) {
    showMessage(ui.signinMessage, () => [document.createTextNode(describeError(err))]);
  }
  if (!session) return showSignIn();
  if (session.user.must_change_password) return showPasswordStep(session.user);
  showSignedIn(session.user);
}

init();
