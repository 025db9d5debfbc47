// Decode speed in the browser (web/bench/bench.mjs opens this page): the whole .spm stream with
// salient-decoder against the Draco file of the same mesh with draco3d's WebAssembly decoder,
// in the same page and run, alternating, best of `runs`. Both times include the instance, the
// decode and copying positions and indices out of the WASM memory.
// ?spm=URL&drc=URL&runs=N; the result goes to window.benchResult.
import draco3d from 'draco3d';
import wasmUrl from 'draco3d/draco_decoder.wasm?url';
import { decode } from '../src/index.js';

const params = new URLSearchParams(location.search);
const runs = Number(params.get('runs') ?? 3);
const get = async (url) => new Uint8Array(await (await fetch(url)).arrayBuffer());

async function dracoDecode(m, bytes) {
  const decoder = new m.Decoder();
  const mesh = new m.Mesh();
  const status = decoder.DecodeArrayToMesh(bytes, bytes.length, mesh);
  if (!status.ok()) throw new Error(status.error_msg());
  const faces = mesh.num_faces();
  const points = mesh.num_points();
  const ip = m._malloc(faces * 12);
  decoder.GetTrianglesUInt32Array(mesh, faces * 12, ip);
  const indices = new Uint32Array(m.HEAPU32.buffer, ip, 3 * faces).slice();
  m._free(ip);
  const pp = m._malloc(points * 12);
  decoder.GetAttributeDataArrayForAllPoints(mesh, decoder.GetAttribute(mesh, decoder.GetAttributeId(mesh, m.POSITION)),
    m.DT_FLOAT32, points * 12, pp);
  const positions = new Float32Array(m.HEAPF32.buffer, pp, 3 * points).slice();
  m._free(pp);
  m.destroy(mesh);
  m.destroy(decoder);
  return { vertices: positions.length / 3, faces: indices.length / 3 };
}

try {
  const [spm, drc, wasmBinary] = await Promise.all([get(params.get('spm')), get(params.get('drc')),
    fetch(wasmUrl).then((r) => r.arrayBuffer())]);
  const draco = await draco3d.createDecoderModule({ wasmBinary });
  const result = { salientMs: Infinity, dracoMs: Infinity, runs, spmBytes: spm.length, drcBytes: drc.length };
  for (let r = 0; r < runs; ++r) {
    let t = performance.now();
    const s = await decode(spm);
    result.salientMs = Math.min(result.salientMs, performance.now() - t);
    result.salientVertices = s.positions.length / 3;
    t = performance.now();
    const d = await dracoDecode(draco, drc);
    result.dracoMs = Math.min(result.dracoMs, performance.now() - t);
    result.dracoVertices = d.vertices;
  }
  document.getElementById('out').textContent = JSON.stringify(result, null, 2);
  window.benchResult = result;
} catch (e) {
  document.getElementById('out').textContent = `error: ${e.message}`;
  window.benchResult = { error: e.message };
}
