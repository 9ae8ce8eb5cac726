// The dope sheet: a row per object and track, keys as diamonds, drawn on a canvas.  Click selects
// (Shift adds or removes), a click on a row's name selects its keys, dragging on empty space
// box-selects, dragging a selected key retimes the selection — snapped to frames unless Alt is held —
// as one server drag (begin, updates, commit; Escape cancels).  Ctrl+C / Ctrl+V copy and paste keys at
// the playhead keeping their spacing, Delete deletes them, I inserts a key on each of their tracks at the
// playhead (on the curve); Ctrl+wheel zooms about the cursor, the wheel pans, Home frames all.  Key times come from the server's state; nothing is evaluated here.
import {LEFT, RIGHT, oncePerFrame, timeAxis, typing} from "/static/timeaxis.js";

export function dopeSheet(canvas, studio) {
  const ctx = canvas.getContext("2d");
  const ROW = 22, TOP = 8;
  let rows = [], selection = [], box = null, drag = null, clipboard = [];

  const {x, time, at, page} = timeAxis(canvas, studio, LEFT, RIGHT);
  const same = (a, b) => a.object === b.object && a.track === b.track && a.index === b.index;
  const selected = (k) => selection.some((s) => same(s, k));
  const ref = ({object, track, index}) => ({object, track, index});

  function layout() {
    rows = [];
    for (const [object, tracks] of Object.entries(studio.objects())) {
      for (const [track, times] of Object.entries(tracks)) rows.push({object, track, times});
    }
    canvas.height = TOP * 2 + Math.max(rows.length, 1) * ROW;
  }

  function keys() {
    const out = [];
    rows.forEach((r, i) => r.times.forEach((t, index) => {
      const shift = drag && drag.moved && selected({object: r.object, track: r.track, index}) ? drag.dt : 0;
      out.push({object: r.object, track: r.track, index, t, x: x(t + shift), y: TOP + i * ROW + ROW / 2});
    }));
    return out;
  }

  const draw = oncePerFrame(paint);

  function paint() {
    ctx.clearRect(0, 0, canvas.width, canvas.height);
    ctx.font = "12px system-ui, sans-serif";
    rows.forEach((r, i) => {
      ctx.fillStyle = i % 2 ? "#2b2c31" : "#303137";
      ctx.fillRect(0, TOP + i * ROW, canvas.width, ROW);
    });
    ctx.save();
    ctx.beginPath(); ctx.rect(LEFT - 8, 0, canvas.width - LEFT + 8, canvas.height); ctx.clip();
    const fill = (sel) => {
      ctx.fillStyle = sel ? "#ffb347" : "#d8d8d8";
      ctx.beginPath();
      for (const k of keys()) {
        if (selected(k) !== sel || k.x < LEFT - 8 || k.x > canvas.width) continue;
        ctx.moveTo(k.x, k.y - 6); ctx.lineTo(k.x + 6, k.y); ctx.lineTo(k.x, k.y + 6); ctx.lineTo(k.x - 6, k.y); ctx.closePath();
      }
      ctx.fill();
    };
    fill(false); fill(true);
    const px = x(studio.playhead());
    ctx.strokeStyle = "#4aa3ff"; ctx.beginPath(); ctx.moveTo(px, 0); ctx.lineTo(px, canvas.height); ctx.stroke();
    ctx.restore();
    rows.forEach((r, i) => {
      ctx.fillStyle = "#303137"; ctx.fillRect(0, TOP + i * ROW, LEFT - 8, ROW);
      ctx.fillStyle = "#bbb"; ctx.fillText(`${r.object}.${r.track}`, 8, TOP + i * ROW + 15);
    });
    if (box) {
      ctx.strokeStyle = "#ffb347"; ctx.setLineDash([4, 3]);
      ctx.strokeRect(box.x0, box.y0, box.x1 - box.x0, box.y1 - box.y0); ctx.setLineDash([]);
    }
  }

  const hit = (px, py) => keys().find((k) => Math.abs(k.x - px) <= 7 && Math.abs(k.y - py) <= 7) || null;

  function select(list) { selection = list; studio.selected(); draw(); }

  canvas.addEventListener("mousedown", (e) => {
    const [px, py] = at(e);
    if (px < LEFT - 8) {  // a row's name: all its keys
      const i = Math.floor((py - TOP) / ROW);
      if (rows[i]) select(rows[i].times.map((_, index) => ({object: rows[i].object, track: rows[i].track, index})));
      return;
    }
    const k = hit(px, py);
    if (k) {
      const r = ref(k);
      if (e.shiftKey) select(selected(r) ? selection.filter((s) => !same(s, r)) : [...selection, r]);
      else if (!selected(r)) select([r]);
      drag = {x0: px, dt: 0, moved: false, was: selection.map((s) => ({...s, t: timeOf(s)}))};  // times as the drag began
    } else {
      if (!e.shiftKey) select([]);
      box = {x0: px, y0: py, x1: px, y1: py};
    }
    draw();
  });

  addEventListener("mousemove", (e) => {
    if (!box && !drag) return;
    const [px, py] = at(e);
    if (box) { box.x1 = px; box.y1 = py; draw(); return; }
    if (!selection.length) return;
    let dt = time(px) - time(drag.x0);
    if (!e.altKey) dt = Math.round(dt * studio.fps()) / studio.fps();  // snap to whole frames
    if (!drag.moved && dt !== 0) { drag.moved = true; studio.dragBegin(); }
    if (drag.moved && dt !== drag.dt) {
      drag.dt = dt;
      studio.dragUpdate({op: "move_keys", keys: selection, dt});
    }
    draw();  // the dragged keys move here at once; the server's curve and frame follow
  });

  addEventListener("mouseup", async () => {
    if (box) {
      const [xa, xb] = [Math.min(box.x0, box.x1), Math.max(box.x0, box.x1)];
      const [ya, yb] = [Math.min(box.y0, box.y1), Math.max(box.y0, box.y1)];
      const add = keys().filter((k) => k.x >= xa && k.x <= xb && k.y >= ya && k.y <= yb && !selected(k)).map(ref);
      box = null;
      select([...selection, ...add]);
    } else if (drag && drag.moved) {
      const moved = drag.was.map((s) => ({...s, t: s.t + drag.dt}));
      drag = null;
      await studio.dragCommit();
      reselect(moved);  // the keys were re-sorted by time: pick them again by their new times
    }
    drag = null;
    draw();
  });

  const timeOf = (s) => (studio.objects()[s.object] || {})[s.track][s.index];
  function reselect(moved) {
    const found = [];
    for (const m of moved) {
      const times = (studio.objects()[m.object] || {})[m.track] || [];
      const index = times.findIndex((t) => Math.abs(t - m.t) < 1e-9);
      if (index >= 0) found.push({object: m.object, track: m.track, index});
    }
    select(found);
  }

  function frameAll() {
    const all = keys().map((k) => k.t);
    let [a, b] = all.length ? [Math.min(...all), Math.max(...all)] : [0, studio.duration()];
    if (b - a < 1e-9) { a -= 0.5; b += 0.5; }
    const pad = (b - a) * 0.05;
    studio.setView(a - pad, b + pad);
  }

  addEventListener("keydown", async (e) => {
    if (typing(e)) return;
    const ctrl = e.ctrlKey || e.metaKey;
    if (e.key === "Escape" && drag && drag.moved) { drag = null; await studio.dragCancel(); draw(); }
    if (ctrl && e.key === "a") { e.preventDefault(); select(keys().map(ref)); }
    if (ctrl && e.key === "c" && selection.length) {
      clipboard = selection.map((s) => ({object: s.object, track: s.track, key: structuredClone(studio.trackSpec(s.object, s.track).keys[s.index])}));
    }
    if (ctrl && e.key === "v" && clipboard.length) {
      e.preventDefault();
      const start = Math.min(...clipboard.map((c) => c.key.t)), at = studio.playhead();
      const pasted = clipboard.map((c) => ({object: c.object, track: c.track, t: at + c.key.t - start}));
      if (await studio.edit({op: "paste_keys", keys: clipboard, at})) reselect(pasted);
    }
    if ((e.key === "Delete" || e.key === "Backspace") && selection.length) {
      e.preventDefault();
      if (await studio.edit({op: "delete_keys", keys: selection})) select([]);
    }
    if (e.key.toLowerCase() === "i" && !ctrl && selection.length) {  // Insert Keyframe: on the curve, at the playhead
      const tracks = [...new Map(selection.map((s) => [`${s.object}\u0001${s.track}`, {object: s.object, track: s.track}])).values()];
      const t = Math.round(studio.playhead() * 1e9) / 1e9;
      if (await studio.edit({op: "insert_key", tracks, t})) reselect(tracks.map((k) => ({...k, t})));
    }
    if (e.key === "Home") { e.preventDefault(); frameAll(); }
  });

  return {
    refresh() { layout(); selection = selection.filter((s) => ((studio.objects()[s.object] || {})[s.track] || []).length > s.index); draw(); },
    draw, frameAll, select, reselect,
    selection: () => selection.slice(),
    keyAt(object, track, index) {
      const k = keys().find((q) => q.object === object && q.track === track && q.index === index);
      return k ? page(k.x, k.y) : null;
    },
  };
}
