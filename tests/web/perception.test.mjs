// The perception tests of the paper's §5 end to end in Debian's headless Chromium against a real server
// (docs/perception.md): a teacher configures, on perception.html, a discrimination test of 2 pairs × 2 views
// (front, side) and a rating test of 2 texts, and a third test nobody answers, picking the raters by name; two
// raters, each in a browser context of their own, take them on rate.html, the test answering deliberately (some
// right, some wrong) from what the page says it played first (window.fayin.rate.trial); one rater reloads
// mid-test and goes on at the same trial. Then the results page's figures (rates and their Wilson intervals, counts, means, sds, the
// conditions side by side) equal a computation here from the answers given, the CSV downloads say the same,
// and the unanswered test shows "no answers yet". Screenshots of the pages go to FAYIN_ARTIFACTS.
// Every wait is on a state (body[data-phase], DOM text, a response) with a bound, never on a frame being drawn.
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { test } from 'node:test';

import { openPage, saveArtifact, serverAndBrowser, staffUser } from './harness.mjs';

const env = serverAndBrowser();
const kTimeout = 30000;
const kTrialTimeout = 120000;  // two clips synthesized and streamed on a loaded two-core machine
const kTeacher = 'ms.li';
const kAdmin = 'mr.admin';
const kRaters = ['rater.an', 'rater.bo'];
const kZ95 = 1.959963984540054;
const kTolerance = 1e-9;       // the page's data-* figures are the API's doubles, printed in full
const shared = { teacher: null, raters: [], ids: [], tests: {}, given: { discrimination: [], rating: [] } };

// The problems openPage collected, less the sign-in page's 401 of a signed-out session check.
function unexpected(problems) {
  return problems.filter((p) => !/HTTP 401: .*\/api\/v1\/session$/.test(p) &&
                                !/status of 401/.test(p));
}

async function english(page) {
  if (await page.evaluate(() => document.documentElement.lang) !== 'en')
    await page.locator('.lang-toggle button[data-lang="en"]').click();
}

// A Wilson score interval written out here, apart from the server's perception/stats.cpp.
function wilson(successes, trials) {
  const p = successes / trials;
  const z2 = kZ95 * kZ95;
  const d = 1 + z2 / trials;
  const centre = (p + z2 / (2 * trials)) / d;
  const half = (kZ95 * Math.sqrt((p * (1 - p)) / trials + z2 / (4 * trials * trials))) / d;
  return { rate: p, low: Math.max(0, centre - half), high: Math.min(1, centre + half) };
}

function meanSd(scores) {
  const mean = scores.reduce((s, x) => s + x, 0) / scores.length;
  const sd = scores.length < 2 ? null : Math.sqrt(scores.reduce((s, x) => s + (x - mean) ** 2, 0) / (scores.length - 1));
  return { mean, sd, count: scores.length };
}

function close(actual, expected, what) {
  assert.ok(Math.abs(Number(actual) - expected) <= kTolerance, `${what}: ${actual} is not ${expected}`);
}

// RFC 4180 as the server writes it (no field here holds a quote or a comma): rows of fields, header first.
function parseCsv(text) {
  const [header, ...rows] = text.trim().split('\r\n').map((line) => line.split(','));
  return rows.map((fields) => Object.fromEntries(header.map((name, i) => [name, fields[i]])));
}

