// The 2D layer over the liquid: container walls (the engine's segments at
// the current pose, the open drain left out), the domain edge where
// outflow is removed, the nozzle, the fill level, the pressure probe, the
// rigid bodies (filled outlines over the liquid) and the drag arrow. A 2D canvas gives crisp lines of any width, which
// WebGL's lines do not.

import { intervalsAt } from '../geometry/polygon';
import type { Point } from '../geometry/polygon';
import { fitCanvas, worldToCss } from './view';
import type { View } from './view';

export const DOMAIN_LABEL = 'domain edge: outflow is removed here';
/** Height the label needs, CSS px (11 px text and a gap). */
const LABEL_HEIGHT = 14;

/**
 * Where the domain edge's label goes, CSS px: just outside the domain's
 * rectangle (top `top`, bottom `bottom`), above it where the canvas
 * (`height` high) has room, else below it, and inside its top edge only if
 * neither has. Inside, at fine resolutions the domain's margin over the lid
 * is a few pixels and the label would sit on the lid.
 */
export function domainLabelAt(top: number, bottom: number, height: number): { y: number; baseline: 'top' | 'bottom' } {
  if (top >= LABEL_HEIGHT) return { y: top - 3, baseline: 'bottom' };
  if (bottom + LABEL_HEIGHT <= height) return { y: bottom + 3, baseline: 'top' };
  return { y: top + 3, baseline: 'top' };
}

export interface OverlayScene {
  /** (ax, ay, bx, by) per segment, m. */
  walls: Float32Array;
  /** The container now, world m (for the level line). */
  outline: readonly Point[];
  /** [min x, min y, max x, max y], m, or null. */
  domain: readonly [number, number, number, number] | null;
  nozzle: { position: Point; width: number };
  probe: Point;
  /** World height of the fill level, m, or null when empty. */
  level: number | null;
  levelLabel: string;
  /** Current drag: from, to in world m. */
  drag: { from: Point; to: Point } | null;
  /** Rigid bodies at their poses (world m), drawn in order; `selected`
   * gets a highlighted edge. */
  bodies: readonly { outline: readonly Point[]; fill: string; selected: boolean }[];
  /** A held body: the grabbed point and the pointer, world m. */
  grab: { from: Point; to: Point } | null;
}

export class Overlay {
  private readonly ctx: CanvasRenderingContext2D;

  constructor(readonly canvas: HTMLCanvasElement) {
    const ctx = canvas.getContext('2d');
    if (ctx === null) throw new Error('2D canvas is not available');
    this.ctx = ctx;
  }

  resize(cssWidth: number, cssHeight: number, dpr: number): void {
    fitCanvas(this.canvas, cssWidth, cssHeight, dpr);
    // Draw in CSS pixels; the transform makes them device pixels.
    this.ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  }

  draw(view: View, s: OverlayScene): void {
    const c = this.ctx;
    c.clearRect(0, 0, view.width, view.height);
    const px = (p: Point): Point => worldToCss(view, p);

    // Domain edge: liquid that falls past it is removed (and counted).
    if (s.domain !== null) {
      const [ax, ay] = px([s.domain[0], s.domain[3]]);
      const [bx, by] = px([s.domain[2], s.domain[1]]);
      // Solid: a dashed rectangle this size costs a software-rendered page
      // a sixth of its frame rate.
      c.strokeStyle = 'rgba(139, 148, 158, 0.35)';
      c.lineWidth = 1;
      c.strokeRect(ax, ay, bx - ax, by - ay);
      c.fillStyle = 'rgba(139, 148, 158, 0.8)';
      c.font = '11px system-ui, sans-serif';
      const at = domainLabelAt(ay, by, view.height);
      c.textBaseline = at.baseline;
      c.fillText(DOMAIN_LABEL, ax + 4, at.y);
    }

    // Fill level: dashed, across the container's inside at that height.
    if (s.level !== null) {
      const spans = intervalsAt(s.outline, s.level);
      c.save();
      c.setLineDash([6, 5]);
      c.strokeStyle = 'rgba(255, 214, 102, 0.85)';
      c.lineWidth = 1.5;
      c.beginPath();
      let right: Point | null = null;
      for (const [xa, xb] of spans) {
        const a = px([xa, s.level]);
        const b = px([xb, s.level]);
        c.moveTo(a[0], a[1]);
        c.lineTo(b[0], b[1]);
        right = b;
      }
      c.stroke();
      c.restore();
      if (right !== null) {
        c.fillStyle = 'rgba(255, 214, 102, 0.95)';
        c.font = '12px system-ui, sans-serif';
        c.textBaseline = 'bottom';
        c.fillText(s.levelLabel, right[0] + 6, right[1] + 6);
      }
    }

    // Bodies, over the liquid.
    c.lineJoin = 'round';
    for (const b of s.bodies) {
      if (b.outline.length < 3) continue;
      c.beginPath();
      b.outline.forEach((p, i) => {
        const [x, y] = px(p);
        if (i === 0) c.moveTo(x, y);
        else c.lineTo(x, y);
      });
      c.closePath();
      c.fillStyle = b.fill;
      c.fill();
      c.strokeStyle = b.selected ? '#58a6ff' : 'rgba(14, 17, 22, 0.8)';
      c.lineWidth = b.selected ? 2.5 : 1.5;
      c.stroke();
    }
    if (s.grab !== null) {
      const [ax, ay] = px(s.grab.from);
      const [bx, by] = px(s.grab.to);
      c.strokeStyle = 'rgba(88, 166, 255, 0.9)';
      c.lineWidth = 1.5;
      c.beginPath();
      c.moveTo(ax, ay);
      c.lineTo(bx, by);
      c.stroke();
      c.fillStyle = 'rgba(88, 166, 255, 0.9)';
      c.beginPath();
      c.arc(ax, ay, 3, 0, 2 * Math.PI);
      c.fill();
    }

    // Walls.
    c.strokeStyle = '#c9d1d9';
    c.lineWidth = 3;
    c.lineCap = 'round';
    c.beginPath();
    for (let i = 0; i + 3 < s.walls.length; i += 4) {
      const a = px([s.walls[i] ?? 0, s.walls[i + 1] ?? 0]);
      const b = px([s.walls[i + 2] ?? 0, s.walls[i + 3] ?? 0]);
      c.moveTo(a[0], a[1]);
      c.lineTo(b[0], b[1]);
    }
    c.stroke();

    // Nozzle: a small bar where the jet leaves.
    const [nx, ny] = px(s.nozzle.position);
    const half = 0.5 * s.nozzle.width * view.scale;
    c.fillStyle = '#8b949e';
    c.fillRect(nx - half - 3, ny - 10, 2 * half + 6, 7);

    // Probe.
    const [qx, qy] = px(s.probe);
    c.strokeStyle = 'rgba(255, 214, 102, 0.95)';
    c.lineWidth = 1.5;
    c.beginPath();
    c.arc(qx, qy, 4, 0, 2 * Math.PI);
    c.stroke();

    if (s.drag !== null) {
      const [ax, ay] = px(s.drag.from);
      const [bx, by] = px(s.drag.to);
      c.strokeStyle = 'rgba(255, 255, 255, 0.8)';
      c.lineWidth = 2;
      c.beginPath();
      c.moveTo(ax, ay);
      c.lineTo(bx, by);
      c.stroke();
      c.beginPath();
      c.arc(bx, by, 5, 0, 2 * Math.PI);
      c.stroke();
    }
  }
}
