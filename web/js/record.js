// One child's page (record.html?child=ID): details (editable) and consent; the error records with a form to
// record an attempt (and its WAV), delete one, play its recording; the analysis (heatmap, fallible texts,
// confusable pairs) and the weekly trends; assignments with their progress, a drill proposed from the errors;
// child codes; export as JSON and erasure after typing the pseudonym. Every answer of the server that refuses
// something is shown as it came (its `detail`).

import { t, registerStrings, applyI18n, wireLanguageToggle } from './ui/i18n.js';
import { ApiError, apiRequest, describeError, renderSessionBar, requireSession } from './ui/session.js';
import {
  clearMessage, confirmingButton, errorText, h, hearingName, kHearings, kStaffRoles, localDate, localDateTime,
  renderStaffNav, showMessage, userName,
} from './ui/staff.js';
import { createAnalysisPanel, markedText } from './ui/analysis.js';
import { createTrendsPanel } from './ui/trends.js';

registerStrings({
  en: {
    'record.title': 'Child',
    'record.titleOf': 'Child: {name}',
    'record.noChild': 'Open this page from the list of children (record.html?child=ID).',
    'record.notFound': 'There is no such child, or it is not one of yours.',
    'record.sections': 'Sections',
    'record.details': 'Details',
    'record.records': 'Error records',
    'record.analysis': 'Analysis',
    'record.trends': 'Trends',
    'record.assignments': 'Assignments',
    'record.codes': 'Child code',
    'record.data': 'Export and erase',
    'record.pseudonym': 'Pseudonym',
    'record.birthYear': 'Birth year',
    'record.hearing': 'Hearing',
    'record.notes': 'Notes',
    'record.teachers': 'Teachers',
    'record.login': 'Device sign-in name',
    'record.consent': 'Consent',
    'record.consentText': 'Given by the {by} on {date}; recorded by {who} at {at}.',
    'record.edit': 'Edit details',
    'record.save': 'Save',
    'record.saving': 'Saving…',
    'record.cancel': 'Cancel',
    'record.recordTitle': 'Record an attempt',
    'record.target': 'Target',
    'record.targetPlaceholder': 'zhi1, zhī or 知',
    'record.produced': 'What was heard',
    'record.producedPlaceholder': 'zi1, zī or 资',
    'record.date': 'Date',
    'record.textHint': 'Pinyin with tone marks or numbers, or Hanzi; both texts with the same number of syllables. The same text twice records a correct attempt.',
    'record.note': 'Note',
    'record.audio': 'Recording of the attempt (optional)',
    'record.audioHint': 'A WAV file of at most 1,000,000 bytes (about 30 s of 16 kHz mono).',
    'record.audioOk': '{name}: {bytes} bytes, WAV.',
    'record.audioTooBig': '{name} is {bytes} bytes: at most 1,000,000 bytes can be stored. Record a shorter attempt, or at 16 kHz mono.',
    'record.audioType': '{name} is not a WAV file (.wav). Other formats (MP3, M4A, …) cannot be stored.',
    'record.audioHeader': '{name} does not start like a WAV file (RIFF … WAVE).',
    'record.audioEmpty': '{name} is empty.',
    'record.submit': 'Save the record',
    'record.missing': 'Type the target and what was heard.',
    'record.saved': 'Saved: {target} heard as {produced}.',
    'record.savedCorrect': 'Saved: {target}, heard right.',
    'record.savedAudioFailed': 'The record was saved, but its recording was refused:',
    'record.uploading': 'Uploading the recording…',
    'record.kinds': 'Errors',
    'record.correct': 'correct',
    'record.audioCol': 'Recording',
    'record.actions': 'Actions',
    'record.play': 'Play',
    'record.playLabel': 'Play the recording of {date}, {target}',
    'record.noAudio': '–',
    'record.bytes': '{n} bytes',
    'record.delete': 'Delete',
    'record.deleteArmed': 'Delete? Press again',
    'record.noRecords': 'No records yet.',
    'record.drill': 'Drill',
    'record.due': 'Due date',
    'record.assign': 'Assign',
    'record.noDrills': 'no drills yet: make one first',
    'record.propose': 'Propose a drill from the errors',
    'record.newDrill': 'New drill',
    'record.plays': 'Plays',
    'record.itemsPlayed': 'Items played',
    'record.completed': 'Completed',
    'record.open': 'not yet',
    'record.overdue': 'overdue',
    'record.noAssignments': 'No assignments yet.',
    'record.assigned': '{drill} assigned, due {date}.',
    'record.needDrill': 'Choose a drill and a due date.',
    'record.codesNote': 'A code signs the child’s tablet in (child mode, /child.html) without a password. It works on several devices for 14 days.',
    'record.issue': 'Issue a code',
    'record.revoke': 'Revoke all codes and sign out the devices',
    'record.revokeArmed': 'Sign out every device of this child? Press again',
    'record.revoked': 'Codes revoked: {n}. The child’s devices are signed out.',
    'record.codeTitle': 'Child code',
    'record.codeOnce': 'Shown only now: write it down or type it on the child’s tablet. It cannot be read again later.',
    'record.codeExpires': 'Valid until {at}, on as many devices as needed.',
    'record.codeDone': 'Done',
    'record.reportNote': 'A progress report to print or keep as PDF: the analysis, the weekly trend, the assignments and each drill’s pictures.',
    'record.report': 'Printable report',
    'record.exportNote': 'Everything stored about the child as one JSON file (recordings included), e.g. for the parents.',
    'record.export': 'Download all data (JSON)',
    'record.exported': 'Downloaded {file}.',
    'record.eraseTitle': 'Erase the child',
    'record.eraseNote': 'Deletes the child and every record, recording, assignment and code for good. This cannot be undone.',
    'record.eraseLabel': 'Type the pseudonym “{name}” to confirm',
    'record.erase': 'Erase for good',
    'record.room': 'Live room',
    'record.roomNote': 'Show the head to the child (and a parent) at home, in step with your screen.',
    'record.openRoom': 'Open a room',
    'record.enterRoom': 'Enter the open room ({at})',
  },
  zh: {
    'record.title': '儿童',
    'record.titleOf': '儿童：{name}',
    'record.noChild': '请从儿童列表打开此页面（record.html?child=编号）。',
    'record.notFound': '没有这个儿童，或者不是您负责的儿童。',
    'record.sections': '各部分',
    'record.details': '基本信息',
    'record.records': '错误记录',
    'record.analysis': '分析',
    'record.trends': '趋势',
    'record.assignments': '布置的练习',
    'record.codes': '儿童登录码',
    'record.data': '导出与删除',
    'record.pseudonym': '化名',
    'record.birthYear': '出生年份',
    'record.hearing': '听力',
    'record.notes': '备注',
    'record.teachers': '教师',
    'record.login': '设备登录名',
    'record.consent': '同意',
    'record.consentText': '由{by}于 {date} 同意；由{who}于 {at} 记录。',
    'record.edit': '编辑信息',
    'record.save': '保存',
    'record.saving': '正在保存…',
    'record.cancel': '取消',
    'record.recordTitle': '记录一次尝试',
    'record.target': '目标',
    'record.targetPlaceholder': 'zhi1、zhī 或 知',
    'record.produced': '实际听到的',
    'record.producedPlaceholder': 'zi1、zī 或 资',
    'record.date': '日期',
    'record.textHint': '拼音（声调符号或数字）或汉字；两个文本的音节数必须相同。两个文本相同即记录一次正确的尝试。',
    'record.note': '备注',
    'record.audio': '这次尝试的录音（可选）',
    'record.audioHint': 'WAV 文件，最多 1,000,000 字节（16 kHz 单声道约 30 秒）。',
    'record.audioOk': '{name}：{bytes} 字节，WAV。',
    'record.audioTooBig': '{name} 有 {bytes} 字节：最多只能保存 1,000,000 字节。请录短一些，或用 16 kHz 单声道录音。',
    'record.audioType': '{name} 不是 WAV 文件（.wav）。其他格式（MP3、M4A 等）无法保存。',
    'record.audioHeader': '{name} 的开头不像 WAV 文件（RIFF … WAVE）。',
    'record.audioEmpty': '{name} 是空文件。',
    'record.submit': '保存记录',
    'record.missing': '请输入目标和实际听到的。',
    'record.saved': '已保存：{target} 被听成 {produced}。',
    'record.savedCorrect': '已保存：{target}，发音正确。',
    'record.savedAudioFailed': '记录已保存，但录音被拒绝：',
    'record.uploading': '正在上传录音…',
    'record.kinds': '错误',
    'record.correct': '正确',
    'record.audioCol': '录音',
    'record.actions': '操作',
    'record.play': '播放',
    'record.playLabel': '播放 {date} {target} 的录音',
    'record.noAudio': '–',
    'record.bytes': '{n} 字节',
    'record.delete': '删除',
    'record.deleteArmed': '确定删除？再按一次',
    'record.noRecords': '还没有记录。',
    'record.drill': '练习',
    'record.due': '截止日期',
    'record.assign': '布置',
    'record.noDrills': '还没有练习：请先创建一个',
    'record.propose': '根据错误建议一个练习',
    'record.newDrill': '新建练习',
    'record.plays': '播放次数',
    'record.itemsPlayed': '已播放的项目',
    'record.completed': '完成',
    'record.open': '尚未完成',
    'record.overdue': '已过期',
    'record.noAssignments': '还没有布置练习。',
    'record.assigned': '已布置 {drill}，截止 {date}。',
    'record.needDrill': '请选择练习和截止日期。',
    'record.codesNote': '登录码让儿童的平板电脑无需密码即可登录（儿童模式，/child.html）。14 天内可在多台设备上使用。',
    'record.issue': '生成登录码',
    'record.revoke': '撤销全部登录码并退出所有设备',
    'record.revokeArmed': '让这个儿童的所有设备退出登录？再按一次',
    'record.revoked': '已撤销 {n} 个登录码，儿童的设备已退出登录。',
    'record.codeTitle': '儿童登录码',
    'record.codeOnce': '只在此刻显示：请记下来，或直接在儿童的平板电脑上输入。之后无法再次查看。',
    'record.codeExpires': '有效期至 {at}，可在多台设备上使用。',
    'record.codeDone': '完成',
    'record.reportNote': '可打印或存为 PDF 的进步报告：分析、每周趋势、布置的练习及每个练习的图片。',
    'record.report': '可打印的报告',
    'record.exportNote': '把这个儿童的全部数据（包括录音）导出为一个 JSON 文件，例如交给家长。',
    'record.export': '下载全部数据（JSON）',
    'record.exported': '已下载 {file}。',
    'record.eraseTitle': '删除这个儿童',
    'record.eraseNote': '永久删除这个儿童及其所有记录、录音、练习和登录码。无法恢复。',
    'record.eraseLabel': '请输入化名“{name}”以确认',
    'record.erase': '永久删除',
    'record.room': '在线课堂',
    'record.roomNote': '让在家的儿童（和家长）与您的屏幕同步看到发音头像。',
    'record.openRoom': '开课堂',
    'record.enterRoom': '进入开放中的课堂（{at}）',
  },
});

