// Streams for the web tests, made by the native CLI of this tree (build/tools/salient/salient,
// or $SALIENT): generated samples always, public meshes from ../shared/data/meshes when there.
import { execFileSync, spawnSync } from 'node:child_process';
import { existsSync, mkdirSync, readFileSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

export const WEB = resolve(dirname(fileURLToPath(import.meta.url)), '..');
export const ROOT = resolve(WEB, '..');
export const SALIENT = process.env.SALIENT ?? join(ROOT, 'build', 'tools', 'salient', 'salient');
export const MESHES = join(ROOT, '..', 'shared', 'data', 'meshes');
export const OUT = join(WEB, 'test-output');

export function salient(...args) {
  return execFileSync(SALIENT, args, { stdio: ['ignore', 'pipe', 'pipe'] }).toString();
}

/** Runs the native CLI; returns its exit status. */
export function salientStatus(...args) {
  return spawnSync(SALIENT, args, { stdio: 'ignore' }).status;
}

export function haveSalient() {
  return existsSync(SALIENT);
}

/** name -> path of a .spm stream, encoded once per test run. */
export function streams() {
  mkdirSync(OUT, { recursive: true });
  const made = {};
  const encode = (name, mesh, ...options) => {
    const spm = join(OUT, `${name}.spm`);
    salient('encode', mesh, '-o', spm, '--quiet', ...options);
    made[name] = spm;
  };
  // Both split policies; the data-driven cut by each kind of drive.
  for (const [kind, vertices, drive] of [['painted', 3000, 'color'], ['scalar', 3000, 'scalar:temperature'],
    ['sphere', 2000, 'curvature']]) {
    const ply = join(OUT, `${kind}.ply`);
    salient('sample', '--kind', kind, '--vertices', String(vertices), '-o', ply, '--quiet');
    encode(`${kind}-middle`, ply);
    encode(`${kind}-data`, ply, '--split', 'data', '--drive', drive);
  }
  // Public meshes of different kinds: colour, normals and colour on a point cloud, scalars.
  for (const file of ['fandisk.off', 'color.ply', 'monkey_points_with_color_and_normal.ply', 'cowHead.vtp']) {
    const mesh = join(MESHES, file);
    if (existsSync(mesh)) encode(file.replace(/\.[^.]+$/, ''), mesh);
  }
  return made;
}

export function bytesOf(path) {
  const b = readFileSync(path);
  return new Uint8Array(b.buffer, b.byteOffset, b.length);
}
