// coursekit explorer, the UI: the page around the views, driven by an anywidget-like model
// (get, set, save_changes, on, off) so that it runs the same in JupyterLab and in the static book:
//
// - mountStatic(el): the explorer mounted, without a kernel (model.js's staticModelOf), on the JSON
//   of coursekit.views.explorer_web.static_state inside el;
// - mount(el, model): the plant buttons, the two panels (views.js), the sliders and number
//   boxes, the status line and the flags; dragging on the s-plane (mouse, pen, touch); the
//   traits written back while dragging and followed when Python sets them;
// - typed input: parseTyped (a decimal point or comma, an exponent, a minus sign) and
//   checkTyped (the value or a message naming the field and its allowed range);
// - PARAM_NAMES and LABELS: the controls, in the order they are shown, and their labels.

import { isFiniteC, fmt, fmtC } from "./numerics.js";
import { compute, overshootText } from "./loop.js";
import { COLORS, drawLocusPanel, drawStepPanel } from "./views.js";
import { staticModelOf } from "./model.js";

// ------------------------------------------------------------------ the page: models

export const PARAM_NAMES = ["pd_zero", "pi_zero", "gain", "sample_time", "overshoot_pct", "settling_time"];
export const LABELS = {
  pd_zero: "PD zero z_PD (zero at s = −z_PD)",
  pi_zero: "PI zero z_PI (zero at s = −z_PI)",
  gain: "Gain K (= K_d)",
  sample_time: "Sample time T (s)",
  overshoot_pct: "Maximum overshoot (%)",
  settling_time: "Settling time, 2 % (s)",
};

export function mountStatic(el) {
  return mount(el, staticModelOf(el, "mountStatic"));
}

// ------------------------------------------------------------------ the page: style

const CSS = `
.ckx{font:14px/1.4 system-ui,-apple-system,"Segoe UI",Roboto,sans-serif;color:#1b1b1b;max-width:1100px;box-sizing:border-box}
.ckx *{box-sizing:border-box}
.ckx-top{display:flex;flex-wrap:wrap;gap:6px 12px;align-items:center;margin:0 0 6px}
.ckx-group{display:flex;flex-wrap:wrap;gap:6px;align-items:center}
.ckx button{font:inherit;min-height:44px;height:auto;padding:4px 10px;border:1px solid #5a5a5a;border-radius:4px;background:#fff;color:#1b1b1b;cursor:pointer;white-space:normal;text-align:center}
.ckx button[aria-pressed="true"]{background:#1f4e8c;border-color:#1f4e8c;color:#fff}
.ckx button:focus-visible,.ckx input:focus-visible,.ckx canvas:focus-visible{outline:2px solid #c05000;outline-offset:2px}
.ckx-title{margin:0 0 6px;font-size:13px;color:#333}
.ckx-panels{display:grid;grid-template-columns:minmax(0,1fr) minmax(0,1fr);gap:12px}
.ckx.ckx-narrow .ckx-panels{grid-template-columns:minmax(0,1fr)}
.ckx-panel{margin:0;min-width:0}
.ckx-panel figcaption{font-size:13px;font-weight:600;margin:0 0 3px}
.ckx-legend{font-size:12px;font-weight:400;color:#333;display:flex;flex-wrap:wrap;gap:2px 10px;margin:3px 0 0}
.ckx-stack{display:block;font-size:12px;font-weight:400;color:#333}
.ckx-stack:empty{display:none}
.ckx-sw{display:inline-block;width:14px;height:3px;vertical-align:middle;margin-right:4px}
.ckx canvas{display:block;width:100%;height:300px;border:1px solid #bbb;border-radius:3px;background:#fff}
.ckx.ckx-narrow canvas{height:250px}
.ckx-locus{touch-action:none}
.ckx-controls{display:grid;grid-template-columns:max-content minmax(80px,1fr) 8em;gap:6px 10px;align-items:center;margin:10px 0 4px}
.ckx.ckx-narrow .ckx-controls{grid-template-columns:minmax(0,1fr) 7em}
.ckx.ckx-narrow .ckx-lab{grid-column:1/-1;margin-bottom:-4px}
.ckx-controls input[type=range]{width:100%;margin:0;height:40px;-webkit-appearance:none;appearance:none;background:transparent;cursor:pointer}
.ckx-controls input[type=range]::-webkit-slider-runnable-track{height:6px;background:#c4c4c4;border-radius:3px}
.ckx-controls input[type=range]::-webkit-slider-thumb{-webkit-appearance:none;appearance:none;width:28px;height:28px;margin-top:-11px;border-radius:50%;background:#1f4e8c;border:2px solid #fff;box-shadow:0 0 0 1px #1f4e8c}
.ckx-controls input[type=range]::-moz-range-track{height:6px;background:#c4c4c4;border-radius:3px}
.ckx-controls input[type=range]::-moz-range-thumb{width:28px;height:28px;border-radius:50%;background:#1f4e8c;border:2px solid #fff}
.ckx-ferr{grid-column:1/-1;margin:-2px 0 2px;color:#a00018;font-weight:600;font-size:13px;overflow-wrap:anywhere}
.ckx-ferr:empty{display:none}
.ckx-controls input[type=text]{width:100%;font:inherit;font-size:16px;min-height:40px;padding:2px 4px;border:1px solid #5a5a5a;border-radius:3px}
.ckx-controls input[aria-invalid="true"]{border:2px solid #b00020;background:#fff0f0}
.ckx-status{margin:6px 0 2px;font-variant-numeric:tabular-nums;overflow-wrap:anywhere}
.ckx-msg{margin:2px 0;min-height:1.4em;overflow-wrap:anywhere}
.ckx-msg.ckx-error{color:#a00018;font-weight:600}
.ckx-msg.ckx-note{color:#6b3d00;font-weight:600}
.ckx-flags{margin:2px 0 0;padding-left:1.2em;font-size:12px;color:#333;overflow-wrap:anywhere}
`;

