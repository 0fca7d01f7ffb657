// The main page in Debian's headless Chromium against a real server: it loads without errors, a clip of zhī
// plays with its frames decoded and drawn and its audio set up, and at the key frame of zh the head fills
// both views and its side view differs from zī's at the mouth.
import assert from 'node:assert/strict';
import { test } from 'node:test';

import { decodePng, differingPixels, foregroundPixels, openPage, saveArtifact, serverAndBrowser } from './harness.mjs';

const env = serverAndBrowser();
// The player asks for a session (docs/accounts.md): a teacher's.
const teacher = () => ({ server: env.server, role: 'teacher', name: 'ms.li' });

// The first player on the page, once the page has made it.
async function firstPlayer(page) {
  await page.waitForFunction(() => window.fayin?.players?.length > 0, null, { timeout: 30000 });
}

// Loads `text` in player `index` and shows the key frame of its first phoneme, paused; returns the frame.
// Only waits on states, never on one particular frame being drawn: a slow renderer draws only the newest frame.
async function showKeyFrame(page, text, index = 0) {
  const key = await page.evaluate(async ({ text, index }) => {
    const p = window.fayin.players[index];
    const clip = await p.load(text);
    const key = Math.round(clip.phonemes.find(ph => ph.phoneme !== 'sil').key_ms * clip.fps / 1000);
    p.seek(key);  // from rest: a play and a pause, holding about there
    return key;
  }, { text, index });
  await page.waitForFunction(i => window.fayin.players[i].state === 'paused', index, { timeout: 60000 });
  // Paused now: a seek sends exactly the keyframe and the deltas up to the frame, and nothing after it.
  await page.evaluate(({ index, key }) => window.fayin.players[index].seek(key), { index, key });
  await page.waitForFunction(({ index, key }) => window.fayin.players[index].frameIndex === key, { index, key },
                             { timeout: 60000 });
  await page.evaluate(() => new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r))));
  return key;
}

// Screenshots of a player's two canvases, decoded; saved as artifacts under `name`.
async function shootViews(page, name, index = 0) {
  const views = {};
  for (const view of ['front', 'side']) {
    const canvas = page.locator(`canvas[data-view="${view}"]`).nth(index);
    const png = await canvas.screenshot();
    saveArtifact(`${name}_${view}.png`, png);
    views[view] = await decodePng(env.browser, png);
  }
  return views;
}

