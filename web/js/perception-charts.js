// Bar charts of perception-test results as SVG (perception-results.html): a group of bars per pair or text, one
// bar per series (the overall figure, or each view × model), each with a whisker (a rate's 95 % interval, a
// mean score ± its sd). Drawn here rather than with uPlot, whose charts are lines over an x axis of numbers;
// an SVG scales with its column and prints as drawn. The numbers themselves are in the tables beside it.

const kNs = 'http://www.w3.org/2000/svg';
// Okabe–Ito: distinguishable with the common colour deficiencies (as trends.js); the first is the overall bar.
export const kSeriesColours = ['#0072B2', '#D55E00', '#009E73', '#CC79A7', '#E69F00', '#56B4E9', '#000000', '#F0E442', '#999999'];

const kHeight = 260;
const kMargin = { top: 14, right: 12, bottom: 58, left: 52 };
const kBarWidth = 24;
const kBarGap = 4;
const kGroupGap = 24;
const kMinSlot = 88;     // px per group at least: a pair's two-line label fits under its bars
const kMinWidth = 480;

function svg(tag, attributes = {}, ...children) {
  const el = document.createElementNS(kNs, tag);
  for (const [key, value] of Object.entries(attributes)) if (value !== undefined && value !== null) el.setAttribute(key, String(value));
  for (const child of children) if (child) el.append(child instanceof Node ? child : document.createTextNode(String(child)));
  return el;
}

// groups: [{label: [line, line?], bars: [{value, low, high} | null]}] (null: no answers for that bar);
// series: [{name}] in bar order; y: {max, ticks: [numbers], format(v) → text}; label: the chart's accessible
// name. Returns an <svg> whose width follows the number of bars (its viewBox scales it down in a narrow column).
export function barChart({ groups, series, y, label }) {
  const barsPerGroup = series.length;
  const groupWidth = barsPerGroup * kBarWidth + (barsPerGroup - 1) * kBarGap;
  const slot = Math.max(groupWidth + kGroupGap, kMinSlot);
  const plotWidth = Math.max(groups.length * slot + kGroupGap, kMinWidth - kMargin.left - kMargin.right);
  const width = plotWidth + kMargin.left + kMargin.right;
  const plotHeight = kHeight - kMargin.top - kMargin.bottom;
  const yOf = (v) => kMargin.top + plotHeight * (1 - Math.min(Math.max(v, 0), y.max) / y.max);
  const root = svg('svg', { viewBox: `0 0 ${width} ${kHeight}`, width, height: kHeight, role: 'img', 'aria-label': label,
                            class: 'pt-svg', preserveAspectRatio: 'xMinYMin meet' });
  // Grid lines and the y axis' numbers.
  for (const tick of y.ticks) {
    const yy = yOf(tick);
    root.append(svg('line', { x1: kMargin.left, x2: kMargin.left + plotWidth, y1: yy, y2: yy, class: 'pt-grid' }),
                svg('text', { x: kMargin.left - 6, y: yy + 4, 'text-anchor': 'end', class: 'pt-tick' }, y.format(tick)));
  }
  root.append(svg('line', { x1: kMargin.left, x2: kMargin.left, y1: kMargin.top, y2: kMargin.top + plotHeight, class: 'pt-axis' }),
              svg('line', { x1: kMargin.left, x2: kMargin.left + plotWidth, y1: kMargin.top + plotHeight,
                            y2: kMargin.top + plotHeight, class: 'pt-axis' }));
  groups.forEach((group, g) => {
    const x0 = kMargin.left + kGroupGap + g * slot + (slot - kGroupGap - groupWidth) / 2;
    group.bars.forEach((bar, s) => {
      const x = x0 + s * (kBarWidth + kBarGap);
      const colour = kSeriesColours[s % kSeriesColours.length];
      if (!bar) {
        // No answers: a hollow stub at the axis, so that "none" does not read as a bar of 0.
        root.append(svg('rect', { x, y: kMargin.top + plotHeight - 3, width: kBarWidth, height: 3, fill: 'none',
                                  stroke: colour, 'stroke-dasharray': '2 2', class: 'pt-bar-empty' }));
        return;
      }
      const top = yOf(bar.value);
      const title = svg('title', {}, `${group.label.join(' ')} · ${series[s].name}: ${y.format(bar.value)}`);
      root.append(svg('rect', { x, y: top, width: kBarWidth, height: kMargin.top + plotHeight - top, fill: colour,
                                class: 'pt-bar', 'data-group': g, 'data-series': s, 'data-value': bar.value }, title));
      if (bar.low !== undefined && bar.high !== undefined) {
        const cx = x + kBarWidth / 2;
        const [y1, y2] = [yOf(bar.low), yOf(bar.high)];
        root.append(svg('line', { x1: cx, x2: cx, y1, y2, class: 'pt-whisker' }),
                    svg('line', { x1: cx - 5, x2: cx + 5, y1, y2: y1, class: 'pt-whisker' }),
                    svg('line', { x1: cx - 5, x2: cx + 5, y1: y2, y2, class: 'pt-whisker' }));
      }
    });
    const cx = x0 + groupWidth / 2;
    group.label.forEach((line, i) => root.append(svg('text', {
      x: cx, y: kMargin.top + plotHeight + 18 + i * 15, 'text-anchor': 'middle', class: 'pt-label',
    }, line)));
  });
  return root;
}

// The legend of a chart with several series: a swatch and a name each.
export function legend(series, h) {
  return h('ul', { className: 'pt-legend' }, series.map((s, i) => h('li', {},
    h('span', { className: 'pt-swatch', style: `background:${kSeriesColours[i % kSeriesColours.length]}`, 'aria-hidden': 'true' }),
    s.name)));
}
