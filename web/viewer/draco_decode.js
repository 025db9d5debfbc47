// A Draco file through draco3d's WebAssembly decoder into the arrays a salient level has
// (positions, indices, red green blue), copied out of its memory: shared by the split view's
// worker and the speed comparisons (viewer/bench.js, bench/bench.mjs), so both decoders are
// timed doing the same work.
export function dracoDecode(m, bytes, { colors = true } = {}) {
  const decoder = new m.Decoder();
  const mesh = new m.Mesh();
  try {
    const status = decoder.DecodeArrayToMesh(bytes, bytes.length, mesh);
    if (!status.ok()) throw new Error(`draco: ${status.error_msg()}`);
    const faces = mesh.num_faces();
    const points = mesh.num_points();
    const indexPtr = m._malloc(faces * 12);
    decoder.GetTrianglesUInt32Array(mesh, faces * 12, indexPtr);
    const indices = new Uint32Array(m.HEAPU32.buffer, indexPtr, 3 * faces).slice();
    m._free(indexPtr);
    const position = decoder.GetAttribute(mesh, decoder.GetAttributeId(mesh, m.POSITION));
    const positionPtr = m._malloc(points * 12);
    decoder.GetAttributeDataArrayForAllPoints(mesh, position, m.DT_FLOAT32, points * 12, positionPtr);
    const positions = new Float32Array(m.HEAPF32.buffer, positionPtr, 3 * points).slice();
    m._free(positionPtr);
    const attributes = [];
    const colorId = colors ? decoder.GetAttributeId(mesh, m.COLOR) : -1;
    if (colorId >= 0) {
      const color = decoder.GetAttribute(mesh, colorId);
      const k = color.num_components();
      const colorPtr = m._malloc(points * k);
      decoder.GetAttributeDataArrayForAllPoints(mesh, color, m.DT_UINT8, points * k, colorPtr);
      const rgb = new Uint8Array(m.HEAPU8.buffer, colorPtr, points * k);
      ['red', 'green', 'blue'].forEach((name, c) => {
        const values = new Uint8Array(points);
        for (let v = 0; v < points; ++v) values[v] = rgb[k * v + c];
        attributes.push({ name, type: 'uchar', values });
      });
      m._free(colorPtr);
    }
    return { positions, indices, attributes };
  } finally {
    m.destroy(mesh);
    m.destroy(decoder);
  }
}
