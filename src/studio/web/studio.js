// The studio page: drives the JSON API (docs/studio.md) and follows the server's events, so a render started by
// a file change (a saved clip, an editor) shows up here by itself.
'use strict';

const $ = (id) => document.getElementById(id);
const state = {
  following: { render: null, compare: null, grid: null },  // the job each tab shows or waits for
  shown: { render: null, compare: null, grid: null },
  lastRenderRequest: null,
  clip: null,       // GET /api/clip answer of the clip being edited
  edited: null,     // its "document", as edited
  live: false,
};
window.studio = state;  // for the browser test and the console

function toast(text) {
  const t = $('toast');
  t.textContent = text;
  t.classList.add('show');
  clearTimeout(toast.timer);
  toast.timer = setTimeout(() => t.classList.remove('show'), 3500);
}

async function api(method, url, body) {
  const init = { method, headers: {} };
  if (body !== undefined) {
    init.headers['Content-Type'] = 'application/json';
    init.body = JSON.stringify(body);
  }
  const res = await fetch(url, init);
  const json = await res.json().catch(() => ({}));
  if (!res.ok) {
    const e = json.error || { id: 'http', message: 'HTTP ' + res.status };
    const err = new Error(`[${e.id}] ${e.field ? e.field + ': ' : ''}${e.message}`);
    err.details = e;
    throw err;
  }
  return json;
}

function esc(s) {
  return String(s ?? '').replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' }[c]));
}
const ms = (v) => (v === null || v === undefined ? '–' : Number(v).toFixed(1));

function formRequest(kind) {
  const req = {
    kind,
    text: $('text').value,
    emotion: $('emotion').value,
    quality: $('quality').value,
    size: $('size').value,
    beats: $('beats').checked,
  };
  if ($('intensity-on').checked) req.intensity = Number($('intensity').value);
  if ($('model').value.trim()) req.model = $('model').value.trim();
  if ($('mapping').value.trim()) req.mapping = $('mapping').value.trim();
  if (kind === 'compare') req.mapping_b = $('mapping-b').value.trim();
  if (kind === 'grid') {
    const rows = $('grid-emotions').value.split(',').map((x) => x.trim()).filter((x) => x);
    if (rows.length) req.emotions = rows;
  }
  if (kind !== 'render') req.video = true;
  return req;
}

const tabOf = { render: 'render', compare: 'ab', grid: 'grid' };

async function submit(kind) {
  const statusEl = kind === 'render' ? $('status') : $(tabOf[kind] + '-status');
  const errorEl = $(tabOf[kind] + '-error');
  errorEl.textContent = '';
  try {
    const req = formRequest(kind);
    const { id } = await api('POST', '/api/render', req);
    if (kind === 'render') state.lastRenderRequest = req;
    state.following[kind] = id;
    statusEl.textContent = `${kind} ${id}: queued`;
    statusEl.dataset.id = id;
    statusEl.dataset.status = 'queued';
    poll(kind, id);
  } catch (e) {
    errorEl.textContent = e.message;
  }
}

// Without the event stream (or between its events) the page still learns when a job ends.
async function poll(kind, id) {
  while (state.following[kind] === id) {
    const record = await api('GET', `/api/render/${id}`).catch(() => null);
    if (record && (record.status === 'done' || record.status === 'failed')) {
      show(kind, record);
      return;
    }
    if (record) setStatus(kind, record);
    await new Promise((r) => setTimeout(r, state.live ? 1500 : 400));
  }
}

function setStatus(kind, record) {
  const el = kind === 'render' ? $('status') : $(tabOf[kind] + '-status');
  let text = `${kind} ${record.id}: ${record.status}`;
  if (record.trigger && record.trigger !== 'request') text += ` (${record.trigger})`;
  if (record.status === 'done' || record.status === 'failed') text += `, ${record.wall_s.toFixed(2)} s`;
  el.textContent = text;
  el.dataset.id = record.id;
  el.dataset.status = record.status;
}

function show(kind, record) {
  if (state.shown[kind] === record.id) return;
  state.shown[kind] = record.id;
  setStatus(kind, record);
  const errorEl = $(tabOf[kind] + '-error');
  errorEl.textContent = record.status === 'failed' ? `[${record.error.id}] ${record.error.message}` : '';
  if (record.status !== 'done') return;
  if (kind === 'render') showRender(record);
  if (kind === 'compare') showCompare(record);
  if (kind === 'grid') showGrid(record);
}

