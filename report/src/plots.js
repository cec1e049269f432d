// Small SVG charts of our own: line plots with bands, markers and a time cursor, and bar
// histograms. No dependency, and the output is plain DOM that a test can inspect.

const SVG = 'http://www.w3.org/2000/svg';
const WIDTH = 640;
const HEIGHT = 340;
const MARGIN = { left: 62, right: 16, top: 12, bottom: 44 };

function el(name, attributes = {}, parent = null) {
  const node = document.createElementNS(SVG, name);
  for (const [key, value] of Object.entries(attributes)) node.setAttribute(key, String(value));
  if (parent) parent.appendChild(node);
  return node;
}

/** Round tick values ("nice numbers") covering [lo, hi], about `count` of them. */
export function niceTicks(lo, hi, count = 6) {
  if (!(hi > lo)) return [lo];
  const raw = (hi - lo) / count;
  const magnitude = 10 ** Math.floor(Math.log10(raw));
  const step = [1, 2, 2.5, 5, 10].map((f) => f * magnitude).find((s) => s >= raw);
  const ticks = [];
  for (let v = Math.ceil(lo / step) * step; v <= hi + step * 1e-9; v += step) ticks.push(Math.abs(v) < step * 1e-9 ? 0 : v);
  return ticks;
}

function tickText(v) {
  const a = Math.abs(v);
  if (a !== 0 && (a >= 1e5 || a < 1e-3)) return v.toExponential(1);
  return String(Number(v.toPrecision(6)));
}

function extent(values, into) {
  for (const v of values) {
    if (Number.isFinite(v)) {
      if (v < into[0]) into[0] = v;
      if (v > into[1]) into[1] = v;
    }
  }
  return into;
}

function padRange([lo, hi], fraction) {
  if (!(hi >= lo)) return [0, 1];
  if (hi === lo) return [lo - 0.5, hi + 0.5];
  const pad = (hi - lo) * fraction;
  return [lo - pad, hi + pad];
}

function legend(figure, entries) {
  const box = document.createElement('div');
  box.className = 'plot-legend';
  for (const entry of entries) {
    const item = document.createElement('span');
    item.className = 'legend-item';
    const swatch = document.createElement('span');
    swatch.className = entry.band ? 'swatch band' : entry.dash ? 'swatch dashed' : 'swatch';
    swatch.style.setProperty('--swatch', entry.color);
    item.append(swatch, document.createTextNode(entry.label));
    box.appendChild(item);
  }
  figure.appendChild(box);
}

/**
 * A line plot in `figure`.
 * spec: { xLabel, yLabel, series: [{label, color, x, y, dash?, width?}], bands?: [{x0, x1, color, label}],
 *         polygons?: [{points: [[x, y]...], fill, stroke, label?}], markers?: [{x, y, color, label, dx?, dy?}],
 *         vlines?: [{x, color, label}], hlines?: [{y, color, label}], equalAspect?, cursor?, xRange?, yRange? }
 * Returns { setCursor(x), points } where points counts the finite data points drawn.
 */
