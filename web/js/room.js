// A tele-rehab room (room.html, docs/rooms.md): one page for the teacher who opened it and for the child and
// parent who joined with a link. Everyone sees the same head at the same frame from the same view; the
// teacher's controls only send `control` messages, and the teacher's own heads, like everyone's, follow the
// room's echoed state (room_follow.js). Presence, a chat and the connection's status are on every screen; the
// teacher also makes and revokes invite links, marks the child's attempt as an error record, and closes the room.
//
// Where the page starts: room.html#invite=TOKEN joins with a link (POST /api/v1/rooms/join; the token stays
// in the fragment, so it reaches no server log) and then goes on as room.html?room=ID, which a reload reopens
// with the session the join gave; room.html?room=ID for the teacher; room.html alone lists the teacher's open
// rooms.

import './ui/header.js';
import './ui/markup.js';
import { t, registerStrings, applyI18n, onLangChange } from './ui/i18n.js';
import { ApiError, apiRequest, currentSession, describeError, renderSessionBar, signInUrl } from './ui/session.js';
import { clearMessage, confirmingButton, errorText, h, kStaffRoles, localDateTime, renderStaffNav, showEmptyRow, showMessage } from './ui/staff.js';
import { markedText, readableText } from './ui/analysis.js';
import { fetchLibrary, pairLabel } from './ui/library.js';
import { ClockSync, Follower, localNowMs, roomFrame } from './room_follow.js';
import { keyFrameIndex, keyFrames } from './player.js';
import { RoomChannel } from './room_channel.js';
import { fillExaggerationSelect, showExaggerationBadge } from './ui/exaggeration.js';
import * as strings from './strings/room.js';

registerStrings(strings);

const kSpeeds = [0.25, 0.5, 1];
const kViewModes = ['mid', 'front', 'side', 'both'];
const kSounds = ['left', 'right', 'both'];
const kModels = [['cm', 'room.modelCm'], ['paper', 'room.modelPaper']];
const kFps = 60;
const kReportIntervalMs = 500; // docs/rooms.md: a screen reports its frame at most twice a second
const kScrubSendMs = 100; // seeks while dragging: each one is a broadcast and a re-seek on every screen
const kMaxChat = 500;
const kShownChat = 200; // the log keeps this many lines

const $ = (id) => document.getElementById(id);
const ui = {};
const room = {
  id: null,
  info: null, // the room JSON (GET /api/v1/rooms/{id}, welcome)
  session: null,
  owner: false,
  you: null, // welcome's {member, name, as}
  members: [],
  chat: [],
  channel: null,
  follower: null,
  clock: new ClockSync(),
  library: null,
  newLinks: new Map(), // invite id → the full link, shown while this page lives (the token is shown once)
  partsBuilt: false,
  scrubbing: false,
  scrubTimer: 0,
  scrubValue: null,
  lastReported: null,
  lastSend: 0,
  retryS: null,
};

init().catch((e) => fatal(() => describeError(e)));

async function init() {
  for (const id of ['page-status', 'page-message', 'rooms-list', 'rooms-body', 'room', 'page-title', 'connection',
    'staff-nav', 'session-bar', 'ended', 'ended-reason', 'ended-links', 'waiting', 'views-a', 'views-b', 'label-a',
    'label-b', 'head-b', 'exaggerated-a', 'exaggerated-b', 'follow-message', 'sound-on', 'controls', 'load-form', 'mode-text', 'mode-pair',
    'text-fields', 'pair-fields', 'load-text', 'load-pair', 'load-text-a', 'load-text-b', 'load-model',
    'load-submit', 'load-status', 'control-message', 'play', 'scrubber', 'frame-readout', 'key-prev', 'key-next', 'loop', 'sound-group',
    'sound', 'exaggerate-group', 'exaggerate', 'parts', 'presence', 'chat-log', 'chat-form', 'chat-input', 'chat-send', 'chat-message',
    'invites-card', 'invite-child', 'invite-parent', 'invite-message', 'invites', 'mark-card', 'mark-form',
    'mark-target', 'mark-produced', 'mark-picks', 'mark-note', 'mark-submit', 'mark-status', 'mark-message',
    'close-card', 'close-room']) {
    ui[camel(id)] = $(id);
  }
  applyI18n(document);
  onLangChange(renderAll);
  ui.pageStatus.textContent = t('room.loading');
  const token = new URLSearchParams(location.hash.slice(1)).get('invite');
  if (token) return joinWithLink(token);
  const id = new URLSearchParams(location.search).get('room');
  if (id) return openRoom(id);
  return listRooms();
}

