import { describe, expect, it } from 'vitest';
import {
  CONTAINER_DEPTH,
  DRAIN_CD,
  drainLevel,
  drainTime,
  freeFallSpeed,
  hydrostaticPressure,
  litres,
  orificeFlow,
  torricelliSpeed,
} from '../../src/physics/theory';
import { DrainRun } from '../../src/physics/torricelli';
import type { DrainSample } from '../../src/physics/torricelli';
import { fillReading } from '../../src/physics/fill';
import { layout } from '../../src/scene';
import { defaults } from '../../src/params';
import { worldOutline } from '../../src/geometry/presets';

describe('hydraulics', () => {
  it('hydrostatic pressure of 0.2 m of water is 1962 Pa', () => {
    expect(hydrostaticPressure(1000, 9.81, 0.2)).toBeCloseTo(1962, 9);
    expect(hydrostaticPressure(1000, 9.81, -1)).toBe(0);
  });

  it('Torricelli and the slot law', () => {
    expect(torricelliSpeed(9.81, 0.5)).toBeCloseTo(Math.sqrt(9.81), 12);
    // A 4 cm slot under 0.5 m of water: 0.61 × 0.04 × √(2g·0.5) m²/s.
    expect(orificeFlow(0.61, 0.04, 9.81, 0.5)).toBeCloseTo(0.61 * 0.04 * Math.sqrt(9.81), 12);
    expect(DRAIN_CD).toBe(0.61);
  });

  it('the 2D draining law empties the tank at its drain time and satisfies W dh/dt = −Q', () => {
    const [tank, cd, slot, g, h0] = [0.3, 0.61, 0.04, 9.81, 0.3];
    const t = drainTime(tank, cd, slot, g, h0);
    // T = (W/(C_d w))·√(2h₀/g)
    expect(t).toBeCloseTo((0.3 / (0.61 * 0.04)) * Math.sqrt(0.6 / 9.81), 12);
    expect(drainLevel(tank, cd, slot, g, h0, 0)).toBeCloseTo(h0, 12);
    expect(drainLevel(tank, cd, slot, g, h0, t)).toBeCloseTo(0, 12);
    expect(drainLevel(tank, cd, slot, g, h0, 2 * t)).toBe(0);
    // h(t) = (√h₀ − C_d (w/W) √(g/2) t)², written out.
    const k = cd * (slot / tank) * Math.sqrt(g / 2);
    expect(drainLevel(tank, cd, slot, g, h0, 0.7)).toBeCloseTo((Math.sqrt(h0) - k * 0.7) ** 2, 12);
    const tm = 0.5 * t;
    const e = 1e-4;
    const dhdt = (drainLevel(tank, cd, slot, g, h0, tm + e) - drainLevel(tank, cd, slot, g, h0, tm - e)) / (2 * e);
    expect(tank * dhdt).toBeCloseTo(-orificeFlow(cd, slot, g, drainLevel(tank, cd, slot, g, h0, tm)), 8);
  });

  it('free fall from the nozzle', () => {
    expect(freeFallSpeed(0, 9.81, 0.2)).toBeCloseTo(Math.sqrt(2 * 9.81 * 0.2), 12);
    expect(freeFallSpeed(1, 9.81, 0)).toBe(1);
  });

  it('litres of a slice CONTAINER_DEPTH deep', () => {
    expect(CONTAINER_DEPTH).toBe(0.2);
    expect(litres(0.03)).toBeCloseTo(6, 12); // 0.3 m × 0.1 m × 0.2 m
  });
});

describe('live draining run (DrainRun)', () => {
  const base: DrainSample = { time: 1, open: true, applies: true, level: 0.25, slot: 0.04, tank: 0.3, g: 9.81 };

  it('starts from the level at the moment the drain opens', () => {
    const run = new DrainRun();
    expect(run.update({ ...base, open: false })).toBeNull();
    const first = run.update(base);
    expect(first).toMatchObject({ t0: 1, h0: 0.25, level: 0.25 });
    expect(first?.outflow).toBeCloseTo(orificeFlow(0.61, 0.04, 9.81, 0.25), 12);
    expect(first?.emptyAt).toBeCloseTo(1 + drainTime(0.3, 0.61, 0.04, 9.81, 0.25), 12);
    // Later samples follow the law from (t₀, h₀), whatever level is measured.
    const later = run.update({ ...base, time: 1.5, level: 0.1 });
    expect(later?.h0).toBe(0.25);
    expect(later?.level).toBeCloseTo(drainLevel(0.3, 0.61, 0.04, 9.81, 0.25, 0.5), 12);
  });

  it('ends when the drain closes, the law stops applying, or time goes back', () => {
    const run = new DrainRun();
    run.update(base);
    expect(run.update({ ...base, time: 1.2, open: false })).toBeNull();
    // Reopened: a new run from the level then.
    expect(run.update({ ...base, time: 1.4, level: 0.2 })).toMatchObject({ t0: 1.4, h0: 0.2 });
    expect(run.update({ ...base, time: 1.5, applies: false })).toBeNull();
    expect(run.update({ ...base, time: 1.6, level: 0.18 })).toMatchObject({ t0: 1.6, h0: 0.18 });
    // A reset: time went back.
    expect(run.update({ ...base, time: 0.1, level: 0.3 })).toMatchObject({ t0: 0.1, h0: 0.3 });
    // The slot changed width: a new run.
    expect(run.update({ ...base, time: 0.3, level: 0.28, slot: 0.06 })).toMatchObject({ t0: 0.3, h0: 0.28 });
  });

  it('needs liquid to start', () => {
    const run = new DrainRun();
    expect(run.update({ ...base, level: null })).toBeNull();
    expect(run.update({ ...base, time: 1.1, level: 0.05 })).toMatchObject({ t0: 1.1, h0: 0.05 });
  });
});

describe('fill reading', () => {
  it('turns the engine fill level and volume into world level, percent and litres', () => {
    const l = layout(defaults()); // 0.3 m × 0.4 m box standing on y = 0
    const f = fillReading(l.outline, 0.1, 0.03);
    expect(f.level).toBeCloseTo(0.1, 12);
    expect(f.height).toBe(0.1);
    expect(f.percent).toBeCloseTo(25, 9);
    // 0.3 m × 0.1 m × 0.2 m deep = 6 L.
    expect(f.litres).toBeCloseTo(6, 9);
    // Tilted 90°: the box lies on its side, 0.3 m tall, its lowest point
    // 0.05 m below the centre's 0.2 m.
    const side = worldOutline(l.local, { ...l.pose, tilt: 90 });
    const g = fillReading(side, 0.1, 0.04);
    expect(g.level).toBeCloseTo(0.05 + 0.1, 9);
    expect(g.percent).toBeCloseTo(100 / 3, 6);
    expect(fillReading(l.outline, null, 0).height).toBe(0);
  });
});
