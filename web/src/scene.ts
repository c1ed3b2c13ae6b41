// Scene JSON for the engine, made from the parameters: the same format as
// scenes/*.json and the native runner (see crates/rill/src/def.rs).

import { effectiveGravity, PARAMS } from './params';
import type { Params } from './params';
import {
  area,
  bounds,
  contains,
  distanceToEdges,
  intersectIntervals,
  intervalsAt,
  levelForArea,
  rotate,
  rotatePoint,
} from './geometry/polygon';
import type { Bounds, Point } from './geometry/polygon';
import { nozzleLocalX, vesselOutline } from './geometry/presets';

/** The fields of rill's SceneDef this app writes. */
export interface SceneJson {
  name: string;
  fluid: { spacing: number; viscosity: number };
  solver: { method: string; sound_speed: number };
  gravity: [number, number];
  frame_dt: number;
  containers: { outline: [number, number][] }[];
  blocks: { min: [number, number]; max: [number, number] }[];
  emitters: {
    position: [number, number];
    direction: [number, number];
    width: number;
    speed: number;
    rate: number;
  }[];
  max_particles: number;
}

/** Nozzle slots across the jet: wide enough for the top pour rate at a
 * modest exit speed. */
export const NOZZLE_SLOTS = 6;
/** Nozzle exit below the lid, in spacings. */
export const NOZZLE_DEPTH = 4;
/** Lowest exit speed, m/s. */
export const NOZZLE_MIN_SPEED = 0.5;
/** Headroom of the exit speed over what the top pour rate needs. */
const RATE_HEADROOM = 1.2;
/** Pressure probe clearance from every wall, in spacings (clear of the
 * wall layer, whose kernel sums are least accurate). */
export const PROBE_HEIGHT = 3;
/** The frame the engine steps in; the worker may split it. */
export const FRAME_DT = 1 / 60;

/** Everything derived from the parameters that the app needs besides JSON. */
export interface Layout {
  /** The container, world frame, counter-clockwise, m. */
  outline: Point[];
  bounds: Bounds;
  /** m² (per metre of depth). */
  area: number;
  /** Particle spacing, m: the container holds maxParticles when full. */
  spacing: number;
  nozzle: { position: Point; width: number; speed: number };
  /** Where the bottom pressure is measured, m. */
  probe: Point;
  /** Numerical sound speed c₀, m/s. */
  soundSpeed: number;
}

/** Keeps JSON free of float noise (0.30000000000000004) at 1e-7 relative. */
function tidy(v: number): number {
  return Number(v.toPrecision(7));
}

function tidyPoint(p: Point): [number, number] {
  return [tidy(p[0]), tidy(p[1])];
}

export function layout(p: Params): Layout {
  const local = vesselOutline(p.container, p.width, p.height);
  const outline = rotate(local, p.tilt).map(tidyPoint);
  const b = bounds(outline);
  const a = area(outline);
  const spacing = Number(Math.sqrt(a / p.maxParticles).toPrecision(4));
  const width = NOZZLE_SLOTS * spacing * 1.01; // 1 %: floor(width/dx) must be NOZZLE_SLOTS
  const rateMax = PARAMS.pourRate.max;
  // The engine needs rate ≤ (width/dx)·(speed/dx).
  const speed = tidy(Math.max(NOZZLE_MIN_SPEED, (RATE_HEADROOM * rateMax * spacing) / NOZZLE_SLOTS));
  const nozzleLocal: Point = [nozzleLocalX(p.container, p.width), p.height - NOZZLE_DEPTH * spacing];
  const nozzle = { position: tidyPoint(rotatePoint(nozzleLocal, p.tilt)), width: tidy(width), speed };
  // c₀ = 10·√(2gH) keeps compression under about 1 % (the engine's own rule,
  // with H the container's height since the blocks start empty); at least
  // Earth gravity so that raising g later stays well resolved.
  const g = Math.max(effectiveGravity(p), 9.81);
  const soundSpeed = Number((10 * Math.sqrt(2 * g * (b.maxY - b.minY))).toPrecision(3));
  return { outline, bounds: b, area: a, spacing, nozzle, probe: probePoint(outline, b, spacing), soundSpeed };
}

/**
 * The pressure probe: the lowest point that is PROBE_HEIGHT spacings from
 * every wall (nearest the middle among equals), so it is deep in the liquid
 * but its kernel never reaches the wall layer. Found on a grid, then refined
 * down its column.
 */
