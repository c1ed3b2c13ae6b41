import { describe, expect, it } from 'vitest';
import { bodyDensity, defaults, MATERIAL_DENSITY, PARAMS, parseNumber, PLANK_ASPECT, withText } from '../../src/params';
import { BODY_FLOATS, isToWorker } from '../../src/protocol';
import type { BodyShape } from '../../src/protocol';
import { bodyAt, bodyDrop, bodyOutline, narrowest, readBodies, toBodyFrame } from '../../src/bodies';
import { bodyReadouts } from '../../src/ui/bodies';
import { fromQuery, toQuery } from '../../src/url';

/** A 0.1 m × 0.05 m box's outline in its own frame (counter-clockwise). */
const box = new Float32Array([-0.05, -0.025, 0.05, -0.025, 0.05, 0.025, -0.05, 0.025]);

function states(...bodies: number[][]): Float32Array {
  const out = new Float32Array(bodies.length * BODY_FLOATS);
  bodies.forEach((b, k) => {
    out.set(b, k * BODY_FLOATS);
  });
  return out;
}

describe('body parameters', () => {
  it('has the materials of the issue and the engine density range', () => {
    expect(MATERIAL_DENSITY).toEqual({ wood: 600, ice: 920, aluminium: 2700 });
    expect(PARAMS.bodyMaterial.options.map((o) => o.value)).toEqual(['wood', 'ice', 'aluminium', 'custom']);
    // BodyDef::validate: density in [1, 20000] kg/m³.
    expect([PARAMS.bodyDensity.min, PARAMS.bodyDensity.max, PARAMS.bodyDensity.unit]).toEqual([1, 20000, 'kg/m³']);
    expect(PARAMS.bodyShape.options.map((o) => o.value)).toEqual(['box', 'ball', 'plank', 'boat']);
    expect(PARAMS.tool.options.map((o) => o.value)).toEqual(['burst', 'explode', 'drop']);
    // Clicks keep making bursts unless the tool is switched.
    expect(defaults().tool).toBe('burst');
  });

  it('changes only what the next click does, never the world', () => {
    for (const id of ['tool', 'blast', 'bodyShape', 'bodySize', 'bodyMaterial', 'bodyDensity'] as const) {
      expect(PARAMS[id].effect, id).toBe('tool');
    }
  });

  it('takes the density from the material, or the custom one', () => {
    const d = defaults();
    expect(bodyDensity({ ...d, bodyMaterial: 'wood', bodyDensity: 5000 })).toBe(600);
    expect(bodyDensity({ ...d, bodyMaterial: 'ice' })).toBe(920);
    expect(bodyDensity({ ...d, bodyMaterial: 'aluminium' })).toBe(2700);
    expect(bodyDensity({ ...d, bodyMaterial: 'custom', bodyDensity: 1200 })).toBe(1200);
  });

  it('refuses a custom density outside the engine range, with the range named', () => {
    const r = parseNumber(PARAMS.bodyDensity, '25000');
    expect(r.ok).toBe(false);
    if (!r.ok) expect(r.message).toMatch(/25000 kg\/m³ is out of range 1–20000 kg\/m³/);
    expect(parseNumber(PARAMS.bodyDensity, '0.5').ok).toBe(false);
    expect(parseNumber(PARAMS.bodyDensity, '1').ok).toBe(true);
    expect(withText(defaults(), 'bodySize', '-0.1').ok).toBe(false);
    expect(withText(defaults(), 'bodyMaterial', 'gold').ok).toBe(false);
  });

  it('round-trips through the URL', () => {
    const p = { ...defaults(), tool: 'drop' as const, bodyShape: 'plank' as const, bodySize: 0.12, bodyMaterial: 'custom' as const, bodyDensity: 1500 };
    const q = toQuery(p);
    expect(q).toContain('tool=drop');
    expect(q).toContain('bodyShape=plank');
    const back = fromQuery(q);
    expect(back.errors).toEqual([]);
    expect(back.params).toEqual(p);
  });
});

