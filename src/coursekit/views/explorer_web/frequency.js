// coursekit design studio, frequency: the loop's frequency response, its margins and the Nyquist
// count, in plain numbers and arrays (no DOM). The loop is L(s) = num/den, real coefficients,
// highest power first, proper (deg num <= deg den); it may have poles on the imaginary axis (s = 0
// included) and in the right half-plane. A factor s^k common to num and den is cancelled first
// (exactly: their trailing zeros), so a controller's integrator on a plant's zero at s = 0 leaves
// L(0) finite; coursekit.design.frequency (loop_margins, nyquist_count) is the Python reference.
//
// - frequencyGrid(num, den, n = 400): python-control's default range (freqplot's
//   _default_frequency_range with 2 decades): 10^rint(log10(min feature) - 2) to
//   10^rint(log10(max feature) + 2), the features the |poles| and |zeros| above 1e-8 (1 rad/s if
//   none), n log-spaced points;
// - freqResp(num, den, w): {w, re, im, mag, mag_db, phase_deg} at s = jw. The value is Horner's
//   (as control.frequency_response); the phase is its atan2 moved by whole turns onto a
//   continuous branch: arg K + sum arg(jw - z) - sum arg(jw - p), each factor continuous in w (in
//   (-90, 90) deg for a left-half-plane root, (90, 270) for a right-half-plane one, +-90 for a
//   root on the axis, which drops the phase by 180 deg as w passes a pole), arg K = 0 or -180 deg.
//   At an exact pole on the grid mag = mag_db = Infinity (re, im NaN), at an exact zero mag = 0;
//   the phase there is its limit from below;
// - loopMargins(num, den): exactly (polynomial roots in x = w^2, not a grid), what
//   control.stability_margins(L, returnall=True) returns, mapped as:
//   phase_crossovers = [{w: wpc[i], gain_margin: GM[i]}] (every w >= 0 with Im L(jw) = 0 and
//   Re L(jw) < 0, w = 0 included; gain_margin = 1/|L(jw)|), gain_crossovers = [{w: wgc[i],
//   phase_margin_deg: PM[i]}] (every w > 0 with |L(jw)| = 1, PM = (arg L mod 360) - 180, in
//   [-180, 180)), both sorted by w; gm_upper = the smallest gain_margin > 1 (Infinity if none,
//   wpc_upper NaN), gm_lower = the largest < 1 (0 if none, wpc_lower NaN: chapter 10's lower
//   gain margin, the factor below which an open-loop unstable loop goes unstable); pm_deg = the
//   phase margin of smallest |PM| (the first in w on a tie, NaN if none), wgc its w. Where
//   python-control lists a "crossing" at a root of num or den on the imaginary axis (L = 0 or
//   a pole: it reports 1/|L| of a rounding-level value there, ~1e16 or ~1e-16) or lists w = 0
//   twice, these are left out: such a point is not on the negative real axis;
// - nyquistCount(num, den, opts): the Nyquist contour (up the imaginary axis, half circles of
//   radius opts.radius to the right of the poles on the axis; by default 1e-3 times the smallest
//   non-zero |pole or zero|, at most a quarter of the distance from such a pole to any other
//   pole, zero or closed-loop pole; then the half circle at infinity, where L is constant) and
//   the winding of 1 + L along it (argument principle, the angle summed by principal steps,
//   each step refined where it turns by more than 30 deg or jumps). Returns {curve (L along the
//   whole contour, -j inf to +j inf, radially clipped at opts.clip for drawing), upper (index
//   of the first point with Im s >= 0), detour (per point: on a half circle), P, N (clockwise
//   encirclements of -1), Z = N + P, closed_loop_rhp (from the closed-loop poles, a check),
//   imaginary_poles, radius, through_minus_one (a closed-loop pole on the axis, or L(inf) = -1:
//   N and Z are then NaN, undefined), minus_one_at (its w), hidden_at_origin (the s^k cancelled)}.
// Bad input (not an array, a non-finite coefficient, an empty or zero num, an improper loop)
// throws an Error naming the parameter.

import { roots, polyvalC, trimLead, padTo, hypot } from "./numerics.js";

