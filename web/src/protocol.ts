// Messages between the page (main thread) and the simulation worker. The
// main thread never waits for an answer: it sends commands and draws the
// latest `frame` it got. Both sides check what they receive with the guards
// below, since a structured-clone message is untyped at run time.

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
  /** Container 0's target tilt, degrees, and size (scale). Sent together. */
  tilt?: number;
  size?: number;
  /** Particle capacity (it follows the size). */
  capacity?: number;
  /** The drain (outlet 0 of container 0): open, and its width, m. */
  drain?: boolean;
  drainWidth?: number;
}

export type LiveKey = keyof LiveSettings;
export const LIVE_KEYS: readonly LiveKey[] = [
  'gravity',
  'viscosity',
  'pourRate',
  'tilt',
  'size',
  'capacity',
  'drain',
  'drainWidth',
];

/** Main thread → worker. */
export type ToWorker =
  /** Build a world from scene JSON (which starts it from its beginning:
   * Reset is a new init). On success the worker answers `ready`, on
   * failure `error` and the previous world keeps running. `wasmUrl` is
   * absolute: the worker's own URL says nothing about where the page's
   * static files are. */
  | { type: 'init'; requestId: number; scene: string; nozzle: NozzleMount; wasmUrl: string }
  | ({ type: 'setParams' } & LiveSettings)
  | { type: 'play' }
  | { type: 'pause' }
  /** One frame (1/60 s of simulated time), when paused. */
  | { type: 'step' }
  /** A disc of liquid at (x, y), m. */
  | { type: 'burst'; x: number; y: number; radius: number }
  /** User force: a velocity change (dvx, dvy) m/s near (x, y). */
  | { type: 'force'; x: number; y: number; radius: number; dvx: number; dvy: number };

/** Container 0 where it is now and where it is going. */
export interface PoseMsg {
  /** Centre, m. */
  x: number;
  y: number;
  /** Degrees, counter-clockwise. */
  tilt: number;
  scale: number;
  targetTilt: number;
  targetScale: number;
  moving: boolean;
}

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
      playing: boolean;
    }
  | {
      type: 'error';
      /** What was being done: the message says why it failed. */
      context: 'load' | 'init' | 'setParams' | 'burst' | 'force' | 'step' | 'message';
      message: string;
      /** The engine stopped (a panic): nothing runs until the next reset. */
      fatal: boolean;
      requestId?: number;
      /** The live setting that was refused (context setParams). */
      key?: LiveKey;
    };

export type ToWorkerType = ToWorker['type'];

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

function isLiveKey(x: unknown): x is LiveKey {
  return typeof x === 'string' && (LIVE_KEYS as readonly string[]).includes(x);
}

export function isToWorker(x: unknown): x is ToWorker {
  if (!isRecord(x)) return false;
  switch (x.type) {
    case 'init':
      return (
        isNum(x.requestId) && typeof x.scene === 'string' && isNozzle(x.nozzle) && typeof x.wasmUrl === 'string'
      );
    case 'setParams':
      return (
        optionalNum(x.gravity) &&
        optionalNum(x.viscosity) &&
        optionalNum(x.pourRate) &&
        optionalNum(x.tilt) &&
        optionalNum(x.size) &&
        optionalNum(x.capacity) &&
        optionalBool(x.drain) &&
        optionalNum(x.drainWidth)
      );
    case 'play':
    case 'pause':
    case 'step':
      return true;
    case 'burst':
      return isNum(x.x) && isNum(x.y) && isNum(x.radius);
    case 'force':
      return isNum(x.x) && isNum(x.y) && isNum(x.radius) && isNum(x.dvx) && isNum(x.dvy);
    default:
      return false;
  }
}

const ERROR_CONTEXTS: readonly string[] = ['load', 'init', 'setParams', 'burst', 'force', 'step', 'message'];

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
        isDomain(x.domain)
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
        (x.domain === null || isDomain(x.domain))
      );
    case 'stats':
      return (
        isNum(x.time) &&
        isNum(x.count) &&
        isNum(x.simSpeed) &&
        isNum(x.busyMsPerS) &&
        isNum(x.stepMs) &&
        isNum(x.substepsPerFrame) &&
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
        typeof x.playing === 'boolean'
      );
    case 'error':
      return (
        typeof x.context === 'string' &&
        ERROR_CONTEXTS.includes(x.context) &&
        typeof x.message === 'string' &&
        typeof x.fatal === 'boolean' &&
        optionalNum(x.requestId) &&
        (x.key === undefined || isLiveKey(x.key))
      );
    default:
      return false;
  }
}
