// The 3D view of a cloud2cad report: the scan points (coloured by face, kind or residual), the
// model as a shaded mesh with exact, tangent and approximate edges in their own styles,
// inferred faces translucent, rescan hints as markers; orbit, zoom, pan and click to pick a face.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

import { KIND_COLOURS, UNASSIGNED, drawColourBar, faceColour, heat, usePalette } from './colours.js';
import { loadReport } from './data.js';
import { buildTables, faceInfoHtml } from './tables.js';

const { report, scene: data } = loadReport();
usePalette(data.palette);
const faces = report.faces;
const kindOf = (face) => (face >= 0 && face < faces.length ? faces[face].type : 'unknown');

const view = document.getElementById('view');
const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(window.devicePixelRatio || 1);
renderer.setClearColor(0xf7f8fa);
view.prepend(renderer.domElement);

const scene = new THREE.Scene();
const camera = new THREE.PerspectiveCamera(40, 1, 1e-3, 1e3);
const controls = new OrbitControls(camera, renderer.domElement);
scene.add(new THREE.HemisphereLight(0xffffff, 0x667080, 2.2));
const sun = new THREE.DirectionalLight(0xffffff, 1.6);
scene.add(sun);

// --- points ---------------------------------------------------------------------------
const n = data.positions.length / 3;
const pointGeometry = new THREE.BufferGeometry();
pointGeometry.setAttribute('position', new THREE.BufferAttribute(data.positions, 3));
const pointColours = new Float32Array(n * 3);
pointGeometry.setAttribute('color', new THREE.BufferAttribute(pointColours, 3));
pointGeometry.computeBoundingSphere();
if (n === 0) {  // a report without points: frame the model
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(data.mesh.positions, 3));
  g.computeBoundingSphere();
  pointGeometry.boundingSphere = g.boundingSphere;
}
const radius = pointGeometry.boundingSphere.radius || 1;
// Points as big as the scan's spacing (wider when the page shows a subsample).
const pointSize = Math.max(report.spacing * 1.6 * Math.sqrt(Math.max(1, data.totalPoints / Math.max(n, 1))), radius * 2e-3);
const points = new THREE.Points(pointGeometry, new THREE.PointsMaterial({ size: pointSize, vertexColors: true }));
scene.add(points);

// Residual scale: the 99th percentile of |residual| over assigned points, at least the noise.
let residualMax = report.noise || 1e-9;
{
  const r = [];
  const step = Math.max(1, Math.floor(n / 100000));
  for (let i = 0; i < n; i += step) if (data.labels[i] >= 0) r.push(Math.abs(data.residuals[i]));
  r.sort((a, b) => a - b);
  if (r.length) residualMax = Math.max(residualMax, r[Math.floor(0.99 * (r.length - 1))]);
}

// --- model ------------------------------------------------------------------------------
const mesh = data.mesh;
const inferred = (face) => face >= 0 && face < faces.length && faces[face].inferred;
function faceMesh(wantInferred) {
  const idx = [];
  for (let t = 0; t < mesh.indices.length; t += 3)
    if (inferred(mesh.vertexFace[mesh.indices[t]]) === wantInferred)
      idx.push(mesh.indices[t], mesh.indices[t + 1], mesh.indices[t + 2]);
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(mesh.positions, 3));
  g.setAttribute('normal', new THREE.BufferAttribute(mesh.normals, 3));
  g.setAttribute('color', new THREE.BufferAttribute(new Float32Array(mesh.positions.length), 3));
  g.setIndex(idx);
  const m = new THREE.MeshLambertMaterial({
    vertexColors: true, side: THREE.DoubleSide,
    polygonOffset: true, polygonOffsetFactor: 1, polygonOffsetUnits: 1,
    transparent: wantInferred, opacity: wantInferred ? 0.3 : 1, depthWrite: !wantInferred,
  });
  return new THREE.Mesh(g, m);
}
const seenFaces = faceMesh(false);
const inferredFaces = faceMesh(true);
scene.add(seenFaces, inferredFaces);

const EDGE_STYLES = {
  exact: new THREE.LineBasicMaterial({ color: 0x111111 }),
  tangent: new THREE.LineDashedMaterial({ color: 0x1f4fd1, dashSize: radius * 0.02, gapSize: radius * 0.012 }),
  approximate: new THREE.LineDashedMaterial({ color: 0xd2331f, dashSize: radius * 0.006, gapSize: radius * 0.008 }),
};
const edges = {};
for (const [kind, material] of Object.entries(EDGE_STYLES)) {
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(data.edges[kind], 3));
  edges[kind] = new THREE.LineSegments(g, material);
  if (material.isLineDashedMaterial) edges[kind].computeLineDistances();
  scene.add(edges[kind]);
}

