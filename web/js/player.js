// Player: one talking head that loads a clip, streams its frames over the WebSocket and plays its audio in
// step. The main page, the child page and the browser tests all drive it through this class (its contract is
// written out in web/README.md).
//
// Frames are decoded as they come from the stream (at their time: it holds frames sent ahead), in order (deltas
// chain); on each animation frame only the newest decoded frame is turned into positions and drawn. The server's replies, not our requests, move `state`, so the state
// always says what the stream is doing; the sound follows what we asked for at once (a pause silences now,
// even while frames already sent are still arriving).

import { HeadView } from './head_view.js';
import { Stream, streamUrl } from './stream.js';
import { FrameDecoder, clipKeyOf, decoderReady, parseBasis, parseFrameHeader } from './frame_decoder.js';
import { AudioSync } from './audio_sync.js';

const kStates = ['idle', 'loading', 'ready', 'playing', 'paused', 'ended'];
// Frames may come this early, several to a message (docs/streaming.md, "Frames ahead"): at 60 fps the server
// writes 4 frames every 66.7 ms instead of one every 16.7 ms, a quarter of the writes, each at least one frame
// interval before its time, and the stream holds them until then (stream.js). Below 28.6 frames per second (less
// than two intervals in 70 ms) every frame comes alone at its time, as without it.
const kAheadMs = 70;

// The frame of one of clip.phonemes' key time.
export function keyFrameOf(clip, phoneme) {
  return Math.min(clip.frame_count - 1, Math.round((phoneme.key_ms * clip.fps) / 1000));
}

// The frames of a clip's phoneme key times (silence left out), in order.
export function keyFrames(clip) {
  return [...new Set(clip.phonemes.filter((p) => p.phoneme !== 'sil').map((p) => keyFrameOf(clip, p)))];
}

// The index in keyFrames(clip) of the key frame after (delta > 0) or before (delta < 0) frame, held at the first
// or last one; -1 when the clip has none.
export function keyFrameIndex(clip, frame, delta) {
  const keys = keyFrames(clip);
  if (keys.length === 0) return -1;
  const k = delta > 0 ? keys.findIndex((f) => f > frame) : keys.findLastIndex((f) => f < frame);
  return k >= 0 ? k : delta > 0 ? keys.length - 1 : 0;
}
const kLiveStates = new Set(['playing', 'paused']);

export class Player extends EventTarget {
  // container: the element the view canvases go into. Resolves once the head is loaded and drawn at rest.
  // patches: draw the palate contacts as patches on the roof in a mid view (HeadView.setElectrodes).
  // stencil: HeadView.load's ('mid', or 'all' for a page whose pair ghost is an outline in every view).
  static async create(container, { speaker = 'default', views = ['front', 'side'], fps = 60, patches = true, stencil = 'mid' } = {}) {
    await decoderReady();
    const view = await HeadView.load(`/api/v1/heads/${encodeURIComponent(speaker)}.glb`, container, views, { stencil });
    const player = new Player(view, { speaker, fps });
    player.wantPatches = patches;
    window.fayin = window.fayin || { players: [] };
    window.fayin.players.push(player);
    return player;
  }

  constructor(view, { speaker, fps }) {
    super();
    this.view = view;
    this.speaker = speaker;
    this.fps = fps;
    this.clip = null;
    this.frameIndex = -1;
    this.speed = 1;
    this.loop = false;
    this.stats = { framesReceived: 0, framesDecoded: 0, framesDrawn: 0, resyncs: 0, stalls: 0, audio: 'none' };
    this.stateValue = 'idle';
    this.decoder = null;
    this.clipKey = null;
    this.wantSound = false; // true between a play/resume we sent and a pause/seek/stop/end
    this.endPending = false;
    this.holding = false; // a play + pause pair is under way (seek() without a live play)
    this.liveGeneration = -1; // the stream connection the server's play state lives on
    // A play was sent and the server has not answered it yet: pause, speed and loop sent now follow it on the
    // same socket, so they are sent, not dropped.
    this.playRequested = false;
    this.loadToken = 0; // the newest load(); an older one still in flight gives way to it
    // Plays and seeks sent whose reply has not come: the server answers each before its frames, so a frame
    // arriving before the answer was already on its way from what played before (perhaps the same clip).
    this.repliesAwaited = 0;
    this.drawPending = false;
    // (part, positions) → void, called with each streamed part's decoded positions before they are drawn, to
    // change them in place (pair mode's exaggeration); null for none.
    this.positionFilter = null;
    this.audio = new AudioSync(this.stats);
    this.stream = new Stream(streamUrl());
    this.stream.addEventListener('message', (e) => this.onReply(e.detail));
    this.stream.addEventListener('frame', (e) => this.onFrame(e.detail));
    this.stream.addEventListener('close', (e) => this.onStreamClosed(e.detail));
    this.rafId = requestAnimationFrame((now) => this.tick(now));
  }

