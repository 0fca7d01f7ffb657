// Child mode: a hearing-impaired child (or a teacher beside them) watches one drill item at a time on the
// talking head, slowed down, front and side by side. Nothing to type: pick a drill, then Repeat and Next.
// A pair item plays both texts one after the other, the one playing highlighted, so the child sees the
// difference between zī and zhī on the same face; the part that tells the two apart (articulator.js: the tongue
// tip for zī / zhī, the velum for nǐ / lǐ) is drawn orange while the item shows, as in pair mode, so the eye goes
// there without being told (the phonemes from POST /api/v1/texts).
//
// Who is at the device decides the first screen: nobody signed in → the child code an adult types once
// (POST /api/v1/session/child; the device then stays signed in for days); a child → the drills its teacher
// assigned (GET /api/v1/me/assignments, not completed first), each played item by item × its repetitions, every
// item that played to its end logged (POST /api/v1/me/assignments/{id}/plays {event: "play", item}) and the end
// of the drill too ({event: "complete"}); a teacher or anyone else signed in → free practice from the library.
//
// Record and compare (an assigned drill only): after watching, the child taps Say it and says the item; the
// recording (16 kHz 16-bit WAV, ui/recorder.js) is stored as an attempt (POST /api/v1/me/assignments/{id}/attempts
// ?item=N&which=0|1) and the child hears the model, at 1×, then itself (GET /api/v1/me/attempts/{id}/audio); Listen
// plays both again; the bin takes the last one back (DELETE /api/v1/me/attempts/{id}). Of a pair, Say it records the
// marked card (the first, or the one tapped last). The teacher hears every attempt on the child's page.

import { distinguishingArticulator } from './articulator.js';
import { Player } from './player.js';
import { EpgGrid } from './ui/epg_grid.js';
import { fetchLibrary, pairLabel, groupName } from './ui/library.js';
import { registerStrings, t, getLang, setLang, applyI18n, onLangChange } from './ui/i18n.js';
import { toneMarked } from './ui/decomposition.js';
import { typedHanzi } from './ui/typed_hanzi.js';
import { ApiError, apiRequest, currentSession, readText } from './ui/session.js';
import { Recorder, kMaxRecordMs, kMinRecordMs } from './ui/recorder.js';
import * as strings from './strings/child.js';

registerStrings(strings);

// The library's common words in Hanzi by their tone-marked pinyin ("lǎo shī" → 老师), once fetched: an assignment's
// word items are shown in characters as the library's are.
const wordHanzi = new Map();

function hanziOf(text) {
  return kHanzi[text] ?? wordHanzi.get(text);
}

async function ensureWords() {
  if (wordHanzi.size) return;
  try {
    state.library ??= await fetchLibrary();
  } catch {
    return;  // pinyin alone, as before; the drill still plays
  }
  for (const w of state.library.words || []) wordHanzi.set(w.text, w.hanzi);
}

// Common characters a young child may know for the library's syllables, with the same tone. Syllables with no
// such character (rī, dē, lē, nē, cī, the bare finals) are shown in pinyin only rather than with a rare one.
const kHanzi = {
  'zhī': '知', 'zī': '资', 'chī': '吃', 'shī': '诗', 'sī': '丝',
  'gē': '哥', 'xī': '西', 'qī': '七', 'hē': '喝', 'a': '啊',
};

const kSpeeds = [0.25, 0.5, 1];
const kDefaultSpeed = 0.5; // slow enough to follow the tongue, not so slow that the syllable falls apart
const kSpeedKey = 'fayin.child.speed';
const kPairGapMs = 700; // a pause between the two texts of a pair so they read as two, not one word
const kEndSlackMs = 4000; // if 'ended' never arrives (a lost connection), stop waiting after duration + this
const kPairsId = 'pairs';
// The code alphabet (docs/accounts.md): no 0 O 1 I L; typing ignores case, spaces and dashes.
const kCodeAlphabet = /^[2-9A-HJKMNP-Z]{8}$/;
const kCodeLength = 8;
const kCompareGapMs = 600; // between the model and the child's own attempt

const $ = (id) => document.getElementById(id);

