// rill's water in a planck.js world (planck.js: the JavaScript port of
// Box2D). planck owns the bodies and their contacts; rill owns the liquid
// and tells planck what the liquid does to each body. Once a frame:
//
//   1. rill gets each body's state from planck (setBodyState) and steps;
//      over its step the body moves freely under gravity and the liquid,
//      the liquid coupled to it inside rill's pressure solve;
//   2. planck applies the liquid's mean force and torque over that step
//      (bodyForce) and steps over the same time, resolving the contacts.
//
// The force planck applies was measured over the interval planck then
// integrates, from the same state, so the two agree to within planck's
// contacts (crates/rill/tests/external_bodies.rs). The reverse order (planck
// first, with the force of rill's previous step) lags by a frame and shakes
// a floating box at 7 Hz.
//
// Limits (README, "Water in someone else's game"): one exchange per frame, so
// a contact planck resolves reaches the liquid a frame late; rill's copy of a
// body meets no wall during rill's step (planck's contacts put it back); the
// body's density in rill must be planck's (mass = density × area in both).

import * as planck from 'planck';

/** A planck world under Earth's gravity. */
export function newPlanckWorld() {
  return new planck.World({ gravity: new planck.Vec2(0, -9.81) });
}

/** planck's world class (`planck.World` as a type would also name planck's
 * deprecated factory function of that name). */
export type PlanckWorld = ReturnType<typeof newPlanckWorld>;
import type { BodyForce, World as RillWorld } from 'rill-sph';

/** A body planck moves that rill's liquid pushes. */
export interface Coupled {
  /** Its index in rill's world (a scene `bodies` entry with
   * `"external": true`). */
  index: number;
  body: planck.Body;
}

/** One frame of `dt` seconds of both worlds (see the top of this file);
 * returns the liquid's force on each body, which planck applied. */
export function stepCoupled(rill: RillWorld, world: PlanckWorld, bodies: readonly Coupled[], dt: number): BodyForce[] {
  for (const { index, body } of bodies) {
    const c = body.getWorldCenter();
    const v = body.getLinearVelocity();
    rill.setBodyState(index, {
      x: c.x,
      y: c.y,
      angle: body.getAngle(),
      vx: v.x,
      vy: v.y,
      omega: body.getAngularVelocity(),
    });
  }
  rill.step(dt);
  const forces = bodies.map(({ index, body }) => {
    const f = rill.bodyForce(index);
    body.applyForceToCenter(new planck.Vec2(f.fx, f.fy), true);
    body.applyTorque(f.torque, true);
    return f;
  });
  world.step(dt, 8, 3);
  return forces;
}

/** The demo's tank: inner width and height (m), its floor at y = 0. */
export const TANK = { width: 1.0, height: 0.6, depth: 0.3 };

/** A box of the demo: half sizes (m), density (kg/m³), where it starts. */
export interface BoxSpec {
  name: string;
  halfW: number;
  halfH: number;
  density: number;
  x: number;
  y: number;
}

export const BOXES: readonly BoxSpec[] = [
  // Pine: floats with half its height under water.
  { name: 'pine', halfW: 0.08, halfH: 0.05, density: 500, x: -0.22, y: 0.45 },
  // Granite: sinks.
  { name: 'granite', halfW: 0.05, halfH: 0.05, density: 2700, x: 0.22, y: 0.45 },
];

/** rill's scene for the demo at particle spacing `dx` m: the tank, water
 * `TANK.depth` deep, and the boxes as bodies planck moves. */
export function demoScene(dx: number): object {
  const { width: w, height: h, depth } = TANK;
  return {
    name: 'planck.js boxes in rill water',
    fluid: { spacing: dx, viscosity: 0.001 },
    solver: { method: 'pbf', coarse_projection: true },
    gravity: [0, -9.81],
    containers: [{ outline: [[-w / 2, 0], [w / 2, 0], [w / 2, h], [-w / 2, h]] }],
    blocks: [{ min: [-w / 2, 0], max: [w / 2, depth] }],
    bodies: BOXES.map((b) => ({
      shape: { box: { width: 2 * b.halfW, height: 2 * b.halfH } },
      density: b.density,
      position: [b.x, b.y],
      external: true,
    })),
  };
}

/** planck's world for the demo: the tank's walls and the boxes, in rill's
 * order. */
export function demoPlanck(): { world: PlanckWorld; bodies: Coupled[] } {
  const world = newPlanckWorld();
  const { width: w, height: h } = TANK;
  const walls = world.createBody({ type: 'static' });
  const corners = [new planck.Vec2(-w / 2, h), new planck.Vec2(-w / 2, 0), new planck.Vec2(w / 2, 0), new planck.Vec2(w / 2, h)];
  walls.createFixture(new planck.Chain(corners, false), { friction: 0.5 });
  const bodies = BOXES.map((b, index) => {
    const body = world.createBody({ type: 'dynamic', position: new planck.Vec2(b.x, b.y), allowSleep: false });
    body.createFixture(new planck.Box(b.halfW, b.halfH), { density: b.density, friction: 0.5 });
    return { index, body };
  });
  return { world, bodies };
}
