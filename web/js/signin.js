// The sign-in page (signin.html): name and password, then, for a user whose password was a one-time one, a
// new password; then ?next= when it is a path on this server, else the user's home (/admin.html for
// administrators, /teacher.html for teachers, /rate.html for raters). ?step=password opens at the
// password step (a page sent the user here because the one-time password is still to be changed);
// ?reason=signed_out says so.

import './ui/header.js';
import { t, registerStrings, applyI18n, onLangChange } from './ui/i18n.js';
import { ApiError, apiRequest, currentSession, describeError, roleName, safeNext, signOut } from './ui/session.js';
import * as strings from './strings/signin.js';

// The server's rule (docs/accounts.md, kMinPasswordLength), shown while typing; the server decides.
const kMinPasswordChars = 12;

registerStrings(strings);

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
  playerLink: $('player-link'),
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
  ui.playerLink.hidden = false;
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
  onLangChange(() => {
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