// ------------------------------------------------------------------ the page: mount

let MOUNTS = 0;

function element(tag, attrs = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === "class") e.className = v; else if (k === "text") e.textContent = v; else e.setAttribute(k, v);
  }
  for (const c of children) e.append(c);
  return e;
}

function shown(v, digits) { // the text a number box shows: exact for typed values, short for drags
  if (!Number.isFinite(v)) return String(v);
  return String(parseFloat(v.toPrecision(digits)));
}

export function parseTyped(text) {
  // a typed number: a decimal point or a decimal comma ("5,3" = 5.3, as typed in Brazil),
  // an exponent, a leading minus sign (- or \u2212); NaN if it is not a number
  const s = String(text).trim().replace(/^\u2212/, "-");
  if (!/^[-+]?(\d+[.,]?\d*|[.,]\d+)(e[-+]?\d+)?$/i.test(s)) return NaN;
  return Number(s.replace(",", "."));
}

/**
 * The allowed range of a field, in words, and whether v lies in it (t_final: the response's length).
 */
function allowed(name, tFinal) {
  if (name === "sample_time") return [`positive and at most the response's length, ${fmt(tFinal)} s`, (v) => v > 0 && v <= tFinal];
  if (name === "overshoot_pct") return ["between 0 and 100, both excluded", (v) => v > 0 && v < 100];
  if (name === "settling_time") return ["positive", (v) => v > 0];
  return ["any finite number", () => true];
}

function allowedWords(name, plant) { // the allowed range, and for a free number the slider's span
  const words = allowed(name, plant ? plant.defaults.t_final : Infinity)[0];
  const r = plant && plant.ranges && plant.ranges[name];
  return r && words === "any finite number" ? `${words}; the slider spans ${fmt(r.min)} to ${fmt(r.max)}` : words;
}

/**
 * A value typed in the box of field name, checked: {value} or {error} (naming the field and its
 * allowed range; with plant, the slider's span of a free number too). Exported for the tests.
 */
