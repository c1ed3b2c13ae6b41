// Container presets as outlines. Built here in TypeScript (not in the
// engine) so one parameter description makes the whole scene; the engine
// only sees a polygon.
//
// Local frame: the vessel stands on the origin, x ∈ [−w/2, w/2], y ∈ [0, h];
// outlines are counter-clockwise. The lid (the top edge) is part of the
// closed outline: the engine keeps liquid inside closed outlines, and the
// nozzle pours from just under the lid.

import type { ContainerKind } from '../params';
import type { Point } from './polygon';

/** Edges on the round bottom of the cylindrical preset. */
export const ROUND_SEGMENTS = 16;

/** Bottom width of the conical preset, as a fraction of its top width. */
export const CONE_BOTTOM = 0.3;

/** Inclined ramp: it falls from the left wall at RAMP_TOP·h to the floor at
 * x = RAMP_FOOT·w (measured from the centre). */
export const RAMP_TOP = 0.45;
export const RAMP_FOOT = 0.1;

export function vesselOutline(kind: ContainerKind, w: number, h: number): Point[] {
  const a = w / 2;
  switch (kind) {
    case 'rect':
      return [
        [-a, 0],
        [a, 0],
        [a, h],
        [-a, h],
      ];
    case 'cylinder': {
      // The cross-section of a round-bottomed trough: a half cylinder of
      // radius w/2 with vertical walls above. A squat vessel (h < 2w/3)
      // gets a half ellipse so the walls keep a quarter of the height.
      const b = Math.min(a, 0.75 * h);
      const pts: Point[] = [];
      for (let k = 0; k <= ROUND_SEGMENTS; k++) {
        const t = Math.PI + (Math.PI * k) / ROUND_SEGMENTS;
        pts.push([a * Math.cos(t), b + b * Math.sin(t)]);
      }
      pts.push([a, h], [-a, h]);
      return pts;
    }
    case 'cone': {
      // The axial cross-section of a cone frustum standing on its small end.
      const c = CONE_BOTTOM * a;
      return [
        [-c, 0],
        [c, 0],
        [a, h],
        [-a, h],
      ];
    }
    case 'ramp':
      return [
        [-a, RAMP_TOP * h],
        [RAMP_FOOT * w, 0],
        [a, 0],
        [a, h],
        [-a, h],
      ];
  }
}

/** Where the nozzle sits across the vessel (local x): over the ramp's top
 * for the ramp, else in the middle. */
export function nozzleLocalX(kind: ContainerKind, w: number): number {
  return kind === 'ramp' ? -0.3 * w : 0;
}
