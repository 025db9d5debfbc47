// The decoding thread of SPMLoader (src/SPMLoader.js): feeds the chunks it is sent to a
// Decoder and posts the current level back, its arrays transferred, at most once per
// `interval` ms (and always at the end), so the page's thread never decodes.
//
// Messages in: {type: 'start', interval, limits}, {type: 'chunk', bytes}, {type: 'end'}.
// Messages out: {type: 'header', header}, {type: 'level', level}, {type: 'done', level},
// {type: 'error', code, message}.
import { Decoder, SalientError } from './decoder.js';
import { vertexNormals } from './normals.js';

// Chunks are fed in slices this long, so an update can be posted between two slices of a
// large chunk (a cached file arrives in a few big ones), and the first level follows the first
// few kilobytes.
const SLICE = 4096;

let decoder = null;
let ready = null;
let interval = 250;
let lastPost = -Infinity;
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
  lastPost = performance.now();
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
    if (performance.now() - lastPost >= interval && !decoder.complete) post('level');
  }
}

self.onmessage = async ({ data }) => {
  if (data.type === 'start') {
    interval = data.interval ?? interval;
    ready = Decoder.create(data.limits ?? {}).then((d) => { decoder = d; }, fail);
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
