// Entry point of the report page: reads the embedded run, builds the metrics table, the 3D view,
// the plots and the time slider, and exposes `window.cmpccReport` for the browser tests.

import {
  COLORS, boxFootprint, controllerEntries, convexHull, cylinderFootprint, endTime, fanFootprint,
  flagIntervals, flatten, formatDescribed, formatMetric, formatValue, readEmbeddedData, valueAtPath,
} from './data.js';
import { histogram, linePlot } from './plots.js';
import { createScene } from './scene.js';

const api = { ready: false, renderMs: null, buildMs: null, webgl: false, time: 0, plots: {}, timings: {}, error: null };
window.cmpccReport = api;

function h(tag, attributes = {}, ...children) {
  const node = document.createElement(tag);
  for (const [key, value] of Object.entries(attributes)) {
    if (key === 'class') node.className = value;
    else node.setAttribute(key, value);
  }
  for (const child of children) node.append(child);
  return node;
}

// The metrics table. With the run's description of the metrics (report_data.json's `metrics`,
// written from cmpcc's one description): grouped, labelled with units, rounded to each metric's
// decimals, and "-" where a controller has no such figure. A run written before the description
// existed gets the summary's keys as they are.
function metricsTable(summary, description) {
  const controllers = Object.keys(summary);
  const head = h('tr', {}, h('th', { scope: 'col' }, 'metric'));
  for (const name of controllers) head.append(h('th', { scope: 'col', 'data-controller': name }, name));
  const body = h('tbody');
  const cell = (name, key, has, value, text) => {
    // Shown rounded to what the number means; the exact value stays in data-value and the tooltip.
    const attributes = { 'data-controller': name, 'data-key': key };
    if (has) Object.assign(attributes, { 'data-value': formatValue(value), title: formatValue(value) });
    const td = h('td', attributes, text);
    if (typeof value === 'number' || !has) td.className = 'number';
    if (value === false && key === 'completed') td.className = 'bad';
    return td;
  };
  if (Array.isArray(description)) {
    let group = null;
    for (const metric of description) {
      const values = controllers.map((name) => valueAtPath(summary[name], metric.key));
      if (values.every((value) => value === undefined)) continue;  // a long flight's only
      if (metric.group !== group) {
        group = metric.group;
        body.append(h('tr', { class: 'group' }, h('th', { scope: 'rowgroup', colspan: String(controllers.length + 1) }, group)));
      }
      const label = metric.unit ? `${metric.label} (${metric.unit})` : metric.label;
      const row = h('tr', { 'data-key': metric.key }, h('th', { scope: 'row', title: metric.key }, label));
      controllers.forEach((name, i) => {
        const has = values[i] !== undefined && values[i] !== null && metric.controllers.includes(name);
        row.append(cell(name, metric.key, has, values[i], has ? formatDescribed(metric, values[i]) : '-'));
      });
      body.append(row);
    }
  } else {
    const keys = [];
    const values = {};
    for (const name of controllers) {
      values[name] = new Map(flatten(summary[name] || {}));
      for (const key of values[name].keys()) if (!keys.includes(key)) keys.push(key);
    }
    for (const key of keys) {
      const row = h('tr', { 'data-key': key }, h('th', { scope: 'row' }, key));
      for (const name of controllers) {
        const has = values[name].has(key);
        const value = values[name].get(key);
        row.append(cell(name, key, has, value, has ? formatMetric(key, value) : ''));
      }
      body.append(row);
    }
  }
  return h('table', { id: 'metrics-table', class: 'metrics' }, h('thead', {}, head), body);
}

// The planner's numbers (report_data.json's `plan`), one row each, rounded like the metrics.
function planTable(plan) {
  const body = h('tbody');
  for (const [key, value] of Object.entries(plan)) {
    const cell = h('td', { 'data-key': key, 'data-value': formatValue(value), title: formatValue(value) }, formatMetric(key, value));
    if (typeof value === 'number') cell.className = 'number';
    body.append(h('tr', { 'data-key': key }, h('th', { scope: 'row' }, key), cell));
  }
  return h('table', { id: 'plan-table', class: 'metrics' }, h('thead', {}, h('tr', {}, h('th', { scope: 'col' }, 'plan'), h('th', { scope: 'col' }, 'value'))), body);
}

