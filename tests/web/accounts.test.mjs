// The account pages in Debian's headless Chromium against a real server: an administrator made on the
// command line is sent from /admin.html to sign in, must replace the one-time password (a short one is
// refused with the server's 12-character message), reaches /admin.html, adds a teacher whose one-time
// password is shown once, disables and enables it, reads the login, create, change_password, disable and
// enable entries of the audit log page by page, signs out and is sent to sign in again; a wrong password is
// refused; the teacher, whose wrong current password is refused too, is then told /admin.html is for
// administrators only, and a ?next= that is not a path on this server is not followed.
// No page logs an error except the refusals the steps ask for, each named by status and route.
import assert from 'node:assert/strict';
import { test } from 'node:test';

import { addUser, openPage, saveArtifact, serverAndBrowser, unexpected } from './harness.mjs';

const env = serverAndBrowser();
const kTimeout = 20000;
const kAdmin = 'boss';
const kAdminPassword = 'correct horse battery';  // 21 characters
const kTeacher = 'ms.li';
const kTeacherPassword = '老师的新密码一二三四五六';  // 12 code points, 36 bytes
const shared = { admin: null, teacherOtp: null };

async function english(page) {
  await page.locator('.lang-toggle button[data-lang="en"]').click();
}

// Types into the sign-in form and presses Enter in the password field.
async function signIn(page, name, password) {
  await page.locator('#signin-step').waitFor({ state: 'visible', timeout: kTimeout });
  await page.fill('#name', name);
  await page.fill('#password', password);
  await page.press('#password', 'Enter');
}

async function adminReady(page) {
  await page.waitForURL(/\/admin\.html/, { timeout: kTimeout });
  await page.waitForSelector('body[data-ready="true"]', { timeout: kTimeout });
}

function row(page, name) {
  return page.locator(`#users-table tr[data-user-name="${name}"]`);
}

test('an administrator from the command line signs in, replaces the one-time password and reaches /admin.html', async () => {
  const otp = await addUser(env.server, 'admin', kAdmin);
  assert.match(otp, /^[2-9A-HJ-NP-Za-km-z]{20}$/);
  const start = Date.now();
  const opened = await openPage(env.browser, `${env.server.url}/admin.html`, { width: 1280, height: 800 });
  shared.admin = opened;
  const { page } = opened;

  await page.waitForURL(/\/signin\.html/, { timeout: kTimeout });
  assert.equal(new URL(page.url()).searchParams.get('next'), '/admin.html');
  page.setDefaultTimeout(kTimeout);
  await page.locator('#signin-step').waitFor({ state: 'visible' });
  assert.equal(await page.evaluate(() => document.activeElement.id), 'name', 'the name field has the focus');
  await english(page);
  assert.equal(await page.getAttribute('#name', 'autocomplete'), 'username');
  assert.equal(await page.getAttribute('#password', 'autocomplete'), 'current-password');
  saveArtifact('accounts_signin_1280.png', await page.screenshot());
  // Before a session the player would send the user back here: the header offers child mode, not the player.
  assert.ok(await page.locator('.account-nav a[href="/child.html"]').isVisible());
  assert.ok(await page.locator('#player-link').isHidden());

  await signIn(page, kAdmin, otp);
  await page.locator('#password-step').waitFor({ state: 'visible', timeout: kTimeout });
  assert.equal(await page.inputValue('#current-password'), otp, 'the one-time password just typed is prefilled');
  assert.equal(await page.getAttribute('#new-password', 'autocomplete'), 'new-password');
  assert.equal(await page.getAttribute('#repeat-password', 'autocomplete'), 'new-password');
  assert.match(await page.textContent('#password-rule'), /12 characters/);

  await page.fill('#new-password', otp);
  await page.fill('#repeat-password', otp);
  await page.press('#repeat-password', 'Enter');
  await page.waitForFunction(() => /must differ/.test(document.querySelector('#password-message').textContent));

  await page.fill('#new-password', 'too short');
  await page.fill('#repeat-password', 'too short');
  await page.press('#repeat-password', 'Enter');
  const short = page.locator('#password-message');
  await short.waitFor({ state: 'visible', timeout: kTimeout });
  assert.match(await short.textContent(), /9 characters, at least 12 are required/, 'the server says why');
  assert.match(page.url(), /\/signin\.html/);

  await page.fill('#new-password', kAdminPassword);
  await page.fill('#repeat-password', 'not the same one');
  await page.press('#repeat-password', 'Enter');
  await page.waitForFunction(() => /not the same/.test(document.querySelector('#password-message').textContent));

  await page.fill('#repeat-password', kAdminPassword);
  await page.press('#repeat-password', 'Enter');
  await adminReady(page);
  assert.match(await page.textContent('#session-bar'), /Signed in as boss \(administrator\)/);
  assert.ok(await row(page, kAdmin).isVisible(), 'the users table lists the administrator');
  console.log(`signed in and on /admin.html after ${Date.now() - start} ms`);
});

