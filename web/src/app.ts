// The page: parameters in, worker commands out, frames in, pixels out.
// The main thread only sends commands and draws the latest frame it has;
// it never waits on the simulation.

import { capacity, changed, effectiveGravity, engineThreads, PARAMS, windVelocity } from './params';
import type { ParamId, Params } from './params';
import { fromQuery, toQuery } from './url';
import { FRAME_DT, jetInterval, layout as makeLayout, particleRate, pourOf, sceneJson, viewBounds } from './scene';
import type { Layout } from './scene';
import type { BodyShape, Domain, FromWorker, LiveKey, LiveSettings, NozzleMount, PoseMsg } from './protocol';
import { bodyAt, bodyDrop, bodyOutline, MATERIAL_COLOUR, readBodies, toBodyFrame } from './bodies';
import type { BodyView } from './bodies';
import { BodyPanel } from './ui/bodies';
import { SimClient } from './sim-client';
import { fillReading } from './physics/fill';
import type { FillReading } from './physics/fill';
import { DrainRun } from './physics/torricelli';
import type { DrainPrediction } from './physics/torricelli';
import { CONTAINER_DEPTH, freeFallSpeed, litres } from './physics/theory';
import { bounds } from './geometry/polygon';
import type { Point } from './geometry/polygon';
import { applyPose, worldOutline } from './geometry/presets';
import { LiquidRenderer } from './renderer/renderer';
import { Overlay } from './renderer/overlay';
import { cssToWorld, fitView, worldToCss } from './renderer/view';
import type { View } from './renderer/view';
import { Controls } from './ui/controls';
import { Readouts } from './ui/readouts';
import { CanvasRecorder, composite, copyText, download, SeriesLog, stamp } from './ui/export';
import { FillPlot } from './ui/plot';
import { actionRefusal, bodyRefusal } from './ui/refusal';
import { TheoryPanel } from './ui/theory';
import { attachKeyboard, buildHelp } from './ui/keyboard';
import { attachPointer } from './ui/pointer';
import * as fmt from './ui/format';
import { isWorkedExample, workedExample } from './worked-example';

/** Radius of a click's burst, m (at least BURST_MIN_SPACINGS spacings). */
export const BURST_RADIUS = 0.025;
const BURST_MIN_SPACINGS = 3;
/** Radius of a click's explosion, m (at least EXPLOSION_MIN_SPACINGS). */
export const EXPLOSION_RADIUS = 0.05;
const EXPLOSION_MIN_SPACINGS = 5;
/** Drag: velocity change per event as a fraction of the pointer's
 * velocity, capped, within a radius of PUSH_RADIUS m. */
const PUSH_GAIN = 0.3;
const PUSH_MAX_DV = 3;
const PUSH_RADIUS = 0.04;
/** Averaging window of the probe pressure, s of simulated time: SPH
 * pressure is noisy from particle to particle and step to step. */
const PRESSURE_WINDOW = 1;
/** Below this the UI says the simulation runs slower than real time. */
const REAL_TIME = 0.95;
/** Tilt within this of 0° counts as upright (for the draining law), °. */
const UPRIGHT_DEG = 0.5;

type Ready = Extract<FromWorker, { type: 'ready' }>;
type FrameMsg = Extract<FromWorker, { type: 'frame' }>;
type StatsMsg = Extract<FromWorker, { type: 'stats' }>;
type BodiesMsg = Extract<FromWorker, { type: 'bodies' }>;

/** The engine's smallest body, in particle spacings (MIN_BODY_SPACINGS in
 * crates/rill/src/bodies/def.rs); shown as a hint, the engine decides. */
const MIN_BODY_SPACINGS = 4;

/** Read-only window onto the app for the console and the end-to-end tests. */
export interface RillDebug {
  state(): {
    ready: boolean;
    playing: boolean;
    count: number;
    capacity: number;
    time: number;
    /** Simulated time of the last measurements (stats). */
    statsTime: number;
    simSpeed: number;
    /** The engine's next substep at the last measurements, s (0 before). */
    stableDt: number;
    spacing: number;
    frames: number;
    fill: FillReading | null;
    /** The engine's fill level, m above the lowest point (null: empty). */
    fillLevel: number | null;
    flow: StatsMsg['flow'] | null;
    /** The drain as the engine has it. */
    outlet: StatsMsg['outlet'];
    /** Container 0 now (from the last frame). */
    pose: PoseMsg;
    law: DrainPrediction | null;
    params: Params;
    renderFormat: string;
    /** Threads the engine runs on, and why fewer than asked (null: as
     * asked). */
    threads: number;
    threadNote: string | null;
  };
  positions(): number[];
  velocities(): number[];
  /** The walls the worker reported with the last frame: (ax, ay, bx, by). */
  walls(): number[];
  /** The container's outline now, world m (the app's preset at the pose). */
  outline(): Point[];
  worldToClient(x: number, y: number): [number, number];
  /** The layout of the running world as built. */
  layout(): Layout;
  /** The bodies of the last frame. */
  bodies(): BodyView[];
  /** The body whose readouts are shown (selected, or the last dropped). */
  selectedBody(): number | null;
  /** Makes a thread of the engine's pool panic (the test of how the page
   * recovers; an error message on one thread). */
  poolPanic(): void;
}