function figure(id, title, note = '') {
  const node = h('figure', { class: 'plot', 'data-plot': id, id: `plot-${id}` }, h('figcaption', {}, title));
  if (note) node.append(h('div', { class: 'plot-note' }, note));
  return node;
}

function buildPlots(grid, data, controllers) {
  const plots = {};
  const bandsFor = (list) => {
    const bands = [];
    for (const c of list) {
      if (!Array.isArray(c.series.outside)) continue;
      for (const [x0, x1] of flagIntervals(c.series.time, c.series.outside)) bands.push({ x0, x1, color: c.color });
    }
    return bands;
  };
  const bandLegend = (list) => list
    .filter((c) => Array.isArray(c.series.outside) && c.series.outside.some((v) => v))
    .map((c) => ({ label: `outside corridor (${c.label})`, color: c.color, band: true }));
  const impulses = (data.disturbances && data.disturbances.impulses) || [];
  const hitLines = impulses.map((hit) => ({ x: hit.start, color: COLORS.impulse, label: 'hit' }));

  // Spatial profile, seen from above (the paper's spatial-profile figure).
  const spatial = figure('spatial', 'Spatial profile (top-down, x-y)');
  grid.append(spatial);
  const polygons = (data.corridor || []).map((polyhedron) => ({
    points: convexHull(polyhedron.flatMap((face) => {
      const points = [];
      for (let i = 0; i < face.length; i += 3) points.push([face[i], face[i + 1]]);
      return points;
    })),
    fill: COLORS.corridor, opacity: 0.12,
  }));
  const corridorPolygons = polygons.length;
  for (const fan of (data.disturbances && data.disturbances.fans) || []) {
    polygons.push({ points: fanFootprint(fan), fill: COLORS.fan, stroke: COLORS.fan, opacity: 0.15 });
  }
  const fanPolygons = polygons.length - corridorPolygons;
  const world = data.world || {};
  for (const box of world.boxes || []) polygons.push({ points: boxFootprint(box), fill: COLORS.obstacle, stroke: COLORS.obstacle, opacity: 0.35 });
  for (const cylinder of world.cylinders || []) polygons.push({ points: cylinderFootprint(cylinder), fill: COLORS.obstacle, stroke: COLORS.obstacle, opacity: 0.35 });
  const obstaclePolygons = polygons.length - corridorPolygons - fanPolygons;
  const markers = impulses.map((hit) => {
    const n = Math.hypot(hit.force[0], hit.force[1]) || 1;
    return { x: hit.point[0], y: hit.point[1], dx: (0.8 * hit.force[0]) / n, dy: (0.8 * hit.force[1]) / n, color: COLORS.impulse, label: `hit ${hit.start} s` };
  });
  plots.spatial = linePlot(spatial, {
    xLabel: 'x (m)', yLabel: 'y (m)', equalAspect: true, polygons, markers,
    series: [
      { label: 'reference', color: COLORS.reference, x: data.reference.x, y: data.reference.y, width: 2.2 },
      ...controllers.map((c) => ({ label: c.label, color: c.color, x: c.series.x, y: c.series.y, width: 1.3 })),
    ],
    legendExtras: [
      { label: 'corridor', color: COLORS.corridor, band: true },
      ...(fanPolygons ? [{ label: 'fan region', color: COLORS.fan, band: true }] : []),
      ...(obstaclePolygons ? [{ label: 'obstacles', color: COLORS.obstacle, band: true }] : []),
    ],
  });
  // A plan without flights (`cmpcc plan`): nothing moves, so no time plots.
  if (!controllers.length) return plots;

  // Time profile: the reference time t the drone is at, against flight time.
  const timeProfile = figure('time-profile', 'Time profile (reference time t against flight time)');
  grid.append(timeProfile);
  const cmpcc = controllers.find((c) => c.name === 'cmpcc') || controllers[0];
  const timeSeries = [{ label: 'reference', color: COLORS.reference, x: data.reference.t, y: data.reference.t, width: 2.2 }];
  if (cmpcc && Array.isArray(cmpcc.series.ref_t)) timeSeries.push({ label: cmpcc.label, color: cmpcc.color, x: cmpcc.series.time, y: cmpcc.series.ref_t });
  if (data.undisturbed) {
    timeSeries.push({ label: `${cmpcc ? cmpcc.label : 'CMPCC'} without disturbance`, color: COLORS.undisturbed, x: data.undisturbed.time, y: data.undisturbed.ref_t, dash: '6 3' });
  }
  plots['time-profile'] = linePlot(timeProfile, { xLabel: 'flight time τ (s)', yLabel: 'reference time t (s)', series: timeSeries, vlines: hitLines, cursor: true });

  const timePlot = (id, title, yLabel, key, extra = {}) => {
    const node = figure(id, title);
    grid.append(node);
    const list = controllers.filter((c) => Array.isArray(c.series[key]));
    plots[id] = linePlot(node, {
      xLabel: 'flight time (s)', yLabel, cursor: true, vlines: hitLines,
      series: list.map((c) => ({ label: c.label, color: c.color, x: c.series.time, y: c.series[key] })),
      ...extra,
    });
  };
  timePlot('tracking-error', 'Tracking error', 'tracking error (m)', 'tracking_error', {
    bands: bandsFor(controllers), legendExtras: bandLegend(controllers),
  });
  timePlot('clearance', 'Clearance to the corridor boundary (negative: outside)', 'clearance (m)', 'clearance', {
    bands: bandsFor(controllers), legendExtras: bandLegend(controllers), hlines: [{ y: 0, color: '#000' }],
  });
  timePlot('speed', 'Speed', 'speed (m/s)', 'speed');

  // The push of the disturbances on each vehicle and what CMPCC's observer made of it.
  const pushNode = figure('disturbance', 'Disturbance: external acceleration on the vehicle and the CMPCC estimate');
  grid.append(pushNode);
  const pushSeries = [];
  for (const c of controllers) {
    if (Array.isArray(c.series.push)) pushSeries.push({ label: `${c.label}: push`, color: c.color, x: c.series.time, y: c.series.push, dash: '6 3' });
    if (Array.isArray(c.series.push_estimate)) pushSeries.push({ label: `${c.label}: estimate`, color: c.color, x: c.series.time, y: c.series.push_estimate });
  }
  plots.disturbance = linePlot(pushNode, { xLabel: 'flight time (s)', yLabel: '|acceleration| (m/s²)', cursor: true, vlines: hitLines, series: pushSeries });
  timePlot('solve-time', 'Solve time per planner step', 'solve time (µs)', 'solve_us');

  // When the tube acts: per planner step, the stages whose tube has a binding row (a row at its
  // bound or a slack in use), shaded where it is above 0.
  const tubed = controllers.filter((c) => Array.isArray(c.series.tube_binding));
  if (tubed.length) {
    const activeBands = [];
    let most = 1;
    for (const c of tubed) {
      for (const v of c.series.tube_binding) if (v > most) most = v;
      const active = c.series.tube_binding.map((v) => v > 0);
      for (const [x0, x1] of flagIntervals(c.series.time, active)) activeBands.push({ x0, x1, color: COLORS.tube });
    }
    timePlot('tube-active', 'Tube active: stages with a binding tube row, per planner step', 'binding stages', 'tube_binding', {
      bands: activeBands, yRange: [0, most * 1.06],
      legendExtras: tubed.map((c) => ({ label: `tube active (${c.label})`, color: COLORS.tube, band: true })),
    });
  }

  const hist = figure('solve-histogram', 'Solve time histogram');
  grid.append(hist);
  const solving = controllers.filter((c) => Array.isArray(c.series.solve_us));
  const summaryLines = [];
  let p99 = NaN;
  for (const c of solving) {
    const solve = data.summary && data.summary[c.name] && data.summary[c.name].solve_us;
    if (solve && typeof solve.median === 'number') summaryLines.push({ x: solve.median, color: c.color, label: `${c.label} median`, dash: '2 2' });
    if (solve && typeof solve.p99 === 'number') {
      summaryLines.push({ x: solve.p99, color: c.color, label: `${c.label} p99`, dash: '6 3' });
      p99 = Number.isNaN(p99) ? solve.p99 : Math.max(p99, solve.p99);
    }
  }
  plots['solve-histogram'] = histogram(hist, {
    xLabel: 'solve time (µs)', yLabel: 'planner steps', bins: 40,
    groups: solving.map((c) => ({ label: c.label, color: c.color, values: c.series.solve_us })),
    vlines: summaryLines,
    max: 2 * p99,
  });
  return plots;
}

