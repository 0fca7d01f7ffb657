// The rater's page (rate.html): the perception tests the signed-in user rates (GET /api/v1/me/perception-tests)
// with their progress, and rate.html?test=N, taking one (docs/perception.md). Each trial is the first unanswered
// one of the rater's own sequence (GET …/next), so a reload, or another day, goes on where the rater stopped.
//
// A discrimination trial tells the rater the two texts, then plays the two animations one after the other in
// the trial's order, in its view and at its speed, without sound (the sound would give the answer away), and
// asks which came first. A rating trial plays the reference, then the synthesized movement of the text with its
// sound, and asks for a score on the paper's scale 1–5 (较差 一般 良好 较好 很好). The reference is the speaker's
// recorded movement on the same head (POST /api/v1/clips {recording, speaker}) when the test found a recording
// of the text, else the text's audio alone, the head hidden meanwhile; the page says which. Both clips are made
// (and their audio fetched) before the first plays, so that nothing waits on synthesis between the two. The
// response time runs from the end of the last animation to the press of an answer.
//
// The first trial starts on a press of Start: browsers let a page play sound only after the user acted on it.
// For tests: body[data-phase] is loading, first, gap, second, answer, sending, done (or intro, list, error), and
// window.fayin.rate holds {testId, phase, trial}.

import './ui/header.js';
import './ui/markup.js';
import { Player } from './player.js';
import { registerStrings, t, onLangChange } from './ui/i18n.js';
import { ApiError, apiRequest } from './ui/session.js';
import { clearMessage, errorText, h, kStaffRoles, renderStaffNav, showEmptyRow, showMessage, startStaffPage } from './ui/staff.js';
import { kindName, kScores, scoreName, shownText } from './perception-words.js';
import * as strings from './strings/rate.js';

registerStrings(strings);

const kRaterRoles = ['admin', 'teacher', 'rater'];
const kMaxResponseMs = 3_600_000;
const kGapMs = 700;         // between the two animations of a trial: two, not one run together (as drills.js)
const kEndSlackMs = 4000;   // stop waiting for 'ended' after the clip's duration + this (a lost connection)
const kMinAudioRate = 0.0625;  // the slowest playbackRate Chromium accepts (as audio_sync.js)

const $ = (id) => document.getElementById(id);
const ui = {
  status: $('page-status'), message: $('page-message'), forbidden: $('forbidden'),
  sessionBar: $('session-bar'), nav: $('staff-nav'),
  list: $('list'), listBody: document.querySelector('#list-table tbody'), listMessage: $('list-message'),
  take: $('take'), takeName: $('take-name'), progress: $('take-progress'), count: $('take-count'),
  intro: $('intro'), introText: $('intro-text'), start: $('start'),
  trial: $('trial'), told: $('told'), phase: $('phase'), views: $('views'), audioOnly: $('audio-only'), audioOnlyText: $('audio-only-text'), replay: $('replay'),
  answersLabel: $('answers-label'), answerButtons: $('answer-buttons'), trialMessage: $('trial-message'),
  done: $('done'), doneText: $('done-text'),
};

const state = {
  session: null,
  tests: [],
  testId: null,
  test: null,          // {id, name, kind, answered, total} from the list
  next: null,          // the last GET …/next answer
  player: null,
  playerReady: null,
  referenceAudio: null,  // the <audio> of an audio-only reference
  endedAt: 0,          // performance.now() at the end of the trial's last animation
  labels: {},          // phase → () => words, so the words follow the language
};

window.fayin ??= { players: [] };
window.fayin.rate = { testId: null, phase: 'loading', trial: null };

function setPhase(phase, words = null) {
  document.body.dataset.phase = phase;
  window.fayin.rate.phase = phase;
  state.labels.phase = words;
  ui.phase.textContent = words ? words() : '';
}

// ---- the list ----

async function showList() {
  ui.list.hidden = false;
  setPhase('list');
  try {
    state.tests = (await apiRequest('/api/v1/me/perception-tests')).tests;
    clearMessage(ui.listMessage);
  } catch (e) {
    showMessage(ui.listMessage, () => errorText(e));
  }
  renderList();
}