test('a teacher configures a discrimination test, a rating test and one nobody answers on perception.html', async () => {
  // The raters first, their ids read where they are signed in: the boxes the teacher ticks by name must carry
  // them. The first signs in on the sign-in page and lands on the rater's page.
  const password = await staffUser(env.server, 'rater', kRaters[0]);
  const first = await openPage(env.browser, `${env.server.url}/signin.html`);
  await first.page.locator('#signin-step').waitFor({ state: 'visible', timeout: kTimeout });
  await first.page.fill('#name', kRaters[0]);
  await first.page.fill('#password', password);
  await first.page.press('#password', 'Enter');
  await first.page.waitForURL(`${env.server.url}/rate.html`, { timeout: kTimeout });
  shared.raters.push(first);
  shared.raters.push(await openPage(env.browser, `${env.server.url}/rate.html`, { signIn: { server: env.server, role: 'rater', name: kRaters[1] } }));
  for (const { page } of shared.raters) {
    page.setDefaultTimeout(kTimeout);
    await page.waitForSelector('body[data-ready="true"]');
    await english(page);
    assert.match(await page.textContent('#list-table tbody'), /No tests to rate yet/);
    shared.ids.push(await page.evaluate(async () => (await (await fetch('/api/v1/session')).json()).user.id));
  }
  const opened = await openPage(env.browser, `${env.server.url}/perception.html`, { signIn: { server: env.server, role: 'teacher', name: kTeacher } });
  shared.teacher = opened;
  const { page } = opened;
  page.setDefaultTimeout(kTimeout);
  await page.waitForSelector('body[data-ready="true"]');
  await english(page);
  assert.match(await page.textContent('#tests-table tbody'), /No perception tests yet/);
  assert.match(await page.textContent('#raters-hint'), /Enabled raters, teachers and administrators/);
  assert.equal(await page.locator('#staff-nav a[aria-current="page"]').getAttribute('href'), '/perception.html');
  // Only the models the server accepts (fitted is refused with 422), and the speaker says "estimated" once.
  assert.deepEqual(await page.locator('#test-models input').evaluateAll((boxes) => boxes.map((b) => b.value)), ['paper', 'cm']);
  const speakerText = await page.locator('#test-speaker option[value="default"]').textContent();
  assert.equal(speakerText.match(/estimated/g)?.length, 1, speakerText);
  // A teacher, who may not list users, is offered the raters and teachers by name, grouped by role, themselves
  // among them, and no field for a user id.
  const offeredTo = async (p, role) => p.locator(`#test-raters [data-role="${role}"] input[name="rater"]`)
    .evaluateAll((boxes) => boxes.map((b) => b.dataset.name));
  assert.deepEqual(await offeredTo(page, 'rater'), [...kRaters].sort());
  assert.deepEqual(await offeredTo(page, 'teacher'), [kTeacher]);
  assert.equal(await page.locator('#test-raters [data-role="teacher"]').getByLabel(`${kTeacher} (you)`, { exact: true }).count(), 1);
  assert.equal(await page.locator('#test-raters input:not([type="checkbox"])').count(), 0);
  assert.match(await page.textContent('#test-raters [data-role="rater"]'), /^Raters/);

  const addRaters = async (names) => {
    for (const [i, name] of names.entries()) {
      const box = page.locator('#test-raters [data-role="rater"]').getByLabel(name, { exact: true });
      await box.check();
      assert.equal(await box.getAttribute('value'), String(shared.ids[i]), `${name}'s box carries their id`);
    }
  };
  const create = async (name, total) => {
    await page.click('#test-submit');
    await page.locator('#created-results').waitFor({ state: 'visible' });
    const row = page.locator('#tests-table tbody tr[data-test-id]').filter({ hasText: name });
    await row.waitFor();
    assert.equal(await row.getAttribute('data-total'), String(total));
    assert.equal(await row.getAttribute('data-answered'), '0');
    return Number(await row.getAttribute('data-test-id'));
  };

  // Discrimination: the library's zī / zhī and cī / chī, front and side, model cm, speed 2, once each.
  await page.fill('#test-name', 'zh or z: flat vs retroflex');
  await page.check('#test-kinds input[value="discrimination"]');
  // Nothing is sent while the form has a problem it can see.
  await page.click('#test-submit');
  await page.waitForFunction(() => /Add at least one item/.test(document.querySelector('#test-message').textContent));
  await page.click('#library-groups button[data-pair="zi-zhi"]');
  await page.click('#library-groups button[data-pair="ci-chi"]');
  assert.equal(await page.locator('#test-items li.drill-item').count(), 2);
  // The cutaway is the view checked by default (the tongue shows in it); this test compares front and side.
  assert.deepEqual(await page.$$eval('#test-views input:checked', (boxes) => boxes.map((b) => b.value)), ['mid']);
  await page.uncheck('#test-views input[value="mid"]');
  await page.check('#test-views input[value="front"]');
  await page.check('#test-views input[value="side"]');
  // At most three views: a fourth is refused before anything is sent.
  await page.check('#test-views input[value="mid"]');
  await page.check('#test-views input[value="both"]');
  await page.click('#test-submit');
  await page.waitForFunction(() => /at most 3 views/.test(document.querySelector('#test-message').textContent));
  await page.uncheck('#test-views input[value="mid"]');
  await page.uncheck('#test-views input[value="both"]');
  await page.fill('#test-speed', '2');
  assert.match(await page.textContent('#test-size'), /2 × 2 condition\(s\) × 1 = 4 trials for each rater/);
  await page.click('#test-submit');
  await page.waitForFunction(() => /Choose at least one rater/.test(document.querySelector('#test-message').textContent));
  await addRaters(kRaters);
  shared.tests.discrimination = await create('zh or z: flat vs retroflex', 8);
  saveArtifact('perception_teacher_1280.png', await page.screenshot({ fullPage: true }));

  // Rating: zhī from the library's retroflex group and sī typed, the front only.
  await page.fill('#test-name', 'retroflex rated');
  await page.check('#test-kinds input[value="rating"]');
  await page.click('#library-groups [data-group="retroflex"] button[data-text="zhī"]');
  await page.click('#add-item');
  await page.fill('#test-items li.drill-item:nth-child(2) input', 'si1');
  await page.uncheck('#test-views input[value="side"]');
  assert.match(await page.textContent('#test-size'), /2 × 1 condition\(s\) × 1 = 2 trials for each rater/);
  shared.tests.rating = await create('retroflex rated', 4);

  // A test that stays unanswered.
  await page.fill('#test-name', 'nobody yet');
  await page.click('#add-item');
  await page.fill('#test-items li.drill-item:nth-child(1) input', 'shī');
  shared.tests.fresh = await create('nobody yet', 2);
  // The teacher's list names the raters with their progress once the tests' details are read.
  await page.reload();
  await page.waitForSelector('body[data-ready="true"]');
  assert.match(await page.textContent(`#tests-table tr[data-test-id="${shared.tests.discrimination}"]`),
               new RegExp(`${kRaters[0].replace('.', '\\.')} 0/4.*${kRaters[1].replace('.', '\\.')} 0/4`));

  // An administrator sees every test and picks raters from the same list: enabled raters, teachers and admins.
  const admin = await openPage(env.browser, `${env.server.url}/admin.html`, { signIn: { server: env.server, role: 'admin', name: kAdmin } });
  admin.page.setDefaultTimeout(kTimeout);
  await admin.page.waitForSelector('#users-table tbody tr');
  await english(admin.page);
  await admin.page.click('.account-nav a[href="/perception.html"]');
  await admin.page.waitForSelector('body[data-ready="true"]');
  assert.match(await admin.page.textContent('#tests-title'), /All perception tests/);
  assert.equal(await admin.page.locator('#tests-table tbody tr[data-test-id]').count(), 3);
  const offered = await admin.page.locator('#test-raters input[name="rater"]').evaluateAll((boxes) => boxes.map((b) => b.dataset.name).sort());
  assert.deepEqual(offered, [kAdmin, kTeacher, ...kRaters].sort());
  assert.deepEqual(await offeredTo(admin.page, 'admin'), [kAdmin]);
  assert.equal(await admin.page.locator('#test-raters [data-role="admin"]').getByLabel(`${kAdmin} (you)`, { exact: true }).count(), 1);
  assert.deepEqual(unexpected(admin.problems), [], admin.problems.join('\n'));
  await admin.context.close();
});

