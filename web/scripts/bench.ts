// Frame rate and sim speed of the app during a pour in headless Chromium,
// at several particle counts. Writes bench/web-pour.csv.
//   npm run bench                         (builds first)
//   BENCH_SOLVERS=dfsph BENCH_PARTICLES=5000,10000 npm run bench
//   BENCH_THREADS=1,2 BENCH_OUT=web-pour-threads.csv npm run bench
//     (the engine's threads: 1 is the single-thread module; default auto)
//
// Each case starts half full (fill=50, maxParticles = 2 × the count; above
// 25,000, 90 % full at the app's 50,000) so the count is reached at once, pours at 500 particles/s, warms up, then
// measures for BENCH_SECONDS of wall time. Headless Chromium here renders
// WebGL in software (SwiftShader), so fps is a CPU figure, not a GPU one.

import { writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { launch, CHROMIUM } from './lib/chromium';
import { serveDist, WEB_ROOT } from './lib/server';
import { CONTAINER_DEPTH } from '../src/physics/theory';
import { PARAMS } from '../src/params';
import { execFileSync } from 'node:child_process';

const OUT = join(WEB_ROOT, '..', 'bench', process.env.BENCH_OUT ?? 'web-pour.csv');
const COUNTS = (process.env.BENCH_PARTICLES ?? '5000,10000,25000').split(',').map(Number);
const SOLVERS = (process.env.BENCH_SOLVERS ?? 'wcsph,dfsph').split(',');
const SECONDS = Number(process.env.BENCH_SECONDS ?? '8');
const THREADS = (process.env.BENCH_THREADS ?? 'auto').split(',');
const WARMUP_FRAMES = 10;
const MAX_PARTICLES = PARAMS.maxParticles.max;

interface Sample {
  rafs: number;
  wallMs: number;
  simS: number;
  count: number;
  simSpeed: number;
  format: string;
  error: string;
  /** Threads the engine ran on. */
  threads: number;
}

const served = await serveDist();
const browser = await launch({ width: 1280, height: 800 });
const version = execFileSync(CHROMIUM, ['--version'], { encoding: 'utf8' }).trim();
const rows = [
  'solver,threads,particles_target,particles,fps,frame_ms,sim_speed,worker_sim_speed,field_format,seconds,browser,note',
];
try {
  for (const solver of SOLVERS) {
    for (const n of COUNTS) for (const threads of THREADS) {
      const page = await browser.context.newPage();
      const errors: string[] = [];
      page.on('pageerror', (e) => errors.push(e.message));
      // 500 particles/s, as the runs in bench/web-pour.csv poured: the
      // default tank (0.12 m², 0.2 m deep) at 2n particles.
      // Above 25,000 the app's limit of 50,000 max particles holds: then
      // the tank starts 90 % full of them (45,000 for 50,000).
      const max = Math.min(2 * n, MAX_PARTICLES);
      const fill = Math.min(90, Math.round((100 * n) / max));
      const flow = ((500 * CONTAINER_DEPTH * 0.12) / max) * 1000;
      await page.goto(
        `${served.url}?solver=${solver}&maxParticles=${String(max)}&fill=${String(fill)}&pourFlow=${flow.toPrecision(3)}&threads=${threads}`,
      );
      // The page opens paused.
      await page.waitForFunction(() => window.rill?.state().ready === true, null, { timeout: 300_000 });
      await page.locator('#play').click();
      await page.waitForFunction((f) => (window.rill?.state().frames ?? 0) > f, WARMUP_FRAMES, { timeout: 300_000 });
      // In the page: count animation frames and simulated time over the
      // window (a string: see the e2e test on tsx helpers).
      const s = await page.evaluate<Sample>(`new Promise((resolve) => {
        const r = window.rill;
        const a = r.state();
        const t0 = performance.now();
        let rafs = 0;
        const raf = () => {
          rafs++;
          if (performance.now() - t0 < ${String(SECONDS * 1000)}) requestAnimationFrame(raf);
          else {
            const b = r.state();
            const status = [...document.querySelectorAll('#status li.error')].map((e) => e.textContent).join(' | ');
            resolve({ rafs, wallMs: performance.now() - t0, simS: b.time - a.time, count: b.count,
                      simSpeed: b.simSpeed, format: b.renderFormat, error: status, threads: b.threads });
          }
        };
        requestAnimationFrame(raf);
      })`);
      const fps = (1000 * s.rafs) / s.wallMs;
      const note = [...errors, s.error].filter((e) => e !== '').join(' | ').replaceAll('"', "'");
      const row = [
        solver,
        s.threads,
        n,
        s.count,
        fps.toFixed(1),
        (1000 / fps).toFixed(1),
        (s.simS / (s.wallMs / 1000)).toFixed(4),
        s.simSpeed.toFixed(4),
        s.format,
        SECONDS,
        `"${version}, SwiftShader"`,
        `"${note}"`,
      ].join(',');
      console.log(row);
      rows.push(row);
      await page.close();
    }
  }
} finally {
  await browser.close();
  await served.close();
}
writeFileSync(OUT, `${rows.join('\n')}\n`);
console.log(`wrote ${OUT}`);
