// The main page (index.html), for teachers and newcomers: type a syllable, see how it is read (initial, final,
// tone), watch the head say it slowly from the front and the side, scrub to the moment that matters, and
// compare two syllables side by side in pair mode. The components come from ./ui/; this file wires them to
// the players and the page's controls.

import './ui/header.js';
import { Player, keyFrameIndex, keyFrameOf, keyFrames } from './player.js';
import { EpgGrid } from './ui/epg_grid.js';
import { Pair, fillPairSelect } from './pair.js';
import { distinguishingArticulator } from './articulator.js';
import { t, registerStrings, applyI18n, onLangChange } from './ui/i18n.js';
import { readingSummary, renderDecomposition, toneMarked } from './ui/decomposition.js';
import { keepHeadsFitted } from './ui/fit_heads.js';
import { createTimeline } from './ui/timeline.js';
import { createTrajectoriesPanel } from './ui/trajectories.js';
import { fetchLibrary } from './ui/library.js';
import { fillExaggerationSelect, showExaggerationBadge } from './ui/exaggeration.js';
import { readText, renderSessionBar, requireSession } from './ui/session.js';
import { kStaffRoles, renderStaffNav } from './ui/staff.js';
import * as strings from './strings/app.js';

registerStrings(strings);

const kSpeeds = [0.25, 0.5, 1];
const kDefaultSpeed = 0.5; // slow enough to follow the tongue, still recognisable speech
const kPairScrubSteps = 1000; // the pair scrubber is a fraction of each clip, in thousandths
// The midsagittal cutaway first: it shows the tongue, the palate and where they touch; front and side beside it.
const kHeadViews = ['mid', 'front', 'side'];
// Both heads have a stencil buffer in every view, so that pair mode's ghost is an outline in each (head_view.js).
const kHeadOptions = { views: kHeadViews, stencil: 'all' };
const kIgnoredStreamErrors = new Set(['not_playing']); // a pause that crossed the clip's end: harmless

const ui = {};
const app = {
  heads: [], // [{player, label, decomposition, timelineEl, timeline, texts, text}]
  pair: null,
  pairMode: false,
  speed: kDefaultSpeed,
  loop: false,
  scrubbing: false,
  pendingSeek: null,
  trajectories: null,
  library: null,
  partSettings: new Map(), // part → {visible, opacity}, applied to every player
  rightReady: null, // the promise of the pair's right-hand player, made once
  refit: () => {}, // sizes the heads to the viewport again (ui/fit_heads.js), once the stage exists
};

init().catch((err) => showMessage(t('app.headFailed', { detail: err.message })));

async function init() {
  for (const id of ['text-form', 'text-input', 'show', 'pair-toggle', 'pair-panel', 'pair-select', 'pair-text-a',
    'pair-text-b', 'pair-show', 'pair-sound', 'pair-exaggerate', 'pair-articulator', 'pair-difference', 'message',
    'stage', 'head-b', 'play', 'scrubber', 'frame-readout',
    'loop', 'estimated', 'parts', 'reset-view', 'trajectories', 'key-prev', 'key-next']) {
    ui[camel(id)] = document.getElementById(id);
  }
  applyI18n(document);
  showArticulator();
  wireLanguage();
  // Synthesis and the frame stream are for signed-in users: without a session the browser goes to sign in
  // and comes back here.
  const session = await requireSession();
  if (!session) return;
  renderSessionBar(document.getElementById('session-bar'), session);
  // Staff get every staff page's link, as on those pages (Administration for an administrator).
  if (kStaffRoles.includes(session.user.role)) {
    renderStaffNav(document.getElementById('staff-nav'), session, '/');
    document.querySelector('.app-nav .child-link').hidden = true; // the staff links hold child mode too
  }
  wireControls();
  app.refit = keepHeadsFitted(ui.stage, document.querySelector('.transport'),
                              [ui.textForm, ui.pairPanel, ui.message, ...document.querySelectorAll('.head-top')]);
  const left = await Player.create(document.getElementById('views-a'), kHeadOptions);
  new EpgGrid(document.getElementById('epg-a')).follow(left);
  app.heads.push(headOf(left, 'a'));
  watchPlayer(0);
  buildPartsPanel(left.view.parts);
  applyPlaybackSettings(left);
  await openFromUrl();
}

