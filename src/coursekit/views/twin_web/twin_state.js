// coursekit twin explorer, the state: what a student changes, checked, turned into twin.js's config
// and run. No DOM here (twin_ui.js owns the page), so the tests call these functions directly.
//
// - data: the JSON of coursekit.views.twin_web.state.explorer_data (every law's options and law
//   config per micro-step mode, the editable gains with their paths in the config, a template
//   config, the IMU's noise draws, the ranges); a state: {law, gains: {name: value}, microstep,
//   wiring_sign, noise, initial_tilt, push_force, push_start, push_duration, duration};
// - checkState(data, state): the state completed and checked, or an Error whose message starts
//   with the bad field's name (the rules of coursekit.views.twin_web.state.check_state);
// - configFor(data, state): the config that coursekit.views.twin_web.state.state_config writes for
//   the same state (the tests compare them); runState(data, state): twin.js's run of it;
// - parseTyped(text), checkTyped(label, text): a typed number (a decimal point or comma, an
//   exponent, a minus sign), or a message naming the field;
// - verdict(res, options): the run in one line (balances / falls at t = ... / stopped by the
//   firmware at ...), every number from the run.
//
// It holds no published number: the firmware's, the robot's and the designs' come in data.

import { run, roundHalfEven } from "./twin.js";

export const SCENARIO_FIELDS = ["initial_tilt", "push_force", "push_start", "push_duration", "duration"];
export const SCENARIO_LABELS = {
  initial_tilt: "Initial tilt (deg)",
  push_force: "Push force (N, 0: no push)",
  push_start: "Push starts at (s)",
  push_duration: "Push lasts (s)",
  duration: "Run length (s)",
};

function refuse(name, must, got) {
  throw new Error(`${name} must be ${must}, got ${typeof got === "number" ? String(got) : JSON.stringify(got)}`);
}
function finiteOf(name, v) {
  if (typeof v !== "number" || !Number.isFinite(v)) refuse(name, "a finite number", v);
  return v;
}

/** The law entry of data with id lawId (an Error naming "law" if there is none). */
export function lawOf(data, lawId) {
  const law = data.laws.find((l) => l.id === lawId);
  if (!law) refuse("law", `one of ${data.laws.map((l) => l.id).join(", ")}`, lawId);
  return law;
}

/** The starting gains of a law: {name: default}. */
export function defaultGains(data, lawId) {
  return Object.fromEntries(lawOf(data, lawId).gains.map((g) => [g.name, g.default]));
}

/** state completed (missing gains from the law's) and checked; throws an Error naming the bad field. */
export function checkState(data, state) {
  if (state === null || typeof state !== "object") refuse("state", "an object", state);
  const law = lawOf(data, state.law);
  const given = state.gains ?? {};
  const names = law.gains.map((g) => g.name);
  for (const k of Object.keys(given)) {
    if (!names.includes(k)) refuse("gains", `among ${names.join(", ")} for the law ${law.id}`, k);
  }
  const gains = {};
  for (const g of law.gains) gains[g.name] = finiteOf(`gains.${g.name}`, given[g.name] ?? g.default);
  if (!data.microsteps.includes(state.microstep)) refuse("microstep", `one of ${data.microsteps.join(", ")}`, state.microstep);
  if (state.wiring_sign !== 1 && state.wiring_sign !== -1) refuse("wiring_sign", "+1 or -1", state.wiring_sign);
  if (typeof state.noise !== "boolean") refuse("noise", "true or false", state.noise);
  const s = { law: law.id, gains, microstep: state.microstep, wiring_sign: state.wiring_sign, noise: state.noise };
  for (const k of SCENARIO_FIELDS) s[k] = finiteOf(k, state[k]);
  const lim = data.limits;
  if (Math.abs(s.initial_tilt) >= lim.fallen) refuse("initial_tilt", `within ±${lim.fallen} degrees (the floor)`, s.initial_tilt);
  if (s.push_start < 0) refuse("push_start", ">= 0", s.push_start);
  if (s.push_duration <= 0) refuse("push_duration", "> 0", s.push_duration);
  if (s.duration <= 0 || roundHalfEven(s.duration / lim.loop_period) < 1 || s.duration > lim.duration_max)
    refuse("duration", `between one loop period (${lim.loop_period} s) and ${lim.duration_max} s`, s.duration);
  if (s.push_force !== 0 && s.push_start + s.push_duration > s.duration) {
    throw new Error(`push_start + push_duration must be at most the run's duration (${s.duration} s): ` +
      `the push would end at ${Number((s.push_start + s.push_duration).toPrecision(12))} s`);
  }
  return s;
}

function clone(v) { return v === null || v === undefined ? null : JSON.parse(JSON.stringify(v)); }

