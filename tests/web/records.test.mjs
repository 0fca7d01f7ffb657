// The teacher's pages and a child's assigned drill in Debian's headless Chromium against a real server: a
// teacher signs in and lands on /teacher.html, adds a child (consent required), records zhi1 heard as zi1 with a
// WAV (a file that is no WAV is refused before upload), sees the record, plays its audio and finds the heatmap
// cell zh → z filled; makes a drill from the library with a pair, previews it on the head, assigns it with a due
// date and issues a child code. A separate context (a child's tablet, 768×1024, touch) types the code, sees the
// assignment, plays it through to the done screen; the teacher reloads the child's page and finds it completed
// with its plays counted, finds a drill of ten texts shown in three thumbnails (one per four texts), cannot delete
// the drill while it is assigned, exports the child and erases it.
// Every wait is on a state (DOM text, player.state, a response) with a bound, never on a frame being drawn.
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { test } from 'node:test';

import { openPage, saveArtifact, serverAndBrowser, staffUser, toneWav, unexpected } from './harness.mjs';

const env = serverAndBrowser();
const kTimeout = 30000;
const kPlayTimeout = 90000;   // a clip synthesized and streamed on a loaded two-core machine
const kTeacher = 'ms.wang';
const kChild = '小明';
const shared = { teacher: null, childId: null, drillId: null, code: null };

function localDate(days = 0) {
  const d = new Date();
  d.setDate(d.getDate() + days);
  return `${d.getFullYear()}-${String(d.getMonth() + 1).padStart(2, '0')}-${String(d.getDate()).padStart(2, '0')}`;
}

async function english(page) {
  await page.locator('.lang-toggle button[data-lang="en"]').click();
}

async function noSidewaysScroll(page) {
  // Charts follow their column's width a frame after it changes (ResizeObserver): wait for that, boundedly.
  await page.waitForFunction(() => [...document.querySelectorAll('.uplot')]
    .every((u) => u.getBoundingClientRect().right <= document.documentElement.clientWidth), null, { timeout: 10000 });
  const { overflow, widest } = await page.evaluate(() => {
    const width = document.documentElement.clientWidth;
    const wide = [...document.querySelectorAll('body *')].filter((el) => el.getBoundingClientRect().right > width + 1);
    const name = (el) => `${el.tagName.toLowerCase()}${el.id ? `#${el.id}` : ''}${el.className && typeof el.className === 'string' ? `.${el.className.split(' ').join('.')}` : ''}`;
    return { overflow: document.documentElement.scrollWidth - width, widest: wide.slice(0, 5).map(name) };
  });
  assert.ok(overflow <= 0, `no sideways scrolling (${overflow} px too wide: ${widest.join(', ')})`);
}

test('a teacher signs in, lands on /teacher.html and adds a child; consent is required', async () => {
  const password = await staffUser(env.server, 'teacher', kTeacher);
  const opened = await openPage(env.browser, `${env.server.url}/teacher.html`, { width: 1280, height: 900 });
  shared.teacher = opened;
  const { page } = opened;
  page.setDefaultTimeout(kTimeout);
  await page.waitForURL(/\/signin\.html\?next=%2Fteacher\.html/);
  await page.locator('#signin-step').waitFor({ state: 'visible' });
  await page.fill('#name', kTeacher);
  await page.fill('#password', password);
  await page.press('#password', 'Enter');
  await page.waitForURL(/\/teacher\.html$/);
  await page.waitForSelector('body[data-ready="true"]');
  await english(page);
  assert.match(await page.textContent('#children-table tbody'), /No children yet/);
  assert.match(await page.textContent('#session-bar'), /ms\.wang \(teacher\)/);

  // Without consent the form says what is missing and sends nothing.
  await page.fill('#child-pseudonym', kChild);
  await page.fill('#child-birth-year', '2019');
  await page.click('#add-child-submit');
  await page.waitForFunction(() => /Consent given by.*Date consent was given/.test(document.querySelector('#add-child-message').textContent));
  assert.equal(await page.evaluate(() => document.activeElement.id), 'consent-given-by');

  await page.selectOption('#child-hearing', 'cochlear_implant');
  await page.fill('#child-notes', 'prefers the side view');
  await page.selectOption('#consent-given-by', 'parent');
  await page.fill('#consent-date', localDate());
  await page.click('#add-child-submit');
  const link = page.locator('#added-child-link');
  await link.waitFor({ state: 'visible' });
  const row = page.locator('#children-table tbody tr[data-child-id]');
  await row.first().waitFor();
  assert.match(await row.first().textContent(), /小明.*2019.*cochlear implant/);
  assert.equal(await page.getAttribute('#children-table', 'data-summaries'), 'loaded');
  assert.equal(await row.first().locator('[data-open]').getAttribute('data-open'), '0');
  shared.childId = Number(await row.first().getAttribute('data-child-id'));
  saveArtifact('records_teacher_1280.png', await page.screenshot({ fullPage: true }));
  await link.click();
  await page.waitForURL(new RegExp(`/record\\.html\\?child=${shared.childId}$`));
  await page.waitForSelector('body[data-ready="true"]');
  assert.match(await page.textContent('#view-consent'), new RegExp(`Given by the parent on ${localDate()}; recorded by you`));
  assert.equal(await page.textContent('#view-hearing'), 'cochlear implant');
});

