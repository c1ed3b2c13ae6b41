// The simulation worker: owns the engine, steps it on its own clock (see
// pacer.ts) and posts frames. The page never waits on it.

import { isToWorker } from '../protocol';
import type { BodyShape, Domain, FromWorker, LiveKey, NozzleMount, PoseMsg, ToWorker } from '../protocol';
import type { MaterialKind } from '../params';
import { FRAME_DT } from '../scene';
import { applyPose } from '../geometry/presets';
import { Engine, EngineError, threadSupport } from 'rill-sph';
import type { SpawnThread, ThreadReply, World } from 'rill-sph';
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
/** The blob readout's least period, ms. It costs a pass over every
 * particle and a grid over the largest blob, so it is taken at most this
 * often, and for no more than BLOBS_SHARE of the time; every stats message
 * between sends the last one. */
const BLOBS_MS = 1000;
/** The most of the worker's time the blob readout may take. */
const BLOBS_SHARE = 0.02;

const state = {
  /** Compiled modules by URL. */
  modules: new Map<string, Promise<WebAssembly.Module>>(),
  /** The single-thread module's (`threads` 1) or the threaded one's on a
   * pool of `threads` > 1. */
  engine: null as Engine | null,
  /** Why the engine runs on fewer threads than asked, or null. */
  threadNote: null as string | null,
  world: null as World | null,
  /** How the nozzle rides with the container (its rate is the one in force). */
  nozzle: null as NozzleMount | null,
  /** The pose the nozzle was last placed for. */
  nozzlePose: '',
  /** What the last frame sent, to send walls and domain only when new. */
  sentWalls: -1,
  sentDomain: '',
  /** Density and material of each body, in the engine's order (the
   * engine keeps only the density; the material is the page's colour). */
  bodies: [] as { density: number; material: MaterialKind }[],
  playing: false,
  timer: 0 as ReturnType<typeof setTimeout> | 0,
  /** A tick queued through `immediate` (not cancellable: it checks). */
  immediatePending: false,
  lastTick: 0,
  lastStats: 0,
  /** The last blob readout, and when it was taken (performance.now()). */
  blobs: null as { count: number; largestCircularity: number } | null,
  lastBlobs: 0,
  /** When the next blob readout is due, ms after the last. */
  blobsEvery: BLOBS_MS,
  lastStepMs: 0,
  pacer: new Pacer(),
};

function post(m: FromWorker, transfer: Transferable[] = []): void {
  scope.postMessage(m, transfer);
}

function message(e: unknown): string {
  return e instanceof Error ? e.message : String(e);
}

function report(
  context: Extract<FromWorker, { type: 'error' }>['context'],
  e: unknown,
  requestId?: number,
  key?: LiveKey,
): void {
  const fatal = e instanceof EngineError && e.fatal;
  if (fatal) {
    // The instance trapped: drop it whole (with its pool); the next init or
    // reset makes a fresh one from the compiled module.
    state.world = null;
    state.engine?.dispose();
    state.engine = null;
    stop();
  }
  post({
    type: 'error',
    context,
    message: message(e),
    fatal,
    ...(requestId === undefined ? {} : { requestId }),
    ...(key === undefined ? {} : { key }),
  });
}

function compiled(url: string): Promise<WebAssembly.Module> {
  let m = state.modules.get(url);
  if (m === undefined) {
    m = fetch(url).then(async (r) => {
      if (!r.ok) throw new Error(`cannot load ${url}: HTTP ${String(r.status)}`);
      return Engine.compile(await r.arrayBuffer());
    });
    // A failed fetch is tried again at the next init.
    m.catch(() => state.modules.delete(url));
    state.modules.set(url, m);
  }
  return m;
}

/** Starts a pool thread: a worker running thread.worker.ts. */
const spawnThread: SpawnThread = (start) => {
  const w = new Worker(new URL('./thread.worker.ts', import.meta.url), { type: 'module', name: 'rill-thread' });
  const running = new Promise<void>((resolve, reject) => {
    w.onmessage = (e: MessageEvent<ThreadReply>) => {
      if (e.data.type === 'running') resolve();
      else reject(new Error(`a pool thread failed: ${e.data.message}`));
    };
    w.onerror = (e) => {
      reject(new Error(`a pool thread failed: ${e.message}`));
    };
  });
  w.postMessage(start);
  return { worker: w, running };
};

