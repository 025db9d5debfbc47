#!/usr/bin/env node
// node web/bin/decode.mjs IN.spm -o OUT.ply [--bytes N]: the WebAssembly decoder's twin of
// `salient decode IN.spm -o OUT.ply [--bytes N]`, writing the same bytes, so that any stream and
// prefix can be compared with the native decoder by cmp. Exit codes as the native CLI's
// (src/core/status.cpp: the StatusCode + 1; 1 for usage errors).
import { readFileSync, renameSync, rmSync, writeFileSync } from 'node:fs';
import { parseArgs } from 'node:util';
import { decode, readHeader, SalientError, toPLY } from '../src/index.js';

function usage(message) {
  console.error(`decode.mjs: ${message}\nusage: node decode.mjs IN.spm -o OUT.ply [--bytes N] [--quiet]`);
  process.exit(1);
}

let args;
try {
  args = parseArgs({
    allowPositionals: true,
    options: { output: { type: 'string', short: 'o' }, bytes: { type: 'string' }, quiet: { type: 'boolean', short: 'q' } },
  });
} catch (e) {
  usage(e.message);
}
const { values, positionals } = args;
if (positionals.length !== 1) usage('one input stream expected');
if (!values.output) usage('--output is required');
let maxBytes = Infinity;
if (values.bytes !== undefined) {
  if (!/^\d+$/.test(values.bytes)) usage(`--bytes: not a non-negative integer: ${values.bytes}`);
  maxBytes = Number(values.bytes);
}

try {
  let input;
  try {
    input = readFileSync(positionals[0]);
  } catch (e) {
    throw new SalientError(6, `cannot read ${positionals[0]}: ${e.code ?? e.message}`, -1);
  }
  const bytes = new Uint8Array(input.buffer, input.byteOffset, input.length);
  // The header of the whole stream first, as the native CLI reads it.
  const { headerBytes } = await readHeader(bytes);
  if (maxBytes < headerBytes) {
    throw new SalientError(1, `a prefix of ${maxBytes} bytes does not hold the ${headerBytes}-byte header; ask for more`, -1);
  }
  const mesh = await decode(bytes, { maxBytes });
  // Written beside the output and renamed: never a half-written file under its name.
  const temporary = `${values.output}.partial-${process.pid}`;
  try {
    writeFileSync(temporary, toPLY(mesh));
    renameSync(temporary, values.output);
  } catch (e) {
    rmSync(temporary, { force: true });
    throw new SalientError(6, `cannot write ${values.output}: ${e.code ?? e.message}`, -1);
  }
  if (!values.quiet) {
    const bpv = (8 * mesh.bytesConsumed) / mesh.header.vertexCount;
    console.log(`decoded ${mesh.positions.length / 3} of ${mesh.header.vertexCount} vertices, ` +
      `${mesh.indices.length / 3} faces from ${mesh.bytesConsumed} of ${bytes.length} bytes ` +
      `(${bpv.toFixed(3)} bpv), ${mesh.events} events, ${mesh.complete ? 'complete' : 'partial'} -> ${values.output}`);
  }
} catch (e) {
  if (!(e instanceof SalientError)) throw e;
  console.error(`error: ${e.message}`);
  process.exit(e.code + 1);
}