// --- rescan hints -----------------------------------------------------------------------
const HINT_COLOURS = { high_residual: 0xd2331f, low_density: 0xe08a00, unexplained: 0x8d3fd1, inferred: 0x1f4fd1 };
const hints = new THREE.Group();
const origin = new THREE.Vector3(...data.origin);
(report.rescan || []).forEach((h) => {
  const s = new THREE.Mesh(
    new THREE.SphereGeometry(Math.max(h.radius, radius * 0.02), 16, 10),
    new THREE.MeshBasicMaterial({ color: HINT_COLOURS[h.kind] ?? 0x444444, wireframe: true, transparent: true, opacity: 0.55 }));
  s.position.set(...h.center).sub(origin);
  hints.add(s);
});
scene.add(hints);

// --- colouring and selection ------------------------------------------------------------
let mode = 'face';
let selected = -1;
const colourBar = document.getElementById('colour-bar');

// A scene's objects by face id (-1 the support, -2 neither); one part is object 0 everywhere.
const objectOfFace = new Int32Array(faces.length).fill(report.support ? -2 : 0);
if (report.support) objectOfFace[report.support.face] = -1;
for (const o of report.objects || []) for (const f of o.faces) objectOfFace[f] = o.id;
const SUPPORT = [0.80, 0.76, 0.68];
function objectColour(f) {
  const o = f >= 0 && f < objectOfFace.length ? objectOfFace[f] : -2;
  return o >= 0 ? faceColour(o) : o === -1 ? SUPPORT : UNASSIGNED;
}

function pointColour(i) {
  const f = data.labels[i];
  if (mode === 'object') return objectColour(f);
  if (mode === 'residual') return f >= 0 ? heat(Math.abs(data.residuals[i]) / residualMax) : UNASSIGNED;
  if (mode === 'kind') return f >= 0 ? KIND_COLOURS[kindOf(f)] ?? KIND_COLOURS.unknown : UNASSIGNED;
  return faceColour(f);
}

function recolour() {
  for (let i = 0; i < n; i++) {
    let c = pointColour(i);
    if (selected >= 0 && data.labels[i] !== selected) c = c.map((x) => 0.25 * x + 0.6);
    pointColours.set(c, 3 * i);
  }
  pointGeometry.attributes.color.needsUpdate = true;
  for (const m of [seenFaces, inferredFaces]) {
    const col = m.geometry.attributes.color;
    for (let v = 0; v < mesh.vertexFace.length; v++) {
      const f = mesh.vertexFace[v];
      let c = mode === 'face' ? faceColour(f)
        : mode === 'object' ? objectColour(f)
          : KIND_COLOURS[kindOf(f)] ?? KIND_COLOURS.unknown;
      if (mode === 'residual') c = [0.8, 0.8, 0.82];
      if (f === selected) c = [1.0, 0.82, 0.2];
      col.array.set(c, 3 * v);
    }
    col.needsUpdate = true;
  }
  colourBar.hidden = mode !== 'residual';
  if (mode === 'residual') drawColourBar(colourBar, residualMax, data.unit);
  render();
}

const info = document.getElementById('face-info');
let faceRows = null;
function selectFace(face) {
  selected = face;
  for (const tr of faceRows.children) tr.classList.toggle('selected', Number(tr.dataset.face) === face);
  info.innerHTML = face >= 0 ? faceInfoHtml(faces[face], data.unit) : '';
  const row = faceRows.querySelector(`tr[data-face="${face}"]`);
  if (row) row.scrollIntoView({ block: 'nearest' });
  recolour();
}

function focusHint(i) {
  const h = report.rescan[i];
  controls.target.set(...h.center).sub(origin);
  controls.update();
  if (h.face >= 0) selectFace(h.face);
  else render();
}

faceRows = buildTables(report, data, selectFace, focusHint);

document.getElementById('legend').innerHTML =
  '<span class="edge-key" style="border-top:2px solid #111"></span>exact' +
  '<span class="edge-key" style="border-top:2px dashed #1f4fd1"></span>tangent' +
  '<span class="edge-key" style="border-top:2px dotted #d2331f"></span>approximate edge';

// --- picking ------------------------------------------------------------------------------
const raycaster = new THREE.Raycaster();
raycaster.params.Points.threshold = pointSize;

