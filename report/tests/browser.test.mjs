#!/usr/bin/env node
// The report in a real browser: headless Chromium from Debian (/usr/bin/chromium) driven by
// playwright-core. Generates a 60 s sample run, writes its report with `cmpcc report`, opens it
// from disk and checks what the issue asks: no console errors, a 3D canvas with content, a slider
// that moves the drone, data in every plot, a metrics table equal to summary.json and the size
// budget. Expectations come from the run folder's raw rows (log_cmpcc.csv, or report_data.json
// of the sample) and a hand-written list of the metrics, not from the page's own code. Times
// (render, playback) are printed, not asserted: the machine is shared; waits poll with deadlines.
// Screenshots go to the --out folder.
//
// Usage: node browser.test.mjs --cmpcc PATH/TO/cmpcc --out ARTIFACT_DIR [--chromium /usr/bin/chromium]

import { execFileSync } from 'node:child_process';
import { mkdirSync, mkdtempSync, readFileSync, rmSync, statSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { isDeepStrictEqual } from 'node:util';

import { chromium } from 'playwright-core';

const here = dirname(fileURLToPath(import.meta.url));
const SIZE_BUDGET = 5 * 1024 * 1024;  // bytes, from the issue
const RENDER_GOAL_MS = 2000;          // the goal, reported (not asserted)
const DEADLINE_MS = 20000;            // polling deadline of every wait: a hang, not a slow machine
const PLOTS = ['spatial', 'time-profile', 'tracking-error', 'clearance', 'speed', 'disturbance', 'solve-time', 'tube-active', 'solve-histogram'];
const CHROMIUM_FLAGS = ['--headless', '--no-sandbox', '--disable-gpu', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync'];

function parseArgs(argv) {
  const options = { cmpcc: null, out: null, chromium: '/usr/bin/chromium', source: 'sample' };
  for (let i = 0; i < argv.length; i += 2) {
    const key = argv[i].replace(/^--/, '');
    if (!(key in options) || argv[i + 1] === undefined) throw new Error(`bad argument '${argv[i]}'`);
    options[key] = key === 'source' ? argv[i + 1] : resolve(argv[i + 1]);
  }
  if (!options.cmpcc || !options.out) throw new Error('usage: browser.test.mjs --cmpcc PATH --out DIR [--chromium PATH]');
  return options;
}

const results = [];
async function check(name, body) {
  const started = Date.now();
  try {
    await body();
    results.push({ name, ok: true });
    console.log(`ok - ${name} (${Date.now() - started} ms)`);
  } catch (error) {
    results.push({ name, ok: false });
    console.log(`not ok - ${name}\n    ${String(error && error.stack ? error.stack : error).split('\n').join('\n    ')}`);
  }
}
function assert(condition, message) {
  if (!condition) throw new Error(message);
}

// Polls `probe` (async, returns a truthy value when done) until it succeeds or the deadline
// passes; returns { value, ms } with the time it took, for printing.
async function pollUntil(probe, what, deadlineMs = DEADLINE_MS) {
  const started = Date.now();
  for (;;) {
    const value = await probe();
    if (value) return { value, ms: Date.now() - started };
    if (Date.now() - started > deadlineMs) throw new Error(`${what}: not within ${deadlineMs} ms`);
    await new Promise((done) => setTimeout(done, 20));
  }
}

// The metrics summary.json has, written out by hand from docs/run-output.md (cmpcc fly) and
// report/tools/make-sample-run.mjs (the sample): the table must show exactly these, per controller.
const PERCENTILE_KEYS = ['median', 'p90', 'p99', 'max'];
const FLY_METRICS = ['completed', 'reached_end', 'flight_time_s', 'reference_duration_s',
  'rms_tracking_error_m', 'max_tracking_error_m', 'final_time_lag_s', 'max_time_lag_s',
  'min_clearance_m', 'corridor_exits', 'time_outside_s', 'collisions', 'min_obstacle_distance_m',
  'time_in_contact_s', 'max_speed_mps', 'max_acceleration_mps2',
  ...PERCENTILE_KEYS.map((k) => `solve_us.${k}`), ...PERCENTILE_KEYS.map((k) => `step_us.${k}`),
  ...PERCENTILE_KEYS.map((k) => `step_cpu_us.${k}`), 'mean_iterations', 'planner_steps', 'fallbacks', 'resets', 'stops', 'max_tube_slack_m',
  'failed_solves', 'cold_retries', 'rejected_estimates', 'faulted_odometry_steps',
  'skipped_planner_steps', 'wall_time_s', 'real_time_factor'];
const NULLABLE_METRICS = new Set(['min_obstacle_distance_m']);
const SAMPLE_METRICS = ['completed', 'flight_time_s', 'reference_duration_s', 'rms_tracking_error_m',
  'max_tracking_error_m', 'min_clearance_m', 'corridor_exits', 'time_outside_s', 'solve_us.median',
  'solve_us.p99', 'solve_us.max', 'fallbacks', 'mean_speed_mps'];
// Decimals each metric is shown with (docs/report.md: times 0.01 s, distances 1 mm, speeds and
// accelerations 0.01, microseconds 0.1 us, other non-integers 2 decimals), written out per key.
const DECIMALS = {
  flight_time_s: 2, reference_duration_s: 2, final_time_lag_s: 2, max_time_lag_s: 2, time_outside_s: 2,
  time_in_contact_s: 2, min_obstacle_distance_m: 3,
  wall_time_s: 2, rms_tracking_error_m: 3, max_tracking_error_m: 3, min_clearance_m: 3,
  max_tube_slack_m: 3, max_speed_mps: 2, mean_speed_mps: 2, max_acceleration_mps2: 2,
  mean_iterations: 2, real_time_factor: 2, 'iterations.median': 2, 'iterations.max': 2,
  ...Object.fromEntries(PERCENTILE_KEYS.flatMap((k) => [[`solve_us.${k}`, 1], [`step_us.${k}`, 1],
    [`step_cpu_us.${k}`, 1]])),
};
// A `cmpcc fly` run carries cmpcc's description of the metrics (docs/report.md): flags as yes /
// no, the decimals it states where they differ from the unit rule above, and "-" for the
// baseline's figures of the planner, which it does not run (written out here, not read from it).
const FLY_DECIMALS = { max_tube_slack_m: 4, real_time_factor: 1 };
const FLY_CMPCC_ONLY = [...PERCENTILE_KEYS.map((k) => `solve_us.${k}`),
  ...PERCENTILE_KEYS.map((k) => `step_us.${k}`), ...PERCENTILE_KEYS.map((k) => `step_cpu_us.${k}`),
  'mean_iterations', 'planner_steps', 'fallbacks', 'resets', 'stops', 'max_tube_slack_m',
  'failed_solves', 'cold_retries', 'rejected_estimates', 'faulted_odometry_steps',
  'skipped_planner_steps'];
const FLY_LABELS = { rms_tracking_error_m: 'rms tracking error (m)', 'solve_us.p99': 'solve p99 (us)',
  completed: 'completed', max_acceleration_mps2: 'max acceleration (m/s^2)' };
function expectedText(key, value, described) {
  if (described && typeof value === 'boolean') return value ? 'yes' : 'no';
  if (typeof value !== 'number') return typeof value === 'string' ? value : JSON.stringify(value);
  const decimals = described && key in FLY_DECIMALS ? FLY_DECIMALS[key] : DECIMALS[key];
  // The description knows a real from a count, so a real that happens to be whole (a 60 s flight)
  // keeps its decimals; without it, integers are shown whole.
  if (Number.isInteger(value) && !(described && decimals !== undefined)) return String(value);
  assert(decimals !== undefined, `no decimals written down for the non-integer metric ${key}`);
  const text = value.toFixed(decimals);
  return Number(text) === 0 ? text.replace('-', '') : text;
}
function expectedMetricKeys(source, controller) {
  if (source === 'fly') return FLY_METRICS;
  return controller === 'cmpcc' ? [...SAMPLE_METRICS, 'iterations.median', 'iterations.max'] : SAMPLE_METRICS;
}
function valueAtPath(object, path) {
  let value = object;
  for (const part of path.split('.')) value = value === undefined ? undefined : value[part];
  return value;
}

// The CMPCC vehicle positions as the run folder has them, before the report shrinks them:
// log_cmpcc.csv of a `cmpcc fly` run, else the sample's report_data.json series.
function rawRows(run) {
  let csv = null;
  try {
    csv = readFileSync(join(run, 'log_cmpcc.csv'), 'utf8');
  } catch {
    const series = JSON.parse(readFileSync(join(run, 'report_data.json'), 'utf8')).controllers.cmpcc.series;
    return { time: series.time, x: series.x, y: series.y, z: series.z };
  }
  const lines = csv.trim().split('\n');
  const header = lines[0].split(',');
  const column = (name) => header.indexOf(name);
  const [it, ix, iy, iz] = ['time', 'x', 'y', 'z'].map(column);
  assert(it >= 0 && ix >= 0 && iy >= 0 && iz >= 0, `log_cmpcc.csv header ${lines[0]}`);
  const rows = { time: [], x: [], y: [], z: [] };
  for (const line of lines.slice(1)) {
    const cells = line.split(',').map(Number);
    rows.time.push(cells[it]);
    rows.x.push(cells[ix]);
    rows.y.push(cells[iy]);
    rows.z.push(cells[iz]);
  }
  return rows;
}
// Largest acceleration (second differences) of the raw rows within 5 rows of t.
function localAcceleration(rows, t) {
  let j = 0;
  while (j + 2 < rows.time.length && rows.time[j + 1] <= t) ++j;
  let largest = 0;
  for (let i = Math.max(1, j - 5); i <= Math.min(rows.time.length - 2, j + 5); ++i) {
    const h = 0.5 * (rows.time[i + 1] - rows.time[i - 1]);
    const a = Math.hypot(...['x', 'y', 'z'].map((k) => rows[k][i + 1] - 2 * rows[k][i] + rows[k][i - 1])) / (h * h);
    largest = Math.max(largest, a);
  }
  return largest;
}
// Linear interpolation between the two raw rows around t (a plain scan).
function rawPositionAt(rows, t) {
  let i = 0;
  while (i + 2 < rows.time.length && rows.time[i + 1] <= t) ++i;
  const s = Math.min(1, Math.max(0, (t - rows.time[i]) / (rows.time[i + 1] - rows.time[i])));
  return ['x', 'y', 'z'].map((k) => rows[k][i] + (rows[k][i + 1] - rows[k][i]) * s);
}

async function launch(options, extraFlags = []) {
  const profile = mkdtempSync(join(tmpdir(), 'cmpcc-chromium-'));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: options.chromium,
    headless: true,
    args: [...CHROMIUM_FLAGS, ...extraFlags],
    viewport: { width: 1400, height: 1000 },
  });
  return {
    context,
    async close() {
      await context.close();
      rmSync(profile, { recursive: true, force: true });
    },
  };
}

