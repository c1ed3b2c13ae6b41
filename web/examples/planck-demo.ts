// The example page: rill's single-thread module on the page's own thread,
// the loop of planck-coupling.ts, and a canvas drawing of both worlds.
import { Engine } from 'rill-sph';
import type { World as RillWorld } from 'rill-sph';
import { BODY_FLOATS } from '../src/protocol';
import { BOXES, TANK, demoPlanck, demoScene, stepCoupled } from './planck-coupling';
import type { Coupled, PlanckWorld } from './planck-coupling';

const DT = 1 / 60;
const DX = 0.01;

/** What the browser test reads: simulated time (s) and each box. */
export interface PlanckDemoState {
  time: number;
  /** Wall time of the last frame's coupled step, ms. */
  stepMs: number;
  /** Wall time of the last drawing, ms. */
  drawMs: number;
  boxes: { name: string; y: number; vy: number; submerged: number; forceY: number; weight: number }[];
}

declare global {
  interface Window {
    planckDemo?: { state(): PlanckDemoState; error: string | null };
  }
}

function element(id: string): HTMLElement {
  const e = document.getElementById(id);
  if (e === null) throw new Error(`#${id} is missing`);
  return e;
}

const canvas = element('view') as HTMLCanvasElement;
const status = element('status');
const rows = element('readouts');
const ctx = canvas.getContext('2d');
if (ctx === null) throw new Error('no 2D canvas');

interface Run {
  rill: RillWorld;
  world: PlanckWorld;
  bodies: Coupled[];
  frames: number;
}

let run: Run | null = null;
let lastForce: number[] = [];
let stepMs = 0;
let drawMs = 0;

function start(engine: Engine): void {
  run?.rill.free();
  const { world, bodies } = demoPlanck();
  run = { rill: engine.createWorld(JSON.stringify(demoScene(DX))), world, bodies, frames: 0 };
}

function state(): PlanckDemoState {
  const r = run;
  if (r === null) return { time: 0, stepMs, drawMs, boxes: [] };
  const view = r.rill.bodiesView();
  return {
    time: r.frames * DT,
    stepMs,
    drawMs,
    boxes: r.bodies.map(({ index, body }) => {
      const b = BOXES[index];
      const area = b === undefined ? 0 : 4 * b.halfW * b.halfH;
      return {
        name: b?.name ?? '',
        y: body.getWorldCenter().y,
        vy: body.getLinearVelocity().y,
        submerged: view[index * BODY_FLOATS + 6] ?? 0,
        forceY: lastForce[index] ?? 0,
        weight: (b?.density ?? 0) * area * 9.81,
      };
    }),
  };
}

// World (m) to canvas (px): the tank fills the canvas but for a margin.
const margin = 20;
const scale = Math.min((canvas.width - 2 * margin) / TANK.width, (canvas.height - 2 * margin) / TANK.height);
const px = (x: number): number => canvas.width / 2 + x * scale;
const py = (y: number): number => canvas.height - margin - y * scale;

function draw(r: Run): void {
  if (ctx === null) return;
  ctx.fillStyle = '#f7fafc';
  ctx.fillRect(0, 0, canvas.width, canvas.height);
  ctx.strokeStyle = '#33414e';
  ctx.lineWidth = 3;
  ctx.beginPath();
  ctx.moveTo(px(-TANK.width / 2), py(TANK.height));
  ctx.lineTo(px(-TANK.width / 2), py(0));
  ctx.lineTo(px(TANK.width / 2), py(0));
  ctx.lineTo(px(TANK.width / 2), py(TANK.height));
  ctx.stroke();
  const x = r.rill.positionsView();
  ctx.fillStyle = '#2f7fd0';
  const d = Math.max(2, DX * scale);
  for (let i = 0; i + 1 < x.length; i += 2) {
    ctx.fillRect(px(x[i] ?? 0) - d / 2, py(x[i + 1] ?? 0) - d / 2, d, d);
  }
  for (const { index, body } of r.bodies) {
    const b = BOXES[index];
    if (b === undefined) continue;
    const c = body.getPosition();
    ctx.save();
    ctx.translate(px(c.x), py(c.y));
    ctx.rotate(-body.getAngle());
    ctx.fillStyle = b.density < 1000 ? '#c8934f' : '#7b7f86';
    ctx.fillRect(-b.halfW * scale, -b.halfH * scale, 2 * b.halfW * scale, 2 * b.halfH * scale);
    ctx.restore();
  }
}

function showReadouts(s: PlanckDemoState): void {
  rows.replaceChildren(
    ...s.boxes.map((b) => {
      const tr = document.createElement('tr');
      for (const text of [b.name, b.y.toFixed(3), `${(100 * b.submerged).toFixed(0)} %`, b.forceY.toFixed(1), b.weight.toFixed(1)]) {
        const td = document.createElement('td');
        td.textContent = text;
        tr.append(td);
      }
      return tr;
    }),
  );
}

async function main(): Promise<void> {
  const bytes = await (await fetch(new URL('../rill.wasm', document.baseURI))).arrayBuffer();
  const engine = await Engine.instantiate(await Engine.compile(bytes));
  start(engine);
  window.planckDemo = { state, error: null };
  element('drop').addEventListener('click', () => {
    start(engine);
  });
  // A fixed step of 1/60 s (the coupling's), as many per drawn frame as
  // the wall time since the last one asks for, but no more than fit in
  // 100 ms: where a step costs more than 1/60 s the demo runs slower than
  // real time rather than falling ever further behind.
  let behind = 0;
  let last = performance.now();
  const frame = (now: number): void => {
    const r = run;
    if (r === null) return;
    behind = Math.min(behind + (now - last) / 1000, 0.25);
    last = now;
    const budget = performance.now() + 100;
    try {
      do {
        const t0 = performance.now();
        lastForce = stepCoupled(r.rill, r.world, r.bodies, DT).map((f) => f.fy);
        stepMs = performance.now() - t0;
        r.frames += 1;
        behind -= DT;
      } while (behind >= DT && performance.now() < budget);
      behind = Math.max(behind, 0);
      const t1 = performance.now();
      draw(r);
      drawMs = performance.now() - t1;
      const s = state();
      showReadouts(s);
      status.textContent = `t = ${s.time.toFixed(2)} s, ${r.rill.count.toLocaleString('en')} particles, ${stepMs.toFixed(1)} ms per step`;
    } catch (e) {
      const message = e instanceof Error ? e.message : String(e);
      if (window.planckDemo) window.planckDemo.error = message;
      status.textContent = `stopped: ${message}`;
      return;
    }
    requestAnimationFrame(frame);
  };
  requestAnimationFrame(frame);
}

main().catch((e: unknown) => {
  status.textContent = `could not start: ${e instanceof Error ? e.message : String(e)}`;
});
