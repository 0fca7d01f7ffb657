// Record and compare end to end in Debian's headless Chromium with its fake microphone (a beep; FAKE_MEDIA_ARGS)
// against a real server: a teacher gives a child a drill and a code; on the child's tablet (768×1024, touch) the
// child watches an item, taps Say it and Stop, the recording is stored as an attempt and played back after the
// model; on the child's page the teacher sees the attempt, plays it, and turns it into an error record in one step,
// which the records table and the heatmap then show. Screenshots: attempts_child.png, attempts_teacher.png.
import assert from 'node:assert/strict';
import { test } from 'node:test';

import { FAKE_MEDIA_ARGS, openPage, saveArtifact, serverAndBrowser, unexpected } from './harness.mjs';

const env = serverAndBrowser(FAKE_MEDIA_ARGS);
const kTimeout = 60000;
const shared = { teacher: null, childId: null, attempt: null, second: null };

// The teacher's page (signed in) makes what the child needs through the API, as the pages do: a child, a drill of
// zhī (a pair with zī) and shì, its assignment, and a code; resolves with the child's id and the code.
async function prepare(page) {
  return page.evaluate(async () => {
    const call = async (method, path, body) => {
      const r = await fetch(path, { method, headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(body) });
      const data = await r.json();
      if (!r.ok) throw new Error(`${method} ${path}: ${r.status} ${JSON.stringify(data)}`);
      return data;
    };
    const { child } = await call('POST', '/api/v1/children', {
      pseudonym: '小红', birth_year: 2019, hearing: 'cochlear_implant', consent: { given_by: 'parent', date: '2024-01-15' },
    });
    const { drill } = await call('POST', '/api/v1/drills', { name: 'zh', items: [{ text: 'zhi1', pair_with: 'zi1' }, { text: 'shi4' }] });
    await call('POST', `/api/v1/children/${child.id}/assignments`, { drill_id: drill.id, due_date: '2099-12-31' });
    const { code } = await call('POST', `/api/v1/children/${child.id}/codes`);
    return { childId: child.id, code };
  });
}

// Everything that should be on a 768×1024 screen without scrolling: the word, both views, the speeds, the actions and
// the record-and-compare buttons; and no button smaller than 64 px.
async function expectOnScreen(page) {
  const layout = await page.evaluate(() => {
    const box = (el) => el.getBoundingClientRect();
    const wanted = ['#word', '#views', '.child-speeds', '#repeat', '#next', '#record', '#compare', '#discard'];
    return {
      innerHeight: window.innerHeight, innerWidth: window.innerWidth, scrollWidth: document.scrollingElement.scrollWidth,
      scrollHeight: document.scrollingElement.scrollHeight,
      tops: Object.fromEntries(wanted.map((s) => [s, Math.round(box(document.querySelector(s)).top)])),
      bottoms: Object.fromEntries(wanted.map((s) => [s, Math.round(box(document.querySelector(s)).bottom)])),
      smallest: Math.min(...[...document.querySelectorAll('button')].filter((b) => b.offsetParent)
        .map((b) => Math.min(box(b).width, box(b).height))),
    };
  });
  console.log(JSON.stringify(layout));
  assert.ok(layout.scrollHeight <= layout.innerHeight, `the page is ${layout.scrollHeight} px tall in a ${layout.innerHeight} px screen`);
  for (const [what, top] of Object.entries(layout.tops)) assert.ok(top >= 0, `${what} starts at ${top} px, above the screen`);
  for (const [what, bottom] of Object.entries(layout.bottoms))
    assert.ok(bottom <= layout.innerHeight, `${what} ends at ${bottom} px, below the ${layout.innerHeight} px screen`);
  assert.ok(layout.scrollWidth <= layout.innerWidth, `page is ${layout.scrollWidth} px wide in a ${layout.innerWidth} px screen`);
  assert.ok(layout.smallest >= 64, `a button is only ${layout.smallest} px`);
}