// The server's limit (docs/records.md, kMaxAudioBytes), checked here first so nobody waits for a refusal.
const kMaxAudioBytes = 1_000_000;
const kWavTypes = new Set(['audio/wav', 'audio/x-wav', 'audio/wave', 'audio/vnd.wave']);
const kDefaultDueDays = 7;

const $ = (id) => document.getElementById(id);
const ui = {
  status: $('page-status'), message: $('page-message'), forbidden: $('forbidden'), content: $('content'),
  sessionBar: $('session-bar'), nav: $('staff-nav'), title: $('page-title'),
  detailsMessage: $('details-message'), detailsView: $('details-view'), detailsForm: $('details-form'),
  editPseudonym: $('edit-pseudonym'), editBirthYear: $('edit-birth-year'), editHearing: $('edit-hearing'),
  editNotes: $('edit-notes'), detailsEdit: $('details-edit'), detailsSave: $('details-save'), detailsCancel: $('details-cancel'),
  recordForm: $('record-form'), target: $('record-target'), produced: $('record-produced'), date: $('record-date'),
  note: $('record-note'), audio: $('record-audio'), audioCheck: $('record-audio-check'),
  recordMessage: $('record-message'), recordStatus: $('record-status'), recordSubmit: $('record-submit'),
  recordsMessage: $('records-message'), recordsBody: document.querySelector('#records-table tbody'),
  analysisMessage: $('analysis-message'), trendsMessage: $('trends-message'),
  assignForm: $('assign-form'), assignDrill: $('assign-drill'), assignDue: $('assign-due'),
  assignMessage: $('assign-message'), assignmentsBody: document.querySelector('#assignments-table tbody'),
  propose: $('propose'), newDrill: $('new-drill'),
  codesMessage: $('codes-message'), codesStatus: $('codes-status'), issue: $('issue-code'), revoke: $('revoke-codes'),
  codePanel: $('code-panel'), codeValue: $('code-value'), codeExpires: $('code-expires'), codeDone: $('code-done'),
  exportButton: $('export'), exportMessage: $('export-message'), reportLink: $('report-link'),
  eraseForm: $('erase-form'), eraseLabel: $('erase-label'), eraseConfirm: $('erase-confirm'),
  eraseMessage: $('erase-message'), eraseSubmit: $('erase-submit'),
  openRoom: $('open-room'), openRooms: $('open-rooms'), roomMessage: $('room-message'),
};

