// The studio page: the viewport — frames rendered by the server — with scrubbing that updates while
// dragging, play/pause, loop and a play range, frame stepping; the dope sheet, the graph editor, the
// inspector and path editing; the render button; the banner when the file changed on disk.  It
// follows every revision the server announces and evaluates nothing itself.  window.studio is the
// automation contract (see README).
import {dopeSheet} from "/static/dope.js";
import {graphEditor} from "/static/graph.js";
import {inspector} from "/static/inspector.js";
import {pathEditor} from "/static/paths.js";
import {typing} from "/static/timeaxis.js";

const token = new URLSearchParams(location.search).get("token") || "";
const api = (path, init = {}) => fetch(path, {...init, headers: {...(init.headers || {}), "X-Studio-Token": token}});
const $ = (id) => document.getElementById(id);
const view = $("viewport"), bar = $("timeline"), label = $("time"), status = $("status");
let doc = {revision: 0, objects: {}, document: {}}, choices = {interpolation: [], ease: [], handle: [], params: {}};
let duration = 1, fps = 30, playhead = 0, playing = false, pending = 0, span = null, lastError = "", problem = "", dragging = false;

function byId(objects, out = {}) {
  for (const o of objects || []) { out[o.id] = o; byId(o.children, out); }
  return out;
}
const canvasSpec = () => doc.document.canvas || {};
const lastFrame = () => Math.max(0, Math.round(duration * fps));

async function refresh() {
  const s = await (await api("/api/state")).json();
  doc = s;
  choices = s.choices;
  duration = s.duration;  // the scene's, as the server resolved them (a duration may be left to the last key)
  fps = s.fps;
  bar.max = duration;
  if (!span) span = {t0: 0, t1: duration};
  $("range-in").max = $("range-out").max = lastFrame();
  if (!Number($("range-out").value) || Number($("range-out").value) > lastFrame()) $("range-out").value = lastFrame();
  // the viewport keeps the canvas's size before its first frame arrives: nothing below it jumps
  if (canvasSpec().width && canvasSpec().height) { view.width = canvasSpec().width; view.height = canvasSpec().height; }
  status.textContent = `revision ${s.revision}${s.dirty ? " · unsaved" : ""}${problem ? ` · ${problem}` : ""}`;
  dope.refresh();
  panel.show();
  show();
  await Promise.all([graph.refresh(), paths.refresh()]);  // so that idle() means the curves are in too
}

const post = async (path, body = {}) => {
  const r = await api(path, {method: "POST", headers: {"Content-Type": "application/json"}, body: JSON.stringify(body)});
  const answer = await r.json();
  if (!r.ok) { lastError = answer.error; problem = `${r.status}: ${answer.error}`; status.textContent = problem; return null; }
  problem = "";  // the last refusal is shown until something succeeds
  doc = {...doc, ...answer};
  return answer;
};
let chain = Promise.resolve();  // one request in flight at a time, in order
// A body may be a function, called when the request goes: a revision read then, not when it was
// queued.  ``after`` (given the answer) runs in the chain too, so idle() waits for it.
const send = (path, body = {}, after = null) => (chain = chain.then(async () => {
  const answer = await post(path, typeof body === "function" ? body() : body);
  if (after) await after(answer);
  return answer;
}));
const refreshed = async (answer) => { await refresh(); if (answer) autosave(); };
const current = (extra = {}) => () => ({...extra, revision: doc.revision});
const follow = () => { show(); graph.refresh(); paths.refresh(); };  // during a drag: the server's curve and frame

// A drag's updates each carry its total change, so while one is in flight only the newest waiting
// one matters: it replaces any other still waiting (a slow server never builds a backlog).
let waiting = null;
function dragUpdate(op) {
  const queued = waiting !== null;
  waiting = op;
  if (!queued) chain = chain.then(() => { const latest = waiting; waiting = null; return post("/api/drag/update", {op: latest}); }).then(follow);
  return chain;
}

const edit = (op) => send("/api/edit", current({op}), refreshed);  // one operation, one undo step

function show() {  // the latest request wins: a stale frame is never drawn over a newer one
  const seq = ++pending;
  const img = new Image();
  img.onload = () => { if (seq === pending) view.src = img.src; };
  img.src = `/api/frame?t=${playhead.toFixed(6)}&token=${encodeURIComponent(token)}&r=${doc.revision}`;
  label.textContent = `${playhead.toFixed(3)} s · frame ${Math.round(playhead * fps)}`;
  dope.draw();
  graph.draw();
}

function seek(t) { playhead = Math.min(duration, Math.max(0, t)); bar.value = playhead; show(); }
bar.addEventListener("input", () => seek(Number(bar.value)));
$("play").addEventListener("click", toggle);
function toggle() { playing = !playing; $("play").textContent = playing ? "⏸" : "▶"; if (playing) requestAnimationFrame(tick); }
let last = null;
function tick(now) {  // play the range in..out; at its end loop back, or stop
  if (!playing) { last = null; return; }
  const a = Number($("range-in").value) / fps, b = Math.max(a, Number($("range-out").value) / fps);
  if (last !== null) {
    let t = playhead + (now - last) / 1000;
    if (t < a) t = a;
    if (t > b) { if ($("loop").checked) t = a + ((t - a) % Math.max(b - a, 1 / fps)); else { t = b; toggle(); } }
    seek(t);
  }
  last = now;
  requestAnimationFrame(tick);
}

