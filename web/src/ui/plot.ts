// Live plot of the fill level and the inflow against simulated time
// (uPlot: small, fast, canvas-based).

import uPlot from 'uplot';
import 'uplot/dist/uPlot.min.css';

/** Seconds of simulated time kept on the plot. */
export const PLOT_WINDOW_S = 60;
/** Inflow is averaged over this much simulated time: the nozzle adds whole
 * rows of particles, so counts between close samples jump. */
export const INFLOW_WINDOW_S = 0.25;

export class FillPlot {
  private readonly plot: uPlot;
  private readonly t: number[] = [];
  private readonly level: number[] = [];
  /** null: no rate yet (first sample), drawn as a gap. */
  private readonly inflow: (number | null)[] = [];
  private last: { t: number; count: number } | null = null;
  private readonly counts: { t: number; count: number }[] = [];

  constructor(root: HTMLElement) {
    const opts: uPlot.Options = {
      width: Math.max(200, root.clientWidth),
      height: 160,
      legend: { show: true, live: false },
      cursor: { show: false },
      scales: { x: { time: false }, mm: { auto: true }, rate: { auto: true } },
      axes: [
        { label: 'simulated time (s)', stroke: '#8b949e', grid: { stroke: '#30363d' } },
        { scale: 'mm', label: 'fill level (mm)', stroke: '#58a6ff', grid: { stroke: '#30363d' } },
        {
          scale: 'rate',
          label: 'inflow (particles/s)',
          // uPlot's Axis.Side is an ambient const enum, which isolatedModules
          // cannot reference: 1 is its Right.
          // eslint-disable-next-line @typescript-eslint/no-unsafe-enum-assignment
          side: 1,
          stroke: '#f0b429',
          grid: { show: false },
        },
      ],
      series: [
        { label: 't (s)' },
        { label: 'fill level (mm)', scale: 'mm', stroke: '#58a6ff', width: 2 },
        { label: 'inflow (particles/s)', scale: 'rate', stroke: '#f0b429', width: 1.5 },
      ],
    };
    this.plot = new uPlot(opts, [[], [], []], root);
    new ResizeObserver(() => {
      this.plot.setSize({ width: Math.max(200, root.clientWidth), height: 160 });
    }).observe(root);
  }

  /** Adds a sample; inflow is the change in particle count per simulated
   * second since the last sample. */
  add(time: number, levelMm: number, count: number): void {
    const prev = this.last;
    if (prev !== null && time <= prev.t) {
      if (time < prev.t) this.clear(); // reset: time went back
      else return;
    }
    this.last = { t: time, count };
    this.counts.push({ t: time, count });
    while (this.counts.length > 2 && (this.counts[1]?.t ?? time) <= time - INFLOW_WINDOW_S) this.counts.shift();
    const first = this.counts[0];
    const inflow = first === undefined || first.t >= time ? null : (count - first.count) / (time - first.t);
    this.t.push(time);
    this.level.push(levelMm);
    this.inflow.push(inflow);
    while (this.t.length > 0 && (this.t[0] ?? time) < time - PLOT_WINDOW_S) {
      this.t.shift();
      this.level.shift();
      this.inflow.shift();
    }
    this.plot.setData([this.t, this.level, this.inflow]);
  }

  clear(): void {
    this.t.length = 0;
    this.level.length = 0;
    this.inflow.length = 0;
    this.last = null;
    this.counts.length = 0;
    this.plot.setData([[], [], []]);
  }
}
