// Pair mode in Debian's headless Chromium against a real server: /?pair=zi-zhi shows two heads, loads zī and
// zhī, plays them together, and draws on each head the other's tongue as a ghost.
import assert from 'node:assert/strict';
import { test } from 'node:test';

import { countColour, decodePng, differingPixels, openPage, saveArtifact, serverAndBrowser } from './harness.mjs';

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
  // Pair mode names the articulator that tells z from zh and draws it orange on both heads; the other head's is a
  // blue outline, which shows in the cutaway too (its cut leaves the tongue open: a front-faces-only ghost drew
  // nothing there).
  const shown = await page.evaluate(() => ({
    emphasized: window.fayin.players.slice(0, 2).map(p => p.view.emphasized),
    articulator: window.fayin.pair.articulator,
    legend: document.getElementById('pair-articulator').textContent,
  }));
  console.log(JSON.stringify(shown));
  assert.deepEqual(shown.emphasized, [['tongue'], ['tongue']]);
  assert.equal(shown.articulator.articulator, 'tip');
  assert.deepEqual([shown.articulator.a, shown.articulator.b], ['z', 'zh']);
  assert.match(shown.legend, /\bz\b.*\bzh\b/);
  const mid = () => page.locator('canvas[data-view="mid"]').first();
  const midGhosted = await mid().screenshot();
  const blue = await countColour(env.browser, midGhosted, [0x2f, 0x7d, 0xe1]);
  const orange = await countColour(env.browser, midGhosted, [0xff, 0x6a, 0x00], 60);
  console.log(`mid view of the zī head: ${blue} pixels of the blue outline, ${orange} orange`);
  assert.ok(blue > 150, `the outline of zhī's tongue covers only ${blue} pixels of the cutaway`);
  assert.ok(orange > 600, `the emphasized tongue tip covers only ${orange} pixels of the cutaway`);
  // Only the tongue's front is orange, where its tip is in this frame: a point 4 mm from the apex towards the
  // tongue's centre is orange, the centre (30 mm and more behind the tip) the tongue's own red.
  const probes = await page.evaluate(() => {
    const view = window.fayin.players[0].view;
    const p = view.positionsOf('tongue');
    const centre = [0, 0, 0];
    for (let i = 0; i < p.length; i += 3) for (let k = 0; k < 3; k++) centre[k] += p[i + k] / (p.length / 3);
    centre[1] = 0;
    const apex = view.apexTint.value.toArray();
    const dist = Math.hypot(apex[0] - centre[0], apex[2] - centre[2]);
    const near = [0, 1, 2].map(k => apex[k] + (4 * (centre[k] - apex[k])) / dist);
    near[1] = 0;
    return { around: view.emphasisAround, dist, near: view.project('mid', near), centre: view.project('mid', centre) };
  });
  const midImage = await decodePng(env.browser, midGhosted);
  const rgbAt = ({ x, y }) => {
    const i = (Math.round(y) * midImage.width + Math.round(x)) * 4;
    return [...midImage.data.slice(i, i + 3)];
  };
  const isOrange = ([r, g, b]) => r > 180 && g > 50 && g < 150 && b < 60;
  console.log(`tip-only emphasis: apex ${probes.dist.toFixed(1)} mm from the tongue's centre; ` +
              `near the tip ${rgbAt(probes.near)}, at the centre ${rgbAt(probes.centre)}`);
  assert.equal(probes.around, 'apex');
  assert.ok(probes.dist > 25, `the apex is only ${probes.dist} mm from the tongue's centre`);
  assert.ok(isOrange(rgbAt(probes.near)), `near the tongue tip the cutaway is ${rgbAt(probes.near)}, not orange`);
  assert.ok(!isOrange(rgbAt(probes.centre)), `the tongue's centre is orange too (${rgbAt(probes.centre)})`);

  // Exaggeration 2×: the two tongues differ twice as much, about the same midpoint; each head says so.
  const apart = () => page.evaluate(() => {
    const [a, b] = window.fayin.players.slice(0, 2).map(p => p.positionsOf('tongue'));
    let sum = 0;
    for (let i = 0; i < a.length; i += 3) sum += Math.hypot(a[i] - b[i], a[i + 1] - b[i + 1], a[i + 2] - b[i + 2]);
    return sum / (a.length / 3);
  });
  const at1 = await apart();
  await page.selectOption('#pair-exaggerate', '2');
  const at2 = await apart();
  const badges = await page.evaluate(() => ['a', 'b'].map(h => document.getElementById(`exaggerated-${h}`))
    .map(b => ({ hidden: b.hidden, text: b.textContent })));
  await page.evaluate(() => new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r))));
  saveArtifact('pair_left_mid_2x.png', await mid().screenshot());
  await page.selectOption('#pair-exaggerate', '1');
  const back = await apart();
  console.log(`tongues apart: ${at1.toFixed(3)} mm at 1x, ${at2.toFixed(3)} at 2x, ${back.toFixed(3)} back at 1x; ${JSON.stringify(badges)}`);
  assert.ok(at1 > 1, `zī's and zhī's tongues are only ${at1} mm apart at their key frames`);
  assert.ok(Math.abs(at2 / at1 - 2) < 1e-3, `2x exaggeration gave ${at2 / at1} times the difference`);
  assert.ok(Math.abs(back - at1) < 1e-4, 'back at 1x the heads show the frames as synthesized');
  assert.ok(badges.every(b => !b.hidden && /2/.test(b.text)), 'both heads say they are exaggerated');
  assert.ok(await page.evaluate(() => ['a', 'b'].every(h => document.getElementById(`exaggerated-${h}`).hidden)));

  // The same frame drawn again gives the same pixels: the ghost does not z-fight with the tongue.
  await page.evaluate(async () => {
    window.fayin.players[0].view.invalidateAll();
    await new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)));
  });
  assert.ok(ghosted.equals(await side().screenshot()), 'a redraw of the ghosted frame differs');
  assert.ok(midGhosted.equals(await mid().screenshot()), 'a redraw of the ghosted cutaway differs');
  await page.evaluate(async () => {
    window.fayin.players[0].view.setGhost('tongue', null);
    await new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)));
  });
  const plain = await decodePng(env.browser, await side().screenshot());
  const differ = differingPixels(plain, await decodePng(env.browser, ghosted), { x: 0, y: 0, width: plain.width, height: plain.height });
  // At least 0.05 % of the view: 100 pixels of the 513×385 side view the page had before its views were fitted to
  // the viewport (tests/web/layout.test.mjs); the views are smaller now (a pair at 1280×900 has ~140 px side views).
  const minDiffer = Math.ceil(plain.width * plain.height * 5e-4);
  console.log(`ghost of zhī's tongue on the zī head: ${differ} pixels differ of ${plain.width}×${plain.height} (at least ${minDiffer})`);
  assert.ok(differ > minDiffer, `the ghost changed only ${differ} pixels`);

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

  // "Show the difference" stops both heads at the key frame of the phoneme that tells them apart (z, zh).
  const differing = await page.evaluate(() => window.fayin.players.slice(0, 2).map(p => {
    const z = p.clip.phonemes.filter(x => x.phoneme !== 'sil')[0];
    return { phoneme: z.phoneme, frame: Math.round(z.key_ms * p.clip.fps / 1000) };
  }));
  assert.deepEqual(differing.map(d => d.phoneme), ['z', 'zh']);
  await page.click('#pair-difference');
  await page.waitForFunction(frames => window.fayin.players.slice(0, 2).every((p, i) => p.frameIndex === frames[i] &&
                                                                             p.state !== 'playing'),
                             differing.map(d => d.frame), { timeout: 60000 });
  saveArtifact('pair.png', await page.screenshot());
  assert.deepEqual(problems, []);
  await context.close();
});

