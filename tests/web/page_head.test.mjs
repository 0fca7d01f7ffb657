// The head every page shares (web/js/page_head.js), read by node without a browser: its import map is a plain string
// constant whose sha256 web/README.md gives (the hash a Content-Security-Policy allows it by); every page loads the
// script once, before any module, naming stylesheets that are in web/css, and has no inline script and no
// stylesheet, viewport or icon of its own; every module of web/js imports relative paths or names the map
// resolves, never a /node_modules/ path; and every file the map names is in web/node_modules.
import assert from 'node:assert/strict';
import { createHash } from 'node:crypto';
import { existsSync, readdirSync, readFileSync } from 'node:fs';
import { test } from 'node:test';

const kWeb = new URL('../../web/', import.meta.url);
// A classic script (no type, no async, no defer) and the page's stylesheets.
const kScriptTag = /^<script src="\/js\/page_head\.js" data-css="([a-z][a-z0-9_-]*(?: [a-z][a-z0-9_-]*)*)"><\/script>$/;
// The stylesheet that is not /css/NAME.css (page_head.js's kStylesheets).
const kOtherSheets = { uplot: 'node_modules/uplot/dist/uPlot.min.css' };

// A string literal without escapes, so that the text the browser inserts is the text between the quotes.
const source = readFileSync(new URL('js/page_head.js', kWeb), 'utf8');
const literal = source.match(/const kImportMap = '([^'\\]*)';/);
const mapText = literal?.[1];
const imports = mapText ? JSON.parse(mapText).imports : {};

function clientModules(dir = new URL('js/', kWeb), prefix = '') {
  return readdirSync(dir, { withFileTypes: true }).flatMap((entry) => {
    if (entry.isDirectory()) return clientModules(new URL(`${entry.name}/`, dir), `${prefix}${entry.name}/`);
    if (!entry.name.endsWith('.js') || entry.name === 'page_head.js') return [];
    return [[`${prefix}${entry.name}`, readFileSync(new URL(entry.name, dir), 'utf8')]];
  });
}

// The specifiers of a module's static imports and re-exports: `import … from 'x'`, `export … from 'x'`, `import 'x'`.
function specifiers(text) {
  const from = [...text.matchAll(/^(?:import|export)\s[^;'"]*?\bfrom\s*'([^']+)'/gm)];
  const bare = [...text.matchAll(/^import\s*'([^']+)'/gm)];
  return [...from, ...bare].map((m) => m[1]);
}

function resolvedByMap(specifier) {
  return specifier in imports || Object.keys(imports).some((key) => key.endsWith('/') && specifier.startsWith(key));
}

test('the import map is one constant string whose sha256 web/README.md gives', () => {
  assert.ok(mapText, 'web/js/page_head.js: no `const kImportMap = \'…\';` without escapes');
  assert.ok(Object.keys(imports).length > 0, 'the map imports nothing');
  const hash = `sha256-${createHash('sha256').update(mapText, 'utf8').digest('base64')}`;
  const readme = readFileSync(new URL('README.md', kWeb), 'utf8');
  assert.ok(readme.includes(hash), `web/README.md does not give the map's hash ${hash}`);
});

test('every page loads js/page_head.js once, before any module, and has no inline script or head of its own', () => {
  const pages = readdirSync(kWeb).filter((name) => name.endsWith('.html'));
  assert.ok(pages.length >= 11, pages.join(', '));
  for (const page of pages) {
    const html = readFileSync(new URL(page, kWeb), 'utf8');
    const scripts = [...html.matchAll(/<script\b([^>]*)>([\s\S]*?)<\/script>/g)]
      .map(([tag, attributes, body]) => ({ tag, attributes, body }));
    const heads = scripts.filter((script) => kScriptTag.test(script.tag));
    assert.equal(heads.length, 1, `${page}: ${scripts.map((script) => script.tag).join(' ')}`);
    const modules = scripts.filter((script) => / type="module"/.test(script.attributes));
    assert.ok(modules.length > 0, `${page}: no module script`);
    assert.ok(scripts.indexOf(heads[0]) < scripts.indexOf(modules[0]), `${page}: a module comes before page_head.js`);
    const inline = scripts.filter((script) => !/ src="[^"]+"/.test(script.attributes) || script.body.trim() !== '');
    assert.deepEqual(inline.map((script) => script.tag), [], `${page}: an inline script`);
    const sheets = heads[0].tag.match(kScriptTag)[1].split(' ');
    assert.equal(new Set(sheets).size, sheets.length, `${page}: a stylesheet named twice: ${sheets.join(' ')}`);
    for (const name of sheets) {
      const file = kOtherSheets[name] ?? `css/${name}.css`;
      if (file.startsWith('node_modules/') && !existsSync(new URL('node_modules/', kWeb))) continue;
      assert.ok(existsSync(new URL(file, kWeb)), `${page}: data-css names ${name}, but web/${file} is missing`);
    }
    const own = html.match(/<link rel="stylesheet"|<link rel="icon"|<meta name="viewport"/g) ?? [];
    assert.deepEqual(own, [], `${page}: writes what page_head.js writes`);
  }
});

test('every module imports relative paths or names the map resolves, never /node_modules/', () => {
  const modules = clientModules();
  assert.ok(modules.length >= 30, `only ${modules.length} modules`);
  const bare = new Set();
  for (const [path, text] of modules) {
    assert.ok(!text.includes('/node_modules/'), `${path} names a /node_modules/ path`);
    for (const specifier of specifiers(text)) {
      if (specifier.startsWith('./') || specifier.startsWith('../')) continue;
      assert.ok(resolvedByMap(specifier), `${path}: '${specifier}' is neither relative nor in the import map`);
      bare.add(specifier);
    }
  }
  assert.ok(bare.has('three') && bare.has('uplot') && bare.has('meshoptimizer/decoder'), [...bare].join(', '));
});

test('every file the import map names is in web/node_modules', (t) => {
  if (!existsSync(new URL('node_modules/', kWeb))) return t.skip('web/node_modules is missing (npm ci in web/)');
  for (const [name, target] of Object.entries(imports)) {
    assert.match(target, /^\/node_modules\//, `${name} → ${target}`);
    assert.ok(existsSync(new URL(`.${target}`, kWeb)), `${name} → ${target}: not in web/`);
  }
});
