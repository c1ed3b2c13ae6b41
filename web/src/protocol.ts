// Messages between the page (main thread) and the simulation worker. The
// main thread never waits for an answer: it sends commands and draws the
// latest `frame` it got. Both sides check what they receive with the guards
// below, since a structured-clone message is untyped at run time.

import type { MaterialKind } from './params';
import { BODY_FLOATS, MAX_THREADS } from 'rill-sph';
import type { BodyStateIn, ContainerPose } from 'rill-sph';

/** f32 per body in a frame's `bodies`: the engine's `BODY_FLOATS`. */
export { BODY_FLOATS };
export type { BodyStateIn };

/** A body's shape as a scene's `bodies` entry names it, m. */
export type BodyShapeMsg =
  | { box: { width: number; height: number } }
  | { ball: { radius: number } }
  | { polygon: { vertices: [number, number][] } };

/** A body to drop: the fields of a scene `bodies` entry, and its material
 * (for its colour; the engine needs only the density). */
export interface BodyDrop {
  shape: BodyShapeMsg;
  /** kg/m³. */
  density: number;
  /** Centre, m. */
  position: [number, number];
  material: MaterialKind;
}

/** A body as the page draws it: what does not change while it moves. */
export interface BodyShape {
  /** The outline in the body's frame (centre of mass at the origin,
   * angle 0), x, y pairs, m. */
  outline: Float32Array;
  /** kg/m³; null for a body the page did not drop (a scene's own). */
  density: number | null;
  material: MaterialKind;
}

export const MATERIALS: readonly MaterialKind[] = ['wood', 'ice', 'aluminium', 'custom'];

/**
 * How the nozzle (emitter 0) rides with container 0: its exit is at local
 * (x, top − depth/scale), i.e. `depth` m (world) under the lid whatever the
 * size, and it keeps pouring straight down at `speed` m/s across `width` m.
 */
export interface NozzleMount {
  x: number;
  top: number;
  depth: number;
  width: number;
  speed: number;
  /** particles/s as built (live changes follow in setParams). */
  rate: number;
}

/** Live settings of the running world; each one is optional. */
export interface LiveSettings {
  /** m/s², downward. */
  gravity?: number;
  /** Pa·s. */
  viscosity?: number;
  /** particles/s (0: the nozzle is off). */
  pourRate?: number;
  /** The nozzle's exit speed for that rate, m/s (sent with it). */
  nozzleSpeed?: number;
  /** Container 0's target tilt, degrees, and size (scale). Sent together. */
  tilt?: number;
  size?: number;
  /** Particle capacity (it follows the size). */
  capacity?: number;
  /** The drain (outlet 0 of container 0): open, and its width, m. */
  drain?: boolean;
  drainWidth?: number;
  /** The wind: the air's velocity, m/s, and its drag coefficient C_D.
   * Sent together. */
  windX?: number;
  windY?: number;
  windDrag?: number;
}

export type LiveKey = keyof LiveSettings;
export const LIVE_KEYS: readonly LiveKey[] = [
  'gravity',
  'viscosity',
  'pourRate',
  'nozzleSpeed',
  'tilt',
  'size',
  'capacity',
  'drain',
  'drainWidth',
  'windX',
  'windY',
  'windDrag',
];