declare global {
  interface Window {
    rill?: RillDebug;
  }
}

function byId<T extends HTMLElement>(id: string, type: new () => T): T {
  const e = document.getElementById(id);
  if (!(e instanceof type)) throw new Error(`page lacks #${id}`);
  return e;
}

function poseOf(l: Layout): PoseMsg {
  const { x, y, tilt, scale } = l.pose;
  return { x, y, tilt, scale, targetTilt: tilt, targetScale: scale, moving: false };
}

/** How the worker keeps the nozzle under the lid (see protocol.ts). */
function nozzleMount(l: Layout, p: Params): NozzleMount {
  return {
    x: l.nozzle.local[0],
    top: 0.5 * p.height,
    depth: l.nozzle.depth,
    width: l.nozzle.width,
    speed: l.nozzle.speed,
    rate: pourOf(l, p).rate,
  };
}

/** The line under the Threads control: what the engine runs on, and why
 * on one thread where more were asked for. */
export function threadNote(w: { threads: number; threadNote: string | null } | null): string {
  if (w === null) return '';
  const on = `Engine on ${String(w.threads)} thread${w.threads === 1 ? '' : 's'}`;
  return w.threadNote === null ? on : `${on}: ${w.threadNote}`;
}

/** The line under the pour rate: the particle rate it takes at the
 * resolution set, and where the seed's 5–500 particles/s lie in litres. */
export function pourNote(p: Params): string {
  const rate = particleRate({ ...p, pour: true });
  const perParticle = p.pourFlow / rate;
  const seed = (n: number): string => fmt.sig3(n * perParticle);
  return (
    `= ${fmt.sig3(rate)} particles/s at ${fmt.count(p.maxParticles)} particles ` +
    `(the seed's 5–500 particles/s: ${seed(5)}–${seed(500)} L/s here)`
  );
}

/** The live settings that carry parameter `id` (one engine call each)
 * for the world built with layout `l`. */
function liveSettings(p: Params, id: ParamId, l: Layout): LiveSettings {
  switch (id) {
    case 'gravity':
    case 'zeroG':
      return { gravity: effectiveGravity(p) };
    case 'viscosity':
      return { viscosity: p.viscosity };
    case 'pour':
    case 'pourFlow': {
      const { rate, speed } = pourOf(l, p);
      return { pourRate: rate, nozzleSpeed: speed };
    }
    case 'tilt':
    case 'size':
      return { tilt: p.tilt, size: p.size, capacity: capacity(p) };
    case 'drain':
    case 'drainWidth':
      return { drain: p.drain, drainWidth: p.drainWidth };
    case 'windSpeed':
    case 'windDirection':
    case 'windDrag': {
      const [windX, windY] = windVelocity(p);
      return { windX, windY, windDrag: p.windDrag };
    }
    default:
      return {};
  }
}

/** Which control a refused live setting belongs to. */
const KEY_PARAM: Record<LiveKey, ParamId> = {
  gravity: 'gravity',
  viscosity: 'viscosity',
  pourRate: 'pourFlow',
  nozzleSpeed: 'pourFlow',
  tilt: 'tilt',
  size: 'size',
  capacity: 'size',
  drain: 'drain',
  drainWidth: 'drainWidth',
  windX: 'windSpeed',
  windY: 'windDirection',
  windDrag: 'windDrag',
};

export class App {
  private params: Params;
  /** The running world's layout, as built. */
  private layout: Layout;
  private readonly client: SimClient;
  private readonly renderer: LiquidRenderer | null = null;
  private readonly overlay: Overlay;
  private readonly controls: Controls;
  private readonly readouts: Readouts;
  private readonly plot: FillPlot;
  /** The readouts over time (CSV), the canvas recorder, and the canvas
   * the liquid and the overlay are drawn into for a PNG or a video. */
  private readonly series = new SeriesLog();
  private readonly recorder = new CanvasRecorder();
  private readonly capture = document.createElement('canvas');
  private pngWanted = false;
  private readonly glCanvas: HTMLCanvasElement;
  private readonly overlayCanvas: HTMLCanvasElement;
  private readonly theory: TheoryPanel;
  private readonly bodyPanel: BodyPanel;
  private readonly status: HTMLElement;
  private readonly playButton: HTMLButtonElement;
  private readonly badge: HTMLElement;
  private readonly wrap: HTMLElement;

  private world: Ready | null = null;
  private frame: FrameMsg | null = null;
  private stats: StatsMsg | null = null;
  /** Container 0 now, its walls and the domain (from the worker). */
  private pose: PoseMsg;
  private walls: Float32Array = new Float32Array(0);
  private domain: Domain | null = null;
  private frames = 0;
  private playing = false;
  private started = false;
  private nextRequest = 1;
  /** Rebuilds sent and not yet answered: request id → the parameters. */
  private readonly pending = new Map<number, { params: Params; id: ParamId | null }>();
  private fill: FillReading | null = null;
  private pressureSamples: { time: number; value: number; predicted: number }[] = [];
  private readonly drainRun = new DrainRun();
  private law: DrainPrediction | null = null;
  private view: View;
  private needsUpload = false;
  private needsDraw = true;
  private drag: { from: Point; to: Point } | null = null;
  /** The bodies as the worker last listed them, and their states in the
   * last frame. */
  private bodyShapes: BodyShape[] = [];
  private bodies: BodyView[] = [];
  /** Shown in the readouts: the hovered body, else the selected one (the
   * last dropped, grabbed or picked from the list). */
  private selected: number | null = null;
  private hovered: number | null = null;
  /** A held body: its index, the grabbed point in its frame, the pointer. */
  private grab: { index: number; local: Point; target: Point } | null = null;
  private lastRaf = 0;
  private frameMs = 0;
  private drawMs = 0;

