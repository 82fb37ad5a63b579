// coursekit canvas helpers, shared by every browser view of the course (the explorer's and the
// design studio's views here, chapter 7's twin explorer in ../twin_web): no state but the canvases'
// sizes, no drawing of their own:
//
// - setupCanvas(canvas): the canvas's 2-D context at the device's pixel ratio, cleared, and its CSS
//   size [ctx, w, h]; canvasSize(canvas): that size, kept by a ResizeObserver (see below);
// - niceStep(span, n), ticks(lo, hi, n): round axis ticks, about n of them; tickLabel(v): a tick's text.

export function niceStep(span, n) {
  const raw = span / Math.max(1, n);
  const mag = Math.pow(10, Math.floor(Math.log10(raw)));
  for (const m of [1, 2, 2.5, 5, 10]) if (m * mag >= raw) return m * mag;
  return 10 * mag;
}

export function ticks(lo, hi, n) {
  if (!(hi > lo) || !Number.isFinite(lo) || !Number.isFinite(hi)) return [];
  const st = niceStep(hi - lo, n), out = [];
  for (let v = Math.ceil(lo / st) * st; v <= hi + 1e-9 * st; v += st) out.push(Math.abs(v) < 1e-12 * st ? 0 : v);
  return out;
}

export function tickLabel(v) { return Math.abs(v) >= 1e4 || (Math.abs(v) < 1e-3 && v !== 0) ? v.toExponential(0) : Number(v.toPrecision(4)).toString(); }

// A canvas's CSS size, kept by a ResizeObserver once the canvas is first drawn: reading clientWidth
// right after the page's fields or lists change forces the browser to lay the page out again in the
// middle of a drag (a frame's layout is then done twice). The observer's callback runs after layout,
// where reading the size costs nothing; the first draw, and a browser without ResizeObserver, read it.
const canvasSizes = new WeakMap();
let sizeObserver = null;
function observeSize(entries) {
  for (const e of entries) canvasSizes.set(e.target, [e.target.clientWidth, e.target.clientHeight]);
}
export function canvasSize(canvas) {
  const known = canvasSizes.get(canvas);
  if (known) return known;
  const size = [canvas.clientWidth, canvas.clientHeight];
  if (typeof ResizeObserver === "function") {
    if (!sizeObserver) sizeObserver = new ResizeObserver(observeSize);
    canvasSizes.set(canvas, size);
    sizeObserver.observe(canvas);
  }
  return size;
}

export function setupCanvas(canvas) {
  const dpr = window.devicePixelRatio || 1;
  const [cw, ch] = canvasSize(canvas);
  const w = Math.max(1, cw), ht = Math.max(1, ch);
  if (canvas.width !== Math.round(w * dpr) || canvas.height !== Math.round(ht * dpr)) {
    canvas.width = Math.round(w * dpr); canvas.height = Math.round(ht * dpr);
  }
  const ctx = canvas.getContext("2d");
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  ctx.clearRect(0, 0, w, ht);
  return [ctx, w, ht];
}