const state = {
  library: null,
  drill: null, // {id, items:[{kind:'single', text} | {kind:'pair', a, b, id}]}
  at: 0,
  speed: savedSpeed(),
  playerReady: null, // the promise of Player.create, made once on the first drill
  generation: 0, // bumped to cancel the playing sequence when the child presses Repeat or Next
  cancelWait: null,
  loadChain: Promise.resolve(),
  session: null, // GET /api/v1/session's answer, null when nobody is signed in
  assignments: null, // the child's, from /me/assignments
  assignment: null, // the one being played; null in free practice
  recorder: null, // ui/recorder.js's Recorder, made on the first Say it; the microphone is let go off the drill screen
  recording: null, // {timer} while the microphone records
  which: 0, // the text of a pair item the child says: 0 the first, 1 the one it is paired with (the card tapped last)
  attempt: null, // the last attempt stored for this item: {id, text}
  phonemes: new Map(), // text → its phonemes (POST /api/v1/texts), for a pair's distinguishing articulator
};

init();

async function init() {
  applyI18n();
  wireControls();
  onLangChange(renderLanguage);
  renderLanguage();
  try {
    state.session = await currentSession();
  } catch (error) {
    setStatus('boot-status', t('child.libraryFailed', { detail: error.message }));
    return;
  }
  setStatus('boot-status', '');
  const linked = codeFromLink();
  if (linked && (!state.session || state.session.user.role === 'child')) {
    // A teacher's QR code opens child.html#code=…: sign in with it as if typed (a new code replaces an old session).
    showCodeEntry();
    $('code-input').value = linked;
    return $('code-form').requestSubmit();
  }
  if (!state.session) return showCodeEntry();
  if (state.session.user.role === 'child') return loadAssignments();
  loadLibrary();
}

// The code of a link child.html#code=XXXX-XXXX (the QR code on the teacher's page), taken out of the address so that
// it stays in neither the address bar nor a bookmark; null without one. A fragment never reaches the server.
function codeFromLink() {
  const match = /^#code=([0-9A-Za-z-]{1,20})$/.exec(location.hash);
  if (!match) return null;
  history.replaceState(null, '', location.pathname + location.search);
  return match[1];
}

// ---- the child code ----

function showCodeEntry(reasonKey = null) {
  cancelPlaying();
  showScreen('code-entry');
  if (reasonKey) showCodeMessage(t(reasonKey));
  $('code-input').focus();
}

function showCodeMessage(text) {
  $('code-message').textContent = text;
  $('code-message').hidden = !text;
  $('code-input').setAttribute('aria-invalid', String(Boolean(text)));
}

async function submitCode(event) {
  event.preventDefault();
  const code = $('code-input').value.replace(/[\s-]/g, '').toUpperCase();
  if (code.length !== kCodeLength) return showCodeMessage(t('child.codeShort', { n: code.length }));
  if (!kCodeAlphabet.test(code)) return showCodeMessage(t('child.codeBad'));
  showCodeMessage('');
  const button = $('code-submit');
  button.disabled = true;
  setStatus('boot-status', t('child.codeBusy'));
  try {
    state.session = await apiRequest('/api/v1/session/child', { method: 'POST', body: { code } });
  } catch (error) {
    setStatus('boot-status', '');
    if (error instanceof ApiError && error.status === 429) {
      showCodeMessage(t('child.codeLimited', { minutes: Math.max(1, Math.ceil((error.retryAfter_s || 60) / 60)) }));
    } else if (error instanceof ApiError && error.status === 401) {
      showCodeMessage(t('child.codeWrong'));
    } else {
      showCodeMessage(error.detail || error.message);
    }
    $('code-input').select();
    $('code-input').focus();
    return;
  } finally {
    button.disabled = false;
  }
  setStatus('boot-status', '');
  $('code-input').value = '';
  if (state.session.user.role === 'child') loadAssignments();
  else loadLibrary();
}

// ---- the child's assignments ----

async function loadAssignments() {
  showScreen('mine');
  setStatus('mine-status', t('child.loadingLibrary'));
  try {
    state.assignments = (await apiRequest('/api/v1/me/assignments')).assignments;
  } catch (error) {
    if (error instanceof ApiError && error.status === 401) {
      state.session = null;
      return showCodeEntry('child.signedOut');
    }
    setStatus('mine-status', t('child.mineFailed', { detail: error.detail || error.message }));
    return;
  }
  setStatus('mine-status', state.assignments.length ? '' : t('child.mineEmpty'));
  renderAssignments();
  $('mine-list').querySelector('button')?.focus();
}

function showMine() {
  cancelPlaying();
  state.assignment = null;
  loadAssignments();
}

