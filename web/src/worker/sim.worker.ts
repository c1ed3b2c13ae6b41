// The simulation worker: owns the engine, steps it on its own clock (see
// pacer.ts) and posts frames. The page never waits on it.

import { isToWorker } from '../protocol';
import type { FromWorker, ToWorker } from '../protocol';
import { FRAME_DT } from '../scene';
import { Engine, EngineError } from './engine';
import type { World } from './engine';
import { Pacer, runTick, TICK_MS } from './pacer';

/** What this file uses of the worker global (the DOM lib types `self` as a
 * Window; the app is compiled with the DOM lib, not WebWorker). */
interface WorkerScope {
  postMessage(message: FromWorker, transfer?: Transferable[]): void;
  addEventListener(type: 'message', listener: (e: MessageEvent<unknown>) => void): void;
}
const scope = self as unknown as WorkerScope;

/** How often measurements (pressure probe, max speed) are sent, ms. */
const STATS_MS = 250;

interface Live {
  gravity?: number;
  viscosity?: number;
  pourRate?: number;
}

const state = {
  module: null as Promise<WebAssembly.Module> | null,
  moduleUrl: '',
  engine: null as Engine | null,
  world: null as World | null,
  /** Scene of the running world, for reset. */
  scene: '',
  probe: [0, 0] as [number, number],
  /** Setters applied since the scene was built: reset re-applies them. */
  live: {} as Live,
  playing: false,
  timer: 0 as ReturnType<typeof setTimeout> | 0,
  /** A tick queued through `immediate` (not cancellable: it checks). */
  immediatePending: false,
  lastTick: 0,
  lastStats: 0,
  lastStepMs: 0,
  pacer: new Pacer(),
};

function post(m: FromWorker, transfer: Transferable[] = []): void {
  scope.postMessage(m, transfer);
}

function message(e: unknown): string {
  return e instanceof Error ? e.message : String(e);
}

function report(context: Extract<FromWorker, { type: 'error' }>['context'], e: unknown, requestId?: number): void {
  const fatal = e instanceof EngineError && e.fatal;
  if (fatal) {
    // The instance trapped: drop it whole; the next init or reset makes a
    // fresh one from the compiled module.
    state.world = null;
    state.engine = null;
    stop();
  }
  post({
    type: 'error',
    context,
    message: message(e),
    fatal,
    ...(requestId === undefined ? {} : { requestId }),
  });
}

async function engine(wasmUrl: string): Promise<Engine> {
  if (state.module === null || state.moduleUrl !== wasmUrl) {
    state.moduleUrl = wasmUrl;
    state.module = fetch(wasmUrl).then(async (r) => {
      if (!r.ok) throw new Error(`cannot load ${wasmUrl}: HTTP ${String(r.status)}`);
      return Engine.compile(await r.arrayBuffer());
    });
  }
  state.engine ??= await Engine.instantiate(await state.module);
  return state.engine;
}

function applyLive(w: World, live: Live): void {
  if (live.gravity !== undefined) w.setGravity(0, -live.gravity);
  if (live.viscosity !== undefined) w.setViscosity(live.viscosity);
  if (live.pourRate !== undefined) w.setEmitterRate(0, live.pourRate);
}

function postFrame(): void {
  const w = state.world;
  if (w === null) return;
  const count = w.count;
  const time = w.time;
  // Copies (slice) so they can be transferred; the views themselves are
  // over wasm memory and must not leave the worker.
  const positions = w.positionsView().slice();
  const velocities = w.velocitiesView().slice();
  post({ type: 'frame', count, time, positions, velocities, playing: state.playing }, [
    positions.buffer,
    velocities.buffer,
  ]);
}

function postStats(): void {
  const w = state.world;
  if (w === null) return;
  state.lastStats = performance.now();
  post({
    type: 'stats',
    time: w.time,
    count: w.count,
    simSpeed: state.playing ? state.pacer.simSpeed() : 0,
    busyMsPerS: state.pacer.busyMsPerS(),
    stepMs: state.lastStepMs,
    substepsPerFrame: state.pacer.substepsPerFrame(),
    probePressure: w.pressureAt(state.probe[0], state.probe[1]),
    maxSpeed: w.maxSpeed(),
    maxDensityError: w.maxDensityError(),
    guardCorrections: w.lastGuardCorrections,
    playing: state.playing,
  });
}

/** Steps `dt` of simulated time as one engine call; returns its substeps. */
function stepOnce(w: World, dt: number): number {
  const t0 = performance.now();
  w.step(dt);
  state.lastStepMs = performance.now() - t0;
  return w.lastSubsteps;
}

// setTimeout(0) is clamped to 4 ms once nested, which would idle the
// worker a quarter of the time when it is behind; a message to itself runs
// as soon as the queue is free.
const channel = new MessageChannel();
channel.port1.onmessage = () => {
  state.immediatePending = false;
  tick();
};

function schedule(delayMs: number): void {
  if (delayMs > 0) {
    state.timer = setTimeout(tick, delayMs);
  } else if (!state.immediatePending) {
    state.immediatePending = true;
    channel.port2.postMessage(null);
  }
}