function legendFor(controllers, data) {
  const items = [
    ['reference', COLORS.reference],
    ...controllers.map((c) => [`${c.label} (flown, drone)`, c.color]),
    ['corridor', COLORS.corridor],
  ];
  if (data.world) items.push(['obstacles (boxes, cylinders, point cloud)', COLORS.obstacle]);
  if (data.world && (data.world.unmapped || []).length) items.push(['obstacles not in the global map (moving with the replay)', COLORS.unmapped]);
  if (data.taught_path) items.push(['taught path (dashed, waypoints)', COLORS.taught]);
  if (controllers.some((c) => c.plans)) items.push(['planned horizon', COLORS.horizon], ['polygon tubes', COLORS.tube]);
  const d = data.disturbances || {};
  if ((d.impulses || []).length) items.push(['hit (point, force direction)', COLORS.impulse]);
  if ((d.fans || []).length) items.push(['fan region, wind direction', COLORS.fan]);
  const list = h('ul', { class: 'scene-legend' });
  for (const [label, color] of items) {
    const swatch = h('span', { class: 'swatch' });
    swatch.style.setProperty('--swatch', color);
    list.append(h('li', {}, swatch, label));
  }
  const notes = [];
  if (Array.isArray(d.constant_wind)) notes.push(`constant wind (${d.constant_wind.join(', ')}) m/s (grey arrow)`);
  for (const gust of d.gusts || []) notes.push(`gusts: ${gust.intensity} m/s per axis, correlation time ${gust.correlation_time} s`);
  for (const hit of d.impulses || []) {
    notes.push(`hit at ${hit.start} s for ${hit.duration} s, force (${hit.force.join(', ')}) N`);
  }
  if (data.world && data.world.points_total > (data.world.points || []).length / 3) {
    notes.push(`point cloud: ${(data.world.points || []).length / 3} of ${data.world.points_total} points shown`);
  }
  for (const note of notes) list.append(h('li', { class: 'note' }, note));
  if (data.world) {
    const toggle = h('input', { type: 'checkbox', id: 'show-obstacles', checked: '' });
    list.append(h('li', { class: 'note' }, h('label', {}, toggle, ' show obstacles')));
  }
  return list;
}