// Not completed first (the server's order); a completed one keeps its star and can be played again.
function renderAssignments() {
  if (!state.assignments) return;
  const cards = state.assignments.map((a, index) => {
    const button = document.createElement('button');
    button.type = 'button';
    button.className = 'child-btn child-choice child-assignment';
    button.dataset.assignmentId = String(a.id);
    button.dataset.completed = String(Boolean(a.completed_s));
    // A title for the child, not the teacher's name for the drill (which may say what the child gets wrong).
    button.append(span('child-choice-name', t('child.assignmentTitle', { n: index + 1 }), getLang() === 'zh' ? 'zh-CN' : 'en'));
    const preview = (a.drill?.items || []).slice(0, 4).map((x) => (x.pair_with
      ? `${readable(x.text, x.hanzi)} / ${readable(x.pair_with, x.pair_hanzi)}` : readable(x.text, x.hanzi)));
    button.append(span('child-choice-texts', preview.join(' · '), 'zh'));
    const lang = getLang() === 'zh' ? 'zh-CN' : 'en';
    if (a.completed_s) {
      button.append(span('child-choice-hint child-assignment-done', `★ ${t('child.assignmentDone')}`, lang));
    } else {
      // One star per item, filled once played: a child who cannot read numbers yet sees how far it got.
      const stars = span('child-choice-hint child-assignment-stars', starsOf(a.items_played, a.item_count), lang);
      stars.setAttribute('aria-label', t('child.assignmentProgress', { played: a.items_played, count: a.item_count }));
      stars.setAttribute('role', 'img');
      stars.dataset.progress = `${a.items_played}/${a.item_count}`;
      button.append(stars);
    }
    button.addEventListener('click', () => startAssignment(a));
    return button;
  });
  cards.push(choiceButton(t('child.more'), t('child.moreHint'), () => loadLibrary()));
  $('mine-list').replaceChildren(...cards);
}

const kMaxStars = 10;

function starsOf(played, count) {
  if (count > kMaxStars) return `${'★'.repeat(Math.round((played / count) * kMaxStars))}${'☆'.repeat(kMaxStars - Math.round((played / count) * kMaxStars))}`;
  return `${'★'.repeat(played)}${'☆'.repeat(Math.max(0, count - played))}`;
}

function choiceButton(name, hint, onClick) {
  const button = document.createElement('button');
  button.type = 'button';
  button.className = 'child-btn child-choice';
  button.append(span('child-choice-name', name, getLang() === 'zh' ? 'zh-CN' : 'en'));
  button.append(span('child-choice-hint', hint, getLang() === 'zh' ? 'zh-CN' : 'en'));
  button.addEventListener('click', onClick);
  return button;
}

// "zhi1 shi4" → "zhī shì": drills are stored tone-numbered; the child sees tone marks.
function marked(text) {
  return String(text).split(/\s+/).map(toneMarked).join(' ');
}

// A drill text with the Hanzi the teacher typed it in, when there were any: "知道 zhī dào", and a mixed text with its
// characters and the whole reading once: "你好 nǐ hǎo ma" (typedHanzi).
function readable(text, hanzi) {
  const characters = typedHanzi(hanzi);
  return characters ? `${characters} ${marked(text)}` : marked(text);
}

// An assignment's drill as the steps the child goes through: every item as often as its repetitions, in order.
function assignmentDrill(assignment) {
  const items = [];
  (assignment.drill?.items || []).forEach((item, index) => {
    for (let r = 0; r < Math.max(1, item.repetitions || 1); r++) {
      items.push(item.pair_with
        ? { kind: 'pair', a: marked(item.text), b: marked(item.pair_with), id: `item-${index}`, item: index,
            hanziA: typedHanzi(item.hanzi), hanziB: typedHanzi(item.pair_hanzi) }
        : { kind: 'single', text: marked(item.text), item: index, hanzi: typedHanzi(item.hanzi) });
    }
  });
  return { id: null, items };
}

async function startAssignment(assignment) {
  await ensureWords();
  const drill = assignmentDrill(assignment);
  if (!drill.items.length) return;
  state.assignment = assignment;
  setStatus('done-status', '');
  startDrill(drill, 0);
}

// Tells the teacher's page what the child did; a failure is shown small and does not stop the child.
async function logPlay(body) {
  const assignment = state.assignment;
  if (!assignment) return;
  try {
    const answer = await apiRequest(`/api/v1/me/assignments/${assignment.id}/plays`, { method: 'POST', body });
    if (answer?.assignment) Object.assign(assignment, answer.assignment);
  } catch (error) {
    if (error instanceof ApiError && error.status === 401) {
      state.session = null;
      return showCodeEntry('child.signedOut');
    }
    setStatus($('done').hidden ? 'status' : 'done-status', t('child.logFailed', { detail: error.detail || error.message }));
  }
}