function renderList() {
  if (!state.tests.length) {
    showEmptyRow(ui.listBody, t('rate.none'));
    return;
  }
  ui.listBody.replaceChildren(...state.tests.map((test) => {
    const finished = test.answered >= test.total;
    const action = finished ? h('span', { className: 'rec-done' }, t('rate.done'))
      : h('a', { href: `/rate.html?test=${test.id}`, className: 'account-button account-primary',
                 'aria-label': t(test.answered ? 'rate.goOnOf' : 'rate.startOf', { name: test.name }) },
          t(test.answered ? 'rate.goOn' : 'rate.start'));
    return h('tr', { dataset: { testId: String(test.id), answered: String(test.answered), total: String(test.total) } },
      h('td', { className: 'account-name' }, test.name),
      h('td', {}, kindName(test.kind)),
      h('td', { className: 'pt-progress-cell' },
        h('progress', { max: Math.max(test.total, 1), value: test.answered, 'aria-hidden': 'true' }), ' ',
        t('pw.progress', { answered: test.answered, total: test.total })),
      h('td', {}, action));
  }));
}

// ---- taking a test ----

function renderProgress() {
  const { answered, total } = state.next;
  ui.progress.max = Math.max(total, 1);
  ui.progress.value = answered;
  ui.count.textContent = t('rate.count', { answered, total });
}

function renderTake() {
  if (!state.test) return;
  ui.takeName.textContent = state.test.name;
  document.title = `fayin · ${state.test.name}`;
  if (state.next) renderProgress();
  ui.introText.textContent = t(state.test.kind === 'discrimination' ? 'rate.introDiscrimination' : 'rate.introRating');
  ui.start.textContent = state.next?.answered ? t('rate.goOnButton', { n: state.next.answered + 1 }) : t('rate.startButton');
  if (state.labels.phase) ui.phase.textContent = state.labels.phase();
  if (state.labels.told) ui.told.textContent = state.labels.told();
  if (state.labels.ask) ui.answersLabel.textContent = state.labels.ask();
  if (state.labels.audio) ui.audioOnlyText.textContent = state.labels.audio();
  if (state.labels.answers) state.labels.answers();
  if (state.next?.done) ui.doneText.textContent = t('rate.doneText', { total: state.next.total, name: state.test.name });
}

async function openTest(id) {
  state.testId = id;
  window.fayin.rate.testId = id;
  ui.take.hidden = false;
  try {
    const [{ tests }, next] = await Promise.all([apiRequest('/api/v1/me/perception-tests'), apiRequest(`/api/v1/perception-tests/${id}/next`)]);
    state.tests = tests;
    state.test = tests.find((x) => x.id === id) || { id, name: `#${id}`, kind: next.trial?.kind || 'discrimination' };
    state.next = next;
  } catch (e) {
    setPhase('error');
    if (e instanceof ApiError && e.status === 404) showMessage(ui.message, () => errorText(e, 'rate.notRater', { id }));
    else showMessage(ui.message, () => errorText(e));
    ui.take.hidden = true;
    return;
  }
  renderTake();
  if (state.next.done) return showDone();
  ui.intro.hidden = false;
  setPhase('intro');
  ui.start.focus();
}

function showDone() {
  ui.intro.hidden = true;
  ui.trial.hidden = true;
  ui.done.hidden = false;
  window.fayin.rate.trial = null;
  renderTake();
  setPhase('done');
  $('done-back').focus();
}

async function ensurePlayer(speaker) {
  state.playerReady ??= Player.create(ui.views, { speaker, views: ['mid', 'front', 'side'] })
    .then((player) => { state.player = player; return player; })
    .catch((error) => {
      state.playerReady = null;
      throw Object.assign(new Error(error.message), { headFailed: true });
    });
  return state.playerReady;
}

