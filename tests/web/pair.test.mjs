// Pair mode in Debian's headless Chromium against a real server: /?pair=zi-zhi shows two heads, loads zī and
// zhī, plays them together, and draws on each head the other's tongue as a ghost.
import assert from 'node:assert/strict';
import { test } from 'node:test';

import { decodePng, differingPixels, openPage, saveArtifact, serverAndBrowser } from './harness.mjs';

const env = serverAndBrowser();
// The player asks for a session (docs/accounts.md): a teacher's.
const teacher = () => ({ server: env.server, role: 'teacher', name: 'ms.li' });

test('?pair=zi-zhi plays zī and zhī side by side, each head showing the other tongue as a ghost', async () => {
  const { page, context, problems } = await openPage(env.browser, `${env.server.url}/?pair=zi-zhi`, { signIn: teacher() });
  await page.waitForFunction(() => window.fayin?.players?.length >= 2 &&
                                   window.fayin.players.slice(0, 2).every(p => p.clip && p.state === 'ready'), null,
                             { timeout: 60000 });
  const loaded = await page.evaluate(() => ({
    texts: window.fayin.players.slice(0, 2).map(p => p.clip.text),
    headB: !document.getElementById('head-b').hidden,
    canvases: document.querySelectorAll('canvas[data-view]').length,
    options: document.querySelectorAll('#pair-select option').length,
  }));
  console.log(JSON.stringify(loaded));
  assert.deepEqual(loaded.texts, ['zī', 'zhī']);
  assert.equal(loaded.headB, true);
  assert.equal(loaded.canvases, 6, 'the cutaway, front and side of each head');
  assert.ok(loaded.options >= 10, 'the ten pairs of Table 2 to choose from');

  // At the key frame of each clip's consonant the tongues differ (at rest they coincide); without the ghost,
  // then with it: the other tongue changes the side view of the left head.
  const keys = await page.evaluate(() => window.fayin.players.slice(0, 2).map(p => {
    const key = Math.round(p.clip.phonemes[0].key_ms * p.clip.fps / 1000);
    p.seek(key);
    return key;
  }));
  // From rest a seek is a play and a pause; once both are paused a second seek lands exactly. Waits are on
  // the frame shown, not on a 'frame' event: a slow renderer draws only the newest frame.
  await page.waitForFunction(() => window.fayin.players.slice(0, 2).every(p => p.state === 'paused'), null, { timeout: 60000 });
  await page.evaluate(k => window.fayin.players.slice(0, 2).forEach((p, i) => p.seek(k[i])), keys);
  await page.waitForFunction(k => window.fayin.players.slice(0, 2).every((p, i) => p.frameIndex === k[i]), keys,
                             { timeout: 60000 });
  // A seek of a player that never played is a play and a pause: wait until both hold still (no frame drawn
  // for 300 ms), or a late frame would put the ghost back between the two screenshots.
  await page.waitForFunction(() => {
    const ps = window.fayin.players.slice(0, 2);
    const drawn = ps.map(p => p.stats.framesDrawn).join();
    const still = window.__pairDrawn === drawn && performance.now() - window.__pairSince > 300;
    if (window.__pairDrawn !== drawn) [window.__pairDrawn, window.__pairSince] = [drawn, performance.now()];
    return still && ps.every(p => p.state !== 'playing');
  }, null, { timeout: 20000, polling: 50 }).catch(async e => {
    throw new Error(`${e.message}; states ${await page.evaluate(() => window.fayin.players.map(p => p.state).join())}`);
  });
  // The ghost Pair put on the left head, as drawn; then the same view without it.
  const side = () => page.locator('canvas[data-view="side"]').first();
  const ghosted = await side().screenshot();
  saveArtifact('pair_left_side_ghost.png', ghosted);
  saveArtifact('pair_left_mid_ghost.png', await page.locator('canvas[data-view="mid"]').first().screenshot());
  // The same frame drawn again gives the same pixels: the ghost does not z-fight with the tongue.
  await page.evaluate(async () => {
    window.fayin.players[0].view.invalidateAll();
    await new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)));
  });
  assert.ok(ghosted.equals(await side().screenshot()), 'a redraw of the ghosted frame differs');
  await page.evaluate(async () => {
    window.fayin.players[0].view.setGhost('tongue', null);
    await new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)));
  });
  const plain = await decodePng(env.browser, await side().screenshot());
  const differ = differingPixels(plain, await decodePng(env.browser, ghosted), { x: 0, y: 0, width: plain.width, height: plain.height });
  console.log(`ghost of zhī's tongue on the zī head: ${differ} pixels differ`);
  assert.ok(differ > 100, `the ghost changed only ${differ} pixels`);

  const before = await page.evaluate(() => window.fayin.players.slice(0, 2).map(p => p.stats.framesDrawn));
  await page.click('#play');
  // Both heads play to their ends (the two clips differ in length by a frame or two).
  await page.waitForFunction(() => window.fayin.players.slice(0, 2).every(p => p.state === 'ended'), null,
                             { timeout: 60000, polling: 200 });
  const played = await page.evaluate(() => window.fayin.players.slice(0, 2).map(p => ({ ...p.stats, muted: p.muted })));
  console.log(JSON.stringify(played));
  assert.ok(played.every(s => s.framesReceived >= 2), 'both heads received frames');
  assert.ok(played.every((s, i) => s.framesDrawn >= before[i] + 2), 'both heads drew frames while playing');
  assert.deepEqual(played.map(s => s.muted), [false, true], 'sound from the left head by default');
  saveArtifact('pair.png', await page.screenshot());
  assert.deepEqual(problems, []);
  await context.close();
});