  constructor() {
    const { params, errors } = fromQuery(location.search);
    this.params = params;
    this.layout = makeLayout(params);
    this.pose = poseOf(this.layout);
    this.status = byId('status', HTMLElement);
    this.playButton = byId('play', HTMLButtonElement);
    this.badge = byId('speed-badge', HTMLElement);
    this.wrap = byId('canvas-wrap', HTMLElement);
    const gl = byId('gl', HTMLCanvasElement);
    this.glCanvas = gl;
    this.overlayCanvas = byId('overlay', HTMLCanvasElement);
    this.overlay = new Overlay(this.overlayCanvas);
    try {
      this.renderer = new LiquidRenderer(gl);
    } catch (e) {
      this.message(`Cannot draw the liquid: ${e instanceof Error ? e.message : String(e)}`, 'error');
    }
    this.controls = new Controls(
      byId('controls', HTMLElement),
      params,
      (next, id) => {
        this.onParams(next, id);
      },
      [
        {
          id: 'worked-example',
          group: 'Container',
          label: 'Worked example: 2 L into 300 × 400 mm',
          help:
            "The seed's worked example: a rectangular 0.3 m × 0.4 m container (0.2 m deep), empty, 25,000 particles, " +
            "water poured at 0.144 L/s (the seed's 150 particles/s) until 2 L are in (see the theory panel)",
          apply: workedExample,
        },
      ],
      (next) => {
        this.applyPreset(next);
      },
      { pourFlow: pourNote, threads: () => threadNote(this.world) },
    );
    this.readouts = new Readouts(byId('readouts', HTMLElement));
    this.plot = new FillPlot(byId('plot', HTMLElement));
    this.theory = new TheoryPanel(byId('theory', HTMLElement));
    this.bodyPanel = new BodyPanel(
      byId('bodies', HTMLElement),
      (index) => {
        this.selected = index;
        this.showBodies();
        this.needsDraw = true;
      },
      () => {
        this.client.send({ type: 'clearBodies' });
      },
    );
    this.view = fitView(this.layout.viewBounds, 1, 1);
    for (const e of errors) this.message(e, 'warn');

    this.client = new SimClient((why) => {
      this.message(why, 'error');
    });
    this.client.on({
      ready: (m) => {
        this.onReady(m);
      },
      frame: (m) => {
        this.onFrame(m);
      },
      stats: (m) => {
        this.onStats(m);
      },
      error: (m) => {
        this.onError(m);
      },
      bodies: (m) => {
        this.onBodies(m);
      },
    });

    this.playButton.addEventListener('click', () => {
      this.togglePlay();
    });
    byId('step', HTMLButtonElement).addEventListener('click', () => {
      this.client.send({ type: 'step' });
    });
    byId('reset', HTMLButtonElement).addEventListener('click', () => {
      this.reset();
    });
    this.attachExport();
    const help = byId('help', HTMLDialogElement);
    buildHelp(help);
    const openHelp = (): void => {
      if (!help.open) help.showModal();
    };
    byId('help-open', HTMLButtonElement).addEventListener('click', openHelp);
    const guarded = (f: () => void) => () => {
      // Under the help dialog the keys are the dialog's (Escape closes it).
      if (!help.open) f();
    };
    attachKeyboard(window, {
      togglePlay: guarded(() => {
        this.togglePlay();
      }),
      step: guarded(() => {
        this.client.send({ type: 'step' });
      }),
      reset: guarded(() => {
        this.reset();
      }),
      toggleNozzle: guarded(() => {
        this.setParam({ ...this.params, pour: !this.params.pour }, 'pour');
      }),
      toggleDrain: guarded(() => {
        this.setParam({ ...this.params, drain: !this.params.drain }, 'drain');
      }),
      toggleView: guarded(() => {
        this.setParam({ ...this.params, view: this.params.view === 'surface' ? 'particles' : 'surface' }, 'view');
      }),
      nextTool: guarded(() => {
        const tools = PARAMS.tool.options.map((o) => o.value);
        const next = tools[(tools.indexOf(this.params.tool) + 1) % tools.length] ?? 'burst';
        this.setParam({ ...this.params, tool: next }, 'tool');
      }),
      share: guarded(() => {
        byId('share', HTMLButtonElement).click();
      }),
      help: openHelp,
    });
    attachPointer(this.wrap, (x, y) => this.clientToWorld(x, y), {
      grab: (p) => this.grabBody(p),
      drag: (p) => {
        const g = this.grab;
        if (g === null) return;
        g.target = p;
        this.client.send({ type: 'dragBody', index: g.index, gx: g.local[0], gy: g.local[1], x: p[0], y: p[1] });
        this.needsDraw = true;
      },
      release: () => {
        const g = this.grab;
        if (g === null) return;
        this.grab = null;
        this.client.send({ type: 'releaseBody', index: g.index });
        this.wrap.classList.remove('grabbing');
        this.needsDraw = true;
      },
      hover: (p) => {
        const b = p === null ? null : bodyAt(this.bodyShapes, this.bodies, p);
        const index = b?.index ?? null;
        this.wrap.classList.toggle('over-body', index !== null);
        if (index !== this.hovered) {
          this.hovered = index;
          this.showBodies();
        }
      },
      click: (p) => {
        if (this.params.tool === 'drop') {
          this.client.send({ type: 'dropBody', requestId: this.nextRequest++, body: bodyDrop(this.params, p) });
          return;
        }
        if (this.params.tool === 'explode') {
          const radius = Math.max(EXPLOSION_RADIUS, EXPLOSION_MIN_SPACINGS * this.layout.spacing);
          this.client.send({ type: 'explode', x: p[0], y: p[1], impulse: this.params.blast, radius });
          return;
        }
        const radius = Math.max(BURST_RADIUS, BURST_MIN_SPACINGS * this.layout.spacing);
        this.client.send({ type: 'burst', x: p[0], y: p[1], radius });
      },
      push: (from, to, dt) => {
        const cap = (v: number): number => Math.max(-PUSH_MAX_DV, Math.min(PUSH_MAX_DV, v));
        const dvx = cap((PUSH_GAIN * (to[0] - from[0])) / dt);
        const dvy = cap((PUSH_GAIN * (to[1] - from[1])) / dt);
        const radius = Math.max(PUSH_RADIUS, 5 * this.layout.spacing);
        this.client.send({ type: 'force', x: to[0], y: to[1], radius, dvx, dvy });
      },
      dragging: (d) => {
        this.drag = d;
        this.needsDraw = true;
      },
    });
    new ResizeObserver(() => {
      this.needsDraw = true;
    }).observe(this.wrap);

    window.rill = this.debugApi();
    this.rebuild(params, null);
    requestAnimationFrame((t) => {
      this.loop(t);
    });
  }

