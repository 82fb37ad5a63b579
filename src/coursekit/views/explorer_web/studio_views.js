// coursekit design studio, two of its views: the root locus with the compensator's handles and the
// step response with the requirement envelope, drawn from one studioCompute() result
// (studio_loop.js); no state, no controls (studio_ui.js owns those; the Bode and Nyquist views
// are freqviews.js):
//
// - drawStudioLocus(canvas, res, view, dragging, selected): the s-plane with the requirement
//   region, the locus branches, the open-loop poles and the plant's zeros, the closed-loop poles,
//   the design pole, and the compensator's zeros (filled dots) and poles (ringed crosses) as
//   handles, the selected one ringed. Returns {view, frame}: frame has the pixel maps, the
//   handles' pixel positions (for hit tests) and the drawn boxes (for the overlap tests);
// - drawStudioStep(canvas, res, stepView): the continuous and the sampled step responses with
//   the requirement envelope (the overshoot ceiling, the settling band from the settling time
//   on). Returns {view, frame}.

import { cabs, isFiniteC } from "./numerics.js";
import { setupCanvas } from "./canvas.js";
import { COLORS, locusView, frame, marker, drawRegion, drawBranches, drawTrace } from "./views.js";

const HANDLE_R = 7;           // a compensator handle's radius (px)
const MATCH_RTOL = 1e-6;      // an open-loop zero this close to a compensator zero is that zero

function stMatchOut(list, z) { // list without the member nearest to z (within MATCH_RTOL)
  let j = -1, dj = Infinity;
  list.forEach((p, i) => { const d = Math.hypot(p[0] - z[0], p[1] - z[1]); if (d < dj) { dj = d; j = i; } });
  if (j >= 0 && dj <= MATCH_RTOL * Math.max(1, cabs(z))) list.splice(j, 1);
}

function stHandle(ctx, kind, x, y, color, selected) {
  ctx.lineWidth = 2;
  if (selected) { ctx.strokeStyle = "#000"; ctx.beginPath(); ctx.arc(x, y, HANDLE_R + 5, 0, 2 * Math.PI); ctx.stroke(); }
  ctx.beginPath(); ctx.arc(x, y, HANDLE_R, 0, 2 * Math.PI);
  if (kind === "zero") { ctx.fillStyle = color; ctx.fill(); ctx.strokeStyle = "#fff"; ctx.lineWidth = 1.5; ctx.stroke(); return; }
  ctx.fillStyle = "#fff"; ctx.fill(); ctx.strokeStyle = color; ctx.lineWidth = 2; ctx.stroke();
  const r = HANDLE_R * 0.6;
  ctx.beginPath(); ctx.moveTo(x - r, y - r); ctx.lineTo(x + r, y + r); ctx.moveTo(x - r, y + r); ctx.lineTo(x + r, y - r); ctx.stroke();
}

export function drawStudioLocus(canvas, res, view, dragging, selected = null) {
  const [ctx, w, h] = setupCanvas(canvas);
  const want = locusView({ ...res, closed_loop_poles: res.closed_loop_poles, open_loop_zeros: [...res.open_loop_zeros] });
  if (!view) view = want;
  else {
    const mx = 0.04 * (view.x1 - view.x0), my = 0.04 * view.y1;
    const inside = want.pts.every((p) => p[0] >= view.x0 + mx && p[0] <= view.x1 - mx && Math.abs(p[1]) <= view.y1 - my);
    if (dragging) { if (!inside) view = { x0: Math.min(view.x0, want.x0), x1: Math.max(view.x1, want.x1), y0: Math.min(view.y0, want.y0), y1: Math.max(view.y1, want.y1) }; }
    else if (!inside || (want.x1 - want.x0) < 0.35 * (view.x1 - view.x0) || want.y1 < 0.35 * view.y1) view = want;
  }
  const f = frame(ctx, w, h, view, "real part (1/s)", "imaginary part (rad/s)");
  const { X, Y } = f;
  ctx.save();
  ctx.beginPath(); ctx.rect(f.L, f.T, w - f.L - f.R, h - f.T - f.B); ctx.clip();
  ctx.strokeStyle = COLORS.axis; ctx.lineWidth = 1;
  ctx.beginPath(); ctx.moveTo(X(0), f.T); ctx.lineTo(X(0), h - f.B); ctx.moveTo(f.L, Y(0)); ctx.lineTo(w - f.R, Y(0)); ctx.stroke();
  drawRegion(ctx, f, view, res.zeta_min, res.sigma_max);
  drawBranches(ctx, f, res.locus.branches, Math.hypot(w, h));
  // the plant's own poles and zeros: the open loop's without the compensator's
  const plantPoles = [...res.open_loop_poles], plantZeros = [...res.open_loop_zeros];
  for (const p of res.compensator_poles) stMatchOut(plantPoles, p);
  for (const z of res.compensator_zeros) stMatchOut(plantZeros, z);
  const drawn = [];
  const box = (kind, x, y, r) => drawn.push({ kind, x0: x - r, x1: x + r, y0: y - r, y1: y + r });
  for (const p of plantPoles) if (isFiniteC(p)) { marker(ctx, "x", X(p[0]), Y(p[1]), COLORS.pole, 5); box("plant pole", X(p[0]), Y(p[1]), 6); }
  for (const z of plantZeros) if (isFiniteC(z)) { marker(ctx, "o", X(z[0]), Y(z[1]), COLORS.pole, 5); box("plant zero", X(z[0]), Y(z[1]), 6); }
  // the closed-loop poles: squares, and a hidden one as an outlined square (so the handle above it shows it)
  const hiddenLeft = res.hidden_poles.slice();
  for (const p of res.closed_loop_poles) {
    if (!isFiniteC(p)) continue;
    const j = hiddenLeft.findIndex((q) => Math.hypot(q[0] - p[0], q[1] - p[1]) <= 1e-6 * Math.max(1, cabs(p)));
    if (j >= 0) hiddenLeft.splice(j, 1);
    marker(ctx, "sq", X(p[0]), Y(p[1]), COLORS.cl, j >= 0 ? 9 : 4.5, j >= 0);
    box(j >= 0 ? "closed-loop pole (hidden)" : "closed-loop pole", X(p[0]), Y(p[1]), j >= 0 ? 10 : 5.5);
  }
  // the design pole, as a ring around a star so the closed-loop squares on it do not hide it
  for (const s of [1, -1]) {
    const x = X(res.design_pole[0]), y = Y(s * res.design_pole[1]);
    ctx.strokeStyle = "#000"; ctx.lineWidth = 1.2; ctx.beginPath(); ctx.arc(x, y, 10, 0, 2 * Math.PI); ctx.stroke();
    marker(ctx, "star", x, y, "#000", 4);
    box("design pole", x, y, 10);
  }
  // the handles: every member of the compensator's roots (a pair's lower member too, not draggable)
  const handles = [];
  const comp = res.compensator;
  for (const [kind, list, color] of [["zero", comp.zeros, COLORS.pd], ["pole", comp.poles, COLORS.pi]]) {
    list.forEach((r, index) => {
      const members = r[1] > 0 ? [[r[0], r[1]], [r[0], -r[1]]] : [[r[0], 0]];
      members.forEach((m, k) => {
        const x = X(m[0]), y = Y(m[1]);
        const sel = selected && selected.kind === kind && selected.index === index;
        stHandle(ctx, kind, x, y, color, sel);
        box(`compensator ${kind}`, x, y, HANDLE_R + 1);
        handles.push({ kind, index, upper: k === 0, x, y });
      });
    });
  }
  ctx.restore();
  return { view, frame: { ...f, view: { ...view }, w, h, handles, markers: drawn } };
}

