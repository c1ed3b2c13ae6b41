// Typed wrapper over rill.wasm's C-ABI exports (crates/rill-wasm). Works in
// a browser (a page or a worker) and in Node.
//
// Per-particle data is read through typed-array views straight over wasm
// memory. Any call into the module may grow memory, which detaches every
// view made before; so views are made fresh on each read and never kept.

import { BODY_FLOATS } from './types.js';
import type { BodyStateIn, ContainerPose } from './types.js';
import { checkThreadExports, isThreaded, readLastError, sharedMemory, startPool } from './threads.js';
import type { PoolWorker, SpawnThread, ThreadExports } from './threads.js';
import { FUNCTIONS, SCALAR, SCALAR_COUNT } from './exports.gen.js';
import type { RillExports } from './exports.gen.js';
import type { RillScene } from './scene.gen.js';

/** Where `Engine.load` finds the single-thread module: its bytes, a
 * compiled module, or its address (a URL or a path, fetched in a browser
 * and read from disk in Node). Default: the `rill.wasm` beside this file. */
export type WasmSource = WebAssembly.Module | BufferSource | URL | string;

/** Node's `fs` as far as reading the module needs it (no Node types in a
 * browser build). */
interface NodeFs {
  readFileSync(path: URL | string): Uint8Array;
}
interface NodeProcess {
  getBuiltinModule?: (id: string) => unknown;
  cwd?: () => string;
}

async function compileFrom(source: WasmSource): Promise<WebAssembly.Module> {
  if (source instanceof WebAssembly.Module) return source;
  if (typeof source !== 'string' && !(source instanceof URL)) return WebAssembly.compile(source);
  // A relative address is the page's in a browser, the working directory's
  // in Node.
  const proc = (globalThis as { process?: NodeProcess }).process;
  const page = (globalThis as { location?: { href: string } }).location?.href;
  const cwd = proc?.cwd?.();
  const base = page ?? (cwd === undefined ? undefined : `file://${cwd.replace(/\/?$/, '/')}`);
  const url = source instanceof URL ? source : new URL(source, base);
  if (url.protocol === 'file:') {
    const fs = proc?.getBuiltinModule?.('node:fs') as NodeFs | undefined;
    if (fs === undefined) throw new EngineError(`cannot read ${url.href}: no file system here`, true);
    return WebAssembly.compile(fs.readFileSync(url) as Uint8Array<ArrayBuffer>);
  }
  const response = await fetch(url);
  if (!response.ok) throw new EngineError(`cannot load ${url.href}: HTTP ${String(response.status)}`, true);
  const bytes = await response.arrayBuffer();
  // A development server that bundled the package elsewhere answers the
  // module's address with its page: say so, not "expected magic word".
  const magic = new Uint8Array(bytes, 0, Math.min(4, bytes.byteLength));
  if (magic.length < 4 || magic[0] !== 0 || magic[1] !== 0x61 || magic[2] !== 0x73 || magic[3] !== 0x6d) {
    const type = response.headers.get('content-type') ?? 'no content type';
    throw new EngineError(
      `${url.href} is not a WebAssembly module (${type}): where a bundler moved this package's code away ` +
        "from its rill.wasm (Vite's development server: optimizeDeps: { exclude: ['rill-sph'] }), pass the " +
        "module's address, World.fromScene(scene, wasmUrl)",
      true,
    );
  }
  return WebAssembly.compile(bytes);
}

let shared: Promise<Engine> | null = null;



export interface Outlet {
  /** Centre, local frame, m. */
  at: [number, number];
  /** m, local (at scale 1). */
  width: number;
  open: boolean;
}

export interface Nozzle {
  position: [number, number];
  direction: [number, number];
  width: number;
  speed: number;
  rate: number;
}

/** The liquid's force on a body: N and N·m per metre of depth. */
export interface BodyForce {
  fx: number;
  fy: number;
  torque: number;
}

