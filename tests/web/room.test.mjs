// A live tele-rehab room (docs/rooms.md) in Debian's headless Chromium against a real server, with three
// browser contexts: a teacher opens a room from a child's page and makes a link for the child; the child's
// tablet joins with it and waits for the teacher; the teacher shows zhi1 and plays it at 0.25×, loop on, and the
// child's screen shows the same clip at the same frame, the same view and camera and the same parts after the
// teacher changes them; a parent joins late while it plays and catches up; pause lands all three on one frame;
// at zh's key frame the cutaway of every screen lights the palate-contact patches the grid lights; the child's
// socket is cut while the teacher changes the state and the child resyncs from `welcome` when it is back; chat and
// presence; revoking the parent's link ends the parent's page ("revoked"); the pair zī / zhī plays in step on both
// screens with the sound source the teacher picks, and exaggerated 2× by the teacher the child's two tongues are
// twice as far apart and both heads say so; an attempt is marked as an error record; closing the room ends the
// child's page ("closed").
//
// Frames are read through window.fayin.room.sample() on several pages at once; each reading carries the server
// time it was taken at, so the difference between two screens is corrected for the moment between the two
// readings (kToleranceFrames says what passes and why). Every wait is on a state, but for the one before a
// sample is taken again (syncSpread).
import assert from 'node:assert/strict';
import { test } from 'node:test';

import { countColour, openPage, saveArtifact, serverAndBrowser } from './harness.mjs';

const env = serverAndBrowser();
const kTimeout = 30000;
const kPlayTimeout = 90000; // a clip synthesized and streamed on a loaded two-core machine
const kSpeed = 0.25;
// How far two screens may be apart, in frames of the first clip, when both readings are brought to the same
// server time: 2. The room's contract is one frame interval on loopback for each screen against the room's clock,
// and two screens each within a frame of it are within 2 of each other. Two readings per sample: at the same
// moment, of the frame each page last decoded (where its stream is: the frame its next animation frame draws),
// and, of the frame drawn, at the moment each page draws its next one (a page draws only on its animation
// frames, which SwiftShader on two shared cores gives a few times a second, so "the frame drawn now" would
// measure the renderer, not the room; the drawn frames at the same moment are printed all the same).
const kToleranceFrames = 2;
const kSamples = 6;
const kRetakes = 1; // of a sample out of step (syncSpread)
const kCheckIntervalMs = 500; // the follow check's interval (web/js/room_follow.js)
const kTeacher = 'ms.zhao';
const kChild = '小红';
const shared = { teacher: null, child: null, parent: null, childId: null, roomId: null, links: {} };

// The problems openPage collected, less what a step caused on purpose (a socket refused while offline).
function unexpected(problems, patterns = []) {
  return problems.filter((p) => !patterns.some((re) => re.test(p)));
}
const kOfflineNoise = [/ERR_INTERNET_DISCONNECTED/, /WebSocket connection to .* failed/];

// The frames a screen may be off: the room's kToleranceFrames, plus the frames the first clip advances in one of
// the screen's draw intervals (drawn animation frames over seconds) beyond one (syncSpread says why).
function allowedFrames(state, drawn, seconds) {
  const clip = state.clips[0];
  if (!(drawn > 0) || !(seconds > 0)) return kToleranceFrames;
  const framesPerDraw = (clip.fps * state.speed * seconds) / drawn;
  return kToleranceFrames + Math.max(0, framesPerDraw - 1);
}

function assertInStep(worst, what) {
  assert.ok(worst.over <= 0, `${what}: every reading within its allowance (at most ${worst.allowed.toFixed(2)} frames; worst decoded ` +
            `${worst.decoded.toFixed(2)}, drawn ${worst.atDraw.toFixed(2)}, ${worst.over.toFixed(2)} over)`);
}

// timeout: a page that joins while the others play shares two cores with three software-rendered heads, and a
// click waits for the button to be stable over animation frames, which come slowly then (a late parent's click once
// took over 30 s at load average 7).
async function english(page, timeout = kTimeout) {
  await page.locator('.lang-toggle button[data-lang="en"]').click({ timeout });
}

async function waitRoomOpen(page, timeout = kTimeout) {
  await page.waitForFunction(() => window.fayin?.room?.status === 'open', null, { timeout });
}

