// Texts typed in Hanzi read as typed, then in tone marks, on every page a person reads (docs/records.md, "Texts typed
// in Hanzi"), in Debian's headless Chromium against a real server: the teacher types a drill of 知道 / 资道 in the
// editor; the drill list shows "知道 zhī dào / 资道 zī dào" under its name and the editor, opened again, the
// characters with the pinyin they were read as; an error record typed 知道 reads "知道 zhī dào" in the records table;
// the child's tablet shows 知道 big on its card and in the assignment's preview; the child's attempt at 资道 and the
// record made of it read in Hanzi on the child's page, also when that record is pages back (read by its id, not
// "–"); the printable report reads them too; the drill sheet is made of the characters as typed; a mixed text
// (你好 ma5) reads "你好 nǐ hǎo ma"; the proposed drill opens with the characters; a perception test's rater is told
// them. Screenshots: hanzi_*.png.
import assert from 'node:assert/strict';
import { test } from 'node:test';

import { openPage, saveArtifact, serverAndBrowser, toneWav, unexpected } from './harness.mjs';

const env = serverAndBrowser();
const kTimeout = 60000;
const shared = { teacher: null, childId: null, drillId: null, code: null };

async function english(page) {
  await page.locator('.lang-toggle button[data-lang="en"]').click();
}

// The problems of a page less the requests the browser cancelled when the test went on to the next page
// (net::ERR_ABORTED: a thumbnail's clip or picture, the child page's assignments, the rater's next trial; fresh-clone
// CI runs failed on each). A request the server failed shows otherwise: its status, or a reset connection.
function withoutLeftPictures(problems) {
  return problems.filter((p) => !/^request failed: .* net::ERR_ABORTED$/.test(p));
}

// A call of the signed-in page's session; throws on a refusal.
async function api(page, method, path, body) {
  return page.evaluate(async ({ method, path, body }) => {
    const r = await fetch(path, { method, headers: { 'Content-Type': 'application/json' }, body: body === undefined ? undefined : JSON.stringify(body) });
    const data = await r.json();
    if (!r.ok) throw new Error(`${method} ${path}: ${r.status} ${JSON.stringify(data)}`);
    return data;
  }, { method, path, body });
}

test('the teacher types a drill in Hanzi: the list and the editor read it as typed', async () => {
  const opened = await openPage(env.browser, `${env.server.url}/teacher.html`,
                                { signIn: { server: env.server, role: 'teacher', name: 'ms.zhao' } });
  shared.teacher = opened;
  const { page } = opened;
  page.setDefaultTimeout(kTimeout);
  const { child } = await api(page, 'POST', '/api/v1/children', {
    pseudonym: '小华', birth_year: 2019, hearing: 'hearing_aid', consent: { given_by: 'parent', date: '2024-01-15' },
  });
  shared.childId = child.id;

  await page.goto(`${env.server.url}/drills.html`);
  await page.waitForSelector('body[data-ready="true"]');
  await english(page);
  await page.fill('#drill-name', 'words');
  await page.click('#add-pair');
  const item = page.locator('#drill-items li.drill-item').first();
  await item.locator('input.drill-text').nth(0).fill('知道');
  await item.locator('input.drill-text').nth(1).fill('资道');
  await page.click('#add-item');
  await page.locator('#drill-items li.drill-item').nth(1).locator('input.drill-text').fill('zhi1');
  const saved = page.waitForResponse((r) => r.url().endsWith('/api/v1/drills') && r.request().method() === 'POST');
  await page.click('#drill-save');
  const { drill } = await (await saved).json();
  assert.equal((await saved).status(), 201);
  assert.deepEqual(drill.items[0], { text: 'zhi1 dao4', pair_with: 'zi1 dao4', repetitions: 1, hanzi: '知道', pair_hanzi: '资道' });
  shared.drillId = drill.id;

  const row = page.locator(`#drills-table tbody tr[data-drill-id="${drill.id}"]`);
  await row.waitFor();
  assert.equal(await row.locator('.drill-list-texts').textContent(), '知道 zhī dào / 资道 zī dào · zhī');
  // Its contact sheet's thumbnail is titled so too, and its clip is made of the characters as typed, so that the
  // sheet the server draws labels its columns 知 zhī, 道 dào, 资 zī (docs/records.md).
  const thumbnail = row.locator('img.drill-sheet');
  assert.equal(await thumbnail.getAttribute('title'), '知道 zhī dào · 资道 zī dào · zhī');
  assert.equal(await thumbnail.getAttribute('data-text'), '知道 资道 zhi1');
  await page.waitForFunction((id) => document.querySelector(`#drills-table tr[data-drill-id="${id}"] img.drill-sheet`)?.classList.contains('is-loaded'),
                             drill.id, { timeout: kTimeout });
  const sheet = await page.evaluate(async (src) => {
    const r = await fetch(src);
    return { status: r.status, type: r.headers.get('Content-Type'), bytes: [...new Uint8Array(await r.arrayBuffer())] };
  }, await thumbnail.getAttribute('src'));
  assert.equal(sheet.status, 200);
  assert.equal(sheet.type, 'image/png');
  saveArtifact('hanzi_drill_sheet.png', Buffer.from(sheet.bytes));
  const clip = await api(page, 'POST', '/api/v1/clips', { text: '知道 资道 zhi1' });
  assert.deepEqual(clip.syllables.map((x) => x.pinyin), ['zhi1', 'dao4', 'zi1', 'dao4', 'zhi1'], 'read as the items were saved');
  assert.deepEqual(clip.syllables.map((x) => x.source), ['知', '道', '资', '道', 'zhi1']);
  // The editor holds the saved drill: the characters as typed (saving again keeps them), the reading beside them.
  const inputs = page.locator('#drill-items li.drill-item').first().locator('input.drill-text');
  assert.deepEqual(await inputs.evaluateAll((xs) => xs.map((x) => x.value)), ['知道', '资道']);
  assert.deepEqual(await page.locator('#drill-items li.drill-item').first().locator('.drill-reading').allTextContents(), ['zhī dào', 'zī dào']);
  assert.equal(await page.locator('#drill-items li.drill-item').nth(1).locator('input.drill-text').inputValue(), 'zhī');
  saveArtifact('hanzi_drills.png', await page.screenshot({ fullPage: true }));

  // Opened again from the list after a reload: the same.
  await page.reload();
  await page.waitForSelector('body[data-ready="true"]');
  await page.locator(`#drills-table tbody tr[data-drill-id="${drill.id}"] button`).first().click();
  await page.waitForFunction(() => document.querySelector('#drill-items li.drill-item input.drill-text')?.value === '知道');
  const again = page.waitForResponse((r) => /\/api\/v1\/drills\/\d+$/.test(r.url()) && r.request().method() === 'PUT');
  await page.click('#drill-save');
  assert.equal((await (await again).json()).drill.items[0].hanzi, '知道', 'saved again, the characters stay');

  await api(page, 'POST', `/api/v1/children/${child.id}/assignments`, { drill_id: drill.id, due_date: '2099-12-31' });
  shared.code = (await api(page, 'POST', `/api/v1/children/${child.id}/codes`)).code;
});

