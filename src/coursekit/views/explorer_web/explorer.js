// coursekit root-locus explorer, one ES module for the static book and for JupyterLab (anywidget).
//
// This file is over 500 lines because it is one self-contained module with no imports and no
// build step: the numerics (the same algorithms as coursekit.design.explorer.update and the
// sampled loop of coursekit.sim), the canvas drawing and the controls live together.
//
// It holds no published number: every plant comes as a dict built by
// coursekit.views.explorer_web.plant_data at build time.
//
// Exports: compute(plant, params) (pure), mount(el, model), staticModel(initial),
// mountStatic(el), and the anywidget entry (default export).

const N_GAINS = 240;            // coursekit.design.explorer_locus.N_GAINS
const GAIN_DECADES = [-3, 3];   // coursekit.design.explorer_locus.GAIN_DECADES
const N_SAMPLES = 401;          // coursekit.design.explorer.N_SAMPLES
const CANCEL_TOL = 1e-7;        // coursekit.numerics.CANCEL_TOL
const COINCIDENCE_RTOL = 1e-9;  // coursekit.design.rootlocus.COINCIDENCE_RTOL
const SAMPLED_CANCEL_TOL = 1e-8; // coursekit.sim.poles.loop_poles cancel_tol

// ------------------------------------------------------------------ checks

function finite(name, v) {
  if (typeof v !== "number" || !Number.isFinite(v)) {
    throw new Error(`${name} must be a finite number, got ${typeof v === "string" ? JSON.stringify(v) : v}`);
  }
  return v;
}

function coefficients(name, arr) {
  if (!Array.isArray(arr) || arr.length === 0) throw new Error(`plant.${name} must be a non-empty list of numbers`);
  arr.forEach((c, i) => finite(`plant.${name}[${i}]`, c));
  return trimLead(arr.slice());
}

// ------------------------------------------------------------------ polynomials (highest power first)

function trimLead(p) {
  let i = 0;
  while (i < p.length && p[i] === 0) i++;
  return p.slice(i);
}

function polymul(a, b) {
  const out = new Array(a.length + b.length - 1).fill(0);
  for (let i = 0; i < a.length; i++) for (let j = 0; j < b.length; j++) out[i + j] += a[i] * b[j];
  return out;
}

function padTo(p, n) {
  const out = new Array(n).fill(0);
  for (let i = 0; i < p.length; i++) out[n - p.length + i] = p[i];
  return out;
}

function polyAddScaled(a, k, b) { // a + k b, aligned at the constant term
  const n = Math.max(a.length, b.length);
  const A = padTo(a, n), B = padTo(b, n);
  return A.map((x, i) => x + k * B[i]);
}

function polyval(p, x) { let s = 0; for (const c of p) s = s * x + c; return s; }

function polyvalC(p, re, im) { // p(re + j im) as [re, im]
  let sr = 0, si = 0;
  for (const c of p) { const t = sr * re - si * im + c; si = sr * im + si * re; sr = t; }
  return [sr, si];
}

function polyFromRoots(roots) { // real part of numpy.poly(roots)
  let cr = [1], ci = [0];
  for (const [zr, zi] of roots) {
    const nr = new Array(cr.length + 1).fill(0), ni = new Array(cr.length + 1).fill(0);
    for (let k = 0; k < cr.length; k++) {
      nr[k] += cr[k]; ni[k] += ci[k];
      nr[k + 1] -= zr * cr[k] - zi * ci[k];
      ni[k + 1] -= zr * ci[k] + zi * cr[k];
    }
    cr = nr; ci = ni;
  }
  return cr;
}

function polydivQuotient(u, v) { // numpy.polydiv(u, v)[0]
  const m = u.length - 1, n = v.length - 1;
  const q = new Array(Math.max(m - n + 1, 1)).fill(0);
  const r = u.slice();
  const scale = 1 / v[0];
  for (let k = 0; k < m - n + 1; k++) {
    const d = scale * r[k];
    q[k] = d;
    for (let j = 0; j <= n; j++) r[k + j] -= d * v[j];
  }
  return q;
}

// ------------------------------------------------------------------ roots: balanced Hessenberg QR

