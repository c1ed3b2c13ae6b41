import { describe, expect, it } from 'vitest';
import { BUDGET_MS, MAX_OWED_S, Pacer, runTick, TICK_MS } from '../../src/worker/pacer';

/**
 * Runs the worker's tick loop on a fake clock against an engine that costs
 * `msPerSimS` ms of wall time per simulated second. Like the worker, a tick
 * that ends behind is followed at once, else after the rest of TICK_MS.
 */
function run(msPerSimS: number, ticks: number): { speed: number; worstTickMs: number; simS: number; wallMs: number } {
  const p = new Pacer();
  let now = 0;
  let last = 0;
  let worst = 0;
  let simS = 0;
  for (let k = 0; k < ticks; k++) {
    const tickStart = now;
    const r = runTick(
      p,
      tickStart - last,
      () => 1e-4,
      (dt) => {
        now += dt * msPerSimS;
        simS += dt;
        return 1;
      },
      () => now,
    );
    last = tickStart;
    worst = Math.max(worst, r.spentMs);
    now = tickStart + (r.behind ? r.spentMs : Math.max(TICK_MS, r.spentMs));
  }
  return { speed: p.simSpeed(), worstTickMs: worst, simS, wallMs: now };
}

describe('pacer', () => {
  it('keeps real time when the engine is fast', () => {
    const r = run(100, 240);
    expect(r.speed).toBeCloseTo(1, 2);
    expect(r.simS / (r.wallMs / 1000)).toBeCloseTo(1, 1);
  });

  it('runs slower than real time, busy all the while, when the engine is slow', () => {
    // 10 s of wall per simulated second: the best possible is 0.1×.
    const r = run(10_000, 600);
    expect(r.speed).toBeGreaterThan(0.095);
    expect(r.speed).toBeLessThanOrEqual(0.1 + 1e-9);
    // Chunks are sized to the cost, so a tick stays near its budget and
    // frames keep coming.
    expect(r.worstTickMs).toBeLessThan(2 * BUDGET_MS);
  });

  it('reports the speed it measures over the last second', () => {
    const r = run(2_500, 600); // 0.4× at best
    expect(r.speed).toBeGreaterThan(0.38);
    expect(r.speed).toBeLessThanOrEqual(0.4 + 1e-9);
  });

  it('never owes more than the cap, so a stall is not made up', () => {
    const p = new Pacer();
    p.elapse(5000);
    expect(p.owedS).toBe(MAX_OWED_S);
  });

  it('steps nothing when nothing is owed, and never less than a substep', () => {
    const p = new Pacer();
    expect(p.nextChunk(1e-3)).toBe(0);
    p.elapse(0.5);
    expect(p.nextChunk(1e-3)).toBe(0); // 0.5 ms owed < one 1 ms substep
    p.elapse(16);
    expect(p.nextChunk(1e-3)).toBeGreaterThanOrEqual(1e-3);
  });

  it('forgets history on reset', () => {
    const p = new Pacer();
    p.elapse(16);
    p.record(0.016, 5, 10);
    p.endTick();
    expect(p.simSpeed()).toBeGreaterThan(0);
    p.reset();
    expect(p.simSpeed()).toBe(0);
    expect(p.owedS).toBe(0);
  });
});
