// The page: parameters in, worker commands out, frames in, pixels out.
// The main thread only sends commands and draws the latest frame it has;
// it never waits on the simulation.

import { changed, effectiveGravity, PARAMS } from './params';
import type { ParamId, Params } from './params';
import { fromQuery, toQuery } from './url';
import { FRAME_DT, layout as makeLayout, sceneJson } from './scene';
import type { Layout } from './scene';
import type { FromWorker } from './protocol';
import { SimClient } from './sim-client';
import { fillReading } from './physics/fill';
import type { FillReading } from './physics/fill';
import { intervalsAt } from './geometry/polygon';
import type { Point } from './geometry/polygon';
import { LiquidRenderer } from './renderer/renderer';
import { Overlay } from './renderer/overlay';
import { cssToWorld, fitView, worldToCss } from './renderer/view';
import type { View } from './renderer/view';
import { Controls } from './ui/controls';
import { Readouts } from './ui/readouts';
import { FillPlot } from './ui/plot';
import { TheoryPanel } from './ui/theory';
import { attachKeyboard } from './ui/keyboard';
import { attachPointer } from './ui/pointer';
import * as fmt from './ui/format';
import { freeFallSpeed } from './physics/theory';

/** Radius of a click's burst, m (at least BURST_MIN_SPACINGS spacings). */
export const BURST_RADIUS = 0.025;
const BURST_MIN_SPACINGS = 3;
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

type Ready = Extract<FromWorker, { type: 'ready' }>;
type FrameMsg = Extract<FromWorker, { type: 'frame' }>;
type StatsMsg = Extract<FromWorker, { type: 'stats' }>;

/** Read-only window onto the app for the console and the end-to-end tests. */
export interface RillDebug {
  state(): {
    ready: boolean;
    playing: boolean;
    count: number;
    time: number;
    simSpeed: number;
    spacing: number;
    frames: number;
    fill: FillReading | null;
    params: Params;
    renderFormat: string;
  };
  positions(): number[];
  velocities(): number[];
  worldToClient(x: number, y: number): [number, number];
  layout(): Layout;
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

export class App {
  private params: Params;
  private layout: Layout;
  private readonly client: SimClient;
  private readonly renderer: LiquidRenderer | null = null;
  private readonly overlay: Overlay;
  private readonly controls: Controls;
  private readonly readouts: Readouts;
  private readonly plot: FillPlot;
  private readonly theory: TheoryPanel;
  private readonly status: HTMLElement;
  private readonly playButton: HTMLButtonElement;
  private readonly badge: HTMLElement;
  private readonly wrap: HTMLElement;

  private world: Ready | null = null;
  private frame: FrameMsg | null = null;
  private stats: StatsMsg | null = null;
  private frames = 0;
  private playing = false;
  private started = false;
  private nextRequest = 1;
  /** Rebuilds sent and not yet answered: request id → the parameters. */
  private readonly pending = new Map<number, { params: Params; id: ParamId | null }>();
  private lastLive: ParamId | null = null;
  private fill: FillReading | null = null;
  private pressureSamples: { time: number; value: number }[] = [];
  private view: View;
  private needsUpload = false;
  private needsDraw = true;
  private drag: { from: Point; to: Point } | null = null;
  private lastRaf = 0;
  private frameMs = 0;
  private drawMs = 0;

