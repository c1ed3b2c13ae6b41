// Canvas pointer input: a press on a body grabs it (moving drags it,
// release lets go); elsewhere a click or tap does the tool's action (a
// burst of liquid or a dropped body) and a drag pushes the liquid along
// with the pointer (the user force). Moving without a button hovers.

import type { Point } from '../geometry/polygon';

/** A press that moves less than this (CSS px) is a click, not a drag. */
export const CLICK_SLOP_PX = 6;

export interface PointerActions {
  /** A press at `at` (world, m): true if it grabbed a body, which then
   * follows the pointer (`drag`) until `release`. */
  grab(at: Point): boolean;
  /** The grabbed body's target moved to `at`, world m. */
  drag(at: Point): void;
  /** The grab ended (button up or the pointer lost). */
  release(): void;
  /** The pointer is over `at` without a button, or left (null). */
  hover(at: Point | null): void;
  /** World position of the click, m. */
  click(at: Point): void;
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
  /** The pointer holding a body, if one does. */
  let grabbing: number | null = null;

  canvas.addEventListener('pointerdown', (e) => {
    if (e.button !== 0) return;
    canvas.setPointerCapture(e.pointerId);
    const at = toWorld(e.clientX, e.clientY);
    if (actions.grab(at)) {
      grabbing = e.pointerId;
      return;
    }
    down = { x: e.clientX, y: e.clientY, id: e.pointerId };
    dragging = false;
    start = at;
    last = { p: start, t: e.timeStamp };
  });

  canvas.addEventListener('pointermove', (e) => {
    if (grabbing === e.pointerId) {
      actions.drag(toWorld(e.clientX, e.clientY));
      return;
    }
    if (down === null) actions.hover(toWorld(e.clientX, e.clientY));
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
    if (grabbing === e.pointerId) {
      grabbing = null;
      actions.release();
      return;
    }
    if (down?.id !== e.pointerId) return;
    if (!dragging && !cancelled) actions.click(toWorld(down.x, down.y));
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
  canvas.addEventListener('pointerleave', () => {
    if (down === null && grabbing === null) actions.hover(null);
  });
}
