// Reading the embedded run data and the small numeric helpers shared by the 3D view and the plots.
// The data layout is specified in docs/report.md (report_data.json, format version 1).

export const COLORS = {
  reference: '#1f77b4',
  cmpcc: '#d62728',
  undisturbed: '#c440c4',
  tracking: '#2ca02c',
  corridor: '#8c8c8c',
  tube: '#9467bd',
  horizon: '#7a1010',
  impulse: '#ff7f0e',
  fan: '#17becf',
  obstacle: '#8a6d4f',
  cloud: '#5a4632',
  taught: '#e6a100',
  unmapped: '#e4572e',
};
const EXTRA_COLORS = ['#8c564b', '#bcbd22', '#7f7f7f', '#e377c2'];

/**
 * Where an unmapped obstacle's motion (world.unmapped[i].motion, docs/report.md) has moved it
 * from its t = 0 position at flight time t: [dx, dy, dz]. Waypoint offsets are linear between
 * their times and held outside them, as the simulator moves it.
 */
export function obstacleOffset(motion, t) {
  if (!motion || motion.kind === 'fixed') return [0, 0, 0];
  if (motion.kind === 'constant_velocity') return motion.velocity.map((v) => v * t);
  const times = motion.times;
  const at = (k) => [motion.offsets[3 * k], motion.offsets[3 * k + 1], motion.offsets[3 * k + 2]];
  if (!times.length) return [0, 0, 0];
  if (t <= times[0]) return at(0);
  const last = times.length - 1;
  if (t >= times[last]) return at(last);
  let k = 1;
  while (times[k] < t) ++k;
  const f = (t - times[k - 1]) / (times[k] - times[k - 1]);
  const a = at(k - 1);
  const b = at(k);
  return [0, 1, 2].map((i) => a[i] + f * (b[i] - a[i]));
}

/** Reads the JSON that the C++ writer put in <script type="application/json" id="cmpcc-report-data">. */
export function readEmbeddedData(doc) {
  const element = doc.getElementById('cmpcc-report-data');
  if (!element) throw new Error('report data element #cmpcc-report-data is missing');
  return JSON.parse(element.textContent);
}

/** Controllers in a stable order: cmpcc first, tracking second, then the rest as written. */
export function controllerEntries(data) {
  const controllers = data.controllers || {};
  const names = Object.keys(controllers);
  const rank = (name) => (name === 'cmpcc' ? 0 : name === 'tracking' ? 1 : 2);
  names.sort((a, b) => rank(a) - rank(b));
  let extra = 0;
  return names.map((name) => {
    const c = controllers[name];
    const color = COLORS[name] || EXTRA_COLORS[extra++ % EXTRA_COLORS.length];
    const label = c.label || (name === 'cmpcc' ? 'CMPCC' : name === 'tracking' ? 'Tracking baseline' : name);
    return { name, label, color, series: withSpeed(c.series), plans: c.plans || null };
  });
}

// Speed is optional in the data: derive it from the velocity, or else from the positions.
function withSpeed(series) {
  if (Array.isArray(series.speed)) return series;
  const n = series.time.length;
  const speed = new Array(n);
  if (Array.isArray(series.vx)) {
    for (let i = 0; i < n; ++i) speed[i] = Math.hypot(series.vx[i], series.vy[i], series.vz[i]);
  } else {
    for (let i = 0; i < n; ++i) {
      const a = Math.max(0, i - 1);
      const b = Math.min(n - 1, i + 1);
      const dt = series.time[b] - series.time[a];
      speed[i] = dt > 0
        ? Math.hypot(series.x[b] - series.x[a], series.y[b] - series.y[a], series.z[b] - series.z[a]) / dt
        : 0;
    }
  }
  return { ...series, speed };
}

/** Index i with times[i] <= t < times[i+1] (clamped to the ends); times non-decreasing. */
export function lowerIndex(times, t) {
  let lo = 0;
  let hi = times.length - 1;
  if (hi <= 0 || t <= times[0]) return 0;
  if (t >= times[hi]) return hi;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (times[mid] <= t) lo = mid;
    else hi = mid;
  }
  return lo;
}

