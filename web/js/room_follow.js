// What keeps a screen in a tele-rehab room on the teacher's clip and frame (docs/rooms.md): the server's clock
// estimated from ping/pong, the room's STATE turned into the frame it shows at a given server time, and the
// Follower that applies each state to this page's own Player (or the two Players of a Pair) and keeps checking
// that the frame drawn is the frame the room is at.
//
// Every screen, the teacher's included, is driven only by the states the room echoes: the teacher's controls
// send `control` messages and wait for the state like everyone else, so all screens run this same code.
//
// Why it stays within a frame: the server paces each viewer's frames at fps × speed from the moment it receives
// a play (docs/streaming.md), the same rate the room's formula advances at. A follower that starts the play at
// the frame the room is at, on a frame boundary of the room's clock, is then as close as its clock estimate
// (the round trip's half on loopback: well under a millisecond) plus its drawing delay; the 500 ms check
// catches what still drifts (a slow renderer that fell behind, a stall, a lost stream).

import { Player } from './player.js';
import { EpgGrid } from './ui/epg_grid.js';
import { Pair } from './pair.js';
import { distinguishingArticulator } from './articulator.js';

// How many ping/pong samples the offset is chosen from (the one with the smallest round trip), and how often a
// ping goes: a few at once after connecting, then one every kPingIntervalMs.
export const kClockSamples = 8;
export const kPingsAtConnect = 5;
export const kPingSpacingMs = 120;
export const kPingIntervalMs = 3000;
// The follower's check of the drawn frame against the room's, and how far apart they may be before it re-seeks.
export const kCheckIntervalMs = 500;
export const kMaxDriftFrames = 1;
// A drift must be seen on this many checks in a row before a re-seek: a renderer that drew late once has not
// fallen behind, and every seek costs a keyframe and a pause in the stream.
const kDriftChecks = 2;
// A clip that failed to load is tried again on the next check, but not more often than this.
const kLoadRetryMs = 5000;
// The midsagittal cutaway (the room's default view: it shows the tongue), front and side; the room's view mode
// shows one of them or front and side ('both').
const kViews = ['mid', 'front', 'side'];
const kViewModes = ['mid', 'front', 'side', 'both'];

// The local clock in ms on the Unix epoch, steady while the page lives (Date.now() can jump when the system
// clock is set; performance.now() does not).
export function localNowMs() {
  return performance.timeOrigin + performance.now();
}

// The server's clock as seen from here: offset = server − local, from the ping whose round trip was shortest
// (its half is the best bound on how wrong the estimate can be). Until a pong comes, welcome's server_ms gives
// a rough offset (off by the one-way delay).
export class ClockSync {
  constructor(samples = kClockSamples) {
    this.capacity = samples;
    this.samples = []; // {rttMs, offsetMs}, the newest last
    this.rough = null;
  }

  // A pong: sentMs is the ping's t (local), serverMs the server's time in the pong, receivedMs local now.
  addPong(sentMs, serverMs, receivedMs) {
    const rttMs = Math.max(0, receivedMs - sentMs);
    this.samples.push({ rttMs, offsetMs: serverMs - (sentMs + rttMs / 2) });
    if (this.samples.length > this.capacity) this.samples.shift();
  }

  // A server time read without a round trip (welcome, state): used only while no pong has come.
  addRough(serverMs, receivedMs) {
    this.rough = serverMs - receivedMs;
  }

  best() {
    let best = null;
    for (const s of this.samples) if (best === null || s.rttMs < best.rttMs) best = s;
    return best;
  }

  get offsetMs() {
    return this.best()?.offsetMs ?? this.rough ?? 0;
  }

  // The smallest round trip seen (null before a pong).
  get rttMs() {
    return this.best()?.rttMs ?? null;
  }

  get synced() {
    return this.samples.length > 0;
  }

  serverNow(localMs = localNowMs()) {
    return localMs + this.offsetMs;
  }
}