  constructor() {
    const { params, errors } = fromQuery(location.search);
    this.params = params;
    this.layout = makeLayout(params);
    this.status = byId('status', HTMLElement);
    this.playButton = byId('play', HTMLButtonElement);
    this.badge = byId('speed-badge', HTMLElement);
    this.wrap = byId('canvas-wrap', HTMLElement);
    const gl = byId('gl', HTMLCanvasElement);
    this.overlay = new Overlay(byId('overlay', HTMLCanvasElement));
    try {
      this.renderer = new LiquidRenderer(gl);
      this.renderer.setContainer(this.layout.outline);
    } catch (e) {
      this.message(`Cannot draw the liquid: ${e instanceof Error ? e.message : String(e)}`, 'error');
    }
    this.controls = new Controls(byId('controls', HTMLElement), params, (next, id) => {
      this.onParams(next, id);
    });
    this.readouts = new Readouts(byId('readouts', HTMLElement));
    this.plot = new FillPlot(byId('plot', HTMLElement));
    this.theory = new TheoryPanel(byId('theory', HTMLElement));
    this.view = fitView(this.layout.bounds, 1, 1);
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
    attachKeyboard(window, {
      togglePlay: () => {
        this.togglePlay();
      },
      reset: () => {
        this.reset();
      },
    });
    attachPointer(this.wrap, (x, y) => this.clientToWorld(x, y), {
      burst: (p) => {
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

  private wasmUrl(): string {
    return new URL('rill.wasm', document.baseURI).href;
  }

  private rebuild(next: Params, id: ParamId | null): void {
    const requestId = this.nextRequest++;
    this.pending.set(requestId, { params: next, id });
    const l = makeLayout(next);
    this.client.send({
      type: 'init',
      requestId,
      scene: JSON.stringify(sceneJson(next)),
      probe: [l.probe[0], l.probe[1]],
      wasmUrl: this.wasmUrl(),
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
    if (effect === 'live') {
      this.lastLive = id;
      if (id === 'gravity' || id === 'zeroG') this.client.send({ type: 'setParams', gravity: effectiveGravity(next) });
      if (id === 'viscosity') this.client.send({ type: 'setParams', viscosity: next.viscosity });
      if (id === 'pourRate') this.client.send({ type: 'setParams', pourRate: next.pourRate });
    }
    this.needsDraw = true;
  }

  private onReady(m: Ready): void {
    this.world = m;
    this.pressureSamples = [];
    this.plot.clear();
    const p = this.pending.get(m.requestId);
    if (p !== undefined) {
      // Answers to older requests are superseded by newer ones.
      for (const k of [...this.pending.keys()]) if (k <= m.requestId) this.pending.delete(k);
      // Live settings made while the world was being built.
      const liveChanged = changed(p.params, this.params).filter((id) => PARAMS[id].effect !== 'rebuild');
      const merged: Params = { ...p.params };
      for (const id of liveChanged) Object.assign(merged, { [id]: this.params[id] });
      this.params = merged;
      this.layout = makeLayout(merged);
      this.renderer?.setContainer(this.layout.outline);
      if (p.id !== null) this.controls.showError(p.id, null);
      this.controls.set(merged);
      this.syncUrl();
      if (liveChanged.length > 0) {
        this.client.send({
          type: 'setParams',
          gravity: effectiveGravity(merged),
          viscosity: merged.viscosity,
          pourRate: merged.pourRate,
        });
      }
    }
    if (!this.started) {
      this.started = true;
      this.client.send({ type: 'play' });
    }
    this.needsDraw = true;
  }

  private onFrame(m: FrameMsg): void {
    this.frame = m;
    this.frames++;
    this.playing = m.playing;
    this.needsUpload = true;
    this.needsDraw = true;
    this.updateFill(m.count);
    this.readouts.set('particles', `${fmt.count(m.count)} / ${fmt.count(this.world?.capacity ?? 0)}`);
    this.readouts.set('simTime', fmt.seconds(m.time));
    this.playButton.textContent = m.playing ? 'Pause' : 'Play';
  }

  private updateFill(count: number): void {
    const w = this.world;
    if (w === null) return;
    this.fill = fillReading(this.layout, count, w.particleVolume);
    const f = this.fill;
    this.readouts.set(
      'fill',
      `${f.percent.toFixed(1)} % · ${(f.height * 1000).toFixed(0)} mm · ${f.litres.toFixed(2)} L`,
    );
  }

  private onStats(m: StatsMsg): void {
    const prev = this.stats;
    this.stats = m;
    this.playing = m.playing;
    const w = this.world;
    const f = this.fill;
    // Mean of the probe pressure over the last PRESSURE_WINDOW s of
    // simulated time (SPH pressure is noisy from step to step).
    if (m.probePressure === null || (this.pressureSamples.at(-1)?.time ?? -1) > m.time) this.pressureSamples = [];
    if (m.probePressure !== null) this.pressureSamples.push({ time: m.time, value: m.probePressure });
    while ((this.pressureSamples[0]?.time ?? m.time) < m.time - PRESSURE_WINDOW) this.pressureSamples.shift();
    const meanPressure =
      this.pressureSamples.length === 0
        ? null
        : this.pressureSamples.reduce((a, p) => a + p.value, 0) / this.pressureSamples.length;
    if (w !== null && f !== null) {
      const g = effectiveGravity(this.params);
      const depth = f.level - this.layout.probe[1];
      const predicted = w.restDensity * g * Math.max(0, depth);
      const measured = meanPressure;
      this.readouts.set(
        'pressure',
        measured === null
          ? `– (probe dry) vs ρgh ${fmt.pressure(predicted)}`
          : `${fmt.pressure(measured)} vs ρgh ${fmt.pressure(predicted)}`,
      );
      if (prev?.time !== m.time) this.plot.add(m.time, f.height * 1000, m.count);
      const spans = intervalsAt(this.layout.outline, f.level);
      const surface = spans.reduce((s, [a, b]) => s + (b - a), 0);
      this.theory.update({
        rho: w.restDensity,
        g,
        probeDepth: Math.max(0, depth),
        height: f.height,
        measuredPressure: measured,
        surfaceWidth: surface,
        nozzleSpeed: this.layout.nozzle.speed,
        drop: Math.max(0, this.layout.nozzle.position[1] - f.level),
        maxSpeed: m.maxSpeed,
      });
    }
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
        `last step ${m.stepMs.toFixed(1)} ms, busy ${(m.busyMsPerS / 10).toFixed(0)} %, dx ${((w?.spacing ?? 0) * 1000).toFixed(1)} mm`,
    );
    this.playButton.textContent = m.playing ? 'Pause' : 'Play';
  }

  private onError(m: Extract<FromWorker, { type: 'error' }>): void {
    if (m.context === 'init' && m.requestId !== undefined) {
      const p = this.pending.get(m.requestId);
      this.pending.delete(m.requestId);
      // The running world is unchanged: show the parameters it runs with.
      this.controls.set(this.params);
      if (p !== undefined && p.id !== null) this.controls.showError(p.id, `Refused by the engine: ${m.message}`);
      this.message(`Not applied: ${m.message}`, 'error');
      return;
    }
    if (m.context === 'setParams' && this.lastLive !== null) {
      this.controls.showError(this.lastLive, `Refused by the engine: ${m.message}`);
    }
    this.message(m.fatal ? `${m.message}. Press Reset to start again.` : m.message, 'error');
  }

  private togglePlay(): void {
    this.client.send({ type: this.playing ? 'pause' : 'play' });
    this.playing = !this.playing;
    this.playButton.textContent = this.playing ? 'Pause' : 'Play';
  }

  private reset(): void {
    this.client.send({ type: 'reset' });
    this.plot.clear();
    this.pressureSamples = [];
  }

  private syncUrl(): void {
    history.replaceState(null, '', `${location.pathname}${toQuery(this.params)}`);
  }

  private message(text: string, level: 'warn' | 'error'): void {
    const li = document.createElement('li');
    li.className = level;
    li.textContent = text;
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
    const view = fitView(this.layout.bounds, w, h);
    if (view.scale !== this.view.scale || view.width !== this.view.width || view.height !== this.view.height) {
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
    if (r !== null) {
      r.resize(w, h, dpr);
      if (this.needsUpload && this.frame !== null) {
        r.upload(this.frame);
        this.needsUpload = false;
      }
      const g = effectiveGravity(this.params);
      r.draw(this.view, {
        view: this.params.view,
        colour: this.params.colour,
        spacing: world?.spacing ?? this.layout.spacing,
        level: fill?.level ?? this.layout.bounds.minY,
        depthRef: this.layout.bounds.maxY - this.layout.bounds.minY,
        speedRef: freeFallSpeed(this.layout.nozzle.speed, g, this.layout.bounds.maxY - this.layout.bounds.minY),
      });
    }
    this.overlay.resize(w, h, dpr);
    this.overlay.draw(this.view, {
      walls: world?.walls ?? new Float32Array(0),
      nozzle: this.layout.nozzle,
      probe: this.layout.probe,
      level: fill !== null && fill.liquidArea > 0 ? fill.level : null,
      levelLabel: fill === null ? '' : `${(fill.height * 1000).toFixed(0)} mm`,
      drag: this.drag,
    });
  }

  private debugApi(): RillDebug {
    return {
      state: () => ({
        ready: this.world !== null,
        playing: this.playing,
        count: this.frame?.count ?? 0,
        time: this.frame?.time ?? 0,
        simSpeed: this.stats?.simSpeed ?? 0,
        spacing: this.world?.spacing ?? 0,
        frames: this.frames,
        fill: this.fill,
        params: { ...this.params },
        renderFormat: this.renderer?.format.name ?? 'none',
      }),
      positions: () => Array.from(this.frame?.positions ?? []),
      velocities: () => Array.from(this.frame?.velocities ?? []),
      worldToClient: (x, y) => {
        const r = this.wrap.getBoundingClientRect();
        const [px, py] = worldToCss(this.view, [x, y]);
        return [r.left + px, r.top + py];
      },
      layout: () => this.layout,
    };
  }
}