/** Position (linear) and attitude (normalised lerp, sign-aligned) of a series at flight time t. */
export function poseAt(series, t) {
  const times = series.time;
  const i = lowerIndex(times, t);
  const j = Math.min(times.length - 1, i + 1);
  const span = times[j] - times[i];
  const s = span > 0 ? Math.min(1, Math.max(0, (t - times[i]) / span)) : 0;
  const lerp = (key) => series[key][i] + (series[key][j] - series[key][i]) * s;
  const position = [lerp('x'), lerp('y'), lerp('z')];
  let quaternion = [1, 0, 0, 0];
  if (Array.isArray(series.qw)) {
    const a = [series.qw[i], series.qx[i], series.qy[i], series.qz[i]];
    let b = [series.qw[j], series.qx[j], series.qy[j], series.qz[j]];
    if (a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3] < 0) b = b.map((v) => -v);
    const q = a.map((v, k) => v + (b[k] - v) * s);
    const n = Math.hypot(...q) || 1;
    quaternion = q.map((v) => v / n);
  }
  return { position, quaternion, index: i };
}

/** Flattens nested objects into "a.b.c" keys; arrays and scalars are leaves. */
export function flatten(object, prefix = '', out = []) {
  for (const [key, value] of Object.entries(object)) {
    const path = prefix ? `${prefix}.${key}` : key;
    if (value !== null && typeof value === 'object' && !Array.isArray(value)) flatten(value, path, out);
    else out.push([path, value]);
  }
  return out;
}

/** The text of a value as JSON has it (shortest round-trip form); strings as they are. */
export function formatValue(value) {
  if (value === undefined) return '';
  if (typeof value === 'string') return value;
  return JSON.stringify(value);
}

/**
 * Decimals a metric is shown with, from the unit its dotted key names (docs/report.md): times
 * (`_s`) to 0.01 s, distances (`_m`) to 1 mm, speeds (`_mps`) and accelerations (`_mps2`) to
 * 0.01, microseconds (`_us`, also of a parent key such as `solve_us.median`) to 0.1 µs; any
 * other non-integer number to 2 decimals. Integers are shown whole.
 */
export function metricDecimals(key) {
  const parts = key.split('.');
  const last = parts[parts.length - 1];
  if (/_s$/.test(last)) return 2;
  if (/_m$/.test(last)) return 3;
  if (/_mps2?$/.test(last)) return 2;
  if (parts.some((part) => /_us$/.test(part))) return 1;
  return 2;
}

/** The text a metrics cell shows: numbers rounded to what they mean (metricDecimals). */
export function formatMetric(key, value) {
  if (typeof value !== 'number') return formatValue(value);
  if (Number.isInteger(value)) return String(value);
  const text = value.toFixed(metricDecimals(key));
  return Number(text) === 0 ? text.replace('-', '') : text;  // no "-0.00"
}

/** The value at a dotted path of an object ("solve_us.p99"), undefined where there is none. */
export function valueAtPath(object, path) {
  let value = object;
  for (const part of path.split('.')) {
    if (value === null || typeof value !== 'object') return undefined;
    value = value[part];
  }
  return value;
}

/**
 * The text of a metric's cell by its description (report_data.json's `metrics`): a flag as
 * yes / no, a count whole, a number to the description's decimals (never "-0.00").
 */
export function formatDescribed(metric, value) {
  if (typeof value === 'boolean') return value ? 'yes' : 'no';
  if (typeof value !== 'number') return formatValue(value);
  if (metric.kind === 'count') return String(value);
  const text = value.toFixed(metric.decimals);
  return Number(text) === 0 ? text.replace('-', '') : text;
}

/** The outline (x, y) of a box seen from above: its 8 corners' hull. */
export function boxFootprint(box) {
  return convexHull(boxCorners(box).map((c) => [c[0], c[1]]));
}

