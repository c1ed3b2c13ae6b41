// Scene JSON for the engine, made from the parameters: the same format as
// scenes/*.json and the native runner (see crates/rill/src/def.rs). The
// container is a preset shape with a pose (position, tilt, scale), so tilt
// and size can change while the world runs; the outline the app needs for
// itself comes from the same preset (geometry/presets.ts).

import { capacity, effectiveGravity, effectivePourFlow, windVelocity } from './params';
import type { Params } from './params';
import {
  area,
  bounds,
  contains,
  distanceToEdges,
  intersectIntervals,
  intervalsAt,
  levelForArea,
} from './geometry/polygon';
import type { Bounds, Point } from './geometry/polygon';
import {
  applyPose,
  drainAt,
  floorWidth,
  nozzleLocalX,
  presetOutline,
  radius,
  shapeJson,
  tidy,
  worldOutline,
} from './geometry/presets';
import type { SolverDef } from 'rill-sph';
import type { Pose, ShapeJson } from './geometry/presets';
import { pourTotal, sectionArea } from './physics/theory';

/** The fields of rill's SceneDef this app writes: a `Scene` of the engine's
 * package (test/unit/scene-fields.test.ts checks it is one, and that the
 * schema accepts it). */
export interface SceneJson {
  name: string;
  fluid: { spacing: number; viscosity: number };
  solver: { method: NonNullable<SolverDef['method']>; sound_speed: number; coarse_projection?: boolean };
  gravity: [number, number];
  frame_dt: number;
  containers: {
    shape: ShapeJson;
    position: [number, number];
    tilt_deg: number;
    scale: number;
    outlets: { at: [number, number]; width: number; open: boolean }[];
    probes: [number, number][];
  }[];
  blocks: { min: [number, number]; max: [number, number] }[];
  emitters: {
    position: [number, number];
    direction: [number, number];
    width: number;
    speed: number;
    rate: number;
    /** Particles to pour, then stop (absent: no limit). */
    total?: number;
  }[];
  max_particles: number;
  /** Air over the liquid (absent: calm). */
  wind?: { velocity: [number, number]; drag_coefficient: number };
}

/** Nozzle width, m: the same jet at any resolution (a fifth of the
 * container's width at most, and at least NOZZLE_MIN_SLOTS spacings). */
export const NOZZLE_WIDTH = 0.02;
/** Particles across the nozzle at the coarsest resolution. */
export const NOZZLE_MIN_SLOTS = 2;
/** Widest nozzle as a fraction of the container's width. */
const NOZZLE_MAX_FRACTION = 0.2;
/** Nozzle exit below the lid, in spacings. */
export const NOZZLE_DEPTH = 4;
/** Lowest exit speed, m/s. Below the flow that fills the nozzle at this
 * speed (2 L/s through 2 cm), the nozzle's rows are partly filled; above
 * it the liquid leaves faster, as from a real nozzle (Q = width·depth·v). */
export const NOZZLE_MIN_SPEED = 0.5;
/** Headroom of the exit speed over what the rate needs: the engine refuses
 * a rate over (width/dx)·(speed/dx) (EmitterDef::max_rate). */
const RATE_HEADROOM = 1.05;
/** Pressure probe clearance from every wall, in spacings (clear of the
 * wall layer, whose kernel sums are least accurate). */
export const PROBE_HEIGHT = 3;
/** The frame the engine steps in; the worker may split it. */
export const FRAME_DT = 1 / 60;
/** The engine's kernel support, in spacings (FluidDef.support_ratio's
 * default): the domain reaches two supports past the containers. */
export const SUPPORT_RATIO = 2.4;

/** Everything derived from the parameters that the app needs besides JSON. */
export interface Layout {
  shape: ShapeJson;
  /** The preset's outline in its local frame, at scale 1, m. */
  local: Point[];
  /** The pose the world is built with. */
  pose: Pose;
  /** The container at that pose, world frame, counter-clockwise, m. */
  outline: Point[];
  bounds: Bounds;
  /** What the view shows: the container at any tilt at this size, and the
   * domain margin below it where outflow falls. */
  viewBounds: Bounds;
  /** m² (per metre of depth), at the built size. */
  area: number;
  /** Particle spacing, m: the container holds maxParticles at size 1. */
  spacing: number;
  /** Particle capacity (maxParticles·size²). */
  capacity: number;
  /** `position` is world (at the built pose); `local` rides with the
   * container: the worker keeps the nozzle `depth` m (world) under the lid
   * as it turns and grows. `speed` is the exit speed for the pour rate as
   * built; a live change of the rate changes it too (nozzlePour). */
  nozzle: { position: Point; local: Point; depth: number; width: number; speed: number };
  /** Where the bottom pressure is measured: world (at the built pose) and
   * local, m. */
  probe: Point;
  probeLocal: Point;
  /** The drain in the floor: centre (local), width (local, m). */
  drain: { at: Point; width: number; open: boolean };
  /** Width of the floor the drain is in, m (local). */
  floorWidth: number;
  /** Numerical sound speed c₀, m/s. */
  soundSpeed: number;
  /** Particles the nozzle pours in all (the pour volume), null: no limit. */
  pourTotal: number | null;
}