// ---- where the page starts ----

async function joinWithLink(token) {
  ui.pageStatus.textContent = t('room.joining');
  let answer;
  try {
    answer = await apiRequest('/api/v1/rooms/join', { method: 'POST', body: { token } });
  } catch (e) {
    if (e instanceof ApiError && e.status === 404) return fatal(() => t('room.badLink'));
    return fatal(() => errorText(e));
  }
  // The token leaves the address bar and the history: a reload reopens the room with the session the join gave.
  history.replaceState(null, '', `/room.html?room=${encodeURIComponent(answer.room.id)}`);
  const session = await currentSession();
  await startRoom(answer.room, session, answer.as);
}

async function openRoom(id) {
  const session = await currentSession();
  if (!session) {
    return fatal(() => [t('room.signedOut'), h('a', { href: signInUrl() }, t('room.signIn')), '.']);
  }
  let info;
  try {
    info = (await apiRequest(`/api/v1/rooms/${encodeURIComponent(id)}`)).room;
  } catch (e) {
    if (e instanceof ApiError && [403, 404].includes(e.status)) return fatal(() => t('room.noRoom'));
    return fatal(() => errorText(e));
  }
  await startRoom(info, session, null);
}

async function listRooms() {
  const session = await currentSession();
  if (!session || !kStaffRoles.includes(session.user.role)) return fatal(() => t('room.needLink'));
  showStaffHeader(session);
  const { rooms } = await apiRequest('/api/v1/rooms');
  ui.pageStatus.hidden = true;
  ui.roomsList.hidden = false;
  const render = () => {
    if (!rooms.length) {
      showEmptyRow(ui.roomsBody, t('room.noRooms'));
      return;
    }
    ui.roomsBody.replaceChildren(...rooms.map((r) => h('tr', { dataset: { roomId: String(r.id) } },
      h('td', { className: 'account-name' }, r.child?.pseudonym ?? ''),
      h('td', { className: 'account-time' }, localDateTime(r.opened_s)),
      h('td', {}, h('a', { className: 'account-button', href: `/room.html?room=${encodeURIComponent(r.id)}` }, t('room.enter'))))));
  };
  render();
  onLangChange(render);
  document.body.dataset.ready = 'true';
}

function showStaffHeader(session) {
  renderSessionBar(ui.sessionBar, session);
  renderStaffNav(ui.staffNav, session, '/room.html');
}

function fatal(render) {
  ui.pageStatus.hidden = true;
  ui.room.hidden = true;
  showMessage(ui.pageMessage, render);
  document.body.dataset.ready = 'true';
}

// ---- the room ----

async function startRoom(info, session, as) {
  room.id = info.id;
  room.info = info;
  room.session = session;
  room.owner = Boolean(session && info.owner && session.user.id === info.owner.id);
  room.you = { as: as ?? (room.owner ? 'owner' : session?.user.role) };
  const staff = session && kStaffRoles.includes(session.user.role);
  if (staff) showStaffHeader(session);
  document.body.classList.toggle('room--owner', room.owner);
  document.body.classList.toggle('room--follower', !room.owner);
  document.body.classList.toggle('room--child', room.you.as === 'child');
  ui.controls.hidden = !room.owner;
  ui.invitesCard.hidden = !room.owner;
  ui.markCard.hidden = !room.owner;
  ui.closeCard.hidden = !room.owner;
  ui.soundOn.hidden = room.owner;
  ui.pageStatus.hidden = true;
  ui.room.hidden = false;
  renderTitle();

  room.follower = new Follower([ui.viewsA, ui.viewsB], room.clock, { fps: kFps });
  room.follower.addEventListener('applied', onApplied);
  room.follower.addEventListener('loaded', () => {
    clearMessage(ui.followMessage);
    buildParts();
  });
  room.follower.addEventListener('error', (e) => {
    showMessage(ui.followMessage, () => t('room.followFailed', { detail: e.detail.detail || e.detail.error }));
  });
  exposeForTests();
  wireRoom();
  if (room.owner) {
    wireControls();
    renderInvites();
  }
  room.channel = new RoomChannel(room.id, room.clock);
  wireChannel(room.channel);
  room.channel.connect();
  setInterval(report, kReportIntervalMs);
  try {
    await room.follower.prepare('default');
    buildParts();
    for (const p of room.follower.players) watchPlayer(p);
  } catch (e) {
    showMessage(ui.followMessage, () => t('room.followFailed', { detail: e.message }));
  }
  if (room.owner) loadLibrary();
}