// Takes one test on the rater's page, answering each trial with choose(trial); stops after `stopAfter`
// answers (the page left at the next trial's answer phase), else runs to the done screen.
async function take(rater, testId, choose, { stopAfter = Infinity } = {}) {
  const { page } = rater;
  let answered = 0;
  for (;;) {
    await page.waitForFunction(() => ['answer', 'done', 'error'].includes(document.body.dataset.phase), null, { timeout: kTrialTimeout });
    const phase = await page.evaluate(() => document.body.dataset.phase);
    // A trial that failed says why on the page; the server's log tail says what the server saw.
    assert.notEqual(phase, 'error', `${await page.textContent('#trial-message')}\n${env.server.log().slice(-4000)}`);
    if (phase === 'done' || answered >= stopAfter) return phase;
    const { trial, steps } = await page.evaluate(() => ({ trial: window.fayin.rate.trial, steps: window.fayin.rate.steps }));
    // Both steps played to their end on the head (or, for an audio reference, in the audio element).
    assert.equal(steps.length, 2, JSON.stringify(steps));
    for (const s of steps) assert.equal(s.end, 'ended', JSON.stringify(steps));
    const answer = choose(trial, steps);
    const sent = page.waitForResponse((r) => r.url().endsWith(`/api/v1/perception-tests/${testId}/answers`) && r.request().method() === 'POST');
    if (answer.first !== undefined) await page.click(`#answer-buttons button[data-first="${answer.first}"]`);
    else await page.click(`#answer-buttons button[data-score="${answer.score}"]`);
    const response = await sent;
    assert.equal(response.status(), 201);
    const body = response.request().postDataJSON();
    assert.equal(body.trial, trial.index);
    assert.equal(body.view, trial.view);
    assert.ok(Number.isInteger(body.response_ms) && body.response_ms >= 0, `response_ms ${body.response_ms}`);
    answered++;
  }
}

