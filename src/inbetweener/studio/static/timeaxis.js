// The time axis the dope sheet and the graph editor share: the studio's view (t0, t1) across a
// canvas's width, the mouse in canvas pixels, and the wheel — Ctrl+wheel zooms keeping the time under
// the cursor fixed, the wheel alone pans — and the little they both need besides: a draw coalesced to one
// paint per animation frame, and whether a key press belongs to a text field.
export const LEFT = 160, RIGHT = 12;  // margins: the names of rows (or the value axis), and a little room

export function timeAxis(canvas, studio, left = LEFT, right = RIGHT) {
  const span = () => canvas.width - left - right;
  const x = (t) => { const v = studio.view(); return left + ((t - v.t0) / (v.t1 - v.t0)) * span(); };
  const time = (px) => { const v = studio.view(); return v.t0 + ((px - left) / span()) * (v.t1 - v.t0); };
  const at = (e) => {
    const r = canvas.getBoundingClientRect();
    return [(e.clientX - r.left) * (canvas.width / r.width), (e.clientY - r.top) * (canvas.height / r.height)];
  };
  const page = (px, py) => {  // canvas pixels to page CSS pixels
    const r = canvas.getBoundingClientRect();
    return [r.left + px * (r.width / canvas.width), r.top + py * (r.height / canvas.height)];
  };
  canvas.addEventListener("wheel", (e) => {
    e.preventDefault();
    const v = studio.view();
    if (e.ctrlKey || e.metaKey) {
      const tc = time(at(e)[0]), k = Math.exp(e.deltaY * 0.002);
      studio.setView(tc - (tc - v.t0) * k, tc + (v.t1 - tc) * k);
    } else {
      const dt = ((e.deltaX || e.deltaY) / span()) * (v.t1 - v.t0);
      studio.setView(v.t0 + dt, v.t1 + dt);
    }
  }, {passive: false});
  return {x, time, at, page};
}

// keys typed into a field belong to the field; elsewhere (a checkbox, a button, a canvas) they are shortcuts
export const typing = (e) => e.target instanceof HTMLSelectElement || e.target instanceof HTMLTextAreaElement
  || (e.target instanceof HTMLInputElement && !["checkbox", "button", "range"].includes(e.target.type));

// a canvas's draw(): paint at most once per animation frame, however many events ask for it
export function oncePerFrame(paint) {
  let queued = false;
  return () => {
    if (queued) return;
    queued = true;
    requestAnimationFrame(() => { queued = false; paint(); });
  };
}
