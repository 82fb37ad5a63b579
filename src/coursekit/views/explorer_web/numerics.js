// coursekit explorer, numerics: the arithmetic the explorer's loop is computed with, in plain
// numbers and arrays (no DOM, no plant, no published number). Each function names the coursekit
// function whose algorithm it follows, so the browser tests can check it against Python:
//
// - input checks: finite(name, v), coefficients(name, arr);
// - polynomials (coefficient arrays, highest power first): trimLead, polymul, padTo,
//   polyAddScaled, polyval, polyvalC, polyFromRoots;
// - roots (numpy.roots: companion matrix, balanced Hessenberg QR, Newton polish), with roots at
//   infinity where a leading coefficient vanishes (characteristicRoots), cancelCommonRoots;
//   complex numbers are [re, im] pairs (cabs, isFiniteC);
// - matrices (n x n row-major Float64Arrays): matmul, expm, zoh (the zero-order-hold map),
//   canonical (controllable canonical form), charpoly (Faddeev-LeVerrier);
// - the step response of num/den on a uniform time grid (coursekit.numerics.step_response) and
//   its metrics (coursekit.metrics): overshootPct, settlingTime, steadyStateError;
// - numbers as text: fmt, fmtC.

const CANCEL_TOL = 1e-7;        // coursekit.numerics.CANCEL_TOL

// ------------------------------------------------------------------ checks

export function finite(name, v) {
  if (typeof v !== "number" || !Number.isFinite(v)) {
    throw new Error(`${name} must be a finite number, got ${typeof v === "string" ? JSON.stringify(v) : v}`);
  }
  return v;
}

export function coefficients(name, arr) {
  if (!Array.isArray(arr) || arr.length === 0) throw new Error(`plant.${name} must be a non-empty list of numbers`);
  arr.forEach((c, i) => finite(`plant.${name}[${i}]`, c));
  return trimLead(arr.slice());
}

// ------------------------------------------------------------------ polynomials (highest power first)

export function trimLead(p) {
  let i = 0;
  while (i < p.length && p[i] === 0) i++;
  return p.slice(i);
}

export function polymul(a, b) {
  const out = new Array(a.length + b.length - 1).fill(0);
  for (let i = 0; i < a.length; i++) for (let j = 0; j < b.length; j++) out[i + j] += a[i] * b[j];
  return out;
}

export function padTo(p, n) {
  const out = new Array(n).fill(0);
  for (let i = 0; i < p.length; i++) out[n - p.length + i] = p[i];
  return out;
}

export function polyAddScaled(a, k, b) { // a + k b, aligned at the constant term
  const n = Math.max(a.length, b.length);
  const A = padTo(a, n), B = padTo(b, n);
  return A.map((x, i) => x + k * B[i]);
}

export function polyval(p, x) { let s = 0; for (const c of p) s = s * x + c; return s; }

export function polyvalC(p, re, im) { // p(re + j im) as [re, im]
  let sr = 0, si = 0;
  for (const c of p) { const t = sr * re - si * im + c; si = sr * im + si * re; sr = t; }
  return [sr, si];
}

export function polyFromRoots(roots) { // real part of numpy.poly(roots)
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

export function roots(poly, polished = true) {
  // numpy.roots: leading zeros dropped, trailing zeros give exact roots at 0, the rest are the
  // eigenvalues of the companion matrix (here: balanced Hessenberg QR, then Newton polish unless
  // polished is false: a drawn locus needs no more than the QR's accuracy).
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
    else for (const e of ev) out.push(polished ? polish(p, e) : e);
  }
  for (let i = 0; i < nz; i++) out.push([0, 0]);
  return out;
}

export function characteristicRoots(coeffs, polished = true) {
  // coursekit.numerics.batched_roots for one row: roots at infinity where the leading
  // coefficient vanishes exactly.
  const order = coeffs.length - 1;
  if (coeffs[0] !== 0) return roots(coeffs, polished);
  const r = coeffs.every((c) => c === 0) ? [] : roots(coeffs, polished);
  while (r.length < order) r.push([Infinity, 0]);
  return r;
}