const FQ_FEATURE_ZERO = 1e-8;   // python-control drops features with |p| <= 1e-8 (np.isclose)
const FQ_AXIS_RTOL = 1e-9;      // a root with |Re| <= this * |root| is on the imaginary axis
const FQ_REAL_RTOL = 1e-9;      // a root x of a crossing polynomial with |Im x| <= this * |x| is real
const FQ_ROUNDING = 1e-10;      // |num(jw)| or |den(jw)| below this share of its terms' sizes is zero
const FQ_STEP_RAD = Math.PI / 6; // the largest angle step of 1 + L accepted without refinement
const FQ_DRAW_CHORD = 0.03;    // the drawn curve's chords: at most this share of |L| (see fqNeedsSplit)
const FQ_MAX_DEPTH = 48;
const FQ_MAX_NODES = 40000;

// ------------------------------------------------------------------ input

function fqPoly(name, arr) {
  if (!Array.isArray(arr) || arr.length === 0) throw new Error(`${name} must be a non-empty array of numbers`);
  arr.forEach((c, i) => {
    if (typeof c !== "number" || !Number.isFinite(c)) throw new Error(`${name}[${i}] must be a finite number, got ${c}`);
  });
  const p = trimLead(arr);
  if (!p.length) throw new Error(`${name} must not be all zeros`);
  return p;
}

function fqLoop(num, den) {
  // the checked loop with its common factor s^k cancelled: {num, den, k}
  let n = fqPoly("num", num), d = fqPoly("den", den);
  if (n.length > d.length) {
    throw new Error(`num has degree ${n.length - 1} above den's ${d.length - 1}: the loop must be proper (deg num <= deg den)`);
  }
  let k = 0;
  while (n.length > 1 && d.length > 1 && n[n.length - 1] === 0 && d[d.length - 1] === 0) {
    n = n.slice(0, -1); d = d.slice(0, -1); k++;
  }
  return { num: n, den: d, k };
}

function fqWithPoles(loop) {
  const snap = (z) => (Math.abs(z[0]) <= FQ_AXIS_RTOL * Math.hypot(z[0], z[1]) ? [0, z[1]] : z);
  loop.zeros = loop.num.length > 1 ? roots(loop.num).map(snap) : [];
  loop.poles = loop.den.length > 1 ? roots(loop.den).map(snap) : [];
  loop.gainSign = Math.sign(loop.num[0] / loop.den[0]);
  return loop;
}

function fqRint(x) { // numpy.rint: half to even
  const f = Math.floor(x);
  if (x - f === 0.5) return f % 2 === 0 ? f : f + 1;
  return Math.round(x);
}

// ------------------------------------------------------------------ the grid and the response

export function frequencyGrid(num, den, n = 400) {
  const loop = fqWithPoles(fqLoop(num, den));
  if (!Number.isInteger(n) || n < 2) throw new Error(`n must be an integer >= 2, got ${n}`);
  // python-control takes the features of L as given: the cancelled s^k are at 0 and dropped anyway
  let feats = [...loop.zeros, ...loop.poles].map((z) => Math.hypot(z[0], z[1])).filter((a) => a > FQ_FEATURE_ZERO);
  if (!feats.length) feats = [1];
  const lo = fqRint(Math.log10(Math.min(...feats)) - 2), hi = fqRint(Math.log10(Math.max(...feats)) + 2);
  const out = new Array(n);
  const step = (hi - lo) / (n - 1);
  for (let i = 0; i < n; i++) out[i] = Math.pow(10, i === n - 1 ? hi : lo + i * step);
  return out;
}

function fqFactorArg(z, w) {
  // arg(jw - z) in radians, continuous in w (see the header)
  const a = -z[0], b = w - z[1];
  if (z[0] < 0) return Math.atan2(b, a);
  if (z[0] > 0) return Math.PI - Math.atan2(b, -a);
  if (b === 0) return w === 0 ? Math.PI / 2 : -Math.PI / 2;   // on the root: the limit from above at w = 0, else from below
  return b > 0 ? Math.PI / 2 : -Math.PI / 2;
}

function fqBranch(loop, w) { // the continuous-branch phase (rad) of L(jw)
  let ph = loop.gainSign < 0 ? -Math.PI : 0;
  for (const z of loop.zeros) ph += fqFactorArg(z, w);
  for (const p of loop.poles) ph -= fqFactorArg(p, w);
  return ph;
}

function fqTermScale(p, w) { let s = 0; for (const c of p) s = s * w + Math.abs(c); return s; }

