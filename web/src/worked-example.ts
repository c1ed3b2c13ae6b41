// The seed's worked example (docs/worked-example.md): pour 2 L of water
// into a 300 × 200 × 400 mm container at 150 particles/s with at most
// 25,000 particles, then again at 0.05 Pa·s. The app simulates the
// container's 2D section, 300 mm wide and 400 mm high; the 200 mm depth is
// CONTAINER_DEPTH, which turns the section's areas into litres.

import type { Params } from './params';
import { CONTAINER_DEPTH } from './physics/theory';

/** The seed's numbers. */
export const SEED = {
  volumeL: 2,
  width: 0.3,
  depth: 0.2,
  height: 0.4,
  rate: 150,
  /** The seed's 150 particles/s as a volume flow, L/s: each of its 25,000
   * particles holds 0.2 m × (2.191 mm)² = 0.960 mL, so 0.144 L/s, and the
   * 2 L pour takes 13.9 s (the seed says 13). */
  flowL: 0.144,
  maxParticles: 25000,
  viscosities: [0.001, 0.05],
  /** What the seed page quotes for the result. */
  crownMm: 80,
  columnMm: 180,
  fillTimeS: 13,
} as const;

/** The settings of the worked example (water; the second run differs in
 * viscosity only). Display settings and the presets' other shapes stay as
 * they are. */
export function workedExample(p: Params): Params {
  return {
    ...p,
    container: 'rect',
    width: SEED.width,
    height: SEED.height,
    tilt: 0,
    size: 1,
    fill: 0,
    drain: false,
    gravity: 9.81,
    zeroG: false,
    viscosity: SEED.viscosities[0],
    pour: true,
    pourFlow: SEED.flowL,
    pourVolume: SEED.volumeL,
    maxParticles: SEED.maxParticles,
    solver: 'dfsph',
  };
}

/** Are these the worked example's settings, at either of its viscosities?
 * (The display settings, drain width and ramp sizes do not matter.) */
export function isWorkedExample(p: Params): boolean {
  const w = workedExample(p);
  return (
    (Object.keys(w) as (keyof Params)[]).every((k) => k === 'viscosity' || p[k] === w[k]) &&
    (SEED.viscosities as readonly number[]).includes(p.viscosity)
  );
}

/** The seed's footprint, m²: 0.3 m × 0.2 m. */
export const FOOTPRINT = SEED.width * CONTAINER_DEPTH;

/** A column of `litres` over the seed's footprint, m: 2 L → 33.3 mm. */
export function seedColumn(litres: number): number {
  return litres / 1000 / FOOTPRINT;
}

/** Litres a column `h` m high holds over the seed's footprint: 180 mm →
 * 10.8 L. */
export function seedVolume(h: number): number {
  return h * FOOTPRINT * 1000;
}

/** One row of bench/worked-example.csv. */
export interface Recorded {
  viscosity: number;
  volumeL: number;
  fillTimeS: number;
  crownMm: number;
  settleS: number;
  columnMm: number;
  expectedMm: number;
}

/**
 * What `cargo run --release -p rill-cli --example worked_example` (the
 * native engine, DFSPH) wrote to bench/worked-example.csv: a recorded
 * result, not live values. test/unit/worked-example.test.ts checks these
 * against the CSV.
 */
export const RECORDED: readonly Recorded[] = [
  { viscosity: 0.001, volumeL: 1.9999, fillTimeS: 13.883, crownMm: 95.3, settleS: 0.43, columnMm: 33.31, expectedMm: 33.33 },
  { viscosity: 0.05, volumeL: 1.9999, fillTimeS: 13.883, crownMm: 68.7, settleS: 0.42, columnMm: 33.31, expectedMm: 33.33 },
];

/** The recorded run's nozzle (scenes/worked-example.json): its exit under
 * the lid, m, and speed, m/s. The app's nozzle differs (scene.ts). */
export const RECORDED_NOZZLE = { belowLid: 0.02, speed: 0.1 } as const;
