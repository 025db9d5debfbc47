// The salient viewer: a .spm stream refining while its bytes arrive (?src=URL or a dropped
// file), its numbers as it goes, a slider back through the levels received, and a split view
// (?src2=URL: a second stream, e.g. the data-driven split against middle cuts; or a Draco
// file, decoded by draco3d) with one camera for both panes.
//
// URL parameters: src, src2 (.spm or .drc), budget (bytes), bpv (target bits per vertex).
// For tests: window.salientEvents gets {pane, bytes, vertices, faces, ms, mainMs} per displayed
// update (mainMs: the page's thread's time for it),
// window.salientDone becomes true once every pane is complete, window.salientPly(pane, index)
// gives a level's PLY bytes (base64; the shown one by default), as `salient decode` writes them.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { SPMLoader, setLevel } from '../src/SPMLoader.js';
import { toPLY } from '../src/ply.js';

// The first stream's workers start before anything else on the page (their WebAssembly is ready
// when the first bytes come: docs/RESULTS.md §5).
let preloaded = new SPMLoader().preload();

const params = new URLSearchParams(location.search);
window.salientEvents = [];
window.salientDone = false;

const view = document.getElementById('view');
const renderer = new THREE.WebGLRenderer({ antialias: true });
renderer.setPixelRatio(window.devicePixelRatio);
renderer.setScissorTest(true);
view.appendChild(renderer.domElement);
const camera = new THREE.PerspectiveCamera(40, 1, 0.01, 1000);
camera.position.set(0, 0, 3);
const controls = new OrbitControls(camera, renderer.domElement);
controls.enableDamping = true;

const MAX_LEVELS = 48;  // levels kept for the slider; past that every other older one goes

function makePane(index) {
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(index ? 0x23262b : 0x1d1f23);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x444450, 1.6));
  // A head light: it follows the shared camera (render loop).
  const light = new THREE.DirectionalLight(0xffffff, 1.4);
  scene.add(light, light.target);
  const material = new THREE.MeshStandardMaterial({ color: 0xd8d2c8, roughness: 0.7, side: THREE.DoubleSide, flatShading: false });
  const mesh = new THREE.Mesh(new THREE.BufferGeometry(), material);
  mesh.frustumCulled = false;
  scene.add(mesh);
  return { index, scene, light, mesh, material, levels: [], shown: -1, live: true, done: false, name: '', statsEl: document.getElementById(`stats${index}`) };
}
const panes = [makePane(0)];
let framed = false;
let dirty = true;  // rendered on demand: a new level, a camera move, a resize
let lastSize = '';

function fmt(n) { return Math.round(n).toLocaleString('en-US'); }

function showStats(pane, level, ms) {
  const bpv = (8 * level.bytes) / level.totalVertices;
  pane.statsEl.textContent = `${pane.name}\n` +
    `bytes     ${fmt(level.bytes)}\n` +
    `bpv       ${bpv.toFixed(3)}\n` +
    `vertices  ${fmt(level.vertices)} of ${fmt(level.totalVertices)}\n` +
    `faces     ${fmt(level.faces)}\n` +
    (ms === undefined ? '' : `time      ${fmt(ms)} ms${level.complete ? ' (complete)' : ''}`);
}

function display(pane, i) {
  const level = pane.levels[i].level;
  // The newest level is in the loader's geometry; an older one gets a geometry of its own
  // (the arrays are shared, not copied).
  let geometry = pane.levels[i].geometry;
  if (!geometry || i !== pane.levels.length - 1) {
    geometry = new THREE.BufferGeometry();
    setLevel(geometry, level);
  }
  if (pane.mesh.geometry !== geometry) pane.mesh.geometry.dispose();
  pane.mesh.geometry = geometry;
  pane.material.vertexColors = geometry.hasAttribute('color');
  pane.material.needsUpdate = true;
  pane.shown = i;
  dirty = true;
  showStats(pane, level, pane.levels[i].ms);
  if (!framed && geometry.boundingSphere) {
    framed = true;
    const { center, radius } = geometry.boundingSphere;
    controls.target.copy(center);
    // Far enough that the sphere fits the pane across its narrower side.
    const paneAspect = view.clientWidth / panes.length / Math.max(1, view.clientHeight);
    const distance = radius / Math.sin(THREE.MathUtils.degToRad(camera.fov / 2)) / Math.min(1, paneAspect);
    camera.position.copy(center).add(new THREE.Vector3(0.35, 0.45, 1).normalize().multiplyScalar(distance * 1.05));
    camera.near = radius / 100;
    camera.far = radius * 100;
    camera.updateProjectionMatrix();
  }
}

const slider = document.getElementById('level');
const sliderLabel = document.getElementById('levelLabel');
function updateSlider() {
  const pane = panes[0];
  slider.max = String(Math.max(0, pane.levels.length - 1));
  slider.disabled = pane.levels.length < 2;
  if (pane.live) slider.value = slider.max;
  const entry = pane.levels[Number(slider.value)];
  sliderLabel.textContent = entry ? `${fmt(entry.level.bytes)} bytes` : '–';
}
controls.addEventListener('change', () => { dirty = true; });
slider.addEventListener('input', () => {
  const i = Number(slider.value);
  for (const pane of panes) {
    pane.live = i === pane.levels.length - 1;
    // The other pane follows by bytes received.
    const target = panes[0].levels[i]?.level.bytes ?? 0;
    let k = pane.levels.findIndex((e) => e.level.bytes >= target);
    if (pane !== panes[0] && k < 0) k = pane.levels.length - 1;
    if (pane === panes[0]) k = i;
    if (k >= 0) display(pane, k);
  }
  updateSlider();
});