test('two raters take the discrimination test, one reloads mid-test and goes on at the same trial', async () => {
  const id = shared.tests.discrimination;
  // Rater an: right in the front view, wrong from the side. Rater bo: right, except cī / chī from the front.
  const policies = [
    (trial) => trial.view === 'front',
    (trial) => !(trial.view === 'front' && trial.texts.includes('ci1')),
  ];
  for (const [r, rater] of shared.raters.entries()) {
    const { page } = rater;
    await page.goto(`${env.server.url}/rate.html`);
    await page.waitForSelector('body[data-ready="true"]');
    await english(page);
    const row = page.locator(`#list-table tr[data-test-id="${id}"]`);
    assert.match(await row.textContent(), /zh or z: flat vs retroflex.*discrimination.*0 \/ 4.*Start/);
    assert.equal(await page.locator('#list-table tr[data-test-id]').count(), 3);
    await row.locator('a').click();
    await page.waitForURL(new RegExp(`/rate\\.html\\?test=${id}$`));
    await page.waitForSelector('body[data-phase="intro"]');
    assert.match(await page.textContent('#intro-text'), /without sound/);
    await page.click('#start');
    const choose = (trial, steps) => {
      // The page played trial.play in that order, muted, in the trial's view.
      assert.deepEqual(steps.map((s) => s.text), trial.play);
      assert.ok(steps.every((s) => s.muted && s.view === trial.view && s.shown === 'animation' && s.frames > 0), JSON.stringify(steps));
      assert.equal(new Set(trial.texts).size, 2);
      const right = policies[r](trial);
      const first = right ? trial.play[0] : trial.play[1];
      shared.given.discrimination.push({ rater: shared.ids[r], item: trial.item, view: trial.view, correct: right });
      return { first };
    };
    if (r === 1) {
      // Two answers, then a reload at the third trial: the same trial comes back.
      await take(rater, id, choose, { stopAfter: 2 });
      const before = await page.evaluate(() => window.fayin.rate.trial);
      assert.equal(await page.textContent('#told'), `You will see: ${before.texts.map(marked).join(' and ')}`);
      assert.match(await page.textContent('#take-count'), /2 \/ 4 answered/);
      assert.equal(await page.locator('#answer-buttons button:enabled').count(), 2);
      saveArtifact('perception_rate_trial_1280.png', await page.screenshot({ fullPage: true }));
      await page.reload();
      await page.waitForSelector('body[data-phase="intro"]');
      assert.equal(await page.textContent('#start'), 'Go on from trial 3');
      await page.click('#start');
      await page.waitForFunction(() => document.body.dataset.phase === 'answer', null, { timeout: kTrialTimeout });
      const after = await page.evaluate(() => window.fayin.rate.trial);
      assert.deepEqual(after, before, 'the reload resumes at the same trial');
    }
    assert.equal(await take(rater, id, choose), 'done');
    assert.match(await page.textContent('#done-text'), /All 4 trials of “zh or z: flat vs retroflex” are answered/);
    assert.equal(await page.getAttribute('#take-progress', 'value'), '4');
  }
  assert.equal(shared.given.discrimination.length, 8);
  assert.ok(shared.given.discrimination.some((g) => g.correct) && shared.given.discrimination.some((g) => !g.correct));
});