  get state() {
    return this.stateValue;
  }

  setState(state) {
    if (!kStates.includes(state)) throw new Error(`player: unknown state '${state}'`);
    if (state === this.stateValue) return;
    this.stateValue = state;
    this.dispatchEvent(new CustomEvent('state', { detail: { state } }));
  }

  get muted() {
    return this.audio.muted;
  }

  set muted(on) {
    this.audio.muted = on;
  }

  // Makes (or finds) the clip of text, fetches its audio, resolves with the clip JSON. opts are further fields
  // of POST /api/v1/clips (model, rate, timing, fps, speaker). Throws an Error with the server's detail.
  // A load overtaken by a newer one rejects with an Error named 'AbortError' and changes nothing.
  async load(text, opts = {}) {
    const token = ++this.loadToken;
    const superseded = () => Object.assign(new Error(`player: the load of '${text}' was replaced by a newer one`),
                                           { name: 'AbortError' });
    if (kLiveStates.has(this.state) || this.playRequested) this.stop();
    const before = this.clip ? 'ready' : 'idle';
    this.setState('loading');
    let clip;
    try {
      clip = await postJson('/api/v1/clips', { text, speaker: this.speaker, fps: this.fps, ...opts });
    } catch (err) {
      if (token !== this.loadToken) throw superseded();
      this.setState(before);
      this.fail(err.code || 'clip_request_failed', err.message);
      throw err;
    }
    if (token !== this.loadToken) throw superseded();
    let basis;
    try {
      basis = await this.basisOf(clip);
    } catch (err) {
      if (token !== this.loadToken) throw superseded();
      this.setState(before);
      this.fail('basis_failed', err.message);
      throw err;
    }
    if (token !== this.loadToken) throw superseded();
    this.useClip(clip, basis);
    try {
      if (clip.links.audio) await this.audio.load(clip.links.audio);
      else this.audio.clear();
    } catch (err) {
      // The head still speaks without sound; say why the sound is missing.
      if (token === this.loadToken) this.fail('audio_failed', err.message);
    }
    if (token !== this.loadToken) throw superseded();
    // A play or seek made while the audio was still loading has moved the state on: leave it there.
    if (this.state === 'loading') this.setState('ready');
    this.dispatchEvent(new CustomEvent('clip', { detail: clip }));
    return clip;
  }

  // The head's basis the clip's frames are rebuilt in (docs/streaming.md "The basis"), fetched once per head.
  basisOf(clip) {
    this.bases ??= new Map();
    const url = clip.links.basis;
    if (!this.bases.has(url)) {
      const fetched = fetch(url, { credentials: 'same-origin' })
        .then((r) => (r.ok ? r.arrayBuffer() : Promise.reject(new Error(`basis: HTTP ${r.status}`))))
        .then(parseBasis);
      fetched.catch(() => this.bases.delete(url)); // asked again by the next load
      this.bases.set(url, fetched);
    }
    return this.bases.get(url);
  }

  useClip(clip, basis) {
    // The palate's electrodes belong to the head, not the clip: asked for once, for the mid view's patches.
    if (this.wantPatches && !this.electrodesAsked && clip.links?.contacts && this.view.views.some((v) => v.name === 'mid')) {
      this.electrodesAsked = true;
      fetch(clip.links.contacts, { credentials: 'same-origin' })
        .then((r) => (r.ok ? r.json() : Promise.reject(new Error(`contacts: HTTP ${r.status}`))))
        .then((c) => this.view.setElectrodes(c.electrodes.map((e) => [e.x_mm, e.y_mm, e.z_mm])))
        .catch((err) => { this.electrodesAsked = false; this.stats.electrodes = err.message; });
    }
    this.clip = clip;
    this.clipKey = clipKeyOf(clip.id);
    this.decoder = new FrameDecoder(clip.layout, basis);
    this.frameIndex = -1;
    this.endPending = false;
    this.wantSound = false;
  }