/** The 8 corners of a world box {center, half_extent, rotation: [w, x, y, z]}. */
export function boxCorners(box) {
  const [w, x, y, z] = box.rotation || [1, 0, 0, 0];
  // Rotation matrix of the unit quaternion (columns: the box axes in the world frame).
  const r = [
    [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
    [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
    [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
  ];
  const corners = [];
  for (const sx of [-1, 1]) {
    for (const sy of [-1, 1]) {
      for (const sz of [-1, 1]) {
        const local = [sx * box.half_extent[0], sy * box.half_extent[1], sz * box.half_extent[2]];
        corners.push([0, 1, 2].map((a) => box.center[a] + r[a][0] * local[0] + r[a][1] * local[1] + r[a][2] * local[2]));
      }
    }
  }
  return corners;
}

/** A circle of `segments` points around a cylinder's axis, seen from above. */
export function cylinderFootprint(cylinder, segments = 32) {
  const points = [];
  for (let k = 0; k < segments; ++k) {
    const a = (2 * Math.PI * k) / segments;
    points.push([cylinder.center[0] + cylinder.radius * Math.cos(a), cylinder.center[1] + cylinder.radius * Math.sin(a)]);
  }
  return points;
}

/** Intervals [t0, t1] where flag is 1, from a sampled 0/1 series. */
export function flagIntervals(times, flags) {
  const intervals = [];
  let start = null;
  for (let i = 0; i < times.length; ++i) {
    if (flags[i] && start === null) start = times[i];
    if (!flags[i] && start !== null) {
      intervals.push([start, times[i]]);
      start = null;
    }
  }
  if (start !== null) intervals.push([start, times[times.length - 1]]);
  return intervals;
}

/** Latest flight time over all controllers (the slider's end). */
export function endTime(controllers) {
  let end = 0;
  for (const c of controllers) end = Math.max(end, c.series.time[c.series.time.length - 1] || 0);
  return end;
}

/** 2-D convex hull (Andrew's monotone chain) of [x, y] points, counter-clockwise. */
export function convexHull(points) {
  const p = points.slice().sort((a, b) => a[0] - b[0] || a[1] - b[1]);
  if (p.length < 3) return p;
  const cross = (o, a, b) => (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
  const lower = [];
  for (const q of p) {
    while (lower.length >= 2 && cross(lower[lower.length - 2], lower[lower.length - 1], q) <= 0) lower.pop();
    lower.push(q);
  }
  const upper = [];
  for (let i = p.length - 1; i >= 0; --i) {
    const q = p[i];
    while (upper.length >= 2 && cross(upper[upper.length - 2], upper[upper.length - 1], q) <= 0) upper.pop();
    upper.push(q);
  }
  upper.pop();
  lower.pop();
  return lower.concat(upper);
}

/**
 * A fan's region as the scenario file spells it (`box: {min, max}` or `cylinder: {point,
 * direction, radius, length}`), as drawn: a box's corners, or a cylinder's start-disc centre
 * `start`, its axis vector `axis` (start to end, length long) and `radius`.
 */
export function fanRegion(fan) {
  if (fan.cylinder) {
    const c = fan.cylinder;
    const direction = unitVector(c.direction);
    return { shape: 'cylinder', start: c.point, axis: direction.map((v) => v * c.length), radius: c.radius };
  }
  return { shape: 'box', min: fan.box.min, max: fan.box.max };
}

/** Outline points (x, y) of a fan region seen from above. */
export function fanFootprint(fan) {
  const region = fanRegion(fan);
  if (region.shape === 'cylinder') {
    const points = [];
    const axis = unitVector(region.axis);
    const [u, v] = perpendicularBasis(axis);
    for (const end of [region.start, region.start.map((p, k) => p + region.axis[k])]) {
      for (let k = 0; k < 24; ++k) {
        const a = (2 * Math.PI * k) / 24;
        points.push([
          end[0] + region.radius * (Math.cos(a) * u[0] + Math.sin(a) * v[0]),
          end[1] + region.radius * (Math.cos(a) * u[1] + Math.sin(a) * v[1]),
        ]);
      }
    }
    return convexHull(points);
  }
  return [
    [region.min[0], region.min[1]],
    [region.max[0], region.min[1]],
    [region.max[0], region.max[1]],
    [region.min[0], region.max[1]],
  ];
}

export function unitVector(v) {
  const n = Math.hypot(v[0], v[1], v[2]);
  return n > 0 ? [v[0] / n, v[1] / n, v[2] / n] : [0, 0, 1];
}

/** Two unit vectors completing `axis` (unit) to a right-handed orthonormal basis. */
export function perpendicularBasis(axis) {
  const helper = Math.abs(axis[2]) < 0.9 ? [0, 0, 1] : [1, 0, 0];
  const u = unitVector([
    helper[1] * axis[2] - helper[2] * axis[1],
    helper[2] * axis[0] - helper[0] * axis[2],
    helper[0] * axis[1] - helper[1] * axis[0],
  ]);
  const v = [axis[1] * u[2] - axis[2] * u[1], axis[2] * u[0] - axis[0] * u[2], axis[0] * u[1] - axis[1] * u[0]];
  return [u, v];
}
