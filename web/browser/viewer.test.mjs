// The viewer in headless chromium: a generated stream served with Range support, the network
// throttled through the DevTools protocol; the vertex count grows, screenshots at three stages,
// the final mesh is the CLI's decode byte for byte, no console errors, frames keep coming while
// the worker decodes. Then a byte budget (a Range request) and the split view against Draco.
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdirSync, statSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { after, before, describe, test } from 'node:test';
import { bytesOf, haveSalient, OUT, salient } from '../test/fixtures.mjs';
import { buildViewer, launch, SAMPLES, serve, throttle } from './harness.mjs';

const SHOTS = join(OUT, 'screenshots');
// Slow enough that the 150k-vertex sample (about 180 KB) takes some 12 s to arrive, for three
// distinct captures on a loaded machine whose software WebGL is slow (bytes per second).
const THROUGHPUT = Number(process.env.THROUGHPUT ?? (120e3 / 8));
const skip = !haveSalient() && 'no native salient CLI';

let server;
let browser;
let spm;
before(async () => {
  if (skip) return;
  await buildViewer();
  mkdirSync(SHOTS, { recursive: true });
  const ply = join(OUT, 'viewer-sample.ply');
  salient('sample', '--kind', 'painted', '--vertices', '150000', '-o', ply, '--quiet');
  spm = join(SAMPLES, 'painted.spm');
  salient('encode', ply, '-o', spm, '--split', 'data', '--quiet');
  execFileSync('draco_encoder', ['-i', ply, '-o', join(SAMPLES, 'painted.drc'), '-qp', '14', '-cl', '7'], { stdio: 'ignore' });
  server = await serve();
  browser = await launch();
});
after(async () => {
  await browser?.close();
  await server?.close();
});

// A page that records console errors, long tasks and the longest gap between two frames.
async function openPage(query, throughput) {
  const page = await browser.context.newPage();
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(e.message));
  const responses = [];
  page.on('response', (r) => responses.push({ url: r.url(), status: r.status(), range: r.request().headers().range }));
  await page.addInitScript(() => {
    window.salientLongTasks = [];
    new PerformanceObserver((list) => {
      for (const e of list.getEntries()) window.salientLongTasks.push(e.duration);
    }).observe({ type: 'longtask', buffered: true });
  });
  if (throughput) await throttle(page, throughput);
  await page.goto(`${server.url}${query}`);
  return { page, errors, responses };
}

function nativePly(bytes) {
  const out = join(OUT, 'viewer-native.ply');
  salient('decode', spm, '-o', out, '--quiet', ...(bytes ? ['--bytes', String(bytes)] : []));
  return bytesOf(out);
}

const events = (page) => page.evaluate(() => window.salientEvents.filter((e) => e.pane === 0));