/** Main thread → worker. */
export type ToWorker =
  /** Build a world from scene JSON (which starts it from its beginning:
   * Reset is a new init). On success the worker answers `ready`, on
   * failure `error` and the previous world keeps running. `wasmUrl` is
   * absolute: the worker's own URL says nothing about where the page's
   * static files are; `wasmThreadsUrl` is the threaded module's, used when
   * `threads` > 1 and the worker can share memory (else the worker runs on
   * one thread and its `ready` says why). */
  | {
      type: 'init';
      requestId: number;
      scene: string;
      nozzle: NozzleMount;
      wasmUrl: string;
      wasmThreadsUrl: string;
      /** Threads asked for, 1 to MAX_THREADS. */
      threads: number;
      /** The BroadcastChannel on which a pool thread of the threaded engine
       * says it failed (a PoolFailure, threads.ts): the worker then waits on
       * the pool for good and can answer nothing, so the page listens there
       * and replaces the worker (sim-client.ts). */
      failureChannel: string;
    }
  | ({ type: 'setParams' } & LiveSettings)
  | { type: 'play' }
  | { type: 'pause' }
  /** One frame (1/60 s of simulated time), when paused. */
  | { type: 'step' }
  /** A disc of liquid at (x, y), m. */
  | { type: 'burst'; x: number; y: number; radius: number }
  /** An explosion at (x, y), m: `impulse` N·s per metre of depth,
   * radially, over the liquid within `radius` m. */
  | { type: 'explode'; x: number; y: number; impulse: number; radius: number }
  /** User force: a velocity change (dvx, dvy) m/s near (x, y). */
  | { type: 'force'; x: number; y: number; radius: number; dvx: number; dvy: number }
  /** Drop a body in. Answered by `bodies` (with `dropped` = this
   * requestId) or an `error` (context dropBody, the engine's reason). */
  | { type: 'dropBody'; requestId: number; body: BodyDrop }
  /** Pull body `index`'s point (gx, gy), in its own frame, m, towards the
   * world point (x, y), m; sent again as the pointer moves. */
  | { type: 'dragBody'; index: number; gx: number; gy: number; x: number; y: number }
  /** Let go of body `index` (it keeps its velocity). */
  | { type: 'releaseBody'; index: number }
  /** Remove every body. */
  | { type: 'clearBodies' }
  /** Make a pool thread of the threaded engine panic (the browser test of
   * a pool failure; an `error` if the engine runs on one thread). */
  | { type: 'debugPoolPanic' };

/** Container 0 where it is now and where it is going. */
export type PoseMsg = ContainerPose;

/** [min x, min y, max x, max y], m: liquid leaving it is removed. */
export type Domain = [number, number, number, number];

/** Worker → main thread. */
export type FromWorker =
  | {
      type: 'ready';
      requestId: number;
      /** Wall segments (ax, ay, bx, by), m, fluid on their left. */
      walls: Float32Array;
      spacing: number;
      capacity: number;
      /** m/ρ₀, m² per metre of depth. */
      particleVolume: number;
      restDensity: number;
      pose: PoseMsg;
      domain: Domain;
      /** Threads the engine runs on. */
      threads: number;
      /** Why it runs on fewer threads than asked for, or null. */
      threadNote: string | null;
    }
  | {
      type: 'frame';
      count: number;
      /** Simulated time, s. */
      time: number;
      /** Interleaved x, y, m: a copy, transferred. */
      positions: Float32Array;
      /** Interleaved vx, vy, m/s: a copy, transferred. */
      velocities: Float32Array;
      playing: boolean;
      /** At the time of the positions. */
      pose: PoseMsg;
      /** The walls at `pose` when they changed since the last frame (the
       * container moved, the drain opened or closed), else null. */
      walls: Float32Array | null;
      /** The domain when it changed, else null. */
      domain: Domain | null;
      /** Every body's state, BODY_FLOATS f32 each, in the order of the
       * last `bodies` message: a copy, transferred. */
      bodies: Float32Array;
    }
  | {
      /** The bodies now (after a world was built, a body dropped, the
       * bodies cleared); frames after this one carry their states. */
      type: 'bodies';
      shapes: BodyShape[];
      /** The dropBody request this answers, with the new body's index;
       * null when no drop caused it. */
      dropped: { requestId: number; index: number } | null;
    }
  | {
      type: 'stats';
      time: number;
      count: number;
      /** Simulated seconds per wall-clock second over the last second. */
      simSpeed: number;
      /** Worker time spent stepping per wall-clock second, ms/s. */
      busyMsPerS: number;
      /** Wall-clock ms the last engine call took. */
      stepMs: number;
      substepsPerFrame: number;
      /** The substep the engine would take next, s (`World::stable_dt`):
       * its own, whatever the pacer's pieces. */
      stableDt: number;
      /** SPH pressure at the probe, Pa; null where no liquid is there. */
      probePressure: number | null;
      capacity: number;
      /** The engine's fill level of container 0: the free surface above
       * the container's lowest point, m; null when it holds no liquid. */
      fillLevel: number | null;
      /** Liquid inside container 0, m² per metre of depth. */
      liquidVolume: number;
      /** Particles added and removed since the start; inflow and outflow,
       * particles/s over the last 0.5 s. */
      flow: { added: number; removed: number; inflow: number; outflow: number };
      /** The drain (outlet 0 of container 0) as the engine has it: open,
       * and its width, m (local, at size 1); null if there is none. */
      outlet: { open: boolean; width: number } | null;
      maxSpeed: number;
      maxDensityError: number;
      guardCorrections: number;
      /** Separate bodies of liquid, and the largest one's circularity
       * 4πA/P² (1 for a disk; 0 when it is too small for an outline);
       * taken at most once a second. */
      blobs: { count: number; largestCircularity: number };
      playing: boolean;
    }
  | {
      type: 'error';
      /** What was being done: the message says why it failed. */
      context: ErrorContext;
      message: string;
      /** The engine stopped (a panic): nothing runs until the next reset. */
      fatal: boolean;
      requestId?: number;
      /** The live setting that was refused (context setParams). */
      key?: LiveKey;
    };

