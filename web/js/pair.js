// Pair mode: two players side by side for a minimal pair (zī / zhī), driven in lockstep. Each head shows the
// other's distinguishing articulator (articulator.js: the tongue for zh / z, the lips for b / p) as a blue
// outline over its own, drawn in a strong colour, so the difference is seen in one picture, not remembered
// between two. Commands go to both players in the same tick; the scrubber works in fractions of each clip's
// duration because the two clips rarely have the same length.
//
// Exaggeration (1×–3×) moves each head's articulator away from the other's: with L and R the two heads'
// positions of a vertex at the frames shown, each head is drawn at its own position plus (k − 1)/2 of the
// difference, L + (k − 1)/2 (L − R) and R + (k − 1)/2 (R − L), so the two differ k times as much about the same
// midpoint. Only the articulator's parts move; at 1× the heads show the frames as synthesized.

import { kArticulatorAround, kArticulatorParts } from './articulator.js';

const kSoundSources = ['left', 'right', 'both'];
export const kExaggerationRange = [1, 3];

export class Pair {
  constructor(left, right) {
    this.left = left;
    this.right = right;
    this.players = [left, right];
    this.sound = 'left';
    this.active = false;
    this.parts = kArticulatorParts.tip;
    this.around = kArticulatorAround.tip;
    this.articulator = null;
    this.exaggeration = 1;
    // Each head's positions of the articulator's parts as decoded, before exaggeration: part → Float32Array.
    this.raw = [new Map(), new Map()];
    this.onFrame = this.players.map((_, i) => () => this.updateOther(i));
  }

  // Starts drawing the ghosts and the emphasis and routing the sound; the left player stays usable alone after
  // stop().
  start() {
    if (this.active) return;
    this.active = true;
    this.players.forEach((p, i) => {
      p.addEventListener('frame', this.onFrame[i]);
      p.positionFilter = (part, positions) => this.filter(i, part, positions);
      p.view.setEmphasis(this.parts, this.around);
    });
    this.setSound(this.sound);
  }

  stop() {
    if (!this.active) return;
    this.active = false;
    this.players.forEach((p, i) => {
      p.removeEventListener('frame', this.onFrame[i]);
      p.positionFilter = null;
      for (const part of this.parts) p.view.setGhost(part, null);
      p.view.setEmphasis(null);
    });
    this.setExaggeration(1);
    this.raw.forEach((r) => r.clear());
    if (this.right.clip) this.right.stop();
    this.left.muted = false;
  }

  // found: distinguishingArticulator() of the two clips, or null (the tongue, as for the coronal pairs).
  setArticulator(found) {
    const parts = found ? found.parts : kArticulatorParts.tip;
    this.articulator = found;
    this.around = found ? found.around : kArticulatorAround.tip;
    if (this.active) for (const p of this.players) p.view.setEmphasis(this.parts, this.around);
    if (parts.join() === this.parts.join()) return;
    const factor = this.exaggeration;
    this.setExaggeration(1); // the old parts drawn as decoded before they are left alone
    // Then their ghosts hidden (setExaggeration shows the ghosts of the parts it redraws).
    for (const p of this.players) for (const part of this.parts) p.view.setGhost(part, null);
    this.parts = parts;
    // The new parts are drawn as decoded (they were not exaggerated): those positions are their raw ones.
    this.raw = this.players.map((p) => new Map(parts.map((part) => [part, p.view.positionsOf(part)])));
    if (this.active) for (const p of this.players) p.view.setEmphasis(parts, this.around);
    this.setExaggeration(factor);
  }

  // factor in kExaggerationRange; both heads are drawn again from their decoded positions.
  setExaggeration(factor) {
    const [lo, hi] = kExaggerationRange;
    if (!(factor >= lo && factor <= hi)) throw new Error(`pair: exaggeration ${factor} is outside ${lo}–${hi}`);
    this.exaggeration = factor;
    this.players.forEach((p, i) => {
      for (const part of this.parts) {
        if (!this.raw[i].has(part)) continue;
        this.exaggerate(i, part, p.view.positionArray(part));
        p.view.partChanged(part);
      }
    });
    this.refreshGhosts();
  }