/** The engine for `threads` threads: the threaded module on a pool where
 * memory can be shared and more than one thread is asked for, else the
 * single-thread module, with the reason in `threadNote` when threads were
 * asked for. An engine of the same kind is reused; otherwise the new one is
 * returned beside the current one, which the caller disposes once the new
 * world is made (so a refused scene leaves the running world as it was). */
async function engineFor(m: Extract<ToWorker, { type: 'init' }>): Promise<{ engine: Engine; note: string | null }> {
  const support = threadSupport();
  let note: string | null = null;
  if (m.threads > 1 && support.ok) {
    if (state.engine?.threads === m.threads) return { engine: state.engine, note: null };
    try {
      const e = await Engine.threaded(await compiled(m.wasmThreadsUrl), m.threads, spawnThread, m.failureChannel);
      return { engine: e, note: null };
    } catch (e) {
      note = `the threaded engine did not start (${message(e)})`;
    }
  } else if (m.threads > 1 && !support.ok) {
    note = support.why;
  }
  if (state.engine?.threads === 1) return { engine: state.engine, note };
  return { engine: await Engine.instantiate(await compiled(m.wasmUrl)), note };
}

function poseOf(w: World): PoseMsg {
  return w.containerPose(0);
}

/**
 * Keeps the nozzle under the lid as the container turns and grows: it
 * rides with container 0 (pouring straight down), so it never ends up
 * outside or in a wall. Called after every step; cheap while nothing
 * moves.
 */
function followNozzle(w: World): void {
  const n = state.nozzle;
  if (n === null) return;
  const pose = poseOf(w);
  const key = nozzleKey(pose, n);
  if (key === state.nozzlePose) return;
  placeNozzle(w, pose, n);
  state.nozzlePose = key;
}

function nozzleKey(pose: PoseMsg, n: NozzleMount): string {
  return `${String(pose.tilt)} ${String(pose.scale)} ${String(n.rate)} ${String(n.speed)}`;
}

/** Puts emitter 0 where mount `n` says for the container at `pose`
 * (throws the engine's refusal). */
function placeNozzle(w: World, pose: PoseMsg, n: NozzleMount): void {
  const position = applyPose(pose, [n.x, n.top - n.depth / pose.scale]);
  w.setEmitter(0, {
    position: [position[0], position[1]],
    direction: [0, -1],
    width: n.width,
    speed: n.speed,
    rate: n.rate,
  });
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
  const version = w.wallsVersion;
  const walls = version === state.sentWalls ? null : w.walls();
  state.sentWalls = version;
  const d = w.domain();
  const domain: Domain | null = d.join() === state.sentDomain ? null : d;
  state.sentDomain = d.join();
  const bodies = w.bodiesView().slice();
  const transfer: Transferable[] = [positions.buffer, velocities.buffer, bodies.buffer];
  if (walls !== null) transfer.push(walls.buffer);
  post(
    {
      type: 'frame',
      count,
      time,
      positions,
      velocities,
      playing: state.playing,
      pose: poseOf(w),
      walls,
      domain,
      bodies,
    },
    transfer,
  );
}

/** Tells the page what bodies there are now: their outlines, densities
 * and materials (one message for all; sent only when the set changes). */
function postBodies(w: World, dropped: { requestId: number; index: number } | null): void {
  const n = w.bodyCount;
  const shapes: BodyShape[] = [];
  for (let k = 0; k < n; k++) {
    // A scene's own bodies (none in the app's scenes) count as custom.
    const info = state.bodies[k];
    shapes.push({ outline: w.bodyOutline(k), density: info?.density ?? null, material: info?.material ?? 'custom' });
  }
  post(
    { type: 'bodies', shapes, dropped },
    shapes.map((s) => s.outline.buffer),
  );
}