// The room's position in frames of its first clip at server time serverMs, unwrapped (may pass the clip's end)
// and fractional: frame + (T − anchor_ms) × fps × speed / 1000 while playing, `frame` otherwise.
export function roomPosition(state, serverMs) {
  const clip = state.clips?.[0];
  if (!clip || !state.playing) return state.frame ?? 0;
  const elapsedMs = Math.max(0, serverMs - state.anchor_ms);
  return state.frame + (elapsedMs * clip.fps * state.speed) / 1000;
}

// docs/rooms.md: the frame of the first clip at server time serverMs; modulo the length with loop on, held at
// the last frame without.
export function roomFrame(state, serverMs) {
  const clip = state.clips?.[0];
  if (!clip) return 0;
  return wrapFrame(Math.floor(roomPosition(state, serverMs)), clip.frames, state.loop);
}

function wrapFrame(frame, frames, loop) {
  if (loop) return ((frame % frames) + frames) % frames;
  return Math.min(frame, frames - 1);
}

// The frame of a clip of toFrames frames at the same fraction of its length as frame is of fromFrames
// (web/js/pair.js: the second clip of a pair). Played once, a clip runs from frame 0 to its last (frames − 1
// steps); looping, its period is `frames` frames (frame 0 follows the last), so the ratio is of the periods.
export function sameFraction(frame, fromFrames, toFrames, loop = false) {
  if (fromFrames === toFrames) return frame;
  if (loop) return Math.round((frame * toFrames) / fromFrames) % toFrames;
  return Math.round((frame / Math.max(1, fromFrames - 1)) * (toFrames - 1));
}

// The stream's playback speeds (docs/streaming.md).
const kMinStreamSpeed = 0.05;
const kMaxStreamSpeed = 4;

// a − b in frames; on a looping clip of `frames` frames the shorter way round (frame 0 follows the last).
export function frameDifference(a, b, frames, loop) {
  const d = a - b;
  if (!loop || !frames) return d;
  const m = ((d % frames) + frames) % frames;
  return m > frames / 2 ? m - frames : m;
}

// Where a player's stream is: the newest frame it decoded, which the next animation frame draws (the frame
// drawn, frameIndex, before anything was decoded). The check compares this one: a renderer that draws less
// often than frames come (software WebGL) trails by what it has not drawn yet, and a re-seek would not make it
// draw faster, only cost a keyframe and a gap.
export function currentFrame(player) {
  const decoded = player.decoder?.index ?? -1;
  return decoded >= 0 ? decoded : player.frameIndex;
}

// What decides which clips are loaded: a change of any of these is a new load.
function clipsKey(state) {
  if (!state?.clips?.length) return '';
  return JSON.stringify([state.speaker, state.model, state.clips.map((c) => c.id)]);
}

// What decides where the players should be: a state that changes none of these (view, parts, sound, chat
// aside) leaves a running play alone.
function timingKey(state) {
  return JSON.stringify([state.playing, state.frame, state.anchor_ms, state.speed, state.loop]);
}

// Applies room states to this page's players. containers: [left, right] elements for the players' canvases
// (the right one is used in pair mode only and hidden otherwise). Events: 'loaded' (detail: the clips), 'error'
// (detail: {error, detail}), 'applied' (detail: {seq}) after a state's look and timing were applied.
export class Follower extends EventTarget {
  constructor(containers, clock, { fps = 60 } = {}) {
    super();
    this.containers = containers;
    this.clock = clock;
    this.fps = fps;
    this.state = null; // the newest state given
    this.players = []; // created on the first clip; [left] or [left, right]
    this.speaker = null;
    this.pair = null;
    this.loadedKey = null; // clipsKey of what the players hold
    this.loadFailedAt = -Infinity;
    this.appliedTiming = null;
    this.appliedSeq = -1;
    this.running = false;
    this.rerun = false;
    this.startTimer = 0;
    this.driftSeen = 0;
    this.stoppedRetries = 0; // plays retried in a row because the stream was not playing
    this.lastStoppedRetryAt = 0;
    this.resyncs = 0; // re-seeks the check made (shown to tests, and in presence as a sign of a slow screen)
    this.lastError = null;
    this.checkTimer = setInterval(() => this.check(), kCheckIntervalMs);
  }