test('a teacher prepares a child with an assigned drill and a code', async () => {
  const { page, context, problems } = await openPage(env.browser, `${env.server.url}/teacher.html`,
                                                     { signIn: { server: env.server, role: 'teacher', name: 'ms.wang' } });
  Object.assign(shared, await prepare(page));
  assert.ok(shared.childId > 0);
  assert.deepEqual(problems, []);
  await context.close();
});

test('on the tablet the child records itself saying zhī and hears the model, then itself', async () => {
  const { page, context, problems } = await openPage(env.browser, `${env.server.url}/child.html#code=${shared.code}`,
                                                     { width: 768, height: 1024, touch: true });
  await page.locator('#mine-list button[data-assignment-id]').first().tap({ timeout: kTimeout });
  await page.waitForFunction(() => !document.getElementById('drill').hidden, null, { timeout: kTimeout });
  await page.locator('#say').waitFor({ state: 'visible' });
  assert.equal(await page.locator('#compare').isDisabled(), true, 'nothing to compare before a recording');
  // The item plays first (the child watches); then Say it.
  await page.waitForFunction(() => window.fayin?.players?.[0]?.stats.framesDrawn > 2, null, { timeout: kTimeout });
  await page.locator('#record').tap();
  await page.waitForFunction(() => document.getElementById('record').getAttribute('aria-pressed') === 'true', null, { timeout: kTimeout });
  // The fake microphone's beep for a second and a half (a length to record, not a deadline: nothing is timed).
  await page.waitForTimeout(1500);
  const uploaded = page.waitForResponse((r) => /\/api\/v1\/me\/assignments\/\d+\/attempts\?item=0&which=0$/.test(r.url()), { timeout: kTimeout });
  const playedBack = page.waitForResponse((r) => /\/api\/v1\/me\/attempts\/\d+\/audio$/.test(r.url()), { timeout: kTimeout });
  await page.locator('#record').tap();
  const upload = await uploaded;
  assert.equal(upload.status(), 201, await upload.text());
  const { attempt } = await upload.json();
  console.log(`attempt: ${JSON.stringify(attempt)}`);
  assert.equal(attempt.text, 'zhi1');
  assert.equal(attempt.item, 0);
  assert.ok(attempt.duration_ms >= 300 && attempt.duration_ms <= 5000, `${attempt.duration_ms} ms recorded`);
  const samples = (attempt.bytes - 44) / 2;
  assert.equal(Math.floor((samples * 1000) / 16000), attempt.duration_ms, 'a 44-byte header and 16 kHz 16-bit mono samples');
  shared.attempt = attempt;
  // The model plays first (its step lit), then the child's own recording, fetched from the server.
  await page.waitForFunction(() => document.getElementById('compare-steps').dataset.step === 'model', null, { timeout: kTimeout });
  const back = await playedBack;
  assert.equal(back.status(), 200);
  assert.equal(back.headers()['content-type'], 'audio/wav');
  assert.equal((await back.body()).length, attempt.bytes, 'the same bytes came back');
  await page.waitForFunction(() => document.getElementById('compare-steps').dataset.step === 'done', null, { timeout: kTimeout });
  assert.equal(await page.locator('#compare').isDisabled(), false, 'Listen plays both again');
  await expectOnScreen(page);
  saveArtifact('attempts_child.png', await page.screenshot());

  // Listen again: the model and then the attempt once more.
  const again = page.waitForResponse((r) => r.url().endsWith(`/api/v1/me/attempts/${attempt.id}/audio`), { timeout: kTimeout });
  await page.locator('#compare').tap();
  await page.waitForFunction(() => document.getElementById('compare-steps').dataset.step === 'model', null, { timeout: kTimeout });
  assert.equal((await again).status(), 200);
  await page.waitForFunction(() => document.getElementById('compare-steps').dataset.step === 'done', null, { timeout: kTimeout });

  // A pair: the card Say it records is marked, the first until the child taps the other; then Say it records that one.
  const cards = page.locator('#word button.child-text');
  const chosen = () => cards.evaluateAll((cs) => cs.map((c) => `${c.dataset.text}:${c.classList.contains('is-chosen')}:${c.getAttribute('aria-pressed')}`));
  assert.deepEqual(await chosen(), ['zhī:true:true', 'zī:false:false'], 'Say it records the first card, and it is marked');
  await cards.nth(1).tap();
  assert.deepEqual(await chosen(), ['zhī:false:false', 'zī:true:true'], 'the tapped card is the one marked now');
  const record = async (which) => {
    await page.locator('#record').tap();
    await page.waitForFunction(() => document.getElementById('record').getAttribute('aria-pressed') === 'true', null, { timeout: kTimeout });
    await page.waitForTimeout(1000);
    const sent = page.waitForResponse((r) => new RegExp(`/attempts\\?item=0&which=${which}$`).test(r.url()), { timeout: kTimeout });
    await page.locator('#record').tap();
    const answer = await sent;
    assert.equal(answer.status(), 201, await answer.text());
    return (await answer.json()).attempt;
  };
  const discarded = await record(1);
  assert.equal(discarded.text, 'zi1', 'the marked card\'s text');
  await page.waitForFunction(() => !document.getElementById('discard').disabled, null, { timeout: kTimeout });
  // The child takes it back: deleted on the server, nothing left to compare, Say it again.
  const deleted = page.waitForResponse((r) => r.url().endsWith(`/api/v1/me/attempts/${discarded.id}`) && r.request().method() === 'DELETE',
                                       { timeout: kTimeout });
  await page.locator('#discard').tap();
  assert.equal((await deleted).status(), 204);
  await page.waitForFunction(() => document.getElementById('compare').disabled && document.getElementById('discard').disabled, null,
                             { timeout: kTimeout });
  assert.match(await page.textContent('#status'), /删掉了|Deleted/);
  shared.second = await record(1);
  await page.waitForFunction(() => document.getElementById('compare-steps').dataset.step === 'done', null, { timeout: kTimeout });
  await expectOnScreen(page);
  saveArtifact('attempts_child_pair.png', await page.screenshot());
  // The tablet turned: in landscape the right column holds the same buttons, all on the screen.
  await page.setViewportSize({ width: 1024, height: 768 });
  await expectOnScreen(page);
  saveArtifact('attempts_child_landscape.png', await page.screenshot());
  // The page asks for a session first and hears 401 before it signs in with the code.
  assert.deepEqual(unexpected(problems, [[401, '/api/v1/session']]), [], problems.join('\n'));
  await context.close();
});

