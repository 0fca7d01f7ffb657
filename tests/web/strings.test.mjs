// The web client's string tables (web/js/strings/*.js), read by node without a browser: each module exports a
// Chinese and an English table and nothing else; both tables hold exactly the same keys, every text is a
// non-empty string and names the same {placeholders} in both languages; no key stands in two modules (i18n.js
// registerStrings would let the later one win unnoticed); and every table is registered by some module of
// web/js, every strings module a module imports exists.
import assert from 'node:assert/strict';
import { readdirSync, readFileSync } from 'node:fs';
import { test } from 'node:test';

const kWeb = new URL('../../web/', import.meta.url);
const kStrings = new URL('js/strings/', kWeb);
const kLangs = ['en', 'zh'];

const files = readdirSync(kStrings).filter((name) => name.endsWith('.js')).sort();
const modules = new Map(await Promise.all(files.map(async (name) => [name, await import(new URL(name, kStrings))])));

// The web/js modules outside strings/, as [path relative to web/js, source text].
function clientModules(dir = new URL('js/', kWeb), prefix = '') {
  return readdirSync(dir, { withFileTypes: true }).flatMap((entry) => {
    if (entry.isDirectory()) return entry.name === 'strings' ? [] : clientModules(new URL(`${entry.name}/`, dir), `${prefix}${entry.name}/`);
    if (!entry.name.endsWith('.js')) return [];
    return [[`${prefix}${entry.name}`, readFileSync(new URL(entry.name, dir), 'utf8')]];
  });
}

function placeholders(text) {
  return [...text.matchAll(/\{(\w+)\}/g)].map((m) => m[1]).sort();
}

test('there are string tables to check', () => {
  assert.ok(files.length >= 20, `only ${files.length} modules in web/js/strings: ${files.join(', ')}`);
});

test('every strings module exports an English and a Chinese table and nothing else', () => {
  for (const [name, module] of modules) {
    assert.deepEqual(Object.keys(module).sort(), kLangs, `${name}: exports`);
    for (const lang of kLangs) assert.equal(typeof module[lang], 'object', `${name}: ${lang} is not a table`);
  }
});

test('the Chinese and the English table of every strings module have exactly the same keys', () => {
  for (const [name, { en, zh }] of modules) {
    const onlyEn = Object.keys(en).filter((key) => !(key in zh));
    const onlyZh = Object.keys(zh).filter((key) => !(key in en));
    assert.deepEqual({ onlyEn, onlyZh }, { onlyEn: [], onlyZh: [] }, `${name}: keys in one language only`);
  }
});

test('every text is a non-empty string with the same placeholders in both languages', () => {
  for (const [name, { en, zh }] of modules) {
    for (const key of Object.keys(en)) {
      for (const lang of kLangs) {
        const text = modules.get(name)[lang][key];
        assert.ok(typeof text === 'string' && text.trim() !== '', `${name}: ${lang} '${key}' is empty`);
      }
      assert.deepEqual(placeholders(zh[key]), placeholders(en[key]), `${name}: '${key}' names other placeholders in zh`);
    }
  }
});

test('no key is in two strings modules', () => {
  const owner = new Map();
  for (const [name, { en }] of modules) {
    for (const key of Object.keys(en)) {
      assert.ok(!owner.has(key), `'${key}' is in ${owner.get(key)} and in ${name}`);
      owner.set(key, name);
    }
  }
});

test('every strings module is imported by a module of web/js, and every one imported exists', () => {
  const imported = new Set();
  for (const [path, source] of clientModules()) {
    for (const [, name] of source.matchAll(/from '(?:\.\.?\/)+strings\/([\w-]+\.js)'/g)) {
      assert.ok(modules.has(name), `${path} imports strings/${name}, which does not exist`);
      imported.add(name);
    }
  }
  assert.deepEqual(files.filter((name) => !imported.has(name)), [], 'strings modules no module imports');
});
