// Decodes fayin's binary frame messages (docs/streaming.md, "Binary frame message", version 3) into the positions
// of every streamed vertex: each frame carries its drivers (the sensors' and the tongue apex's displacements), from
// which the head's basis (GET /api/v1/heads/{id}/basis.bin, parseBasis) predicts the DFFD parts as X0 + W·ΔP, and
// the residuals of what the deformation does beyond that (grid steps, keyframes or deltas, meshopt-compressed).
//
// Every frame must be decoded in order because residual deltas chain; the positions are computed only for the
// frame that is actually drawn.

import { MeshoptDecoder } from 'meshoptimizer/decoder';

const kMagic = 0x52465946; // "FYFR" read as a little-endian uint32
// Version 3: drivers and residuals. A frame of another version is refused: version 2's payload was every
// vertex's grid codes and would decode to a wrong head.
const kVersion = 3;
const kMinHeaderBytes = 32;
const kFlagKeyframe = 1;
const kFlagLast = 2;
const kBytesPerVertex = 8; // uint16 x, y, z, 0
const kDeltaBias = 128; // added to every value of a residual block by the server (stream/frame_codec.hpp)
const kDriverCount = 8; // 7 sensors and the tongue apex, x y z float32 each (stream/basis.hpp)
const kDriversOffset = 4; // in the payload: part mask, driver count, 2 zero bytes
const kBlocksOffset = kDriversOffset + kDriverCount * 12;
const kBasisMagic = 0x53425946; // "FYBS"
const kRig = { sensor: 0, apex: 1, jaw: 2 };

// Resolves once the meshopt WebAssembly module is compiled; decodeVertexBuffer is unusable before.
export function decoderReady() {
  return MeshoptDecoder.ready;
}

// Reads a head's basis (basis.bin, docs/streaming.md "The basis"). Throws an Error naming what is wrong.
export function parseBasis(buffer) {
  const view = new DataView(buffer);
  let at = 0;
  const need = (n) => {
    if (at + n > buffer.byteLength) throw new Error(`basis: ${buffer.byteLength} bytes end inside the basis`);
  };
  const u8 = () => (need(1), view.getUint8(at++));
  const u16 = () => (need(2), (at += 2), view.getUint16(at - 2, true));
  const u32 = () => (need(4), (at += 4), view.getUint32(at - 4, true));
  const f32 = () => (need(4), (at += 4), view.getFloat32(at - 4, true));
  if (u32() !== kBasisMagic) throw new Error('basis: bad magic (expected FYBS)');
  if (u8() !== 1) throw new Error('basis: unknown version');
  if (u8() !== kDriverCount) throw new Error(`basis: driver count is not ${kDriverCount}`);
  const partCount = u16();
  const hinge = [f32(), f32(), f32()];
  const axis = [f32(), f32(), f32()];
  const parts = [];
  for (let k = 0; k < partCount; k++) {
    const vertexCount = u32();
    const dffd = u8() === 1;
    u8();
    const controls = u16();
    const rowCount = u32();
    const weights = u32();
    const rest = new Float64Array(3 * vertexCount);
    for (let i = 0; i < rest.length; i++) rest[i] = f32();
    const rig = new Uint8Array(controls);
    const sensor = new Uint8Array(controls);
    const control = new Float64Array(3 * controls);
    for (let c = 0; c < controls; c++) {
      rig[c] = u8();
      sensor[c] = u8();
      u16();
      for (let a = 0; a < 3; a++) control[3 * c + a] = f32();
    }
    const rows = new Uint32Array(rowCount);
    for (let i = 0; i < rowCount; i++) rows[i] = u32();
    const rowStart = new Uint32Array(rowCount + 1);
    for (let i = 0; i <= rowCount; i++) rowStart[i] = u32();
    const column = new Uint16Array(weights);
    for (let i = 0; i < weights; i++) column[i] = u16();
    if (weights % 2 !== 0) u16();
    const weight = new Float64Array(weights);
    for (let i = 0; i < weights; i++) weight[i] = f32();
    parts.push({ vertexCount, dffd, rest, rig, sensor, control, rows, rowStart, column, weight });
  }
  if (at !== buffer.byteLength) throw new Error(`basis: ${buffer.byteLength - at} bytes after the last part`);
  return { hinge, axis, parts };
}