test('the teacher records zhi1 heard as zi1 with a WAV: the record, its audio and the heatmap cell zh → z', async () => {
  const { page } = shared.teacher;
  // Refused before any upload: not a WAV, and a WAV over 1,000,000 bytes.
  await page.setInputFiles('#record-audio', { name: 'attempt.mp3', mimeType: 'audio/mpeg', buffer: Buffer.from('ID3 not a wav') });
  await page.waitForFunction(() => /attempt\.mp3 is not a WAV file/.test(document.querySelector('#record-message').textContent));
  await page.setInputFiles('#record-audio', { name: 'long.wav', mimeType: 'audio/wav', buffer: toneWav(32) });
  await page.waitForFunction(() => /long\.wav is 1,024,044 bytes: at most 1,000,000/.test(document.querySelector('#record-message').textContent));

  const audio = toneWav(0.25);
  await page.setInputFiles('#record-audio', { name: 'attempt.wav', mimeType: 'audio/wav', buffer: audio });
  await page.waitForFunction(() => /attempt\.wav: 8,044 bytes, WAV/.test(document.querySelector('#record-audio-check').textContent));
  await page.fill('#record-target', 'zhi1');
  await page.fill('#record-produced', 'zi1');
  await page.fill('#record-note', 'tongue tip forward');
  await page.click('#record-submit');
  await page.waitForFunction(() => /Saved: zhī heard as zī/.test(document.querySelector('#record-status').textContent));
  const row = page.locator('#records-table tbody tr[data-record-id]');
  await row.first().waitFor();
  assert.equal(await row.count(), 1);
  assert.equal(await row.first().getAttribute('data-kinds'), 'retroflex');
  assert.match(await row.first().textContent(), /zhī.*zī.*retroflex.*tongue tip forward/);
  assert.match(await row.first().textContent(), /8044 bytes/);

  // A correct attempt counts for the rates.
  await page.fill('#record-target', 'shi4');
  await page.fill('#record-produced', 'shì');
  await page.click('#record-submit');
  await page.waitForFunction(() => /Saved: shì, heard right/.test(document.querySelector('#record-status').textContent));
  await page.waitForFunction(() => document.querySelectorAll('#records-table tbody tr[data-record-id]').length === 2);

  // The recording plays back from the server.
  await page.locator('#records-table tr[data-kinds="retroflex"] button.rec-play').click();
  await page.waitForFunction(() => {
    const a = document.querySelector('#records-table audio');
    return a && a.readyState >= 1 && a.duration > 0.2 && a.duration < 0.3;
  }, null, { timeout: kTimeout });

  // The analysis: zh heard as z in the initials, the fallible text and the pair; the trends plot the week.
  const cell = '#child-analysis td[data-target="zh"][data-produced="z"]';
  await page.waitForFunction((sel) => Number(document.querySelector(sel)?.dataset.count) === 1, cell);
  assert.equal((await page.textContent(cell)).trim(), '1');
  assert.match(await page.getAttribute(cell, 'title'), /zh heard as z: 1/);
  const background = await page.$eval(cell, (td) => getComputedStyle(td).backgroundColor);
  assert.notEqual(background, 'rgba(0, 0, 0, 0)', 'the confusion is coloured');
  // Same count, same shade: every confusion cell has its legend step's colour (colours by count, not by share).
  const shades = await page.evaluate(() => {
    const bg = (el) => getComputedStyle(el).backgroundColor;
    return [...document.querySelectorAll('#child-analysis td.fy-heat-wrong')].map((td) => {
      const swatch = td.closest('#child-analysis').querySelector(`.fy-heat-legend .fy-heat-swatch[data-level="${td.dataset.level}"]`);
      return { count: td.dataset.count, cell: bg(td), legend: swatch && bg(swatch) };
    });
  });
  assert.ok(shades.length > 0);
  for (const s of shades) assert.equal(s.cell, s.legend, JSON.stringify(shades));
  assert.match(await page.textContent('#child-analysis .fy-analysis-summary'), /2 attempts, 1 with errors \(50 %\)/);
  assert.match(await page.textContent('#child-analysis .fy-fallible'), /zhī\s*1\s*1\s*100 %/);
  assert.match(await page.textContent('#child-analysis .fy-pairs'), /zhī \/ zī|zī \/ zhī/);
  await page.click('#child-analysis [role="tab"][data-tab="tones"]');
  await page.waitForSelector('#child-analysis td[data-target="1"][data-produced="1"][data-count="1"]');
  await page.keyboard.press('ArrowLeft');
  await page.waitForSelector('#child-analysis [role="tab"][data-tab="finals"][aria-selected="true"]');
  assert.equal(await page.evaluate(() => document.activeElement.dataset.tab), 'finals', 'arrow keys move between the tabs');
  await page.waitForSelector('#child-trends .fy-trend[data-chart="overall"] canvas');
  const weekRow = await page.textContent('#child-trends .fy-trend[data-chart="overall"] .fy-trend-table tbody tr');
  assert.match(weekRow, /^\d{4}-W\d\d.*50 % \(1 of 2\)/);
  saveArtifact('records_child_1280.png', await page.screenshot({ fullPage: true }));
});

