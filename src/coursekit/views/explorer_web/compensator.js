// coursekit design studio, the compensator: any C(s) = K prod(s - z) / prod(s - p) as the studio
// holds it, in plain numbers (no DOM); coursekit.design.compensator.Compensator is its Python twin
// (the same JSON, the same arithmetic, the same words), and the browser tests compare the two.
//
// The representation: {gain: K, zeros: [[re, im], ...], poles: [[re, im], ...]}. Roots are
// positions in the s-plane (a zero at re = -5 is the factor (s + 5)); an entry with im > 0 stands
// for a complex-conjugate PAIR (its upper member, the lower one implied), im == 0 for one real
// root; im < 0 is refused. At most 8 roots, poles and zeros together, a pair counting 2.
//
// - checkCompensator(c): a normalised copy, or an Error naming the field;
// - compensatorTf(c) {num, den} (highest power first, pairs multiplied out as real quadratics),
//   compensatorRoots(c) {zeros, poles} with every member, tustinCompensator(c, T) {num, den} in z;
// - compensatorProblems(c, plantNum, plantDen): what is wrong with the loop, in words;
// - pidCompensator, filteredPid, leadCompensator, lagCompensator, presetFor: ready-made shapes;
// - addRoot, removeRoot, moveRoot: the studio's edits, pure (a new compensator each time);
// - asPid(c): {kp, ki, kd} when c is exactly kp + ki/s + kd s, else null.

import { trimLead, polymul, polyvalC, roots, cabs } from "./numerics.js";

const CMP_MAX_ROOTS = 8;         // coursekit.design.compensator.MAX_ROOTS
const CMP_CANCEL_RTOL = 1e-3;    // coursekit.design.compensator.CANCEL_RTOL: "on" a root, relative
const CMP_CANCEL_FLOOR = 1e-3;   // coursekit.design.compensator.CANCEL_FLOOR: |root| floor of that scale
const CMP_AXIS_RTOL = 1e-9;      // coursekit.design.compensator.AXIS_RTOL: a real part this small is 0
const CMP_FIELDS = ["gain", "zeros", "poles"];

// ------------------------------------------------------------------ checks

function cmpShow(v) { // a value as an error message shows it
  if (typeof v === "number") return String(v);
  try { return JSON.stringify(v) ?? String(v); } catch (err) { return String(v); }
}

function cmpZero(x) { return x === 0 ? 0 : x; } // -0 written as 0

function cmpRootList(name, list) {
  if (!Array.isArray(list)) throw new Error(`${name} must be a list of [re, im] pairs, got ${cmpShow(list)}`);
  return list.map((r, i) => {
    if (!Array.isArray(r) || r.length !== 2 || !r.every((v) => typeof v === "number" && Number.isFinite(v))) {
      throw new Error(`${name}[${i}] must be a pair of finite numbers [re, im], got ${cmpShow(r)}`);
    }
    if (r[1] < 0) throw new Error(`${name}[${i}] has im < 0 (${cmpShow(r)}): a complex pair is given by its upper member, im > 0`);
    return [cmpZero(r[0]), cmpZero(r[1])];
  });
}

function cmpOrder(list) { return list.reduce((n, r) => n + (r[1] > 0 ? 2 : 1), 0); }

/** A normalised copy of the compensator c ({gain, zeros, poles}), or an Error naming the field. */
export function checkCompensator(c) {
  if (!c || typeof c !== "object" || Array.isArray(c)) throw new Error(`compensator must be an object {gain, zeros, poles}, got ${cmpShow(c)}`);
  for (const key of Object.keys(c)) {
    if (!CMP_FIELDS.includes(key)) throw new Error(`compensator has an unknown field "${key}" (its fields: gain, zeros, poles)`);
  }
  if (typeof c.gain !== "number" || !Number.isFinite(c.gain)) throw new Error(`gain must be a finite number, got ${cmpShow(c.gain)}`);
  const zeros = cmpRootList("zeros", c.zeros), poles = cmpRootList("poles", c.poles);
  const n = cmpOrder(zeros) + cmpOrder(poles);
  if (n > CMP_MAX_ROOTS) {
    throw new Error(`the compensator has ${n} roots (zeros and poles, a pair counting 2): at most ${CMP_MAX_ROOTS}`);
  }
  return { gain: cmpZero(c.gain), zeros, poles };
}