// Waits until the page has applied the room's state seq and its heads hold clips of the given ids.
async function waitApplied(page, seq, clipIds) {
  await page.waitForFunction(({ seq, clipIds }) => {
    const r = window.fayin?.room;
    if (!r || r.appliedSeq < seq) return false;
    const s = r.sample();
    return JSON.stringify(s.clipIds) === JSON.stringify(clipIds) && s.drawn.every((f) => f >= 0);
  }, { seq, clipIds }, { timeout: kPlayTimeout, polling: 100 });
}

async function roomSeq(page) {
  return page.evaluate(() => window.fayin.room.seq);
}

// Sends a control from the teacher's page through its UI and waits for the state it causes to come back.
async function teacherDoes(action) {
  const { page } = shared.teacher;
  const before = await roomSeq(page);
  await action(page);
  await page.waitForFunction((before) => window.fayin.room.seq > before && window.fayin.room.appliedSeq >= window.fayin.room.seq,
                             before, { timeout: kTimeout });
  return roomSeq(page);
}

// a − b in frames on a clip of `frames` frames, the shorter way round when it loops.
function frameDifference(a, b, frames, loop) {
  const d = a - b;
  if (!loop) return d;
  const m = ((d % frames) + frames) % frames;
  return m > frames / 2 ? m - frames : m;
}

// The phoneme key frames of the first clip the page's room shows (silence left out), in order.
function keyFramesOf(page) {
  return page.evaluate(() => {
    const c = window.fayin.room.players[0].clip;
    return [...new Set(c.phonemes.filter(p => p.phoneme !== 'sil').map(p => Math.min(c.frame_count - 1, Math.round(p.key_ms * c.fps / 1000))))];
  });
}

// The teacher takes every screen to the first clip's k-th key frame with the key-frame buttons (which pause the
// room there): from wherever a pause landed, the frame that shows the difference to look at.
async function teacherToKey(k) {
  const tp = shared.teacher.page;
  const keys = await keyFramesOf(tp);
  for (let step = 0; step <= keys.length; step++) {
    // The buttons step from the frame drawn: each press waits until the room's frame is drawn.
    await tp.waitForFunction(() => !window.fayin.room.state.playing &&
                                   window.fayin.room.players[0].frameIndex === window.fayin.room.state.frame, null, { timeout: kTimeout });
    const frame = await tp.evaluate(() => window.fayin.room.state.frame);
    if (frame === keys[k]) return frame;
    await teacherDoes((p) => p.click(frame > keys[k] ? '#key-prev' : '#key-next'));
  }
  throw new Error(`the key-frame buttons did not reach key frame ${keys[k]} (keys ${keys})`);
}

// Waits until every head of the page's room holds the room's frame, paused, and has drawn nothing for 300 ms (a
// seek from rest is a play and a pause: frames of the play may still come).
async function waitStill(page) {
  await page.waitForFunction(() => {
    const r = window.fayin.room;
    const players = r.players;
    const expected = r.follower.expectedFrames();
    const drawn = players.map((p) => p.stats.framesDrawn).join();
    const still = window.__roomDrawn === drawn && performance.now() - window.__roomSince > 300;
    if (window.__roomDrawn !== drawn) [window.__roomDrawn, window.__roomSince] = [drawn, performance.now()];
    return still && !r.state.playing && players.every((p, i) => p.state === 'paused' && p.frameIndex === expected[i]);
  }, null, { timeout: kPlayTimeout, polling: 50 });
}

// A reading of the page's room when its last head next draws a frame (both heads of a pair draw in one
// animation frame, the left first): the frame drawn, just drawn.
function sampleAtDraw(page) {
  return page.evaluate(() => new Promise((resolve, reject) => {
    const room = window.fayin.room;
    const players = room.players;
    const timer = setTimeout(() => reject(new Error('no frame drawn for 10 s')), 10000);
    players[players.length - 1].addEventListener('frame', () => {
      clearTimeout(timer);
      resolve(room.sample());
    }, { once: true });
  }));
}