async function showRender(record) {
  const base = record.files_url;
  const timing = record.timing;
  const s = timing.summary;
  const verdict = s.pass ? '<span class="pass">PASS</span>' : '<span class="fail">FAIL</span>';
  $('status').innerHTML = esc($('status').textContent) + ` · ${verdict} · ${s.gestures} gestures ` +
    `(${s.tight} tight, ${s.lenient} lenient, ${s.miss} miss)`;
  const video = $('video');
  if (record.files.includes('video.mp4')) {
    video.src = `${base}video.mp4?r=${record.id}`;
    video.load();
  } else {
    video.removeAttribute('src');
  }
  $('timeline').src = record.files.includes('timeline.png') ? `${base}timeline.png?r=${record.id}` : '';
  const rows = timing.gestures.map((g) => `<tr data-word-index="${g.word_index}"><td class="text">${esc(g.word)}</td>` +
    `<td class="text">${esc(g.clip)}</td><td>${ms(g.word_onset_ms)}</td><td class="start">${ms(g.start_ms)}</td>` +
    `<td>${ms(g.planned_stroke_ms)}</td>` +
    `<td>${ms(g.sim_stroke_ms)}</td><td>${ms(g.frame_stroke_ms)}</td><td class="delta">${ms(g.delta_ms)}</td>` +
    `<td class="band-${esc(g.band)}">${esc(g.band)}</td></tr>`);
  $('offsets').tBodies[0].innerHTML = rows.join('');
  $('offsets').dataset.renderId = record.id;
  const timeline = await api('GET', `${base}timeline.json`).catch(() => ({ dropped: [] }));
  // Gestures whose clip the mapping lists under another emotion or bin than it was authored for.
  for (const g of timeline.gestures || []) {
    if (!g.authored_for) continue;
    const cell = $('offsets').querySelector(`tr[data-word-index="${g.word_index}"] td:nth-child(2)`);
    if (cell) cell.textContent += ` (authored for ${g.authored_for.emotion}/${g.authored_for.bin})`;
  }
  $('dropped').tBodies[0].innerHTML = (timeline.dropped || []).map((d) =>
    `<tr><td class="text">${esc(d.word)}</td><td class="text">${esc(d.clip)}</td>` +
    `<td class="text">${esc(d.reason)}</td></tr>`).join('') || '<tr><td class="text" colspan="3">none</td></tr>';
  $('review-link').href = `${base}review.html`;
  $('files').textContent = record.files.join(' ');
  document.body.dataset.renderId = record.id;
}

function showCompare(record) {
  const base = record.files_url;
  $('ab-video').src = `${base}side_by_side.mp4?r=${record.id}`;
  const changes = (record.changes && record.changes.gestures) || [];
  $('changes').tBodies[0].innerHTML = changes.map((c) => `<tr><td class="text">${esc(c.word)}</td>` +
    `<td class="text">${esc(c.clip_a)}</td><td class="text">${esc(c.clip_b)}</td><td>${ms(c.sim_stroke_a_ms)}</td>` +
    `<td>${ms(c.sim_stroke_b_ms)}</td><td>${ms(c.stroke_delta_ms)}</td><td>${c.changed ? 'yes' : ''}</td></tr>`).join('');
}

function showGrid(record) {
  const base = record.files_url;
  $('grid-sheet').src = `${base}contact_sheet.png?r=${record.id}`;
  const cells = (record.grid && record.grid.cells) || [];
  $('grid-cells').tBodies[0].innerHTML = cells.map((c) => `<tr><td class="text">${esc(c.emotion)}</td>` +
    `<td class="text">${esc(c.bin)}</td><td class="text">${esc(c.clip || '(dropped)')}</td>` +
    `<td>${ms(c.delta_ms)}</td><td class="band-${esc(c.band)}">${esc(c.band)}</td></tr>`).join('');
}