function wireChannel(channel) {
  channel.addEventListener('status', (e) => {
    room.retryS = e.detail.retryInMs === null ? null : Math.max(1, Math.round(e.detail.retryInMs / 1000));
    renderConnection();
  });
  channel.addEventListener('welcome', (e) => {
    const m = e.detail;
    room.you = m.you || room.you;
    if (m.room) room.info = { ...room.info, ...m.room };
    room.members = m.members || [];
    room.chat = (m.chat || []).slice(-kShownChat);
    renderTitle();
    renderPresence();
    renderChat();
    if (room.owner) renderInvites();
    room.follower.apply(m.state);
    document.body.dataset.ready = 'true';
  });
  channel.addEventListener('state', (e) => room.follower.apply(e.detail.state));
  channel.addEventListener('presence', (e) => {
    room.members = e.detail.members || [];
    renderPresence();
  });
  channel.addEventListener('chat', (e) => {
    room.chat.push(e.detail);
    if (room.chat.length > kShownChat) room.chat.shift();
    renderChat();
  });
  // The controls (and their message box) are the owner's; a follower's refusals (a chat sent too fast) show
  // beside the chat.
  channel.addEventListener('error', (e) => {
    const box = room.owner && e.detail.error !== 'rate_limited' ? ui.controlMessage : ui.chatMessage;
    showMessage(box, () => t('room.refused', { detail: e.detail.detail || e.detail.error }));
  });
  channel.addEventListener('ended', (e) => showEnded(e.detail.reason));
}

function wireRoom() {
  ui.chatForm.addEventListener('submit', sendChat);
  ui.soundOn.addEventListener('click', () => {
    // A tablet lets a page make sound only after a touch: this is that touch.
    for (const p of room.follower.players) p.audio.unlock();
    ui.soundOn.hidden = true;
  });
}

// window.fayin.room: what the browser tests read (and people debugging a room in the console).
function exposeForTests() {
  window.fayin = window.fayin || { players: [] };
  window.fayin.room = {
    get id() { return room.id; },
    get owner() { return room.owner; },
    get you() { return room.you; },
    get state() { return room.follower.state; },
    get appliedSeq() { return room.follower.appliedSeq; },
    get seq() { return room.channel?.lastSeq ?? -1; },
    get offsetMs() { return room.clock.offsetMs; },
    get rttMs() { return room.clock.rttMs; },
    get players() { return room.follower.active; },
    get pair() { return room.follower.pair; },
    get status() { return room.channel?.status ?? 'idle'; },
    get endedReason() { return room.channel?.endedReason ?? null; },
    get welcomes() { return room.channel?.welcomes ?? 0; },
    get connections() { return room.channel?.connections ?? 0; },
    get resyncs() { return room.follower.resyncs; },
    get members() { return room.members; },
    get chat() { return room.chat; },
    get channel() { return room.channel; },
    get follower() { return room.follower; },
    // One reading of this screen: the server time it was taken at, each active head's drawn and expected frame,
    // clip ids, view mode, the cameras of the views shown, and which parts are visible.
    sample() {
      const f = room.follower;
      const serverNow = room.clock.serverNow(localNowMs());
      const players = f.active.filter((p) => p.clip);
      return {
        serverNow,
        seq: f.appliedSeq,
        drawn: players.map((p) => p.frameIndex),
        // The newest frame the stream delivered and decoded: what the next animation frame draws.
        decoded: players.map((p) => p.decoder?.index ?? -1),
        framesDrawn: players.map((p) => p.stats.framesDrawn),
        resyncs: f.resyncs,
        expected: f.expectedFrames(serverNow),
        states: players.map((p) => p.state),
        clipIds: players.map((p) => p.clip.id),
        view: ui.viewsA.dataset.view ?? null,
        cameras: players.map((p) => p.view.views.filter((v) => v.canvas.offsetParent !== null).map((v) => ({
          name: v.name, position: v.camera.position.toArray(), quaternion: v.camera.quaternion.toArray(),
        }))),
        parts: Object.fromEntries((f.players[0]?.view.parts ?? []).map((part) => [part, f.players[0].view.mesh(part).visible])),
        muted: players.map((p) => p.muted),
      };
    },
  };
}

function watchPlayer(player) {
  if (player.roomWatched) return;
  player.roomWatched = true;
  player.addEventListener('frame', () => { if (player === room.follower.players[0]) renderFrame(); });
  player.addEventListener('state', renderTransport);
}

