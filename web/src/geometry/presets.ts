// Container presets: the scene JSON names a preset shape (the engine builds
// its outline, crates/rill/src/container.rs `preset_outline`), and the app
// needs the same outline for what it draws and places itself (the initial
// fill, the nozzle, the probe, the fill level line). `presetOutline` below
// is a port of the engine's function, point for point; the unit test
// test/unit/presets.test.ts checks it against the outline the wasm module
// reports for every preset, so the two cannot drift apart silently.
//
// Local frame (the engine's): centred on the middle of the shape's bounding
// box, floor down, counter-clockwise, the lid (top edge) last. The world
// is position + R(tilt)·(scale·local).

import type { ContainerKind } from '../params';
import type { Point } from './polygon';

/** Edges on the round bottom of the cylindrical preset (the engine's
 * ROUND_SEGMENTS). */
export const ROUND_SEGMENTS = 16;

/** Bottom width of the conical preset (a funnel), as a fraction of its top
 * width. */
export const CONE_BOTTOM = 0.3;

/** A preset as the engine's scene JSON names it (def.rs, ShapeDef). */
export type ShapeJson =
  | { rect: { width: number; height: number } }
  | { cylinder: { width: number; height: number; round_bottom: boolean } }
  | { cone: { top_width: number; bottom_width: number; height: number } }
  | { ramp: { width: number; height: number; length: number; angle_deg: number } };

/** What a preset is made from (the app's parameters). */
export interface ShapeParams {
  container: ContainerKind;
  width: number;
  height: number;
  rampLength: number;
  rampAngle: number;
}

export function shapeJson(p: ShapeParams): ShapeJson {
  switch (p.container) {
    case 'rect':
      return { rect: { width: p.width, height: p.height } };
    case 'cylinder':
      return { cylinder: { width: p.width, height: p.height, round_bottom: true } };
    case 'cone':
      return { cone: { top_width: p.width, bottom_width: tidy(CONE_BOTTOM * p.width), height: p.height } };
    case 'ramp':
      return { ramp: { width: p.width, height: p.height, length: p.rampLength, angle_deg: p.rampAngle } };
  }
}

/** Keeps JSON free of float noise (0.30000000000000004) at 1e-7 relative. */
export function tidy(v: number): number {
  return Number(v.toPrecision(7));
}

/** The engine's `preset_outline`: local vertices, counter-clockwise, m. */
export function presetOutline(shape: ShapeJson): Point[] {
  if ('rect' in shape) {
    const a = 0.5 * shape.rect.width;
    const b = 0.5 * shape.rect.height;
    return [
      [-a, -b],
      [a, -b],
      [a, b],
      [-a, b],
    ];
  }
  if ('cylinder' in shape) {
    const { width, height, round_bottom: round } = shape.cylinder;
    const a = 0.5 * width;
    const hb = 0.5 * height;
    if (!round) {
      return [
        [-a, -hb],
        [a, -hb],
        [a, hb],
        [-a, hb],
      ];
    }
    // A half circle of radius w/2 under vertical walls; a squat vessel
    // (h < 2w/3) gets a half ellipse so its walls keep a quarter of the
    // height.
    const r = Math.min(a, 0.75 * height);
    const pts: Point[] = [];
    for (let k = 0; k <= ROUND_SEGMENTS; k++) {
      const t = Math.PI * (1 + k / ROUND_SEGMENTS);
      pts.push([a * Math.cos(t), -hb + r + r * Math.sin(t)]);
    }
    pts.push([a, hb], [-a, hb]);
    return pts;
  }
  if ('cone' in shape) {
    const a = 0.5 * shape.cone.top_width;
    const c = 0.5 * shape.cone.bottom_width;
    const hb = 0.5 * shape.cone.height;
    return [
      [-c, -hb],
      [c, -hb],
      [a, hb],
      [-a, hb],
    ];
  }
  // A basin whose left part is an inclined ramp, running down from the
  // left wall at length·sin θ above the floor to the floor at length·cos θ
  // from the left wall.
  const { width, height, length, angle_deg: angle } = shape.ramp;
  const a = 0.5 * width;
  const hb = 0.5 * height;
  const t = (angle * Math.PI) / 180;
  const dx = length * Math.cos(t);
  const dy = length * Math.sin(t);
  return [
    [-a, -hb + dy],
    [-a + dx, -hb],
    [a, -hb],
    [a, hb],
    [-a, hb],
  ];
}

/** Where a container is: world = position + R(tilt)·(scale·local). */
export interface Pose {
  /** m. */
  x: number;
  y: number;
  /** Degrees, counter-clockwise. */
  tilt: number;
  scale: number;
}

export function applyPose(pose: Pose, [lx, ly]: Point): Point {
  const t = (pose.tilt * Math.PI) / 180;
  const c = Math.cos(t);
  const s = Math.sin(t);
  const px = pose.scale * lx;
  const py = pose.scale * ly;
  return [pose.x + c * px - s * py, pose.y + s * px + c * py];
}

export function inversePose(pose: Pose, [wx, wy]: Point): Point {
  const t = (pose.tilt * Math.PI) / 180;
  const c = Math.cos(t);
  const s = Math.sin(t);
  const dx = wx - pose.x;
  const dy = wy - pose.y;
  return [(c * dx + s * dy) / pose.scale, (-s * dx + c * dy) / pose.scale];
}

export function worldOutline(local: readonly Point[], pose: Pose): Point[] {
  return local.map((p) => applyPose(pose, p));
}

/** Largest distance of the local outline from its centre, m (scale 1). */
export function radius(local: readonly Point[]): number {
  return local.reduce((r, [x, y]) => Math.max(r, Math.hypot(x, y)), 0);
}

/**
 * The drain's centre, local m: the middle of the floor (the lowest vertex
 * of the round bottom, the cone's small end), or of the flat part of the
 * ramp's floor.
 */
export function drainAt(shape: ShapeJson): Point {
  if ('ramp' in shape) {
    const { width, height, length, angle_deg: angle } = shape.ramp;
    const foot = -0.5 * width + length * Math.cos((angle * Math.PI) / 180);
    return [tidy(0.5 * (foot + 0.5 * width)), tidy(-0.5 * height)];
  }
  const h = 'rect' in shape ? shape.rect.height : 'cylinder' in shape ? shape.cylinder.height : shape.cone.height;
  return [0, tidy(-0.5 * h)];
}

/** Width of the floor the drain is cut in, m (local): what the draining
 * law calls the tank's width W for the rectangular tank. */
export function floorWidth(shape: ShapeJson): number {
  if ('rect' in shape) return shape.rect.width;
  if ('cylinder' in shape) return shape.cylinder.width;
  if ('cone' in shape) return shape.cone.bottom_width;
  const { width, length, angle_deg: angle } = shape.ramp;
  return width - length * Math.cos((angle * Math.PI) / 180);
}

/** Where the nozzle sits across the vessel (local x, m): over the middle
 * of the ramp for the ramp (at least `clear` m from the left wall), else
 * in the middle. */
export function nozzleLocalX(shape: ShapeJson, clear: number): number {
  if (!('ramp' in shape)) return 0;
  const { width, length, angle_deg: angle } = shape.ramp;
  const a = 0.5 * width;
  return tidy(-a + Math.max(clear, 0.5 * length * Math.cos((angle * Math.PI) / 180)));
}
