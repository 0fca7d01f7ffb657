// The player fits a laptop (1366×768) and a tablet (768×1024), one head or a pair: at the top of the page, every
// view of every head and the Play button lie inside the viewport, none of the views collapsed (issue 22).
import assert from 'node:assert/strict';
import { test } from 'node:test';

import { openPage, saveArtifact, serverAndBrowser } from './harness.mjs';

const env = serverAndBrowser();
const teacher = () => ({ server: env.server, role: 'teacher', name: 'ms.li' });

const kScreens = [
  { name: 'laptop', width: 1366, height: 768 },
  { name: 'tablet', width: 768, height: 1024, touch: true },
];
const kModes = [
  { name: 'single', query: '?text=zhī', heads: 1 },
  { name: 'pair', query: '?pair=zi-zhi', heads: 2 },
];
const kMinViewPx = 80; // the smallest view (a pair's front view on a tablet) is ~100 px wide: not collapsed

// The rectangles of the visible views and of Play, once the heads' sizes have held still for a few frames.
async function settledRects(page) {
  let last = '';
  for (let i = 0; i < 50; i++) {
    const rects = await page.evaluate(() => new Promise((resolve) => requestAnimationFrame(() => requestAnimationFrame(() => {
      const box = (el) => { const r = el.getBoundingClientRect(); return { x: r.left, y: r.top, right: r.right, bottom: r.bottom }; };
      const views = [...document.querySelectorAll('canvas[data-view]')].filter((c) => c.offsetParent)
        .map((c) => ({ view: c.dataset.view, ...box(c) }));
      resolve({ views, play: box(document.getElementById('play')), scrollY: window.scrollY,
                viewport: { width: window.innerWidth, height: window.innerHeight } });
    }))));
    const key = JSON.stringify(rects);
    if (key === last) return rects;
    last = key;
    await page.waitForTimeout(200);
  }
  throw new Error(`the layout did not settle: ${last}`);
}

function assertInside(what, r, viewport) {
  assert.ok(r.x >= 0 && r.y >= 0 && r.right <= viewport.width && r.bottom <= viewport.height,
            `${what} at ${JSON.stringify(r)} is outside the ${viewport.width}×${viewport.height} viewport`);
}

for (const screen of kScreens) {
  for (const mode of kModes) {
    test(`${screen.name} ${screen.width}×${screen.height}, ${mode.name}: the heads' views and Play are inside the viewport`, async () => {
      const { page, context, problems } = await openPage(env.browser, `${env.server.url}/${mode.query}`,
                                                         { width: screen.width, height: screen.height, touch: screen.touch, signIn: teacher() });
      await page.waitForFunction((n) => window.fayin?.players?.length >= n &&
                                        window.fayin.players.slice(0, n).every((p) => p.clip && p.state === 'ready'),
                                 mode.heads, { timeout: 60000 });
      const rects = await settledRects(page);
      console.log(JSON.stringify(rects));
      assert.equal(rects.scrollY, 0);
      assert.equal(rects.views.length, 3 * mode.heads, 'the cutaway, front and side of each head');
      for (const v of rects.views) {
        assertInside(`the ${v.view} view`, v, rects.viewport);
        assert.ok(v.right - v.x >= kMinViewPx && v.bottom - v.y >= kMinViewPx, `the ${v.view} view is ${JSON.stringify(v)}`);
      }
      assertInside('Play', rects.play, rects.viewport);
      saveArtifact(`layout_${mode.name}_${screen.width}x${screen.height}.png`, await page.screenshot());
      assert.deepEqual(problems, []);
      await context.close();
    });
  }
}

test("an administrator's player header links to every staff page, Administration among them", async () => {
  const { page, context, problems } = await openPage(env.browser, `${env.server.url}/`,
                                                     { width: 1366, height: 768, signIn: { server: env.server, role: 'admin', name: 'boss' } });
  await page.waitForSelector('#staff-nav a[href="/admin.html"]', { timeout: 30000 });
  const links = await page.$$eval('#staff-nav a', (as) => as.map((a) => a.getAttribute('href')));
  assert.ok(links.includes('/teacher.html') && links.includes('/child.html'), links.join(' '));
  assert.equal(await page.getAttribute('#staff-nav a[href="/"]', 'aria-current'), 'page');
  assert.deepEqual(problems, []);
  await context.close();
});
