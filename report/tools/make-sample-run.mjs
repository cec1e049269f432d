#!/usr/bin/env node
// Writes a synthetic but plausible run directory (summary.json + report_data.json, format of
// docs/report.md) for developing and testing the report before real flights exist.
//
// The reference is a figure-eight lap p(t) = (4 sin wt, 2 sin 2wt, 1.5 + 0.5 cos wt), w = 2 pi/20,
// flown `--laps` times; the corridor is a chain of boxes along the first lap. Both controllers'
// deviation from their target is a damped second-order system driven by the disturbances: an
// impulse (a hit) at t = 8 s and a fan blowing across one stretch of the track. CMPCC's stiffer
// response and its re-timing keep it inside; the tracking baseline leaves the corridor.
//
// Deterministic: a seeded xorshift generator and fixed rounding, same arguments give the same bytes.
//
// Usage: node make-sample-run.mjs OUT_DIR [--laps N] [--rate HZ] [--plan-rate HZ] [--no-undisturbed]

import { mkdirSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';

function parseArgs(argv) {
  const options = { out: null, laps: 3, rate: 100, planRate: 10, undisturbed: true };
  for (let i = 0; i < argv.length; ++i) {
    const arg = argv[i];
    const value = () => {
      const v = Number(argv[++i]);
      if (!Number.isFinite(v) || v <= 0) throw new Error(`${arg} needs a positive number`);
      return v;
    };
    if (arg === '--laps') options.laps = Math.round(value());
    else if (arg === '--rate') options.rate = value();
    else if (arg === '--plan-rate') options.planRate = value();
    else if (arg === '--no-undisturbed') options.undisturbed = false;
    else if (!arg.startsWith('--') && options.out === null) options.out = arg;
    else throw new Error(`unknown argument '${arg}'`);
  }
  if (options.out === null) {
    throw new Error('usage: make-sample-run.mjs OUT_DIR [--laps N] [--rate HZ] [--plan-rate HZ] [--no-undisturbed]');
  }
  return options;
}

// xorshift32: tiny, seeded, identical on every platform (integer arithmetic only).
function makeRandom(seed) {
  let state = seed >>> 0 || 1;
  const next = () => {
    state ^= state << 13;
    state >>>= 0;
    state ^= state >>> 17;
    state ^= state << 5;
    state >>>= 0;
    return state / 4294967296;
  };
  const normal = () => {
    const u = Math.max(next(), 1e-12);
    const v = next();
    return Math.sqrt(-2 * Math.log(u)) * Math.cos(2 * Math.PI * v);
  };
  return { next, normal };
}

const LAP = 20;
const W = (2 * Math.PI) / LAP;
const reference = (t) => [4 * Math.sin(W * t), 2 * Math.sin(2 * W * t), 1.5 + 0.5 * Math.cos(W * t)];
const referenceVelocity = (t) => [
  4 * W * Math.cos(W * t),
  4 * W * Math.cos(2 * W * t),
  -0.5 * W * Math.sin(W * t),
];

const round = (v, digits) => {
  const f = 10 ** digits;
  const r = Math.round(v * f) / f;
  return r === 0 ? 0 : r;  // no "-0" in the output
};
const add = (a, b) => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
const scale = (a, s) => [a[0] * s, a[1] * s, a[2] * s];
const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const norm = (a) => Math.sqrt(dot(a, a));
const unit = (a) => {
  const n = norm(a);
  return n > 1e-12 ? scale(a, 1 / n) : [1, 0, 0];
};

// Corridor: one axis-aligned box per second of the lap, covering the reference over that second
// and one second of overlap into the next, inflated by a margin.
function makeCorridor() {
  const margin = 0.4;
  const boxes = [];
  for (let k = 0; k < LAP; ++k) {
    const lo = [Infinity, Infinity, Infinity];
    const hi = [-Infinity, -Infinity, -Infinity];
    for (let s = 0; s <= 40; ++s) {
      const p = reference(k + (1.5 * s) / 40);
      for (let a = 0; a < 3; ++a) {
        lo[a] = Math.min(lo[a], p[a]);
        hi[a] = Math.max(hi[a], p[a]);
      }
    }
    boxes.push({ min: lo.map((v) => v - margin), max: hi.map((v) => v + margin) });
  }
  return boxes;
}

function boxFaces(box) {
  const [x0, y0, z0] = box.min.map((v) => round(v, 4));
  const [x1, y1, z1] = box.max.map((v) => round(v, 4));
  // Vertex loops counter-clockwise seen from outside.
  return [
    [x0, y0, z0, x0, y1, z0, x1, y1, z0, x1, y0, z0],  // bottom (-z)
    [x0, y0, z1, x1, y0, z1, x1, y1, z1, x0, y1, z1],  // top (+z)
    [x0, y0, z0, x1, y0, z0, x1, y0, z1, x0, y0, z1],  // -y
    [x0, y1, z0, x0, y1, z1, x1, y1, z1, x1, y1, z0],  // +y
    [x0, y0, z0, x0, y0, z1, x0, y1, z1, x0, y1, z0],  // -x
    [x1, y0, z0, x1, y1, z0, x1, y1, z1, x1, y0, z1],  // +x
  ];
}

// Signed clearance of a point: distance to the nearest face of the best box (positive inside),
// negative outside every box.
function clearance(boxes, p) {
  let best = -Infinity;
  for (const box of boxes) {
    let inside = Infinity;
    for (let a = 0; a < 3; ++a) inside = Math.min(inside, p[a] - box.min[a], box.max[a] - p[a]);
    best = Math.max(best, inside);
  }
  return best;
}

// Quaternion (w, x, y, z) of a body whose z axis points along `thrust` and whose x axis is as
// close as possible to `heading`.
function attitude(thrust, heading) {
  const zb = unit(thrust);
  let yb = cross(zb, heading);
  if (norm(yb) < 1e-6) yb = cross(zb, [1, 0, 0]);
  yb = unit(yb);
  const xb = cross(yb, zb);
  const m = [
    [xb[0], yb[0], zb[0]],
    [xb[1], yb[1], zb[1]],
    [xb[2], yb[2], zb[2]],
  ];
  const trace = m[0][0] + m[1][1] + m[2][2];
  let q;
  if (trace > 0) {
    const s = 2 * Math.sqrt(1 + trace);
    q = [s / 4, (m[2][1] - m[1][2]) / s, (m[0][2] - m[2][0]) / s, (m[1][0] - m[0][1]) / s];
  } else if (m[0][0] > m[1][1] && m[0][0] > m[2][2]) {
    const s = 2 * Math.sqrt(1 + m[0][0] - m[1][1] - m[2][2]);
    q = [(m[2][1] - m[1][2]) / s, s / 4, (m[0][1] + m[1][0]) / s, (m[0][2] + m[2][0]) / s];
  } else if (m[1][1] > m[2][2]) {
    const s = 2 * Math.sqrt(1 + m[1][1] - m[0][0] - m[2][2]);
    q = [(m[0][2] - m[2][0]) / s, (m[0][1] + m[1][0]) / s, s / 4, (m[1][2] + m[2][1]) / s];
  } else {
    const s = 2 * Math.sqrt(1 + m[2][2] - m[0][0] - m[1][1]);
    q = [(m[1][0] - m[0][1]) / s, (m[0][2] + m[2][0]) / s, (m[1][2] + m[2][1]) / s, s / 4];
  }
  return q[0] < 0 ? q.map((v) => -v) : q;
}

const MASS = 1.0;  // kg
const HIT = { t: 8.0, duration: 0.1, force: [0, -15.0, 3.0] };  // N, over `duration` s
const FAN = { min: [-4.8, -0.6, 0.5], max: [-3.0, 0.6, 2.8], wind: [-6.0, 0, 0] };  // m/s
const DRAG = 0.3;  // N per (m/s) of wind: the fan's push on the airframe

// One closed-loop flight of a controller with a deviation model e'' = F/m - k e - c e'.
// `progress(tau, e)` gives dt/dtau (the re-timing rate); the baseline keeps it at 1.
function fly({ laps, rate, boxes, stiffness, damping, progress, disturbed, random, solve }) {
  const duration = laps * LAP;
  const h = 0.001;  // integration step (s)
  const stride = Math.round(1 / (rate * h));
  const series = {
    time: [], x: [], y: [], z: [], qw: [], qx: [], qy: [], qz: [], vx: [], vy: [], vz: [],
    speed: [], ref_t: [], tracking_error: [], clearance: [], outside: [], push: [],
  };
  if (solve) {
    series.solve_us = [];
    series.iterations = [];
    series.push_estimate = [];
    series.tube_binding = [];
  }
  let estimate = 0;  // a first-order lag (0.1 s) of the push, as an observer's estimate looks
  let e = [0, 0, 0];
  let de = [0, 0, 0];
  let t = 0;
  let tau = 0;
  let lastP = null;
  let lastV = [0, 0, 0];
  const raw = [];  // full-rate positions for the plans' look-ahead
  for (let step = 0; t < duration; ++step, tau += h) {
    const target = reference(t);
    const p = add(target, e);
    let force = [0, 0, 0];
    if (disturbed) {
      if (tau >= HIT.t && tau < HIT.t + HIT.duration) force = add(force, HIT.force);
      if (p.every((v, a) => v >= FAN.min[a] && v <= FAN.max[a])) force = add(force, scale(FAN.wind, DRAG));
    }
    const dde = sub(scale(force, 1 / MASS), add(scale(e, stiffness), scale(de, damping)));
    estimate += (norm(force) / MASS - estimate) * (h / 0.1);
    de = add(de, scale(dde, h));
    e = add(e, scale(de, h));
    const v = lastP ? scale(sub(p, lastP), 1 / h) : referenceVelocity(0);
    raw.push(p);
    if (step % stride === 0) {
      const a = scale(sub(v, lastV), 1 / (h * stride));
      const q = attitude(add(a, [0, 0, 9.81]), norm(v) > 0.1 ? v : [1, 0, 0]);
      const c = clearance(boxes, p);
      series.time.push(round(tau, 3));
      series.x.push(round(p[0], 4));
      series.y.push(round(p[1], 4));
      series.z.push(round(p[2], 4));
      series.qw.push(round(q[0], 4));
      series.qx.push(round(q[1], 4));
      series.qy.push(round(q[2], 4));
      series.qz.push(round(q[3], 4));
      series.vx.push(round(v[0], 3));
      series.vy.push(round(v[1], 3));
      series.vz.push(round(v[2], 3));
      series.speed.push(round(norm(v), 3));
      series.ref_t.push(round(t, 3));
      series.tracking_error.push(round(norm(e), 4));
      series.clearance.push(round(c, 4));
      series.outside.push(c < 0 ? 1 : 0);
      series.push.push(round(norm(force) / MASS, 3));
      if (solve) {
        series.push_estimate.push(round(estimate, 3));
        const disturbedNow = norm(e) > 0.1;
        const us = Math.exp(Math.log(disturbedNow ? 900 : 520) + 0.25 * random.normal());
        // One step preempted for 40 ms, as on a shared machine: the solve-time histogram must
        // not squeeze every other step into its first bar (report/tests/browser.test.mjs).
        series.solve_us.push(series.solve_us.length === 100 ? 40000 : round(us, 1));
        series.iterations.push(Math.max(2, Math.round((disturbedNow ? 9 : 5) + 1.5 * random.normal())));
        // The tube binds where the drone comes within 0.4 m of the wall: more stages, closer.
        series.tube_binding.push(c < 0.4 ? Math.min(20, Math.ceil(20 * (0.4 - c) / 0.1)) : 0);
      }
      lastV = v;
    }
    lastP = p;
    t += progress(tau, e) * h;
  }
  return { series, raw, h };
}

function summarize(series, referenceDuration, solveSteps) {
  const n = series.time.length;
  let sumSq = 0;
  let maxError = 0;
  let minClearance = Infinity;
  let exits = 0;
  let outsideTime = 0;
  for (let i = 0; i < n; ++i) {
    sumSq += series.tracking_error[i] ** 2;
    maxError = Math.max(maxError, series.tracking_error[i]);
    minClearance = Math.min(minClearance, series.clearance[i]);
    if (series.outside[i] && (i === 0 || !series.outside[i - 1])) ++exits;
    if (series.outside[i] && i > 0) outsideTime += series.time[i] - series.time[i - 1];
  }
  const percentile = (values, q) => {
    const sorted = [...values].sort((a, b) => a - b);
    return sorted[Math.min(sorted.length - 1, Math.floor(q * sorted.length))];
  };
  const summary = {
    completed: true,
    flight_time_s: round(series.time[n - 1], 3),
    reference_duration_s: referenceDuration,
    rms_tracking_error_m: round(Math.sqrt(sumSq / n), 4),
    max_tracking_error_m: round(maxError, 4),
    min_clearance_m: round(minClearance, 4),
    corridor_exits: exits,
    time_outside_s: round(outsideTime, 3),
    solve_us: solveSteps
      ? {
          median: round(percentile(solveSteps, 0.5), 1),
          p99: round(percentile(solveSteps, 0.99), 1),
          max: round(Math.max(...solveSteps), 1),
        }
      : { median: 0, p99: 0, max: 0 },
    fallbacks: 0,
    mean_speed_mps: round(series.speed.reduce((s, v) => s + v, 0) / n, 3),
  };
  return summary;
}

// Plans every 1/planRate s: the horizon follows the flight's own next second (20 stages of
// 0.05 s) pulled halfway back to the reference, and each stage has a hexagonal tube slice normal
// to the horizon whose size follows the corridor's clearance there.
function makePlans(flight, boxes, planRate, duration) {
  const stages = 20;
  const stageDt = 0.05;
  const plans = { time: [], horizon: [], tubes: [] };
  const { raw, h } = flight;
  for (let tp = 0; tp < duration - 1e-9; tp += 1 / planRate) {
    const horizon = [];
    const tubes = [];
    const points = [];
    for (let k = 0; k <= stages; ++k) {
      const index = Math.min(raw.length - 1, Math.round((tp + k * stageDt) / h));
      points.push(raw[index]);
    }
    for (let k = 0; k <= stages; ++k) {
      const p = points[k];
      horizon.push(round(p[0], 4), round(p[1], 4), round(p[2], 4));
      if (k === 0) continue;
      const direction = unit(sub(points[k], points[k - 1]));
      const u = unit(cross(direction, Math.abs(direction[2]) < 0.9 ? [0, 0, 1] : [1, 0, 0]));
      const v = cross(direction, u);
      const radius = Math.max(0.15, Math.min(0.6, clearance(boxes, p) + 0.2));
      const loop = [];
      for (let j = 0; j < 6; ++j) {
        const angle = (j * Math.PI) / 3;
        const q = add(p, add(scale(u, radius * Math.cos(angle)), scale(v, radius * Math.sin(angle))));
        loop.push(round(q[0], 4), round(q[1], 4), round(q[2], 4));
      }
      tubes.push(loop);
    }
    plans.time.push(round(tp, 3));
    plans.horizon.push(horizon);
    plans.tubes.push(tubes);
  }
  return plans;
}

function main() {
  const options = parseArgs(process.argv.slice(2));
  const random = makeRandom(20200814);
  const boxes = makeCorridor();
  const duration = options.laps * LAP;
  // CMPCC flies a little ahead of the reference's timing, slows down while its error is large and
  // catches up after.
  const cmpccProgress = (tau, e) => Math.min(1.15, Math.max(0.2, 1.06 - 1.8 * norm(e)));
  const common = { laps: options.laps, rate: options.rate, boxes, random };
  const cmpcc = fly({ ...common, stiffness: 40, damping: 11, progress: cmpccProgress, disturbed: true, solve: true });
  const tracking = fly({ ...common, stiffness: 4, damping: 1.2, progress: () => 1, disturbed: true, solve: false });

  const referenceSamples = { t: [], x: [], y: [], z: [] };
  for (let i = 0; i <= duration * 50; ++i) {
    const t = i / 50;
    const p = reference(t);
    referenceSamples.t.push(round(t, 3));
    referenceSamples.x.push(round(p[0], 4));
    referenceSamples.y.push(round(p[1], 4));
    referenceSamples.z.push(round(p[2], 4));
  }

  const hitIndex = Math.round(HIT.t * options.rate);
  const hitPoint = [cmpcc.series.x[hitIndex], cmpcc.series.y[hitIndex], cmpcc.series.z[hitIndex]];
  const data = {
    format: 'cmpcc-report-data',
    version: 2,
    title: `Sample run: figure-eight, ${options.laps} lap(s), hit at ${HIT.t} s and a fan`,
    reference: referenceSamples,
    corridor: boxes.map(boxFaces),
    disturbances: {
      impulses: [{ start: HIT.t, duration: HIT.duration, point: hitPoint, force: HIT.force }],
      fans: [{ box: { min: FAN.min, max: FAN.max }, wind: FAN.wind }],
      constant_wind: [0.3, 0, 0],
      gusts: [{ intensity: 0.4, correlation_time: 0.5 }],
    },
    controllers: {
      cmpcc: { label: 'CMPCC', series: cmpcc.series, plans: makePlans(cmpcc, boxes, options.planRate, cmpcc.series.time.at(-1)) },
      tracking: { label: 'Tracking baseline', series: tracking.series },
    },
  };
  if (options.undisturbed) {
    const calm = fly({ ...common, stiffness: 40, damping: 11, progress: cmpccProgress, disturbed: false, solve: false });
    data.undisturbed = { time: calm.series.time, ref_t: calm.series.ref_t };
  }
  const summary = {
    cmpcc: summarize(cmpcc.series, duration, cmpcc.series.solve_us),
    tracking: summarize(tracking.series, duration, null),
  };
  summary.cmpcc.iterations = {
    median: [...cmpcc.series.iterations].sort((a, b) => a - b)[Math.floor(cmpcc.series.iterations.length / 2)],
    max: Math.max(...cmpcc.series.iterations),
  };

  mkdirSync(options.out, { recursive: true });
  writeFileSync(join(options.out, 'summary.json'), JSON.stringify(summary, null, 2) + '\n');
  writeFileSync(join(options.out, 'report_data.json'), JSON.stringify(data) + '\n');
  console.log(`sample run written to ${options.out}`);
}

try {
  main();
} catch (error) {
  console.error(`make-sample-run: ${error.message}`);
  process.exit(2);
}