const query = new URLSearchParams(location.search);
const childId = /^\d+$/.test(query.get('child') || '') ? Number(query.get('child')) : null;
const base = `/api/v1/children/${childId}`;
const state = {
  session: null, child: null, records: [], assignments: [], drills: [], names: null,
  code: null, analysis: null, trends: null, rooms: [],
};

// ---- details ----

function renderDetails() {
  const c = state.child;
  if (!c) return;
  ui.title.textContent = t('record.titleOf', { name: c.pseudonym });
  document.title = `fayin · ${c.pseudonym}`;
  $('view-pseudonym').textContent = c.pseudonym;
  $('view-birth-year').textContent = String(c.birth_year);
  $('view-hearing').textContent = hearingName(c.hearing);
  $('view-notes').textContent = c.notes || t('staff.none');
  $('view-teachers').textContent = c.teacher_ids?.length
    ? c.teacher_ids.map((id) => userName(id, state.session, state.names)).join(', ') : t('staff.none');
  $('view-login').textContent = c.login_name;
  $('view-consent').textContent = t('record.consentText', {
    by: t(`consent.${c.consent.given_by}`), date: c.consent.date,
    who: userName(c.consent.recorded_by, state.session, state.names), at: localDateTime(c.consent.recorded_s),
  });
  ui.eraseLabel.textContent = t('record.eraseLabel', { name: c.pseudonym });
  updateErase();
}

