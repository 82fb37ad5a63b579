// coursekit explorer, the loop: one position of the explorer, the PID
// C(s) = K (s + z_PD)(s + z_PI)/s around a plant dict (coursekit.views.explorer_web.plant_data),
// computed as coursekit.design.explorer.update and the sampled loop of coursekit.sim do:
//
// - sortedLocus: the root locus on an adaptive gain grid, sorted into branches
//   (coursekit.design.explorer_locus.sorted_locus);
// - wrapAngle, angleDeficiency, gainForPoint: the angle and magnitude conditions
//   (coursekit.design.rootlocus);
// - sampledLoop: the zero-order-hold loop with cintra2021 Section 5.4's discrete PID and its
//   largest |z| (coursekit.sim.loops.sampled_data_loop, coursekit.sim.poles.loop_poles);
// - designPole: the design pole of an overshoot and a settling time (coursekit.design.specs);
// - compute(plant, params): everything one move of the explorer needs (pure, no DOM);
// - overshootText(res): the overshoot as the status line says it.
//
// It holds no published number: the plant and the design come in as arguments.

import { finite, coefficients, trimLead, polymul, padTo, polyAddScaled, polyval, roots, hypot, characteristicRoots, cabs, isFiniteC, cancelCommonRoots, zoh, canonical, stepResponse, overshootPct, settlingTime, steadyStateError, charpoly, fmt, fmtC } from "./numerics.js";

const N_GAINS = 240;            // coursekit.design.explorer_locus.N_GAINS
const GAIN_DECADES = [-3, 3];   // coursekit.design.explorer_locus.GAIN_DECADES
const N_SAMPLES = 401;          // coursekit.design.explorer.N_SAMPLES
const COINCIDENCE_RTOL = 1e-9;  // coursekit.design.rootlocus.COINCIDENCE_RTOL
const SAMPLED_CANCEL_TOL = 1e-8; // coursekit.sim.poles.loop_poles cancel_tol

// ------------------------------------------------------------------ the locus and its branches

const PERMS = new Map();
function permutations(n) {
  if (PERMS.has(n)) return PERMS.get(n);
  const out = [];
  const rec = (prefix, rest) => {
    if (!rest.length) { out.push(prefix); return; }
    rest.forEach((v, i) => rec([...prefix, v], [...rest.slice(0, i), ...rest.slice(i + 1)]));
  };
  rec([], [...Array(n).keys()]);
  PERMS.set(n, out);
  return out;
}

function matchRow(prev, next, big, costOnly = false, exactUpTo = 6) {
  // the permutation of `next` continuing `prev` at least total distance (every permutation up to
  // exactUpTo roots, nearest-first beyond); [row, cost]
  const n = prev.length;
  const d = new Float64Array(n * n); // d[i * n + j] = |next_i - prev_j|, infinity taken as `big`
  for (let i = 0; i < n; i++) {
    const a = next[i], ar = isFiniteC(a) ? a[0] : big, ai = isFiniteC(a) ? a[1] : 0;
    for (let j = 0; j < n; j++) {
      const b = prev[j], br = isFiniteC(b) ? b[0] : big, bi = isFiniteC(b) ? b[1] : 0;
      d[i * n + j] = hypot(ar - br, ai - bi);
    }
  }
  if (n <= exactUpTo) {
    let best = null, bestCost = Infinity;
    for (const perm of permutations(n)) {
      let c = 0;
      for (let j = 0; j < n && c < bestCost; j++) c += d[perm[j] * n + j];
      if (c < bestCost || best === null) { bestCost = c; best = perm; }
    }
    return [costOnly ? null : best.map((i) => next[i]), bestCost];
  }
  const free = [...Array(n).keys()], row = new Array(n);
  let cost = 0;
  for (let i = 0; i < n; i++) {
    let jb = 0, db = Infinity;
    for (let idx = 0; idx < free.length; idx++) { const dij = d[i * n + free[idx]]; if (dij < db) { db = dij; jb = idx; } }
    const j = free.splice(jb, 1)[0];
    row[j] = next[i]; cost += db;
  }
  return [row, cost];
}

