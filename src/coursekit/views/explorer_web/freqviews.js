// coursekit design studio, freqviews: the canvas drawing of the loop's Bode and Nyquist plots
// (frequency.js's results), no state of their own and no controls, in views.js's look:
//
// - drawBodePanel(canvas, bode, margins, req, view): |L| (dB) over the phase (deg), one log-w axis;
//   the gain crossover, the phase margin (an arrow from the -180 deg line to the phase at wgc) and
//   both gain margins (arrows from |L| at the phase crossover to 0 dB) marked and labelled, the
//   requirements req = {pm_min_deg, wc_min, wc_max} shaded (a bound missing or NaN is not drawn).
//   view: the axes of the last frame (null at the start; kept while the data stay inside it).
//   Returns {view, frame}: frame maps data to pixels (X(w), Ymag(db), Yphase(deg)), holds the two
//   plot rectangles (mag, phase: {x0, x1, y0, y1} in px), the label and marker boxes drawn;
// - gainFromMagDrag(frame, y0, y1): the gain factor a vertical drag of the magnitude curve from
//   pixel y0 to y1 asks for (up is more gain), pure;
// - drawNyquistPanel(canvas, nyq, view): the curve for w > 0 (solid) and w < 0 (dashed), arrows
//   along the contour's direction, the detours' images in their own colour, -1 marked, and the
//   criterion written on the plot ("P = 1, N = -1, Z = N + P = 0: stable", or why it is
//   undefined). Linear axes when the curve stays within FV_LINEAR_MAX of the origin, else a
//   compressed radius (|L| kept up to 1, 1 + log10 |L| beyond: rings at 10, 100, ...). Returns
//   {view, frame} (frame.toPx([re, im]) -> [x, y], the plot rectangle, label and marker boxes); with
//   req (the studio's requirements) the arc of the unit circle within pm_min_deg of -1, where a gain
//   crossover would miss the phase-margin requirement, is shaded;
// - bodeView(bode, margins), nyquistView(nyq): the axes each result wants (pure, for the tests).

import { fmt } from "./numerics.js";
import { ticks, setupCanvas, tickLabel } from "./canvas.js";
import { COLORS, marker, clip } from "./views.js";

const FV_FONT = "11px system-ui,sans-serif";
const FV_BOLD = "bold 11px system-ui,sans-serif";
const FV_PM = "#c2185b", FV_GM = "#00796b", FV_GM_LOW = "#6a1b9a", FV_BAD = "rgba(214,39,40,0.10)";
const FV_LINEAR_MAX = 20;     // |L| beyond this: the Nyquist plot compresses the radius
const FV_LOG_CAP = 1e4;       // the compressed Nyquist plot ends at this |L|
const FV_DB_LIMIT = 160;      // the magnitude axis spans at most this many dB
// where a label may go, tried in turn: (dx, dy) from its anchor in units of its width and height
const FV_SPOTS = [[0.15, -1.3], [-1.15, -1.3], [0.15, 0.3], [-1.15, 0.3], [-0.5, -1.6], [-0.5, 0.6], [0.4, -2.6],
  [-1.4, -2.6], [0.4, 1.6], [-1.4, 1.6], [1.2, -0.5], [-2.2, -0.5], [-0.5, -3], [-0.5, 2], [1.5, -2], [-2.5, -2], [1.5, 1], [-2.5, 1]];

// ------------------------------------------------------------------ shared pieces

function fvOverlap(a, b) {
  return Math.max(0, Math.min(a.x1, b.x1) - Math.max(a.x0, b.x0)) * Math.max(0, Math.min(a.y1, b.y1) - Math.max(a.y0, b.y0));
}

function fvInside(b, r) { return b.x0 >= r.x0 && b.x1 <= r.x1 && b.y0 >= r.y0 && b.y1 <= r.y1; }

function fvPlace(ctx, text, ax, ay, rect, taken, color, plot) {
  // a label near (ax, ay): the first spot inside rect that overlaps nothing taken (else the least bad)
  ctx.font = FV_BOLD;
  const tw = ctx.measureText(text).width + 4, th = 14;
  let best = null, bestCost = Infinity;
  for (const [dx, dy] of FV_SPOTS) {
    const x0 = ax + dx * tw, y0 = ay + dy * th;
    const box = { x0, x1: x0 + tw, y0, y1: y0 + th };
    let cost = fvInside(box, rect) ? 0 : 1e6;
    for (const t of taken) cost += fvOverlap(box, t) * (t.label ? 10 : 1);
    if (cost < bestCost) { bestCost = cost; best = box; }
    if (cost === 0) break;
  }
  ctx.fillStyle = "rgba(255,255,255,0.85)";
  ctx.fillRect(best.x0, best.y0, best.x1 - best.x0, best.y1 - best.y0);
  ctx.fillStyle = color; ctx.textAlign = "left"; ctx.textBaseline = "middle";
  ctx.fillText(text, best.x0 + 2, (best.y0 + best.y1) / 2);
  const out = { text, plot, label: true, ...best };
  taken.push(out);
  return out;
}