// Shows the canvases of a view: the cutaway (mid), front, side, or front and side side by side (both).
function showView(view) {
  const shown = view === 'both' ? ['front', 'side'] : [view];
  for (const canvas of ui.views.querySelectorAll('canvas')) canvas.hidden = !shown.includes(canvas.dataset.view);
  ui.views.dataset.count = String(shown.length);
}

// What a trial plays, in order: [{body (of POST /api/v1/clips), text (null for a recording), phase, words,
// audioOnly (the reference heard, not seen)}].
function plan(trial) {
  const common = { speaker: trial.speaker, fps: state.player.fps };
  const synthesized = (text) => ({ body: { text, ...common, model: trial.model }, text });
  if (trial.kind === 'discrimination') {
    return [{ ...synthesized(trial.play[0]), phase: 'first', words: () => t('rate.phaseFirst') },
            { ...synthesized(trial.play[1]), phase: 'second', words: () => t('rate.phaseSecond') }];
  }
  const reference = trial.reference?.kind === 'recording'
    ? { body: { recording: trial.reference.recording, ...common }, text: null, phase: 'first', words: () => t('rate.phaseRefRecording') }
    : { ...synthesized(trial.text), phase: 'first', audioOnly: true, words: () => t('rate.phaseRefAudio') };
  return [reference, { ...synthesized(trial.text), phase: 'second', words: () => t('rate.phaseSynth') }];
}

// Makes both clips and fetches their audio before anything plays; resolves with the clips in plan order.
async function prepare(steps) {
  const clips = await Promise.all(steps.map((s) => apiRequest('/api/v1/clips', { method: 'POST', body: s.body })));
  await Promise.all(clips.map(async (clip) => {
    if (!clip.links?.audio) return;
    const response = await fetch(clip.links.audio);
    await response.arrayBuffer();  // into the browser's cache (the audio is immutable); the player fetches it again
  }));
  return clips;
}

function wait(ms) {
  return new Promise((resolve) => setTimeout(resolve, ms));
}

// Plays the player's clip from its start and resolves at its end: with 'ended', or 'timeout' when the end did
// not come within the clip's duration + slack.
function playToEnd(player, clip, speed) {
  return new Promise((resolve) => {
    const limit = clip.duration_ms / speed + kEndSlackMs;
    const finish = (how) => {
      player.removeEventListener('ended', onEnded);
      clearTimeout(timer);
      if (how === 'timeout') player.pause(); // it must not play on under the next step
      resolve(how);
    };
    const onEnded = () => finish('ended');
    const timer = setTimeout(() => finish('timeout'), limit);
    player.addEventListener('ended', onEnded);
    player.play({ speed, loop: false, frame: 0 });
  });
}

// The audio of an audio-only reference, alone (the head is hidden meanwhile); resolves as playToEnd does.
function playAudioAlone(clip, speed) {
  const audio = state.referenceAudio ??= Object.assign(new Audio(), { preload: 'auto', preservesPitch: true });
  // Chromium refuses rates below 1/16 (the player's audio stays silent there); the reference is then heard at 1/16.
  const rate = Math.max(speed, kMinAudioRate);
  audio.src = clip.links.audio;
  audio.playbackRate = rate;
  return new Promise((resolve, reject) => {
    const limit = clip.duration_ms / rate + kEndSlackMs;
    const settle = () => {
      audio.removeEventListener('ended', onEnded);
      clearTimeout(timer);
    };
    const finish = (how) => {
      settle();
      if (how === 'timeout') audio.pause(); // a stalled reference must not sound under the next step
      resolve(how);
    };
    const onEnded = () => finish('ended');
    const timer = setTimeout(() => finish('timeout'), limit);
    audio.addEventListener('ended', onEnded);
    audio.play().catch((error) => {
      // Not heard: the trial must fail (Try again), not go on to a score.
      settle();
      reject(error);
    });
  });
}

