// Decode speed in the browser (web/bench/bench.mjs opens this page): the whole .spm stream with
// salient-decoder against the Draco file of the same mesh with draco3d's WebAssembly decoder,
// in the same page and run, alternating, best of `runs`. Both times include the decode and
// copying positions and indices out of the WASM memory; salient's also a fresh instance of its
// module (decode() makes one per call: under 1% of the 1M-vertex decode), draco3d's made once.
// ?spm=URL&drc=URL&runs=N; the result goes to window.benchResult.
import draco3d from 'draco3d';
import wasmUrl from 'draco3d/draco_decoder.wasm?url';
import { decode } from '../src/index.js';
import { dracoDecode } from './draco_decode.js';

const params = new URLSearchParams(location.search);
const runs = Number(params.get('runs') ?? 3);
const get = async (url) => new Uint8Array(await (await fetch(url)).arrayBuffer());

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
    const d = dracoDecode(draco, drc, { colors: false });
    result.dracoMs = Math.min(result.dracoMs, performance.now() - t);
    result.dracoVertices = d.positions.length / 3;
  }
  document.getElementById('out').textContent = JSON.stringify(result, null, 2);
  window.benchResult = result;
} catch (e) {
  document.getElementById('out').textContent = `error: ${e.message}`;
  window.benchResult = { error: e.message };
}
