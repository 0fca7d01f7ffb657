// The browser's frame decoder (web/js/frame_decoder.js) read by node without a browser or a server, on messages
// built here byte by byte as docs/streaming.md ("Binary frame message") specifies version 2: a keyframe's codes,
// a delta's (code − previous + 128) mod 2^16, a still frame's delta, and a version-1 message, which is refused.
// Needs web/node_modules (npm ci in web/, as deploy/install.sh does); without it the test prints SKIP.
import assert from 'node:assert/strict';
import { test } from 'node:test';

let decoder, MeshoptEncoder;
try {
  decoder = await import('../../web/js/frame_decoder.js');
  ({ MeshoptEncoder } = await import('../../web/node_modules/meshoptimizer/meshopt_encoder.js'));
} catch (err) {
  console.log(`SKIP: web/node_modules not installed (${err.message})`);
  process.exit(77);
}
const { FrameDecoder, decoderReady, parseFrameHeader } = decoder;

const kHeaderBytes = 40;
const kBias = 128;

// A frame message: the 40-byte header of version `version`, then the meshopt-encoded vertices (#V by 4 uint16).
function message(values, { index, keyframe, version = 2 }) {
  const vertexCount = values.length / 4;
  const payload = MeshoptEncoder.encodeVertexBuffer(new Uint8Array(values.buffer), vertexCount, 8);
  const buffer = new ArrayBuffer(kHeaderBytes + payload.length);
  const view = new DataView(buffer);
  new Uint8Array(buffer).set([0x46, 0x59, 0x46, 0x52]); // FYFR
  view.setUint8(4, version);
  view.setUint8(5, keyframe ? 1 : 0);
  view.setUint16(6, kHeaderBytes, true);
  view.setBigUint64(8, 0x0123456789abcdefn, true);
  view.setUint32(16, index, true);
  view.setUint32(20, Math.round((index * 1e6) / 60), true);
  view.setFloat32(24, 0.05, true);
  view.setUint32(28, vertexCount, true);
  new Uint8Array(buffer, kHeaderBytes).set(payload);
  return buffer;
}

// Codes of n vertices (x, y, z, 0) on the 0.02 mm grid: some near 0 and 65535, so that deltas wrap.
function codesOf(n, seed) {
  const codes = new Uint16Array(4 * n);
  let s = seed;
  for (let i = 0; i < codes.length; i++) {
    s = (s * 1103515245 + 12345) % 2147483648;
    codes[i] = i % 4 === 3 ? 0 : i % 7 === 0 ? 65535 - (s % 3) : s % 16000;
  }
  return codes;
}

// The payload values of a delta from `previous` to `next`, as the server writes them.
function delta(next, previous) {
  const out = new Uint16Array(next.length);
  for (let i = 0; i < next.length; i++) out[i] = (next[i] - previous[i] + kBias) & 0xffff;
  return out;
}

const n = 500;
const layout = { vertex_count: n, parts: [], box: { min_mm: [-200, -100, -70], step_mm: [0.02, 0.02, 0.02] } };

test('a keyframe, a delta that moves every vertex (wrapping), and a still delta decode to the codes sent', async () => {
  await Promise.all([decoderReady(), MeshoptEncoder.ready]);
  const d = new FrameDecoder(layout);
  const key = codesOf(n, 1);
  const moved = new Uint16Array(key);
  for (let i = 0; i < moved.length; i += 4) {
    moved[i] += (i % 11) - 5; // −5 … +5 codes, wrapping past 0 and 65535
    moved[i + 2] -= 1;
  }
  assert.ok(d.accept(parseFrameHeader(message(key, { index: 0, keyframe: true }))));
  assert.deepEqual(d.codes, key);
  assert.ok(d.accept(parseFrameHeader(message(delta(moved, key), { index: 1, keyframe: false }))));
  assert.deepEqual(d.codes, moved);
  // A still frame: every value of its delta is 128, and the codes stay.
  const still = delta(moved, moved);
  assert.ok(still.every((v) => v === kBias));
  assert.ok(d.accept(parseFrameHeader(message(still, { index: 2, keyframe: false }))));
  assert.deepEqual(d.codes, moved);
  // Codes to mm: min + step × code.
  const out = new Float32Array(3);
  d.positionsInto(7, 1, out);
  for (let a = 0; a < 3; a++) assert.ok(Math.abs(out[a] - (layout.box.min_mm[a] + 0.02 * moved[28 + a])) < 1e-3, `axis ${a}`);
});

test('a delta that does not follow the frame before is ignored (the chain rule)', async () => {
  await Promise.all([decoderReady(), MeshoptEncoder.ready]);
  const d = new FrameDecoder(layout);
  const key = codesOf(n, 2);
  assert.ok(d.accept(parseFrameHeader(message(key, { index: 0, keyframe: true }))));
  assert.equal(d.accept(parseFrameHeader(message(delta(key, key), { index: 2, keyframe: false }))), false);
  assert.deepEqual(d.codes, key);
});

test('a version-1 message is refused, naming both versions', async () => {
  await MeshoptEncoder.ready;
  const old = message(codesOf(n, 3), { index: 0, keyframe: true, version: 1 });
  assert.throws(() => parseFrameHeader(old), /frame: version 1, this viewer reads 2/);
});
