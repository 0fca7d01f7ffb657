// The browser's frame decoder (web/js/frame_decoder.js) read by node without a browser or a server, on a basis and
// messages built here byte by byte as docs/streaming.md ("The basis", "Binary frame message") specifies version 3:
// a DFFD part predicted from the drivers (a sensor control, the apex control, a jaw control), a part at rest with
// residual blocks (keyframe, delta, wrapping), a still delta, and a version-2 message, which is refused.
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
const { FrameDecoder, decoderReady, parseBasis, parseFrameHeader } = decoder;

const kHeaderBytes = 40;
const kBias = 128;
const kDrivers = 8;
const step = 0.02;

// Little-endian writer.
function writer() {
  const bytes = [];
  const put = (n, set) => {
    const b = new DataView(new ArrayBuffer(n));
    set(b);
    for (let i = 0; i < n; i++) bytes.push(b.getUint8(i));
  };
  return {
    bytes,
    u8: (v) => put(1, (b) => b.setUint8(0, v)),
    u16: (v) => put(2, (b) => b.setUint16(0, v, true)),
    u32: (v) => put(4, (b) => b.setUint32(0, v, true)),
    f32: (v) => put(4, (b) => b.setFloat32(0, v, true)),
    raw: (u8) => bytes.push(...u8),
    buffer: () => new Uint8Array(bytes).buffer,
  };
}

// Part 0: 3 vertices, DFFD over 3 controls (sensor 2, the apex, a jaw anchor at (10, 0, -10)); vertex 1 has no
// weights. Part 1: 20 vertices at rest, moved by residuals only. Hinge at the origin, axis y.
const rest0 = [0, 0, 0, 1, 1, 1, 2, 0, 1];
const weights0 = [[0, 0.5], [1, 0.25], [2, 0.25], [0, 1]]; // (control, weight): row 0 (vertex 0) 3 weights, row 1 (vertex 2) 1
const n1 = 20;
function basisBytes() {
  const w = writer();
  w.raw([0x46, 0x59, 0x42, 0x53]); // FYBS
  w.u8(1);
  w.u8(kDrivers);
  w.u16(2);
  for (const v of [0, 0, 0, 0, 1, 0]) w.f32(v);
  // part 0
  w.u32(3); w.u8(1); w.u8(0); w.u16(3); w.u32(2); w.u32(4);
  for (const v of rest0) w.f32(v);
  for (const [rig, sensor, p] of [[0, 2, [0, 0, 0]], [1, 0, [0, 0, 0]], [2, 0, [10, 0, -10]]]) {
    w.u8(rig); w.u8(sensor); w.u16(0);
    for (const v of p) w.f32(v);
  }
  w.u32(0); w.u32(2); // rows: vertices 0 and 2
  w.u32(0); w.u32(3); w.u32(4); // row starts
  for (const [c] of weights0) w.u16(c);
  for (const [, v] of weights0) w.f32(v);
  // part 1
  w.u32(n1); w.u8(0); w.u8(0); w.u16(0); w.u32(0); w.u32(0);
  for (let i = 0; i < 3 * n1; i++) w.f32(i);
  w.u32(0);
  return w.buffer();
}

const layout = {
  vertex_count: 3 + n1,
  parts: [{ part: 'tongue', first_vertex: 0, vertex_count: 3 }, { part: 'velum', first_vertex: 3, vertex_count: n1 }],
  box: { min_mm: [-200, -100, -70], step_mm: [step, step, step] },
};

// A frame message: header, part mask, drivers, a block per entry of blocks ({part, values: Uint16Array(4 n)}).
function message({ index, keyframe, jaw = 0, drivers, blocks = [], version = 3 }) {
  const w = writer();
  w.raw([0x46, 0x59, 0x46, 0x52]);
  w.u8(version);
  w.u8(keyframe ? 1 : 0);
  w.u16(kHeaderBytes);
  w.u32(0x89abcdef); w.u32(0x01234567);
  w.u32(index);
  w.u32(Math.round((index * 1e6) / 60));
  w.f32(jaw);
  w.u32(layout.vertex_count);
  w.u32(0); w.u32(0);
  w.u8(blocks.reduce((m, b) => m | (1 << b.part), 0));
  w.u8(kDrivers);
  w.u16(0);
  for (let i = 0; i < 3 * kDrivers; i++) w.f32(drivers[i] ?? 0);
  for (const { part, values } of blocks) {
    const encoded = MeshoptEncoder.encodeVertexBuffer(new Uint8Array(values.buffer), values.length / 4, 8);
    w.u32(encoded.length);
    w.raw(encoded);
  }
  return w.buffer();
}

function positions(d) {
  const out = new Float64Array(3 * layout.vertex_count);
  d.positionsInto(0, layout.vertex_count, out);
  return out;
}

