// The 3D view: corridor, reference, flown paths, drones, the current plan and its polygon tubes,
// and the disturbances. World frame z up, metres. Renders on demand (controls or time change).

import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { COLORS, boxCorners, fanRegion, lowerIndex, obstacleOffset, poseAt, unitVector, perpendicularBasis } from './data.js';

// One WebGL2 context (three.js needs WebGL2), made here rather than by three.js so that a browser
// without it gets a message instead of an error in the console.
function createContext(canvas) {
  try {
    return canvas.getContext('webgl2', {
      alpha: true, depth: true, stencil: false, antialias: true, premultipliedAlpha: true,
      preserveDrawingBuffer: true,  // lets tests and screenshots read the pixels back
      powerPreference: 'default',
    });
  } catch (error) {
    return null;
  }
}

function showMissing(container, text) {
  const message = document.createElement('div');
  message.className = 'webgl-missing';
  message.textContent = text;
  container.appendChild(message);
}

function lineFrom(xs, ys, zs, material) {
  const n = xs.length;
  const positions = new Float32Array(3 * n);
  for (let i = 0; i < n; ++i) {
    positions[3 * i] = xs[i];
    positions[3 * i + 1] = ys[i];
    positions[3 * i + 2] = zs[i];
  }
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(positions, 3));
  return new THREE.Line(geometry, material);
}

// All corridor faces in one translucent mesh (fan triangulation of each convex face) plus one
// set of edges, so that a corridor of hundreds of polyhedra is still two draw calls.
function corridorObjects(corridor) {
  const triangles = [];
  const edges = [];
  for (const polyhedron of corridor) {
    for (const face of polyhedron) {
      const k = face.length / 3;
      for (let i = 1; i + 1 < k; ++i) {
        triangles.push(face[0], face[1], face[2], face[3 * i], face[3 * i + 1], face[3 * i + 2],
          face[3 * i + 3], face[3 * i + 4], face[3 * i + 5]);
      }
      for (let i = 0; i < k; ++i) {
        const j = (i + 1) % k;
        edges.push(face[3 * i], face[3 * i + 1], face[3 * i + 2], face[3 * j], face[3 * j + 1], face[3 * j + 2]);
      }
    }
  }
  const group = new THREE.Group();
  const faces = new THREE.BufferGeometry();
  faces.setAttribute('position', new THREE.Float32BufferAttribute(triangles, 3));
  group.add(new THREE.Mesh(faces, new THREE.MeshBasicMaterial({
    color: COLORS.corridor, transparent: true, opacity: 0.08, side: THREE.DoubleSide, depthWrite: false,
  })));
  const lines = new THREE.BufferGeometry();
  lines.setAttribute('position', new THREE.Float32BufferAttribute(edges, 3));
  group.add(new THREE.LineSegments(lines, new THREE.LineBasicMaterial({ color: COLORS.corridor, transparent: true, opacity: 0.35 })));
  return group;
}