export function freqResp(num, den, w) {
  const loop = fqWithPoles(fqLoop(num, den));
  if (!Array.isArray(w) && !(w instanceof Float64Array)) throw new Error("w must be an array of frequencies (rad/s)");
  const n = w.length;
  const out = { w: Array.from(w), re: new Array(n), im: new Array(n), mag: new Array(n), mag_db: new Array(n), phase_deg: new Array(n) };
  for (let i = 0; i < n; i++) {
    const wi = w[i];
    if (typeof wi !== "number" || !Number.isFinite(wi) || wi < 0) throw new Error(`w[${i}] must be a finite frequency >= 0, got ${wi}`);
    const [nr, ni] = polyvalC(loop.num, 0, wi), [dr, di] = polyvalC(loop.den, 0, wi);
    const d2 = dr * dr + di * di, n2 = nr * nr + ni * ni;
    const branch = fqBranch(loop, wi);
    let mag, ph;
    if (d2 === 0 || n2 === 0) {
      mag = d2 === 0 ? (n2 === 0 ? fqRootMag(loop, wi) : Infinity) : 0;
      ph = branch;
      out.re[i] = Number.isFinite(mag) ? mag * Math.cos(ph) : NaN;
      out.im[i] = Number.isFinite(mag) ? mag * Math.sin(ph) : NaN;
    } else {
      const re = (nr * dr + ni * di) / d2, im = (ni * dr - nr * di) / d2;
      out.re[i] = re; out.im[i] = im;
      mag = hypot(re, im);
      const at = Math.atan2(im, re);
      ph = at + 2 * Math.PI * Math.round((branch - at) / (2 * Math.PI));
    }
    out.mag[i] = mag;
    out.mag_db[i] = 20 * Math.log10(mag);
    out.phase_deg[i] = ph * 180 / Math.PI;
  }
  return out;
}

function fqRootMag(loop, w) {
  // |L(jw)| from the roots when num and den both vanish at jw: the nearest zero and pole dropped
  const dist = (z) => Math.hypot(z[0], w - z[1]);
  const zs = loop.zeros.map(dist).sort((a, b) => a - b).slice(1), ps = loop.poles.map(dist).sort((a, b) => a - b).slice(1);
  let m = Math.abs(loop.num[0] / loop.den[0]);
  for (const v of zs) m *= v;
  for (const v of ps) m /= v;
  return m;
}

// ------------------------------------------------------------------ margins, exactly

function fqSplit(p) {
  // p(jw) = r(x) + j w i(x) with x = w^2: [r, i] as coefficient arrays in x, highest power first
  const m = p.length - 1, r = [], im = [];
  for (let k = m; k >= 0; k--) {
    const c = p[m - k], sign = (Math.floor(k / 2) % 2 === 0) ? 1 : -1;
    if (k % 2 === 0) r.push(sign * c); else im.push(sign * c);
  }
  return [r.length ? r : [0], im.length ? im : [0]];
}

function fqMul(a, b) {
  const out = new Array(a.length + b.length - 1).fill(0);
  for (let i = 0; i < a.length; i++) for (let j = 0; j < b.length; j++) out[i + j] += a[i] * b[j];
  return out;
}

function fqSub(a, b) {
  const n = Math.max(a.length, b.length), A = padTo(a, n), B = padTo(b, n);
  return A.map((v, i) => v - B[i]);
}

function fqPositiveRoots(p, strict) {
  // the real roots x > 0 (>= 0 unless strict) of p as w = sqrt(x), ascending; [] if p is 0
  const q = trimLead(p);
  if (!q.length) return null;
  const out = [];
  for (const [re, im] of roots(q)) {
    if (!(Math.abs(im) <= FQ_REAL_RTOL * Math.hypot(re, im))) continue;
    if (re > 0 || (!strict && re === 0)) out.push(Math.sqrt(re));
  }
  return out.sort((a, b) => a - b);
}

