// The sensor trajectories of a clip (GET clip.links.trajectories) as two uPlot charts: how far each sensor has
// moved forward (x, anterior) and up (z, height) since the clip's first frame. Plotted as displacement because
// the sensors sit 60 mm apart while a gesture moves them a few mm: on absolute positions every line is flat.
// A vertical line marks the time given to setTime(); the phoneme boundaries are drawn as faint lines.

import uPlot from 'uplot';
import { registerStrings, t, onLangChange } from './i18n.js';
import * as strings from '../strings/trajectories.js';

registerStrings(strings);

// Tongue in warm colours, lips in cool ones (Okabe–Ito, distinguishable with the common colour deficiencies).
// The two lip corners move symmetrically in x and z, so one is dashed to keep both visible where they overlap.
const kRoleStyle = {
  tongue_tip: { stroke: '#D55E00' },
  tongue_body: { stroke: '#E69F00' },
  tongue_root: { stroke: '#8C510A' },
  upper_lip: { stroke: '#0072B2' },
  lower_lip: { stroke: '#56B4E9' },
  right_lip_corner: { stroke: '#009E73' },
  left_lip_corner: { stroke: '#CC79A7', dash: [6, 4] },
  jaw: { stroke: '#555555' },
};
const kFallbackStrokes = ['#000000', '#7F3C8D', '#11A579', '#3969AC'];

const kAxes = [
  { coordinate: 0, key: 'traj.x', name: 'x' },
  { coordinate: 2, key: 'traj.z', name: 'z' },
];
const kChartHeight = 150; // px, plot and axes: two charts and the legend fit ~300 px below a 600 px wide view
const kMinHalfRangeMm = 1; // a still sensor's line stays near the middle instead of being magnified to fill the chart
const kDefaultWidth = 600;

let panelCount = 0; // gives each panel its own cursor-sync key: charts of one panel move their cursors together

export function createTrajectoriesPanel(el, trajectoriesJson) {
  const data = trajectoriesJson;
  const hidden = new Set(); // sensor indices the reader switched off; kept across language changes
  const sync = `fy-traj-${++panelCount}`;
  let charts = [];
  let nowSeconds = 0;
  const root = document.createElement('section');
  root.className = 'fy-traj';
  el.replaceChildren(root);

  function build() {
    destroyCharts();
    root.replaceChildren(header(data), legend(data, hidden, toggle));
    charts = kAxes.map((axis) => chart(root, data, axis, { hidden, sync, now: () => nowSeconds }));
    syncSize();
  }

  function toggle(index, show) {
    if (show) hidden.delete(index);
    else hidden.add(index);
    for (const u of charts) u.setSeries(index + 1, { show });
  }

  function placeNow() {
    for (const u of charts) placeNowLine(u, nowSeconds);
  }

  function syncSize() {
    const width = Math.max(root.clientWidth || kDefaultWidth, 200);
    for (const u of charts) {
      if (u.width !== width) u.setSize({ width, height: kChartHeight });
    }
    placeNow();
  }

  function destroyCharts() {
    for (const u of charts) u.destroy();
    charts = [];
  }

  const resize = new ResizeObserver(syncSize);
  resize.observe(root);
  const stopLang = onLangChange(build);
  build();

  return {
    setTime(seconds) {
      nowSeconds = Math.max(0, Math.min(Number(seconds) || 0, data.duration_s));
      placeNow();
    },
    dispose() {
      stopLang();
      resize.disconnect();
      destroyCharts();
      root.remove();
    },
  };
}

function header(data) {
  const head = document.createElement('div');
  head.className = 'fy-traj-head';
  const title = document.createElement('h3');
  title.textContent = t('traj.title');
  head.append(title);
  if (data.speaker?.estimated) {
    const badge = document.createElement('span');
    badge.className = 'fy-estimated';
    badge.textContent = t('traj.estimated');
    badge.title = data.speaker.note || t('traj.estimatedNote');
    head.append(badge);
  }
  return head;
}

// One toggle per sensor, shared by both charts (uPlot's own legend would repeat it under each chart).
function legend(data, hidden, toggle) {
  const list = document.createElement('div');
  list.className = 'fy-traj-legend';
  data.sensors.forEach((sensor, i) => {
    const style = sensorStyle(sensor, i);
    const button = document.createElement('button');
    button.type = 'button';
    button.className = 'fy-traj-key';
    button.setAttribute('aria-pressed', String(!hidden.has(i)));
    const name = sensorName(sensor);
    button.setAttribute('aria-label', t('traj.toggle', { sensor: name }));
    const swatch = document.createElement('span');
    swatch.className = 'fy-traj-swatch';
    swatch.style.borderTopColor = style.stroke;
    if (style.dash) swatch.style.borderTopStyle = 'dashed';
    const text = document.createElement('span');
    text.textContent = `${name} ${sensor.label}`;
    button.append(swatch, text);
    button.addEventListener('click', () => {
      const show = button.getAttribute('aria-pressed') !== 'true';
      button.setAttribute('aria-pressed', String(show));
      toggle(i, show);
    });
    list.append(button);
  });
  return list;
}