test('the admin adds a teacher, sees its one-time password once, disables and enables it', async () => {
  const { page, context } = shared.admin;
  await context.grantPermissions(['clipboard-read', 'clipboard-write'], { origin: env.server.url });

  await page.fill('#new-user-name', kTeacher);
  await page.selectOption('#new-user-role', 'teacher');
  await page.press('#new-user-name', 'Enter');
  const panel = page.locator('#otp-panel');
  await panel.waitFor({ state: 'visible', timeout: kTimeout });
  const otp = (await page.textContent('#otp-value')).trim();
  assert.match(otp, /^[2-9A-HJ-NP-Za-km-z]{20}$/);
  shared.teacherOtp = otp;
  assert.match(await panel.textContent(), /shown only now/);
  assert.match(await panel.textContent(), /must be changed at the first sign-in/);
  assert.match(await page.textContent('#otp-title'), /ms\.li/);
  await row(page, kTeacher).waitFor({ timeout: kTimeout });
  assert.match(await row(page, kTeacher).textContent(), /teacher/);
  assert.equal(await row(page, kTeacher).locator('[data-state]').getAttribute('data-state'), 'enabled');

  await page.click('#otp-copy');
  await page.waitForFunction(() => document.querySelector('#otp-copied').textContent !== '');
  assert.equal(await page.textContent('#otp-copied'), 'Copied.');
  assert.equal(await page.evaluate(() => navigator.clipboard.readText()), otp, 'the copy button copies the password');
  saveArtifact('accounts_admin_otp_1280.png', await page.screenshot({ fullPage: true }));

  await page.click('#otp-done');
  assert.ok(await panel.isHidden());
  assert.equal(await page.textContent('#otp-value'), '', 'the page forgets the one-time password');

  // Refusals show the server's sentence: a bad name (422) and a name taken (409).
  await page.fill('#new-user-name', 'Ms Li');
  await page.click('#add-user-submit');
  await page.waitForFunction(() => /lower-case/.test(document.querySelector('#add-user-message').textContent));
  await page.fill('#new-user-name', kTeacher);
  await page.click('#add-user-submit');
  await page.waitForFunction(() => /ms\.li/.test(document.querySelector('#add-user-message').textContent) &&
                                   !document.querySelector('#add-user-message').hidden);
  assert.ok(await panel.isHidden(), 'a refused add shows no password');

  await row(page, kTeacher).getByRole('button', { name: 'Disable ms.li' }).click();
  await page.waitForSelector(`#users-table tr[data-user-name="${kTeacher}"] [data-state="disabled"]`, { timeout: kTimeout });
  assert.match(await row(page, kTeacher).textContent(), /disabled/);
  assert.equal(await page.evaluate(() => document.activeElement.closest('tr')?.dataset.userName), kTeacher,
               'the focus stays on the row');

  // An administrator's own row offers no Disable (the server would refuse the last one with 409 anyway).
  assert.equal(await row(page, kAdmin).getByRole('button').count(), 0, 'no button on the own row');
  assert.equal(await row(page, kAdmin).locator('[data-state]').getAttribute('data-state'), 'enabled');
  saveArtifact('accounts_admin_disabled_1280.png', await page.screenshot({ fullPage: true }));

  await row(page, kTeacher).getByRole('button', { name: 'Enable ms.li' }).click();
  await page.waitForSelector(`#users-table tr[data-user-name="${kTeacher}"] [data-state="enabled"]`, { timeout: kTimeout });
});