  play({ speed = this.speed, loop = this.loop, frame = 0 } = {}) {
    this.requireClip('play');
    this.speed = speed;
    this.loop = loop;
    this.audio.setSpeed(speed);
    this.audio.unlock();
    this.audio.pause();
    this.wantSound = true;
    this.holding = false;
    this.endPending = false;
    this.stream.releaseHeld(); // frames held from before go to the old chain, not the reset decoder
    this.decoder.reset();
    this.send({ type: 'play', clip: this.clip.id, speed, loop, frame: this.clampFrame(frame), ahead_ms: kAheadMs });
    this.repliesAwaited++;
    this.liveGeneration = this.stream.generation;
    this.playRequested = true;
  }

  // A play sent and not yet answered counts as playing for a toggle: the pause will follow it.
  get starting() {
    return this.playRequested && !this.holding;
  }

  pause() {
    this.wantSound = false;
    this.audio.pause();
    // A play not yet answered: its 'playing' reply must not turn the sound on before the pause lands.
    if (this.playRequested) this.holding = true;
    if (this.isLive()) this.send({ type: 'pause' });
  }

  resume() {
    this.requireClip('resume');
    if (this.state === 'playing') return;
    if (!this.isLive()) {
      // After the end, or when the connection was lost, the server holds no play: start one where we are.
      const next = this.state === 'ended' || this.frameIndex < 0 ? 0 : this.frameIndex + 1;
      this.play({ frame: next >= this.clip.frame_count ? 0 : next });
      return;
    }
    this.audio.unlock();
    this.wantSound = true;
    this.send({ type: 'resume' });
  }

  // Shows frame (clamped); playing goes on from there, anything else holds there.
  seek(frame) {
    this.requireClip('seek');
    const target = this.clampFrame(frame);
    this.audio.pause();
    this.endPending = false;
    if (this.isLive()) {
      this.send({ type: 'seek', frame: target });
      this.repliesAwaited++;
      return;
    }
    // No play to move (ready, ended, or a new connection): play from the frame and hold it at once.
    this.wantSound = false;
    this.holding = true;
    this.stream.releaseHeld();
    this.decoder.reset();
    this.send({ type: 'play', clip: this.clip.id, speed: this.speed, loop: this.loop, frame: target, ahead_ms: kAheadMs });
    this.repliesAwaited++;
    this.send({ type: 'pause' });
    this.liveGeneration = this.stream.generation;
    this.playRequested = true;
  }

  setSpeed(speed) {
    this.speed = speed;
    this.audio.setSpeed(speed);
    if (this.isLive()) this.send({ type: 'speed', speed });
  }

  setLoop(on) {
    this.loop = Boolean(on);
    if (this.isLive()) this.send({ type: 'loop', on: this.loop });
  }

  stop() {
    this.wantSound = false;
    this.holding = false;
    this.endPending = false;
    this.audio.pause();
    if (this.isLive()) this.send({ type: 'stop' });
    this.liveGeneration = -1;
    this.playRequested = false;
    if (this.clip) this.setState('ready');
  }

  // An EMA-frame point in mm → {x, y} CSS pixels from the top-left of that view's canvas.
  projectMm(viewName, pointMm) {
    return this.view.project(viewName, pointMm);
  }

  // The part's current positions in mm (#V by 3, EMA frame); a new array.
  positionsOf(part) {
    return this.view.positionsOf(part);
  }

  dispose() {
    cancelAnimationFrame(this.rafId);
    this.rafId = 0;
    this.stream.close();
    this.audio.dispose();
    this.view.dispose();
    const players = window.fayin?.players;
    if (players && players.includes(this)) players.splice(players.indexOf(this), 1);
  }

  // --- internals ---

  isLive() {
    return (kLiveStates.has(this.state) || this.playRequested) && this.stream.generation === this.liveGeneration &&
           this.stream.alive;
  }

  requireClip(what) {
    if (!this.clip) throw new Error(`player: ${what} before a clip was loaded`);
  }

  clampFrame(frame) {
    const last = this.clip.frame_count - 1;
    return Math.min(last, Math.max(0, Math.round(Number(frame) || 0)));
  }

  send(message) {
    this.stream.send(message);
  }

  fail(error, detail) {
    this.dispatchEvent(new CustomEvent('error', { detail: { error, detail } }));
  }