function setPath(target, path, value) {
  let node = target;
  for (let i = 0; i < path.length - 1; i++) node = node[path[i]];
  node[path[path.length - 1]] = value;
}

/** twin.js's config for state (what coursekit.views.twin_web.state.state_config writes for it). */
export function configFor(data, state) {
  const s = checkState(data, state);
  const law = lawOf(data, s.law);
  const cfg = clone(data.template);
  cfg.scenario.duration = s.duration;
  cfg.scenario.initial_tilt = s.initial_tilt;
  cfg.scenario.push = s.push_force !== 0 ? { start: s.push_start, duration: s.push_duration, force: s.push_force } : null;
  cfg.hardware.microstep = s.microstep;
  cfg.hardware.wiring_sign = s.wiring_sign;
  cfg.options = clone(law.options);
  cfg.law = clone(law.law[String(s.microstep)]);
  for (const g of law.gains) {
    const v = s.gains[g.name];
    setPath(cfg, g.path, g.digits ? Number(v.toPrecision(g.digits)) : v);   // the digits the law keeps
  }
  const n = roundHalfEven(s.duration / cfg.hardware.loop_period);
  cfg.imu.noise = s.noise;
  cfg.imu.draws = s.noise ? data.draws.slice(0, 3 * (n + 1)) : null;
  return cfg;
}

/** twin.js's run of state: {config, res}. */
export function runState(data, state) {
  const config = configFor(data, state);
  return { config, res: run(config) };
}

// ------------------------------------------------------------------ typed numbers

export function parseTyped(text) {
  // as the chapter 5 explorer's (explorer_web/ui.js): a decimal point or a decimal comma
  // ("5,3" = 5.3), an exponent, a leading minus sign (- or \u2212); NaN if it is not a number
  const s = String(text).trim().replace(/^\u2212/, "-");
  if (!/^[-+]?(\d+[.,]?\d*|[.,]\d+)(e[-+]?\d+)?$/i.test(s)) return NaN;
  return Number(s.replace(",", "."));
}

/** A typed value of the field labelled label: {value} or {error} (the message names the field). */
export function checkTyped(label, text) {
  const t = String(text ?? "").trim();
  if (!t) return { error: `${label} is empty: type a number.` };
  const v = parseTyped(t);
  if (Number.isNaN(v)) return { error: `${label}: "${t}" is not a number (a decimal point or comma is fine).` };
  if (!Number.isFinite(v)) return { error: `${label}: ${t} is too large, not a finite number.` };
  return { value: v };
}

// ------------------------------------------------------------------ the run in words

function fmtNum(v, digits = 3) { return Number(v.toPrecision(digits)).toString(); }

/** Facts of a run for the verdict and the page: times and the tilt's extremes, from res alone. */
export function facts(res) {
  const n = res.n, last = n - 1;
  let peak = 0;
  for (let i = 0; i < n; i++) peak = Math.max(peak, Math.abs(res.tilt[i]));
  const end = res.t[last];
  const T = n > 1 ? res.t[1] - res.t[0] : 0;
  let lo = Infinity, hi = -Infinity;
  for (let i = 0; i < n; i++) if (res.t[i] >= end - 1 + T / 2) { lo = Math.min(lo, res.tilt[i]); hi = Math.max(hi, res.tilt[i]); }
  return { end, peak, final: res.tilt[last], swing: hi - lo, fell: res.fell, engage: res.engage_time,
    stop: res.stop_time, driven: res.balancing[last] };
}

/** The run in one line (options: the config's firmware options, for the engage and stop angles). */
export function verdict(res, options) {
  const f = facts(res), s = (t) => `${t.toFixed(2)} s`;
  if (f.engage === null) {
    return `Never engaged: the tilt estimate never came within ±${fmtNum(options.engage_angle)}°, so the motors never ran` +
      (f.fell ? `; it falls at t = ${s(f.end)}.` : ` (largest tilt ${fmtNum(f.peak)}°).`);
  }
  if (f.stop !== null) {
    const why = `the estimate passed ±${fmtNum(options.stop_angle)}°`;
    return `Stopped by the firmware at t = ${s(f.stop)} (${why})` +
      (f.fell ? `; it falls at t = ${s(f.end)}.` : f.driven ? `; it engaged again and is driven at the end, tilt ${fmtNum(f.final)}°.`
        : `; still off the floor at the end, tilt ${fmtNum(f.final)}°.`);
  }
  if (f.fell) return `Falls at t = ${s(f.end)}, the firmware still driving the motors.`;
  return `Balances: driven to the end (t = ${s(f.end)}), final tilt ${fmtNum(f.final)}°, largest ${fmtNum(f.peak)}°, ` +
    `swing over the last second ${fmtNum(f.swing)}°.`;
}
