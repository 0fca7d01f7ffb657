// Pair mode: two players side by side for a minimal pair (zī / zhī), driven in lockstep. Each head shows the
// other's tongue as a blue ghost, so the difference in tongue position is seen in one picture, not remembered
// between two. Commands go to both players in the same tick; the scrubber works in fractions of each clip's
// duration because the two clips rarely have the same length.

const kSoundSources = ['left', 'right', 'both'];
const kGhostPart = 'tongue';

export class Pair {
  constructor(left, right) {
    this.left = left;
    this.right = right;
    this.players = [left, right];
    this.sound = 'left';
    this.active = false;
    this.onLeftFrame = () => this.right.view.setGhost(kGhostPart, this.left.positionsOf(kGhostPart));
    this.onRightFrame = () => this.left.view.setGhost(kGhostPart, this.right.positionsOf(kGhostPart));
  }

  // Starts drawing the ghosts and routing the sound; the left player stays usable alone after stop().
  start() {
    if (this.active) return;
    this.active = true;
    this.left.addEventListener('frame', this.onLeftFrame);
    this.right.addEventListener('frame', this.onRightFrame);
    this.setSound(this.sound);
  }

  stop() {
    if (!this.active) return;
    this.active = false;
    this.left.removeEventListener('frame', this.onLeftFrame);
    this.right.removeEventListener('frame', this.onRightFrame);
    for (const p of this.players) p.view.setGhost(kGhostPart, null);
    if (this.right.clip) this.right.stop();
    this.left.muted = false;
  }

  // Each ghost becomes the other's current tongue: after both loaded, the difference shows before anything
  // plays.
  refreshGhosts() {
    if (!this.active) return;
    this.onLeftFrame();
    this.onRightFrame();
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
