// Step time of the engine compiled to WebAssembly (in Node: V8, the engine
// Chromium runs the app's worker with) against the same C-ABI calls
// compiled natively (crates/rill-wasm/examples/step_time.rs), one thread
// each, on the same scenes. Writes bench/wasm-vs-native.csv.
//   npm run bench:wasm

import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { Engine } from 'rill-sph';
import { defaults } from '../src/params';
import { sceneJson } from '../src/scene';
import { WEB_ROOT } from './lib/server';

const REPO = join(WEB_ROOT, '..');
const OUT = join(REPO, 'bench', 'wasm-vs-native.csv');

interface Case {
  name: string;
  scene: string;
  frames: number;
}

const fileCase = (file: string, frames: number): Case => ({
  name: file,
  scene: readFileSync(join(REPO, 'scenes', file), 'utf8'),
  frames,
});

const CASES: Case[] = [
  fileCase('pour-rect.json', 60),
  fileCase('pour-cylinder.json', 60),
  fileCase('pour-cone.json', 60),
  fileCase('pour-ramp.json', 60),
  {
    name: 'pour-rect 5k (maxParticles=10000 fill=50)',
    scene: JSON.stringify(sceneJson({ ...defaults(), maxParticles: 10000, fill: 50 })),
    frames: 12,
  },
];

function median(xs: number[]): number {
  const s = [...xs].sort((a, b) => a - b);
  return s[Math.floor(s.length / 2)] ?? Number.NaN;
}

execFileSync('cargo', ['build', '--release', '-q', '-p', 'rill-wasm', '--example', 'step_time'], {
  cwd: REPO,
  stdio: 'inherit',
});
const native = join(REPO, 'target', 'release', 'examples', 'step_time');
const engine = await Engine.instantiate(await Engine.compile(readFileSync(join(WEB_ROOT, 'public', 'rill.wasm'))));
const tmp = mkdtempSync(join(tmpdir(), 'rill-bench-'));
const rows = ['scene,solver,particles_start,particles_end,frames,native_ms_per_frame,wasm_ms_per_frame,wasm_over_native'];
try {
  for (const c of CASES) {
    const solver = (JSON.parse(c.scene) as { solver?: { method?: string } }).solver?.method ?? 'wcsph';
    const w = engine.createWorld(c.scene);
    const start = w.count;
    const times: number[] = [];
    for (let k = 0; k < c.frames; k++) {
      const t0 = performance.now();
      w.step(1 / 60);
      times.push(performance.now() - t0);
    }
    const wasmMs = median(times);
    const end = w.count;
    w.free();
    const path = join(tmp, 'scene.json');
    writeFileSync(path, c.scene);
    const [, secs, nativeEnd] = execFileSync(native, [path, String(c.frames)], { encoding: 'utf8' }).trim().split(',');
    const nativeMs = 1000 * Number(secs);
    if (Number(nativeEnd) !== end) console.warn(`${c.name}: native ended with ${String(nativeEnd)} particles, wasm ${String(end)}`);
    const row = [
      `"${c.name}"`,
      solver,
      start,
      end,
      c.frames,
      nativeMs.toFixed(2),
      wasmMs.toFixed(2),
      (wasmMs / nativeMs).toFixed(2),
    ].join(',');
    console.log(row);
    rows.push(row);
  }
} finally {
  rmSync(tmp, { recursive: true, force: true });
}
writeFileSync(OUT, `${rows.join('\n')}\n`);
console.log(`wrote ${OUT}`);