// Opens the page and records what a person would see go wrong: console errors, uncaught
// exceptions and any request that is not for the file itself (the report must work offline).
async function openReport(context, url) {
  const page = await context.newPage();
  const problems = [];
  page.on('console', (message) => {
    if (message.type() === 'error') problems.push(`console error: ${message.text()}`);
  });
  page.on('pageerror', (error) => problems.push(`page error: ${error.message}`));
  page.on('request', (request) => {
    if (request.url() !== url) problems.push(`request to ${request.url()}`);
  });
  const started = Date.now();
  await page.goto(url);
  await page.waitForFunction(() => window.cmpccReport && (window.cmpccReport.ready || window.cmpccReport.error), null, { timeout: 30000 });
  const wallMs = Date.now() - started;
  const state = await page.evaluate(() => {
    const r = window.cmpccReport;
    return { ready: r.ready, error: r.error, webgl: r.webgl, renderMs: r.renderMs, buildMs: r.buildMs, timings: r.timings, end: r.end };
  });
  return { page, problems, wallMs, state };
}

// Fraction of canvas pixels that differ from the white background, and how many distinct
// coarse colours there are.
async function canvasStats(page) {
  return page.evaluate(() => {
    const source = document.querySelector('canvas.scene-canvas');
    const probe = document.createElement('canvas');
    probe.width = source.width;
    probe.height = source.height;
    const g = probe.getContext('2d');
    g.drawImage(source, 0, 0);
    const { data } = g.getImageData(0, 0, probe.width, probe.height);
    let painted = 0;
    const colours = new Set();
    let hash = 0;
    for (let i = 0; i < data.length; i += 4) {
      if (Math.abs(data[i] - 255) + Math.abs(data[i + 1] - 255) + Math.abs(data[i + 2] - 255) > 24) {
        ++painted;
        colours.add(`${data[i] >> 5},${data[i + 1] >> 5},${data[i + 2] >> 5}`);
      }
      hash = (hash * 31 + data[i] + 7 * data[i + 1] + 13 * data[i + 2]) >>> 0;
    }
    return { fraction: painted / (data.length / 4), colours: colours.size, hash, width: probe.width, height: probe.height };
  });
}

