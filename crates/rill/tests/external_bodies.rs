//! Bodies moved by another rigid-body engine (`BodyDef::external`), the
//! way a game couples rill to its own physics (Box2D, planck.js, rapier):
//! each frame the other engine steps with the liquid's force of the last
//! frame, rill gets the poses and velocities it reached
//! (`World::set_body_state`), moves the bodies there over its own step and
//! returns the liquid's mean force and torque over that step.
//!
//! The other engine here is the integrator such engines use (semi-implicit
//! Euler: v += dt·F/m, then x += dt·v) with a floor contact. Checked
//! against Archimedes, as `validation_floating.rs` checks rill's own
//! coupling: a box of relative density s floats upright with draft s·H; a
//! box denser than the liquid sinks to the floor.

use rill::{BlockDef, BodyDef, BodyState, ContainerDef, SceneDef, SolverMethod, Vec2, World};

const DX: f32 = 0.01;
const TANK_W: f32 = 1.2;
const DEPTH: f32 = 0.3;
const DT: f32 = 1.0 / 60.0;

fn scene(method: SolverMethod, w: f32, h: f32, density: f32, y: f32) -> SceneDef {
    let mut def = SceneDef::default();
    def.fluid.spacing = DX;
    def.gravity_ramp = 1.0;
    def.solver.method = method;
    def.containers
        .push(ContainerDef::rect([0.0, 0.0], [TANK_W, DEPTH + 3.0 * h]));
    def.blocks.push(BlockDef {
        min: [0.0, 0.0],
        max: [TANK_W, DEPTH],
    });
    let mut b = BodyDef::boxed(w, h, density, [0.5 * TANK_W, y]);
    b.external = true;
    def.bodies.push(b);
    def
}

/// The other engine's box: mass and inertia per metre of depth, its state,
/// and the liquid's force it applies .
struct Other {
    m: f32,
    i: f32,
    half_h: f32,
    s: BodyState,
    force: Vec2,
    torque: f32,
}

impl Other {
    fn step(&mut self, g: Vec2) {
        let s = &mut self.s;
        s.velocity += (g + self.force * (1.0 / self.m)) * DT;
        s.omega += self.torque / self.i * DT;
        s.position += s.velocity * DT;
        s.angle += s.omega * DT;
        // The floor (y = 0), for an upright box.
        if s.position.y < self.half_h {
            s.position.y = self.half_h;
            s.velocity.y = s.velocity.y.max(0.0);
        }
    }
}

/// Runs the coupled loop for `seconds`. Returns the box's states and
/// submerged fractions over the last second.
fn couple(def: &SceneDef, seconds: f32) -> Vec<(BodyState, f32)> {
    let mut world = World::new(def).unwrap();
    let b = &def.bodies[0];
    let rill::BodyShapeDef::Box { width, height } = b.shape else {
        unreachable!()
    };
    let m = b.density * width * height;
    let mut other = Other {
        m,
        i: m * (width * width + height * height) / 12.0,
        half_h: 0.5 * height,
        s: world.bodies()[0].state,
        force: Vec2::ZERO,
        torque: 0.0,
    };
    let frames = (seconds / DT).round() as usize;
    let mut last = Vec::new();
    for f in 0..frames {
        let g = world.gravity_now();
        world.set_body_state(0, other.s).unwrap();
        world.step(DT).unwrap();
        let ff = world.bodies()[0].fluid_force;
        (other.force, other.torque) = (ff.total(), ff.torque);
        other.step(g);
        if f + 60 >= frames {
            last.push((
                other.s,
                rill::measure::bodies::submerged_fraction(&world, 0),
            ));
        }
    }
    last
}

fn mean(v: impl Iterator<Item = f32>) -> f32 {
    let v: Vec<f32> = v.collect();
    v.iter().sum::<f32>() / v.len() as f32
}

