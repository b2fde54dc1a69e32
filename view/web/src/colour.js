// Colour maps, the legend and the histogram (2D canvases beside the view).

// RdYlGn-like stops: low values red, high green (for the scaled Jacobian,
// low is bad). Other metrics use the same map over their own range.
const STOPS = [
  [0.0, [0.84, 0.19, 0.15]], [0.25, [0.99, 0.55, 0.35]], [0.5, [1.0, 0.88, 0.55]],
  [0.75, [0.57, 0.81, 0.38]], [1.0, [0.10, 0.60, 0.31]],
];
export const HIGHLIGHT = [0.88, 0.25, 0.98];

export function colourAt(t, out = [0, 0, 0]) {
  if (!(t >= 0)) t = 0;
  if (t > 1) t = 1;
  let i = 1;
  while (i < STOPS.length - 1 && t > STOPS[i][0]) i++;
  const [t0, c0] = STOPS[i - 1];
  const [t1, c1] = STOPS[i];
  const u = (t - t0) / (t1 - t0);
  for (let k = 0; k < 3; k++) out[k] = c0[k] + u * (c1[k] - c0[k]);
  return out;
}

export function formatValue(v) {
  if (v === null || v === undefined || !Number.isFinite(v)) return '-';
  const a = Math.abs(v);
  if (a !== 0 && (a >= 1e5 || a < 1e-3)) return v.toExponential(2);
  return v.toPrecision(4).replace(/\.?0+$/, '');
}

function css(c) {
  return `rgb(${Math.round(c[0] * 255)},${Math.round(c[1] * 255)},${Math.round(c[2] * 255)})`;
}

function setup(canvas) {
  const dpr = window.devicePixelRatio || 1;
  const w = canvas.clientWidth || canvas.width, h = canvas.clientHeight || canvas.height;
  if (canvas.width !== Math.round(w * dpr)) {
    canvas.width = Math.round(w * dpr);
    canvas.height = Math.round(h * dpr);
  }
  const g = canvas.getContext('2d');
  g.setTransform(dpr, 0, 0, dpr, 0, 0);
  g.clearRect(0, 0, w, h);
  return { g, w, h };
}

export function drawLegend(canvas, lo, hi, name) {
  const { g, w } = setup(canvas);
  for (let x = 0; x < w; x++) {
    g.fillStyle = css(colourAt(x / (w - 1)));
    g.fillRect(x, 0, 1, 14);
  }
  g.fillStyle = '#c8ced5';
  g.font = '11px system-ui, sans-serif';
  g.textBaseline = 'top';
  g.textAlign = 'left';
  g.fillText(formatValue(lo), 0, 18);
  g.textAlign = 'right';
  g.fillText(formatValue(hi), w, 18);
  g.textAlign = 'center';
  g.fillStyle = '#9aa3ad';
  g.fillText(name, w / 2, 18);
}

// Histogram of all cells from the server's fine bins (hist[i]: cells in
// [lo + i w, lo + (i + 1) w), w = (hi - lo) / hist.length), shown in `bins`
// bars; the threshold is at fine-bin edge k (0: off). Returns the number of
// cells under it.
export function drawHistogram(canvas, hist, cells, lo, hi, k, bins = 40) {
  const { g, w, h } = setup(canvas);
  const per = Math.ceil(hist.length / bins), counts = new Array(bins).fill(0);
  let under = 0;
  for (let i = 0; i < hist.length; i++) {
    counts[Math.min(bins - 1, Math.floor(i / per))] += hist[i];
    if (i < k) under += hist[i];
  }
  const max = Math.max(1, ...counts);
  const bw = w / bins;
  const plotH = h - 14;
  for (let b = 0; b < bins; b++) {
    // square-root scale: the few bad elements stay visible beside the many good
    const bh = counts[b] ? Math.max(1.5, (Math.sqrt(counts[b]) / Math.sqrt(max)) * (plotH - 2)) : 0;
    g.fillStyle = css(colourAt((b + 0.5) / bins));
    g.fillRect(b * bw + 0.5, plotH - bh, bw - 1, bh);
  }
  g.strokeStyle = '#3a4048';
  g.beginPath();
  g.moveTo(0, plotH + 0.5);
  g.lineTo(w, plotH + 0.5);
  g.stroke();
  if (k > 0) {
    const x = (k / hist.length) * w;
    g.strokeStyle = css(HIGHLIGHT);
    g.lineWidth = 2;
    g.beginPath();
    g.moveTo(x, 0);
    g.lineTo(x, plotH);
    g.stroke();
  }
  g.fillStyle = '#9aa3ad';
  g.font = '10px system-ui, sans-serif';
  g.textBaseline = 'top';
  g.textAlign = 'left';
  g.fillText(`${cells} cells, sqrt scale`, 0, plotH + 2);
  g.textAlign = 'right';
  g.fillText(`max bar ${max}`, w, plotH + 2);
  return under;
}