let options = null;
async function main() {
  options = parseArgs(process.argv.slice(2));
  mkdirSync(options.out, { recursive: true });
  // --source fly: a real 60 s flight of the figure-eight (three laps) by `cmpcc fly`, then the
  // README's main job (`cmpcc fly`, the default scenario);
  // --source sample: the synthetic run of tools/make-sample-run.mjs.
  const run = join(options.out, options.source === 'fly' ? 'fly-run-60s' : 'sample-run-60s');
  rmSync(run, { recursive: true, force: true });
  if (options.source === 'fly') {
    execFileSync(options.cmpcc, ['fly', '--scenario', 'figure-eight', '--laps', '3', '--out', run], { stdio: 'inherit' });
  } else {
    execFileSync(process.execPath, [join(here, '..', 'tools', 'make-sample-run.mjs'), run, '--laps', '3'], { stdio: 'inherit' });
  }
  const summary = JSON.parse(readFileSync(join(run, 'summary.json'), 'utf8'));

  let reportPath = null;
  await check('cmpcc report writes report.html and prints its path', () => {
    const printed = execFileSync(options.cmpcc, ['report', run], { encoding: 'utf8' }).trim();
    reportPath = join(run, 'report.html');
    assert(printed === reportPath, `printed '${printed}', expected '${reportPath}'`);
    statSync(reportPath);
  });
  if (!reportPath) return;
  const rows = rawRows(run);

  await check(`a 60 s flight's report is under 5 MB`, () => {
    const size = statSync(reportPath).size;
    console.log(`    report.html: ${(size / 1048576).toFixed(2)} MB for ${summary.cmpcc.flight_time_s} s (budget 5 MB)`);
    assert(size < SIZE_BUDGET, `${size} bytes`);
    assert(summary.cmpcc.flight_time_s >= 55, 'the sample is not a 60 s flight');
  });

  const url = pathToFileURL(reportPath).href;
  const browser = await launch(options);
  try {
    const { page: tab, problems, wallMs, state } = await openReport(browser.context, url);
    await check('page renders without console errors, exceptions or network requests', () => {
      assert(state.ready && !state.error, `not ready: ${state.error}`);
      assert(problems.length === 0, problems.join('\n'));
      // Reported, not asserted (a shared machine): the goal is the 2 s.
      console.log(`    render: ${state.renderMs.toFixed(0)} ms from navigation start to ready (build ${state.buildMs.toFixed(0)} ms: ` +
        `plots ${state.timings.plotsMs.toFixed(0)}, scene ${state.timings.sceneMs.toFixed(0)}, first frame ${state.timings.firstFrameMs.toFixed(0)}); ` +
        `wall clock ${wallMs} ms; goal ${RENDER_GOAL_MS} ms ${state.renderMs < RENDER_GOAL_MS ? 'met' : 'MISSED'}`);
    });
    await tab.screenshot({ path: join(options.out, 'report-full.png'), fullPage: true });

    await check('3D canvas renders non-blank pixels', async () => {
      assert(state.webgl, 'WebGL was not available');
      const stats = await canvasStats(tab);
      console.log(`    canvas ${stats.width}x${stats.height}: ${(100 * stats.fraction).toFixed(1)}% painted, ${stats.colours} colours`);
      assert(stats.fraction > 0.02, `only ${(100 * stats.fraction).toFixed(2)}% of the canvas is painted`);
      assert(stats.colours >= 6, `only ${stats.colours} distinct colours`);
    });

    const viewer = tab.locator('#viewer');
    await viewer.screenshot({ path: join(options.out, 'scene-t0.png') });
    await check('moving the slider moves the drone (and the plots\' cursors)', async () => {
      const before = await tab.evaluate(() => ({ p: cmpccReport.dronePosition('cmpcc'), s: cmpccReport.droneScreen('cmpcc'), t: cmpccReport.time }));
      const pixelsBefore = await canvasStats(tab);
      const cursorBefore = await tab.locator('#plot-tracking-error .cursor').getAttribute('x1');
      // A person clicks the slider track at 40 % of its length.
      await tab.locator('#time-slider').scrollIntoViewIfNeeded();
      const box = await tab.locator('#time-slider').boundingBox();
      await tab.mouse.click(box.x + 0.4 * box.width, box.y + box.height / 2);
      const { value: after } = await pollUntil(async () => {
        const now = await tab.evaluate(() => ({ p: cmpccReport.dronePosition('cmpcc'), s: cmpccReport.droneScreen('cmpcc'), t: cmpccReport.time, label: document.getElementById('time-label').textContent }));
        return now.t !== before.t ? now : null;
      }, 'the slider click to change the time');
      const end = state.end;
      assert(Math.abs(after.t - 0.4 * end) < 0.05 * end, `slider time ${after.t}, expected about ${0.4 * end}`);
      assert(after.label === `${after.t.toFixed(2)} s`, `time label '${after.label}'`);
      const moved = Math.hypot(after.p[0] - before.p[0], after.p[1] - before.p[1], after.p[2] - before.p[2]);
      assert(moved > 0.5, `drone moved ${moved} m`);
      // Where the raw rows of the run say the drone is at that time. The page draws the data
      // strided to at most 3000 samples (every 2nd row of a 60 s, 100 Hz log: h = 20 ms) and
      // rounded to 6 significant digits: linear interpolation over h differs from the rows' by at
      // most a h^2 / 8 (a: the largest acceleration of the rows around t), the rounding by
      // 5e-6 |p| per axis. Bound: twice their sum (~0.3 mm in smooth flight; a sample from the
      // wrong 10 ms row at 2 m/s is 20 mm off).
      const expected = rawPositionAt(rows, after.t);
      const error = Math.hypot(...after.p.map((v, a) => v - expected[a]));
      const bound = 2 * (localAcceleration(rows, after.t) * 0.02 * 0.02 / 8 + 5e-6 * Math.sqrt(3) * Math.hypot(...expected));
      assert(error < bound, `drone at ${after.p}, the run's rows say ${expected} (${(1000 * error).toFixed(3)} mm off, bound ${(1000 * bound).toFixed(3)} mm)`);
      // And exactly at a raw row's time, away from the slider's rounding. The row need not be
      // one of the strided samples (the writer also keeps the samples around exits and extremes,
      // which shifts the stride), so the same interpolation term applies.
      const row = Math.floor(0.7 * rows.time.length);
      const atRow = await tab.evaluate((t) => { cmpccReport.setTime(t); return cmpccReport.dronePosition('cmpcc'); }, rows.time[row]);
      const rowError = Math.hypot(atRow[0] - rows.x[row], atRow[1] - rows.y[row], atRow[2] - rows.z[row]);
      const rowBound = 2 * (localAcceleration(rows, rows.time[row]) * 0.02 * 0.02 / 8 +
        5e-6 * Math.sqrt(3) * Math.hypot(rows.x[row], rows.y[row], rows.z[row]));
      assert(rowError < rowBound, `at t = ${rows.time[row]} the drone is at ${atRow}, row ${row} says ${[rows.x[row], rows.y[row], rows.z[row]]}`);
      await tab.evaluate((t) => cmpccReport.setTime(t), after.t);
      const screen = Math.hypot(after.s[0] - before.s[0], after.s[1] - before.s[1]);
      assert(screen > 10, `drone moved ${screen} px on screen`);
      await pollUntil(async () => (await canvasStats(tab)).hash !== pixelsBefore.hash, 'the canvas to change');
      await pollUntil(async () => (await tab.locator('#plot-tracking-error .cursor').getAttribute('x1')) !== cursorBefore,
        'the plot cursor to move');
      console.log(`    t ${before.t.toFixed(2)} -> ${after.t.toFixed(2)} s: drone moved ${moved.toFixed(2)} m, ${screen.toFixed(0)} px; ` +
        `${(1000 * error).toFixed(3)} mm from the run's rows there (bound ${(1000 * bound).toFixed(3)} mm), ` +
        `${(1000 * rowError).toFixed(4)} mm at row ${row} (bound ${(1000 * rowBound).toFixed(4)} mm)`);
    });
    await viewer.screenshot({ path: join(options.out, 'scene-t40pct.png') });

    await check('play advances time and pause stops it', async () => {
      await tab.evaluate(() => cmpccReport.setTime(8));
      await tab.click('#play-button');
      const played = await pollUntil(() => tab.evaluate(() => cmpccReport.time > 8.1), 'playback to pass t = 8.1 s');
      await tab.click('#play-button');
      const paused = await tab.evaluate(() => cmpccReport.time);
      // Paused: twenty animation frames later the time has not moved.
      const later = await tab.evaluate(() => new Promise((done) => {
        let frames = 0;
        const next = () => (++frames >= 20 ? done(cmpccReport.time) : requestAnimationFrame(next));
        requestAnimationFrame(next);
      }));
      assert(later === paused, `time went on after pause: ${paused} -> ${later}`);
      assert((await tab.textContent('#play-button')) === 'Play', 'button does not read Play');
      console.log(`    playback passed 8.1 s after ${played.ms} ms of wall time; paused at ${paused.toFixed(3)} s`);
    });
    await tab.evaluate(() => cmpccReport.setTime(8.3));  // just after the hit, plan and tubes in view
    await viewer.screenshot({ path: join(options.out, 'scene-after-hit.png') });

    await check('orbit and zoom change the view', async () => {
      const before = await canvasStats(tab);
      await tab.locator('canvas.scene-canvas').scrollIntoViewIfNeeded();
      const box = await tab.locator('canvas.scene-canvas').boundingBox();
      await tab.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
      await tab.mouse.down();
      await tab.mouse.move(box.x + box.width / 2 + 120, box.y + box.height / 2 + 30, { steps: 5 });
      await tab.mouse.up();
      const orbited = await canvasStats(tab);
      assert(orbited.hash !== before.hash, 'dragging did not orbit');
      await tab.mouse.wheel(0, -400);
      await pollUntil(async () => (await canvasStats(tab)).hash !== orbited.hash, 'the wheel to zoom');
    });

    await check('every plot has data', async () => {
      const plots = await tab.evaluate(() => [...document.querySelectorAll('figure.plot')].map((f) => ({
        id: f.dataset.plot,
        points: Number(f.dataset.points),
        series: [...f.querySelectorAll('path.series')].map((p) => ({ label: p.dataset.label, segments: (p.getAttribute('d').match(/L/g) || []).length })),
        bars: f.querySelectorAll('rect.bar').length,
        bands: f.querySelectorAll('rect.band').length,
        xmax: Number(f.dataset.xmax),
        overflow: Number(f.dataset.overflow),
      })));
      for (const id of PLOTS) {
        const plot = plots.find((p) => p.id === id);
        assert(plot, `plot '${id}' is missing`);
        assert(plot.points > 10, `plot '${id}' has ${plot.points} points`);
        for (const s of plot.series) assert(s.segments > 10, `plot '${id}', series '${s.label}' has ${s.segments} segments`);
        if (id === 'solve-histogram') {
          assert(plot.bars > 3, `histogram has ${plot.bars} bars`);
          // The range ends at twice summary.json's p99, so that one preempted step of
          // milliseconds (a shared machine; the sample run has one of 40 ms) cannot squeeze
          // every other step into the first bar; the steps beyond are counted in the last bar.
          const p99 = Math.max(...Object.values(summary).map((m) => (m.solve_us ? m.solve_us.p99 : 0)));
          const max = Math.max(...Object.values(summary).map((m) => (m.solve_us ? m.solve_us.max : 0)));
          assert(plot.xmax <= 3 * p99, `histogram ends at ${plot.xmax} us, p99 ${p99} us`);
          assert(plot.overflow === 0 || max > plot.xmax, `histogram: ${plot.overflow} steps counted beyond ${plot.xmax} us, max ${max} us`);
        }
      }
      const labels = (id) => plots.find((p) => p.id === id).series.map((s) => s.label);
      assert(isDeepStrictEqual(labels('spatial'), ['reference', 'CMPCC', 'Tracking baseline']), `spatial: ${labels('spatial')}`);
      assert(isDeepStrictEqual(labels('time-profile'), ['reference', 'CMPCC', 'CMPCC without disturbance']), `time profile: ${labels('time-profile')}`);
      // The baseline leaves the corridor in the sample and on the figure-eight (its fan):
      // every controller's exits are marked.
      assert(summary.tracking.corridor_exits > 0, 'the baseline should leave the corridor');
      const exits = Object.values(summary).reduce((n, m) => n + m.corridor_exits, 0);
      for (const id of ['tracking-error', 'clearance']) {
        const bands = plots.find((p) => p.id === id).bands;
        assert(bands === exits, `plot '${id}' marks ${bands} exits, summary.json has ${exits}`);
      }
      // The tube-active plot shades every stretch of planner steps with a binding tube row.
      const tubeStretches = await tab.evaluate(() => {
        const { data } = JSON.parse(document.getElementById('cmpcc-report-data').textContent);
        let count = 0;
        for (const c of Object.values(data.controllers)) {
          const binding = c.series.tube_binding;
          if (!Array.isArray(binding)) continue;
          for (let i = 0; i < binding.length; ++i) if (binding[i] > 0 && !(binding[i - 1] > 0)) ++count;
        }
        return count;
      });
      const tubeBands = plots.find((p) => p.id === 'tube-active').bands;
      assert(tubeBands === tubeStretches, `plot 'tube-active' marks ${tubeBands} stretches, the data has ${tubeStretches}`);
      // The sample's drone comes within 0.4 m of the wall, where its tube binds.
      if (options.source !== 'fly') assert(tubeStretches > 0, 'the sample should have binding tube stretches');
      for (const id of PLOTS) await tab.locator(`#plot-${id}`).screenshot({ path: join(options.out, `plot-${id}.png`) });
    });

    await check('metrics table equals summary.json', async () => {
      const cells = await tab.evaluate(() => [...document.querySelectorAll('#metrics-table td')].map((td) => ({
        controller: td.dataset.controller, key: td.dataset.key, text: td.textContent, exact: td.dataset.value,
      })));
      const columns = await tab.evaluate(() => [...document.querySelectorAll('#metrics-table thead th[data-controller]')].map((th) => th.dataset.controller));
      assert(isDeepStrictEqual(columns, Object.keys(summary)), `columns ${columns}`);
      // Expected: the hand-written key list, each value read from summary.json by its path.
      const described = options.source === 'fly';
      const expected = new Map();
      const dashes = new Set();
      for (const name of Object.keys(summary)) {
        for (const key of expectedMetricKeys(options.source, name)) {
          if (described && name !== 'cmpcc' && FLY_CMPCC_ONLY.includes(key)) {
            dashes.add(`${name} ${key}`);
            continue;
          }
          const value = valueAtPath(summary[name], key);
          // min_obstacle_distance_m is null for a scenario without a world (the figure-eight).
          const scalar = value === null ? NULLABLE_METRICS.has(key) : value !== undefined && typeof value !== 'object';
          assert(scalar, `summary.json has no scalar ${name}.${key}: the key list or the summary is wrong`);
          expected.set(`${name} ${key}`, value);
        }
      }
      let compared = 0;
      for (const cell of cells) {
        const id = `${cell.controller} ${cell.key}`;
        if (dashes.has(id)) {
          assert(cell.text === '-' && cell.exact === undefined, `${id}: the baseline has no such figure, the table shows '${cell.text}'`);
          dashes.delete(id);
          continue;
        }
        if (!expected.has(id)) {
          assert(cell.text === '', `cell ${id} shows '${cell.text}', which is not a metric of the list`);
          continue;
        }
        const value = expected.get(id);
        if (value === null && described) {
          // A figure the flight has not (no obstacles): "-" as for the baseline's planner figures.
          assert(cell.text === '-' && cell.exact === undefined, `${id}: summary.json has null, the table shows '${cell.text}'`);
          expected.delete(id);
          continue;
        }
        // The exact value is kept (data-value, the tooltip); the text is rounded to its unit.
        const exact = typeof value === 'string' ? cell.exact : JSON.parse(cell.exact);
        assert(isDeepStrictEqual(exact, value), `${id}: data-value '${cell.exact}', summary.json has ${JSON.stringify(value)}`);
        assert(cell.text === expectedText(cell.key, value, described), `${id}: table shows '${cell.text}', expected '${expectedText(cell.key, value, described)}' for ${JSON.stringify(value)}`);
        expected.delete(id);
        ++compared;
      }
      assert(expected.size === 0, `not in the table: ${[...expected.keys()].join(', ')}`);
      assert(dashes.size === 0, `no dash for: ${[...dashes].join(', ')}`);
      if (described) {
        const labels = await tab.evaluate(() => Object.fromEntries([...document.querySelectorAll('#metrics-table tbody tr[data-key]')]
          .map((tr) => [tr.dataset.key, tr.querySelector('th').textContent])));
        for (const [key, label] of Object.entries(FLY_LABELS)) assert(labels[key] === label, `row ${key} is labelled '${labels[key]}', expected '${label}'`);
        const groups = await tab.locator('#metrics-table tbody tr.group').count();
        assert(groups >= 5, `${groups} group headings`);
      }
      console.log(`    ${compared} cells equal summary.json (exact in data-value, rounded in the text)`);
    });
    await tab.close();
  } finally {
    await browser.close();
  }

  // Without WebGL the page says so and shows everything else.
  const plain = await launch(options, ['--disable-webgl', '--disable-3d-apis']);
  try {
    const { page: tab, problems, state } = await openReport(plain.context, url);
    await check('without WebGL: a clear message, no errors, plots and table still there', async () => {
      assert(state.ready && !state.webgl, `ready ${state.ready}, webgl ${state.webgl}`);
      assert(problems.length === 0, problems.join('\n'));
      const message = await tab.textContent('.webgl-missing');
      assert(/3D view unavailable/.test(message), `message '${message}'`);
      assert((await tab.locator('figure.plot').count()) === PLOTS.length, 'plots missing');
      assert((await tab.locator('#metrics-table td').count()) > 10, 'table missing');
      await tab.evaluate(() => cmpccReport.setTime(10));  // the slider still drives the plots
      await tab.screenshot({ path: join(options.out, 'report-no-webgl.png') });
    });
  } finally {
    await plain.close();
  }

  // A room (boxes and a scanned point cloud) and a lap (boxes and pillars); once, with the sample.
  if (options.source !== 'fly') {
    await checkPlanReport('room');
    await checkPlanReport('lap');
  } else {
    await checkDefaultFlight();
    await checkUnmappedFlight();
  }
}