function postStats(): void {
  const w = state.world;
  if (w === null) return;
  state.lastStats = performance.now();
  const flow = w.flow();
  const outlet = w.outlets(0)[0];
  if (state.blobs === null || state.lastStats - state.lastBlobs >= state.blobsEvery) {
    const b = w.blobs();
    state.blobs = { count: b.count, largestCircularity: b.largestCircularity };
    state.lastBlobs = state.lastStats;
    state.blobsEvery = Math.max(BLOBS_MS, (performance.now() - state.lastStats) / BLOBS_SHARE);
  }
  post({
    type: 'stats',
    time: w.time,
    count: w.count,
    simSpeed: state.playing ? state.pacer.simSpeed() : 0,
    busyMsPerS: state.pacer.busyMsPerS(),
    stepMs: state.lastStepMs,
    substepsPerFrame: state.pacer.substepsPerFrame(),
    stableDt: w.stableDt,
    probePressure: w.probePressures(0)[0] ?? null,
    capacity: w.capacity,
    fillLevel: w.fillLevel(0),
    liquidVolume: w.liquidVolume(0),
    flow: { added: flow.added, removed: flow.removed, inflow: flow.inflow, outflow: flow.outflow },
    outlet: outlet === undefined ? null : { open: outlet.open, width: outlet.width },
    maxSpeed: w.maxSpeed(),
    maxDensityError: w.maxDensityError(),
    guardCorrections: w.lastGuardCorrections,
    blobs: state.blobs,
    playing: state.playing,
  });
}

