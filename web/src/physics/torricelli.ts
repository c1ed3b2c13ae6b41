// Live draining against Torricelli's law. When the drain of an upright
// rectangular tank opens, the run starts from the measured level h₀ at
// that moment (time t₀); from then on the 2D law predicts
//
//   h(t) = (√h₀ − C_d (w/W) √(g/2) (t − t₀))²,   Q(t) = C_d w √(2 g h(t)),
//
// with w the slot's width and W the tank's (both at the container's size).
// A run ends when the drain closes, the tank tilts or changes, or time
// goes back (a reset); the next opening starts a new one.

import { DRAIN_CD, drainLevel, drainTime, orificeFlow } from './theory';

export interface DrainSample {
  /** Simulated time, s. */
  time: number;
  /** Is the drain open (as the engine reports it)? */
  open: boolean;
  /** Does the closed form apply: an upright rectangular tank at rest? */
  applies: boolean;
  /** Measured fill level, m (null: empty). */
  level: number | null;
  /** Slot and tank widths, m (world). */
  slot: number;
  tank: number;
  /** m/s². */
  g: number;
}

export interface DrainPrediction {
  /** Where the run started. */
  t0: number;
  h0: number;
  /** The law now: level, m, and outflow, m²/s per metre of depth. */
  level: number;
  outflow: number;
  /** When the law says the tank is empty, s of simulated time. */
  emptyAt: number;
}

export class DrainRun {
  private run: { t0: number; h0: number; key: string } | null = null;
  private lastTime = -Infinity;

  constructor(private readonly cd = DRAIN_CD) {}

  /** Feeds one sample; returns the prediction for it, or null when no run
   * is going (drain closed, the law does not apply, no liquid at the
   * start). */
  update(s: DrainSample): DrainPrediction | null {
    if (s.time < this.lastTime) this.run = null; // reset: time went back
    this.lastTime = s.time;
    const key = `${String(s.slot)} ${String(s.tank)} ${String(s.g)}`;
    if (!s.open || !s.applies || (this.run !== null && this.run.key !== key)) {
      this.run = null;
      if (!s.open || !s.applies) return null;
    }
    if (this.run === null) {
      if (s.level === null || s.level <= 0) return null;
      this.run = { t0: s.time, h0: s.level, key };
    }
    const { t0, h0 } = this.run;
    const level = drainLevel(s.tank, this.cd, s.slot, s.g, h0, s.time - t0);
    return {
      t0,
      h0,
      level,
      outflow: orificeFlow(this.cd, s.slot, s.g, level),
      emptyAt: t0 + drainTime(s.tank, this.cd, s.slot, s.g, h0),
    };
  }

  clear(): void {
    this.run = null;
    this.lastTime = -Infinity;
  }
}