test('?pair=le-ne draws the velum, which tells l from n, orange with the other head\'s velum as the outline', async () => {
  const { page, context, problems } = await openPage(env.browser, `${env.server.url}/?pair=le-ne`, { signIn: teacher() });
  await page.waitForFunction(() => window.fayin?.pair?.articulator &&
                                   window.fayin.players.slice(0, 2).every(p => p.clip && p.state === 'ready'), null,
                             { timeout: 60000 });
  const keys = await page.evaluate(() => window.fayin.players.slice(0, 2).map(p => {
    const consonant = p.clip.phonemes.filter(x => x.phoneme !== 'sil')[0];
    return Math.round(consonant.key_ms * p.clip.fps / 1000);
  }));
  await page.click('#pair-difference');
  await page.waitForFunction(k => window.fayin.players.slice(0, 2).every((p, i) => p.frameIndex === k[i] && p.state !== 'playing'),
                             keys, { timeout: 60000 });
  await page.evaluate(() => new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r))));
  const shown = await page.evaluate(() => ({
    articulator: window.fayin.pair.articulator,
    emphasized: window.fayin.players.slice(0, 2).map(p => p.view.emphasized),
    ghosts: window.fayin.players.slice(0, 2).map(p => Object.fromEntries([...p.view.ghosts].map(([part, g]) => [part, g.outline.visible]))),
    legend: document.getElementById('pair-articulator').textContent,
    // The nasal's velum hangs lower: its lowest point against the lateral's (mm, z up).
    lowest: window.fayin.players.slice(0, 2).map(p => {
      const v = p.view.positionsOf('velum');
      let low = Infinity;
      for (let i = 2; i < v.length; i += 3) low = Math.min(low, v[i]);
      return low;
    }),
  }));
  console.log(JSON.stringify({ ...shown, articulator: undefined }));
  assert.equal(shown.articulator.articulator, 'velum');
  assert.deepEqual([shown.articulator.a, shown.articulator.b], ['l', 'n']);
  assert.deepEqual(shown.emphasized, [['velum'], ['velum']]);
  assert.ok(shown.ghosts.every(g => g.velum === true && g.tongue !== true), `ghosts shown: ${JSON.stringify(shown.ghosts)}`);
  assert.match(shown.legend, /velum/);
  assert.ok(shown.lowest[1] < shown.lowest[0] - 2, `nē's velum reaches ${shown.lowest[1]} mm, lē's ${shown.lowest[0]}`);
  const mid = await page.locator('canvas[data-view="mid"]').nth(1).screenshot();
  saveArtifact('pair_right_mid_le_ne.png', mid);
  const orange = await countColour(env.browser, mid, [0xff, 0x6a, 0x00], 60);
  const blue = await countColour(env.browser, mid, [0x2f, 0x7d, 0xe1]);
  console.log(`mid view of the nē head: ${orange} orange pixels (its velum), ${blue} of lē's velum's outline`);
  assert.ok(orange > 300 && blue > 100, `the velum draws ${orange} orange and ${blue} blue pixels`);
  assert.deepEqual(problems, []);
  await context.close();
});
