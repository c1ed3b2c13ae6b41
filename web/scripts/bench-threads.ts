// The engine's step on 1 and 2 threads: the threaded WebAssembly module
// (public/rill-mt.wasm) in headless Chromium and in Node, beside the
// single-thread module and the same C-ABI calls compiled natively
// (crates/rill-wasm/examples/step_time.rs, built with the `threads` feature:
// rayon, RAYON_NUM_THREADS threads). Writes bench/wasm-threads.csv.
//   npm run bench:threads        (BENCH_PARTICLES=10000,50000 BENCH_ROUNDS=2;
//                                 BENCH_SOLVER=dfsph for the app's DFSPH)
//
// The scene is the app's own (the rectangular tank, PBF with the coarse
// projection, or BENCH_SOLVER) filled to 90 % at rest with no pour, at about each particle
// count. Every variant steps the same world from its start: WARM frames,
// then FRAMES timed ones, median ms per 1/60 s frame. The variants run in
// turn, round after round, so that the machine's load shifts hit all alike.
// In Chromium the engine runs in the app's own simulation worker (driven by
// its protocol, without the page: no drawing competes), each frame a `step`
// message, its time the worker's own `stepMs`.

import { execFileSync } from 'node:child_process';
import { mkdtempSync, readdirSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { Engine } from 'rill-sph';
import { defaults } from '../src/params';
import type { SolverKind } from '../src/params';
import { sceneJson } from '../src/scene';
import type { NozzleMount } from '../src/protocol';
import { launch } from './lib/chromium';
import { nodeSpawn } from './lib/node-pool';
import { serveDist, WEB_ROOT } from './lib/server';

const REPO = join(WEB_ROOT, '..');
const solverArg = process.env.BENCH_SOLVER ?? 'pbf';
if (solverArg !== 'pbf' && solverArg !== 'dfsph' && solverArg !== 'wcsph') {
  throw new Error(`BENCH_SOLVER: ${solverArg} is not pbf, dfsph or wcsph`);
}
const SOLVER: SolverKind = solverArg;
const OUT = join(REPO, 'bench', SOLVER === 'pbf' ? 'wasm-threads.csv' : `wasm-threads-${SOLVER}.csv`);
const COUNTS = (process.env.BENCH_PARTICLES ?? '10000,50000').split(',').map(Number);
const ROUNDS = Number(process.env.BENCH_ROUNDS ?? '2');
const WARM = 3;
const FRAMES = 15;

function median(xs: number[]): number {
  const s = [...xs].sort((a, b) => a - b);
  return s[Math.floor(s.length / 2)] ?? Number.NaN;
}

/** The app's tank 90 % full of about `n` particles, at rest, no pour; and
 * the nozzle mount the worker's init needs (the scene's idle emitter). */
function scene(n: number): { json: string; nozzle: NozzleMount } {
  const p = { ...defaults(), solver: SOLVER, maxParticles: Math.round(n / 0.9), fill: 90, pour: false };
  const s = sceneJson(p) as unknown as { emitters: { position: [number, number]; width: number; speed: number }[] };
  const e = s.emitters[0];
  if (e === undefined) throw new Error('the app scene has no emitter');
  const top = 0.5 * p.height;
  // The container's centre is at height p.height / 2 (scene.ts).
  const nozzle = { x: e.position[0], top, depth: top - (e.position[1] - top), width: e.width, speed: e.speed, rate: 0 };
  return { json: JSON.stringify(s), nozzle };
}

interface Timing {
  ms: number;
  count: number;
}

function timeWorld(e: Engine, json: string): Timing {
  const w = e.createWorld(json);
  const times: number[] = [];
  for (let k = 0; k < WARM + FRAMES; k++) {
    const t0 = performance.now();
    w.step(1 / 60);
    if (k >= WARM) times.push(performance.now() - t0);
  }
  const count = w.count;
  w.free();
  return { ms: median(times), count };
}

execFileSync('cargo', ['build', '--release', '-q', '-p', 'rill-wasm', '--features', 'threads', '--example', 'step_time'], {
  cwd: REPO,
  stdio: 'inherit',
});
const nativeBin = join(REPO, 'target', 'release', 'examples', 'step_time');
const tmp = mkdtempSync(join(tmpdir(), 'rill-bench-threads-'));
function timeNative(json: string, threads: number): Timing {
  const path = join(tmp, 'scene.json');
  writeFileSync(path, json);
  const out = execFileSync(nativeBin, [path, String(WARM + FRAMES)], {
    encoding: 'utf8',
    env: { ...process.env, RAYON_NUM_THREADS: String(threads) },
  });
  const [, secs, count] = out.trim().split(',');
  return { ms: 1000 * Number(secs), count: Number(count) };
}

const publicDir = join(WEB_ROOT, 'public');
const single = await Engine.instantiate(await Engine.compile(readFileSync(join(publicDir, 'rill.wasm'))));
const threadedModule = await Engine.compile(readFileSync(join(publicDir, 'rill-mt.wasm')));
const pools = new Map<number, Engine>();
for (const n of [1, 2]) pools.set(n, await Engine.threaded(threadedModule, n, nodeSpawn));

// Chromium: a blank page of the served site's origin, cross-origin
// isolated, that runs the built simulation worker.
const served = await serveDist();
const browser = await launch();
const page = await browser.context.newPage();
const blank = `${served.url}bench-threads.html`;
await page.route(blank, (route) =>
  route.fulfill({
    contentType: 'text/html',
    headers: { 'Cross-Origin-Opener-Policy': 'same-origin', 'Cross-Origin-Embedder-Policy': 'require-corp' },
    body: '<!doctype html><title>rill threads benchmark</title>',
  }),
);
await page.goto(blank);
const workerFile = readdirSync(join(WEB_ROOT, 'dist', 'assets')).find((f) => /^sim\.worker-.*\.js$/.test(f));
if (workerFile === undefined) throw new Error('dist has no sim.worker: run npm run build');

async function timeChromium(json: string, nozzle: NozzleMount, threads: number): Promise<Timing & { got: number }> {
  const arg = { url: `${served.url}assets/${workerFile ?? ''}`, base: served.url, json, nozzle, threads, warm: WARM, frames: FRAMES };
  return page.evaluate(
    (a) =>
      new Promise<{ ms: number; count: number; got: number }>((resolve, reject) => {
        const w = new Worker(a.url, { type: 'module' });
        const times: number[] = [];
        let count = 0;
        let got = 0;
        let k = 0;
        w.onmessage = (e: MessageEvent<{ type: string; threads?: number; stepMs?: number; count?: number; message?: string }>) => {
          const m = e.data;
          if (m.type === 'error') {
            w.terminate();
            reject(new Error(m.message));
          } else if (m.type === 'ready') {
            // The init's own stats, right after, asks for the first step.
            got = m.threads ?? 0;
          } else if (m.type === 'frame' && k > 0) {
            count = m.count ?? 0;
          } else if (m.type === 'stats' && got > 0) {
            // Stats k (k ≥ 1) follows step k: one step in flight at a time.
            if (k > a.warm) times.push(m.stepMs ?? Number.NaN);
            if (k++ < a.warm + a.frames) w.postMessage({ type: 'step' });
            else {
              w.terminate();
              times.sort((x, y) => x - y);
              resolve({ ms: times[Math.floor(times.length / 2)] ?? Number.NaN, count, got });
            }
          }
        };
        w.postMessage({
          type: 'init',
          requestId: 1,
          scene: a.json,
          nozzle: a.nozzle,
          wasmUrl: `${a.base}rill.wasm`,
          wasmThreadsUrl: `${a.base}rill-mt.wasm`,
          threads: a.threads,
          failureChannel: 'rill-bench-pool',
        });
      }),
    arg,
  );
}

const rows = ['particles,variant,threads,round,ms_per_frame,over_native_1_thread'];
try {
  for (const n of COUNTS) {
    const { json, nozzle } = scene(n);
    for (let r = 1; r <= ROUNDS; r++) {
      const got: [string, number, Timing][] = [];
      got.push(['native', 1, timeNative(json, 1)]);
      got.push(['native', 2, timeNative(json, 2)]);
      got.push(['node rill.wasm', 1, timeWorld(single, json)]);
      for (const [t, e] of pools) got.push(['node rill-mt.wasm', t, timeWorld(e, json)]);
      // The app's worker takes the single-thread module for 1 thread.
      got.push(['chromium rill.wasm', 1, await timeChromium(json, nozzle, 1)]);
      const c = await timeChromium(json, nozzle, 2);
      if (c.got !== 2) throw new Error(`chromium ran on ${String(c.got)} threads, not 2`);
      got.push(['chromium rill-mt.wasm', 2, c]);
      const base = got[0]?.[2].ms ?? Number.NaN;
      for (const [variant, t, g] of got) {
        const row = [g.count, `"${variant}"`, t, r, g.ms.toFixed(2), (g.ms / base).toFixed(2)].join(',');
        console.log(row);
        rows.push(row);
      }
    }
  }
} finally {
  for (const e of pools.values()) e.dispose();
  await browser.close();
  await served.close();
  rmSync(tmp, { recursive: true, force: true });
}
writeFileSync(OUT, `${rows.join('\n')}\n`);
console.log(`wrote ${OUT}`);