test('the page loads without errors and a clip of zhī plays: frames decoded and drawn, audio set up', async () => {
  const { page, context, problems } = await openPage(env.browser, `${env.server.url}/`, { signIn: teacher() });
  await firstPlayer(page);
  const result = await page.evaluate(async () => {
    const p = window.fayin.players[0];
    const clip = await p.load('zhī');
    const audio = p.audio.element;
    // Generous: the clip lasts 1.4 s at 0.5×; a player that never ends fails here, not at ctest's timeout.
    const ended = new Promise((resolve, reject) => {
      p.addEventListener('ended', resolve, { once: true });
      setTimeout(() => reject(new Error(`no 'ended' within 60 s; state ${p.state}`)), 60000);
    });
    let framesDuringPlay = 0;
    p.addEventListener('frame', () => framesDuringPlay++);
    // When the stream hands each frame to the player: held frames of a bundle at their times, not together.
    const handed = [];
    p.stream.addEventListener('frame', () => handed.push(performance.now()));
    p.play({ speed: 0.5 });
    await ended;
    const gaps = handed.slice(1).map((t, i) => t - handed[i]);
    return {
      frames: clip.frame_count, duration: clip.duration_ms / 1000, estimated: clip.speaker.estimated, state: p.state,
      stats: { ...p.stats }, frameIndex: p.frameIndex, framesDuringPlay,
      bundles: p.stream.bundles, gaps: gaps.length, together: gaps.filter(g => g < 5).length,
      audio: audio && { src: audio.currentSrc, readyState: audio.readyState, duration: audio.duration,
                        preservesPitch: audio.preservesPitch, playbackRate: audio.playbackRate },
    };
  });
  console.log(JSON.stringify(result));
  assert.equal(result.state, 'ended');
  assert.equal(result.estimated, true);
  // Deltas may be dropped under load (chain rule), never keyframes: at least frame 0 and the one at 0.5 s.
  assert.ok(result.stats.framesReceived >= 2, `frames received: ${result.stats.framesReceived}`);
  assert.ok(result.stats.framesReceived <= result.frames);
  assert.equal(result.stats.framesDecoded, result.stats.framesReceived);
  assert.ok(result.stats.framesDrawn >= 2 && result.framesDuringPlay >= 2, JSON.stringify(result.stats));
  assert.ok(result.frameIndex > 0);
  // At 0.5x (30 frames/s) the play's ahead_ms of 70 brings the frames two to a message; the stream hands them on
  // a frame interval apart. Handed on arrival, every other gap would be 0.
  assert.ok(result.bundles > 0, `bundles received: ${result.bundles}`);
  assert.ok(result.together < 0.25 * result.gaps, `${result.together} of ${result.gaps} frames handed within 5 ms of the one before`);
  assert.ok(result.audio, 'an audio element carries the clip audio');
  assert.match(result.audio.src, /^blob:/, 'the clip audio, fetched into a blob');
  assert.ok(result.audio.readyState >= 1, `audio readyState ${result.audio.readyState}`);
  assert.ok(Math.abs(result.audio.duration - result.duration) < 0.1, `audio ${result.audio.duration} s, clip ${result.duration} s`);
  assert.equal(result.audio.preservesPitch, true);
  assert.equal(result.audio.playbackRate, 0.5);
  assert.ok(['ready', 'playing'].includes(result.stats.audio), result.stats.audio);
  assert.deepEqual(problems, []);
  await context.close();
});