test('the audit log lists the sign-in and the creations with names, newest first, page by page', async () => {
  const { page, context } = shared.admin;
  await page.click('#audit-refresh');
  // Every request in flight (the last enable's reload, this refresh) answered, and the table shows the log.
  const total = await page.evaluate(async () => (await (await fetch('/api/v1/audit?limit=100')).json()).entries.length);
  await page.waitForFunction((n) => document.querySelector('#audit').getAttribute('aria-busy') === 'false' &&
                                    document.querySelectorAll('#audit-table tbody tr').length === n, total);
  const entries = await page.$$eval('#audit-table tbody tr', (rows) => rows.map((r) => ({
    id: Number(r.dataset.entryId), action: r.dataset.action, kind: r.dataset.objectKind,
    cells: [...r.cells].map((c) => c.textContent),
  })));
  const ids = entries.map((e) => e.id);
  assert.deepEqual(ids, [...ids].sort((a, b) => b - a), 'newest first');
  const login = entries.find((e) => e.action === 'login');
  assert.ok(login, JSON.stringify(entries));
  assert.equal(login.cells[1], kAdmin, 'the actor id is shown as its name');
  assert.match(login.cells[0], /^\d{4}-\d\d-\d\d \d\d:\d\d:\d\d$/, 'local date and time');
  assert.equal(login.cells[4], '127.0.0.1');
  const creates = entries.filter((e) => e.action === 'create' && e.kind === 'user');
  assert.equal(creates.length, 2, 'the command line made the admin, the admin made the teacher');
  assert.match(creates[0].cells[3], /user \d+ \(ms\.li\)/);
  assert.equal(creates[0].cells[1], kAdmin);
  assert.equal(creates[1].cells[1], 'system / command line');
  for (const action of ['change_password', 'disable', 'enable'])
    assert.ok(entries.some((e) => e.action === action && e.kind === 'user'), `${action} is audited`);
  assert.ok(await page.locator('#audit-older').isHidden(), 'everything fits on one page of 100');
  // Actions read as words, the server's word in the tooltip.
  assert.equal(login.cells[2], 'signed in');
  assert.equal(await page.locator(`#audit-table tr[data-entry-id="${login.id}"] td:nth-child(3)`).getAttribute('title'), 'login');
  // The filter asks the server (actor, action, from, to): the administrator's creations of today, then nothing
  // before a day in the past.
  const filtered = async () => {
    await page.click('#audit-apply');
    await page.waitForFunction(() => document.querySelector('#audit').getAttribute('aria-busy') === 'false');
    return page.$$eval('#audit-table tbody tr[data-entry-id]', (rows) => rows.map((r) => r.dataset.action));
  };
  const adminId = await page.evaluate(() => window.fetch('/api/v1/session').then((r) => r.json()).then((j) => j.user.id));
  await page.selectOption('#audit-actor', String(adminId));
  await page.selectOption('#audit-action', 'create');
  const today = await page.evaluate(() => { const d = new Date(); return `${d.getFullYear()}-${String(d.getMonth() + 1).padStart(2, '0')}-${String(d.getDate()).padStart(2, '0')}`; });
  await page.fill('#audit-from', today);
  await page.fill('#audit-to', today);
  assert.deepEqual(await filtered(), ['create'], 'the admin created one user today');
  await page.fill('#audit-from', '2001-01-01');
  await page.fill('#audit-to', '2001-01-02');
  assert.deepEqual(await filtered(), [], 'nothing in 2001');
  await page.selectOption('#audit-actor', '');
  await page.selectOption('#audit-action', '');
  await page.fill('#audit-from', '');
  await page.fill('#audit-to', '');
  await filtered();

  // Pages of two: "older" appends the next page until the log ends; the union is the whole log.
  const small = await context.newPage();
  await small.goto(`${env.server.url}/admin.html?limit=2`);
  await small.waitForSelector('body[data-ready="true"]', { timeout: kTimeout });
  let shown = 2;
  assert.equal(await small.locator('#audit-table tbody tr').count(), 2);
  while (await small.locator('#audit-older').isVisible()) {
    await small.click('#audit-older');
    await small.waitForFunction((n) => document.querySelectorAll('#audit-table tbody tr').length > n ||
                                       !document.querySelector('#audit-end').hidden, shown);
    shown = await small.locator('#audit-table tbody tr').count();
  }
  const paged = await small.$$eval('#audit-table tbody tr', (rows) => rows.map((r) => Number(r.dataset.entryId)));
  assert.deepEqual(paged, ids, 'paging with before= gives the same entries in the same order');
  assert.ok(await small.locator('#audit-end').isVisible());
  await small.close();
});