function cmpFinite(name, v) {
  if (typeof v !== "number" || !Number.isFinite(v)) throw new Error(`${name} must be a finite number, got ${cmpShow(v)}`);
  return cmpZero(v);
}

function cmpPoint(name, at) {
  if (!Array.isArray(at) || at.length !== 2) throw new Error(`${name} must be a point [re, im] of the s-plane, got ${cmpShow(at)}`);
  return [cmpFinite(`${name}[0]`, at[0]), cmpFinite(`${name}[1]`, at[1])];
}

function cmpPlant(name, arr) {
  if (!Array.isArray(arr) || arr.length === 0) throw new Error(`${name} must be a non-empty list of numbers, got ${cmpShow(arr)}`);
  arr.forEach((v, i) => cmpFinite(`${name}[${i}]`, v));
  const p = trimLead(arr.slice());
  if (!p.length) throw new Error(`${name} must not be zero`);
  return p;
}

// ------------------------------------------------------------------ polynomials

function cmpFactor(r) { // the real factor of one entry: s - r, or (s - r)(s - conj r) for a pair
  return r[1] > 0 ? [1, -2 * r[0], r[0] * r[0] + r[1] * r[1]] : [1, -r[0]];
}

function cmpMonic(list) { return list.reduce((p, r) => polymul(p, cmpFactor(r)), [1]); }

/** {num, den}: C(s)'s real coefficients, highest power first (num = K times the monic product). */
export function compensatorTf(c) {
  const k = checkCompensator(c);
  return { num: cmpMonic(k.zeros).map((v) => k.gain * v), den: cmpMonic(k.poles) };
}

function cmpMembers(list) {
  const out = [];
  for (const r of list) { out.push([r[0], r[1]]); if (r[1] > 0) out.push([r[0], -r[1]]); }
  return out;
}

/** {zeros, poles}: every root, a pair as its upper member followed by its lower one. */
export function compensatorRoots(c) {
  const k = checkCompensator(c);
  return { zeros: cmpMembers(k.zeros), poles: cmpMembers(k.poles) };
}

function cmpTustinFactor(r, w) { // the factor of one entry with s = w (z - 1)/(z + 1), times (z + 1)^degree
  if (r[1] > 0) {
    const a = r[0], m = r[0] * r[0] + r[1] * r[1];
    return [w * w - 2 * a * w + m, 2 * m - 2 * w * w, w * w + 2 * a * w + m];
  }
  return [w - r[0], -w - r[0]];
}

/**
 * The compensator discretized by Tustin's rule, s = (2/T)(z - 1)/(z + 1): {num, den} in z, highest
 * power first, den[0] = 1 (as control.sample_system(C, T, "tustin") writes it). c must be proper.
 */
export function tustinCompensator(c, T) {
  const k = checkCompensator(c);
  if (typeof T !== "number" || !Number.isFinite(T) || !(T > 0)) {
    throw new Error(`the sample time T must be a positive finite number of seconds, got ${cmpShow(T)}`);
  }
  const nz = cmpOrder(k.zeros), np = cmpOrder(k.poles);
  if (nz > np) throw new Error(`the compensator is improper (${nz} zeros, ${np} poles): Tustin's rule needs a proper one (add a pole)`);
  const w = 2 / T;
  let num = [k.gain], den = [1];
  for (const r of k.zeros) num = polymul(num, cmpTustinFactor(r, w));
  for (let i = nz; i < np; i++) num = polymul(num, [1, 1]);
  for (const r of k.poles) den = polymul(den, cmpTustinFactor(r, w));
  const lead = den[0];
  if (lead === 0) throw new Error(`a pole at s = 2/T = ${w} has no image under Tustin's rule at T = ${T} s`);
  return { num: num.map((v) => v / lead), den: den.map((v) => v / lead) };
}

// ------------------------------------------------------------------ what is wrong, in words

/** x in four significant digits (ties away from zero), positional from 1e-4 to 1e6, else 1.234e+7. */
function cmpNum(x) {
  if (x === 0) return "0";
  const r = Number(Math.abs(x).toPrecision(4));
  return (x < 0 ? "-" : "") + (r >= 1e-4 && r < 1e6 ? String(r) : r.toExponential());
}