  private wasmUrl(file: string): string {
    return new URL(file, document.baseURI).href;
  }

  /** A new world from `next` (also Reset: a world starts at its scene's
   * beginning, with the tilt, size and drain in force now). */
  private rebuild(next: Params, id: ParamId | null): void {
    const requestId = this.nextRequest++;
    this.pending.set(requestId, { params: next, id });
    this.client.send({
      type: 'init',
      requestId,
      scene: JSON.stringify(sceneJson(next)),
      nozzle: nozzleMount(makeLayout(next), next),
      wasmUrl: this.wasmUrl('rill.wasm'),
      wasmThreadsUrl: this.wasmUrl('rill-mt.wasm'),
      threads: engineThreads(next, navigator.hardwareConcurrency),
      failureChannel: this.client.failureChannel,
    });
  }

  private onParams(next: Params, id: ParamId): void {
    const effect = PARAMS[id].effect;
    if (effect === 'rebuild') {
      this.rebuild(next, id);
      return;
    }
    this.params = next;
    this.syncUrl();
    if (effect === 'live') this.client.send({ type: 'setParams', ...liveSettings(next, id, this.layout) });
    this.needsDraw = true;
  }

  /** Several settings at once (a preset button): one new world. The live
   * ones are in force from now, so that the world, once built, keeps them
   * (see onReady). */
  private applyPreset(next: Params): void {
    const live: Partial<Params> = {};
    for (const id of changed(this.params, next)) {
      if (PARAMS[id].effect !== 'rebuild') Object.assign(live, { [id]: next[id] });
    }
    this.params = { ...this.params, ...live };
    this.rebuild(next, null);
    this.needsDraw = true;
  }

  /** A press at `p`: grabs the body under it, if any. */
  private grabBody(p: Point): boolean {
    const b = bodyAt(this.bodyShapes, this.bodies, p);
    if (b === null) return false;
    const local = toBodyFrame(b, p);
    this.grab = { index: b.index, local, target: p };
    this.selected = b.index;
    this.client.send({ type: 'dragBody', index: b.index, gx: local[0], gy: local[1], x: p[0], y: p[1] });
    this.wrap.classList.add('grabbing');
    this.showBodies();
    this.needsDraw = true;
    return true;
  }

  private onBodies(m: BodiesMsg): void {
    this.bodyShapes = m.shapes;
    if (m.dropped !== null) {
      this.selected = m.dropped.index;
      this.controls.showError('bodySize', null);
    }
    if (this.selected !== null && this.selected >= m.shapes.length) this.selected = null;
    if (this.hovered !== null && this.hovered >= m.shapes.length) this.hovered = null;
    if (this.grab !== null && this.grab.index >= m.shapes.length) {
      this.grab = null;
      this.wrap.classList.remove('grabbing');
    }
    this.bodies = this.bodies.slice(0, m.shapes.length);
    this.showBodies();
    this.needsDraw = true;
  }

  private showBodies(): void {
    this.bodyPanel.update(this.bodies, this.hovered ?? this.selected);
  }

