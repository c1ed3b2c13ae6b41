import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { defaults, PARAMS, withText } from '../../src/params';
import type { Params } from '../../src/params';
import { columnHeight, CONTAINER_DEPTH, pourTotal, sectionArea } from '../../src/physics/theory';
import { layout, sceneJson } from '../../src/scene';
import { fromQuery, toQuery } from '../../src/url';
import { isWorkedExample, RECORDED, seedColumn, seedVolume, workedExample } from '../../src/worked-example';

const ROOT = join(__dirname, '..', '..', '..');

/** Far from the example in every setting it sets. */
const elsewhere: Params = {
  ...defaults(),
  container: 'cone',
  width: 0.5,
  height: 0.7,
  tilt: 20,
  size: 1.4,
  fill: 30,
  drain: true,
  gravity: 3.71,
  zeroG: true,
  viscosity: 0.03,
  pour: false,
  pourFlow: 0.2,
  pourVolume: 5,
  maxParticles: 4000,
  solver: 'wcsph',
};

describe('pour volume → particles to pour', () => {
  it('is round(V / depth / dx²): 2 L at dx = 2.191 mm is 2,083 particles', () => {
    expect(CONTAINER_DEPTH).toBe(0.2);
    expect(sectionArea(2)).toBeCloseTo(0.01, 15);
    expect(pourTotal(2, 0.002191)).toBe(2083);
    // 0.01 / 0.002191² = 2083.07; at a coarser spacing, fewer and bigger.
    expect(pourTotal(2, 0.01)).toBe(100);
    expect(pourTotal(2.5, 0.01)).toBe(125);
    expect(pourTotal(0.3, 0.02)).toBe(4); // 0.0015 m² / 0.0004 m² = 3.75
    // 0 is no limit; a sliver is at least one particle.
    expect(pourTotal(0, 0.002191)).toBeNull();
    expect(pourTotal(1e-6, 0.01)).toBe(1);
  });

  it('is a parameter like the others: 0–20 L, 10 L by default, in the URL', () => {
    const s = PARAMS.pourVolume;
    expect([s.min, s.max, s.default, s.unit, s.effect]).toEqual([0, 20, 10, 'L', 'rebuild']);
    expect(withText(defaults(), 'pourVolume', '25').ok).toBe(false);
    const r = withText(defaults(), 'pourVolume', '2');
    expect(r.ok && r.value.pourVolume).toBe(2);
    expect(toQuery({ ...defaults(), pourVolume: 2 })).toBe('?pourVolume=2.00');
    expect(fromQuery('?pourVolume=2.00').params.pourVolume).toBe(2);
  });

  it('sets the scene emitter total from the built spacing, and none without a limit', () => {
    expect(sceneJson({ ...defaults(), pourVolume: 0 }).emitters[0]).not.toHaveProperty('total');
    const p = { ...defaults(), pourVolume: 2 };
    const l = layout(p);
    const total = sceneJson(p).emitters[0]?.total;
    expect(total).toBe(Math.round(0.01 / (l.spacing * l.spacing)));
    expect(l.pourTotal).toBe(total);
    // The same volume at four times the particles: four times as many.
    const fine = sceneJson({ ...p, maxParticles: 4000 }).emitters[0]?.total ?? 0;
    expect(fine / (total ?? 1)).toBeCloseTo(4, 1);
  });
});

describe("the seed's worked example", () => {
  it('sets every setting the example fixes, from anywhere', () => {
    const w = workedExample(elsewhere);
    expect(w).toEqual({
      ...elsewhere,
      container: 'rect',
      width: 0.3,
      height: 0.4,
      tilt: 0,
      size: 1,
      fill: 0,
      drain: false,
      gravity: 9.81,
      zeroG: false,
      viscosity: 0.001,
      pour: true,
      pourFlow: 0.144,
      pourVolume: 2,
      maxParticles: 25000,
      solver: 'dfsph',
    });
    expect(isWorkedExample(w)).toBe(true);
    expect(isWorkedExample({ ...w, viscosity: 0.05 })).toBe(true);
    expect(isWorkedExample(elsewhere)).toBe(false);
    for (const change of [{ viscosity: 0.03 }, { tilt: 5 }, { pourVolume: 0 }, { fill: 10 }, { maxParticles: 24000 }]) {
      expect(isWorkedExample({ ...w, ...change }), JSON.stringify(change)).toBe(false);
    }
  });

  it('gives the scene of scenes/worked-example.json (spacing, particles to pour, rate, tank)', () => {
    const want = JSON.parse(readFileSync(join(ROOT, 'scenes', 'worked-example.json'), 'utf8')) as {
      fluid: { spacing: number; viscosity: number };
      containers: { shape: unknown }[];
      emitters: { rate: number; total: number }[];
      max_particles: number;
    };
    const s = sceneJson(workedExample(defaults()));
    expect(s.fluid.spacing).toBe(want.fluid.spacing);
    expect(s.fluid.viscosity).toBe(want.fluid.viscosity);
    expect(s.containers[0]?.shape).toEqual(want.containers[0]?.shape);
    // The app sets the seed's 150 particles/s as 0.144 L/s (three
    // significant digits): 149.985 particles/s at dx = 2.191 mm.
    expect(s.emitters[0]?.rate).toBeCloseTo(want.emitters[0]?.rate ?? 0, 1);
    expect(s.emitters[0]?.total).toBe(want.emitters[0]?.total);
    expect(s.emitters[0]?.total).toBe(2083);
    expect(s.max_particles).toBe(want.max_particles);
    expect(s.blocks).toEqual([]);
    expect(s.containers[0]?.outlets[0]?.open).toBe(false);
  });

  it('expects a 33.3 mm column from volume ÷ footprint; the seed’s 180 mm would be 10.8 L', () => {
    expect(seedColumn(2)).toBeCloseTo(0.03333, 5);
    expect(columnHeight(sectionArea(2), 0.3)).toBeCloseTo(seedColumn(2), 12);
    // What the nozzle actually pours: 2,083 particles of dx².
    expect(columnHeight(2083 * 0.002191 ** 2, 0.3) * 1000).toBeCloseTo(33.33, 2);
    expect(seedVolume(0.18)).toBeCloseTo(10.8, 9);
  });

  it('shows the recorded native run as bench/worked-example.csv has it', () => {
    const [header, ...lines] = readFileSync(join(ROOT, 'bench', 'worked-example.csv'), 'utf8').trim().split('\n');
    const cols = (header ?? '').split(',');
    const rows = lines.map((l) => {
      const v = l.split(',').map(Number);
      const at = (name: string): number => v[cols.indexOf(name)] ?? NaN;
      return {
        viscosity_pa_s: at('viscosity_pa_s'),
        volume_l: at('volume_l'),
        fill_time_s: at('fill_time_s'),
        splash_crown_mm: at('splash_crown_mm'),
        settle_time_s: at('settle_time_s'),
        final_column_mm: at('final_column_mm'),
        expected_column_mm: at('expected_column_mm'),
      };
    });
    expect(rows.map((r) => r.viscosity_pa_s)).toEqual(RECORDED.map((r) => r.viscosity));
    rows.forEach((r, i) => {
      const rec = RECORDED[i];
      expect(rec).toBeDefined();
      if (rec === undefined) return;
      expect([r.volume_l, r.fill_time_s, r.splash_crown_mm, r.settle_time_s, r.final_column_mm, r.expected_column_mm]).toEqual([
        rec.volumeL,
        rec.fillTimeS,
        rec.crownMm,
        rec.settleS,
        rec.columnMm,
        rec.expectedMm,
      ]);
    });
  });
});
