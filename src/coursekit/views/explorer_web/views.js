// coursekit explorer, the views: the canvas drawing of one compute() result (loop.js), with no
// state of their own and no controls (ui.js owns those):
//
// - drawLocusPanel(canvas, res, view, dragging): the s-plane with the requirement region, the locus
//   branches and the markers (open-loop poles, plant zeros, closed-loop poles, the design pole,
//   the PID handles; markers on one another drawn as nested rings) and the PD and PI labels
//   placed on no marker. view is the axes the last frame used (null at the start; kept while
//   dragging unless the poles leave it). Returns {view, frame, note}: the axes now, the frame's
//   pixel maps and drawn boxes (for dragging, hit tests and the tests), the stacked-markers note;
// - drawStepPanel(canvas, res, stepView): the continuous and the sampled step responses with the
//   reference, the 2 % band and the settling time; returns the y-axis range it used;
// - COLORS (the legend uses them too), locusView (the axes a result wants); the axis ticks and the
//   canvas set-up are canvas.js's.

import { cabs, isFiniteC, fmtC } from "./numerics.js";
import { setupCanvas, ticks, tickLabel } from "./canvas.js";

// ------------------------------------------------------------------ axes, ticks and markers

export const COLORS = { branch: ["#1f77b4", "#2ca02c", "#9467bd", "#8c564b", "#17becf", "#7f7f7f", "#bcbd22", "#e377c2"],
  pole: "#d62728", cl: "#ff7f0e", pd: "#c2185b", pi: "#00796b", region: "rgba(46,160,67,0.13)",
  step: "#1f77b4", sampled: "#e65100", grid: "#e4e4e4", axis: "#8a8a8a", text: "#333" };

export function frame(ctx, w, ht, view, xTitle, yTitle) {
  // axes box, grid and tick labels; returns the data -> pixel maps
  ctx.font = "11px system-ui,sans-serif";
  const yt = ticks(view.y0, view.y1, Math.max(2, Math.floor((ht - 40) / 40)));
  const L = 24 + Math.max(16, ...yt.map((v) => ctx.measureText(tickLabel(v)).width)), R = 8, T = 8, B = 32;
  const X = (v) => L + (v - view.x0) / (view.x1 - view.x0) * (w - L - R);
  const Y = (v) => T + (view.y1 - v) / (view.y1 - view.y0) * (ht - T - B);
  ctx.font = "11px system-ui,sans-serif";
  ctx.lineWidth = 1;
  ctx.fillStyle = COLORS.text;
  ctx.strokeStyle = COLORS.grid;
  ctx.textAlign = "center"; ctx.textBaseline = "top";
  for (const v of ticks(view.x0, view.x1, Math.max(2, Math.floor((w - L) / 70)))) {
    ctx.beginPath(); ctx.moveTo(X(v), T); ctx.lineTo(X(v), ht - B); ctx.stroke();
    ctx.fillText(tickLabel(v), X(v), ht - B + 3);
  }
  ctx.textAlign = "right"; ctx.textBaseline = "middle";
  for (const v of yt) {
    ctx.beginPath(); ctx.moveTo(L, Y(v)); ctx.lineTo(w - R, Y(v)); ctx.stroke();
    ctx.fillText(tickLabel(v), L - 4, Y(v));
  }
  ctx.strokeStyle = "#999"; ctx.strokeRect(L, T, w - L - R, ht - T - B);
  ctx.textAlign = "center"; ctx.textBaseline = "bottom";
  ctx.fillText(xTitle, L + (w - L - R) / 2, ht - 1);
  ctx.save(); ctx.translate(11, T + (ht - T - B) / 2); ctx.rotate(-Math.PI / 2);
  ctx.textBaseline = "middle"; ctx.fillText(yTitle, 0, 0); ctx.restore();
  return { X, Y, L, R, T, B };
}

export function clip(v) { return Math.max(-1e5, Math.min(1e5, v)); }

const STACK_PX = 5;  // markers closer than this (px) are drawn as one stack of nested rings
// where a PID label may go, tried in turn: (dx, dy) in label half-widths and rows from the handle
const LABEL_SPOTS = [[0, -2], [0, -3], [-1, -2], [1, -2], [0, 1], [-1, 1], [1, 1], [-1.6, -1], [1.6, -1], [0, -4], [0, 2], [-2, -3], [2, -3], [0, -5], [0, 3]];

function markerRadius(kind, size) { // half the side of the square the marker covers (px)
  if (kind === "star") return 1.3 * size + 1;
  if (kind === "dot") return size + 2.5;
  return size + 1;
}