// The world's obstacles (docs/report.md, `world`): all boxes and cylinders in one opaque-ish
// mesh with one set of edges, the point cloud as one Points object, the world bounds as a
// wire box. Returns the group and what it drew (for the tests).
function worldObjects(world) {
  const triangles = [];
  const edges = [];
  // Box faces as corner indices of boxCorners (index = 4 sx + 2 sy + sz, s in {0, 1}).
  const faces = [[0, 1, 3, 2], [4, 6, 7, 5], [0, 4, 5, 1], [2, 3, 7, 6], [0, 2, 6, 4], [1, 5, 7, 3]];
  const push = (list, ...points) => { for (const p of points) list.push(p[0], p[1], p[2]); };
  for (const box of world.boxes || []) {
    const c = boxCorners(box);
    for (const [a, b, d, e] of faces) {
      push(triangles, c[a], c[b], c[d], c[a], c[d], c[e]);
      push(edges, c[a], c[b], c[b], c[d], c[d], c[e], c[e], c[a]);
    }
  }
  const segments = 24;
  for (const cylinder of world.cylinders || []) {
    const [x, y] = cylinder.center;
    const [z0, z1] = cylinder.z;
    const ring = (z) => Array.from({ length: segments }, (_, k) => {
      const a = (2 * Math.PI * k) / segments;
      return [x + cylinder.radius * Math.cos(a), y + cylinder.radius * Math.sin(a), z];
    });
    const bottom = ring(z0);
    const top = ring(z1);
    for (let k = 0; k < segments; ++k) {
      const j = (k + 1) % segments;
      push(triangles, bottom[k], bottom[j], top[j], bottom[k], top[j], top[k]);
      push(triangles, [x, y, z1], top[k], top[j], [x, y, z0], bottom[j], bottom[k]);
      push(edges, bottom[k], bottom[j], top[k], top[j]);
    }
  }
  const group = new THREE.Group();
  if (triangles.length) {
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.Float32BufferAttribute(triangles, 3));
    group.add(new THREE.Mesh(geometry, new THREE.MeshBasicMaterial({
      color: COLORS.obstacle, transparent: true, opacity: 0.3, side: THREE.DoubleSide, depthWrite: false,
    })));
    const lines = new THREE.BufferGeometry();
    lines.setAttribute('position', new THREE.Float32BufferAttribute(edges, 3));
    group.add(new THREE.LineSegments(lines, new THREE.LineBasicMaterial({ color: COLORS.obstacle })));
  }
  const cloud = world.points || [];
  if (cloud.length >= 3) {
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.Float32BufferAttribute(cloud, 3));
    group.add(new THREE.Points(geometry, new THREE.PointsMaterial({ color: COLORS.cloud, size: 3, sizeAttenuation: false })));
  }
  if (world.bounds) {
    const { min, max } = world.bounds;
    const geometry = new THREE.BoxGeometry(max[0] - min[0], max[1] - min[1], max[2] - min[2]);
    const box = new THREE.LineSegments(new THREE.EdgesGeometry(geometry), new THREE.LineBasicMaterial({ color: 0xb0b0b0 }));
    box.position.set((min[0] + max[0]) / 2, (min[1] + max[1]) / 2, (min[2] + max[2]) / 2);
    group.add(box);
  }
  return {
    group,
    drawn: {
      boxes: (world.boxes || []).length,
      cylinders: (world.cylinders || []).length,
      points: Math.floor(cloud.length / 3),
      triangles: triangles.length / 9,
    },
  };
}

// The obstacles not in the global map (world.unmapped): one mesh each, in their own colour, at
// their t = 0 place; setTime moves each by its motion.
function unmappedObjects(list) {
  const group = new THREE.Group();
  const items = [];
  const material = new THREE.MeshBasicMaterial({ color: COLORS.unmapped, transparent: true, opacity: 0.55, depthWrite: false });
  for (const obstacle of list) {
    let mesh;
    let center;
    if (obstacle.shape === 'box') {
      const [hx, hy, hz] = obstacle.half_extent;
      mesh = new THREE.Mesh(new THREE.BoxGeometry(2 * hx, 2 * hy, 2 * hz), material);
      const [w, x, y, z] = obstacle.rotation;
      mesh.quaternion.set(x, y, z, w);
      center = obstacle.center;
    } else if (obstacle.shape === 'cylinder') {
      const [z0, z1] = obstacle.z;
      mesh = new THREE.Mesh(new THREE.CylinderGeometry(obstacle.radius, obstacle.radius, z1 - z0, 24), material);
      // three.js cylinders stand along y; the world's along z.
      mesh.rotation.x = Math.PI / 2;
      center = [obstacle.center[0], obstacle.center[1], (z0 + z1) / 2];
    } else {
      mesh = new THREE.Mesh(new THREE.SphereGeometry(obstacle.radius, 24, 16), material);
      center = obstacle.center;
    }
    mesh.position.set(...center);
    group.add(mesh);
    items.push({ mesh, center, motion: obstacle.motion });
  }
  return { group, items };
}

