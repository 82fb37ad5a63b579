// coursekit design studio, the UI: the page around the four views, driven by an anywidget-like
// model (get, set, save_changes, on, off; ui.js's staticModel without a kernel) with the traits
// plants, plant_id, compensator, requirements, sample_time and message:
//
// - mountStudio(el, model): the plant and preset buttons, the add/remove buttons, the four panels
//   (root locus, Bode, Nyquist, step), the gain, sample-time, selected-root and requirement boxes,
//   the requirement status list and the flags. Dragging: a compensator zero or pole on the locus
//   (a pair by either member), a closed-loop pole along the locus (the gain), the Bode magnitude
//   curve up or down (the gain). Every change writes the traits back; Python setting them moves
//   the page;
// - mountStudioStatic(el): mountStudio on the JSON of coursekit.views.explorer_web.studio.studio_state;
// - checkStudioField(name, text, tFinal): a typed value checked ({value} or {error} naming the field).

import { fmt, fmtC, isFiniteC } from "./numerics.js";
import { COLORS } from "./views.js";
import { parseTyped } from "./ui.js";
import { staticModelOf } from "./model.js";
import { studioCompute } from "./studio_loop.js";
import { drawStudioLocus, drawStudioStep } from "./studio_views.js";
import { addRoot, removeRoot, moveRoot, presetFor, checkCompensator } from "./compensator.js";
import { drawBodePanel, drawNyquistPanel, gainFromMagDrag } from "./freqviews.js";

const STUDIO_LABELS = {
  gain: "Gain K", sample_time: "Sample time T (s)", root_re: "Selected root: real part (1/s)",
  root_im: "Selected root: imaginary part (rad/s, 0 for a real root)",
  overshoot_pct: "Maximum overshoot (%)", settling_time: "Settling time, 2 % (s)",
  pm_min_deg: "Minimum phase margin (°, empty: not asked)", wc_min: "Crossover at least (rad/s, empty: not asked)",
  wc_max: "Crossover at most (rad/s, empty: not asked)",
};
const FIELDS = ["gain", "sample_time", "root_re", "root_im", "overshoot_pct", "settling_time", "pm_min_deg", "wc_min", "wc_max"];
const OPTIONAL = new Set(["pm_min_deg", "wc_min", "wc_max"]);
const PRESETS = [["pid", "PID"], ["pid-filter", "PID + filter"], ["lead", "Lead"], ["lag", "Lag"], ["lead-lag", "Lead-lag"]];

/** A value typed in the box of a studio field, checked: {value} ({value: null} for an empty optional bound) or {error}. */
export function checkStudioField(name, text, tFinal) {
  const label = STUDIO_LABELS[name] || name;
  const t = String(text ?? "").trim();
  if (!t) return OPTIONAL.has(name) ? { value: null } : { error: `${label} is empty: type a number.` };
  const v = parseTyped(t);
  if (Number.isNaN(v)) return { error: `${label}: "${t}" is not a number (a decimal comma is fine).` };
  if (!Number.isFinite(v)) return { error: `${label}: ${t} is too large, not a finite number.` };
  const range = {
    sample_time: [`positive and at most the response's length, ${fmt(tFinal)} s`, v > 0 && v <= tFinal],
    root_im: ["0 or positive (the upper member of a pair)", v >= 0],
    overshoot_pct: ["between 0 and 100, both excluded", v > 0 && v < 100],
    settling_time: ["positive", v > 0], pm_min_deg: ["from 0 up to 180, excluded", v >= 0 && v < 180],
    wc_min: ["positive", v > 0], wc_max: ["positive", v > 0],
  }[name];
  if (range && !range[1]) return { error: `${label}: ${t} is out of range (allowed: ${range[0]}).` };
  return { value: v };
}

export function mountStudioStatic(el) {
  return mountStudio(el, staticModelOf(el, "mountStudioStatic"));
}