  // The newest state wins: a state that comes while clips are loading is applied when they are.
  apply(state) {
    this.state = state;
    if (this.running) {
      this.rerun = true;
      return;
    }
    this.run();
  }

  async run() {
    this.running = true;
    try {
      do {
        this.rerun = false;
        await this.sync(this.state);
      } while (this.rerun);
    } catch (err) {
      this.fail('follow_failed', err.message);
    } finally {
      this.running = false;
    }
  }

  async sync(state) {
    if (!state) return;
    if (!state.clips?.length) {
      for (const p of this.players) if (p.clip) p.stop();
      this.loadedKey = '';
      this.appliedTiming = null;
      this.appliedSeq = state.seq;
      this.showRight(false);
      this.dispatchEvent(new CustomEvent('applied', { detail: { seq: state.seq } }));
      return;
    }
    const key = clipsKey(state);
    if (key !== this.loadedKey) {
      const loaded = await this.load(state);
      if (!loaded || this.state !== state) return; // failed, or a newer state is next (run() goes round again)
    }
    this.applyLook(state);
    if (timingKey(state) !== this.appliedTiming) {
      this.appliedTiming = timingKey(state);
      this.applyTiming(state);
    }
    this.appliedSeq = state.seq;
    this.dispatchEvent(new CustomEvent('applied', { detail: { seq: state.seq } }));
  }

  // The left head at rest before the first clip: a screen waiting for the teacher already shows the face.
  prepare(speaker = 'default') {
    return this.ensurePlayers({ speaker, clips: [null] });
  }

  // One creation at a time: prepare() and the first state may both want the first player.
  ensurePlayers(state) {
    this.creating = (this.creating ?? Promise.resolve()).catch(() => {}).then(() => this.createPlayers(state));
    return this.creating;
  }

  async createPlayers(state) {
    const speaker = state.speaker || 'default';
    if (this.speaker !== speaker) {
      this.pair?.stop();
      this.pair = null;
      for (const p of this.players) p.dispose();
      this.players = [];
      this.speaker = speaker;
    }
    const wanted = state.clips.length;
    while (this.players.length < wanted) {
      const i = this.players.length;
      // The mid view has the palate-contact patches, lit from each frame's contacts as on the main page (they were
      // left out once when the room's browser test failed with them; they cost no measurable time a render:
      // docs/rooms.md).
      const player = await Player.create(this.containers[i], { speaker, views: kViews, fps: this.fps });
      // The room has no camera of its own: every screen looks from the same fixed places, so orbiting, which
      // only one screen would see, is off.
      for (const v of player.view.views) v.controls.enabled = false;
      // One contact grid per head, kept when a new speaker's player replaces the old one.
      this.grids ??= [];
      // Beside the views, not among them: the grid's text must not reflow the canvases.
      this.grids[i] ??= new EpgGrid(this.containers[i].parentElement ?? this.containers[i]);
      this.grids[i].follow(player);
      player.addEventListener('error', (e) => this.onPlayerError(e.detail));
      this.players.push(player);
    }
    if (wanted === 2) {
      this.pair ??= new Pair(this.players[0], this.players[1]);
      this.pair.start();
    } else {
      this.pair?.stop();
    }
    this.showRight(wanted === 2);
  }

  showRight(on) {
    if (this.containers[1]) this.containers[1].hidden = !on;
  }

  // The active players: the left, and the right in pair mode.
  get active() {
    return this.players.slice(0, this.state?.clips?.length || 1);
  }

