import { describe, expect, it } from 'vitest';
import {
  area,
  areaBelow,
  bounds,
  contains,
  intervalsAt,
  levelForArea,
  rotate,
  selfIntersects,
  signedArea,
} from '../../src/geometry/polygon';
import { CONE_BOTTOM, RAMP_FOOT, RAMP_TOP, vesselOutline } from '../../src/geometry/presets';
import type { ContainerKind } from '../../src/params';

const KINDS: ContainerKind[] = ['rect', 'cylinder', 'cone', 'ramp'];
const W = 0.3;
const H = 0.4;

describe('container presets', () => {
  it.each(KINDS)('%s is a simple counter-clockwise outline of the given size', (kind) => {
    const o = vesselOutline(kind, W, H);
    expect(selfIntersects(o)).toBe(false);
    expect(signedArea(o)).toBeGreaterThan(0);
    const b = bounds(o);
    expect(b.minX).toBeCloseTo(-W / 2, 12);
    expect(b.maxX).toBeCloseTo(W / 2, 12);
    expect(b.minY).toBeCloseTo(0, 12);
    expect(b.maxY).toBeCloseTo(H, 12);
  });

  it('have the areas of their shapes', () => {
    expect(area(vesselOutline('rect', W, H))).toBeCloseTo(W * H, 12);
    // Trapezoid: mean width × height.
    expect(area(vesselOutline('cone', W, H))).toBeCloseTo(0.5 * (W + CONE_BOTTOM * W) * H, 12);
    // Half disc of radius W/2 under a W × (H − W/2) box; the polygon is
    // inscribed, so a little under.
    const r = W / 2;
    const round = (Math.PI * r * r) / 2 + W * (H - r);
    const cyl = area(vesselOutline('cylinder', W, H));
    expect(cyl).toBeLessThan(round);
    expect(cyl).toBeGreaterThan(round * 0.995);
    // Box less the triangle under the ramp.
    const ramp = W * H - 0.5 * (0.5 + RAMP_FOOT) * W * RAMP_TOP * H;
    expect(area(vesselOutline('ramp', W, H))).toBeCloseTo(ramp, 12);
  });

  it('tilt keeps the area and the shape', () => {
    for (const kind of KINDS) {
      const o = vesselOutline(kind, W, H);
      const t = rotate(o, 25);
      expect(area(t)).toBeCloseTo(area(o), 12);
      expect(selfIntersects(t)).toBe(false);
    }
  });
});

describe('levels', () => {
  const box = vesselOutline('rect', W, H);

  it('of a box: area / width', () => {
    expect(areaBelow(box, 0.1)).toBeCloseTo(W * 0.1, 12);
    expect(levelForArea(box, W * 0.123)).toBeCloseTo(0.123, 9);
    expect(levelForArea(box, 0)).toBe(0);
    expect(levelForArea(box, 10)).toBe(H);
  });

  it('of a cone: solves the trapezoid', () => {
    const cone = vesselOutline('cone', W, H);
    const h = 0.2;
    const wAt = CONE_BOTTOM * W + (W - CONE_BOTTOM * W) * (h / H);
    const a = 0.5 * (CONE_BOTTOM * W + wAt) * h;
    expect(levelForArea(cone, a)).toBeCloseTo(h, 9);
  });

  it('of a tilted box: the same area up to the level', () => {
    const t = rotate(box, 20);
    const y = levelForArea(t, 0.03);
    expect(areaBelow(t, y)).toBeCloseTo(0.03, 9);
  });

  it('intervals and containment agree', () => {
    const ramp = vesselOutline('ramp', W, H);
    const [span] = intervalsAt(ramp, 0.05);
    expect(span).toBeDefined();
    if (span === undefined) return;
    expect(contains(ramp, [span[0] + 1e-6, 0.05])).toBe(true);
    expect(contains(ramp, [span[0] - 1e-6, 0.05])).toBe(false);
    expect(span[1]).toBeCloseTo(W / 2, 12);
  });
});
