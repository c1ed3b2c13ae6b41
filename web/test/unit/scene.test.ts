import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { defaults, PARAMS } from '../../src/params';
import type { ContainerKind } from '../../src/params';
import { area, contains, distanceToEdges } from '../../src/geometry/polygon';
import { blockParticles, layout, NOZZLE_SLOTS, PROBE_HEIGHT, sceneJson } from '../../src/scene';
import { POUR_SCENES, pourSceneText } from '../../scripts/pour-scenes';

const KINDS: ContainerKind[] = ['rect', 'cylinder', 'cone', 'ramp'];

describe('scene JSON', () => {
  it('derives the spacing so that max particles fill the container', () => {
    for (const maxParticles of [1000, 2000, 50000]) {
      const p = { ...defaults(), maxParticles };
      const l = layout(p);
      // The spacing is kept to 4 significant digits.
      expect(area(l.outline) / (l.spacing * l.spacing) / maxParticles).toBeCloseTo(1, 2);
      expect(sceneJson(p).max_particles).toBe(maxParticles);
    }
  });

  it.each(KINDS)('%s: nozzle and probe are inside, clear of the walls', (container) => {
    for (const tilt of [-30, 0, 30]) {
      const l = layout({ ...defaults(), container, tilt });
      expect(contains(l.outline, l.nozzle.position)).toBe(true);
      // The engine places particles across the nozzle at ≥ 0.5 dx from walls.
      expect(distanceToEdges(l.outline, l.nozzle.position)).toBeGreaterThan(0.5 * l.nozzle.width + 0.5 * l.spacing);
      expect(contains(l.outline, l.probe)).toBe(true);
      expect(distanceToEdges(l.outline, l.probe)).toBeGreaterThan((PROBE_HEIGHT - 0.01) * l.spacing);
      expect(distanceToEdges(l.outline, l.probe)).toBeLessThan((PROBE_HEIGHT + 0.5) * l.spacing);
    }
  });

  it('puts the probe at the bottom centre of an upright box', () => {
    const l = layout(defaults());
    expect(l.probe[0]).toBeCloseTo(0, 2);
    expect(l.probe[1]).toBeCloseTo(PROBE_HEIGHT * l.spacing, 4);
  });

  it('lets the nozzle deliver the top pour rate at every resolution', () => {
    for (const maxParticles of [PARAMS.maxParticles.min, 5000, PARAMS.maxParticles.max]) {
      const l = layout({ ...defaults(), maxParticles });
      const dx = l.spacing;
      // The engine's limit: rate ≤ ⌊width/dx⌋·speed/dx.
      expect(Math.floor(l.nozzle.width / dx)).toBe(NOZZLE_SLOTS);
      expect((NOZZLE_SLOTS * l.nozzle.speed) / dx).toBeGreaterThanOrEqual(PARAMS.pourRate.max);
    }
  });

  it.each(KINDS)('%s: the initial fill is the requested share, every particle inside', (container) => {
    for (const tilt of [0, 20]) {
      const p = { ...defaults(), container, tilt, fill: 50 };
      const s = sceneJson(p);
      const l = layout(p);
      const n = blockParticles(s);
      // A lattice keeps half a spacing off the walls: a little under 50 %.
      expect(n / p.maxParticles).toBeGreaterThan(0.38);
      expect(n / p.maxParticles).toBeLessThanOrEqual(0.5);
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
    const s = sceneJson({ ...defaults(), gravity: 3.71, viscosity: 0.03, pourRate: 42, solver: 'dfsph' });
    expect(s.gravity).toEqual([0, -3.71]);
    expect(s.fluid.viscosity).toBe(0.03);
    expect(s.emitters[0]?.rate).toBe(42);
    expect(s.solver.method).toBe('dfsph');
    expect(sceneJson({ ...defaults(), zeroG: true }).gravity).toEqual([0, -0.1]);
  });

  it('matches the committed scenes/pour-*.json (npm run scenes)', () => {
    for (const f of POUR_SCENES) {
      const committed = readFileSync(join(import.meta.dirname, '../../../scenes', f.file), 'utf8');
      expect(committed, `${f.file} is stale: run npm run scenes`).toBe(pourSceneText(f.container));
    }
  });
});
