// The live channel of a tele-rehab room: the WebSocket ws://HOST/api/v1/rooms/live?room=ID (docs/rooms.md) with
// its pings for the clock, and reconnection. A socket that drops is opened again after a backoff that doubles
// (with some jitter, so the screens of a room do not all knock at once after a server hiccup); the server's
// `welcome` on the new connection carries the whole room, so nothing has to be replayed from this side.
//
// It stops for good, and says why (`ended`), when the room says `closed`, when the server refuses the room
// (close 4403, 4404), or when a handshake fails and GET /api/v1/rooms/{id} shows that the session or the room
// is gone (a browser sees a refused handshake only as code 1006, without the server's status).
//
// Events: 'welcome', 'state', 'presence', 'chat', 'error' (detail: the message), 'status' (detail: {status,
// retryInMs}), 'ended' (detail: {reason}).

import { ClockSync, kPingIntervalMs, kPingSpacingMs, kPingsAtConnect, localNowMs } from './room_follow.js';
import { streamUrl } from './stream.js';

const kBackoffFirstMs = 500;
const kBackoffMaxMs = 10000;
const kBackoffJitter = 0.2; // ± this fraction of each wait
// Close codes the server ends a refused room connection with (docs/rooms.md).
const kCloseForbidden = 4403;
const kCloseNotFound = 4404;

export class RoomChannel extends EventTarget {
  constructor(roomId, clock = new ClockSync()) {
    super();
    this.roomId = roomId;
    this.clock = clock;
    this.socket = null;
    this.status = 'idle'; // idle → connecting → open → reconnecting → … → ended
    this.endedReason = null;
    this.attempt = 0; // failed connections since the last welcome
    this.retryTimer = 0;
    this.pingTimers = [];
    this.connections = 0; // sockets opened (1 + reconnections)
    this.welcomes = 0;
    this.lastSeq = -1; // seq of the newest state received
  }

  get open() {
    return this.socket !== null && this.socket.readyState === WebSocket.OPEN;
  }

  connect() {
    if (this.status === 'ended') return;
    this.setStatus(this.attempt === 0 && this.connections === 0 ? 'connecting' : 'reconnecting');
    const socket = new WebSocket(streamUrl(`/api/v1/rooms/live?room=${encodeURIComponent(this.roomId)}`));
    this.socket = socket;
    socket.addEventListener('open', () => {
      socket.opened = true;
      this.connections++;
      this.startPings(socket);
    });
    socket.addEventListener('message', (e) => this.onMessage(socket, e));
    socket.addEventListener('close', (e) => this.onClose(socket, e));
  }

  // Sends a message (an object) on the open socket; false when there is none (the caller says so).
  send(message) {
    if (!this.open) return false;
    this.socket.send(JSON.stringify(message));
    return true;
  }

  // `leave`, then no more reconnecting: for the owner this closes the room (docs/rooms.md).
  leave() {
    const socket = this.socket;
    this.send({ type: 'leave' });
    this.end('left');
    socket?.close(1000);
  }

  setStatus(status, retryInMs = null) {
    this.status = status;
    this.dispatchEvent(new CustomEvent('status', { detail: { status, retryInMs } }));
  }

  startPings(socket) {
    this.stopPings();
    const ping = () => {
      if (this.socket === socket && this.open) socket.send(JSON.stringify({ type: 'ping', t: localNowMs() }));
    };
    for (let i = 0; i < kPingsAtConnect; i++) this.pingTimers.push(setTimeout(ping, i * kPingSpacingMs));
    this.pingTimers.push(setInterval(ping, kPingIntervalMs));
  }

  stopPings() {
    for (const id of this.pingTimers) {
      clearTimeout(id);
      clearInterval(id);
    }
    this.pingTimers = [];
  }

  onMessage(socket, e) {
    if (this.socket !== socket) return;
    const receivedMs = localNowMs();
    let message;
    try {
      message = JSON.parse(e.data);
    } catch {
      this.dispatchEvent(new CustomEvent('error', { detail: { type: 'error', error: 'bad_reply', detail: 'the room sent text that is not JSON' } }));
      return;
    }
    switch (message.type) {
      case 'pong':
        this.clock.addPong(message.t, message.server_ms, receivedMs);
        return;
      case 'welcome':
        this.attempt = 0;
        this.welcomes++;
        if (typeof message.server_ms === 'number') this.clock.addRough(message.server_ms, receivedMs);
        if (message.state) this.lastSeq = message.state.seq; // a new connection starts from its welcome
        this.setStatus('open');
        break;
      case 'state':
        if (!this.clock.synced && typeof message.server_ms === 'number') this.clock.addRough(message.server_ms, receivedMs);
        // A room's seq only grows: an older state than one already seen (or a welcome's) is stale, never applied.
        if (typeof message.state?.seq !== 'number' || message.state.seq < this.lastSeq) return;
        this.lastSeq = message.state.seq;
        break;
      case 'closed':
        this.end(message.reason || 'closed');
        socket.close(1000);
        return;
      default:
        break;
    }
    this.dispatchEvent(new CustomEvent(message.type, { detail: message }));
  }

  async onClose(socket, e) {
    if (this.socket !== socket) return;
    this.socket = null;
    this.stopPings();
    if (this.status === 'ended') return;
    // The periodic session check closes with 4403 and says so in the reason (server/rooms/room_hub.cpp).
    if (e.code === kCloseForbidden) return this.end(/session has ended/.test(e.reason || '') ? 'session_ended' : 'forbidden');
    if (e.code === kCloseNotFound) return this.end('not_found');
    if (!socket.opened) {
      // The handshake was refused or the server is unreachable: which of the two decides whether to go on.
      const gone = await this.roomGone();
      if (this.status === 'ended') return; // the room ended while we asked
      if (gone) return this.end(gone);
    }
    this.scheduleReconnect();
  }

  // Why the room cannot be entered any more ('signed_out', 'not_found'), or null when it may come back (the
  // server is unreachable, or answered and the room is there).
  async roomGone() {
    try {
      const response = await fetch(`/api/v1/rooms/${encodeURIComponent(this.roomId)}`,
                                   { credentials: 'same-origin', cache: 'no-store', headers: { Accept: 'application/json' } });
      await response.text().catch(() => {});
      if (response.status === 401) return 'signed_out';
      if (response.status === 403 || response.status === 404) return 'not_found';
      return null;
    } catch {
      return null;
    }
  }

  scheduleReconnect() {
    if (this.status === 'ended') return;
    const base = Math.min(kBackoffMaxMs, kBackoffFirstMs * 2 ** this.attempt);
    const waitMs = Math.round(base * (1 + kBackoffJitter * (2 * Math.random() - 1)));
    this.attempt++;
    this.setStatus('reconnecting', waitMs);
    this.retryTimer = setTimeout(() => {
      this.retryTimer = 0;
      this.connect();
    }, waitMs);
  }

  end(reason) {
    if (this.status === 'ended') return;
    this.endedReason = reason;
    clearTimeout(this.retryTimer);
    this.stopPings();
    this.setStatus('ended');
    this.dispatchEvent(new CustomEvent('ended', { detail: { reason } }));
  }
}
