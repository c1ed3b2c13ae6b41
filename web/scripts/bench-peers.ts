// The race with LiquidFun (issue 13): rill's WebAssembly build and
// liquidfun-wasm (npm; Box2D's particle liquid) on the same dam break, in the
// same Node, one thread each, runs alternating engine by engine.
//
// Scene: LiquidFun's testbed dam break as in ../shared/peers/liquidfun-wasm
// and scenes/bench-dam-break.json: a closed box x ∈ [−2, 2] m, y ∈ [0, 4] m,
// a water block 1.6 m × 2.0 m against the left wall, g = 9.81 m/s², frames
// of 1/60 s; particle stride s = √(3.2 m² / N) for both engines (LiquidFun's
// groups place particles 0.75 diameters apart, so its radius is s/1.5).
//
// Every engine is measured by the same code, from its particle arrays:
//  - median ms per frame over frames 10–200 (Step or step only);
//  - compression: the median neighbour count within 2.5 s at the end over
//    18.63, the count of an ideal square lattice of spacing s (π·2.5² − 1);
//  - the fastest particle speed reached in any frame;
//  - the surge front at t = 0.5 s and 1.0 s: the largest x of the largest
//    connected body of particles (links shorter than 2 s), from the left wall.
// Writes bench/peers.csv.
//   npm run bench:peers [-- --particles 10000,50000 --repeats 2]