export function sortedLocus(loopNum, loopDen, gainSign, kRef, nGains, scale, exactUpTo = 6, polished = true) {
  // coursekit.design.explorer_locus.sorted_locus: [0, log-spaced gains around kRef], refined
  // (up to four rounds) where the roots move furthest, then sorted into branches. exactUpTo: the
  // largest number of branches matched row to row by trying every permutation (the Python's 6;
  // the design studio, whose loops reach order 10, passes less and matches the rest nearest-first);
  // polished: Newton-polish each root (the explorer's; the studio draws its locus from the QR's roots).
  const nBase = Math.max(2, Math.floor(nGains / 2));
  const [d0, d1] = GAIN_DECADES;
  let grid = [0];
  for (let i = 0; i < nBase - 1; i++) grid.push(kRef * Math.pow(10, nBase > 2 ? d0 + (d1 - d0) * i / (nBase - 2) : d0));
  const rootsAt = (k) => characteristicRoots(polyAddScaled(loopDen, gainSign * k, loopNum), polished);
  let rows = grid.map(rootsAt);
  const big = 1e6 * scale;
  const jumps = new Map(); // row -> [next row, cost]: intervals already measured keep their cost
  const jump = (a, b) => {
    const c = jumps.get(a);
    if (c && c[0] === b) return c[1];
    const cost = matchRow(a, b, big, true, exactUpTo)[1];
    jumps.set(a, [b, cost]);
    return cost;
  };
  for (let round = 0; round < 4; round++) {
    const budget = nGains - grid.length;
    if (budget <= 0) break;
    const near = rows.map((row) => Math.min(...row.map((z) => (isFiniteC(z) ? cabs(z) : big))));
    const cand = [];
    for (let i = 0; i + 1 < rows.length; i++) {
      const dj = jump(rows[i], rows[i + 1]);
      if (dj > 0.02 * scale && Math.min(near[i], near[i + 1]) < 20 * scale) cand.push([dj, i]);
    }
    if (!cand.length) break;
    cand.sort((u, v) => v[0] - u[0]);
    const mids = [];
    for (const [, i] of cand.slice(0, budget)) {
      const lo = grid[i], hi = grid[i + 1];
      const mid = lo > 0 ? Math.sqrt(lo * hi) : 0.5 * hi;
      if (mid > lo && mid < hi) mids.push(mid);
    }
    if (!mids.length) break;
    const merged = grid.map((g, i) => [g, rows[i]]).concat(mids.map((g) => [g, rootsAt(g)]));
    merged.sort((u, v) => u[0] - v[0]);
    grid = merged.map((m) => m[0]);
    rows = merged.map((m) => m[1]);
  }
  const sorted = [rows[0]];
  for (let i = 1; i < rows.length; i++) sorted.push(matchRow(sorted[i - 1], rows[i], 1e300, false, exactUpTo)[0]);
  return { grid, rows: sorted };
}

// ------------------------------------------------------------------ angle and magnitude conditions

export function wrapAngle(a) {
  if (Number.isNaN(a)) return a;
  const w = ((((a + 180) % 360) + 360) % 360) - 180;
  return w === -180 ? 180 : w;
}

export function angleDeficiency(zeros, poles, point, rulesSign) {
  // coursekit.design.rootlocus.angle_deficiency; throws on a point on a pole or zero
  const scale = COINCIDENCE_RTOL * Math.max(1, cabs(point));
  let net = 0;
  for (const [list, sign, kind] of [[zeros, 1, "zero"], [poles, -1, "pole"]]) {
    for (const r of list) {
      const dr = point[0] - r[0], di = point[1] - r[1];
      if (Math.hypot(dr, di) <= scale) throw new Error(`the design pole is on a ${kind} of the loop`);
      net += sign * wrapAngle(Math.atan2(di, dr) * 180 / Math.PI);
    }
  }
  return wrapAngle((rulesSign === 1 ? 180 : 0) - net);
}

export function gainForPoint(zeros, poles, k0, point) {
  const scale = COINCIDENCE_RTOL * Math.max(1, cabs(point));
  const dist = (list) => list.map((r) => Math.hypot(point[0] - r[0], point[1] - r[1]));
  const dp = dist(poles), dz = dist(zeros);
  const onPole = dp.some((d) => d <= scale), onZero = dz.some((d) => d <= scale);
  if (onPole && onZero) return NaN;
  if (onPole) return 0;
  if (onZero) return Infinity;
  return dp.reduce((a, b) => a * b, 1) / (Math.abs(k0) * dz.reduce((a, b) => a * b, 1));
}