function keep(pane, level, ms, firstChunkMs, geometry = null) {
  pane.levels.push({ level, ms, geometry });
  if (pane.levels.length > MAX_LEVELS) {
    // Thin out the older half, keep the newest levels all.
    pane.levels = pane.levels.filter((_, i) => i % 2 === 0 || i >= pane.levels.length - MAX_LEVELS / 2);
  }
  if (pane.live) display(pane, pane.levels.length - 1);
  if (pane.index === 0) updateSlider();
  window.salientEvents.push({ pane: pane.index, bytes: level.bytes, vertices: level.vertices, faces: level.faces, ms, firstChunkMs });
}

function fail(message) {
  const el = document.getElementById('error');
  el.style.display = 'block';
  el.textContent = message;
  console.error(message);
}

function finished(pane) {
  pane.done = true;
  if (panes.every((p) => p.done)) window.salientDone = true;
}

function openSpm(pane, url, name) {
  pane.name = name;
  const loader = preloaded ?? new SPMLoader();
  preloaded = null;
  if (params.has('budget')) loader.setByteBudget(Number(params.get('budget')));
  if (params.has('bpv')) loader.setTargetBpv(Number(params.get('bpv')));
  if (params.has('interval')) loader.setUpdateInterval(Number(params.get('interval')));
  loader.onUpdate = (geometry, info) => {
    const took = performance.now();
    keep(pane, info.level, info.ms, info.firstChunkMs, geometry);
    // The page's thread's time for this update: the loader's array swap and this display.
    window.salientEvents.at(-1).mainMs = info.mainMs + performance.now() - took;
  };
  loader.load(url, () => finished(pane), undefined, (e) => fail(`${name}: ${e.message}`));
}

function openDraco(pane, url, name) {
  pane.name = `${name} (Draco, draco3d)`;
  const started = performance.now();
  const worker = new Worker(new URL('./draco-worker.js', import.meta.url), { type: 'module' });
  worker.onmessage = ({ data }) => {
    worker.terminate();
    if (data.type === 'error') return fail(`${name}: ${data.message}`);
    keep(pane, data.level, performance.now() - started);
    finished(pane);
  };
  fetch(url).then((r) => {
    if (!r.ok) throw new Error(`HTTP ${r.status}`);
    return r.arrayBuffer();
  }).then((b) => worker.postMessage({ bytes: new Uint8Array(b) }, [b]), (e) => fail(`${name}: ${e.message}`));
}

function open(sources) {
  document.getElementById('hint').style.display = 'none';
  while (panes.length < sources.length) panes.push(makePane(panes.length));
  document.getElementById('stats1').style.display = sources.length > 1 ? 'block' : 'none';
  window.salientDone = false;
  framed = false;
  sources.forEach(({ url, name }, i) => {
    const pane = panes[i];
    Object.assign(pane, { levels: [], shown: -1, live: true, done: false });
    if (/\.drc$/i.test(name)) openDraco(pane, url, name); else openSpm(pane, url, name);
  });
  panes.length = sources.length;
}

// The canvas as it shows now, rendered and read in one task (a page screenshot waits for the
// compositor, by when a stream may have moved on), with the numbers of the levels shown.
window.salientCapture = () => {
  draw();
  return { png: renderer.domElement.toDataURL('image/png'),
    levels: panes.map((p) => ({ vertices: p.levels[p.shown]?.level.vertices ?? 0, bytes: p.levels[p.shown]?.level.bytes ?? 0 })) };
};

window.salientPly = (pane = 0, index = panes[pane].shown) => {
  const p = panes[pane];
  const bytes = toPLY(p.levels[index].level);
  let s = '';
  for (let i = 0; i < bytes.length; i += 0x8000) s += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  return btoa(s);
};

// Drag and drop: one file, or two for the split view.
addEventListener('dragover', (e) => { e.preventDefault(); document.body.classList.add('dragging'); });
addEventListener('dragleave', () => document.body.classList.remove('dragging'));
addEventListener('drop', (e) => {
  e.preventDefault();
  document.body.classList.remove('dragging');
  const files = [...e.dataTransfer.files].slice(0, 2);
  if (files.length) open(files.map((f) => ({ url: URL.createObjectURL(f), name: f.name })));
});

const sources = ['src', 'src2'].filter((k) => params.has(k)).map((k) => {
  const url = params.get(k);
  return { url, name: url.split('/').pop().split('?')[0] };
});
if (sources.length) open(sources);

function frame() {
  requestAnimationFrame(frame);
  window.salientFrames = (window.salientFrames ?? 0) + 1;
  if (controls.update()) dirty = true;
  const w = view.clientWidth;
  const h = view.clientHeight;
  if (`${w}x${h}` !== lastSize) {
    lastSize = `${w}x${h}`;
    dirty = true;
  }
  if (!dirty) return;
  dirty = false;
  draw();
}

function draw() {
  const w = view.clientWidth;
  const h = view.clientHeight;
  renderer.setSize(w, h, false);
  renderer.domElement.style.width = `${w}px`;
  renderer.domElement.style.height = `${h}px`;
  const pw = Math.floor(w / panes.length);
  camera.aspect = pw / h;
  camera.updateProjectionMatrix();
  panes.forEach((pane, i) => {
    renderer.setViewport(i * pw, 0, pw, h);
    renderer.setScissor(i * pw, 0, pw, h);
    pane.light.position.copy(camera.position);
    pane.light.target.position.copy(controls.target);
    renderer.render(pane.scene, camera);
  });
}
frame();
