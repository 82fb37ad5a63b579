// coursekit twin explorer, the views: the canvas drawings of one twin.js run, with no state of their
// own and no controls (twin_ui.js owns those):
//
// - drawRobot(canvas, drawing, res, k, push): the robot seen from the side at tick k, to scale (the
//   chassis an L x H plate centred l above the axle, the wheel of radius R rolling on a ticked
//   floor; drawing = {R, H, L, l} from coursekit), the view following the robot when the run
//   covers more floor than fits; a push arrow while the push acts; a caption with the tick's time,
//   tilt, place and whether the motors are driven;
// - drawTraces(canvas, spec): a time plot of some series with the run's events (engage, stop,
//   fall) as vertical lines, the push as a band, reference lines and a cursor at one time;
// - TWIN_COLORS (the legends use them too). Returns of the draw calls: their pixel maps (tests).
//
// The canvas set-up and the axis ticks are the explorer's (../explorer_web/canvas.js).

import { setupCanvas, niceStep, ticks, tickLabel } from "../explorer_web/canvas.js";

export const TWIN_COLORS = { tilt: "#1f4e8c", estimate: "#e65100", target: "#6a6a6a", speed: "#2e7d32",
  command: "#8e24aa", engage: "#2e7d32", stop: "#c77700", fall: "#b00020", push: "rgba(198,40,40,0.12)",
  limit: "#9e9e9e", grid: "#e4e4e4", text: "#333", cursor: "#555" };

// ------------------------------------------------------------------ the robot, side view

function floorView(drawing, res, w, h) {
  // the scale (px per m), the camera's range and the floor's place, for the whole run
  const { R, H, l } = drawing, reach = l + H / 2 + R, top = R + l + H / 2;
  let lo = Infinity, hi = -Infinity;
  for (const x of res.x) if (Number.isFinite(x)) { lo = Math.min(lo, x); hi = Math.max(hi, x); }
  if (!(hi >= lo)) { lo = 0; hi = 0; }
  const wanted = Math.max(hi - lo + 2 * reach, 4 * H), span = Math.min(wanted, 10 * H);
  const s = Math.min(w / span, (h - 34) / (1.2 * top));
  const half = w / (2 * s);
  const cam = wanted > span ? [lo - reach + half, hi + reach - half] : [(lo + hi) / 2, (lo + hi) / 2];
  if (cam[1] < cam[0]) cam[0] = cam[1] = (lo + hi) / 2;
  return { s, cam, floor: h - 22, half };
}