  private onReady(m: Ready): void {
    this.world = m;
    this.bodyPanel.setMinimum(MIN_BODY_SPACINGS * m.spacing);
    this.pose = m.pose;
    this.walls = m.walls;
    this.domain = m.domain;
    this.renderer?.setWalls(m.walls, m.spacing);
    this.pressureSamples = [];
    this.plot.clear();
    this.series.clear();
    this.drainRun.clear();
    this.law = null;
    this.fill = null;
    const p = this.pending.get(m.requestId);
    if (p !== undefined) {
      // Answers to older requests are superseded by newer ones.
      for (const k of [...this.pending.keys()]) if (k <= m.requestId) this.pending.delete(k);
      // Live settings made while the world was being built.
      const liveChanged = changed(p.params, this.params).filter((id) => PARAMS[id].effect !== 'rebuild');
      const merged: Params = { ...p.params };
      for (const id of liveChanged) Object.assign(merged, { [id]: this.params[id] });
      this.params = merged;
      this.layout = makeLayout(p.params);
      if (p.id !== null) this.controls.showError(p.id, null);
      this.controls.set(merged);
      this.syncUrl();
      const live: LiveSettings = {};
      for (const id of liveChanged) Object.assign(live, liveSettings(merged, id, this.layout));
      if (Object.keys(live).length > 0) this.client.send({ type: 'setParams', ...live });
    }
    // The page opens paused on its ready scene (issue 18, item 4): the
    // pour starts when the person presses Play (or space).
    if (!this.started) {
      this.started = true;
      this.playButton.classList.add('ready');
    }
    this.needsDraw = true;
  }

  /** The container's outline now, world m. */
  private outlineNow(): Point[] {
    return worldOutline(this.layout.local, this.pose);
  }

  private onFrame(m: FrameMsg): void {
    this.frame = m;
    this.frames++;
    this.playing = m.playing;
    this.pose = m.pose;
    if (m.walls !== null) {
      this.walls = m.walls;
      this.renderer?.setWalls(m.walls, this.layout.spacing);
    }
    if (m.domain !== null) this.domain = m.domain;
    this.bodies = readBodies(this.bodyShapes, m.bodies);
    this.showBodies();
    this.needsUpload = true;
    this.needsDraw = true;
    const cap = this.stats?.capacity ?? this.world?.capacity ?? 0;
    this.readouts.set('particles', `${fmt.count(m.count)} / ${fmt.count(cap)}`);
    this.readouts.set('simTime', fmt.seconds(m.time));
    this.playButton.textContent = m.playing ? 'Pause' : 'Play';
  }

