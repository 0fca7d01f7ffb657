// One WebSocket to /api/v1/stream (docs/streaming.md, "Control messages"). Opened lazily by the first send and
// opened again by the next send after it closed, so a player survives a server restart or an idle timeout
// without a page reload. The server keeps no state across connections: `generation` tells the player that a
// new connection needs a fresh `play`.
//
// Events: 'message' (detail: the parsed JSON reply), 'frame' (detail: the binary message's ArrayBuffer),
// 'close' (detail: {code, reason, opened}) when a connection ends or fails to open, unless close() ended it.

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
      this.dispatchEvent(new CustomEvent('frame', { detail: e.data }));
      return;
    }
    let reply;
    try {
      reply = JSON.parse(e.data);
    } catch {
      reply = { type: 'error', error: 'bad_reply', detail: 'stream: the server sent text that is not JSON' };
    }
    this.dispatchEvent(new CustomEvent('message', { detail: reply }));
  }

  onClose(socket, e) {
    if (this.socket !== socket) return;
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
    if (this.socket) this.socket.close(1000);
    this.socket = null;
  }
}