// Samples the pages n times: for each follower against the teacher's screen and each head, the difference of
// the frames decoded and of the frames drawn at the same moment, and of the frames drawn at each page's next
// draw; each corrected for the server time between the two readings. Resolves with the largest corrected
// differences {decoded, drawn, atDraw}.
async function syncSpread(pages, label, n = kSamples) {
  const rows = [];
  const worst = { decoded: 0, drawn: 0, atDraw: 0 };
  let allowed = kToleranceFrames, over = -Infinity; // the largest tolerance used; the most a counted reading exceeded its own
  const state = await pages[0].evaluate(() => window.fayin.room.state);
  const before = await Promise.all(pages.map((p) => p.evaluate(() => window.fayin.room.sample())));
  const startMs = Date.now();
  for (let k = 0, retried = 0; k < n; k++) {
    const now = await Promise.all(pages.map((p) => p.evaluate(() => window.fayin.room.sample())));
    const drawn = await Promise.all(pages.map(sampleAtDraw));
    const sample = [];
    for (let j = 1; j < pages.length; j++) {
      assert.deepEqual(now[j].clipIds, now[0].clipIds, `${label}: the same clips on every screen`);
      state.clips.forEach((clip, i) => {
        const rate = (clip.fps * state.speed * (i === 0 ? 1 : (clip.frames - 1) / (state.clips[0].frames - 1))) / 1000;
        const diff = (other, ref, key) => frameDifference(other[key][i], ref[key][i], clip.frames, state.loop) -
                                          (other.serverNow - ref.serverNow) * rate;
        const d = { decoded: diff(now[j], now[0], 'decoded'), drawn: diff(now[j], now[0], 'drawn'),
                    atDraw: diff(drawn[j], drawn[0], 'drawn') };
        sample.push(d);
        rows.push({ k, screen: j, head: i,
                    decoded: `${now[0].decoded[i]} / ${now[j].decoded[i]}`, decoded_diff: Number(d.decoded.toFixed(2)),
                    drawn_now: `${now[0].drawn[i]} / ${now[j].drawn[i]}`, drawn_now_diff: Number(d.drawn.toFixed(2)),
                    at_draw: `${drawn[0].drawn[i]} / ${drawn[j].drawn[i]}`, at_draw_skew_ms: Math.round(drawn[j].serverNow - drawn[0].serverNow),
                    at_draw_diff: Number(d.atDraw.toFixed(2)) });
      });
    }
    // A page the machine starved (its stream's deltas dropped under backpressure until the next keyframe, or a
    // keyframe at the loop's wrap decoded late) is out of step until the follow check re-seeks it: such a sample
    // is taken again after three checks, up to kRetakes times, and only the last reading counts (every reading is
    // printed). A screen that does not come back fails.
    // A page decodes its stream only between animation frames, and SwiftShader on two shared cores draws one in
    // 150-200 ms: the frames that arrive while a page draws wait for it. So each screen is allowed, beyond the
    // room's 2 frames, the frames the clip advances in one of its measured draw intervals less the one a draw
    // is always owed (0 on a machine that draws at the clip's rate).
    const elapsed = (Date.now() - startMs) / 1000;
    const tolerance = Math.max(...pages.map((_, j) => allowedFrames(state, now[j].framesDrawn[0] - before[j].framesDrawn[0], elapsed)));
    const out = sample.some((d) => Math.abs(d.decoded) > tolerance || Math.abs(d.atDraw) > tolerance);
    if (out && retried < kRetakes) {
      retried += 1;
      rows.push({ k, screen: '(again after the follow check)' });
      await pages[0].waitForTimeout(3 * kCheckIntervalMs);
      k--;
      continue;
    }
    retried = 0;
    for (const d of sample) {
      for (const key of Object.keys(worst)) worst[key] = Math.max(worst[key], Math.abs(d[key]));
      over = Math.max(over, Math.abs(d.decoded) - tolerance, Math.abs(d.atDraw) - tolerance);
    }
    allowed = Math.max(allowed, tolerance);
  }
  const after = await Promise.all(pages.map((p) => p.evaluate(() => window.fayin.room.sample())));
  const seconds = (Date.now() - startMs) / 1000;
  const drawRates = after.map((s, j) => ((s.framesDrawn[0] - before[j].framesDrawn[0]) / seconds).toFixed(1));
  console.log(`${label}: the teacher's screen / another, in frames (tolerance ${kToleranceFrames}); animation frames ` +
              `drawn per second ${drawRates.join(', ')}; re-seeks by the follow check ${after.map((s) => s.resyncs).join(', ')}`);
  console.table(rows);
  console.log(`${label}: largest differences, corrected: decoded ${worst.decoded.toFixed(2)}, drawn at each draw ` +
              `${worst.atDraw.toFixed(2)}, drawn at the same moment ${worst.drawn.toFixed(2)} frames; allowed ` +
              `${allowed.toFixed(2)} (the room's ${kToleranceFrames} and a draw interval)`);
  return { ...worst, allowed, over };
}