test('the DFFD part is rest + W·ΔP of the drivers and the jaw; residuals add grid steps; deltas chain and wrap', async () => {
  await Promise.all([decoderReady(), MeshoptEncoder.ready]);
  const basis = parseBasis(basisBytes());
  assert.equal(basis.parts.length, 2);
  const d = new FrameDecoder(layout, basis);
  const drivers = new Array(3 * kDrivers).fill(0);
  drivers.splice(6, 3, 1, 2, 3); // sensor 2
  drivers.splice(21, 3, -4, 0, 8); // the apex
  const jaw = 0.25;
  // The jaw anchor (10, 0, −10) turned by 0.25 rad about y through the origin, minus itself.
  const c = Math.cos(Math.fround(jaw)), s = Math.sin(Math.fround(jaw));
  const jawDp = [c * 10 + s * -10 - 10, 0, -s * 10 + c * -10 + 10];
  const residual1 = new Uint16Array(4 * n1).fill(kBias);
  residual1[4 * 7 + 1] = kBias - 5; // vertex 7 of part 1: y five steps down
  assert.ok(d.accept(parseFrameHeader(message({ index: 0, keyframe: true, jaw, drivers, blocks: [{ part: 1, values: residual1 }] }))));
  let p = positions(d);
  const expect0 = [0.5 * 1 + 0.25 * -4 + 0.25 * jawDp[0], 0.5 * 2, 0.5 * 3 + 0.25 * 8 + 0.25 * jawDp[2]];
  for (let a = 0; a < 3; a++) assert.ok(Math.abs(p[a] - expect0[a]) < 1e-5, `vertex 0 axis ${a}: ${p[a]} against ${expect0[a]}`);
  for (let a = 0; a < 3; a++) assert.equal(p[3 + a], 1, 'vertex 1 has no weights: at rest');
  for (let a = 0; a < 3; a++) assert.ok(Math.abs(p[6 + a] - (rest0[6 + a] + drivers[6 + a])) < 1e-5, 'vertex 2 follows sensor 2');
  assert.ok(Math.abs(p[3 * (3 + 7) + 1] - (3 * 7 + 1 - 5 * step)) < 1e-9, 'five steps down');
  assert.equal(p[3 * (3 + 8)], 3 * 8, 'a vertex without a residual stays at rest');

  // A delta: new drivers, no jaw, part 1's vertex 7 back up 6 steps (one above rest); a delta of −1 wraps to 0xffff
  // in the sum, as in the server.
  const up = new Uint16Array(4 * n1).fill(kBias);
  up[4 * 7 + 1] = kBias + 6;
  up[4 * 9] = kBias - 1;
  const moved = new Array(3 * kDrivers).fill(0);
  assert.ok(d.accept(parseFrameHeader(message({ index: 1, keyframe: false, drivers: moved, blocks: [{ part: 1, values: up }] }))));
  p = positions(d);
  for (let a = 0; a < 3; a++) assert.ok(Math.abs(p[a]) < 1e-12, 'no drivers, no jaw: vertex 0 at rest');
  assert.ok(Math.abs(p[3 * 10 + 1] - (22 + step)) < 1e-9, 'one step above rest');
  assert.ok(Math.abs(p[3 * 12] - (27 - step)) < 1e-9, 'one step below, through the wrap');
  // A still delta (no blocks) keeps the residuals.
  assert.ok(d.accept(parseFrameHeader(message({ index: 2, keyframe: false, drivers: moved }))));
  assert.deepEqual(positions(d), p);
  // A keyframe without blocks: every residual back to zero.
  assert.ok(d.accept(parseFrameHeader(message({ index: 3, keyframe: true, drivers: moved }))));
  assert.equal(positions(d)[3 * 10 + 1], 22);
});

test('a delta that does not follow the frame before is ignored (the chain rule)', async () => {
  await Promise.all([decoderReady(), MeshoptEncoder.ready]);
  const d = new FrameDecoder(layout, parseBasis(basisBytes()));
  const drivers = new Array(3 * kDrivers).fill(0);
  assert.ok(d.accept(parseFrameHeader(message({ index: 0, keyframe: true, drivers }))));
  assert.equal(d.accept(parseFrameHeader(message({ index: 2, keyframe: false, drivers }))), false);
  assert.equal(d.index, 0);
});

test('a version-2 message is refused, naming both versions; a cut basis is refused', async () => {
  await MeshoptEncoder.ready;
  const old = message({ index: 0, keyframe: true, drivers: [], version: 2 });
  assert.throws(() => parseFrameHeader(old), /frame: version 2, this viewer reads 3/);
  assert.throws(() => parseBasis(basisBytes().slice(0, 100)), /basis: .* end inside the basis/);
});
