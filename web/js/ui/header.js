// The header of every page but child mode's (child.html has a bar of its own, made for a child). In order: the
// title "fayin 发音" (a link home, except on the home page) with the page's section, #page-title; whatever the page
// wrote inside its header (index.html's tagline, room.html's connection status); then the links: the language
// buttons, the page's own links (the <nav> it wrote inside the header, if any; else an empty nav.account-nav), the
// staff links #staff-nav (filled once the session is known, staff.js renderStaffNav) and the signed-in user
// #session-bar (session.js renderSessionBar). Both stay hidden while they are empty (ui.css).
//
// A page writes <header class="account-header" data-page-header data-section="teacher.title"></header> (the
// section is a string key) and imports this module before any module that looks up the header's elements:
// importing it draws the header at once, which works because module scripts run after the document is parsed.
// The language buttons work from then on; the page's applyI18n(document) fills in the header's words with the rest
// of its markup, and its onLangChange() callbacks re-render the text it writes itself.

import { h } from './h.js';
import { registerStrings, wireLanguageToggle } from './i18n.js';
import * as strings from '../strings/header.js';

registerStrings(strings);

const kHomePaths = ['/', '/index.html'];

for (const header of document.querySelectorAll('header[data-page-header]')) renderPageHeader(header);

function renderPageHeader(header) {
  header.prepend(title(header.dataset.section));
  let nav = header.querySelector(':scope > nav');
  if (!nav) nav = header.appendChild(h('nav', { className: 'account-nav' }));
  nav.prepend(languageButtons());
  nav.append(h('div', { id: 'staff-nav', className: 'rec-nav' }), h('div', { id: 'session-bar' }));
  wireLanguageToggle(header);
}

function title(section) {
  const name = ['fayin ', h('span', { lang: 'zh-CN' }, '发音')];
  const atHome = kHomePaths.includes(location.pathname);
  const h1 = h('h1', {}, atHome ? name : h('a', { href: '/', className: 'account-home' }, name));
  if (section) h1.append(' ', h('span', { id: 'page-title', className: 'account-section', dataset: { i18n: section } }));
  return h1;
}

// Each language's button names it in that language: whoever cannot read the other one still finds their own.
function languageButtons() {
  const button = (lang, htmlLang, label) =>
    h('button', { type: 'button', lang: htmlLang, 'aria-pressed': 'false', dataset: { lang } }, label);
  return h('div', { className: 'lang-toggle', role: 'group', dataset: { i18nAria: 'header.language' } },
    button('zh', 'zh-CN', '中文'), button('en', 'en', 'English'));
}