function fvArrow(ctx, x0, y0, x1, y1, color, head = 6) {
  ctx.strokeStyle = color; ctx.fillStyle = color; ctx.lineWidth = 2;
  ctx.beginPath(); ctx.moveTo(x0, y0); ctx.lineTo(x1, y1); ctx.stroke();
  const a = Math.atan2(y1 - y0, x1 - x0), len = Math.hypot(x1 - x0, y1 - y0);
  if (len < 2) return;
  const h = Math.min(head, 0.6 * len);
  ctx.beginPath(); ctx.moveTo(x1, y1);
  ctx.lineTo(x1 - h * Math.cos(a - 0.45), y1 - h * Math.sin(a - 0.45));
  ctx.lineTo(x1 - h * Math.cos(a + 0.45), y1 - h * Math.sin(a + 0.45));
  ctx.closePath(); ctx.fill();
}

function fvLine(ctx, xs, ys, color, width, dash) {
  ctx.strokeStyle = color; ctx.lineWidth = width; ctx.setLineDash(dash || []);
  ctx.beginPath();
  let pen = false;
  for (let i = 0; i < xs.length; i++) {
    if (!Number.isFinite(xs[i]) || !Number.isFinite(ys[i])) { pen = false; continue; }
    const x = clip(xs[i]), y = clip(ys[i]);
    if (pen) ctx.lineTo(x, y); else ctx.moveTo(x, y);
    pen = true;
  }
  ctx.stroke(); ctx.setLineDash([]);
}

function fvInterp(bode, key, w) { // key along the curve at w (linear in log w), NaN outside
  const ws = bode.w;
  for (let i = 0; i < ws.length; i++) {
    if (ws[i] === w) return bode[key][i];
    if (i > 0 && ws[i - 1] < w && w < ws[i]) {
      const a = Math.log(ws[i - 1]), b = Math.log(ws[i]), f = (Math.log(w) - a) / (b - a);
      return bode[key][i - 1] + f * (bode[key][i] - bode[key][i - 1]);
    }
  }
  return NaN;
}

function fvPhaseTicks(lo, hi, n) {
  const span = hi - lo;
  let st = 360;
  for (const s of [15, 30, 45, 90, 180, 360]) if (span / s <= n) { st = s; break; }
  const out = [];
  for (let v = Math.ceil(lo / st) * st; v <= hi + 1e-9; v += st) out.push(v);
  return out;
}

const fvOk = (v) => typeof v === "number" && Number.isFinite(v);

// ------------------------------------------------------------------ Bode

function fvPmRef(bode, margins) { // the -180 + 360 k line the phase margin is measured from, and the phase at wgc
  if (margins && fvOk(margins.wgc) && fvOk(margins.pm_deg)) {
    const ph = fvInterp(bode, "phase_deg", margins.wgc);
    if (fvOk(ph)) return { ref: ph - margins.pm_deg, ph };
  }
  const ps = bode.phase_deg.filter(fvOk);
  const mid = ps.length ? (Math.min(...ps) + Math.max(...ps)) / 2 : -180;
  return { ref: -180 + 360 * Math.round((mid + 180) / 360), ph: NaN };
}