function wireControls() {
  $('lang').addEventListener('click', () => setLang(getLang() === 'zh' ? 'en' : 'zh'));
  $('back').addEventListener('click', goBack);
  $('repeat').addEventListener('click', () => playItem());
  $('next').addEventListener('click', next);
  $('again').addEventListener('click', () => startDrill(state.drill, 0));
  $('choose').addEventListener('click', showStart);
  $('done-mine').addEventListener('click', showMine);
  $('code-form').addEventListener('submit', submitCode);
  $('code-input').addEventListener('input', () => showCodeMessage(''));
  $('record').addEventListener('click', toggleRecording);
  $('compare').addEventListener('click', () => compare());
  $('discard').addEventListener('click', discardAttempt);
  for (const button of document.querySelectorAll('.child-speed')) {
    button.addEventListener('click', () => chooseSpeed(Number(button.dataset.speed)));
  }
  document.addEventListener('keydown', onKey);
}

// Back from a drill: to the child's own list, or to the free practice's choices; from those choices, a child
// goes back to its own list.
function goBack() {
  if (state.assignment || !$('start').hidden) return showMine();
  showStart();
}

// Space and Enter repeat, → goes on, ← goes back. On a focused button Space and Enter keep their own meaning
// (press that button): a keyboard user must get what the focus ring shows.
function onKey(event) {
  if ($('drill').hidden || event.altKey || event.ctrlKey || event.metaKey) return;
  const onControl = event.target.closest?.('button, a, input, select, textarea');
  if ((event.key === ' ' || event.key === 'Enter') && !onControl) {
    event.preventDefault();
    playItem();
  } else if (event.key === 'ArrowRight') {
    event.preventDefault();
    next();
  } else if (event.key === 'ArrowLeft' && state.at > 0) {
    event.preventDefault();
    showItem(state.at - 1);
  }
}

// ---- language ----

// The view canvases' names for screen readers (the player names them in English).
function labelViews() {
  for (const canvas of document.querySelectorAll('#views canvas[data-view]'))
    canvas.setAttribute('aria-label', t(`child.${canvas.dataset.view}`));
}

function renderLanguage() {
  labelViews();
  const other = getLang() === 'zh' ? { lang: 'en', name: 'English' } : { lang: 'zh-CN', name: '中文' };
  $('lang').textContent = other.name;
  $('lang').lang = other.lang;
  document.title = `${t('child.title')} · fayin`;
  for (const button of document.querySelectorAll('.child-speed')) {
    button.setAttribute('aria-label', t('child.speedLabel', { speed: button.dataset.speed }));
  }
  if (state.library && !$('start').hidden) renderChoices();
  if (state.assignments && !$('mine').hidden) renderAssignments();
  if (state.drill) renderProgress();
  if (state.drill && !$('drill').hidden) renderWordLabels();
  if (state.drill && !$('drill').hidden) renderSay();
}

// ---- start screen ----

async function loadLibrary() {
  state.assignment = null;
  showScreen('start');
  setStatus('start-status', t('child.loadingLibrary'));
  try {
    state.library = await fetchLibrary();
    for (const w of state.library.words || []) wordHanzi.set(w.text, w.hanzi);
  } catch (error) {
    showLibraryError(error);
    return;
  }
  setStatus('start-status', '');
  const params = new URLSearchParams(location.search);
  const wanted = drillFromParams(params);
  if (wanted) {
    startDrill(wanted.drill, wanted.at);
    return;
  }
  showStart();
  const id = params.get('group') || params.get('pair');
  if (id) setStatus('start-status', t('child.unknownDrill', { id }));
}

function showLibraryError(error) {
  const status = $('start-status');
  status.replaceChildren(t('child.libraryFailed', { detail: error.message }), ' ');
  const retry = document.createElement('button');
  retry.type = 'button';
  retry.className = 'child-btn';
  retry.textContent = t('child.retry');
  retry.addEventListener('click', loadLibrary);
  status.append(retry);
}

// ?group=ID plays that group; ?pair=ID plays the pairs drill from that pair on; ?group=pairs the pairs drill.
function drillFromParams(params) {
  const groupId = params.get('group');
  if (groupId) {
    const drill = drillOf(groupId);
    return drill && { drill, at: 0 };
  }
  const pairId = params.get('pair');
  if (!pairId) return null;
  const drill = drillOf(kPairsId);
  const at = drill.items.findIndex((item) => item.id === pairId);
  return at >= 0 ? { drill, at } : null;
}

