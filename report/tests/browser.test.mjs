#!/usr/bin/env node
// The report in a real browser: headless Chromium from Debian (/usr/bin/chromium) driven by
// playwright-core. Generates a 60 s sample run, writes its report with `cmpcc report`, opens it
// from disk and checks what the issue asks: no console errors, a 3D canvas with content, a slider
// that moves the drone, data in every plot, a metrics table equal to summary.json, the size
// budget and the render time. Screenshots go to the --out folder.
//
// Usage: node browser.test.mjs --cmpcc PATH/TO/cmpcc --out ARTIFACT_DIR [--chromium /usr/bin/chromium]

import { execFileSync } from 'node:child_process';
import { mkdirSync, mkdtempSync, readFileSync, rmSync, statSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { isDeepStrictEqual } from 'node:util';

import { chromium } from 'playwright-core';

import { flatten, poseAt } from '../src/data.js';

const here = dirname(fileURLToPath(import.meta.url));
const SIZE_BUDGET = 5 * 1024 * 1024;  // bytes, from the issue
const RENDER_GOAL_MS = 2000;          // the goal, reported
const RENDER_LIMIT_MS = 5000;         // asserted: generous, the machine may be shared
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

function embeddedData(html) {
  const open = '<script type="application/json" id="cmpcc-report-data">';
  const start = html.indexOf(open) + open.length;
  return JSON.parse(html.slice(start, html.indexOf('</script>', start)));
}

let options = null;
async function main() {
  options = parseArgs(process.argv.slice(2));
  mkdirSync(options.out, { recursive: true });
  // --source fly: a real 60 s flight of the default scenario (three laps) by `cmpcc fly`;
  // --source sample: the synthetic run of tools/make-sample-run.mjs.
  const run = join(options.out, options.source === 'fly' ? 'fly-run-60s' : 'sample-run-60s');
  rmSync(run, { recursive: true, force: true });
  if (options.source === 'fly') {
    execFileSync(options.cmpcc, ['fly', '--laps', '3', '--out', run], { stdio: 'inherit' });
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
  const html = readFileSync(reportPath, 'utf8');
  const page = embeddedData(html);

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
    });
    await check(`renders in under ${RENDER_LIMIT_MS} ms (goal ${RENDER_GOAL_MS} ms)`, () => {
      console.log(`    render: ${state.renderMs.toFixed(0)} ms from navigation start to ready (build ${state.buildMs.toFixed(0)} ms: ` +
        `plots ${state.timings.plotsMs.toFixed(0)}, scene ${state.timings.sceneMs.toFixed(0)}, first frame ${state.timings.firstFrameMs.toFixed(0)}); ` +
        `wall clock ${wallMs} ms; goal ${state.renderMs < RENDER_GOAL_MS ? 'met' : 'MISSED'}`);
      assert(state.renderMs < RENDER_LIMIT_MS, `${state.renderMs} ms`);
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
      const after = await tab.evaluate(() => ({ p: cmpccReport.dronePosition('cmpcc'), s: cmpccReport.droneScreen('cmpcc'), t: cmpccReport.time, label: document.getElementById('time-label').textContent }));
      const end = state.end;
      assert(Math.abs(after.t - 0.4 * end) < 0.05 * end, `slider time ${after.t}, expected about ${0.4 * end}`);
      assert(after.label === `${after.t.toFixed(2)} s`, `time label '${after.label}'`);
      const moved = Math.hypot(after.p[0] - before.p[0], after.p[1] - before.p[1], after.p[2] - before.p[2]);
      assert(moved > 0.5, `drone moved ${moved} m`);
      // Where the flown data says the drone is at that time.
      const expected = poseAt(page.data.controllers.cmpcc.series, after.t).position;
      const error = Math.hypot(...after.p.map((v, a) => v - expected[a]));
      assert(error < 1e-3, `drone at ${after.p}, data says ${expected}`);
      const screen = Math.hypot(after.s[0] - before.s[0], after.s[1] - before.s[1]);
      assert(screen > 10, `drone moved ${screen} px on screen`);
      const pixelsAfter = await canvasStats(tab);
      assert(pixelsAfter.hash !== pixelsBefore.hash, 'the canvas did not change');
      const cursorAfter = await tab.locator('#plot-tracking-error .cursor').getAttribute('x1');
      assert(cursorAfter !== cursorBefore, 'the plot cursor did not move');
      console.log(`    t ${before.t.toFixed(2)} -> ${after.t.toFixed(2)} s: drone moved ${moved.toFixed(2)} m, ${screen.toFixed(0)} px`);
    });
    await viewer.screenshot({ path: join(options.out, 'scene-t40pct.png') });

    await check('play advances time and pause stops it', async () => {
      await tab.evaluate(() => cmpccReport.setTime(8));
      await tab.click('#play-button');
      await tab.waitForTimeout(600);
      await tab.click('#play-button');
      const paused = await tab.evaluate(() => cmpccReport.time);
      await tab.waitForTimeout(300);
      const later = await tab.evaluate(() => cmpccReport.time);
      assert(paused > 8.1, `time ${paused} after playing 0.6 s`);
      assert(later === paused, `time went on after pause: ${paused} -> ${later}`);
      assert((await tab.textContent('#play-button')) === 'Play', 'button does not read Play');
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
      await tab.mouse.wheel(0, -400);
      await tab.waitForTimeout(100);
      const zoomed = await canvasStats(tab);
      assert(orbited.hash !== before.hash, 'dragging did not orbit');
      assert(zoomed.hash !== orbited.hash, 'the wheel did not zoom');
    });

    await check('every plot has data', async () => {
      const plots = await tab.evaluate(() => [...document.querySelectorAll('figure.plot')].map((f) => ({
        id: f.dataset.plot,
        points: Number(f.dataset.points),
        series: [...f.querySelectorAll('path.series')].map((p) => ({ label: p.dataset.label, segments: (p.getAttribute('d').match(/L/g) || []).length })),
        bars: f.querySelectorAll('rect.bar').length,
        bands: f.querySelectorAll('rect.band').length,
      })));
      for (const id of PLOTS) {
        const plot = plots.find((p) => p.id === id);
        assert(plot, `plot '${id}' is missing`);
        assert(plot.points > 10, `plot '${id}' has ${plot.points} points`);
        for (const s of plot.series) assert(s.segments > 10, `plot '${id}', series '${s.label}' has ${s.segments} segments`);
        if (id === 'solve-histogram') assert(plot.bars > 3, `histogram has ${plot.bars} bars`);
      }
      const labels = (id) => plots.find((p) => p.id === id).series.map((s) => s.label);
      assert(isDeepStrictEqual(labels('spatial'), ['reference', 'CMPCC', 'Tracking baseline']), `spatial: ${labels('spatial')}`);
      assert(isDeepStrictEqual(labels('time-profile'), ['reference', 'CMPCC', 'CMPCC without disturbance']), `time profile: ${labels('time-profile')}`);
      // The baseline leaves the corridor in the sample and in the default scenario (its fan):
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
        controller: td.dataset.controller, key: td.dataset.key, text: td.textContent,
      })));
      const columns = await tab.evaluate(() => [...document.querySelectorAll('#metrics-table thead th[data-controller]')].map((th) => th.dataset.controller));
      assert(isDeepStrictEqual(columns, Object.keys(summary)), `columns ${columns}`);
      const expected = new Map();
      for (const [name, metrics] of Object.entries(summary)) {
        for (const [key, value] of flatten(metrics)) expected.set(`${name} ${key}`, value);
      }
      let compared = 0;
      for (const cell of cells) {
        const id = `${cell.controller} ${cell.key}`;
        if (!expected.has(id)) {
          assert(cell.text === '', `cell ${id} shows '${cell.text}' but summary.json has no such metric`);
          continue;
        }
        const value = expected.get(id);
        const shown = typeof value === 'string' ? cell.text : JSON.parse(cell.text);
        assert(isDeepStrictEqual(shown, value), `${id}: table shows '${cell.text}', summary.json has ${JSON.stringify(value)}`);
        expected.delete(id);
        ++compared;
      }
      assert(expected.size === 0, `not in the table: ${[...expected.keys()].join(', ')}`);
      console.log(`    ${compared} cells equal summary.json`);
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
