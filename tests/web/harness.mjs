// What every browser test needs: a real `fayin serve` on 127.0.0.1 with a fresh store, Debian's Chromium
// driven headless by playwright-core (never a downloaded browser), pages whose console errors are collected,
// and screenshots decoded to pixels. Environment (set by tests/web/CMakeLists.txt): FAYIN_BINARY, the fayin
// executable; FAYIN_SOURCE_DIR, the project root (its web/ is served); FAYIN_ARTIFACTS, where screenshots go.
import { execFile, spawn } from 'node:child_process';
import { existsSync, mkdtempSync, rmSync, writeFileSync, mkdirSync } from 'node:fs';
import { createRequire } from 'node:module';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { after, before } from 'node:test';

export const CHROMIUM = '/usr/bin/chromium';
// Exit status ctest reads as "skipped" (SKIP_RETURN_CODE in tests/web/CMakeLists.txt).
const SKIP = 77;

// DESIGN.md §6: the flags with which Debian's headless Chromium draws WebGL2 on this machine, and keeps
// off the network; autoplay so that a test needs no click before the audio may start.
const CHROMIUM_ARGS = [
  '--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--disable-background-networking',
  '--disable-component-update', '--no-first-run', '--disable-sync', '--disable-quic',
  '--autoplay-policy=no-user-gesture-required',
];

function skip(reason) {
  console.log(`SKIP: ${reason}`);
  process.exit(SKIP);
}

function environment(name) {
  const value = process.env[name];
  if (!value) skip(`${name} is not set (run through ctest)`);
  return value;
}

const sourceDir = environment('FAYIN_SOURCE_DIR');
const require = createRequire(join(sourceDir, 'tests/web/package.json'));

function playwright() {
  if (!existsSync(CHROMIUM)) skip(`${CHROMIUM} is not installed (deploy/install.sh installs Debian's chromium)`);
  if (!existsSync(join(sourceDir, 'web/node_modules/three')))
    skip('web/node_modules is missing (deploy/install.sh runs npm ci in web/)');
  try {
    return require('playwright-core');
  } catch {
    skip('playwright-core is missing (deploy/install.sh runs npm ci in tests/web/)');
  }
}
const { chromium } = playwright();

// Starts `fayin serve --listen 127.0.0.1:0` on a new store; resolves when it prints its address.
export async function startServer() {
  const dir = mkdtempSync(join(tmpdir(), 'fayin-web-'));
  const db = join(dir, 'fayin.db');
  // setpriv --pdeathsig: the server dies with this process even when ctest kills it at a timeout.
  const child = spawn('/usr/bin/setpriv',
                      ['--pdeathsig', 'SIGTERM', environment('FAYIN_BINARY'), 'serve', '--listen', '127.0.0.1:0', '--db', db, '--web', join(sourceDir, 'web')],
                      { stdio: ['ignore', 'pipe', 'pipe'] });
  let log = '';
  child.stderr.on('data', d => { log = (log + d).slice(-20000); });
  const stop = () => {
    if (child.exitCode === null) child.kill('SIGTERM');
    rmSync(dir, { recursive: true, force: true });
  };
  process.on('exit', stop);
  const url = await new Promise((resolve, reject) => {
    let out = '';
    child.stdout.on('data', d => {
      out += d;
      const m = out.match(/listening on (http:\/\/127\.0\.0\.1:\d+)/);
      if (m) resolve(m[1]);
    });
    child.on('exit', code => reject(new Error(`fayin serve exited with ${code} before listening:\n${log}`)));
  });
  return { url, db, stop, log: () => log };
}

// Chromium's own stand-ins for a microphone and a camera (a beep and a test pattern), allowed without a prompt: for
// the record-and-compare test (getUserMedia).
export const FAKE_MEDIA_ARGS = ['--use-fake-device-for-media-stream', '--use-fake-ui-for-media-stream'];

export async function launchBrowser(extraArgs = []) {
  return chromium.launch({ executablePath: CHROMIUM, args: [...CHROMIUM_ARGS, ...extraArgs] });
}

// One server and one browser for a test file: started before its first test, stopped after its last. The
// returned object's `server` and `browser` are set once the tests run. extraArgs: more Chromium flags.
export function serverAndBrowser(extraArgs = []) {
  const env = { server: null, browser: null };
  before(async () => {
    env.server = await startServer();
    env.browser = await launchBrowser(extraArgs);
  });
  after(async () => {
    await env.browser?.close();
    env.server?.stop();
  });
  return env;
}

