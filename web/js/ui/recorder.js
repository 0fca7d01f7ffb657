// Records the child from the browser's microphone (getUserMedia + Web Audio) and makes a 16 kHz mono 16-bit PCM WAV
// of it, what the server keeps as a spoken attempt (docs/records.md: 0.2-10 s, at most 1,000,000 bytes). The
// audio thread copies the microphone's samples (capture_worklet.js); this side keeps them, resamples them to
// 16 kHz through a windowed-sinc low-pass (resampled, below: what lies above 7.2 kHz is removed before it could
// fold into the speech band) and writes the canonical 44-byte header. The same AudioContext, made on the tap that
// started it, plays the attempt back, so a tablet that allows sound only after a tap plays it too.

export const kWavRateHz = 16000;
export const kMaxRecordMs = 5000; // a drill item is a syllable or two; the server takes up to 10 s
export const kMinRecordMs = 300; // above the server's 0.2 s floor

export class Recorder {
  constructor() {
    this.context = null;
    this.stream = null;
    this.source = null;
    this.node = null;
    this.blocks = [];
    this.recording = false;
    this.playing = null; // the buffer source playing an attempt back
  }

  // Asks for the microphone (the browser's prompt, once) and makes the graph; rejects with the browser's error
  // (NotAllowedError when the child or a parent said no, NotFoundError without a microphone).
  async open() {
    if (this.node) return;
    if (!navigator.mediaDevices?.getUserMedia) throw new Error('this browser cannot record (no getUserMedia)');
    this.context ??= new AudioContext();
    if (this.context.state === 'suspended') await this.context.resume();
    await this.context.audioWorklet.addModule(new URL('./capture_worklet.js', import.meta.url));
    this.stream = await navigator.mediaDevices.getUserMedia({
      audio: { channelCount: 1, echoCancellation: false, noiseSuppression: false, autoGainControl: true },
    });
    this.source = this.context.createMediaStreamSource(this.stream);
    this.node = new AudioWorkletNode(this.context, 'fayin-capture', { numberOfInputs: 1, numberOfOutputs: 0 });
    this.node.port.onmessage = (event) => {
      if (this.recording) this.blocks.push(event.data);
    };
    this.source.connect(this.node);
  }

  async start() {
    await this.open();
    this.blocks = [];
    this.recording = true;
  }

  // Stops and resolves with {wav: Blob, duration_ms}.
  stop() {
    this.recording = false;
    const samples = joined(this.blocks);
    this.blocks = [];
    const pcm = resampled(samples, this.context.sampleRate, kWavRateHz);
    return { wav: new Blob([encodeWav(pcm, kWavRateHz)], { type: 'audio/wav' }), duration_ms: Math.round((pcm.length * 1000) / kWavRateHz) };
  }

  // Plays WAV bytes (an ArrayBuffer) through the recorder's context; resolves when it has played.
  async play(bytes) {
    this.context ??= new AudioContext();
    if (this.context.state === 'suspended') await this.context.resume();
    const buffer = await this.context.decodeAudioData(bytes);
    this.stopPlaying();
    const node = this.context.createBufferSource();
    node.buffer = buffer;
    node.connect(this.context.destination);
    this.playing = node;
    await new Promise((resolve) => {
      node.onended = resolve;
      node.start();
    });
    if (this.playing === node) this.playing = null;
  }

  // Cuts a playback short (its play() then resolves).
  stopPlaying() {
    const node = this.playing;
    this.playing = null;
    try {
      node?.stop();
    } catch {
      // not started yet, or ended: nothing to stop
    }
  }

  // Lets the microphone go (the browser's recording light goes off).
  close() {
    this.recording = false;
    this.source?.disconnect();
    this.node?.disconnect();
    for (const track of this.stream?.getTracks() || []) track.stop();
    this.stream = this.source = this.node = null;
  }
}