const save = () => send("/api/save", current(), refresh);
let autosaving = null;
function autosave() {
  if (!$("autosave").checked) return;
  clearTimeout(autosaving);
  autosaving = setTimeout(() => { if (doc.dirty && !dragging) save(); }, 1000);
}

addEventListener("keydown", (e) => {
  const ctrl = e.ctrlKey || e.metaKey;
  if (ctrl && e.key.toLowerCase() === "s") { e.preventDefault(); save(); return; }
  if (typing(e)) return;
  if (e.key === " ") { e.preventDefault(); toggle(); }
  if (ctrl && e.key.toLowerCase() === "z") { e.preventDefault(); send(e.shiftKey ? "/api/redo" : "/api/undo", {}, refreshed); }
  if (e.key === "ArrowRight" || e.key === "ArrowLeft") { e.preventDefault(); seek(playhead + (e.key === "ArrowRight" ? 1 : -1) / fps); }
});

const ws = new WebSocket(`ws://${location.host}/api/ws?token=${encodeURIComponent(token)}`);
ws.onmessage = (m) => { if (!dragging && JSON.parse(m.data).revision !== doc.revision) chain = chain.then(refresh); };

// the file changed on disk: reloaded when there is nothing unsaved, else a banner to choose
async function checkDisk() {
  if (dragging) return;
  const r = await api("/api/disk");
  if (!r.ok) return;
  const s = await r.json();
  $("banner").hidden = !(s.disk === "conflict" || s.disk === "broken");
  $("keep-mine").hidden = false;
  if (s.disk === "conflict") $("banner-text").textContent = "The file changed on disk while you have unsaved edits.";
  if (s.disk === "broken") $("banner-text").textContent = `The file on disk is no longer a scene: ${s.error}`;
  if (s.disk === "reloaded") { await refresh(); status.textContent += " · reloaded from disk"; }
}
setInterval(checkDisk, 1000);
$("take-disk").addEventListener("click", () => send("/api/reload", {}, refresh).then(checkDisk));
$("keep-mine").addEventListener("click", () => send("/api/overwrite").then(checkDisk));

$("render").addEventListener("click", async () => {
  const progress = $("render-progress"), film = $("film");
  if (!(await send("/api/render", current()))) return;
  progress.hidden = false; film.hidden = true;
  const events = new EventSource(`/api/render/events?token=${encodeURIComponent(token)}`);
  events.onmessage = (m) => {
    const s = JSON.parse(m.data);
    progress.max = s.total || 1; progress.value = s.done;
    if (s.state === "running") return;
    events.close();
    if (s.state === "done") { film.href = `/assets/${encodeURIComponent(s.file)}`; film.textContent = s.file; film.hidden = false; }
    else status.textContent = s.error;
  };
});

const studio = {
  duration: () => duration, fps: () => fps, playhead: () => playhead, objects: () => doc.objects || {},
  canvas: canvasSpec, api: (path) => api(path), choices: () => choices, error: () => lastError,
  documentObjects: () => byId(doc.document.objects),
  objectSpec: (object) => byId(doc.document.objects)[object],
  trackSpec: (object, track) => {
    const o = byId(doc.document.objects)[object];
    return o && (track === "path.speed" ? o.path.speed : (o.tracks || {})[track]);
  },
  view: () => span || {t0: 0, t1: duration},
  setView: (t0, t1) => { if (t1 - t0 > 1e-6) { span = {t0, t1}; dope.draw(); graph.draw(); } },
  selection: () => dope.selection(),
  select: (list) => dope.select(list),
  reselect: (moved) => dope.reselect(moved),
  selected: () => { graph.refresh(); panel.show(); },
  edit,
  dragBegin: () => { dragging = true; return send("/api/drag/begin", current()); },
  dragUpdate,
  dragCommit: () => send("/api/drag/commit", {}, (answer) => { dragging = false; return refreshed(answer); }),
  dragCancel: () => send("/api/drag/cancel", {}, () => { dragging = false; return refresh(); }),
};
const dope = dopeSheet($("dope"), studio);
const graph = graphEditor($("graph"), studio);
const panel = inspector($("inspector"), studio);
const paths = pathEditor($("paths"), studio);
$("frame-all").addEventListener("click", () => dope.frameAll());
for (const c of [$("dope"), $("graph")]) c.width = Math.max(600, innerWidth - 40);  // as wide as the window

window.studio = {
  state: () => ({revision: doc.revision, playhead, selection: dope.selection(), objects: doc.objects}),
  seek,
  keyAt: (object, track, index) => {
    const at = dope.keyAt(object, track, index);
    return at && {dope: at, graph: graph.keyAt(object, track, index)};
  },
  handleAt: (object, track, index, side, component = 0) => graph.handleAt(object, track, index, side, component),
  pathPointAt: (object, index) => paths.pointAt(object, index),
  curve: (object, track) => graph.curve(object, track),
  select: (list) => dope.select(list),
  view: () => studio.view(),
  idle: () => chain,
};
refresh();
