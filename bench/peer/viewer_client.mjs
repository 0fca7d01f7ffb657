// The shared Node viewer client of `fayin_stream_bench --node-client` (docs/server.md, "Benchmark"): one node
// process that holds N `ws` viewers of a clip on a server (fayin or the Node peer), measures for T seconds and
// prints one line of JSON: frames received in the window, lateness p50/p99/max against each viewer's schedule
// (the arrival of its `playing` reply + position / rate, as the C++ client does) and the server's CPU seconds over
// the window (/proc/PID/stat). Bundles of frames ahead are split (web/js/stream.js); every frame counts.
//
//   node viewer_client.mjs PORT COOKIE CLIP VIEWERS SECONDS AHEAD_MS SERVER_PID
import { readFileSync } from 'node:fs';
import WebSocket from 'ws';

globalThis.WebSocket ??= WebSocket;
const { splitBundle } = await import('../../web/js/stream.js');
const { parseFrameHeader } = await import('../../web/js/frame_decoder.js'); // its meshopt from web/node_modules

const [port, cookie, clip, viewersText, secondsText, aheadText, pidText] = process.argv.slice(2);
const viewers = Number(viewersText);
const seconds = Number(secondsText);
const kClockTicks = 100; // USER_HZ, the unit of /proc/PID/stat's times
const kConnectsInFlight = 64;

function serverCpuSeconds() {
  const stat = readFileSync(`/proc/${pidText}/stat`, 'utf8');
  const fields = stat.slice(stat.lastIndexOf(')') + 2).split(' '); // fields from the third (state) on
  return (Number(fields[11]) + Number(fields[12])) / kClockTicks; // utime, stime
}

let measuring = false;
const lateness = [];
let playing = 0;
let failed = 0;

function viewer() {
  return new Promise((resolve) => {
    const ws = new WebSocket(`ws://127.0.0.1:${port}/api/v1/stream`, {
      headers: { Cookie: cookie, Origin: `http://127.0.0.1:${port}` }, perMessageDeflate: false,
    });
    ws.binaryType = 'arraybuffer';
    let schedule = null; // { t0, rate, start, frames }, from the playing reply
    let loops = 0;
    let last = -1;
    const onFrame = (frame, arrival) => {
      const { index } = parseFrameHeader(frame);
      if (index < last) loops++;
      last = index;
      if (!measuring || schedule === null) return;
      const position = loops * schedule.frames + index - schedule.start;
      lateness.push(arrival - (schedule.t0 + (position * 1000) / schedule.rate));
    };
    ws.on('open', () => {
      ws.send(JSON.stringify({ type: 'play', clip, speed: 1, loop: true, ahead_ms: Number(aheadText) }));
    });
    ws.on('message', (data, binary) => {
      const arrival = performance.now();
      if (!binary) {
        const m = JSON.parse(Buffer.from(data).toString('utf8'));
        if (m.type === 'playing' && schedule === null) {
          schedule = { t0: arrival, rate: m.fps * m.speed, start: m.frame, frames: m.frames };
          playing++;
          resolve(ws);
        }
        return;
      }
      const buffer = data instanceof ArrayBuffer ? data : data.buffer.slice(data.byteOffset, data.byteOffset + data.byteLength);
      const bundle = splitBundle(buffer);
      if (bundle === null) onFrame(buffer, arrival);
      else for (const { frame } of bundle) onFrame(frame, arrival);
    });
    ws.on('error', () => {
      failed++;
      resolve(null);
    });
  });
}

const sockets = [];
for (let i = 0; i < viewers; i += kConnectsInFlight) {
  const batch = [];
  for (let j = i; j < Math.min(viewers, i + kConnectsInFlight); j++) batch.push(viewer());
  sockets.push(...(await Promise.all(batch)));
}
await new Promise((r) => setTimeout(r, 500));
const cpu0 = serverCpuSeconds();
const t0 = performance.now();
measuring = true;
await new Promise((r) => setTimeout(r, seconds * 1000));
measuring = false;
const window = (performance.now() - t0) / 1000;
const cpu = serverCpuSeconds() - cpu0;
for (const ws of sockets) ws?.close();

lateness.sort((a, b) => a - b);
const at = (q) => (lateness.length ? lateness[Math.min(lateness.length - 1, Math.floor(q * lateness.length))] : 0);
console.log(JSON.stringify({
  viewers, playing, failed, frames: lateness.length, window_s: window, frames_per_s: lateness.length / window,
  p50_ms: at(0.5), p99_ms: at(0.99), max_ms: lateness.length ? lateness[lateness.length - 1] : 0, server_cpu_s: cpu,
}));
process.exit(0);