export interface Flow {
  /** Particles added and removed since the start. */
  added: number;
  removed: number;
  /** particles/s over the last 0.5 s. */
  inflow: number;
  outflow: number;
  /** m² per metre of depth. */
  particleVolume: number;
}

/** The separate bodies of liquid, and the largest one's size and shape
 * (`World.blobs`). */
export interface Blobs {
  /** Separate bodies: particles closer than 2 spacings are one; a lone
   * particle is one. */
  count: number;
  /** The largest one's particles. */
  largestParticles: number;
  /** Its area N dx², m² per metre of depth. */
  largestArea: number;
  /** Its outline's length, m (0 for a blob too small to have one). */
  largestPerimeter: number;
  /** Its circularity 4πA/P²: 1 for a disk, π/4 for a square, 0 without an
   * outline. */
  largestCircularity: number;
}

/** A refusal or failure reported by the engine, with its text
 * (`field: message`). */
export class EngineError extends Error {
  constructor(
    message: string,
    /** The module trapped (a panic): this instance must not be used again. */
    readonly fatal: boolean,
  ) {
    super(message);
    this.name = 'EngineError';
  }
}

function checkExports(e: WebAssembly.Exports): RillExports {
  if (!(e.memory instanceof WebAssembly.Memory)) throw new EngineError('rill.wasm exports no memory', true);
  const missing = FUNCTIONS.filter((name) => typeof e[name] !== 'function');
  if (missing.length > 0) {
    throw new EngineError(`rill.wasm lacks ${missing.join(', ')}: rebuild it (npm run wasm)`, true);
  }
  return e as unknown as RillExports;
}

const encoder = new TextEncoder();

/** One instance of the module. */
export class Engine {
  private readonly x: RillExports;
  /** Set once the module has trapped. */
  private broken: string | null = null;
  /** The threaded module's pool workers (none for the single-thread one). */
  private pool: PoolWorker[] = [];
  /** The threaded module's own exports (null for the single-thread one). */
  private threadExports: ThreadExports | null = null;

  private constructor(exports: WebAssembly.Exports) {
    this.x = checkExports(exports);
    this.x.rill_init();
  }

  /**
   * The single-thread module, compiled and instantiated: from `wasm`, or
   * (without it) the `rill.wasm` shipped beside this file, loaded once and
   * shared by every later call without `wasm`.
   */
  static async load(wasm?: WasmSource): Promise<Engine> {
    if (wasm !== undefined) return Engine.instantiate(await compileFrom(wasm));
    shared ??= compileFrom(new URL('./rill.wasm', import.meta.url)).then((m) => Engine.instantiate(m));
    return shared;
  }

  /** The single-thread module (rill.wasm). */
  static async instantiate(module: WebAssembly.Module): Promise<Engine> {
    if (isThreaded(module)) throw new EngineError('this is the threaded module: use Engine.threaded', true);
    const instance = await WebAssembly.instantiate(module, {});
    return new Engine(instance.exports);
  }

  /**
   * The threaded module (rill-mt.wasm) over a fresh shared memory,
   * its loops on a pool of `threads` workers that `spawn` starts (see
   * threads.ts). Only where the calling thread may wait (a worker, or Node).
   */
  static async threaded(
    module: WebAssembly.Module,
    threads: number,
    spawn: SpawnThread,
    failures?: string,
  ): Promise<Engine> {
    if (!isThreaded(module)) throw new EngineError('this is the single-thread module: use Engine.instantiate', true);
    const memory = sharedMemory();
    const instance = await WebAssembly.instantiate(module, { env: { memory } });
    const engine = new Engine({ ...instance.exports, memory });
    const x = checkThreadExports(instance.exports);
    if (typeof x === 'string') throw new EngineError(`rill-mt.wasm lacks ${x}: rebuild it (npm run wasm)`, true);
    try {
      engine.pool = await startPool(x, module, memory, threads, spawn, () => engine.lastError(), failures);
      engine.threadExports = x;
    } catch (e) {
      throw new EngineError(e instanceof Error ? e.message : String(e), true);
    }
    return engine;
  }