// ------------------------------------------------------------------ the sampled-data loop (coursekit.sim)

export function sampledLoop(plantNum, plantDen, pid, T, tFinal) {
  // coursekit.sim.loops.sampled_data_loop (no limits, no noise) and coursekit.sim.poles.loop_poles
  const { A, B, C, n } = canonical(plantNum, plantDen);
  const [Ad, Bd] = zoh(A, B, n, T);
  const [kp, ki, kd] = pid;
  const a = kp + ki * T / 2 + kd / T, b = -kp + ki * T / 2 - 2 * kd / T, c = kd / T;
  const K = Math.floor(tFinal / T + 1e-9) + 1;
  const t = new Array(K), y = new Array(K);
  let x = new Float64Array(n), u1 = 0, e1 = 0, e2 = 0;
  for (let k = 0; k < K; k++) {
    t[k] = k * T;
    let yk = 0;
    for (let j = 0; j < n; j++) yk += C[j] * x[j];
    y[k] = Number.isNaN(yk) ? NaN : Math.min(Math.max(yk, -1e6), 1e6);
    const e = 1 - yk;
    const u = u1 + a * e + b * e1 + c * e2;
    const xn = new Float64Array(n);
    for (let i = 0; i < n; i++) { let s = Bd[i] * u; for (let j = 0; j < n; j++) s += Ad[i * n + j] * x[j]; xn[i] = s; }
    x = xn; u1 = u; e2 = e1; e1 = e;
  }
  // the loop's poles: (z^2 - z) den_p + (a z^2 + b z + c) num_p, with cancellations
  const den = charpoly(Ad, n);
  const closed = new Float64Array(n * n);
  for (let i = 0; i < n; i++) for (let j = 0; j < n; j++) closed[i * n + j] = Ad[i * n + j] - Bd[i] * C[j];
  const numFull = charpoly(closed, n).map((v, i) => v - den[i]);
  numFull[0] = 0;
  let scale = Math.max(...numFull.map(Math.abs));
  if (scale === 0) scale = 1;
  const at0 = Math.abs(numFull[numFull.length - 1]) <= SAMPLED_CANCEL_TOL * scale;
  const at1 = Math.abs(numFull.reduce((s, v) => s + v, 0)) <= SAMPLED_CANCEL_TOL * scale;
  let nump = numFull, ctrlDen = [1];
  for (const [root, cancelled] of [[0, at0], [1, at1]]) {
    if (cancelled) {
      const q = new Array(nump.length - 1);
      let acc = 0;
      for (let k = 0; k < nump.length - 1; k++) { acc = nump[k] + root * acc; q[k] = acc; }
      nump = q;
    } else ctrlDen = polymul(ctrlDen, [1, -root]);
  }
  const base = polymul(ctrlDen, den);
  const deg = Math.max(base.length, nump.length + 2) - 1;
  let ch = padTo(base, deg + 1);
  for (const [coef, power] of [[a, 2], [b, 1], [c, 0]]) {
    ch = polyAddScaled(ch, coef, nump.concat(new Array(power).fill(0)));
  }
  const zs = characteristicRoots(ch);
  const fixed = zs.map(() => false);
  if (!at1) {
    const ctrlScale = Math.max(Math.abs(a), Math.abs(b), Math.abs(c), 1e-300);
    if (Math.abs(a + b + c) <= SAMPLED_CANCEL_TOL * ctrlScale) {
      let j = 0;
      zs.forEach((z, i) => { if (Math.hypot(z[0] - 1, z[1]) < Math.hypot(zs[j][0] - 1, zs[j][1])) j = i; });
      fixed[j] = true;
    }
  }
  let radius = 0;
  zs.forEach((z, i) => { if (!fixed[i]) radius = Math.max(radius, cabs(z)); });
  return { sample_time: T, t, y, radius, stable: radius < 1 };
}

// ------------------------------------------------------------------ compute: one position

export function designPole(overshoot, ts) {
  const x = Math.log(overshoot / 100);
  const zeta = -x / Math.sqrt(Math.PI * Math.PI + x * x);
  const wn = 4 / (zeta * ts);
  return [zeta, [-zeta * wn, wn * Math.sqrt(1 - zeta * zeta)]];
}

