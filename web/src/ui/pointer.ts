// Canvas pointer input: a click or tap drops a burst of liquid there; a
// drag pushes the liquid along with the pointer (the user force).

import type { Point } from '../geometry/polygon';

/** A press that moves less than this (CSS px) is a click, not a drag. */
export const CLICK_SLOP_PX = 6;

export interface PointerActions {
  /** World position of the click, m. */
  burst(at: Point): void;
  /** Drag moved from → to (world m) in dtS seconds of wall time. */
  push(from: Point, to: Point, dtS: number): void;
  /** Current drag for the overlay, or null when it ends. */
  dragging(drag: { from: Point; to: Point } | null): void;
}

export function attachPointer(
  canvas: HTMLElement,
  toWorld: (clientX: number, clientY: number) => Point,
  actions: PointerActions,
): void {
  let down: { x: number; y: number; id: number } | null = null;
  let dragging = false;
  let last: { p: Point; t: number } | null = null;
  let start: Point | null = null;

  canvas.addEventListener('pointerdown', (e) => {
    if (e.button !== 0) return;
    canvas.setPointerCapture(e.pointerId);
    down = { x: e.clientX, y: e.clientY, id: e.pointerId };
    dragging = false;
    start = toWorld(e.clientX, e.clientY);
    last = { p: start, t: e.timeStamp };
  });

  canvas.addEventListener('pointermove', (e) => {
    if (down?.id !== e.pointerId || last === null || start === null) return;
    if (!dragging && Math.hypot(e.clientX - down.x, e.clientY - down.y) < CLICK_SLOP_PX) return;
    dragging = true;
    const p = toWorld(e.clientX, e.clientY);
    const dt = Math.max(1e-3, (e.timeStamp - last.t) / 1000);
    actions.push(last.p, p, dt);
    actions.dragging({ from: start, to: p });
    last = { p, t: e.timeStamp };
  });

  const end = (e: PointerEvent, cancelled: boolean): void => {
    if (down?.id !== e.pointerId) return;
    if (!dragging && !cancelled) actions.burst(toWorld(down.x, down.y));
    if (dragging) actions.dragging(null);
    down = null;
    dragging = false;
    last = null;
    start = null;
  };
  canvas.addEventListener('pointerup', (e) => {
    end(e, false);
  });
  canvas.addEventListener('pointercancel', (e) => {
    end(e, true);
  });
}