function eigHessenberg(a, n) {
  // Eigenvalues of the upper Hessenberg matrix a (1-based, (n+1)x(n+1) rows): balancing,
  // then the Francis double-shift QR iteration (the EISPACK hqr algorithm).
  const RADIX = 2, sqrdx = 4;
  let done = false;
  while (!done) {
    done = true;
    for (let i = 1; i <= n; i++) {
      let r = 0, c = 0;
      for (let j = 1; j <= n; j++) if (j !== i) { c += Math.abs(a[j][i]); r += Math.abs(a[i][j]); }
      if (c && r) {
        let g = r / RADIX, f = 1;
        const s = c + r;
        while (c < g) { f *= RADIX; c *= sqrdx; }
        g = r * RADIX;
        while (c > g) { f /= RADIX; c /= sqrdx; }
        if ((c + r) / f < 0.95 * s) {
          done = false;
          g = 1 / f;
          for (let j = 1; j <= n; j++) a[i][j] *= g;
          for (let j = 1; j <= n; j++) a[j][i] *= f;
        }
      }
    }
  }
  const wr = new Array(n + 1).fill(NaN), wi = new Array(n + 1).fill(NaN);
  let anorm = 0;
  for (let i = 1; i <= n; i++) for (let j = Math.max(i - 1, 1); j <= n; j++) anorm += Math.abs(a[i][j]);
  let nn = n, t = 0;
  let p = 0, q = 0, r = 0, s = 0, w = 0, x = 0, y = 0, z = 0;
  while (nn >= 1) {
    let its = 0, l;
    do {
      for (l = nn; l >= 2; l--) {
        s = Math.abs(a[l - 1][l - 1]) + Math.abs(a[l][l]);
        if (s === 0) s = anorm;
        if (Math.abs(a[l][l - 1]) + s === s) { a[l][l - 1] = 0; break; }
      }
      x = a[nn][nn];
      if (l === nn) {
        wr[nn] = x + t; wi[nn--] = 0;
      } else {
        y = a[nn - 1][nn - 1];
        w = a[nn][nn - 1] * a[nn - 1][nn];
        if (l === nn - 1) {
          p = 0.5 * (y - x);
          q = p * p + w;
          z = Math.sqrt(Math.abs(q));
          x += t;
          if (q >= 0) {
            z = p + (p >= 0 ? Math.abs(z) : -Math.abs(z));
            wr[nn - 1] = wr[nn] = x + z;
            if (z) wr[nn] = x - w / z;
            wi[nn - 1] = wi[nn] = 0;
          } else {
            wr[nn - 1] = wr[nn] = x + p;
            wi[nn - 1] = -(wi[nn] = z);
          }
          nn -= 2;
        } else {
          if (its === 60) return null; // no convergence
          if (its % 10 === 0 && its > 0) {
            t += x;
            for (let i = 1; i <= nn; i++) a[i][i] -= x;
            s = Math.abs(a[nn][nn - 1]) + Math.abs(a[nn - 1][nn - 2]);
            y = x = 0.75 * s;
            w = -0.4375 * s * s;
          }
          ++its;
          let m;
          for (m = nn - 2; m >= l; m--) {
            z = a[m][m];
            r = x - z;
            s = y - z;
            p = (r * s - w) / a[m + 1][m] + a[m][m + 1];
            q = a[m + 1][m + 1] - z - r - s;
            r = a[m + 2][m + 1];
            s = Math.abs(p) + Math.abs(q) + Math.abs(r);
            p /= s; q /= s; r /= s;
            if (m === l) break;
            const u = Math.abs(a[m][m - 1]) * (Math.abs(q) + Math.abs(r));
            const v = Math.abs(p) * (Math.abs(a[m - 1][m - 1]) + Math.abs(z) + Math.abs(a[m + 1][m + 1]));
            if (u + v === v) break;
          }
          for (let i = m + 2; i <= nn; i++) {
            a[i][i - 2] = 0;
            if (i !== m + 2) a[i][i - 3] = 0;
          }
          for (let k = m; k <= nn - 1; k++) {
            if (k !== m) {
              p = a[k][k - 1];
              q = a[k + 1][k - 1];
              r = 0;
              if (k !== nn - 1) r = a[k + 2][k - 1];
              if ((x = Math.abs(p) + Math.abs(q) + Math.abs(r)) !== 0) { p /= x; q /= x; r /= x; }
            }
            const sq = Math.sqrt(p * p + q * q + r * r);
            if ((s = p >= 0 ? sq : -sq) !== 0) {
              if (k === m) {
                if (l !== m) a[k][k - 1] = -a[k][k - 1];
              } else {
                a[k][k - 1] = -s * x;
              }
              p += s;
              x = p / s; y = q / s; z = r / s;
              q /= p; r /= p;
              for (let j = k; j <= nn; j++) {
                p = a[k][j] + q * a[k + 1][j];
                if (k !== nn - 1) { p += r * a[k + 2][j]; a[k + 2][j] -= p * z; }
                a[k + 1][j] -= p * y;
                a[k][j] -= p * x;
              }
              const mmin = nn < k + 3 ? nn : k + 3;
              for (let i = l; i <= mmin; i++) {
                p = x * a[i][k] + y * a[i][k + 1];
                if (k !== nn - 1) { p += z * a[i][k + 2]; a[i][k + 2] -= p * r; }
                a[i][k + 1] -= p * q;
                a[i][k] -= p;
              }
            }
          }
        }
      }
    } while (l < nn - 1);
  }
  const out = [];
  for (let i = 1; i <= n; i++) out.push([wr[i], wi[i]]);
  return out;
}

function polish(p, root) { // a few guarded Newton steps on p at root
  let [zr, zi] = root;
  const dp = p.slice(0, -1).map((c, i) => c * (p.length - 1 - i));
  let [fr, fi] = polyvalC(p, zr, zi);
  let f = Math.hypot(fr, fi);
  for (let it = 0; it < 3 && f > 0; it++) {
    const [gr, gi] = polyvalC(dp, zr, zi);
    const g2 = gr * gr + gi * gi;
    if (!(g2 > 0)) break;
    const nr = zr - (fr * gr + fi * gi) / g2, ni = zi - (fi * gr - fr * gi) / g2;
    const [hr, hi] = polyvalC(p, nr, ni);
    const h = Math.hypot(hr, hi);
    if (!(h < f)) break;
    zr = nr; zi = ni; fr = hr; fi = hi; f = h;
  }
  if (root[1] === 0 && Math.abs(zi) > 0) zi = 0; // keep real roots real
  return [zr, zi];
}

function roots(poly) {
  // numpy.roots: leading zeros dropped, trailing zeros give exact roots at 0, the rest are the
  // eigenvalues of the companion matrix (here: balanced Hessenberg QR, then Newton polish).
  let p = trimLead(poly);
  let nz = 0;
  while (p.length > 1 && p[p.length - 1] === 0) { p = p.slice(0, -1); nz++; }
  const n = p.length - 1;
  const out = [];
  if (n >= 1) {
    const a = [];
    for (let i = 0; i <= n; i++) a.push(new Float64Array(n + 1));
    for (let j = 1; j <= n; j++) a[1][j] = -p[j] / p[0];
    for (let i = 2; i <= n; i++) a[i][i - 1] = 1;
    const ev = eigHessenberg(a, n);
    if (ev === null) for (let i = 0; i < n; i++) out.push([NaN, NaN]);
    else for (const e of ev) out.push(polish(p, e));
  }
  for (let i = 0; i < nz; i++) out.push([0, 0]);
  return out;
}

function characteristicRoots(coeffs) {
  // coursekit.numerics.batched_roots for one row: roots at infinity where the leading
  // coefficient vanishes exactly.
  const order = coeffs.length - 1;
  if (coeffs[0] !== 0) return roots(coeffs);
  const r = coeffs.every((c) => c === 0) ? [] : roots(coeffs);
  while (r.length < order) r.push([Infinity, 0]);
  return r;
}

