import { describe, expect, it } from 'vitest';
import { clipTransform, cssToWorld, fitView, worldToCss } from '../../src/renderer/view';

const box = { minX: -0.15, minY: 0, maxX: 0.15, maxY: 0.4 };

describe('view', () => {
  it('fits the container with a margin and keeps its aspect ratio', () => {
    const v = fitView(box, 800, 500);
    const [x0, y0] = worldToCss(v, [box.minX, box.minY]);
    const [x1, y1] = worldToCss(v, [box.maxX, box.maxY]);
    // Height-limited: the container spans the height less the margins.
    expect(y0 - y1).toBeCloseTo(500 - 2 * 0.06 * 500, 6);
    expect((x1 - x0) / (y0 - y1)).toBeCloseTo(0.3 / 0.4, 9);
    expect(0.5 * (x0 + x1)).toBeCloseTo(400, 9); // centred
    expect(y1).toBeLessThan(y0); // world y up is screen y down
  });

  it('round-trips world and CSS pixels', () => {
    const v = fitView(box, 640, 480);
    const [x, y] = cssToWorld(v, worldToCss(v, [0.1234, 0.321]));
    expect(x).toBeCloseTo(0.1234, 12);
    expect(y).toBeCloseTo(0.321, 12);
  });

  it('gives the shaders the same mapping in clip space', () => {
    const v = fitView(box, 640, 480);
    const t = clipTransform(v);
    const p: [number, number] = [0.05, 0.3];
    const [px, py] = worldToCss(v, p);
    expect(p[0] * t.scale[0] + t.offset[0]).toBeCloseTo((px / 640) * 2 - 1, 12);
    expect(p[1] * t.scale[1] + t.offset[1]).toBeCloseTo(1 - (py / 480) * 2, 12);
  });
});