// Reads the header of a frame message (40 bytes; a 32-byte one, from before the palate contacts, reads with
// none). Throws an Error naming the field when the message is not a frame fayin writes in version 3.
export function parseFrameHeader(buffer) {
  if (buffer.byteLength < kMinHeaderBytes) throw new Error(`frame: ${buffer.byteLength} bytes, shorter than a header`);
  const view = new DataView(buffer);
  if (view.getUint32(0, true) !== kMagic) throw new Error('frame: bad magic (expected FYFR)');
  const version = view.getUint8(4);
  if (version !== kVersion) {
    throw new Error(`frame: version ${version}, this viewer reads ${kVersion} (reload the page if the server was updated)`);
  }
  const headerBytes = view.getUint16(6, true);
  if (headerBytes < kMinHeaderBytes || headerBytes > buffer.byteLength) {
    throw new Error(`frame: header size ${headerBytes} out of range`);
  }
  const flags = view.getUint8(5);
  return {
    keyframe: (flags & kFlagKeyframe) !== 0,
    last: (flags & kFlagLast) !== 0,
    clipKey: view.getBigUint64(8, true),
    index: view.getUint32(16, true),
    timeUs: view.getUint32(20, true),
    jawRad: view.getFloat32(24, true),
    vertexCount: view.getUint32(28, true),
    // Bit i: the tongue touches EPG electrode i (docs/streaming.md); as two 32-bit halves, low first.
    contacts: headerBytes >= 40 ? [view.getUint32(32, true), view.getUint32(36, true)] : [0, 0],
    payload: new Uint8Array(buffer, headerBytes),
  };
}

// Is EPG electrode i touched in contacts ([low 32 bits, high 32 bits] of a frame's contact mask)?
export function contactOn(contacts, i) {
  return i < 32 ? ((contacts[0] >>> i) & 1) === 1 : ((contacts[1] >>> (i - 32)) & 1) === 1;
}

// The clip id's 16 hex digits as the uint64 a frame header carries, so stale frames of another clip can be told
// apart.
export function clipKeyOf(clipId) {
  return BigInt('0x' + clipId);
}

export class FrameDecoder {
  // layout: the clip's stream layout (vertex_count, parts, box); basis: its head's parseBasis.
  constructor(layout, basis) {
    if (basis.parts.length !== layout.parts.length) {
      throw new Error(`frame decoder: the basis has ${basis.parts.length} parts, the clip's layout ${layout.parts.length}`);
    }
    this.layout = layout;
    this.basis = basis;
    this.vertexCount = layout.vertex_count;
    this.residual = new Uint16Array(4 * this.vertexCount);
    this.scratch = new Uint16Array(4 * this.vertexCount);
    this.drivers = new Float64Array(kDriverCount * 3);
    this.predicted = layout.parts.map(({ vertex_count: n }) => new Float64Array(3 * n));
    this.predictedFor = layout.parts.map(() => -1); // the decode count each part's prediction was made for
    this.decodes = 0;
    this.reset();
  }

  // Forget the chain: the next delta is ignored until a keyframe arrives.
  reset() {
    this.index = -1;
    this.timeUs = 0;
    this.jawRad = 0;
    this.keyframe = false;
    this.last = false;
    this.contacts = [0, 0];
  }

  // Applies one frame. Returns false for a delta that does not follow the frame decoded before (the chain rule:
  // a viewer that missed frame i − 1 must wait for the next keyframe). Throws when the payload is malformed.
  accept(header) {
    if (header.vertexCount !== this.vertexCount) {
      throw new Error(`frame ${header.index}: ${header.vertexCount} vertices, the clip's layout has ${this.vertexCount}`);
    }
    if (!header.keyframe && (this.index < 0 || header.index !== this.index + 1)) return false;
    const p = header.payload;
    if (p.byteLength < kBlocksOffset) throw new Error(`frame ${header.index}: payload shorter than its drivers`);
    const view = new DataView(p.buffer, p.byteOffset, p.byteLength);
    const mask = view.getUint8(0);
    if (view.getUint8(1) !== kDriverCount) throw new Error(`frame ${header.index}: ${view.getUint8(1)} drivers, expected ${kDriverCount}`);
    if (mask >> this.layout.parts.length !== 0) throw new Error(`frame ${header.index}: part mask names a part the layout lacks`);
    for (let i = 0; i < this.drivers.length; i++) this.drivers[i] = view.getFloat32(kDriversOffset + 4 * i, true);
    if (header.keyframe) this.residual.fill(0);
    let at = kBlocksOffset;
    this.layout.parts.forEach(({ first_vertex: first, vertex_count: n }, k) => {
      if ((mask & (1 << k)) === 0) return;
      if (at + 4 > p.byteLength) throw new Error(`frame ${header.index}: payload ends before part ${k}`);
      const length = view.getUint32(at, true);
      at += 4;
      if (at + length > p.byteLength) throw new Error(`frame ${header.index}: block of part ${k} runs past the payload`);
      const values = this.scratch.subarray(0, 4 * n);
      MeshoptDecoder.decodeVertexBuffer(new Uint8Array(values.buffer, 0, values.byteLength), n, kBytesPerVertex,
                                        p.subarray(at, at + length));
      at += length;
      addBlock(this.residual.subarray(4 * first, 4 * (first + n)), values);
    });
    if (at !== p.byteLength) throw new Error(`frame ${header.index}: ${p.byteLength - at} bytes after the last block`);
    this.decodes++;
    this.index = header.index;
    this.timeUs = header.timeUs;
    this.jawRad = header.jawRad;
    this.keyframe = header.keyframe;
    this.last = header.last;
    this.contacts = header.contacts;
    return true;
  }