/** Steps `dt` of simulated time as one engine call; returns its substeps. */
function stepOnce(w: World, dt: number): number {
  const t0 = performance.now();
  w.step(dt);
  followNozzle(w);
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
      // Never under the engine's shortest step, 1e-5 s (rill::MIN_STEP).
      () => Math.max(0.999 * w.stableDt, 1e-5),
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

/** Applies live settings one at a time: each is all-or-nothing in the
 * engine, and a refused one must not block the others. */
function applyLive(w: World, m: Extract<ToWorker, { type: 'setParams' }>): void {
  const trySet = (key: LiveKey, f: () => void): boolean => {
    try {
      f();
      return true;
    } catch (e) {
      // Tilt and size go to the engine in one call: its message names
      // the field it refused.
      const k = key === 'tilt' && e instanceof Error && e.message.includes('.scale') ? 'size' : key;
      report('setParams', e, undefined, k);
      return false;
    }
  };
  const { gravity, viscosity, pourRate, nozzleSpeed, tilt, size, capacity, drain, drainWidth, windX, windY, windDrag } =
    m;
  if (gravity !== undefined) trySet('gravity', () => { w.setGravity(0, -gravity); });
  if (windX !== undefined && windY !== undefined && windDrag !== undefined) {
    trySet('windX', () => { w.setWind(windX, windY, windDrag); });
  }
  if (viscosity !== undefined) trySet('viscosity', () => { w.setViscosity(viscosity); });
  if (pourRate !== undefined) {
    trySet('pourRate', () => {
      const n = state.nozzle;
      if (n === null || nozzleSpeed === undefined) {
        w.setEmitterRate(0, pourRate);
        if (n !== null) state.nozzle = { ...n, rate: pourRate };
        return;
      }
      // Rate and exit speed in one engine call: a faster pour leaves the
      // nozzle faster, and the pair is refused or taken whole.
      const next = { ...n, rate: pourRate, speed: nozzleSpeed };
      const pose = poseOf(w);
      placeNozzle(w, pose, next);
      state.nozzle = next;
      state.nozzlePose = nozzleKey(pose, next);
    });
  }
  let poseOk = true;
  if (tilt !== undefined || size !== undefined) {
    const now = w.containerPose(0);
    poseOk = trySet(tilt !== undefined ? 'tilt' : 'size', () => {
      w.setContainerPose(0, tilt ?? now.targetTilt, size ?? now.targetScale);
    });
  }
  // The capacity follows the size: only once the size is taken.
  if (capacity !== undefined && poseOk) trySet('capacity', () => { w.setMaxParticles(capacity); });
  if (drain !== undefined || drainWidth !== undefined) {
    const o = w.outlets(0)[0];
    if (o !== undefined) {
      trySet(drain !== undefined ? 'drain' : 'drainWidth', () => {
        w.setOutlet(0, 0, drain ?? o.open, drainWidth ?? o.width);
      });
    }
  }
}

function ready(w: World, requestId: number): void {
  post({
    type: 'ready',
    requestId,
    walls: w.walls(),
    spacing: w.spacing,
    capacity: w.capacity,
    particleVolume: w.particleVolume,
    restDensity: w.restDensity,
    pose: poseOf(w),
    domain: w.domain(),
    threads: state.engine?.threads ?? 1,
    threadNote: state.threadNote,
  });
  state.sentWalls = -1;
  state.sentDomain = '';
}

async function handle(m: ToWorker): Promise<void> {
  switch (m.type) {
    case 'init': {
      try {
        const { engine: e, note } = await engineFor(m);
        let w: World;
        try {
          w = e.createWorld(m.scene);
        } catch (err) {
          if (e !== state.engine) e.dispose();
          throw err;
        }
        if (e !== state.engine) {
          // A new engine: the old world lives in the old one's memory.
          state.world = null;
          state.engine?.dispose();
          state.engine = e;
        } else {
          state.world?.free();
        }
        state.threadNote = note;
        state.world = w;
        state.blobs = null;
        state.bodies = [];
        state.nozzle = m.nozzle;
        state.nozzlePose = '';
        state.pacer.reset();
        ready(w, m.requestId);
        postBodies(w, null);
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
      applyLive(w, m);
      if (!state.playing) postFrame();
      // The level and time at the moment the drain opens or closes (the
      // draining law starts from them).
      if (m.drain !== undefined || m.drainWidth !== undefined) postStats();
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
    case 'burst': {
      const w = state.world;
      if (w === null) return;
      try {
        const added = w.burst(m.x, m.y, m.radius);
        if (added === 0) {
          // Nothing to show for the click: say why (issue 18, item 5).
          const full = w.count >= w.capacity;
          post({
            type: 'error',
            context: 'burst',
            fatal: false,
            message: full
              ? `No liquid added: the particle limit (${String(w.capacity)}) is reached. Raise "max particles", open the drain, or press Reset.`
              : 'No liquid added: that spot is already full of liquid (or wall). Click in open space, above the liquid.',
          });
        }
        if (!state.playing) postFrame();
      } catch (e) {
        report('burst', e);
      }
      return;
    }
    case 'explode': {
      const w = state.world;
      if (w === null) return;
      try {
        w.explode(m.x, m.y, m.impulse, m.radius);
        if (!state.playing) postFrame();
      } catch (e) {
        report('explode', e);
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
    case 'dropBody': {
      const w = state.world;
      if (w === null) return;
      const { shape, density, position, material } = m.body;
      try {
        // The scene format's `bodies` entry (crates/rill/src/bodies/def.rs).
        const index = w.addBody(JSON.stringify({ shape, density, position }));
        state.bodies[index] = { density, material };
        postBodies(w, { requestId: m.requestId, index });
        if (!state.playing) postFrame();
      } catch (e) {
        report('dropBody', e, m.requestId);
      }
      return;
    }
    case 'dragBody': {
      const w = state.world;
      if (w === null) return;
      try {
        w.dragBody(m.index, m.gx, m.gy, m.x, m.y);
      } catch (e) {
        report('dragBody', e);
      }
      return;
    }
    case 'releaseBody': {
      const w = state.world;
      if (w === null) return;
      try {
        w.releaseBody(m.index);
      } catch (e) {
        report('dragBody', e);
      }
      return;
    }
    case 'clearBodies': {
      const w = state.world;
      if (w === null) return;
      try {
        w.clearBodies();
        state.bodies = [];
        postBodies(w, null);
        if (!state.playing) postFrame();
      } catch (e) {
        report('clearBodies', e);
      }
      return;
    }
    case 'debugPoolPanic': {
      try {
        // With a pool this does not return: the page hears of it from the
        // failed thread (init's failureChannel).
        if (state.engine === null) throw new Error('no engine yet');
        state.engine.debugPoolPanic();
      } catch (e) {
        report('message', e);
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
