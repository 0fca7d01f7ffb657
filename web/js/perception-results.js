// One perception test's results (perception-results.html?id=N), from GET /api/v1/perception-tests/{id}/results:
// the paper's Table 2 for a discrimination test (pair | rate, three pairs to a row, with the 95 % Wilson interval
// and the counts) or Table 3 for a rating test (text | mean, four texts to a row, with the sd, the count and the
// reference the text used, and the overall mean); a bar chart of the same figures (whiskers: the interval, or
// ± sd); the conditions side by side (each view × model a column of the table and a series of its chart); the
// raters' progress and the CSV downloads. A test without answers says so instead of showing zeros; a speaker
// whose targets are estimates is said to be one.

import './ui/header.js';
import './ui/markup.js';
import { registerStrings, t, onLangChange } from './ui/i18n.js';
import { ApiError, apiRequest } from './ui/session.js';
import { errorText, h, kStaffRoles, localDateTime, showMessage, startStaffPage } from './ui/staff.js';
import {
  conditionName, intervalText, kindName, pairName, ratePercent, referenceName, scoreText, shownText, viewName, modelName,
} from './perception-words.js';
import { barChart, legend } from './perception-charts.js';
import * as strings from './strings/perception-results.js';

registerStrings(strings);

// The paper's layouts: Table 2 has three pairs to a row, Table 3 four texts.
const kPairsPerRow = 3;
const kTextsPerRow = 4;

const $ = (id) => document.getElementById(id);
const ui = {
  status: $('page-status'), message: $('page-message'), forbidden: $('forbidden'), content: $('content'),
  sessionBar: $('session-bar'), nav: $('staff-nav'),
  name: $('test-name'), facts: $('test-facts'), estimated: $('estimated'), references: $('references'),
  csvResults: $('csv-results'), csvAnswers: $('csv-answers'), empty: $('empty'),
  paper: $('paper'), paperTitle: $('paper-title'), paperNote: $('paper-note'), paperTable: $('paper-table'),
  overall: $('overall'), chartTitle: $('chart-title'), chartPlot: $('chart-plot'),
  byCondition: $('by-condition'), conditionsNote: $('conditions-note'), conditionTable: $('condition-table'),
  conditionChart: $('condition-chart'), conditionChartTitle: $('condition-chart-title'), conditionPlot: $('condition-plot'),
  ratersBody: document.querySelector('#raters-table tbody'),
};

const state = { session: null, results: null };

const isDiscrimination = () => state.results.test.kind === 'discrimination';
// The items of the results: pairs (discrimination) or texts (rating), in the test's order.
const itemsOf = (results) => results.pairs || results.texts || [];
const cellEmpty = (cell) => !cell || cell.empty || !(cell.trials ?? cell.count);

function itemName(item) {
  return isDiscrimination() ? pairName(item.a, item.b, item.a_hanzi, item.b_hanzi) : shownText(item.text, item.hanzi);
}

// The language of an item's name: Chinese when a text of it was typed in Hanzi, else pinyin.
function itemLang(item) {
  return item.a_hanzi || item.b_hanzi || item.hanzi ? 'zh' : 'zh-Latn-pinyin';
}

// Chart labels: a pair on two lines ("zī" / "vs. zhī"), a text on one.
function itemLabel(item) {
  return isDiscrimination() ? [shownText(item.a, item.a_hanzi), `vs. ${shownText(item.b, item.b_hanzi)}`]
    : [shownText(item.text, item.hanzi)];
}

// ---- summary ----

function renderSummary() {
  const { test, answered, expected, estimated_targets: estimated } = state.results;
  document.title = `fayin · ${test.name}`;
  ui.name.textContent = test.name;
  const conditions = state.results.conditions || [];
  const fact = (key, value, id) => [h('dt', {}, t(key)), h('dd', { id }, value)];
  ui.facts.replaceChildren(
    ...fact('pr.kind', kindName(test.kind), 'fact-kind'),
    ...fact('pr.created', localDateTime(test.created_s), 'fact-created'),
    ...fact('pr.speaker', test.speaker, 'fact-speaker'),
    ...fact('pr.speed', `${test.speed}×`, 'fact-speed'),
    ...fact('pr.repetitions', String(test.repetitions), 'fact-repetitions'),
    ...fact('pr.conditionsFact', conditions.map(conditionName).join(', '), 'fact-conditions'),
    ...fact('pr.answered', t('pr.answeredOf', { answered, expected }), 'fact-answered'));
  ui.estimated.hidden = !estimated;
  ui.estimated.textContent = estimated ? t('pr.estimated', { speaker: test.speaker }) : '';
  if (!isDiscrimination()) {
    const by = (kind) => itemsOf(state.results).filter((x) => (x.reference?.kind || 'audio') === kind).map((x) => shownText(x.text, x.hanzi));
    const list = (texts) => (texts.length ? texts.join(', ') : t('pr.referencesNone'));
    ui.references.hidden = false;
    ui.references.textContent = t('pr.references', { recording: list(by('recording')), audio: list(by('audio')) });
  } else {
    ui.references.hidden = true;
  }
  // The server names the files (Content-Disposition); `download` only keeps the browser from opening them.
  const base = `/api/v1/perception-tests/${test.id}`;
  ui.csvResults.href = `${base}/results.csv`;
  ui.csvAnswers.href = `${base}/answers.csv`;
}