  // Writes the positions in mm of the streamed vertices first … first + count − 1 into out (#count by 3): each
  // part's prediction from the frame's drivers plus step × residual.
  positionsInto(first, count, out) {
    const step = this.layout.box.step_mm;
    const residual = new Int16Array(this.residual.buffer);
    this.layout.parts.forEach(({ first_vertex: start, vertex_count: n }, k) => {
      const lo = Math.max(first, start);
      const hi = Math.min(first + count, start + n);
      if (lo >= hi) return;
      const predicted = this.prediction(k);
      for (let v = lo; v < hi; v++) {
        const o = 3 * (v - first);
        const q = 3 * (v - start);
        for (let a = 0; a < 3; a++) out[o + a] = predicted[q + a] + step[a] * residual[4 * v + a];
      }
    });
  }

  // Part k's positions before the residuals: rest + W·ΔP for a DFFD part, rest otherwise (stream/basis.cpp
  // predict_part, the same arithmetic in the same order).
  prediction(k) {
    const out = this.predicted[k];
    if (this.predictedFor[k] === this.decodes) return out;
    this.predictedFor[k] = this.decodes;
    const part = this.basis.parts[k];
    out.set(part.rest);
    if (!part.dffd) return out;
    const delta = jawDelta(this.basis.axis, this.jawRad);
    const h = this.basis.hinge;
    const dp = new Float64Array(3 * part.rig.length);
    for (let c = 0; c < part.rig.length; c++) {
      if (part.rig[c] === kRig.sensor) {
        for (let a = 0; a < 3; a++) dp[3 * c + a] = this.drivers[3 * part.sensor[c] + a];
      } else if (part.rig[c] === kRig.apex) {
        for (let a = 0; a < 3; a++) dp[3 * c + a] = this.drivers[3 * (kDriverCount - 1) + a];
      } else {
        const x = part.control[3 * c] - h[0], y = part.control[3 * c + 1] - h[1], z = part.control[3 * c + 2] - h[2];
        for (let a = 0; a < 3; a++) dp[3 * c + a] = delta[3 * a] * x + delta[3 * a + 1] * y + delta[3 * a + 2] * z;
      }
    }
    const { rows, rowStart, column, weight } = part;
    for (let r = 0; r < rows.length; r++) {
      let sx = 0, sy = 0, sz = 0;
      for (let j = rowStart[r]; j < rowStart[r + 1]; j++) {
        const w = weight[j], c = 3 * column[j];
        sx += w * dp[c];
        sy += w * dp[c + 1];
        sz += w * dp[c + 2];
      }
      const o = 3 * rows[r];
      out[o] += sx;
      out[o + 1] += sy;
      out[o + 2] += sz;
    }
    return out;
  }
}

// R − I for the rotation by angle about the unit axis (Rodrigues), row-major.
function jawDelta(axis, angle) {
  const c = Math.cos(angle), s = Math.sin(angle), t = 1 - c;
  const [x, y, z] = axis;
  return [
    t * x * x + c - 1, t * x * y - s * z, t * x * z + s * y,
    t * x * y + s * z, t * y * y + c - 1, t * y * z - s * x,
    t * x * z - s * y, t * y * z + s * x, t * z * z + c - 1,
  ];
}

// residual += block − kDeltaBias, element-wise modulo 2^16 (Uint16Array stores wrap by themselves).
function addBlock(residual, block) {
  for (let i = 0; i < residual.length; i++) residual[i] += block[i] - kDeltaBias;
}
