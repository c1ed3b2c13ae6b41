// Builds the npm package rill-sph (packages/rill): its TypeScript compiled
// to dist/ with declarations, the WebAssembly modules of public/ (npm run
// wasm) and scene.schema.json beside it, then `npm pack`. Prints the
// tarball's path; test/e2e/package.test.ts installs it into an empty
// project.
import { execFileSync } from 'node:child_process';
import { copyFileSync, existsSync, mkdirSync, rmSync } from 'node:fs';
import { join } from 'node:path';
import { WEB_ROOT } from './lib/server';

export const PACKAGE = join(WEB_ROOT, '../packages/rill');

/** Builds and packs the package into `dest`; returns the tarball's path. */
export function pack(dest: string = PACKAGE): string {
  const wasm = join(WEB_ROOT, 'public/rill.wasm');
  if (!existsSync(wasm)) throw new Error(`${wasm} is missing: run npm run wasm first`);
  const dist = join(PACKAGE, 'dist');
  rmSync(dist, { recursive: true, force: true });
  execFileSync(join(WEB_ROOT, 'node_modules/.bin/tsc'), ['-p', join(PACKAGE, 'tsconfig.json')], { stdio: 'inherit' });
  copyFileSync(wasm, join(dist, 'rill.wasm'));
  const threaded = join(WEB_ROOT, 'public/rill-mt.wasm');
  if (existsSync(threaded)) copyFileSync(threaded, join(dist, 'rill-mt.wasm'));
  copyFileSync(join(WEB_ROOT, '../scene.schema.json'), join(dist, 'scene.schema.json'));
  mkdirSync(dest, { recursive: true });
  const out = execFileSync('npm', ['pack', '--json', '--pack-destination', dest], { cwd: PACKAGE, encoding: 'utf8' });
  const [info] = JSON.parse(out) as { filename: string }[];
  if (info === undefined) throw new Error('npm pack reported no tarball');
  return join(dest, info.filename);
}

if (process.argv[1] === import.meta.filename) {
  console.log(pack());
}
