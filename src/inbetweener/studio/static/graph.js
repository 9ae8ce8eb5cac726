// The graph editor: the curves of the selected keys' tracks — each component of a vector or color its
// own curve, as in Blender — with their keys and, for selected keys, their Bézier handles.  Every
// curve, key and handle position is the server's (/api/samples, the evaluator `bake` uses); the page
// only draws them and sends operations.  Dragging a key moves it in time (snapped to frames unless Alt)
// and value; dragging a handle sets it — an auto handle becomes aligned and a vector one free, as in
// Blender; Shift drags finely (a tenth).  A whole drag is one server drag: one undo step, Escape cancels.
import {LEFT, RIGHT, oncePerFrame, timeAxis} from "/static/timeaxis.js";

const COLORS = ["#ff6b6b", "#6bd66b", "#6b9bff", "#e6d36b"];
const TOP = 12, BOTTOM = 12, AUTO = ["auto", "auto-clamped"];
const id = (o, t) => `${o}\u0001${t}`;
const columns = (rows) => rows.map((r) => (Array.isArray(r) ? r : [r]));  // n x dim, a scalar as one component

export function graphEditor(canvas, studio) {
  const ctx = canvas.getContext("2d");
  const {x, time, at, page} = timeAxis(canvas, studio, LEFT, RIGHT);
  let shown = [], curves = new Map(), range = {v0: 0, v1: 1}, drag = null, seq = 0;

  const y = (v) => TOP + (1 - (v - range.v0) / (range.v1 - range.v0)) * (canvas.height - TOP - BOTTOM);
  const value = (py) => range.v0 + (1 - (py - TOP) / (canvas.height - TOP - BOTTOM)) * (range.v1 - range.v0);
  const selectedKeys = (o, t) => new Set(studio.selection().filter((s) => s.object === o && s.track === t).map((s) => s.index));

  async function refresh() {  // the selected tracks' samples for the document as it is now (the latest request wins)
    const picked = [...new Map(studio.selection().map((s) => [id(s.object, s.track), {object: s.object, track: s.track}])).values()];
    if (picked.length) shown = picked;
    const mine = ++seq, n = Math.max(200, Math.min(600, Math.round(canvas.width / 2)));  // a sample every other pixel
    const fetched = await Promise.all(shown.map(async (s) => {
      const r = await studio.api(`/api/samples?object=${encodeURIComponent(s.object)}&track=${encodeURIComponent(s.track)}&n=${n}`);
      return r.ok ? [id(s.object, s.track), {...s, ...(await r.json())}] : null;
    }));
    if (mine !== seq) return;
    curves = new Map(fetched.filter(Boolean));
    if (!drag) fit();
    draw();
  }

  function fit() {  // the value axis spans every shown value and handle (kept still during a drag)
    let lo = Infinity, hi = -Infinity;
    const take = (rows) => { for (const r of columns(rows)) for (const v of r) { if (v < lo) lo = v; if (v > hi) hi = v; } };
    for (const c of curves.values()) {
      take(c.values); take(c.key_values);
      if (c.handles) { take(c.handles.left[1]); take(c.handles.right[1]); }
    }
    if (!Number.isFinite(lo)) { lo = 0; hi = 1; }
    if (hi - lo < 1e-9) { lo -= 0.5; hi += 0.5; }
    const pad = (hi - lo) * 0.08;
    range = {v0: lo - pad, v1: hi + pad};
  }

  const draw = oncePerFrame(paint);

  // where a key or handle is drawn now: the server's position, or the drag's own while it waits for the server
  function keyPoint(c, i, comp) {
    if (drag && drag.kind === "key" && drag.moved && drag.was.some((k) => k.object === c.object && k.track === c.track && k.index === i)) {
      const b = drag.base.get(id(c.object, c.track)) || c;  // from where the drag began, not where the server has it yet
      return [x(b.keys[i] + drag.dt), y(columns(b.key_values)[i][comp] + (comp === drag.comp ? drag.dv : 0))];
    }
    return [x(c.keys[i]), y(columns(c.key_values)[i][comp])];
  }
  function handlePoint(c, i, side, comp) {
    if (drag && drag.kind === "handle" && drag.moved && drag.object === c.object && drag.track === c.track
        && drag.index === i && drag.side === side && drag.comp === comp) return [x(drag.ht), y(drag.hv)];
    const h = c.handles[side];
    return [x(columns(h[0])[i][comp]), y(columns(h[1])[i][comp])];
  }

  function paint() {
    ctx.clearRect(0, 0, canvas.width, canvas.height);
    ctx.font = "11px system-ui, sans-serif";
    ctx.fillStyle = "#bbb";
    for (let k = 0; k <= 4; k++) {  // the value axis
      const v = range.v0 + ((range.v1 - range.v0) * k) / 4, py = y(v);
      ctx.strokeStyle = "#34353b"; ctx.beginPath(); ctx.moveTo(LEFT, py); ctx.lineTo(canvas.width, py); ctx.stroke();
      ctx.fillText(Number(v.toPrecision(4)).toString(), 8, py + 4);
    }
    ctx.save();
    ctx.beginPath(); ctx.rect(LEFT - 8, 0, canvas.width - LEFT + 8, canvas.height); ctx.clip();
    for (const c of curves.values()) {
      const vals = columns(c.values), dim = vals[0] ? vals[0].length : 0, sel = selectedKeys(c.object, c.track);
      for (let comp = 0; comp < dim; comp++) {
        ctx.strokeStyle = COLORS[comp % COLORS.length]; ctx.lineWidth = 1.5; ctx.beginPath();
        c.times.forEach((t, j) => (j ? ctx.lineTo(x(t), y(vals[j][comp])) : ctx.moveTo(x(t), y(vals[j][comp]))));
        ctx.stroke(); ctx.lineWidth = 1;
        ctx.fillStyle = "#e0e0e0"; ctx.beginPath();
        for (let i = 0; i < c.keys.length; i++) { if (!sel.has(i)) { const [px, py] = keyPoint(c, i, comp); ctx.rect(px - 3, py - 3, 6, 6); } }
        ctx.fill();
        for (const i of sel) {
          if (i >= c.keys.length) continue;
          const [kx, ky] = keyPoint(c, i, comp);
          if (c.handles) {
            for (const side of ["left", "right"]) {
              const [hx, hy] = handlePoint(c, i, side, comp);
              ctx.strokeStyle = "#aaa"; ctx.beginPath(); ctx.moveTo(kx, ky); ctx.lineTo(hx, hy); ctx.stroke();
              ctx.fillStyle = "#fff"; ctx.beginPath(); ctx.arc(hx, hy, 4, 0, 2 * Math.PI); ctx.fill();
            }
          }
          ctx.fillStyle = "#ffb347"; ctx.fillRect(kx - 4, ky - 4, 8, 8);
        }
      }
    }
    const px = x(studio.playhead());
    ctx.strokeStyle = "#4aa3ff"; ctx.beginPath(); ctx.moveTo(px, 0); ctx.lineTo(px, canvas.height); ctx.stroke();
    ctx.restore();
  }

  function hit(px, py) {  // handles of selected keys first, then any key
    const near = ([qx, qy]) => Math.abs(qx - px) <= 6 && Math.abs(qy - py) <= 6;
    for (const c of curves.values()) {
      const dim = columns(c.key_values)[0].length;
      for (const i of selectedKeys(c.object, c.track)) {
        for (let comp = 0; c.handles && comp < dim && i < c.keys.length; comp++) {
          for (const side of ["left", "right"]) if (near(handlePoint(c, i, side, comp))) return {kind: "handle", c, index: i, side, comp};
        }
      }
      for (let i = 0; i < c.keys.length; i++) {
        for (let comp = 0; comp < dim; comp++) if (near(keyPoint(c, i, comp))) return {kind: "key", c, index: i, comp};
      }
    }
    return null;
  }

  canvas.addEventListener("mousedown", (e) => {
    const [px, py] = at(e);
    const h = hit(px, py);
    const ref = h && {object: h.c.object, track: h.c.track, index: h.index};
    if (!h) { if (!e.shiftKey) studio.select([]); return; }
    if (h.kind === "key") {
      const sel = studio.selection(), same = (s) => s.object === ref.object && s.track === ref.track && s.index === ref.index;
      if (e.shiftKey) studio.select(sel.some(same) ? sel.filter((s) => !same(s)) : [...sel, ref]);
      else if (!sel.some(same)) studio.select([ref]);
    }
    const start = h.kind === "handle" ? handleStart(h) : {};
    const times = studio.objects();
    drag = {kind: h.kind, ...ref, side: h.side, comp: h.comp, x0: px, y0: py, moved: false, dt: 0, dv: 0, ...start,
            keys: studio.selection(), was: studio.selection().map((k) => ({...k, t: times[k.object][k.track][k.index]})),
            values: studio.selection().map((k) => studio.trackSpec(k.object, k.track).keys[k.index].v), base: curves};
  });

  function handleStart(h) {  // the key and both its handles as the server has them, and their types
    const {c, index: i, side} = h, other = side === "left" ? "right" : "left";
    const spec = studio.trackSpec(c.object, c.track).keys[i].handles || {};
    const at = (s) => [columns(c.handles[s][0])[i], columns(c.handles[s][1])[i]];
    return {t: c.keys[i], p: columns(c.key_values)[i], own: at(side), theirs: at(other), other, scalar: !Array.isArray(c.key_values[i]),
            type: (spec[side] || {}).type || "auto-clamped", otherType: (spec[other] || {}).type || "auto-clamped",
            ht: columns(c.handles[side][0])[i][h.comp], hv: columns(c.handles[side][1])[i][h.comp]};
  }

  addEventListener("mousemove", (e) => {
    if (!drag) return;
    const [px, py] = at(e), fine = e.shiftKey ? 0.1 : 1;
    let dt = (time(px) - time(drag.x0)) * fine;
    const dv = (value(py) - value(drag.y0)) * fine;
    if (drag.kind === "key" && !e.altKey) dt = Math.round(dt * studio.fps()) / studio.fps();
    if (dt === drag.dt && dv === drag.dv) return;
    const op = drag.kind === "key" ? keyOp(dt, dv) : handleOp(dt, dv);
    if (!op) return;
    if (!drag.moved) { drag.moved = true; studio.dragBegin(); }
    drag.dt = dt; drag.dv = dv;
    studio.dragUpdate(op);
    draw();  // the dragged glyph moves here at once; the curve follows from the server
  });

  function keyOp(dt, dv) {
    const ops = [];
    for (const [n, k] of drag.keys.entries()) {
      const v = drag.values[n];  // as they were when the drag began: each update is the drag's total change
      if (typeof v === "number") ops.push({op: "set_value", key: k, value: v + dv});
      else if (Array.isArray(v) && drag.comp < v.length) ops.push({op: "set_value", key: k, value: v.map((c, j) => (j === drag.comp ? c + dv : c))});
    }
    if (dt !== 0) ops.push({op: "move_keys", keys: drag.keys, dt});  // last: it re-sorts the keys
    return ops.length ? {op: "batch", ops} : null;
  }

  function handleOp(dt, dv) {
    const d = drag, c = d.comp;
    d.ht = d.side === "left" ? Math.min(d.t, d.own[0][c] + dt) : Math.max(d.t, d.own[0][c] + dt);
    d.hv = d.own[1][c] + dv;
    const offset = (h, comp) => h[1][comp] - d.p[comp];
    const dvOf = (h, mine) => (d.scalar ? (mine ? d.hv - d.p[0] : offset(h, 0)) : d.p.map((_, j) => (mine && j === c ? d.hv - d.p[j] : offset(h, j))));
    const key = {object: d.object, track: d.track, index: d.index};
    const ops = [];
    let type = d.type;
    if (AUTO.includes(d.type)) {  // Blender: moving an auto handle makes both of the key's handles aligned
      type = "aligned";
      ops.push({op: "set_handle", key, side: d.other, type, dt: d.theirs[0][c] - d.t, dv: dvOf(d.theirs, false)});
    } else if (d.type === "vector") type = "free";
    ops.push({op: "set_handle", key, side: d.side, type, dt: d.ht - d.t, dv: dvOf(d.own, true)});
    return {op: "batch", ops};
  }

  addEventListener("mouseup", async () => {
    if (!drag) return;
    const d = drag;
    if (d.moved) {
      await studio.dragCommit();
      if (d.kind === "key" && d.dt !== 0) studio.reselect(d.was.map((k) => ({...k, t: k.t + d.dt})));
    }
    drag = null;
    draw();
  });

  addEventListener("keydown", async (e) => {
    if (e.key === "Escape" && drag && drag.moved) { drag = null; await studio.dragCancel(); draw(); }
  });

  const locate = (object, track) => curves.get(id(object, track));
  return {
    refresh, draw,
    keyAt(object, track, index, comp = 0) {
      const c = locate(object, track);
      return c && index < c.keys.length ? page(...keyPoint(c, index, comp)) : null;
    },
    handleAt(object, track, index, side, comp = 0) {
      const c = locate(object, track);
      return c && c.handles && index < c.keys.length ? page(...handlePoint(c, index, side, comp)) : null;
    },
    curve: (object, track) => locate(object, track) || null,
  };
}