  /** Panics on a pool thread, which never returns: for the browser test of
   * a pool thread's failure (threads.rs `rill_debug_pool_panic`). Throws
   * for the single-thread module. */
  debugPoolPanic(): void {
    const x = this.threadExports;
    if (x === null) throw new EngineError('the engine runs on one thread: it has no pool', false);
    this.call(() => {
      if (x.rill_debug_pool_panic() !== 1) throw new EngineError(this.lastError(), false);
    });
  }

  /** Threads the engine's loops run on (1 for the single-thread module). */
  get threads(): number {
    return Math.max(1, this.pool.length);
  }

  /** Stops the pool's workers: the engine must not be used again. */
  dispose(): void {
    for (const w of this.pool) w.terminate();
    this.pool = [];
    this.broken ??= 'the engine was disposed';
  }

  static async compile(bytes: BufferSource): Promise<WebAssembly.Module> {
    return WebAssembly.compile(bytes);
  }

  /** Memory bytes now (for tests of the view handling). */
  get memoryBytes(): number {
    return this.x.memory.buffer.byteLength;
  }

  lastError(): string {
    return readLastError(this.x, this.x.memory) ?? 'unknown engine error';
  }

  /**
   * Runs a call into the module; a trap (Rust panic → `unreachable`)
   * becomes a fatal EngineError carrying the panic message.
   */
  call<T>(f: (x: RillExports) => T): T {
    if (this.broken !== null) throw new EngineError(this.broken, true);
    try {
      return f(this.x);
    } catch (e) {
      if (e instanceof WebAssembly.RuntimeError) {
        const why = readLastError(this.x, this.x.memory) ?? e.message;
        this.broken = `the engine stopped: ${why}`;
        throw new EngineError(this.broken, true);
      }
      throw e;
    }
  }

  /** Builds a world from a scene (object or JSON text); throws EngineError
   * with the field and reason if the scene is refused. */
  createWorld(scene: RillScene | string): World {
    const bytes = encoder.encode(typeof scene === 'string' ? scene : JSON.stringify(scene));
    const handle = this.call((x) => {
      const ptr = x.rill_alloc(bytes.length) >>> 0;
      new Uint8Array(x.memory.buffer, ptr, bytes.length).set(bytes);
      const h = x.rill_world_new(ptr, bytes.length) >>> 0;
      x.rill_free(ptr, bytes.length);
      return h;
    });
    if (handle === 0) throw new EngineError(this.lastError(), false);
    return new World(this, handle);
  }
}

/** A world inside an Engine. */
export class World {
  private freed = false;

  /**
   * A world from a scene (an object of the scene file's type, or its JSON
   * text), in the engine `Engine.load(wasm)` gives. Throws EngineError with
   * the field and the reason where the scene is refused.
   */
  static async fromScene(scene: RillScene | string, wasm?: WasmSource): Promise<World> {
    const engine = await Engine.load(wasm);
    return engine.createWorld(scene);
  }

  constructor(
    private readonly engine: Engine,
    private readonly handle: number,
  ) {}

  private ok(status: number): void {
    if (status !== 1) throw new EngineError(this.engine.lastError(), false);
  }

  private get h(): number {
    if (this.freed) throw new EngineError('world already freed', false);
    return this.handle;
  }

  step(dt: number): void {
    this.ok(this.engine.call((x) => x.rill_step(this.h, dt)));
  }

  /** One of the world's scalar readouts (exports.gen.ts, `SCALAR`), read
   * from the block `rill_scalars` fills. */
  private scalar(i: number): number {
    return this.engine.call((x) => {
      const ptr = x.rill_scalars(this.h) >>> 0;
      if (ptr === 0) throw new EngineError(this.engine.lastError(), false);
      return new Float64Array(x.memory.buffer, ptr, SCALAR_COUNT)[i] ?? Number.NaN;
    });
  }