test('the admin page reads at 768×1024 and in Chinese', async () => {
  const { page } = shared.admin;
  await page.setViewportSize({ width: 768, height: 1024 });
  const overflow = await page.evaluate(() => document.documentElement.scrollWidth - document.documentElement.clientWidth);
  assert.ok(overflow <= 0, `no sideways scrolling at 768 px (${overflow} px too wide)`);
  saveArtifact('accounts_admin_768.png', await page.screenshot({ fullPage: true }));
  await page.locator('.lang-toggle button[data-lang="zh"]').click();
  assert.equal(await page.textContent('#users-title'), '用户');
  assert.match(await page.textContent('#session-bar'), /已登录：boss（管理员）/);
  assert.match(await page.textContent('#audit-table tbody'), /登录/);
  saveArtifact('accounts_admin_768_zh.png', await page.screenshot({ fullPage: true }));
  await english(page);
  await page.setViewportSize({ width: 1280, height: 800 });
});

test('signing out sends /admin.html to sign-in again, and a wrong password is refused', async () => {
  const { page, problems } = shared.admin;
  await page.click('#session-bar button');
  await page.waitForURL(/\/signin\.html\?reason=signed_out/, { timeout: kTimeout });
  await page.waitForFunction(() => /signed out/.test(document.querySelector('#signin-status').textContent));
  // The page has asked who is signed in (nobody) before the test leaves it, so no request is cut short.
  await page.locator('#signin-step').waitFor({ state: 'visible' });
  await page.goto(`${env.server.url}/admin.html`);
  await page.waitForURL(/\/signin\.html\?next=%2Fadmin\.html/, { timeout: kTimeout });

  await signIn(page, kAdmin, 'not the password');
  const message = page.locator('#signin-message');
  await message.waitFor({ state: 'visible', timeout: kTimeout });
  assert.match(await message.textContent(), /Wrong user name or password/);
  assert.match(page.url(), /\/signin\.html/);
  assert.equal(await page.evaluate(() => document.activeElement.id), 'password', 'the password is ready to retype');
  saveArtifact('accounts_signin_wrong_1280.png', await page.screenshot());
  // A second wrong password from the same address: the two are audited as one entry with count 2 (shown below).
  assert.equal(await page.evaluate(async (name) => (await fetch('/api/v1/session', {
    method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify({ name, password: 'still not it' }),
  })).status, kAdmin), 401);

  // Signing in again (capitals folded, as a tablet's keyboard types them) goes straight to next.
  await signIn(page, 'Boss', kAdminPassword);
  await adminReady(page);
  // The admin's GET /api/v1/audit closes the address's window: one login_failed entry, count 2, "(2 times)".
  await page.click('#audit-refresh');
  const refused = page.locator('#audit-table tbody tr[data-action="login_failed"]');
  await refused.first().waitFor({ timeout: kTimeout });
  assert.equal(await refused.count(), 1, 'one entry for the address and window');
  assert.equal(await refused.getAttribute('data-count'), '2');
  assert.match(await refused.locator('td:nth-child(3)').textContent(), /sign-in refused \(2 times\)/);

  const left = unexpected(problems, [
    [401, '/api/v1/session'],           // GET: nobody signed in (three times); POST: the wrong password
    [422, '/api/v1/session/password'],  // the short new password
    [422, '/api/v1/users'],             // 'Ms Li'
    [409, '/api/v1/users'],             // ms.li again
    [409, `/api/v1/users/1`],           // the last admin
  ]);
  assert.deepEqual(left, [], problems.join('\n'));
  await shared.admin.context.close();
});