function headOf(player, suffix) {
  return {
    player,
    label: document.getElementById(`label-${suffix}`),
    decomposition: document.getElementById(`decomposition-${suffix}`),
    reading: document.getElementById(`reading-summary-${suffix}`),
    timelineEl: document.getElementById(`timeline-${suffix}`),
    timeline: null,
    texts: null,
    text: '',
  };
}

async function openFromUrl() {
  const params = new URLSearchParams(location.search);
  if (params.has('pair')) {
    await setPairMode(true, params.get('pair'));
    return;
  }
  if (params.has('text')) {
    ui.textInput.value = params.get('text');
    await showText();
  }
}

// ---- language ----

function wireLanguage() {
  onLangChange(refreshDynamicText);
}

// Text this file writes itself (not through data-i18n) follows the language here.
function refreshDynamicText() {
  updatePlayButton();
  updateReadout();
  for (const head of app.heads) renderLabel(head);
  showArticulator();
  showExaggeration();
  if (app.library) fillPairSelect(ui.pairSelect, app.library, t('app.pairChooseOption'));
  if (app.library) ui.pairSelect.value = new URLSearchParams(location.search).get('pair') || '';
  document.querySelectorAll('[data-view]').forEach(labelCanvas);
}

function labelCanvas(canvas) {
  const key = canvas.dataset.view === 'side' ? 'app.viewSide' : 'app.viewFront';
  canvas.setAttribute('aria-label', `${t('app.stage')}: ${t(key)}`);
}

// ---- controls ----

function wireControls() {
  ui.textForm.addEventListener('submit', (e) => {
    e.preventDefault();
    showText();
  });
  ui.pairToggle.addEventListener('click', () => setPairMode(!app.pairMode));
  ui.pairShow.addEventListener('click', () => showPair());
  for (const input of [ui.pairTextA, ui.pairTextB]) {
    input.addEventListener('keydown', (e) => {
      if (e.key === 'Enter') showPair();
    });
  }
  ui.pairSelect.addEventListener('change', () => choosePair(ui.pairSelect.value));
  ui.pairSound.addEventListener('change', () => app.pair?.setSound(ui.pairSound.value));
  fillExaggerationSelect(ui.pairExaggerate);
  ui.pairExaggerate.addEventListener('change', () => setExaggeration(Number(ui.pairExaggerate.value)));
  ui.pairDifference.addEventListener('click', () => showDifference());
  ui.play.addEventListener('click', togglePlay);
  ui.scrubber.addEventListener('pointerdown', () => { app.scrubbing = true; });
  ui.scrubber.addEventListener('input', () => scrubTo(Number(ui.scrubber.value)));
  // A press that changes nothing fires no 'change': the pointer's release ends the drag too.
  for (const end of ['change', 'pointerup', 'pointercancel']) ui.scrubber.addEventListener(end, () => { app.scrubbing = false; });
  for (const b of document.querySelectorAll('[data-speed]')) {
    b.addEventListener('click', () => setSpeed(Number(b.dataset.speed)));
  }
  ui.loop.addEventListener('change', () => setLoop(ui.loop.checked));
  ui.keyPrev.addEventListener('click', () => stepKey(-1));
  ui.keyNext.addEventListener('click', () => stepKey(1));
  ui.resetView.addEventListener('click', resetView);
  document.addEventListener('keydown', onKey);
}

function onKey(e) {
  if (e.ctrlKey || e.metaKey || e.altKey || e.isComposing) return;
  const el = e.target;
  // Typing and the widgets' own arrow keys come first: a text field, a select, a slider, the timeline.
  if (el.matches?.('input[type=text], textarea, select, [contenteditable]')) return;
  // Space on a focused control presses that control, as the focus ring promises.
  if (e.key === ' ' && el.closest?.('button, a, input, summary, [role=button]')) return;
  const ownsArrows = el.matches?.('input[type=range]') || el.closest?.('.fy-timeline');
  const action = keyAction(e.key, ownsArrows);
  if (!action) return;
  e.preventDefault();
  action();
}