function tidyPoint(p: Point): [number, number] {
  return [tidy(p[0]), tidy(p[1])];
}

/** Centre of the container: its bounding box's middle sits at half its
 * height above y = 0, so an upright container stands on y = 0. */
export function containerPosition(p: Params): [number, number] {
  return [0, tidy(0.5 * p.height)];
}

export function layout(p: Params): Layout {
  const shape = shapeJson(p);
  const local = presetOutline(shape);
  const position = containerPosition(p);
  const pose: Pose = { x: position[0], y: position[1], tilt: p.tilt, scale: p.size };
  const outline = worldOutline(local, pose);
  const b = bounds(outline);
  const spacing = spacingOf(p);
  const width = nozzleWidth(spacing, p.width * p.size);
  const speed = nozzlePour(effectivePourFlow(p), spacing, width).speed;
  const depth = NOZZLE_DEPTH * spacing;
  const nozzleLocal: Point = [nozzleLocalX(shape, (4 * spacing) / p.size), tidy(0.5 * p.height - depth / p.size)];
  const r = radius(local) * p.size;
  // c₀ = 10·√(2gH) keeps compression under about 1 % (the engine's own rule),
  // with H the tallest the container can stand at this size (its diagonal,
  // since it may turn); at least Earth gravity so that raising g later
  // stays well resolved.
  const g = Math.max(effectiveGravity(p), 9.81);
  const soundSpeed = Number((10 * Math.sqrt(2 * g * 2 * r)).toPrecision(3));
  const probeLocal = probePoint(local, (PROBE_HEIGHT * spacing) / p.size);
  return {
    shape,
    local,
    pose,
    outline,
    bounds: b,
    viewBounds: viewBounds(local, position, p.size, spacing),
    area: area(outline),
    spacing,
    capacity: capacity(p),
    nozzle: {
      position: applyPose(pose, nozzleLocal),
      local: nozzleLocal,
      depth,
      width: tidy(width),
      speed,
    },
    probe: applyPose(pose, probeLocal),
    probeLocal,
    drain: { at: drainAt(shape), width: p.drainWidth, open: p.drain },
    floorWidth: floorWidth(shape),
    soundSpeed,
    pourTotal: pourTotal(p.pourVolume, spacing),
  };
}

/** Particle spacing for the settings `p`, m. The resolution is the
 * container's at size 1 (it holds maxParticles), so that it does not change
 * as the size does. */
export function spacingOf(p: Params): number {
  return Number(Math.sqrt(area(presetOutline(shapeJson(p))) / p.maxParticles).toPrecision(4));
}

/** The pour rate as the engine takes it, particles/s, for the settings `p`
 * (what a pour of p.pourFlow L/s is at their resolution). */
export function particleRate(p: Params): number {
  return particlesPerS(effectivePourFlow(p), spacingOf(p));
}

/** Particles per second for a volume flow of `litresPerS` at spacing
 * `spacing`: the flow over one particle's volume (CONTAINER_DEPTH·dx²). */
export function particlesPerS(litresPerS: number, spacing: number): number {
  return sectionArea(litresPerS) / (spacing * spacing);
}

/** The nozzle's width, m, at particle spacing `spacing` in a container
 * `containerWidth` m wide: a whole number of spacings nearest NOZZLE_WIDTH
 * (a fifth of the container at most), at least NOZZLE_MIN_SLOTS, and 1 %
 * over it so that floor(width/dx) is that number whatever the rounding.
 * Whole spacings keep the exit speed for a flow the same at any
 * resolution: the rows are full at speed Q/(depth·width). */
export function nozzleWidth(spacing: number, containerWidth: number): number {
  const w = Math.min(NOZZLE_WIDTH, NOZZLE_MAX_FRACTION * containerWidth);
  return tidy(Math.max(NOZZLE_MIN_SLOTS, Math.round(w / spacing)) * spacing * 1.01);
}

/** What the nozzle gets for a pour of `litresPerS`. */
export interface NozzlePour {
  /** Particles per second: the volume flow over one particle's volume
   * (CONTAINER_DEPTH·dx²), so that it fills the same at any resolution. */
  rate: number;
  /** Exit speed, m/s: at least NOZZLE_MIN_SPEED, and fast enough for the
   * rate to fit through the nozzle's width/dx slots. */
  speed: number;
}