// --- live updates -------------------------------------------------------------------------------------------
function connect() {
  const events = new EventSource('/api/events');
  events.onopen = () => { state.live = true; $('connection').textContent = 'live'; $('connection').className = 'live'; };
  events.onerror = () => { state.live = false; $('connection').textContent = 'reconnecting…'; $('connection').className = ''; };
  events.addEventListener('files_changed', (e) => {
    const data = JSON.parse(e.data);
    toast('changed: ' + data.files.join(', ') + ' – rendering again');
  });
  events.addEventListener('render', (e) => {
    const ev = JSON.parse(e.data);
    // A re-render after a file change replaces the render on show.
    if (ev.kind === 'render' && ev.trigger.startsWith('file change') && ev.status === 'queued') {
      state.following.render = ev.id;
      poll('render', ev.id);
    }
    for (const kind of Object.keys(state.following)) {
      if (state.following[kind] !== ev.id) continue;
      if (ev.status === 'done' || ev.status === 'failed') {
        api('GET', `/api/render/${ev.id}`).then((record) => show(kind, record));
      } else {
        setStatus(kind, { ...ev, wall_s: 0 });
      }
    }
  });
  events.addEventListener('clip_saved', (e) => toast('saved ' + JSON.parse(e.data).name));
}

// --- clip panel ---------------------------------------------------------------------------------------------
async function loadMapping() {
  try {
    const mapping = await api('GET', '/api/mapping?mapping=' + encodeURIComponent($('mapping').value.trim()));
    const select = $('clip-name');
    const current = select.value;
    // A clip listed in a slot its metadata does not name is a remap (lint warns; it plays where it is listed).
    const remapped = (c) => c.authored_for && c.slots.some((slot) => slot !== c.authored_for);
    select.innerHTML = mapping.clips.map((c) => `<option value="${esc(c.name)}">${esc(c.name)}` +
      `${c.slots.length ? ' (' + esc(c.slots.join(', ')) + ')' : ''}` +
      `${remapped(c) ? ' – authored for ' + esc(c.authored_for) : ''}</option>`).join('');
    if (current) select.value = current;
    if (!select.value && mapping.clips.length) select.value = mapping.clips[0].name;
    await loadClip();
  } catch (e) {
    $('clip-message').textContent = e.message;
  }
}

async function loadClip() {
  const name = $('clip-name').value;
  if (!name) return;
  const mapping = $('mapping').value.trim();
  const request = (loadClip.requests = (loadClip.requests || 0) + 1);
  const clip = await api('GET', `/api/clip?name=${encodeURIComponent(name)}&mapping=${encodeURIComponent(mapping)}`);
  // A slower answer for a clip selected before must not replace the one selected since.
  if (request !== loadClip.requests) return;
  state.clip = clip;
  state.edited = JSON.parse(JSON.stringify(state.clip.document));
  const track = $('track');
  const previous = track.value;
  track.innerHTML = state.clip.tracks.map((t, i) => `<option value="${i}">${esc(t.joint)}</option>`).join('');
  const again = state.clip.tracks.findIndex((t) => t.joint === previous);
  track.value = String(again >= 0 ? again : Math.max(0, state.clip.tracks.findIndex((t) => t.joint === state.clip.stroke_joint)));
  $('clip-info').textContent = `${state.clip.file} · ${state.clip.duration_s} s · stroke joint ` +
    `${state.clip.stroke_joint} · stroke sync ${state.clip.sync.stroke} s`;
  fillKeys();
  draw();
}

function fillKeys() {
  const i = Number($('track').value);
  const keys = state.edited.tracks[i].keys;
  $('keys').tBodies[0].innerHTML = keys.map((k, j) => `<tr><td class="text">${j}</td>` +
    `<td><input data-key="${j}" data-field="time_s" value="${k.time_s}"></td>` +
    `<td><input data-key="${j}" data-field="value" value="${k.value}"></td>` +
    `<td class="text">${esc(k.interpolation || 'linear')}</td></tr>`).join('');
}

