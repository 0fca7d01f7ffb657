// The Node peer of `fayin_stream_bench --peer` (docs/server.md, "Benchmark"): a minimal `ws` server that serves
// the frames fayin sent for one clip (recorded by the bench, FRAMES file) to every viewer, paced from one shared
// timer. It answers a viewer's play with the `playing` message fayin sends and then writes the next recorded frame
// to each viewer on every tick, looping; it keeps no queue of its own (ws buffers what the socket does not take).
//
//   node peer_server.mjs FRAMES FPS CLIP_ID KEYFRAME_INTERVAL VERTEX_COUNT
// FRAMES: each frame as a uint32 little-endian length and its bytes. Prints "peer: listening on http://127.0.0.1:PORT".
import { readFileSync } from 'node:fs';
import { WebSocketServer } from 'ws';

const [file, fpsText, clip, keyframeText, verticesText] = process.argv.slice(2);
const fps = Number(fpsText);
const bytes = readFileSync(file);
const frames = [];
for (let at = 0; at + 4 <= bytes.length;) {
  const n = bytes.readUInt32LE(at);
  frames.push(bytes.subarray(at + 4, at + 4 + n));
  at += 4 + n;
}
const playing = JSON.stringify({
  type: 'playing', clip, frames: frames.length, fps, speed: 1, loop: true, frame: 0,
  keyframe_interval: Number(keyframeText), vertex_count: Number(verticesText), duration_ms: (frames.length * 1000) / fps,
});

const viewers = new Map();  // socket -> the index of its next frame
const wss = new WebSocketServer({ host: '127.0.0.1', port: 0, perMessageDeflate: false });
wss.on('connection', (ws) => {
  ws._socket.setNoDelay(true);
  ws.on('message', (data, binary) => {
    if (binary || JSON.parse(data).type !== 'play') return;
    ws.send(playing);
    ws.send(frames[0]);  // frame 0 at once, as fayin sends a play's keyframe
    viewers.set(ws, 1);
  });
  ws.on('close', () => viewers.delete(ws));
});

// One clock for every viewer: tick k is due at start + k / fps, so the timer's lateness does not accumulate.
const start = performance.now();
let tick = 0;
function onTick() {
  for (const [ws, next] of viewers) {
    ws.send(frames[next]);
    viewers.set(ws, (next + 1) % frames.length);
  }
  tick += 1;
  setTimeout(onTick, Math.max(0, start + (tick * 1000) / fps - performance.now()));
}
setTimeout(onTick, 1000 / fps);
wss.on('listening', () => console.log(`peer: listening on http://127.0.0.1:${wss.address().port}`));
process.on('SIGTERM', () => process.exit(0));