  onReply(reply) {
    if (reply.type !== 'seeked' && reply.type !== 'speed' && reply.type !== 'loop') this.playRequested = false;
    if (['playing', 'seeked', 'error'].includes(reply.type)) this.repliesAwaited = Math.max(0, this.repliesAwaited - 1);
    switch (reply.type) {
      case 'playing':
      case 'resumed':
        // The play of a hold (seek from rest, see seek()) is followed by its pause: no sound in between.
        if (!this.holding) this.wantSound = true;
        this.setState('playing');
        this.dispatchEvent(new CustomEvent('playing', { detail: reply }));
        break;
      case 'paused':
        // Also when another tab of code paused the stream: what the server does, the sound does.
        this.wantSound = false;
        this.holding = false;
        this.audio.pause();
        this.setState('paused');
        this.dispatchEvent(new CustomEvent('paused', { detail: reply }));
        break;
      case 'stopped':
        if (this.clip && this.state !== 'loading') this.setState('ready');
        break;
      case 'ended':
        // Every frame the server sent came before this reply and is decoded; the newest may not be drawn yet:
        // end when it is. (The last frame itself may have been dropped under backpressure.)
        this.endPending = true;
        if (!this.drawPending) this.finishEnded();
        break;
      case 'error':
        this.fail(reply.error || 'stream_error', reply.detail || '');
        break;
      default:
        break; // seeked, speed, loop: nothing to change here
    }
  }

  onFrame(buffer) {
    if (!this.decoder) return;
    let header;
    try {
      header = parseFrameHeader(buffer);
    } catch (err) {
      this.fail('bad_frame', err.message);
      return;
    }
    if (header.clipKey !== this.clipKey) return; // a frame of the clip played before this one
    if (this.repliesAwaited > 0) return; // a frame of the play before the one just asked for
    this.stats.framesReceived++;
    try {
      if (!this.decoder.accept(header)) return;
    } catch (err) {
      this.fail('bad_frame', err.message);
      return;
    }
    this.stats.framesDecoded++;
    this.drawPending = true;
    if (this.wantSound) this.audio.frameArrived(performance.now());
  }

  onStreamClosed({ code, opened }) {
    this.playRequested = false;
    this.repliesAwaited = 0;
    if (!opened) {
      this.wantSound = false;
      this.fail('stream_unreachable', `the frame stream cannot be opened (code ${code})`);
      return;
    }
    if (!kLiveStates.has(this.state)) return;
    this.wantSound = false;
    this.audio.pause();
    this.setState('paused');
    this.fail('stream_closed', `the stream connection closed (code ${code}); press play to go on`);
  }

  tick(now) {
    this.rafId = requestAnimationFrame((t) => this.tick(t));
    if (this.drawPending) this.draw();
    if (this.state === 'playing' && this.wantSound) this.audio.checkStall(now, this.clip.fps);
  }

  // Writes the newest decoded frame into the head and draws it.
  draw() {
    this.drawPending = false;
    const { decoder, clip, view } = this;
    for (const { part, first_vertex: first, vertex_count: count } of clip.layout.parts) {
      const positions = view.positionArray(part);
      decoder.positionsInto(first, count, positions);
      this.positionFilter?.(part, positions);
      view.partChanged(part);
    }
    const { rigid_parts: rigid = [], jaw_hinge_mm: hinge, jaw_axis: axis } = clip.layout;
    view.setJawAngle(rigid, hinge, axis, decoder.jawRad);
    view.showContacts(decoder.contacts);
    view.render();
    this.frameIndex = decoder.index;
    this.stats.framesDrawn++;
    const timeMs = decoder.timeUs / 1000;
    if (this.state === 'playing' && this.wantSound) this.audio.frameDrawn(timeMs / 1000);
    this.dispatchEvent(new CustomEvent('frame', {
      detail: { index: decoder.index, timeMs, keyframe: decoder.keyframe, contacts: decoder.contacts },
    }));
    if (this.endPending) this.finishEnded();
  }

  finishEnded() {
    this.endPending = false;
    this.wantSound = false;
    this.audio.pause();
    this.setState('ended');
    this.dispatchEvent(new CustomEvent('ended', { detail: { clip: this.clip.id } }));
  }
}

// POSTs body as JSON; resolves with the JSON answer, throws an Error carrying the server's detail (and its
// error code as err.code) for an error status.
async function postJson(url, body) {
  let response;
  try {
    response = await fetch(url, {
      method: 'POST',
      headers: { 'Content-Type': 'application/json' },
      body: JSON.stringify(body),
    });
  } catch (err) {
    throw Object.assign(new Error(`the server cannot be reached (${err.message})`), { code: 'network_error' });
  }
  const answer = await response.json().catch(() => null);
  if (response.ok && answer) return answer;
  const detail = answer?.detail || `${url}: HTTP ${response.status}`;
  throw Object.assign(new Error(detail), { code: answer?.error || `http_${response.status}` });
}