function keyAction(key, ownsArrows) {
  switch (key) {
    case ' ': return togglePlay;
    case 'ArrowLeft': return ownsArrows ? null : () => step(-1);
    case 'ArrowRight': return ownsArrows ? null : () => step(1);
    case ',': return () => stepKey(-1);
    case '.': return () => stepKey(1);
    case '1': case '2': case '3': return () => setSpeed(kSpeeds[Number(key) - 1]);
    case 'l': case 'L': return () => setLoop(!app.loop);
    case 'p': case 'P': return () => setPairMode(!app.pairMode);
    case 'd': case 'D': return showDifference;
    case 'r': case 'R': return resetView;
    default: return null;
  }
}

// ---- loading ----

async function showText() {
  const text = ui.textInput.value.trim();
  if (!text) {
    showMessage(t('app.emptyText'));
    return;
  }
  if (app.pairMode) await setPairMode(false);
  setBusy(true);
  try {
    await loadHead(0, text);
    const url = new URL(location.href);
    url.search = new URLSearchParams({ text }).toString();
    history.replaceState(null, '', url);
  } catch {
    // The player's 'error' event has shown the server's detail.
  } finally {
    setBusy(false);
  }
}

// Loads text into head i: the reading (POST /texts) and the clip (with its audio) together.
async function loadHead(i, text) {
  const head = app.heads[i];
  showMessage(null);
  const [texts, clip] = await Promise.all([readText(text), head.player.load(text)]);
  head.text = text;
  head.texts = texts;
  renderDecomposition(head.decomposition, texts || { syllables: clip.syllables });
  head.reading.textContent = readingSummary(texts || { syllables: clip.syllables });
  renderLabel(head);
  head.timeline?.dispose();
  head.timeline = createTimeline(head.timelineEl, clip, (frame) => seekFromTimeline(i, frame));
  if (i === 0) {
    showEstimated(clip);
    loadTrajectories(clip);
  }
  updateScrubber();
  updatePlayButton();
  app.refit();
  return clip;
}

async function loadTrajectories(clip) {
  app.trajectories?.dispose();
  app.trajectories = null;
  try {
    const response = await fetch(clip.links.trajectories);
    if (!response.ok) throw new Error(`${clip.links.trajectories}: HTTP ${response.status}`);
    const json = await response.json();
    if (app.heads[0].player.clip !== clip) return; // another text was shown meanwhile
    app.trajectories = createTrajectoriesPanel(ui.trajectories, json);
  } catch (err) {
    showMessage(err.message);
  }
}

function showEstimated(clip) {
  const estimated = clip.estimated ?? clip.speaker?.estimated ?? false;
  ui.estimated.hidden = !estimated;
  ui.estimated.title = t('app.estimatedNote');
}

// The typed text big; below it the tone-marked pinyin and the Hanzi when they say more than the typed text.
function renderLabel(head) {
  const main = document.createElement('span');
  main.className = 'head-text';
  main.lang = 'zh-CN';
  main.textContent = head.text;
  const syllables = head.texts?.syllables || head.player.clip?.syllables || [];
  const pinyin = syllables.map((s) => toneMarked(s.pinyin)).join(' ');
  const hanzi = syllables.map((s) => s.source).filter((s) => /\p{Script=Han}/u.test(s)).join('');
  const extras = [pinyin, hanzi].filter((x) => x && x !== head.text);
  const parts = [main];
  if (extras.length) {
    const sub = document.createElement('span');
    sub.className = 'head-sub';
    sub.textContent = extras.join(' · ');
    parts.push(sub);
  }
  head.label.replaceChildren(...parts);
}

function setBusy(on) {
  ui.show.disabled = on;
  ui.pairShow.disabled = on;
  ui.stage.setAttribute('aria-busy', String(on));
}

