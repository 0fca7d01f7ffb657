// Child mode: a hearing-impaired child (or a teacher beside them) watches one drill item at a time on the
// talking head, slowed down, front and side by side. Nothing to type: pick a drill, then Repeat and Next.
// A pair item plays both texts one after the other, the one playing highlighted, so the child sees the
// difference between zī and zhī on the same face.

import { Player } from './player.js';
import { fetchLibrary, pairLabel, groupName } from './ui/library.js';
import { registerStrings, t, getLang, setLang, applyI18n, onLangChange } from './ui/i18n.js';

registerStrings({
  en: {
    'child.title': 'Watch the mouth',
    'child.back': 'Choose',
    'child.pick': 'Pick a practice',
    'child.pairs': 'Pairs',
    'child.pairsHint': 'two sounds side by side',
    'child.loadingLibrary': 'Loading…',
    'child.libraryFailed': 'Could not load the practice list: {detail}',
    'child.retry': 'Try again',
    'child.unknownDrill': 'There is no practice “{id}”; pick one below.',
    'child.progress': '{at} / {count}',
    'child.progressLabel': 'item {at} of {count}',
    'child.front': 'front',
    'child.side': 'side',
    'child.speed': 'Speed',
    'child.speedLabel': 'speed {speed} times',
    'child.repeat': 'Again',
    'child.next': 'Next',
    'child.estimated': 'estimated targets',
    'child.loading': 'Getting ready…',
    'child.headFailed': 'The talking head cannot be shown here: {detail}',
    'child.playFailed': 'Could not play “{text}”: {detail}',
    'child.done': 'Well done!',
    'child.again': 'Once more',
    'child.chooseOther': 'Choose another',
    'child.playOne': 'play {text}',
  },
  zh: {
    'child.title': '看口型',
    'child.back': '选择',
    'child.pick': '选一组练习',
    'child.pairs': '对比',
    'child.pairsHint': '两个音比一比',
    'child.loadingLibrary': '正在加载…',
    'child.libraryFailed': '练习列表加载失败：{detail}',
    'child.retry': '再试一次',
    'child.unknownDrill': '没有“{id}”这组练习，请在下面选一组。',
    'child.progress': '{at} / {count}',
    'child.progressLabel': '第 {at} 个，共 {count} 个',
    'child.front': '正面',
    'child.side': '侧面',
    'child.speed': '速度',
    'child.speedLabel': '{speed} 倍速',
    'child.repeat': '重复',
    'child.next': '下一个',
    'child.estimated': '估计目标',
    'child.loading': '准备中…',
    'child.headFailed': '这里无法显示说话的头像：{detail}',
    'child.playFailed': '“{text}”无法播放：{detail}',
    'child.done': '做得好！',
    'child.again': '再来一次',
    'child.chooseOther': '选别的',
    'child.playOne': '播放 {text}',
  },
});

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
};

init();

function init() {
  applyI18n();
  wireControls();
  onLangChange(renderLanguage);
  renderLanguage();
  loadLibrary();
}

function wireControls() {
  $('lang').addEventListener('click', () => setLang(getLang() === 'zh' ? 'en' : 'zh'));
  $('back').addEventListener('click', showStart);
  $('repeat').addEventListener('click', () => playItem());
  $('next').addEventListener('click', next);
  $('again').addEventListener('click', () => startDrill(state.drill, 0));
  $('choose').addEventListener('click', showStart);
  for (const button of document.querySelectorAll('.child-speed')) {
    button.addEventListener('click', () => chooseSpeed(Number(button.dataset.speed)));
  }
  document.addEventListener('keydown', onKey);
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
  if (state.drill) renderProgress();
  if (state.drill && !$('drill').hidden) renderWordLabels();
}

// ---- start screen ----

async function loadLibrary() {
  setStatus('start-status', t('child.loadingLibrary'));
  try {
    state.library = await fetchLibrary();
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
}

function showItem(at) {
  state.at = at;
  if ($('drill').hidden) showScreen('drill');
  renderProgress();
  renderWord(state.drill.items[at]);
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
  const cards = texts.map((text, i) => wordCard(text, item.kind === 'pair' ? i : -1));
  $('word').replaceChildren(...cards);
  $('word').classList.toggle('is-pair', item.kind === 'pair');
  renderWordLabels();
}

function wordCard(text, pairIndex) {
  const card = document.createElement(pairIndex >= 0 ? 'button' : 'div');
  card.className = 'child-text';
  card.dataset.text = text;
  const hanzi = kHanzi[text];
  if (hanzi) card.append(span('child-hanzi', hanzi, 'zh-CN'));
  card.append(span(hanzi ? 'child-pinyin' : 'child-pinyin child-pinyin--alone', text, 'zh-Latn-pinyin'));
  if (pairIndex >= 0) {
    card.type = 'button';
    card.classList.add('child-btn');
    card.addEventListener('click', () => playItem([pairIndex]));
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
  for (const [step, i] of order.entries()) {
    if (step > 0 && !(await wait(kPairGapMs, generation))) return;
    if (!(await playText(player, texts[i], i, generation))) return;
  }
  highlight(-1);
}

// Resolves true when text played to its end, false when cancelled or failed.
async function playText(player, text, index, generation) {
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
  $('estimated').hidden = !(clip.estimated ?? clip.speaker?.estimated);
  player.play({ speed: state.speed, loop: false, frame: 0 });
  return waitEnded(player, clip, generation);
}

// Loads one after another: two loads in flight could finish out of order and leave the player holding the
// clip of the text the child already skipped.
function loadInOrder(player, text) {
  const load = state.loadChain.then(() => player.load(text));
  state.loadChain = load.catch(() => {});
  return load;
}

function waitEnded(player, clip, generation) {
  const limitMs = clip.duration_ms / state.speed + kEndSlackMs;
  return new Promise((resolve) => {
    const finish = (ok) => {
      player.removeEventListener('ended', onEnded);
      clearTimeout(timer);
      state.cancelWait = null;
      resolve(ok && generation === state.generation);
    };
    const onEnded = () => finish(true);
    const timer = setTimeout(() => finish(true), limitMs);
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
    state.playerReady = Player.create($('views'), { speaker: 'default', views: ['front', 'side'] })
      .then((player) => {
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
  for (const id of ['start', 'drill', 'done']) $(id).hidden = id !== name;
  $('back').hidden = name === 'start';
  $('progress').hidden = name !== 'drill';
  renderSpeed();
}

// Keeps the drill in the address so a reload (or a bookmark on the tablet) comes back to it.
function setUrl(drillId) {
  const url = new URL(location.href);
  url.searchParams.delete('group');
  url.searchParams.delete('pair');
  if (drillId) url.searchParams.set('group', drillId);
  history.replaceState(null, '', url);
}

function setStatus(id, text) {
  $(id).textContent = text;
}