test('the teacher makes a drill from the library with a pair, previews it on the head and assigns it', async () => {
  const { page } = shared.teacher;
  // The group analysis on the children's page has the child's confusion too, and the list its last record.
  await page.goto(`${env.server.url}/teacher.html`);
  await page.waitForSelector('body[data-ready="true"]');
  await page.waitForSelector('#group-analysis td[data-target="zh"][data-produced="z"][data-count="1"]');
  await page.waitForSelector('#children-table[data-summaries="loaded"]');
  assert.match(await page.textContent(`#children-table tr[data-child-id="${shared.childId}"]`), new RegExp(localDate()));

  await page.goto(`${env.server.url}/drills.html?child=${shared.childId}`);
  await page.waitForSelector('body[data-ready="true"]');
  assert.match(await page.textContent('#editor-origin'), /A new drill for 小明/);
  await page.fill('#drill-name', 'zh or z');
  const pair = page.locator('#library-groups button[data-pair="zi-zhi"]');
  await pair.waitFor();
  await pair.click();
  await page.locator('#library-groups [data-group="retroflex"] button[data-text="zhī"]').click();
  const items = page.locator('#drill-items li.drill-item');
  assert.equal(await items.count(), 2);
  // The library's common words that hold the fallible texts are offered too (知道 holds zhī).
  const words = page.locator('#library-groups [data-group="words"] button.drill-chip');
  assert.ok(await words.count() >= 20, 'the common words of the library');
  assert.match(await page.locator('#library-groups [data-group="words"] button[data-text="zhī dào"]').textContent(), /知道/);
  assert.equal(await items.nth(0).getAttribute('data-kind'), 'pair');
  await items.nth(1).locator('input.drill-reps').fill('2');
  await page.setViewportSize({ width: 768, height: 1024 });
  await noSidewaysScroll(page);
  await page.setViewportSize({ width: 1280, height: 900 });
  // Reorder with the keyboard-reachable buttons and back.
  await page.getByRole('button', { name: 'Move item 2 up' }).click();
  assert.equal(await items.nth(0).getAttribute('data-kind'), 'text');
  assert.equal(await page.evaluate(() => document.activeElement.getAttribute('aria-label')), 'Move item 1 down');
  await page.keyboard.press('Enter');
  assert.equal(await items.nth(0).getAttribute('data-kind'), 'pair');

  await page.getByRole('button', { name: 'Preview item 1' }).click();
  await page.waitForFunction(() => ['playing', 'ended'].includes(window.fayin?.players?.[0]?.state), null,
                             { timeout: kPlayTimeout });
  saveArtifact('records_drill_editor_1280.png', await page.screenshot({ fullPage: true }));
  // Both texts of the pair, one after the other; then the preview is over (and nothing is left loading).
  await page.waitForSelector('#preview-stop:disabled', { timeout: kPlayTimeout });
  assert.equal(await page.textContent('#preview-label'), 'Played zī / zhī.');
  assert.equal(await page.evaluate(() => window.fayin.players[0].state), 'ended');
  // Key-frame stepping on the preview's head (the last text shown, zhī): back from the end to its last key frame.
  const keys = await page.evaluate(() => {
    const c = window.fayin.players[0].clip;
    return [...new Set(c.phonemes.filter(p => p.phoneme !== 'sil').map(p => Math.min(c.frame_count - 1, Math.round(p.key_ms * c.fps / 1000))))];
  });
  await page.click('#preview-key-prev');
  await page.waitForFunction(k => window.fayin.players[0].frameIndex === k, keys[keys.length - 1], { timeout: kPlayTimeout });
  await page.click('#preview-key-prev');
  await page.waitForFunction(k => window.fayin.players[0].frameIndex === k, keys[keys.length - 2], { timeout: kPlayTimeout });

  await page.click('#drill-save');
  const assign = page.locator('#assign-link');
  await assign.waitFor({ state: 'visible' });
  const drillRow = page.locator('#drills-table tbody tr[data-drill-id]');
  await drillRow.first().waitFor();
  shared.drillId = Number(await drillRow.first().getAttribute('data-drill-id'));
  // Its name, then its items as a person reads them (tone marks), then how many and where from.
  assert.match(await drillRow.first().textContent(), /zh or z\s*zī \/ zhī · zhī\s*2\s*from the library/);
  // The drill's contact sheet, drawn on the server, shows under its name once it has loaded.
  const thumb = drillRow.first().locator('img.drill-sheet');
  await thumb.waitFor({ state: 'visible', timeout: kPlayTimeout });
  assert.ok(await thumb.evaluate((img) => img.complete && img.naturalWidth > 0), 'the thumbnail is a picture');
  await assign.click();

  await page.waitForURL(/\/record\.html\?child=\d+&drill=\d+#assignments$/);
  await page.waitForSelector('body[data-ready="true"]');
  assert.equal(await page.inputValue('#assign-drill'), String(shared.drillId), 'the drill just saved is chosen');
  await page.fill('#assign-due', localDate(3));
  await page.click('#assign-submit');
  const assignment = page.locator('#assignments-table tbody tr[data-assignment-id]');
  await assignment.first().waitFor();
  // The assignment is confirmed in words where the form is.
  assert.ok(await page.locator('#assign-message').isVisible(), 'a confirmation is shown');
  assert.match(await page.textContent('#assign-message'), /zh or z/);
  assert.match(await assignment.first().textContent(), new RegExp(`zh or z\\s*${localDate(3)}\\s*0\\s*0 / 2\\s*not yet`));
  // The printable report opens in a tab of its own: the child's pseudonym and the drill's contact sheet.
  // It is served under a policy that allows no script (http/security_headers.hpp): nothing on it may be refused.
  await page.context().addInitScript(() => {
    window.policyViolations = [];
    document.addEventListener('securitypolicyviolation', (e) => window.policyViolations.push(`${e.effectiveDirective} ${e.blockedURI}`));
  });
  const [report] = await Promise.all([page.context().waitForEvent('page'), page.click('#report-link')]);
  await report.waitForLoadState();
  assert.match(await report.textContent('h1'), /Progress report · 小明/);
  await report.waitForFunction(() => document.querySelector('img.sheet')?.naturalWidth > 0, null, { timeout: kPlayTimeout });
  const reportPolicy = (await report.context().request.get(report.url())).headers()['content-security-policy'];
  assert.match(reportPolicy ?? '', /^default-src 'none';/, 'the report\'s policy');
  assert.deepEqual(await report.evaluate(() => window.policyViolations), [], 'the report broke its policy');
  saveArtifact('records_report_1280.png', await report.screenshot({ fullPage: true }));
  await report.close();
});

test('the teacher issues a child code, shown once in two groups', async () => {
  const { page } = shared.teacher;
  await page.click('#issue-code');
  await page.locator('#code-panel').waitFor({ state: 'visible' });
  const code = (await page.textContent('#code-value')).trim();
  assert.match(code, /^[2-9A-HJKMNP-Z]{4}-[2-9A-HJKMNP-Z]{4}$/);
  assert.match(await page.textContent('#code-expires'), /Valid until \d{4}-\d\d-\d\d/);
  shared.code = code;
  // Beside it the link that signs a tablet in, and its QR code (drawn by npm uqr: an SVG of dark modules).
  shared.codeLink = await page.getAttribute('#code-link', 'href');
  assert.equal(shared.codeLink, `${env.server.url}/child.html#code=${code}`);
  const qr = await page.locator('#code-qr svg').evaluate((svg) => ({ box: svg.getBoundingClientRect().width, path: svg.querySelector('path')?.getAttribute('d')?.length }));
  assert.ok(qr.box >= 150 && qr.path > 1000, JSON.stringify(qr));
  saveArtifact('records_code_1280.png', await page.locator('#codes').screenshot());
  await page.click('#code-done');
  assert.equal(await page.textContent('#code-value'), '', 'the page forgets the code');
  // At a tablet's width the page reads without sideways scrolling.
  await page.setViewportSize({ width: 768, height: 1024 });
  await noSidewaysScroll(page);
  saveArtifact('records_child_768.png', await page.screenshot({ fullPage: true }));
  await page.locator('.lang-toggle button[data-lang="zh"]').click();
  assert.equal(await page.textContent('#records-title'), '错误记录');
  assert.match(await page.textContent('#records-table tbody'), /翘舌/);
  assert.match(await page.textContent('#child-analysis'), /目标 ↓ \/ 听成 →/);
  saveArtifact('records_child_768_zh.png', await page.screenshot({ fullPage: true }));
  await english(page);
  await page.setViewportSize({ width: 1280, height: 900 });
});

test('on the child’s tablet the code signs in, the assignment plays through to the done screen', async () => {
  const { page, context, problems } = await openPage(env.browser, `${env.server.url}/child.html`,
                                                     { width: 768, height: 1024, touch: true });
  page.setDefaultTimeout(kTimeout);
  await page.locator('#code-entry').waitFor({ state: 'visible' });
  assert.equal(await page.getAttribute('#staff-signin', 'href'), '/signin.html?next=%2Fchild.html');
  assert.equal(await page.evaluate(() => document.activeElement.id), 'code-input');
  // The page follows the browser's language; the test reads English.
  if (await page.evaluate(() => document.documentElement.lang) !== 'en') await page.locator('#lang').tap();
  await page.waitForFunction(() => document.querySelector('#code-title').textContent === 'Type the code from the teacher');
  await page.fill('#code-input', 'K7QM');
  await page.locator('#code-submit').tap();
  await page.waitForFunction(() => /has 8 letters and digits.*this one has 4/.test(document.querySelector('#code-message').textContent));
  // Typed as an adult might read it out: lower case, a space for the dash.
  await page.fill('#code-input', shared.code.toLowerCase().replace('-', ' '));
  await page.locator('#code-submit').tap();
  const card = page.locator('#mine-list button[data-assignment-id]');
  await card.first().waitFor({ state: 'visible' });
  assert.equal(await card.count(), 1);
  // A title for the child, not the teacher's drill name; nothing meant for staff (no "estimated targets").
  assert.match(await card.first().textContent(), /^Practice 1.*zī \/ zhī · zhī/);
  assert.doesNotMatch(await page.textContent('body'), /zh or z|estimated/);
  assert.equal(await card.first().locator('[data-progress]').getAttribute('aria-label'), '0 of 2 played');
  const layout = await page.evaluate(() => ({
    overflow: document.scrollingElement.scrollWidth - window.innerWidth,
    smallest: Math.min(...[...document.querySelectorAll('button')].filter((b) => b.offsetParent)
      .map((b) => Math.min(b.getBoundingClientRect().width, b.getBoundingClientRect().height))),
  }));
  assert.ok(layout.overflow <= 0 && layout.smallest >= 64, JSON.stringify(layout));
  saveArtifact('records_tablet_mine_768.png', await page.screenshot());

  // Steps: the pair once, zhī twice. Each step plays by itself; its play is logged when its clip(s) ended.
  const played = [];
  const logged = () => page.waitForResponse((r) => /\/api\/v1\/me\/assignments\/\d+\/plays$/.test(r.url()) &&
                                                   r.request().method() === 'POST', { timeout: kPlayTimeout });
  let next = logged();
  await card.first().tap();
  await page.locator('#drill').waitFor({ state: 'visible' });
  for (let step = 1; step <= 3; step++) {
    await page.waitForFunction((n) => document.getElementById('progress').textContent === `${n} / 3`, step);
    const response = await next;
    assert.equal(response.status(), 201);
    played.push(response.request().postDataJSON());
    if (step === 1) saveArtifact('records_tablet_pair_768.png', await page.screenshot());
    next = logged();
    await page.locator('#next').tap();
  }
  const complete = await next;
  assert.equal(complete.status(), 201);
  assert.deepEqual(complete.request().postDataJSON(), { event: 'complete' });
  assert.deepEqual(played, [{ event: 'play', item: 0 }, { event: 'play', item: 1 }, { event: 'play', item: 1 }]);
  await page.locator('#done').waitFor({ state: 'visible' });
  assert.equal(await page.textContent('#done h2'), 'Well done!');
  assert.ok(await page.locator('#done-mine').isVisible());
  saveArtifact('records_tablet_done_768.png', await page.screenshot());

  await page.locator('#done-mine').tap();
  await page.waitForSelector('#mine-list button[data-assignment-id][data-completed="true"]');
  assert.match(await page.textContent('#mine-list'), /★ done/);
  assert.deepEqual(unexpected(problems, [[401, '/api/v1/session']]), [], problems.join('\n'));
  await context.close();
});

test('the QR code’s link signs a second tablet in with the same code, and leaves no code in the address', async () => {
  const { page, context, problems } = await openPage(env.browser, shared.codeLink, { width: 768, height: 1024, touch: true });
  await page.locator('#mine-list button[data-assignment-id]').first().waitFor({ state: 'visible', timeout: kTimeout });
  assert.equal(new URL(page.url()).hash, '', 'the code is out of the address bar');
  // The page asks for a session first and hears 401 before it signs in with the code.
  assert.deepEqual(unexpected(problems, [[401, '/api/v1/session']]), [], problems.join('\n'));
  await context.close();
});

test('a child with more records than a page: the newest 50 first, older ones on request, the last date on the list', async () => {
  const { page, problems } = shared.teacher;
  const dates = Array.from({ length: 61 }, (_, i) => `2024-0${1 + (i % 3)}-${String(1 + (i % 28)).padStart(2, '0')}`);
  const childId = await page.evaluate(async (days) => {
    const post = async (url, body) => (await fetch(url, { method: 'POST', headers: { 'Content-Type': 'application/json' },
                                                          body: JSON.stringify(body) })).json();
    const { child } = await post('/api/v1/children', { pseudonym: '多记', birth_year: 2019, hearing: 'none',
                                                       consent: { given_by: 'parent', date: '2024-01-01' } });
    for (const date of days) await post(`/api/v1/children/${child.id}/records`, { target: 'zhi1', produced: 'zi1', date });
    return child.id;
  }, dates);
  const newest = [...dates].sort().at(-1);
  await page.goto(`${env.server.url}/teacher.html`);
  await page.waitForSelector('#children-table[data-summaries="loaded"]', { timeout: kTimeout });
  assert.match(await page.textContent(`#children-table tr[data-child-id="${childId}"]`), new RegExp(newest),
               'the list shows the last record\'s date from a page of one');

  await page.goto(`${env.server.url}/record.html?child=${childId}`);
  await page.waitForSelector('body[data-ready="true"]');
  await english(page);
  const rows = page.locator('#records-table tbody tr[data-record-id]');
  assert.equal(await rows.count(), 50, 'one page');
  assert.equal(await rows.first().locator('td').first().textContent(), newest, 'newest first');
  assert.ok(await page.locator('#records-more').isVisible());
  assert.match(await page.textContent('#records-shown'), /50 records shown/);
  await page.click('#records-more');
  await page.waitForFunction(() => document.querySelectorAll('#records-table tbody tr[data-record-id]').length === 61, null, { timeout: kTimeout });
  assert.ok(await page.locator('#records-more-row').isHidden(), 'no older records left');
  const shown = await rows.evaluateAll((trs) => trs.map((tr) => tr.querySelector('td').textContent));
  assert.deepEqual(shown, [...dates].sort().reverse(), 'every record once, newest first');
  saveArtifact('records_paged.png', await page.locator('#records').screenshot());
  assert.equal(await page.evaluate(async (id) => (await fetch(`/api/v1/children/${id}`, { method: 'DELETE' })).status, childId), 204);
  assert.deepEqual(unexpected(problems, [[401, '/api/v1/session'], [409, /^\/api\/v1\/drills\/\d+$/]]), [], problems.join('\n'));
});

test('the teacher sees the assignment completed with its plays, cannot delete the assigned drill, exports and erases', async () => {
  const { page, problems, context } = shared.teacher;
  await page.goto(`${env.server.url}/record.html?child=${shared.childId}`);
  await page.waitForSelector('body[data-ready="true"]');
  const row = page.locator(`#assignments-table tbody tr[data-assignment-id]`).first();
  await row.waitFor();
  assert.equal(await row.getAttribute('data-completed'), 'true');
  assert.equal(await row.locator('[data-plays]').getAttribute('data-plays'), '3');
  assert.match(await row.locator('[data-items-played]').textContent(), /2 \/ 2/);
  assert.match(await row.textContent(), /✓ \d{4}-\d\d-\d\d/);

  // Export: one JSON document with the records and the audio.
  const [download] = await Promise.all([page.waitForEvent('download', { timeout: kTimeout }), page.click('#export')]);
  assert.match(download.suggestedFilename(), new RegExp(`^fayin-child-${shared.childId}-\\d{4}-\\d\\d-\\d\\d\\.json$`));
  const exported = JSON.parse(readFileSync(await download.path(), 'utf8'));
  assert.match(JSON.stringify(exported), /zhi1/);

  // A drill of ten distinct texts among pairs and repeats has a thumbnail per four of them, in the drill's order,
  // all loaded: together they cover every text (the printed report draws the same groups).
  const tenItems = [['ba1', 'pa1'], ['ma1', ''], ['ba1', ''], ['fa1', 'da1'], ['ta1', ''], ['na1', 'la1'], ['pa1', 'ma1'],
                    ['ga1', ''], ['ka1', 'ba1']].map(([text, pair_with]) => ({ text, pair_with }));
  const tenId = await page.evaluate(async (items) => {
    const r = await fetch('/api/v1/drills', { method: 'POST', headers: { 'Content-Type': 'application/json' },
                                              body: JSON.stringify({ name: 'ten texts', items }) });
    return (await r.json()).drill.id;
  }, tenItems);

  // The drill is still assigned: the server's 409 is said plainly.
  await page.goto(`${env.server.url}/drills.html`);
  await page.waitForSelector('body[data-ready="true"]');
  await page.waitForFunction((id) => {
    const imgs = [...document.querySelectorAll(`#drills-table tr[data-drill-id="${id}"] img.drill-sheet`)];
    return imgs.length === 3 && imgs.every((img) => img.classList.contains('is-loaded') && img.naturalWidth > 0);
  }, tenId, { timeout: kPlayTimeout });
  const groups = await page.locator(`#drills-table tr[data-drill-id="${tenId}"] img.drill-sheet`)
    .evaluateAll((imgs) => imgs.map((img) => img.dataset.text));
  assert.deepEqual(groups, ['ba1 pa1 ma1 fa1', 'da1 ta1 na1 la1', 'ga1 ka1']);
  assert.deepEqual(groups.join(' ').split(' ').sort(), [...new Set(tenItems.flatMap((x) => [x.text, x.pair_with]).filter(Boolean))].sort(),
                   'every text of the drill in a thumbnail');
  // Each thumbnail opens its sheet at full size; the sheets' clips together hold one syllable per distinct text of
  // the drill, and the sheets draw a labelled panel per phoneme of those clips: the label strips counted in the
  // PNGs (server/render/sheet.hpp: 8 columns of 240 px and 2 px gutters, a 22 px strip above each 180 px panel,
  // the strips' colour f2f4f7) are the clips' phonemes, 20 for the ten texts (an initial and a final each).
  const sheets = await page.locator(`#drills-table tr[data-drill-id="${tenId}"] a.drill-sheet-link`).evaluateAll((as) => as.map((a) => a.href));
  assert.equal(sheets.length, 3);
  const covered = await page.evaluate(async (urls) => {
    let syllables = 0;
    let phonemes = 0;
    let panels = 0;
    for (const url of urls) {
      const png = await fetch(url);
      if (png.headers.get('Content-Type') !== 'image/png') return { syllables: -1 };
      const image = await createImageBitmap(await png.blob());
      const canvas = new OffscreenCanvas(image.width, image.height);
      const g = canvas.getContext('2d');
      g.drawImage(image, 0, 0);
      const rowHeight = 22 + 180 + 2;
      for (let y = 2 + 1; y < image.height; y += rowHeight) {
        for (let x = 2 + 1; x < image.width; x += 240 + 2) {
          const [r, gr, b] = g.getImageData(x, y, 1, 1).data;
          if (r === 0xf2 && gr === 0xf4 && b === 0xf7) panels++;
        }
      }
      const clip = await (await fetch(url.replace(/\/sheet\.png$/, ''))).json();
      syllables += clip.syllables.length;
      phonemes += clip.phonemes.filter((p) => p.phoneme !== 'sil').length;
    }
    return { syllables, phonemes, panels };
  }, sheets);
  console.log(`drill sheets: ${JSON.stringify(covered)}`);
  assert.equal(covered.syllables, 10, 'the sheets cover the ten texts');
  assert.equal(covered.phonemes, 20, 'two phonemes in each of the ten texts');
  assert.equal(covered.panels, covered.phonemes, 'a labelled panel per phoneme of the ten texts');
  assert.equal(await page.locator(`#drills-table tr[data-drill-id="${shared.drillId}"] img.drill-sheet`).count(), 1,
               'a drill of at most four texts has one thumbnail');
  assert.equal(await page.evaluate(async (id) => (await fetch(`/api/v1/drills/${id}`, { method: 'DELETE' })).status, tenId), 204);
  const remove = page.locator(`#drills-table tr[data-drill-id="${shared.drillId}"] button.rec-delete`);
  await remove.click();
  await remove.click();
  await page.waitForFunction(() => /still assigned to a child/.test(document.querySelector('#drills-message').textContent));

  // Proposed from the child's errors: the editor opens with the confused pair, nothing stored yet.
  await page.goto(`${env.server.url}/record.html?child=${shared.childId}`);
  await page.waitForSelector('body[data-ready="true"]');
  await page.click('#propose');
  await page.waitForURL(new RegExp(`/drills\\.html\\?proposed=${shared.childId}$`));
  await page.waitForSelector('body[data-ready="true"]');
  assert.match(await page.textContent('#editor-origin'), /Proposed from the errors of 小明/);
  const proposed = page.locator('#drill-items li.drill-item').first();
  assert.equal(await proposed.getAttribute('data-kind'), 'pair');
  const texts = await proposed.locator('input.drill-text').evaluateAll((inputs) => inputs.map((x) => x.value).sort());
  assert.deepEqual(texts, ['zhī', 'zī'], 'the texts tone-marked, as the teacher reads them');
  assert.match(await page.inputValue('#drill-name'), /^Proposed: (zhī \/ zī|zī \/ zhī)$/,
               'named for its first item, and for no child (a saved drill outlives an erased child)');
  assert.equal(await page.locator('#drills-table tbody tr[data-drill-id]').count(), 1, 'a proposal is not stored');

  // Erasing needs the pseudonym typed; then the child is gone.
  await page.goto(`${env.server.url}/record.html?child=${shared.childId}`);
  await page.waitForSelector('body[data-ready="true"]');
  assert.ok(await page.locator('#erase-submit').isDisabled());
  await page.fill('#erase-confirm', '小');
  assert.ok(await page.locator('#erase-submit').isDisabled());
  await page.fill('#erase-confirm', kChild);
  await page.click('#erase-submit');
  await page.waitForURL(/\/teacher\.html$/);
  await page.waitForSelector('body[data-ready="true"]');
  assert.match(await page.textContent('#children-table tbody'), /No children yet/);

  assert.deepEqual(unexpected(problems, [[401, '/api/v1/session'], [409, /^\/api\/v1\/drills\/\d+$/]]), [], problems.join('\n'));
  await context.close();
});