function probePoint(outline: Point[], b: Bounds, dx: number): Point {
  const clear = PROBE_HEIGHT * dx;
  const n = 80;
  const w = b.maxX - b.minX;
  const h = b.maxY - b.minY;
  const cx = 0.5 * (b.minX + b.maxX);
  const ok = (p: Point): boolean => contains(outline, p) && distanceToEdges(outline, p) >= clear;
  let best: Point | null = null;
  for (let i = 0; i < n; i++) {
    const x = b.minX + ((i + 0.5) / n) * w;
    for (let j = 0; j < n; j++) {
      const p: Point = [x, b.minY + ((j + 0.5) / n) * h];
      if (!ok(p)) continue;
      if (best === null || p[1] < best[1] - 1e-12 || (Math.abs(p[1] - best[1]) <= 1e-12 && Math.abs(x - cx) < Math.abs(best[0] - cx))) {
        best = p;
      }
      break; // the lowest clear point of this column
    }
  }
  if (best === null) return [cx, b.minY + clear];
  // Lower it to the edge of the clear region, within one grid cell.
  let lo = best[1] - h / n;
  let hi = best[1];
  for (let k = 0; k < 30; k++) {
    const mid = 0.5 * (lo + hi);
    if (ok([best[0], mid])) hi = mid;
    else lo = mid;
  }
  return [tidy(best[0]), tidy(hi)];
}

/**
 * Liquid at rest up to the level that holds `fill` % of the area: one block
 * per lattice row, each as wide as the outline allows at that row (so any
 * outline can be filled), all on one lattice anchored at the lower-left of
 * the bounds so that the walls' lattice continues it.
 */
export function fillBlocks(l: Layout, fill: number): SceneJson['blocks'] {
  if (fill <= 0) return [];
  const dx = l.spacing;
  const level = Math.min(levelForArea(l.outline, (fill / 100) * l.area), l.nozzle.position[1] - 2 * dx);
  const { minX: x0, minY: y0 } = l.bounds;
  const blocks: SceneJson['blocks'] = [];
  for (let j = 0; y0 + (j + 1) * dx <= level + 1e-12; j++) {
    const yLo = y0 + j * dx;
    const yHi = yLo + dx;
    // The whole lattice cell must be inside: intersect the rows at the
    // cell's bottom, middle and top.
    const spans = intersectIntervals(
      intersectIntervals(intervalsAt(l.outline, yLo + 1e-9), intervalsAt(l.outline, yLo + 0.5 * dx)),
      intervalsAt(l.outline, yHi - 1e-9),
    );
    for (const [xa, xb] of spans) {
      const start = x0 + Math.ceil((xa - x0) / dx - 1e-9) * dx;
      const n = Math.floor((xb - start) / dx + 1e-9);
      if (n < 1) continue;
      const first: Point = [start + 0.5 * dx, yLo + 0.5 * dx];
      if (!contains(l.outline, first)) continue;
      const min = tidyPoint([start, yLo]);
      const max = tidyPoint([start + n * dx, yHi]);
      // A row as wide as the one below extends that block (one block for
      // a box instead of one per row).
      const below = blocks.find((b) => b.min[0] === min[0] && b.max[0] === max[0] && b.max[1] === min[1]);
      if (below !== undefined) below.max[1] = max[1];
      else blocks.push({ min, max });
    }
  }
  return blocks;
}

export function sceneJson(p: Params): SceneJson {
  const l = layout(p);
  const g = effectiveGravity(p);
  return {
    name: `Liquid Pour Simulator: ${p.container} ${String(p.width)} m × ${String(p.height)} m, tilt ${String(p.tilt)}°`,
    fluid: { spacing: l.spacing, viscosity: p.viscosity },
    solver: { method: p.solver, sound_speed: l.soundSpeed },
    gravity: [0, -g],
    frame_dt: tidy(FRAME_DT),
    containers: [{ outline: l.outline.map(tidyPoint) }],
    blocks: fillBlocks(l, p.fill),
    emitters: [
      {
        position: tidyPoint(l.nozzle.position),
        direction: [0, -1],
        width: l.nozzle.width,
        speed: l.nozzle.speed,
        rate: p.pourRate,
      },
    ],
    max_particles: p.maxParticles,
  };
}

/** Particles a full rectangular lattice of the blocks holds. */
export function blockParticles(s: SceneJson): number {
  const dx = s.fluid.spacing;
  return s.blocks.reduce(
    (n, b) =>
      n +
      Math.floor((b.max[0] - b.min[0]) / dx + 1e-3) * Math.floor((b.max[1] - b.min[1]) / dx + 1e-3),
    0,
  );
}
