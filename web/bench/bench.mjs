// Decode speed and size of the WebAssembly decoder (issue 11's targets), measured in one run:
//   - the package's size, gzipped: the .wasm and the JavaScript files, each gzipped as it is
//     served (the .wasm alone, the JS files together);
//   - the full decode of the generated 1M-vertex sphere in headless chromium, salient-decoder
//     against draco3d's WebAssembly decoder on the Draco file of the same mesh (same page, same
//     run, alternating, best of RUNS; viewer/bench.html);
//   - the same two in Node 20 (wall clock and CPU time);
//   - the native CLIs' whole-process decode (salient decode, draco_decoder: read, decode, write
//     the PLY), best of RUNS, wall clock and CPU time;
//   - the viewer streaming the sphere and a 150k painted sample at 10 Mbit/s (once each).
// Prints a table and the ratios. `npm run bench` (after npm run build and a native build).
// Environment: VERTICES (1000000), RUNS (3), QP (14), DRACO_CL (7), SALIENT (the CLI).
import { execFileSync, spawnSync } from 'node:child_process';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { gzipSync } from 'node:zlib';
import draco3d from 'draco3d';
import { decode } from '../src/index.js';
import { buildViewer, launch, SAMPLES, serve, throttle } from '../browser/harness.mjs';
import { dracoDecode } from '../viewer/draco_decode.js';
import { SALIENT, WEB } from '../test/fixtures.mjs';

const VERTICES = process.env.VERTICES ?? '1000000';
const RUNS = Number(process.env.RUNS ?? 3);
const QP = process.env.QP ?? '14';
const DRACO_CL = process.env.DRACO_CL ?? '7';

// Best of RUNS, wall clock and CPU time (user + system) in ms: on a shared machine the CPU
// time is the steadier figure.
const best = async (f) => {
  const t = { wall: Infinity, cpu: Infinity };
  for (let r = 0; r < RUNS; ++r) {
    const start = performance.now();
    const cpu = process.cpuUsage();
    await f();
    const used = process.cpuUsage(cpu);
    t.wall = Math.min(t.wall, performance.now() - start);
    t.cpu = Math.min(t.cpu, (used.user + used.system) / 1000);
  }
  return t;
};
const run = (cmd, ...args) => execFileSync(cmd, args, { stdio: ['ignore', 'pipe', 'pipe'] });
// A native process, best of RUNS: wall clock, and its CPU time as /usr/bin/time reports it.
const bestProcess = (cmd, ...args) => {
  const t = { wall: Infinity, cpu: Infinity };
  for (let r = 0; r < RUNS; ++r) {
    const start = performance.now();
    const p = spawnSync('/usr/bin/time', ['-f', 'cpu %U %S', cmd, ...args], { stdio: ['ignore', 'ignore', 'pipe'] });
    t.wall = Math.min(t.wall, performance.now() - start);
    if (p.status !== 0) throw new Error(`${cmd} failed: ${p.stderr}`);
    const [, user, system] = /cpu ([\d.]+) ([\d.]+)\s*$/.exec(p.stderr.toString()) ?? [];
    t.cpu = Math.min(t.cpu, 1000 * (Number(user) + Number(system)));
  }
  return t;
};

await buildViewer();
const ply = join(SAMPLES, 'sphere.ply');
const spm = join(SAMPLES, 'sphere.spm');
const drc = join(SAMPLES, 'sphere.drc');
console.log(`bench: sphere of ${VERTICES} vertices, salient --qp ${QP}, draco -qp ${QP} -cl ${DRACO_CL}, best of ${RUNS}`);
run(SALIENT, 'sample', '--kind', 'sphere', '--vertices', VERTICES, '-o', ply, '--quiet');
run(SALIENT, 'encode', ply, '-o', spm, '--qp', QP, '--quiet');
run('draco_encoder', '-i', ply, '-o', drc, '-qp', QP, '-cl', DRACO_CL);

const gzip = (files) => gzipSync(Buffer.concat(files.map((f) => readFileSync(join(WEB, f)))), { level: 9 }).length;
const gzippedWasm = gzip(['dist/salient_wasm.wasm']);
const gzippedJs = gzip(['dist/salient_wasm.js', 'src/decoder.js', 'src/ply.js', 'src/index.js']);

// Native, whole process.
const nativeSalient = bestProcess(SALIENT, 'decode', spm, '-o', join(SAMPLES, 'native.ply'), '--quiet');
const nativeDraco = bestProcess('draco_decoder', '-i', drc, '-o', join(SAMPLES, 'draco.ply'));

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
if (web.error) throw new Error(`bench page: ${web.error}`);

