// The tongue's contact with the palate as electropalatography shows it: the 62 electrodes of the Reading EPG
// palate in 8 rows (6 in the front row behind the teeth, 8 in each row back to the soft palate), lit where the
// tongue touches. The server computes the contacts per frame and sends them in each frame's header
// (docs/streaming.md); a Player's 'frame' event carries them, and follow(player) draws each drawn frame's.
//
// The grid is seen from below, as EPG printouts show it: the front (teeth) at the top, the speaker's right on
// the viewer's left. Its element's data-pattern says what it shows, rows front to back separated by '/',
// '#' touched and '.' not, as `fayin legibility` prints it (tests read it).

import { h } from './h.js';
import { t, registerStrings, onLangChange } from './i18n.js';
import * as strings from '../strings/epg.js';
import { contactOn } from '../frame_decoder.js';

registerStrings(strings);

export const kEpgRows = 8;
export const rowSize = (row) => (row === 0 ? 6 : 8);

export function contactPattern(contacts) {
  const rows = [];
  let i = 0;
  for (let row = 0; row < kEpgRows; row++) {
    let s = '';
    for (let c = 0; c < rowSize(row); c++, i++) s += contactOn(contacts, i) ? '#' : '.';
    rows.push(s);
  }
  return rows.join('/');
}

export class EpgGrid {
  // Appends the grid to container.
  constructor(container) {
    this.cells = [];
    this.title = h('div', { className: 'epg-title' });
    this.front = h('div', { className: 'epg-end' });
    this.back = h('div', { className: 'epg-end' });
    this.count = h('div', { className: 'epg-count' });
    const grid = h('div', { className: 'epg-grid' });
    for (let row = 0; row < kEpgRows; row++) {
      for (let c = 0; c < rowSize(row); c++) {
        // The front row's six sit in the middle six of eight columns.
        const cell = h('span', { className: 'epg-cell' });
        cell.style.gridRow = String(row + 1);
        cell.style.gridColumn = String(c + 1 + (row === 0 ? 1 : 0));
        grid.append(cell);
        this.cells.push(cell);
      }
    }
    this.el = h('figure', { className: 'epg', role: 'img' }, this.title, this.front, grid, this.back, this.count);
    container.append(this.el);
    this.contacts = null;
    this.unlisten = onLangChange(() => this.relabel());
    this.show([0, 0]);
    this.relabel();
  }

  // Draws contacts ([low, high] 32-bit halves of the 62-bit mask); nothing to do when they did not change. With
  // the tongue's sides braced most frames touch the palate and many change the pattern: only the cells that
  // change are touched, and the count's label only when the count does (every text set costs a layout, and three
  // pages of a room in one software-rendered browser fall behind when each frame relabels).
  show(contacts) {
    const before = this.contacts;
    if (before && contacts[0] === before[0] && contacts[1] === before[1]) return;
    this.contacts = contacts;
    let on = 0;
    this.cells.forEach((cell, i) => {
      const lit = contactOn(contacts, i);
      if (!before || lit !== contactOn(before, i)) cell.classList.toggle('on', lit);
      on += lit ? 1 : 0;
    });
    this.el.dataset.pattern = contactPattern(contacts);
    if (on === this.on) return;
    this.on = on;
    this.relabelCount();
  }

  relabelCount() {
    this.count.textContent = t('epg.count', { on: this.on });
    this.el.setAttribute('aria-label', `${t('epg.title')}: ${t('epg.count', { on: this.on })}`);
  }

  relabel() {
    this.title.textContent = t('epg.title');
    this.front.textContent = t('epg.front');
    this.back.textContent = t('epg.back');
    this.relabelCount();
  }

  // Shows every frame the player draws; a new clip starts from no contact.
  follow(player) {
    player.addEventListener('frame', (e) => this.show(e.detail.contacts || [0, 0]));
    player.addEventListener('clip', () => this.show([0, 0]));
    return this;
  }
}
