// Child mode on a tablet (768×1024, touch) in Debian's headless Chromium against a real server: nothing to
// type, big targets, one drill item at a time; Next moves on and plays the next text, Repeat plays it again.
import assert from 'node:assert/strict';
import { test } from 'node:test';

import { countColour, decodePng, foregroundPixels, openPage, saveArtifact, serverAndBrowser } from './harness.mjs';

const env = serverAndBrowser();
// Free practice is for a signed-in device; a teacher's here (a child's device signs in with a code: records.test.mjs).
const teacher = () => ({ server: env.server, role: 'teacher', name: 'ms.li' });

// Resolves with the player's frames-drawn count once it has drawn `more` frames beyond `since`.
function framesDrawnBeyond(page, since, more = 2) {
  return page.waitForFunction(({ since, more }) => {
    const p = window.fayin?.players?.[0];
    return p && p.stats.framesDrawn >= since + more ? p.stats.framesDrawn : false;
  }, { since, more }, { timeout: 60000 }).then(h => h.jsonValue());
}

// A tablet layout: no sideways scrolling and every visible button at least 64 px both ways.
async function expectTabletLayout(page) {
  const layout = await page.evaluate(() => ({
    scrollWidth: document.scrollingElement.scrollWidth, innerWidth: window.innerWidth,
    smallest: Math.min(...[...document.querySelectorAll('button')].filter(b => b.offsetParent)
      .map(b => Math.min(b.getBoundingClientRect().width, b.getBoundingClientRect().height))),
  }));
  console.log(JSON.stringify(layout));
  assert.ok(layout.scrollWidth <= layout.innerWidth, `page is ${layout.scrollWidth} px wide in a ${layout.innerWidth} px screen`);
  assert.ok(layout.smallest >= 64, `a button is only ${layout.smallest} px`);
}

test('at 768×1024 the start screen offers the groups and the pairs with big targets and no sideways scroll', async () => {
  const { page, context, problems } = await openPage(env.browser, `${env.server.url}/child.html`, { width: 768, height: 1024, touch: true, signIn: teacher() });
  await page.waitForFunction(() => document.querySelectorAll('#choices button').length > 0, null, { timeout: 30000 });
  const choices = await page.evaluate(() => [...document.querySelectorAll('#choices button')].map(b => b.textContent.trim()));
  console.log(JSON.stringify(choices));
  assert.equal(choices.length, 4, 'three groups of Table 3 and the pairs of Table 2');
  await expectTabletLayout(page);
  saveArtifact('child_start.png', await page.screenshot());
  assert.deepEqual(problems, []);
  await context.close();
});

