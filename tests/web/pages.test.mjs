// Every page of web/ in Debian's headless Chromium against a real server, signed in as an administrator, under the
// Content-Security-Policy the server itself sends with every page (script-src 'self' 'wasm-unsafe-eval' 'sha256-…',
// the hash of web/js/page_head.js's map, computed by the server at start; default-src 'self', object-src,
// base-uri and frame-ancestors 'none'): each page loads with no securitypolicyviolation event, console error, page
// error, failed request or error status; holds exactly one import map, the text of page_head.js, ahead of every
// module script; and, child mode aside, the shared header (ui/header.js): the title and the two language buttons,
// the current language pressed. The same policy without the hash refuses the map, which the test sees as a
// violation and an error on the page: the check can fail. The stylesheets page_head.js writes hold back the first
// paint and the modules as the page's own <link>s would: a late one is loaded before either.
import assert from 'node:assert/strict';
import { createHash } from 'node:crypto';
import { readdirSync, readFileSync } from 'node:fs';
import { test } from 'node:test';

import { openPage, serverAndBrowser } from './harness.mjs';

const env = serverAndBrowser();
const kTimeout = 30000;
const kWeb = new URL('../../web/', import.meta.url);
const kPages = readdirSync(kWeb).filter((name) => name.endsWith('.html')).sort();
const kOwnBar = new Set(['child.html']);  // child mode's bar is its own, made for a child

const kMapText = readFileSync(new URL('js/page_head.js', kWeb), 'utf8').match(/const kImportMap = '([^'\\]*)';/)[1];
const kMapHash = `'sha256-${createHash('sha256').update(kMapText, 'utf8').digest('base64')}'`;
// The meshopt decoder compiles WebAssembly, which script-src must allow by name.
const kPolicy = "script-src 'self' 'wasm-unsafe-eval'";
const kServerPolicy = `default-src 'self'; ${kPolicy} ${kMapHash}; img-src 'self' data: blob:; media-src 'self' blob:; ` +
  "object-src 'none'; base-uri 'none'; frame-ancestors 'none'; form-action 'self'";

// Every securitypolicyviolation event of every document the tab loads, as "page: directive blocked-uri".
async function collectViolations(page) {
  const violations = [];
  await page.exposeFunction('reportPolicyViolation', (text) => violations.push(text));
  await page.addInitScript(() => {
    document.addEventListener('securitypolicyviolation', (e) => {
      window.reportPolicyViolation(`${location.pathname}: ${e.effectiveDirective} ${e.blockedURI || 'inline'}`);
    });
  });
  return violations;
}

// The page's documents (not its scripts or API answers) are answered with policy as their CSP header.
async function servePagesWith(context, policy) {
  await context.route((url) => url.pathname === '/' || url.pathname.endsWith('.html'), async (route) => {
    const response = await route.fetch();
    await route.fulfill({ response, headers: { ...response.headers(), 'content-security-policy': policy } });
  });
}

// Opens a signed-in tab on a page that is not one of web/'s, so that the policy is in place before the first.
async function signedInTab(name) {
  const opened = await openPage(env.browser, `${env.server.url}/api/v1/openapi.json`,
                                { signIn: { server: env.server, role: 'admin', name } });
  opened.page.setDefaultTimeout(kTimeout);
  return opened;
}

function describe(page) {
  return page.evaluate(() => {
    const scripts = [...document.scripts];
    const maps = scripts.filter((script) => script.type === 'importmap');
    const firstModule = scripts.findIndex((script) => script.type === 'module');
    return {
      maps: maps.map((script) => script.textContent),
      mapFirst: maps.length === 1 && firstModule >= 0 && scripts.indexOf(maps[0]) < firstModule,
      title: document.querySelector('header[data-page-header] h1')?.textContent ?? null,
      buttons: [...document.querySelectorAll('header[data-page-header] .lang-toggle button[data-lang]')]
        .map((button) => `${button.dataset.lang}:${button.getAttribute('aria-pressed')}`),
      lang: document.documentElement.lang,
    };
  });
}