function showMessage(text) {
  ui.message.hidden = !text;
  ui.message.textContent = text || '';
}

// ---- players ----

function watchPlayer(i) {
  const player = app.heads[i].player;
  player.addEventListener('frame', (e) => onFrame(i, e.detail));
  player.addEventListener('state', updatePlayButton);
  player.addEventListener('playing', () => showMessage(null)); // a play that started has overcome the last error
  player.addEventListener('error', (e) => {
    if (!kIgnoredStreamErrors.has(e.detail.error)) showMessage(e.detail.detail || e.detail.error);
  });
  for (const canvas of player.view.views.map((v) => v.canvas)) labelCanvas(canvas);
}

function onFrame(i, { index, timeMs }) {
  app.heads[i].timeline?.setFrame(index);
  if (i !== 0) return;
  app.trajectories?.setTime(timeMs / 1000);
  if (!app.scrubbing) ui.scrubber.value = String(scrubValueOf(index));
  updateReadout();
}

function applyPlaybackSettings(player) {
  player.setSpeed(app.speed);
  player.setLoop(app.loop);
  markSpeed();
}

function players() {
  return app.heads.filter((h, i) => i === 0 || app.pairMode).map((h) => h.player);
}

function pairReady() {
  return app.pairMode && app.pair && app.pair.loaded;
}

function togglePlay() {
  if (pairReady()) {
    app.pair.toggle();
    return;
  }
  const player = app.heads[0]?.player;
  if (!player?.clip) return;
  if (player.state === 'playing' || player.starting) player.pause();
  else if (player.state === 'paused') player.resume();
  else player.play({ frame: 0 });
}

function pause() {
  for (const p of players()) if (p.state === 'playing') p.pause();
}

// One frame back or forward from the left head's frame, paused there.
function step(delta) {
  const player = app.heads[0]?.player;
  if (!player?.clip) return;
  pause();
  const last = player.clip.frame_count - 1;
  const frame = Math.min(last, Math.max(0, player.frameIndex + delta));
  if (pairReady()) app.pair.seekFraction(frame / Math.max(1, last));
  else player.seek(frame);
}

// To the previous or next phoneme's key frame of the left head, paused there; in pair mode each head goes to its
// own clip's key frame of the same phoneme index, so both stop on the sounds that differ together.
function stepKey(delta) {
  const left = app.heads[0]?.player;
  if (!left?.clip) return;
  pause();
  const k = keyFrameIndex(left.clip, left.frameIndex, delta);
  if (k < 0) return;
  if (pairReady()) {
    for (const { player } of app.heads) {
      const own = keyFrames(player.clip);
      player.seek(own[Math.min(k, own.length - 1)]);
    }
    return;
  }
  left.seek(keyFrames(left.clip)[k]);
}

function seekFromTimeline(i, frame) {
  pause();
  if (pairReady()) {
    app.pair.seekFraction(frame / Math.max(1, app.heads[i].player.clip.frame_count - 1));
    return;
  }
  app.heads[0].player.seek(frame);
}

// Dragging pauses and seeks; seeks are sent at most once per animation frame, since each one makes the server
// send a keyframe and the deltas up to the target.
function scrubTo(value) {
  if (!app.heads[0]?.player.clip) return;
  pause();
  const schedule = app.pendingSeek === null;
  app.pendingSeek = value;
  if (schedule) requestAnimationFrame(flushSeek);
}

function flushSeek() {
  const value = app.pendingSeek;
  app.pendingSeek = null;
  if (pairReady()) app.pair.seekFraction(value / kPairScrubSteps);
  else app.heads[0].player.seek(value);
}

function setSpeed(speed) {
  app.speed = speed;
  for (const h of app.heads) h.player.setSpeed(speed);
  markSpeed();
}

function markSpeed() {
  for (const b of document.querySelectorAll('[data-speed]')) {
    b.setAttribute('aria-pressed', String(Number(b.dataset.speed) === app.speed));
  }
}

function setLoop(on) {
  app.loop = on;
  ui.loop.checked = on;
  for (const h of app.heads) h.player.setLoop(on);
}

