// Plain data the engine's readouts and setters take, shared with the
// app's worker protocol.

/** f32 per body in `World.bodiesView()` (crates/rill-wasm/src/bodies.rs,
 * BODY_FLOATS): centre of mass x, y (m), angle (rad), velocity x, y (m/s),
 * angular velocity (rad/s), submerged fraction (0–1), buoyant force (N/m),
 * drag x, y (N/m). */
export const BODY_FLOATS = 10;

/** A body's state as another rigid-body engine has it
 * (`World.setBodyState`). */
export interface BodyStateIn {
  /** Centre of mass, m. */
  x: number;
  y: number;
  /** rad, counter-clockwise. */
  angle: number;
  /** m/s. */
  vx: number;
  vy: number;
  /** rad/s, counter-clockwise. */
  omega: number;
}

/** A container where it is now and where it is turning or growing to
 * (`World.containerPose`). */
export interface ContainerPose {
  /** Centre, m. */
  x: number;
  y: number;
  /** Degrees, counter-clockwise. */
  tilt: number;
  scale: number;
  targetTilt: number;
  targetScale: number;
  moving: boolean;
}