// A page on a new context with the given viewport; `problems` collects console errors, page errors and
// failed requests (favicon aside), which a test expects to stay empty.
//
// signIn: {server, role, name} signs the context in first as that staff user (created with staffUser), through
// the page's own fetch of POST /api/v1/session, so that the browser stores the session cookie as it would.
export async function openPage(browser, url, { width = 1280, height = 900, touch = false, signIn = null } = {}) {
  const context = await browser.newContext({ viewport: { width, height }, hasTouch: touch, isMobile: touch });
  const page = await context.newPage();
  if (signIn) {
    const password = await staffUser(signIn.server, signIn.role, signIn.name);
    await page.goto(`${signIn.server.url}/api/v1/openapi.json`);
    const status = await page.evaluate(async ({ name, password }) => {
      const r = await fetch('/api/v1/session', { method: 'POST', headers: { 'Content-Type': 'application/json' },
                                                 body: JSON.stringify({ name, password }) });
      await r.text();  // the whole answer: a body still loading at the next navigation is an aborted request
      return r.status;
    }, { name: signIn.name, password });
    if (status !== 201) throw new Error(`sign-in of ${signIn.name}: HTTP ${status}`);
  }
  const problems = [];
  page.on('console', m => { if (m.type() === 'error' && !/favicon/.test(m.location().url)) problems.push(`console: ${m.text()}`); });
  page.on('pageerror', e => problems.push(`page error: ${e.message}`));
  page.on('requestfailed', r => problems.push(`request failed: ${r.url()} ${r.failure()?.errorText}`));
  page.on('response', r => { if (r.status() >= 400 && !r.url().endsWith('/favicon.ico')) problems.push(`HTTP ${r.status()}: ${r.url()}`); });
  await page.goto(url);
  return { page, context, problems };
}

// The problems openPage collected, less the refusals a step provoked on purpose: each `[status, route]` (route a
// path under /api/v1 or a RegExp for one, method-blind) drops its "HTTP status: url" lines and as many of the
// console's "Failed to load resource … status of N" lines, which Chromium logs for every 4xx a fetch receives.
export function unexpected(problems, allowed) {
  const consoleAllowance = new Map();
  const left = problems.filter((p) => {
    const m = p.match(/^HTTP (\d+): https?:\/\/[^/]+(\/[^?]*)/);
    if (!m) return true;
    const ok = allowed.some(([status, route]) => String(status) === m[1] && (route instanceof RegExp ? route.test(m[2]) : route === m[2]));
    if (ok) consoleAllowance.set(m[1], (consoleAllowance.get(m[1]) || 0) + 1);
    return !ok;
  });
  return left.filter((p) => {
    const m = p.match(/^console: Failed to load resource: the server responded with a status of (\d+)/);
    if (!m || !consoleAllowance.get(m[1])) return true;
    consoleAllowance.set(m[1], consoleAllowance.get(m[1]) - 1);
    return false;
  });
}

// A 16 kHz mono 16-bit PCM WAV of a quiet 440 Hz tone, as a Buffer (what a teacher uploads or a tablet records).
export function toneWav(seconds = 0.25, rate = 16000) {
  const n = Math.round(seconds * rate);
  const b = Buffer.alloc(44 + 2 * n);
  b.write('RIFF', 0, 'ascii');
  b.writeUInt32LE(36 + 2 * n, 4);
  b.write('WAVE', 8, 'ascii');
  b.write('fmt ', 12, 'ascii');
  b.writeUInt32LE(16, 16);
  b.writeUInt16LE(1, 20);
  b.writeUInt16LE(1, 22);
  b.writeUInt32LE(rate, 24);
  b.writeUInt32LE(2 * rate, 28);
  b.writeUInt16LE(2, 32);
  b.writeUInt16LE(16, 34);
  b.write('data', 36, 'ascii');
  b.writeUInt32LE(2 * n, 40);
  for (let i = 0; i < n; i++) b.writeInt16LE(Math.round(4000 * Math.sin((2 * Math.PI * 440 * i) / rate)), 44 + 2 * i);
  return b;
}

// Saves a screenshot next to the test's build files, for people to look at.
export function saveArtifact(name, png) {
  const dir = process.env.FAYIN_ARTIFACTS || tmpdir();
  mkdirSync(dir, { recursive: true });
  const path = join(dir, name);
  writeFileSync(path, png);
  return path;
}