const STUDIO_CSS = `
.cks{font:14px/1.4 system-ui,-apple-system,"Segoe UI",Roboto,sans-serif;color:#1b1b1b;max-width:1200px;box-sizing:border-box}
.cks *{box-sizing:border-box}
.cks-row{display:flex;flex-wrap:wrap;gap:6px 8px;align-items:center;margin:0 0 6px}
.cks-lab{font-size:13px;font-weight:600}
.cks button{font:inherit;min-height:44px;padding:4px 10px;border:1px solid #5a5a5a;border-radius:4px;background:#fff;color:#1b1b1b;cursor:pointer}
.cks button[aria-pressed="true"]{background:#1f4e8c;border-color:#1f4e8c;color:#fff}
.cks button:disabled{opacity:.5;cursor:default}
.cks button:focus-visible,.cks input:focus-visible,.cks canvas:focus-visible{outline:2px solid #c05000;outline-offset:2px}
.cks-panels{display:grid;grid-template-columns:minmax(0,1fr) minmax(0,1fr);gap:12px}
.cks.cks-narrow .cks-panels{grid-template-columns:minmax(0,1fr)}
.cks-panel{margin:0;min-width:0}
.cks-panel figcaption{font-size:13px;font-weight:600;margin:0 0 3px}
.cks-legend{font-size:12px;font-weight:400;display:flex;flex-wrap:wrap;gap:2px 10px;margin:3px 0 0}
.cks-sw{display:inline-block;width:14px;height:3px;vertical-align:middle;margin-right:4px}
.cks canvas{display:block;width:100%;height:300px;border:1px solid #bbb;border-radius:3px;background:#fff;touch-action:none}
.cks.cks-narrow canvas{height:260px}
.cks canvas.cks-bode{height:360px}
.cks-fields{display:grid;grid-template-columns:repeat(auto-fill,minmax(15em,1fr));gap:6px 14px;margin:10px 0 4px}
.cks-field{display:flex;flex-direction:column;gap:2px}
.cks-field input{font:inherit;font-size:16px;min-height:44px;padding:2px 6px;border:1px solid #5a5a5a;border-radius:3px;width:100%}
.cks-field input[aria-invalid="true"]{border:2px solid #b00020;background:#fff0f0}
.cks-field input:disabled{background:#eee}
.cks-ferr{margin:0;color:#a00018;font-weight:600;font-size:13px;overflow-wrap:anywhere}
.cks-ferr:empty{display:none}
.cks-msg{margin:2px 0;min-height:1.4em;overflow-wrap:anywhere}
.cks-msg.cks-error{color:#a00018;font-weight:600}
.cks-checks{margin:4px 0;padding:0;list-style:none;display:flex;flex-wrap:wrap;gap:2px 14px;font-variant-numeric:tabular-nums}
.cks-checks li.cks-ok::before{content:"✓ ";color:#1a7f37;font-weight:700}
.cks-checks li.cks-bad::before{content:"✗ ";color:#b00020;font-weight:700}
.cks-checks li.cks-na::before{content:"– ";color:#666;font-weight:700}
.cks-flags{margin:2px 0 0;padding-left:1.2em;font-size:12px;overflow-wrap:anywhere}
`;

let STUDIO_MOUNTS = 0;

function stEl(tag, attrs = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === "class") e.className = v; else if (k === "text") e.textContent = v; else e.setAttribute(k, v);
  }
  for (const c of children) e.append(c);
  return e;
}

const stShown = (v) => (v === null || v === undefined ? "" : Number.isFinite(v) ? String(parseFloat(v.toPrecision(8))) : String(v));

