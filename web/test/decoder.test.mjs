// The WebAssembly decoder against the native one: every stream and prefix gives byte-identical
// PLY files, chunked feeding gives what one feed gives, hostile bytes give a SalientError with
// the status code the native CLI exits with (never a trap).
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { existsSync, readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { before, describe, test } from 'node:test';
import { decode, Decoder, SalientError, toPLY } from '../src/index.js';
import { bytesOf, haveSalient, OUT, salient, salientStatus, streams, WEB } from './fixtures.mjs';

const skip = !haveSalient() && 'no native salient CLI (build it: cmake --build build --target salient)';
let made = {};
before(() => {
  if (!skip) made = streams();
});

function nativePly(spm, bytes) {
  const out = join(OUT, 'native.ply');
  salient('decode', spm, '-o', out, '--quiet', ...(bytes === undefined ? [] : ['--bytes', String(bytes)]));
  return bytesOf(out);
}

// Prefix lengths: the header alone, a spread of lengths, the whole stream.
function prefixes(length, headerBytes) {
  const cuts = new Set([headerBytes, headerBytes + 1, length - 1, length]);
  for (const f of [0.01, 0.05, 0.1, 0.25, 0.5, 0.75, 0.9]) cuts.add(Math.max(headerBytes, Math.floor(f * length)));
  return [...cuts].sort((a, b) => a - b);
}

describe('salient-decoder', { skip }, () => {
  test('every stream and prefix decodes to the native decoder\'s PLY bytes', async () => {
    assert.ok(Object.keys(made).length >= 6);
    for (const [name, spm] of Object.entries(made)) {
      const bytes = bytesOf(spm);
      const full = await decode(bytes);
      assert.equal(full.complete, true, name);
      assert.equal(full.positions.length / 3, full.header.vertexCount, name);
      for (const cut of prefixes(bytes.length, full.header.headerBytes)) {
        const ours = toPLY(await decode(bytes, { maxBytes: cut }));
        assert.ok(Buffer.from(ours).equals(Buffer.from(nativePly(spm, cut))), `${name} at ${cut} bytes`);
      }
    }
  });

  test('the full decode holds the input\'s vertices and triangles', async () => {
    const spm = made['painted-middle'];
    const mesh = await decode(bytesOf(spm));
    const info = JSON.parse(salient('info', spm, '--json'));
    assert.equal(mesh.positions.length / 3, info.vertex_count);
    assert.ok(mesh.indices.every((i) => i < info.vertex_count));
    assert.deepEqual(mesh.attributes.map((a) => [a.name, a.type]), [['red', 'uchar'], ['green', 'uchar'], ['blue', 'uchar']]);
    assert.ok(mesh.properties.red instanceof Uint8Array);
  });

  test('chunks of any size give what one feed gives', async () => {
    for (const name of ['scalar-data', 'painted-middle']) {
      const bytes = bytesOf(made[name]);
      const whole = toPLY(await decode(bytes));
      const decoder = await Decoder.create();
      let seed = 7;
      let vertices = 0;
      for (let at = 0; at < bytes.length;) {
        seed = (seed * 1103515245 + 12345) % 2 ** 31;
        const n = 1 + (seed % 700);
        decoder.feed(bytes.subarray(at, at + n));
        at += n;
        if (decoder.hasHeader && seed % 5 === 0) {
          const v = decoder.mesh().positions.length / 3;
          assert.ok(v >= vertices, 'levels only refine');
          vertices = v;
        }
      }
      assert.equal(decoder.complete, true);
      assert.ok(Buffer.from(toPLY(decoder.mesh())).equals(Buffer.from(whole)), name);
      decoder.dispose();
    }
  });

  test('hostile streams: a SalientError with the native exit code, never a trap', async () => {
    const bytes = bytesOf(made['painted-data']);
    const { header } = await decode(bytes);
    const cases = [['empty', new Uint8Array(0)], ['inside the header', bytes.slice(0, header.headerBytes - 1)],
      ['bad magic', Uint8Array.from(bytes, (b, i) => (i === 0 ? b ^ 0xff : b))]];
    let seed = 1;
    for (let k = 0; k < 40; ++k) {
      const copy = bytes.slice();
      for (let j = 0; j < 1 + (k % 4); ++j) {
        seed = (seed * 1103515245 + 12345) % 2 ** 31;
        // Half the flips in the header, where counts and parameters are.
        const at = k % 2 ? seed % header.headerBytes : header.headerBytes + (seed % (bytes.length - header.headerBytes));
        copy[at] ^= 1 << (seed % 8);
      }
      cases.push([`flips ${k}`, copy]);
    }
    cases.push(['trailing bytes', Uint8Array.from([...bytes, 1, 2, 3])]);
    let rejected = 0;
    for (const [name, stream] of cases) {
      const spm = join(OUT, 'hostile.spm');
      writeFileSync(spm, stream);
      const nativeExit = salientStatus('decode', spm, '-o', join(OUT, 'hostile.ply'), '--quiet');
      let exit = 0;
      try {
        const mesh = await decode(stream);
        assert.ok(mesh.indices.every((i) => i < mesh.positions.length / 3), name);
      } catch (e) {
        assert.ok(e instanceof SalientError, `${name}: ${e}`);
        assert.ok(e.code >= 1 && e.code <= 6, name);
        exit = e.code + 1;
        ++rejected;
      }
      assert.equal(exit, nativeExit, `${name}: native exit ${nativeExit}, ours ${exit}`);
    }
    assert.ok(rejected >= 3);
  });

  test('a header announcing more than the limits is refused before allocating', async () => {
    const bytes = bytesOf(made['sphere-middle']);
    await assert.rejects(decode(bytes, { maxVertices: 100 }), (e) => e instanceof SalientError && e.codeName === 'limit exceeded');
  });

  test('bin/decode.mjs writes the bytes `salient decode` writes, exit codes alike', () => {
    const spm = made['scalar-middle'];
    const half = String(Math.floor(bytesOf(spm).length / 2));
    for (const extra of [[], ['--bytes', half]]) {
      const ours = join(OUT, 'twin.ply');
      const run = spawnSync(process.execPath, [join(WEB, 'bin', 'decode.mjs'), spm, '-o', ours, '--quiet', ...extra]);
      assert.equal(run.status, 0, run.stderr.toString());
      assert.ok(readFileSync(ours).equals(Buffer.from(nativePly(spm, extra[1] === undefined ? undefined : Number(extra[1])))));
    }
    const missing = join(OUT, 'nothing-here.spm');
    const bad = join(OUT, 'bad.ply');
    for (const args of [[missing], [spm, '--bytes', '3']]) {
      const run = spawnSync(process.execPath, [join(WEB, 'bin', 'decode.mjs'), ...args, '-o', bad]);
      assert.equal(run.status, salientStatus('decode', ...args, '-o', bad), args.join(' '));
      assert.equal(existsSync(bad), false, 'no output on failure');
    }
  });
});
