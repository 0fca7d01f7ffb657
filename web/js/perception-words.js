// The words and numbers the three perception-test pages share (perception.html, perception-results.html,
// rate.html; docs/perception.md): the kinds of test, the views and models of a condition, the paper's 1–5 scale
// (较差 一般 良好 较好 很好), and how a rate, its interval and a mean are written. The words themselves are in
// strings/perception-words.js.

import { t, registerStrings } from './ui/i18n.js';
import { readableText } from './ui/analysis.js';
import * as strings from './strings/perception-words.js';

registerStrings(strings);

// The server's choices and limits (docs/perception.md); the forms offer these, the server decides.
export const kKinds = ['discrimination', 'rating'];
export const kViews = ['mid', 'front', 'side', 'both']; // mid: the midsagittal cutaway, the tongue seen
export const kMaxViews = 3;
export const kModels = ['paper', 'cm', 'fitted'];
// The models a new test may use: the server refuses 'fitted' (422), whose clips it cannot make (its dominance is
// learned offline); results of older tests may still name it.
export const kOfferedModels = ['paper', 'cm'];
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

// A stored (tone-numbered) text as a reader expects it: "zhi1" → "zhī"; with the Hanzi it was typed in, when it was
// (the items' a_hanzi, b_hanzi, hanzi; docs/perception.md): "zhi1 dao4", "知道" → "知道 zhī dào".
export function shownText(text, hanzi = '') {
  return readableText(text, hanzi);
}

export function pairName(a, b, aHanzi = '', bHanzi = '') {
  return t('pw.pair', { a: shownText(a, aHanzi), b: shownText(b, bHanzi) });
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
