// Messages between the page (main thread) and the simulation worker. The
// main thread never waits for an answer: it sends commands and draws the
// latest `frame` it got. Both sides check what they receive with the guards
// below, since a structured-clone message is untyped at run time.

/** Main thread → worker. */
export type ToWorker =
  /** Build a world from scene JSON. On success the worker answers `ready`,
   * on failure `error` and the previous world keeps running. `wasmUrl` is
   * absolute: the worker's own URL says nothing about where the page's
   * static files are. */
  | { type: 'init'; requestId: number; scene: string; probe: [number, number]; wasmUrl: string }
  /** Live settings of the running world; each one is optional. */
  | { type: 'setParams'; gravity?: number; viscosity?: number; pourRate?: number }
  | { type: 'play' }
  | { type: 'pause' }
  /** One frame (1/60 s of simulated time), when paused. */
  | { type: 'step' }
  /** Back to the last scene's start (empty, or the initial fill). */
  | { type: 'reset' }
  /** A disc of liquid at (x, y), m. */
  | { type: 'burst'; x: number; y: number; radius: number }
  /** User force: a velocity change (dvx, dvy) m/s near (x, y). */
  | { type: 'force'; x: number; y: number; radius: number; dvx: number; dvy: number };

/** Worker → main thread. */
export type FromWorker =
  | {
      type: 'ready';
      requestId: number;
      /** Wall segments (ax, ay, bx, by), m. */
      walls: Float32Array;
      spacing: number;
      capacity: number;
      /** m/ρ₀, m² per metre of depth. */
      particleVolume: number;
      restDensity: number;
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

function isPair(x: unknown): x is [number, number] {
  return Array.isArray(x) && x.length === 2 && isNum(x[0]) && isNum(x[1]);
}

export function isToWorker(x: unknown): x is ToWorker {
  if (!isRecord(x)) return false;
  switch (x.type) {
    case 'init':
      return (
        isNum(x.requestId) && typeof x.scene === 'string' && isPair(x.probe) && typeof x.wasmUrl === 'string'
      );
    case 'setParams':
      return optionalNum(x.gravity) && optionalNum(x.viscosity) && optionalNum(x.pourRate);
    case 'play':
    case 'pause':
    case 'step':
    case 'reset':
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
        x.walls instanceof Float32Array &&
        isNum(x.spacing) &&
        isNum(x.capacity) &&
        isNum(x.particleVolume) &&
        isNum(x.restDensity)
      );
    case 'frame':
      return (
        isNum(x.count) &&
        isNum(x.time) &&
        x.positions instanceof Float32Array &&
        x.velocities instanceof Float32Array &&
        x.positions.length === 2 * x.count &&
        x.velocities.length === 2 * x.count &&
        typeof x.playing === 'boolean'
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
        optionalNum(x.requestId)
      );
    default:
      return false;
  }
}
