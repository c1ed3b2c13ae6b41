// Generated from crates/rill/src/def/fields.rs by
// `RILL_BLESS=1 cargo test -p rill-scene --test generated`; do not edit.
// The scene fields' units, ranges and defaults, for the app's parameters
// to be checked against (web/test/unit/scene-fields.test.ts).

/** A numeric scene field: its range [min, max] (each component, for a
 * pair), `exclusiveMin` where the range is (min, max]. */
export interface SceneField {
  readonly unit: string;
  readonly min: number;
  readonly max: number;
  readonly exclusiveMin: boolean;
  readonly integer: boolean;
  readonly default?: number | readonly number[];
}

export const SCENE_FIELDS = {
  'fluid.spacing': { unit: "m", min: 0.0001, max: 1.0, exclusiveMin: false, integer: false, default: 0.02 },
  'fluid.rest_density': { unit: "kg/m³", min: 1.0, max: 20000.0, exclusiveMin: false, integer: false, default: 1000 },
  'fluid.viscosity': { unit: "Pa·s", min: 0.0, max: 100.0, exclusiveMin: false, integer: false, default: 0.001 },
  'fluid.support_ratio': { unit: "spacings", min: 1.8, max: 4.0, exclusiveMin: false, integer: false, default: 2.4 },
  'fluid.artificial_viscosity': { unit: "", min: 0.0, max: 1.0, exclusiveMin: false, integer: false, default: 0.1 },
  'fluid.wall_artificial_viscosity': { unit: "", min: 0.0, max: 1.0, exclusiveMin: false, integer: false, default: 0.02 },
  'solver.sound_speed': { unit: "m/s", min: 0.1, max: 2000.0, exclusiveMin: false, integer: false },
  'solver.cfl': { unit: "", min: 0.01, max: 1.0, exclusiveMin: false, integer: false },
  'solver.max_dt': { unit: "s", min: 1e-6, max: 0.1, exclusiveMin: false, integer: false, default: 0.008333334 },
  'solver.density_tolerance': { unit: "fraction", min: 1e-6, max: 0.1, exclusiveMin: false, integer: false, default: 0.001 },
  'solver.divergence_tolerance': { unit: "fraction per substep", min: 1e-6, max: 0.1, exclusiveMin: false, integer: false, default: 0.001 },
  'solver.max_iterations': { unit: "", min: 1, max: 10000, exclusiveMin: false, integer: true, default: 100 },
  'solver.substeps': { unit: "per frame", min: 1, max: 20, exclusiveMin: false, integer: true, default: 2 },
  'solver.iterations': { unit: "per substep", min: 1, max: 100, exclusiveMin: false, integer: true, default: 4 },
  'solver.cfm': { unit: "fraction of bulk \\|∇C\\|²", min: 0.0, max: 100.0, exclusiveMin: false, integer: false, default: 0.1 },
  'solver.tensile_k': { unit: "", min: 0.0, max: 1.0, exclusiveMin: false, integer: false, default: 0 },
  'solver.tensile_n': { unit: "", min: 1, max: 8, exclusiveMin: false, integer: true, default: 4 },
  'solver.tensile_dq': { unit: "supports", min: 0.05, max: 0.9, exclusiveMin: false, integer: false, default: 0.2 },
  'solver.vorticity': { unit: "m/s", min: 0.0, max: 10.0, exclusiveMin: false, integer: false, default: 0 },
  'gravity': { unit: "m/s²", min: -100.0, max: 100.0, exclusiveMin: false, integer: false, default: [0, -9.81] },
  'gravity_ramp': { unit: "s", min: 0.0, max: 60.0, exclusiveMin: false, integer: false, default: 0 },
  'frame_dt': { unit: "s", min: 0.0001, max: 0.1, exclusiveMin: false, integer: false, default: 0.016666668 },
  'duration': { unit: "s", min: 1e-6, max: 3600.0, exclusiveMin: false, integer: false, default: 2 },
  'containers[].position': { unit: "m", min: -10000.0, max: 10000.0, exclusiveMin: false, integer: false, default: [0, 0] },
  'containers[].tilt_deg': { unit: "°", min: -180.0, max: 180.0, exclusiveMin: false, integer: false, default: 0 },
  'containers[].scale': { unit: "", min: 0.5, max: 2.0, exclusiveMin: false, integer: false, default: 1 },
  'containers[].tilt_rate_deg': { unit: "°/s", min: 1.0, max: 720.0, exclusiveMin: false, integer: false, default: 90 },
  'containers[].outlets[].at': { unit: "m (local)", min: -10000.0, max: 10000.0, exclusiveMin: false, integer: false },
  'containers[].probes[]': { unit: "m (local)", min: -10000.0, max: 10000.0, exclusiveMin: false, integer: false },
  'containers[].motion.oscillation.amplitude': { unit: "m", min: -10.0, max: 10.0, exclusiveMin: false, integer: false },
  'containers[].motion.oscillation.period': { unit: "s", min: 0.01, max: 3600.0, exclusiveMin: false, integer: false },
  'containers[].motion.oscillation.start': { unit: "s", min: 0.0, max: 3600.0, exclusiveMin: false, integer: false, default: 0 },
  'containers[].motion.tilt[].time': { unit: "s", min: 0.0, max: 3600.0, exclusiveMin: false, integer: false },
  'containers[].motion.tilt[].tilt_deg': { unit: "°", min: -180.0, max: 180.0, exclusiveMin: false, integer: false },
  'containers[].sliding_walls[].speed': { unit: "m/s", min: -50.0, max: 50.0, exclusiveMin: false, integer: false },
  'blocks[].min': { unit: "m", min: -10000.0, max: 10000.0, exclusiveMin: false, integer: false },
  'blocks[].max': { unit: "m", min: -10000.0, max: 10000.0, exclusiveMin: false, integer: false },
  'emitters[].position': { unit: "m", min: -10000.0, max: 10000.0, exclusiveMin: false, integer: false },
  'emitters[].direction': { unit: "", min: -10000.0, max: 10000.0, exclusiveMin: false, integer: false, default: [0, -1] },
  'emitters[].speed': { unit: "m/s", min: 0.01, max: 50.0, exclusiveMin: false, integer: false },
  'emitters[].rate': { unit: "particles/s", min: 0.0, max: 100000.0, exclusiveMin: false, integer: false },
  'max_particles': { unit: "", min: 1, max: 4000000, exclusiveMin: false, integer: true },
  'events[].time': { unit: "s", min: 0.0, max: 3600.0, exclusiveMin: false, integer: false },
  'events[].explosion.position': { unit: "m", min: -10000.0, max: 10000.0, exclusiveMin: false, integer: false },
  'events[].explosion.impulse': { unit: "N·s/m", min: 0, max: 10000.0, exclusiveMin: true, integer: false },
  'events[].explosion.radius': { unit: "m", min: 0, max: 10.0, exclusiveMin: true, integer: false },
  'wind.velocity': { unit: "m/s", min: -100.0, max: 100.0, exclusiveMin: false, integer: false },
  'wind.drag_coefficient': { unit: "", min: 0.0, max: 10.0, exclusiveMin: false, integer: false, default: 0.0013 },
  'wind.air_density': { unit: "kg/m³", min: 0.0, max: 100.0, exclusiveMin: false, integer: false, default: 1.2 },
  'periodic.x': { unit: "m (world)", min: -10000.0, max: 10000.0, exclusiveMin: false, integer: false },
  'periodic.y': { unit: "m (world)", min: -10000.0, max: 10000.0, exclusiveMin: false, integer: false },
  'gauges[]': { unit: "m (world x)", min: -10000.0, max: 10000.0, exclusiveMin: false, integer: false },
  'bodies[].density': { unit: "kg/m³", min: 1.0, max: 20000.0, exclusiveMin: false, integer: false },
  'bodies[].position': { unit: "m", min: -10000.0, max: 10000.0, exclusiveMin: false, integer: false },
  'bodies[].angle_deg': { unit: "°", min: -180.0, max: 180.0, exclusiveMin: false, integer: false, default: 0 },
  'bodies[].velocity': { unit: "m/s", min: -100.0, max: 100.0, exclusiveMin: false, integer: false, default: [0, 0] },
  'bodies[].angular_velocity_deg': { unit: "°/s", min: -3600.0, max: 3600.0, exclusiveMin: false, integer: false, default: 0 },
  'bodies[].friction': { unit: "", min: 0.0, max: 10.0, exclusiveMin: false, integer: false, default: 0.5 },
  'bodies[].restitution': { unit: "", min: 0.0, max: 1.0, exclusiveMin: false, integer: false, default: 0 },
} as const satisfies Record<string, SceneField>;

/** The path of a numeric scene field. */
export type SceneFieldPath = keyof typeof SCENE_FIELDS;