/**
 * One position of the explorer, computed as coursekit.design.explorer.update does, plus the
 * zero-order-hold sampled loop of coursekit.sim (cintra2021 Section 5.4's discrete PID).
 * plant: a plant dict of coursekit.views.explorer_web.plant_data ({num, den, defaults, ...}).
 * params: {pd_zero, pi_zero, gain, overshoot_pct, settling_time, sample_time} (and optionally
 * t_final, default plant.defaults.t_final). Pure (no DOM). Throws an Error naming the
 * parameter on bad input; a gain of 0 is a valid position (see its flag).
 * Returns snake_case keys (complex numbers as [re, im]; a missing number is NaN, a time never
 * reached Infinity, which JSON.stringify writes as null).
 */
export function compute(plant, params) {
  if (!plant || typeof plant !== "object") throw new Error("plant must be a plant dict");
  if (!params || typeof params !== "object") throw new Error("params must be an object");
  const num = coefficients("num", plant.num), den = coefficients("den", plant.den);
  if (!den.length) throw new Error("plant.den must not be zero");
  if (!num.length) throw new Error("plant.num must not be zero");
  if (num.length >= den.length) throw new Error("plant must be strictly proper (the sampled loop needs it)");
  const pdZero = finite("pd_zero", params.pd_zero), piZero = finite("pi_zero", params.pi_zero);
  const gain = finite("gain", params.gain);
  const os = finite("overshoot_pct", params.overshoot_pct), ts = finite("settling_time", params.settling_time);
  const T = finite("sample_time", params.sample_time);
  const tFinal = finite("t_final", (params.t_final ?? (plant.defaults || {}).t_final));
  if (!(os > 0 && os < 100)) throw new Error(`overshoot_pct must be strictly between 0 and 100 (percent), got ${os}`);
  if (!(ts > 0)) throw new Error(`settling_time must be positive, got ${ts}`);
  if (!(tFinal > 0)) throw new Error(`t_final must be positive, got ${tFinal}`);
  if (!(T > 0)) throw new Error(`sample_time must be positive, got ${T}`);
  if (T > tFinal) throw new Error(`sample_time must be at most the response's length t_final = ${tFinal} s, got ${T}`);

  const flags = [];
  const gainSign = gain < 0 ? -1 : 1;
  const [zetaMin, pole] = designPole(os, ts);
  const sigmaMax = pole[0];
  const loopNum = polymul(polymul([1, pdZero], [1, piZero]), num);
  const loopDen = polymul([1, 0], den);
  const rulesSign = gainSign * (loopNum[0] * loopDen[0] > 0 ? 1 : -1);
  const olPoles = roots(loopDen), olZeros = loopNum.length > 1 ? roots(loopNum) : [];
  const pid = [gain * (pdZero + piZero), gain * pdZero * piZero, gain];

  // the locus
  let kRef = gainForPoint(olZeros, olPoles, loopNum[0] / loopDen[0], pole);
  if (!(Number.isFinite(kRef) && kRef > 0)) kRef = gain !== 0 ? Math.abs(gain) : 1;
  let scale = 1;
  for (const z of [...olPoles, ...olZeros, pole]) if (isFiniteC(z)) scale = Math.max(scale, cabs(z));
  const locus = sortedLocus(loopNum, loopDen, gainSign, kRef, N_GAINS, scale);
  const order = loopDen.length - 1;
  const branches = [];
  for (let j = 0; j < order; j++) branches.push(locus.rows.map((row) => row[j]));

  // angle condition
  let deficiency = NaN;
  try {
    deficiency = angleDeficiency(olZeros, olPoles, pole, rulesSign);
  } catch (err) {
    flags.push(`angle deficiency undefined at the design pole: ${err.message}`);
  }

  // the closed loop at the gain
  const clAll = characteristicRoots(polyAddScaled(loopDen, gain, loopNum));
  const [numR, denR, hidden] = cancelCommonRoots(loopNum, loopDen);
  const clNum = numR.map((c) => gain * c);
  const clDen = polyAddScaled(denR, gain, numR);
  const clTrim = trimLead(clDen);
  const ioPoles = clTrim.length > 1 ? roots(clTrim) : [];
  const improper = clDen[0] === 0 && gain !== 0;
  if (improper) flags.push("the characteristic polynomial loses its leading coefficient at this gain (a closed-loop pole at infinity): T(s) is improper, no step response");
  const ioStable = !improper && ioPoles.every((p) => p[0] < 0);
  const stable = ioStable && hidden.every((p) => p[0] < 0);
  if (hidden.length) flags.push(`pole-zero cancellation at s = ${hidden.map(fmtC).join(", ")}: a closed-loop pole there is hidden from the step response`);
  const hiddenUnstable = hidden.filter((p) => p[0] >= 0);
  if (hiddenUnstable.length && ioStable) {
    flags.push("the step response looks stable but the loop is not: the cancelled pole " +
      (hiddenUnstable.every((p) => p[0] === 0) ? "is marginal (on the imaginary axis)" : "is unstable"));
  }
  if (gain === 0) flags.push("K = 0: no feedback, the output stays at 0");
  if (!ioStable && !improper) flags.push("the closed loop is unstable: no overshoot, settling time or final value");
  const inRegion = (p) => isFiniteC(p) && p[0] <= sigmaMax + 1e-12 && -p[0] / cabs(p) >= zetaMin - 1e-12;
  const polesInRegion = ioStable && ioPoles.length > 0 && ioPoles.every(inRegion);

  // the step response and its metrics
  const t = [];
  for (let i = 0; i < N_SAMPLES; i++) t.push(tFinal * i / (N_SAMPLES - 1));
  let y, finalValue = NaN, osM = NaN, tsM = Infinity, essM = NaN;
  if (improper) {
    y = t.map(() => NaN);
  } else {
    y = stepResponse(clNum, clDen, t);
    if (ioStable) finalValue = polyval(clNum, 0) / polyval(clDen, 0);
    if (y.every(Number.isFinite)) {
      if (ioStable) {
        osM = overshootPct(y, 1); tsM = settlingTime(t, y, 1); essM = steadyStateError(y, 1);
        if (!(finalValue !== 0 && Number.isFinite(finalValue))) flags.push("the final value is 0: overshoot and settling time relative to it are undefined");
      }
    } else {
      flags.push("the step response overflows within t_final");
    }
  }

  // the sampled loop
  const sampled = sampledLoop(num, den, pid, T, tFinal);
  if (!sampled.stable) flags.push(`the sampled loop (zero-order hold, T = ${fmt(1e3 * T)} ms) is unstable: largest |z| = ${fmt(sampled.radius)}`);

  return {
    pd_zero: pdZero, pi_zero: piZero, gain, gain_sign: gainSign, rules_sign: rulesSign, pid_gains: pid,
    closed_loop_poles: clAll, hidden_poles: hidden, open_loop_poles: olPoles, open_loop_zeros: olZeros,
    locus: { gains: locus.grid.map((g) => gainSign * g), branches },
    design_pole: pole, zeta_min: zetaMin, sigma_max: sigmaMax, angle_deficiency_deg: deficiency,
    stable, io_stable: ioStable, poles_in_region: polesInRegion, final_value: finalValue,
    overshoot_pct: osM, settling_time: tsM, steady_state_error: essM, t, y, sampled, flags,
  };
}

// ------------------------------------------------------------------ the overshoot, in words

export const FINAL_NEAR_ZERO = 0.05; // coursekit.design.explorer.FINAL_NEAR_ZERO: a final value below 5 % of the unit reference: "returns to 0"

/**
 * The overshoot as the status line says it, for a compute() result. The overshoot is measured
 * against the reference (1); when the response ends near 0 (|final value| < 5 % of the
 * reference) a percentage against the reference means nothing (the thesis's robot: the plant's
 * zero at s = 0 takes the output back to 0), so the text says so and gives the peak instead.
 */
export function overshootText(res) {
  if (!Number.isFinite(res.overshoot_pct)) return "overshoot n/a";
  const fv = res.final_value;
  if (Number.isFinite(fv) && Math.abs(fv) < FINAL_NEAR_ZERO) {
    let peak = 0;
    for (const v of res.y) if (Number.isFinite(v) && Math.abs(v) > Math.abs(peak)) peak = v;
    return `the response returns to 0 (final value ${fmt(fv, 2)}, under 5 % of the reference): overshoot is not defined; peak ${fmt(peak, 3)}`;
  }
  return `overshoot ${fmt(res.overshoot_pct, 3)} %`;
}