test('the child’s tablet shows the characters the teacher typed', async () => {
  const { page, context, problems } = await openPage(env.browser, `${env.server.url}/child.html#code=${shared.code}`,
                                                     { width: 768, height: 1024, touch: true });
  const card = page.locator('#mine-list button[data-assignment-id]').first();
  await card.waitFor({ state: 'visible', timeout: kTimeout });
  const assignment = Number(await card.getAttribute('data-assignment-id'));
  assert.match(await card.locator('.child-choice-texts').textContent(), /^知道 zhī dào \/ 资道 zī dào · zhī$/);
  await card.tap();
  await page.waitForFunction(() => !document.getElementById('drill').hidden, null, { timeout: kTimeout });
  assert.deepEqual(await page.locator('#word .child-hanzi').allTextContents(), ['知道', '资道']);
  assert.deepEqual(await page.locator('#word .child-pinyin').allTextContents(), ['zhī dào', 'zī dào']);
  saveArtifact('hanzi_child_768x1024.png', await page.screenshot());

  // The child says the pair's second text (which=1), uploaded as Say it uploads it (tests/web/attempts.test.mjs
  // records through the fake microphone; here the WAV is made by the test).
  const uploaded = await page.evaluate(async ({ id, bytes }) => {
    const r = await fetch(`/api/v1/me/assignments/${id}/attempts?item=0&which=1`, {
      method: 'POST', headers: { 'Content-Type': 'audio/wav' }, body: new Uint8Array(bytes),
    });
    return { status: r.status, body: await r.json() };
  }, { id: assignment, bytes: [...toneWav(0.7)] });
  assert.equal(uploaded.status, 201, JSON.stringify(uploaded.body));
  assert.equal(uploaded.body.attempt.text, 'zi1 dao4');
  assert.equal(uploaded.body.attempt.hanzi, '资道');
  assert.deepEqual(unexpected(problems, [[401, '/api/v1/session']]), [], problems.join('\n'));
  await context.close();
});

