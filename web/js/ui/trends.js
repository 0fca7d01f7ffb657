// Error rates week by week as uPlot charts, from the analysis' `weeks` ([{week: "2026-W50", attempts, errors,
// by_kind}]) and `units` ([{unit, weeks}]): one chart of the overall rate and the rate of each error kind, one of
// the rate of the units with the most errors. Weeks sit at their Monday on the x axis so that a gap of weeks
// without attempts shows as a gap; ticks are the ISO weeks. Each chart has its numbers as a table below it.

import uPlot from 'uplot';
import { t, registerStrings, onLangChange } from './i18n.js';
import { h, kKinds, percent } from './staff.js';
import * as strings from '../strings/trends.js';

registerStrings(strings);

const kHeight = 220;
const kDefaultWidth = 640;
const kTopUnits = 4;
const kWeek_s = 7 * 86400;
// Okabe–Ito: distinguishable with the common colour deficiencies; black for "all".
const kKindStroke = { all: '#000000', retroflex: '#D55E00', initial: '#0072B2', final: '#009E73', tone: '#CC79A7' };
const kUnitStrokes = ['#D55E00', '#0072B2', '#009E73', '#CC79A7', '#E69F00', '#56B4E9'];

// Unix seconds of the Monday of ISO week "YYYY-Www" (week 1 holds 4 January).
export function isoWeekMonday_s(week) {
  const m = /^(\d{4})-W(\d{2})$/.exec(week);
  if (!m) return NaN;
  const jan4 = Date.UTC(Number(m[1]), 0, 4);
  const dow = (new Date(jan4).getUTCDay() + 6) % 7;  // Monday 0
  return (jan4 - dow * 86400000) / 1000 + (Number(m[2]) - 1) * kWeek_s;
}

export function createTrendsPanel(el) {
  let data = null;
  let charts = [];
  const root = h('div', { className: 'fy-trends' });
  el.replaceChildren(root);

  function destroy() {
    for (const c of charts) c.destroy();
    charts = [];
  }

  function build() {
    destroy();
    if (!data) return;
    const weeks = data.weeks || [];
    if (!weeks.length) {
      root.replaceChildren(h('p', { className: 'account-empty' }, t('trends.none')));
      return;
    }
    root.replaceChildren();
    const overall = [
      { key: 'all', label: t('trends.all'), weeks: weeks.map((w) => ({ ...w })) },
      ...kKinds.map((kind) => ({
        key: kind, label: t(`kind.${kind}`),
        weeks: weeks.map((w) => ({ week: w.week, attempts: w.attempts, errors: w.by_kind?.[kind] || 0 })),
      })),
    ];
    charts.push(chart(root, 'trends.overall', overall.map((s) => ({ ...s, stroke: kKindStroke[s.key] }))));
    const units = (data.units || []).slice(0, kTopUnits);
    if (units.length) {
      charts.push(chart(root, 'trends.units', units.map((u, i) => ({
        key: u.unit, label: u.unit, weeks: u.weeks, stroke: kUnitStrokes[i % kUnitStrokes.length],
      }))));
    }
    resize();
  }

  function resize() {
    const width = Math.max(root.clientWidth || kDefaultWidth, 240);
    for (const c of charts) if (c.width !== width) c.setSize({ width, height: kHeight });
  }

  const observer = new ResizeObserver(resize);
  observer.observe(root);
  onLangChange(build);
  return {
    update(analysis) {
      data = analysis;
      build();
    },
  };
}

// Series that agree in a week put their dots on one spot: each series' dot is a ring smaller than the one before
// (the last one filled), so that coinciding dots show as concentric rings, and each line has its own dash.
const kDashes = [[], [8, 4], [2, 3], [10, 3, 2, 3]];
const kLargestDotPx = 15;
const kDotStepPx = 4;
const kSmallestDotPx = 6;

function pointsOf(s, i, count) {
  const last = i === count - 1;
  return { show: true, size: Math.max(kSmallestDotPx, kLargestDotPx - kDotStepPx * i), width: 2, stroke: s.stroke,
           fill: last ? s.stroke : 'rgba(255, 255, 255, 0)' };
}

// series: [{key, label, stroke, weeks: [{week, attempts, errors}]}] → a figure with the chart and its table.
function chart(root, titleKey, series) {
  const weekNames = [...new Set(series.flatMap((s) => s.weeks.map((w) => w.week)))].sort();
  const xs = weekNames.map(isoWeekMonday_s);
  const rates = series.map((s) => {
    const byWeek = new Map(s.weeks.map((w) => [w.week, w]));
    return weekNames.map((name) => {
      const w = byWeek.get(name);
      return w && w.attempts ? w.errors / w.attempts : null;
    });
  });
  const plot = h('div', { role: 'img', 'aria-label': t('trends.chartLabel', { what: t(titleKey), n: weekNames.length }) });
  const figure = h('figure', { className: 'fy-trend', dataset: { chart: titleKey.split('.')[1] } },
                   h('figcaption', {}, t(titleKey)), plot, table(series, weekNames));
  root.append(figure);
  const labelOf = new Map(xs.map((x, i) => [x, weekNames[i].slice(5)]));
  const first = xs[0];
  const last = xs.at(-1);
  return new uPlot({
    width: kDefaultWidth,
    height: kHeight,
    legend: { show: true, live: false },
    cursor: { drag: { x: false, y: false } },
    scales: {
      x: { time: false, range: () => [first - kWeek_s / 2, last + kWeek_s / 2] },
      y: { range: () => [0, 1] },
    },
    axes: [
      { stroke: '#333', grid: { stroke: '#e4e4e4' }, splits: () => xs,
        values: (u, ticks) => ticks.map((v) => labelOf.get(v) ?? '') },
      { stroke: '#333', grid: { stroke: '#e4e4e4' }, size: 56, splits: () => [0, 0.25, 0.5, 0.75, 1],
        values: (u, ticks) => ticks.map((v) => percent(v)) },
    ],
    series: [
      { label: t('trends.week') },
      ...series.map((s, i) => ({ label: s.label, stroke: s.stroke, width: 2, spanGaps: true, dash: kDashes[i % kDashes.length],
                                 points: pointsOf(s, i, series.length) })),
    ],
  }, [xs, ...rates], plot);
}

function table(series, weekNames) {
  const head = h('tr', {}, h('th', { scope: 'col' }, t('trends.week')),
                 series.map((s) => h('th', { scope: 'col' }, s.label)));
  const rows = weekNames.map((name) => h('tr', { dataset: { week: name } }, h('th', { scope: 'row' }, name),
    series.map((s) => {
      const w = s.weeks.find((x) => x.week === name);
      if (!w || !w.attempts) return h('td', {}, '–');
      return h('td', {}, t('trends.cell', { rate: percent(w.errors / w.attempts), errors: w.errors, attempts: w.attempts }));
    })));
  return h('details', { className: 'fy-trend-table' }, h('summary', {}, t('trends.table')),
           h('div', { className: 'account-table-wrap' },
             h('table', { className: 'account-table' }, h('thead', {}, head), h('tbody', {}, rows))));
}
