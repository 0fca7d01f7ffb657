// Plays a clip's espeak-ng audio in step with the streamed frames. The frames are the clock: the server paces
// them at fps × speed, and each carries its clip time (docs/streaming.md). The audio follows the frame drawn:
//   - a frame drawn while playing starts paused audio at the frame's time;
//   - |audio time − frame time| > kResyncS moves the audio to the frame (stats.resyncs++);
//   - no frame for the stall time while playing pauses the audio (stats.stalls++); the next frame restarts it.
// The element goes through a Web Audio graph (one AudioContext per page) so muting is a gain of 0 that keeps the
// element playing and in sync, and unmuting is instant.

const kResyncS = 0.1;
const kStallMs = 250;
// At very slow speeds frames are further apart than kStallMs; a stall is then this many frame intervals.
const kStallFrames = 2.5;
// The slowest playbackRate Chromium accepts (setting less throws). The server streams down to 0.05×; below this
// rate the frames play silently, since speech cannot be stretched further.
const kMinAudioRate = 0.0625;

let sharedContext = null;

function audioContext() {
  if (sharedContext === null) sharedContext = new AudioContext();
  return sharedContext;
}

export class AudioSync {
  // stats: the player's stats object; this writes stats.audio, stats.resyncs and stats.stalls.
  constructor(stats) {
    this.stats = stats;
    this.stats.audio = 'none';
    this.element = new Audio();
    this.element.preload = 'auto';
    // Slowed speech must stay speech (time-stretched), not drop in pitch to a growl.
    this.element.preservesPitch = true;
    this.objectUrl = null;
    this.speed = 1;
    this.mutedValue = false;
    this.stalled = false;
    this.lastFrameMs = 0;
    this.graph = null;
    this.loadToken = 0;
    this.abandonWait = null; // ends a pending canPlay() wait (clear())
    this.element.addEventListener('playing', () => { this.stats.audio = 'playing'; });
    this.element.addEventListener('pause', () => { if (this.stats.audio === 'playing') this.stats.audio = 'ready'; });
  }

  // Fetches url into the element. Resolves when it can play; rejects with an Error on a failed fetch or decode.
  async load(url) {
    const token = ++this.loadToken;
    this.pause();
    this.stats.audio = 'loading';
    try {
      const response = await fetch(url);
      if (!response.ok) throw new Error(`audio: ${url}: HTTP ${response.status}`);
      const blob = await response.blob();
      if (token !== this.loadToken) return; // a newer load replaced this one
      this.setSource(URL.createObjectURL(blob));
      await this.canPlay();
      if (token === this.loadToken) this.stats.audio = 'ready';
    } catch (err) {
      if (token === this.loadToken) this.stats.audio = 'error';
      throw err;
    }
  }

  // A clip without audio (a recorded clip, or one timed by the duration table): the previous clip's sound must
  // not play under its frames. frameDrawn() does nothing while stats.audio is 'none'.
  clear() {
    this.loadToken++;
    this.abandonWait?.();
    this.pause();
    this.element.removeAttribute('src');
    this.element.load();
    if (this.objectUrl) URL.revokeObjectURL(this.objectUrl);
    this.objectUrl = null;
    this.stats.audio = 'none';
  }

  setSource(objectUrl) {
    if (this.objectUrl) URL.revokeObjectURL(this.objectUrl);
    this.objectUrl = objectUrl;
    this.element.src = objectUrl;
    if (this.audible()) this.element.playbackRate = this.speed;
  }

  audible() {
    return this.speed >= kMinAudioRate;
  }

  canPlay() {
    const el = this.element;
    if (el.readyState >= HTMLMediaElement.HAVE_ENOUGH_DATA) return Promise.resolve();
    return new Promise((resolve, reject) => {
      const off = () => {
        el.removeEventListener('canplaythrough', done);
        el.removeEventListener('error', fail);
        this.abandonWait = null;
      };
      const done = () => { off(); resolve(); };
      const fail = () => { off(); reject(new Error('audio: the browser cannot play the clip audio')); };
      el.addEventListener('canplaythrough', done, { once: true });
      el.addEventListener('error', fail, { once: true });
      // clear() empties the element, after which neither event comes: it ends this wait (load() then sees that
      // its token is stale).
      this.abandonWait = done;
    });
  }

  // Builds the Web Audio route on first use: a page may create players before any user gesture, and an
  // AudioContext made then starts suspended.
  ensureGraph() {
    if (this.graph) return;
    const ctx = audioContext();
    const source = ctx.createMediaElementSource(this.element);
    const gain = ctx.createGain();
    gain.gain.value = this.mutedValue ? 0 : 1;
    source.connect(gain).connect(ctx.destination);
    this.graph = { source, gain };
  }

  // Call from a user gesture (play button, key) so the browser lets the context run.
  unlock() {
    this.ensureGraph();
    const ctx = audioContext();
    if (ctx.state === 'suspended') ctx.resume().catch(() => {});
  }

  get muted() {
    return this.mutedValue;
  }

  set muted(on) {
    this.mutedValue = Boolean(on);
    if (this.graph) this.graph.gain.gain.value = this.mutedValue ? 0 : 1;
  }

  setSpeed(speed) {
    this.speed = speed;
    if (this.audible()) this.element.playbackRate = speed;
    else this.pause();
  }

  // Every frame received while playing: the stall clock counts arrivals, not draws, because a slow renderer
  // draws less often than frames come and that is not a stall of the stream.
  frameArrived(nowMs) {
    this.lastFrameMs = nowMs;
    this.stalled = false;
  }

  // The rule above, for a frame of clip time timeS that was just drawn while the player plays.
  frameDrawn(timeS) {
    const el = this.element;
    if (this.stats.audio === 'none' || this.stats.audio === 'loading' || this.stats.audio === 'error') return;
    if (!(timeS < el.duration)) return; // past the end of the speech (or unknown duration): nothing to play
    if (!this.audible()) return;
    if (el.paused) {
      this.startAt(timeS);
      return;
    }
    if (Math.abs(el.currentTime - timeS) > kResyncS) {
      el.currentTime = timeS;
      this.stats.resyncs++;
    }
  }

  startAt(timeS) {
    this.ensureGraph();
    const el = this.element;
    el.currentTime = timeS;
    el.playbackRate = this.speed;
    el.play().catch((err) => {
      // Refused autoplay (no user gesture yet) is not an error of the clip; the frames go on silently.
      if (err.name !== 'NotAllowedError' && err.name !== 'AbortError') this.stats.audio = 'error';
    });
  }

  // Called on every animation frame while the player plays.
  checkStall(nowMs, fps) {
    if (this.stalled || this.element.paused || this.lastFrameMs === 0) return;
    const limitMs = Math.max(kStallMs, (kStallFrames * 1000) / (fps * this.speed));
    if (nowMs - this.lastFrameMs <= limitMs) return;
    this.stalled = true;
    this.element.pause();
    this.stats.stalls++;
  }

  // Pause, seek, stop and the clip's end all stop the sound; the next frame drawn while playing restarts it.
  pause() {
    this.lastFrameMs = 0;
    this.stalled = false;
    if (!this.element.paused) this.element.pause();
    if (this.stats.audio === 'playing') this.stats.audio = 'ready'; // now, not at the 'pause' event
  }

  dispose() {
    this.loadToken++;
    this.pause();
    if (this.graph) this.graph.source.disconnect();
    this.element.removeAttribute('src');
    this.element.load();
    if (this.objectUrl) URL.revokeObjectURL(this.objectUrl);
    this.objectUrl = null;
  }
}