  get count(): number {
    return this.scalar(SCALAR.count);
  }
  /** s. */
  get time(): number {
    return this.scalar(SCALAR.time);
  }
  get capacity(): number {
    return this.scalar(SCALAR.capacity);
  }
  /** m. */
  get spacing(): number {
    return this.scalar(SCALAR.spacing);
  }
  /** kg/m³. */
  get restDensity(): number {
    return this.scalar(SCALAR.restDensity);
  }
  /** m² per metre of depth. */
  get particleVolume(): number {
    return this.scalar(SCALAR.particleVolume);
  }
  get lastSubsteps(): number {
    return this.scalar(SCALAR.lastSubsteps);
  }
  /** s. */
  get lastDtMax(): number {
    return this.scalar(SCALAR.lastDtMax);
  }
  /** The next substep's length, s: step pieces of at least this (×0.999). */
  get stableDt(): number {
    return this.engine.call((x) => x.rill_stable_dt(this.h));
  }
  get lastGuardCorrections(): number {
    return this.scalar(SCALAR.lastGuardCorrections);
  }

  /** A view of `n` f32 at the pointer `f` returns, valid until the next call. */
  private view(f: (x: RillExports) => number, n: number): Float32Array {
    return this.engine.call((x) => {
      const ptr = f(x) >>> 0;
      return n === 0 ? new Float32Array(0) : new Float32Array(x.memory.buffer, ptr, n);
    });
  }

  /** Positions x, y (m), interleaved: a view valid until the next call. */
  positionsView(): Float32Array {
    return this.view((x) => x.rill_positions(this.h), 2 * this.count);
  }
  velocitiesView(): Float32Array {
    return this.view((x) => x.rill_velocities(this.h), 2 * this.count);
  }
  densitiesView(): Float32Array {
    return this.view((x) => x.rill_densities(this.h), this.count);
  }
  /** Wall segments (ax, ay, bx, by), m: a copy. */
  walls(): Float32Array {
    const n = this.engine.call((x) => x.rill_walls_len(this.h));
    return this.view((x) => x.rill_walls(this.h), n).slice();
  }

  /** Changes whenever the walls are made anew (a container moved, an
   * outlet changed). */
  get wallsVersion(): number {
    return this.scalar(SCALAR.wallsVersion);
  }
  get containerCount(): number {
    return this.scalar(SCALAR.containerCount);
  }

  /** Runs a readout export and copies the f64 values it left. */
  private readout(f: (x: RillExports) => number): number[] {
    return this.engine.call((x) => {
      if (f(x) !== 1) throw new EngineError(this.engine.lastError(), false);
      const n = x.rill_out_len(this.h);
      if (n === 0) return [];
      const ptr = x.rill_out(this.h) >>> 0;
      return Array.from(new Float64Array(x.memory.buffer, ptr, n));
    });
  }