// The README's main job: `cmpcc fly` without arguments flies the default scenario, a
// planner-made room with a fan and a hit. Its report draws the room; the baseline leaves the
// corridor (each exit marked in the clearance plot) and CMPCC does not.
async function checkDefaultFlight() {
  const run = join(options.out, 'default-fly');
  rmSync(run, { recursive: true, force: true });
  execFileSync(options.cmpcc, ['fly', '--out', run], { stdio: 'inherit' });
  const summary = JSON.parse(readFileSync(join(run, 'summary.json'), 'utf8'));
  const data = JSON.parse(readFileSync(join(run, 'report_data.json'), 'utf8'));
  const browser = await launch(options);
  try {
    const { page: tab, problems, state } = await openReport(browser.context, pathToFileURL(join(run, 'report.html')).href);
    await check('default flight (room): its world is drawn, the baseline leaves, CMPCC does not', async () => {
      assert(state.ready && !state.error && state.webgl, `ready ${state.ready}, error ${state.error}, webgl ${state.webgl}`);
      assert(problems.length === 0, problems.join('\n'));
      assert(data.world && data.world.boxes.length > 0, 'the default scenario should have a world with boxes');
      const drawn = await tab.evaluate(() => window.cmpccReport.world);
      assert(drawn.boxes === data.world.boxes.length, `drew ${drawn.boxes} boxes of ${data.world.boxes.length}`);
      assert(summary.cmpcc.corridor_exits === 0, `CMPCC left the corridor ${summary.cmpcc.corridor_exits} times`);
      assert(summary.tracking.corridor_exits > 0, 'the baseline should leave the corridor');
      const bands = await tab.evaluate(() => document.querySelectorAll('#plot-clearance rect.band').length);
      assert(bands === summary.tracking.corridor_exits, `the clearance plot marks ${bands} exits, summary.json has ${summary.tracking.corridor_exits}`);
      console.log(`    ${drawn.boxes} boxes, ${drawn.points} points; exits: CMPCC ${summary.cmpcc.corridor_exits}, baseline ${summary.tracking.corridor_exits}`);
      await tab.screenshot({ path: join(options.out, 'default-fly-report-full.png'), fullPage: true });
    });
  } finally {
    await browser.close();
  }
}