export function drawStudioStep(canvas, res, stepView) {
  const [ctx, w, h] = setupCanvas(canvas);
  const req = res.requirements;
  const ceiling = 1 + req.overshoot_pct / 100;
  const bounded = (y, ok) => y.filter(Number.isFinite).map((v) => (ok ? v : Math.max(-5, Math.min(5, v))));
  const s = res.sampled;
  const ys = [...bounded(res.y, res.io_stable), ...(s && s.stable ? bounded(s.y, true) : [])];
  let lo = 0, hi = Math.max(1, ceiling);
  if (ys.length) { lo = Math.min(0, Math.min(...ys)); hi = Math.max(hi, Math.max(...ys)); }
  const pad = 0.08 * (hi - lo);
  const want = { y0: lo - pad, y1: hi + pad };
  if (!stepView || want.y0 < stepView.y0 || want.y1 > stepView.y1 || (want.y1 - want.y0) < 0.35 * (stepView.y1 - stepView.y0)) stepView = want;
  const tEnd = res.t[res.t.length - 1];
  const v = { x0: 0, x1: tEnd, y0: stepView.y0, y1: stepView.y1 };
  const f = frame(ctx, w, h, v, "time t (s)", "output y / reference");
  const { X, Y, L, R, T, B } = f;
  ctx.save();
  ctx.beginPath(); ctx.rect(L, T, w - L - R, h - T - B); ctx.clip();
  // the envelope: above the ceiling is out, and after the settling time outside the 2 % band is out
  const ts = Math.min(req.settling_time, tEnd);
  ctx.fillStyle = "rgba(214,39,40,0.10)";
  ctx.fillRect(L, T, w - L - R, Y(ceiling) - T);
  if (req.settling_time < tEnd) {
    ctx.fillRect(X(ts), Y(ceiling), w - R - X(ts), Y(1.02) - Y(ceiling));
    ctx.fillRect(X(ts), Y(0.98), w - R - X(ts), h - B - Y(0.98));
  }
  ctx.fillStyle = "rgba(46,160,67,0.16)";
  ctx.fillRect(X(ts), Y(1.02), w - R - X(ts), Y(0.98) - Y(1.02));
  ctx.strokeStyle = "#b22"; ctx.setLineDash([5, 3]); ctx.lineWidth = 1;
  ctx.beginPath(); ctx.moveTo(L, Y(ceiling)); ctx.lineTo(w - R, Y(ceiling)); ctx.stroke();
  ctx.beginPath(); ctx.moveTo(X(ts), T); ctx.lineTo(X(ts), h - B); ctx.stroke();
  ctx.strokeStyle = "#777"; ctx.setLineDash([4, 3]);
  ctx.beginPath(); ctx.moveTo(L, Y(1)); ctx.lineTo(w - R, Y(1)); ctx.stroke(); ctx.setLineDash([]);
  const line = (t, y, color, steps, width) => drawTrace(ctx, X, Y, t, y, color, steps, width);
  if (s) line(s.t, s.y, COLORS.sampled, true, 1.3);
  line(res.t, res.y, COLORS.step, false, 2);
  ctx.restore();
  return { view: stepView, frame: { ...f, w, h, ceiling_y: Y(ceiling), settling_x: X(ts) } };
}