  /** Turns and scales container `index` towards the target (degrees,
   * scale); the walls move while the world steps. */
  setContainerPose(index: number, tiltDeg: number, scale: number): void {
    this.ok(this.engine.call((x) => x.rill_set_container_pose(this.h, index, tiltDeg, scale)));
  }
  /** A container's pose: where it is and where it is turning or growing to. */
  containerPose(index: number): ContainerPose {
    const [x = 0, y = 0, tilt = 0, scale = 1, targetTilt = 0, targetScale = 1, moving = 0] = this.readout((e) =>
      e.rill_container_pose(this.h, index),
    );
    return { x, y, tilt, scale, targetTilt, targetScale, moving: moving !== 0 };
  }
  /** The outline at the current pose, world m. */
  containerOutline(index: number): [number, number][] {
    const v = this.readout((e) => e.rill_container_outline(this.h, index));
    const out: [number, number][] = [];
    for (let k = 0; k + 1 < v.length; k += 2) out.push([v[k] ?? 0, v[k + 1] ?? 0]);
    return out;
  }
  outlets(index: number): Outlet[] {
    const v = this.readout((e) => e.rill_outlets(this.h, index));
    const out: Outlet[] = [];
    for (let k = 0; k + 3 < v.length; k += 4) {
      out.push({ at: [v[k] ?? 0, v[k + 1] ?? 0], width: v[k + 2] ?? 0, open: v[k + 3] === 1 });
    }
    return out;
  }
  setOutlet(index: number, outlet: number, open: boolean, width: number): void {
    this.ok(this.engine.call((x) => x.rill_set_outlet(this.h, index, outlet, open ? 1 : 0, width)));
  }
  setEmitter(index: number, n: Nozzle): void {
    this.ok(
      this.engine.call((x) =>
        x.rill_set_emitter(
          this.h,
          index,
          n.position[0],
          n.position[1],
          n.direction[0],
          n.direction[1],
          n.width,
          n.speed,
          n.rate,
        ),
      ),
    );
  }
  setMaxParticles(max: number): void {
    this.ok(this.engine.call((x) => x.rill_set_max_particles(this.h, max)));
  }
  /** The state hash (16 hex digits): equal for bit-identical states, in
   * this module and in a native build of the same scene and calls. */
  stateHash(): string {
    const [hi = 0, lo = 0] = this.readout((e) => e.rill_state_hash(this.h));
    return hi.toString(16).padStart(8, '0') + lo.toString(16).padStart(8, '0');
  }
  flow(): Flow {
    const [added = 0, removed = 0, inflow = 0, outflow = 0, particleVolume = 0] = this.readout((e) =>
      e.rill_flow(this.h),
    );
    return { added, removed, inflow, outflow, particleVolume };
  }
  /** The blobs of liquid. Its cost grows with the particles: take it now
   * and then, not every frame at 50,000. */
  blobs(): Blobs {
    const [count = 0, largestParticles = 0, largestArea = 0, largestPerimeter = 0, largestCircularity = 0] =
      this.readout((e) => e.rill_blobs(this.h));
    return { count, largestParticles, largestArea, largestPerimeter, largestCircularity };
  }
  /** The free surface above the container's lowest point, m; null when
   * it holds no liquid. */
  fillLevel(index: number): number | null {
    const [v = Number.NaN] = this.readout((e) => e.rill_fill_level(this.h, index));
    return Number.isNaN(v) ? null : v;
  }
  /** m² per metre of depth. */
  liquidVolume(index: number): number {
    const [v = 0] = this.readout((e) => e.rill_liquid_volume(this.h, index));
    return v;
  }
  /** Pa at each probe, null where no liquid is near it. */
  probePressures(index: number): (number | null)[] {
    return this.readout((e) => e.rill_probe_pressures(this.h, index)).map((v) => (Number.isNaN(v) ? null : v));
  }
  /** [min x, min y, max x, max y], m. */
  domain(): [number, number, number, number] {
    const [a = 0, b = 0, c = 0, d = 0] = this.readout((e) => e.rill_domain(this.h));
    return [a, b, c, d];
  }