function renderRaters() {
  const raters = state.results.test.raters || [];
  ui.ratersBody.replaceChildren(...raters.map((r) => h('tr', { dataset: { raterId: String(r.id) } },
    h('td', { className: 'account-name' }, r.name),
    h('td', {}, h('progress', { max: Math.max(r.total, 1), value: r.answered, 'aria-hidden': 'true' }), ' ',
      t('pw.progress', { answered: r.answered, total: r.total })))));
}

// ---- the paper's table ----

// One score has no spread: the server sends sd null, shown as a dash (never as 0).
function sdText(sd) {
  return sd === null || sd === undefined ? t('staff.none') : scoreText(sd);
}

// The figure of one cell as the table shows it: nodes, and data-* attributes a reader (or a test) can take.
function cellContent(cell) {
  if (cellEmpty(cell)) return { nodes: [h('span', { className: 'account-empty' }, t('pw.noAnswers'))], data: { empty: 'true' } };
  if (isDiscrimination()) {
    return {
      nodes: [h('strong', { className: 'pt-figure' }, ratePercent(cell.rate)),
        h('span', { className: 'pt-sub' }, intervalText(cell)),
        h('span', { className: 'pt-sub' }, t('pw.correctOf', { correct: cell.correct, trials: cell.trials }))],
      data: { rate: String(cell.rate), correct: String(cell.correct), trials: String(cell.trials),
              low: String(cell.low), high: String(cell.high) },
    };
  }
  return {
    nodes: [h('strong', { className: 'pt-figure' }, scoreText(cell.mean)),
      h('span', { className: 'pt-sub' }, t('pw.sd', { sd: sdText(cell.sd) })),
      h('span', { className: 'pt-sub' }, t('pw.count', { n: cell.count }))],
    data: { mean: String(cell.mean), sd: cell.sd === null ? '' : String(cell.sd), count: String(cell.count),
            histogram: (cell.histogram || []).join(',') },
  };
}

function renderPaperTable() {
  const discrimination = isDiscrimination();
  const perRow = discrimination ? kPairsPerRow : kTextsPerRow;
  const items = itemsOf(state.results);
  ui.paperTitle.textContent = t(discrimination ? 'pr.table2' : 'pr.table3');
  ui.paperNote.textContent = t(discrimination ? 'pr.table2Note' : 'pr.table3Note');
  const [itemHead, figureHead] = discrimination ? ['pr.colPair', 'pr.colRate'] : ['pr.colText', 'pr.colMean'];
  const columns = Math.min(perRow, Math.max(items.length, 1));
  const head = h('tr', {}, Array.from({ length: columns }, () => [
    h('th', { scope: 'col' }, t(itemHead)), h('th', { scope: 'col', className: 'pt-figure-col' }, t(figureHead))]).flat());
  const rows = [];
  for (let i = 0; i < items.length; i += perRow) {
    const cells = items.slice(i, i + perRow).flatMap((item) => {
      const { nodes, data } = cellContent(item.overall);
      const name = h('th', { scope: 'row', className: 'pt-item', lang: itemLang(item) }, itemName(item));
      if (!discrimination) name.append(h('span', { className: 'pt-sub pt-reference', dataset: { reference: item.reference?.kind || 'audio' } },
                                          referenceName(item.reference)));
      return [name, h('td', { className: 'pt-cell', dataset: { item: String(item.item), ...data } }, nodes)];
    });
    rows.push(h('tr', {}, cells));
  }
  ui.paperTable.replaceChildren(h('thead', {}, head), h('tbody', {}, rows));
  renderOverall();
}

function renderOverall() {
  const cell = state.results.overall;
  ui.overall.dataset.empty = String(cellEmpty(cell));
  if (cellEmpty(cell)) {
    ui.overall.textContent = t('pw.noAnswers');
    return;
  }
  if (isDiscrimination()) {
    Object.assign(ui.overall.dataset, { rate: String(cell.rate), correct: String(cell.correct), trials: String(cell.trials),
                                        low: String(cell.low), high: String(cell.high) });
    ui.overall.textContent = t('pr.overall2', {
      rate: ratePercent(cell.rate), interval: intervalText(cell), counts: t('pw.correctOf', { correct: cell.correct, trials: cell.trials }),
      ms: Math.round(cell.mean_response_ms ?? 0),
    });
    return;
  }
  Object.assign(ui.overall.dataset, { mean: String(cell.mean), sd: cell.sd === null ? '' : String(cell.sd), count: String(cell.count) });
  ui.overall.textContent = t('pr.overall3', { mean: scoreText(cell.mean), sd: sdText(cell.sd), n: cell.count });
}