function drillOf(id) {
  const { pairs, groups } = state.library;
  if (id === kPairsId) {
    return { id, items: pairs.map((p) => ({ kind: 'pair', id: p.id, a: p.a, b: p.b })) };
  }
  const group = groups.find((g) => g.id === id);
  return group && { id, items: group.texts.map((text) => ({ kind: 'single', text })) };
}

function showStart() {
  cancelPlaying();
  if (state.assignment) return showMine();
  showScreen('start');
  setUrl(null);
  if (state.library) renderChoices();
  $('choices').querySelector('button')?.focus();
}

function renderChoices() {
  const { pairs, groups } = state.library;
  const cards = groups.map((g) => choiceCard(g.id, groupName(g, getLang()), g.texts.join(' ')));
  if (pairs.length > 0) {
    const preview = pairs.slice(0, 3).map(pairLabel).join(' · ');
    cards.push(choiceCard(kPairsId, t('child.pairs'), `${preview} …`, t('child.pairsHint')));
  }
  $('choices').replaceChildren(...cards);
}

function choiceCard(id, name, preview, hint) {
  const button = document.createElement('button');
  button.type = 'button';
  button.className = 'child-btn child-choice';
  const title = document.createElement('span');
  title.className = 'child-choice-name';
  title.textContent = name;
  const texts = document.createElement('span');
  texts.className = 'child-choice-texts';
  texts.lang = 'zh-Latn-pinyin';
  texts.textContent = preview;
  button.append(title, texts);
  if (hint) button.append(span('child-choice-hint', hint, getLang() === 'zh' ? 'zh-CN' : 'en'));
  button.addEventListener('click', () => startDrill(drillOf(id), 0));
  return button;
}

// ---- drill ----

function startDrill(drill, at) {
  state.drill = drill;
  showScreen('drill');
  setUrl(drill.id);
  $('repeat').focus();
  showItem(at);
}

function next() {
  if (state.at + 1 < state.drill.items.length) {
    showItem(state.at + 1);
    return;
  }
  cancelPlaying();
  showScreen('done');
  $('again').focus();
  if (state.assignment) {
    $('done-mine').focus();
    logPlay({ event: 'complete' });
  }
}

function showItem(at) {
  if (state.recording) stopRecording({ keep: false });
  state.at = at;
  state.which = 0;
  state.attempt = null;
  if ($('drill').hidden) showScreen('drill');
  renderProgress();
  renderWord(state.drill.items[at]);
  renderSay();
  playItem();
}

function renderProgress() {
  const vars = { at: state.at + 1, count: state.drill.items.length };
  $('progress').textContent = t('child.progress', vars);
  $('progress').setAttribute('aria-label', t('child.progressLabel', vars));
}

// One card per text of the item; a pair's cards are buttons that play that text alone, for a second look.
function renderWord(item) {
  const texts = item.kind === 'pair' ? [item.a, item.b] : [item.text];
  // The Hanzi the teacher typed the text in, else the library's for the word or the syllable (hanziOf).
  const typed = item.kind === 'pair' ? [item.hanziA, item.hanziB] : [item.hanzi];
  const cards = texts.map((text, i) => wordCard(text, item.kind === 'pair' ? i : -1, typed[i]));
  $('word').replaceChildren(...cards);
  $('word').classList.toggle('is-pair', item.kind === 'pair');
  renderWordLabels();
}

function wordCard(text, pairIndex, typedHanzi = '') {
  const card = document.createElement(pairIndex >= 0 ? 'button' : 'div');
  card.className = 'child-text';
  card.dataset.text = text;
  const hanzi = typedHanzi || hanziOf(text);
  if (hanzi) card.append(span('child-hanzi', hanzi, 'zh-CN'));
  card.append(span(hanzi ? 'child-pinyin' : 'child-pinyin child-pinyin--alone', text, 'zh-Latn-pinyin'));
  if (pairIndex >= 0) {
    card.type = 'button';
    card.classList.add('child-btn');
    card.addEventListener('click', () => {
      state.which = pairIndex; // Say it records the text the child looked at last
      renderSay();
      playItem([pairIndex]);
    });
  }
  return card;
}

function renderWordLabels() {
  for (const card of $('word').querySelectorAll('button.child-text')) {
    card.setAttribute('aria-label', t('child.playOne', { text: card.dataset.text }));
  }
}