const cabs = (z) => Math.hypot(z[0], z[1]);
const isFiniteC = (z) => Number.isFinite(z[0]) && Number.isFinite(z[1]);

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

function matchRow(prev, next, big, costOnly = false) {
  // the permutation of `next` continuing `prev` at least total distance; [row, cost]
  const n = prev.length;
  const d = new Float64Array(n * n); // d[i * n + j] = |next_i - prev_j|, infinity taken as `big`
  for (let i = 0; i < n; i++) {
    const a = next[i], ar = isFiniteC(a) ? a[0] : big, ai = isFiniteC(a) ? a[1] : 0;
    for (let j = 0; j < n; j++) {
      const b = prev[j], br = isFiniteC(b) ? b[0] : big, bi = isFiniteC(b) ? b[1] : 0;
      d[i * n + j] = Math.hypot(ar - br, ai - bi);
    }
  }
  if (n <= 6) {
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
    free.forEach((j, idx) => { if (d[i * n + j] < db) { db = d[i * n + j]; jb = idx; } });
    const j = free.splice(jb, 1)[0];
    row[j] = next[i]; cost += db;
  }
  return [row, cost];
}

function sortedLocus(loopNum, loopDen, gainSign, kRef, nGains, scale) {
  // coursekit.design.explorer_locus.sorted_locus: [0, log-spaced gains around kRef], refined
  // (up to four rounds) where the roots move furthest, then sorted into branches.
  const nBase = Math.max(2, Math.floor(nGains / 2));
  const [d0, d1] = GAIN_DECADES;
  let grid = [0];
  for (let i = 0; i < nBase - 1; i++) grid.push(kRef * Math.pow(10, nBase > 2 ? d0 + (d1 - d0) * i / (nBase - 2) : d0));
  const rootsAt = (k) => characteristicRoots(polyAddScaled(loopDen, gainSign * k, loopNum));
  let rows = grid.map(rootsAt);
  const big = 1e6 * scale;
  const jumps = new Map(); // row -> [next row, cost]: intervals already measured keep their cost
  const jump = (a, b) => {
    const c = jumps.get(a);
    if (c && c[0] === b) return c[1];
    const cost = matchRow(a, b, big, true)[1];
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
  for (let i = 1; i < rows.length; i++) sorted.push(matchRow(sorted[i - 1], rows[i], 1e300)[0]);
  return { grid, rows: sorted };
}

// ------------------------------------------------------------------ angle and magnitude conditions

function wrapAngle(a) {
  if (Number.isNaN(a)) return a;
  const w = ((((a + 180) % 360) + 360) % 360) - 180;
  return w === -180 ? 180 : w;
}

function angleDeficiency(zeros, poles, point, rulesSign) {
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

function gainForPoint(zeros, poles, k0, point) {
  const scale = COINCIDENCE_RTOL * Math.max(1, cabs(point));
  const dist = (list) => list.map((r) => Math.hypot(point[0] - r[0], point[1] - r[1]));
  const dp = dist(poles), dz = dist(zeros);
  const onPole = dp.some((d) => d <= scale), onZero = dz.some((d) => d <= scale);
  if (onPole && onZero) return NaN;
  if (onPole) return 0;
  if (onZero) return Infinity;
  return dp.reduce((a, b) => a * b, 1) / (Math.abs(k0) * dz.reduce((a, b) => a * b, 1));
}

function cancelCommonRoots(num, den) {
  // coursekit.numerics.cancel_common_roots
  const zeros = num.length > 1 ? roots(num) : [];
  const poles = den.length > 1 ? roots(den) : [];
  const common = [];
  for (const z of zeros) {
    if (!poles.length) break;
    let j = 0, dj = Infinity;
    poles.forEach((p, i) => { const d = Math.hypot(z[0] - p[0], z[1] - p[1]); if (d < dj) { dj = d; j = i; } });
    if (dj <= CANCEL_TOL * (1 + cabs(z))) common.push(poles.splice(j, 1)[0]);
  }
  if (!common.length) return [num, den, []];
  const factor = polyFromRoots(common);
  return [polydivQuotient(num, factor), polydivQuotient(den, factor), common];
}

// ------------------------------------------------------------------ matrix exponential, step response

function matmul(A, B, n) { // n x n row-major Float64Arrays
  const C = new Float64Array(n * n);
  for (let i = 0; i < n; i++) for (let k = 0; k < n; k++) {
    const aik = A[i * n + k];
    if (aik === 0) continue;
    for (let j = 0; j < n; j++) C[i * n + j] += aik * B[k * n + j];
  }
  return C;
}

function expm(M, m) {
  // coursekit.numerics._expm_batch for one matrix: scaling and squaring, 18-term Taylor series
  let norm = 0;
  for (let j = 0; j < m; j++) { let s = 0; for (let i = 0; i < m; i++) s += Math.abs(M[i * m + j]); norm = Math.max(norm, s); }
  if (!Number.isFinite(norm)) return new Float64Array(m * m).fill(NaN);
  const sq = norm > 0.5 ? Math.max(0, Math.ceil(Math.log2(norm / 0.5))) : 0;
  const f = Math.pow(2, sq);
  const X = M.map((v) => v / f);
  let S = new Float64Array(m * m), term = new Float64Array(m * m);
  for (let i = 0; i < m; i++) S[i * m + i] = term[i * m + i] = 1;
  for (let k = 1; k < 19; k++) {
    term = matmul(term, X, m).map((v) => v / k);
    for (let i = 0; i < m * m; i++) S[i] += term[i];
  }
  for (let j = 0; j < sq; j++) S = matmul(S, S, m);
  return S;
}

function zoh(A, B, n, T) { // [Ad, Bd] of x' = A x + B u (A row-major n x n, B length n)
  const m = n + 1, M = new Float64Array(m * m);
  for (let i = 0; i < n; i++) { for (let j = 0; j < n; j++) M[i * m + j] = A[i * n + j] * T; M[i * m + n] = B[i] * T; }
  const E = expm(M, m);
  const Ad = new Float64Array(n * n), Bd = new Float64Array(n);
  for (let i = 0; i < n; i++) { for (let j = 0; j < n; j++) Ad[i * n + j] = E[i * m + j]; Bd[i] = E[i * m + n]; }
  return [Ad, Bd];
}

function canonical(num, den) { // controllable canonical form of num/den (proper): {A, B, C, D, n}
  den = trimLead(den); num = trimLead(num);
  const n = den.length - 1;
  const nn = padTo(num, den.length).map((c) => c / den[0]);
  const dd = den.map((c) => c / den[0]);
  const D = nn[0];
  const A = new Float64Array(n * n), B = new Float64Array(n), C = new Float64Array(n);
  for (let j = 0; j < n; j++) A[j] = -dd[j + 1];
  for (let i = 1; i < n; i++) A[i * n + i - 1] = 1;
  if (n) B[0] = 1;
  for (let j = 0; j < n; j++) C[j] = nn[j + 1] - D * dd[j + 1];
  return { A, B, C, D, n };
}

function stepResponse(num, den, t) {
  // coursekit.numerics.step_response: exact ZOH map over one sample, samples by repeated squaring
  num = trimLead(num); den = trimLead(den);
  if (!num.length) return t.map(() => 0);
  const { A, B, C, D, n } = canonical(num, den);
  if (n === 0) return t.map(() => D);
  const dt = t.length > 1 ? t[1] - t[0] : 0;
  const [Ad, Bd] = zoh(A, B, n, dt);
  const m = n + 1;
  let P = new Float64Array(m * m);
  for (let i = 0; i < n; i++) { for (let j = 0; j < n; j++) P[i * m + j] = Ad[i * n + j]; P[i * m + n] = Bd[i]; }
  P[n * m + n] = 1;
  const cols = [new Float64Array(m)];
  cols[0][n] = 1;
  while (cols.length < t.length) {
    const len = cols.length;
    for (let c = 0; c < len && cols.length < t.length; c++) {
      const z = cols[c], out = new Float64Array(m);
      for (let i = 0; i < m; i++) { let s = 0; for (let j = 0; j < m; j++) s += P[i * m + j] * z[j]; out[i] = s; }
      cols.push(out);
    }
    P = matmul(P, P, m);
  }
  return cols.map((z) => { let s = 0; for (let j = 0; j < n; j++) s += C[j] * z[j]; return s + D; });
}

// ------------------------------------------------------------------ step metrics (coursekit.metrics)

function overshootPct(y, ref) {
  let excess = -Infinity;
  for (const v of y) excess = Math.max(excess, Math.sign(ref) * (v - ref));
  return 100 * Math.max(0, excess) / Math.abs(ref);
}

function settlingTime(t, y, ref, threshold = 0.02) {
  const width = threshold * Math.abs(ref);
  let i = -1;
  for (let k = y.length - 1; k >= 0; k--) if (Math.abs(y[k] - ref) > width) { i = k; break; }
  if (i < 0) return t[0];
  if (i === t.length - 1) return Infinity;
  const d0 = Math.abs(y[i] - ref), d1 = Math.abs(y[i + 1] - ref);
  const frac = d0 !== d1 ? (d0 - width) / (d0 - d1) : 1;
  return t[i] + (t[i + 1] - t[i]) * frac;
}

function steadyStateError(y, ref) {
  const n = Math.max(1, Math.ceil(0.05 * y.length));
  let s = 0;
  for (let k = y.length - n; k < y.length; k++) s += y[k];
  return ref - s / n;
}

// ------------------------------------------------------------------ the sampled-data loop (coursekit.sim)

function charpoly(M, n) { // det(zI - M) by Faddeev-LeVerrier, highest power first
  // M_0 = 0, M_k = M M_{k-1} + c_{k-1} I, c_k = -tr(M M_k) / k
  const c = [1];
  let Mk = new Float64Array(n * n);
  for (let k = 1; k <= n; k++) {
    Mk = matmul(M, Mk, n);
    for (let i = 0; i < n; i++) Mk[i * n + i] += c[k - 1];
    const AM = matmul(M, Mk, n);
    let tr = 0;
    for (let i = 0; i < n; i++) tr += AM[i * n + i];
    c.push(-tr / k);
  }
  return c;
}

function sampledLoop(plantNum, plantDen, pid, T, tFinal) {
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

function designPole(overshoot, ts) {
  const x = Math.log(overshoot / 100);
  const zeta = -x / Math.sqrt(Math.PI * Math.PI + x * x);
  const wn = 4 / (zeta * ts);
  return [zeta, [-zeta * wn, wn * Math.sqrt(1 - zeta * zeta)]];
}

function fmt(x, digits = 4) {
  if (Number.isNaN(x)) return "n/a";
  if (!Number.isFinite(x)) return x > 0 ? "inf" : "-inf";
  return Number(x.toPrecision(digits)).toString();
}

function fmtC(z) {
  if (Math.abs(z[1]) < 1e-12 * Math.max(1, Math.abs(z[0]))) return fmt(z[0]);
  return `${fmt(z[0])} ${z[1] >= 0 ? "+" : "-"} j${fmt(Math.abs(z[1]))}`;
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

const FINAL_NEAR_ZERO = 0.05; // a final value below 5 % of the unit reference: "returns to 0"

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

// ------------------------------------------------------------------ the page: models

const PARAM_NAMES = ["pd_zero", "pi_zero", "gain", "sample_time", "overshoot_pct", "settling_time"];
const LABELS = {
  pd_zero: "PD zero z_PD (zero at s = −z_PD)",
  pi_zero: "PI zero z_PI (zero at s = −z_PI)",
  gain: "Gain K (= K_d)",
  sample_time: "Sample time T (s)",
  overshoot_pct: "Maximum overshoot (%)",
  settling_time: "Settling time, 2 % (s)",
};

export function staticModel(initial = {}) {
  // an in-page model with the anywidget interface (no kernel): get/set/save_changes/on/off
  const state = { ...initial };
  const listeners = new Map();
  return {
    get: (name) => state[name],
    set(name, value) {
      const old = state[name];
      state[name] = value;
      if (old !== value) for (const cb of [...(listeners.get(`change:${name}`) || [])]) cb({ name, old, new: value });
    },
    save_changes() {},
    on(event, cb) {
      if (!listeners.has(event)) listeners.set(event, []);
      listeners.get(event).push(cb);
    },
    off(event, cb) {
      if (event === undefined) { listeners.clear(); return; }
      if (cb === undefined) { listeners.delete(event); return; }
      const list = listeners.get(event) || [];
      const i = list.indexOf(cb);
      if (i >= 0) list.splice(i, 1);
    },
  };
}

export function mountStatic(el) {
  const script = el.querySelector('script[type="application/json"]');
  if (!script) throw new Error("mountStatic: no <script type=\"application/json\"> in the element");
  return mount(el, staticModel(JSON.parse(script.textContent)));
}

export default { render({ model, el }) { return mount(el, model); } };

// ------------------------------------------------------------------ the page: drawing helpers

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

const COLORS = { branch: ["#1f77b4", "#2ca02c", "#9467bd", "#8c564b", "#17becf", "#7f7f7f", "#bcbd22", "#e377c2"],
  pole: "#d62728", cl: "#ff7f0e", pd: "#c2185b", pi: "#00796b", region: "rgba(46,160,67,0.13)",
  step: "#1f77b4", sampled: "#e65100", grid: "#e4e4e4", axis: "#8a8a8a", text: "#333" };

function niceStep(span, n) {
  const raw = span / Math.max(1, n);
  const mag = Math.pow(10, Math.floor(Math.log10(raw)));
  for (const m of [1, 2, 2.5, 5, 10]) if (m * mag >= raw) return m * mag;
  return 10 * mag;
}

function ticks(lo, hi, n) {
  if (!(hi > lo) || !Number.isFinite(lo) || !Number.isFinite(hi)) return [];
  const st = niceStep(hi - lo, n), out = [];
  for (let v = Math.ceil(lo / st) * st; v <= hi + 1e-9 * st; v += st) out.push(Math.abs(v) < 1e-12 * st ? 0 : v);
  return out;
}

function tickLabel(v) { return Math.abs(v) >= 1e4 || (Math.abs(v) < 1e-3 && v !== 0) ? v.toExponential(0) : Number(v.toPrecision(4)).toString(); }

function setupCanvas(canvas) {
  const dpr = window.devicePixelRatio || 1;
  const w = Math.max(1, canvas.clientWidth), h = Math.max(1, canvas.clientHeight);
  if (canvas.width !== Math.round(w * dpr) || canvas.height !== Math.round(h * dpr)) {
    canvas.width = Math.round(w * dpr); canvas.height = Math.round(h * dpr);
  }
  const ctx = canvas.getContext("2d");
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  ctx.clearRect(0, 0, w, h);
  return [ctx, w, h];
}

function frame(ctx, w, h, view, xTitle, yTitle) {
  // axes box, grid and tick labels; returns the data -> pixel maps
  ctx.font = "11px system-ui,sans-serif";
  const yt = ticks(view.y0, view.y1, Math.max(2, Math.floor((h - 40) / 40)));
  const L = 24 + Math.max(16, ...yt.map((v) => ctx.measureText(tickLabel(v)).width)), R = 8, T = 8, B = 32;
  const X = (v) => L + (v - view.x0) / (view.x1 - view.x0) * (w - L - R);
  const Y = (v) => T + (view.y1 - v) / (view.y1 - view.y0) * (h - T - B);
  ctx.font = "11px system-ui,sans-serif";
  ctx.lineWidth = 1;
  ctx.fillStyle = COLORS.text;
  ctx.strokeStyle = COLORS.grid;
  ctx.textAlign = "center"; ctx.textBaseline = "top";
  for (const v of ticks(view.x0, view.x1, Math.max(2, Math.floor((w - L) / 70)))) {
    ctx.beginPath(); ctx.moveTo(X(v), T); ctx.lineTo(X(v), h - B); ctx.stroke();
    ctx.fillText(tickLabel(v), X(v), h - B + 3);
  }
  ctx.textAlign = "right"; ctx.textBaseline = "middle";
  for (const v of yt) {
    ctx.beginPath(); ctx.moveTo(L, Y(v)); ctx.lineTo(w - R, Y(v)); ctx.stroke();
    ctx.fillText(tickLabel(v), L - 4, Y(v));
  }
  ctx.strokeStyle = "#999"; ctx.strokeRect(L, T, w - L - R, h - T - B);
  ctx.textAlign = "center"; ctx.textBaseline = "bottom";
  ctx.fillText(xTitle, L + (w - L - R) / 2, h - 1);
  ctx.save(); ctx.translate(11, T + (h - T - B) / 2); ctx.rotate(-Math.PI / 2);
  ctx.textBaseline = "middle"; ctx.fillText(yTitle, 0, 0); ctx.restore();
  return { X, Y, L, R, T, B };
}

function clip(v) { return Math.max(-1e5, Math.min(1e5, v)); }

const STACK_PX = 5;  // markers closer than this (px) are drawn as one stack of nested rings
// where a PID label may go, tried in turn: (dx, dy) in label half-widths and rows from the handle
const LABEL_SPOTS = [[0, -2], [0, -3], [-1, -2], [1, -2], [0, 1], [-1, 1], [1, 1], [-1.6, -1], [1.6, -1], [0, -4], [0, 2], [-2, -3], [2, -3], [0, -5], [0, 3]];

function markerRadius(kind, size) { // half the side of the square the marker covers (px)
  if (kind === "star") return 1.3 * size + 1;
  if (kind === "dot") return size + 2.5;
  return size + 1;
}

function marker(ctx, kind, x, y, color, size = 5, ring = false) {
  ctx.strokeStyle = color; ctx.fillStyle = color; ctx.lineWidth = 2;
  ctx.beginPath();
  if (ring && kind !== "x") { // a marker under others: its outline only, larger
    if (kind === "sq") ctx.rect(x - size, y - size, 2 * size, 2 * size);
    else ctx.arc(x, y, size, 0, 2 * Math.PI);
    ctx.stroke();
    return;
  }
  if (kind === "x") { ctx.moveTo(x - size, y - size); ctx.lineTo(x + size, y + size); ctx.moveTo(x - size, y + size); ctx.lineTo(x + size, y - size); ctx.stroke(); }
  else if (kind === "o") { ctx.arc(x, y, size, 0, 2 * Math.PI); ctx.stroke(); }
  else if (kind === "dot") { ctx.arc(x, y, size + 1.5, 0, 2 * Math.PI); ctx.fill(); ctx.lineWidth = 1.5; ctx.strokeStyle = "#fff"; ctx.stroke(); }
  else if (kind === "sq") { ctx.rect(x - size, y - size, 2 * size, 2 * size); ctx.fill(); ctx.lineWidth = 1; ctx.strokeStyle = "#000"; ctx.stroke(); }
  else if (kind === "star") {
    for (let i = 0; i < 10; i++) { const r = i % 2 ? size * 0.45 : size * 1.3, a = -Math.PI / 2 + i * Math.PI / 5; ctx[i ? "lineTo" : "moveTo"](x + r * Math.cos(a), y + r * Math.sin(a)); }
    ctx.closePath(); ctx.fill();
  }
}

function locusView(res) {
  const pts = [...res.open_loop_poles, ...res.open_loop_zeros, ...res.closed_loop_poles,
    res.design_pole, [res.design_pole[0], -res.design_pole[1]]].filter(isFiniteC);
  const re = pts.map((p) => p[0]), im = pts.map((p) => Math.abs(p[1]));
  const lo = Math.min(...re, 2 * res.design_pole[0]), hi = Math.max(...re, 0);
  const span = Math.max(hi - lo, 1);
  const ym = 1.15 * Math.max(...im, 1.6 * Math.abs(res.design_pole[1]), 0.3 * span);
  return { x0: lo - 0.25 * span, x1: hi + 0.25 * span, y0: -ym, y1: ym, pts };
}

// ------------------------------------------------------------------ the page: mount

let MOUNTS = 0;

function h(tag, attrs = {}, ...children) {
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

function parseTyped(text) {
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
  const root = h("div", { class: "ckx" });
  root.append(h("style", { text: CSS }));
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
  const plantLabel = h("span", { id: `${uid}-plants`, class: "ckx-lab", text: "Plant and version:" });
  const plantGroup = h("div", { class: "ckx-group", role: "group", "aria-labelledby": `${uid}-plants` });
  const reset = h("button", { type: "button", text: "Starting design" });
  const title = h("p", { class: "ckx-title" });
  root.append(h("div", { class: "ckx-top" }, plantLabel, plantGroup, reset), title);

  // --- the two panels
  const locusCanvas = h("canvas", { class: "ckx-locus", role: "img", tabindex: "0", "aria-label": "root locus" });
  const stepCanvas = h("canvas", { class: "ckx-step", role: "img", tabindex: "0", "aria-label": "step response" });
  const legend = (items) => h("span", { class: "ckx-legend" }, ...items.map(([c, t]) => h("span", {}, h("span", { class: "ckx-sw", style: `background:${c}` }), t)));
  const stackNote = h("span", { class: "ckx-stack" });
  root.append(h("div", { class: "ckx-panels" },
    h("figure", { class: "ckx-panel" }, h("figcaption", {}, "Root locus on the s-plane: drag a PID zero or a closed-loop pole",
      legend([[COLORS.pd, "PD zero"], [COLORS.pi, "PI zero"], [COLORS.cl, "closed-loop poles at K"], [COLORS.pole, "open-loop poles ×"], ["#000", "design pole ★"], ["rgba(46,160,67,0.45)", "requirement region"]]), stackNote), locusCanvas),
    h("figure", { class: "ckx-panel" }, h("figcaption", {}, "Closed-loop response to a unit reference step",
      legend([[COLORS.step, "continuous loop"], [COLORS.sampled, "sampled loop (ZOH)"], ["#777", "reference and 2 % band"]])), stepCanvas)));

  // --- the controls
  const controls = h("div", { class: "ckx-controls" });
  const inputs = {};
  for (const name of PARAM_NAMES) {
    const lab = h("span", { id: `${uid}-${name}-l`, class: "ckx-lab", text: LABELS[name] });
    const slider = h("input", { type: "range", step: "any", "aria-labelledby": `${uid}-${name}-l` });
    const box = h("input", { type: "text", inputmode: "decimal", spellcheck: "false", autocomplete: "off", "aria-labelledby": `${uid}-${name}-l`, "aria-describedby": `${uid}-${name}-e` });
    const err = h("p", { id: `${uid}-${name}-e`, class: "ckx-ferr", role: "alert" });
    controls.append(lab, slider, box, err);
    inputs[name] = { slider, box, err };
  }
  const status = h("p", { class: "ckx-status", "aria-live": "polite" });
  const message = h("p", { class: "ckx-msg", role: "status" });
  const flagList = h("ul", { class: "ckx-flags" });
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
      const b = h("button", { type: "button", "aria-pressed": "false", title: p.title || p.label, text: p.label });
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
    const [ctx, w, h2] = setupCanvas(locusCanvas);
    const want = locusView(res);
    if (!view) view = want;
    else {
      const mx = 0.04 * (view.x1 - view.x0), my = 0.04 * view.y1;
      const contains = want.pts.every((p) => p[0] >= view.x0 + mx && p[0] <= view.x1 - mx && Math.abs(p[1]) <= view.y1 - my);
      const union = { x0: Math.min(view.x0, want.x0), x1: Math.max(view.x1, want.x1), y0: Math.min(view.y0, want.y0), y1: Math.max(view.y1, want.y1) };
      if (drag) { if (!contains) view = union; }
      else if (!contains || (want.x1 - want.x0) < 0.35 * (view.x1 - view.x0) || want.y1 < 0.35 * view.y1) view = want;
    }
    const f = frame(ctx, w, h2, view, "real part (1/s)", "imaginary part (rad/s)");
    const { X, Y } = f;
    ctx.save();
    ctx.beginPath(); ctx.rect(f.L, f.T, w - f.L - f.R, h2 - f.T - f.B); ctx.clip();
    ctx.strokeStyle = COLORS.axis; ctx.lineWidth = 1;
    ctx.beginPath(); ctx.moveTo(X(0), f.T); ctx.lineTo(X(0), h2 - f.B); ctx.moveTo(f.L, Y(0)); ctx.lineTo(w - f.R, Y(0)); ctx.stroke();
    // the requirement region: Re <= sigma_max and damping >= zeta_min
    const slope = Math.tan(Math.acos(Math.min(Math.max(res.zeta_min, 0), 1)));
    const xs = res.sigma_max, xl = Math.min(view.x0 - 10 * (view.x1 - view.x0), xs);
    ctx.fillStyle = COLORS.region;
    ctx.beginPath();
    ctx.moveTo(X(xs), Y(slope * Math.abs(xs))); ctx.lineTo(X(xl), Y(slope * Math.abs(xl)));
    ctx.lineTo(X(xl), Y(-slope * Math.abs(xl))); ctx.lineTo(X(xs), Y(-slope * Math.abs(xs))); ctx.closePath(); ctx.fill();
    // the branches (a segment longer than the plot is a pass through infinity: not drawn)
    const diag = Math.hypot(w, h2);
    res.locus.branches.forEach((br, j) => {
      ctx.strokeStyle = COLORS.branch[j % COLORS.branch.length]; ctx.lineWidth = 1.6;
      ctx.beginPath();
      let pen = false, px = 0, py = 0;
      for (const z of br) {
        if (!isFiniteC(z)) { pen = false; continue; }
        const x = clip(X(z[0])), y = clip(Y(z[1]));
        if (pen && Math.hypot(x - px, y - py) < 0.75 * diag) ctx.lineTo(x, y); else ctx.moveTo(x, y);
        pen = true; px = x; py = y;
      }
      ctx.stroke();
    });
    const pidZeros = [[-res.pd_zero, 0], [-res.pi_zero, 0]];
    const plantZeros = [...res.open_loop_zeros];
    for (const pz of pidZeros) { // the PID zeros are drawn as handles; the others as circles
      let j = -1, dj = Infinity;
      plantZeros.forEach((z, i) => { const d = Math.hypot(z[0] - pz[0], z[1] - pz[1]); if (d < dj) { dj = d; j = i; } });
      if (j >= 0 && dj <= 1e-6 * Math.max(1, cabs(pz))) plantZeros.splice(j, 1);
    }
    // the markers, in layers (later on top): open-loop poles, plant zeros, closed-loop poles,
    // the design pole (above the closed-loop squares), the two PID handles
    const items = [];
    const add = (kind, shape, z, color, size) => { if (isFiniteC(z)) items.push({ kind, shape, z, x: X(z[0]), y: Y(z[1]), color, size, layer: items.length }); };
    for (const p of res.open_loop_poles) add("open-loop pole", "x", p, COLORS.pole, 5);
    for (const z of plantZeros) add("plant zero", "o", z, COLORS.pole, 5);
    const hiddenLeft = res.hidden_poles.slice();
    for (const p of res.closed_loop_poles) {
      const j = hiddenLeft.findIndex((q) => Math.hypot(q[0] - p[0], q[1] - p[1]) <= 1e-6 * Math.max(1, cabs(p)));
      if (j >= 0) hiddenLeft.splice(j, 1);
      add(j >= 0 ? "closed-loop pole (hidden)" : "closed-loop pole", "sq", p, COLORS.cl, 4.5);
    }
    add("design pole", "star", res.design_pole, "#000", 6);
    add("design pole", "star", [res.design_pole[0], -res.design_pole[1]], "#000", 6);
    add("PD zero", "dot", pidZeros[0], COLORS.pd, 6);
    add("PI zero", "dot", pidZeros[1], COLORS.pi, 6);
    // markers drawn within STACK_PX of one another are one stack: the top one at its size,
    // each one under it as a larger ring, so that every one of them stays visible
    const stacks = [];
    for (const it of items) {
      const st = stacks.find((g) => Math.hypot(g[0].x - it.x, g[0].y - it.y) <= STACK_PX);
      if (st) st.push(it); else stacks.push([it]);
    }
    const drawn = [];
    stacks.sort((a, b) => a[a.length - 1].layer - b[b.length - 1].layer);
    for (const st of stacks) {
      const n = st.length;
      st.forEach((it, i) => { // i = 0 is the lowest layer: the largest ring
        const rank = n - 1 - i;
        const size = rank ? Math.max(it.size, 6) + 4 * rank : it.size;
        marker(ctx, it.shape, it.x, it.y, it.color, size, rank > 0);
        const r = markerRadius(it.shape, size);
        drawn.push({ kind: it.kind, shape: it.shape, stacked: n, size, x0: it.x - r, x1: it.x + r, y0: it.y - r, y1: it.y + r, z: drawn.length });
      });
    }
    // the PD and PI labels: the first place around the handle that overlaps no marker
    ctx.font = "bold 11px system-ui,sans-serif"; ctx.textAlign = "center"; ctx.textBaseline = "bottom";
    const labels = [];
    const overlap = (a, b) => Math.max(0, Math.min(a.x1, b.x1) - Math.max(a.x0, b.x0)) * Math.max(0, Math.min(a.y1, b.y1) - Math.max(a.y0, b.y0));
    for (const [z, c, t] of [[pidZeros[0], COLORS.pd, "PD"], [pidZeros[1], COLORS.pi, "PI"]]) {
      const x = X(z[0]), y = Y(0), tw = ctx.measureText(t).width, th = 11;
      let best = null, bestCost = Infinity;
      for (const [dx, dy] of LABEL_SPOTS) {
        const cx = x + dx * (tw / 2 + 9), cy = y + dy * 13 + th / 2; // box centre
        const box = { x0: cx - tw / 2 - 1, x1: cx + tw / 2 + 1, y0: cy - th / 2 - 1, y1: cy + th / 2 + 1 };
        let cost = 0;
        for (const m of drawn) cost += overlap(box, m);
        for (const l of labels) cost += overlap(box, l);
        if (box.x0 < f.L || box.x1 > w - f.R || box.y0 < f.T || box.y1 > h2 - f.B) cost += 1e3;
        if (cost < bestCost) { bestCost = cost; best = box; }
        if (cost === 0) break;
      }
      ctx.fillStyle = c; ctx.fillText(t, (best.x0 + best.x1) / 2, best.y1 - 1);
      labels.push({ text: t, ...best });
    }
    ctx.restore();
    const notes = stacks.filter((st) => st.length > 1).map((st) => {
      const kinds = st.slice().reverse().map((it) => it.kind);
      return `${st.length} at s ≈ ${fmtC(st[0].z)} (${kinds.join(", ")}), drawn as nested rings`;
    });
    const note = notes.length ? `Stacked markers: ${notes.join("; ")}.` : "";
    if (stackNote.textContent !== note) stackNote.textContent = note;
    lastFrame.locus = { ...f, view: { ...view }, w, h: h2, markers: drawn, labels };
  }

  function drawStep(res) {
    const [ctx, w, h2] = setupCanvas(stepCanvas);
    // limits from the continuous response (within +/-5 when it diverges); the sampled one
    // counts only when its loop is stable (an unstable one runs off the plot)
    const bounded = (y, ok) => y.filter(Number.isFinite).map((v) => (ok ? v : Math.max(-5, Math.min(5, v))));
    const ys = [...bounded(res.y, res.io_stable), ...(res.sampled.stable ? bounded(res.sampled.y, true) : [])];
    let lo = 0, hi = 1;
    if (ys.length) { lo = Math.min(0, Math.min(...ys)); hi = Math.max(1, Math.max(...ys)); }
    const pad = 0.08 * (hi - lo);
    const want = { y0: lo - pad, y1: hi + pad };
    if (!stepView || want.y0 < stepView.y0 || want.y1 > stepView.y1 || (want.y1 - want.y0) < 0.35 * (stepView.y1 - stepView.y0)) stepView = want;
    const tEnd = res.t[res.t.length - 1];
    const v = { x0: 0, x1: tEnd, y0: stepView.y0, y1: stepView.y1 };
    const { X, Y, L, R, T, B } = frame(ctx, w, h2, v, "time t (s)", "output y / reference");
    ctx.save();
    ctx.beginPath(); ctx.rect(L, T, w - L - R, h2 - T - B); ctx.clip();
    ctx.fillStyle = "rgba(120,120,120,0.15)";
    ctx.fillRect(L, Y(1.02), w - L - R, Y(0.98) - Y(1.02));
    ctx.strokeStyle = "#777"; ctx.setLineDash([4, 3]); ctx.lineWidth = 1;
    ctx.beginPath(); ctx.moveTo(L, Y(1)); ctx.lineTo(w - R, Y(1)); ctx.stroke(); ctx.setLineDash([]);
    const line = (t, y, color, steps, width) => {
      ctx.strokeStyle = color; ctx.lineWidth = width; ctx.beginPath();
      let pen = false;
      for (let i = 0; i < t.length; i++) {
        if (!Number.isFinite(y[i])) { pen = false; continue; }
        const x = X(t[i]), yy = clip(Y(y[i]));
        if (!pen) ctx.moveTo(x, yy);
        else { if (steps) ctx.lineTo(x, clip(Y(y[i - 1]))); ctx.lineTo(x, yy); }
        pen = true;
      }
      ctx.stroke();
    };
    line(res.sampled.t, res.sampled.y, COLORS.sampled, true, 1.3);
    line(res.t, res.y, COLORS.step, false, 2);
    if (Number.isFinite(res.settling_time) && res.settling_time > 0) {
      ctx.strokeStyle = COLORS.step; ctx.setLineDash([2, 3]);
      ctx.beginPath(); ctx.moveTo(X(res.settling_time), T); ctx.lineTo(X(res.settling_time), h2 - B); ctx.stroke(); ctx.setLineDash([]);
    }
    ctx.restore();
  }
  const lastFrame = {};

  function describe(res) {
    const cl = res.closed_loop_poles.filter(isFiniteC).map(fmtC).join(", ");
    const loop = res.stable ? "stable" : res.io_stable ? "stable from reference to output, but a hidden pole is not" : "UNSTABLE";
    const s = res.sampled;
    const [kp, ki, kd] = res.pid_gains;
    const os = overshootText(res);
    status.textContent = `Closed loop ${loop}: ${os}, settling time (2 %) ${Number.isFinite(res.settling_time) ? fmt(res.settling_time, 3) + " s" : (Number.isNaN(res.settling_time) ? "n/a" : "never (within the plot)")}, steady-state error ${fmt(res.steady_state_error, 3)}, angle deficiency at the design pole ${fmt(res.angle_deficiency_deg, 4)}°. Sampled at T = ${fmt(1e3 * s.sample_time, 4)} ms (zero-order hold): largest |z| = ${fmt(s.radius, 4)}, ${s.stable ? "stable" : "UNSTABLE"}. PID: Kp = ${fmt(kp)}, Ki = ${fmt(ki)}, Kd = ${fmt(kd)}.`;
    flagList.replaceChildren(...res.flags.map((t) => h("li", { text: t })));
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