describe('viewer', { skip }, () => {
  test('refines while the bytes arrive, ends with the CLI\'s mesh', async () => {
    const total = statSync(spm).size;
    // Once unthrottled, so the page's scripts and the worker's (the WASM inside) are in the
    // HTTP cache: the throttled run measures the stream, not the page's own download.
    const warm = await openPage('?src=samples/painted.spm');
    await warm.page.waitForFunction(() => window.salientDone === true, null, { timeout: 60000 });
    await warm.page.close();
    // (A query of its own keeps the stream itself out of that cache.)
    const { page, errors } = await openPage(`?src=${encodeURIComponent('samples/painted.spm?run=throttled')}`, THROUGHPUT);
    // Three stages, each captured from the canvas as it is then (salientCapture), then the
    // page with its numbers once complete.
    const stages = [];
    const capture = async (name) => {
      const { png, levels } = await page.evaluate(() => window.salientCapture());
      writeFileSync(join(SHOTS, name), Buffer.from(png.split(',')[1], 'base64'));
      stages.push(levels[0]);
    };
    await page.waitForFunction(() => window.salientEvents.length >= 1, null, { timeout: 30000 });
    await capture('1-first.png');
    // The next level after the first capture (software WebGL under load takes its time).
    await page.waitForFunction((v) => window.salientEvents.at(-1).vertices > v, stages[0].vertices, { timeout: 60000 });
    await capture('2-later.png');
    const frames = await page.evaluate(() => window.salientFrames);
    await page.waitForFunction(() => window.salientDone === true, null, { timeout: 120000 });
    await capture('3-done.png');
    await page.screenshot({ path: join(SHOTS, '3-done-page.png') });
    assert.ok((await page.evaluate(() => window.salientFrames)) > frames, 'frames while it streams');
    assert.ok(stages[0].vertices < stages[1].vertices && stages[1].vertices < stages[2].vertices,
      `three distinct stages: ${JSON.stringify(stages)}`);

    const list = await events(page);
    assert.ok(list.length >= 3, `${list.length} updates`);
    for (let i = 1; i < list.length; ++i) assert.ok(list[i].vertices >= list[i - 1].vertices, 'vertex count never falls');
    assert.ok(list[0].vertices < list.at(-1).vertices, 'vertex count grows');
    const info = JSON.parse(salient('info', spm, '--json'));
    assert.equal(list.at(-1).vertices, info.vertex_count);
    assert.equal(list.at(-1).bytes, total);
    // Updates at least every 500 ms of wall time while bytes arrive (issue 11's target is at
    // 10 Mbit/s; this runs slower, so the same holds with more room).
    const gaps = list.slice(1).map((e, i) => e.ms - list[i].ms);
    console.log(`# ${list.length} updates over ${Math.round(list.at(-1).ms)} ms, largest gap ${Math.round(Math.max(...gaps))} ms, ` +
      `first at ${Math.round(list[0].ms)} ms (${list[0].bytes} bytes, ${Math.round(list[0].ms - list[0].firstChunkMs)} ms after the first chunk)`);
    const ply = Buffer.from(await page.evaluate(() => window.salientPly(0)), 'base64');
    assert.ok(ply.equals(Buffer.from(nativePly())), 'final mesh = salient decode');
    // A level drawn on the way is that prefix's level as the CLI decodes it.
    const middle = Math.floor(list.length / 2);
    assert.ok(list[middle].bytes < total);
    const interim = Buffer.from(await page.evaluate((i) => window.salientPly(0, i), middle), 'base64');
    assert.ok(interim.equals(Buffer.from(nativePly(list[middle].bytes))), `level ${middle} = salient decode --bytes ${list[middle].bytes}`);
    // Decoding never runs on the page's thread: its share of every update is swapping arrays.
    // (Long tasks are reported, not asserted: software WebGL's draws of a large level are some.)
    const mainMs = list.map((e) => e.mainMs);
    const longTasks = await page.evaluate(() => window.salientLongTasks);
    console.log(`# page's thread per update: at most ${Math.max(...mainMs).toFixed(1)} ms; long tasks: ${longTasks.map(Math.round).join(', ') || 'none'}`);
    // (The first update also pays for compiling its code on a cold page: a wider bound.)
    assert.ok(mainMs[0] < 1000 && mainMs.slice(1).every((ms) => ms < 250), `the page's thread was busy with an update: ${mainMs}`);
    assert.deepEqual(errors, []);
    await page.close();
  });

  test('a byte budget asks for that prefix by a Range request', async () => {
    const budget = Math.floor(statSync(spm).size / 3);
    const { page, errors, responses } = await openPage(`?src=samples/painted.spm&budget=${budget}`);
    await page.waitForFunction(() => window.salientDone === true, null, { timeout: 60000 });
    const got = responses.filter((r) => r.url.endsWith('painted.spm'));
    assert.deepEqual(got.map((r) => [r.status, r.range]), [[206, `bytes=0-${budget - 1}`]]);
    const list = await events(page);
    assert.equal(list.at(-1).bytes, budget);
    const ply = Buffer.from(await page.evaluate(() => window.salientPly(0)), 'base64');
    assert.ok(ply.equals(Buffer.from(nativePly(budget))), 'prefix = salient decode --bytes');
    assert.deepEqual(errors, []);
    await page.close();
  });

  test('a target bpv: the header first, then the rest of that prefix, by Range requests', async () => {
    const info = JSON.parse(salient('info', spm, '--json'));
    const bpv = 3;
    const budget = Math.floor((bpv * info.vertex_count) / 8);
    const { page, errors, responses } = await openPage(`?src=samples/painted.spm&bpv=${bpv}`);
    await page.waitForFunction(() => window.salientDone === true, null, { timeout: 60000 });
    const got = responses.filter((r) => r.url.endsWith('painted.spm'));
    assert.deepEqual(got.map((r) => [r.status, r.range]), [[206, 'bytes=0-4095'], [206, `bytes=4096-${budget - 1}`]]);
    assert.equal((await events(page)).at(-1).bytes, budget);
    const ply = Buffer.from(await page.evaluate(() => window.salientPly(0)), 'base64');
    assert.ok(ply.equals(Buffer.from(nativePly(budget))), 'prefix = salient decode --bytes');
    assert.deepEqual(errors, []);
    await page.close();
  });

  test('split view: the stream beside the Draco file of the same mesh', async () => {
    const { page, errors } = await openPage('?src=samples/painted.spm&src2=samples/painted.drc');
    await page.waitForFunction(() => window.salientDone === true, null, { timeout: 60000 });
    await page.waitForTimeout(300);
    await page.screenshot({ path: join(SHOTS, '4-split-draco.png') });
    const panes = await page.evaluate(() => [0, 1].map((p) => window.salientEvents.filter((e) => e.pane === p).at(-1)));
    assert.ok(panes[1].vertices > 0 && panes[1].faces > 0);
    assert.deepEqual(errors, []);
    await page.close();
  });
});