async function runTrial() {
  const trial = state.next.trial;
  window.fayin.rate.trial = trial;
  ui.intro.hidden = true;
  ui.trial.hidden = false;
  clearMessage(ui.trialMessage);
  ui.replay.hidden = true;
  renderAnswers(trial, false);
  renderProgress();
  state.labels.told = trial.kind === 'discrimination'
    ? () => t('rate.told', { a: shownText(trial.texts[0], trial.texts_hanzi?.[0]), b: shownText(trial.texts[1], trial.texts_hanzi?.[1]) })
    : () => t('rate.toldText', { text: shownText(trial.text, trial.hanzi) });
  ui.told.textContent = state.labels.told();
  setPhase('loading', () => t('rate.phaseLoading'));
  let player;
  let steps;
  let clips;
  try {
    player = await ensurePlayer(trial.speaker);
    showView(trial.view);
    steps = plan(trial);
    clips = await prepare(steps);
  } catch (error) {
    return trialFailed(error);
  }
  // What each step showed, for whoever checks the page (a test): {phase, shown, text, view, muted, end, frames}.
  const log = [];
  window.fayin.rate.steps = log;
  try {
    for (const [i, step] of steps.entries()) {
      if (i > 0) {
        setPhase('gap', () => t('rate.phaseGap'));
        await wait(kGapMs);
      }
      setPhase(step.phase, step.words);
      if (step.audioOnly) {
        ui.views.style.visibility = 'hidden';
        state.labels.audio = () => t('rate.audioOnly');
        ui.audioOnlyText.textContent = state.labels.audio();
        ui.audioOnly.hidden = false;
        try {
          const end = await playAudioAlone(clips[i], trial.speed);
          log.push({ phase: step.phase, shown: 'audio', text: step.text, view: null, muted: false, end, frames: 0 });
        } finally {
          ui.views.style.visibility = '';
          ui.audioOnly.hidden = true;
        }
        continue;
      }
      // The pair's sound would tell which text plays; a rating plays the synthesized movement with its speech.
      // A recording has no audio: the player stays silent for it rather than sound what it held before.
      player.muted = trial.kind === 'discrimination' || step.text === null;
      await player.load(step.text ?? undefined, step.text === null ? { recording: step.body.recording } : { model: trial.model });
      const end = await playToEnd(player, clips[i], trial.speed);
      log.push({ phase: step.phase, shown: step.text === null ? 'recording' : 'animation', text: step.text ?? step.body.recording,
                 view: trial.view, muted: player.muted, end, frames: player.frameIndex + 1 });
    }
  } catch (error) {
    return trialFailed(error);
  }
  // The response time counts from the end of the last playing, a replay's included.
  state.endedAt = performance.now();
  ui.replay.hidden = false;
  renderAnswers(trial, true);
  setPhase('answer', () => t(trial.kind === 'discrimination' ? 'rate.playedPair' : 'rate.playedRating'));
  ui.answerButtons.querySelector('button')?.focus();
}

function trialFailed(error) {
  setPhase('error');
  const key = error.headFailed ? 'rate.headFailed' : 'rate.clipFailed';
  showMessage(ui.trialMessage, () => [t(key), ' ', h('span', { lang: 'en' }, error.detail || error.message), ' ',
    h('button', { type: 'button', id: 'retry', on: { click: () => runTrial() } }, t('rate.retry'))]);
}

// The answer buttons: the pair's two texts in the order the rater was told them, or the five scores.
function renderAnswers(trial, enabled) {
  const build = (on) => {
    ui.answersLabel.textContent = state.labels.ask();
    const buttons = trial.kind === 'discrimination'
      ? trial.texts.map((text, i) => h('button', {
        type: 'button', className: 'pt-answer', lang: trial.texts_hanzi?.[i] ? 'zh' : 'zh-Latn-pinyin', disabled: !on,
        dataset: { first: text, key: String(i + 1) }, on: { click: () => answer(trial, { first: text }) },
      }, t('rate.cameFirst', { text: shownText(text, trial.texts_hanzi?.[i]) })))
      : kScores.map((score) => h('button', {
        type: 'button', className: 'pt-answer pt-score', disabled: !on, dataset: { score: String(score), key: String(score) },
        on: { click: () => answer(trial, { score }) },
      }, t('rate.score', { n: score, word: scoreName(score) })));
    ui.answerButtons.replaceChildren(...buttons);
  };
  state.labels.ask = () => t(trial.kind === 'discrimination' ? 'rate.askFirst' : 'rate.askScore');
  // After a language switch: the same buttons, as enabled as they were, the focus where it was.
  state.labels.answers = () => {
    const focused = document.activeElement?.dataset?.key;
    build(!ui.answerButtons.querySelector('button:disabled'));
    if (focused) ui.answerButtons.querySelector(`[data-key="${focused}"]`)?.focus();
  };
  build(enabled);
}

