// Decodes a Draco file with npm's draco3d (its WebAssembly decoder) off the page's thread, for
// the split view's comparison pane. In: {bytes}; out: a level as src/worker.js posts them
// (positions, indices, colours; normals computed as for a .spm level without them).
import draco3d from 'draco3d';
import wasmUrl from 'draco3d/draco_decoder.wasm?url';
import { vertexNormals } from '../src/normals.js';

const module = fetch(wasmUrl).then((r) => r.arrayBuffer())
  .then((wasmBinary) => draco3d.createDecoderModule({ wasmBinary }));

self.onmessage = async ({ data }) => {
  const m = await module;
  const decoder = new m.Decoder();
  const mesh = new m.Mesh();
  try {
    const status = decoder.DecodeArrayToMesh(data.bytes, data.bytes.length, mesh);
    if (!status.ok()) throw new Error(`draco: ${status.error_msg()}`);
    const faces = mesh.num_faces();
    const points = mesh.num_points();
    const indexPtr = m._malloc(faces * 12);
    decoder.GetTrianglesUInt32Array(mesh, faces * 12, indexPtr);
    const indices = new Uint32Array(m.HEAPU32.buffer, indexPtr, 3 * faces).slice();
    m._free(indexPtr);
    const attribute = decoder.GetAttribute(mesh, decoder.GetAttributeId(mesh, m.POSITION));
    const positionPtr = m._malloc(points * 12);
    decoder.GetAttributeDataArrayForAllPoints(mesh, attribute, m.DT_FLOAT32, points * 12, positionPtr);
    const positions = new Float32Array(m.HEAPF32.buffer, positionPtr, 3 * points).slice();
    m._free(positionPtr);
    // Colours, as the .spm pane has them: red green blue (uchar) attributes.
    const attributes = [];
    const colorId = decoder.GetAttributeId(mesh, m.COLOR);
    if (colorId >= 0) {
      const color = decoder.GetAttribute(mesh, colorId);
      const k = color.num_components();
      const cp = m._malloc(points * k);
      decoder.GetAttributeDataArrayForAllPoints(mesh, color, m.DT_UINT8, points * k, cp);
      const rgb = new Uint8Array(m.HEAPU8.buffer, cp, points * k);
      ['red', 'green', 'blue'].forEach((name, c) => {
        attributes.push({ name, type: 'uchar', values: Uint8Array.from({ length: points }, (_, v) => rgb[k * v + c]) });
      });
      m._free(cp);
    }
    const normals = vertexNormals(positions, indices);
    const level = { positions, indices, normals, attributes, bytes: data.bytes.length, bytesConsumed: data.bytes.length,
      vertices: points, faces, totalVertices: points, complete: true };
    self.postMessage({ type: 'done', level }, [positions.buffer, indices.buffer, normals.buffer, ...attributes.map((a) => a.values.buffer)]);
  } catch (e) {
    self.postMessage({ type: 'error', message: e.message });
  } finally {
    m.destroy(mesh);
    m.destroy(decoder);
  }
};