test('the child’s page reads records and attempts in Hanzi, and an attempt’s record pages back by its id', async () => {
  const { page, problems } = shared.teacher;
  const base = `/api/v1/children/${shared.childId}`;
  // The attempt becomes a record first (dated today, the attempt's day); then 50 records of today come after it, so
  // that it is on the second page of the newest-first list, which the page does not load.
  const { attempts } = await api(page, 'GET', `${base}/attempts`);
  assert.equal(attempts.length, 1);
  const made = await api(page, 'POST', `${base}/attempts/${attempts[0].id}/record`, { produced: '知道' });
  assert.equal(made.record.target_hanzi, '资道');
  assert.equal(made.record.produced_hanzi, '知道');
  await page.evaluate(async (url) => {
    for (let i = 0; i < 50; i++) {
      const r = await fetch(url, { method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify({ target: 'shi4', produced: 'si4' }) });
      await r.text();  // the whole answer, so that the next navigation aborts none
    }
  }, `${base}/records`);

  await page.goto(`${env.server.url}/record.html?child=${shared.childId}`);
  const fetched = page.waitForResponse((r) => r.url().endsWith(`${base}/records/${made.record.id}`) && r.request().method() === 'GET');
  await page.waitForSelector('body[data-ready="true"]');
  await english(page);
  assert.equal(await page.locator(`#records-table tbody tr[data-record-id="${made.record.id}"]`).count(), 0, 'not on the first page');
  assert.equal((await fetched).status(), 200);
  const attemptRow = page.locator(`#attempts-table tbody tr[data-attempt-id="${attempts[0].id}"]`);
  await page.waitForFunction((id) => /知道 zhī dào/.test(document.querySelector(`#attempts-table tr[data-attempt-id="${id}"]`)?.textContent ?? ''),
                             attempts[0].id, { timeout: kTimeout });
  const cells = await attemptRow.locator('td').allTextContents();
  assert.equal(cells[1], '资道 zī dào', 'the target as typed');
  assert.equal(cells[4], '知道 zhī dào', 'what was heard, read by the record\'s id');
  assert.doesNotMatch(cells[4], /–/);

  // A record typed in Hanzi in the form reads so in the table and the message.
  await page.fill('#record-target', '知道');
  await page.fill('#record-produced', 'zi1 dao4');
  await page.click('#record-submit');
  await page.waitForFunction(() => /Saved: 知道 zhī dào heard as zī dào/.test(document.querySelector('#record-status').textContent), null,
                             { timeout: kTimeout });
  const newest = page.locator('#records-table tbody tr[data-record-id]').first();
  const cellsOfNewest = await newest.locator('td').allTextContents();
  assert.equal(cellsOfNewest[1], '知道 zhī dào');
  assert.equal(cellsOfNewest[2], 'zī dào');
  assert.equal(await newest.locator('td').nth(1).locator('.fy-hanzi').getAttribute('lang'), 'zh-CN');
  saveArtifact('hanzi_record_page.png', await page.screenshot({ fullPage: true }));
  saveArtifact('hanzi_records_newest.png', await newest.screenshot());
  // The analysis's fallible texts and pairs carry the Hanzi the records typed them in (one way only).
  await page.waitForFunction(() => /知道 zhī dào/.test(document.querySelector('#analysis .fy-fallible')?.textContent ?? ''), null,
                             { timeout: kTimeout });
  assert.match(await page.textContent('#analysis .fy-pairs'), /知道 zhī dào \/ 资道 zī dào/);
  saveArtifact('hanzi_analysis.png', await page.locator('#analysis').screenshot());
  saveArtifact('hanzi_attempts.png', await page.locator('#attempts').screenshot());

  // Its record deleted (from the older page), the attempt is free again: what was heard starts as its target as typed.
  await page.click('#records-more');
  const madeRow = page.locator(`#records-table tbody tr[data-record-id="${made.record.id}"]`);
  await madeRow.waitFor({ timeout: kTimeout });
  await madeRow.locator('button.rec-delete').click();
  await madeRow.locator('button.rec-delete').click();  // the second press deletes
  await madeRow.waitFor({ state: 'detached', timeout: kTimeout });
  assert.equal(await attemptRow.locator('input.rec-heard').inputValue(), '资道');
  assert.equal((await api(page, 'GET', `${base}/attempts`)).attempts[0].record_id, null, 'as the server has it');
  await page.waitForFunction(() => document.querySelector('#analysis .fy-fallible') !== null, null, { timeout: kTimeout });

  // The printable report reads them as typed too.
  const report = await page.evaluate(async (url) => (await fetch(url)).text(), `${base}/report.html`);
  assert.match(report, /知道 zhī dào/);
  assert.match(report, /<li><span lang="zh-Latn-pinyin">知道 zhī dào<\/span> \/ <span lang="zh-Latn-pinyin">资道 zī dào<\/span> × 1<\/li>/);
  assert.match(report, /<td><span lang="zh-Latn-pinyin">资道 zī dào<\/span><\/td><td class="num">0\.7 s<\/td><td>.*not reviewed yet/);
  const reportPage = await page.context().newPage();
  await reportPage.goto(`${env.server.url}${base}/report.html`);
  saveArtifact('hanzi_report.png', await reportPage.screenshot({ fullPage: true }));
  await reportPage.close();
  assert.deepEqual(unexpected(withoutLeftPictures(problems), [[401, '/api/v1/session']]), [], problems.join('\n'));
});