describe('the explosion tool', () => {
  it('takes an impulse within the engine range, shown only with the tool', () => {
    // World::explode: impulse in (0, 10⁴] N·s/m.
    expect([PARAMS.blast.min, PARAMS.blast.max, PARAMS.blast.unit]).toEqual([0.1, 20, 'N·s/m']);
    expect(PARAMS.blast.appliesTo?.({ ...defaults(), tool: 'explode' })).toBe(true);
    expect(PARAMS.blast.appliesTo?.(defaults())).toBe(false);
    const r = parseNumber(PARAMS.blast, '50');
    expect(r.ok).toBe(false);
    if (!r.ok) expect(r.message).toMatch(/50 N·s\/m is out of range 0\.1–20 N·s\/m/);
    expect(parseNumber(PARAMS.blast, 'NaN').ok).toBe(false);
  });

  it('round-trips through the URL', () => {
    const p = { ...defaults(), tool: 'explode' as const, blast: 5 };
    const q = toQuery(p);
    expect(q).toContain('tool=explode');
    expect(q).toContain('blast=5');
    const back = fromQuery(q);
    expect(back.errors).toEqual([]);
    expect(back.params).toEqual(p);
  });
});

describe('the body a drop makes', () => {
  const d = defaults();
  it('is a square box, a ball of that diameter, or a 4:1 plank', () => {
    expect(bodyDrop({ ...d, bodyShape: 'box', bodySize: 0.08 }, [0.1, 0.3]).shape).toEqual({
      box: { width: 0.08, height: 0.08 },
    });
    expect(bodyDrop({ ...d, bodyShape: 'ball', bodySize: 0.08 }, [0.1, 0.3]).shape).toEqual({ ball: { radius: 0.04 } });
    const plank = bodyDrop({ ...d, bodyShape: 'plank', bodySize: 0.2 }, [0.1, 0.3]).shape;
    expect(plank).toEqual({ box: { width: 0.2, height: 0.2 / PLANK_ASPECT } });
    expect(narrowest(plank)).toBeCloseTo(0.05, 12);
    expect(narrowest({ ball: { radius: 0.03 } })).toBeCloseTo(0.06, 12);
  });

  it('is a boat: a U-shaped hull, counter-clockwise, with walls an eighth of its length thick', () => {
    const boat = bodyDrop({ ...d, bodyShape: 'boat', bodySize: 0.4 }, [0.1, 0.3]);
    expect('polygon' in boat.shape).toBe(true);
    const v = 'polygon' in boat.shape ? boat.shape.polygon.vertices : [];
    expect(v).toHaveLength(8);
    // Shoelace: outer 0.4 × 0.16 less the hold 0.3 × 0.11, positive (CCW).
    let area = 0;
    v.forEach((p, i) => {
      const q = v[(i + 1) % v.length] ?? p;
      area += 0.5 * (p[0] * q[1] - q[0] * p[1]);
    });
    expect(area).toBeCloseTo(0.4 * 0.16 - 0.3 * 0.11, 12);
    expect(narrowest(boat.shape)).toBeCloseTo(0.05, 12);
    expect(isToWorker({ type: 'dropBody', requestId: 2, body: boat })).toBe(true);
    // A malformed polygon is not a valid message.
    const bad = { ...boat, shape: { polygon: { vertices: [[0, 0], [1]] } } };
    expect(isToWorker({ type: 'dropBody', requestId: 3, body: bad })).toBe(false);
  });

  it('is where the click was, with the material and its density, and a valid message', () => {
    const b = bodyDrop({ ...d, bodyMaterial: 'aluminium' }, [-0.05, 0.31]);
    expect(b.position).toEqual([-0.05, 0.31]);
    expect([b.material, b.density]).toEqual(['aluminium', 2700]);
    expect(isToWorker({ type: 'dropBody', requestId: 1, body: b })).toBe(true);
  });
});

