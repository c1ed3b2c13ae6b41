import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { capacity, defaults, PARAMS } from '../../src/params';
import type { ContainerKind } from '../../src/params';
import { area, contains, distanceToEdges } from '../../src/geometry/polygon';
import { CONTAINER_DEPTH } from '../../src/physics/theory';
import { applyPose, worldOutline } from '../../src/geometry/presets';
import {
  blockParticles,
  layout,
  NOZZLE_DEPTH,
  NOZZLE_MIN_SLOTS,
  NOZZLE_WIDTH,
  particleRate,
  pourOf,
  PROBE_HEIGHT,
  sceneJson,
} from '../../src/scene';
import { POUR_SCENES, pourSceneText } from '../../scripts/pour-scenes';

const KINDS: ContainerKind[] = ['rect', 'cylinder', 'cone', 'ramp'];

describe('scene JSON', () => {
  it('derives the spacing so that max particles fill the container at size 1', () => {
    for (const maxParticles of [1000, 2000, 50000]) {
      for (const size of [0.5, 1, 2]) {
        const p = { ...defaults(), maxParticles, size };
        const l = layout(p);
        // The spacing is kept to 4 significant digits; it is the size-1
        // container's, and the capacity grows with the size².
        expect(area(l.local) / (l.spacing * l.spacing) / maxParticles).toBeCloseTo(1, 2);
        expect(area(l.outline) / area(l.local)).toBeCloseTo(size * size, 9);
        expect(sceneJson(p).max_particles).toBe(Math.round(maxParticles * size * size));
        expect(capacity(p)).toBe(sceneJson(p).max_particles);
      }
    }
  });

  it('describes the container by its preset and pose, not by a turned outline', () => {
    const p = { ...defaults(), container: 'ramp' as const, tilt: 25, size: 1.2, rampLength: 0.2, rampAngle: 35 };
    const [c] = sceneJson(p).containers;
    expect(c?.shape).toEqual({ ramp: { width: 0.3, height: 0.4, length: 0.2, angle_deg: 35 } });
    expect(c?.position).toEqual([0, 0.2]);
    expect(c?.tilt_deg).toBe(25);
    expect(c?.scale).toBe(1.2);
    expect(c).not.toHaveProperty('outline');
    expect(sceneJson({ ...defaults(), container: 'cone' }).containers[0]?.shape).toEqual({
      cone: { top_width: 0.3, bottom_width: 0.09, height: 0.4 },
    });
  });

  it('cuts the drain in the middle of the floor, open or closed as set', () => {
    const closed = sceneJson(defaults()).containers[0]?.outlets;
    expect(closed).toEqual([{ at: [0, -0.2], width: PARAMS.drainWidth.default, open: false }]);
    const open = sceneJson({ ...defaults(), drain: true, drainWidth: 0.06 }).containers[0]?.outlets;
    expect(open).toEqual([{ at: [0, -0.2], width: 0.06, open: true }]);
    // The ramp's: the middle of its flat floor, right of the ramp's foot.
    const ramp = layout({ ...defaults(), container: 'ramp' });
    const foot = -0.15 + 0.25 * Math.cos((40 * Math.PI) / 180);
    expect(ramp.drain.at[0]).toBeCloseTo(0.5 * (foot + 0.15), 6);
  });

  it.each(KINDS)('%s: nozzle and probe are inside, clear of the walls, at every tilt and size', (container) => {
    for (const [tilt, size] of [
      [-90, 1],
      [-30, 0.5],
      [0, 1],
      [45, 2],
      [90, 1],
    ] as const) {
      const l = layout({ ...defaults(), container, tilt, size });
      const dx = l.spacing;
      expect(contains(l.outline, l.nozzle.position)).toBe(true);
      // The nozzle rides NOZZLE_DEPTH spacings under the lid at any size.
      const lid = worldOutline(l.local, l.pose).slice(-2);
      expect(distanceToEdges(lid, l.nozzle.position)).toBeCloseTo(NOZZLE_DEPTH * dx, 6);
      // The engine places particles across the nozzle at ≥ 0.5 dx from
      // walls: upright, the whole row is clear.
      if (tilt === 0) {
        expect(distanceToEdges(l.outline, l.nozzle.position)).toBeGreaterThan(0.5 * l.nozzle.width + 0.5 * dx);
      }
      expect(contains(l.outline, l.probe)).toBe(true);
      expect(l.probe).toEqual(applyPose(l.pose, l.probeLocal));
      expect(distanceToEdges(l.outline, l.probe)).toBeGreaterThan((PROBE_HEIGHT - 0.01) * dx);
      expect(distanceToEdges(l.outline, l.probe)).toBeLessThan((PROBE_HEIGHT + 0.5) * dx);
    }
  });

  it('puts the probe at the bottom centre of an upright box, in its local frame', () => {
    const l = layout(defaults());
    expect(l.probe[0]).toBeCloseTo(0, 2);
    expect(l.probe[1]).toBeCloseTo(PROBE_HEIGHT * l.spacing, 4);
    expect(sceneJson(defaults()).containers[0]?.probes).toEqual([[l.probeLocal[0], l.probeLocal[1]]]);
    expect(l.probeLocal[1]).toBeCloseTo(-0.2 + PROBE_HEIGHT * l.spacing, 4);
  });

  it('pours the litres per second set at any resolution, from the same nozzle', () => {
    const litresPerParticle = (dx: number): number => CONTAINER_DEPTH * dx * dx * 1000;
    for (const pourFlow of [PARAMS.pourFlow.min, 0.144, 1, PARAMS.pourFlow.max]) {
      const looks: { width: number; speed: number }[] = [];
      for (const maxParticles of [PARAMS.maxParticles.min, 5000, 10000, PARAMS.maxParticles.max]) {
        const p = { ...defaults(), maxParticles, pourFlow };
        const l = layout(p);
        const dx = l.spacing;
        const pour = pourOf(l, p);
        // Volume: particles/s times one particle's volume is the flow set.
        expect(pour.rate * litresPerParticle(dx)).toBeCloseTo(pourFlow, 12);
        expect(particleRate(p)).toBeCloseTo(pour.rate, 9);
        // The engine's limit: rate ≤ ⌊width/dx⌋·speed/dx, with the exit
        // speed of the world as built.
        expect(l.nozzle.speed).toBe(pour.speed);
        expect(Math.floor(l.nozzle.width / dx)).toBeGreaterThanOrEqual(NOZZLE_MIN_SLOTS);
        expect((Math.floor(l.nozzle.width / dx) * pour.speed) / dx).toBeGreaterThanOrEqual(pour.rate);
        looks.push({ width: l.nozzle.width, speed: pour.speed });
      }
      // The jet leaves a nozzle NOZZLE_WIDTH wide to within half a spacing
      // (at 1,000 particles it is two spacings, 2.2 cm), at a speed that
      // differs by no more than the width does.
      const dxs = [PARAMS.maxParticles.min, 5000, 10000, PARAMS.maxParticles.max].map((n) => layout({ ...defaults(), maxParticles: n }).spacing);
      looks.forEach((x, k) => {
        const dx = dxs[k] ?? 0;
        expect(Math.abs(x.width / 1.01 - NOZZLE_WIDTH)).toBeLessThanOrEqual(Math.max(0.5 * dx, NOZZLE_MIN_SLOTS * dx - NOZZLE_WIDTH) + 1e-9);
        const ref = looks[3]?.speed ?? 0;
        expect(Math.abs(x.speed / ref - 1)).toBeLessThanOrEqual(Math.abs((looks[3]?.width ?? 0) / x.width - 1) + 1e-6);
      });
    }
    // Faster than 2 L/s through 2 cm, the liquid leaves faster than the
    // lowest exit speed: Q = width·depth·v.
    const l = layout({ ...defaults(), maxParticles: 50000, pourFlow: 10 });
    const slots = Math.floor(l.nozzle.width / l.spacing);
    expect(pourOf(l, { ...defaults(), pourFlow: 10 }).speed).toBeCloseTo((1.05 * 10e-3) / (CONTAINER_DEPTH * slots * l.spacing), 5);
    expect(slots * l.spacing).toBeCloseTo(NOZZLE_WIDTH, 3);
  });

  it('keeps the drain at least a spacing wide at the coarsest resolution', () => {
    const l = layout({ ...defaults(), width: PARAMS.width.max, height: PARAMS.height.max, maxParticles: PARAMS.maxParticles.min });
    expect(PARAMS.drainWidth.min).toBeGreaterThanOrEqual(l.spacing);
  });

  it('holds the view still while the container turns: it covers every tilt', () => {
    for (const container of KINDS) {
      const l = layout({ ...defaults(), container, size: 1.4 });
      for (let tilt = -90; tilt <= 90; tilt += 10) {
        for (const [x, y] of worldOutline(l.local, { ...l.pose, tilt })) {
          expect(x).toBeGreaterThan(l.viewBounds.minX);
          expect(x).toBeLessThan(l.viewBounds.maxX);
          expect(y).toBeGreaterThan(l.viewBounds.minY);
          expect(y).toBeLessThan(l.viewBounds.maxY);
        }
      }
    }
  });

  it.each(KINDS)('%s: the initial fill is the requested share, every particle inside', (container) => {
    for (const [tilt, size] of [
      [0, 1],
      [20, 1],
      [-60, 1.5],
    ] as const) {
      const p = { ...defaults(), container, tilt, size, fill: 50 };
      const s = sceneJson(p);
      const l = layout(p);
      const n = blockParticles(s);
      // A lattice keeps half a spacing off the walls: a little under 50 %.
      expect(n / s.max_particles).toBeGreaterThan(0.38);
      expect(n / s.max_particles).toBeLessThanOrEqual(0.5);
      const dx = s.fluid.spacing;
      for (const b of s.blocks) {
        for (let x = b.min[0] + 0.5 * dx; x < b.max[0]; x += dx) {
          for (let y = b.min[1] + 0.5 * dx; y < b.max[1]; y += dx) {
            expect(contains(l.outline, [x, y])).toBe(true);
            expect(distanceToEdges(l.outline, [x, y])).toBeGreaterThan(0.3 * dx);
          }
        }
      }
    }
  });

  it('writes the live settings where the engine reads them', () => {
    const p = { ...defaults(), gravity: 3.71, viscosity: 0.03, pourFlow: 0.42, solver: 'dfsph' as const };
    const s = sceneJson(p);
    expect(s.gravity).toEqual([0, -3.71]);
    expect(s.fluid.viscosity).toBe(0.03);
    // 0.42 L/s over 0.2 m × dx² per particle.
    expect(s.emitters[0]?.rate).toBeCloseTo(0.42e-3 / (0.2 * s.fluid.spacing * s.fluid.spacing), 9);
    expect(s.solver.method).toBe('dfsph');
    expect(sceneJson({ ...defaults(), zeroG: true }).gravity).toEqual([0, -0.1]);
    expect(sceneJson({ ...defaults(), pour: false, pourFlow: 0.42 }).emitters[0]?.rate).toBe(0);
  });

  it('matches the committed scenes/pour-*.json (npm run scenes)', () => {
    for (const f of POUR_SCENES) {
      const committed = readFileSync(join(import.meta.dirname, '../../../scenes', f.file), 'utf8');
      expect(committed, `${f.file} is stale: run npm run scenes`).toBe(pourSceneText(f.container));
    }
  });
});
