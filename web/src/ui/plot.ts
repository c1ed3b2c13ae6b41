// Live plot of the fill level and the flows against simulated time (uPlot:
// small, fast, canvas-based): the engine's measured level, inflow and
// outflow, and while the drain of a rectangular tank is open the level
// and outflow Torricelli's law predicts (dashed).

import uPlot from 'uplot';
import 'uplot/dist/uPlot.min.css';

/** Seconds of simulated time kept on the plot. */
export const PLOT_WINDOW_S = 60;

export interface PlotSample {
  /** Simulated time, s. */
  time: number;
  /** Measured fill level, mm. */
  levelMm: number;
  /** Torricelli's level, mm, or null when no draining run is going. */
  lawLevelMm: number | null;
  /** L/s (for the slice physics/theory CONTAINER_DEPTH deep). */
  inflow: number;
  outflow: number;
  lawOutflow: number | null;
}

type Column = (number | null)[];

/** uPlot series indices of Torricelli's level and outflow (0 is time). */
const LAW_LEVEL = 2;
const LAW_OUTFLOW = 5;

export class FillPlot {
  private readonly plot: uPlot;
  private readonly t: number[] = [];
  private readonly cols: Column[] = [[], [], [], [], []];
  private last = -Infinity;
  /** Are Torricelli's series in the legend (null: not yet decided)? */
  private lawShown: boolean | null = null;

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
          label: 'flow (L/s)',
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
        { label: 'Torricelli level (mm)', scale: 'mm', stroke: '#a5d6ff', width: 1.5, dash: [6, 4] },
        { label: 'inflow (L/s)', scale: 'rate', stroke: '#f0b429', width: 1.5 },
        { label: 'outflow (L/s)', scale: 'rate', stroke: '#f85149', width: 1.5 },
        { label: 'Torricelli outflow (L/s)', scale: 'rate', stroke: '#ffa198', width: 1.5, dash: [6, 4] },
      ],
    };
    this.plot = new uPlot(opts, [[], [], [], [], [], []], root);
    this.showLaw();
    new ResizeObserver(() => {
      this.plot.setSize({ width: Math.max(200, root.clientWidth), height: 160 });
    }).observe(root);
  }

  add(s: PlotSample): void {
    if (s.time <= this.last) {
      if (s.time < this.last) this.clear(); // reset: time went back
      else return;
    }
    this.last = s.time;
    this.t.push(s.time);
    const values = [s.levelMm, s.lawLevelMm, s.inflow, s.outflow, s.lawOutflow];
    this.cols.forEach((c, k) => c.push(values[k] ?? null));
    while (this.t.length > 0 && (this.t[0] ?? s.time) < s.time - PLOT_WINDOW_S) {
      this.t.shift();
      for (const c of this.cols) c.shift();
    }
    this.plot.setData([this.t, ...this.cols]);
    this.showLaw();
  }

  /** Torricelli's series are in the legend only while the plot has values
   * of them (a drain open on an upright rectangular tank). */
  private showLaw(): void {
    const has = (this.cols[LAW_LEVEL - 1] ?? []).some((v) => v !== null) || (this.cols[LAW_OUTFLOW - 1] ?? []).some((v) => v !== null);
    if (has === this.lawShown) return;
    this.lawShown = has;
    // The legend's rows by label: whether uPlot lists the x series there
    // depends on its legend mode.
    const labels = new Set([LAW_LEVEL, LAW_OUTFLOW].map((k) => this.plot.series[k]?.label));
    for (const row of this.plot.root.querySelectorAll<HTMLElement>('.u-legend .u-series')) {
      if (labels.has(row.textContent.trim())) row.style.display = has ? '' : 'none';
    }
  }

  clear(): void {
    this.t.length = 0;
    for (const c of this.cols) c.length = 0;
    this.last = -Infinity;
    this.plot.setData([[], [], [], [], [], []]);
    this.showLaw();
  }
}