async function answer(trial, choice) {
  if (document.body.dataset.phase !== 'answer') return;
  // The server takes 0-3,600,000 ms: a rater who left the page open longer answers with the longest time.
  const response_ms = Math.min(kMaxResponseMs, Math.round(performance.now() - state.endedAt));
  for (const b of ui.answerButtons.querySelectorAll('button')) b.disabled = true;
  setPhase('sending', () => t('rate.sending'));
  try {
    const saved = await apiRequest(`/api/v1/perception-tests/${state.testId}/answers`, {
      method: 'POST', body: { trial: trial.index, ...choice, response_ms, view: trial.view },
    });
    state.next = { ...state.next, answered: saved.answered, total: saved.total };
    renderProgress();
  } catch (e) {
    // Answered already (another tab of the same rater): the next trial is what matters. Anything else is said.
    if (!(e instanceof ApiError && e.status === 409)) {
      showMessage(ui.trialMessage, () => errorText(e));
      for (const b of ui.answerButtons.querySelectorAll('button')) b.disabled = false;
      setPhase('answer', () => t(trial.kind === 'discrimination' ? 'rate.playedPair' : 'rate.playedRating'));
      return;
    }
  }
  try {
    state.next = await apiRequest(`/api/v1/perception-tests/${state.testId}/next`);
  } catch (e) {
    setPhase('error');
    showMessage(ui.trialMessage, () => errorText(e));
    return;
  }
  renderProgress();
  if (state.next.done) return showDone();
  runTrial();
}

// Digits answer as the buttons do: 1 / 2 for the texts of a pair, 1–5 for a score.
function onKey(e) {
  if (document.body.dataset.phase !== 'answer' || e.ctrlKey || e.metaKey || e.altKey) return;
  const button = ui.answerButtons.querySelector(`button[data-key="${e.key}"]`);
  if (!button || button.disabled) return;
  e.preventDefault();
  button.click();
}

// ---- page ----

function renderNav(session) {
  if (kStaffRoles.includes(session.user.role)) return renderStaffNav(ui.nav, session, '/rate.html');
  ui.nav.replaceChildren(...[['/rate.html', 'staff.rate'], ['/', 'staff.player']].map(([href, key]) =>
    h('a', { href, 'aria-current': href === '/rate.html' ? 'page' : null, dataset: { i18n: key } }, t(key))));
}

async function init() {
  const session = await startStaffPage(ui, { roles: kRaterRoles });
  if (!session) return;
  state.session = session;
  renderNav(session);
  onLangChange(() => {
    renderList();
    renderTake();
  });
  ui.status.hidden = true;
  if (!session.allowed) {
    ui.forbidden.hidden = false;
    document.body.dataset.ready = 'true';
    return;
  }
  // A replay plays the trial's stimuli again, as the first time; the answer buttons wait until it has ended.
  ui.replay.addEventListener('click', () => {
    if (document.body.dataset.phase === 'answer') runTrial();
  });
  ui.start.addEventListener('click', () => {
    ui.start.disabled = true;
    runTrial().finally(() => { ui.start.disabled = false; });
  });
  document.addEventListener('keydown', onKey);
  const id = new URLSearchParams(location.search).get('test');
  if (id === null) await showList();
  else if (/^\d+$/.test(id)) await openTest(Number(id));
  else showMessage(ui.message, () => t('rate.noTest'));
  document.body.dataset.ready = 'true';
}

init();