export type ToWorkerType = ToWorker['type'];

export type ErrorContext =
  | 'load'
  | 'init'
  | 'setParams'
  | 'burst'
  | 'explode'
  | 'force'
  | 'step'
  | 'dropBody'
  | 'dragBody'
  | 'clearBodies'
  | 'message';

function isRecord(x: unknown): x is Record<string, unknown> {
  return typeof x === 'object' && x !== null;
}

function isNum(x: unknown): x is number {
  return typeof x === 'number' && Number.isFinite(x);
}

function optionalNum(x: unknown): boolean {
  return x === undefined || isNum(x);
}

function optionalBool(x: unknown): boolean {
  return x === undefined || typeof x === 'boolean';
}

function isNozzle(x: unknown): x is NozzleMount {
  return (
    isRecord(x) &&
    isNum(x.x) &&
    isNum(x.top) &&
    isNum(x.depth) &&
    isNum(x.width) &&
    isNum(x.speed) &&
    isNum(x.rate)
  );
}

function isPose(x: unknown): x is PoseMsg {
  return (
    isRecord(x) &&
    isNum(x.x) &&
    isNum(x.y) &&
    isNum(x.tilt) &&
    isNum(x.scale) &&
    isNum(x.targetTilt) &&
    isNum(x.targetScale) &&
    typeof x.moving === 'boolean'
  );
}

function isDomain(x: unknown): x is Domain {
  return Array.isArray(x) && x.length === 4 && x.every(isNum);
}

function isWalls(x: unknown): x is Float32Array {
  return x instanceof Float32Array && x.length % 4 === 0;
}

function isBodyShape(x: unknown): x is BodyShapeMsg {
  if (!isRecord(x)) return false;
  const keys = Object.keys(x);
  if (keys.length !== 1) return false;
  if (isRecord(x.box)) return isNum(x.box.width) && isNum(x.box.height);
  if (isRecord(x.ball)) return isNum(x.ball.radius);
  if (isRecord(x.polygon)) {
    const v = x.polygon.vertices;
    // 3 to 64 vertices, as the engine takes (its bodies/def.rs).
    return (
      Array.isArray(v) &&
      v.length >= 3 &&
      v.length <= 64 &&
      v.every((p) => Array.isArray(p) && p.length === 2 && p.every(isNum))
    );
  }
  return false;
}

function isMaterial(x: unknown): x is MaterialKind {
  return typeof x === 'string' && (MATERIALS as readonly string[]).includes(x);
}

function isBodyDrop(x: unknown): x is BodyDrop {
  return (
    isRecord(x) &&
    isBodyShape(x.shape) &&
    isNum(x.density) &&
    Array.isArray(x.position) &&
    x.position.length === 2 &&
    x.position.every(isNum) &&
    isMaterial(x.material)
  );
}

function isIndex(x: unknown): x is number {
  return isNum(x) && Number.isInteger(x) && x >= 0;
}

function isBodyShapeEntry(x: unknown): x is BodyShape {
  return (
    isRecord(x) &&
    x.outline instanceof Float32Array &&
    x.outline.length >= 6 &&
    x.outline.length % 2 === 0 &&
    (x.density === null || isNum(x.density)) &&
    isMaterial(x.material)
  );
}

function isLiveKey(x: unknown): x is LiveKey {
  return typeof x === 'string' && (LIVE_KEYS as readonly string[]).includes(x);
}