export function bodeView(bode, margins) {
  if (!bode || !Array.isArray(bode.w) || !bode.w.length) throw new Error("bode must be a freqResp result with frequencies w");
  const ws = bode.w.filter((v) => v > 0 && Number.isFinite(v));
  if (!ws.length) throw new Error("bode.w must hold a positive frequency");
  const marks = margins ? [margins.wgc, margins.wpc_upper, margins.wpc_lower].filter((v) => fvOk(v) && v > 0) : [];
  const x0 = Math.log10(Math.min(...ws, ...marks.map((v) => v / 1.5))), x1 = Math.log10(Math.max(...ws, ...marks.map((v) => v * 1.5)));
  const db = bode.mag_db.filter(fvOk);
  if (margins) for (const g of [margins.gm_upper, margins.gm_lower]) if (fvOk(g) && g > 0) db.push(-20 * Math.log10(g));
  let m0 = Math.min(0, ...db), m1 = Math.max(0, ...db);
  if (m1 - m0 > FV_DB_LIMIT) { // keep 0 dB and the crossovers: centre the window on 0 dB's side of the data
    const mid = Math.min(Math.max(0, m0 + FV_DB_LIMIT / 2), m1 - FV_DB_LIMIT / 2);
    m0 = mid - FV_DB_LIMIT / 2; m1 = mid + FV_DB_LIMIT / 2;
  }
  const padM = Math.max(3, 0.06 * (m1 - m0));
  m0 = 10 * Math.floor((m0 - padM) / 10); m1 = 10 * Math.ceil((m1 + padM) / 10);
  const { ref } = fvPmRef(bode, margins);
  const ps = bode.phase_deg.filter(fvOk);
  let p0 = Math.min(ref, ...ps), p1 = Math.max(ref, ...ps);
  if (margins && fvOk(margins.pm_deg)) p1 = Math.max(p1, ref + margins.pm_deg);
  const padP = Math.max(10, 0.06 * (p1 - p0));
  p0 = 45 * Math.floor((p0 - padP) / 45); p1 = 45 * Math.ceil((p1 + padP) / 45);
  return { x0, x1, m0, m1, p0, p1 };
}

export function gainFromMagDrag(fr, y0, y1) {
  if (!fr || !fr.mag || !fr.view) throw new Error("frame must be the frame drawBodePanel returned");
  if (!fvOk(y0)) throw new Error(`y0 must be a finite pixel coordinate, got ${y0}`);
  if (!fvOk(y1)) throw new Error(`y1 must be a finite pixel coordinate, got ${y1}`);
  const dbPerPx = (fr.view.m1 - fr.view.m0) / (fr.mag.y1 - fr.mag.y0);
  return Math.pow(10, (y0 - y1) * dbPerPx / 20);
}