export function mountStudio(el, model) {
  const uid = `cks${++STUDIO_MOUNTS}`;
  const root = stEl("div", { class: "cks" });
  root.append(stEl("style", { text: STUDIO_CSS }));
  const listeners = [];
  const on = (event, cb) => { model.on(event, cb); listeners.push([event, cb]); };
  let plants = model.get("plants") || [];
  let plant = null, comp = null, req = null, T = null, selected = null;
  let last = null, computeError = "", lastMessage = null, rafId = 0, pendingSince = null, drag = null;
  const views = { locus: null, step: null, bode: null, nyquist: null }, frames = {};
  const fieldErrors = {}, timings = [];

  // --- rows of buttons
  const plantGroup = stEl("div", { class: "cks-row", role: "group", "aria-labelledby": `${uid}-pl` });
  const reset = stEl("button", { type: "button", text: "Starting design" });
  root.append(stEl("div", { class: "cks-row" }, stEl("span", { id: `${uid}-pl`, class: "cks-lab", text: "Plant and version:" }), plantGroup, reset));
  const presetRow = stEl("div", { class: "cks-row", role: "group", "aria-labelledby": `${uid}-pr` }, stEl("span", { id: `${uid}-pr`, class: "cks-lab", text: "Compensator:" }));
  const presetButtons = PRESETS.map(([id, text]) => { const b = stEl("button", { type: "button", text }); b.dataset.preset = id; presetRow.append(b); return b; });
  const addButtons = [["zero", false, "Add a real zero"], ["pole", false, "Add a real pole"], ["zero", true, "Add a zero pair"], ["pole", true, "Add a pole pair"]]
    .map(([kind, pair, text]) => { const b = stEl("button", { type: "button", text }); b.dataset.kind = kind; b.dataset.pair = String(pair); return b; });
  const removeButton = stEl("button", { type: "button", text: "Remove the selected root" });
  root.append(presetRow, stEl("div", { class: "cks-row" }, ...addButtons, removeButton));

  // --- the four panels
  const canvas = (cls, label) => stEl("canvas", { class: cls, role: "img", tabindex: "0", "aria-label": label });
  const locusCanvas = canvas("cks-locus", "root locus"), bodeCanvas = canvas("cks-bode", "Bode plot");
  const nyqCanvas = canvas("cks-nyquist", "Nyquist plot"), stepCanvas = canvas("cks-step", "step response");
  const legend = (items) => stEl("span", { class: "cks-legend" }, ...items.map(([c, t]) => stEl("span", {}, stEl("span", { class: "cks-sw", style: `background:${c}` }), t)));
  const panel = (title, items, cv) => stEl("figure", { class: "cks-panel" }, stEl("figcaption", {}, title, legend(items)), cv);
  root.append(stEl("div", { class: "cks-panels" },
    panel("Root locus: drag a compensator zero or pole, or a closed-loop pole (the gain)", [[COLORS.pd, "compensator zero ●"], [COLORS.pi, "compensator pole ⊗"], [COLORS.cl, "closed-loop poles ■"], [COLORS.pole, "plant poles × and zeros ○"], ["rgba(46,160,67,0.45)", "requirement region"]], locusCanvas),
    panel("Bode plot of the loop: drag the magnitude up or down (the gain)", [["#1f77b4", "magnitude and phase"], ["rgba(46,160,67,0.45)", "phase-margin and crossover requirements"]], bodeCanvas),
    panel("Nyquist plot of the loop, with −1 and the count", [["#1f77b4", "ω from 0 up"], ["#d62728", "−1"], ["rgba(214,39,40,0.5)", "no crossing here (phase-margin requirement)"]], nyqCanvas),
    panel("Closed-loop response to a unit reference step", [[COLORS.step, "continuous"], [COLORS.sampled, "sampled (ZOH)"], ["rgba(214,39,40,0.35)", "outside the requirement"]], stepCanvas)));

  // --- the fields
  const fieldsBox = stEl("div", { class: "cks-fields" });
  const inputs = {};
  for (const name of FIELDS) {
    const box = stEl("input", { type: "text", inputmode: "decimal", spellcheck: "false", autocomplete: "off", id: `${uid}-${name}`, "aria-describedby": `${uid}-${name}-e` });
    const err = stEl("p", { id: `${uid}-${name}-e`, class: "cks-ferr", role: "alert" });
    fieldsBox.append(stEl("div", { class: "cks-field" }, stEl("label", { for: `${uid}-${name}`, class: "cks-lab", text: STUDIO_LABELS[name] }), box, err));
    inputs[name] = { box, err };
  }
  const message = stEl("p", { class: "cks-msg", role: "status" });
  const checksList = stEl("ul", { class: "cks-checks", "aria-label": "requirements" });
  const flagList = stEl("ul", { class: "cks-flags" });
  root.append(fieldsBox, message, stEl("p", { class: "cks-lab", text: "Requirements:" }), checksList, flagList);
  el.append(root);

  // --- state <-> model
  const tFinal = () => (plant ? plant.defaults.t_final : Infinity);
  function write(names) {
    for (const n of names) {
      if (n === "compensator") model.set(n, JSON.parse(JSON.stringify(comp)));
      else if (n === "requirements") model.set(n, { ...req });
      else if (n === "sample_time") model.set(n, T);
      else if (n === "plant_id") model.set(n, plant.id);
    }
    model.save_changes();
  }
  function fieldValue(name) {
    if (name === "gain") return comp && comp.gain;
    if (name === "sample_time") return T;
    if (name === "root_re" || name === "root_im") {
      if (!selected || !comp) return null;
      const r = comp[selected.kind === "zero" ? "zeros" : "poles"][selected.index];
      return r ? r[name === "root_re" ? 0 : 1] : null;
    }
    return req ? req[name] : null;
  }
  function syncFields(force = false) {
    for (const name of FIELDS) {
      const { box } = inputs[name];
      if (name === "root_re" || name === "root_im") box.disabled = !selected;
      if (force || document.activeElement !== box) box.value = stShown(fieldValue(name));
      box.setAttribute("aria-invalid", fieldErrors[name] ? "true" : "false");
    }
    removeButton.disabled = !selected;
  }
  function choosePlant(id, keepDesign) {
    const next = plants.find((p) => p.id === id) || plants[0];
    if (!next) { computeError = "no plant data: the studio needs at least one plant"; showMessage(); return; }
    const family = plant && plant.plant;
    plant = next;
    if (!keepDesign || family !== next.plant || !comp) {
      comp = JSON.parse(JSON.stringify(next.studio.compensator)); req = { ...next.studio.requirements }; T = next.defaults.sample_time; selected = null;
    }
    for (const b of plantGroup.children) b.setAttribute("aria-pressed", String(b.dataset.id === next.id));
    views.locus = views.step = views.bode = views.nyquist = null;
    syncFields(true);
  }
  function buildButtons() {
    plantGroup.replaceChildren(...plants.map((p) => {
      const b = stEl("button", { type: "button", "aria-pressed": "false", title: p.title || p.label, text: p.label });
      b.dataset.id = p.id;
      b.addEventListener("click", () => { if (plant && plant.id === p.id) return; choosePlant(p.id, true); write(["plant_id", "compensator", "requirements", "sample_time"]); schedule(); });
      return b;
    }));
  }

  // --- messages and the description
  function showMessage() {
    for (const n of FIELDS) { const t = fieldErrors[n] || ""; if (inputs[n].err.textContent !== t) inputs[n].err.textContent = t; }
    const bad = FIELDS.filter((n) => fieldErrors[n]);
    const text = bad.length ? bad.map((n) => fieldErrors[n]).join(" ") : computeError;
    message.textContent = text;
    message.className = `cks-msg ${text ? "cks-error" : ""}`;
    if (text !== lastMessage) { lastMessage = text; model.set("message", text); model.save_changes(); }
  }
  let shownLists = "";
  function describe(res) {
    const lists = JSON.stringify([res.checks, res.flags]);
    if (lists !== shownLists) { // the lists change less often than the numbers drawn: rebuild them only then
      shownLists = lists;
      checksList.replaceChildren(...res.checks.map((c) => stEl("li", { class: c.holds === true ? "cks-ok" : c.holds === false ? "cks-bad" : "cks-na", text: c.text })));
      flagList.replaceChildren(...res.flags.map((t) => stEl("li", { text: t })));
    }
    if (drag) return;   // the canvases' descriptions are written when the drag ends (its last render)
    const cl = res.closed_loop_poles.filter(isFiniteC).map(fmtC).join(", ");
    const m = res.margins, n = res.nyquist;
    locusCanvas.setAttribute("aria-label", `Root locus of ${plant.label} with the compensator of ${res.compensator.zeros.length} zero entries and ${res.compensator.poles.length} pole entries at gain ${fmt(res.gain)}; closed-loop poles ${cl}.`);
    bodeCanvas.setAttribute("aria-label", m ? `Bode plot: crossover ${fmt(m.wgc)} rad/s, phase margin ${fmt(m.pm_deg)} degrees, upper gain margin ${fmt(m.gm_upper)}, lower gain margin ${fmt(m.gm_lower)}.` : "Bode plot: no loop (K = 0).");
    nyqCanvas.setAttribute("aria-label", n ? `Nyquist plot: P = ${n.P}, N = ${n.N}, Z = ${n.Z}.` : "Nyquist plot: no loop (K = 0).");
    stepCanvas.setAttribute("aria-label", `Step response: ${res.checks.map((c) => c.text).join("; ")}.`);
  }

  // --- one update
  function render() {
    const t0 = performance.now();
    let tc = t0;
    rafId = 0;
    if (!plant) return 0;
    try {
      const res = studioCompute(plant, { compensator: comp, requirements: req, sample_time: T, t_final: tFinal() });
      tc = performance.now();
      last = res; computeError = "";
      let out = drawStudioLocus(locusCanvas, res, views.locus, !!drag, selected);
      views.locus = out.view; frames.locus = out.frame;
      out = drawStudioStep(stepCanvas, res, views.step); views.step = out.view; frames.step = out.frame;
      if (res.bode) {
        out = drawBodePanel(bodeCanvas, res.bode, res.margins, req, drag && drag.kind === "bode" ? views.bode : null);
        views.bode = out.view; frames.bode = out.frame;
        out = drawNyquistPanel(nyqCanvas, res.nyquist, null, req); views.nyquist = out.view; frames.nyquist = out.frame;
      }
      describe(res);
    } catch (err) {
      computeError = `Could not update: ${err.message}. The views show the last valid design.`;
    }
    showMessage();
    const t1 = performance.now();
    timings.push({ update_ms: t1 - t0, compute_ms: tc - t0, latency_ms: pendingSince === null ? t1 - t0 : t1 - pendingSince, drag: drag ? drag.kind : null });
    if (timings.length > 5000) timings.splice(0, timings.length - 5000);
    pendingSince = null;
    return t1 - t0;
  }
  function renderNow(since) { if (rafId) { cancelAnimationFrame(rafId); rafId = 0; } pendingSince = since ?? performance.now(); return render(); }
  function schedule(since) {
    const now = since ?? performance.now();
    pendingSince = pendingSince === null ? now : Math.min(pendingSince, now);
    if (!rafId) rafId = requestAnimationFrame(render);
  }
  function setComp(next, stamp, now = false) {
    try { comp = checkCompensator(next); } catch (err) { computeError = `Could not update: ${err.message}.`; showMessage(); return; }
    syncFields(); write(["compensator"]);
    if (now) renderNow(stamp); else schedule(stamp);
  }

  // --- typed input
  for (const name of FIELDS) {
    const { box } = inputs[name];
    const typed = () => {
      const got = checkStudioField(name, box.value, tFinal());
      if (!("value" in got)) { fieldErrors[name] = `${got.error} The studio keeps ${stShown(fieldValue(name)) || "no bound"}.`; box.setAttribute("aria-invalid", "true"); showMessage(); return; }
      const v = got.value;
      delete fieldErrors[name];
      if (name === "gain") setComp({ ...comp, gain: v });
      else if (name === "sample_time") { T = v; write(["sample_time"]); schedule(); }
      else if (name === "root_re" || name === "root_im") {
        if (!selected) return;
        const r = comp[selected.kind === "zero" ? "zeros" : "poles"][selected.index];
        const at = name === "root_re" ? [v, r[1]] : [r[0], v];
        setComp(moveRoot(comp, selected.kind, selected.index, at, { pair: at[1] > 0 }));
      } else {
        const nextReq = { ...req, [name]: v };
        if (nextReq.wc_min !== null && nextReq.wc_max !== null && !(nextReq.wc_min < nextReq.wc_max)) {
          fieldErrors[name] = `${STUDIO_LABELS[name]}: the crossover's lower bound must be below its upper bound. The studio keeps ${stShown(req[name]) || "no bound"}.`;
          box.setAttribute("aria-invalid", "true"); showMessage(); return;
        }
        req = nextReq; write(["requirements"]); schedule();
      }
      box.setAttribute("aria-invalid", "false");
      showMessage();
    };
    box.addEventListener("input", typed);
    box.addEventListener("change", typed);
    box.addEventListener("blur", () => { if (!fieldErrors[name]) syncFields(true); });
  }

  // --- buttons
  reset.addEventListener("click", () => { choosePlant(plant.id, false); write(["compensator", "requirements", "sample_time"]); schedule(); });
  for (const b of presetButtons) b.addEventListener("click", () => { selected = null; setComp(presetFor(b.dataset.preset, plant)); });
  for (const b of addButtons) {
    b.addEventListener("click", () => {
      const view = frames.locus ? frames.locus.view : { x0: -2, x1: 1, y1: 1 };
      const re = view.x0 + 0.3 * (view.x1 - view.x0), im = b.dataset.pair === "true" ? 0.4 * view.y1 : 0;
      const next = addRoot(comp, b.dataset.kind, [re, im]);
      const list = next[b.dataset.kind === "zero" ? "zeros" : "poles"];
      selected = { kind: b.dataset.kind, index: list.length - 1 };
      setComp(next);
    });
  }
  removeButton.addEventListener("click", () => { if (!selected) return; const s = selected; selected = null; setComp(removeRoot(comp, s.kind, s.index)); });

  // --- dragging: the locus and the Bode magnitude
  const pointer = (cv, ev) => { const r = cv.getBoundingClientRect(); return [ev.clientX - r.left, ev.clientY - r.top]; };
  const toData = (x, y, f) => [f.view.x0 + (x - f.L) / (f.w - f.L - f.R) * (f.view.x1 - f.view.x0), f.view.y1 - (y - f.T) / (f.h - f.T - f.B) * (f.view.y1 - f.view.y0)];
  function hitLocus(x, y, touch) {
    if (!last || !frames.locus) return null;
    const rad = touch ? 24 : 12;
    let best = null, bd = rad;
    for (const hnd of frames.locus.handles) { const d = Math.hypot(hnd.x - x, hnd.y - y); if (d < bd) { bd = d; best = { kind: hnd.kind, index: hnd.index }; } }
    if (best) return best;
    for (const p of last.closed_loop_poles) {
      if (!isFiniteC(p)) continue;
      const d = Math.hypot(frames.locus.X(p[0]) - x, frames.locus.Y(p[1]) - y);
      if (d < bd) { bd = d; best = { kind: "gain" }; }
    }
    return best;
  }
  function gainAt(x, y, fr) {
    const gains = last.locus.gains;
    let best = null, bd = Infinity;
    for (const br of last.locus.branches) {
      for (let i = 0; i + 1 < br.length; i++) {
        const a = br[i], b = br[i + 1];
        if (!isFiniteC(a) || !isFiniteC(b)) continue;
        const ax = fr.X(a[0]), ay = fr.Y(a[1]), dx = fr.X(b[0]) - ax, dy = fr.Y(b[1]) - ay, l2 = dx * dx + dy * dy;
        const f = l2 > 0 ? Math.min(1, Math.max(0, ((x - ax) * dx + (y - ay) * dy) / l2)) : 0;
        const d = Math.hypot(ax + f * dx - x, ay + f * dy - y);
        if (d < bd) { bd = d; best = [i, f]; }
      }
    }
    if (!best) return null;
    const [i, f] = best, g0 = Math.abs(gains[i]), g1 = Math.abs(gains[i + 1]);
    return (last.gain_sign < 0 ? -1 : 1) * (g0 > 0 && g1 > 0 ? g0 * Math.pow(g1 / g0, f) : g0 + f * (g1 - g0));
  }
  locusCanvas.addEventListener("pointerdown", (ev) => {
    const [x, y] = pointer(locusCanvas, ev);
    const target = hitLocus(x, y, ev.pointerType === "touch");
    if (!target) return;
    if (target.kind !== "gain") { selected = { kind: target.kind, index: target.index }; syncFields(true); }
    drag = { ...target, id: ev.pointerId, frame: { ...frames.locus } };
    locusCanvas.setPointerCapture(ev.pointerId); ev.preventDefault();
    renderNow(ev.timeStamp);
  });
  locusCanvas.addEventListener("pointermove", (ev) => {
    const [x, y] = pointer(locusCanvas, ev);
    if (!drag) { locusCanvas.style.cursor = hitLocus(x, y, false) ? "grab" : "default"; return; }
    if (ev.pointerId !== drag.id || drag.kind === "bode") return;
    if (drag.kind === "gain") { const g = gainAt(x, y, drag.frame); if (g !== null && Number.isFinite(g)) setComp({ ...comp, gain: g }, ev.timeStamp, true); return; }
    const f = drag.frame;
    const [re, im] = toData(Math.min(Math.max(x, f.L), f.w - f.R), Math.min(Math.max(y, f.T), f.h - f.B), f);
    const r = comp[drag.kind === "zero" ? "zeros" : "poles"][drag.index];
    const at = r && r[1] > 0 ? [re, Math.max(Math.abs(im), 1e-9 * Math.max(1, Math.abs(re)))] : [re, 0];
    setComp(moveRoot(comp, drag.kind, drag.index, at, { pair: at[1] > 0 }), ev.timeStamp, true);
  });
  bodeCanvas.addEventListener("pointerdown", (ev) => {
    if (!frames.bode || !comp || comp.gain === 0) return;
    const [, y] = pointer(bodeCanvas, ev);
    const m = frames.bode.mag;
    if (m && (y < m.y0 || y > m.y1)) return;
    drag = { kind: "bode", id: ev.pointerId, y0: y, gain0: comp.gain, frame: { ...frames.bode } };
    bodeCanvas.setPointerCapture(ev.pointerId); ev.preventDefault();
  });
  bodeCanvas.addEventListener("pointermove", (ev) => {
    if (!drag || drag.kind !== "bode" || ev.pointerId !== drag.id) return;
    const [, y] = pointer(bodeCanvas, ev);
    const factor = gainFromMagDrag(drag.frame, drag.y0, y);
    if (Number.isFinite(factor) && factor > 0) setComp({ ...comp, gain: drag.gain0 * factor }, ev.timeStamp, true);
  });
  const up = (ev) => { if (!drag || ev.pointerId !== drag.id) return; drag = null; schedule(); };
  for (const cv of [locusCanvas, bodeCanvas]) { cv.addEventListener("pointerup", up); cv.addEventListener("pointercancel", up); }

  // --- the model's own changes (Python setting a trait)
  on("change:compensator", () => { const v = model.get("compensator"); if (JSON.stringify(v) === JSON.stringify(comp)) return; try { comp = checkCompensator(v); selected = null; } catch (err) { computeError = `Could not update: ${err.message}.`; } syncFields(true); schedule(); });
  on("change:requirements", () => { const v = model.get("requirements"); if (v && JSON.stringify(v) !== JSON.stringify(req)) { req = { ...v }; syncFields(true); schedule(); } });
  on("change:sample_time", () => { const v = model.get("sample_time"); if (v !== T) { T = v; syncFields(true); schedule(); } });
  on("change:plant_id", () => { const id = model.get("plant_id"); if (!plant || id !== plant.id) { choosePlant(id, true); schedule(); } });

  // --- layout
  let width = -1;
  const resize = () => { if (root.clientWidth === width) return; width = root.clientWidth; root.classList.toggle("cks-narrow", width < 700); if (last) schedule(); };
  const observer = typeof ResizeObserver === "function" ? new ResizeObserver(resize) : null;
  if (observer) observer.observe(root);

  // --- start: the model's state (the JSON or the widget's traits) over the plant's start
  buildButtons();
  choosePlant(model.get("plant_id"), false);
  if (model.get("compensator")) { try { comp = checkCompensator(model.get("compensator")); } catch (err) { computeError = `Could not start: ${err.message}.`; } }
  if (model.get("requirements")) req = { ...req, ...model.get("requirements") };
  if (typeof model.get("sample_time") === "number") T = model.get("sample_time");
  syncFields(true);
  root.classList.toggle("cks-narrow", root.clientWidth < 700);
  render();

  const api = {
    timings, render, result: () => last, plant: () => plant, state: () => ({ compensator: comp, requirements: { ...req }, sample_time: T }),
    selected: () => selected, frames: () => frames, canvases: { locus: locusCanvas, bode: bodeCanvas, nyquist: nyqCanvas, step: stepCanvas },
    toClient(panel, x, y) { const r = this.canvases[panel].getBoundingClientRect(); return { x: r.left + x, y: r.top + y }; },
  };
  Object.defineProperty(el, "coursekitStudio", { value: api, configurable: true });
  return () => {
    for (const [event, cb] of listeners) model.off(event, cb);
    if (observer) observer.disconnect();
    if (rafId) cancelAnimationFrame(rafId);
    root.remove();
    delete el.coursekitStudio;
  };
}