function onApplied() {
  for (const p of room.follower.players) watchPlayer(p);
  const state = room.follower.state;
  const hasClip = Boolean(state?.clips?.length);
  ui.waiting.hidden = hasClip;
  ui.headB.hidden = !(state?.clips?.length === 2);
  renderLabels();
  renderTransport();
  renderLook();
  renderMarkForm();
}

// ---- what every screen shows ----

function renderAll() {
  renderTitle();
  renderConnection();
  renderPresence();
  renderChat();
  renderLabels();
  renderTransport();
  renderLook();
  renderParts();
  renderInvites();
  renderMarkForm();
  if (room.owner) {
    renderSoundOptions();
    ui.loadModel.replaceChildren(...kModels.map(([value, key]) => new Option(t(key), value, false, value === ui.loadModel.value)));
  }
  if (room.library) fillPairs();
  if (room.channel?.status === 'ended') showEnded(room.channel.endedReason);
}

function renderTitle() {
  const name = room.info?.child?.pseudonym;
  ui.pageTitle.textContent = name ? t('room.titleOf', { name }) : t('room.title');
  document.title = `fayin · ${name ? t('room.titleOf', { name }) : t('room.title')}`;
}

function renderConnection() {
  const status = room.channel?.status ?? 'idle';
  ui.connection.dataset.status = status;
  const retry = room.retryS;
  ui.connection.textContent = status === 'reconnecting' && retry ? t('room.status.reconnectingIn', { s: retry })
    : t(`room.status.${status}`);
}

function asName(as) {
  const key = `room.as.${as}`;
  const text = t(key);
  return text === key ? String(as ?? '') : text;
}

function renderPresence() {
  if (!room.members.length) {
    ui.presence.replaceChildren(h('li', { className: 'account-empty' }, t('room.nobody')));
    return;
  }
  ui.presence.replaceChildren(...room.members.map((m) => {
    const me = room.you?.member !== undefined && m.member === room.you.member;
    return h('li', { className: `room-member${m.connected ? ' is-connected' : ''}`,
                     dataset: { member: String(m.member), as: String(m.as), connected: String(Boolean(m.connected)) } },
      h('span', { className: 'room-dot', 'aria-hidden': 'true' }),
      h('span', { className: 'room-member-name' }, m.name, me ? ` ${t('room.you')}` : ''),
      h('span', { className: 'room-member-as' }, asName(m.as)),
      h('span', { className: 'room-member-state' }, t(m.connected ? 'room.connected' : 'room.away'),
        Number.isInteger(m.frame) && m.frame >= 0 ? ` · ${t('room.atFrame', { frame: m.frame })}` : ''));
  }));
}

function renderChat() {
  const stick = ui.chatLog.scrollTop + ui.chatLog.clientHeight >= ui.chatLog.scrollHeight - 8;
  if (!room.chat.length) {
    ui.chatLog.replaceChildren(h('li', { className: 'account-empty' }, t('room.chatEmpty')));
    return;
  }
  ui.chatLog.replaceChildren(...room.chat.map((c) => h('li', { className: 'room-chat-line', dataset: { as: String(c.from?.as ?? '') } },
    h('span', { className: 'room-chat-who' }, `${c.from?.name ?? ''} (${asName(c.from?.as)})`),
    h('time', { className: 'room-chat-time', dateTime: new Date(c.at_ms).toISOString() }, clockTime(c.at_ms)),
    h('span', { className: 'room-chat-text' }, c.text))));
  if (stick) ui.chatLog.scrollTop = ui.chatLog.scrollHeight;
}

function clockTime(ms) {
  const d = new Date(ms);
  return `${String(d.getHours()).padStart(2, '0')}:${String(d.getMinutes()).padStart(2, '0')}`;
}

function sendChat(e) {
  e.preventDefault();
  const text = ui.chatInput.value.trim();
  if (!text) return;
  if ([...text].length > kMaxChat) {
    showMessage(ui.chatMessage, () => t('room.chatTooLong'));
    return;
  }
  if (!room.channel.send({ type: 'chat', text })) {
    showMessage(ui.chatMessage, () => t('room.notConnected'));
    return;
  }
  clearMessage(ui.chatMessage);
  ui.chatInput.value = '';
}

function renderLabels() {
  const clips = room.follower?.state?.clips ?? [];
  [ui.labelA, ui.labelB].forEach((el, i) => {
    const clip = clips[i];
    el.replaceChildren(...(clip ? [h('span', { className: 'room-head-text', lang: 'zh-CN' }, markedText(clip.text))] : []));
  });
}

