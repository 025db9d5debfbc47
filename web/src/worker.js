// The decoding thread of SPMLoader (src/SPMLoader.js): feeds the chunks it is sent to a
// Decoder and posts the current level back, its arrays transferred, at most once per
// `interval` ms (and always at the end), so the page's thread never decodes. A level costs
// more to draw the larger it is (placement, docs/FORMAT.md §6.1: 7–9 s in WASM for the 1M sphere
// past half its stream), so after each level the worker decodes for at least DRAW_SHARE times
// what drawing it took. Drawing every `interval` kept the viewer of the 1M sphere busy for 104 s
// on a stream that arrived at 10 Mbit/s in under a second; now it is done in 8.5 s. On a slow
// network, where the worker waits for bytes anyway, levels come less often (docs/RESULTS.md §5).
//
// Messages in: {type: 'start', interval, limits}, {type: 'chunk', bytes}, {type: 'end'}.
// Messages out: {type: 'header', header}, {type: 'level', level}, {type: 'done', level},
// {type: 'error', code, message}.
import { createInstance, Decoder, SalientError } from './decoder.js';
import { vertexNormals } from './normals.js';

// Chunks are fed in slices this long, so an update can be posted between two slices of a
// large chunk (a cached file arrives in a few big ones), and the first level follows the first
// few kilobytes.
const SLICE = 4096;
const DRAW_SHARE = 3;

// The WASM is fetched and compiled, and its instance made, as soon as the worker runs, before
// it is told to start: a worker from SPMLoader.preload() has it ready when the stream's first
// bytes come.
const instance = createInstance();
let decoder = null;
let ready = null;
let interval = 250;
let nextPost = -Infinity;  // when the next level may be posted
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
  const now = performance.now();
  nextPost = now + Math.max(interval, DRAW_SHARE * (now - started));
}

function fail(e) {
  failed = true;
  const code = e instanceof SalientError ? e.code : 0;
  self.postMessage({ type: 'error', code, message: e.message });
}

function feed(bytes) {
  for (let at = 0; at < bytes.length && !failed; at += SLICE) {
    const slice = bytes.subarray(at, Math.min(bytes.length, at + SLICE));
    received += slice.length;
    try {
      decoder.feed(slice);
    } catch (e) {
      fail(e);
      return;
    }
    if (!decoder.hasHeader) continue;
    if (!headerSent) {
      headerSent = true;
      self.postMessage({ type: 'header', header: decoder.header });
    }
    if (performance.now() >= nextPost && !decoder.complete) post('level');
  }
}

self.onmessage = async ({ data }) => {
  if (data.type === 'start') {
    interval = data.interval ?? interval;
    ready = Decoder.create(data.limits ?? {}, instance).then((d) => { decoder = d; }, fail);
    return;
  }
  await ready;
  if (failed) return;
  if (data.type === 'chunk') {
    feed(data.bytes);
  } else if (data.type === 'end') {
    if (!decoder.hasHeader) {
      fail(new SalientError(3, 'input ends inside the stream header', 0));
      return;
    }
    post('done');
    decoder.dispose();
  }
};