// Issue 11's streaming targets: the viewer on a network throttled to 10 Mbit/s (DevTools
// protocol), the sphere and a painted sample. The page's own scripts come from the HTTP cache
// (one unthrottled load first), so the throttled load measures the stream. From the viewer's
// window.salientEvents: the first displayed level after the first chunk arrived, and the
// longest wait between two displayed levels.
const painted = join(SAMPLES, 'painted.spm');
run(SALIENT, 'sample', '--kind', 'painted', '--vertices', '150000', '-o', join(SAMPLES, 'painted.ply'), '--quiet');
run(SALIENT, 'encode', join(SAMPLES, 'painted.ply'), '-o', painted, '--split', 'data', '--quiet');
const streamed = async (name) => {
  const warm = await browser.context.newPage();
  await warm.goto(`${server.url}?src=samples/${name}`);
  await warm.waitForFunction(() => window.salientDone === true, null, { timeout: 600000 });
  await warm.close();
  const page = await browser.context.newPage();
  await throttle(page, 10e6 / 8);
  await page.goto(`${server.url}?src=${encodeURIComponent(`samples/${name}?run=throttled`)}`);
  await page.waitForFunction(() => window.salientDone === true, null, { timeout: 600000 });
  const list = await page.evaluate(() => window.salientEvents.filter((e) => e.pane === 0));
  await page.close();
  const gaps = list.slice(1).map((e, i) => e.ms - list[i].ms);
  return { updates: list.length, first: list[0].ms - list[0].firstChunkMs, firstBytes: list[0].bytes,
    gap: Math.max(0, ...gaps), done: list.at(-1).ms };
};
const streams = { sphere: await streamed('sphere.spm'), painted: await streamed('painted.spm') };
await browser.close();
await server.close();

const f = (ms) => `${(ms / 1000).toFixed(3)} s`;
const r = (a, b) => (a / b).toFixed(2);
console.log(`
| measure                                        | salient   | draco     | ratio |
|------------------------------------------------|-----------|-----------|-------|
| chromium, WASM, same page, wall (decode + copy)| ${f(web.salientMs)} | ${f(web.dracoMs)} | ${r(web.salientMs, web.dracoMs)} |
| node 20, WASM, wall                            | ${f(nodeSalient.wall)} | ${f(nodeDraco.wall)} | ${r(nodeSalient.wall, nodeDraco.wall)} |
| node 20, WASM, CPU                             | ${f(nodeSalient.cpu)} | ${f(nodeDraco.cpu)} | ${r(nodeSalient.cpu, nodeDraco.cpu)} |
| native CLI, whole process, wall                | ${f(nativeSalient.wall)} | ${f(nativeDraco.wall)} | ${r(nativeSalient.wall, nativeDraco.wall)} |
| native CLI, whole process, CPU                 | ${f(nativeSalient.cpu)} | ${f(nativeDraco.cpu)} | ${r(nativeSalient.cpu, nativeDraco.cpu)} |

chromium WASM salient / native salient (wall): ${r(web.salientMs, nativeSalient.wall)} (target <= 1.5)
node WASM salient / native salient (CPU):      ${r(nodeSalient.cpu, nativeSalient.cpu)}
chromium WASM salient / draco3d (same page):   ${r(web.salientMs, web.dracoMs)} (target <= 1.5, floor 3)
node draco3d / native draco CLI (CPU):         ${r(nodeDraco.cpu, nativeDraco.cpu)} (the CLI is no yardstick for draco3d)
package: ${gzippedWasm + gzippedJs} bytes gzipped: gzip -9 of the .wasm ${gzippedWasm} + of the JS files together ${gzippedJs} (target <= 81920)
streams: salient ${web.spmBytes} bytes, draco ${web.drcBytes} bytes; vertices decoded: salient ${web.salientVertices}, draco ${web.dracoVertices}

streamed at 10 Mbit/s in the viewer (chromium):
${Object.entries(streams).map(([k, v]) => `  ${k}: first level ${Math.round(v.first)} ms after the first chunk (${v.firstBytes} bytes; target <= 100), ` +
  `${v.updates} updates, longest wait ${Math.round(v.gap)} ms (target <= 500), done at ${Math.round(v.done)} ms`).join('\n')}
load average while measuring: ${(await import('node:os')).loadavg().map((x) => x.toFixed(1)).join(' ')} on ${(await import('node:os')).cpus().length} cores`);
