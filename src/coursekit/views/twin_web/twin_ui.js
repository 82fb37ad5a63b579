// coursekit twin explorer, the UI: the page around the views, driven by an anywidget-like model
// (get, set, save_changes, on, off), so that it runs the same in JupyterLab and in the static book:
//
// - mountStatic(el): the explorer mounted, without a kernel (../explorer_web/model.js's staticModelOf),
//   on the JSON of coursekit.views.twin_web.state.static_state inside el;
// - mount(el, model): the law menu, the micro-step and wiring buttons, the noise switch, the
//   gains of the law and the experiment (tilt, push, length) as sliders with number boxes, the
//   verdict, the robot's side view (played with a button and a time slider) and the two time
//   plots; every change reruns twin.js in the page; the traits are written back and followed
//   when Python sets them;
// - a refused value (not a number, 1e400, a push past the end of the run) is reported next to
//   its field and not sent to the model; the page keeps its last valid run.

import { SCENARIO_FIELDS, SCENARIO_LABELS, lawOf, defaultGains, checkState, runState, checkTyped, verdict, facts } from "./twin_state.js";
import { TWIN_COLORS, drawRobot, drawTraces } from "./twin_views.js";
import { staticModelOf } from "../explorer_web/model.js";

// The traits of the model besides data and message, in the order of a state.
export const TRAITS = ["law", "gains", "microstep", "wiring_sign", "noise", ...SCENARIO_FIELDS];

export function mountStatic(el) {
  return mount(el, staticModelOf(el, "mountStatic"));
}

const CSS = `
.ckt{font:14px/1.4 system-ui,-apple-system,"Segoe UI",Roboto,sans-serif;color:#1b1b1b;max-width:1100px;box-sizing:border-box}
.ckt *{box-sizing:border-box}
.ckt-row{display:flex;flex-wrap:wrap;gap:6px 14px;align-items:center;margin:0 0 6px}
.ckt-group{display:flex;flex-wrap:wrap;gap:6px;align-items:center}
.ckt button{font:inherit;min-height:44px;min-width:44px;padding:4px 10px;border:1px solid #5a5a5a;border-radius:4px;background:#fff;color:#1b1b1b;cursor:pointer}
.ckt button[aria-pressed="true"]{background:#1f4e8c;border-color:#1f4e8c;color:#fff}
.ckt button:focus-visible,.ckt input:focus-visible,.ckt select:focus-visible{outline:2px solid #c05000;outline-offset:2px}
.ckt select{font:inherit;font-size:16px;min-height:44px;max-width:100%;padding:4px;border:1px solid #5a5a5a;border-radius:4px;background:#fff;color:#1b1b1b}
.ckt-check{display:inline-flex;align-items:center;gap:8px;min-height:44px;cursor:pointer}
.ckt-check input{width:24px;height:24px;margin:0}
.ckt-note{margin:0 0 6px;font-size:13px;color:#333}
.ckt-verdict{margin:6px 0;font-weight:600;overflow-wrap:anywhere}
.ckt-msg{margin:2px 0;min-height:1.4em;overflow-wrap:anywhere}
.ckt-msg.ckt-error{color:#a00018;font-weight:600}
.ckt-panels{display:grid;grid-template-columns:minmax(0,1fr) minmax(0,1fr);gap:10px}
.ckt.ckt-narrow .ckt-panels{grid-template-columns:minmax(0,1fr)}
.ckt-panel{margin:0;min-width:0}
.ckt-wide{grid-column:1/-1}
.ckt-panel figcaption{font-size:13px;font-weight:600;margin:0 0 3px}
.ckt-legend{font-size:12px;font-weight:400;color:#333;display:flex;flex-wrap:wrap;gap:2px 10px;margin:3px 0 0}
.ckt-sw{display:inline-block;width:14px;height:3px;vertical-align:middle;margin-right:4px}
.ckt canvas{display:block;width:100%;height:220px;border:1px solid #bbb;border-radius:3px;background:#fff}
.ckt canvas.ckt-robot{height:200px}
.ckt-play{display:flex;gap:8px;align-items:center;margin:4px 0 0}
.ckt-play input[type=range]{flex:1;min-width:0}
.ckt input[type=range]{width:100%;margin:0;height:44px;-webkit-appearance:none;appearance:none;background:transparent;cursor:pointer}
.ckt input[type=range]::-webkit-slider-runnable-track{height:6px;background:#c4c4c4;border-radius:3px}
.ckt input[type=range]::-webkit-slider-thumb{-webkit-appearance:none;appearance:none;width:28px;height:28px;margin-top:-11px;border-radius:50%;background:#1f4e8c;border:2px solid #fff;box-shadow:0 0 0 1px #1f4e8c}
.ckt input[type=range]::-moz-range-track{height:6px;background:#c4c4c4;border-radius:3px}
.ckt input[type=range]::-moz-range-thumb{width:28px;height:28px;border-radius:50%;background:#1f4e8c;border:2px solid #fff}
.ckt-controls{display:grid;grid-template-columns:max-content minmax(80px,1fr) 9em;gap:4px 10px;align-items:center;margin:10px 0 4px}
.ckt.ckt-narrow .ckt-controls{grid-template-columns:minmax(0,1fr) 9em}
.ckt.ckt-narrow .ckt-lab{grid-column:1/-1;margin-bottom:-6px}
.ckt-head{grid-column:1/-1;margin:8px 0 0;font-weight:600;font-size:13px}
.ckt-controls input[type=text]{width:100%;font:inherit;font-size:16px;min-height:44px;padding:2px 4px;border:1px solid #5a5a5a;border-radius:3px}
.ckt-controls input[aria-invalid="true"]{border:2px solid #b00020;background:#fff0f0}
.ckt-ferr{grid-column:1/-1;margin:-2px 0 2px;color:#a00018;font-weight:600;font-size:13px;overflow-wrap:anywhere}
.ckt-ferr:empty{display:none}
`;