export function marker(ctx, kind, x, y, color, size = 5, ring = false) {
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

export function locusView(res) {
  const pts = [...res.open_loop_poles, ...res.open_loop_zeros, ...res.closed_loop_poles,
    res.design_pole, [res.design_pole[0], -res.design_pole[1]]].filter(isFiniteC);
  const re = pts.map((p) => p[0]), im = pts.map((p) => Math.abs(p[1]));
  const lo = Math.min(...re, 2 * res.design_pole[0]), hi = Math.max(...re, 0);
  const span = Math.max(hi - lo, 1);
  const ym = 1.15 * Math.max(...im, 1.6 * Math.abs(res.design_pole[1]), 0.3 * span);
  return { x0: lo - 0.25 * span, x1: hi + 0.25 * span, y0: -ym, y1: ym, pts };
}

// ------------------------------------------------------------------ the locus panel

// the requirement region of the s-plane: Re <= sigmaMax and damping >= zetaMin (f: a frame's maps)
export function drawRegion(ctx, f, view, zetaMin, sigmaMax) {
  const { X, Y } = f;
  const slope = Math.tan(Math.acos(Math.min(Math.max(zetaMin, 0), 1)));
  const xs = sigmaMax, xl = Math.min(view.x0 - 10 * (view.x1 - view.x0), xs);
  ctx.fillStyle = COLORS.region;
  ctx.beginPath();
  ctx.moveTo(X(xs), Y(slope * Math.abs(xs))); ctx.lineTo(X(xl), Y(slope * Math.abs(xl)));
  ctx.lineTo(X(xl), Y(-slope * Math.abs(xl))); ctx.lineTo(X(xs), Y(-slope * Math.abs(xs))); ctx.closePath(); ctx.fill();
}

// the locus's branches (a segment longer than diag px is a pass through infinity: not drawn)
export function drawBranches(ctx, f, branches, diag) {
  const { X, Y } = f;
  branches.forEach((br, j) => {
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
}

export function drawLocusPanel(canvas, res, view, dragging) {
  const [ctx, w, h2] = setupCanvas(canvas);
  const want = locusView(res);
  if (!view) view = want;
  else {
    const mx = 0.04 * (view.x1 - view.x0), my = 0.04 * view.y1;
    const contains = want.pts.every((p) => p[0] >= view.x0 + mx && p[0] <= view.x1 - mx && Math.abs(p[1]) <= view.y1 - my);
    const union = { x0: Math.min(view.x0, want.x0), x1: Math.max(view.x1, want.x1), y0: Math.min(view.y0, want.y0), y1: Math.max(view.y1, want.y1) };
    if (dragging) { if (!contains) view = union; }
    else if (!contains || (want.x1 - want.x0) < 0.35 * (view.x1 - view.x0) || want.y1 < 0.35 * view.y1) view = want;
  }
  const f = frame(ctx, w, h2, view, "real part (1/s)", "imaginary part (rad/s)");
  const { X, Y } = f;
  ctx.save();
  ctx.beginPath(); ctx.rect(f.L, f.T, w - f.L - f.R, h2 - f.T - f.B); ctx.clip();
  ctx.strokeStyle = COLORS.axis; ctx.lineWidth = 1;
  ctx.beginPath(); ctx.moveTo(X(0), f.T); ctx.lineTo(X(0), h2 - f.B); ctx.moveTo(f.L, Y(0)); ctx.lineTo(w - f.R, Y(0)); ctx.stroke();
  drawRegion(ctx, f, view, res.zeta_min, res.sigma_max);
  drawBranches(ctx, f, res.locus.branches, Math.hypot(w, h2));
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
  return { view, frame: { ...f, view: { ...view }, w, h: h2, markers: drawn, labels }, note };
}

// ------------------------------------------------------------------ the step-response panel

// a response y(t) as a line (steps: held between samples, as a zero-order hold); a non-finite sample breaks it
export function drawTrace(ctx, X, Y, t, y, color, steps, width) {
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
}

export function drawStepPanel(canvas, res, stepView) {
  const [ctx, w, h2] = setupCanvas(canvas);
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
  const line = (t, y, color, steps, width) => drawTrace(ctx, X, Y, t, y, color, steps, width);
  line(res.sampled.t, res.sampled.y, COLORS.sampled, true, 1.3);
  line(res.t, res.y, COLORS.step, false, 2);
  if (Number.isFinite(res.settling_time) && res.settling_time > 0) {
    ctx.strokeStyle = COLORS.step; ctx.setLineDash([2, 3]);
    ctx.beginPath(); ctx.moveTo(X(res.settling_time), T); ctx.lineTo(X(res.settling_time), h2 - B); ctx.stroke(); ctx.setLineDash([]);
  }
  ctx.restore();
  return stepView;
}