function fillHearing(select, value) {
  select.replaceChildren(...kHearings.map((x) => new Option(hearingName(x), x, false, x === value)));
}

function editDetails() {
  const c = state.child;
  ui.editPseudonym.value = c.pseudonym;
  ui.editBirthYear.value = String(c.birth_year);
  fillHearing(ui.editHearing, c.hearing);
  ui.editNotes.value = c.notes;
  ui.detailsView.hidden = true;
  ui.detailsForm.hidden = false;
  ui.editPseudonym.focus();
}

function closeDetails() {
  ui.detailsForm.hidden = true;
  ui.detailsView.hidden = false;
  ui.detailsEdit.focus();
}

async function saveDetails(e) {
  e.preventDefault();
  const c = state.child;
  const patch = {};
  const pseudonym = ui.editPseudonym.value.trim();
  if (pseudonym !== c.pseudonym) patch.pseudonym = pseudonym;
  if (Number(ui.editBirthYear.value) !== c.birth_year) patch.birth_year = Number(ui.editBirthYear.value);
  if (ui.editHearing.value !== c.hearing) patch.hearing = ui.editHearing.value;
  if (ui.editNotes.value !== c.notes) patch.notes = ui.editNotes.value;
  if (!Object.keys(patch).length) return closeDetails();
  ui.detailsSave.disabled = true;
  try {
    const { child } = await apiRequest(base, { method: 'PATCH', body: patch });
    state.child = child;
    clearMessage(ui.detailsMessage);
    renderDetails();
    closeDetails();
  } catch (err) {
    showMessage(ui.detailsMessage, () => errorText(err));
  } finally {
    ui.detailsSave.disabled = false;
  }
}

// Administrators may list the users: teachers and who recorded the consent are then shown by name.
async function loadNames() {
  try {
    const { users } = await apiRequest('/api/v1/users');
    state.names = new Map(users.map((u) => [u.id, u.name]));
  } catch {
    // Without the list the ids are shown ("user 7").
  }
}

// ---- error records ----

async function loadRecords() {
  try {
    state.records = (await apiRequest(`${base}/records`)).records;
    clearMessage(ui.recordsMessage);
  } catch (e) {
    showMessage(ui.recordsMessage, () => errorText(e));
  }
  renderRecords();
}

function renderRecords() {
  if (!state.records.length) {
    ui.recordsBody.replaceChildren(h('tr', {}, h('td', { colSpan: 7, className: 'account-empty' }, t('record.noRecords'))));
    return;
  }
  // Newest first: the one just recorded is at the top, next to the form.
  const records = [...state.records].sort((a, b) => (b.date.localeCompare(a.date)) || b.id - a.id);
  ui.recordsBody.replaceChildren(...records.map(recordRow));
}