/** The robot at tick k of res; push: the config's push (or null). Returns {s, cx, floor, axle} (null before layout). */
export function drawRobot(canvas, drawing, res, k, push) {
  const [ctx, w, h] = setupCanvas(canvas);
  if (w < 60 || h < 60) return null;      // not laid out yet (a notebook output being built): nothing to draw
  const { R, H, L, l } = drawing;
  const fv = floorView(drawing, res, w, h), s = fv.s;
  const i = Math.max(0, Math.min(res.n - 1, k));
  const x = Number.isFinite(res.x[i]) ? res.x[i] : 0, tilt = res.tilt[i], t = res.t[i];
  const cx = Math.min(Math.max(x, fv.cam[0]), fv.cam[1]);
  const X = (m) => w / 2 + (m - cx) * s;
  ctx.fillStyle = "#fbfbf8"; ctx.fillRect(0, 0, w, h);
  // the floor and its marks
  ctx.strokeStyle = "#555"; ctx.lineWidth = 1.5;
  ctx.beginPath(); ctx.moveTo(0, fv.floor); ctx.lineTo(w, fv.floor); ctx.stroke();
  const st = niceStep(2 * fv.half, Math.max(2, Math.floor(w / 70)));
  ctx.font = "12px system-ui,sans-serif"; ctx.fillStyle = "#555"; ctx.textAlign = "center"; ctx.textBaseline = "top";
  ctx.lineWidth = 1; ctx.strokeStyle = "#777";
  for (let m = Math.ceil((cx - fv.half) / st) * st; m <= cx + fv.half + 1e-9; m += st) {
    ctx.beginPath(); ctx.moveTo(X(m), fv.floor); ctx.lineTo(X(m), fv.floor + 6); ctx.stroke();
    ctx.fillText(`${tickLabel(Math.abs(m) < 1e-12 ? 0 : m)} m`, X(m), fv.floor + 7);
  }
  const axle = [X(x), fv.floor - R * s];
  // the chassis, turned by the tilt about the axle (positive: the top leans towards +x)
  ctx.save();
  ctx.translate(axle[0], axle[1]);
  ctx.rotate(tilt * Math.PI / 180);
  ctx.fillStyle = "#8fb3d9"; ctx.strokeStyle = "#2f5f8f"; ctx.lineWidth = 1.5;
  ctx.beginPath(); ctx.rect(-L * s / 2, -(l + H / 2) * s, L * s, H * s); ctx.fill(); ctx.stroke();
  ctx.setLineDash([3, 2]); ctx.lineWidth = 1;
  ctx.beginPath(); ctx.moveTo(0, 0); ctx.lineTo(0, -(l + H / 2) * s); ctx.stroke(); ctx.setLineDash([]);
  ctx.fillStyle = "#c0392b"; ctx.beginPath(); ctx.arc(0, -l * s, 3.5, 0, 2 * Math.PI); ctx.fill();
  ctx.restore();
  // the wheel, turned by its angle to the ground, x / R (it rolls without slip)
  ctx.save();
  ctx.translate(axle[0], axle[1]);
  ctx.rotate(x / R);
  ctx.fillStyle = "rgba(221,221,221,0.85)"; ctx.strokeStyle = "#222"; ctx.lineWidth = 3;
  ctx.beginPath(); ctx.arc(0, 0, R * s, 0, 2 * Math.PI); ctx.fill(); ctx.stroke();
  ctx.strokeStyle = "#444"; ctx.lineWidth = 1.5;
  for (let a = 0; a < 6; a++) {
    ctx.beginPath(); ctx.moveTo(0, 0); ctx.lineTo(0.9 * R * s * Math.cos(a * Math.PI / 3), 0.9 * R * s * Math.sin(a * Math.PI / 3)); ctx.stroke();
  }
  ctx.fillStyle = "#e67e22"; ctx.beginPath(); ctx.arc(0.65 * R * s, 0, 3, 0, 2 * Math.PI); ctx.fill();
  ctx.restore();
  // the push, an arrow at the centre of mass while it acts
  const force = res.push_force[i];
  if (push && force !== 0) {
    const th = tilt * Math.PI / 180, px = axle[0] + Math.sin(th) * l * s, py = axle[1] - Math.cos(th) * l * s;
    const dir = Math.sign(force), len = 38;
    ctx.strokeStyle = TWIN_COLORS.fall; ctx.fillStyle = TWIN_COLORS.fall; ctx.lineWidth = 3;
    ctx.beginPath(); ctx.moveTo(px - dir * (len + 8), py); ctx.lineTo(px - dir * 10, py); ctx.stroke();
    ctx.beginPath(); ctx.moveTo(px - dir * 4, py); ctx.lineTo(px - dir * 14, py - 6); ctx.lineTo(px - dir * 14, py + 6); ctx.fill();
  }
  ctx.fillStyle = "#222"; ctx.textAlign = "left"; ctx.textBaseline = "top"; ctx.font = "13px system-ui,sans-serif";
  ctx.fillText(`t = ${t.toFixed(2)} s · tilt ${tilt.toFixed(1)}° · x ${x.toFixed(3)} m`, 6, 5);
  ctx.fillText(res.balancing[i] ? "motors driven" : "motors off", 6, 22);
  return { s, cx, floor: fv.floor, axle };
}

// ------------------------------------------------------------------ time plots

/**
 * A time plot. spec = {t, series: [{y, color, width, dash}], events: [{t, color}], band: [t0, t1] | null,
 * lines: [{y, color}], cursor: t | null, yTitle, xTitle}. Returns {X, Y, view, box} (null before layout).
 */