function draw() {
  const canvas = $('curves');
  const ctx = canvas.getContext('2d');
  const W = canvas.width, H = canvas.height, pad = 28;
  ctx.clearRect(0, 0, W, H);
  const clip = state.clip;
  if (!clip) return;
  let lo = Infinity, hi = -Infinity;
  for (const t of clip.tracks) for (const v of t.curve) { lo = Math.min(lo, v); hi = Math.max(hi, v); }
  for (const t of state.edited.tracks) for (const k of t.keys) { lo = Math.min(lo, k.value); hi = Math.max(hi, k.value); }
  if (!(hi > lo)) { lo -= 0.1; hi += 0.1; }
  const span = hi - lo; lo -= span * 0.1; hi += span * 0.1;
  const x = (t) => pad + (W - 2 * pad) * t / clip.duration_s;
  const y = (v) => H - pad - (H - 2 * pad) * (v - lo) / (hi - lo);
  state.view = { x, y, t: (px) => (px - pad) / (W - 2 * pad) * clip.duration_s,
                 v: (py) => lo + (H - pad - py) / (H - 2 * pad) * (hi - lo) };
  ctx.strokeStyle = '#d0d5dd'; ctx.beginPath(); ctx.moveTo(pad, y(0)); ctx.lineTo(W - pad, y(0)); ctx.stroke();
  ctx.font = '11px system-ui';
  for (const [name, t] of Object.entries(clip.sync)) {
    ctx.strokeStyle = name === 'stroke' ? '#b91c1c' : '#98a2b3';
    ctx.beginPath(); ctx.moveTo(x(t), pad / 2); ctx.lineTo(x(t), H - pad); ctx.stroke();
    ctx.fillStyle = ctx.strokeStyle; ctx.fillText(name, x(t) + 2, pad / 2 + 9);
  }
  const colors = ['#2563eb', '#15803d', '#b45309', '#7c3aed', '#db2777', '#0891b2', '#65a30d', '#dc2626'];
  const selected = Number($('track').value);
  clip.tracks.forEach((t, i) => {
    const color = colors[i % colors.length];
    ctx.strokeStyle = color; ctx.lineWidth = i === selected ? 2.5 : 1;
    ctx.beginPath();
    t.curve.forEach((v, j) => (j ? ctx.lineTo : ctx.moveTo).call(ctx, x(clip.sample_times[j]), y(v)));
    ctx.stroke();
    if (i === selected && t.lower !== undefined) {
      ctx.setLineDash([4, 4]); ctx.lineWidth = 1;
      for (const limit of [t.lower, t.upper]) {
        if (limit < lo || limit > hi) continue;
        ctx.beginPath(); ctx.moveTo(pad, y(limit)); ctx.lineTo(W - pad, y(limit)); ctx.stroke();
      }
      ctx.setLineDash([]);
    }
    // The edited keys (the saved curve redraws after a save).
    ctx.fillStyle = color;
    for (const k of state.edited.tracks[i].keys) {
      ctx.beginPath(); ctx.arc(x(k.time_s), y(k.value), i === selected ? 4 : 2.5, 0, 2 * Math.PI); ctx.fill();
    }
    ctx.fillText(t.joint, W - pad - 90, pad + 12 * i);
  });
  ctx.lineWidth = 1;
}

async function saveClip() {
  clearTimeout(schedulePreview.timer);              // the save checks the same, and a late preview must not
  preview.requests = (preview.requests || 0) + 1;  // overwrite its message
  $('clip-message').textContent = 'saving…';
  try {
    const answer = await api('PUT', '/api/clip', {
      name: state.clip.name,
      mapping: $('mapping').value.trim(),
      clip: state.edited,
      stroke_follows_peak: $('follow-peak').checked,
    });
    $('clip-message').textContent = `saved ${answer.file} (stroke sync ${answer.sync.stroke} s)`;
    $('clip-message').dataset.saved = answer.saved;
    await loadClip();
  } catch (e) {
    const issues = (e.details && e.details.issues) || [];
    $('clip-message').innerHTML = `<span class="error">${esc(e.message)}</span>` +
      (issues.length ? '<ul>' + issues.map((i) => `<li>${esc(i.field)}: ${esc(i.message)}</li>`).join('') + '</ul>' : '');
    delete $('clip-message').dataset.saved;
  }
}