function joined(blocks) {
  const out = new Float32Array(blocks.reduce((n, b) => n + b.length, 0));
  let at = 0;
  for (const b of blocks) {
    out.set(b, at);
    at += b.length;
  }
  return out;
}

// Band-limited resampling: each output sample is the input low-passed at kCutoffShare of the lower rate's
// Nyquist band (7.2 kHz at 16 kHz), by a sinc kernel of kKernelZeros zero crossings a side under a Blackman window
// (stop band below -70 dB), evaluated at the output sample's exact input position (44.1 or 48 kHz to 16 kHz are not
// whole ratios), its weights normalised so that a constant stays constant, at the ends too. A box filter (the
// mean of the input samples an output period covers) let a 10 kHz tone fold to 6 kHz at -6 dB
// (tests/web/recorder.test.mjs prints both).
const kCutoffShare = 0.9;
const kKernelZeros = 16;
const kTableSteps = 512; // the kernel tabulated per 1/512 of an input sample, linear between

// The windowed sinc at u input samples from its centre, u in [-half, half], tabulated from 0 to half.
function kernelTable(cutoff, half) {
  const table = new Float64Array(half * kTableSteps + 2);
  for (let k = 0; k < table.length; k++) {
    const u = Math.min(k / kTableSteps, half);
    const x = 2 * cutoff * u;
    const sinc = x === 0 ? 1 : Math.sin(Math.PI * x) / (Math.PI * x);
    table[k] = sinc * (0.42 + 0.5 * Math.cos((Math.PI * u) / half) + 0.08 * Math.cos((2 * Math.PI * u) / half));
  }
  return table;
}

export function resampled(samples, fromHz, toHz) {
  if (fromHz === toHz) return samples;
  const ratio = fromHz / toHz;
  const cutoff = (kCutoffShare * Math.min(fromHz, toHz)) / 2 / fromHz; // cycles per input sample
  const half = Math.ceil(kKernelZeros / (2 * cutoff)); // input samples a side
  const table = kernelTable(cutoff, half);
  const out = new Float32Array(Math.floor(samples.length / ratio));
  for (let i = 0; i < out.length; i++) {
    const at = i * ratio;
    const from = Math.max(0, Math.ceil(at - half));
    const to = Math.min(samples.length - 1, Math.floor(at + half));
    let sum = 0;
    let weights = 0;
    for (let j = from; j <= to; j++) {
      const t = Math.abs(j - at) * kTableSteps;
      const k = Math.floor(t);
      const w = table[k] + (t - k) * (table[k + 1] - table[k]);
      sum += samples[j] * w;
      weights += w;
    }
    out[i] = weights !== 0 ? sum / weights : 0;
  }
  return out;
}

// RIFF/WAVE, a 16-byte fmt chunk of PCM (mono, 16 bits), then data: the canonical header, little-endian.
export function encodeWav(samples, rateHz) {
  const bytes = new ArrayBuffer(44 + samples.length * 2);
  const view = new DataView(bytes);
  const ascii = (at, text) => [...text].forEach((c, i) => view.setUint8(at + i, c.charCodeAt(0)));
  ascii(0, 'RIFF');
  view.setUint32(4, 36 + samples.length * 2, true);
  ascii(8, 'WAVE');
  ascii(12, 'fmt ');
  view.setUint32(16, 16, true);
  view.setUint16(20, 1, true); // PCM
  view.setUint16(22, 1, true); // mono
  view.setUint32(24, rateHz, true);
  view.setUint32(28, rateHz * 2, true); // bytes per second
  view.setUint16(32, 2, true); // block align
  view.setUint16(34, 16, true); // bits
  ascii(36, 'data');
  view.setUint32(40, samples.length * 2, true);
  for (let i = 0; i < samples.length; i++) {
    const s = Math.max(-1, Math.min(1, samples[i]));
    view.setInt16(44 + i * 2, s < 0 ? s * 0x8000 : s * 0x7fff, true);
  }
  return bytes;
}