function fqMarginsOf(loop) {
  const [rn, inn] = fqSplit(loop.num), [rd, idd] = fqSplit(loop.den);
  const x = [1, 0];
  // |num|^2 - |den|^2 = rn^2 + x in^2 - rd^2 - x id^2, and Im(num conj den) / w = in rd - rn id
  const mag1 = fqSub(fqSub(fqMul(rn, rn), fqMul(rd, rd)), fqMul(x, fqSub(fqMul(idd, idd), fqMul(inn, inn))));
  const imag = fqSub(fqMul(inn, rd), fqMul(rn, idd));
  const at = (w) => {
    const N = polyvalC(loop.num, 0, w), D = polyvalC(loop.den, 0, w);
    const d2 = D[0] * D[0] + D[1] * D[1];
    return { N, D, L: [(N[0] * D[0] + N[1] * D[1]) / d2, (N[1] * D[0] - N[0] * D[1]) / d2] };
  };
  const gain = [];
  for (const w of fqPositiveRoots(mag1, true) || []) {
    const { L } = at(w);
    const deg = Math.atan2(L[1], L[0]) * 180 / Math.PI;
    gain.push({ w, phase_margin_deg: (((deg % 360) + 360) % 360) - 180 });
  }
  const phase = [];
  const cand = fqPositiveRoots(imag, false);
  if (cand !== null) {
    cand.unshift(0);       // Im L(jw) = w (in rd - rn id) / |den|^2 vanishes at w = 0 too
    let prev = NaN;
    for (const w of cand) {
      if (w === prev) continue;
      prev = w;
      const { N, D, L } = at(w);
      if (Math.hypot(D[0], D[1]) <= FQ_ROUNDING * fqTermScale(loop.den, w)) continue;   // a pole on the axis
      if (Math.hypot(N[0], N[1]) <= FQ_ROUNDING * fqTermScale(loop.num, w)) continue;   // L = 0
      if (L[0] < 0) phase.push({ w, gain_margin: 1 / Math.hypot(L[0], L[1]) });
    }
  }
  let gmUp = Infinity, wUp = NaN, gmLo = 0, wLo = NaN;
  for (const c of phase) {
    if (c.gain_margin > 1 && c.gain_margin < gmUp) { gmUp = c.gain_margin; wUp = c.w; }
    if (c.gain_margin < 1 && c.gain_margin > gmLo) { gmLo = c.gain_margin; wLo = c.w; }
  }
  let pm = NaN, wgc = NaN;
  for (const c of gain) if (Number.isNaN(pm) || Math.abs(c.phase_margin_deg) < Math.abs(pm)) { pm = c.phase_margin_deg; wgc = c.w; }
  return { gain_crossovers: gain, phase_crossovers: phase, gm_upper: gmUp, wpc_upper: wUp, gm_lower: gmLo, wpc_lower: wLo, pm_deg: pm, wgc };
}

export function loopMargins(num, den) {
  return fqMarginsOf(fqLoop(num, den));
}

// ------------------------------------------------------------------ the Nyquist count

function fqNode(loop, kind, t, c, r) {
  // a contour point: kind "axis" (s = jt) or "arc" (s = j c + r e^{jt}); L(s) = lr + j li, by
  // Horner's rule on scalars (one object a point: the count evaluates hundreds of them per update)
  const sr = kind === "axis" ? 0 : r * Math.cos(t), si = kind === "axis" ? t : c + r * Math.sin(t);
  let nr = 0, ni = 0, dr = 0, di = 0;
  for (const q of loop.num) { const x = nr * sr - ni * si + q; ni = nr * si + ni * sr; nr = x; }
  for (const q of loop.den) { const x = dr * sr - di * si + q; di = dr * si + di * sr; dr = x; }
  const d2 = dr * dr + di * di;
  return { kind, t, c, r, w: si, lr: (nr * dr + ni * di) / d2, li: (ni * dr - nr * di) / d2 };
}

function fqStep(a, b) { // principal angle from 1 + L(a) to 1 + L(b)
  const ar = 1 + a.lr, ai = a.li, br = 1 + b.lr, bi = b.li;
  return Math.atan2(ar * bi - ai * br, ar * br + ai * bi);
}

function fqMid(loop, a, b) {
  if (a.kind === "arc") return fqNode(loop, "arc", (a.t + b.t) / 2, a.c, a.r);
  const t = a.t > 0 && b.t / a.t > 1.5 ? Math.sqrt(a.t * b.t) : (a.t + b.t) / 2;
  return fqNode(loop, "axis", t, 0, 0);
}

