// npm run build: the WebAssembly decoder through the project's own CMake (SALIENT_WASM=ON builds
// only salient::decoder and web/wasm), with Debian's emscripten, into dist/salient_wasm.js (the
// glue, an ES module) and dist/salient_wasm.wasm (found by src/decoder.js).
// Environment: SALIENT_WASM_BUILD (build directory, default ../build-wasm), SALIENT_WASM_SIMD
// (1 to build with -msimd128).
import { execFileSync } from 'node:child_process';
import { copyFileSync, mkdirSync, readFileSync, statSync, writeFileSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

const web = resolve(dirname(fileURLToPath(import.meta.url)), '..');
const root = resolve(web, '..');
const build = resolve(process.env.SALIENT_WASM_BUILD ?? join(root, 'build-wasm'));
// Debian's emscripten runs its JavaScript tools with the system's node modules.
const env = { ...process.env, NODE_PATH: process.env.NODE_PATH ?? '/usr/share/nodejs' };
const run = (cmd, args) => execFileSync(cmd, args, { stdio: 'inherit', env });

run('emcmake', ['cmake', '-S', root, '-B', build, '-G', 'Ninja', '-DCMAKE_BUILD_TYPE=Release',
  '-DSALIENT_WASM=ON', `-DSALIENT_WASM_SIMD=${process.env.SALIENT_WASM_SIMD === '1' ? 'ON' : 'OFF'}`]);
run('cmake', ['--build', build, '--target', 'salient_wasm']);
mkdirSync(join(web, 'dist'), { recursive: true });
const out = join(web, 'dist', 'salient_wasm.js');
const wasm = join(web, 'dist', 'salient_wasm.wasm');
// emscripten 3.1.6 ends a MODULARIZE file with CommonJS and AMD exports; the ES module's own
// export (web/wasm/export_default.js) replaces them, so bundlers see one module format.
const umdTail = /if \(typeof exports === 'object' && typeof module === 'object'\)\n[^]*?exports\["createSalientModule"\] = createSalientModule;\n/;
const linked = join(build, 'web', 'wasm');
const code = readFileSync(join(linked, 'salient_wasm.js'), 'utf8');
if (!umdTail.test(code)) throw new Error('build: the CommonJS export tail of emscripten\'s output was not found');
writeFileSync(out, code.replace(umdTail, ''));
copyFileSync(join(linked, 'salient_wasm.wasm'), wasm);
for (const f of [out, wasm]) console.log(`build: ${f} (${statSync(f).size} bytes)`);