test('two raters take the rating test: the audio reference alone, then the synthesized movement', async () => {
  const id = shared.tests.rating;
  // Scores by rater and text: the spread of each text is known.
  const scores = [{ zhi1: 4, si1: 2 }, { zhi1: 5, si1: 2 }];
  for (const [r, rater] of shared.raters.entries()) {
    const { page } = rater;
    await page.goto(`${env.server.url}/rate.html?test=${id}`);
    await page.waitForSelector('body[data-phase="intro"]');
    await english(page);
    assert.match(await page.textContent('#intro-text'), /score the synthesized movement from 1 较差 \(poor\) to 5 很好 \(very good\)/);
    await page.click('#start');
    const choose = (trial, steps) => {
      // The default speaker has no recordings: every reference is the text's audio alone, then the head speaks.
      assert.deepEqual(trial.reference, { kind: 'audio' });
      assert.deepEqual(steps.map((s) => s.shown), ['audio', 'animation']);
      assert.ok(!steps[1].muted && steps[1].frames > 0 && steps[1].text === trial.text, JSON.stringify(steps));
      const score = scores[r][trial.text];
      shared.given.rating.push({ rater: shared.ids[r], item: trial.item, text: trial.text, view: trial.view, score });
      return { score };
    };
    if (r === 0) {
      await page.waitForFunction(() => document.body.dataset.phase === 'answer', null, { timeout: kTrialTimeout });
      assert.deepEqual(await page.locator('#answer-buttons button').allTextContents(),
                       ['1 · poor', '2 · fair', '3 · good', '4 · quite good', '5 · very good']);
      assert.match(await page.textContent('#answers-label'), /How good is the synthesized movement/);
      // The audio-only reference's loudspeaker is drawn (no emoji font needed); Play again plays the trial again.
      assert.equal(await page.locator('#audio-only svg').count(), 1);
      assert.ok(await page.locator('#replay').isVisible());
      await page.click('#replay');
      await page.waitForFunction(() => document.body.dataset.phase !== 'answer', null, { timeout: kTimeout });
      await page.waitForFunction(() => document.body.dataset.phase === 'answer', null, { timeout: kTrialTimeout });
      assert.deepEqual((await page.evaluate(() => window.fayin.rate.steps)).map((x) => x.shown), ['audio', 'animation']);
      await page.locator('.lang-toggle button[data-lang="zh"]').click();
      assert.deepEqual(await page.locator('#answer-buttons button').allTextContents(),
                       ['1 · 较差', '2 · 一般', '3 · 良好', '4 · 较好', '5 · 很好']);
      saveArtifact('perception_rate_rating_zh_1280.png', await page.screenshot({ fullPage: true }));
      await english(page);
    }
    assert.equal(await take(rater, id, choose), 'done');
  }
  assert.equal(shared.given.rating.length, 4);
  // Answers cannot be given twice: the API refuses a second answer to an answered trial.
  const again = await shared.raters[0].page.evaluate(async (testId) => {
    const r = await fetch(`/api/v1/perception-tests/${testId}/answers`, {
      method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify({ trial: 0, score: 1, response_ms: 10 }) });
    return r.status;
  }, id);
  assert.equal(again, 409);
  for (const rater of shared.raters) {
    assert.deepEqual(unexpected(rater.problems).filter((p) => !/status of 409|HTTP 409/.test(p)), [], rater.problems.join('\n'));
  }
});

