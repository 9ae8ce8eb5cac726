// Path editing on the viewport: each object's path of points drawn over the frame — the curve as the
// server samples the object's position, the points as handles to drag (one server drag each, Escape
// cancels).  Coordinates are the canvas's own: the overlay's viewBox is the canvas.
const NS = "http://www.w3.org/2000/svg";

export function pathEditor(svg, studio) {
  let drag = null, seq = 0;

  function paths() {  // the objects with a 2-D path of points
    return Object.entries(studio.documentObjects()).filter(([, o]) => o.path && Array.isArray(o.path.points)
      && o.path.points.length && o.path.points.every((p) => Array.isArray(p) && p.length === 2));
  }

  async function refresh() {
    const {width = 640, height = 360} = studio.canvas();
    svg.setAttribute("viewBox", `0 0 ${width} ${height}`);
    const mine = ++seq, list = paths();
    const curves = await Promise.all(list.map(async ([oid]) => {
      const r = await studio.api(`/api/samples?object=${encodeURIComponent(oid)}&track=position&n=200`);
      return r.ok ? (await r.json()).values : [];
    }));
    if (mine !== seq) return;
    // during a drag only the curves are redrawn: the points stay as the drag has them (the
    // document's copy of them is the drag's start until it is committed)
    for (const old of svg.querySelectorAll(drag ? "polyline" : "*")) old.remove();
    list.forEach(([oid, o], i) => {
      const line = document.createElementNS(NS, "polyline");
      line.setAttribute("points", curves[i].map((p) => p.slice(0, 2).join(",")).join(" "));
      svg.prepend(line);
      if (drag) return;
      o.path.points.forEach((p, index) => {
        const dot = document.createElementNS(NS, "circle");
        Object.entries({cx: p[0], cy: p[1], r: 6, "data-object": oid, "data-index": index}).forEach(([k, v]) => dot.setAttribute(k, v));
        dot.addEventListener("pointerdown", (e) => begin(e, oid, index, p));
        svg.append(dot);
      });
    });
  }

  const canvasPoint = (e) => {  // the pointer in canvas coordinates
    const m = svg.getScreenCTM().inverse(), q = new DOMPoint(e.clientX, e.clientY).matrixTransform(m);
    return [q.x, q.y];
  };

  function begin(e, object, index, point) {
    e.preventDefault();
    drag = {object, index, point, from: canvasPoint(e), moved: false, dot: e.target};
  }

  addEventListener("pointermove", (e) => {
    if (!drag) return;
    const [x, y] = canvasPoint(e), p = [drag.point[0] + x - drag.from[0], drag.point[1] + y - drag.from[1]].map((v) => Math.round(v * 100) / 100);
    if (!drag.moved) { drag.moved = true; studio.dragBegin(); }
    drag.dot.setAttribute("cx", p[0]); drag.dot.setAttribute("cy", p[1]);  // at once; the curve follows from the server
    studio.dragUpdate({op: "move_path_point", object: drag.object, index: drag.index, point: p});
  });
  addEventListener("pointerup", async () => {
    if (drag && drag.moved) { drag = null; await studio.dragCommit(); }
    drag = null;
  });
  addEventListener("keydown", async (e) => {
    if (e.key === "Escape" && drag && drag.moved) { drag = null; await studio.dragCancel(); }
  });

  return {
    refresh,
    pointAt(object, index) {
      const dot = [...svg.querySelectorAll("circle")].find((c) => c.dataset.object === object && Number(c.dataset.index) === index);
      if (!dot) return null;
      const r = dot.getBoundingClientRect();
      return [r.left + r.width / 2, r.top + r.height / 2];
    },
  };
}