// Obstacles not in the global map (`forest-unmapped`): drawn, the crossing ball moves with the
// replay's time as the simulator moved it (1 m/s), and both controllers collide.
async function checkUnmappedFlight() {
  const run = join(options.out, 'unmapped-fly');
  rmSync(run, { recursive: true, force: true });
  execFileSync(options.cmpcc, ['fly', '--scenario', 'forest-unmapped', '--out', run], { stdio: 'inherit' });
  const summary = JSON.parse(readFileSync(join(run, 'summary.json'), 'utf8'));
  const data = JSON.parse(readFileSync(join(run, 'report_data.json'), 'utf8'));
  const browser = await launch(options);
  try {
    const { page: tab, problems, state } = await openReport(browser.context, pathToFileURL(join(run, 'report.html')).href);
    await check('unmapped obstacles (forest-unmapped): drawn, the ball moves with the replay', async () => {
      assert(state.ready && !state.error && state.webgl, `ready ${state.ready}, error ${state.error}, webgl ${state.webgl}`);
      assert(problems.length === 0, problems.join('\n'));
      const unmapped = data.world.unmapped;
      assert(unmapped.length === 2, `${unmapped.length} unmapped obstacles in the data`);
      const at = (t) => tab.evaluate((time) => { cmpccReport.setTime(time); return cmpccReport.unmappedPositions(); }, t);
      const start = await at(0);
      const later = await at(2);
      assert(start.length === 2, `drew ${start.length} unmapped obstacles`);
      const moved = Math.hypot(...[0, 1, 2].map((i) => later[1][i] - start[1][i]));
      assert(Math.abs(moved - 2) < 1e-4, `the 1 m/s ball moved ${moved} m in 2 s`);
      assert(Math.hypot(...[0, 1, 2].map((i) => later[0][i] - start[0][i])) === 0, 'the standing pillar moved');
      for (const name of ['cmpcc', 'tracking']) {
        assert(summary[name].collisions > 0 && summary[name].completed === false, `${name}: ${summary[name].collisions} collisions`);
      }
    });
  } finally {
    await browser.close();
  }
}