import { readFileSync, writeFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { dirname, join } from 'node:path';
import { Engine } from 'rill-sph';
import { WEB_ROOT } from './lib/server';

const REPO = join(WEB_ROOT, '..');
const OUT = join(REPO, 'bench', 'peers.csv');
const FRAME = 1 / 60;
const FRAMES = 200;
const WARMUP = 10;
const IDEAL_NEIGHBOURS = Math.PI * 2.5 * 2.5 - 1;

function arg(name: string, fallback: string): string {
  const i = process.argv.indexOf(`--${name}`);
  return i >= 0 ? (process.argv[i + 1] ?? fallback) : fallback;
}

function median(xs: number[]): number {
  const s = [...xs].sort((a, b) => a - b);
  return s[Math.floor(s.length / 2)] ?? Number.NaN;
}

/** Cells of side `h` over the points `p` (x, y interleaved). */
function cells(p: Float32Array, h: number): Map<number, number[]> {
  const m = new Map<number, number[]>();
  for (let i = 0; 2 * i < p.length; i++) {
    const k = Math.floor((p[2 * i] ?? 0) / h + 1e4) * 1e5 + Math.floor((p[2 * i + 1] ?? 0) / h + 1e4);
    const l = m.get(k);
    if (l) l.push(i);
    else m.set(k, [i]);
  }
  return m;
}

/** Calls `f(j)` for every point within `r` of point i (i included). */
function near(p: Float32Array, grid: Map<number, number[]>, r: number, i: number, f: (j: number) => void): void {
  const x = p[2 * i] ?? 0;
  const y = p[2 * i + 1] ?? 0;
  const cx = Math.floor(x / r + 1e4);
  const cy = Math.floor(y / r + 1e4);
  for (let dx = -1; dx <= 1; dx++) {
    for (let dy = -1; dy <= 1; dy++) {
      for (const j of grid.get((cx + dx) * 1e5 + cy + dy) ?? []) {
        const ex = (p[2 * j] ?? 0) - x;
        const ey = (p[2 * j + 1] ?? 0) - y;
        if (ex * ex + ey * ey < r * r) f(j);
      }
    }
  }
}

function compression(p: Float32Array, s: number): number {
  const r = 2.5 * s;
  const grid = cells(p, r);
  const counts: number[] = [];
  for (let i = 0; 2 * i < p.length; i++) {
    let c = -1;
    near(p, grid, r, i, () => (c += 1));
    counts.push(c);
  }
  return median(counts) / IDEAL_NEIGHBOURS;
}

/** Largest x of the largest body (links < 2 s), from the wall at x = −2. */
function front(p: Float32Array, s: number): number {
  const r = 2 * s;
  const n = p.length / 2;
  const grid = cells(p, r);
  const body = new Int32Array(n).fill(-1);
  let best = 0;
  let bestFront = 0;
  for (let i = 0; i < n; i++) {
    if (body[i] !== -1) continue;
    const stack = [i];
    body[i] = i;
    let size = 0;
    let xmax = -Infinity;
    while (stack.length > 0) {
      const k = stack.pop() ?? 0;
      size += 1;
      xmax = Math.max(xmax, p[2 * k] ?? 0);
      near(p, grid, r, k, (j) => {
        if (body[j] === -1) {
          body[j] = i;
          stack.push(j);
        }
      });
    }
    if (size > best) {
      best = size;
      bestFront = xmax + 2;
    }
  }
  return bestFront;
}

function maxSpeed(v: Float32Array): number {
  let m = 0;
  for (let i = 0; 2 * i < v.length; i++) m = Math.max(m, Math.hypot(v[2 * i] ?? 0, v[2 * i + 1] ?? 0));
  return m;
}

/** One engine's run: what each engine must offer. */
interface Runner {
  count: number;
  step(): void;
  positions(): Float32Array;
  velocities(): Float32Array;
  free(): void;
}

interface Row {
  engine: string;
  iterations: string;
  particles: number;
  ms: number;
  compression: number;
  maxSpeed: number;
  front05: number;
  front10: number;
  outside: number;
}

function measure(engine: string, iterations: string, r: Runner, s: number): Row {
  const times: number[] = [];
  let fastest = 0;
  let front05 = Number.NaN;
  let front10 = Number.NaN;
  for (let f = 1; f <= FRAMES; f++) {
    const t0 = performance.now();
    r.step();
    times.push(performance.now() - t0);
    fastest = Math.max(fastest, maxSpeed(r.velocities()));
    if (f === 30) front05 = front(r.positions(), s);
    if (f === 60) front10 = front(r.positions(), s);
  }
  const p = r.positions();
  let outside = 0;
  for (let i = 0; 2 * i < p.length; i++) {
    const x = p[2 * i] ?? Number.NaN;
    const y = p[2 * i + 1] ?? Number.NaN;
    if (!(x >= -2 && x <= 2 && y >= 0 && y <= 4)) outside++;
  }
  const row: Row = {
    engine,
    iterations,
    particles: r.count,
    ms: median(times.slice(WARMUP)),
    compression: compression(p, s),
    maxSpeed: fastest,
    front05,
    front10,
    outside,
  };
  r.free();
  console.log(
    `${engine} ${iterations} N=${row.particles}: ${row.ms.toFixed(2)} ms/frame, compression ${row.compression.toFixed(2)}, ` +
      `fastest ${row.maxSpeed.toFixed(2)} m/s, front ${row.front05.toFixed(3)} / ${row.front10.toFixed(3)} m, outside ${row.outside}`,
  );
  return row;
}

// rill
const engine = await Engine.instantiate(await Engine.compile(readFileSync(join(WEB_ROOT, 'public', 'rill.wasm'))));
const base = JSON.parse(readFileSync(join(REPO, 'scenes', 'bench-dam-break.json'), 'utf8')) as {
  fluid: { spacing: number };
  solver: Record<string, unknown>;
};

/** rill's world on the bench scene at `n` particles, with `solver` fields
 * beyond `method` (e.g. PBF's `coarse_projection`). */
function rill(method: string, n: number, solver: Record<string, unknown> = {}): Runner {
  const scene = structuredClone(base);
  scene.fluid.spacing = Math.sqrt(3.2 / n);
  scene.solver = { ...solver, method };
  const w = engine.createWorld(JSON.stringify(scene));
  return {
    count: w.count,
    step: () => {
      w.step(FRAME);
    },
    positions: () => w.positionsView().slice(),
    velocities: () => w.velocitiesView().slice(),
    free: () => {
      w.free();
    },
  };
}

// liquidfun-wasm: the calls of ../shared/peers/liquidfun-wasm/bench.js.
interface Vec2 {
  x: number;
  y: number;
}
interface ParticleSystem {
  CreateParticleGroup(def: unknown): unknown;
  GetParticleCount(): number;
  GetPositionBuffer(): unknown;
  GetVelocityBuffer(): unknown;
}
interface LfWorld {
  CreateBody(def: unknown): { CreateFixture(shape: unknown, density: number): unknown };
  CreateParticleSystem(def: unknown): ParticleSystem;
  Step(dt: number, velocityIterations: number, positionIterations: number, particleIterations: number): void;
}
interface Box2D {
  b2World: new (g: Vec2) => LfWorld;
  b2Vec2: new (x: number, y: number) => Vec2;
  b2BodyDef: new () => unknown;
  b2ChainShape: new () => { CreateLoop(p: number, n: number): void };
  b2PolygonShape: new () => { SetAsBox(hx: number, hy: number, c: Vec2, angle: number): void };
  b2ParticleSystemDef: new () => { set_radius(r: number): void };
  b2ParticleGroupDef: new () => { set_shape(s: unknown): void };
  destroy(o: unknown): void;
  getPointer(o: unknown): number;
  HEAPF32: Float32Array;
  _malloc(bytes: number): number;
}

const require = createRequire(import.meta.url);
const lfEntry = require.resolve('liquidfun-wasm');
const lfVersion = (JSON.parse(readFileSync(join(dirname(lfEntry), '..', '..', 'package.json'), 'utf8')) as { version: string })
  .version;
const factory = require(lfEntry) as (o: { wasmBinary: Buffer }) => Promise<unknown>;
const box2d = (await factory({ wasmBinary: readFileSync(join(dirname(lfEntry), 'Box2D.simd.wasm')) })) as Box2D;

function liquidfun(iterations: number, n: number): Runner {
  const b = box2d;
  const world = new b.b2World(new b.b2Vec2(0, -9.81));
  const ground = world.CreateBody(new b.b2BodyDef());
  const vp = b._malloc(8 * 4);
  [-2, 0, 2, 0, 2, 4, -2, 4].forEach((v, i) => (b.HEAPF32[(vp >> 2) + i] = v));
  const chain = new b.b2ChainShape();
  chain.CreateLoop(vp, 4);
  ground.CreateFixture(chain, 0);
  const stride = Math.sqrt(3.2 / n);
  const psd = new b.b2ParticleSystemDef();
  psd.set_radius(stride / 1.5);
  const ps = world.CreateParticleSystem(psd);
  const box = new b.b2PolygonShape();
  box.SetAsBox(0.8, 1.0, new b.b2Vec2(-1.2, 1.01), 0);
  const pd = new b.b2ParticleGroupDef();
  pd.set_shape(box);
  ps.CreateParticleGroup(pd);
  const count = ps.GetParticleCount();
  const view = (buf: unknown) => {
    const o = b.getPointer(buf) >> 2;
    return b.HEAPF32.slice(o, o + 2 * count);
  };
  return {
    count,
    step: () => {
      world.Step(FRAME, 8, 3, iterations);
    },
    positions: () => view(ps.GetPositionBuffer()),
    velocities: () => view(ps.GetVelocityBuffer()),
    free: () => {
      b.destroy(world);
    },
  };
}

const particles = arg('particles', '10000,50000').split(',').map(Number);
const repeats = Number(arg('repeats', '2'));
if (!particles.every((n) => Number.isInteger(n) && n >= 100 && n <= 200_000)) {
  throw new Error(`--particles: ${arg('particles', '')} is not a list of whole numbers in [100, 200000]`);
}
if (!Number.isInteger(repeats) || repeats < 1 || repeats > 20) {
  throw new Error(`--repeats: ${String(repeats)} is not a whole number in [1, 20]`);
}
const rows: Row[] = [];
for (let rep = 0; rep < repeats; rep++) {
  for (const n of particles) {
    const s = Math.sqrt(3.2 / n);
    rows.push(measure('rill-wasm', 'pbf', rill('pbf', n), s));
    rows.push(measure('rill-wasm', 'pbf+projection', rill('pbf', n, { coarse_projection: true }), s));
    for (const it of [1, 5, 8]) rows.push(measure(`liquidfun-wasm ${lfVersion}`, String(it), liquidfun(it, n), s));
    if (n <= 10000) rows.push(measure('rill-wasm', 'dfsph', rill('dfsph', n), s));
  }
}
const header =
  '# rill (WebAssembly, this build) and liquidfun-wasm on the LiquidFun testbed dam break in Node, one thread, ' +
  `${FRAMES} frames of 1/60 s, runs alternating; written by web/scripts/bench-peers.ts on ${new Date().toISOString()}. ` +
  'iterations: the solver for rill (pbf+projection: PBF with solver.coarse_projection), particle iterations for LiquidFun. front: surge front from the left wall, m.';
const lines = [
  header,
  'engine,iterations,particles,median_ms_per_frame,compression,max_speed_m_per_s,front_0_5s_m,front_1_0s_m,outside_box',
  ...rows.map((r) =>
    [
      r.engine,
      r.iterations,
      r.particles,
      r.ms.toFixed(3),
      r.compression.toFixed(3),
      r.maxSpeed.toFixed(3),
      r.front05.toFixed(3),
      r.front10.toFixed(3),
      r.outside,
    ].join(','),
  ),
];
writeFileSync(OUT, `${lines.join('\n')}\n`);
console.log(`wrote ${OUT}`);