test('the teacher sees the attempt, plays it and makes an error record of it in one step', async () => {
  const { page, context, problems } = await openPage(env.browser, `${env.server.url}/record.html?child=${shared.childId}`,
                                                     { signIn: { server: env.server, role: 'teacher', name: 'ms.wang' } });
  await page.waitForFunction(() => document.body.dataset.ready === 'true', null, { timeout: kTimeout });
  await page.locator('.lang-toggle button[data-lang="en"]').click();
  const row = page.locator(`#attempts-table tr[data-attempt-id="${shared.attempt.id}"]`);
  await row.waitFor({ state: 'visible' });
  assert.equal(await page.locator('#attempts-table tbody tr').count(), 2, 'the first and the kept second; not the one taken back');
  assert.match(await row.textContent(), /zhī/);
  // Play: the browser fetches the WAV with the session cookie and plays it through.
  await row.locator('.rec-play').click();
  // It may have started, or even ended (1.6 s), before this runs: either counts as played; say why if neither comes.
  const played = await row.locator('audio').evaluate((audio) => new Promise((resolve) => {
    const done = () => resolve({ duration: audio.duration, error: null });
    if (audio.ended || (!audio.paused && audio.currentTime > 0)) return done();
    audio.addEventListener('playing', done, { once: true });
    audio.addEventListener('ended', done, { once: true });
    audio.addEventListener('error', () => resolve({ duration: 0, error: audio.error?.code }), { once: true });
    setTimeout(() => resolve({ duration: audio.duration, error: `neither playing nor ended in 30 s: paused ${audio.paused}, ` +
      `at ${audio.currentTime} s, readyState ${audio.readyState}` }), 30000);
  }));
  console.log(`teacher played: ${JSON.stringify(played)}`);
  assert.equal(played.error, null);
  assert.ok(Math.abs(played.duration * 1000 - shared.attempt.duration_ms) < 50, `${played.duration} s of ${shared.attempt.duration_ms} ms`);
  await page.locator('#attempts').scrollIntoViewIfNeeded();
  saveArtifact('attempts_teacher.png', await page.locator('#attempts').screenshot());

  // What was heard: zī. One press makes the record, with the attempt's recording.
  await row.locator('input.rec-heard').fill('zi1');
  const made = page.waitForResponse((r) => r.url().endsWith(`/attempts/${shared.attempt.id}/record`), { timeout: kTimeout });
  await row.locator('.rec-make-record').click();
  const answer = await made;
  assert.equal(answer.status(), 201, await answer.text());
  const { record } = await answer.json();
  assert.equal(record.target, 'zhi1');
  assert.equal(record.produced, 'zi1');
  assert.deepEqual(record.kinds, ['retroflex']);
  assert.equal(record.audio_bytes, shared.attempt.bytes);
  await page.waitForFunction(() => /Error record made: zhī heard as zī, with the recording/.test(document.getElementById('attempts-status').textContent));
  assert.match(await row.textContent(), /zī.*Error record made/, 'the row shows what was heard');
  const recordRow = page.locator(`#records-table tr[data-record-id="${record.id}"]`);
  await recordRow.waitFor({ state: 'visible' });
  assert.match(await recordRow.textContent(), /zhī.*zī/);
  assert.equal(await recordRow.locator('.rec-play').count(), 1, 'the record plays the recording');
  // The heatmap counts it: zh heard as z.
  await page.waitForFunction(() => [...document.querySelectorAll('#child-analysis td[data-target="zh"][data-produced="z"]')]
    .some((cell) => cell.textContent.trim() === '1'), null, { timeout: kTimeout });
  saveArtifact('attempts_teacher_done.png', await page.locator('#attempts').screenshot());

  // The printable report lists both attempts, the one made into a record with what was heard.
  const report = await context.newPage();
  await report.goto(`${env.server.url}/api/v1/children/${shared.childId}/report.html`, { timeout: 2 * kTimeout });
  const listed = report.locator('section.attempts');
  assert.match(await listed.locator('.attempt-count').textContent(), /^2 条录音 spoken attempts, 1 条已成为错误记录 made into error records$/);
  assert.deepEqual(await listed.locator('tbody tr').evaluateAll((trs) => trs.map((tr) => [...tr.cells].slice(1).map((td) => td.textContent))),
                   [['zī', `${(shared.second.duration_ms / 1000).toFixed(1)} s`, '未听 not reviewed yet'],
                    ['zhī', `${(shared.attempt.duration_ms / 1000).toFixed(1)} s`, 'zī']]);
  saveArtifact('attempts_report.png', await listed.screenshot());
  await report.close();

  // The teacher deletes the second attempt (press, then press again to confirm): gone from the page and the server.
  const second = page.locator(`#attempts-table tr[data-attempt-id="${shared.second.id}"]`);
  assert.match(await second.textContent(), /zī/);
  const removed = page.waitForResponse((r) => r.url().endsWith(`/attempts/${shared.second.id}`) && r.request().method() === 'DELETE',
                                       { timeout: kTimeout });
  await second.locator('.rec-delete-attempt').click();
  await second.locator('.rec-delete-attempt').click();
  assert.equal((await removed).status(), 204);
  await second.waitFor({ state: 'detached', timeout: kTimeout });
  const left = await page.evaluate(async (id) => (await (await fetch(`/api/v1/children/${id}/attempts`)).json()).attempts.map((a) => a.id),
                                   shared.childId);
  assert.deepEqual(left, [shared.attempt.id]);
  assert.deepEqual(problems, []);
  await context.close();
});