test('a teacher opens a room from the child’s page and makes a link for the child', async () => {
  // Signed in on a page that requests nothing of its own, so that leaving it aborts nothing.
  shared.teacher = await openPage(env.browser, `${env.server.url}/api/v1/openapi.json`,
                                  { width: 1200, height: 800, signIn: { server: env.server, role: 'teacher', name: kTeacher } });
  const { page } = shared.teacher;
  page.setDefaultTimeout(kTimeout);
  shared.childId = await page.evaluate(async (pseudonym) => {
    const r = await fetch('/api/v1/children', {
      method: 'POST', headers: { 'Content-Type': 'application/json' },
      body: JSON.stringify({ pseudonym, birth_year: 2019, hearing: 'cochlear_implant',
                             consent: { given_by: 'parent', date: new Date().toISOString().slice(0, 10) } }),
    });
    const body = await r.json();
    if (r.status !== 201) throw new Error(`POST /api/v1/children: ${r.status} ${JSON.stringify(body)}`);
    return body.child.id;
  }, kChild);
  await page.goto(`${env.server.url}/record.html?child=${shared.childId}`);
  await page.waitForSelector('body[data-ready="true"]');
  await english(page);
  await page.click('#open-room');
  await page.waitForURL(/\/room\.html\?room=\d+$/);
  shared.roomId = Number(new URL(page.url()).searchParams.get('room'));
  await page.waitForSelector('body[data-ready="true"]');
  await english(page);
  await waitRoomOpen(page);
  assert.match(await page.textContent('#page-title'), new RegExp(`Live room: ${kChild}`));
  assert.equal(await page.evaluate(() => window.fayin.room.owner), true);
  assert.equal(await page.isVisible('#controls'), true, 'the teacher has the controls');

  await page.click('#invite-child');
  const link = page.locator('.room-invite[data-as="child"] input.room-link');
  await link.waitFor();
  shared.links.child = await link.inputValue();
  assert.match(shared.links.child, new RegExp(`^${env.server.url}/room\\.html#invite=[A-Za-z0-9_-]{16,}$`));
  assert.equal(await page.isVisible('.room-invite[data-as="child"] .room-copy'), true);
  assert.deepEqual(unexpected(shared.teacher.problems), []);
});

test('the child joins with the link and waits for the teacher', async () => {
  shared.child = await openPage(env.browser, shared.links.child, { width: 800, height: 600, touch: true });
  const { page } = shared.child;
  page.setDefaultTimeout(kTimeout);
  await waitRoomOpen(page);
  await english(page);
  // The token has left the address bar: a reload reopens the room with the session the join gave.
  assert.match(page.url(), new RegExp(`/room\\.html\\?room=${shared.roomId}$`));
  assert.equal(await page.evaluate(() => window.fayin.room.you.as), 'child');
  assert.equal(await page.isVisible('#waiting'), true);
  assert.match(await page.textContent('#waiting'), /Waiting for the teacher/);
  assert.equal(await page.isVisible('#controls'), false, 'no controls on the child’s screen');
  assert.equal(await page.isVisible('#invites-card'), false);
  assert.equal(await page.isVisible('#chat-input'), true, 'the chat is there');
});