function main() {
  const start = performance.now();
  const root = document.getElementById('app');
  const embedded = readEmbeddedData(document);
  const data = { ...embedded.data, summary: embedded.summary };
  const controllers = controllerEntries(data);
  const end = endTime(controllers);

  document.title = data.title || 'cmpcc flight report';
  const subtitle = [embedded.source && embedded.source.run_dir ? `run: ${embedded.source.run_dir}` : '',
    controllers.length ? `flight ${end.toFixed(2)} s` : 'plan only (no flight)']
    .filter(Boolean).join(' · ');
  root.append(h('header', {}, h('h1', {}, data.title || 'cmpcc flight report'), h('div', { class: 'subtitle' }, subtitle)));

  const planOnly = controllers.length === 0;
  if (data.plan) root.append(h('section', { id: 'plan' }, h('h2', {}, 'Plan'), planTable(data.plan)));
  if (!planOnly) {
    root.append(h('section', { id: 'metrics' }, h('h2', {}, 'Metrics'), metricsTable(embedded.summary, data.metrics)));
  }

  const viewer = h('div', { class: 'viewer', id: 'viewer' });
  const slider = h('input', { type: 'range', id: 'time-slider', min: '0', max: String(end), step: 'any', value: '0', 'aria-label': 'flight time' });
  const play = h('button', { type: 'button', id: 'play-button' }, 'Play');
  const speed = h('select', { id: 'play-speed', 'aria-label': 'playback speed' });
  for (const s of [0.25, 0.5, 1, 2, 4]) speed.append(h('option', { value: String(s), ...(s === 1 ? { selected: '' } : {}) }, `${s}×`));
  const label = h('span', { id: 'time-label', class: 'time-label' }, '0.00 s');
  const bar = h('div', { class: 'timebar' }, play, slider, label, speed);
  const hint = h('div', { class: 'hint' }, 'Drag to orbit, right-drag or shift-drag to pan, wheel to zoom.');
  const legend = legendFor(controllers, data);
  if (planOnly) bar.style.display = 'none';
  root.append(h('section', { id: 'view' }, h('h2', {}, '3D view'), h('div', { class: 'scene-row' }, viewer, legend), bar, hint));

  const grid = h('div', { class: 'plot-grid' });
  root.append(h('section', { id: 'plots' }, h('h2', {}, 'Plots'), grid));
  const mark = performance.now();
  const plots = buildPlots(grid, data, controllers);
  api.timings.plotsMs = performance.now() - mark;

  const sceneStart = performance.now();
  const scene = createScene(viewer, data, controllers, api.timings);
  api.webgl = scene !== null;
  api.world = scene ? scene.world : null;
  const toggle = legend.querySelector('#show-obstacles');
  if (toggle && scene) toggle.addEventListener('change', () => scene.setWorldVisible(toggle.checked));
  api.timings.sceneMs = performance.now() - sceneStart;

  function setTime(t) {
    const clamped = Math.min(end, Math.max(0, t));
    api.time = clamped;
    label.textContent = `${clamped.toFixed(2)} s`;
    if (Number(slider.value) !== clamped) slider.value = String(clamped);
    for (const plot of Object.values(plots)) plot.setCursor(clamped);
    if (scene) scene.setTime(clamped);
  }
  slider.addEventListener('input', () => setTime(Number(slider.value)));

  let playing = false;
  let last = 0;
  function frame(now) {
    if (!playing) return;
    const dt = Math.min(0.1, (now - last) / 1000);
    last = now;
    const next = api.time + dt * Number(speed.value);
    setTime(next >= end ? end : next);
    if (next >= end) stop();
    else requestAnimationFrame(frame);
  }
  function stop() {
    playing = false;
    play.textContent = 'Play';
  }
  play.addEventListener('click', () => {
    if (playing) {
      stop();
      return;
    }
    if (api.time >= end) setTime(0);
    playing = true;
    play.textContent = 'Pause';
    last = performance.now();
    requestAnimationFrame(frame);
  });

  const frameStart = performance.now();
  setTime(0);
  api.timings.firstFrameMs = performance.now() - frameStart;
  api.setTime = setTime;
  api.end = end;
  api.dronePosition = (name) => (scene ? scene.dronePosition(name) : null);
  api.droneScreen = (name) => (scene ? scene.droneScreen(name) : null);
  api.unmappedPositions = () => (scene ? scene.unmappedPositions() : []);
  for (const [id, plot] of Object.entries(plots)) api.plots[id] = plot.points;
  api.buildMs = performance.now() - start;
  // From navigation start: parsing the page, the data and the bundle, and the first frame.
  api.renderMs = performance.now();
  api.ready = true;
}

try {
  main();
} catch (error) {
  api.error = String(error && error.stack ? error.stack : error);
  const box = document.createElement('pre');
  box.className = 'fatal';
  box.textContent = `The report could not be shown: ${error.message}`;
  document.body.prepend(box);
  throw error;
}