let MOUNTS = 0;

function element(tag, attrs = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === "class") e.className = v; else if (k === "text") e.textContent = v; else e.setAttribute(k, v);
  }
  for (const c of children) e.append(c);
  return e;
}

// a number box shows 7 significant digits (the run uses the exact value; a phone's box holds about ten characters)
function shown(v) { return Number.isFinite(v) ? String(Number(v.toPrecision(7))) : String(v); }
function modeLabel(m) { return m === 1 ? "full" : `1/${m}`; }

/**
 * Build the twin explorer inside el, driven by an anywidget-like model with the traits data, law,
 * gains, microstep, wiring_sign, noise, initial_tilt, push_force, push_start, push_duration,
 * duration and message. Returns the cleanup function. For tests and benchmarks, el.coursekitTwin
 * gives the state, the last valid config and run, the field errors and the update timings.
 */
export function mount(el, model) {
  const uid = `ckt${++MOUNTS}`;
  const data = model.get("data");
  const root = element("div", { class: "ckt" });
  root.append(element("style", { text: CSS }));
  const listeners = [];
  const listen = (event, cb) => { model.on(event, cb); listeners.push([event, cb]); };
  let state = null, last = null, computeError = "", lastMessage = null, rafId = 0, cursor = 0, playing = null;
  const fieldErrors = {};
  const timings = [];

  // --- the law, the hardware, the noise
  const lawSelect = element("select", { id: `${uid}-law`, "aria-describedby": `${uid}-note` });
  for (const l of data.laws) lawSelect.append(element("option", { value: l.id, text: l.label }));
  const note = element("p", { id: `${uid}-note`, class: "ckt-note" });
  root.append(element("div", { class: "ckt-row" }, element("label", { for: `${uid}-law`, text: "Balance law:" }), lawSelect), note);
  const modeGroup = element("div", { class: "ckt-group", role: "group", "aria-labelledby": `${uid}-ml` });
  const modeButtons = data.microsteps.map((m) => {
    const b = element("button", { type: "button", "aria-pressed": "false", text: modeLabel(m), title: `${modeLabel(m)} step` });
    b.dataset.microstep = String(m);
    b.addEventListener("click", () => propose({ microstep: m }, "microstep"));
    modeGroup.append(b);
    return b;
  });
  const wiringGroup = element("div", { class: "ckt-group", role: "group", "aria-labelledby": `${uid}-wl` });
  const wiringButtons = [1, -1].map((sgn) => {
    const b = element("button", { type: "button", "aria-pressed": "false", text: sgn > 0 ? "+1" : "−1" });
    b.dataset.wiring = String(sgn);
    b.addEventListener("click", () => propose({ wiring_sign: sgn }, "wiring_sign"));
    wiringGroup.append(b);
    return b;
  });
  const noiseBox = element("input", { type: "checkbox" });
  root.append(element("div", { class: "ckt-row" },
    element("span", { id: `${uid}-ml`, text: "Micro-steps:" }), modeGroup,
    element("span", { id: `${uid}-wl`, text: "Wiring sign:" }), wiringGroup,
    element("label", { class: "ckt-check" }, noiseBox, "IMU noise")));
  const verdictLine = element("p", { class: "ckt-verdict", "aria-live": "polite" });
  const message = element("p", { class: "ckt-msg", role: "status" });
  root.append(verdictLine, message);

  // --- the panels
  const legend = (items) => element("span", { class: "ckt-legend" }, ...items.map(([c, t]) => element("span", {}, element("span", { class: "ckt-sw", style: `background:${c}` }), t)));
  const robotCanvas = element("canvas", { class: "ckt-robot", role: "img", "aria-label": "the robot, side view" });
  const tiltCanvas = element("canvas", { class: "ckt-tilt", role: "img", "aria-label": "tilt against time" });
  const speedCanvas = element("canvas", { class: "ckt-speed", role: "img", "aria-label": "wheel speed and command against time" });
  const playButton = element("button", { type: "button", class: "ckt-playbtn", "aria-label": "play the run" , text: "▶ play" });
  const timeSlider = element("input", { type: "range", min: "0", max: "0", step: "1", value: "0", "aria-label": "time in the run" });
  const events = [[TWIN_COLORS.engage, "engaged"], [TWIN_COLORS.stop, "stopped by the firmware"], [TWIN_COLORS.fall, "fell"], ["rgba(198,40,40,0.35)", "push"]];
  root.append(element("div", { class: "ckt-panels" },
    element("figure", { class: "ckt-panel ckt-wide" }, element("figcaption", {}, "The robot, seen from the side (to scale)"), robotCanvas,
      element("div", { class: "ckt-play" }, playButton, timeSlider)),
    element("figure", { class: "ckt-panel" }, element("figcaption", {}, "Tilt (deg)",
      legend([[TWIN_COLORS.tilt, "true tilt"], [TWIN_COLORS.estimate, "firmware's estimate"], [TWIN_COLORS.target, "target angle"], ...events])), tiltCanvas),
    element("figure", { class: "ckt-panel" }, element("figcaption", {}, "Wheel speed and command (speed units)",
      legend([[TWIN_COLORS.speed, "motor speed (after MAX_ACCEL)"], [TWIN_COLORS.command, "controlOutput"], [TWIN_COLORS.limit, "speed limit"]])), speedCanvas)));

  // --- the number controls: the law's gains, then the experiment
  const controls = element("div", { class: "ckt-controls" });
  root.append(controls);
  el.append(root);
  const inputs = {};
  function row(key, text, rng, onValue) {
    const lab = element("span", { id: `${uid}-${key}-l`, class: "ckt-lab", text });
    const slider = element("input", { type: "range", step: "any", min: String(rng.min), max: String(rng.max), "aria-labelledby": `${uid}-${key}-l` });
    const box = element("input", { type: "text", inputmode: "decimal", spellcheck: "false", autocomplete: "off", "aria-labelledby": `${uid}-${key}-l`, "aria-describedby": `${uid}-${key}-e` });
    const err = element("p", { id: `${uid}-${key}-e`, class: "ckt-ferr", role: "alert" });
    controls.append(lab, slider, box, err);
    const typed = () => {
      const got = checkTyped(text, box.value);
      if ("value" in got) onValue(got.value, key);
      else refuseField(key, got.error);
    };
    slider.addEventListener("input", () => onValue(Number(slider.value), key, true));
    box.addEventListener("change", typed);
    box.addEventListener("keydown", (ev) => { if (ev.key === "Enter") typed(); });
    box.addEventListener("blur", () => { if (!fieldErrors[key]) syncInputs(); });
    inputs[key] = { slider, box, err, rng, label: text };
  }
  let gainKeys = [];
  function buildRows() {
    controls.replaceChildren();
    for (const k of Object.keys(inputs)) delete inputs[k];
    const law = lawOf(data, state.law);
    controls.append(element("p", { class: "ckt-head", text: `Gains of the law (${law.label})` }));
    gainKeys = law.gains.map((g) => `gain:${g.name}`);
    for (const g of law.gains) {
      row(`gain:${g.name}`, `${g.label} (${g.unit})`, g,
        (v, key, drag) => propose({ gains: { ...state.gains, [g.name]: v } }, key, drag));
    }
    controls.append(element("p", { class: "ckt-head", text: "The experiment" }));
    for (const k of SCENARIO_FIELDS) row(k, SCENARIO_LABELS[k], data.ranges[k], (v, key, drag) => propose({ [k]: v }, key, drag));
  }
  function valueOf(key) { return key.startsWith("gain:") ? state.gains[key.slice(5)] : state[key]; }
  function syncInputs() {
    for (const [key, { slider, box, rng }] of Object.entries(inputs)) {
      const v = valueOf(key);
      slider.value = String(Math.min(Math.max(v, rng.min), rng.max));
      if (document.activeElement !== box && !fieldErrors[key]) box.value = shown(v);
      box.setAttribute("aria-invalid", fieldErrors[key] ? "true" : "false");
    }
    lawSelect.value = state.law;
    note.textContent = lawOf(data, state.law).note + ".";
    for (const b of modeButtons) b.setAttribute("aria-pressed", String(Number(b.dataset.microstep) === state.microstep));
    for (const b of wiringButtons) b.setAttribute("aria-pressed", String(Number(b.dataset.wiring) === state.wiring_sign));
    noiseBox.checked = state.noise;
  }

  // --- state changes: checked first; a refused one is reported next to its field
  let writing = false;
  function write() { // the page's own writes are not changes from outside (the listeners below skip them)
    writing = true;
    try {
      for (const k of TRAITS) model.set(k, k === "gains" ? { ...state.gains } : state[k]);
      model.save_changes();
    } finally { writing = false; }
  }
  function refuseField(key, text) {
    const kept = key in inputs ? ` The explorer keeps ${shown(valueOf(key))}.` : "";
    fieldErrors[key] = `${text}${kept}`;
    if (inputs[key]) inputs[key].box.setAttribute("aria-invalid", "true");
    showMessages();
  }
  function propose(changes, key, drag = false) {
    let next;
    try {
      next = checkState(data, { ...state, ...changes });
    } catch (err) {
      const label = inputs[key] ? inputs[key].label : key;
      if (drag && inputs[key]) inputs[key].box.value = shown(changes.gains ? changes.gains[key.slice(5)] : changes[key]);
      refuseField(key, `${label}: ${err.message}.`);
      return false;
    }
    const lawChanged = next.law !== state.law;
    state = next;
    delete fieldErrors[key];
    if (lawChanged) { for (const k of Object.keys(fieldErrors)) delete fieldErrors[k]; buildRows(); }
    if (drag && inputs[key]) inputs[key].box.value = shown(valueOf(key));
    syncInputs();
    write();
    retryRefused(key);
    schedule();
    return true;
  }
  function retryRefused(except) {
    // a value refused only because of another field (a push past the end) goes in once that changed
    for (const key of Object.keys(fieldErrors)) {
      if (key === except || !inputs[key]) continue;
      const got = checkTyped(inputs[key].label, inputs[key].box.value);
      if (!("value" in got)) continue;
      const change = key.startsWith("gain:") ? { gains: { ...state.gains, [key.slice(5)]: got.value } } : { [key]: got.value };
      try { state = checkState(data, { ...state, ...change }); delete fieldErrors[key]; syncInputs(); write(); } catch (err) { /* still refused */ }
    }
  }
  lawSelect.addEventListener("change", () => propose({ law: lawSelect.value, gains: defaultGains(data, lawSelect.value) }, "law"));
  noiseBox.addEventListener("change", () => propose({ noise: noiseBox.checked }, "noise"));

  // --- messages
  function showMessages() {
    for (const [key, { err }] of Object.entries(inputs)) { const t = fieldErrors[key] || ""; if (err.textContent !== t) err.textContent = t; }
    const bad = Object.keys(fieldErrors);
    let text = "";
    if (bad.length) text = `Not run: ${bad.length === 1 ? "one value is" : `${bad.length} values are`} refused (see ${bad.length === 1 ? "its field" : "their fields"}); the plots show the last valid run.`;
    else if (computeError) text = computeError;
    for (const key of bad.filter((k) => !inputs[k])) text += ` ${fieldErrors[key]}`;
    message.textContent = text;
    message.className = `ckt-msg${text ? " ckt-error" : ""}`;
    if (text !== lastMessage) { lastMessage = text; model.set("message", text); model.save_changes(); }
  }

  // --- drawing
  function drawAt(k) {
    if (!last) return;
    const { res, config } = last;
    cursor = Math.max(0, Math.min(res.n - 1, k));
    timeSlider.max = String(res.n - 1);
    timeSlider.value = String(cursor);
    drawRobot(robotCanvas, data.drawing, res, cursor, config.scenario.push);
    const f = facts(res), push = config.scenario.push;
    const evs = [];
    if (f.engage !== null) evs.push({ t: f.engage, color: TWIN_COLORS.engage });
    if (f.stop !== null) evs.push({ t: f.stop, color: TWIN_COLORS.stop });
    if (f.fell) evs.push({ t: f.end, color: TWIN_COLORS.fall });
    const band = push ? [push.start, push.start + push.duration] : null;
    const tNow = res.t[cursor];
    last.frames = {
      tilt: drawTraces(tiltCanvas, { t: res.t, yTitle: "deg", band, events: evs, cursor: tNow,
        series: [{ y: res.target, color: TWIN_COLORS.target, dash: [4, 3], width: 1.2 },
          { y: res.estimate, color: TWIN_COLORS.estimate, width: 1.2 }, { y: res.tilt, color: TWIN_COLORS.tilt, width: 2 }] }),
      speed: drawTraces(speedCanvas, { t: res.t, yTitle: "speed units", band, events: evs, cursor: tNow,
        lines: speedLines(res, config.constants.speed_limit),
        series: [{ y: res.command, color: TWIN_COLORS.command, width: 1.2 },
          { y: res.motor_speed.map((p) => 0.5 * (p[0] + p[1])), color: TWIN_COLORS.speed, width: 2 }] }),
    };
  }
  function speedLines(res, limit) {
    let peak = 0;
    for (const v of res.command) peak = Math.max(peak, Math.abs(v));
    return peak > 0.5 * limit ? [{ y: limit, color: TWIN_COLORS.limit }, { y: -limit, color: TWIN_COLORS.limit }] : [];
  }
  function render() {
    rafId = 0;
    const t0 = performance.now();
    try {
      const out = runState(data, state);
      const keep = last && last.res.n ? last.res.t[cursor] : 0;
      last = { ...out, state: JSON.parse(JSON.stringify(state)) };
      computeError = "";
      const text = verdict(out.res, out.config.options);
      verdictLine.textContent = text;
      const T = out.config.hardware.loop_period;
      drawAt(Math.min(out.res.n - 1, Math.round(keep / T)));
      robotCanvas.setAttribute("aria-label", `The robot, side view, at t = ${out.res.t[cursor].toFixed(2)} s. ${text}`);
      tiltCanvas.setAttribute("aria-label", `Tilt against time. ${text}`);
    } catch (err) {
      computeError = `Could not run the twin: ${err.message}. The plots show the last valid run.`;
    }
    showMessages();
    timings.push({ update_ms: performance.now() - t0, n: last ? last.res.n : 0 });
    if (timings.length > 5000) timings.splice(0, timings.length - 5000);
  }
  function schedule() { if (!rafId) rafId = requestAnimationFrame(render); }

  // --- playing the run
  function stopPlaying() { if (playing) { cancelAnimationFrame(playing.id); playing = null; } playButton.textContent = "▶ play"; playButton.setAttribute("aria-label", "play the run"); }
  function tick(now) {
    if (!playing || !last) return;
    const T = last.config.hardware.loop_period;
    const k = playing.k0 + Math.floor((now - playing.t0) / 1000 / T);
    drawAt(k);
    if (k >= last.res.n - 1) { stopPlaying(); return; }
    playing.id = requestAnimationFrame(tick);
  }
  playButton.addEventListener("click", () => {
    if (playing) { stopPlaying(); return; }
    if (!last) return;
    const k0 = cursor >= last.res.n - 1 ? 0 : cursor;
    playing = { k0, t0: performance.now(), id: 0 };
    playButton.textContent = "❚❚ pause"; playButton.setAttribute("aria-label", "pause the run");
    playing.id = requestAnimationFrame(tick);
  });
  timeSlider.addEventListener("input", () => { stopPlaying(); drawAt(Number(timeSlider.value)); });

  // --- the model's own changes (Python setting a trait)
  function fromModel() {
    const next = {};
    for (const k of TRAITS) next[k] = model.get(k);
    return next;
  }
  for (const k of TRAITS) {
    listen(`change:${k}`, () => {
      if (writing) return;
      const incoming = fromModel();
      if (JSON.stringify(incoming) === JSON.stringify(state)) return;
      try {
        const next = checkState(data, incoming);
        const lawChanged = next.law !== state.law;
        state = next;
        for (const f of Object.keys(fieldErrors)) delete fieldErrors[f];
        if (lawChanged) buildRows();
        syncInputs();
        schedule();
      } catch (err) {
        // Python checks its traits the same way; a half-applied change (law before gains) waits
        if (k !== "law" && k !== "gains") { computeError = `Python sent a value the twin refuses: ${err.message}.`; showMessages(); }
      }
    });
  }

  // --- layout: stack the panels below 600 px
  let width = -1;
  const resize = () => {
    if (root.clientWidth === width) return;
    width = root.clientWidth;
    root.classList.toggle("ckt-narrow", width < 600);
    if (last) drawAt(cursor);
  };
  const observer = typeof ResizeObserver === "function" ? new ResizeObserver(resize) : null;
  if (observer) observer.observe(root);

  // --- start
  state = checkState(data, fromModel());
  buildRows();
  syncInputs();
  root.classList.toggle("ckt-narrow", root.clientWidth < 600);
  render();

  const api = {
    timings, state: () => JSON.parse(JSON.stringify(state)), result: () => last && last.res,
    config: () => last && last.config, ranState: () => last && last.state, errors: () => ({ ...fieldErrors }),
    message: () => message.textContent, verdict: () => verdictLine.textContent, frames: () => last && last.frames,
    cursor: () => cursor, render, canvases: { robot: robotCanvas, tilt: tiltCanvas, speed: speedCanvas },
  };
  Object.defineProperty(el, "coursekitTwin", { value: api, configurable: true });

  return () => {
    for (const [event, cb] of listeners) model.off(event, cb);
    if (observer) observer.disconnect();
    if (rafId) cancelAnimationFrame(rafId);
    stopPlaying();
    root.remove();
    delete el.coursekitTwin;
  };
}