function chart(root, data, axis, context) {
  const figure = document.createElement('figure');
  figure.className = 'fy-traj-chart';
  const caption = document.createElement('figcaption');
  caption.textContent = t(axis.key);
  const plot = document.createElement('div');
  plot.setAttribute('role', 'img');
  plot.setAttribute('aria-label', t('traj.chartLabel', {
    axis: t(axis.key), count: data.sensors.length, seconds: data.duration_s.toFixed(2),
  }));
  figure.append(caption, plot);
  root.append(figure);

  return new uPlot(chartOptions(data, context), displacementSeries(data, axis.coordinate), plot);
}

// The line lives in uPlot's overlay; it is placed again after every draw because the x scale is only known
// once uPlot has laid the chart out (a placement made right after construction lands at 0).
function placeNowLine(u, seconds) {
  let line = u.over.querySelector('.fy-traj-now');
  if (!line) {
    line = document.createElement('div');
    line.className = 'fy-traj-now';
    line.setAttribute('aria-hidden', 'true');
    u.over.append(line);
  }
  const x = u.valToPos(seconds, 'x');
  if (Number.isFinite(x)) line.style.transform = `translateX(${x}px)`;
}

function chartOptions(data, { hidden, sync, now }) {
  return {
    width: kDefaultWidth,
    height: kChartHeight,
    legend: { show: false },
    cursor: { sync: { key: sync }, drag: { x: false, y: false } },
    scales: {
      x: { time: false, range: [0, data.duration_s] },
      y: { range: (u, min, max) => [Math.min(min, -kMinHalfRangeMm), Math.max(max, kMinHalfRangeMm)] },
    },
    axes: [
      { stroke: '#333', grid: { stroke: '#e4e4e4' }, values: (u, ticks) => ticks.map((v) => `${v.toFixed(2)} s`) },
      { stroke: '#333', grid: { stroke: '#e4e4e4' }, size: 48, values: (u, ticks) => ticks.map((v) => signed(v)) },
    ],
    series: [
      { label: t('traj.time') },
      ...data.sensors.map((sensor, i) => {
        const style = sensorStyle(sensor, i);
        return { label: sensorName(sensor), stroke: style.stroke, dash: style.dash, width: 2, show: !hidden.has(i) };
      }),
    ],
    hooks: { draw: [(u) => drawPhonemes(u, data.timeline || []), (u) => placeNowLine(u, now())] },
  };
}

// [times, sensor 0 values, sensor 1 values, ...] in mm relative to each sensor's position in the first frame.
function displacementSeries(data, coordinate) {
  const frames = data.frames;
  const times = frames.map((f) => f.t);
  const first = frames[0]?.positions_mm || [];
  const series = data.sensors.map((sensor, s) => frames.map((f) => {
    const value = f.positions_mm[s]?.[coordinate];
    const origin = first[s]?.[coordinate];
    return value == null || origin == null ? null : value - origin;
  }));
  return [times, ...series];
}

// Faint boundaries and phoneme labels so a bump can be read against the sound it belongs to.
function drawPhonemes(u, timeline) {
  const ctx = u.ctx;
  const top = u.bbox.top;
  const bottom = top + u.bbox.height;
  ctx.save();
  ctx.strokeStyle = 'rgba(0, 0, 0, 0.18)';
  ctx.fillStyle = '#555';
  ctx.lineWidth = uPlot.pxRatio;
  ctx.font = `${Math.round(11 * uPlot.pxRatio)}px system-ui, sans-serif`;
  ctx.textBaseline = 'top';
  for (const p of timeline) {
    const x0 = u.valToPos(p.start_s, 'x', true);
    const x1 = u.valToPos(p.end_s, 'x', true);
    ctx.beginPath();
    ctx.moveTo(Math.round(x0) + 0.5, top);
    ctx.lineTo(Math.round(x0) + 0.5, bottom);
    ctx.stroke();
    ctx.fillText(p.phoneme, x0 + 3 * uPlot.pxRatio, top + 2 * uPlot.pxRatio, Math.max(x1 - x0 - 4, 1));
  }
  ctx.restore();
}

function sensorStyle(sensor, index) {
  return kRoleStyle[sensor.role] || { stroke: kFallbackStrokes[index % kFallbackStrokes.length] };
}

function sensorName(sensor) {
  const key = `role.${sensor.role}`;
  const name = t(key);
  return name === key ? sensor.role.replace(/_/g, ' ') : name;
}

function signed(v) {
  const text = String(Number(v.toFixed(2))); // tick values carry float noise (0.30000000000000004)
  return v > 0 ? `+${text}` : text;
}