function recordRow(r) {
  const kinds = r.kinds.length ? r.kinds.map((k) => t(`kind.${k}`)).join(', ') : t('record.correct');
  const audioCell = h('td', { className: 'rec-audio-cell' });
  if (r.has_audio) {
    const play = h('button', { type: 'button', className: 'rec-play',
                               'aria-label': t('record.playLabel', { date: r.date, target: markedText(r.target) }) },
                   t('record.play'));
    play.addEventListener('click', () => playAudio(r, audioCell));
    audioCell.append(play, h('span', { className: 'account-hint' }, ' ', t('record.bytes', { n: r.audio_bytes })));
  } else {
    audioCell.append(t('record.noAudio'));
  }
  const remove = h('button', { type: 'button', className: 'rec-delete' });
  confirmingButton(remove, { key: 'record.delete', armedKey: 'record.deleteArmed', action: () => deleteRecord(r) });
  return h('tr', { dataset: { recordId: String(r.id), kinds: r.kinds.join(' ') }, className: r.kinds.length ? '' : 'is-correct' },
    h('td', { className: 'account-time' }, r.date),
    h('td', { lang: 'zh-Latn-pinyin', className: 'fy-pinyin', title: r.target }, markedText(r.target)),
    h('td', { lang: 'zh-Latn-pinyin', className: 'fy-pinyin', title: r.produced }, markedText(r.produced)),
    h('td', { className: 'rec-kinds' }, kinds), h('td', { className: 'rec-notes' }, r.note), audioCell, h('td', {}, remove));
}

// The recording plays in an <audio> with controls in the row (the browser sends the session cookie with it).
function playAudio(r, cell) {
  let audio = cell.querySelector('audio');
  if (!audio) {
    audio = h('audio', { controls: true, preload: 'auto', src: `${base}/records/${r.id}/audio`,
                         'aria-label': t('record.playLabel', { date: r.date, target: markedText(r.target) }) });
    cell.replaceChildren(audio);
  }
  audio.play().catch(() => {
    // Autoplay refused or the file could not be decoded: the controls stay for the user to press.
  });
  audio.focus();
}

async function deleteRecord(r) {
  try {
    await apiRequest(`${base}/records/${r.id}`, { method: 'DELETE' });
    state.records = state.records.filter((x) => x.id !== r.id);
    clearMessage(ui.recordsMessage);
    renderRecords();
    ui.target.focus();
    loadAnalysis();
  } catch (e) {
    showMessage(ui.recordsMessage, () => errorText(e));
  }
}

// The chosen file's problem as a render function, or null when it looks like a WAV the server will take.
async function checkAudioFile(file) {
  if (!file) return null;
  const vars = { name: file.name, bytes: file.size.toLocaleString('en') };
  if (!/\.wav$/i.test(file.name) && !kWavTypes.has(file.type)) return () => t('record.audioType', vars);
  if (file.size === 0) return () => t('record.audioEmpty', vars);
  if (file.size > kMaxAudioBytes) return () => t('record.audioTooBig', vars);
  const head = new Uint8Array(await file.slice(0, 12).arrayBuffer());
  const ascii = (from, to) => String.fromCharCode(...head.slice(from, to));
  if (ascii(0, 4) !== 'RIFF' || ascii(8, 12) !== 'WAVE') return () => t('record.audioHeader', vars);
  return null;
}

async function onAudioChosen() {
  const file = ui.audio.files[0];
  const problem = await checkAudioFile(file);
  ui.audio.setAttribute('aria-invalid', String(Boolean(problem)));
  if (problem) {
    clearMessage(ui.recordStatus);
    showMessage(ui.recordMessage, problem);
    ui.audioCheck.textContent = '';
    return;
  }
  clearMessage(ui.recordMessage);
  ui.audioCheck.textContent = file ? t('record.audioOk', { name: file.name, bytes: file.size.toLocaleString('en') }) : '';
}

// PUT the WAV as the body (not JSON): resolves with the record, rejects with the server's ApiError.
async function putAudio(recordId, file) {
  const response = await fetch(`${base}/records/${recordId}/audio`, {
    method: 'PUT', credentials: 'same-origin', cache: 'no-store', body: file,
    headers: { 'Content-Type': 'audio/wav', Accept: 'application/json' },
  });
  const data = await response.json().catch(() => null);
  if (!response.ok) throw new ApiError(response.status, data?.error, data?.detail);
  return data.record;
}