  async load(state) {
    this.clearStart();
    this.loadedKey = null;
    this.appliedTiming = null;
    try {
      await this.ensurePlayers(state);
      const clips = await Promise.all(state.clips.map((c, i) =>
        this.players[i].load(c.text, { model: state.model, fps: c.fps })));
      if (this.state !== state && clipsKey(this.state) !== clipsKey(state)) return false;
      const mismatch = clips.findIndex((clip, i) => clip.id !== state.clips[i].id);
      if (mismatch >= 0) {
        // The same text, model and speaker make the same clip on one server; a different id means this page
        // asked for something else, and showing it would show the child the wrong movement.
        this.loadFailedAt = performance.now();
        this.fail('clip_mismatch', `“${state.clips[mismatch].text}”: clip ${clips[mismatch].id} here, ${state.clips[mismatch].id} in the room`);
        return false;
      }
      if (clips.length === 2) this.pair?.setArticulator(distinguishingArticulator(clips[0].phonemes, clips[1].phonemes));
      this.pair?.refreshGhosts();
      this.loadedKey = clipsKey(state);
      this.dispatchEvent(new CustomEvent('loaded', { detail: clips }));
      return true;
    } catch (err) {
      if (err.name === 'AbortError') return false; // a newer load took over
      this.loadFailedAt = performance.now();
      this.fail('load_failed', err.message);
      return false;
    }
  }

  applyLook(state) {
    const mode = kViewModes.includes(state.view) ? state.view : 'mid';
    for (const c of this.containers) if (c) c.dataset.view = mode;
    for (const p of this.players) {
      for (const [part, on] of Object.entries(state.parts || {})) {
        if (p.view.parts.includes(part)) p.view.setPartVisible(part, on);
      }
    }
    if (this.pair && state.clips.length === 2 && ['left', 'right', 'both'].includes(state.sound)) {
      this.pair.setSound(state.sound);
    }
    // Only a change redraws the pair's articulators (and their normals): most states leave the factor alone.
    const factor = state.exaggeration ?? 1;
    if (this.pair && state.clips.length === 2 && this.pair.exaggeration !== factor) this.pair.setExaggeration(factor);
  }

  // The frame player i should show when the first clip is at frame f.
  frameFor(i, f) {
    const state = this.state;
    if (i === 0) return f;
    return sameFraction(f, state.clips[0].frames, state.clips[i].frames, state.loop);
  }

  // The speed player i plays at: the second clip of a pair runs at its length's ratio to the first's, so it
  // stays at the same fraction of itself all the way through instead of ending a frame or two apart.
  speedFor(i, state = this.state) {
    if (i === 0) return state.speed;
    const ratio = state.loop
      ? state.clips[i].frames / state.clips[0].frames
      : Math.max(1, state.clips[i].frames - 1) / Math.max(1, state.clips[0].frames - 1);
    // Beyond the stream's range the second head cannot keep the fraction; it plays at the nearest speed and the
    // follow check re-seeks it.
    return Math.min(kMaxStreamSpeed, Math.max(kMinStreamSpeed, state.speed * ratio));
  }

  // Where each active player should be now (frames of its own clip).
  expectedFrames(serverMs = this.clock.serverNow()) {
    if (!this.state?.clips?.length) return [];
    const f = roomFrame(this.state, serverMs);
    return this.state.clips.map((_, i) => this.frameFor(i, f));
  }

  applyTiming(state) {
    this.clearStart();
    this.driftSeen = 0;
    if (!state.playing) {
      this.holdAt(state.frame);
      return;
    }
    this.startAligned(state);
  }

  // Paused: every player holds its frame of the room's `frame`.
  holdAt(frame) {
    this.active.forEach((p, i) => {
      const target = this.frameFor(i, frame);
      if (p.state === 'playing' || p.starting) p.pause();
      p.seek(target);
    });
  }

