// The audio thread's half of the microphone recorder (ui/recorder.js): copies each 128-frame block of the first
// input channel and posts it to the page, which keeps the blocks while recording and encodes them as a WAV. An
// AudioWorklet module (loaded by AudioContext.audioWorklet.addModule from this same origin, as the pages' CSP wants).

class CaptureProcessor extends AudioWorkletProcessor {
  process(inputs) {
    const channel = inputs[0]?.[0];
    if (channel && channel.length) this.port.postMessage(channel.slice(0));
    return true; // keep running while the page holds the node
  }
}

registerProcessor('fayin-capture', CaptureProcessor);