test('at the key frame of zh the head shows in both views and the side view differs from zī at the mouth', async () => {
  const { page, context, problems } = await openPage(env.browser, `${env.server.url}/`, { signIn: teacher() });
  await firstPlayer(page);
  const shots = {};
  const contacts = {};
  for (const [name, text] of [['zhi', 'zhī'], ['zi', 'zī']]) {
    const key = await showKeyFrame(page, text);
    console.log(`${text}: key frame ${key}`);
    shots[name] = await shootViews(page, `key_${name}`);
    contacts[name] = await page.locator('#epg-a .epg').getAttribute('data-pattern');
    // The mid view's patches on the palate light the same electrodes as the grid.
    await page.waitForFunction(() => window.fayin.players[0].view.patches, null, { timeout: 30000 });
    const patchesLit = await page.evaluate(() => window.fayin.players[0].view.contactsShown);
    assert.equal(patchesLit, (contacts[name].match(/#/g) || []).length, `${text}: patches lit ${patchesLit}, grid ${contacts[name]}`);
    saveArtifact(`key_${name}_epg.png`, await page.locator('#epg-a .epg').screenshot());
    console.log(`${text}: palate contacts ${contacts[name]}`);
  }
  // The midsagittal cutaway of zī (shown last): the tongue's section is capped in one flat colour, the air above it
  // is the background, and drawing the same frame again gives the same pixels.
  const mid = page.locator('canvas[data-view="mid"]').first();
  const midPng = await mid.screenshot();
  saveArtifact('key_zi_mid.png', midPng);
  const midImage = await decodePng(env.browser, midPng);
  const at = await page.evaluate(() => {
    const p = window.fayin.players[0];
    // The middle of the jaw's section at rest (the symphysis, x -12 to 0.9 mm at z = -24 mm, below the lower
    // incisor), turned with the jaw as drawn (its mesh's matrix: the frame's angle about the hinge).
    const e = p.view.mesh('jaw').matrix.elements;
    const [x, z] = [-5.5, -24];
    const jaw = [e[0] * x + e[8] * z + e[12], 0, e[2] * x + e[10] * z + e[14]];
    return {
      tongue: p.projectMm('mid', [-38, 0, -15]),
      air: p.projectMm('mid', [-30, 0, 15]),
      jaw: p.projectMm('mid', jaw),
      jawCap: p.view.mesh('jaw').getObjectByName('jaw_cap')?.material.color.getHex() ?? null,
    };
  });
  const patch = (image, { x, y }) => {
    const colours = new Set();
    for (let dy = -3; dy <= 3; dy++) {
      for (let dx = -3; dx <= 3; dx++) {
        const o = 4 * (Math.round(y + dy) * image.width + Math.round(x + dx));
        colours.add(`${image.data[o]},${image.data[o + 1]},${image.data[o + 2]}`);
      }
    }
    return [...colours];
  };
  const tongueColours = patch(midImage, at.tongue);
  const airColours = patch(midImage, at.air);
  console.log(`mid view: tongue section ${tongueColours.join(' ')}, air ${airColours.join(' ')}`);
  assert.equal(tongueColours.length, 1, `the tongue's cut face is not one flat colour (capped): ${tongueColours.join(' ')}`);
  const [r, g, b] = tongueColours[0].split(',').map(Number);
  assert.ok(r > g + 60 && r > b + 60, `the tongue's cap is not red: ${tongueColours[0]}`);
  assert.notEqual(airColours[0], tongueColours[0], 'the air above the tongue is not capped');
  // The jaw's cut is filled too, in the jaw cap's flat colour (the see-through jaw alone shows the background
  // through it, blended: not one colour, and not the cap's).
  const jawColours = patch(midImage, at.jaw);
  const cap = at.jawCap === null ? null : [at.jawCap >> 16, (at.jawCap >> 8) & 0xff, at.jawCap & 0xff];
  console.log(`mid view: jaw section ${jawColours.join(' ')} (its cap ${cap})`);
  assert.ok(cap, 'the jaw has a cap in the mid view');
  assert.equal(jawColours.length, 1, `the jaw's cut face is not one flat colour (capped): ${jawColours.join(' ')}`);
  const jawRgb = jawColours[0].split(',').map(Number);
  assert.ok(jawRgb.every((c, i) => Math.abs(c - cap[i]) <= 2), `the jaw's section is ${jawColours[0]}, its cap ${cap}`);
  await page.evaluate(() => new Promise((resolve) => {
    window.fayin.players[0].view.invalidateAll();
    requestAnimationFrame(() => requestAnimationFrame(resolve));
  }));
  assert.ok(midPng.equals(await mid.screenshot()), 'the same frame drawn again differs (z-fighting or unstable caps)');
  // The contact grid: z presses behind the teeth (the front rows), zh on the roof farther back.
  const lit = (pattern, rows) => pattern.split('/').slice(...rows).join('').includes('#');
  assert.ok(lit(contacts.zi, [0, 2]), `zī touches nothing in the front two rows: ${contacts.zi}`);
  assert.ok(!lit(contacts.zhi, [0, 2]) && lit(contacts.zhi, [2, 8]), `zhī's contact is not behind the front rows: ${contacts.zhi}`);
  for (const view of ['front', 'side']) {
    const img = shots.zhi[view];
    const fraction = foregroundPixels(img) / (img.width * img.height);
    console.log(`zhī ${view}: ${img.width}x${img.height}, ${(100 * fraction).toFixed(1)} % non-background`);
    assert.ok(fraction > 0.05, `${view} view: only ${(100 * fraction).toFixed(2)} % of the pixels show the head`);
  }
  // From the front the jaw hides the tongue's underside (head_view.js, kOccluderLayer): below the lips, over the
  // chin (|y| <= 15 mm, z -20 ... -40 mm), no pixel is the tongue's red, which showed there as a peg before.
  const chin = await page.evaluate(() => {
    const p = window.fayin.players[0];
    const pts = [];
    for (const y of [-15, 15]) for (const z of [-20, -40]) pts.push(p.projectMm('front', [10, y, z]));
    const xs = pts.map(q => q.x), ys = pts.map(q => q.y);
    return { x: Math.min(...xs), y: Math.min(...ys), width: Math.max(...xs) - Math.min(...xs), height: Math.max(...ys) - Math.min(...ys) };
  });
  const redOnChin = (img) => {
    let red = 0;
    for (let y = Math.ceil(chin.y); y < chin.y + chin.height; y++) {
      for (let x = Math.ceil(chin.x); x < chin.x + chin.width; x++) {
        const o = 4 * (y * img.width + x);
        if (img.data[o] - img.data[o + 1] > 40 && img.data[o] - img.data[o + 2] > 40) red++;
      }
    }
    return red;
  };
  assert.ok(chin.width > 10 && chin.height > 10, `chin region too small: ${JSON.stringify(chin)}`);
  for (const name of ['zhi', 'zi']) {
    const red = redOnChin(shots[name].front);
    console.log(`${name} front view, the chin ${JSON.stringify(chin)}: ${red} tongue-red pixels`);
    assert.equal(red, 0, `${name}: the tongue shows through the chin in the front view`);
  }
  // The jaw made fainter than its default from the parts panel is looked through: the tongue shows there again.
  const redFaint = async (alpha) => {
    await page.evaluate((a) => new Promise((resolve) => {
      window.fayin.players[0].view.setPartOpacity('jaw', a);
      requestAnimationFrame(() => requestAnimationFrame(resolve));
    }), alpha);
    return redOnChin(await decodePng(env.browser, await page.locator('canvas[data-view="front"]').first().screenshot()));
  };
  const faint = await redFaint(0.1);
  const back = await redFaint(0.3);
  console.log(`zi front view, the chin: ${faint} tongue-red pixels with the jaw at 0.1, ${back} at 0.3`);
  assert.ok(faint > 0, 'the jaw at 0.1 still hides the tongue');
  assert.equal(back, 0, 'the jaw back at its default hides it again');
  // Orbited round to the side, the front camera leaves the occluder out (head_view.js, aimOccluder): the tongue the
  // user turned to look at shows, where the jaw drawn to depth first would hide its lower part; turned back to the
  // front, the occluder is drawn again.
  const turned = async (occluder) => {
    const on = await page.evaluate((forced) => new Promise((resolve) => {
      const head = window.fayin.players[0].view;
      const v = head.views.find((w) => w.name === 'front');
      v.camera.position.copy(head.toWorld([-28, 290, 2]));
      v.controls.target.copy(head.toWorld([-28, 0, 2]));
      v.controls.update();
      if (forced) v.camera.layers.enable(4);
      head.invalidateAll();
      requestAnimationFrame(() => requestAnimationFrame(() => resolve(v.camera.layers.isEnabled(4))));
    }), occluder);
    const img = await decodePng(env.browser, await page.locator('canvas[data-view="front"]').first().screenshot());
    let red = 0;
    for (let o = 0; o < img.data.length; o += 4) if (img.data[o] - img.data[o + 1] > 40 && img.data[o] - img.data[o + 2] > 40) red++;
    return { on, red };
  };
  const aside = await turned(false);
  const asideOccluded = await turned(true);
  const reset = await page.evaluate(() => {
    const head = window.fayin.players[0].view;
    const v = head.views.find((w) => w.name === 'front');
    head.placeCamera(v);
    head.invalidateAll();
    return v.camera.layers.isEnabled(4);
  });
  console.log(`front camera turned to the side: occluder ${aside.on}, ${aside.red} tongue-red pixels (${asideOccluded.red} with it forced on); reset: occluder ${reset}`);
  assert.equal(aside.on, false, 'turned to the side, the front camera still draws the occluder');
  assert.ok(aside.red > asideOccluded.red, 'the occluder hides none of the tongue from the side, so the test shows nothing');
  assert.equal(reset, true, 'back at the front, the occluder is not drawn');
  // The mouth region of the side view: the box from behind the tongue's body to in front of the lips, from below
  // the chin's inside to above the palate (EMA mm, origin at the upper incisor edge), projected by the page.
  const rect = await page.evaluate(() => {
    const p = window.fayin.players[0];
    const pts = [];
    for (const x of [-45, 25]) for (const z of [-35, 20]) pts.push(p.projectMm('side', [x, 0, z]));
    const xs = pts.map(q => q.x), ys = pts.map(q => q.y);
    return { x: Math.min(...xs), y: Math.min(...ys), width: Math.max(...xs) - Math.min(...xs), height: Math.max(...ys) - Math.min(...ys) };
  });
  const differ = differingPixels(shots.zhi.side, shots.zi.side, rect);
  const area = rect.width * rect.height;
  console.log(`side view mouth region ${JSON.stringify(rect)}: ${differ} of ${Math.round(area)} pixels differ between zhī and zī`);
  assert.ok(rect.width > 20 && rect.height > 20, `mouth region too small: ${JSON.stringify(rect)}`);
  assert.ok(differ > 0.01 * area, `zhī and zī look the same in the side view's mouth region (${differ} pixels differ)`);
  assert.deepEqual(problems, []);
  await context.close();
});

test('the controls: typed text shows its decomposition and timeline, speed, Space, language, a bad text', async () => {
  const { page, context, problems } = await openPage(env.browser, `${env.server.url}/`, { signIn: teacher() });
  await firstPlayer(page);
  await page.fill('#text-input', 'zhī 知');
  await page.press('#text-input', 'Enter');
  await page.waitForFunction(() => window.fayin.players[0].clip?.text === 'zhī 知' &&
                                   document.querySelector('#decomposition-a table') &&
                                   document.querySelector('#timeline-a button') &&
                                   document.querySelector('#trajectories .uplot'), null, { timeout: 30000 });
  // The reading in one line beside the text; the table opens from it.
  assert.match(await page.textContent('#reading-summary-a'), /^zh \+ -i\[ʅ\] 1 · zh \+ -i\[ʅ\] 1$/);
  await page.click('#reading-summary-a');
  const shown = await page.evaluate(() => ({
    decomposition: document.getElementById('decomposition-a').innerText,
    segments: document.querySelectorAll('#timeline-a button').length,
    phonemes: window.fayin.players[0].clip.phonemes.length,
    charts: document.querySelectorAll('#trajectories .uplot').length,
  }));
  console.log(JSON.stringify(shown));
  assert.equal((shown.decomposition.match(/zh/g) || []).length >= 2, true, shown.decomposition);
  assert.match(shown.decomposition, /阴平|high level/);
  assert.ok(shown.segments >= shown.phonemes, `${shown.segments} timeline segments for ${shown.phonemes} phonemes`);
  assert.ok(shown.charts >= 1, 'the trajectories panel draws its charts');

  await page.click('.speeds [data-speed="0.25"]');
  assert.equal(await page.getAttribute('.speeds [data-speed="0.25"]', 'aria-pressed'), 'true');
  await page.locator('#play').focus();
  await page.keyboard.press('Space');
  await page.waitForFunction(() => window.fayin.players[0].state === 'playing', null, { timeout: 10000 });
  const speed = await page.evaluate(() => [window.fayin.players[0].speed, window.fayin.players[0].audio.element.playbackRate]);
  assert.deepEqual(speed, [0.25, 0.25]);
  await page.waitForFunction(() => window.fayin.players[0].frameIndex > 3, null, { timeout: 30000 });
  await page.keyboard.press('Space');
  await page.waitForFunction(() => window.fayin.players[0].state === 'paused', null, { timeout: 10000 });
  // Frames sent before the pause reached the server may still be drawn: read the frame once they are.
  await page.waitForTimeout(500);
  const held = await page.evaluate(() => window.fayin.players[0].frameIndex);
  await page.waitForTimeout(1000);
  assert.equal(await page.evaluate(() => window.fayin.players[0].frameIndex), held, 'paused means no new frame drawn');
  // The timeline highlights the phoneme of the frame shown.
  const current = await page.evaluate(() => document.querySelector('#timeline-a [aria-current="true"]')?.textContent);
  assert.ok(current, 'a timeline segment is marked current');

  // Key-frame stepping: '.' and the next-key button go to the following phoneme's key frame, ',' back.
  const keys = await page.evaluate(() => {
    const c = window.fayin.players[0].clip;
    return [...new Set(c.phonemes.filter(p => p.phoneme !== 'sil').map(p => Math.min(c.frame_count - 1, Math.round(p.key_ms * c.fps / 1000))))];
  });
  assert.ok(keys.length >= 3, `key frames ${keys}`);
  await page.evaluate(() => window.fayin.players[0].seek(0));
  await page.waitForFunction(() => window.fayin.players[0].frameIndex === 0, null, { timeout: 30000 });
  await page.locator('body').focus();
  await page.keyboard.press('.');
  await page.waitForFunction(k => window.fayin.players[0].frameIndex === k, keys[0], { timeout: 30000 });
  await page.click('#key-next');
  await page.waitForFunction(k => window.fayin.players[0].frameIndex === k, keys[1], { timeout: 30000 });
  await page.keyboard.press(',');
  await page.waitForFunction(k => window.fayin.players[0].frameIndex === k, keys[0], { timeout: 30000 });
  assert.equal(await page.evaluate(() => window.fayin.players[0].state), 'paused', 'a key-frame step leaves the head paused');

  await page.click('[data-lang="en"]');
  assert.equal((await page.textContent('#show')).trim(), 'Show');
  await page.click('[data-lang="zh"]');
  assert.notEqual((await page.textContent('#show')).trim(), 'Show');
  assert.equal(await page.getAttribute('html', 'lang'), 'zh-CN');

  await page.fill('#text-input', 'zhx1');
  await page.press('#text-input', 'Enter');
  await page.waitForSelector('#message:not([hidden])', { timeout: 10000 });
  const message = await page.textContent('#message');
  console.log(`bad text: ${message}`);
  assert.match(message, /zhx1/);
  // The browser logs the 422 answer itself; nothing else may have gone wrong.
  assert.deepEqual(problems.filter(p => !/422|status of 422/.test(p)), []);
  assert.ok(problems.length > 0 && problems.every(p => /422/.test(p)), JSON.stringify(problems));
  await context.close();
});

test('a pause sent right after play holds, and of two loads in flight the newer wins', async () => {
  const { page, context, problems } = await openPage(env.browser, `${env.server.url}/`, { signIn: teacher() });
  await firstPlayer(page);
  const result = await page.evaluate(async () => {
    const p = window.fayin.players[0];
    await p.load('zhī');
    p.play({ speed: 0.25 });
    p.pause();  // before the server has answered the play
    // A dropped pause lets the clip (2.8 s at 0.25×) play to its end; a kept one holds within moments.
    const settled = Date.now() + 30000;
    while (p.state !== 'paused' && p.state !== 'ended' && Date.now() < settled) await new Promise(r => setTimeout(r, 50));
    await new Promise(r => setTimeout(r, 3000));
    const paused = { state: p.state, frame: p.frameIndex };
    const older = p.load('shī').then(() => 'loaded', e => e.name);
    const newer = p.load('sī').then(() => 'loaded', e => e.name);
    return { paused, older: await older, newer: await newer, text: p.clip.text, state: p.state };
  });
  console.log(JSON.stringify(result));
  assert.equal(result.paused.state, 'paused');
  assert.equal(result.older, 'AbortError');
  assert.equal(result.newer, 'loaded');
  assert.equal(result.text, 'sī');
  assert.equal(result.state, 'ready');
  assert.deepEqual(problems, []);
  await context.close();
});
