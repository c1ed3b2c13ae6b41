// rill's water coupled to planck.js (the JavaScript port of Box2D), in Node,
// through the same loop as the example page (examples/planck-coupling.ts):
// planck owns the boxes and their contacts, rill the water. Checked against
// Archimedes: a box of relative density 0.5 floats with half of it under
// water; a box of 2.7 sinks and rests on the floor.
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import * as planck from 'planck';
import { beforeAll, describe, expect, it } from 'vitest';
import { Engine } from 'rill-sph';
import { BODY_FLOATS } from '../../src/protocol';
import { BOXES, demoPlanck, demoScene, stepCoupled } from '../../examples/planck-coupling';

let engine: Engine;

beforeAll(async () => {
  const bytes = readFileSync(join(import.meta.dirname, '../../public/rill.wasm'));
  engine = await Engine.instantiate(await Engine.compile(bytes));
});

describe('planck.js bodies in rill water', () => {
  it('floats the pine box at half its height and sinks the granite one to the floor', () => {
    const rill = engine.createWorld(JSON.stringify(demoScene(0.01)));
    const { world, bodies } = demoPlanck();
    const dt = 1 / 60;
    const fractions: number[] = [];
    for (let f = 0; f < 240; f++) {
      stepCoupled(rill, world, bodies, dt);
      if (f >= 180) {
        fractions.push(rill.bodiesView()[6] ?? Number.NaN);
      }
    }
    const fraction = fractions.reduce((a, b) => a + b, 0) / fractions.length;
    const granite = bodies[1]?.body;
    const pine = bodies[0]?.body;
    expect(granite).toBeDefined();
    expect(pine).toBeDefined();
    if (granite === undefined || pine === undefined) return;
    const g = BOXES[1];
    // Archimedes: 500/1000 of the pine box under water, on average over the
    // 4th second (±3 %; measured 0.491), and afloat in every frame of it
    // while the waves of the drops still run (measured 0.44–0.54).
    expect(Math.abs(fraction / 0.5 - 1)).toBeLessThan(0.03);
    expect(Math.min(...fractions)).toBeGreaterThan(0.35);
    expect(Math.max(...fractions)).toBeLessThan(0.65);
    expect(Math.abs(pine.getAngle())).toBeLessThan(0.1);
    // The granite box at rest on the floor, under water. planck keeps a
    // polygon and the wall it rests on apart by their skins (polygonRadius
    // each) less its slop: its centre rests that far above its half height
    // (measured 0.0662 m for 0.05 + 0.02 − 0.005 = 0.065 m).
    const rest = (g?.halfH ?? 0) + 2 * planck.Settings.polygonRadius - planck.Settings.linearSlop;
    expect(Math.abs(granite.getWorldCenter().y - rest)).toBeLessThan(0.003);
    expect(granite.getLinearVelocity().length()).toBeLessThan(0.02);
    expect(rill.bodiesView()[BODY_FLOATS + 6]).toBeGreaterThan(0.99);
    rill.free();
  }, 120_000);
});
