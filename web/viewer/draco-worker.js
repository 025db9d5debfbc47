// Decodes a Draco file with npm's draco3d (its WebAssembly decoder) off the page's thread, for
// the split view's comparison pane. In: {bytes}; out: a level as src/worker.js posts them
// (positions, indices, colours; normals computed as for a .spm level without them).
import draco3d from 'draco3d';
import wasmUrl from 'draco3d/draco_decoder.wasm?url';
import { vertexNormals } from '../src/normals.js';
import { dracoDecode } from './draco_decode.js';

const module = fetch(wasmUrl).then((r) => r.arrayBuffer())
  .then((wasmBinary) => draco3d.createDecoderModule({ wasmBinary }));

self.onmessage = async ({ data }) => {
  try {
    const { positions, indices, attributes } = dracoDecode(await module, data.bytes);
    const normals = vertexNormals(positions, indices);
    const vertices = positions.length / 3;
    const level = { positions, indices, normals, attributes, bytes: data.bytes.length, bytesConsumed: data.bytes.length,
      vertices, faces: indices.length / 3, totalVertices: vertices, complete: true };
    self.postMessage({ type: 'done', level }, [positions.buffer, indices.buffer, normals.buffer, ...attributes.map((a) => a.values.buffer)]);
  } catch (e) {
    self.postMessage({ type: 'error', message: e.message });
  }
};