test('a teacher signs in with the one-time password and is told /admin.html is for administrators only', async () => {
  // An absolute next is not followed: a teacher lands on the children list (/teacher.html).
  const { page, context, problems } = await openPage(env.browser,
    `${env.server.url}/signin.html?next=${encodeURIComponent('https://example.org/admin.html')}`, { width: 768, height: 1024 });
  page.setDefaultTimeout(kTimeout);
  await english(page);
  await signIn(page, kTeacher, shared.teacherOtp);
  await page.locator('#password-step').waitFor({ state: 'visible', timeout: kTimeout });
  // A wrong current password is refused (403 wrong_password) and the current-password field takes the focus.
  await page.fill('#current-password', 'not the one-time password');
  await page.fill('#new-password', kTeacherPassword);
  await page.fill('#repeat-password', kTeacherPassword);
  await page.press('#repeat-password', 'Enter');
  await page.waitForFunction(() => /current password is wrong/.test(document.querySelector('#password-message').textContent));
  assert.equal(await page.evaluate(() => document.activeElement.id), 'current-password');
  await page.fill('#current-password', shared.teacherOtp);
  assert.match(await page.textContent('#password-count'), /12 of at least 12/, 'code points are counted');
  saveArtifact('accounts_password_768.png', await page.screenshot());
  await page.press('#repeat-password', 'Enter');
  await page.waitForURL(`${env.server.url}/teacher.html`, { timeout: kTimeout });
  await page.waitForSelector('body[data-ready="true"]', { timeout: kTimeout });

  const safe = await page.evaluate(async () => {
    const { safeNext } = await import('/js/ui/session.js');
    return ['//example.org/x', 'https://example.org/', '/\\example.org', 'admin.html', '/signin.html?next=/x',
            '/admin.html?x=1#y'].map(safeNext);
  });
  assert.deepEqual(safe, [null, null, null, null, null, '/admin.html?x=1#y']);

  await page.goto(`${env.server.url}/admin.html`);
  const forbidden = page.locator('#forbidden');
  await forbidden.waitFor({ state: 'visible', timeout: kTimeout });
  assert.match(await forbidden.textContent(), /administrators only/);
  assert.ok(await page.locator('#admin-content').isHidden());
  assert.match(await page.textContent('#session-bar'), /ms\.li \(teacher\)/);
  await page.locator('.lang-toggle button[data-lang="zh"]').click();
  assert.equal(await page.textContent('#forbidden-title'), '仅限管理员');
  saveArtifact('accounts_forbidden_768_zh.png', await page.screenshot());

  // Nothing failed but the first GET /session (nobody signed in yet) and the wrong current password.
  assert.deepEqual(unexpected(problems, [[401, '/api/v1/session'], [403, '/api/v1/session/password']]), [],
                   problems.join('\n'));
  await context.close();
});