export function linePlot(figure, spec) {
  const xr = [Infinity, -Infinity];
  const yr = [Infinity, -Infinity];
  for (const s of spec.series) {
    extent(s.x, xr);
    extent(s.y, yr);
  }
  for (const p of spec.polygons || []) {
    extent(p.points.map((q) => q[0]), xr);
    extent(p.points.map((q) => q[1]), yr);
  }
  for (const m of spec.markers || []) {
    extent([m.x, m.x + (m.dx || 0)], xr);
    extent([m.y, m.y + (m.dy || 0)], yr);
  }
  for (const h of spec.hlines || []) extent([h.y], yr);
  let [x0, x1] = spec.xRange || padRange(xr, 0.02);
  let [y0, y1] = spec.yRange || padRange(yr, 0.06);
  const plotW = WIDTH - MARGIN.left - MARGIN.right;
  const plotH = HEIGHT - MARGIN.top - MARGIN.bottom;
  if (spec.equalAspect) {
    // Same metres per pixel on both axes: widen whichever range is relatively too narrow.
    const scale = Math.max((x1 - x0) / plotW, (y1 - y0) / plotH);
    const cx = (x0 + x1) / 2;
    const cy = (y0 + y1) / 2;
    [x0, x1] = [cx - (scale * plotW) / 2, cx + (scale * plotW) / 2];
    [y0, y1] = [cy - (scale * plotH) / 2, cy + (scale * plotH) / 2];
  }
  const X = (v) => MARGIN.left + ((v - x0) / (x1 - x0)) * plotW;
  const Y = (v) => MARGIN.top + (1 - (v - y0) / (y1 - y0)) * plotH;

  const svg = el('svg', { viewBox: `0 0 ${WIDTH} ${HEIGHT}`, class: 'plot-svg', role: 'img' });
  const clipId = `clip-${figure.dataset.plot}`;
  el('rect', { x: MARGIN.left, y: MARGIN.top, width: plotW, height: plotH }, el('clipPath', { id: clipId }, el('defs', {}, svg)));
  el('rect', { x: MARGIN.left, y: MARGIN.top, width: plotW, height: plotH, class: 'plot-frame' }, svg);

  const axes = el('g', { class: 'axes' }, svg);
  for (const t of niceTicks(x0, x1, 8)) {
    el('line', { x1: X(t), x2: X(t), y1: MARGIN.top, y2: MARGIN.top + plotH, class: 'grid' }, axes);
    el('text', { x: X(t), y: MARGIN.top + plotH + 16, class: 'tick', 'text-anchor': 'middle' }, axes).textContent = tickText(t);
  }
  for (const t of niceTicks(y0, y1, 6)) {
    el('line', { x1: MARGIN.left, x2: MARGIN.left + plotW, y1: Y(t), y2: Y(t), class: 'grid' }, axes);
    el('text', { x: MARGIN.left - 6, y: Y(t) + 4, class: 'tick', 'text-anchor': 'end' }, axes).textContent = tickText(t);
  }
  el('text', { x: MARGIN.left + plotW / 2, y: HEIGHT - 6, class: 'axis-label', 'text-anchor': 'middle' }, axes).textContent = spec.xLabel;
  el('text', {
    x: 14, y: MARGIN.top + plotH / 2, class: 'axis-label', 'text-anchor': 'middle',
    transform: `rotate(-90 14 ${MARGIN.top + plotH / 2})`,
  }, axes).textContent = spec.yLabel;

  const body = el('g', { 'clip-path': `url(#${clipId})` }, svg);
  for (const band of spec.bands || []) {
    el('rect', {
      x: X(band.x0), y: MARGIN.top, width: Math.max(1, X(band.x1) - X(band.x0)), height: plotH,
      fill: band.color, 'fill-opacity': 0.18, class: 'band',
    }, body);
  }
  for (const polygon of spec.polygons || []) {
    el('polygon', {
      points: polygon.points.map((q) => `${X(q[0]).toFixed(1)},${Y(q[1]).toFixed(1)}`).join(' '),
      fill: polygon.fill, stroke: polygon.stroke || 'none', 'fill-opacity': polygon.opacity ?? 0.25,
    }, body);
  }
  for (const h of spec.hlines || []) {
    el('line', { x1: MARGIN.left, x2: MARGIN.left + plotW, y1: Y(h.y), y2: Y(h.y), stroke: h.color, 'stroke-dasharray': '4 3' }, body);
  }
  for (const v of spec.vlines || []) {
    el('line', { x1: X(v.x), x2: X(v.x), y1: MARGIN.top, y2: MARGIN.top + plotH, stroke: v.color, 'stroke-dasharray': '2 3' }, body);
  }
  let points = 0;
  for (const s of spec.series) {
    let d = '';
    let pen = false;
    let lastX = 0;
    let lastY = 0;
    const n = Math.min(s.x.length, s.y.length);
    for (let i = 0; i < n; ++i) {
      const xv = s.x[i];
      const yv = s.y[i];
      if (!Number.isFinite(xv) || !Number.isFinite(yv)) {
        pen = false;
        continue;
      }
      ++points;
      const px = X(xv);
      const py = Y(yv);
      // Points closer than half a pixel to the last one drawn change nothing on screen but cost
      // layout time; the last point of a series is always drawn.
      if (pen && i + 1 < n && Math.abs(px - lastX) < 0.5 && Math.abs(py - lastY) < 0.5) continue;
      d += `${pen ? 'L' : 'M'}${px.toFixed(1)} ${py.toFixed(1)}`;
      pen = true;
      lastX = px;
      lastY = py;
    }
    el('path', {
      d, fill: 'none', stroke: s.color, 'stroke-width': s.width || 1.6, 'stroke-linejoin': 'round',
      'stroke-dasharray': s.dash || 'none', class: 'series', 'data-label': s.label,
    }, body);
  }
  for (const m of spec.markers || []) {
    if (m.dx !== undefined || m.dy !== undefined) {
      el('line', {
        x1: X(m.x), y1: Y(m.y), x2: X(m.x + (m.dx || 0)), y2: Y(m.y + (m.dy || 0)),
        stroke: m.color, 'stroke-width': 2, 'marker-end': 'none',
      }, body);
    }
    el('circle', { cx: X(m.x), cy: Y(m.y), r: 5, fill: m.color, stroke: '#fff', 'stroke-width': 1.2 }, body);
    if (m.label) el('text', { x: X(m.x) + 8, y: Y(m.y) - 8, class: 'marker-label', fill: m.color }, body).textContent = m.label;
  }
  let cursor = null;
  if (spec.cursor) {
    cursor = el('line', { x1: X(x0), x2: X(x0), y1: MARGIN.top, y2: MARGIN.top + plotH, class: 'cursor' }, svg);
  }
  figure.appendChild(svg);
  const entries = spec.series.map((s) => ({ label: s.label, color: s.color, dash: s.dash }));
  for (const b of spec.legendExtras || []) entries.push(b);
  legend(figure, entries);
  figure.dataset.points = String(points);
  return {
    points,
    setCursor(v) {
      if (!cursor) return;
      const px = X(Math.min(x1, Math.max(x0, v)));
      cursor.setAttribute('x1', px.toFixed(1));
      cursor.setAttribute('x2', px.toFixed(1));
    },
  };
}

