// The inspector: the selected key's time, value (numbers, vectors, a color picker for colors, Euler
// angles or a quaternion for orientation keys), interpolation to the next key, the fields of the modes
// its segments use (from the registry: every registered mode's own fields, as the server describes
// them), easing (a preset or any CSS easing string, its error shown inline) and its parameters, handle
// types; and every field of the object's shape kind (from the model).  Each change is one operation
// sent to the server; a refused one shows the server's message.
function el(tag, props = {}, ...kids) {
  const e = Object.assign(document.createElement(tag), props);
  e.append(...kids);
  return e;
}

function row(text, ...inputs) {
  return el("label", {}, el("span", {textContent: text}), inputs.length > 1 ? el("span", {className: "vector"}, ...inputs) : inputs[0]);
}

function number(value, onChange, name) {
  const input = el("input", {type: "number", step: "any", value: String(value), name});
  input.addEventListener("change", () => { if (input.value !== "" && Number.isFinite(Number(input.value))) onChange(Number(input.value)); });
  return input;
}

function numbers(values, onChange, name) {  // one input per component; a change sends the whole vector
  const inputs = values.map((v, i) => number(v, (x) => onChange(values.map((w, j) => (j === i ? x : w))), `${name}-${i}`));
  return inputs;
}

function choice(options, current, onChange, name) {
  const select = el("select", {name});
  for (const [value, label] of options) select.append(el("option", {value, textContent: label, selected: value === current}));
  select.addEventListener("change", () => onChange(select.value));
  return select;
}

const isColor = (v) => typeof v === "string" && /^#[0-9a-f]{6}$/i.test(v);

function modeFields(spec, index, choices) {
  // [name, field, mode] of the per-key fields of the modes of the segments leaving and arriving at a key
  const orientation = spec.type === "orientation";
  const kind = orientation ? "orientation" : "value";
  const modeOf = (i) => orientation ? spec.interpolation || "slerp" : (spec.keys[i] || {}).interpolation || spec.interpolation || "linear";
  const n = spec.keys.length;
  const modes = new Set(n === 1 ? [modeOf(0)] : [index, index - 1].filter((i) => i >= 0 && i < n - 1).map(modeOf));
  const out = [], seen = new Set();
  for (const mode of modes) {
    for (const [name, f] of Object.entries((((choices.modes || {})[kind] || {})[mode] || {}).key_fields || {})) {
      if (!seen.has(name)) { seen.add(name); out.push([name, f, mode]); }
    }
  }
  return out;
}

