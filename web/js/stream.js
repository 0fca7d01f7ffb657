// One WebSocket to /api/v1/stream (docs/streaming.md, "Control messages"). Opened lazily by the first send and
// opened again by the next send after it closed, so a player survives a server restart or an idle timeout
// without a page reload. The server keeps no state across connections: `generation` tells the player that a
// new connection needs a fresh `play`.
//
// Events: 'message' (detail: the parsed JSON reply), 'frame' (detail: one frame message's ArrayBuffer),
// 'close' (detail: {code, reason, opened}) when a connection ends or fails to open, unless close() ended it.
//
// Frames ahead (docs/streaming.md): a play asking for ahead_ms gets several frames in one binary message, a
// bundle, each due some µs after the bundle arrives. Each is held and dispatched at its time (one due at once,
// at once); what arrives meanwhile (frames, replies such as 'ended') waits behind them, so
// events keep the order the server sent them in. Sending a message first releases everything held: a command
// applies after every frame that came before it, as it would have without bundles.

const kBundleMagic = 0x42465946; // "FYFB" read as a little-endian uint32
const kBundleVersion = 1;
const kBundleHeaderBytes = 8;
const kBundleEntryBytes = 8;
// A held event this close to its time is dispatched now, not after another timer.
const kDueSlackMs = 1;

// The frames of a bundle as [{ frame: ArrayBuffer, waitMs }], or null when buffer is a frame message alone.
// Throws an Error naming what is wrong with a malformed bundle.
export function splitBundle(buffer) {
  if (buffer.byteLength < 4) return null;
  const view = new DataView(buffer);
  if (view.getUint32(0, true) !== kBundleMagic) return null;
  if (buffer.byteLength < kBundleHeaderBytes) throw new Error(`bundle: ${buffer.byteLength} bytes, shorter than its header`);
  const version = view.getUint8(4);
  if (version !== kBundleVersion) {
    throw new Error(`bundle: version ${version}, this viewer reads ${kBundleVersion} (reload the page if the server was updated)`);
  }
  const count = view.getUint16(6, true);
  let at = kBundleHeaderBytes + kBundleEntryBytes * count;
  if (count < 2 || at > buffer.byteLength) throw new Error(`bundle: ${count} frames do not fit in ${buffer.byteLength} bytes`);
  const frames = [];
  for (let i = 0; i < count; i++) {
    const bytes = view.getUint32(kBundleHeaderBytes + kBundleEntryBytes * i, true);
    const waitUs = view.getUint32(kBundleHeaderBytes + kBundleEntryBytes * i + 4, true);
    if (at + bytes > buffer.byteLength) throw new Error(`bundle: frame ${i} of ${count} runs past the message`);
    frames.push({ frame: buffer.slice(at, at + bytes), waitMs: waitUs / 1000 });
    at += bytes;
  }
  if (at !== buffer.byteLength) throw new Error(`bundle: ${buffer.byteLength - at} bytes after the last frame`);
  return frames;
}

export function streamUrl(path = '/api/v1/stream') {
  const scheme = location.protocol === 'https:' ? 'wss:' : 'ws:';
  return `${scheme}//${location.host}${path}`;
}

export class Stream extends EventTarget {
  constructor(url) {
    super();
    this.url = url;
    this.socket = null;
    this.generation = 0; // incremented for every new connection
    this.pending = []; // messages sent before the socket opened
    this.closedByUs = false;
    this.held = []; // [{ type: 'frame' | 'message', detail, due }] in arrival order (see above)
    this.heldTimer = null;
    this.bundles = 0; // bundles received (stats)
  }

  get open() {
    return this.socket !== null && this.socket.readyState === WebSocket.OPEN;
  }

  // Open or opening: what is sent now arrives on this connection, after what was sent before.
  get alive() {
    return this.socket !== null && this.socket.readyState <= WebSocket.OPEN;
  }

  // Sends a control message (an object), connecting first if needed.
  send(message) {
    this.releaseHeld();
    const text = JSON.stringify(message);
    if (this.open) {
      this.socket.send(text);
      return;
    }
    this.pending.push(text);
    // A socket that is closing will never open again: start the next one now.
    if (this.socket === null || this.socket.readyState >= WebSocket.CLOSING) this.connect();
  }

  connect() {
    this.closedByUs = false;
    const socket = new WebSocket(this.url);
    socket.binaryType = 'arraybuffer';
    this.socket = socket;
    this.generation++;
    socket.addEventListener('open', () => {
      socket.opened = true;
      this.flush(socket);
    });
    socket.addEventListener('message', (e) => this.onMessage(e));
    socket.addEventListener('close', (e) => this.onClose(socket, e));
  }

  flush(socket) {
    for (const text of this.pending) socket.send(text);
    this.pending = [];
  }

  onMessage(e) {
    if (typeof e.data !== 'string') {
      this.onBinary(e.data);
      return;
    }
    let reply;
    try {
      reply = JSON.parse(e.data);
    } catch {
      reply = { type: 'error', error: 'bad_reply', detail: 'stream: the server sent text that is not JSON' };
    }
    this.hold('message', reply, 0);
  }

  onBinary(buffer) {
    let frames;
    try {
      frames = splitBundle(buffer);
    } catch (err) {
      this.hold('message', { type: 'error', error: 'bad_frame', detail: err.message }, 0);
      return;
    }
    if (frames === null) {
      this.hold('frame', buffer, 0);
      return;
    }
    this.bundles++;
    const arrived = performance.now();
    for (const { frame, waitMs } of frames) this.held.push({ type: 'frame', detail: frame, due: arrived + waitMs });
    this.releaseDue();
  }

  // Queues an event behind those held (due: its time; 0 for as soon as those before it have gone).
  hold(type, detail, due) {
    this.held.push({ type, detail, due });
    this.releaseDue();
  }

  // Dispatches the held events whose time has come, in order, and sets a timer for the next.
  releaseDue() {
    this.cancelHeldTimer();
    const now = performance.now();
    while (this.held.length > 0 && this.held[0].due <= now + kDueSlackMs) this.dispatchHeld(this.held.shift());
    if (this.held.length > 0) this.heldTimer = setTimeout(() => this.releaseDue(), this.held[0].due - now);
  }

  // Dispatches everything held now (before a command is sent, or when the connection ends).
  releaseHeld() {
    this.cancelHeldTimer();
    while (this.held.length > 0) this.dispatchHeld(this.held.shift());
  }

  cancelHeldTimer() {
    if (this.heldTimer !== null) clearTimeout(this.heldTimer);
    this.heldTimer = null;
  }

  dispatchHeld({ type, detail }) {
    this.dispatchEvent(new CustomEvent(type, { detail }));
  }

  onClose(socket, e) {
    if (this.socket !== socket) return;
    this.releaseHeld();
    this.socket = null;
    // Commands queued for a connection that never opened are dropped: replayed later they would be stale.
    this.pending = [];
    if (this.closedByUs) return;
    const detail = { code: e.code, reason: e.reason, opened: socket.opened === true };
    this.dispatchEvent(new CustomEvent('close', { detail }));
  }

  close() {
    this.closedByUs = true;
    this.pending = [];
    this.held = [];
    this.cancelHeldTimer();
    if (this.socket) this.socket.close(1000);
    this.socket = null;
  }
}