async function submitRecord(e) {
  e.preventDefault();
  const target = ui.target.value.trim();
  const produced = ui.produced.value.trim();
  if (!target || !produced) {
    showMessage(ui.recordMessage, () => t('record.missing'));
    (target ? ui.produced : ui.target).focus();
    return;
  }
  const file = ui.audio.files[0];
  const problem = await checkAudioFile(file);
  if (problem) {
    showMessage(ui.recordMessage, problem);
    ui.audio.focus();
    return;
  }
  clearMessage(ui.recordMessage);
  clearMessage(ui.recordStatus);
  ui.recordSubmit.disabled = true;
  let record;
  try {
    const body = { target, produced, note: ui.note.value.trim() };
    if (ui.date.value) body.date = ui.date.value;
    record = (await apiRequest(`${base}/records`, { method: 'POST', body })).record;
  } catch (err) {
    showMessage(ui.recordMessage, () => errorText(err));
    ui.recordSubmit.disabled = false;
    ui.target.focus();
    return;
  }
  state.records.push(record);
  if (file) {
    showMessage(ui.recordStatus, () => t('record.uploading'));
    try {
      record = await putAudio(record.id, file);
      state.records = state.records.map((x) => (x.id === record.id ? record : x));
    } catch (err) {
      clearMessage(ui.recordStatus);
      showMessage(ui.recordMessage, () => [t('record.savedAudioFailed'), ' ', h('span', { lang: 'en' }, errorText(err))]);
    }
  }
  const saved = record;
  showMessage(ui.recordStatus, () => (saved.kinds.length
    ? t('record.saved', { target: markedText(saved.target), produced: markedText(saved.produced) })
    : t('record.savedCorrect', { target: markedText(saved.target) })));
  ui.target.value = '';
  ui.produced.value = '';
  ui.note.value = '';
  ui.audio.value = '';
  ui.audioCheck.textContent = '';
  ui.recordSubmit.disabled = false;
  renderRecords();
  ui.target.focus();
  await loadAnalysis();
}

// ---- analysis and trends ----

async function loadAnalysis() {
  state.analysis ??= createAnalysisPanel($('child-analysis'));
  state.trends ??= createTrendsPanel($('child-trends'));
  const [analysis, progress] = await Promise.allSettled([apiRequest(`${base}/analysis`), apiRequest(`${base}/progress`)]);
  if (analysis.status === 'fulfilled') {
    state.analysis.update(analysis.value);
    clearMessage(ui.analysisMessage);
  } else {
    showMessage(ui.analysisMessage, () => errorText(analysis.reason));
  }
  if (progress.status === 'fulfilled') {
    state.trends.update(progress.value);
    state.assignments = progress.value.assignments;
    renderAssignments();
    clearMessage(ui.trendsMessage);
  } else {
    showMessage(ui.trendsMessage, () => errorText(progress.reason));
  }
}

// ---- assignments ----

async function loadDrills() {
  try {
    state.drills = (await apiRequest('/api/v1/drills')).drills;
  } catch (e) {
    showMessage(ui.assignMessage, () => errorText(e));
  }
  renderDrillChoices();
}

function renderDrillChoices() {
  const wanted = ui.assignDrill.value || query.get('drill') || '';
  if (!state.drills.length) {
    ui.assignDrill.replaceChildren(new Option(t('record.noDrills'), ''));
    return;
  }
  ui.assignDrill.replaceChildren(...[...state.drills].reverse().map((d) =>
    new Option(`${d.name} (${d.items.length})`, String(d.id), false, String(d.id) === wanted)));
}

async function loadAssignments() {
  try {
    state.assignments = (await apiRequest(`${base}/assignments`)).assignments;
    clearMessage(ui.assignMessage);
  } catch (e) {
    showMessage(ui.assignMessage, () => errorText(e));
  }
  renderAssignments();
}

function renderAssignments() {
  if (!state.assignments.length) {
    ui.assignmentsBody.replaceChildren(h('tr', {}, h('td', { colSpan: 6, className: 'account-empty' }, t('record.noAssignments'))));
    return;
  }
  const today = localDate();
  ui.assignmentsBody.replaceChildren(...state.assignments.map((a) => {
    const remove = h('button', { type: 'button', className: 'rec-delete' });
    confirmingButton(remove, { key: 'record.delete', armedKey: 'record.deleteArmed', action: () => deleteAssignment(a) });
    const done = a.completed_s
      ? h('span', { className: 'rec-done' }, '✓ ', localDateTime(a.completed_s))
      : h('span', { className: a.due_date < today ? 'rec-overdue' : 'account-empty' },
          t(a.due_date < today ? 'record.overdue' : 'record.open'));
    return h('tr', { dataset: { assignmentId: String(a.id), completed: String(Boolean(a.completed_s)) } },
      h('td', { className: 'account-name' },
        h('a', { href: `/drills.html?drill=${a.drill_id}` }, a.drill_name)),
      h('td', { className: 'account-time' }, a.due_date),
      h('td', { dataset: { plays: String(a.plays) } }, String(a.plays)),
      h('td', { dataset: { itemsPlayed: String(a.items_played) } },
        h('progress', { max: a.item_count, value: a.items_played, 'aria-hidden': 'true' }), ' ',
        `${a.items_played} / ${a.item_count}`),
      h('td', {}, done), h('td', {}, remove));
  }));
}