export function inspector(panel, studio) {
  let problem = {where: null, text: ""};  // the last refused change, shown beside its field (the panel is rebuilt after each edit)
  async function send(op, where = "inspector") {
    problem = {where: null, text: ""};
    if (!(await studio.edit(op))) { problem = {where, text: studio.error()}; show(); }
  }

  function show() {
    const sel = studio.selection();
    panel.replaceChildren();
    const error = el("div", {className: "error", id: "inspector-error", textContent: problem.where === "inspector" ? problem.text : ""});
    if (!sel.length) { panel.append(el("p", {className: "hint", textContent: "Select a key to edit it."})); return; }
    const ref = sel[0], spec = studio.trackSpec(ref.object, ref.track), k = spec && spec.keys[ref.index];
    if (!k) return;
    const choices = studio.choices();
    panel.append(el("h3", {textContent: `${ref.object}.${ref.track} · key ${ref.index + 1} of ${spec.keys.length}`}));
    panel.append(row("time (s)", number(k.t, (t) => send({op: "move_keys", keys: [ref], dt: t - k.t}), "time")));
    if ("v" in k) {
      const set = (v) => send({op: "set_value", key: ref, value: v});
      if (typeof k.v === "number") panel.append(row("value", number(k.v, set, "value")));
      else if (Array.isArray(k.v)) panel.append(row("value", ...numbers(k.v, set, "value")));
      else {
        const picker = el("input", {type: "color", name: "color", value: isColor(k.v) ? k.v : "#000000"});
        const text = el("input", {type: "text", name: "color-text", value: String(k.v), size: 9});
        picker.addEventListener("input", () => set(picker.value));
        text.addEventListener("change", () => set(text.value));
        panel.append(row("color", picker, text));
      }
    }
    for (const form of ["euler", "quat", "axis"]) {
      if (Array.isArray(k[form])) {
        const order = k.order || spec.order || "YXZ";  // the track's order (heading, pitch, bank unless it says)
        const unit = form === "euler" ? ` (${(k.degrees ?? spec.degrees) === false ? "rad" : "deg"}, ${order})` : "";
        panel.append(row(`${form === "euler" ? "Euler angles" : form}${unit}`,
          ...numbers(k[form], (v) => send({op: "set_fields", key: ref, fields: {[form]: v}}), form)));
      }
    }
    if ("v" in k) {  // a value key (orientation keys have neither a per-key interpolation nor handles)
      panel.append(row("interpolation", choice([["", `(track: ${spec.interpolation || "linear"})`], ...choices.interpolation.map((n) => [n, n])],
        k.interpolation || "", (v) => send({op: "set_interpolation", key: ref, interpolation: v || null}), "interpolation")));
    }
    for (const [name, f, mode] of modeFields(spec, ref.index, choices)) {  // the registry's fields of the modes in use
      const set = (v) => send({op: "set_fields", key: ref, fields: {[name]: v}});
      const given = k[name];
      if (f.schema.type === "number") panel.append(row(`${name} (${mode})`, number(given ?? f.default ?? 0, set, `field-${name}`)));
      else {
        const like = Array.isArray(given) ? given : Array.isArray(k.v) ? k.v.map(() => 0) : Array.isArray(k.quat) ? [0, 0, 0, 0] : null;
        panel.append(like ? row(`${name} (${mode})`, ...numbers(like, set, `field-${name}`))
          : row(`${name} (${mode})`, number(given ?? f.default ?? 0, set, `field-${name}`)));
      }
    }
    const easeText = el("input", {type: "text", name: "ease-text", value: k.ease || "", placeholder: "any CSS easing", size: 18});
    const easeError = el("div", {className: "error", id: "ease-error", textContent: problem.where === "ease" ? problem.text : ""});
    const setEase = (v) => send({op: "set_ease", key: ref, ease: v || null}, "ease");
    easeText.addEventListener("change", () => setEase(easeText.value.trim()));
    panel.append(row("easing", choice([["", "(none)"], ...choices.ease.map((n) => [n, n])], choices.ease.includes(k.ease) ? k.ease : "",
      setEase, "ease")));
    panel.append(row("CSS easing", easeText), easeError);
    if (/^(back|elastic)/.test(k.ease || "")) {
      for (const p of k.ease.startsWith("back") ? ["back"] : ["amplitude", "period"]) {
        panel.append(row(p, number(k[p] ?? spec[p] ?? choices.params[p], (v) => send({op: "set_fields", key: ref, fields: {[p]: v}}), p)));
      }
    }
    const bezier = (i) => i >= 0 && ((spec.keys[i] || {}).interpolation || spec.interpolation) === "bezier";
    for (const side of bezier(ref.index) || bezier(ref.index - 1) ? ["left", "right"] : []) {  // handles shape Bézier segments only
      const type = ((k.handles || {})[side] || {}).type || "auto-clamped";
      panel.append(row(`${side} handle`, choice(choices.handle.map((n) => [n, n]), type,
        (v) => send({op: "set_handle_type", key: ref, side, type: v}), `handle-${side}`)));
    }
    const shape = (studio.objectSpec(ref.object) || {}).shape;
    if (shape) {
      const kind = shape.kind || "rect";
      panel.append(el("h3", {textContent: `${ref.object} · ${kind}`}));
      for (const [name, f] of Object.entries((choices.shapes || {})[kind] || {})) {  // every field of the kind
        const v = name in shape ? shape[name] : f.default;
        const set = (x) => send({op: "set_shape", object: ref.object, field: name, value: x});
        if (typeof v === "number") panel.append(row(name, number(v, set, `shape-${name}`)));
        else if (Array.isArray(v) && v.length <= 4 && v.every((c) => typeof c === "number")) panel.append(row(name, ...numbers(v, set, `shape-${name}`)));
        else if (isColor(v)) {
          const picker = el("input", {type: "color", name: `shape-${name}`, value: v});
          picker.addEventListener("input", () => set(picker.value));
          panel.append(row(name, picker));
        } else if (typeof v === "string" || v == null) {
          const text = el("input", {type: "text", name: `shape-${name}`, value: v ?? "", placeholder: v == null ? "none" : "", size: 14});
          text.addEventListener("change", () => set(text.value === "" ? null : text.value));
          panel.append(row(name, text));
        }
      }
    }
    panel.append(error);
  }
  return {show};
}