// ---- charts ----

// A cell as a bar: the rate with its interval, or the mean with ± sd kept inside the scale; null when empty.
function barOf(cell) {
  if (cellEmpty(cell)) return null;
  if (isDiscrimination()) return { value: cell.rate, low: cell.low, high: cell.high };
  if (cell.sd === null || cell.sd === undefined) return { value: cell.mean };
  return { value: cell.mean, low: Math.max(1, cell.mean - cell.sd), high: Math.min(5, cell.mean + cell.sd) };
}

function yAxis() {
  return isDiscrimination()
    ? { max: 1, ticks: [0, 0.25, 0.5, 0.75, 1], format: (v) => ratePercent(v) }
    : { max: 5, ticks: [0, 1, 2, 3, 4, 5], format: (v) => (Number.isInteger(v) ? String(v) : scoreText(v)) };
}

function renderChart() {
  const key = isDiscrimination() ? 'pr.chart2' : 'pr.chart3';
  ui.chartTitle.textContent = t(key);
  const items = itemsOf(state.results);
  ui.chartPlot.replaceChildren(barChart({
    groups: [...items.map((item) => ({ label: itemLabel(item), bars: [barOf(item.overall)] })),
             { label: [t('pr.allItems')], bars: [barOf(state.results.overall)] }],
    series: [{ name: t('pr.overallSeries') }],
    y: yAxis(),
    label: t(key),
  }));
}

// ---- conditions ----

function renderConditions() {
  const conditions = state.results.conditions || [];
  if (conditions.length < 2) {
    ui.conditionsNote.textContent = t('pr.oneCondition', { condition: conditions.map(conditionName).join('') });
    ui.conditionTable.replaceChildren();
    ui.conditionChart.hidden = true;
    return;
  }
  ui.conditionsNote.textContent = t('pr.conditionsNote');
  ui.conditionChart.hidden = false;
  const items = itemsOf(state.results);
  const head = h('tr', {}, h('th', { scope: 'col' }, t('pr.colItem')),
    conditions.map((c, k) => h('th', { scope: 'col', dataset: { condition: String(k), view: c.view, model: c.model } },
      viewName(c.view), h('br'), modelName(c.model))));
  const row = (dataset, name, cells) => h('tr', { dataset }, name, conditions.map((c, k) => {
    const { nodes, data } = cellContent(cells?.[k]);
    return h('td', { className: 'pt-cell', dataset: { condition: String(k), ...data } }, nodes);
  }));
  const rows = items.map((item) => row({ item: String(item.item) },
    h('th', { scope: 'row', lang: itemLang(item) }, itemName(item)), item.by_condition));
  // Every item together, condition by condition: front vs side, paper vs cm at a glance.
  rows.push(row({ item: 'all' }, h('th', { scope: 'row' }, t('pr.allItems')), state.results.by_condition));
  ui.conditionTable.replaceChildren(h('thead', {}, head), h('tbody', {}, rows));
  const key = isDiscrimination() ? 'pr.chartByCondition2' : 'pr.chartByCondition3';
  ui.conditionChartTitle.textContent = t(key);
  const series = conditions.map((c) => ({ name: conditionName(c) }));
  ui.conditionPlot.replaceChildren(
    barChart({
      groups: [...items.map((item) => ({ label: itemLabel(item), bars: conditions.map((c, k) => barOf(item.by_condition?.[k])) })),
               { label: [t('pr.allItems')], bars: conditions.map((c, k) => barOf(state.results.by_condition?.[k])) }],
      series, y: yAxis(), label: t(key),
    }),
    legend(series, h));
}

// ---- page ----

function render() {
  if (!state.results) return;
  renderSummary();
  renderRaters();
  const { empty } = state.results;
  ui.empty.hidden = !empty;
  ui.empty.textContent = empty ? t('pr.empty') : '';
  ui.paper.hidden = empty;
  ui.byCondition.hidden = empty;
  if (empty) return;
  renderPaperTable();
  renderChart();
  renderConditions();
}

async function init() {
  const session = await startStaffPage(ui, { roles: kStaffRoles, current: '/perception.html' });
  if (!session) return;
  state.session = session;
  onLangChange(render);
  ui.status.hidden = true;
  if (!session.allowed) {
    ui.forbidden.hidden = false;
    document.body.dataset.ready = 'true';
    return;
  }
  const id = new URLSearchParams(location.search).get('id');
  if (!/^\d+$/.test(id || '')) {
    showMessage(ui.message, () => t('pr.noId'));
    document.body.dataset.ready = 'true';
    return;
  }
  try {
    state.results = await apiRequest(`/api/v1/perception-tests/${id}/results`);
  } catch (e) {
    if (e instanceof ApiError && e.status === 404) showMessage(ui.message, () => errorText(e, 'pr.notFound', { id }));
    else showMessage(ui.message, () => errorText(e));
    document.body.dataset.ready = 'true';
    return;
  }
  ui.content.hidden = false;
  render();
  document.body.dataset.ready = 'true';
}

init();