function pick(clientX, clientY) {
  const r = renderer.domElement.getBoundingClientRect();
  const ndc = new THREE.Vector2(((clientX - r.left) / r.width) * 2 - 1, -((clientY - r.top) / r.height) * 2 + 1);
  raycaster.setFromCamera(ndc, camera);
  const targets = [seenFaces, inferredFaces, points].filter((o) => o.visible);
  const hit = raycaster.intersectObjects(targets, false)[0];
  if (!hit) return -1;
  if (hit.object === points) return data.labels[hit.index];
  return mesh.vertexFace[hit.face.a];
}

let down = null;
renderer.domElement.addEventListener('pointerdown', (e) => { down = [e.clientX, e.clientY]; });
renderer.domElement.addEventListener('pointerup', (e) => {
  if (!down || Math.hypot(e.clientX - down[0], e.clientY - down[1]) > 4) return;
  selectFace(pick(e.clientX, e.clientY));
});

// --- layers, rendering ------------------------------------------------------------------
const layers = {
  'layer-points': [points], 'layer-model': [seenFaces], 'layer-inferred': [inferredFaces],
  'layer-exact': [edges.exact], 'layer-tangent': [edges.tangent], 'layer-approximate': [edges.approximate],
  'layer-hints': [hints],
};
for (const [id, objects] of Object.entries(layers))
  document.getElementById(id).addEventListener('change', (e) => {
    for (const o of objects) o.visible = e.target.checked;
    render();
  });
document.getElementById('colour-mode').addEventListener('change', (e) => {
  mode = e.target.value;
  recolour();
});

// Draws at the next animation frame, once however many changes asked for it.
let framePending = false;
function render() {
  if (framePending) return;
  framePending = true;
  requestAnimationFrame(() => {
    framePending = false;
    sun.position.copy(camera.position).add(new THREE.Vector3(radius, radius * 2, radius));
    renderer.render(scene, camera);
    if (!document.body.dataset.ready) {
      window.c2cReport.firstDrawMs = performance.now();
      document.body.dataset.ready = 'true';
    }
  });
}
function resize() {
  const w = view.clientWidth, h = view.clientHeight;
  renderer.setSize(w, h, false);
  camera.aspect = w / Math.max(h, 1);
  camera.updateProjectionMatrix();
  render();
}
controls.addEventListener('change', render);
new ResizeObserver(resize).observe(view);

const centre = pointGeometry.boundingSphere.center.clone();
camera.near = radius * 1e-3;
camera.far = radius * 100;
// First view: from the scanner when the scan says where it stood (up: the axis most across the
// line of sight, -y first as range images have it), else an isometric view with z up.
if (data.viewFrom) {
  const dir = new THREE.Vector3(...data.viewFrom).sub(centre).normalize();
  const up = [new THREE.Vector3(0, -1, 0), new THREE.Vector3(0, 0, 1)].reduce((a, b) =>
    Math.abs(a.dot(dir)) <= Math.abs(b.dot(dir)) ? a : b);
  camera.up.copy(up);
  camera.position.copy(centre).addScaledVector(dir, radius * 2.1);
} else {
  camera.up.set(0, 0, 1);
  camera.position.copy(centre).add(new THREE.Vector3(1.3, -2.0, 1.4).multiplyScalar(radius * 1.25));
}
controls.target.copy(centre);
controls.update();
resize();
recolour();

// What tests and benchmarks read: the page is drawn, how long that took, and where a face is.
window.c2cReport = {
  faces: faces.length,
  shownPoints: n,
  firstDrawMs: null,  // set when the first frame is drawn
  selected: () => selected,
  // Screen position (client pixels) of a visible point of `face` on the model, or null.
  faceScreenPosition(face) {
    const r = renderer.domElement.getBoundingClientRect();
    for (let t = 0; t < mesh.indices.length; t += 3) {
      const a = mesh.indices[t];
      if (mesh.vertexFace[a] !== face) continue;
      const p = new THREE.Vector3();
      for (let k = 0; k < 3; k++) p.add(new THREE.Vector3().fromArray(mesh.positions, 3 * mesh.indices[t + k]));
      p.divideScalar(3);
      const s = p.clone().project(camera);
      const x = r.left + ((s.x + 1) / 2) * r.width, y = r.top + ((1 - s.y) / 2) * r.height;
      if (Math.abs(s.x) < 0.95 && Math.abs(s.y) < 0.95 && pick(x, y) === face) return { x, y };
    }
    return null;
  },
};
