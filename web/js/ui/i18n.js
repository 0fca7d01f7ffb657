// Chinese and English UI text. Each page or component registers its own keys with registerStrings(), from its
// table in js/strings/, so this module knows no page; markup names its text with data-i18n* attributes and
// applyI18n() fills them in.
//
// Language choice: a language saved by setLang() (localStorage 'fayin.lang') wins; otherwise English when the
// browser's preferred language starts with "en", Chinese for every other browser. The children and therapists
// this is made for read Chinese first, so Chinese is the default wherever the browser does not ask for English.

const kStorageKey = 'fayin.lang';
const kLangs = ['zh', 'en'];
const kDocumentLang = { zh: 'zh-CN', en: 'en' };

const strings = { zh: {}, en: {} };
const listeners = new Set();
let current = null; // resolved lazily so a page can register strings before anything reads the language

export function registerStrings(table) {
  for (const lang of kLangs) Object.assign(strings[lang], table[lang] || {});
}

// The text of key in the current language, English when the current language lacks it, else the key itself
// (a visible key is easier to notice and fix than an empty label). {name} is replaced by vars.name.
export function t(key, vars) {
  const text = strings[getLang()][key] ?? strings.en[key] ?? key;
  if (!vars) return text;
  return text.replace(/\{(\w+)\}/g, (whole, name) => (name in vars ? String(vars[name]) : whole));
}

export function getLang() {
  if (current) return current;
  current = savedLang() || browserLang();
  return current;
}

export function setLang(lang) {
  if (!kLangs.includes(lang)) throw new Error(`i18n: unknown language '${lang}' (expected zh or en)`);
  current = lang;
  try {
    localStorage.setItem(kStorageKey, lang);
  } catch {
    // Storage can be disabled (private mode, file://); the choice then lasts for this page only.
  }
  document.documentElement.lang = kDocumentLang[lang];
  applyI18n(document);
  for (const cb of listeners) cb(lang);
}

// Calls cb(lang) after every setLang(); returns a function that stops the calls.
export function onLangChange(cb) {
  listeners.add(cb);
  return () => listeners.delete(cb);
}

// Fills every element under root (root included) that names a key: data-i18n → textContent,
// data-i18n-aria → aria-label, data-i18n-title → title, data-i18n-placeholder → placeholder.
export function applyI18n(root = document) {
  document.documentElement.lang = kDocumentLang[getLang()];
  fill(root, 'data-i18n', (el, text) => { el.textContent = text; });
  fill(root, 'data-i18n-aria', (el, text) => el.setAttribute('aria-label', text));
  fill(root, 'data-i18n-title', (el, text) => { el.title = text; });
  fill(root, 'data-i18n-placeholder', (el, text) => { el.placeholder = text; });
}

function fill(root, attribute, set) {
  const els = [...root.querySelectorAll(`[${attribute}]`)];
  if (root.hasAttribute?.(attribute)) els.push(root);
  for (const el of els) set(el, t(el.getAttribute(attribute)));
}

function savedLang() {
  try {
    const lang = localStorage.getItem(kStorageKey);
    return kLangs.includes(lang) ? lang : null;
  } catch {
    return null;
  }
}

function browserLang() {
  const preferred = (navigator.languages && navigator.languages[0]) || navigator.language || '';
  return preferred.toLowerCase().startsWith('en') ? 'en' : 'zh';
}

// Wires the language buttons under root (`.lang-toggle button[data-lang]`, drawn by ui/header.js): a click switches
// the language and the pressed state follows it. A page re-renders the text it writes itself in onLangChange().
export function wireLanguageToggle(root = document) {
  const buttons = [...root.querySelectorAll('.lang-toggle button[data-lang]')];
  const mark = () => buttons.forEach((b) => b.setAttribute('aria-pressed', String(b.dataset.lang === getLang())));
  for (const b of buttons) b.addEventListener('click', () => setLang(b.dataset.lang));
  mark();
  onLangChange(mark);
}