  private onStats(m: StatsMsg): void {
    const prev = this.stats;
    this.stats = m;
    this.playing = m.playing;
    const w = this.world;
    if (w === null) return;
    const outline = this.outlineNow();
    const f = fillReading(outline, m.fillLevel, m.liquidVolume);
    this.fill = f;
    const extent = bounds(outline);
    this.readouts.set(
      'fill',
      m.fillLevel === null
        ? 'empty'
        : `${(f.height * 1000).toFixed(0)} mm (${f.height.toFixed(3)} m) · ${f.percent.toFixed(1)} % of ${(
            (extent.maxY - extent.minY) *
            1000
          ).toFixed(0)} mm`,
    );
    this.readouts.set(
      'volume',
      `${m.liquidVolume.toFixed(4)} m² per m of depth · ${f.litres.toFixed(2)} L at ${CONTAINER_DEPTH.toFixed(2)} m depth`,
    );
    this.readouts.set('inflow', fmt.flow(m.flow.inflow, w.particleVolume, CONTAINER_DEPTH));
    this.readouts.set('outflow', fmt.flow(m.flow.outflow, w.particleVolume, CONTAINER_DEPTH));
    const total = this.layout.pourTotal;
    this.readouts.set(
      'poured',
      `${fmt.count(m.flow.added)} particles · ${litres(m.flow.added * w.particleVolume).toFixed(2)} L` +
        (total === null
          ? ''
          : `; the nozzle stops at ${fmt.count(total)} (${litres(total * w.particleVolume).toFixed(2)} L)`),
    );
    this.readouts.set('particles', `${fmt.count(m.count)} / ${fmt.count(m.capacity)}`);
    this.readouts.set(
      'blobs',
      m.blobs.count === 0
        ? 'none'
        : `${fmt.count(m.blobs.count)} · the largest ${m.blobs.largestCircularity.toFixed(2)} round (4πA/P²: 1 for a disk)`,
    );

    // Means of the probe pressure and of ρgh over the same samples of the
    // last PRESSURE_WINDOW s of simulated time (SPH pressure is noisy from
    // step to step; the same window for both keeps a falling level fair).
    const g = effectiveGravity(this.params);
    const probe = applyPose(this.pose, this.layout.probeLocal);
    const depth = m.fillLevel === null ? 0 : Math.max(0, f.level - probe[1]);
    const rhoGh = w.restDensity * g * depth;
    const samples = this.pressureSamples;
    if (m.probePressure === null || (samples.at(-1)?.time ?? -1) > m.time) samples.length = 0;
    if (m.probePressure !== null) samples.push({ time: m.time, value: m.probePressure, predicted: rhoGh });
    while ((samples[0]?.time ?? m.time) < m.time - PRESSURE_WINDOW) samples.shift();
    const mean = (k: 'value' | 'predicted'): number => samples.reduce((a, p) => a + p[k], 0) / samples.length;
    const measured = samples.length === 0 ? null : mean('value');
    const predicted = samples.length === 0 ? rhoGh : mean('predicted');
    this.readouts.set(
      'pressure',
      measured === null
        ? `– (probe dry) vs ρgh ${fmt.pressure(predicted)}`
        : `${fmt.pressure(measured)} vs ρgh ${fmt.pressure(predicted)} (h = ${(depth * 1000).toFixed(0)} mm over the probe; means over ${PRESSURE_WINDOW} s)`,
    );

    // Torricelli: the drain width and the tank's width at the size now.
    const scale = this.pose.scale;
    const slot = (m.outlet?.width ?? this.params.drainWidth) * scale;
    const open = m.outlet?.open ?? false;
    const upright = Math.abs(this.pose.tilt) < UPRIGHT_DEG && !this.pose.moving;
    this.law = this.drainRun.update({
      time: m.time,
      open,
      applies: this.params.container === 'rect' && upright,
      level: m.fillLevel,
      slot,
      tank: this.layout.floorWidth * scale,
      g,
    });
    const law = this.law;
    const dx2 = w.particleVolume;
    if (prev?.time !== m.time) {
      this.series.add({
        time: m.time,
        particles: m.count,
        levelMm: m.fillLevel === null ? null : f.height * 1000,
        volumeL: f.litres,
        inflowLs: litres(m.flow.inflow * dx2),
        outflowLs: litres(m.flow.outflow * dx2),
        probePa: m.probePressure,
        maxSpeed: m.maxSpeed,
      });
      this.plot.add({
        time: m.time,
        levelMm: f.height * 1000,
        lawLevelMm: law === null ? null : law.level * 1000,
        inflow: litres(m.flow.inflow * dx2),
        outflow: litres(m.flow.outflow * dx2),
        lawOutflow: law === null ? null : litres(law.outflow),
      });
    }
    const nozzle = this.nozzleNow();
    const pour = pourOf(this.layout, this.params);
    this.theory.update({
      rho: w.restDensity,
      g,
      probeDepth: depth,
      predictedPressure: predicted,
      height: m.fillLevel,
      measuredPressure: measured,
      nozzleSpeed: pour.speed,
      drop: Math.max(0, nozzle[1] - f.level),
      maxSpeed: m.maxSpeed,
      drainOpen: open,
      slot,
      inflow: m.flow.inflow * dx2,
      outflow: m.flow.outflow * dx2,
      time: m.time,
      container: this.params.container,
      upright,
      law,
      tankWidth: this.layout.floorWidth * scale,
      liquidVolume: m.liquidVolume,
      particleArea: dx2,
      pourTotal: total,
      added: m.flow.added,
      pourRate: pour.rate,
      workedExample: isWorkedExample(this.params),
      viscosity: this.params.viscosity,
      nozzleBelowLid: this.layout.nozzle.depth,
    });

    const slow = m.playing && m.simSpeed < REAL_TIME;
    const speedText = m.playing
      ? `${fmt.speed(m.simSpeed)}${slow ? ' (slower than real time)' : ''}`
      : 'paused';
    this.readouts.set('simSpeed', speedText, slow);
    this.badge.textContent = m.playing ? `sim speed ${fmt.speed(m.simSpeed)}` : 'paused';
    this.badge.classList.toggle('warn', slow);
    this.readouts.set(
      'engine',
      `${this.params.solver}, ${m.substepsPerFrame.toFixed(0)} substeps per ${(FRAME_DT * 1000).toFixed(1)} ms frame, ` +
        `last step ${m.stepMs.toFixed(1)} ms, busy ${(m.busyMsPerS / 10).toFixed(0)} %, dx ${(w.spacing * 1000).toFixed(1)} mm`,
    );
    this.playButton.textContent = m.playing ? 'Pause' : 'Play';
    this.needsDraw = true;
  }

  /** The nozzle exit now, world m (it rides with the container). */
  private nozzleNow(): Point {
    const n = this.layout.nozzle;
    return applyPose(this.pose, [n.local[0], 0.5 * this.params.height - n.depth / this.pose.scale]);
  }

