// The dope sheet: a row per object and track, keys as diamonds, drawn on a canvas.  Click selects
// (Shift adds or removes), dragging on empty space box-selects, dragging a selected key retimes the
// selection — snapped to frames unless Alt is held — as one server drag (begin, updates, commit;
// Escape cancels).  Key times come from the server's state; nothing is evaluated here.
export function dopeSheet(canvas, studio) {
  const ctx = canvas.getContext("2d");
  const LEFT = 160, ROW = 22, TOP = 8;
  let rows = [], selection = [], box = null, drag = null;

  const x = (t) => LEFT + (t / studio.duration()) * (canvas.width - LEFT - 12);
  const time = (px) => ((px - LEFT) / (canvas.width - LEFT - 12)) * studio.duration();
  const same = (a, b) => a.object === b.object && a.track === b.track && a.index === b.index;
  const selected = (k) => selection.some((s) => same(s, k));

  function layout() {
    rows = [];
    for (const [object, tracks] of Object.entries(studio.objects())) {
      for (const [track, times] of Object.entries(tracks)) rows.push({object, track, times});
    }
    canvas.height = TOP * 2 + rows.length * ROW;
  }

  function keys() {
    const out = [];
    rows.forEach((r, i) => r.times.forEach((t, index) => {
      const shift = drag && drag.moved && selected({object: r.object, track: r.track, index}) ? drag.dt : 0;
      out.push({object: r.object, track: r.track, index, x: x(t + shift), y: TOP + i * ROW + ROW / 2});
    }));
    return out;
  }

  function draw() {
    ctx.clearRect(0, 0, canvas.width, canvas.height);
    ctx.font = "12px system-ui, sans-serif";
    rows.forEach((r, i) => {
      ctx.fillStyle = i % 2 ? "#2b2c31" : "#303137";
      ctx.fillRect(0, TOP + i * ROW, canvas.width, ROW);
      ctx.fillStyle = "#bbb";
      ctx.fillText(`${r.object}.${r.track}`, 8, TOP + i * ROW + 15);
    });
    for (const k of keys()) {
      ctx.fillStyle = selected(k) ? "#ffb347" : "#d8d8d8";
      ctx.beginPath();
      ctx.moveTo(k.x, k.y - 6); ctx.lineTo(k.x + 6, k.y); ctx.lineTo(k.x, k.y + 6); ctx.lineTo(k.x - 6, k.y);
      ctx.fill();
    }
    const px = x(studio.playhead());
    ctx.strokeStyle = "#4aa3ff"; ctx.beginPath(); ctx.moveTo(px, 0); ctx.lineTo(px, canvas.height); ctx.stroke();
    if (box) {
      ctx.strokeStyle = "#ffb347"; ctx.setLineDash([4, 3]);
      ctx.strokeRect(box.x0, box.y0, box.x1 - box.x0, box.y1 - box.y0); ctx.setLineDash([]);
    }
  }

  function at(e) {
    const r = canvas.getBoundingClientRect();
    return [(e.clientX - r.left) * (canvas.width / r.width), (e.clientY - r.top) * (canvas.height / r.height)];
  }

  function hit(px, py) {
    return keys().find((k) => Math.abs(k.x - px) <= 7 && Math.abs(k.y - py) <= 7) || null;
  }

  canvas.addEventListener("mousedown", (e) => {
    const [px, py] = at(e);
    const k = hit(px, py);
    if (k) {
      const ref = {object: k.object, track: k.track, index: k.index};
      if (e.shiftKey) selection = selected(ref) ? selection.filter((s) => !same(s, ref)) : [...selection, ref];
      else if (!selected(ref)) selection = [ref];
      drag = {x0: px, dt: 0, moved: false, snap: !e.altKey};
    } else {
      if (!e.shiftKey) selection = [];
      box = {x0: px, y0: py, x1: px, y1: py};
    }
    draw();
  });

  addEventListener("mousemove", (e) => {
    const [px, py] = at(e);
    if (box) { box.x1 = px; box.y1 = py; draw(); return; }
    if (!drag || !selection.length) return;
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
      for (const k of keys()) {
        const ref = {object: k.object, track: k.track, index: k.index};
        if (k.x >= xa && k.x <= xb && k.y >= ya && k.y <= yb && !selected(ref)) selection.push(ref);
      }
      box = null;
    } else if (drag && drag.moved) {
      const dt = drag.dt;
      drag = null;
      await studio.dragCommit();
      selection = []; // the keys were re-sorted by time: pick them again
      void dt;
    }
    drag = null;
    draw();
  });

  addEventListener("keydown", async (e) => {
    if (e.key === "Escape" && drag && drag.moved) { drag = null; await studio.dragCancel(); draw(); }
    if ((e.ctrlKey || e.metaKey) && e.key === "a") { e.preventDefault(); selection = keys().map(({object, track, index}) => ({object, track, index})); draw(); }
  });

  return {
    refresh() { layout(); draw(); },
    selection: () => selection.slice(),
    keyAt(object, track, index) {
      const k = keys().find((q) => q.object === object && q.track === track && q.index === index);
      if (!k) return null;
      const r = canvas.getBoundingClientRect();
      return {dope: [r.left + k.x * (r.width / canvas.width), r.top + k.y * (r.height / canvas.height)], graph: null};
    },
  };
}