  // Playing: the play starts on the next frame boundary of the room's clock, at that frame, so the stream's
  // own pacing (which counts from the play) runs in step with the room's formula instead of up to a frame late.
  startAligned(state) {
    const clip = state.clips[0];
    const leadMs = (this.clock.rttMs ?? 0) / 2; // the play reaches the server half a round trip from now
    const position = roomPosition(state, this.clock.serverNow() + leadMs);
    const next = Math.floor(position) + 1;
    const waitMs = ((next - position) * 1000) / (clip.fps * state.speed);
    if (!state.loop && next >= clip.frames - 1) {
      // Past the end of a clip that does not loop: the room shows its last frame.
      this.holdAt(clip.frames - 1);
      return;
    }
    this.startTimer = setTimeout(() => {
      this.startTimer = 0;
      if (this.state !== state) return;
      // A timer fires late on a busy page: the frame the room is nearest to now, not the one it was due at, so
      // the stream starts within half a frame of the room however late this runs.
      const frame = wrapFrame(Math.round(roomPosition(state, this.clock.serverNow() + leadMs)), clip.frames, state.loop);
      this.active.forEach((p, i) => {
        const target = this.frameFor(i, frame);
        const speed = this.speedFor(i, state);
        if (p.state === 'playing' && p.isLive()) {
          // Already streaming this clip: change what differs and jump, without a new play's keyframe reset.
          if (p.speed !== speed) p.setSpeed(speed);
          if (p.loop !== state.loop) p.setLoop(state.loop);
          p.seek(target);
        } else {
          p.play({ frame: target, speed, loop: state.loop });
        }
      });
    }, Math.max(0, waitMs));
  }

  clearStart() {
    if (this.startTimer) clearTimeout(this.startTimer);
    this.startTimer = 0;
  }

  // Every kCheckIntervalMs: the frame drawn against the frame the room is at; a clip that failed to load is
  // tried again.
  check() {
    const state = this.state;
    if (!state?.clips?.length || this.running) return;
    if (clipsKey(state) !== this.loadedKey) {
      if (performance.now() - this.loadFailedAt >= kLoadRetryMs) this.apply(state);
      return;
    }
    if (this.startTimer || this.active.some((p) => p.repliesAwaited > 0 || (p.playRequested && p.state !== 'playing'))) return;
    const expected = this.expectedFrames();
    // Paused, the frame is exact; playing, the drawn frame may trail the room's by the frame being drawn.
    const tolerance = state.playing ? kMaxDriftFrames : 0;
    const drifting = this.active.some((p, i) => {
      const current = currentFrame(p);
      if (current < 0) return true;
      return Math.abs(frameDifference(current, expected[i], state.clips[i].frames, state.loop)) > tolerance;
    });
    // A play that should be running and is not (the stream was lost); at the end of a clip without loop the
    // room holds the last frame, ended or paused there alike.
    const atEnd = !state.loop && expected[0] >= state.clips[0].frames - 1;
    const stopped = state.playing && !atEnd && this.active.some((p) => p.state !== 'playing');
    if (!drifting && !stopped) {
      this.driftSeen = 0;
      this.stoppedRetries = 0;
      return;
    }
    if (!stopped && ++this.driftSeen < kDriftChecks) return;
    // A play the stream keeps refusing (its error is shown) is tried again at once, then every kLoadRetryMs,
    // not twice a second for as long as the room lasts.
    if (stopped) {
      const now = performance.now();
      if (this.stoppedRetries > 0 && now - this.lastStoppedRetryAt < kLoadRetryMs) return;
      this.stoppedRetries++;
      this.lastStoppedRetryAt = now;
    }
    this.driftSeen = 0;
    this.resyncs++;
    this.applyTiming(state);
  }

  // The first player's drawn frame (−1 before one was drawn): what this screen reports to the room.
  get drawnFrame() {
    return this.players[0]?.frameIndex ?? -1;
  }

  onPlayerError(detail) {
    // A pause that crossed the clip's end is harmless; a lost stream is caught by the next check.
    if (detail.error === 'not_playing' || detail.error === 'stream_closed') return;
    this.fail(detail.error, detail.detail);
  }

  fail(error, detail) {
    this.lastError = { error, detail };
    this.dispatchEvent(new CustomEvent('error', { detail: { error, detail } }));
  }

  // The screen holds still (the room closed): playing players pause, nothing is re-checked.
  freeze() {
    clearInterval(this.checkTimer);
    this.clearStart();
    this.state = null;
    for (const p of this.players) if (p.state === 'playing' || p.starting) p.pause();
  }
}