// The report: the frame this screen draws, for the teacher's presence list (only when it changed).
function report() {
  const frame = room.follower?.drawnFrame ?? -1;
  if (frame < 0 || frame === room.lastReported || !room.channel?.open) return;
  if (room.channel.send({ type: 'report', frame })) room.lastReported = frame;
}

function showEnded(reason) {
  room.follower?.freeze();
  ui.ended.hidden = false;
  ui.ended.dataset.reason = reason;
  const key = `room.ended.${reason}`;
  ui.endedReason.textContent = t(key) === key ? `${t('room.status.ended')} (${reason})` : t(key);
  const links = [];
  if (reason === 'session_ended' && room.owner) {
    const back = `${location.pathname}${location.search}`;
    links.push(h('a', { className: 'account-button', href: `/signin.html?next=${encodeURIComponent(back)}` }, t('room.signInAgain')));
  }
  if (room.owner && room.info?.child?.id !== undefined) {
    links.push(h('a', { className: 'account-button', href: `/record.html?child=${encodeURIComponent(room.info.child.id)}` }, t('room.backToChild')));
  }
  ui.endedLinks.replaceChildren(...links);
  document.body.classList.add('room--ended');
  for (const el of [ui.chatInput, ui.chatSend]) el.disabled = true;
  ui.controls.querySelectorAll('button, input, select').forEach((el) => { el.disabled = true; });
  for (const el of [ui.inviteChild, ui.inviteParent, ui.markSubmit, ui.closeRoom]) el.disabled = true;
  renderConnection();
}

// ---- the teacher's controls ----

function control(action, fields = {}) {
  if (!room.channel?.send({ type: 'control', action, ...fields })) {
    showMessage(ui.controlMessage, () => t('room.notConnected'));
    return false;
  }
  clearMessage(ui.controlMessage);
  return true;
}

const kScrubKeys = new Set(['ArrowLeft', 'ArrowRight', 'ArrowUp', 'ArrowDown', 'Home', 'End', 'PageUp', 'PageDown']);

function wireControls() {
  ui.loadModel.replaceChildren(...kModels.map(([value, key]) => new Option(t(key), value)));
  for (const radio of [ui.modeText, ui.modePair]) radio.addEventListener('change', renderMode);
  ui.loadPair.addEventListener('change', () => {
    const pair = room.library?.pairs.find((p) => p.id === ui.loadPair.value);
    if (!pair) return;
    ui.loadTextA.value = pair.a;
    ui.loadTextB.value = pair.b;
  });
  ui.loadForm.addEventListener('submit', loadClips);
  ui.play.addEventListener('click', () => {
    const state = room.follower.state;
    if (!state?.clips?.length) return;
    control(playingNow(state) ? 'pause' : 'play');
  });
  ui.keyPrev.addEventListener('click', () => stepKey(-1));
  ui.keyNext.addEventListener('click', () => stepKey(1));
  ui.scrubber.addEventListener('pointerdown', startScrub);
  // Only keys that move the slider scrub (Tab past it must not pause the room).
  ui.scrubber.addEventListener('keydown', (e) => { if (kScrubKeys.has(e.key)) startScrub(); });
  ui.scrubber.addEventListener('blur', endScrub);
  ui.scrubber.addEventListener('input', () => scrubTo(Number(ui.scrubber.value)));
  for (const end of ['change', 'pointerup', 'pointercancel']) ui.scrubber.addEventListener(end, endScrub);
  for (const b of document.querySelectorAll('[data-speed]')) {
    b.addEventListener('click', () => control('speed', { speed: Number(b.dataset.speed) }));
  }
  ui.loop.addEventListener('change', () => control('loop', { on: ui.loop.checked }));
  for (const b of document.querySelectorAll('[data-view-mode]')) {
    b.addEventListener('click', () => control('view', { view: b.dataset.viewMode }));
  }
  ui.sound.addEventListener('change', () => control('sound', { sound: ui.sound.value }));
  fillExaggerationSelect(ui.exaggerate);
  ui.exaggerate.addEventListener('change', () => control('exaggerate', { factor: Number(ui.exaggerate.value) }));
  ui.inviteChild.addEventListener('click', () => invite('child'));
  ui.inviteParent.addEventListener('click', () => invite('parent'));
  ui.markForm.addEventListener('submit', markAttempt);
  confirmingButton(ui.closeRoom, { key: 'room.close', armedKey: 'room.closeArmed', action: closeRoom });
  renderMode();
  renderSoundOptions();
}

function renderMode() {
  const pair = ui.modePair.checked;
  ui.textFields.hidden = pair;
  ui.pairFields.hidden = !pair;
}

