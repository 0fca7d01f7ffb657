// The words and numbers the three perception-test pages share (perception.html, perception-results.html,
// rate.html; docs/perception.md): the kinds of test, the views and models of a condition, the paper's 1–5 scale
// (较差 一般 良好 较好 很好), and how a rate, its interval and a mean are written.

import { t, registerStrings } from './ui/i18n.js';
import { markedText } from './ui/analysis.js';

registerStrings({
  en: {
    'pw.kind.discrimination': 'discrimination (Table 2)',
    'pw.kind.rating': 'rating (Table 3)',
    'pw.view.front': 'front',
    'pw.view.side': 'side',
    'pw.view.both': 'front and side',
    'pw.model.paper': 'paper (eq. 4 as printed)',
    'pw.model.cm': 'cm (Cohen–Massaro)',
    'pw.model.fitted': 'fitted',
    'pw.modelShort.paper': 'paper',
    'pw.modelShort.cm': 'cm',
    'pw.modelShort.fitted': 'fitted',
    'pw.condition': '{view} · {model}',
    'pw.score.1': 'poor',
    'pw.score.2': 'fair',
    'pw.score.3': 'good',
    'pw.score.4': 'quite good',
    'pw.score.5': 'very good',
    'pw.reference.recording': 'recorded movement',
    'pw.reference.audio': 'audio only',
    'pw.pair': '{a} vs. {b}',
    'pw.progress': '{answered} / {total}',
    'pw.interval': '95 % CI {low}–{high}',
    'pw.correctOf': '{correct} of {trials}',
    'pw.sd': 'sd {sd}',
    'pw.count': 'n = {n}',
    'pw.noAnswers': 'no answers yet',
  },
  zh: {
    'pw.kind.discrimination': '辨别（表 2）',
    'pw.kind.rating': '评分（表 3）',
    'pw.view.front': '正面',
    'pw.view.side': '侧面',
    'pw.view.both': '正面和侧面',
    'pw.model.paper': 'paper（论文式 4 原式）',
    'pw.model.cm': 'cm（Cohen–Massaro）',
    'pw.model.fitted': 'fitted（拟合）',
    'pw.modelShort.paper': 'paper',
    'pw.modelShort.cm': 'cm',
    'pw.modelShort.fitted': 'fitted',
    'pw.condition': '{view} · {model}',
    'pw.score.1': '较差',
    'pw.score.2': '一般',
    'pw.score.3': '良好',
    'pw.score.4': '较好',
    'pw.score.5': '很好',
    'pw.reference.recording': '真人录制的动作',
    'pw.reference.audio': '仅音频',
    'pw.pair': '{a} vs. {b}',
    'pw.progress': '{answered} / {total}',
    'pw.interval': '95 % 置信区间 {low}–{high}',
    'pw.correctOf': '{trials} 次中 {correct} 次',
    'pw.sd': '标准差 {sd}',
    'pw.count': 'n = {n}',
    'pw.noAnswers': '尚无回答',
  },
});

// The server's choices and limits (docs/perception.md); the forms offer these, the server decides.
export const kKinds = ['discrimination', 'rating'];
export const kViews = ['front', 'side', 'both'];
export const kModels = ['paper', 'cm', 'fitted'];
export const kScores = [1, 2, 3, 4, 5];
export const kMaxItems = 50;
export const kMaxRaters = 100;
export const kMaxTrialsPerRater = 2000;
export const kSpeedRange = [0.05, 4];
export const kRepetitionRange = [1, 10];

export const kindName = (kind) => t(`pw.kind.${kind}`);
export const viewName = (view) => t(`pw.view.${view}`);
export const modelName = (model) => t(`pw.model.${model}`);
export const scoreName = (score) => t(`pw.score.${score}`);
export const referenceName = (reference) => t(`pw.reference.${reference?.kind || 'audio'}`);

export function conditionName({ view, model }) {
  return t('pw.condition', { view: viewName(view), model: t(`pw.modelShort.${model}`) });
}

// A stored (tone-numbered) text as a reader expects it: "zhi1" → "zhī".
export function shownText(text) {
  return markedText(text);
}

export function pairName(a, b) {
  return t('pw.pair', { a: shownText(a), b: shownText(b) });
}

// 0.85 → "85 %": Table 2 prints whole percents.
export function ratePercent(rate) {
  return `${Math.round(rate * 100)} %`;
}

// The Wilson interval as whole percents, "64–95 %".
export function intervalText(cell) {
  return t('pw.interval', { low: Math.round(cell.low * 100), high: `${Math.round(cell.high * 100)} %` });
}

// A mean score with two decimals (Table 3 prints whole numbers; two decimals tell close texts apart).
export function scoreText(value) {
  return value.toFixed(2);
}