function span(className, text, lang) {
  const el = document.createElement('span');
  el.className = className;
  el.textContent = text;
  el.lang = lang;
  return el;
}

function chooseSpeed(speed) {
  state.speed = speed;
  try {
    localStorage.setItem(kSpeedKey, String(speed));
  } catch {
    // no storage: the choice lasts for this visit
  }
  renderSpeed();
  // Replaying at once shows the child what the turtle means.
  if (state.drill && !$('drill').hidden) playItem();
}

function renderSpeed() {
  for (const button of document.querySelectorAll('.child-speed')) {
    button.setAttribute('aria-pressed', String(Number(button.dataset.speed) === state.speed));
  }
}

function savedSpeed() {
  try {
    const speed = Number(localStorage.getItem(kSpeedKey));
    return kSpeeds.includes(speed) ? speed : kDefaultSpeed;
  } catch {
    return kDefaultSpeed;
  }
}

// ---- playing ----

// Plays the current item's texts in order (which: indices of the texts to play, default all), highlighting
// the one playing. A newer call cancels this one between any two steps.
async function playItem(which) {
  const item = state.drill.items[state.at];
  const texts = item.kind === 'pair' ? [item.a, item.b] : [item.text];
  const order = which || texts.map((_, i) => i);
  const generation = cancelPlaying();
  const player = await ensurePlayer();
  if (!player || generation !== state.generation) return;
  await emphasize(player, item);
  if (generation !== state.generation) return;
  let allEnded = true;
  for (const [step, i] of order.entries()) {
    if (step > 0 && !(await wait(kPairGapMs, generation))) return;
    const end = await playText(player, texts[i], i, generation);
    if (!end) return;
    allEnded &&= end === 'ended';
  }
  highlight(-1);
  // A play counts for the teacher when every text of the item played to its end (a tap on one card of a pair
  // replays that card only and does not count).
  if (state.assignment && allEnded && order.length === texts.length) logPlay({ event: 'play', item: item.item });
}

// Draws a pair item's distinguishing articulator orange on the head (nothing for a single text, or when a
// text's phonemes cannot be had: the item still plays).
async function emphasize(player, item) {
  let found = null;
  if (item.kind === 'pair') {
    const [a, b] = await Promise.all([phonemesOf(item.a), phonemesOf(item.b)]);
    if (a && b) found = distinguishingArticulator(a, b);
  }
  player.view.setEmphasis(found?.parts ?? null, found?.around ?? null);
}

async function phonemesOf(text) {
  if (!state.phonemes.has(text)) {
    const answer = readText(text).then((reading) => {
      if (!reading) state.phonemes.delete(text); // asked again next time
      return reading?.phonemes ?? null;
    });
    state.phonemes.set(text, answer);
  }
  return state.phonemes.get(text);
}

// Resolves 'ended' when text played to its end, 'timeout' when the end never came, false when cancelled or failed.
async function playText(player, text, index, generation, speed = state.speed) {
  highlight(index);
  let clip;
  try {
    clip = await loadInOrder(player, text);
  } catch (error) {
    if (generation === state.generation) {
      highlight(-1);
      setStatus('status', t('child.playFailed', { text, detail: error.message }));
    }
    return false;
  }
  if (generation !== state.generation) return false;
  setStatus('status', '');
  player.play({ speed, loop: false, frame: 0 });
  return waitEnded(player, clip, generation, speed);
}

// Loads one after another: two loads in flight could finish out of order and leave the player holding the
// clip of the text the child already skipped.
function loadInOrder(player, text) {
  const load = state.loadChain.then(() => player.load(text));
  state.loadChain = load.catch(() => {});
  return load;
}

function waitEnded(player, clip, generation, speed) {
  const limitMs = clip.duration_ms / speed + kEndSlackMs;
  return new Promise((resolve) => {
    const finish = (how) => {
      player.removeEventListener('ended', onEnded);
      clearTimeout(timer);
      state.cancelWait = null;
      resolve(how && generation === state.generation ? how : false);
    };
    const onEnded = () => finish('ended');
    const timer = setTimeout(() => finish('timeout'), limitMs);
    player.addEventListener('ended', onEnded);
    state.cancelWait = () => finish(false);
  });
}

function wait(ms, generation) {
  return new Promise((resolve) => {
    const timer = setTimeout(() => {
      state.cancelWait = null;
      resolve(generation === state.generation);
    }, ms);
    state.cancelWait = () => {
      clearTimeout(timer);
      resolve(false);
    };
  });
}

