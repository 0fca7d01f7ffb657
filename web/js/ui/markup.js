// The markup the staff pages repeat, built from a short declaration in the page, as header.js builds the header:
//
// - <main data-staff-main>: the page's status ("Loading…", #page-status, role=status) and message (#page-message,
//   role=alert) and the card for the wrong role (#forbidden, hidden), first in <main>. The card says
//   staff.forbiddenTitle and staff.forbidden with a link back to the player unless the page names others:
//   data-forbidden-title="rate.forbiddenTitle" data-forbidden="rate.forbidden" data-forbidden-link="/rate.html
//   pt.toRate" (the link's address, then its words).
// - <section id="users" data-card="admin.users">: the card's heading, <h2 id="users-title"> (an h3 with
//   data-card-heading="h3", for a part of a card), which labels it; with data-card-message also its message box
//   (#users-message, role=alert, hidden) under the heading and the note that follows it, if any.
// - <table data-columns="admin.colName admin.colRole" data-action-column="admin.colAction">: the table's head, a
//   column header (scope=col) per key and, with data-action-column, a last one whose name only a screen reader
//   reads (the buttons' column); a tbody when the table has none; and the box that lets a wide table scroll
//   sideways on a narrow screen (.account-table-wrap) around it.
//
// Every word is a string key (data-i18n), filled in by the page's applyI18n(document) like the rest of its markup.
// A page module imports this module before any module that looks up these elements: importing it builds them at
// once (module scripts run after the document is parsed).

import { h } from './h.js';

const kForbiddenDefaults = {
  forbiddenTitle: 'staff.forbiddenTitle', forbidden: 'staff.forbidden', forbiddenLink: '/ staff.backToPlayer',
};

for (const main of document.querySelectorAll('main[data-staff-main]')) renderStaffMain(main);
for (const section of document.querySelectorAll('section[data-card]')) renderCard(section);
for (const table of document.querySelectorAll('table[data-columns]')) renderTableHead(table);

function renderStaffMain(main) {
  const say = { ...kForbiddenDefaults, ...main.dataset };
  const [href, linkKey] = say.forbiddenLink.split(' ');
  main.prepend(
    h('p', { id: 'page-status', className: 'account-status', role: 'status', dataset: { i18n: 'staff.loading' } }),
    h('p', { id: 'page-message', className: 'account-message', role: 'alert', hidden: true }),
    h('section', { id: 'forbidden', className: 'account-card', 'aria-labelledby': 'forbidden-title', hidden: true },
      h('h2', { id: 'forbidden-title', dataset: { i18n: say.forbiddenTitle } }),
      h('p', { dataset: { i18n: say.forbidden } }),
      h('p', {}, h('a', { href, dataset: { i18n: linkKey } }))));
}

function renderCard(section) {
  const title = h(section.dataset.cardHeading ?? 'h2', { id: `${section.id}-title`, dataset: { i18n: section.dataset.card } });
  section.setAttribute('aria-labelledby', title.id);
  section.prepend(title);
  if (!('cardMessage' in section.dataset)) return;
  const note = title.nextElementSibling?.matches('.account-note') ? title.nextElementSibling : title;
  note.after(h('p', { id: `${section.id}-message`, className: 'account-message', role: 'alert', hidden: true }));
}

function renderTableHead(table) {
  const th = (key) => h('th', { scope: 'col', dataset: { i18n: key } });
  const row = h('tr', {}, table.dataset.columns.split(/\s+/).map(th));
  const action = table.dataset.actionColumn;
  if (action) row.append(h('th', { scope: 'col' }, h('span', { className: 'visually-hidden', dataset: { i18n: action } })));
  table.prepend(h('thead', {}, row));
  if (!table.tBodies.length) table.append(h('tbody'));
  const wrap = h('div', { className: 'account-table-wrap' });
  table.replaceWith(wrap);
  wrap.append(table);
}