export function drawTraces(canvas, spec) {
  const [ctx, w, h] = setupCanvas(canvas);
  if (w < 60 || h < 60) return null;
  const t = spec.t, n = t.length;
  let y0 = Infinity, y1 = -Infinity;
  for (const sr of spec.series) for (const v of sr.y) if (Number.isFinite(v)) { y0 = Math.min(y0, v); y1 = Math.max(y1, v); }
  for (const ln of spec.lines || []) { y0 = Math.min(y0, ln.y); y1 = Math.max(y1, ln.y); }
  if (!(y1 >= y0)) { y0 = -1; y1 = 1; }
  if (y1 - y0 < 1e-9) { y0 -= 1; y1 += 1; }
  const pad = 0.06 * (y1 - y0);
  const view = { x0: 0, x1: n > 1 ? t[n - 1] + (t[1] - t[0]) : 1, y0: y0 - pad, y1: y1 + pad };
  ctx.font = "11px system-ui,sans-serif";
  const yt = ticks(view.y0, view.y1, Math.max(2, Math.floor((h - 40) / 36)));
  const Lm = 22 + Math.max(16, ...yt.map((v) => ctx.measureText(tickLabel(v)).width)), Rm = 8, Tm = 6, Bm = 30;
  const X = (v) => Lm + (v - view.x0) / (view.x1 - view.x0) * (w - Lm - Rm);
  const Y = (v) => Tm + (view.y1 - v) / (view.y1 - view.y0) * (h - Tm - Bm);
  if (spec.band) {
    ctx.fillStyle = TWIN_COLORS.push;
    ctx.fillRect(X(spec.band[0]), Tm, Math.max(2, X(spec.band[1]) - X(spec.band[0])), h - Tm - Bm);
  }
  ctx.lineWidth = 1; ctx.strokeStyle = TWIN_COLORS.grid; ctx.fillStyle = TWIN_COLORS.text;
  ctx.textAlign = "center"; ctx.textBaseline = "top";
  for (const v of ticks(view.x0, view.x1, Math.max(2, Math.floor((w - Lm) / 60)))) {
    ctx.beginPath(); ctx.moveTo(X(v), Tm); ctx.lineTo(X(v), h - Bm); ctx.stroke();
    ctx.fillText(tickLabel(v), X(v), h - Bm + 3);
  }
  ctx.textAlign = "right"; ctx.textBaseline = "middle";
  for (const v of yt) {
    ctx.beginPath(); ctx.moveTo(Lm, Y(v)); ctx.lineTo(w - Rm, Y(v)); ctx.stroke();
    ctx.fillText(tickLabel(v), Lm - 4, Y(v));
  }
  ctx.strokeStyle = "#999"; ctx.strokeRect(Lm, Tm, w - Lm - Rm, h - Tm - Bm);
  ctx.textAlign = "center"; ctx.textBaseline = "bottom";
  ctx.fillText(spec.xTitle || "t (s)", Lm + (w - Lm - Rm) / 2, h - 1);
  ctx.save(); ctx.translate(10, Tm + (h - Tm - Bm) / 2); ctx.rotate(-Math.PI / 2);
  ctx.textBaseline = "middle"; ctx.fillText(spec.yTitle || "", 0, 0); ctx.restore();
  ctx.save();
  ctx.beginPath(); ctx.rect(Lm, Tm, w - Lm - Rm, h - Tm - Bm); ctx.clip();
  for (const ln of spec.lines || []) {
    ctx.strokeStyle = ln.color; ctx.setLineDash([5, 4]); ctx.lineWidth = 1;
    ctx.beginPath(); ctx.moveTo(Lm, Y(ln.y)); ctx.lineTo(w - Rm, Y(ln.y)); ctx.stroke();
  }
  ctx.setLineDash([]);
  for (const ev of spec.events || []) {
    ctx.strokeStyle = ev.color; ctx.lineWidth = 2; ctx.setLineDash([6, 3]);
    ctx.beginPath(); ctx.moveTo(X(ev.t), Tm); ctx.lineTo(X(ev.t), h - Bm); ctx.stroke();
  }
  ctx.setLineDash([]);
  for (const sr of spec.series) {
    ctx.strokeStyle = sr.color; ctx.lineWidth = sr.width || 1.6; ctx.setLineDash(sr.dash || []);
    ctx.beginPath();
    let open = false;
    for (let i = 0; i < n; i++) {
      const v = sr.y[i];
      if (!Number.isFinite(v)) { open = false; continue; }
      if (open) ctx.lineTo(X(t[i]), Y(v)); else { ctx.moveTo(X(t[i]), Y(v)); open = true; }
    }
    ctx.stroke();
  }
  ctx.setLineDash([]);
  if (spec.cursor !== null && spec.cursor !== undefined) {
    ctx.strokeStyle = TWIN_COLORS.cursor; ctx.lineWidth = 1;
    ctx.beginPath(); ctx.moveTo(X(spec.cursor), Tm); ctx.lineTo(X(spec.cursor), h - Bm); ctx.stroke();
  }
  ctx.restore();
  return { X, Y, view, box: { L: Lm, R: Rm, T: Tm, B: Bm, w, h } };
}
