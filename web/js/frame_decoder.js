// Decodes fayin's binary frame messages (docs/streaming.md, "Binary frame message") into the quantization
// codes of every streamed vertex, and turns codes into positions in mm on demand.
//
// Every frame must be decoded in order because deltas chain; converting codes to float positions costs more
// than decoding, so it happens only for the frame that is actually drawn.

import { MeshoptDecoder } from 'meshoptimizer/decoder';

const kMagic = 0x52465946; // "FYFR" read as a little-endian uint32
// Version 2: codes on the viewer-precision grid (layout.box.step_mm, 0.02 mm) and deltas biased by kDeltaBias.
// A frame of another version is refused: its codes or deltas would decode to a wrong head.
const kVersion = 2;
const kMinHeaderBytes = 32;
const kFlagKeyframe = 1;
const kFlagLast = 2;
const kBytesPerVertex = 8; // uint16 x, y, z, 0
const kDeltaBias = 128; // added to every value of a delta by the server (stream/frame_codec.hpp)

// Resolves once the meshopt WebAssembly module is compiled; decodeVertexBuffer is unusable before.
export function decoderReady() {
  return MeshoptDecoder.ready;
}

// Reads the header of a frame message (40 bytes; a 32-byte one, from before the palate contacts, reads with
// none). Throws an Error naming the field when the message is not a frame fayin writes in version 2.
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
  // layout: the clip's stream layout (vertex_count, parts, box).
  constructor(layout) {
    this.layout = layout;
    this.vertexCount = layout.vertex_count;
    this.codes = new Uint16Array(4 * this.vertexCount);
    this.scratch = new Uint16Array(4 * this.vertexCount);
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
    const target = header.keyframe ? this.codes : this.scratch;
    const bytes = new Uint8Array(target.buffer, target.byteOffset, target.byteLength);
    MeshoptDecoder.decodeVertexBuffer(bytes, this.vertexCount, kBytesPerVertex, header.payload);
    if (!header.keyframe) addDelta(this.codes, this.scratch);
    this.index = header.index;
    this.timeUs = header.timeUs;
    this.jawRad = header.jawRad;
    this.keyframe = header.keyframe;
    this.last = header.last;
    this.contacts = header.contacts;
    return true;
  }

  // Writes the positions in mm of the streamed vertices first … first + count − 1 into out (#count by 3).
  positionsInto(first, count, out) {
    const { min_mm: min, step_mm: step } = this.layout.box;
    const codes = this.codes;
    for (let v = 0; v < count; v++) {
      const c = 4 * (first + v);
      out[3 * v] = min[0] + step[0] * codes[c];
      out[3 * v + 1] = min[1] + step[1] * codes[c + 1];
      out[3 * v + 2] = min[2] + step[2] * codes[c + 2];
    }
  }
}

// codes += delta − kDeltaBias, element-wise modulo 2^16 (Uint16Array stores wrap by themselves).
function addDelta(codes, delta) {
  for (let i = 0; i < codes.length; i++) codes[i] += delta[i] - kDeltaBias;
}
