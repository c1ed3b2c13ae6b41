// Paces the simulation against the wall clock without ever blocking the
// page. Simulated time is owed as real time passes; each tick the worker
// steps what is owed, in chunks, until its work budget is spent, then posts
// a frame and yields so messages (pause, burst, drag) are handled promptly.
// Debt is capped: when the work cannot keep up, the rest is forgiven and
// simulated time runs slower than real time (reported as the sim speed)
// instead of the sim falling ever further behind.

import { FRAME_DT } from '../scene';

/** Target tick period, ms (one display frame). */
export const TICK_MS = 1000 / 60;
/** Stepping work per tick, ms, before a frame is posted. */
export const BUDGET_MS = 12;
/** Most simulated time owed, s: a longer stall is not made up. */
export const MAX_OWED_S = 0.1;
/** Window of the sim-speed measurement, ms. */
export const SPEED_WINDOW_MS = 1000;

interface Sample {
  wallMs: number;
  simS: number;
  substeps: number;
  /** Of wallMs, spent stepping. */
  busyMs: number;
}

export class Pacer {
  private owed = 0;
  /** Cost estimate, wall ms per simulated s; NaN until measured. */
  private msPerSimS = Number.NaN;
  private samples: Sample[] = [];
  private pending: Sample = { wallMs: 0, simS: 0, substeps: 0, busyMs: 0 };

  constructor(
    readonly budgetMs: number = BUDGET_MS,
    readonly frameDt: number = FRAME_DT,
  ) {}

  /** Real time passed while playing. */
  elapse(wallMs: number): void {
    this.owed = Math.min(this.owed + Math.max(0, wallMs) / 1000, MAX_OWED_S);
    this.pending.wallMs += Math.max(0, wallMs);
  }

  /**
   * The next chunk to step, s, or 0 when nothing is owed. A chunk is sized
   * to cost about half the budget by the cost estimate, so a tick ends near
   * its budget; it is never shorter than one stable substep (`minDt`:
   * anything less costs a whole substep anyway) nor longer than a frame.
   */
  nextChunk(minDt: number): number {
    const floor = Math.min(Math.max(minDt, 1e-5), this.frameDt);
    // Before the first measurement, one substep: the cost is unknown.
    const ideal = Number.isFinite(this.msPerSimS) ? (0.5 * this.budgetMs) / this.msPerSimS : floor;
    const chunk = Math.min(Math.max(ideal, floor), this.frameDt);
    if (this.owed < floor) return 0;
    return Math.min(chunk, this.owed);
  }

  /** A chunk was stepped: `simS` seconds in `wallMs`, with `substeps`. */
  record(simS: number, wallMs: number, substeps: number): void {
    this.owed = Math.max(0, this.owed - simS);
    const cost = Math.max(wallMs, 0.01) / simS;
    this.msPerSimS = Number.isFinite(this.msPerSimS) ? 0.7 * this.msPerSimS + 0.3 * cost : cost;
    this.pending.simS += simS;
    this.pending.substeps += substeps;
    this.pending.busyMs += wallMs;
  }

  /** Closes a tick's sample for the speed window. */
  endTick(): void {
    this.samples.push(this.pending);
    this.pending = { wallMs: 0, simS: 0, substeps: 0, busyMs: 0 };
    let wall = 0;
    for (let i = this.samples.length - 1; i >= 0; i--) {
      wall += this.samples[i]?.wallMs ?? 0;
      if (wall > SPEED_WINDOW_MS) {
        this.samples = this.samples.slice(i);
        break;
      }
    }
  }

  /** Simulated seconds per wall second over the window (0 before data). */
  simSpeed(): number {
    let wall = 0;
    let sim = 0;
    for (const s of this.samples) {
      wall += s.wallMs;
      sim += s.simS;
    }
    return wall > 0 ? sim / (wall / 1000) : 0;
  }

  /** Stepping time per wall-clock second over the window, ms/s. */
  busyMsPerS(): number {
    let wall = 0;
    let busy = 0;
    for (const s of this.samples) {
      wall += s.wallMs;
      busy += s.busyMs;
    }
    return wall > 0 ? (1000 * busy) / wall : 0;
  }

  /** Substeps per FRAME_DT of simulated time over the window. */
  substepsPerFrame(): number {
    let sim = 0;
    let n = 0;
    for (const s of this.samples) {
      sim += s.simS;
      n += s.substeps;
    }
    return sim > 0 ? (n / sim) * this.frameDt : 0;
  }

  /** Paused: forget the debt and the speed history. */
  reset(): void {
    this.owed = 0;
    this.samples = [];
    this.pending = { wallMs: 0, simS: 0, substeps: 0, busyMs: 0 };
  }

  get owedS(): number {
    return this.owed;
  }
}

export interface TickResult {
  /** Still owing simulated time when the budget ran out. */
  behind: boolean;
  spentMs: number;
}

/**
 * One tick of the worker: owes `sinceLastMs` of real time, then steps
 * chunks until nothing is owed or the budget is spent. `step` advances the
 * engine by dt seconds and returns the substeps it took; `clock` is ms.
 */
export function runTick(
  p: Pacer,
  sinceLastMs: number,
  minDt: () => number,
  step: (dt: number) => number,
  clock: () => number,
): TickResult {
  const start = clock();
  p.elapse(sinceLastMs);
  let behind = false;
  for (;;) {
    const dt = p.nextChunk(minDt());
    if (dt <= 0) break;
    const t0 = clock();
    const substeps = step(dt);
    const t1 = clock();
    p.record(dt, t1 - t0, substeps);
    if (t1 - start >= p.budgetMs) {
      behind = p.owedS > 0;
      break;
    }
  }
  p.endTick();
  return { behind, spentMs: clock() - start };
}
