// coursekit design studio, the loop: one state of the studio (any compensator around a plant
// dict of coursekit.views.explorer_web.plant_data), everything its four views need, pure (no DOM):
//
// - studioCompute(plant, state): the root locus over the compensator's gain, the closed-loop
//   poles (and the ones a cancellation hides), the Bode data and the margins, the Nyquist count,
//   the continuous step response and the sampled one (zero-order hold; the compensator sampled
//   by the thesis's PID difference equation when it is a PID, else by Tustin's rule), and
//   the requirements checked in every view; coursekit.views.explorer_web.studio.reference is the
//   same computation in Python;
// - sampledCompensatorLoop(plantNum, plantDen, cz, T, tFinal): the zero-order-hold loop with a
//   compensator given in z (coursekit.views.explorer_web.studio.sampled_compensator_loop);
// - checkRequirements(req): a requirements object checked, naming the field.
//
// It holds no published number: the plant, the compensator and the requirements come in as
// arguments (their starting values from coursekit.views.explorer_web.studio.studio_state).

import { finite, coefficients, trimLead, polymul, polyAddScaled, polyval, roots, characteristicRoots, cabs, isFiniteC, cancelCommonRoots, zoh, canonical, stepResponse, overshootPct, settlingTime, steadyStateError, charpoly, fmt, fmtC } from "./numerics.js";
import { sortedLocus, gainForPoint, sampledLoop, designPole, overshootText, FINAL_NEAR_ZERO } from "./loop.js";
import { checkCompensator, compensatorTf, compensatorRoots, compensatorProblems, asPid, tustinCompensator } from "./compensator.js";
import { frequencyGrid, freqResp, loopMargins, nyquistCount } from "./frequency.js";

const STUDIO_GAINS = 160;     // points of the locus's gain grid up to order 4 (the explorer's 240 for its PID)
const STUDIO_GAINS_MIN = 80;  // ... scaled down as 1/order beyond it, to this at the least (order 8 and up): a
                              // root solve costs about the order squared, and the refinement puts the points
                              // where the roots move
const STUDIO_EXACT_MATCH = 4; // branches matched by every permutation; more, nearest-first (loop.js's matchRow)
const STUDIO_SAMPLES = 401;   // points of the continuous step response (loop.js's N_SAMPLES)
const STUDIO_BODE_POINTS = 300;
const BAND = 0.02;            // the settling band, 2 % of the reference

/** The requirements, checked: {overshoot_pct, settling_time, pm_min_deg, wc_min, wc_max}; a bound may be null (not asked). */
export function checkRequirements(req) {
  if (!req || typeof req !== "object") throw new Error("requirements must be an object");
  const os = finite("overshoot_pct", req.overshoot_pct), ts = finite("settling_time", req.settling_time);
  if (!(os > 0 && os < 100)) throw new Error(`overshoot_pct must be strictly between 0 and 100 (percent), got ${os}`);
  if (!(ts > 0)) throw new Error(`settling_time must be positive, got ${ts}`);
  const opt = (name) => (req[name] === null || req[name] === undefined ? null : finite(name, req[name]));
  const pm = opt("pm_min_deg"), lo = opt("wc_min"), hi = opt("wc_max");
  if (pm !== null && !(pm >= 0 && pm < 180)) throw new Error(`pm_min_deg must lie in [0, 180) degrees, got ${pm}`);
  if (lo !== null && !(lo > 0)) throw new Error(`wc_min must be positive (rad/s), got ${lo}`);
  if (hi !== null && !(hi > 0)) throw new Error(`wc_max must be positive (rad/s), got ${hi}`);
  if (lo !== null && hi !== null && !(lo < hi)) throw new Error(`wc_min must be below wc_max, got ${lo} and ${hi} rad/s`);
  return { overshoot_pct: os, settling_time: ts, pm_min_deg: pm, wc_min: lo, wc_max: hi };
}

// ------------------------------------------------------------------ the sampled loop, any compensator

/**
 * The unit reference step through the zero-order-hold loop: the plant (strictly proper num/den in s)
 * sampled with a zero-order hold, the compensator given in z (cz = {num, den}, proper), e = r - y at
 * each sample. Returns {t, y, poles, hidden, radius, stable}: the closed loop's poles from the loop's
 * polynomials in z (den_C den_G + num_C num_G), those a common root of the loop's numerator and
 * denominator hides (reported, not counted in the radius, as the PID's sampled loop does).
 */