  get bodyCount(): number {
    return this.scalar(SCALAR.bodyCount);
  }
  /** Every body's state, BODY_FLOATS (types.ts) f32 each: a view valid
   * until the next call. */
  bodiesView(): Float32Array {
    const n = this.bodyCount;
    return this.view((x) => x.rill_bodies(this.h), BODY_FLOATS * n);
  }
  /** Body `k`'s outline in its own frame, x, y pairs, m: a copy. */
  bodyOutline(k: number): Float32Array {
    const n = this.engine.call((x) => x.rill_body_outline_len(this.h, k));
    if (n === 0) throw new EngineError(`bodies[${String(k)}]: no such body`, false);
    return this.view((x) => x.rill_body_outline(this.h, k), n).slice();
  }
  /** Drops in a body (a scene `bodies` entry as JSON); returns its index.
   * Throws EngineError with the engine's reason if it is refused. */
  addBody(json: string): number {
    const bytes = encoder.encode(json);
    const k = this.engine.call((x) => {
      const ptr = x.rill_alloc(bytes.length) >>> 0;
      new Uint8Array(x.memory.buffer, ptr, bytes.length).set(bytes);
      const r = x.rill_add_body(this.h, ptr, bytes.length);
      x.rill_free(ptr, bytes.length);
      return r;
    });
    if (k < 0) throw new EngineError(this.engine.lastError(), false);
    return k;
  }
  /** Pulls body `k`'s point (gx, gy) (its frame, m) towards (tx, ty) (m). */
  dragBody(k: number, gx: number, gy: number, tx: number, ty: number): void {
    this.ok(this.engine.call((x) => x.rill_drag_body(this.h, k, gx, gy, tx, ty)));
  }
  releaseBody(k: number): void {
    this.ok(this.engine.call((x) => x.rill_release_body(this.h, k)));
  }
  clearBodies(): void {
    this.ok(this.engine.call((x) => x.rill_clear_bodies(this.h)));
  }
  /** Gives body `k`, moved by another rigid-body engine (`"external": true`),
   * the state that engine has now: centre of mass (m), angle (rad), velocity
   * (m/s), angular velocity (rad/s). Over the next step it moves freely under
   * gravity and the liquid; then `bodyForce(k)` is the liquid's mean force on
   * it for the other engine to apply over the same time
   * (`rill::World::set_body_state`). */
  setBodyState(k: number, s: BodyStateIn): void {
    this.ok(
      this.engine.call((x) =>
        x.rill_set_body_state(this.h, k, s.x, s.y, s.angle, s.vx, s.vy, s.omega),
      ),
    );
  }
  /** The liquid's force on body `k` averaged over the last step: N and N·m
   * per metre of depth (torque counter-clockwise about its centre of mass). */
  bodyForce(k: number): BodyForce {
    const [fx = 0, fy = 0, torque = 0] = this.readout((e) => e.rill_body_force(this.h, k));
    return { fx, fy, torque };
  }

  setGravity(gx: number, gy: number): void {
    this.ok(this.engine.call((x) => x.rill_set_gravity(this.h, gx, gy)));
  }
  setViscosity(mu: number): void {
    this.ok(this.engine.call((x) => x.rill_set_viscosity(this.h, mu)));
  }
  /** Wind over the liquid: the air's velocity (ux, uy) m/s and the drag
   * coefficient C_D ((0, 0): calm). */
  setWind(ux: number, uy: number, dragCoefficient: number): void {
    this.ok(this.engine.call((x) => x.rill_set_wind(this.h, ux, uy, dragCoefficient)));
  }
  setEmitterRate(index: number, rate: number): void {
    this.ok(this.engine.call((x) => x.rill_set_emitter_rate(this.h, index, rate)));
  }
  /** Particles added. */
  burst(cx: number, cy: number, radius: number): number {
    const n = this.engine.call((x) => x.rill_burst(this.h, cx, cy, radius));
    if (n < 0) throw new EngineError(this.engine.lastError(), false);
    return n;
  }
  /** An explosion: `impulse` N·s per metre of depth, radially, over the
   * liquid within `radius` m of (cx, cy); returns the particles pushed. */
  explode(cx: number, cy: number, impulse: number, radius: number): number {
    const n = this.engine.call((x) => x.rill_explode(this.h, cx, cy, impulse, radius));
    if (n < 0) throw new EngineError(this.engine.lastError(), false);
    return n;
  }
  push(cx: number, cy: number, radius: number, dvx: number, dvy: number): void {
    this.ok(this.engine.call((x) => x.rill_push(this.h, cx, cy, radius, dvx, dvy)));
  }
  /** Pa, or null where no liquid is near. */
  pressureAt(px: number, py: number): number | null {
    const p = this.engine.call((x) => x.rill_pressure_at(this.h, px, py));
    return Number.isNaN(p) ? null : p;
  }
  maxSpeed(): number {
    return this.engine.call((x) => x.rill_max_speed(this.h));
  }
  maxDensityError(): number {
    return this.engine.call((x) => x.rill_max_density_error(this.h));
  }

  free(): void {
    if (this.freed) return;
    this.freed = true;
    try {
      this.engine.call((x) => {
        x.rill_world_free(this.handle);
      });
    } catch {
      // A broken instance is dropped whole; nothing to free.
    }
  }
}
