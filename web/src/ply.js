// Binary PLY of a decoded level, byte for byte what `salient decode -o OUT.ply` writes
// (src/io/ply_writer.cpp): the same header lines, then per vertex x y z as float32 and each
// attribute in its type, then per face a uchar 3 and three uint32, all little-endian.

// A PLY header token cannot hold blanks (as ply_writer.cpp's ply_name).
function plyName(name) {
  return name === '' ? 'unnamed' : name.replace(/[ \t\n\r]/g, '_');
}

/** The PLY file of `mesh` (as Decoder.mesh() returns it) as a Uint8Array. */
export function toPLY(mesh) {
  const vertices = mesh.positions.length / 3;
  const faces = mesh.indices.length / 3;
  let header = 'ply\nformat binary_little_endian 1.0\ncomment written by salient\n';
  header += `element vertex ${vertices}\n`;
  for (const axis of ['x', 'y', 'z']) header += `property float ${axis}\n`;
  for (const a of mesh.attributes) header += `property ${a.type} ${plyName(a.name)}\n`;
  header += `element face ${faces}\nproperty list uchar uint vertex_indices\nend_header\n`;
  const head = new TextEncoder().encode(header);

  const sizes = mesh.attributes.map((a) => a.values.BYTES_PER_ELEMENT);
  const record = 12 + sizes.reduce((s, b) => s + b, 0);
  const out = new Uint8Array(head.length + vertices * record + faces * 13);
  out.set(head);
  const view = new DataView(out.buffer);
  let at = head.length;
  if (mesh.attributes.length === 0) {
    // Records are the positions themselves: one copy of their bytes.
    out.set(new Uint8Array(mesh.positions.buffer, mesh.positions.byteOffset, 12 * vertices), at);
    at += 12 * vertices;
  } else {
    // Byte views of every array, interleaved a record at a time (little-endian hosts only,
    // which WebAssembly is).
    const bytes = [mesh.positions, ...mesh.attributes.map((a) => a.values)]
      .map((v) => new Uint8Array(v.buffer, v.byteOffset, v.byteLength));
    const width = [12, ...sizes];
    for (let v = 0; v < vertices; ++v) {
      for (let k = 0; k < bytes.length; ++k) {
        const w = width[k];
        out.set(bytes[k].subarray(v * w, v * w + w), at);
        at += w;
      }
    }
  }
  const idx = mesh.indices;
  for (let f = 0; f < faces; ++f) {
    out[at] = 3;
    view.setUint32(at + 1, idx[3 * f], true);
    view.setUint32(at + 5, idx[3 * f + 1], true);
    view.setUint32(at + 9, idx[3 * f + 2], true);
    at += 13;
  }
  return out;
}
