// The mapping between world metres (y up) and CSS pixels of the canvas
// (y down), fitted so the container fills the canvas with a margin and
// keeps its aspect ratio.

import type { Bounds, Point } from '../geometry/polygon';

export interface View {
  /** CSS px per metre. */
  scale: number;
  /** CSS px position of the world origin. */
  originX: number;
  originY: number;
  /** Canvas size, CSS px. */
  width: number;
  height: number;
}

/** Margin around the container, as a fraction of the canvas' short side. */
export const MARGIN = 0.06;

export function fitView(b: Bounds, width: number, height: number, margin = MARGIN): View {
  const pad = margin * Math.min(width, height);
  const w = Math.max(b.maxX - b.minX, 1e-6);
  const h = Math.max(b.maxY - b.minY, 1e-6);
  const scale = Math.max(1e-6, Math.min((width - 2 * pad) / w, (height - 2 * pad) / h));
  const cx = 0.5 * (b.minX + b.maxX);
  const cy = 0.5 * (b.minY + b.maxY);
  return { scale, originX: 0.5 * width - cx * scale, originY: 0.5 * height + cy * scale, width, height };
}

export function worldToCss(v: View, [x, y]: Point): Point {
  return [v.originX + x * v.scale, v.originY - y * v.scale];
}

export function cssToWorld(v: View, [px, py]: Point): Point {
  return [(px - v.originX) / v.scale, (v.originY - py) / v.scale];
}

/** clip = world·scale + offset (the shaders' u_scale, u_offset). */
export function clipTransform(v: View): { scale: [number, number]; offset: [number, number] } {
  return {
    scale: [(2 * v.scale) / v.width, (2 * v.scale) / v.height],
    offset: [(2 * v.originX) / v.width - 1, 1 - (2 * v.originY) / v.height],
  };
}

/**
 * Sizes `canvas` to its CSS size in device pixels (HiDPI), touching it only
 * when the size changed (that clears it); returns the device size.
 */
export function fitCanvas(
  canvas: { width: number; height: number },
  cssWidth: number,
  cssHeight: number,
  dpr: number,
): [number, number] {
  const w = Math.max(1, Math.round(cssWidth * dpr));
  const h = Math.max(1, Math.round(cssHeight * dpr));
  if (canvas.width !== w || canvas.height !== h) {
    canvas.width = w;
    canvas.height = h;
  }
  return [w, h];
}