test('the teacher shows zhi1 at 0.25× and the child’s screen follows: clip, frame, view, camera, parts', async () => {
  const tp = shared.teacher.page;
  const cp = shared.child.page;
  await tp.fill('#load-text', 'zhi1');
  const loaded = await teacherDoes((p) => p.click('#load-submit'));
  const clipIds = await tp.evaluate(() => window.fayin.room.state.clips.map((c) => c.id));
  await waitApplied(tp, loaded, clipIds);
  await waitApplied(cp, loaded, clipIds);
  assert.equal(await cp.isVisible('#waiting'), false);
  await teacherDoes((p) => p.click('button[data-speed="0.25"]'));
  await teacherDoes((p) => p.check('#loop'));
  const playing = await teacherDoes((p) => p.click('#play'));
  for (const p of [tp, cp]) {
    await p.waitForFunction((seq) => window.fayin.room.appliedSeq >= seq && window.fayin.room.players[0].state === 'playing',
                            playing, { timeout: kPlayTimeout });
  }
  const state = await tp.evaluate(() => window.fayin.room.state);
  assert.equal(state.speed, kSpeed);
  assert.equal(state.loop, true);
  const clocks = await Promise.all([tp, cp].map((p) => p.evaluate(() => ({ offset: window.fayin.room.offsetMs, rtt: window.fayin.room.rttMs }))));
  console.log(`clock estimates (teacher, child): ${JSON.stringify(clocks)}; clip ${state.clips[0].frames} frames at ${state.clips[0].fps} fps`);
  assertInStep(await syncSpread([tp, cp], 'zhi1 playing'), 'the child follows the teacher');

  // A room opens in the midsagittal cutaway, the one view that shows the tongue.
  assert.equal((await tp.evaluate(() => window.fayin.room.state)).view, 'mid');
  assert.equal(await cp.isVisible('#views-a canvas[data-view="mid"]'), true, "the child sees the room's cutaway");
  assert.equal(await cp.isVisible('#views-a canvas[data-view="front"]'), false);
  // View and parts, then the cameras of the views shown compared number by number.
  const viewSeq = await teacherDoes((p) => p.click('button[data-view-mode="side"]'));
  const partsSeq = await teacherDoes((p) => p.uncheck('#part-jaw'));
  for (const p of [tp, cp]) await p.waitForFunction((seq) => window.fayin.room.appliedSeq >= seq, Math.max(viewSeq, partsSeq));
  const [ts, cs] = await Promise.all([tp, cp].map((p) => p.evaluate(() => window.fayin.room.sample())));
  console.log(`view ${ts.view} / ${cs.view}; cameras ${JSON.stringify(ts.cameras)} / ${JSON.stringify(cs.cameras)}`);
  assert.equal(ts.view, 'side');
  assert.equal(cs.view, 'side');
  assert.equal(cs.cameras[0].length, 1, 'one view shown');
  assert.equal(cs.cameras[0][0].name, 'side');
  assert.deepEqual(cs.cameras, ts.cameras, 'the same camera position and orientation');
  assert.equal(ts.parts.jaw, false);
  assert.deepEqual(cs.parts, ts.parts, 'the same parts shown');
  assert.equal(await cp.isVisible('#views-a canvas[data-view="front"]'), false);
  assert.equal(await cp.isVisible('#views-a canvas[data-view="side"]'), true);
  await teacherDoes((p) => p.click('button[data-view-mode="both"]'));
});

test('a parent joins late while it plays and catches up', async () => {
  const tp = shared.teacher.page;
  await tp.click('#invite-parent');
  const link = tp.locator('.room-invite[data-as="parent"] input.room-link');
  await link.waitFor();
  shared.links.parent = await link.inputValue();
  shared.parent = await openPage(env.browser, shared.links.parent, { width: 800, height: 600 });
  const pp = shared.parent.page;
  pp.setDefaultTimeout(kTimeout);
  await waitRoomOpen(pp);
  await english(pp, kPlayTimeout);
  const seq = await roomSeq(tp);
  await pp.waitForFunction((seq) => window.fayin.room.appliedSeq >= seq && window.fayin.room.players[0]?.state === 'playing',
                           seq, { timeout: kPlayTimeout });
  assert.equal(await pp.evaluate(() => window.fayin.room.you.as), 'parent');
  assertInStep(await syncSpread([tp, shared.child.page, pp], 'late joiner', 4), 'every screen follows the teacher');
});

test('pause lands all three screens on the same frame', async () => {
  const pages = [shared.teacher.page, shared.child.page, shared.parent.page];
  const seq = await teacherDoes((p) => p.click('#play'));
  const frame = await pages[0].evaluate(() => window.fayin.room.state.frame);
  for (const p of pages) {
    await p.waitForFunction(({ seq, frame }) => {
      const r = window.fayin.room;
      return r.appliedSeq >= seq && r.players[0].state === 'paused' && r.players[0].frameIndex === frame;
    }, { seq, frame }, { timeout: kTimeout });
  }
  const drawn = await Promise.all(pages.map((p) => p.evaluate(() => window.fayin.room.sample().drawn[0])));
  console.log(`paused at frame ${frame}: drawn ${drawn.join(', ')}`);
  assert.deepEqual(drawn, [frame, frame, frame]);
});

test('the teacher’s next-key button stops every screen on a phoneme’s key frame', async () => {
  const pages = [shared.teacher.page, shared.child.page, shared.parent.page];
  const keys = await keyFramesOf(pages[0]);
  const from = await pages[0].evaluate(() => window.fayin.room.players[0].frameIndex);
  const want = keys.find((k) => k > from) ?? keys[keys.length - 1];
  const seq = await teacherDoes((p) => p.click('#key-next'));
  for (const p of pages) {
    await p.waitForFunction(({ seq, want }) => {
      const r = window.fayin.room;
      return r.appliedSeq >= seq && !r.state.playing && r.players[0].frameIndex === want;
    }, { seq, want }, { timeout: kTimeout });
  }
  console.log(`key frames ${keys}; from frame ${from} the next-key button stopped every screen at ${want}`);
});

