// Records the child from the browser's microphone (getUserMedia + Web Audio) and makes a 16 kHz mono 16-bit PCM WAV
// of it, what the server keeps as a spoken attempt (docs/records.md: 0.2-10 s, at most 1,000,000 bytes). The
// audio thread copies the microphone's samples (capture_worklet.js); this side keeps them, resamples them to
// 16 kHz by averaging (a box filter: the speech band stays, aliasing above 8 kHz is folded away) and writes the
// canonical 44-byte header. The same AudioContext, made on the tap that started it, plays the attempt back, so a
// tablet that allows sound only after a tap plays it too.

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

// Each output sample is the mean of the input samples its period covers.
export function resampled(samples, fromHz, toHz) {
  if (fromHz === toHz) return samples;
  const ratio = fromHz / toHz;
  const out = new Float32Array(Math.floor(samples.length / ratio));
  for (let i = 0; i < out.length; i++) {
    const from = Math.floor(i * ratio);
    const to = Math.max(from + 1, Math.floor((i + 1) * ratio));
    let sum = 0;
    for (let j = from; j < to; j++) sum += samples[j];
    out[i] = sum / (to - from);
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
