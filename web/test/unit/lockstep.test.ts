// Native and WebAssembly builds compute the same state, bit for bit: the
// script of calls in crates/rill-wasm/tests/lockstep.json (pours, tilts,
// bursts, pushes, bodies added, dragged and released, gravity and
// viscosity changed) runs through public/rill.wasm here and through the
// same exports natively (crates/rill-wasm/examples/lockstep.rs, built with
// the workspace's features: rayon on every core), and the state hashes
// after the listed frames must agree.
import { execFileSync } from 'node:child_process';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import { Engine } from '../../src/worker/engine';
import type { World } from '../../src/worker/engine';

const ROOT = join(import.meta.dirname, '..', '..', '..');
const SCRIPT = join(ROOT, 'crates/rill-wasm/tests/lockstep.json');

interface Case {
  name: string;
  scene: unknown;
  events: ({ frame: number } & Record<string, unknown>)[];
  hashes: number[];
}
const script = JSON.parse(readFileSync(SCRIPT, 'utf8')) as { dt: number; cases: Case[] };

let engine: Engine;
let native: Record<string, Record<string, string>>;

beforeAll(async () => {
  const bytes = readFileSync(join(import.meta.dirname, '../../public/rill.wasm'));
  engine = await Engine.instantiate(await Engine.compile(bytes));
  // `./test.sh` has built the workspace's examples already (cargo test
  // builds them): this is then a check that they are fresh.
  execFileSync('cargo', ['build', '--release', '--workspace', '--examples', '--quiet'], {
    cwd: ROOT,
    stdio: ['ignore', 'ignore', 'inherit'],
  });
  const out = execFileSync(join(ROOT, 'target/release/examples/lockstep'), [SCRIPT], { cwd: ROOT, encoding: 'utf8' });
  native = JSON.parse(out) as typeof native;
}, 600_000);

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
  for (const c of script.cases) {
    it(c.name, () => {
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