async function loadLibrary() {
  try {
    room.library = await fetchLibrary();
    fillPairs();
  } catch (e) {
    showMessage(ui.controlMessage, () => t('room.libraryFailed', { detail: e.message }));
  }
}

function fillPairs() {
  const chosen = ui.loadPair.value;
  ui.loadPair.replaceChildren(new Option(t('room.pairChoose'), ''), ...room.library.pairs.map((p) =>
    new Option(p.contrast ? `${pairLabel(p)} — ${p.contrast}` : pairLabel(p), p.id, false, p.id === chosen)));
}

// The clips are made (or found) first, so the room's state can name them by id; every screen then loads the
// same clips by text, model and speaker, which gives the same ids.
async function loadClips(e) {
  e.preventDefault();
  const pair = ui.modePair.checked;
  const texts = pair ? [ui.loadTextA.value.trim(), ui.loadTextB.value.trim()] : [ui.loadText.value.trim()];
  if (texts.some((x) => !x)) {
    showMessage(ui.controlMessage, () => t(pair ? 'room.needPair' : 'room.needText'));
    return;
  }
  const model = ui.loadModel.value;
  const speaker = 'default';
  ui.loadSubmit.disabled = true;
  ui.loadStatus.textContent = t('room.showing');
  try {
    const clips = await Promise.all(texts.map((text) =>
      apiRequest('/api/v1/clips', { method: 'POST', body: { text, model, speaker, fps: kFps } })));
    control('load', {
      clips: clips.map((c, i) => ({ id: c.id, text: texts[i], frames: c.frame_count, fps: c.fps })),
      model, speaker,
    });
  } catch (err) {
    showMessage(ui.controlMessage, () => errorText(err));
  } finally {
    ui.loadSubmit.disabled = room.channel?.status === 'ended';
    ui.loadStatus.textContent = '';
  }
}

// Everyone to the previous or next phoneme key frame of the first clip (the second of a pair follows at the same
// share of its length, as the room does), paused there.
function stepKey(delta) {
  const player = room.follower?.players?.[0];
  if (!player?.clip) return;
  const k = keyFrameIndex(player.clip, player.frameIndex, delta);
  if (k < 0) return;
  if (room.follower.state?.playing) control('pause');
  control('seek', { frame: keyFrames(player.clip)[k] });
}

function startScrub() {
  if (room.scrubbing) return;
  room.scrubbing = true;
  if (room.follower.state?.playing) control('pause');
}

function scrubTo(value) {
  room.scrubValue = value;
  renderReadout(value);
  if (room.scrubTimer) return;
  const waitMs = Math.max(0, kScrubSendMs - (performance.now() - room.lastSend));
  room.scrubTimer = setTimeout(flushScrub, waitMs);
}

function flushScrub() {
  room.scrubTimer = 0;
  if (room.scrubValue === null) return;
  room.lastSend = performance.now();
  control('seek', { frame: room.scrubValue });
  room.scrubValue = null;
}

function endScrub() {
  if (!room.scrubbing) return;
  room.scrubbing = false;
  if (room.scrubTimer) {
    clearTimeout(room.scrubTimer);
    flushScrub();
  }
}

// Playing and not yet held on the last frame: a clip that ended without loop counts as stopped, so the button
// offers play (which the server starts again from frame 0).
function playingNow(state) {
  const clip = state?.clips?.[0];
  if (!state?.playing || !clip) return false;
  return state.loop || roomFrame(state, room.clock.serverNow(localNowMs())) < clip.frames - 1;
}

function renderTransport() {
  if (!room.owner || !ui.play) return;
  const state = room.follower?.state;
  const clip = state?.clips?.[0];
  const ended = room.channel?.status === 'ended';
  ui.play.disabled = !clip || ended;
  ui.scrubber.disabled = !clip || ended;
  ui.keyPrev.disabled = ui.keyNext.disabled = !clip || ended;
  const playing = playingNow(state);
  ui.play.textContent = t(playing ? 'room.pause' : 'room.play');
  ui.play.setAttribute('aria-pressed', String(playing));
  if (clip) ui.scrubber.max = String(clip.frames - 1);
  for (const b of document.querySelectorAll('[data-speed]')) {
    b.setAttribute('aria-pressed', String(Number(b.dataset.speed) === state?.speed));
  }
  ui.loop.checked = Boolean(state?.loop);
  renderFrame();
}

function renderFrame() {
  if (!room.owner || room.scrubbing) return;
  const state = room.follower?.state;
  if (!state?.clips?.length) {
    ui.frameReadout.textContent = '';
    return;
  }
  const drawn = room.follower.drawnFrame;
  const frame = drawn >= 0 ? drawn : state.frame;
  ui.scrubber.value = String(frame);
  renderReadout(frame);
}