// A plan without flights: `cmpcc scenario random --kind KIND` and `cmpcc plan`; the 3D view
// must draw the world's obstacles.
async function checkPlanReport(kind) {
  const dir = join(options.out, `plan-${kind}-3`);
  rmSync(dir, { recursive: true, force: true });
  mkdirSync(dir, { recursive: true });
  const scenario = join(dir, 'scenario.yaml');
  execFileSync(options.cmpcc, ['scenario', 'random', '--seed', '3', '--kind', kind, '--out', scenario], { stdio: 'inherit' });
  execFileSync(options.cmpcc, ['plan', '--scenario', scenario, '--out', join(dir, 'plan')], { stdio: 'inherit' });
  const data = JSON.parse(readFileSync(join(dir, 'plan', 'report_data.json'), 'utf8'));
  const plan = JSON.parse(readFileSync(join(dir, 'plan', 'plan.json'), 'utf8'));
  const url = pathToFileURL(join(dir, 'plan', 'report.html')).href;
  const browser = await launch(options);
  try {
    const { page: tab, problems, state } = await openReport(browser.context, url);
    await check(`plan report (${kind}): the world's obstacles are drawn`, async () => {
      assert(state.ready && !state.error && state.webgl, `ready ${state.ready}, error ${state.error}, webgl ${state.webgl}`);
      assert(problems.length === 0, problems.join('\n'));
      const drawn = await tab.evaluate(() => window.cmpccReport.world);
      const points = data.world.points.length / 3;
      if (kind === 'room') assert(data.world.boxes.length > 0 && points > 0, 'the random room should have boxes and a point cloud');
      if (kind === 'lap') assert(data.world.boxes.length > 0 && data.world.cylinders.length > 0, 'the random lap should have boxes and pillars');
      assert(drawn.boxes === data.world.boxes.length, `drew ${drawn.boxes} boxes of ${data.world.boxes.length}`);
      assert(drawn.cylinders === data.world.cylinders.length, `drew ${drawn.cylinders} cylinders of ${data.world.cylinders.length}`);
      // Points within the report's budget (docs/report.md: 20000): all of a room's 2000-point scan.
      assert(drawn.points === Math.min(points, 20000), `drew ${drawn.points} points of ${points}`);
      // 12 triangles per box, 4 per cylinder segment (24 segments: side and both caps).
      assert(drawn.triangles === 12 * drawn.boxes + 96 * drawn.cylinders, `${drawn.triangles} triangles`);
      // The obstacles are on screen: unticking "show obstacles" changes the picture, ticking it
      // again restores it.
      const shown = await canvasStats(tab);
      await tab.locator('#show-obstacles').uncheck();
      const hidden = await canvasStats(tab);
      assert(hidden.hash !== shown.hash, 'hiding the obstacles did not change the canvas');
      assert(hidden.fraction < shown.fraction, `painted ${hidden.fraction} without obstacles, ${shown.fraction} with`);
      await tab.locator('#show-obstacles').check();
      assert((await canvasStats(tab)).hash === shown.hash, 'showing the obstacles again differs');
      console.log(`    ${drawn.boxes} boxes, ${drawn.cylinders} cylinders, ${drawn.points} points; painted ${(100 * shown.fraction).toFixed(1)}% with, ${(100 * hidden.fraction).toFixed(1)}% without`);
      await tab.locator('#viewer').screenshot({ path: join(options.out, `plan-${kind}-scene.png`) });
    });
    await check(`plan report (${kind}): the plan table, no flight parts`, async () => {
      const cells = await tab.evaluate(() => [...document.querySelectorAll('#plan-table td')].map((td) => ({ key: td.dataset.key, text: td.textContent, exact: td.dataset.value })));
      assert(isDeepStrictEqual(cells.map((c) => c.key), Object.keys(plan)), `plan keys ${cells.map((c) => c.key)}`);
      for (const cell of cells) {
        const value = plan[cell.key];
        // The page's data is rounded to 6 significant digits (docs/report.md).
        const exact = JSON.parse(cell.exact);
        if (typeof value === 'number') assert(Math.abs(exact - value) <= 5e-6 * Math.abs(value), `${cell.key}: ${exact} vs ${value}`);
        else assert(exact === value, `${cell.key}: ${exact} vs ${value}`);
      }
      const duration = cells.find((c) => c.key === 'reference_duration_s');
      assert(duration.text === plan.reference_duration_s.toFixed(2), `duration shown as '${duration.text}'`);
      assert((await tab.locator('#metrics-table').count()) === 0, 'a plan has no metrics table');
      assert(await tab.locator('.timebar').isHidden(), 'the time bar is shown');
      assert((await tab.locator('figure.plot').count()) === 1, 'a plan shows the spatial profile only');
      await tab.screenshot({ path: join(options.out, `plan-${kind}-report-full.png`), fullPage: true });
    });
  } finally {
    await browser.close();
  }
}

try {
  await main();
} catch (error) {
  results.push({ name: 'set-up', ok: false });
  console.log(`not ok - set-up\n    ${error && error.stack ? error.stack : error}`);
}
const failed = results.filter((r) => !r.ok).length;
if (options) writeFileSync(join(options.out, 'results.json'), JSON.stringify(results, null, 2));
console.log(`${results.length - failed} passed, ${failed} failed`);
process.exit(failed === 0 ? 0 : 1);
