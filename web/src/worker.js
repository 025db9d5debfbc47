// The decoding threads of SPMLoader (src/SPMLoader.js). Each load runs two of these workers,
// one per role, so that the page's thread never decodes and decoding never waits for drawing:
// - the *finisher* (`draw: false`) feeds every chunk as it comes, sends the header, and posts
//   the last level at the end: a complete stream needs no placement, so it is quick to build;
// - the *drawer* (`draw: true`) is sent what arrived while it was busy, in one batch (it posts
//   `ready` when it wants more), and posts a level, its arrays transferred, every `interval`
//   ms of its own decoding. A level costs more to draw the larger it is (placement,
//   docs/FORMAT.md §6.1: 5–7 s in WASM for the 1M sphere past half its stream); in one worker,
//   decoding waited for those draws, and the 1M sphere's viewer at 10 Mbit/s took 8.5 s to show
//   a stream that had arrived in under a second (docs/RESULTS.md §5).
//
// Messages in: {type: 'start', draw, interval, limits}, {type: 'chunks', list} (Uint8Arrays),
// {type: 'end'} (finisher). Messages out: {type: 'header', header} and {type: 'done', level}
// (finisher), {type: 'ready'} and {type: 'level', level} (drawer), {type: 'error', code, message}.
import { createInstance, Decoder, SalientError } from './decoder.js';
import { vertexNormals } from './normals.js';

// Chunks are fed in slices this long, so that the drawer can draw between two slices of a big
// chunk (a cached file arrives in a few). Its first level is drawn after the first 512 bytes:
// coarse (34 vertices of the 150k painted sample, 101 of the 1M sphere, replaced about 0.5 s
// later), but on screen 69–85 ms after the first chunk; after 4 KB (555 and 1,203 vertices) it
// took 108–166 ms (docs/RESULTS.md §5).
const SLICE = 4096;
const FIRST_SLICE = 512;

// The WASM is fetched and compiled, and its instance made, as soon as the worker runs, before
// it is told to start: a worker from SPMLoader.preload() has it ready when the stream's first
// bytes come.
const instance = createInstance();
let decoder = null;
let ready = null;
let drawer = false;
let interval = 150;  // SPMLoader's updateInterval
let nextPost = -Infinity;  // when the drawer may post its next level
let drawTimer = null;
let drawnBytes = 0;  // the bytes the drawer's last level was drawn from
let received = 0;
let headerSent = false;
let failed = false;

function post(type) {
  const started = performance.now();
  const mesh = decoder.mesh();
  const header = decoder.header;
  const level = {
    ...mesh,
    normals: 'nx' in mesh.properties ? null : vertexNormals(mesh.positions, mesh.indices),
    bytes: received,
    bytesConsumed: decoder.bytesConsumed,
    vertices: mesh.positions.length / 3,
    faces: mesh.indices.length / 3,
    totalVertices: header.vertexCount,
    complete: decoder.complete,
    meshMs: performance.now() - started,
  };
  const transfer = [level.positions.buffer, level.indices.buffer, ...mesh.attributes.map((a) => a.values.buffer)];
  if (level.normals) transfer.push(level.normals.buffer);
  // `properties` holds the same arrays as `attributes`: sent once, rebuilt by the receiver.
  delete level.properties;
  self.postMessage({ type, level }, transfer);
  nextPost = performance.now() + interval;
}

function fail(e) {
  failed = true;
  const code = e instanceof SalientError ? e.code : 0;
  self.postMessage({ type: 'error', code, message: e.message });
}

// Feeds `bytes` slice by slice; returns false once the decoder has failed. The drawer draws
// between two slices once `interval` has passed since its last level: so that levels keep
// coming while the bytes arrive faster than they decode; its first level comes after
// FIRST_SLICE bytes.
function feed(bytes) {
  for (let at = 0, size; at < bytes.length; at += size) {
    size = drawer && drawnBytes === 0 ? FIRST_SLICE : SLICE;
    const slice = bytes.subarray(at, Math.min(bytes.length, at + size));
    received += slice.length;
    try {
      decoder.feed(slice);
    } catch (e) {
      fail(e);
      return false;
    }
    if (!decoder.hasHeader) continue;
    if (!headerSent) {
      headerSent = true;
      if (!drawer) self.postMessage({ type: 'header', header: decoder.header });
    }
    if (drawer && performance.now() >= nextPost) draw();
  }
  return true;
}

function draw() {
  clearTimeout(drawTimer);
  drawTimer = null;
  if (failed || decoder.complete || received === drawnBytes) return;
  post('level');
  drawnBytes = received;
}

self.onmessage = async ({ data }) => {
  if (data.type === 'start') {
    drawer = data.draw;
    interval = data.interval ?? interval;
    ready = Decoder.create(data.limits ?? {}, instance).then((d) => { decoder = d; }, fail);
    return;
  }
  await ready;
  if (failed) return;
  if (data.type === 'chunks') {
    for (const bytes of data.list) if (!feed(bytes)) return;
    if (!drawer) return;
    // The bytes of this batch not drawn yet are drawn when the interval is up, unless the next
    // batch comes first.
    if (received > drawnBytes && decoder.hasHeader) drawTimer ??= setTimeout(draw, Math.max(0, nextPost - performance.now()));
    self.postMessage({ type: 'ready' });
  } else if (data.type === 'end') {
    if (!decoder.hasHeader) {
      fail(new SalientError(3, 'input ends inside the stream header', 0));
      return;
    }
    post('done');
    decoder.dispose();
  }
};