export function drawBodePanel(canvas, bode, margins, req, view) {
  const [ctx, w, h] = setupCanvas(canvas);
  const want = bodeView(bode, margins);
  if (!view) view = want;
  else {
    const inside = want.m0 >= view.m0 && want.m1 <= view.m1 && want.p0 >= view.p0 && want.p1 <= view.p1;
    const shrunk = (want.m1 - want.m0) < 0.4 * (view.m1 - view.m0) || (want.p1 - want.p0) < 0.4 * (view.p1 - view.p0);
    view = inside && !shrunk ? { ...view, x0: want.x0, x1: want.x1 } : want;
  }
  ctx.font = FV_FONT;
  const compact = w < 520;
  const T = 8, B = 32, R = 8, GAP = 12;
  const hm = Math.max(40, Math.round(0.55 * (h - T - B - GAP)));
  const rowsM = Math.max(2, Math.floor(hm / 26)), rowsP = Math.max(2, Math.floor((h - T - B - GAP - hm) / 30));
  const mt = ticks(view.m0, view.m1, rowsM), pt = fvPhaseTicks(view.p0, view.p1, rowsP);
  const L = 24 + Math.max(16, ...[...mt, ...pt].map((v) => ctx.measureText(tickLabel(v)).width)) + 4;
  const mag = { x0: L, x1: w - R, y0: T, y1: T + hm };
  const phase = { x0: L, x1: w - R, y0: T + hm + GAP, y1: h - B };
  const X = (v) => L + (Math.log10(v) - view.x0) / (view.x1 - view.x0) * (mag.x1 - mag.x0);
  const Ymag = (v) => mag.y0 + (view.m1 - v) / (view.m1 - view.m0) * (mag.y1 - mag.y0);
  const Yphase = (v) => phase.y0 + (view.p1 - v) / (view.p1 - view.p0) * (phase.y1 - phase.y0);
  // grids, tick labels, titles
  ctx.lineWidth = 1; ctx.fillStyle = COLORS.text;
  const decades = [];
  for (let k = Math.ceil(view.x0 - 1e-9); k <= view.x1 + 1e-9; k++) decades.push(k);
  const every = Math.max(1, Math.ceil(decades.length * 44 / (mag.x1 - mag.x0)));
  for (const k of decades) {
    for (const r of [mag, phase]) {
      ctx.strokeStyle = COLORS.grid; ctx.beginPath(); ctx.moveTo(X(10 ** k), r.y0); ctx.lineTo(X(10 ** k), r.y1); ctx.stroke();
    }
    if ((k - decades[0]) % every === 0) { // kept on the canvas at its edges
      const t = tickLabel(10 ** k), half = ctx.measureText(t).width / 2;
      ctx.textAlign = "center"; ctx.textBaseline = "top";
      ctx.fillText(t, Math.min(Math.max(X(10 ** k), half + 1), w - half - 1), phase.y1 + 3);
    }
  }
  if (decades.length <= 4) { // minor lines
    ctx.strokeStyle = "#f1f1f1";
    for (let k = Math.floor(view.x0); k <= view.x1; k++) for (let m = 2; m <= 9; m++) {
      const x = X(m * 10 ** k);
      if (x > mag.x0 && x < mag.x1) for (const r of [mag, phase]) { ctx.beginPath(); ctx.moveTo(x, r.y0); ctx.lineTo(x, r.y1); ctx.stroke(); }
    }
  }
  ctx.textAlign = "right"; ctx.textBaseline = "middle";
  for (const [vals, Y, r] of [[mt, Ymag, mag], [pt, Yphase, phase]]) {
    for (const v of vals) {
      ctx.strokeStyle = COLORS.grid; ctx.beginPath(); ctx.moveTo(r.x0, Y(v)); ctx.lineTo(r.x1, Y(v)); ctx.stroke();
      ctx.fillText(tickLabel(v), L - 4, Y(v));
    }
  }
  ctx.textAlign = "center"; ctx.textBaseline = "bottom";
  ctx.fillText("frequency ω (rad/s)", L + (mag.x1 - mag.x0) / 2, h - 1);
  for (const [t, r] of [["|L| (dB)", mag], ["phase (deg)", phase]]) {
    ctx.save(); ctx.translate(11, (r.y0 + r.y1) / 2); ctx.rotate(-Math.PI / 2); ctx.textBaseline = "middle"; ctx.fillText(t, 0, 0); ctx.restore();
  }
  const { ref } = fvPmRef(bode, margins);
  // requirements
  req = req || {};
  const wcLo = fvOk(req.wc_min) && req.wc_min > 0 ? req.wc_min : null, wcHi = fvOk(req.wc_max) && req.wc_max > 0 ? req.wc_max : null;
  for (const r of [mag, phase]) {
    ctx.save(); ctx.beginPath(); ctx.rect(r.x0, r.y0, r.x1 - r.x0, r.y1 - r.y0); ctx.clip();
    if (wcLo !== null || wcHi !== null) {
      const xa = wcLo !== null ? clip(X(wcLo)) : r.x0, xb = wcHi !== null ? clip(X(wcHi)) : r.x1;
      ctx.fillStyle = COLORS.region; ctx.fillRect(xa, r.y0, xb - xa, r.y1 - r.y0);
    }
    if (r === phase && fvOk(req.pm_min_deg)) {
      ctx.fillStyle = FV_BAD; ctx.fillRect(r.x0, Yphase(ref + req.pm_min_deg), r.x1 - r.x0, Yphase(ref) - Yphase(ref + req.pm_min_deg));
    }
    ctx.restore();
  }
  // reference lines and the curves
  ctx.save(); ctx.beginPath(); ctx.rect(mag.x0, mag.y0, mag.x1 - mag.x0, phase.y1 - mag.y0); ctx.clip();
  const xs = bode.w.map((v) => (v > 0 ? X(v) : NaN));
  fvLine(ctx, [mag.x0, mag.x1], [Ymag(0), Ymag(0)], COLORS.axis, 1, [4, 3]);
  fvLine(ctx, [phase.x0, phase.x1], [Yphase(ref), Yphase(ref)], COLORS.axis, 1, [4, 3]);
  ctx.save(); ctx.beginPath(); ctx.rect(mag.x0, mag.y0, mag.x1 - mag.x0, mag.y1 - mag.y0); ctx.clip();
  fvLine(ctx, xs, bode.mag_db.map((v) => (Number.isFinite(v) ? Ymag(v) : NaN)), COLORS.step, 2);
  ctx.restore();
  ctx.save(); ctx.beginPath(); ctx.rect(phase.x0, phase.y0, phase.x1 - phase.x0, phase.y1 - phase.y0); ctx.clip();
  fvLine(ctx, xs, bode.phase_deg.map((v) => (Number.isFinite(v) ? Yphase(v) : NaN)), COLORS.step, 2);
  ctx.restore();
  // the margins: markers first (their boxes), then the labels where they overlap nothing
  const markers = [], todo = [];
  const mark = (kind, plot, x, y, color, shape = "dot", size = 3.5) => {
    marker(ctx, shape, x, y, color, size);
    const r = size + 2.5;
    const box = { kind, plot, x0: x - r, x1: x + r, y0: y - r, y1: y + r };
    markers.push(box);
    return box;
  };
  const guide = (x, color) => fvLine(ctx, [x, x], [mag.y0, phase.y1], color, 1, [2, 3]);
  if (margins && fvOk(margins.wgc)) {
    const x = X(margins.wgc);
    guide(x, FV_PM);
    const yp = Yphase(ref + margins.pm_deg);
    fvArrow(ctx, x, Yphase(ref), x, yp, FV_PM);
    markers.push({ kind: "phase margin", plot: "phase", x0: x - 4, x1: x + 4, y0: Math.min(yp, Yphase(ref)) - 4, y1: Math.max(yp, Yphase(ref)) + 4 });
    mark("gain crossover", "mag", x, Ymag(0), FV_PM);
    todo.push([compact ? `ωc ${fmt(margins.wgc, 3)}` : `ωc = ${fmt(margins.wgc, 3)} rad/s`, x, Ymag(0), mag, FV_PM, "mag"]);
    todo.push([compact ? `PM ${fmt(margins.pm_deg, 3)}°` : `PM = ${fmt(margins.pm_deg, 3)}°`, x, (yp + Yphase(ref)) / 2, phase, FV_PM, "phase"]);
  }
  for (const [g, wpc, kind, color, name] of [[margins && margins.gm_upper, margins && margins.wpc_upper, "gain margin", FV_GM, "GM"],
    [margins && margins.gm_lower, margins && margins.wpc_lower, "lower gain margin", FV_GM_LOW, compact ? "GM↓" : "lower GM"]]) {
    if (!fvOk(g) || !(g > 0) || !fvOk(wpc)) continue;
    const x = wpc > 0 ? X(wpc) : mag.x0 + 5;   // w = 0: at the left edge
    const db = -20 * Math.log10(g);
    guide(x, color);
    fvArrow(ctx, x, Ymag(db), x, Ymag(0), color);
    markers.push({ kind, plot: "mag", x0: x - 4, x1: x + 4, y0: Math.min(Ymag(db), Ymag(0)) - 4, y1: Math.max(Ymag(db), Ymag(0)) + 4 });
    const phx = wpc > 0 ? fvInterp(bode, "phase_deg", wpc) : NaN;
    if (fvOk(phx)) mark(`${kind} crossover`, "phase", x, Yphase(phx), color);
    const text = compact ? `${name} ${fmt(-db, 3)} dB` : `${name} = ${fmt(-db, 3)} dB (×${fmt(g, 3)})${wpc === 0 ? " at ω = 0" : ""}`;
    todo.push([text, x, (Ymag(db) + Ymag(0)) / 2, mag, color, "mag"]);
  }
  ctx.restore();
  const taken = markers.map((m) => ({ ...m }));
  const labels = todo.map(([text, x, y, rect, color, plot]) => fvPlace(ctx, text, x, y, rect, taken, color, plot));
  ctx.strokeStyle = "#999"; ctx.lineWidth = 1;
  for (const r of [mag, phase]) ctx.strokeRect(r.x0, r.y0, r.x1 - r.x0, r.y1 - r.y0);
  return { view, frame: { X, Ymag, Yphase, mag, phase, w, h, view: { ...view }, ref_deg: ref, labels, markers } };
}