function cmpRootText(r) { return r[1] > 0 ? `${cmpNum(r[0])} ± j${cmpNum(r[1])}` : cmpNum(r[0]); }

function cmpNear(a, b) {
  const scale = Math.max(cabs(a), cabs(b), CMP_CANCEL_FLOOR);
  return Math.hypot(a[0] - b[0], a[1] - b[1]) <= CMP_CANCEL_RTOL * scale;
}

function cmpUpper(rs) { // a real polynomial's roots, folded: real ones and the upper member of each pair
  return rs.filter((r) => r[1] >= 0).map((r) => [r[0], r[1]]).sort((u, v) => u[0] - v[0] || u[1] - v[1]);
}

function cmpHidden(p) { // the words for a cancelled plant root p
  if (p[0] > CMP_AXIS_RTOL * Math.max(1, cabs(p))) return "a hidden unstable mode (the closed loop is unstable, whatever its step response shows)";
  if (p[0] >= -CMP_AXIS_RTOL * Math.max(1, cabs(p))) return "a hidden mode on the imaginary axis (it never decays: the closed loop is not stable, whatever its step response shows)";
  return "that mode stays in the closed loop, hidden from the response";
}

/**
 * What is wrong with the compensator c in the loop around the plant plantNum/plantDen (coefficient
 * lists, highest power first), as plain-English sentences; [] when nothing is. In this order: a gain
 * of 0; a pole on a zero of c; a zero of c on a plant pole, a pole of c on a plant zero (with
 * what the hidden mode does); c improper (an ideal PID, or not a PID); the loop C G improper.
 * "On" means within CMP_CANCEL_RTOL of the larger magnitude (at least CMP_CANCEL_FLOOR).
 */
export function compensatorProblems(c, plantNum, plantDen) {
  const k = checkCompensator(c);
  const gnum = cmpPlant("plantNum", plantNum), gden = cmpPlant("plantDen", plantDen);
  const out = [];
  if (k.gain === 0) out.push("the gain is 0: no feedback, the output stays at 0");
  k.poles.forEach((p, i) => k.zeros.forEach((z, j) => {
    if (cmpNear(p, z)) {
      out.push(`poles[${i}] at s = ${cmpRootText(p)} is on zeros[${j}] at s = ${cmpRootText(z)}: a pole dragged onto a zero cancels it (move or remove one of them)`);
    }
  }));
  const plantPoles = cmpUpper(gden.length > 1 ? roots(gden) : []);
  const plantZeros = cmpUpper(gnum.length > 1 ? roots(gnum) : []);
  for (const [list, name, theirs, what] of [[k.zeros, "zeros", plantPoles, "pole"], [k.poles, "poles", plantZeros, "zero"]]) {
    list.forEach((r, i) => {
      for (const q of theirs) {
        if (cmpNear(r, q)) {
          out.push(`${name}[${i}] at s = ${cmpRootText(r)} cancels the plant's ${what} at s = ${cmpRootText(q)}: ${cmpHidden(q)}`);
        }
      }
    });
  }
  const nz = cmpOrder(k.zeros), np = cmpOrder(k.poles);
  if (nz > np) {
    out.push(asPid(k) !== null
      ? "the compensator is improper (an ideal PID): fine for the continuous loop; the sampled loop runs the PID's difference equation"
      : "the compensator is improper (more zeros than poles): fine for the continuous loop, but it cannot be sampled: add a pole (a derivative filter)");
  }
  if (nz + gnum.length > np + gden.length) out.push("the loop is improper: add a pole (a derivative filter)");
  return out;
}

// ------------------------------------------------------------------ ready-made shapes

/** The explorer's PID K (s + pdZero)(s + piZero)/s. */
export function pidCompensator(pdZero, piZero, K) {
  const a = cmpFinite("pdZero", pdZero), b = cmpFinite("piZero", piZero), g = cmpFinite("K", K);
  return checkCompensator({ gain: g, zeros: [[cmpZero(-a), 0], [cmpZero(-b), 0]], poles: [[0, 0]] });
}