function renderReadout(frame) {
  const clip = room.follower?.state?.clips?.[0];
  if (!clip) return;
  ui.frameReadout.textContent = t('room.frameOf', { index: frame, last: clip.frames - 1 });
}

function renderLook() {
  const state = room.follower?.state;
  const view = state?.view ?? 'mid';
  for (const b of document.querySelectorAll('[data-view-mode]')) {
    b.setAttribute('aria-pressed', String(b.dataset.viewMode === view));
    b.textContent = t(`room.view${b.dataset.viewMode[0].toUpperCase()}${b.dataset.viewMode.slice(1)}`);
  }
  const pair = state?.clips?.length === 2;
  if (ui.soundGroup) ui.soundGroup.hidden = !pair;
  if (ui.sound && state?.sound) ui.sound.value = state.sound;
  // The exaggeration applies to a pair only (room_follow.js): every screen's heads say it while it is not 1×.
  const factor = state?.exaggeration ?? 1;
  ui.exaggerateGroup.hidden = !pair;
  ui.exaggerate.value = String(factor);
  for (const badge of [ui.exaggeratedA, ui.exaggeratedB]) showExaggerationBadge(badge, factor, pair);
  renderParts();
}

function renderSoundOptions() {
  const value = ui.sound.value || 'left';
  ui.sound.replaceChildren(...kSounds.map((s) => new Option(t(`room.sound${s[0].toUpperCase()}${s.slice(1)}`), s, false, s === value)));
}

// The parts checkboxes come from the head itself (its glb's parts), so they are made once it is loaded.
function buildParts() {
  const player = room.follower?.players[0];
  if (!room.owner || room.partsBuilt || !player) return;
  room.partsBuilt = true;
  ui.parts.replaceChildren(h('legend', {}, t('room.parts')), ...player.view.parts.map((part) => {
    const id = `part-${part}`;
    const check = h('input', { type: 'checkbox', id, checked: true, dataset: { part } });
    check.addEventListener('change', () => {
      const parts = Object.fromEntries(player.view.parts.map((p) => [p, room.follower.state?.parts?.[p] ?? true]));
      parts[part] = check.checked;
      control('parts', { parts });
    });
    return h('div', { className: 'room-part' }, check, h('label', { for: id, dataset: { part } }, partName(part)));
  }));
  renderParts();
}

function partName(part) {
  const key = `room.part.${part}`;
  return t(key) === key ? part : t(key);
}

function renderParts() {
  if (!room.partsBuilt) return;
  const parts = room.follower?.state?.parts ?? {};
  ui.parts.querySelector('legend').textContent = t('room.parts');
  for (const check of ui.parts.querySelectorAll('input[data-part]')) check.checked = parts[check.dataset.part] ?? true;
  for (const label of ui.parts.querySelectorAll('label[data-part]')) label.textContent = partName(label.dataset.part);
}

// ---- invites ----

async function invite(as) {
  const button = as === 'child' ? ui.inviteChild : ui.inviteParent;
  button.disabled = true;
  try {
    const answer = await apiRequest(`/api/v1/rooms/${encodeURIComponent(room.id)}/invites`, { method: 'POST', body: { as } });
    room.newLinks.set(answer.invite.id, new URL(answer.link, location.origin).href);
    clearMessage(ui.inviteMessage);
    await refreshRoom();
  } catch (e) {
    showMessage(ui.inviteMessage, () => errorText(e));
  } finally {
    button.disabled = room.channel?.status === 'ended';
  }
}

async function refreshRoom() {
  const { room: info } = await apiRequest(`/api/v1/rooms/${encodeURIComponent(room.id)}`);
  room.info = info;
  renderInvites();
}