  private onError(m: Extract<FromWorker, { type: 'error' }>): void {
    if (m.fatal) {
      // The worker stopped its clock with the engine: Play starts it again
      // once Reset has made a new world.
      this.playing = false;
      this.playButton.textContent = 'Play';
    }
    if (m.context === 'dropBody') {
      // What to do, in plain words, with the engine's reason (over the
      // liquid, over another body, outside the container, too small, ...)
      // as the details.
      const r = bodyRefusal(m.message);
      if (m.message.includes('.shape.')) this.controls.showError('bodySize', `${r.text} (${m.message})`);
      this.message(r.text, 'error', r.details);
      return;
    }
    if (m.context === 'burst' && !m.fatal) {
      this.message(m.message, 'warn');
      return;
    }
    if (m.context === 'init' && m.requestId !== undefined) {
      const p = this.pending.get(m.requestId);
      this.pending.delete(m.requestId);
      // The running world is unchanged: show the parameters it runs with.
      this.controls.set(this.params);
      if (p !== undefined && p.id !== null) this.controls.showError(p.id, `Refused by the engine: ${m.message}`);
      this.message(`Not applied: ${m.message}`, 'error');
      return;
    }
    // What to do, in plain words, where a rule knows the engine's reason
    // (a size the liquid would not fit, an explosion too strong, ...).
    const plain = actionRefusal(m.message);
    if (m.context === 'setParams' && m.key !== undefined) {
      const id = KEY_PARAM[m.key];
      // The world keeps what it had: show that.
      const inForce: Partial<Params> = {};
      if (id === 'tilt') inForce.tilt = Math.round(this.pose.targetTilt);
      if (id === 'size') inForce.size = Number(this.pose.targetScale.toFixed(2));
      if (id === 'drain' && this.stats?.outlet) inForce.drain = this.stats.outlet.open;
      if (id === 'drainWidth' && this.stats?.outlet) inForce.drainWidth = Number(this.stats.outlet.width.toFixed(3));
      this.params = { ...this.params, ...inForce };
      this.controls.set(this.params);
      this.controls.showError(id, plain?.text ?? `Refused by the engine: ${m.message}`);
      this.syncUrl();
    }
    if (plain !== null && !m.fatal) {
      this.message(plain.text, 'error', plain.details);
      return;
    }
    this.message(m.fatal ? `${m.message}. Press Reset to start again.` : m.message, 'error');
  }

  /** A change made by a shortcut: shown in the controls, then applied as
   * if made there. */
  private setParam(next: Params, id: ParamId): void {
    this.controls.set(next);
    this.onParams(next, id);
  }

  private togglePlay(): void {
    this.playButton.classList.remove('ready');
    this.client.send({ type: this.playing ? 'pause' : 'play' });
    this.playing = !this.playing;
    this.playButton.textContent = this.playing ? 'Pause' : 'Play';
  }

  private reset(): void {
    this.rebuild(this.params, null);
    this.plot.clear();
    this.series.clear();
    this.pressureSamples = [];
    this.drainRun.clear();
  }

  private syncUrl(): void {
    history.replaceState(null, '', `${location.pathname}${toQuery(this.params)}`);
  }

  private message(text: string, level: 'info' | 'warn' | 'error', details?: string): void {
    const li = document.createElement('li');
    li.className = level;
    const body = document.createElement('span');
    body.textContent = text;
    if (details !== undefined) {
      const small = document.createElement('small');
      small.className = 'details';
      small.textContent = details;
      body.append(small);
    }
    li.append(body);
    const close = document.createElement('button');
    close.type = 'button';
    close.textContent = '×';
    close.setAttribute('aria-label', 'dismiss');
    close.addEventListener('click', () => {
      li.remove();
    });
    li.append(close);
    this.status.append(li);
    while (this.status.children.length > 4) this.status.firstElementChild?.remove();
  }

  private clientToWorld(clientX: number, clientY: number): Point {
    const r = this.wrap.getBoundingClientRect();
    return cssToWorld(this.view, [clientX - r.left, clientY - r.top]);
  }

  private loop(t: number): void {
    if (this.lastRaf > 0) this.frameMs += 0.1 * (t - this.lastRaf - this.frameMs);
    this.lastRaf = t;
    const w = this.wrap.clientWidth;
    const h = this.wrap.clientHeight;
    const dpr = window.devicePixelRatio || 1;
    // The disc the container sweeps at its target size: the view holds
    // still while it turns.
    const vb = viewBounds(this.layout.local, [this.pose.x, this.pose.y], this.pose.targetScale, this.layout.spacing);
    const view = fitView(vb, w, h);
    if (
      view.scale !== this.view.scale ||
      view.width !== this.view.width ||
      view.height !== this.view.height ||
      view.originX !== this.view.originX ||
      view.originY !== this.view.originY
    ) {
      this.needsDraw = true;
    }
    this.view = view;
    if (this.needsDraw) {
      const t0 = performance.now();
      this.draw(w, h, dpr);
      this.drawMs += 0.1 * (performance.now() - t0 - this.drawMs);
      this.needsDraw = false;
    }
    this.readouts.set(
      'frame',
      `${this.frameMs.toFixed(1)} ms (${this.frameMs > 0 ? (1000 / this.frameMs).toFixed(0) : '–'} fps), draw ${this.drawMs.toFixed(1)} ms`,
    );
    requestAnimationFrame((n) => {
      this.loop(n);
    });
  }

