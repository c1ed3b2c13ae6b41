import { describe, expect, it } from 'vitest';
import {
  circleArea,
  drainLevel,
  drainTime,
  freeFallSpeed,
  hydrostaticPressure,
  orificeFlow,
  torricelliSpeed,
} from '../../src/physics/theory';
import { fillReading } from '../../src/physics/fill';
import { layout } from '../../src/scene';
import { defaults } from '../../src/params';

describe('hydraulics', () => {
  it('hydrostatic pressure of 0.2 m of water is 1962 Pa', () => {
    expect(hydrostaticPressure(1000, 9.81, 0.2)).toBeCloseTo(1962, 9);
    expect(hydrostaticPressure(1000, 9.81, -1)).toBe(0);
  });

  it('Torricelli and the orifice law', () => {
    expect(torricelliSpeed(9.81, 0.5)).toBeCloseTo(Math.sqrt(9.81), 12);
    const a = circleArea(0.01);
    expect(orificeFlow(0.61, a, 9.81, 0.5)).toBeCloseTo(0.61 * a * Math.sqrt(9.81), 12);
  });

  it('the draining law empties the tank at its drain time', () => {
    const [at, cd, ao, g, h0] = [0.06, 0.61, circleArea(0.01), 9.81, 0.3];
    const t = drainTime(at, cd, ao, g, h0);
    expect(drainLevel(at, cd, ao, g, h0, 0)).toBeCloseTo(h0, 12);
    expect(drainLevel(at, cd, ao, g, h0, t)).toBeCloseTo(0, 12);
    // It satisfies A_t dh/dt = −Q(h) in the middle.
    const tm = 0.5 * t;
    const e = 1e-4;
    const dhdt = (drainLevel(at, cd, ao, g, h0, tm + e) - drainLevel(at, cd, ao, g, h0, tm - e)) / (2 * e);
    expect(at * dhdt).toBeCloseTo(-orificeFlow(cd, ao, g, drainLevel(at, cd, ao, g, h0, tm)), 8);
  });

  it('free fall from the nozzle', () => {
    expect(freeFallSpeed(0, 9.81, 0.2)).toBeCloseTo(Math.sqrt(2 * 9.81 * 0.2), 12);
    expect(freeFallSpeed(1, 9.81, 0)).toBe(1);
  });
});

describe('fill reading', () => {
  it('turns particle volume into level, percent and litres', () => {
    const l = layout(defaults()); // 0.3 m × 0.4 m box
    const v = l.spacing * l.spacing;
    const n = Math.round((0.3 * 0.1) / v); // 100 mm of liquid
    const f = fillReading(l, n, v);
    expect(f.height).toBeCloseTo(0.1, 3);
    expect(f.percent).toBeCloseTo(25, 1);
    // 0.3 m × 0.1 m × 0.2 m deep = 6 L.
    expect(f.litres).toBeCloseTo(6, 1);
  });
});