async function assign(e) {
  e.preventDefault();
  const drillId = Number(ui.assignDrill.value);
  if (!drillId || !ui.assignDue.value) {
    showMessage(ui.assignMessage, () => t('record.needDrill'));
    (drillId ? ui.assignDue : ui.assignDrill).focus();
    return;
  }
  try {
    const { assignment } = await apiRequest(`${base}/assignments`, {
      method: 'POST', body: { drill_id: drillId, due_date: ui.assignDue.value },
    });
    showMessage(ui.assignMessage, () => t('record.assigned', { drill: assignment.drill_name, date: assignment.due_date }));
    ui.assignMessage.classList.replace('account-message', 'account-status');
    await loadAssignments();
  } catch (err) {
    ui.assignMessage.classList.replace('account-status', 'account-message');
    showMessage(ui.assignMessage, () => errorText(err));
  }
}

async function deleteAssignment(a) {
  try {
    await apiRequest(`${base}/assignments/${a.id}`, { method: 'DELETE' });
    clearMessage(ui.assignMessage);
    await loadAssignments();
    ui.assignDrill.focus();
  } catch (e) {
    ui.assignMessage.classList.replace('account-status', 'account-message');
    showMessage(ui.assignMessage, () => errorText(e));
  }
}

// ---- child codes ----

// "K7QMX2PD" → "K7QM-X2PD": two groups of four for reading aloud.
function groupedCode(code) {
  const plain = String(code).replace(/[^0-9A-Za-z]/g, '').toUpperCase();
  return plain.length === 8 ? `${plain.slice(0, 4)}-${plain.slice(4)}` : plain;
}

async function issueCode() {
  ui.issue.disabled = true;
  try {
    const { code, expires_s } = await apiRequest(`${base}/codes`, { method: 'POST' });
    // expires_s: a Unix time, or (should a server send it so) a lifetime in seconds.
    const expires = expires_s > 1e9 ? expires_s : Math.round(Date.now() / 1000) + expires_s;
    state.code = { code: groupedCode(code), expires };
    renderCode();
    clearMessage(ui.codesMessage);
    clearMessage(ui.codesStatus);
    ui.codePanel.hidden = false;
    ui.codePanel.focus();
  } catch (e) {
    showMessage(ui.codesMessage, () => errorText(e));
  } finally {
    ui.issue.disabled = false;
  }
}

function renderCode() {
  if (!state.code) return;
  const [first, second] = state.code.code.split('-');
  ui.codeValue.replaceChildren(h('span', {}, first), second ? h('span', { className: 'rec-code-dash' }, '-') : null,
                               second ? h('span', {}, second) : null);
  ui.codeValue.setAttribute('aria-label', [...state.code.code.replace('-', '')].join(' '));
  ui.codeExpires.textContent = t('record.codeExpires', { at: localDateTime(state.code.expires) });
}

// The page keeps no copy once the teacher is done.
function hideCode() {
  state.code = null;
  ui.codeValue.replaceChildren();
  ui.codePanel.hidden = true;
  ui.issue.focus();
}

async function revokeCodes() {
  try {
    const { revoked } = await apiRequest(`${base}/codes`, { method: 'DELETE' });
    if (state.code) hideCode();
    clearMessage(ui.codesMessage);
    showMessage(ui.codesStatus, () => t('record.revoked', { n: revoked }));
  } catch (e) {
    showMessage(ui.codesMessage, () => errorText(e));
  }
}

// ---- export and erase ----

async function exportData() {
  ui.exportButton.disabled = true;
  try {
    const data = await apiRequest(`${base}/export`);
    const file = `fayin-child-${childId}-${localDate()}.json`;
    const url = URL.createObjectURL(new Blob([JSON.stringify(data, null, 2)], { type: 'application/json' }));
    const a = h('a', { href: url, download: file, hidden: true });
    document.body.append(a);
    a.click();
    a.remove();
    setTimeout(() => URL.revokeObjectURL(url), 60000);
    ui.exportMessage.classList.replace('account-message', 'account-status');
    showMessage(ui.exportMessage, () => t('record.exported', { file }));
  } catch (e) {
    ui.exportMessage.classList.replace('account-status', 'account-message');
    showMessage(ui.exportMessage, () => errorText(e));
  } finally {
    ui.exportButton.disabled = false;
  }
}

