// Pair mode's exaggeration on screen (js/pair.js draws it): the factors to choose from and the badge each head
// shows while the factor is not 1×, so nobody takes the exaggerated movement for the synthesized one. The main
// page (app.js) and a room (room.js, where the teacher sets it for every screen) use it alike.

import { t, registerStrings } from './i18n.js';
import * as strings from '../strings/exaggeration.js';

registerStrings(strings);

// The factors offered, within pair.js kExaggerationRange (and the room server's kMinExaggeration..kMaxExaggeration).
export const kExaggerations = [1, 1.5, 2, 3];

// select's options, one per factor ("1.5×", value "1.5"), factor chosen.
export function fillExaggerationSelect(select, factor = 1) {
  select.replaceChildren(...kExaggerations.map((k) => new Option(`${k}×`, String(k), false, k === factor)));
}

// The badge says the factor while it is not 1 on heads that are a pair (paired false: hidden).
export function showExaggerationBadge(badge, factor, paired = true) {
  badge.hidden = !paired || factor === 1;
  badge.textContent = t('exaggeration.badge', { factor });
}