export function checkTyped(name, text, tFinal, plant = null) {
  const label = LABELS[name] || name;
  const ok = allowed(name, tFinal)[1];
  const words = plant ? allowedWords(name, plant) : allowed(name, tFinal)[0];
  const t = String(text ?? "").trim();
  if (!t) return { error: `${label} is empty: type a number (allowed: ${words}).` };
  const v = parseTyped(t);
  if (Number.isNaN(v)) return { error: `${label}: "${t}" is not a number (allowed: ${words}; a decimal comma is fine).` };
  if (!Number.isFinite(v)) return { error: `${label}: ${t} is too large, not a finite number (allowed: ${words}).` };
  if (!ok(v)) return { error: `${label}: ${t} is out of range (allowed: ${words}).` };
  return { value: v };
}

/**
 * Build the explorer inside el, driven by an anywidget-like model (get, set, save_changes, on,
 * off) with the traits plants, plant_id, pd_zero, pi_zero, gain, overshoot_pct, settling_time,
 * sample_time and message. The UI writes the traits back while dragging and follows their
 * external changes. Returns the cleanup function. For tests and benchmarks, el.coursekitExplorer
 * gives the timings of the updates, the current params, result and view, and toClient(re, im).
 */
export function mount(el, model) {
  const uid = `ckx${++MOUNTS}`;
  const root = element("div", { class: "ckx" });
  root.append(element("style", { text: CSS }));
  const listeners = [];
  const on = (event, cb) => { model.on(event, cb); listeners.push([event, cb]); };
  let plants = model.get("plants") || [];
  let plant = null;
  const params = {};
  const fieldErrors = {};
  let computeError = "", last = null, view = null, stepView = null, drag = null;
  let rafId = 0, pendingSince = null, lastMessage = null;
  const timings = [];

  // --- the top row: plant buttons and the starting design
  const plantLabel = element("span", { id: `${uid}-plants`, class: "ckx-lab", text: "Plant and version:" });
  const plantGroup = element("div", { class: "ckx-group", role: "group", "aria-labelledby": `${uid}-plants` });
  const reset = element("button", { type: "button", text: "Starting design" });
  const title = element("p", { class: "ckx-title" });
  root.append(element("div", { class: "ckx-top" }, plantLabel, plantGroup, reset), title);

  // --- the two panels
  const locusCanvas = element("canvas", { class: "ckx-locus", role: "img", tabindex: "0", "aria-label": "root locus" });
  const stepCanvas = element("canvas", { class: "ckx-step", role: "img", tabindex: "0", "aria-label": "step response" });
  const legend = (items) => element("span", { class: "ckx-legend" }, ...items.map(([c, t]) => element("span", {}, element("span", { class: "ckx-sw", style: `background:${c}` }), t)));
  const stackNote = element("span", { class: "ckx-stack" });
  root.append(element("div", { class: "ckx-panels" },
    element("figure", { class: "ckx-panel" }, element("figcaption", {}, "Root locus on the s-plane: drag a PID zero or a closed-loop pole",
      legend([[COLORS.pd, "PD zero"], [COLORS.pi, "PI zero"], [COLORS.cl, "closed-loop poles at K"], [COLORS.pole, "open-loop poles ×"], ["#000", "design pole ★"], ["rgba(46,160,67,0.45)", "requirement region"]]), stackNote), locusCanvas),
    element("figure", { class: "ckx-panel" }, element("figcaption", {}, "Closed-loop response to a unit reference step",
      legend([[COLORS.step, "continuous loop"], [COLORS.sampled, "sampled loop (ZOH)"], ["#777", "reference and 2 % band"]])), stepCanvas)));

  // --- the controls
  const controls = element("div", { class: "ckx-controls" });
  const inputs = {};
  for (const name of PARAM_NAMES) {
    const lab = element("span", { id: `${uid}-${name}-l`, class: "ckx-lab", text: LABELS[name] });
    const slider = element("input", { type: "range", step: "any", "aria-labelledby": `${uid}-${name}-l` });
    const box = element("input", { type: "text", inputmode: "decimal", spellcheck: "false", autocomplete: "off", "aria-labelledby": `${uid}-${name}-l`, "aria-describedby": `${uid}-${name}-e` });
    const err = element("p", { id: `${uid}-${name}-e`, class: "ckx-ferr", role: "alert" });
    controls.append(lab, slider, box, err);
    inputs[name] = { slider, box, err };
  }
  const status = element("p", { class: "ckx-status", "aria-live": "polite" });
  const message = element("p", { class: "ckx-msg", role: "status" });
  const flagList = element("ul", { class: "ckx-flags" });
  root.append(controls, message, status, flagList);
  el.append(root);

  // --- state <-> inputs <-> model
  const range = (name) => (plant && plant.ranges && plant.ranges[name]) || { min: 0, max: 1, step: 0.01 };
  function syncInput(name, digits = 12) {
    const { slider, box } = inputs[name];
    const r = range(name);
    slider.min = String(r.min); slider.max = String(r.max);
    const v = params[name];
    if (typeof v === "number" && Number.isFinite(v)) slider.value = String(Math.min(Math.max(v, r.min), r.max));
    if (document.activeElement !== box || digits !== 12) box.value = typeof v === "number" ? shown(v, digits) : String(v);
    box.setAttribute("aria-invalid", fieldErrors[name] ? "true" : "false");
  }
  function write(name, value) {
    model.set(name, value);
    model.save_changes();
  }
  function setParam(name, value, digits = 12, stamp = undefined) {
    params[name] = value;
    delete fieldErrors[name];
    syncInput(name, digits);
    write(name, value);
    schedule(stamp);
  }

  function choosePlant(id, keep) {
    const next = plants.find((p) => p.id === id) || plants[0];
    if (!next) { computeError = "no plant data: the explorer needs at least one plant"; showMessage(); return; }
    const family = plant && plant.plant;
    plant = next;
    if (!keep || family !== next.plant) for (const n of PARAM_NAMES) { params[n] = next.defaults[n]; delete fieldErrors[n]; }
    for (const b of plantGroup.children) b.setAttribute("aria-pressed", String(b.dataset.id === next.id));
    title.textContent = next.title || next.label;
    reset.title = next.source ? `starting design: ${next.source}` : "starting design";
    view = null; stepView = null;
    for (const n of PARAM_NAMES) syncInput(n);
  }
  function buildButtons() {
    plantGroup.replaceChildren(...plants.map((p) => {
      const b = element("button", { type: "button", "aria-pressed": "false", title: p.title || p.label, text: p.label });
      b.dataset.id = p.id;
      b.addEventListener("click", () => {
        if (plant && plant.id === p.id) return;
        choosePlant(p.id, true);
        model.set("plant_id", p.id);
        for (const n of PARAM_NAMES) model.set(n, params[n]);
        model.save_changes();
        schedule();
      });
      return b;
    }));
  }

  // --- messages
  function showFieldErrors() { // each refused value's message next to its field
    for (const n of PARAM_NAMES) { const t = fieldErrors[n] || ""; if (inputs[n].err.textContent !== t) inputs[n].err.textContent = t; }
  }
  function showMessage() {
    let text = "", cls = "";
    const bad = PARAM_NAMES.filter((n) => fieldErrors[n]);
    if (bad.length) { text = bad.map((n) => fieldErrors[n]).join(" "); cls = "ckx-error"; }
    else if (computeError) { text = computeError; cls = "ckx-error"; }
    else if (params.gain === 0) { text = "K = 0: no feedback, so the output stays at 0 and there is no step response to measure. Type or drag a non-zero gain."; cls = "ckx-note"; }
    message.textContent = text;
    message.className = `ckx-msg ${cls}`;
    if (text !== lastMessage) { lastMessage = text; model.set("message", text); model.save_changes(); }
  }

  // --- drawing
  function drawLocus(res) {
    const out = drawLocusPanel(locusCanvas, res, view, !!drag);
    view = out.view;
    if (stackNote.textContent !== out.note) stackNote.textContent = out.note;
    lastFrame.locus = out.frame;
  }
  function drawStep(res) {
    stepView = drawStepPanel(stepCanvas, res, stepView);
  }
  const lastFrame = {};

  function describe(res) {
    const cl = res.closed_loop_poles.filter(isFiniteC).map(fmtC).join(", ");
    const loop = res.stable ? "stable" : res.io_stable ? "stable from reference to output, but a hidden pole is not" : "UNSTABLE";
    const s = res.sampled;
    const [kp, ki, kd] = res.pid_gains;
    const os = overshootText(res);
    status.textContent = `Closed loop ${loop}: ${os}, settling time (2 %) ${Number.isFinite(res.settling_time) ? fmt(res.settling_time, 3) + " s" : (Number.isNaN(res.settling_time) ? "n/a" : "never (within the plot)")}, steady-state error ${fmt(res.steady_state_error, 3)}, angle deficiency at the design pole ${fmt(res.angle_deficiency_deg, 4)}°. Sampled at T = ${fmt(1e3 * s.sample_time, 4)} ms (zero-order hold): largest |z| = ${fmt(s.radius, 4)}, ${s.stable ? "stable" : "UNSTABLE"}. PID: Kp = ${fmt(kp)}, Ki = ${fmt(ki)}, Kd = ${fmt(kd)}.`;
    flagList.replaceChildren(...res.flags.map((t) => element("li", { text: t })));
    locusCanvas.setAttribute("aria-label", `Root locus of ${plant.label} for ${res.gain_sign > 0 ? "positive" : "negative"} gains. Closed-loop poles at K = ${fmt(res.gain)}: ${cl}. PD zero at s = ${fmt(-res.pd_zero)}, PI zero at s = ${fmt(-res.pi_zero)}. Design pole ${fmtC(res.design_pole)}; requirement region: damping ratio at least ${fmt(res.zeta_min, 3)}, real part at most ${fmt(res.sigma_max, 3)}.`);
    stepCanvas.setAttribute("aria-label", `Step responses of ${plant.label}: continuous loop ${loop}, ${os}, settling time ${Number.isFinite(res.settling_time) ? fmt(res.settling_time, 3) + " s" : "not reached"}, steady-state error ${fmt(res.steady_state_error, 3)}; sampled loop at ${fmt(1e3 * s.sample_time, 4)} ms ${s.stable ? "stable" : "unstable"} (largest |z| = ${fmt(s.radius, 4)}).`);
  }

  function render() {
    const t0 = performance.now();
    rafId = 0;
    if (!plant) return 0;
    try {
      const res = compute(plant, { ...params, t_final: plant.defaults.t_final });
      computeError = "";
      last = res;
      drawLocus(res);
      drawStep(res);
      describe(res);
    } catch (err) {
      computeError = `Could not update: ${err.message}. The plots show the last valid design.`;
    }
    showFieldErrors();
    showMessage();
    const t1 = performance.now();
    const rec = { update_ms: t1 - t0, latency_ms: pendingSince === null ? t1 - t0 : t1 - pendingSince,
      drag: drag ? drag.kind : null, params: { ...params } };
    pendingSince = null;
    timings.push(rec);
    if (timings.length > 5000) timings.splice(0, timings.length - 5000);
    return rec.update_ms;
  }
  function renderNow(since) { // direct manipulation: draw now (Chrome sends one pointermove per frame)
    if (rafId) { cancelAnimationFrame(rafId); rafId = 0; }
    pendingSince = since ?? performance.now();
    return render();
  }
  function schedule(since) {
    const now = since ?? performance.now();
    pendingSince = pendingSince === null ? now : Math.min(pendingSince, now);
    if (!rafId) rafId = requestAnimationFrame(render);
  }

  // --- slider and typed input events
  for (const name of PARAM_NAMES) {
    const { slider, box } = inputs[name];
    slider.addEventListener("input", (ev) => { setParam(name, Number(slider.value), 6); renderNow(ev.timeStamp); });
    slider.addEventListener("keydown", (ev) => {
      const r = range(name);
      const k = { ArrowUp: 1, ArrowRight: 1, ArrowDown: -1, ArrowLeft: -1, PageUp: 10, PageDown: -10 }[ev.key];
      if (!k || !Number.isFinite(params[name])) return;
      ev.preventDefault();
      setParam(name, Math.min(Math.max(params[name] + k * r.step, r.min), r.max));
    });
    const typed = () => {
      // a refused value is not sent to the model (Python keeps its last good value)
      const got = checkTyped(name, box.value, plant ? plant.defaults.t_final : Infinity, plant);
      if ("value" in got) {
        params[name] = got.value; delete fieldErrors[name];
        syncInput(name); write(name, got.value); showFieldErrors(); schedule();
        return;
      }
      fieldErrors[name] = `${got.error} The explorer keeps ${shown(params[name], 12)}.`;
      box.setAttribute("aria-invalid", "true");
      showFieldErrors();
      showMessage();
    };
    box.addEventListener("input", typed);
    box.addEventListener("change", typed);
    box.addEventListener("keydown", (ev) => {
      const k = { ArrowUp: 1, ArrowDown: -1, PageUp: 10, PageDown: -10 }[ev.key];
      if (!k || !Number.isFinite(params[name])) return;
      ev.preventDefault();
      const v = params[name] + k * range(name).step;
      if (!allowed(name, plant ? plant.defaults.t_final : Infinity)[1](v)) return;
      setParam(name, v, 10);
      box.value = shown(v, 10);
    });
    box.addEventListener("blur", () => { if (!fieldErrors[name]) syncInput(name, 13); });
  }
  reset.addEventListener("click", () => { for (const n of PARAM_NAMES) setParam(n, plant.defaults[n]); view = null; });

  // --- dragging on the s-plane (mouse, pen and touch: pointer events)
  function pointer(ev) {
    const r = locusCanvas.getBoundingClientRect();
    return [ev.clientX - r.left, ev.clientY - r.top];
  }
  function toData(x, y, f) {
    const v = f.view;
    return [v.x0 + (x - f.L) / (f.w - f.L - f.R) * (v.x1 - v.x0), v.y1 - (y - f.T) / (f.h - f.T - f.B) * (v.y1 - v.y0)];
  }
  function hit(x, y, touch) {
    if (!last || !lastFrame.locus) return null;
    const { X, Y } = lastFrame.locus, rad = touch ? 24 : 12;
    let best = null, bd = rad;
    for (const [name, z] of [["pd_zero", -last.pd_zero], ["pi_zero", -last.pi_zero]]) {
      const d = Math.hypot(X(z) - x, Y(0) - y);
      if (d < bd) { bd = d; best = { kind: name }; }
    }
    if (best) return best;
    for (const p of last.closed_loop_poles) {
      if (!isFiniteC(p)) continue;
      const d = Math.hypot(X(p[0]) - x, Y(p[1]) - y);
      if (d < bd) { bd = d; best = { kind: "gain" }; }
    }
    return best;
  }
  function gainAt(x, y, fr) { // the gain where the locus passes nearest to the pointer
    const { X, Y } = fr, gains = last.locus.gains;
    let best = null, bd = Infinity;
    for (const br of last.locus.branches) {
      for (let i = 0; i + 1 < br.length; i++) {
        const a = br[i], b = br[i + 1];
        if (!isFiniteC(a) || !isFiniteC(b)) continue;
        const ax = X(a[0]), ay = Y(a[1]), bx = X(b[0]), by = Y(b[1]);
        const dx = bx - ax, dy = by - ay, l2 = dx * dx + dy * dy;
        const f = l2 > 0 ? Math.min(1, Math.max(0, ((x - ax) * dx + (y - ay) * dy) / l2)) : 0;
        const d = Math.hypot(ax + f * dx - x, ay + f * dy - y);
        if (d < bd) { bd = d; best = [i, f]; }
      }
    }
    if (!best) return null;
    const [i, f] = best, g0 = Math.abs(gains[i]), g1 = Math.abs(gains[i + 1]);
    const g = g0 > 0 && g1 > 0 ? g0 * Math.pow(g1 / g0, f) : g0 + f * (g1 - g0);
    return (last.gain_sign < 0 ? -1 : 1) * g;
  }
  function onDown(ev) {
    const [x, y] = pointer(ev);
    const target = hit(x, y, ev.pointerType === "touch");
    if (!target) return;
    // the pointer keeps the mapping of the view the drag started in (the view may grow to
    // keep the poles in sight; a growing mapping would run away with the pointer)
    drag = { ...target, id: ev.pointerId, frame: { ...lastFrame.locus } };
    locusCanvas.setPointerCapture(ev.pointerId);
    ev.preventDefault();
  }
  function onMove(ev) {
    const [x, y] = pointer(ev);
    if (!drag) { locusCanvas.style.cursor = hit(x, y, false) ? "grab" : "default"; return; }
    if (ev.pointerId !== drag.id) return;
    locusCanvas.style.cursor = "grabbing";
    if (drag.kind === "gain") {
      const g = gainAt(x, y, drag.frame);
      if (g !== null && Number.isFinite(g)) setDrag("gain", g, ev.timeStamp);
    } else {
      const f = drag.frame;
      const [re] = toData(Math.min(Math.max(x, f.L), f.w - f.R), y, f);
      setDrag(drag.kind, -re, ev.timeStamp);
    }
  }
  function setDrag(name, value, stamp) {
    params[name] = value; delete fieldErrors[name];
    syncInput(name, 6);
    write(name, value);
    renderNow(stamp);
  }
  function onUp(ev) {
    if (!drag || ev.pointerId !== drag.id) return;
    drag = null;
    locusCanvas.style.cursor = "default";
    schedule();
  }
  const onTouchStart = (ev) => { if (drag) ev.preventDefault(); };
  locusCanvas.addEventListener("pointerdown", onDown);
  locusCanvas.addEventListener("pointermove", onMove);
  locusCanvas.addEventListener("pointerup", onUp);
  locusCanvas.addEventListener("pointercancel", onUp);
  locusCanvas.addEventListener("touchstart", onTouchStart, { passive: false });

  // --- the model's own changes (Python setting a trait, another view)
  for (const name of PARAM_NAMES) {
    on(`change:${name}`, () => {
      const v = model.get(name);
      if (v === params[name]) return;
      params[name] = v; delete fieldErrors[name];
      syncInput(name);
      schedule();
    });
  }
  on("change:plant_id", () => {
    const id = model.get("plant_id");
    if (plant && id === plant.id) return;
    choosePlant(id, true);
    for (const n of PARAM_NAMES) { const v = model.get(n); if (typeof v === "number") params[n] = v; syncInput(n); }
    schedule();
  });
  on("change:plants", () => {
    plants = model.get("plants") || [];
    buildButtons();
    choosePlant(plant ? plant.id : model.get("plant_id"), true);
    schedule();
  });

  // --- layout: stack the panels below 600 px
  let width = -1;
  const resize = () => { // only a change of width redraws (the status lines change the height)
    if (root.clientWidth === width) return;
    width = root.clientWidth;
    root.classList.toggle("ckx-narrow", width < 600);
    if (last) schedule();
  };
  const observer = typeof ResizeObserver === "function" ? new ResizeObserver(resize) : null;
  if (observer) observer.observe(root);

  // --- start
  buildButtons();
  choosePlant(model.get("plant_id"), false);
  for (const n of PARAM_NAMES) {
    const v = model.get(n);
    if (v !== undefined && v !== null) params[n] = v;
    syncInput(n);
  }
  root.classList.toggle("ckx-narrow", root.clientWidth < 600);
  render();

  const api = {
    timings, params: () => ({ ...params }), result: () => last, render,
    plant: () => plant, view: () => view && { ...view }, locusCanvas, stepCanvas,
    drawn() { // the locus's markers and PID labels as boxes in page (client) coordinates
      const r = locusCanvas.getBoundingClientRect(), fr = lastFrame.locus;
      const move = (b) => ({ ...b, x0: r.left + b.x0, x1: r.left + b.x1, y0: r.top + b.y0, y1: r.top + b.y1 });
      return { markers: fr.markers.map(move), labels: fr.labels.map(move) };
    },
    toClient(re, im) {
      const r = locusCanvas.getBoundingClientRect(), { X, Y } = lastFrame.locus;
      return { x: r.left + X(re), y: r.top + Y(im) };
    },
  };
  Object.defineProperty(el, "coursekitExplorer", { value: api, configurable: true });

  return () => {
    for (const [event, cb] of listeners) model.off(event, cb);
    if (observer) observer.disconnect();
    if (rafId) cancelAnimationFrame(rafId);
    locusCanvas.removeEventListener("touchstart", onTouchStart);
    root.remove();
    delete el.coursekitExplorer;
  };
}