/** K (s + z1)(s + z2)/(s (tau s + 1)): gain K/tau, zeros -z1, -z2, poles 0 and -1/tau (tau > 0). */
export function filteredPid(z1, z2, K, tau) {
  const a = cmpFinite("z1", z1), b = cmpFinite("z2", z2), g = cmpFinite("K", K), t = cmpFinite("tau", tau);
  if (!(t > 0)) throw new Error(`tau must be positive (the derivative filter's time constant, s), got ${t}`);
  return checkCompensator({ gain: g / t, zeros: [[cmpZero(-a), 0], [cmpZero(-b), 0]], poles: [[0, 0], [-1 / t, 0]] });
}

function cmpFirstOrder(kind, zero, pole, K) {
  const z = cmpFinite("zero", zero), p = cmpFinite("pole", pole), g = cmpFinite("K", K);
  if (!(z < 0)) throw new Error(`zero must be negative (a position in the left half-plane, the factor s - zero), got ${z}`);
  if (!(p < 0)) throw new Error(`pole must be negative (a position in the left half-plane, the factor s - pole), got ${p}`);
  if (kind === "lead" ? !(-z < -p) : !(-p < -z)) {
    throw new Error(kind === "lead" ? `a lead has its zero nearer the origin: |zero| < |pole|, got zero = ${z}, pole = ${p}`
      : `a lag has its pole nearer the origin: |pole| < |zero|, got zero = ${z}, pole = ${p}`);
  }
  return checkCompensator({ gain: g, zeros: [[z, 0]], poles: [[p, 0]] });
}

/** K (s - zero)/(s - pole), zero and pole negative positions with |zero| < |pole|. */
export function leadCompensator(zero, pole, K) { return cmpFirstOrder("lead", zero, pole, K); }

/** K (s - zero)/(s - pole), zero and pole negative positions with |pole| < |zero|. */
export function lagCompensator(zero, pole, K) { return cmpFirstOrder("lag", zero, pole, K); }

const CMP_PRESETS = ["pid", "pid-filter", "lead", "lag", "lead-lag"];

/**
 * A starting compensator of the shape `name` for the plant {num, den}, scaled to the plant: with w
 * the largest magnitude of the plant's nonzero poles (1 rad/s if it has none),
 * "pid" K (s + w)(s + w/10)/s; "pid-filter" the same over (s/(10 w) + 1); "lead" zero -w, pole -10 w;
 * "lag" zero -w/10, pole -w/100; "lead-lag" both. K has the sign of the plant's high-frequency gain
 * (the negative-feedback locus) and makes |C(jw) G(jw)| = 1, or |C(2jw) G(2jw)| = 1 when a pole or zero
 * of the plant is on jw (as cmpNear decides), or K = ±1 when one is on 2jw too.
 */
export function presetFor(name, plant) {
  if (!CMP_PRESETS.includes(name)) throw new Error(`the preset name must be one of ${CMP_PRESETS.join(", ")}, got ${cmpShow(name)}`);
  if (!plant || typeof plant !== "object") throw new Error(`plant must be an object {num, den}, got ${cmpShow(plant)}`);
  const num = cmpPlant("plant.num", plant.num), den = cmpPlant("plant.den", plant.den);
  const plantRoots = [...(den.length > 1 ? roots(den) : []), ...(num.length > 1 ? roots(num) : [])];
  let w = 0;
  for (const p of den.length > 1 ? roots(den) : []) w = Math.max(w, cabs(p));
  if (!(w > 0)) w = 1;
  const shapes = {
    "pid": [[[-w, 0], [-w / 10, 0]], [[0, 0]]],
    "pid-filter": [[[-w, 0], [-w / 10, 0]], [[0, 0], [-10 * w, 0]]],
    "lead": [[[-w, 0]], [[-10 * w, 0]]],
    "lag": [[[-w / 10, 0]], [[-w / 100, 0]]],
    "lead-lag": [[[-w, 0], [-w / 10, 0]], [[-10 * w, 0], [-w / 100, 0]]],
  };
  const [zeros, poles] = shapes[name];
  const unit = compensatorTf({ gain: 1, zeros, poles });
  const sign = num[0] / den[0] < 0 ? -1 : 1;
  let gain = sign;
  for (const omega of [w, 2 * w]) {
    if (plantRoots.some((r) => cmpNear([Math.abs(r[0]), Math.abs(r[1])], [0, omega]))) continue;
    const c = polyvalC(unit.num, 0, omega), d = polyvalC(unit.den, 0, omega);
    const gn = polyvalC(num, 0, omega), gd = polyvalC(den, 0, omega);
    const mag = (cabs(c) * cabs(gn)) / (cabs(d) * cabs(gd));
    if (Number.isFinite(mag) && mag > 0) { gain = sign / mag; break; }
  }
  return checkCompensator({ gain, zeros, poles });
}