// Decodes a PNG to RGBA pixels in a blank page of the same browser (node has no PNG decoder of its own).
export async function decodePng(browser, png) {
  const page = await browser.newPage();
  try {
    const { width, height, data } = await page.evaluate(async b64 => {
      const img = new Image();
      img.src = `data:image/png;base64,${b64}`;
      await img.decode();
      const c = new OffscreenCanvas(img.width, img.height);
      const g = c.getContext('2d');
      g.drawImage(img, 0, 0);
      return { width: img.width, height: img.height, data: Array.from(g.getImageData(0, 0, img.width, img.height).data) };
    }, png.toString('base64'));
    return { width, height, data: Uint8Array.from(data) };
  } finally {
    await page.close();
  }
}

// The most frequent colour of an image: the clear colour of a view (the corners may be the page's, where the
// canvas has rounded corners).
function backgroundColour({ data }) {
  const counts = new Map();
  for (let i = 0; i < data.length; i += 4) {
    const key = (data[i] << 16) | (data[i + 1] << 8) | data[i + 2];
    counts.set(key, (counts.get(key) || 0) + 1);
  }
  let best = 0, bestCount = -1;
  for (const [key, n] of counts) if (n > bestCount) [best, bestCount] = [key, n];
  return [best >> 16, (best >> 8) & 255, best & 255];
}

// Pixels of a PNG (a screenshot's buffer) within tolerance (per channel) of rgb.
export async function countColour(browser, png, rgb, tolerance = 24) {
  const { data } = await decodePng(browser, png);
  let n = 0;
  for (let i = 0; i < data.length; i += 4) {
    if (Math.abs(data[i] - rgb[0]) <= tolerance && Math.abs(data[i + 1] - rgb[1]) <= tolerance &&
        Math.abs(data[i + 2] - rgb[2]) <= tolerance) n++;
  }
  return n;
}

// Pixels that differ from the background colour by more than `tolerance` in any channel.
export function foregroundPixels(image, tolerance = 24) {
  const { data } = image;
  const bg = backgroundColour(image);
  let count = 0;
  for (let i = 0; i < data.length; i += 4)
    if (Math.abs(data[i] - bg[0]) > tolerance || Math.abs(data[i + 1] - bg[1]) > tolerance ||
        Math.abs(data[i + 2] - bg[2]) > tolerance) count++;
  return count;
}

// Pixels inside rect {x, y, width, height} whose colour differs between two same-sized images by > tolerance.
export function differingPixels(a, b, rect, tolerance = 24) {
  let count = 0;
  const x0 = Math.max(0, Math.floor(rect.x)), y0 = Math.max(0, Math.floor(rect.y));
  const x1 = Math.min(a.width, Math.ceil(rect.x + rect.width)), y1 = Math.min(a.height, Math.ceil(rect.y + rect.height));
  for (let y = y0; y < y1; y++)
    for (let x = x0; x < x1; x++) {
      const i = (y * a.width + x) * 4;
      if (Math.abs(a.data[i] - b.data[i]) > tolerance || Math.abs(a.data[i + 1] - b.data[i + 1]) > tolerance ||
          Math.abs(a.data[i + 2] - b.data[i + 2]) > tolerance) count++;
    }
  return count;
}

// Adds a staff user to a running server's store with `fayin user add`; resolves with the one-time password
// the command prints ("user NAME (ROLE) created; one-time password: X").
// A staff user with a password of its own (`fayin user add --password-stdin`, no change required), made once
// per server and name; resolves to the password.
export async function staffUser(server, role, name) {
  server.staff ??= new Map();
  if (!server.staff.has(name)) {
    const password = `${name} test password`;
    server.staff.set(name, new Promise((resolve, reject) => {
      const child = execFile(environment('FAYIN_BINARY'), ['user', 'add', '--role', role, name, '--db', server.db, '--password-stdin'],
                             (error, out, err) => {
                               if (error) reject(new Error(`fayin user add ${name}: ${err || error.message}`));
                               else resolve(password);
                             });
      child.stdin.end(`${password}\n`);
    }));
  }
  return server.staff.get(name);
}

export async function addUser(server, role, name) {
  const stdout = await new Promise((resolve, reject) => {
    execFile(environment('FAYIN_BINARY'), ['user', 'add', '--role', role, name, '--db', server.db], (error, out, err) => {
      if (error) reject(new Error(`fayin user add ${name}: ${err || error.message}`));
      else resolve(out);
    });
  });
  const m = stdout.match(/one-time password: (\S+)/);
  if (!m) throw new Error(`fayin user add ${name}: no one-time password in: ${stdout}`);
  return m[1];
}
