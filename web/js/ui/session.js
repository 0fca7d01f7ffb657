// The signed-in staff user, as the account pages see it: the session itself is an HttpOnly cookie that only
// the browser and the server read, so this module asks GET /api/v1/session who is signed in, signs out with
// DELETE, and sends a page that needs a session to /signin.html?next=<the page>. Also the JSON request helper
// the account pages share and the header widget with the user's name, role and a sign-out button.

import { t, registerStrings, onLangChange } from './i18n.js';
import * as strings from '../strings/session.js';

export const kSignInPath = '/signin.html';

registerStrings(strings);

// A refusal from the API: the HTTP status, the body's `error` code and `detail` sentence, and for 429 the
// seconds the Retry-After header asks for (null without one).
export class ApiError extends Error {
  constructor(status, error, detail, retryAfter_s = null) {
    super(detail || error || `HTTP ${status}`);
    this.name = 'ApiError';
    this.status = status;
    this.error = error || '';
    this.detail = detail || '';
    this.retryAfter_s = retryAfter_s;
  }
}

// fetch() with JSON in and out and the session cookie sent; resolves with the parsed body (null for 204),
// rejects with an ApiError for a 4xx/5xx and with the network's TypeError when the server is unreachable.
export async function apiRequest(path, { method = 'GET', body } = {}) {
  const init = { method, credentials: 'same-origin', headers: { Accept: 'application/json' }, cache: 'no-store' };
  if (body !== undefined) {
    init.headers['Content-Type'] = 'application/json';
    init.body = JSON.stringify(body);
  }
  const response = await fetch(path, init);
  if (response.status === 204) {
    // Read to the end all the same: a response still open when the page navigates away (sign-out does, at
    // once) counts as an aborted request.
    await response.text().catch(() => {});
    return null;
  }
  let data = null;
  try {
    data = await response.json();
  } catch {
    // A proxy's HTML error page: the status alone has to do.
  }
  if (response.ok) return data;
  const retry = Number.parseInt(response.headers.get('Retry-After') ?? '', 10);
  throw new ApiError(response.status, data?.error, data?.detail, Number.isFinite(retry) ? retry : null);
}

// The reading of a text (POST /api/v1/texts: its syllables and phonemes); null when it fails (a clip request for
// the same text reports the failure with its detail).
export async function readText(text) {
  try {
    return await apiRequest('/api/v1/texts', { method: 'POST', body: { text } });
  } catch {
    return null;
  }
}

// A sentence for an error that a page has no more specific words for.
export function describeError(e) {
  if (e instanceof ApiError) return e.detail || t('session.unexpected', { status: e.status, detail: e.error });
  return t('session.network', { detail: e?.message || String(e) });
}

// The GET /api/v1/session answer ({user, session}), or null when nobody is signed in (401).
export async function currentSession() {
  try {
    return await apiRequest('/api/v1/session');
  } catch (e) {
    if (e instanceof ApiError && e.status === 401) return null;
    throw e;
  }
}

// Ends the session on the server (the server also clears the cookie); 204 whether or not there was one. What
// this tab kept for the user (the drill editor's draft, which can name a child) goes too.
export async function signOut() {
  sessionStorage.clear();
  await apiRequest('/api/v1/session', { method: 'DELETE' });
}

// The page the browser is on, as a `next` for the sign-in page.
function here() {
  return location.pathname + location.search;
}

export function signInUrl({ next = here(), step = null, reason = null } = {}) {
  const query = new URLSearchParams();
  if (next) query.set('next', next);
  if (step) query.set('step', step);
  if (reason) query.set('reason', reason);
  const q = query.toString();
  return q ? `${kSignInPath}?${q}` : kSignInPath;
}

// Sends the browser to sign in (or to choose a new password first) and comes back here afterwards.
export function goToSignIn({ step = null, reason = null } = {}) {
  location.assign(signInUrl({ step, reason }));
}

// The session of a page that needs one. Not signed in: the browser goes to sign in and this resolves with
// null (when redirect is false it only resolves with null). A user who must still change the one-time
// password goes to the sign-in page's password step the same way. Otherwise resolves with the session, whose
// `allowed` says whether the user's role is one of `roles` (always true without roles): the page decides
// what to show someone it is not for.
export async function requireSession({ roles = null, redirect = true } = {}) {
  const session = await currentSession();
  if (!session) {
    if (redirect) goToSignIn();
    return null;
  }
  if (session.user.must_change_password) {
    if (redirect) goToSignIn({ step: 'password' });
    return null;
  }
  session.allowed = !roles || roles.includes(session.user.role);
  return session;
}

export function roleName(role) {
  return t(`role.${role}`);
}

// Fills el with "Signed in as NAME (role)" and a sign-out button; signing out goes to the sign-in page.
// The text follows the language.
export function renderSessionBar(el, session) {
  el.replaceChildren();
  el.classList.add('session-bar');
  el.setAttribute('role', 'group');
  const who = document.createElement('span');
  who.className = 'session-who';
  const button = document.createElement('button');
  button.type = 'button';
  button.className = 'session-signout';
  const label = () => {
    who.textContent = t('session.signedInAs', { name: session.user.name, role: roleName(session.user.role) });
    button.textContent = t('session.signOut');
    el.setAttribute('aria-label', t('session.bar'));
  };
  label();
  onLangChange(label);
  button.addEventListener('click', async () => {
    button.disabled = true;
    try {
      await signOut();
    } catch {
      // The server is unreachable: the cookie may outlive this page, but the sign-in page says so when it
      // finds the session still there.
    }
    location.assign(`${kSignInPath}?reason=signed_out`);
  });
  el.append(who, button);
}

// The part of `next` that may be followed after signing in: a path on this origin ("/admin.html?x=1"), never
// an absolute URL, a scheme-relative "//host" or a backslash trick; null for anything else.
export function safeNext(next) {
  if (typeof next !== 'string' || !next.startsWith('/') || next.startsWith('//') || next.includes('\\')) return null;
  if (/[\u0000-\u001f]/.test(next)) return null;
  let url;
  try {
    url = new URL(next, location.origin);
  } catch {
    return null;
  }
  if (url.origin !== location.origin) return null;
  if (url.pathname === kSignInPath) return null;  // back to sign-in would be a loop
  return url.pathname + url.search + url.hash;
}
