import { describe, expect, it } from 'vitest';
import { wallBand } from '../../src/renderer/renderer';
import type { Point } from '../../src/geometry/polygon';

/** Is p inside one of the triangles (x, y per vertex)? */
function covered(tris: Float32Array, [px, py]: Point): boolean {
  for (let k = 0; k + 5 < tris.length; k += 6) {
    const [ax, ay, bx, by, cx, cy] = Array.from(tris.subarray(k, k + 6)) as [number, number, number, number, number, number];
    const d1 = (px - bx) * (ay - by) - (ax - bx) * (py - by);
    const d2 = (px - cx) * (by - cy) - (bx - cx) * (py - cy);
    const d3 = (px - ax) * (cy - ay) - (cx - ax) * (py - ay);
    const neg = d1 < 0 || d2 < 0 || d3 < 0;
    const pos = d1 > 0 || d2 > 0 || d3 > 0;
    if (!(neg && pos)) return true;
  }
  return false;
}

describe('the wall band the liquid surface is masked with', () => {
  // A 1 m box, counter-clockwise (fluid on the left of each wall), with a
  // drain from x = 0.4 to 0.6 cut out of its floor.
  const walls = new Float32Array([0, 0, 0.4, 0, 0.6, 0, 1, 0, 1, 0, 1, 1, 1, 1, 0, 1, 0, 1, 0, 0]);
  const band = wallBand(walls, 0.1);

  it('covers the outer side of every wall and its corners', () => {
    expect(covered(band, [0.2, -0.05])).toBe(true);
    expect(covered(band, [0.8, -0.05])).toBe(true);
    expect(covered(band, [1.05, 0.5])).toBe(true);
    expect(covered(band, [0.5, 1.05])).toBe(true);
    expect(covered(band, [-0.05, 0.5])).toBe(true);
    // The corner wedges.
    expect(covered(band, [1.03, -0.03])).toBe(true);
    expect(covered(band, [-0.03, 1.03])).toBe(true);
  });

  it('leaves the inside, the drain and what is past the band uncovered', () => {
    expect(covered(band, [0.5, 0.5])).toBe(false);
    expect(covered(band, [0.05, 0.05])).toBe(false);
    // Liquid falling out through the drain stays visible.
    expect(covered(band, [0.5, -0.05])).toBe(false);
    expect(covered(band, [0.5, -0.5])).toBe(false);
    expect(covered(band, [0.2, -0.15])).toBe(false);
  });
});