export function nozzlePour(litresPerS: number, spacing: number, width: number): NozzlePour {
  const rate = particlesPerS(litresPerS, spacing);
  const slots = Math.max(1, Math.floor(width / spacing));
  return { rate, speed: tidy(Math.max(NOZZLE_MIN_SPEED, (RATE_HEADROOM * rate * spacing) / slots)) };
}

/** Time between consecutive particles of one lane of the jet, s: a row
 * leaves every dx/speed, and below one particle a row, one particle every
 * 1/rate (the renderer stretches splats by it). With the nozzle off, the
 * row period, for the splashes. */
export function jetInterval(pour: NozzlePour, spacing: number): number {
  const row = spacing / pour.speed;
  return pour.rate > 0 ? Math.max(row, 1 / pour.rate) : row;
}

/** The pour the nozzle of layout `l` gets for the settings `p`. */
export function pourOf(l: Layout, p: Params): NozzlePour {
  return nozzlePour(effectivePourFlow(p), l.spacing, l.nozzle.width);
}

/**
 * What the view shows for a container of this outline (local, scale 1) at
 * `position` and `scale`: the disc it sweeps as it turns, and the domain's
 * margin of two kernel supports around it (where outflow falls until it is
 * removed). It does not change with the tilt, so the view holds still
 * while the container turns.
 */
export function viewBounds(local: readonly Point[], position: Point, scale: number, spacing: number): Bounds {
  const r = radius(local) * scale + 2 * SUPPORT_RATIO * spacing;
  return { minX: position[0] - r, maxX: position[0] + r, minY: position[1] - r, maxY: position[1] + r };
}

/**
 * The pressure probe (local frame): the lowest point that is `clear` m
 * from every wall (nearest the middle among equals), so it is deep in the
 * liquid but its kernel never reaches the wall layer. Found on a grid,
 * then refined down its column.
 */
function probePoint(outline: Point[], clear: number): Point {
  const b = bounds(outline);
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

/**
 * The signal speed of PBF's artificial viscosity, m/s: the engine's own
 * reference speed (crates/rill/src/params.rs: free fall over the tallest
 * block, or from the nozzle to the floor plus the exit speed), taken with
 * the lowest exit speed. Given explicitly because the exit speed follows
 * the pour rate (nozzlePour): the liquid's numerical viscosity must not.
 */
export function pbfSignalSpeed(l: Layout, blocks: SceneJson['blocks'], g: number): number {
  const gm = Math.max(Math.abs(g), 0.1);
  const height = blocks.reduce((h, b) => Math.max(h, b.max[1] - b.min[1]), 10 * l.spacing);
  const drop = Math.max(0, l.nozzle.position[1] - l.bounds.minY);
  return tidy(Math.max(Math.sqrt(2 * gm * height), Math.sqrt(2 * gm * drop) + NOZZLE_MIN_SPEED));
}

export function sceneJson(p: Params): SceneJson {
  const l = layout(p);
  const g = effectiveGravity(p);
  const blocks = fillBlocks(l, p.fill);
  return {
    name: `Liquid Pour Simulator: ${p.container} ${String(p.width)} m × ${String(p.height)} m, tilt ${String(p.tilt)}°, size ${String(p.size)}`,
    fluid: { spacing: l.spacing, viscosity: p.viscosity },
    // PBF has no equation of state: its sound_speed is only the signal
    // speed of its artificial viscosity (pbfSignalSpeed). It runs with the
    // coarse projection, which holds the app's deep tanks at rest at 3 substeps per frame where the depth limit takes 14–20
    // (README, "PBF's coarse projection"); with a rigid body in the tank the
    // engine falls back to the depth limit.
    solver:
      p.solver === 'pbf'
        ? { method: p.solver, coarse_projection: true, sound_speed: pbfSignalSpeed(l, blocks, g) }
        : { method: p.solver, sound_speed: l.soundSpeed },
    gravity: [0, -g],
    frame_dt: tidy(FRAME_DT),
    containers: [
      {
        shape: l.shape,
        position: tidyPoint([l.pose.x, l.pose.y]),
        tilt_deg: p.tilt,
        scale: p.size,
        outlets: [{ at: tidyPoint(l.drain.at), width: l.drain.width, open: l.drain.open }],
        probes: [tidyPoint(l.probeLocal)],
      },
    ],
    blocks,
    emitters: [
      {
        position: tidyPoint(l.nozzle.position),
        direction: [0, -1],
        width: l.nozzle.width,
        speed: l.nozzle.speed,
        rate: pourOf(l, p).rate,
        ...(l.pourTotal === null ? {} : { total: l.pourTotal }),
      },
    ],
    max_particles: l.capacity,
    ...(p.windSpeed > 0 ? { wind: { velocity: windVelocity(p), drag_coefficient: p.windDrag } } : {}),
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
