// The child's recording resampled to the server's 16 kHz (web/js/ui/recorder.js resampled), read by node without a
// browser: a tone in the speech band passes at its level, a tone above 8 kHz does not fold into the band, and a
// constant stays constant to the ends. It prints the box filter's figures beside the resampler's (the mean of the
// input samples each output period covers, what recorder.js did before).
import assert from 'node:assert/strict';
import { test } from 'node:test';

import { encodeWav, kWavRateHz, resampled } from '../../web/js/ui/recorder.js';

const tone = (hz, rateHz, seconds) =>
  Float32Array.from({ length: Math.round(rateHz * seconds) }, (_, i) => 0.5 * Math.sin((2 * Math.PI * hz * i) / rateHz));

// The level (dB against the 0.5 amplitude tone) of what lies at hz in the middle of x (its ends left out), by the
// projection on sin and cos at hz.
function levelDb(x, rateHz, hz) {
  const skip = Math.round(rateHz * 0.05);
  let s = 0;
  let c = 0;
  for (let i = skip; i < x.length - skip; i++) {
    s += x[i] * Math.sin((2 * Math.PI * hz * i) / rateHz);
    c += x[i] * Math.cos((2 * Math.PI * hz * i) / rateHz);
  }
  const amplitude = (2 * Math.hypot(s, c)) / (x.length - 2 * skip);
  return 20 * Math.log10(amplitude / 0.5);
}

function boxResampled(samples, fromHz, toHz) {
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

for (const rateHz of [48000, 44100]) {
  test(`${rateHz} Hz to 16 kHz: 1 and 4 kHz pass, 10 and 12 kHz do not fold into the band`, () => {
    for (const [hz, folded] of [
      [1000, 1000],
      [4000, 4000],
      [10000, 16000 - 10000],
      [12000, 16000 - 12000],
    ]) {
      const input = tone(hz, rateHz, 1.0);
      const ours = levelDb(resampled(input, rateHz, kWavRateHz), kWavRateHz, folded);
      const box = levelDb(boxResampled(input, rateHz, kWavRateHz), kWavRateHz, folded);
      const figures = `${ours.toFixed(1)} dB (box filter ${box.toFixed(1)} dB)`;
      console.log(`# ${rateHz} Hz, a ${hz} Hz tone at ${folded} Hz after resampling: ${figures}`);
      if (hz === folded) assert.ok(Math.abs(ours) < 0.1, `${hz} Hz passes at its level: ${ours} dB`);
      else assert.ok(ours < -60, `${hz} Hz folded to ${folded} Hz is below -60 dB: ${ours} dB`);
    }
  });
}

test('a constant stays constant, at the ends too, and the length is the duration at 16 kHz', () => {
  const out = resampled(new Float32Array(48000).fill(0.25), 48000, kWavRateHz);
  assert.equal(out.length, 16000);
  for (const v of out) assert.ok(Math.abs(v - 0.25) < 1e-6, v);
  assert.equal(resampled(new Float32Array([0.5, -0.5]), kWavRateHz, kWavRateHz).length, 2, 'the same rate is left alone');
  assert.equal(new DataView(encodeWav(out, kWavRateHz)).getUint32(24, true), kWavRateHz);
});
