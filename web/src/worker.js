// The decoding thread of SPMLoader (src/SPMLoader.js): feeds the chunks it is sent to a
// Decoder and posts the current level back, its arrays transferred, at most once per
// `interval` ms (and always at the end), so the page's thread never decodes.
//
// Messages in: {type: 'start', interval, limits}, {type: 'chunk', bytes}, {type: 'end'}.
// Messages out: {type: 'header', header}, {type: 'level', level}, {type: 'done', level},
// {type: 'error', code, message}.
import { Decoder, SalientError } from './decoder.js';

// Chunks are fed in slices this long, so an update can be posted between two slices of a
// large chunk (a cached file arrives in a few big ones).
const SLICE = 16 * 1024;

let decoder = null;
let ready = null;
let interval = 250;
let lastPost = -Infinity;
let received = 0;
let headerSent = false;
let failed = false;

// Per-vertex normals from the triangles (area weighted), for shading levels without normals;
// computed here rather than by BufferGeometry.computeVertexNormals on the page's thread.
function vertexNormals(positions, indices) {
  const n = new Float32Array(positions.length);
  for (let t = 0; t < indices.length; t += 3) {
    const a = 3 * indices[t], b = 3 * indices[t + 1], c = 3 * indices[t + 2];
    const ux = positions[b] - positions[a], uy = positions[b + 1] - positions[a + 1], uz = positions[b + 2] - positions[a + 2];
    const vx = positions[c] - positions[a], vy = positions[c + 1] - positions[a + 1], vz = positions[c + 2] - positions[a + 2];
    const x = uy * vz - uz * vy, y = uz * vx - ux * vz, z = ux * vy - uy * vx;
    for (const i of [a, b, c]) {
      n[i] += x;
      n[i + 1] += y;
      n[i + 2] += z;
    }
  }
  for (let i = 0; i < n.length; i += 3) {
    const l = Math.hypot(n[i], n[i + 1], n[i + 2]) || 1;
    n[i] /= l;
    n[i + 1] /= l;
    n[i + 2] /= l;
  }
  return n;
}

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
