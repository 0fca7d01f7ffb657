// What the teacher's pages (teacher.html, record.html, drills.html) share: the element builder (h.js), message
// boxes whose text follows the language, the words of the records (hearing, consent, error kinds), dates in the
// clinic's local calendar, the page header's links (Children, Drills, Perception tests, Rate, Administration
// for admins), and how each staff page starts (startStaffPage).

import { t, registerStrings, onLangChange, applyI18n } from './i18n.js';
import { ApiError, describeError, renderSessionBar, requireSession } from './session.js';
import { h } from './h.js';
import * as strings from '../strings/staff.js';

export { h };

registerStrings(strings);

export const kHearings = ['none', 'hearing_aid', 'cochlear_implant', 'bimodal'];
export const kConsentGivers = ['parent', 'guardian'];
export const kKinds = ['retroflex', 'initial', 'final', 'tone'];
export const kStaffRoles = ['admin', 'teacher'];

// A message box (role=alert or status) whose words are re-rendered when the language changes: show(el, fn)
// with fn returning a string or nodes. The server's `detail` is shown as it came, in English.
const shown = new Map();
onLangChange(() => {
  for (const [el, render] of shown) fill(el, render);
});

export function showMessage(el, render) {
  shown.set(el, render);
  fill(el, render);
  el.hidden = false;
}

export function clearMessage(el) {
  shown.delete(el);
  el.hidden = true;
  el.replaceChildren();
}

function fill(el, render) {
  const content = render();
  el.replaceChildren(...(Array.isArray(content) ? content : [content]));
}

// The words for a refused request: a localized sentence (when given) and the server's detail verbatim.
export function errorText(e, key = null, vars = null) {
  const detail = e instanceof ApiError ? (e.detail || `HTTP ${e.status} ${e.error}`.trim()) : describeError(e);
  if (!key) return detail;
  return [t(key, vars), ' ', h('span', { className: 'account-detail', lang: 'en' }, detail)];
}

export function hearingName(hearing) {
  return t(`hearing.${hearing}`);
}

// A user id as words: "you" for the caller, the name when names (id → name, from GET /api/v1/users, which only
// admins may read) has it, else "user 7".
export function userName(id, session, names = null) {
  if (!id) return t('staff.none');
  if (session && id === session.user.id) return t('staff.you');
  return names?.get(id) ?? t('staff.user', { id });
}

// "YYYY-MM-DD" of today, or of today + days, in the local calendar (the clinic's day, as the server's dates).
export function localDate(days = 0) {
  const d = new Date();
  d.setDate(d.getDate() + days);
  return `${d.getFullYear()}-${String(d.getMonth() + 1).padStart(2, '0')}-${String(d.getDate()).padStart(2, '0')}`;
}

export function localDateTime(seconds) {
  if (!seconds) return t('staff.none');
  const d = new Date(seconds * 1000);
  const p = (n) => String(n).padStart(2, '0');
  return `${d.getFullYear()}-${p(d.getMonth() + 1)}-${p(d.getDate())} ${p(d.getHours())}:${p(d.getMinutes())}`;
}

// The page header's links, after the language toggle: the current page marked with aria-current, the
// administration page only for admins.
export function renderStaffNav(el, session, current) {
  const links = [
    ['/teacher.html', 'staff.children'],
    ['/drills.html', 'staff.drills'],
    ['/perception.html', 'staff.perception'],
    ['/rate.html', 'staff.rate'],
    ['/', 'staff.player'],
    ['/child.html', 'staff.childMode'],
  ];
  if (session?.user.role === 'admin') links.push(['/admin.html', 'staff.admin']);
  el.replaceChildren(...links.map(([href, key]) =>
    h('a', { href, 'aria-current': href === current ? 'page' : null, dataset: { i18n: key } }, t(key))));
}

// How every staff page starts: its words, the session (null on the way to sign-in), the session bar and, when
// current is given, the header's links. A failed session check hides ui.status, says why in ui.message and also
// resolves null. ui: {status, message, sessionBar, nav}.
export async function startStaffPage(ui, { roles, current = null }) {
  applyI18n(document);
  let session;
  try {
    session = await requireSession({ roles });
  } catch (e) {
    ui.status.hidden = true;
    showMessage(ui.message, () => describeError(e));
    return null;
  }
  if (!session) return null;
  renderSessionBar(ui.sessionBar, session);
  if (current !== null) renderStaffNav(ui.nav, session, current);
  return session;
}

// An empty table's one row, across all the columns of its head, saying so (text: a string or nodes).
export function showEmptyRow(tbody, text) {
  const columns = tbody.closest('table').tHead.rows[0].cells.length;
  tbody.replaceChildren(h('tr', {}, h('td', { colSpan: columns, className: 'account-empty' }, text)));
}

// Formats a number as a percentage with no decimals ("33 %").
export function percent(rate) {
  return `${Math.round(rate * 100)} %`;
}

// A button that acts only on a second press: the first one changes its words to the confirmation (armedKey)
// for kConfirmWindow_ms, so a stray tap deletes nothing, without a modal dialog. Returns a function that disarms.
// The words do not follow a language change: the pages re-render their tables then.
const kConfirmWindow_ms = 5000;

export function confirmingButton(button, { key, armedKey, vars = null, action }) {
  let timer = null;
  const label = () => { button.textContent = t(timer ? armedKey : key, vars); };
  const disarm = () => {
    clearTimeout(timer);
    timer = null;
    button.classList.remove('is-armed');
    label();
  };
  button.addEventListener('click', async () => {
    if (!timer) {
      timer = setTimeout(disarm, kConfirmWindow_ms);
      button.classList.add('is-armed');
      label();
      return;
    }
    disarm();
    await action();
  });
  label();
  return disarm;
}
