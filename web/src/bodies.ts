// Rigid bodies on the page's side: the body a drop makes from the
// parameters, the states a frame carries (BODY_FLOATS f32 per body, see
// protocol.ts) read into objects, their outlines in the world for drawing
// and for finding the body under the pointer.

import { BOAT_HEIGHT, BOAT_WALL, bodyDensity, PLANK_ASPECT } from './params';
import type { MaterialKind, Params } from './params';
import { BODY_FLOATS } from './protocol';
import type { BodyDrop, BodyShape, BodyShapeMsg, BodyStateIn } from './protocol';
import { contains } from './geometry/polygon';
import type { Point } from './geometry/polygon';

/** The shape of the next body dropped, m (see PARAMS.bodySize). */
export function bodyShape(p: Params): BodyShapeMsg {
  const s = p.bodySize;
  switch (p.bodyShape) {
    case 'box':
      return { box: { width: s, height: s } };
    case 'ball':
      return { ball: { radius: 0.5 * s } };
    case 'plank':
      return { box: { width: s, height: s / PLANK_ASPECT } };
    case 'boat':
      return { polygon: { vertices: boatHull(s) } };
  }
}

/** A U-shaped hull `length` m long, counter-clockwise about the middle of
 * its bounding box (see BOAT_HEIGHT, BOAT_WALL). */
export function boatHull(length: number): [number, number][] {
  const a = 0.5 * length;
  const b = 0.5 * BOAT_HEIGHT * length;
  const t = BOAT_WALL * length;
  return [
    [-a, -b],
    [a, -b],
    [a, b],
    [a - t, b],
    [a - t, -b + t],
    [-a + t, -b + t],
    [-a + t, b],
    [-a, b],
  ];
}

/** The body a drop at `at` (world, m) makes. */
export function bodyDrop(p: Params, at: Point): BodyDrop {
  return { shape: bodyShape(p), density: bodyDensity(p), position: [at[0], at[1]], material: p.bodyMaterial };
}

/** Narrowest width of a body's shape, m (the engine refuses one under 4
 * particle spacings). */
export function narrowest(s: BodyShapeMsg): number {
  if ('box' in s) return Math.min(s.box.width, s.box.height);
  if ('ball' in s) return 2 * s.ball.radius;
  // The app's only polygon is the boat: its walls are its thinnest part.
  const xs = s.polygon.vertices.map((p) => p[0]);
  return BOAT_WALL * (Math.max(...xs) - Math.min(...xs));
}

/** One body as a frame shows it: its state (centre of mass, m; angle, rad;
 * velocities, m/s and rad/s) and readouts. */
export interface BodyView extends BodyStateIn {
  index: number;
  /** Share of its area under the free surface, 0–1. */
  submerged: number;
  /** The liquid's pressure force along up, N/m. */
  buoyancy: number;
  /** The rest of the liquid's force, N/m. */
  dragX: number;
  dragY: number;
  /** kg/m³, null if the page does not know it. */
  density: number | null;
  material: MaterialKind;
}

/**
 * The bodies of a frame: `states` holds BODY_FLOATS per body in the order
 * of `shapes`. Bodies beyond either list's end (a frame that crossed a
 * drop or clear in flight) are left out.
 */
export function readBodies(shapes: readonly BodyShape[], states: Float32Array): BodyView[] {
  const n = Math.min(shapes.length, Math.floor(states.length / BODY_FLOATS));
  const out: BodyView[] = [];
  for (let k = 0; k < n; k++) {
    const f = (i: number): number => states[k * BODY_FLOATS + i] ?? 0;
    const s = shapes[k];
    if (s === undefined) break;
    out.push({
      index: k,
      x: f(0),
      y: f(1),
      angle: f(2),
      vx: f(3),
      vy: f(4),
      omega: f(5),
      submerged: f(6),
      buoyancy: f(7),
      dragX: f(8),
      dragY: f(9),
      density: s.density,
      material: s.material,
    });
  }
  return out;
}

/** A body's outline (its own frame, x, y pairs) at its pose, world m. */
export function bodyOutline(local: Float32Array, b: Pick<BodyView, 'x' | 'y' | 'angle'>): Point[] {
  const c = Math.cos(b.angle);
  const s = Math.sin(b.angle);
  const out: Point[] = [];
  for (let i = 0; i + 1 < local.length; i += 2) {
    const lx = local[i] ?? 0;
    const ly = local[i + 1] ?? 0;
    out.push([b.x + c * lx - s * ly, b.y + s * lx + c * ly]);
  }
  return out;
}

/** The world point `p` in a body's own frame, m (where a grab holds it). */
export function toBodyFrame(b: Pick<BodyView, 'x' | 'y' | 'angle'>, p: Point): Point {
  const c = Math.cos(b.angle);
  const s = Math.sin(b.angle);
  const dx = p[0] - b.x;
  const dy = p[1] - b.y;
  return [c * dx + s * dy, -s * dx + c * dy];
}

/** The body under the world point `p` (the last drawn, i.e. topmost, if
 * several), or null. */
export function bodyAt(shapes: readonly BodyShape[], bodies: readonly BodyView[], p: Point): BodyView | null {
  for (let k = bodies.length - 1; k >= 0; k--) {
    const b = bodies[k];
    const s = shapes[k];
    if (b === undefined || s === undefined) continue;
    if (contains(toLocalPolygon(s.outline), toBodyFrame(b, p))) return b;
  }
  return null;
}

function toLocalPolygon(local: Float32Array): Point[] {
  const out: Point[] = [];
  for (let i = 0; i + 1 < local.length; i += 2) out.push([local[i] ?? 0, local[i + 1] ?? 0]);
  return out;
}

/** Fill colours of the materials (CSS). */
export const MATERIAL_COLOUR: Readonly<Record<MaterialKind, string>> = {
  wood: '#b5834a',
  ice: '#d8f0fa',
  aluminium: '#a7adb4',
  custom: '#c678dd',
};

/** Speed of a body's centre, m/s. */
export function speedOf(b: BodyView): number {
  return Math.hypot(b.vx, b.vy);
}