// |x + iy|: the square root of the sum of squares where that neither overflows nor underflows (V8's
// Math.hypot, which guards both, costs several times more, and the locus and Nyquist loops call it
// thousands of times per update), Math.hypot outside that range.
export function hypot(x, y) {
  const s = x * x + y * y;
  return s < 1e300 && s > 1e-300 ? Math.sqrt(s) : Math.hypot(x, y);
}
export const cabs = (z) => hypot(z[0], z[1]);
export const isFiniteC = (z) => Number.isFinite(z[0]) && Number.isFinite(z[1]);

// ------------------------------------------------------------------ cancellation of common roots

export function cancelCommonRoots(num, den) {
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

export function matmul(A, B, n) { // n x n row-major Float64Arrays
  const C = new Float64Array(n * n);
  for (let i = 0; i < n; i++) for (let k = 0; k < n; k++) {
    const aik = A[i * n + k];
    if (aik === 0) continue;
    for (let j = 0; j < n; j++) C[i * n + j] += aik * B[k * n + j];
  }
  return C;
}

export function expm(M, m) {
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

export function zoh(A, B, n, T) { // [Ad, Bd] of x' = A x + B u (A row-major n x n, B length n)
  const m = n + 1, M = new Float64Array(m * m);
  for (let i = 0; i < n; i++) { for (let j = 0; j < n; j++) M[i * m + j] = A[i * n + j] * T; M[i * m + n] = B[i] * T; }
  const E = expm(M, m);
  const Ad = new Float64Array(n * n), Bd = new Float64Array(n);
  for (let i = 0; i < n; i++) { for (let j = 0; j < n; j++) Ad[i * n + j] = E[i * m + j]; Bd[i] = E[i * m + n]; }
  return [Ad, Bd];
}

export function canonical(num, den) { // controllable canonical form of num/den (proper): {A, B, C, D, n}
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

export function stepResponse(num, den, t) {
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

export function overshootPct(y, ref) {
  let excess = -Infinity;
  for (const v of y) excess = Math.max(excess, Math.sign(ref) * (v - ref));
  return 100 * Math.max(0, excess) / Math.abs(ref);
}

export function settlingTime(t, y, ref, threshold = 0.02) {
  const width = threshold * Math.abs(ref);
  let i = -1;
  for (let k = y.length - 1; k >= 0; k--) if (Math.abs(y[k] - ref) > width) { i = k; break; }
  if (i < 0) return t[0];
  if (i === t.length - 1) return Infinity;
  const d0 = Math.abs(y[i] - ref), d1 = Math.abs(y[i + 1] - ref);
  const frac = d0 !== d1 ? (d0 - width) / (d0 - d1) : 1;
  return t[i] + (t[i + 1] - t[i]) * frac;
}

export function steadyStateError(y, ref) {
  const n = Math.max(1, Math.ceil(0.05 * y.length));
  let s = 0;
  for (let k = y.length - n; k < y.length; k++) s += y[k];
  return ref - s / n;
}

// ------------------------------------------------------------------ characteristic polynomial of a matrix

export function charpoly(M, n) { // det(zI - M) by Faddeev-LeVerrier, highest power first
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

// ------------------------------------------------------------------ numbers as text

export function fmt(x, digits = 4) {
  if (Number.isNaN(x)) return "n/a";
  if (!Number.isFinite(x)) return x > 0 ? "inf" : "-inf";
  return Number(x.toPrecision(digits)).toString();
}

export function fmtC(z) {
  if (Math.abs(z[1]) < 1e-12 * Math.max(1, Math.abs(z[0]))) return fmt(z[0]);
  return `${fmt(z[0])} ${z[1] >= 0 ? "+" : "-"} j${fmt(Math.abs(z[1]))}`;
}
