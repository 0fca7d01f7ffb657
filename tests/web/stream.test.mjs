// The browser's stream (web/js/stream.js) read by node without a browser or a server: a bundle of frames built
// here byte by byte as docs/streaming.md ("Frames ahead") specifies is split into its frames, malformed bundles are
// refused naming what is wrong, held frames are handed on at their times and in order with the replies behind them,
// and sending a command first hands on everything held.
import assert from 'node:assert/strict';
import { test } from 'node:test';

// stream.js reads WebSocket's ready-state constants; node 20 has no WebSocket of its own.
globalThis.WebSocket ??= { CONNECTING: 0, OPEN: 1, CLOSING: 2, CLOSED: 3 };
const { Stream, splitBundle } = await import('../../web/js/stream.js');

// A frame message stand-in: "FYFR" then `fill` bytes of n (the stream never looks inside a frame).
function frame(n, fill) {
  const bytes = new Uint8Array(4 + n).fill(fill);
  bytes.set([0x46, 0x59, 0x46, 0x52]);
  return bytes;
}

// A bundle of frames [{ bytes, waitUs }]: "FYFB", version, 0, count, then length and wait per frame, then frames.
function bundle(frames, { version = 1, count = frames.length, extra = 0 } = {}) {
  const header = 8 + 8 * frames.length;
  const total = header + frames.reduce((n, f) => n + f.bytes.length, 0) + extra;
  const buffer = new ArrayBuffer(total);
  const view = new DataView(buffer);
  [0x46, 0x59, 0x46, 0x42].forEach((b, i) => view.setUint8(i, b));
  view.setUint8(4, version);
  view.setUint16(6, count, true);
  let at = header;
  frames.forEach((f, i) => {
    view.setUint32(8 + 8 * i, f.bytes.length, true);
    view.setUint32(12 + 8 * i, f.waitUs, true);
    new Uint8Array(buffer, at, f.bytes.length).set(f.bytes);
    at += f.bytes.length;
  });
  return buffer;
}

test('a bundle splits into its frames with their waits; a frame alone is not a bundle', () => {
  const frames = [{ bytes: frame(10, 1), waitUs: 0 }, { bytes: frame(3, 2), waitUs: 16667 }, { bytes: frame(0, 3), waitUs: 33333 }];
  const split = splitBundle(bundle(frames));
  assert.equal(split.length, 3);
  split.forEach((s, i) => {
    assert.deepEqual(new Uint8Array(s.frame), frames[i].bytes);
    assert.equal(s.waitMs, frames[i].waitUs / 1000);
  });
  assert.equal(splitBundle(frame(40, 0).buffer), null);
});

test('malformed bundles are refused, naming what is wrong', () => {
  const two = [{ bytes: frame(4, 1), waitUs: 0 }, { bytes: frame(4, 2), waitUs: 10 }];
  assert.throws(() => splitBundle(bundle(two, { version: 2 })), /bundle: version 2, this viewer reads 1/);
  assert.throws(() => splitBundle(bundle(two, { count: 1 })), /bundle: 1 frames do not fit/);
  assert.throws(() => splitBundle(bundle(two, { extra: 3 })), /bundle: 3 bytes after the last frame/);
  assert.throws(() => splitBundle(bundle(two).slice(0, 36)), /bundle: frame 1 of 2 runs past the message/);
  assert.throws(() => splitBundle(bundle(two).slice(0, 6)), /shorter than its header/);
});

// A Stream on a stand-in socket that records what is sent; events are logged with the time they were handed on.
function streamWithLog() {
  const s = new Stream('ws://127.0.0.1:1/unused');
  const sent = [];
  s.socket = { readyState: WebSocket.OPEN, send: (text) => sent.push(JSON.parse(text).type), close() {} };
  const log = [];
  const t0 = performance.now();
  s.addEventListener('frame', (e) => log.push({ what: `frame ${new Uint8Array(e.detail)[4]}`, at: performance.now() - t0 }));
  s.addEventListener('message', (e) => log.push({ what: e.detail.type, at: performance.now() - t0 }));
  return { s, sent, log };
}

const settle = (ms) => new Promise((resolve) => setTimeout(resolve, ms));

test('held frames are handed on at their times, in order, with the replies that came after them behind them', async () => {
  const { s, log } = streamWithLog();
  const frames = [1, 2, 3].map((k, i) => ({ bytes: frame(2, k), waitUs: i * 40000 }));
  s.onMessage({ data: bundle(frames) });
  s.onMessage({ data: '{"type":"ended"}' });
  assert.deepEqual(log.map((e) => e.what), ['frame 1'], 'only the first frame is due at once');
  await settle(150);
  assert.deepEqual(log.map((e) => e.what), ['frame 1', 'frame 2', 'frame 3', 'ended']);
  // Timers never fire early: each frame is handed on no sooner than its wait (1 ms of slack).
  assert.ok(log[1].at >= 39, `frame 2 at ${log[1].at} ms`);
  assert.ok(log[2].at >= 79, `frame 3 at ${log[2].at} ms`);
  assert.ok(log[3].at >= log[2].at);
  assert.equal(s.bundles, 1);
});

test('a command sent hands on everything held first, so it applies after the frames that came before it', async () => {
  const { s, sent, log } = streamWithLog();
  s.onMessage({ data: bundle([{ bytes: frame(2, 7), waitUs: 0 }, { bytes: frame(2, 8), waitUs: 500000 }]) });
  s.onMessage({ data: frame(2, 9).buffer });  // a lone frame behind the held one
  s.send({ type: 'pause' });
  assert.deepEqual(log.map((e) => e.what), ['frame 7', 'frame 8', 'frame 9']);
  assert.deepEqual(sent, ['pause']);
  // close() forgets what is held: nothing is handed on after it.
  s.onMessage({ data: bundle([{ bytes: frame(2, 5), waitUs: 0 }, { bytes: frame(2, 6), waitUs: 20000 }]) });
  s.close();
  await settle(60);
  assert.deepEqual(log.map((e) => e.what), ['frame 7', 'frame 8', 'frame 9', 'frame 5']);
});