// Stops waiting on the sequence playing now; returns the generation of the sequence about to start.
function cancelPlaying() {
  state.generation++;
  state.recorder?.stopPlaying();
  if (!$('compare-steps').hidden) setSteps('');
  state.cancelWait?.();
  state.cancelWait = null;
  highlight(-1);
  return state.generation;
}

function highlight(index) {
  $('word').querySelectorAll('.child-text').forEach((card, i) => {
    const on = i === index;
    card.classList.toggle('is-playing', on);
    if (on) card.setAttribute('aria-current', 'true');
    else card.removeAttribute('aria-current');
  });
}

// The head is made on the first drill, not at page load: the start screen needs no WebGL.
async function ensurePlayer() {
  if (!state.playerReady) {
    setStatus('status', t('child.loading'));
    state.playerReady = Player.create($('views'), { speaker: 'default', views: ['mid', 'front'] })
      .then((player) => {
        new EpgGrid($('epg')).follow(player);
        player.addEventListener('error', (e) => setStatus('status', e.detail.detail || e.detail.error));
        setStatus('status', '');
        labelViews();
        return player;
      })
      .catch((error) => {
        setStatus('status', t('child.headFailed', { detail: error.message }));
        state.playerReady = null; // a later Repeat tries again
        return null;
      });
  }
  return state.playerReady;
}

// ---- page ----

function showScreen(name) {
  for (const id of ['code-entry', 'mine', 'start', 'drill', 'done']) $(id).hidden = id !== name;
  const child = state.session?.user.role === 'child';
  $('back').hidden = name === 'code-entry' || name === 'mine' || (name === 'start' && !child) ||
    (name === 'done' && Boolean(state.assignment));  // the done screen has its own way back
  // Assigned drills end with the way back to the child's list; free practice with "again" and "choose".
  $('done-mine').hidden = !state.assignment;
  $('choose').hidden = Boolean(state.assignment);
  $('progress').hidden = name !== 'drill';
  $('say').hidden = !state.assignment;
  if (name !== 'drill') releaseMicrophone();
  renderSpeed();
}

// Keeps the drill in the address so a reload (or a bookmark on the tablet) comes back to it.
function setUrl(drillId) {
  if (state.assignment) return;
  const url = new URL(location.href);
  url.searchParams.delete('group');
  url.searchParams.delete('pair');
  if (drillId) url.searchParams.set('group', drillId);
  history.replaceState(null, '', url);
}

function setStatus(id, text) {
  $(id).textContent = text;
}

// ---- record and compare ----

// The text a Say it records: the item's, or for a pair the card tapped last.
function sayText() {
  const item = state.drill.items[state.at];
  return item.kind === 'pair' ? [item.a, item.b][state.which] : item.text;
}

function renderSay() {
  if (!state.drill || !state.assignment) return;
  const recording = Boolean(state.recording);
  const button = $('record');
  button.setAttribute('aria-pressed', String(recording));
  button.classList.toggle('is-recording', recording);
  $('record-label').textContent = t(recording ? 'child.recordStop' : 'child.record');
  button.setAttribute('aria-label', recording ? t('child.recordStopLabel') : t('child.recordLabel', { text: sayText() }));
  const compare = $('compare');
  compare.disabled = recording || !state.attempt;
  compare.setAttribute('aria-label', t('child.compareLabel', { text: state.attempt?.shown || sayText() }));
  $('discard').disabled = recording || !state.attempt;
  // A pair's card that Say it records is marked (a red frame and a microphone), so the child sees which one it says.
  const item = state.drill.items[state.at];
  $('word').querySelectorAll('button.child-text').forEach((card, i) => {
    const chosen = item.kind === 'pair' && i === state.which;
    card.classList.toggle('is-chosen', chosen);
    card.setAttribute('aria-pressed', String(chosen));
    card.title = chosen ? t('child.sayThis') : '';
  });
}

// Takes the last recording back: deleted on the server (the teacher never sees it), nothing left to compare.
async function discardAttempt() {
  const attempt = state.attempt;
  if (!attempt || state.recording) return;
  cancelPlaying();
  $('discard').disabled = true;
  try {
    const response = await fetch(`/api/v1/me/attempts/${attempt.id}`, { method: 'DELETE', credentials: 'same-origin', cache: 'no-store' });
    if (!response.ok && response.status !== 404) {
      const data = await response.json().catch(() => null);
      throw new ApiError(response.status, data?.error, data?.detail);
    }
  } catch (error) {
    if (error instanceof ApiError && error.status === 401) {
      state.session = null;
      return showCodeEntry('child.signedOut');
    }
    renderSay();
    return setStatus('status', t('child.discardFailed', { detail: error.detail || error.message }));
  }
  if (state.attempt?.id === attempt.id) state.attempt = null;
  setSteps('');
  setStatus('status', t('child.discarded'));
  renderSay();
}