function resetView() {
  for (const h of app.heads) h.player.view.resetView();
}

function updatePlayButton() {
  const left = app.heads[0]?.player;
  const playing = players().some((p) => p.state === 'playing');
  ui.play.disabled = !left?.clip;
  ui.keyPrev.disabled = ui.keyNext.disabled = !left?.clip;
  ui.play.setAttribute('aria-label', t(playing ? 'app.pause' : 'app.play'));
  ui.play.querySelector('.play-icon').textContent = playing ? '❚❚' : '▶';
}

function scrubValueOf(index) {
  if (!pairReady()) return index;
  const last = app.heads[0].player.clip.frame_count - 1;
  return Math.round((index / Math.max(1, last)) * kPairScrubSteps);
}

function updateScrubber() {
  const clip = app.heads[0]?.player.clip;
  ui.scrubber.disabled = !clip;
  if (!clip) return;
  ui.scrubber.max = String(pairReady() ? kPairScrubSteps : clip.frame_count - 1);
  ui.scrubber.value = String(scrubValueOf(Math.max(0, app.heads[0].player.frameIndex)));
  updateReadout();
}

function updateReadout() {
  const player = app.heads[0]?.player;
  if (!player?.clip) return;
  const index = Math.max(0, player.frameIndex);
  const ms = Math.round((index / player.clip.fps) * 1000);
  ui.frameReadout.textContent = t('app.frame', { index, last: player.clip.frame_count - 1, ms });
}

// ---- parts panel ----

function buildPartsPanel(parts) {
  const rows = parts.map((part) => partRow(part, app.heads[0].player.view.opacityOf(part)));
  ui.parts.replaceChildren(...rows);
  applyI18n(ui.parts);
  onLangChange(() => labelPartRows());
  labelPartRows();
}

function partRow(part, opacity) {
  app.partSettings.set(part, { visible: true, opacity });
  const row = document.createElement('div');
  row.className = 'part-row';
  const id = `part-${part}`;
  const check = Object.assign(document.createElement('input'), { type: 'checkbox', id, checked: true });
  const label = Object.assign(document.createElement('label'), { htmlFor: id });
  label.dataset.i18n = `part.${part}`;
  const slider = Object.assign(document.createElement('input'), {
    type: 'range', min: '0', max: '1', step: '0.05', value: String(opacity),
  });
  slider.dataset.part = part;
  check.dataset.part = part;
  check.addEventListener('change', () => setPart(part, { visible: check.checked }));
  slider.addEventListener('input', () => setPart(part, { opacity: Number(slider.value) }));
  row.append(check, label, slider);
  return row;
}

function labelPartRows() {
  for (const slider of ui.parts.querySelectorAll('input[type=range]')) {
    slider.setAttribute('aria-label', t('app.opacity', { part: t(`part.${slider.dataset.part}`) }));
  }
}

function setPart(part, change) {
  const setting = Object.assign(app.partSettings.get(part), change);
  for (const h of app.heads) applyPart(h.player.view, part, setting);
}

function applyPart(view, part, { visible, opacity }) {
  view.setPartVisible(part, visible);
  view.setPartOpacity(part, opacity);
}

// ---- pair mode ----

async function setPairMode(on, pairId = null) {
  if (on === app.pairMode && !pairId) return;
  app.pairMode = on;
  document.body.classList.toggle('is-pair', on);
  ui.pairToggle.setAttribute('aria-pressed', String(on));
  ui.pairPanel.hidden = !on;
  ui.headB.hidden = !on;
  app.refit();
  if (!on) {
    if (app.pair) setExaggeration(1);
    app.pair?.stop();
    updateScrubber();
    updatePlayButton();
    return;
  }
  if (!ui.pairTextA.value) ui.pairTextA.value = ui.textInput.value.trim();
  try {
    await ensureRightPlayer();
  } catch (err) {
    app.rightReady = null;
    showMessage(t('app.headFailed', { detail: err.message }));
    return;
  }
  if (!app.pairMode) return; // toggled off again while the right head was being made
  app.pair.start();
  app.pair.setSound(ui.pairSound.value);
  updateScrubber();
  await loadLibrary();
  if (pairId) await choosePair(pairId);
}

