// Native and WebAssembly builds compute the same state, bit for bit: the
// script of calls in crates/rill-wasm/tests/lockstep.json (pours, tilts,
// bursts, pushes, bodies added, dragged and released, gravity and
// viscosity changed) runs through public/rill.wasm here and through the
// same exports natively (crates/rill-wasm/examples/lockstep.rs, built with
// the workspace's features: rayon on every core), and the state hashes
// after the listed frames must agree. The threaded module
// (public/rill-mt.wasm) runs the same script on pools of 1, 2 and 3 threads
// (worker_threads here, as Web Workers in the browser) and must agree too:
// its loops cut their work into the same fixed chunks for any thread count.
import { execFileSync } from 'node:child_process';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { Engine } from 'rill-sph';
import type { World } from 'rill-sph';
import { nodeSpawn } from '../../scripts/lib/node-pool';

const ROOT = join(import.meta.dirname, '..', '..', '..');
const SCRIPT = join(ROOT, 'crates/rill-wasm/tests/lockstep.json');

interface Case {
  name: string;
  scene: unknown;
  events: ({ frame: number } & Record<string, unknown>)[];
  hashes: number[];
}
const script = JSON.parse(readFileSync(SCRIPT, 'utf8')) as { dt: number; cases: Case[] };

/** The builds compared with native: the single-thread module, and the
 * threaded one on 1, 2 and 3 threads. */
const THREADS = [1, 2, 3];
const engines = new Map<string, Engine>();
let native: Record<string, Record<string, string>>;

beforeAll(async () => {
  const publicDir = join(import.meta.dirname, '../../public');
  engines.set('rill.wasm', await Engine.instantiate(await Engine.compile(readFileSync(join(publicDir, 'rill.wasm')))));
  // Required: `npm run wasm` builds it (RILL_WASM_THREADS=0 is for a
  // machine without the nightly, not for the tests).
  const threaded = await Engine.compile(readFileSync(join(publicDir, 'rill-mt.wasm')));
  for (const n of THREADS) engines.set(`rill-mt.wasm on ${String(n)} threads`, await Engine.threaded(threaded, n, nodeSpawn));
  // `./test.sh` has built the workspace's examples already (cargo test
  // builds them): this is then a check that they are fresh.
  execFileSync('cargo', ['build', '--release', '--workspace', '--examples', '--quiet'], {
    cwd: ROOT,
    stdio: ['ignore', 'ignore', 'inherit'],
  });
  const out = execFileSync(join(ROOT, 'target/release/examples/lockstep'), [SCRIPT], { cwd: ROOT, encoding: 'utf8' });
  native = JSON.parse(out) as typeof native;
}, 600_000);

afterAll(() => {
  for (const e of engines.values()) e.dispose();
});

const num = (v: unknown, k: number): number => (Array.isArray(v) ? Number(v[k] ?? 0) : 0);

/** The same call the native runner makes for one scripted operation. */
function apply(w: World, op: string, v: unknown): void {
  const a = (k: number) => num(v, k);
  switch (op) {
    case 'tilt':
      w.setContainerPose(a(0), a(1), a(2));
      break;
    case 'burst':
      w.burst(a(0), a(1), a(2));
      break;
    case 'push':
      w.push(a(0), a(1), a(2), a(3), a(4));
      break;
    case 'explode':
      w.explode(a(0), a(1), a(2), a(3));
      break;
    case 'outlet':
      w.setOutlet(a(0), a(1), a(2) === 1, a(3));
      break;
    case 'viscosity':
      w.setViscosity(a(0));
      break;
    case 'gravity':
      w.setGravity(a(0), a(1));
      break;
    case 'add_body':
      w.addBody(JSON.stringify(v));
      break;
    case 'drag':
      w.dragBody(a(0), a(1), a(2), a(3), a(4));
      break;
    case 'release':
      w.releaseBody(a(0));
      break;
    default:
      throw new Error(`unknown operation ${op}`);
  }
}

describe('native and WebAssembly in lockstep', () => {
  it('the script has cases with hashes to compare', () => {
    expect(script.cases.length).toBeGreaterThanOrEqual(3);
    for (const c of script.cases) expect(Object.keys(native[c.name] ?? {}).sort()).toEqual(c.hashes.map(String).sort());
  });
  it('the threaded engines run on the threads asked for', () => {
    expect([...engines.values()].map((e) => e.threads)).toEqual([1, ...THREADS]);
  });
  for (const [build, c] of ['rill.wasm', ...THREADS.map((n) => `rill-mt.wasm on ${String(n)} threads`)].flatMap((b) =>
    script.cases.map((c) => [b, c] as const),
  )) {
    it(`${c.name} (${build})`, () => {
      const engine = engines.get(build);
      if (engine === undefined) throw new Error(`no engine ${build}`);
      const w = engine.createWorld(JSON.stringify(c.scene));
      const got: Record<string, string> = {};
      const last = Math.max(...c.hashes);
      for (let k = 0; k < last; k++) {
        for (const e of c.events.filter((e) => e.frame === k)) {
          for (const [op, v] of Object.entries(e)) if (op !== 'frame') apply(w, op, v);
        }
        w.step(script.dt);
        if (c.hashes.includes(k + 1)) got[String(k + 1)] = w.stateHash();
      }
      w.free();
      expect(got).toEqual(native[c.name]);
    }, 120_000);
  }
});
