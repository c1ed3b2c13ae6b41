// The app's port of the engine's preset outlines (geometry/presets.ts)
// against the engine itself: the outline and walls the wasm module reports
// for the scenes the app writes. public/rill.wasm must be built first (npm
// test builds it).
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import { Engine } from 'rill-sph';
import { defaults } from '../../src/params';
import type { ContainerKind, Params } from '../../src/params';
import { layout, sceneJson } from '../../src/scene';
import { worldOutline } from '../../src/geometry/presets';

let engine: Engine;

beforeAll(async () => {
  const bytes = readFileSync(join(import.meta.dirname, '../../public/rill.wasm'));
  engine = await Engine.instantiate(await Engine.compile(bytes));
});

const KINDS: ContainerKind[] = ['rect', 'cylinder', 'cone', 'ramp'];
/** The engine works in f32: a few ulps of 0.5 m. */
const TOL = 2e-6;

describe('preset outlines: app = engine', () => {
  const cases: [ContainerKind, Partial<Params>][] = KINDS.flatMap((container) => [
    [container, {}],
    [container, { tilt: 30, size: 1.5 }],
    [container, { width: 0.7, height: 0.25, tilt: -70, size: 0.6 }],
  ]);
  cases.push(['ramp', { rampLength: 0.1, rampAngle: 70 }]);

  it.each(cases)('%s %j', (container, extra) => {
    const p: Params = { ...defaults(), container, ...extra };
    const l = layout(p);
    const w = engine.createWorld(JSON.stringify(sceneJson(p)));
    try {
      const engineOutline = w.containerOutline(0);
      expect(engineOutline.length).toBe(l.outline.length);
      engineOutline.forEach(([x, y], k) => {
        const [ax, ay] = l.outline[k] ?? [NaN, NaN];
        expect(Math.abs(x - ax), `vertex ${String(k)} x`).toBeLessThan(TOL);
        expect(Math.abs(y - ay), `vertex ${String(k)} y`).toBeLessThan(TOL);
      });
      // With the drain closed the walls are the outline's edges, in order.
      const walls = w.walls();
      expect(walls.length).toBe(4 * l.outline.length);
      for (let k = 0; k < l.outline.length; k++) {
        const a = l.outline[k] ?? [NaN, NaN];
        expect(Math.abs((walls[4 * k] ?? NaN) - a[0])).toBeLessThan(TOL);
        expect(Math.abs((walls[4 * k + 1] ?? NaN) - a[1])).toBeLessThan(TOL);
      }
      // The pose is the one the app wrote, and its drain is the outlet.
      const pose = w.containerPose(0);
      expect(pose.tilt).toBeCloseTo(p.tilt, 4);
      expect(pose.scale).toBeCloseTo(p.size, 6);
      const [o] = w.outlets(0);
      expect(o?.at[0]).toBeCloseTo(l.drain.at[0], 6);
      expect(o?.at[1]).toBeCloseTo(l.drain.at[1], 6);
      expect(o?.open).toBe(false);
    } finally {
      w.free();
    }
  });

  it('stay equal while the container turns and grows', () => {
    const p: Params = { ...defaults(), fill: 30 };
    const l = layout(p);
    const w = engine.createWorld(JSON.stringify(sceneJson(p)));
    try {
      w.setContainerPose(0, -40, 1.3);
      for (let k = 0; k < 20; k++) {
        w.step(1 / 60);
        const pose = w.containerPose(0);
        const mine = worldOutline(l.local, pose);
        w.containerOutline(0).forEach(([x, y], i) => {
          expect(Math.abs(x - (mine[i]?.[0] ?? NaN))).toBeLessThan(TOL);
          expect(Math.abs(y - (mine[i]?.[1] ?? NaN))).toBeLessThan(TOL);
        });
      }
      expect(w.containerPose(0).moving).toBe(true); // still on its way at 1/3 s
    } finally {
      w.free();
    }
  });
});
