// The fill reading: the level the liquid in the container settles to,
// from its volume (particle count × particle volume) and the outline. A
// level read from the volume is steady while the surface sloshes; the jet
// in flight counts too (a few dozen particles, well under 1 % once the pool
// has formed).

import { levelForArea } from '../geometry/polygon';
import type { Layout } from '../scene';
import { CONTAINER_DEPTH } from './theory';

export interface FillReading {
  /** World height of the level, m. */
  level: number;
  /** Above the lowest point of the container, m. */
  height: number;
  /** Of the container's vertical extent, %. */
  percent: number;
  /** For a container CONTAINER_DEPTH deep, L. */
  litres: number;
  /** m² (per metre of depth). */
  liquidArea: number;
}

export function fillReading(l: Layout, count: number, particleVolume: number): FillReading {
  const liquidArea = count * particleVolume;
  const level = levelForArea(l.outline, liquidArea);
  const height = level - l.bounds.minY;
  const extent = l.bounds.maxY - l.bounds.minY;
  return {
    level,
    height,
    percent: (100 * height) / extent,
    litres: liquidArea * CONTAINER_DEPTH * 1000,
    liquidArea,
  };
}
