// The fill reading: the engine's measured fill level (the level of the
// main body of liquid above the container's lowest point: in columns about
// two spacings apart, the height at which the container holds each
// column's liquid, and the median over the columns, so a splash or the
// falling jet does not raise it; crates/rill/src/measure/level.rs) and its
// measured liquid volume, put in world terms.

import { bounds } from '../geometry/polygon';
import type { Polygon } from '../geometry/polygon';
import { litres } from './theory';

export interface FillReading {
  /** World height of the level, m (gravity points down −y). */
  level: number;
  /** Above the lowest point of the container, m. */
  height: number;
  /** Of the container's vertical extent now, %. */
  percent: number;
  /** For a container CONTAINER_DEPTH deep, L. */
  litres: number;
  /** m² (per metre of depth). */
  liquidArea: number;
}

/** From the engine's fill level (null: no liquid) and volume, for the
 * container's outline at its current pose. */
export function fillReading(outline: Polygon, fillLevel: number | null, liquidVolume: number): FillReading {
  const b = bounds(outline);
  const height = fillLevel ?? 0;
  return {
    level: b.minY + height,
    height,
    percent: (100 * height) / (b.maxY - b.minY),
    litres: litres(liquidVolume),
    liquidArea: liquidVolume,
  };
}
