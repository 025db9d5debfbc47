// Decode speed and size of the WebAssembly decoder (issue 11's targets), measured in one run:
//   - the package's size, gzipped (WASM + JS);
//   - the full decode of the generated 1M-vertex sphere in headless chromium, salient-decoder
//     against draco3d's WebAssembly decoder on the Draco file of the same mesh (same page, same
//     run, alternating, best of RUNS; viewer/bench.html);
//   - the same two in Node 20;
//   - the native CLIs' whole-process decode (salient decode, draco_decoder: read, decode, write
//     the PLY), best of RUNS.
// Prints a table and the ratios. `npm run bench` (after npm run build and a native build).
// Environment: VERTICES (1000000), RUNS (3), QP (14), DRACO_CL (7), SALIENT (the CLI).
import { execFileSync } from 'node:child_process';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { gzipSync } from 'node:zlib';
import draco3d from 'draco3d';
import { decode } from '../src/index.js';
import { buildViewer, launch, SAMPLES, serve } from '../browser/harness.mjs';
import { dracoDecode } from '../viewer/draco_decode.js';
import { SALIENT, WEB } from '../test/fixtures.mjs';

const VERTICES = process.env.VERTICES ?? '1000000';
const RUNS = Number(process.env.RUNS ?? 3);
const QP = process.env.QP ?? '14';
const DRACO_CL = process.env.DRACO_CL ?? '7';

const best = async (f) => {
  let t = Infinity;
  for (let r = 0; r < RUNS; ++r) {
    const start = performance.now();
    await f();
    t = Math.min(t, performance.now() - start);
  }
  return t;
};
const run = (cmd, ...args) => execFileSync(cmd, args, { stdio: ['ignore', 'pipe', 'pipe'] });

await buildViewer();
const ply = join(SAMPLES, 'sphere.ply');
const spm = join(SAMPLES, 'sphere.spm');
const drc = join(SAMPLES, 'sphere.drc');
console.log(`bench: sphere of ${VERTICES} vertices, salient --qp ${QP}, draco -qp ${QP} -cl ${DRACO_CL}, best of ${RUNS}`);
run(SALIENT, 'sample', '--kind', 'sphere', '--vertices', VERTICES, '-o', ply, '--quiet');
run(SALIENT, 'encode', ply, '-o', spm, '--qp', QP, '--quiet');
run('draco_encoder', '-i', ply, '-o', drc, '-qp', QP, '-cl', DRACO_CL);

const packageBytes = ['dist/salient_wasm.js', 'src/decoder.js', 'src/ply.js', 'src/index.js']
  .map((f) => readFileSync(join(WEB, f)));
const gzipped = gzipSync(Buffer.concat(packageBytes), { level: 9 }).length;

// Native, whole process.
const nativeSalient = await best(() => run(SALIENT, 'decode', spm, '-o', join(SAMPLES, 'native.ply'), '--quiet'));
const nativeDraco = await best(() => run('draco_decoder', '-i', drc, '-o', join(SAMPLES, 'draco.ply')));

// Node 20.
const spmBytes = new Uint8Array(readFileSync(spm));
const drcBytes = new Uint8Array(readFileSync(drc));
const dracoModule = await draco3d.createDecoderModule({});
const nodeSalient = await best(() => decode(spmBytes));
const nodeDraco = await best(() => dracoDecode(dracoModule, drcBytes, { colors: false }));

// Chromium, one page decoding both.
const server = await serve();
const browser = await launch();
const page = await browser.context.newPage();
await page.goto(`${server.url}bench.html?spm=samples/sphere.spm&drc=samples/sphere.drc&runs=${RUNS}`);
await page.waitForFunction(() => window.benchResult, null, { timeout: 600000 });
const web = await page.evaluate(() => window.benchResult);
await browser.close();
await server.close();
if (web.error) throw new Error(`bench page: ${web.error}`);

const f = (ms) => `${(ms / 1000).toFixed(3)} s`;
const r = (a, b) => (a / b).toFixed(2);
console.log(`
| measure                                   | salient   | draco     | ratio |
|-------------------------------------------|-----------|-----------|-------|
| chromium, WASM, same page (decode + copy) | ${f(web.salientMs)} | ${f(web.dracoMs)} | ${r(web.salientMs, web.dracoMs)} |
| node 20, WASM                             | ${f(nodeSalient)} | ${f(nodeDraco)} | ${r(nodeSalient, nodeDraco)} |
| native CLI, whole process                 | ${f(nativeSalient)} | ${f(nativeDraco)} | ${r(nativeSalient, nativeDraco)} |

chromium WASM salient / native salient: ${r(web.salientMs, nativeSalient)} (target <= 1.5)
chromium WASM salient / draco3d:        ${r(web.salientMs, web.dracoMs)} (target <= 1.5, floor 3)
package: ${gzipped} bytes gzipped, WASM + JS (target <= 81920)
streams: salient ${web.spmBytes} bytes, draco ${web.drcBytes} bytes; vertices decoded: salient ${web.salientVertices}, draco ${web.dracoVertices}`);