// ------------------------------------------------------------------ the studio's edits

function cmpKind(kind) {
  if (kind !== "zero" && kind !== "pole") throw new Error(`kind must be "zero" or "pole", got ${cmpShow(kind)}`);
  return kind === "zero" ? "zeros" : "poles";
}

function cmpIndex(list, index, field) {
  if (!Number.isInteger(index) || index < 0 || index >= list.length) {
    throw new Error(`index must be an integer from 0 to ${list.length - 1} (an entry of ${field}), got ${cmpShow(index)}`);
  }
  return index;
}

/** c with a root added at `at` ([re, im]): a pair if im != 0 (a point below the axis adds the same pair). */
export function addRoot(c, kind, at) {
  const k = checkCompensator(c), field = cmpKind(kind), [re, im] = cmpPoint("at", at);
  return checkCompensator({ ...k, [field]: [...k[field], [re, Math.abs(im)]] });
}

/** c without entry `index` of its zeros or poles (a pair goes as a whole). */
export function removeRoot(c, kind, index) {
  const k = checkCompensator(c), field = cmpKind(kind);
  const i = cmpIndex(k[field], index, field);
  return checkCompensator({ ...k, [field]: k[field].filter((_, j) => j !== i) });
}

/**
 * c with entry `index` of its zeros or poles moved to `at` ([re, im]). A pair's upper member moved
 * to im > 0 stays a pair; moved onto or below the real axis the pair becomes two equal real roots at
 * re (the factor (s - a)^2 + b^2 goes continuously to (s - a)^2, and the order does not change).
 * A real root stays real (at's im is ignored) unless opts.pair is true, when an im != 0 makes it a
 * pair (one more root) at re ± j|im|.
 */
export function moveRoot(c, kind, index, at, opts = {}) {
  const k = checkCompensator(c), field = cmpKind(kind);
  const i = cmpIndex(k[field], index, field), [re, im] = cmpPoint("at", at);
  if (!opts || typeof opts !== "object") throw new Error(`opts must be an object {pair}, got ${cmpShow(opts)}`);
  if (opts.pair !== undefined && typeof opts.pair !== "boolean") throw new Error(`opts.pair must be true or false, got ${cmpShow(opts.pair)}`);
  const list = k[field].map((r) => [r[0], r[1]]);
  let moved;
  if (list[i][1] > 0) moved = im > 0 ? [[re, im]] : [[re, 0], [re, 0]];
  else moved = opts.pair && im !== 0 ? [[re, Math.abs(im)]] : [[re, 0]];
  list.splice(i, 1, ...moved);
  return checkCompensator({ ...k, [field]: list });
}

// ------------------------------------------------------------------ the PID it may be

/**
 * {kp, ki, kd} when c is exactly kp + ki/s + kd s: one pole, at exactly 0, and at most two zeros
 * (real or a pair; the explorer's PID has two), or no pole and at most one zero (ki = 0). Else null.
 */
export function asPid(c) {
  const k = checkCompensator(c);
  const nz = cmpOrder(k.zeros);
  let withPole;
  if (k.poles.length === 0) withPole = false;
  else if (k.poles.length === 1 && k.poles[0][0] === 0 && k.poles[0][1] === 0) withPole = true;
  else return null;
  if (nz > (withPole ? 2 : 1)) return null;
  const m = cmpMonic(k.zeros).map((v) => k.gain * v);
  const p = [0, 0, 0];
  for (let i = 0; i < m.length; i++) p[3 - m.length + i] = m[i];
  return withPole ? { kp: cmpZero(p[1]), ki: cmpZero(p[2]), kd: cmpZero(p[0]) }
    : { kp: cmpZero(p[2]), ki: 0, kd: cmpZero(p[1]) };
}