export function isToWorker(x: unknown): x is ToWorker {
  if (!isRecord(x)) return false;
  switch (x.type) {
    case 'init':
      return (
        isNum(x.requestId) &&
        typeof x.scene === 'string' &&
        isNozzle(x.nozzle) &&
        typeof x.wasmUrl === 'string' &&
        typeof x.wasmThreadsUrl === 'string' &&
        typeof x.failureChannel === 'string' &&
        isNum(x.threads) &&
        Number.isInteger(x.threads) &&
        x.threads >= 1 &&
        x.threads <= MAX_THREADS
      );
    case 'setParams':
      return (
        optionalNum(x.gravity) &&
        optionalNum(x.viscosity) &&
        optionalNum(x.pourRate) &&
        optionalNum(x.nozzleSpeed) &&
        optionalNum(x.tilt) &&
        optionalNum(x.size) &&
        optionalNum(x.capacity) &&
        optionalBool(x.drain) &&
        optionalNum(x.drainWidth) &&
        optionalNum(x.windX) &&
        optionalNum(x.windY) &&
        optionalNum(x.windDrag)
      );
    case 'play':
    case 'pause':
    case 'step':
      return true;
    case 'burst':
      return isNum(x.x) && isNum(x.y) && isNum(x.radius);
    case 'explode':
      return isNum(x.x) && isNum(x.y) && isNum(x.impulse) && isNum(x.radius);
    case 'force':
      return isNum(x.x) && isNum(x.y) && isNum(x.radius) && isNum(x.dvx) && isNum(x.dvy);
    case 'dropBody':
      return isNum(x.requestId) && isBodyDrop(x.body);
    case 'dragBody':
      return isIndex(x.index) && isNum(x.gx) && isNum(x.gy) && isNum(x.x) && isNum(x.y);
    case 'releaseBody':
      return isIndex(x.index);
    case 'clearBodies':
    case 'debugPoolPanic':
      return true;
    default:
      return false;
  }
}

const ERROR_CONTEXTS: readonly ErrorContext[] = [
  'load',
  'init',
  'setParams',
  'burst',
  'explode',
  'force',
  'step',
  'dropBody',
  'dragBody',
  'clearBodies',
  'message',
];

export function isFromWorker(x: unknown): x is FromWorker {
  if (!isRecord(x)) return false;
  switch (x.type) {
    case 'ready':
      return (
        isNum(x.requestId) &&
        isWalls(x.walls) &&
        isNum(x.spacing) &&
        isNum(x.capacity) &&
        isNum(x.particleVolume) &&
        isNum(x.restDensity) &&
        isPose(x.pose) &&
        isDomain(x.domain) &&
        isNum(x.threads) &&
        (x.threadNote === null || typeof x.threadNote === 'string')
      );
    case 'frame':
      return (
        isNum(x.count) &&
        isNum(x.time) &&
        x.positions instanceof Float32Array &&
        x.velocities instanceof Float32Array &&
        x.positions.length === 2 * x.count &&
        x.velocities.length === 2 * x.count &&
        typeof x.playing === 'boolean' &&
        isPose(x.pose) &&
        (x.walls === null || isWalls(x.walls)) &&
        (x.domain === null || isDomain(x.domain)) &&
        x.bodies instanceof Float32Array &&
        x.bodies.length % BODY_FLOATS === 0
      );
    case 'bodies':
      return (
        Array.isArray(x.shapes) &&
        x.shapes.every(isBodyShapeEntry) &&
        (x.dropped === null || (isRecord(x.dropped) && isNum(x.dropped.requestId) && isIndex(x.dropped.index)))
      );
    case 'stats':
      return (
        isNum(x.time) &&
        isNum(x.count) &&
        isNum(x.simSpeed) &&
        isNum(x.busyMsPerS) &&
        isNum(x.stepMs) &&
        isNum(x.substepsPerFrame) &&
        isNum(x.stableDt) &&
        (x.probePressure === null || isNum(x.probePressure)) &&
        isNum(x.capacity) &&
        (x.fillLevel === null || isNum(x.fillLevel)) &&
        isNum(x.liquidVolume) &&
        isRecord(x.flow) &&
        isNum(x.flow.added) &&
        isNum(x.flow.removed) &&
        isNum(x.flow.inflow) &&
        isNum(x.flow.outflow) &&
        (x.outlet === null || (isRecord(x.outlet) && typeof x.outlet.open === 'boolean' && isNum(x.outlet.width))) &&
        isNum(x.maxSpeed) &&
        isNum(x.maxDensityError) &&
        isNum(x.guardCorrections) &&
        isRecord(x.blobs) &&
        isNum(x.blobs.count) &&
        isNum(x.blobs.largestCircularity) &&
        typeof x.playing === 'boolean'
      );
    case 'error':
      return (
        typeof x.context === 'string' &&
        (ERROR_CONTEXTS as readonly string[]).includes(x.context) &&
        typeof x.message === 'string' &&
        typeof x.fatal === 'boolean' &&
        optionalNum(x.requestId) &&
        (x.key === undefined || isLiveKey(x.key))
      );
    default:
      return false;
  }
}