// The taught path: a line through the waypoints (closed when the path is) and a dot on each.
function taughtPathObjects(path) {
  const w = path.waypoints;
  const loop = path.closed ? [...w, w[0], w[1], w[2]] : w;
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.Float32BufferAttribute(loop, 3));
  const group = new THREE.Group();
  group.add(new THREE.Line(geometry, new THREE.LineDashedMaterial({ color: COLORS.taught, dashSize: 0.3, gapSize: 0.2 })).computeLineDistances());
  const dots = new THREE.BufferGeometry();
  dots.setAttribute('position', new THREE.Float32BufferAttribute(w, 3));
  group.add(new THREE.Points(dots, new THREE.PointsMaterial({ color: COLORS.taught, size: 7, sizeAttenuation: false })));
  return group;
}

// A quadrotor of 0.4 m span: two arms, four rotor discs and a nose marker along body +x.
function droneModel(color) {
  const group = new THREE.Group();
  // Unlit materials: one shader program fewer to compile (slow on software WebGL), and a drone
  // this small reads well flat.
  const body = new THREE.MeshBasicMaterial({ color });
  const dark = new THREE.MeshBasicMaterial({ color: 0x333333 });
  const armGeometry = new THREE.BoxGeometry(0.4, 0.03, 0.02);
  for (const angle of [Math.PI / 4, -Math.PI / 4]) {
    const arm = new THREE.Mesh(armGeometry, body);
    arm.rotation.z = angle;
    group.add(arm);
  }
  const rotorGeometry = new THREE.CylinderGeometry(0.07, 0.07, 0.01, 20);
  for (let k = 0; k < 4; ++k) {
    const a = Math.PI / 4 + (k * Math.PI) / 2;
    const rotor = new THREE.Mesh(rotorGeometry, dark);
    rotor.rotation.x = Math.PI / 2;  // cylinder axis (y) onto body z
    rotor.position.set(0.14 * Math.cos(a), 0.14 * Math.sin(a), 0.02);
    group.add(rotor);
  }
  const hub = new THREE.Mesh(new THREE.BoxGeometry(0.09, 0.07, 0.05), body);
  group.add(hub);
  const nose = new THREE.Mesh(new THREE.ConeGeometry(0.025, 0.08, 12), body);
  nose.rotation.z = -Math.PI / 2;  // cone axis (y) onto body +x
  nose.position.set(0.09, 0, 0);
  group.add(nose);
  return group;
}

// A 1 m grid on the ground (z = 0) under the scene, and x/y/z axes of 0.5 m at the origin, in
// plain line materials (GridHelper and AxesHelper would each add a vertex-colour shader).
function groundGrid(bounds) {
  const x0 = Math.floor(bounds.min.x) - 1;
  const x1 = Math.ceil(bounds.max.x) + 1;
  const y0 = Math.floor(bounds.min.y) - 1;
  const y1 = Math.ceil(bounds.max.y) + 1;
  const points = [];
  for (let x = x0; x <= x1; ++x) points.push(x, y0, 0, x, y1, 0);
  for (let y = y0; y <= y1; ++y) points.push(x0, y, 0, x1, y, 0);
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.Float32BufferAttribute(points, 3));
  return new THREE.LineSegments(geometry, new THREE.LineBasicMaterial({ color: 0xdddddd }));
}

function axesMarker() {
  const group = new THREE.Group();
  [[0xd62728, [0.5, 0, 0]], [0x2ca02c, [0, 0.5, 0]], [0x1f77b4, [0, 0, 0.5]]].forEach(([color, end]) => {
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.Float32BufferAttribute([0, 0, 0, ...end], 3));
    group.add(new THREE.Line(geometry, new THREE.LineBasicMaterial({ color })));
  });
  return group;
}