describe('body states from a frame', () => {
  const shapes: BodyShape[] = [
    { outline: box, density: 600, material: 'wood' },
    { outline: box, density: 2700, material: 'aluminium' },
  ];

  it('reads BODY_FLOATS per body in the order of the list', () => {
    const s = states([0.1, 0.2, 0.5, 1, 2, 3, 0.6, 29.4, -0.5, 0.25], [0, 0.03, 0, 0, 0, 0, 1, 40, 0, 0]);
    const b = readBodies(shapes, s);
    expect(b).toHaveLength(2);
    expect(b[0]).toMatchObject({ index: 0, angle: 0.5, vx: 1, vy: 2, omega: 3, density: 600, material: 'wood' });
    expect(b[0]?.x).toBeCloseTo(0.1, 6);
    expect(b[0]?.submerged).toBeCloseTo(0.6, 6);
    expect(b[0]?.buoyancy).toBeCloseTo(29.4, 4);
    expect(b[0]?.dragX).toBeCloseTo(-0.5, 6);
    expect(b[1]).toMatchObject({ index: 1, material: 'aluminium', submerged: 1 });
  });

  it('leaves out bodies one list has and the other not yet', () => {
    expect(readBodies(shapes, states([0, 0, 0, 0, 0, 0, 0, 0, 0, 0]))).toHaveLength(1);
    expect(readBodies(shapes.slice(0, 1), states(new Array<number>(10).fill(0), new Array<number>(10).fill(0)))).toHaveLength(1);
    expect(readBodies([], new Float32Array(0))).toEqual([]);
  });

  it('places the outline at the pose and finds the body under a point', () => {
    const [b] = readBodies(shapes.slice(0, 1), states([1, 2, Math.PI / 2, 0, 0, 0, 0, 0, 0, 0]));
    if (b === undefined) throw new Error('no body');
    const o = bodyOutline(box, b);
    // Turned a quarter: the local (0.05, −0.025) corner is at (1.025, 2.05).
    expect(o[1]?.[0]).toBeCloseTo(1.025, 6);
    expect(o[1]?.[1]).toBeCloseTo(2.05, 6);
    // 0.04 m above the centre is inside the turned box (it is 0.1 m tall
    // now), 0.04 m to the side is not (0.05 m wide).
    expect(bodyAt(shapes, [b], [1, 2.04])?.index).toBe(0);
    expect(bodyAt(shapes, [b], [1.04, 2])).toBeNull();
    const local = toBodyFrame(b, [1, 2.04]);
    expect(local[0]).toBeCloseTo(0.04, 6);
    expect(local[1]).toBeCloseTo(0, 6);
  });

  it('picks the topmost (last drawn) of overlapping bodies', () => {
    const s = states([0, 0, 0, 0, 0, 0, 0, 0, 0, 0], [0.02, 0, 0, 0, 0, 0, 0, 0, 0, 0]);
    const b = readBodies(shapes, s);
    expect(bodyAt(shapes, b, [0.01, 0])?.index).toBe(1);
    expect(bodyAt(shapes, b, [-0.04, 0])?.index).toBe(0);
  });
});

describe('body readouts', () => {
  it('gives every value with its unit', () => {
    const [b] = readBodies(
      [{ outline: box, density: 920, material: 'ice' }],
      states([0, 0, 0, 0.3, -0.4, 0, 0.915, 45.1, 0.3, -0.4]),
    );
    if (b === undefined) throw new Error('no body');
    const r = bodyReadouts(b);
    expect(r.body).toBe('#1 ice');
    expect(r.density).toBe('920 kg/m³');
    expect(r.submerged).toBe('92 %');
    expect(r.buoyancy).toBe('45.10 N/m');
    expect(r.drag).toBe('0.50 N/m (0.30, -0.40)');
    expect(r.speed).toBe('0.500 m/s');
    expect(bodyReadouts({ ...b, density: null }).density).toBe('–');
    expect(bodyReadouts({ ...b, density: 2700 }).density).toBe('2,700 kg/m³');
  });
});