// One right-hand player however often pair mode is toggled while it is being made.
function ensureRightPlayer() {
  app.rightReady ??= makeRightPlayer();
  return app.rightReady;
}

async function makeRightPlayer() {
  const right = await Player.create(document.getElementById('views-b'), kHeadOptions);
  new EpgGrid(document.getElementById('epg-b')).follow(right);
  app.heads.push(headOf(right, 'b'));
  watchPlayer(1);
  applyPlaybackSettings(right);
  for (const [part, setting] of app.partSettings) applyPart(right.view, part, setting);
  app.pair = new Pair(app.heads[0].player, right);
  window.fayin.pair = app.pair; // for the browser tests, beside window.fayin.players
}

// The pair list comes from the server only: without GET /api/v1/library the selector stays empty and says why.
async function loadLibrary() {
  if (app.library) return;
  try {
    app.library = await fetchLibrary();
    fillPairSelect(ui.pairSelect, app.library, t('app.pairChooseOption'));
  } catch (err) {
    ui.pairSelect.replaceChildren();
    showMessage(t('app.libraryFailed', { detail: err.message }));
  }
}

async function choosePair(id) {
  if (!id) return;
  const pair = app.library?.pairs.find((p) => p.id === id);
  if (!pair) {
    if (app.library) showMessage(t('app.noPair', { id }));
    return;
  }
  ui.pairSelect.value = id;
  ui.pairTextA.value = pair.a;
  ui.pairTextB.value = pair.b;
  const url = new URL(location.href);
  url.search = new URLSearchParams({ pair: id }).toString();
  history.replaceState(null, '', url);
  await showPair();
}

async function showPair() {
  const a = ui.pairTextA.value.trim();
  const b = ui.pairTextB.value.trim();
  if (!a || !b) {
    showMessage(t('app.pairEmpty'));
    return;
  }
  if (!app.pair) return;
  setBusy(true);
  try {
    const [clipA, clipB] = await Promise.all([loadHead(0, a), loadHead(1, b)]);
    ui.textInput.value = a;
    app.pair.setArticulator(distinguishingArticulator(clipA.phonemes, clipB.phonemes));
    showArticulator();
    ui.pairDifference.disabled = !app.pair.articulator;
    app.pair.refreshGhosts();
  } catch {
    // Shown by the player's 'error' event.
  } finally {
    setBusy(false);
    updateScrubber();
  }
}

// Names the pair's distinguishing articulator under the pair controls (its parts are orange on both heads).
function showArticulator() {
  const found = app.pair?.articulator;
  ui.pairArticulator.textContent = found
    ? t('app.lookAt', { articulator: t(`app.articulator.${found.articulator}`), a: found.a ?? '–', b: found.b ?? '–' })
    : t('app.lookAtNone');
}

// Both heads paused at the key frame of the phoneme that tells them apart (the articulator's index counts the
// phonemes without silence), each in its own clip.
function showDifference() {
  const found = app.pair?.articulator;
  if (!pairReady() || !found) return;
  pause();
  for (const { player } of app.heads.slice(0, 2)) {
    const p = player.clip.phonemes.filter((x) => x.phoneme !== 'sil')[found.index];
    if (p) player.seek(keyFrameOf(player.clip, p));
  }
}

function setExaggeration(factor) {
  if (!app.pair) return;
  app.pair.setExaggeration(factor);
  ui.pairExaggerate.value = String(factor);
  showExaggeration();
}

// 1× shows the synthesized movement; any other factor is said on both heads while it holds.
function showExaggeration() {
  const factor = app.pair?.exaggeration ?? 1;
  for (const h of ['a', 'b']) showExaggerationBadge(document.getElementById(`exaggerated-${h}`), factor, app.pairMode);
}

function camel(id) {
  return id.replace(/-(\w)/g, (_, c) => c.toUpperCase());
}