// ------------------------------------------------------------------ Nyquist

function fvCompress(z, mode) { // the plotted point of L = z
  if (mode !== "log") return z;
  const r = Math.hypot(z[0], z[1]);
  if (r <= 1) return z;
  const rc = 1 + Math.log10(Math.min(r, FV_LOG_CAP));
  return [z[0] * rc / r, z[1] * rc / r];
}

export function nyquistView(nyq) {
  if (!nyq || !Array.isArray(nyq.curve) || !nyq.curve.length) throw new Error("nyq must be a nyquistCount result with a curve");
  const rmax = Math.max(...nyq.curve.map((z) => Math.hypot(z[0], z[1])).filter(Number.isFinite));
  const mode = rmax > FV_LINEAR_MAX ? "log" : "linear";
  const pts = nyq.curve.map((z) => fvCompress(z, mode)).filter((z) => Number.isFinite(z[0]) && Number.isFinite(z[1]));
  const xs = [...pts.map((z) => z[0]), -1, 0], ys = [...pts.map((z) => z[1]), 0];
  let x0 = Math.min(...xs), x1 = Math.max(...xs), y1 = Math.max(...ys.map(Math.abs));
  const span = Math.max(x1 - x0, 2 * y1, 1.2);
  x0 -= 0.08 * span; x1 += 0.08 * span; y1 = y1 + 0.08 * span;
  return { mode, x0, x1, y0: -y1, y1 };
}