  // The player's draw hook: keeps head i's decoded positions of an articulator part and draws them exaggerated.
  filter(i, part, positions) {
    if (!this.parts.includes(part)) return;
    const raw = this.raw[i].get(part);
    if (raw && raw.length === positions.length) raw.set(positions);
    else this.raw[i].set(part, Float32Array.from(positions));
    this.exaggerate(i, part, positions);
  }

  // out := head i's decoded positions of part plus (k − 1)/2 of their difference from the other head's.
  exaggerate(i, part, out) {
    const own = this.raw[i].get(part);
    const other = this.raw[1 - i].get(part);
    if (this.exaggeration === 1 || !other || other.length !== own.length) {
      out.set(own);
      return;
    }
    const h = (this.exaggeration - 1) / 2;
    for (let j = 0; j < out.length; j++) out[j] = own[j] + h * (own[j] - other[j]);
  }

  // Head i drew a frame: the other head's ghost is its part. Exaggerated, the other head's own part depends on it
  // too, and with it this head's ghost.
  updateOther(i) {
    const other = 1 - i;
    if (this.exaggeration === 1) {
      this.showGhost(other, i);
      return;
    }
    const view = this.players[other].view;
    for (const part of this.parts) {
      if (!this.raw[other].has(part)) continue;
      this.exaggerate(other, part, view.positionArray(part));
      view.partChanged(part);
    }
    this.refreshGhosts();
  }

  // Each ghost becomes the other's articulator as drawn: after both loaded, the difference shows before anything
  // plays.
  refreshGhosts() {
    if (!this.active) return;
    this.showGhost(0, 1);
    this.showGhost(1, 0);
  }

  // Head `on` shows head `of`'s articulator, as drawn, as its ghost.
  showGhost(on, of) {
    for (const part of this.parts) this.players[on].view.setGhost(part, this.players[of].positionsOf(part));
  }

  get loaded() {
    return this.players.every((p) => p.clip !== null);
  }

  // 'left' | 'right' | 'both': the other players are muted, not paused, so switching is instant.
  setSound(source) {
    if (!kSoundSources.includes(source)) throw new Error(`pair: unknown sound source '${source}'`);
    this.sound = source;
    this.left.muted = source === 'right';
    this.right.muted = source === 'left';
  }

  get playing() {
    return this.players.some((p) => p.state === 'playing' || p.starting);
  }

  play({ speed, loop, frame = 0 } = {}) {
    for (const p of this.players) p.play({ speed, loop, frame: frame === 0 ? 0 : sameFraction(this.left, p, frame) });
  }

  pause() {
    for (const p of this.players) p.pause();
  }

  // Both go on together: when either has finished, both start again from the beginning.
  resume() {
    if (this.players.some((p) => p.state === 'ended' || p.state === 'ready')) {
      this.play();
      return;
    }
    for (const p of this.players) p.resume();
  }

  toggle() {
    if (this.playing) this.pause();
    else this.resume();
  }

  // fraction in [0, 1] of each clip's duration.
  seekFraction(fraction) {
    for (const p of this.players) p.seek(Math.round(fraction * (p.clip.frame_count - 1)));
  }

  setSpeed(speed) {
    for (const p of this.players) p.setSpeed(speed);
  }

  setLoop(on) {
    for (const p of this.players) p.setLoop(on);
  }
}

// The frame of player `to` at the same fraction of its clip as frame of player `from`.
function sameFraction(from, to, frame) {
  if (from === to) return frame;
  const fraction = frame / Math.max(1, from.clip.frame_count - 1);
  return Math.round(fraction * (to.clip.frame_count - 1));
}

// The library's pairs as options of select (value = pair id), after a first "choose" option.
export function fillPairSelect(select, library, chooseText) {
  const options = [new Option(chooseText, '')];
  for (const pair of library.pairs) {
    const label = pair.contrast ? `${pair.a} / ${pair.b} — ${pair.contrast}` : `${pair.a} / ${pair.b}`;
    options.push(new Option(label, pair.id));
  }
  select.replaceChildren(...options);
}