function arrow(from, direction, length, color) {
  const d = new THREE.Vector3(...unitVector(direction));
  return new THREE.ArrowHelper(d, new THREE.Vector3(...from), length, color, Math.min(0.25, 0.3 * length), 0.1);
}

function disturbanceObjects(disturbances, bounds) {
  const group = new THREE.Group();
  const impulses = [];
  for (const hit of disturbances.impulses || []) {
    const direction = unitVector(hit.force);
    const length = 1.0;
    const tail = hit.point.map((v, a) => v - direction[a] * length);
    const marker = new THREE.Group();
    marker.add(arrow(tail, direction, length, COLORS.impulse));
    const dot = new THREE.Mesh(new THREE.SphereGeometry(0.06, 16, 12), new THREE.MeshBasicMaterial({ color: COLORS.impulse }));
    dot.position.set(...hit.point);
    marker.add(dot);
    group.add(marker);
    impulses.push({ hit, marker });
  }
  for (const fan of disturbances.fans || []) {
    const region = fanRegion(fan);
    const material = new THREE.MeshBasicMaterial({ color: COLORS.fan, transparent: true, opacity: 0.1, depthWrite: false, side: THREE.DoubleSide });
    const edgeMaterial = new THREE.LineBasicMaterial({ color: COLORS.fan });
    let geometry;
    let center;
    if (region.shape === 'cylinder') {
      const axis = new THREE.Vector3(...region.axis);
      geometry = new THREE.CylinderGeometry(region.radius, region.radius, axis.length(), 24, 1, true);
      center = new THREE.Vector3(...region.start).addScaledVector(axis, 0.5);
      const mesh = new THREE.Mesh(geometry, material);
      mesh.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), axis.clone().normalize());
      mesh.position.copy(center);
      group.add(mesh);
      const edges = new THREE.LineSegments(new THREE.EdgesGeometry(geometry), edgeMaterial);
      edges.quaternion.copy(mesh.quaternion);
      edges.position.copy(center);
      group.add(edges);
    } else {
      const size = region.max.map((v, a) => v - region.min[a]);
      geometry = new THREE.BoxGeometry(...size);
      center = new THREE.Vector3(...region.min.map((v, a) => v + size[a] / 2));
      const mesh = new THREE.Mesh(geometry, material);
      mesh.position.copy(center);
      group.add(mesh);
      const edges = new THREE.LineSegments(new THREE.EdgesGeometry(geometry), edgeMaterial);
      edges.position.copy(center);
      group.add(edges);
    }
    // Wind arrows through the region's centre and two offsets across it.
    const wind = unitVector(fan.wind);
    const [u, v] = perpendicularBasis(wind);
    const reach = region.shape === 'cylinder' ? region.radius : 0.25 * Math.min(...region.max.map((m, a) => m - region.min[a]));
    for (const [a, b] of [[0, 0], [1, 0], [-1, 0], [0, 1], [0, -1]]) {
      const start = [0, 1, 2].map((k) => center.getComponent(k) + reach * (a * u[k] + b * v[k]) - 0.5 * wind[k]);
      group.add(arrow(start, wind, 1.0, COLORS.fan));
    }
  }
  if (Array.isArray(disturbances.constant_wind) && Math.hypot(...disturbances.constant_wind) > 0) {
    const corner = [bounds.min.x, bounds.max.y, bounds.max.z];
    group.add(arrow(corner, disturbances.constant_wind, 1.2, 0x555555));
  }
  return { group, impulses };
}

/**
 * Builds the view in `container`. Returns null (after showing a message) when WebGL is missing.
 * The returned object: setTime(t), dronePosition(name), render(), canvas.
 */