test('a mixed text reads once; the proposed drill and a perception test’s rater see the characters', async () => {
  const { page, problems } = shared.teacher;
  // 你好 ma5 reads "你好 nǐ hǎo ma": its characters, then the whole reading once (not 你好 ma5 nǐ hǎo ma).
  const { drill } = await api(page, 'POST', '/api/v1/drills', { name: 'mixed', items: [{ text: '你好 ma5' }] });
  assert.equal(drill.items[0].hanzi, '你好 ma5', 'stored as typed');
  await page.goto(`${env.server.url}/drills.html`);
  await page.waitForSelector('body[data-ready="true"]');
  await english(page);
  const row = page.locator(`#drills-table tbody tr[data-drill-id="${drill.id}"]`);
  await row.waitFor();
  assert.equal(await row.locator('.drill-list-texts').textContent(), '你好 nǐ hǎo ma');
  assert.equal(await row.locator('img.drill-sheet').getAttribute('title'), '你好 nǐ hǎo ma');
  assert.equal(await row.locator('img.drill-sheet').getAttribute('data-text'), '你好 ma5');

  // The drill proposed from the child's records: the pair its record typed 知道 opens in the editor as typed.
  const proposed = await api(page, 'GET', `/api/v1/children/${shared.childId}/proposed-drill`);
  const typed = proposed.drill.items.find((x) => x.text === 'zhi1 dao4');
  assert.ok(typed, JSON.stringify(proposed.drill.items));
  assert.equal(typed.hanzi, '知道');
  await page.goto(`${env.server.url}/drills.html?proposed=${shared.childId}`);
  await page.waitForSelector('body[data-ready="true"]');
  await page.waitForFunction(() => [...document.querySelectorAll('#drill-items input.drill-text')].some((x) => x.value === '知道'), null,
                             { timeout: kTimeout });

  // A perception test typed in Hanzi: its rater (the teacher here) is told the characters beside the pinyin.
  const { user } = await api(page, 'GET', '/api/v1/session');
  const { test: made } = await api(page, 'POST', '/api/v1/perception-tests', {
    name: '知道 or 资道', kind: 'discrimination', items: [{ a: '知道', b: '资道' }], views: ['mid'], models: ['cm'], speed: 4,
    raters: [user.id],
  });
  assert.deepEqual([made.items[0].a_hanzi, made.items[0].b_hanzi], ['知道', '资道']);
  await page.goto(`${env.server.url}/rate.html?test=${made.id}`);
  await page.waitForSelector('body[data-phase="intro"]', { timeout: kTimeout });
  await english(page);
  await page.click('#start');
  await page.waitForFunction(() => document.body.dataset.phase === 'answer', null, { timeout: 120000 });
  assert.equal(await page.textContent('#told'), 'You will see: 知道 zhī dào and 资道 zī dào');
  assert.deepEqual(await page.locator('#answer-buttons button').allTextContents(), ['知道 zhī dào came first', '资道 zī dào came first']);
  assert.equal(await page.locator('#answer-buttons button').first().getAttribute('lang'), 'zh');
  saveArtifact('hanzi_rate.png', await page.screenshot({ fullPage: true }));
  const sent = page.waitForResponse((r) => r.url().endsWith(`/api/v1/perception-tests/${made.id}/answers`) && r.request().method() === 'POST');
  await page.locator('#answer-buttons button').first().click();
  assert.equal((await sent).status(), 201);
  assert.equal((await sent).request().postDataJSON().first, 'zhi1 dao4', 'answered by the pinyin');
  // The page then asks for the next trial (GET …/next); leaving before its answer aborts it (it failed a CI run so).
  await page.waitForSelector('body[data-phase="done"]', { timeout: kTimeout });
  // The results name the pair so too.
  await page.goto(`${env.server.url}/perception-results.html?id=${made.id}`);
  await page.waitForSelector('body[data-ready="true"]');
  await english(page);
  const name = page.locator('#paper-table th.pt-item').first();
  assert.equal(await name.textContent(), '知道 zhī dào vs. 资道 zī dào');
  assert.equal(await name.getAttribute('lang'), 'zh');
  assert.deepEqual(unexpected(withoutLeftPictures(problems), [[401, '/api/v1/session']]), [], problems.join('\n'));
});