function updateErase() {
  ui.eraseSubmit.disabled = !state.child || ui.eraseConfirm.value.trim() !== state.child.pseudonym;
}

async function erase(e) {
  e.preventDefault();
  updateErase();
  if (ui.eraseSubmit.disabled) return;
  ui.eraseSubmit.disabled = true;
  try {
    // apiRequest reads the 204 to its end, so leaving the page at once does not cut the request short.
    await apiRequest(base, { method: 'DELETE' });
    location.assign('/teacher.html');
  } catch (err) {
    showMessage(ui.eraseMessage, () => errorText(err));
    updateErase();
  }
}

// ---- live room ----

// POST /api/v1/rooms, then the room's page, where the teacher makes the invite links.
async function openRoom() {
  ui.openRoom.disabled = true;
  try {
    const { room } = await apiRequest('/api/v1/rooms', { method: 'POST', body: { child: childId } });
    location.assign(`/room.html?room=${encodeURIComponent(room.id)}`);
  } catch (e) {
    showMessage(ui.roomMessage, () => errorText(e));
    ui.openRoom.disabled = false;
  }
}

// This child's rooms that are still open, to go back into one instead of opening another.
async function loadRooms() {
  try {
    const { rooms } = await apiRequest('/api/v1/rooms');
    state.rooms = rooms.filter((r) => r.child?.id === childId);
  } catch {
    state.rooms = []; // the button still opens a new room
  }
  renderRooms();
}

function renderRooms() {
  ui.openRooms.replaceChildren(...(state.rooms || []).map((r) =>
    h('a', { className: 'account-button', href: `/room.html?room=${encodeURIComponent(r.id)}`, dataset: { roomId: String(r.id) } },
      t('record.enterRoom', { at: localDateTime(r.opened_s) }))));
}

// ---- page ----

function showFatal(render) {
  ui.status.hidden = true;
  ui.content.hidden = true;
  showMessage(ui.message, render);
}

function wire() {
  ui.detailsEdit.addEventListener('click', editDetails);
  ui.detailsCancel.addEventListener('click', closeDetails);
  ui.detailsForm.addEventListener('submit', saveDetails);
  ui.recordForm.addEventListener('submit', submitRecord);
  ui.audio.addEventListener('change', onAudioChosen);
  ui.assignForm.addEventListener('submit', assign);
  ui.issue.addEventListener('click', issueCode);
  ui.codeDone.addEventListener('click', hideCode);
  confirmingButton(ui.revoke, { key: 'record.revoke', armedKey: 'record.revokeArmed', action: revokeCodes });
  ui.exportButton.addEventListener('click', exportData);
  ui.openRoom.addEventListener('click', openRoom);
  ui.eraseConfirm.addEventListener('input', updateErase);
  ui.eraseForm.addEventListener('submit', erase);
  ui.propose.href = `/drills.html?proposed=${childId}`;
  ui.reportLink.href = `${base}/report.html`;  // server-made HTML, printable on its own (docs/records.md)
  ui.newDrill.href = `/drills.html?child=${childId}`;
  ui.date.value = localDate();
  ui.date.max = localDate();
  ui.assignDue.value = localDate(kDefaultDueDays);
  ui.assignDue.min = localDate();
}

async function init() {
  applyI18n(document);
  let session;
  try {
    session = await requireSession({ roles: kStaffRoles });
  } catch (e) {
    return showFatal(() => describeError(e));
  }
  if (!session) return;
  state.session = session;
  renderSessionBar(ui.sessionBar, session);
  renderStaffNav(ui.nav, session, '/record.html');
  wireLanguageToggle(() => {
    renderDetails();
    renderRecords();
    renderAssignments();
    renderDrillChoices();
    renderCode();
    renderRooms();
  });
  if (!session.allowed) {
    ui.status.hidden = true;
    ui.forbidden.hidden = false;
    return;
  }
  if (childId === null) return showFatal(() => t('record.noChild'));
  try {
    state.child = (await apiRequest(base)).child;
  } catch (e) {
    if (e instanceof ApiError && e.status === 404) return showFatal(() => [t('record.notFound'), ' ', h('a', { href: '/teacher.html' }, t('staff.children'))]);
    return showFatal(() => errorText(e));
  }
  wire();
  if (session.user.role === 'admin') await loadNames();
  renderDetails();
  ui.status.hidden = true;
  ui.content.hidden = false;
  await Promise.all([loadRecords(), loadDrills(), loadAnalysis(), loadRooms()]);
  document.body.dataset.ready = 'true';
  if (location.hash) document.querySelector(location.hash)?.scrollIntoView();
}

init();