test('the results pages equal a hand computation from the answers, the CSVs agree, a fresh test says so', async () => {
  const { page } = shared.teacher;
  const testOf = async (id) => page.evaluate(async (testId) => (await (await fetch(`/api/v1/perception-tests/${testId}`)).json()).test, id);

  // ---- Table 2 ----
  const disc = await testOf(shared.tests.discrimination);
  await page.goto(`${env.server.url}/perception-results.html?id=${disc.id}`);
  await page.waitForSelector('body[data-ready="true"]');
  await english(page);
  assert.ok(await page.isVisible('#estimated'), 'the default speaker’s targets are estimates');
  assert.match(await page.textContent('#estimated'), /estimated targets/);
  assert.match(await page.textContent('#fact-answered'), /8 of 8 trials/);
  assert.match(await page.textContent('#paper-title'), /Table 2/);
  const given = shared.given.discrimination;
  const conditions = [{ view: 'front', model: 'cm' }, { view: 'side', model: 'cm' }];
  const tally = (list) => ({ correct: list.filter((g) => g.correct).length, trials: list.length });
  const checkRate = async (locator, list, what) => {
    const { correct, trials } = tally(list);
    const expected = wilson(correct, trials);
    assert.equal(await locator.getAttribute('data-correct'), String(correct), what);
    assert.equal(await locator.getAttribute('data-trials'), String(trials), what);
    close(await locator.getAttribute('data-rate'), expected.rate, `${what} rate`);
    close(await locator.getAttribute('data-low'), expected.low, `${what} low`);
    close(await locator.getAttribute('data-high'), expected.high, `${what} high`);
    return { correct, trials, ...expected };
  };
  const csvRows = {};
  for (const item of disc.items) {
    const cell = page.locator(`#paper-table td.pt-cell[data-item="${item.id}"]`);
    const mine = given.filter((g) => g.item === item.id);
    const figures = await checkRate(cell, mine, `${item.a} vs ${item.b}`);
    const text = await cell.textContent();
    assert.ok(text.includes(`${Math.round(figures.rate * 100)} %`), text);
    assert.ok(text.includes(`${figures.correct} of ${figures.trials}`), text);
    assert.ok(text.includes(`95 % CI ${Math.round(figures.low * 100)}–${Math.round(figures.high * 100)} %`), text);
    for (const [k, c] of conditions.entries()) {
      await checkRate(page.locator(`#condition-table tr[data-item="${item.id}"] td[data-condition="${k}"]`),
                      mine.filter((g) => g.view === c.view), `${item.a} vs ${item.b}, ${c.view}`);
    }
    csvRows[item.id] = mine;
  }
  // Three pairs to a row as in the paper: two pairs make one row of four columns.
  assert.equal(await page.locator('#paper-table tbody tr').count(), 1);
  assert.equal(await page.locator('#paper-table thead th').count(), 4);
  for (const [k, c] of conditions.entries())
    await checkRate(page.locator(`#condition-table tr[data-item="all"] td[data-condition="${k}"]`), given.filter((g) => g.view === c.view), `all, ${c.view}`);
  const overall = await checkRate(page.locator('#overall'), given, 'overall');
  assert.equal(await page.locator('#chart-plot svg rect.pt-bar').count(), 3, 'two pairs and all');
  assert.equal(await page.locator('#condition-plot svg rect.pt-bar').count() + await page.locator('#condition-plot svg rect.pt-bar-empty').count(), 6);
  saveArtifact('perception_results_discrimination_1280.png', await page.screenshot({ fullPage: true }));
  // At a tablet's width the page reads without sideways scrolling (wide tables and charts scroll in their box).
  await page.setViewportSize({ width: 768, height: 1024 });
  const overflow = await page.evaluate(() => document.documentElement.scrollWidth - document.documentElement.clientWidth);
  assert.ok(overflow <= 0, `${overflow} px too wide at 768 px`);
  saveArtifact('perception_results_discrimination_768.png', await page.screenshot({ fullPage: true }));
  await page.setViewportSize({ width: 1280, height: 900 });

  // The CSVs, downloaded from the page's links.
  const download = async (selector) => {
    const [file] = await Promise.all([page.waitForEvent('download'), page.click(selector)]);
    return parseCsv(readFileSync(await file.path(), 'utf8'));
  };
  const results = await download('#csv-results');
  const position = new Map(disc.items.map((item, i) => [item.id, String(i + 1)]));
  const checkCsvRow = (row, list, what) => {
    assert.ok(row, `${what}: no CSV row`);
    const { correct, trials } = tally(list);
    assert.equal(row.trials, String(trials), what);
    assert.equal(row.correct, String(correct), what);
    assert.equal(row.rate, wilson(correct, trials).rate.toFixed(4), what);
    assert.equal(row.low, wilson(correct, trials).low.toFixed(4), what);
  };
  for (const item of disc.items) {
    const n = position.get(item.id);
    for (const c of conditions)
      checkCsvRow(results.find((x) => x.item === n && x.view === c.view && x.model === c.model),
                  csvRows[item.id].filter((g) => g.view === c.view), `csv ${n} ${c.view}`);
    checkCsvRow(results.find((x) => x.item === n && x.view === 'all'), csvRows[item.id], `csv ${n} all`);
  }
  checkCsvRow(results.find((x) => x.item === 'all' && x.view === 'all' && x.model === 'all'), given, 'csv overall');
  assert.equal(overall.trials, 8);
  const answers = await download('#csv-answers');
  assert.equal(answers.length, 8);
  const byRaterTrial = answers.map((a) => ({ rater: Number(a.rater), correct: a.correct === '1', view: a.view }));
  for (const id of shared.ids) {
    const fromCsv = byRaterTrial.filter((a) => a.rater === id);
    assert.equal(fromCsv.filter((a) => a.correct).length, given.filter((g) => g.rater === id && g.correct).length);
  }
  assert.ok(answers.every((a) => a.shown_first !== '' && Number(a.response_ms) >= 0));

  // ---- Table 3 ----
  const rating = await testOf(shared.tests.rating);
  await page.goto(`${env.server.url}/perception-results.html?id=${rating.id}`);
  await page.waitForSelector('body[data-ready="true"]');
  assert.match(await page.textContent('#paper-title'), /Table 3/);
  for (const item of rating.items) {
    const expected = meanSd(shared.given.rating.filter((g) => g.item === item.id).map((g) => g.score));
    const cell = page.locator(`#paper-table td.pt-cell[data-item="${item.id}"]`);
    close(await cell.getAttribute('data-mean'), expected.mean, `${item.text} mean`);
    if (expected.sd === null) assert.equal(await cell.getAttribute('data-sd'), '');
    else close(await cell.getAttribute('data-sd'), expected.sd, `${item.text} sd`);
    assert.equal(await cell.getAttribute('data-count'), String(expected.count));
    assert.ok((await cell.textContent()).includes(expected.mean.toFixed(2)));
  }
  assert.equal(await page.locator('#paper-table .pt-reference[data-reference="audio"]').count(), 2);
  assert.match(await page.textContent('#references'), /recording: none|none with the speaker’s recorded movement/);
  const all = meanSd(shared.given.rating.map((g) => g.score));
  close(await page.getAttribute('#overall', 'data-mean'), all.mean, 'overall mean');
  close(await page.getAttribute('#overall', 'data-sd'), all.sd, 'overall sd');
  assert.match(await page.textContent('#overall'), new RegExp(`Overall mean: ${all.mean.toFixed(2).replace('.', '\\.')}`));
  assert.match(await page.textContent('#conditions-note'), /one condition/);
  const ratingCsv = await download('#csv-results');
  const overallRow = ratingCsv.find((x) => x.item === 'all' && x.view === 'all' && x.model === 'all');
  assert.equal(overallRow.count, '4');
  assert.equal(overallRow.mean, all.mean.toFixed(3));
  saveArtifact('perception_results_rating_1280.png', await page.screenshot({ fullPage: true }));
  await page.locator('.lang-toggle button[data-lang="zh"]').click();
  assert.match(await page.textContent('#paper-table thead'), /发音文本.*平均分值/);
  saveArtifact('perception_results_rating_1280_zh.png', await page.screenshot({ fullPage: true }));
  await english(page);

  // ---- a test without answers ----
  await page.goto(`${env.server.url}/perception-results.html?id=${shared.tests.fresh}`);
  await page.waitForSelector('body[data-ready="true"]');
  assert.ok(await page.isVisible('#empty'));
  assert.match(await page.textContent('#empty'), /No answers yet/);
  assert.ok(await page.isHidden('#paper'), 'no table of zeros');
  assert.ok(await page.isHidden('#by-condition'));
  saveArtifact('perception_results_empty_1280.png', await page.screenshot({ fullPage: true }));

  // The list shows every test's progress; deleting the unanswered one takes two presses.
  await page.goto(`${env.server.url}/perception.html`);
  await page.waitForSelector('body[data-ready="true"]');
  assert.equal(await page.getAttribute(`#tests-table tr[data-test-id="${disc.id}"]`, 'data-answered'), '8');
  const remove = page.locator(`#tests-table tr[data-test-id="${shared.tests.fresh}"] button.rec-delete`);
  await remove.click();
  assert.equal(await page.locator(`#tests-table tr[data-test-id="${shared.tests.fresh}"]`).count(), 1, 'one press deletes nothing');
  await remove.click();
  await page.waitForFunction(() => /“nobody yet” and its answers were deleted/.test(document.querySelector('#tests-message').textContent));
  assert.equal(await page.locator('#tests-table tr[data-test-id]').count(), 2);
  assert.deepEqual(unexpected(shared.teacher.problems), [], shared.teacher.problems.join('\n'));
  for (const opened of [shared.teacher, ...shared.raters]) await opened.context.close();
});

// zi1 → zī, as the page shows a stored text (the syllables of this test only).
function marked(text) {
  return { zi1: 'zī', zhi1: 'zhī', ci1: 'cī', chi1: 'chī' }[text] ?? text;
}