function tick(): void {
  if (state.timer !== 0) clearTimeout(state.timer);
  state.timer = 0;
  const w = state.world;
  if (!state.playing || w === null) return;
  const now = performance.now();
  let r;
  try {
    r = runTick(
      state.pacer,
      now - state.lastTick,
      // One whole stable substep at least, sized from the state now: sizing
      // from the last substep taken ratchets down (a piece a little longer
      // than a substep is split in two halves, and the next piece is half).
      () => 0.999 * w.stableDt,
      (dt) => stepOnce(w, dt),
      () => performance.now(),
    );
    state.lastTick = now;
    postFrame();
    if (performance.now() - state.lastStats >= STATS_MS) postStats();
  } catch (e) {
    state.playing = false;
    report('step', e);
    return;
  }
  // Behind real time: go again at once (after pending messages), so the
  // worker's thread is never idle while the simulation lags. Else wait for
  // the next display frame's worth of real time.
  schedule(r.behind ? 0 : Math.max(0, TICK_MS - r.spentMs));
}

function start(): void {
  if (state.world === null || state.playing) return;
  state.playing = true;
  state.pacer.reset();
  state.lastTick = performance.now();
  schedule(0);
}

function stop(): void {
  state.playing = false;
  if (state.timer !== 0) clearTimeout(state.timer);
  state.timer = 0;
  state.pacer.reset();
}

/** Builds a world; the old one keeps running if this fails. */
async function build(scene: string, live: Live): Promise<World> {
  const e = await engine(state.moduleUrl);
  const w = e.createWorld(scene);
  try {
    applyLive(w, live);
  } catch (err) {
    w.free();
    throw err;
  }
  return w;
}

function replaceWorld(w: World): void {
  state.world?.free();
  state.world = w;
  post({
    type: 'ready',
    requestId: 0,
    walls: w.walls(),
    spacing: w.spacing,
    capacity: w.capacity,
    particleVolume: w.particleVolume,
    restDensity: w.restDensity,
  });
}

async function handle(m: ToWorker): Promise<void> {
  switch (m.type) {
    case 'init': {
      try {
        await engine(m.wasmUrl);
        const w = await build(m.scene, {});
        state.scene = m.scene;
        state.probe = m.probe;
        state.live = {};
        state.world?.free();
        state.world = w;
        post({
          type: 'ready',
          requestId: m.requestId,
          walls: w.walls(),
          spacing: w.spacing,
          capacity: w.capacity,
          particleVolume: w.particleVolume,
          restDensity: w.restDensity,
        });
        postFrame();
        postStats();
      } catch (e) {
        report('init', e, m.requestId);
      }
      return;
    }
    case 'setParams': {
      const w = state.world;
      if (w === null) return;
      // One setter at a time: each is all-or-nothing in the engine, and a
      // refused one must not block the others.
      const { gravity, viscosity, pourRate } = m;
      const trySet = (f: () => void, key: keyof Live, v: number): void => {
        try {
          f();
          state.live[key] = v;
        } catch (e) {
          report('setParams', e);
        }
      };
      if (gravity !== undefined) trySet(() => { w.setGravity(0, -gravity); }, 'gravity', gravity);
      if (viscosity !== undefined) trySet(() => { w.setViscosity(viscosity); }, 'viscosity', viscosity);
      if (pourRate !== undefined) trySet(() => { w.setEmitterRate(0, pourRate); }, 'pourRate', pourRate);
      return;
    }
    case 'play':
      start();
      return;
    case 'pause':
      stop();
      postFrame();
      postStats();
      return;
    case 'step': {
      const w = state.world;
      stop();
      if (w === null) return;
      try {
        stepOnce(w, FRAME_DT);
        postFrame();
        postStats();
      } catch (e) {
        report('step', e);
      }
      return;
    }
    case 'reset': {
      const wasPlaying = state.playing;
      stop();
      try {
        replaceWorld(await build(state.scene, state.live));
        postFrame();
        postStats();
        if (wasPlaying) start();
      } catch (e) {
        report('init', e);
      }
      return;
    }
    case 'burst': {
      const w = state.world;
      if (w === null) return;
      try {
        w.burst(m.x, m.y, m.radius);
        if (!state.playing) postFrame();
      } catch (e) {
        report('burst', e);
      }
      return;
    }
    case 'force': {
      const w = state.world;
      if (w === null) return;
      try {
        w.push(m.x, m.y, m.radius, m.dvx, m.dvy);
      } catch (e) {
        report('force', e);
      }
      return;
    }
  }
}

// Messages are handled strictly in order: an `init` that awaits the module
// must finish before a following `play` runs.
let queue: Promise<void> = Promise.resolve();
scope.addEventListener('message', (e) => {
  const m = e.data;
  if (!isToWorker(m)) {
    post({ type: 'error', context: 'message', message: 'malformed message to the worker', fatal: false });
    return;
  }
  queue = queue.then(() => handle(m)).catch((err: unknown) => {
    report('message', err);
  });
});