test('every page loads under the policy the server sends with its one import map and the shared header, and logs no error', async () => {
  assert.ok(kPages.length >= 11, kPages.join(', '));
  const { page, context, problems } = await signedInTab('pages.admin');
  const violations = await collectViolations(page);
  for (const name of kPages) {
    problems.length = 0;
    const response = await page.goto(`${env.server.url}/${name}`, { waitUntil: 'networkidle', timeout: kTimeout });
    const headers = response.headers();
    assert.equal(headers['content-security-policy'], kServerPolicy, `${name}: the policy the server sent`);
    assert.equal(headers['x-content-type-options'], 'nosniff', name);
    assert.equal(headers['referrer-policy'], 'same-origin', name);
    const found = await describe(page);
    assert.deepEqual(violations, [], `${name}: policy violations`);
    assert.deepEqual(problems, [], `${name}:\n${problems.join('\n')}`);
    assert.deepEqual(found.maps, [kMapText], `${name}: the import maps`);
    assert.ok(found.mapFirst, `${name}: a module script comes before the import map`);
    if (kOwnBar.has(name)) continue;
    assert.match(found.title ?? '', /^fayin 发音/, `${name}: the header's title`);
    const pressed = found.lang === 'en' ? ['zh:false', 'en:true'] : ['zh:true', 'en:false'];
    assert.deepEqual(found.buttons, pressed, `${name}: the language buttons, the page's language ${found.lang}`);
  }
  await context.close();
});

test('without the hash the policy refuses the import map, and the page says so', async () => {
  const { page, context, problems } = await signedInTab('pages.admin');
  const violations = await collectViolations(page);
  await servePagesWith(context, kPolicy);
  problems.length = 0;
  await page.goto(`${env.server.url}/index.html`, { waitUntil: 'networkidle', timeout: kTimeout });
  assert.ok(problems.some((p) => /Content Security Policy/.test(p)), problems.join('\n'));
  assert.ok(violations.some((v) => /^\/index\.html: script-src-elem inline$/.test(v)), violations.join('\n'));
  assert.deepEqual((await describe(page)).maps, [kMapText], 'the map is in the document, refused');
  await context.close();
});

test('a stylesheet page_head.js writes holds back the first paint and the modules until it has loaded', async () => {
  const kLateMs = 800;  // account.css is answered this late: long enough to be seen, far below kTimeout
  const { page, context, problems } = await signedInTab('pages.late');
  await context.route((url) => url.pathname === '/css/account.css', async (route) => {
    await new Promise((resolve) => setTimeout(resolve, kLateMs));
    await route.continue();
  });
  // The header module draws the title on import: which of the page's stylesheets had loaded by then.
  await page.addInitScript(() => {
    new MutationObserver((records, observer) => {
      if (!document.querySelector('header[data-page-header] h1')) return;
      observer.disconnect();
      window.sheetsAtFirstModule = [...document.querySelectorAll('link[rel="stylesheet"]')]
        .map((link) => `${new URL(link.href).pathname}:${link.sheet ? 'loaded' : 'pending'}`);
    }).observe(document, { childList: true, subtree: true });
  });
  problems.length = 0;
  await page.goto(`${env.server.url}/teacher.html`, { waitUntil: 'networkidle', timeout: kTimeout });
  const found = await page.evaluate(() => ({
    sheets: window.sheetsAtFirstModule,
    sheetEndMs: performance.getEntriesByType('resource').find((entry) => entry.name.endsWith('/css/account.css'))
      ?.responseEnd,
    paintMs: performance.getEntriesByName('first-contentful-paint')[0]?.startTime,
  }));
  assert.deepEqual(problems, [], problems.join('\n'));
  assert.deepEqual(found.sheets, ['/css/ui.css:loaded', '/css/account.css:loaded', '/css/records.css:loaded'],
                   'the stylesheets when the first module ran');
  assert.ok(found.sheetEndMs > kLateMs, `account.css answered at ${found.sheetEndMs} ms, not late`);
  assert.ok(found.paintMs > found.sheetEndMs, `first paint at ${found.paintMs} ms, account.css at ${found.sheetEndMs} ms`);
  await context.close();
});
