// The phoneme timeline of a clip: one segment per phoneme across the clip's duration, width proportional to its
// duration, the phoneme under the playhead highlighted. Clicking a segment seeks to its key frame (the moment
// the articulators reach the target), which is the frame a therapist wants to pause on.

import { registerStrings, t, onLangChange } from './i18n.js';
import * as strings from '../strings/timeline.js';
import { phonemeLabel } from './phoneme_label.js';

registerStrings(strings);

const kSilence = 'sil';
const kMinGapMs = 1; // gaps shorter than this between phonemes are rounding, not silence

// clip: {fps, frame_count, duration_ms, phonemes:[{phoneme, start_ms, key_ms?, end_ms}]}.
// onSeek(frameIndex) is called when a segment is activated. Returns {setFrame(index), dispose()}.
export function createTimeline(el, clip, onSeek) {
  const segments = timelineSegments(clip.phonemes || [], clip.duration_ms);
  const root = document.createElement('div');
  root.className = 'fy-timeline';
  root.setAttribute('role', 'group');
  const track = document.createElement('div');
  track.className = 'fy-timeline-track';
  const buttons = segments.map((segment, i) => segmentButton(segment, i, clip));
  const playhead = document.createElement('div');
  playhead.className = 'fy-timeline-playhead';
  playhead.setAttribute('aria-hidden', 'true');
  track.append(...buttons, playhead);
  root.append(track, scale(clip.duration_ms));
  el.replaceChildren(root);

  const onClick = (event) => {
    const button = event.target.closest('.fy-timeline-seg');
    if (button) onSeek(seekFrame(segments[Number(button.dataset.index)], clip));
  };
  const onKey = (event) => moveFocus(event, buttons);
  track.addEventListener('click', onClick);
  track.addEventListener('keydown', onKey);

  const label = () => {
    root.setAttribute('aria-label', t('timeline.label'));
    buttons.forEach((button, i) => button.setAttribute('aria-label', segmentLabel(segments[i])));
  };
  label();
  const stopLang = onLangChange(label);

  let currentIndex = -1;
  function setFrame(index) {
    const timeMs = (index / clip.fps) * 1000;
    playhead.style.left = `${percent(Math.min(timeMs, clip.duration_ms), clip.duration_ms)}%`;
    const next = segmentAt(segments, timeMs);
    if (next === currentIndex) return;
    if (currentIndex >= 0) markCurrent(buttons[currentIndex], false);
    if (next >= 0) markCurrent(buttons[next], true);
    currentIndex = next;
  }

  function dispose() {
    stopLang();
    track.removeEventListener('click', onClick);
    track.removeEventListener('keydown', onKey);
    root.remove();
  }

  setFrame(0);
  return { setFrame, dispose };
}

// The clip's phonemes in time order with the gaps (leading and trailing silence, pauses) filled by 'sil'
// segments, so the segments tile [0, duration] and every instant has one.
export function timelineSegments(phonemes, durationMs) {
  const sorted = [...phonemes].sort((a, b) => a.start_ms - b.start_ms);
  const segments = [];
  let at = 0;
  for (const p of sorted) {
    if (p.start_ms - at >= kMinGapMs) segments.push({ phoneme: kSilence, start_ms: at, end_ms: p.start_ms });
    segments.push({ phoneme: p.phoneme, start_ms: p.start_ms, key_ms: p.key_ms, end_ms: p.end_ms });
    at = Math.max(at, p.end_ms);
  }
  if (durationMs - at >= kMinGapMs) segments.push({ phoneme: kSilence, start_ms: at, end_ms: durationMs });
  return segments;
}

function segmentButton(segment, index, clip) {
  const button = document.createElement('button');
  button.type = 'button';
  button.className = 'fy-timeline-seg';
  if (segment.phoneme === kSilence) button.classList.add('is-silence');
  button.dataset.index = String(index);
  button.style.left = `${percent(segment.start_ms, clip.duration_ms)}%`;
  button.style.width = `${percent(segment.end_ms - segment.start_ms, clip.duration_ms)}%`;
  if (segment.key_ms !== undefined) {
    // A tick at the key frame shows where a click will land.
    const key = (segment.key_ms - segment.start_ms) / Math.max(segment.end_ms - segment.start_ms, 1e-6);
    button.style.setProperty('--fy-key', `${(key * 100).toFixed(2)}%`);
    button.classList.add('has-key');
  }
  const text = document.createElement('span');
  text.className = 'fy-timeline-seg-text';
  text.textContent = phonemeLabel(segment.phoneme);
  button.append(text);
  // The internal id in the tooltip only, where it differs from what is shown.
  const id = phonemeLabel(segment.phoneme) === segment.phoneme ? '' : ` (${segment.phoneme})`;
  button.title = `${phonemeLabel(segment.phoneme)}${id} ${Math.round(segment.start_ms)}–${Math.round(segment.end_ms)} ms`;
  return button;
}

function segmentLabel(segment) {
  const vars = { phoneme: phonemeLabel(segment.phoneme), start: Math.round(segment.start_ms), end: Math.round(segment.end_ms) };
  return t(segment.phoneme === kSilence ? 'timeline.silence' : 'timeline.segment', vars);
}

function seekFrame(segment, clip) {
  const ms = segment.key_ms ?? segment.start_ms;
  const frame = Math.round((ms / 1000) * clip.fps);
  return Math.max(0, Math.min(frame, clip.frame_count - 1));
}

// The segment holding timeMs: [start, end), except that the clip's last instant belongs to the last segment.
function segmentAt(segments, timeMs) {
  for (let i = 0; i < segments.length; ++i) {
    if (timeMs >= segments[i].start_ms && timeMs < segments[i].end_ms) return i;
  }
  return segments.length > 0 && timeMs >= segments[segments.length - 1].end_ms ? segments.length - 1 : -1;
}

function markCurrent(button, on) {
  button.classList.toggle('is-current', on);
  if (on) button.setAttribute('aria-current', 'true');
  else button.removeAttribute('aria-current');
}

// Left/Right/Home/End move between segments: quicker than Tab through a long word.
function moveFocus(event, buttons) {
  const from = buttons.indexOf(document.activeElement);
  if (from < 0) return;
  const to = { ArrowLeft: from - 1, ArrowRight: from + 1, Home: 0, End: buttons.length - 1 }[event.key];
  if (to === undefined || to < 0 || to >= buttons.length) return;
  event.preventDefault();
  buttons[to].focus();
}

function scale(durationMs) {
  const row = document.createElement('div');
  row.className = 'fy-timeline-scale';
  row.setAttribute('aria-hidden', 'true');
  const start = document.createElement('span');
  start.textContent = '0';
  const end = document.createElement('span');
  end.textContent = `${Math.round(durationMs)} ms`;
  row.append(start, end);
  return row;
}

function percent(part, whole) {
  return whole > 0 ? ((part / whole) * 100).toFixed(3) : '0';
}
