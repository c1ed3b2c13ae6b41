import { describe, expect, it } from 'vitest';
import {
  area,
  areaBelow,
  bounds,
  contains,
  distanceToEdges,
  intervalsAt,
  levelForArea,
  rotate,
  selfIntersects,
  signedArea,
} from '../../src/geometry/polygon';
import {
  applyPose,
  CONE_BOTTOM,
  drainAt,
  floorWidth,
  inversePose,
  presetOutline,
  shapeJson,
  worldOutline,
} from '../../src/geometry/presets';
import type { ShapeParams } from '../../src/geometry/presets';
import type { ContainerKind } from '../../src/params';

const KINDS: ContainerKind[] = ['rect', 'cylinder', 'cone', 'ramp'];
const W = 0.3;
const H = 0.4;
const shape = (container: ContainerKind, extra: Partial<ShapeParams> = {}): ShapeParams => ({
  container,
  width: W,
  height: H,
  rampLength: 0.25,
  rampAngle: 40,
  ...extra,
});
const outline = (container: ContainerKind): ReturnType<typeof presetOutline> =>
  presetOutline(shapeJson(shape(container)));

describe('container presets', () => {
  it.each(KINDS)('%s is a simple counter-clockwise outline centred on its bounding box', (kind) => {
    const o = outline(kind);
    expect(selfIntersects(o)).toBe(false);
    expect(signedArea(o)).toBeGreaterThan(0);
    const b = bounds(o);
    expect(b.minX).toBeCloseTo(-W / 2, 12);
    expect(b.maxX).toBeCloseTo(W / 2, 12);
    expect(b.minY).toBeCloseTo(-H / 2, 12);
    expect(b.maxY).toBeCloseTo(H / 2, 12);
  });

  it.each(KINDS)('%s ends with the lid, from the top right corner to the top left', (kind) => {
    const o = outline(kind);
    expect(o.at(-2)).toEqual([W / 2, H / 2]);
    expect(o.at(-1)).toEqual([-W / 2, H / 2]);
  });

  it('have the areas of their shapes', () => {
    expect(area(outline('rect'))).toBeCloseTo(W * H, 12);
    // Trapezoid: mean width × height.
    expect(area(outline('cone'))).toBeCloseTo(0.5 * (W + CONE_BOTTOM * W) * H, 7);
    // Half disc of radius W/2 under a W × (H − W/2) box; the polygon is
    // inscribed, so a little under.
    const r = W / 2;
    const round = (Math.PI * r * r) / 2 + W * (H - r);
    const cyl = area(outline('cylinder'));
    expect(cyl).toBeLessThan(round);
    expect(cyl).toBeGreaterThan(round * 0.995);
    // Box less the triangle under the ramp: ½ L cos θ · L sin θ.
    const t = (40 * Math.PI) / 180;
    expect(area(outline('ramp'))).toBeCloseTo(W * H - 0.5 * 0.25 * Math.cos(t) * 0.25 * Math.sin(t), 12);
  });

  it('put the ramp where its length and angle say', () => {
    const o = presetOutline(shapeJson(shape('ramp', { rampLength: 0.2, rampAngle: 30 })));
    const [top, foot] = o;
    expect(top?.[0]).toBeCloseTo(-W / 2, 12);
    expect(top?.[1]).toBeCloseTo(-H / 2 + 0.2 * Math.sin(Math.PI / 6), 12);
    expect(foot?.[0]).toBeCloseTo(-W / 2 + 0.2 * Math.cos(Math.PI / 6), 12);
    expect(foot?.[1]).toBeCloseTo(-H / 2, 12);
  });

  it.each(KINDS)('%s: the drain is on the floor, which is as wide as it says', (kind) => {
    const s = shapeJson(shape(kind));
    const o = presetOutline(s);
    const at = drainAt(s);
    expect(distanceToEdges(o, at)).toBeLessThan(1e-6);
    expect(at[1]).toBeCloseTo(-H / 2, 6);
    // The floor is the part of the outline at the lowest y.
    const [floor] = intervalsAt(o, -H / 2 + 1e-9);
    expect(floor).toBeDefined();
    const [x0, x1] = floor ?? [NaN, NaN];
    if (kind === 'cylinder') {
      expect(x1 - x0).toBeLessThan(0.01); // round: a point
    } else {
      expect(x1 - x0).toBeCloseTo(floorWidth(s), 6);
      expect(at[0]).toBeGreaterThan(x0);
      expect(at[0]).toBeLessThan(x1);
    }
  });

  it('poses: world = position + R(tilt)·(scale·local), and back', () => {
    const pose = { x: 0.1, y: 0.2, tilt: 30, scale: 1.5 };
    const p = applyPose(pose, [0.1, 0]);
    expect(p[0]).toBeCloseTo(0.1 + 1.5 * 0.1 * Math.cos(Math.PI / 6), 12);
    expect(p[1]).toBeCloseTo(0.2 + 1.5 * 0.1 * Math.sin(Math.PI / 6), 12);
    const back = inversePose(pose, p);
    expect(back[0]).toBeCloseTo(0.1, 12);
    expect(back[1]).toBeCloseTo(0, 12);
    for (const kind of KINDS) {
      const o = outline(kind);
      const t = worldOutline(o, pose);
      expect(area(t)).toBeCloseTo(area(o) * 1.5 * 1.5, 12);
      expect(selfIntersects(t)).toBe(false);
    }
  });
});

describe('levels', () => {
  const box = outline('rect');
  const y0 = -H / 2;

  it('of a box: area / width', () => {
    expect(areaBelow(box, y0 + 0.1)).toBeCloseTo(W * 0.1, 12);
    expect(levelForArea(box, W * 0.123)).toBeCloseTo(y0 + 0.123, 9);
    expect(levelForArea(box, 0)).toBe(y0);
    expect(levelForArea(box, 10)).toBe(H / 2);
  });

  it('of a cone: solves the trapezoid', () => {
    const cone = outline('cone');
    const h = 0.2;
    const wAt = CONE_BOTTOM * W + (W - CONE_BOTTOM * W) * (h / H);
    const a = 0.5 * (CONE_BOTTOM * W + wAt) * h;
    expect(levelForArea(cone, a)).toBeCloseTo(y0 + h, 6);
  });

  it('of a tilted box: the same area up to the level', () => {
    const t = rotate(box, 20);
    const y = levelForArea(t, 0.03);
    expect(areaBelow(t, y)).toBeCloseTo(0.03, 9);
  });

  it('intervals and containment agree', () => {
    const ramp = outline('ramp');
    const [span] = intervalsAt(ramp, y0 + 0.05);
    expect(span).toBeDefined();
    if (span === undefined) return;
    expect(contains(ramp, [span[0] + 1e-6, y0 + 0.05])).toBe(true);
    expect(contains(ramp, [span[0] - 1e-6, y0 + 0.05])).toBe(false);
    expect(span[1]).toBeCloseTo(W / 2, 12);
  });
});