// --- wiring -------------------------------------------------------------------------------------------------
document.querySelectorAll('nav button').forEach((b) => b.addEventListener('click', () => {
  document.querySelectorAll('nav button').forEach((x) => x.classList.toggle('active', x === b));
  document.querySelectorAll('.tab').forEach((t) => t.classList.toggle('active', t.id === b.dataset.tab));
  if (b.dataset.tab === 'clip-tab' && !state.clip) loadMapping();
}));
$('form').addEventListener('submit', (e) => { e.preventDefault(); submit('render'); });
$('compare').addEventListener('click', () => submit('compare'));
$('grid').addEventListener('click', () => submit('grid'));
$('intensity-on').addEventListener('change', () => { $('intensity').disabled = !$('intensity-on').checked; });
$('intensity').addEventListener('input', () => { $('intensity-value').textContent = Number($('intensity').value).toFixed(2); });
$('clip-name').addEventListener('change', loadClip);
$('track').addEventListener('change', () => { fillKeys(); draw(); });
$('keys').addEventListener('change', (e) => {
  const input = e.target;
  if (!input.dataset.key) return;
  const value = Number(input.value);
  if (!Number.isFinite(value)) { input.value = ''; return; }
  state.edited.tracks[Number($('track').value)].keys[Number(input.dataset.key)][input.dataset.field] = value;
  draw();
  schedulePreview();
});
$('follow-peak').addEventListener('change', schedulePreview);

// Dragging a key of the selected joint on the curves (time and value; times stay between the neighbours).
const curves = $('curves');
function canvasPoint(e) {
  const r = curves.getBoundingClientRect();
  return { px: (e.clientX - r.left) * curves.width / r.width, py: (e.clientY - r.top) * curves.height / r.height };
}
curves.addEventListener('mousedown', (e) => {
  if (!state.view || !state.edited) return;
  const { px, py } = canvasPoint(e);
  const keys = state.edited.tracks[Number($('track').value)].keys;
  let best = -1, bestDist = 10;
  keys.forEach((k, j) => {
    const d = Math.hypot(state.view.x(k.time_s) - px, state.view.y(k.value) - py);
    if (d < bestDist) { best = j; bestDist = d; }
  });
  if (best >= 0) state.drag = { key: best };
});
window.addEventListener('mousemove', (e) => {
  if (!state.drag) return;
  const { px, py } = canvasPoint(e);
  const keys = state.edited.tracks[Number($('track').value)].keys;
  const j = state.drag.key;
  const k = keys[j];
  if (j > 0 && j < keys.length - 1) {
    const t = Math.round(state.view.t(px) * 1000) / 1000;
    k.time_s = Math.min(keys[j + 1].time_s - 0.001, Math.max(keys[j - 1].time_s + 0.001, t));
  }
  k.value = Math.round(state.view.v(py) * 10000) / 10000;
  fillKeys();
  draw();
  schedulePreview();
});
window.addEventListener('mouseup', () => { state.drag = null; });

// What lint would say of the edit, and its curves as the player samples them, before anything is written.
function schedulePreview() {
  clearTimeout(schedulePreview.timer);
  schedulePreview.timer = setTimeout(preview, 150);
}
async function preview() {
  if (!state.clip) return;
  const request = (preview.requests = (preview.requests || 0) + 1);
  try {
    const answer = await api('POST', '/api/clip/preview', {
      name: state.clip.name, mapping: $('mapping').value.trim(), clip: state.edited,
      stroke_follows_peak: $('follow-peak').checked,
    });
    if (request !== preview.requests) return;
    Object.assign(state.clip, { tracks: answer.tracks, sync: answer.sync, sample_times: answer.sample_times });
    draw();
    $('clip-message').innerHTML = answer.valid ? '<span class="pass">lint: no problems</span> – Save writes it' :
      '<span class="fail">lint would refuse this:</span><ul>' +
      answer.issues.map((i) => `<li>${esc(i.field)}: ${esc(i.message)}</li>`).join('') + '</ul>';
    delete $('clip-message').dataset.saved;
  } catch (e) {
    if (request === preview.requests) $('clip-message').innerHTML = `<span class="error">${esc(e.message)}</span>`;
  }
}
$('save-clip').addEventListener('click', saveClip);
$('revert-clip').addEventListener('click', loadClip);
$('mapping').addEventListener('change', () => { state.clip = null; if ($('clip-tab').classList.contains('active')) loadMapping(); });

api('GET', '/api/status').then((s) => {
  $('version').textContent = `${s.version} · mapping ${s.defaults.mapping} · ${s.workers} workers`;
  if (!$('mapping').value) $('mapping').placeholder = s.defaults.mapping;
  if (!$('model').value) $('model').placeholder = s.defaults.model || '(default model)';
}).catch(() => {});
connect();