export function createScene(container, data, controllers, timings = {}) {
  const started = performance.now();
  const canvas = document.createElement('canvas');
  const context = createContext(canvas);
  if (!context) {
    showMissing(container, '3D view unavailable: this browser could not start WebGL 2. The plots and metrics below are complete.');
    return null;
  }
  let renderer;
  try {
    renderer = new THREE.WebGLRenderer({ canvas, context, antialias: true, preserveDrawingBuffer: true });
  } catch (error) {
    showMissing(container, `3D view unavailable: WebGL failed to start (${error.message}).`);
    return null;
  }
  timings.rendererMs = performance.now() - started;
  canvas.className = 'scene-canvas';
  container.appendChild(canvas);
  renderer.setPixelRatio(Math.min(2, window.devicePixelRatio || 1));
  renderer.setClearColor(0xffffff, 1);

  const scene = new THREE.Scene();

  const ref = data.reference;
  scene.add(lineFrom(ref.x, ref.y, ref.z, new THREE.LineBasicMaterial({ color: COLORS.reference })));
  if (data.corridor && data.corridor.length) scene.add(corridorObjects(data.corridor));
  const world = data.world ? worldObjects(data.world) : null;
  if (world) scene.add(world.group);
  const unmapped = unmappedObjects((data.world && data.world.unmapped) || []);
  scene.add(unmapped.group);
  if (data.taught_path) scene.add(taughtPathObjects(data.taught_path));

  const bounds = new THREE.Box3().setFromObject(scene);
  for (const c of controllers) {
    for (let i = 0; i < c.series.x.length; ++i) bounds.expandByPoint(new THREE.Vector3(c.series.x[i], c.series.y[i], c.series.z[i]));
  }
  const size = bounds.getSize(new THREE.Vector3());
  const center = bounds.getCenter(new THREE.Vector3());

  scene.add(groundGrid(bounds), axesMarker());

  const disturbances = disturbanceObjects(data.disturbances || {}, bounds);
  scene.add(disturbances.group);

  const flights = controllers.map((c) => {
    const s = c.series;
    const ghost = lineFrom(s.x, s.y, s.z, new THREE.LineBasicMaterial({ color: c.color, transparent: true, opacity: 0.25 }));
    const flown = lineFrom(s.x, s.y, s.z, new THREE.LineBasicMaterial({ color: c.color }));
    const drone = droneModel(c.color);
    scene.add(ghost, flown, drone);
    return { c, flown, drone };
  });

  // The current plan: one line for the horizon, one LineSegments for all stage polygons, reused
  // across plans (buffers sized for the largest plan).
  const planned = controllers.find((c) => c.plans && c.plans.time.length);
  let plan = null;
  if (planned) {
    const maxHorizon = Math.max(...planned.plans.horizon.map((h) => h.length));
    const maxTube = Math.max(...planned.plans.tubes.map((stages) => stages.reduce((n, loop) => n + 2 * loop.length, 0)));
    const horizonGeometry = new THREE.BufferGeometry();
    horizonGeometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(Math.max(3, maxHorizon)), 3));
    const tubeGeometry = new THREE.BufferGeometry();
    tubeGeometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(Math.max(6, maxTube)), 3));
    const horizon = new THREE.Line(horizonGeometry, new THREE.LineBasicMaterial({ color: COLORS.horizon }));
    const horizonPoints = new THREE.Points(horizonGeometry, new THREE.PointsMaterial({ color: COLORS.horizon, size: 5, sizeAttenuation: false }));
    const tubes = new THREE.LineSegments(tubeGeometry, new THREE.LineBasicMaterial({ color: COLORS.tube }));
    for (const object of [horizon, horizonPoints, tubes]) object.frustumCulled = false;
    scene.add(horizon, horizonPoints, tubes);
    plan = { plans: planned.plans, horizonGeometry, tubeGeometry, shown: -1 };
  }

  const camera = new THREE.PerspectiveCamera(45, 16 / 9, 0.05, 500);
  camera.up.set(0, 0, 1);
  const distance = 0.8 * Math.max(size.x, size.y, size.z, 2);
  camera.position.set(center.x - 0.6 * distance, center.y - 1.0 * distance, center.z + 0.8 * distance);
  const controls = new OrbitControls(camera, canvas);
  controls.target.copy(center);
  controls.enableDamping = false;
  controls.screenSpacePanning = true;
  controls.update();

  function resize() {
    const width = Math.max(1, container.clientWidth);
    const height = Math.max(1, Math.round(width * 0.56));
    renderer.setSize(width, height, true);
    camera.aspect = width / height;
    camera.updateProjectionMatrix();
  }
  function render() {
    renderer.render(scene, camera);
  }
  controls.addEventListener('change', render);
  window.addEventListener('resize', () => {
    resize();
    render();
  });

  function showPlan(t) {
    if (!plan) return;
    const index = t < plan.plans.time[0] ? -1 : lowerIndex(plan.plans.time, t);
    if (index === plan.shown) return;
    plan.shown = index;
    const horizon = index >= 0 ? plan.plans.horizon[index] : [];
    const h = plan.horizonGeometry.attributes.position;
    h.array.set(horizon);
    h.needsUpdate = true;
    plan.horizonGeometry.setDrawRange(0, horizon.length / 3);
    const stages = index >= 0 ? plan.plans.tubes[index] : [];
    const segments = plan.tubeGeometry.attributes.position;
    let n = 0;
    for (const loop of stages) {
      const k = loop.length / 3;
      for (let i = 0; i < k; ++i) {
        const j = (i + 1) % k;
        segments.array.set([loop[3 * i], loop[3 * i + 1], loop[3 * i + 2], loop[3 * j], loop[3 * j + 1], loop[3 * j + 2]], n);
        n += 6;
      }
    }
    segments.needsUpdate = true;
    plan.tubeGeometry.setDrawRange(0, n / 3);
  }

  function setTime(t) {
    for (const f of flights) {
      const pose = poseAt(f.c.series, t);
      f.drone.position.set(...pose.position);
      const [w, x, y, z] = pose.quaternion;
      f.drone.quaternion.set(x, y, z, w);
      f.flown.geometry.setDrawRange(0, pose.index + 1);
    }
    for (const { hit, marker } of disturbances.impulses) {
      // The hit's marker grows while the force acts and for a moment after.
      const active = t >= hit.start && t <= hit.start + hit.duration + 0.5;
      marker.children[1].scale.setScalar(active ? 2.2 : 1);
    }
    for (const { mesh, center, motion } of unmapped.items) {
      const d = obstacleOffset(motion, t);
      mesh.position.set(center[0] + d[0], center[1] + d[1], center[2] + d[2]);
    }
    showPlan(t);
    render();
  }

  resize();
  timings.geometryMs = performance.now() - started - timings.rendererMs;
  return {
    canvas,
    setTime,
    render,
    /** What the world layer drew: {boxes, cylinders, points, triangles}, or null without a world. */
    world: world ? world.drawn : null,
    /** Positions of the unmapped obstacles' meshes (their centres at the time shown). */
    unmappedPositions() {
      return unmapped.items.map((item) => item.mesh.position.toArray());
    },
    /** Shows or hides the obstacles (the legend's checkbox); renders. */
    setWorldVisible(visible) {
      if (!world) return;
      world.group.visible = visible;
      unmapped.group.visible = visible;
      render();
    },
    dronePosition(name) {
      const f = flights.find((g) => g.c.name === name);
      return f ? f.drone.position.toArray() : null;
    },
    /** Pixel coordinates (CSS px, from the canvas' top-left) of a drone on screen. */
    droneScreen(name) {
      const f = flights.find((g) => g.c.name === name);
      if (!f) return null;
      const p = f.drone.position.clone().project(camera);
      const rect = canvas.getBoundingClientRect();
      return [((p.x + 1) / 2) * rect.width, ((1 - p.y) / 2) * rect.height];
    },
  };
}