test('at the key frame of zh the cutaway of every screen lights the palate contacts on the roof, as the grid does', async () => {
  const tp = shared.teacher.page;
  const cp = shared.child.page;
  // At zh's key frame, in the cutaway, with the jaw (hidden since the parts step).
  const key = await teacherToKey(0);
  await teacherDoes((p) => p.click('button[data-view-mode="mid"]'));
  const seq = await teacherDoes((p) => p.check('#part-jaw'));
  const shown = [];
  for (const p of [tp, cp]) {
    await p.waitForFunction((seq) => window.fayin.room.appliedSeq >= seq, seq);
    await waitStill(p);
    // The patches come with the head's electrodes (GET /clips/{id}/contacts, once a player).
    await p.waitForFunction(() => window.fayin.room.players[0].view.patches, null, { timeout: kTimeout });
    shown.push(await p.evaluate(() => ({
      patches: window.fayin.room.players[0].view.contactsShown,
      grid: document.querySelector('#head-a .epg').dataset.pattern,
    })));
  }
  console.log(`frame ${key}: patches lit (teacher, child): ${shown.map((s) => `${s.patches} for ${s.grid}`).join('; ')}`);
  for (const { patches, grid } of shown) {
    assert.ok(patches > 0, `zh touches the palate, but no patch is lit (grid ${grid})`);
    assert.equal(patches, (grid.match(/#/g) || []).length, 'the patches light as many electrodes as the grid');
  }
  // On the child's cutaway the lit patches are seen: pixels of their red (head_view.js kPatchOn, #c0392b) that go
  // when the patches are hidden. At least 5 a lit patch: a whole one is some 90 pixels here, but the middle of a
  // row the tongue seals lies behind the tongue's section (238 pixels for 14 lit, 250 for 18 with the seal of zh).
  const mid = cp.locator('#views-a canvas[data-view="mid"]');
  const redraw = (visible) => cp.evaluate(async (visible) => {
    const view = window.fayin.room.players[0].view;
    view.patches.visible = visible;
    view.invalidateAll();
    await new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));
  }, visible);
  const withPatches = await mid.screenshot();
  saveArtifact('room_child_mid_zh.png', withPatches);
  await redraw(false);
  const without = await mid.screenshot();
  await redraw(true);
  const kRed = [0xc0, 0x39, 0x2b];
  const [lit, unlit] = [await countColour(env.browser, withPatches, kRed, 20), await countColour(env.browser, without, kRed, 20)];
  console.log(`child's cutaway at zh: ${lit} pixels of the patches' red, ${unlit} with the patches hidden`);
  assert.ok(lit - unlit >= 5 * shown[1].patches, `the lit patches show in only ${lit - unlit} pixels of the child's cutaway`);
});

test('the child’s socket drops while the teacher plays on; back online it resyncs from welcome', async () => {
  const tp = shared.teacher.page;
  const { page: cp, context } = shared.child;
  const before = await cp.evaluate(() => ({ welcomes: window.fayin.room.welcomes, seq: window.fayin.room.seq }));
  // An open socket survives setOffline, so the page closes it; then offline at once, before the first
  // reconnection (at least 400 ms later), so that every reconnection fails until it is back. Closed while
  // offline instead, the close handshake sometimes did not finish within 30 s on a loaded machine.
  await cp.evaluate(() => window.fayin.room.channel.socket.close());
  await context.setOffline(true);
  await cp.waitForFunction(() => window.fayin.room.status === 'reconnecting');
  await cp.waitForSelector('#connection[data-status="reconnecting"]');
  const seq = await teacherDoes((p) => p.click('#play'));
  assert.ok(seq > before.seq);
  assert.equal(await cp.evaluate(() => window.fayin.room.seq), before.seq, 'the child missed the change');
  await context.setOffline(false);
  await cp.waitForFunction(({ welcomes, seq }) => {
    const r = window.fayin.room;
    return r.welcomes > welcomes && r.status === 'open' && r.appliedSeq >= seq && r.players[0].state === 'playing';
  }, { welcomes: before.welcomes, seq }, { timeout: kPlayTimeout });
  const connections = await cp.evaluate(() => window.fayin.room.connections);
  console.log(`child reconnected: ${connections} connections, ${before.welcomes + 1} welcomes`);
  assertInStep(await syncSpread([tp, cp], 'after the rejoin', 4), 'the child resynced');
});

test('chat from the child reaches the teacher; presence shows all three', async () => {
  const tp = shared.teacher.page;
  const cp = shared.child.page;
  await cp.fill('#chat-input', '老师好 hello');
  await cp.click('#chat-send');
  await tp.waitForFunction(() => [...document.querySelectorAll('#chat-log .room-chat-line')].some((li) => /老师好 hello/.test(li.textContent)));
  const line = await tp.textContent('#chat-log .room-chat-line[data-as="child"]');
  assert.match(line, new RegExp(`${kChild} \\(child\\).*老师好 hello`));
  await tp.waitForFunction(() => document.querySelectorAll('#presence li[data-connected="true"]').length === 3);
  const who = await tp.$$eval('#presence li[data-member]', (lis) => lis.map((li) => li.dataset.as).sort());
  assert.deepEqual(who, ['child', 'parent', 'teacher']);
});

test('revoking the parent’s link ends the parent’s page', async () => {
  const tp = shared.teacher.page;
  const pp = shared.parent.page;
  await tp.click('.room-invite[data-as="parent"] .room-revoke');
  await pp.waitForSelector('#ended[data-reason="revoked"]', { state: 'visible' });
  assert.match(await pp.textContent('#ended-reason'), /Your link to this room was revoked/);
  assert.equal(await pp.evaluate(() => window.fayin.room.status), 'ended');
  await tp.waitForFunction(() => !document.querySelector('.room-invite[data-as="parent"]'));
  await tp.waitForFunction(() => document.querySelectorAll('#presence li[data-connected="true"]').length === 2);
  assert.deepEqual(unexpected(shared.parent.problems), []);
  await shared.parent.context.close();
});

test('the pair zī / zhī: both clips, the second at the same fraction, the sound source', async () => {
  const tp = shared.teacher.page;
  const cp = shared.child.page;
  // The side view only: where zh and z differ, and half the drawing for a software renderer.
  await teacherDoes((p) => p.click('button[data-view-mode="side"]'));
  await tp.check('#mode-pair');
  await tp.waitForSelector('#load-pair option[value="zi-zhi"]', { state: 'attached' });
  await tp.selectOption('#load-pair', 'zi-zhi');
  assert.equal(await tp.inputValue('#load-text-a'), 'zī');
  assert.equal(await tp.inputValue('#load-text-b'), 'zhī');
  const loaded = await teacherDoes((p) => p.click('#load-submit'));
  const clipIds = await tp.evaluate(() => window.fayin.room.state.clips.map((c) => c.id));
  assert.equal(clipIds.length, 2);
  await waitApplied(tp, loaded, clipIds);
  await waitApplied(cp, loaded, clipIds);
  assert.equal(await cp.isVisible('#head-b'), true);
  const playing = await teacherDoes((p) => p.click('#play'));
  for (const p of [tp, cp]) {
    await p.waitForFunction((seq) => window.fayin.room.appliedSeq >= seq && window.fayin.room.players.every((x) => x.state === 'playing'),
                            playing, { timeout: kPlayTimeout });
  }
  assertInStep(await syncSpread([tp, cp], 'pair playing', 4), 'both heads follow the teacher');
  await teacherDoes((p) => p.selectOption('#sound', 'right'));
  await cp.waitForFunction(() => JSON.stringify(window.fayin.room.sample().muted) === '[true,false]');
  await teacherDoes((p) => p.click('#play')); // pause, for a still picture
});

test('the teacher exaggerates the pair 2×: the child’s heads differ twice as much, and both say so', async () => {
  const tp = shared.teacher.page;
  const cp = shared.child.page;
  // The mean distance between the two heads' tongues (the articulator that tells z from zh), in mm, as drawn.
  const apart = () => cp.evaluate(() => {
    const [a, b] = window.fayin.room.players.map((p) => p.positionsOf('tongue'));
    let sum = 0;
    for (let i = 0; i < a.length; i += 3) sum += Math.hypot(a[i] - b[i], a[i + 1] - b[i + 1], a[i + 2] - b[i + 2]);
    return sum / (a.length / 3);
  });
  const badges = () => cp.evaluate(() => ['a', 'b'].map((h) => document.getElementById(`exaggerated-${h}`))
    .map((b) => ({ visible: b.checkVisibility(), text: b.textContent })));
  // At the key frame of the consonant (z, and zh at the same fraction), where the two tongues differ.
  await teacherToKey(0);
  await waitStill(cp);
  const at1 = await apart();
  assert.ok((await badges()).every((b) => !b.visible), 'no badge at 1×');
  assert.equal(await tp.isVisible('#exaggerate'), true, 'the teacher has the exaggeration control in pair mode');
  const seq = await teacherDoes((p) => p.selectOption('#exaggerate', '2'));
  await cp.waitForFunction((seq) => window.fayin.room.appliedSeq >= seq, seq);
  const at2 = await apart();
  const shown = await badges();
  const factors = await Promise.all([tp, cp].map((p) => p.evaluate(() => [window.fayin.room.state.exaggeration, window.fayin.room.pair.exaggeration])));
  console.log(`child's tongues apart: ${at1.toFixed(3)} mm at 1×, ${at2.toFixed(3)} at 2×; badges ${JSON.stringify(shown)}; ` +
              `state and pair (teacher, child) ${JSON.stringify(factors)}`);
  assert.deepEqual(factors, [[2, 2], [2, 2]]);
  assert.ok(at1 > 1, `zī's and zhī's tongues are only ${at1} mm apart`);
  assert.ok(Math.abs(at2 / at1 - 2) < 1e-3, `2× gave ${at2 / at1} times the difference on the child's screen`);
  assert.ok(shown.every((b) => b.visible && /×2/.test(b.text)), 'both of the child’s heads say they are exaggerated');
  assert.equal(await cp.isVisible('#exaggerate'), false, 'the child has no control');
  // The still picture of the screenshots below: the cutaway, exaggerated.
  await teacherDoes((p) => p.click('button[data-view-mode="mid"]'));
});

test('the teacher marks the attempt: an error record of the room’s child', async () => {
  const tp = shared.teacher.page;
  await tp.selectOption('#mark-target', 'zhī');
  await tp.click('#mark-picks button[data-produced="zī"]');
  assert.equal(await tp.inputValue('#mark-produced'), 'zī');
  await tp.fill('#mark-note', 'in the live room');
  await tp.click('#mark-submit');
  await tp.waitForFunction(() => /Saved: zhī heard as zī/.test(document.querySelector('#mark-status').textContent));
  const recordId = Number(await tp.getAttribute('#mark-status', 'data-record-id'));
  const records = await tp.evaluate(async (id) => (await (await fetch(`/api/v1/children/${id}/records`)).json()).records, shared.childId);
  const record = records.find((r) => r.id === recordId);
  assert.ok(record, 'the record is stored');
  assert.equal(record.target, 'zhi1', 'stored tone-numbered (docs/records.md)');
  assert.equal(record.produced, 'zi1');
  assert.equal(record.note, 'in the live room');
  assert.deepEqual(record.kinds, ['retroflex']);
});

test('screenshots of the teacher’s and the child’s screens, side by side', async () => {
  // The heads at the top of both screens (the steps before scrolled the teacher's to the forms).
  for (const p of [shared.teacher.page, shared.child.page]) await p.evaluate(() => window.scrollTo(0, 0));
  const [teacherPng, childPng] = await Promise.all([shared.teacher.page.screenshot(), shared.child.page.screenshot()]);
  saveArtifact('room_teacher.png', teacherPng);
  saveArtifact('room_child.png', childPng);
  const page = await env.browser.newPage({ viewport: { width: 2000, height: 800 } });
  await page.setContent(`<body style="margin:0;display:flex;gap:0;background:#333">
    <img src="data:image/png;base64,${teacherPng.toString('base64')}">
    <img src="data:image/png;base64,${childPng.toString('base64')}" style="align-self:flex-start"></body>`);
  await page.evaluate(() => Promise.all([...document.images].map((i) => i.decode())));
  saveArtifact('room_side_by_side.png', await page.screenshot());
  await page.close();
});

test('closing the room ends the child’s page', async () => {
  const tp = shared.teacher.page;
  const cp = shared.child.page;
  await tp.click('#close-room');
  await tp.click('#close-room'); // a second press: closing ends it for everyone
  await cp.waitForSelector('#ended[data-reason="closed"]', { state: 'visible' });
  assert.match(await cp.textContent('#ended-reason'), /The teacher closed the room/);
  await tp.waitForSelector('#ended[data-reason="closed"]', { state: 'visible' });
  assert.equal(await cp.isDisabled('#chat-input'), true);
  saveArtifact('room_child_closed.png', await cp.screenshot());
  // The room is gone: the teacher's list has no room.
  const rooms = await tp.evaluate(async () => (await (await fetch('/api/v1/rooms')).json()).rooms);
  assert.deepEqual(rooms, []);

  assert.deepEqual(unexpected(shared.teacher.problems), []);
  assert.deepEqual(unexpected(shared.child.problems, kOfflineNoise), []);
  for (const x of [shared.teacher, shared.child]) await x.context.close();
});