function fvAxesLabel(v, mode) { // a tick of the compressed plot names the |L| it stands for
  if (mode !== "log" || Math.abs(v) <= 1) return tickLabel(v);
  return tickLabel(Math.sign(v) * Math.pow(10, Math.abs(v) - 1));
}

export function drawNyquistPanel(canvas, nyq, view, req = null) {
  const [ctx, w, h] = setupCanvas(canvas);
  const want = nyquistView(nyq);
  if (!view || view.mode !== want.mode || want.x0 < view.x0 || want.x1 > view.x1 || want.y1 > view.y1) view = want;
  const T = 8, B = 32, R = 8;
  ctx.font = FV_FONT;
  // equal scales on both axes: widen the shorter side of the view
  const L0 = 24 + Math.max(16, ctx.measureText(view.mode === "log" ? "-1e+04" : "-10.55").width) + 4;
  const pw = w - L0 - R, ph = h - T - B;
  let { x0, x1, y0, y1 } = view;
  const s = Math.max((x1 - x0) / pw, (y1 - y0) / ph);
  const cx = (x0 + x1) / 2, cy = (y0 + y1) / 2;
  x0 = cx - s * pw / 2; x1 = cx + s * pw / 2; y0 = cy - s * ph / 2; y1 = cy + s * ph / 2;
  const rect = { x0: L0, x1: w - R, y0: T, y1: h - B };
  const X = (v) => L0 + (v - x0) / s, Y = (v) => T + (y1 - v) / s;
  const toPx = (z) => { const c = fvCompress(z, view.mode); return [X(c[0]), Y(c[1])]; };
  // grid and ticks
  ctx.lineWidth = 1; ctx.fillStyle = COLORS.text; ctx.strokeStyle = COLORS.grid;
  const xt = ticks(x0, x1, Math.max(2, Math.floor(pw / 60))), yt = ticks(y0, y1, Math.max(2, Math.floor(ph / 40)));
  const logTicks = (lo, hi) => { const out = []; for (let v = Math.ceil(lo); v <= hi; v++) if (Math.abs(v) <= 1 + Math.log10(FV_LOG_CAP)) out.push(v); return out; };
  const xv = view.mode === "log" ? logTicks(x0, x1) : xt, yv = view.mode === "log" ? logTicks(y0, y1) : yt;
  ctx.textAlign = "center"; ctx.textBaseline = "top";
  let lastRight = -Infinity;   // a tick label that would touch the previous one is left out
  for (const v of xv) {
    ctx.beginPath(); ctx.moveTo(X(v), rect.y0); ctx.lineTo(X(v), rect.y1); ctx.stroke();
    const t = fvAxesLabel(v, view.mode), half = ctx.measureText(t).width / 2;
    if (X(v) - half > lastRight + 6) { ctx.fillText(t, X(v), rect.y1 + 3); lastRight = X(v) + half; }
  }
  ctx.textAlign = "right"; ctx.textBaseline = "middle";
  let lastTop = Infinity;
  for (const v of yv) {
    ctx.beginPath(); ctx.moveTo(rect.x0, Y(v)); ctx.lineTo(rect.x1, Y(v)); ctx.stroke();
    if (Y(v) + 7 < lastTop - 2) { ctx.fillText(fvAxesLabel(v, view.mode), L0 - 4, Y(v)); lastTop = Y(v) - 7; }
  }
  ctx.textAlign = "center"; ctx.textBaseline = "bottom";
  ctx.fillText(view.mode === "log" ? "Re L (radius compressed beyond |L| = 1)" : "Re L", L0 + pw / 2, h - 1);
  ctx.save(); ctx.translate(11, T + ph / 2); ctx.rotate(-Math.PI / 2); ctx.textBaseline = "middle"; ctx.fillText("Im L", 0, 0); ctx.restore();
  ctx.save(); ctx.beginPath(); ctx.rect(rect.x0, rect.y0, pw, ph); ctx.clip();
  ctx.strokeStyle = COLORS.axis;
  ctx.beginPath(); ctx.moveTo(X(0), rect.y0); ctx.lineTo(X(0), rect.y1); ctx.moveTo(rect.x0, Y(0)); ctx.lineTo(rect.x1, Y(0)); ctx.stroke();
  // the unit circle, and the rings of the compressed radius
  ctx.setLineDash([4, 3]); ctx.beginPath(); ctx.arc(X(0), Y(0), 1 / s, 0, 2 * Math.PI); ctx.stroke(); ctx.setLineDash([]);
  // the phase-margin requirement: where the curve may not cross the unit circle (within pm_min_deg of -1)
  if (req && fvOk(req.pm_min_deg) && req.pm_min_deg > 0) {
    const pm = req.pm_min_deg * Math.PI / 180;
    ctx.fillStyle = "rgba(214,39,40,0.10)";
    ctx.beginPath(); ctx.moveTo(X(0), Y(0)); ctx.arc(X(0), Y(0), 1 / s, Math.PI - pm, Math.PI + pm); ctx.closePath(); ctx.fill();
    ctx.strokeStyle = "rgba(214,39,40,0.8)"; ctx.lineWidth = 3;
    ctx.beginPath(); ctx.arc(X(0), Y(0), 1 / s, Math.PI - pm, Math.PI + pm); ctx.stroke();
    ctx.lineWidth = 1; ctx.strokeStyle = COLORS.axis;
  }
  if (view.mode === "log") {
    ctx.strokeStyle = "#eeeeee";
    for (let k = 2; k <= 1 + Math.log10(FV_LOG_CAP); k++) { ctx.beginPath(); ctx.arc(X(0), Y(0), k / s, 0, 2 * Math.PI); ctx.stroke(); }
  }
  // the curve: w < 0 dashed, w > 0 solid, the detours' images in their own colour
  const px = nyq.curve.map(toPx);
  const half = nyq.upper;
  const segs = (from, to, dashed) => { // one path for each run of segments drawn alike (detour or not)
    let i = from + 1;
    while (i < to) {
      const det = !!(nyq.detour[i] && nyq.detour[i - 1]);
      ctx.strokeStyle = det ? COLORS.sampled : (dashed ? "rgba(31,119,180,0.55)" : COLORS.step);
      ctx.lineWidth = det ? 2.2 : 1.8; ctx.setLineDash(dashed && !det ? [5, 4] : []);
      let lx = clip(px[i - 1][0]), ly = clip(px[i - 1][1]);
      ctx.beginPath(); ctx.moveTo(lx, ly);
      while (i < to && !!(nyq.detour[i] && nyq.detour[i - 1]) === det) {
        const x = clip(px[i][0]), y = clip(px[i][1]);
        // a point within half a pixel of the last one drawn adds nothing to the line (the run's last always goes in)
        if (Math.abs(x - lx) + Math.abs(y - ly) >= 0.5 || i + 1 >= to) { ctx.lineTo(x, y); lx = x; ly = y; }
        i++;
      }
      ctx.stroke();
    }
    ctx.setLineDash([]);
  };
  segs(0, half, true);
  segs(half - 1, px.length, false);
  // arrows in the contour's direction, at a quarter, half and three quarters of each half's visible length
  const inRect = (p) => p[0] >= rect.x0 && p[0] <= rect.x1 && p[1] >= rect.y0 && p[1] <= rect.y1;
  const arrows = [];
  for (const [a, b, color] of [[0, half, "rgba(31,119,180,0.75)"], [half - 1, px.length, COLORS.step]]) {
    const lens = [0];
    for (let i = a + 1; i < b; i++) lens.push(lens[lens.length - 1] + (inRect(px[i]) && inRect(px[i - 1]) ? Math.hypot(px[i][0] - px[i - 1][0], px[i][1] - px[i - 1][1]) : 0));
    const total = lens[lens.length - 1];
    if (total < 20) continue;
    for (const f of [0.25, 0.5, 0.75]) {
      const k = lens.findIndex((v) => v >= f * total);
      const i = a + Math.max(1, k);
      const p = px[i], q = px[i - 1];
      if (!inRect(p) || !inRect(q) || Math.hypot(p[0] - q[0], p[1] - q[1]) < 1e-6) continue;
      const d = Math.hypot(p[0] - q[0], p[1] - q[1]);
      fvArrow(ctx, p[0] - 7 * (p[0] - q[0]) / d, p[1] - 7 * (p[1] - q[1]) / d, p[0] + 3 * (p[0] - q[0]) / d, p[1] + 3 * (p[1] - q[1]) / d, color, 7);
      arrows.push({ x0: p[0] - 8, x1: p[0] + 8, y0: p[1] - 8, y1: p[1] + 8, kind: "arrow" });
    }
  }
  // -1
  const m1 = toPx([-1, 0]);
  marker(ctx, "x", m1[0], m1[1], COLORS.pole, 5);
  const markers = [{ kind: "-1", x0: m1[0] - 6, x1: m1[0] + 6, y0: m1[1] - 6, y1: m1[1] + 6 }];
  ctx.restore();
  const taken = [...markers.map((m) => ({ ...m })), ...arrows];
  // the curve near -1 (within 40 px) counts as taken for the labels
  // (a point within a pixel of the last one kept adds nothing: the curve is sampled far finer than that near -1)
  let kept = null;
  for (const p of px) {
    if (!inRect(p) || (p[0] - m1[0]) ** 2 + (p[1] - m1[1]) ** 2 >= 1600) continue;
    if (kept && Math.abs(p[0] - kept[0]) < 1 && Math.abs(p[1] - kept[1]) < 1) continue;
    kept = p;
    taken.push({ x0: p[0] - 1, x1: p[0] + 1, y0: p[1] - 1, y1: p[1] + 1 });
  }
  const labels = [fvPlace(ctx, "−1", m1[0], m1[1], rect, taken, COLORS.pole, "nyquist")];
  // the criterion, on the plot, in the corner that covers the least of the curve
  const sign = (v) => (v < 0 ? `−${-v}` : `${v}`);
  let text;
  if (nyq.through_minus_one) {
    const at = (nyq.minus_one_at || []).filter(Number.isFinite).map((v) => fmt(v, 3));
    text = `The curve passes through −1${at.length ? ` at ω = ${at.join(", ")} rad/s` : " (at ω = ∞)"}: a closed-loop pole on the imaginary axis; P = ${nyq.P}, N and Z undefined`;
  } else {
    text = `P = ${nyq.P}, N = ${sign(nyq.N)}, Z = N + P = ${nyq.Z}: ${nyq.Z === 0 ? "stable" : `unstable (${nyq.Z} closed-loop pole${nyq.Z === 1 ? "" : "s"} in the right half-plane)`}`;
  }
  ctx.font = FV_BOLD;
  const maxW = pw - 12;
  const lines = [];
  for (const word of text.split(" ")) {
    const cur = lines.length ? `${lines[lines.length - 1]} ${word}` : word;
    if (lines.length && ctx.measureText(cur).width <= maxW) lines[lines.length - 1] = cur; else lines.push(word);
  }
  const tw = Math.max(...lines.map((l) => ctx.measureText(l).width)) + 8, th = 15 * lines.length + 4;
  let best = null, bestCost = Infinity;
  for (const [ax, ay] of [[0, 0], [1, 0], [0, 1], [1, 1]]) {
    const bx = ax ? rect.x1 - 4 - tw : rect.x0 + 4, by = ay ? rect.y1 - 4 - th : rect.y0 + 4;
    const box = { x0: bx, x1: bx + tw, y0: by, y1: by + th };
    let cost = 0;
    for (const t of taken) cost += fvOverlap(box, t) * (t.label || t.kind === "-1" ? 1e3 : 1);
    for (const p of px) if (p[0] >= box.x0 && p[0] <= box.x1 && p[1] >= box.y0 && p[1] <= box.y1) cost += 1;
    if (cost < bestCost) { bestCost = cost; best = box; }
  }
  ctx.fillStyle = "rgba(255,255,255,0.9)"; ctx.fillRect(best.x0, best.y0, tw, th);
  ctx.fillStyle = nyq.through_minus_one || nyq.Z !== 0 ? COLORS.pole : "#1b5e20";
  ctx.textAlign = "left"; ctx.textBaseline = "top";
  lines.forEach((l, i) => ctx.fillText(l, best.x0 + 4, best.y0 + 3 + 15 * i));
  labels.push({ text, plot: "nyquist", label: true, lines: lines.length, ...best });
  ctx.strokeStyle = "#999"; ctx.lineWidth = 1; ctx.strokeRect(rect.x0, rect.y0, pw, ph);
  return { view, frame: { X, Y, toPx, rect, w, h, scale: s, view: { ...view, x0, x1, y0, y1 }, labels, markers, arrows: arrows.length } };
}
