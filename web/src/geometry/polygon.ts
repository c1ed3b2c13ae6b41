// Plane geometry on simple polygons (container outlines), in metres.

export type Point = readonly [number, number];
export type Polygon = readonly Point[];

/** Vertex i, wrapping around (the outline is closed). */
export function at(poly: Polygon, i: number): Point {
  const n = poly.length;
  const p = poly[((i % n) + n) % n];
  if (p === undefined) throw new Error('empty polygon');
  return p;
}

/** Shoelace formula: positive for counter-clockwise vertices. */
export function signedArea(poly: Polygon): number {
  let a = 0;
  for (let i = 0; i < poly.length; i++) {
    const [px, py] = at(poly, i);
    const [qx, qy] = at(poly, i + 1);
    a += px * qy - qx * py;
  }
  return 0.5 * a;
}

export function area(poly: Polygon): number {
  return Math.abs(signedArea(poly));
}

export function centroid(poly: Polygon): Point {
  let cx = 0;
  let cy = 0;
  const a = signedArea(poly);
  for (let i = 0; i < poly.length; i++) {
    const [px, py] = at(poly, i);
    const [qx, qy] = at(poly, i + 1);
    const c = px * qy - qx * py;
    cx += (px + qx) * c;
    cy += (py + qy) * c;
  }
  return [cx / (6 * a), cy / (6 * a)];
}

export interface Bounds {
  minX: number;
  minY: number;
  maxX: number;
  maxY: number;
}

export function bounds(poly: Polygon): Bounds {
  let minX = Infinity;
  let minY = Infinity;
  let maxX = -Infinity;
  let maxY = -Infinity;
  for (const [x, y] of poly) {
    minX = Math.min(minX, x);
    minY = Math.min(minY, y);
    maxX = Math.max(maxX, x);
    maxY = Math.max(maxY, y);
  }
  return { minX, minY, maxX, maxY };
}

export function rotatePoint(p: Point, degrees: number, about: Point = [0, 0]): Point {
  const t = (degrees * Math.PI) / 180;
  const c = Math.cos(t);
  const s = Math.sin(t);
  const dx = p[0] - about[0];
  const dy = p[1] - about[1];
  return [about[0] + c * dx - s * dy, about[1] + s * dx + c * dy];
}

/** Rotates by `degrees` counter-clockwise about `about`. */
export function rotate(poly: Polygon, degrees: number, about: Point = [0, 0]): Point[] {
  return poly.map((p) => rotatePoint(p, degrees, about));
}

/** Even-odd rule. */
export function contains(poly: Polygon, [x, y]: Point): boolean {
  let inside = false;
  for (let i = 0; i < poly.length; i++) {
    const [ax, ay] = at(poly, i);
    const [bx, by] = at(poly, i - 1);
    if (ay > y !== by > y && x < ((bx - ax) * (y - ay)) / (by - ay) + ax) inside = !inside;
  }
  return inside;
}

/** Distance from `p` to the outline's nearest edge. */
export function distanceToEdges(poly: Polygon, [x, y]: Point): number {
  let best = Infinity;
  for (let i = 0; i < poly.length; i++) {
    const [ax, ay] = at(poly, i);
    const [bx, by] = at(poly, i + 1);
    const ex = bx - ax;
    const ey = by - ay;
    const t = Math.min(1, Math.max(0, ((x - ax) * ex + (y - ay) * ey) / (ex * ex + ey * ey)));
    best = Math.min(best, Math.hypot(x - (ax + t * ex), y - (ay + t * ey)));
  }
  return best;
}

/**
 * Where the horizontal line at height y is inside the polygon: sorted,
 * disjoint [from, to] intervals of x.
 */
export function intervalsAt(poly: Polygon, y: number): [number, number][] {
  const xs: number[] = [];
  for (let i = 0; i < poly.length; i++) {
    const [ax, ay] = at(poly, i);
    const [bx, by] = at(poly, i + 1);
    // Half-open rule: a vertex exactly on the line is counted once.
    if (ay > y !== by > y) xs.push(ax + ((y - ay) * (bx - ax)) / (by - ay));
  }
  xs.sort((a, b) => a - b);
  const out: [number, number][] = [];
  for (let k = 0; k + 1 < xs.length; k += 2) {
    const a = xs[k];
    const b = xs[k + 1];
    if (a !== undefined && b !== undefined) out.push([a, b]);
  }
  return out;
}

/** Intersection of two sorted interval lists. */
export function intersectIntervals(
  a: readonly [number, number][],
  b: readonly [number, number][],
): [number, number][] {
  const out: [number, number][] = [];
  for (const [a0, a1] of a) {
    for (const [b0, b1] of b) {
      const lo = Math.max(a0, b0);
      const hi = Math.min(a1, b1);
      if (hi > lo) out.push([lo, hi]);
    }
  }
  return out.sort((p, q) => p[0] - q[0]);
}

/** The part of the polygon below height y (Sutherland–Hodgman, one plane). */
export function clipBelow(poly: Polygon, y: number): Point[] {
  const out: Point[] = [];
  for (let i = 0; i < poly.length; i++) {
    const p = at(poly, i);
    const q = at(poly, i + 1);
    const pIn = p[1] <= y;
    const qIn = q[1] <= y;
    if (pIn) out.push(p);
    if (pIn !== qIn) {
      const t = (y - p[1]) / (q[1] - p[1]);
      out.push([p[0] + t * (q[0] - p[0]), y]);
    }
  }
  return out;
}

/** Area of the polygon below height y, m². */
export function areaBelow(poly: Polygon, y: number): number {
  const c = clipBelow(poly, y);
  return c.length < 3 ? 0 : area(c);
}

/**
 * The height at which the polygon holds `liquidArea` below it: the level
 * that much liquid settles to. Clamped to the polygon's vertical extent.
 */
export function levelForArea(poly: Polygon, liquidArea: number): number {
  const b = bounds(poly);
  if (liquidArea <= 0) return b.minY;
  if (liquidArea >= area(poly)) return b.maxY;
  let lo = b.minY;
  let hi = b.maxY;
  // areaBelow is monotonic in y: bisect to well below a particle spacing.
  for (let k = 0; k < 60; k++) {
    const mid = 0.5 * (lo + hi);
    if (areaBelow(poly, mid) < liquidArea) lo = mid;
    else hi = mid;
  }
  return 0.5 * (lo + hi);
}

/** Do any two non-adjacent edges cross? (Outlines must be simple.) */
export function selfIntersects(poly: Polygon): boolean {
  const n = poly.length;
  const cross = (o: Point, a: Point, b: Point): number =>
    (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
  for (let i = 0; i < n; i++) {
    for (let j = i + 1; j < n; j++) {
      if (j === i + 1 || (i === 0 && j === n - 1)) continue;
      const a = at(poly, i);
      const b = at(poly, i + 1);
      const c = at(poly, j);
      const d = at(poly, j + 1);
      const d1 = cross(a, b, c);
      const d2 = cross(a, b, d);
      const d3 = cross(c, d, a);
      const d4 = cross(c, d, b);
      if (d1 * d2 <= 0 && d3 * d4 <= 0) return true;
    }
  }
  return false;
}