function fqNeedsSplit(a, b, d, lsc) {
  // for the count: the angle step of 1 + L, or a jump; for the drawing: a chord of L longer than
  // FQ_DRAW_CHORD of its size (lsc: the curve's size, capped, so that small curves are smooth too)
  if (Math.abs(d) > FQ_STEP_RAD) return true;
  const chord = hypot(a.lr - b.lr, a.li - b.li);
  if (chord > 0.5 * Math.min(hypot(1 + a.lr, a.li), hypot(1 + b.lr, b.li))) return true;
  return chord > FQ_DRAW_CHORD * (0.1 * lsc + Math.min(hypot(a.lr, a.li), hypot(b.lr, b.li)));
}

export function nyquistCount(num, den, opts = {}) {
  if (opts === null || typeof opts !== "object") throw new Error("opts must be an object");
  const loop = fqWithPoles(fqLoop(num, den));
  const nGrid = opts.n === undefined ? 200 : opts.n;
  if (!Number.isInteger(nGrid) || nGrid < 10) throw new Error(`opts.n must be an integer >= 10, got ${opts.n}`);
  const clipR = opts.clip === undefined ? 1e6 : opts.clip;
  if (typeof clipR !== "number" || !(clipR > 0)) throw new Error(`opts.clip must be a positive number, got ${opts.clip}`);
  const { num: n, den: d } = loop;
  // closed-loop poles: den + num (through -1 when one is on the axis, or at infinity when L(inf) = -1)
  const cp = fqSub(d, n.map((c) => -c));
  const clPoly = trimLead(cp);
  const cl = clPoly.length > 1 ? roots(clPoly) : [];
  const onAxis = (z) => Math.abs(z[0]) <= FQ_AXIS_RTOL * Math.max(Math.hypot(z[0], z[1]), Number.MIN_VALUE);
  const clAxis = cl.filter(onAxis);
  const atInfinity = clPoly.length < d.length;
  const through = clAxis.length > 0 || atInfinity;
  const axisPoles = loop.poles.filter((p) => p[0] === 0);
  const P = loop.poles.filter((p) => p[0] > 0).length;
  const closedRhp = cl.filter((z) => z[0] > 0 && !onAxis(z)).length;
  // the detour radius
  const nonzero = [...loop.poles, ...loop.zeros].map((z) => Math.hypot(z[0], z[1])).filter((a) => a > 0);
  const scale = nonzero.length ? Math.min(...nonzero) : 1;
  let radius;
  if (opts.radius !== undefined) {
    if (typeof opts.radius !== "number" || !(opts.radius > 0) || !Number.isFinite(opts.radius)) throw new Error(`opts.radius must be a positive number, got ${opts.radius}`);
    radius = opts.radius;
  } else {
    radius = 1e-3 * scale;
    const others = [...loop.poles, ...loop.zeros, ...cl.filter((z) => !onAxis(z))];
    for (const p of axisPoles) {
      for (const q of others) {
        const dd = Math.hypot(p[0] - q[0], p[1] - q[1]);
        if (dd > FQ_AXIS_RTOL * Math.max(Math.abs(p[1]), scale)) radius = Math.min(radius, 0.25 * dd);
      }
    }
  }
  // the frequencies of the poles on the axis (Im >= 0, distinct), where the contour turns right
  const centres = [];
  for (const p of axisPoles) {
    if (p[1] < 0) continue;
    if (!centres.some((c) => Math.abs(c - p[1]) <= FQ_AXIS_RTOL * Math.max(c, scale))) centres.push(p[1]);
  }
  centres.sort((a, b) => a - b);
  // the axis grid: the default range widened, the features (|Im| +- multiples of |Re| of every
  // root), the crossovers and the centres' neighbourhoods
  const feats = [...loop.poles, ...loop.zeros, ...cl].map((z) => Math.hypot(z[0], z[1])).filter((a) => a > FQ_FEATURE_ZERO);
  const lo = Math.pow(10, Math.floor(Math.log10(Math.min(...feats, 1)) - 2));
  const hi = Math.pow(10, Math.ceil(Math.log10(Math.max(...feats, 1)) + 3));
  const ws = [];
  for (let i = 0; i < nGrid; i++) ws.push(lo * Math.pow(hi / lo, i / (nGrid - 1)));
  for (const z of [...loop.poles, ...loop.zeros, ...cl]) {
    const c = Math.abs(z[1]), a = Math.abs(z[0]);
    for (const m of [0, 0.25, 0.5, 1, 2, 4]) { ws.push(c + m * a); if (c - m * a > 0) ws.push(c - m * a); }
  }
  const mg = fqMarginsOf(loop);
  for (const g of mg.gain_crossovers) ws.push(g.w);
  for (const g of mg.phase_crossovers) ws.push(g.w);
  for (const c of centres) for (const m of [1.5, 2, 4, 10]) { ws.push(c + m * radius); if (c - m * radius > 0) ws.push(c - m * radius); }
  const grid = ws.filter((v) => Number.isFinite(v) && v > 0 && centres.every((c) => Math.abs(v - c) > radius)).sort((a, b) => a - b);
  // the upper half of the contour, as pieces of nodes in order
  const pieces = [];
  let axisFrom = 0;
  let ci = 0;
  if (centres.length && centres[0] === 0) {
    const arc = [];
    for (let k = 0; k <= 8; k++) arc.push(fqNode(loop, "arc", (k / 8) * (Math.PI / 2), 0, radius));
    pieces.push(arc);
    axisFrom = radius; ci = 1;
  }
  let gi = 0;
  const axisPiece = (w0, w1) => {
    const piece = [fqNode(loop, "axis", w0, 0, 0)];
    while (gi < grid.length && grid[gi] <= w0) gi++;
    while (gi < grid.length && grid[gi] < w1) piece.push(fqNode(loop, "axis", grid[gi++], 0, 0));
    if (Number.isFinite(w1)) piece.push(fqNode(loop, "axis", w1, 0, 0));
    return piece;
  };
  for (; ci < centres.length; ci++) {
    const c = centres[ci];
    pieces.push(axisPiece(axisFrom, c - radius));
    const arc = [];
    for (let k = 0; k <= 16; k++) arc.push(fqNode(loop, "arc", -Math.PI / 2 + (k / 16) * Math.PI, c, radius));
    pieces.push(arc);
    axisFrom = c + radius;
  }
  const last = axisPiece(axisFrom, Infinity);
  const Linf = d.length === n.length ? [n[0] / d[0], 0] : [0, 0];
  last.push({ kind: "inf", t: Infinity, c: 0, r: 0, w: Infinity, lr: Linf[0], li: Linf[1] });
  pieces.push(last);
  // walk the pieces: refine where 1 + L turns or jumps (or the drawing needs it), sum the angle
  const sizes = pieces.flat().map((q) => Math.hypot(q.lr, q.li)).filter(Number.isFinite);
  const lsc = Math.min(Math.max(...sizes, 1e-300), 10);
  let total = 0, count = 0;
  const nodes = [];
  for (const piece of pieces) {
    if (nodes.length) nodes.pop();           // the joint is the same point
    nodes.push(piece[0]);
    for (let i = 1; i < piece.length; i++) {
      const stack = [piece[i - 1], piece[i], 0];   // flat triples (a, b, depth)
      while (stack.length) {
        const depth = stack.pop(), b = stack.pop(), a = stack.pop();
        const dth = fqStep(a, b);
        if (b.kind !== "inf" && depth < FQ_MAX_DEPTH && count < FQ_MAX_NODES && fqNeedsSplit(a, b, dth, lsc)) {
          const m = fqMid(loop, a, b);
          count++;
          stack.push(m, b, depth + 1, a, m, depth + 1);   // a..m first
          continue;
        }
        total += dth;
        nodes.push(b);
      }
    }
  }
  const nReal = -total / Math.PI;
  const N = through ? NaN : Math.round(nReal) + 0;   // + 0: no -0
  const clipPt = (q) => {
    const r = Math.hypot(q.lr, q.li);
    return r > clipR ? [q.lr * clipR / r, q.li * clipR / r] : [q.lr, q.li];
  };
  const upperCurve = nodes.map(clipPt);
  const upperDetour = nodes.map((q) => q.kind === "arc");
  const curve = [...upperCurve.slice().reverse().map(([x, y]) => [x, -y]), ...upperCurve];
  const detour = [...upperDetour.slice().reverse(), ...upperDetour];
  return {
    curve, upper: upperCurve.length, detour, w: nodes.map((q) => q.w),
    P, N, Z: through ? NaN : N + P, closed_loop_rhp: closedRhp, winding: nReal,
    imaginary_poles: axisPoles.map((p) => [p[0], p[1]]), radius, through_minus_one: through,
    minus_one_at: [...clAxis.filter((z) => z[1] >= 0).map((z) => z[1]), ...(atInfinity ? [Infinity] : [])],
    hidden_at_origin: loop.k,
  };
}