test('a child taps through the retroflex drill: each item plays on the head, Next and Repeat work', async () => {
  const { page, context, problems } = await openPage(env.browser, `${env.server.url}/child.html?group=retroflex`,
                                                     { width: 768, height: 1024, touch: true, signIn: teacher() });
  await page.waitForFunction(() => !document.getElementById('drill').hidden, null, { timeout: 30000 });
  const drawn1 = await framesDrawnBeyond(page, 0);
  const first = await page.evaluate(() => ({ word: document.getElementById('word').textContent,
                                             progress: document.getElementById('progress').textContent }));
  console.log(`first item: ${JSON.stringify(first)}, ${drawn1} frames drawn`);
  assert.match(first.progress, /^1 \/ 7$/);
  assert.match(first.word, /zī/);

  await page.tap('#next');
  await page.waitForFunction(() => document.getElementById('progress').textContent.startsWith('2 '), null, { timeout: 30000 });
  // The frames counted from here on are the new clip's: the player holds it once its load is done.
  const since = await page.waitForFunction(() => {
    const p = window.fayin.players[0];
    return p.clip?.text === 'cī' ? p.stats.framesDrawn : false;
  }, null, { timeout: 30000 }).then(h => h.jsonValue());
  const drawn2 = await framesDrawnBeyond(page, since);
  const second = await page.evaluate(() => document.getElementById('word').textContent);
  console.log(`second item: ${second}, ${drawn2} frames drawn in all`);
  assert.match(second, /cī/);

  // Repeat starts the clip again: a new play, answered by the server, frames drawn after it.
  await page.evaluate(() => {
    window.__plays = 0;
    window.fayin.players[0].addEventListener('playing', () => window.__plays++);
  });
  await page.tap('#repeat');
  await page.waitForFunction(() => window.__plays > 0, null, { timeout: 30000 });
  const afterRepeat = await page.evaluate(() => window.fayin.players[0].stats.framesDrawn);
  const drawn3 = await framesDrawnBeyond(page, afterRepeat);
  console.log(`after Repeat: ${drawn3} frames drawn in all`);

  const canvases = await page.evaluate(() => [...document.querySelectorAll('#views canvas')].map(c => c.dataset.view));
  assert.deepEqual(canvases, ['mid', 'front'], 'the cutaway (inside the mouth) first, then the face');
  await expectTabletLayout(page);
  // Nothing of the drill is cut at the bottom: the speeds and Again / Next end inside the 1024 px screen.
  const bottoms = await page.evaluate(() => ({
    innerHeight: window.innerHeight,
    speeds: document.querySelector('.child-speeds').getBoundingClientRect().bottom,
    actions: document.querySelector('.child-actions').getBoundingClientRect().bottom,
  }));
  console.log(JSON.stringify(bottoms));
  assert.ok(bottoms.speeds <= bottoms.innerHeight && bottoms.actions <= bottoms.innerHeight, JSON.stringify(bottoms));
  const png = await page.screenshot();
  saveArtifact('child_drill.png', png);
  const mid = await decodePng(env.browser, await page.locator('#views canvas[data-view="mid"]').screenshot());
  assert.ok(foregroundPixels(mid) > 0.05 * mid.width * mid.height, 'the cutaway shows the inside of the mouth');
  assert.ok(await page.locator('#epg .epg').isVisible(), 'the palate-contact grid is shown');
  assert.deepEqual(problems, []);
  await context.close();
});

test('a pair item draws the part that tells its two texts apart orange: the tongue tip for zī / zhī, the velum for lē / nē', async () => {
  const { page, context, problems } = await openPage(env.browser, `${env.server.url}/child.html?pair=zi-zhi`,
                                                     { width: 768, height: 1024, touch: true, signIn: teacher() });
  const emphasis = (text) => page.waitForFunction((text) => {
    const p = window.fayin?.players?.[0];
    return p?.clip?.text === text && p.view.emphasized?.length
      ? { parts: p.view.emphasized, around: p.view.emphasisAround, word: document.getElementById('word').textContent }
      : false;
  }, text, { timeout: 60000 }).then(h => h.jsonValue());
  const zi = await emphasis('zī');
  console.log(`zī / zhī: ${JSON.stringify(zi)}`);
  assert.match(zi.word, /zī.*zhī/s);
  assert.deepEqual(zi.parts, ['tongue']);
  assert.equal(zi.around, 'apex', 'only the tongue tip, not the whole tongue');
  await framesDrawnBeyond(page, await page.evaluate(() => window.fayin.players[0].stats.framesDrawn));
  const mid = await page.locator('#views canvas[data-view="mid"]').screenshot();
  saveArtifact('child_pair_zi_zhi.png', await page.screenshot());
  const orange = await countColour(env.browser, mid, [0xff, 0x6a, 0x00], 60);
  console.log(`child's cutaway: ${orange} orange pixels`);
  assert.ok(orange > 200, `the tongue tip is orange in only ${orange} pixels of the child's cutaway`);

  await page.goto(`${env.server.url}/child.html?pair=le-ne`);
  const le = await emphasis('lē');
  console.log(`lē / nē: ${JSON.stringify(le)}`);
  assert.deepEqual(le.parts, ['velum']);
  assert.equal(le.around, null);
  assert.deepEqual(problems, []);
  await context.close();
});