/// Measured: submerged fraction 0.7066 (PBF) and 0.6989 (DFSPH) over the
/// last second, mean |v_y| 2.6e-3 and 3.4e-3 m/s, upright within 0.28° and
/// 0.75°. (With the order turned round, the other engine stepping first
/// with the force of rill's previous step, the same box never settled: it
/// shook at 7 Hz with ±0.25 m/s, and relaxing the force only slowed the
/// shaking into a growing bob. The force of a step belongs to the interval
/// it was measured over.)
#[test]
fn a_box_of_density_700_floats_at_archimedes_draft_for_every_solver() {
    let (w, h) = (0.4, 0.2);
    for method in [SolverMethod::Pbf, SolverMethod::Dfsph] {
        let last = couple(&scene(method, w, h, 700.0, DEPTH), 5.0);
        let fraction = mean(last.iter().map(|s| s.1));
        let speed = mean(last.iter().map(|s| s.0.velocity.y.abs()));
        let tilt = last.iter().map(|s| s.0.angle.abs()).fold(0.0, f32::max);
        eprintln!(
            "{method:?}: fraction {fraction:.4} (Archimedes 0.70), mean |v_y| {speed:.2e} m/s, tilt {:.2}°",
            tilt.to_degrees()
        );
        assert!(
            (fraction / 0.70 - 1.0).abs() <= 0.02,
            "{method:?}: fraction {fraction}"
        );
        assert!(speed < 0.01, "{method:?}: still bobbing at {speed} m/s");
        assert!(tilt < 2f32.to_radians(), "{method:?}: tilted {tilt} rad");
    }
}

/// A steel-like box (2000 kg/m³) dropped from above the water goes down
/// and rests on the floor, where the other engine's contact holds it.
#[test]
fn a_box_denser_than_water_sinks_to_the_floor() {
    let (w, h) = (0.2, 0.1);
    for method in [SolverMethod::Pbf, SolverMethod::Dfsph] {
        let last = couple(&scene(method, w, h, 2000.0, DEPTH + h), 4.0);
        let (s, fraction) = last[last.len() - 1];
        eprintln!(
            "{method:?}: y {:.4} m, fraction {fraction:.3}",
            s.position.y
        );
        assert_eq!(s.position.y, 0.5 * h, "{method:?}: not on the floor");
        assert!(fraction > 0.99, "{method:?}: fraction {fraction}");
    }
}

#[test]
fn bad_states_are_refused_and_change_nothing() {
    let mut def = scene(SolverMethod::Pbf, 0.2, 0.1, 500.0, DEPTH + 0.2);
    def.bodies
        .push(BodyDef::boxed(0.1, 0.1, 500.0, [0.2, DEPTH + 0.2]));
    let mut world = World::new(&def).unwrap();
    let s = world.bodies()[0].state;
    let hash = world.state_hash();
    let refused = |world: &mut World, k: usize, s: BodyState, field: &str| {
        let e = world.set_body_state(k, s).unwrap_err();
        assert_eq!(e.field, field, "{e}");
        e.message
    };
    refused(&mut world, 1, s, "bodies[1].external");
    refused(&mut world, 2, s, "bodies[2]");
    let nan = BodyState {
        angle: f32::NAN,
        ..s
    };
    refused(&mut world, 0, nan, "bodies[0].state.angle");
    let fast = BodyState {
        velocity: Vec2::new(0.0, -150.0),
        ..s
    };
    refused(&mut world, 0, fast, "bodies[0].state.velocity[1]");
    // A teleport into the water would trap liquid inside the body.
    let under = BodyState {
        position: Vec2::new(0.5 * TANK_W, 0.5 * DEPTH),
        ..s
    };
    let m = refused(&mut world, 0, under, "bodies[0].state.position");
    assert!(m.contains("particles of liquid"), "{m}");
    assert_eq!(
        world.state_hash(),
        hash,
        "a refused state changed the world"
    );
    // A move above the surface is taken, however long.
    let over = BodyState {
        position: Vec2::new(0.3, DEPTH + 0.25),
        ..s
    };
    world.set_body_state(0, over).unwrap();
    assert_eq!(world.bodies()[0].state, over);
}
