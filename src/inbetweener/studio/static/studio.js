// The studio page: the viewport — frames rendered by the server — with scrubbing that updates while
// dragging, play/pause and frame stepping, and the dope sheet; it follows every revision the server
// announces and evaluates nothing itself.  window.studio is the automation contract (see README).
import {dopeSheet} from "/static/dope.js";
const token = new URLSearchParams(location.search).get("token") || "";
const api = (path, init = {}) => fetch(path, {...init, headers: {...(init.headers || {}), "X-Studio-Token": token}});
const view = document.getElementById("viewport"), bar = document.getElementById("timeline");
const label = document.getElementById("time"), status = document.getElementById("status");
let doc = {revision: 0, objects: {}}, duration = 1, fps = 30, playhead = 0, playing = false, pending = 0;

async function refresh() {
  const s = await (await api("/api/state")).json();
  doc = s;
  const canvas = s.document.canvas || {};
  duration = canvas.duration || s.document.duration || 1;
  fps = canvas.fps || s.document.fps || 30;
  bar.max = duration;
  // the viewport keeps the canvas's size before its first frame arrives: nothing below it jumps
  if (canvas.width && canvas.height) { view.width = canvas.width; view.height = canvas.height; }
  status.textContent = `revision ${s.revision}${s.dirty ? " · unsaved" : ""}`;
  dope.refresh();
  show();
}

const post = async (path, body = {}) => {
  const r = await api(path, {method: "POST", headers: {"Content-Type": "application/json"}, body: JSON.stringify(body)});
  const answer = await r.json();
  if (!r.ok) { status.textContent = answer.error; return null; }
  doc = {...doc, ...answer};
  return answer;
};
let chain = Promise.resolve();  // one request in flight at a time, in order
const send = (path, body) => (chain = chain.then(() => post(path, body)).then(() => show()));

function show() {  // the latest request wins: a stale frame is never drawn over a newer one
  const seq = ++pending;
  const url = `/api/frame?t=${playhead.toFixed(6)}&token=${encodeURIComponent(token)}&r=${doc.revision}`;
  const img = new Image();
  img.onload = () => { if (seq === pending) view.src = img.src; };
  img.src = url;
  label.textContent = `${playhead.toFixed(3)} s`;
}

bar.addEventListener("input", () => { playhead = Number(bar.value); show(); });
document.getElementById("play").addEventListener("click", toggle);
function toggle() { playing = !playing; if (playing) requestAnimationFrame(tick); }
let last = null;
function tick(now) {
  if (!playing) { last = null; return; }
  if (last !== null) { playhead = (playhead + (now - last) / 1000) % duration; bar.value = playhead; show(); }
  last = now;
  requestAnimationFrame(tick);
}
addEventListener("keydown", (e) => {
  if (e.key === " ") { e.preventDefault(); toggle(); }
  if ((e.ctrlKey || e.metaKey) && e.key.toLowerCase() === "z") { e.preventDefault(); send(e.shiftKey ? "/api/redo" : "/api/undo").then(refresh); }
  if ((e.ctrlKey || e.metaKey) && e.key.toLowerCase() === "s") { e.preventDefault(); send("/api/save", {revision: doc.revision}).then(refresh); }
  if (e.key === "ArrowRight" || e.key === "ArrowLeft") {
    playhead = Math.min(duration, Math.max(0, playhead + (e.key === "ArrowRight" ? 1 : -1) / fps));
    bar.value = playhead; show();
  }
});

const ws = new WebSocket(`ws://${location.host}/api/ws?token=${encodeURIComponent(token)}`);
ws.onmessage = (m) => { if (JSON.parse(m.data).revision !== doc.revision) refresh(); };

const dope = dopeSheet(document.getElementById("dope"), {
  duration: () => duration, fps: () => fps, playhead: () => playhead, objects: () => doc.objects || {},
  dragBegin: () => send("/api/drag/begin", {revision: doc.revision}),
  dragUpdate: (op) => send("/api/drag/update", {op}),
  dragCommit: () => send("/api/drag/commit").then(refresh),
  dragCancel: () => send("/api/drag/cancel").then(refresh),
});

window.studio = {
  state: () => ({revision: doc.revision, playhead, selection: dope.selection(), objects: doc.objects}),
  seek: (t) => { playhead = t; bar.value = t; show(); },
  keyAt: (object, track, index) => dope.keyAt(object, track, index),
  idle: () => chain,
};
refresh();