export function sampledCompensatorLoop(plantNum, plantDen, cz, T, tFinal) {
  const { A, B, C, n } = canonical(plantNum, plantDen);
  const [Ad, Bd] = zoh(A, B, n, T);
  const cnum = trimLead(cz.num), cden = trimLead(cz.den);
  if (!cden.length || cden[0] === 0) throw new Error("the sampled compensator's denominator is zero");
  if (cnum.length > cden.length) throw new Error("the sampled compensator is improper (more zeros than poles in z)");
  const ctrl = canonical(cnum, cden);
  const m = ctrl.n;
  const K = Math.floor(tFinal / T + 1e-9) + 1;
  const t = new Array(K), y = new Array(K);
  let xp = new Float64Array(n), xc = new Float64Array(m);
  for (let k = 0; k < K; k++) {
    t[k] = k * T;
    let yk = 0;
    for (let j = 0; j < n; j++) yk += C[j] * xp[j];
    y[k] = Number.isNaN(yk) ? NaN : Math.min(Math.max(yk, -1e6), 1e6);
    const e = 1 - yk;
    let u = ctrl.D * e;
    for (let j = 0; j < m; j++) u += ctrl.C[j] * xc[j];
    const xpn = new Float64Array(n), xcn = new Float64Array(m);
    for (let i = 0; i < n; i++) { let s = Bd[i] * u; for (let j = 0; j < n; j++) s += Ad[i * n + j] * xp[j]; xpn[i] = s; }
    for (let i = 0; i < m; i++) { let s = ctrl.B[i] * e; for (let j = 0; j < m; j++) s += ctrl.A[i * m + j] * xc[j]; xcn[i] = s; }
    xp = xpn; xc = xcn;
  }
  // G(z) = C (zI - Ad)^-1 Bd: den det(zI - Ad), num det(zI - Ad + Bd C) - den (no feedthrough)
  const gden = charpoly(Ad, n);
  const closed = new Float64Array(n * n);
  for (let i = 0; i < n; i++) for (let j = 0; j < n; j++) closed[i * n + j] = Ad[i * n + j] - Bd[i] * C[j];
  const gnum = trimLead(charpoly(closed, n).map((v, i) => v - gden[i]));
  const lnum = polymul(cnum, gnum), lden = polymul(cden, gden);
  const [numR, denR, hidden] = cancelCommonRoots(lnum, lden);
  const poles = characteristicRoots(polyAddScaled(denR, 1, numR));
  let radius = 0;
  for (const z of poles) radius = Math.max(radius, cabs(z));
  return { sample_time: T, t, y, poles, hidden, radius, stable: radius < 1 };
}

// ------------------------------------------------------------------ the requirement checks

function studioCheck(name, holds, text) { return { name, holds, text }; }

function requirementChecks(res, req) {
  const out = [];
  const na = (v) => !Number.isFinite(v);
  out.push(studioCheck("stable", res.stable, res.stable ? "closed loop stable" : res.io_stable ? "a hidden closed-loop pole is not stable" : "closed loop unstable"));
  out.push(studioCheck("region", res.poles_in_region,
    `closed-loop poles in the region (damping ≥ ${fmt(res.zeta_min, 3)}, real part ≤ ${fmt(res.sigma_max, 3)})`));
  // the overshoot against the reference means nothing when the response returns to 0 (loop.js's overshootText)
  const returnsToZero = Number.isFinite(res.final_value) && Math.abs(res.final_value) < FINAL_NEAR_ZERO;
  out.push(studioCheck("overshoot", na(res.overshoot_pct) || returnsToZero ? null : res.overshoot_pct <= req.overshoot_pct,
    `${returnsToZero ? overshootText(res) : na(res.overshoot_pct) ? "overshoot n/a" : "overshoot " + fmt(res.overshoot_pct, 3) + " %"}; asked ≤ ${fmt(req.overshoot_pct, 3)} %`));
  out.push(studioCheck("settling", Number.isNaN(res.settling_time) ? null : res.settling_time <= req.settling_time,
    `settling time ${Number.isFinite(res.settling_time) ? fmt(res.settling_time, 3) + " s" : Number.isNaN(res.settling_time) ? "n/a" : "not reached"} ≤ ${fmt(req.settling_time, 3)} s`));
  const s = res.sampled;
  if (s) {
    out.push(studioCheck("sampled stable", s.stable, `sampled loop (T = ${fmt(1e3 * s.sample_time, 4)} ms) ${s.stable ? "stable" : "unstable"}, largest |z| = ${fmt(s.radius, 4)}`));
    out.push(studioCheck("sampled overshoot", na(s.overshoot_pct) ? null : s.overshoot_pct <= req.overshoot_pct,
      `sampled overshoot ${na(s.overshoot_pct) ? "n/a" : fmt(s.overshoot_pct, 3) + " %"} ≤ ${fmt(req.overshoot_pct, 3)} %`));
  }
  const m = res.margins;
  if (req.pm_min_deg !== null) {
    out.push(studioCheck("phase margin", m && Number.isFinite(m.pm_deg) ? m.pm_deg >= req.pm_min_deg : null,
      `phase margin ${m && Number.isFinite(m.pm_deg) ? fmt(m.pm_deg, 3) + "°" : "n/a (no gain crossover)"} ≥ ${fmt(req.pm_min_deg, 3)}°`));
  }
  if (req.wc_min !== null || req.wc_max !== null) {
    const wc = m ? m.wgc : NaN;
    const ok = Number.isFinite(wc) ? (req.wc_min === null || wc >= req.wc_min) && (req.wc_max === null || wc <= req.wc_max) : null;
    const bounds = [req.wc_min !== null ? `≥ ${fmt(req.wc_min, 3)}` : "", req.wc_max !== null ? `≤ ${fmt(req.wc_max, 3)}` : ""].filter(Boolean).join(" and ");
    out.push(studioCheck("crossover", ok, `crossover ${Number.isFinite(wc) ? fmt(wc, 3) + " rad/s" : "n/a"} ${bounds} rad/s`));
  }
  return out;
}