  private draw(w: number, h: number, dpr: number): void {
    const r = this.renderer;
    const world = this.world;
    const fill = this.fill;
    const outline = this.outlineNow();
    const b = bounds(outline);
    if (r !== null) {
      r.resize(w, h, dpr);
      if (this.needsUpload && this.frame !== null) {
        r.upload(this.frame);
        this.needsUpload = false;
      }
      const g = effectiveGravity(this.params);
      const pour = pourOf(this.layout, this.params);
      r.draw(this.view, {
        view: this.params.view,
        colour: this.params.colour,
        spacing: world?.spacing ?? this.layout.spacing,
        level: fill?.level ?? b.minY,
        depthRef: b.maxY - b.minY,
        speedRef: freeFallSpeed(pour.speed, g, b.maxY - b.minY),
        stretchTime: jetInterval(pour, this.layout.spacing),
      });
    }
    this.overlay.resize(w, h, dpr);
    this.overlay.draw(this.view, {
      walls: this.walls,
      outline,
      domain: this.domain,
      nozzle: { position: this.nozzleNow(), width: this.layout.nozzle.width },
      probe: applyPose(this.pose, this.layout.probeLocal),
      level: fill !== null && this.stats !== null && this.stats.fillLevel !== null ? fill.level : null,
      levelLabel: fill === null ? '' : `${(fill.height * 1000).toFixed(0)} mm`,
      drag: this.drag,
      bodies: this.bodies.map((b) => ({
        outline: bodyOutline(this.bodyShapes[b.index]?.outline ?? new Float32Array(0), b),
        fill: MATERIAL_COLOUR[b.material],
        selected: b.index === (this.hovered ?? this.selected),
      })),
      grab: this.grabLine(),
    });
    // A PNG or a video frame: read the WebGL canvas now, in the task that
    // drew it (its buffer is not kept once the frame is shown).
    if (this.pngWanted || this.recorder.recording) {
      composite(this.glCanvas, this.overlayCanvas, this.capture);
    }
    if (this.pngWanted) {
      this.pngWanted = false;
      const name = `rill-${stamp(this.stats?.time ?? 0)}.png`;
      this.capture.toBlob((b) => {
        if (b === null) this.message('Could not make the PNG: the browser gave no image.', 'error');
        else download(name, b);
      }, 'image/png');
    }
  }

  /** The Share, CSV, PNG and Record buttons (issue 18, item 6). */
  private attachExport(): void {
    byId('share', HTMLButtonElement).addEventListener('click', () => {
      const url = location.href;
      void copyText(url).then((ok) => {
        this.message(
          ok
            ? 'Link copied: it opens this view with every setting as it is now.'
            : `Copy this link to share the view (the browser did not allow copying): ${url}`,
          ok ? 'info' : 'warn',
        );
      });
    });
    byId('export-csv', HTMLButtonElement).addEventListener('click', () => {
      if (this.series.length === 0) {
        this.message('Nothing to export yet: press Play, and the readouts are kept from then on.', 'warn');
        return;
      }
      const name = `rill-series-${stamp(this.stats?.time ?? 0)}.csv`;
      download(name, new Blob([this.series.toCsv()], { type: 'text/csv' }));
    });
    byId('export-png', HTMLButtonElement).addEventListener('click', () => {
      this.pngWanted = true;
      this.needsDraw = true;
    });
    const record = byId('record', HTMLButtonElement);
    if (!CanvasRecorder.supported()) {
      record.disabled = true;
      record.title = 'This browser cannot record a canvas (no MediaRecorder with WebM)';
    }
    record.addEventListener('click', () => {
      if (this.recorder.recording) {
        const name = `rill-${stamp(this.stats?.time ?? 0)}.webm`;
        record.textContent = 'Record';
        record.classList.remove('recording');
        void this.recorder.stop().then((b) => {
          download(name, b);
        });
        return;
      }
      composite(this.glCanvas, this.overlayCanvas, this.capture);
      this.recorder.start(this.capture);
      this.needsDraw = true;
      record.textContent = 'Stop recording';
      record.classList.add('recording');
    });
  }

  /** The held body's grabbed point (where it is now) and the pointer. */
  private grabLine(): { from: Point; to: Point } | null {
    const g = this.grab;
    const b = g === null ? undefined : this.bodies[g.index];
    if (g === null || b === undefined) return null;
    const c = Math.cos(b.angle);
    const s = Math.sin(b.angle);
    const from: Point = [b.x + c * g.local[0] - s * g.local[1], b.y + s * g.local[0] + c * g.local[1]];
    return { from, to: g.target };
  }

  private debugApi(): RillDebug {
    return {
      state: () => ({
        ready: this.world !== null,
        playing: this.playing,
        count: this.frame?.count ?? 0,
        capacity: this.stats?.capacity ?? this.world?.capacity ?? 0,
        time: this.frame?.time ?? 0,
        statsTime: this.stats?.time ?? 0,
        simSpeed: this.stats?.simSpeed ?? 0,
        stableDt: this.stats?.stableDt ?? 0,
        spacing: this.world?.spacing ?? 0,
        frames: this.frames,
        fill: this.fill,
        fillLevel: this.stats?.fillLevel ?? null,
        flow: this.stats?.flow ?? null,
        outlet: this.stats?.outlet ?? null,
        pose: { ...this.pose },
        law: this.law,
        params: { ...this.params },
        renderFormat: this.renderer?.format.name ?? 'none',
        threads: this.world?.threads ?? 0,
        threadNote: this.world?.threadNote ?? null,
      }),
      positions: () => Array.from(this.frame?.positions ?? []),
      velocities: () => Array.from(this.frame?.velocities ?? []),
      walls: () => Array.from(this.walls),
      outline: () => this.outlineNow(),
      worldToClient: (x, y) => {
        const r = this.wrap.getBoundingClientRect();
        const [px, py] = worldToCss(this.view, [x, y]);
        return [r.left + px, r.top + py];
      },
      layout: () => this.layout,
      bodies: () => this.bodies.map((b) => ({ ...b })),
      selectedBody: () => this.selected,
      poolPanic: () => {
        this.client.send({ type: 'debugPoolPanic' });
      },
    };
  }
}