function renderInvites() {
  if (!room.owner || !ui.invites) return;
  const invites = room.info?.invites ?? [];
  if (!invites.length) {
    ui.invites.replaceChildren(h('li', { className: 'account-empty' }, t('room.noInvites')));
    return;
  }
  ui.invites.replaceChildren(...invites.map((inv) => {
    const link = room.newLinks.get(inv.id);
    const revoke = h('button', { type: 'button', className: 'room-revoke', dataset: { invite: String(inv.id) } }, t('room.revoke'));
    revoke.addEventListener('click', () => revokeInvite(inv, revoke));
    const item = h('li', { className: 'room-invite', dataset: { invite: String(inv.id), as: inv.as } },
      h('span', { className: 'room-invite-as' }, t('room.linkOf', { as: asName(inv.as) })),
      h('span', { className: 'account-hint' }, t('room.createdAt', { at: localDateTime(inv.created_s) }), ' · ',
        t(inv.joined ? 'room.joined' : 'room.notJoined')));
    if (link) {
      const input = h('input', { type: 'text', readOnly: true, value: link, className: 'room-link',
                                 'aria-label': t('room.linkOf', { as: asName(inv.as) }) });
      const copy = h('button', { type: 'button', className: 'room-copy' }, t('room.copy'));
      copy.addEventListener('click', () => copyLink(input, copy));
      item.append(h('div', { className: 'room-link-row' }, input, copy));
    }
    item.append(revoke);
    return item;
  }));
}

async function copyLink(input, button) {
  try {
    await navigator.clipboard.writeText(input.value);
    button.textContent = t('room.copied');
  } catch {
    input.select();
    showMessage(ui.inviteMessage, () => t('room.copyFailed'));
  }
}

async function revokeInvite(inv, button) {
  button.disabled = true;
  try {
    await apiRequest(`/api/v1/rooms/${encodeURIComponent(room.id)}/invites/${encodeURIComponent(inv.id)}`, { method: 'DELETE' });
    room.newLinks.delete(inv.id);
    showMessage(ui.inviteMessage, () => t('room.revoked', { as: asName(inv.as) }));
    ui.inviteMessage.classList.replace('account-message', 'account-status');
    await refreshRoom();
  } catch (e) {
    ui.inviteMessage.classList.replace('account-status', 'account-message');
    showMessage(ui.inviteMessage, () => errorText(e));
    button.disabled = false;
  }
}

// ---- marking the attempt ----

function renderMarkForm() {
  if (!room.owner || !ui.markTarget) return;
  const texts = (room.follower?.state?.clips ?? []).map((c) => c.text);
  const chosen = ui.markTarget.value;
  ui.markTarget.replaceChildren(...texts.map((x) => new Option(markedText(x), x, false, x === chosen)));
  const target = ui.markTarget.value;
  // One press for the usual answers: right, or heard as the pair's other text.
  ui.markPicks.replaceChildren(...texts.map((x) => {
    const b = h('button', { type: 'button', className: 'room-pick', dataset: { produced: x } },
      x === target ? `${markedText(x)} (${t('room.markRight')})` : markedText(x));
    b.addEventListener('click', () => { ui.markProduced.value = x; });
    return b;
  }));
  ui.markSubmit.disabled = !texts.length || room.channel?.status === 'ended';
  if (!ui.markTarget.dataset.wired) {
    ui.markTarget.dataset.wired = 'true';
    ui.markTarget.addEventListener('change', renderMarkForm);
  }
}

async function markAttempt(e) {
  e.preventDefault();
  const target = ui.markTarget.value;
  const produced = ui.markProduced.value.trim();
  if (!target || !produced) {
    showMessage(ui.markMessage, () => t('room.markNeed'));
    (target ? ui.markProduced : ui.markTarget).focus();
    return;
  }
  ui.markSubmit.disabled = true;
  clearMessage(ui.markStatus);
  try {
    const body = { target, produced };
    const note = ui.markNote.value.trim();
    if (note) body.note = note;
    const { record } = await apiRequest(`/api/v1/children/${encodeURIComponent(room.info.child.id)}/records`, { method: 'POST', body });
    clearMessage(ui.markMessage);
    ui.markStatus.dataset.recordId = String(record.id);
    showMessage(ui.markStatus, () => (record.kinds?.length
      ? t('room.markSaved', { target: readableText(record.target, record.target_hanzi), produced: readableText(record.produced, record.produced_hanzi) })
      : t('room.markSavedRight', { target: readableText(record.target, record.target_hanzi) })));
    ui.markProduced.value = '';
    ui.markNote.value = '';
  } catch (err) {
    showMessage(ui.markMessage, () => errorText(err));
  } finally {
    ui.markSubmit.disabled = room.channel?.status === 'ended';
  }
}

// ---- closing ----

async function closeRoom() {
  try {
    await apiRequest(`/api/v1/rooms/${encodeURIComponent(room.id)}`, { method: 'DELETE' });
    // The room's own `closed` says the same on the socket; this also covers a socket that is down just now.
    room.channel.end('closed');
  } catch (e) {
    showMessage(ui.controlMessage, () => errorText(e));
  }
}

function camel(id) {
  return id.replace(/-(\w)/g, (_, c) => c.toUpperCase());
}