// ------------------------------------------------------------------ one state of the studio

/**
 * One state of the studio. plant: a plant dict ({num, den, defaults: {t_final}, ...}, strictly proper);
 * state: {compensator: {gain, zeros, poles} (compensator.js), requirements: {overshoot_pct,
 * settling_time, pm_min_deg, wc_min, wc_max}, sample_time, t_final (optional, default the plant's)}.
 * Throws an Error naming the field on bad input (a non-finite number, T <= 0 or longer than the
 * response, an improper loop). Returns snake_case keys; complex numbers as [re, im].
 */
export function studioCompute(plant, state) {
  if (!plant || typeof plant !== "object") throw new Error("plant must be a plant dict");
  if (!state || typeof state !== "object") throw new Error("state must be an object");
  const num = coefficients("num", plant.num), den = coefficients("den", plant.den);
  if (!den.length) throw new Error("plant.den must not be zero");
  if (!num.length) throw new Error("plant.num must not be zero");
  if (num.length >= den.length) throw new Error("plant must be strictly proper (the sampled loop needs it)");
  const comp = checkCompensator(state.compensator);
  const req = checkRequirements(state.requirements);
  const T = finite("sample_time", state.sample_time);
  const tFinal = finite("t_final", state.t_final ?? (plant.defaults || {}).t_final);
  if (!(tFinal > 0)) throw new Error(`t_final must be positive, got ${tFinal}`);
  if (!(T > 0)) throw new Error(`sample_time must be positive, got ${T}`);
  if (T > tFinal) throw new Error(`sample_time must be at most the response's length t_final = ${tFinal} s, got ${T}`);

  const flags = compensatorProblems(comp, num, den).slice();
  const K = comp.gain;
  const unit = compensatorTf({ ...comp, gain: 1 });
  const loopNum = polymul(unit.num, num), loopDen = polymul(unit.den, den);   // L = K loopNum / loopDen
  if (trimLead(loopNum).length > trimLead(loopDen).length) {
    throw new Error("the compensator makes the loop improper (more zeros than poles in C(s) G(s)): add a pole, e.g. a derivative filter");
  }
  const gainSign = K < 0 ? -1 : 1;
  const [zetaMin, pole] = designPole(req.overshoot_pct, req.settling_time);
  const sigmaMax = pole[0];
  const olPoles = roots(loopDen), olZeros = loopNum.length > 1 ? roots(loopNum) : [];
  const croots = compensatorRoots(comp);

  // the locus over the compensator's gain
  let kRef = gainForPoint(olZeros, olPoles, loopNum[0] / loopDen[0], pole);
  if (!(Number.isFinite(kRef) && kRef > 0)) kRef = K !== 0 ? Math.abs(K) : 1;
  let scale = 1;
  for (const z of [...olPoles, ...olZeros, pole]) if (isFiniteC(z)) scale = Math.max(scale, cabs(z));
  const order = loopDen.length - 1;
  const nGains = Math.max(STUDIO_GAINS_MIN, Math.round(STUDIO_GAINS * 4 / Math.max(4, order)));
  const locus = sortedLocus(loopNum, loopDen, gainSign, kRef, nGains, scale, STUDIO_EXACT_MATCH, false);
  const branches = [];
  for (let j = 0; j < order; j++) branches.push(locus.rows.map((row) => row[j]));

  // the closed loop at K
  const clAll = characteristicRoots(polyAddScaled(loopDen, K, loopNum));
  const [numR, denR, hidden] = cancelCommonRoots(loopNum, loopDen);
  const clNum = numR.map((c) => K * c), clDen = polyAddScaled(denR, K, numR);
  const clTrim = trimLead(clDen);
  const improper = clDen[0] === 0 && K !== 0;
  if (improper) flags.push("the characteristic polynomial loses its leading coefficient at this gain (a closed-loop pole at infinity): T(s) is improper, no step response");
  const ioPoles = clTrim.length > 1 ? roots(clTrim) : [];
  const ioStable = !improper && ioPoles.every((p) => p[0] < 0);
  const stable = ioStable && hidden.every((p) => p[0] < 0);
  if (hidden.length) flags.push(`pole-zero cancellation in C(s) G(s) at s = ${hidden.map(fmtC).join(", ")}: a closed-loop pole there is hidden from the step response; the frequency views use the loop with that factor removed`);
  if (K === 0) flags.push("K = 0: no feedback, the output stays at 0");
  if (!ioStable && !improper) flags.push("the closed loop is unstable: no overshoot, settling time or final value");
  const inRegion = (p) => isFiniteC(p) && p[0] <= sigmaMax + 1e-12 && -p[0] / cabs(p) >= zetaMin - 1e-12;
  const polesInRegion = ioStable && ioPoles.length > 0 && ioPoles.every(inRegion);

  // the step response
  const t = [];
  for (let i = 0; i < STUDIO_SAMPLES; i++) t.push(tFinal * i / (STUDIO_SAMPLES - 1));
  let y, finalValue = NaN, osM = NaN, tsM = Infinity, essM = NaN;
  if (improper) y = t.map(() => NaN);
  else {
    y = stepResponse(clNum, clDen, t);
    if (ioStable) finalValue = polyval(clNum, 0) / polyval(clDen, 0);
    if (!y.every(Number.isFinite)) flags.push("the step response overflows within t_final");
    else if (ioStable) { osM = overshootPct(y, 1); tsM = settlingTime(t, y, 1, BAND); essM = steadyStateError(y, 1); }
  }

  // the frequency views, on L = K numR / denR (a cancelled factor removed)
  const lNum = numR.map((c) => K * c);
  let bode = null, margins = null, nyquist = null;
  if (K !== 0) {
    const w = frequencyGrid(lNum, denR, STUDIO_BODE_POINTS);
    margins = loopMargins(lNum, denR);
    const extra = [margins.wgc, margins.wpc_upper, margins.wpc_lower].filter((v) => Number.isFinite(v) && v > 0);
    const grid = [...w, ...extra].sort((a, b) => a - b);
    bode = freqResp(lNum, denR, grid);
    nyquist = nyquistCount(lNum, denR);
  } else flags.push("K = 0: no loop to draw on Bode or Nyquist");

  // the sampled loop
  let sampled = null;
  const pid = asPid(comp);
  if (pid) {
    const s = sampledLoop(num, den, [pid.kp, pid.ki, pid.kd], T, tFinal);
    sampled = { ...s, method: "pid" };
  } else {
    try {
      const cz = tustinCompensator(comp, T);
      sampled = { ...sampledCompensatorLoop(num, den, cz, T, tFinal), method: "tustin" };
    } catch (err) {
      flags.push(`no sampled loop: ${err.message}`);
    }
  }
  if (sampled) {
    sampled.overshoot_pct = NaN; sampled.settling_time = NaN;
    if (sampled.stable && sampled.y.every(Number.isFinite)) {
      sampled.overshoot_pct = overshootPct(sampled.y, 1);
      sampled.settling_time = settlingTime(sampled.t, sampled.y, 1, BAND);
    }
    if (!sampled.stable) flags.push(`the sampled loop (zero-order hold, T = ${fmt(1e3 * T)} ms) is unstable: largest |z| = ${fmt(sampled.radius)}`);
  }

  const res = {
    compensator: comp, controller: compensatorTf(comp), gain: K, gain_sign: gainSign,
    compensator_zeros: croots.zeros, compensator_poles: croots.poles,
    closed_loop_poles: clAll, hidden_poles: hidden, open_loop_poles: olPoles, open_loop_zeros: olZeros,
    locus: { gains: locus.grid.map((g) => gainSign * g), branches },
    design_pole: pole, zeta_min: zetaMin, sigma_max: sigmaMax,
    stable, io_stable: ioStable, poles_in_region: polesInRegion, final_value: finalValue,
    overshoot_pct: osM, settling_time: tsM, steady_state_error: essM, t, y,
    bode, margins, nyquist, sampled, requirements: req, flags,
  };
  res.checks = requirementChecks(res, req);
  return res;
}