function toggleRecording() {
  if (state.recording) return stopRecording({ keep: true });
  return startRecording();
}

async function startRecording() {
  cancelPlaying();
  // The head's sound stops: the microphone should hear the child only.
  if (state.playerReady) (await state.playerReady)?.pause();
  setSteps('');
  state.recorder ??= new Recorder();
  try {
    await state.recorder.start();
  } catch (error) {
    const denied = error?.name === 'NotAllowedError' || error?.name === 'SecurityError';
    setStatus('status', denied ? t('child.micDenied') : t('child.micFailed', { detail: error.message || error.name }));
    return;
  }
  state.recording = { timer: setTimeout(() => stopRecording({ keep: true }), kMaxRecordMs) };
  setStatus('status', t('child.recording'));
  renderSay();
}

// Stops the microphone's recording; keep: store it (Stop, or the time is up) rather than drop it (Next, Back).
async function stopRecording({ keep }) {
  if (!state.recording) return;
  clearTimeout(state.recording.timer);
  state.recording = null;
  const { wav, duration_ms } = state.recorder.stop();
  renderSay();
  if (!keep) return setStatus('status', '');
  if (duration_ms < kMinRecordMs) return setStatus('status', t('child.tooShort'));
  const at = state.at;
  const text = sayText();
  setStatus('status', t('child.saving'));
  let attempt;
  try {
    attempt = await uploadAttempt(state.assignment, state.drill.items[at].item, state.which, wav);
  } catch (error) {
    if (error instanceof ApiError && error.status === 401) {
      state.session = null;
      return showCodeEntry('child.signedOut');
    }
    return setStatus('status', t('child.saveFailed', { detail: error.detail || error.message }));
  }
  if (at !== state.at || $('drill').hidden) return; // the child moved on while it was saved
  state.attempt = { id: attempt.id, shown: text };
  setStatus('status', t('child.saved'));
  renderSay();
  compare();
}

// The WAV as the body (not JSON): resolves with the stored attempt, rejects with the server's ApiError.
async function uploadAttempt(assignment, item, which, wav) {
  const response = await fetch(`/api/v1/me/assignments/${assignment.id}/attempts?item=${item}&which=${which}`, {
    method: 'POST', credentials: 'same-origin', cache: 'no-store', body: wav,
    headers: { 'Content-Type': 'audio/wav', Accept: 'application/json' },
  });
  const data = await response.json().catch(() => null);
  if (!response.ok) throw new ApiError(response.status, data?.error, data?.detail);
  return data.attempt;
}

// The model (the head saying the text, at 1× so that it sounds as spoken), then the child's own attempt.
async function compare() {
  const attempt = state.attempt;
  if (!attempt) return;
  const generation = cancelPlaying();
  const player = await ensurePlayer();
  if (!player || generation !== state.generation) return;
  setSteps('model');
  const index = state.drill.items[state.at].kind === 'pair' ? state.which : 0;
  const end = await playText(player, attempt.shown, index, generation, 1);
  highlight(-1);
  if (!end || !(await wait(kCompareGapMs, generation))) return setSteps('');
  setSteps('mine');
  try {
    const response = await fetch(`/api/v1/me/attempts/${attempt.id}/audio`, { credentials: 'same-origin', cache: 'no-store' });
    if (!response.ok) throw new Error(`HTTP ${response.status}`);
    const bytes = await response.arrayBuffer();
    if (generation !== state.generation) return;
    state.recorder ??= new Recorder();
    await state.recorder.play(bytes);
  } catch (error) {
    setSteps('');
    return setStatus('status', t('child.micFailed', { detail: error.message }));
  }
  if (generation === state.generation) setSteps('done');
}

// Which of the two is playing ('model', 'mine'), 'done' after both, '' hides the line.
function setSteps(step) {
  const steps = $('compare-steps');
  steps.hidden = !step;
  steps.dataset.step = step;
  $('compare-model').classList.toggle('is-playing', step === 'model');
  $('compare-mine').classList.toggle('is-playing', step === 'mine');
}

function releaseMicrophone() {
  if (state.recording) {
    clearTimeout(state.recording.timer);
    state.recording = null;
  }
  state.recorder?.close();
}