/**
 * A histogram in `figure`: spec { xLabel, yLabel, groups: [{label, color, values}], bins, vlines?,
 * max? }. Bins are shared by all groups; bars of the groups stand side by side in each bin.
 * `max` ends the range below the largest value: larger values are counted in the last bar, and
 * the x label says how many (one preempted step of 60 ms would otherwise put every other step
 * of a 60 µs solve into the first of 40 bars).
 */
export function histogram(figure, spec) {
  const range = [Infinity, -Infinity];
  for (const g of spec.groups) extent(g.values, range);
  let [lo, hi] = range;
  if (!(hi >= lo)) [lo, hi] = [0, 1];
  if (Number.isFinite(spec.max) && spec.max > lo && spec.max < hi) hi = spec.max;
  if (hi === lo) [lo, hi] = [lo - 0.5, hi + 0.5];
  let overflow = 0;
  for (const g of spec.groups) for (const v of g.values) if (Number.isFinite(v) && v > hi) overflow += 1;
  const bins = spec.bins || 30;
  const width = (hi - lo) / bins;
  const counts = spec.groups.map((g) => {
    const c = new Array(bins).fill(0);
    for (const v of g.values) {
      if (Number.isFinite(v)) c[Math.min(bins - 1, Math.floor((v - lo) / width))] += 1;
    }
    return c;
  });
  const top = Math.max(1, ...counts.flat());
  const plotW = WIDTH - MARGIN.left - MARGIN.right;
  const plotH = HEIGHT - MARGIN.top - MARGIN.bottom;
  const X = (v) => MARGIN.left + ((v - lo) / (hi - lo)) * plotW;
  const Y = (v) => MARGIN.top + (1 - v / (top * 1.05)) * plotH;
  const svg = el('svg', { viewBox: `0 0 ${WIDTH} ${HEIGHT}`, class: 'plot-svg', role: 'img' });
  el('rect', { x: MARGIN.left, y: MARGIN.top, width: plotW, height: plotH, class: 'plot-frame' }, svg);
  const axes = el('g', { class: 'axes' }, svg);
  for (const t of niceTicks(lo, hi, 8)) {
    el('line', { x1: X(t), x2: X(t), y1: MARGIN.top, y2: MARGIN.top + plotH, class: 'grid' }, axes);
    el('text', { x: X(t), y: MARGIN.top + plotH + 16, class: 'tick', 'text-anchor': 'middle' }, axes).textContent = tickText(t);
  }
  for (const t of niceTicks(0, top * 1.05, 5)) {
    el('line', { x1: MARGIN.left, x2: MARGIN.left + plotW, y1: Y(t), y2: Y(t), class: 'grid' }, axes);
    el('text', { x: MARGIN.left - 6, y: Y(t) + 4, class: 'tick', 'text-anchor': 'end' }, axes).textContent = tickText(t);
  }
  const xLabel = overflow > 0 ? `${spec.xLabel}; last bar: ${overflow} above ${tickText(hi)}` : spec.xLabel;
  el('text', { x: MARGIN.left + plotW / 2, y: HEIGHT - 6, class: 'axis-label', 'text-anchor': 'middle' }, axes).textContent = xLabel;
  el('text', {
    x: 14, y: MARGIN.top + plotH / 2, class: 'axis-label', 'text-anchor': 'middle',
    transform: `rotate(-90 14 ${MARGIN.top + plotH / 2})`,
  }, axes).textContent = spec.yLabel;
  let points = 0;
  const barW = plotW / bins / spec.groups.length;
  counts.forEach((c, g) => {
    c.forEach((count, b) => {
      points += count;
      if (count === 0) return;
      el('rect', {
        x: (X(lo + b * width) + g * barW + 0.5).toFixed(1), y: Y(count).toFixed(1),
        width: Math.max(0.5, barW - 1).toFixed(1), height: (MARGIN.top + plotH - Y(count)).toFixed(1),
        fill: spec.groups[g].color, class: 'bar',
      }, svg);
    });
  });
  for (const v of spec.vlines || []) {
    if (v.x < lo || v.x > hi) continue;
    el('line', { x1: X(v.x), x2: X(v.x), y1: MARGIN.top, y2: MARGIN.top + plotH, stroke: v.color, 'stroke-dasharray': v.dash || '4 3' }, svg);
  }
  figure.appendChild(svg);
  const entries = spec.groups.map((g) => ({ label: g.label, color: g.color }));
  for (const v of spec.vlines || []) entries.push({ label: v.label, color: v.color, dash: true });
  legend(figure, entries);
  figure.dataset.points = String(points);
  figure.dataset.xmax = String(hi);
  figure.dataset.overflow = String(overflow);
  return { points, setCursor() {} };
}
