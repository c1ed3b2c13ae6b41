//! Rigid bodies: small ones still float or sink, a heavy body dropped fast
//! lets no liquid into it, the liquid's momentum change balances the
//! body's, bad definitions are refused with the field named.

use rill::math::Portable;
use rill::measure::bodies as measure;
use rill::{BlockDef, BodyDef, BodyShapeDef, ContainerDef, SceneDef, SolverMethod, World};

fn tank(dx: f32, width: f32, height: f32, depth: f32) -> SceneDef {
    let mut def = SceneDef::default();
    def.fluid.spacing = dx;
    def.solver.method = SolverMethod::Dfsph;
    def.gravity_ramp = 0.5;
    def.containers
        .push(ContainerDef::rect([0.0, 0.0], [width, height]));
    def.blocks.push(BlockDef {
        min: [0.0, 0.0],
        max: [width, depth],
    });
    def
}

fn inside_bodies(w: &World) -> usize {
    w.fluid()
        .x
        .iter()
        .filter(|&&p| w.bodies().iter().any(|b| b.contains(p)))
        .count()
}

#[test]
fn bodies_four_spacings_wide_float_or_sink() {
    // dx = 1 cm, boxes 4 cm (4 spacings): a light one (500) and a heavy one
    // (1500) side by side, both started half submerged.
    let dx = 0.01;
    let mut def = tank(dx, 0.6, 0.4, 0.2);
    let s = 4.0 * dx;
    def.bodies.push(BodyDef::boxed(s, s, 500.0, [0.2, 0.2]));
    def.bodies.push(BodyDef::boxed(s, s, 1500.0, [0.4, 0.2]));
    let mut w = World::new(&def).unwrap();
    let mut inside = 0;
    let mut fraction = 0.0;
    let mut frames = 0;
    while w.time() < 3.0 {
        w.step_frame();
        inside = inside.max(inside_bodies(&w));
        if w.time() > 2.0 {
            fraction += measure::submerged_fraction(&w, 0) as f64;
            frames += 1;
        }
    }
    let fraction = fraction / frames as f64;
    let light = &w.bodies()[0];
    let heavy = &w.bodies()[1];
    let heavy_bottom = heavy
        .world_outline()
        .iter()
        .map(|p| p.y)
        .fold(f32::MAX, f32::min);
    eprintln!(
        "4-spacing boxes: light at y = {:.4} m, submerged fraction {fraction:.3} (0.5 expected); heavy bottom at {:.4} m",
        light.state.position.y, heavy_bottom
    );
    assert_eq!(inside, 0);
    // The light one floats: partly submerged, well above the floor.
    assert!(fraction > 0.25 && fraction < 0.75, "fraction {fraction}");
    assert!(light.state.position.y > 0.15);
    // The heavy one lies on the floor.
    assert!(heavy_bottom.abs() < 0.2 * dx, "bottom at {heavy_bottom}");
}

#[test]
fn heavy_body_dropped_fast_lets_no_liquid_in() {
    // A 10 cm steel-like box (5000 kg/m³) thrown down at 4 m/s from above
    // the surface of 20 cm of water, and a ball of 3000 spinning at
    // 2 turns/s: not one particle may enter either body, in any frame.
    let dx = 0.01;
    let mut def = tank(dx, 0.8, 0.6, 0.2);
    def.gravity_ramp = 0.0;
    let mut b = BodyDef::boxed(0.1, 0.1, 5000.0, [0.3, 0.35]);
    b.velocity = [0.0, -4.0];
    b.angle_deg = 20.0;
    def.bodies.push(b);
    let mut ball = BodyDef::ball(0.05, 3000.0, [0.6, 0.35]);
    ball.velocity = [-0.5, -3.0];
    ball.angular_velocity_deg = 720.0;
    def.bodies.push(ball);
    let mut w = World::new(&def).unwrap();
    let n = w.particle_count();
    let mut worst = 0;
    let mut guard = 0;
    while w.time() < 1.0 {
        guard += w.step_frame().guard_corrections;
        worst = worst.max(inside_bodies(&w));
        assert!(w.fluid().x.iter().all(|p| p.is_finite()));
    }
    let bottom = w.bodies()[0]
        .world_outline()
        .iter()
        .map(|p| p.y)
        .fold(f32::MAX, f32::min);
    eprintln!(
        "drop: worst frame had {worst} particles inside a body; {guard} guard corrections; box bottom at {bottom:.4} m after 1 s"
    );
    assert_eq!(worst, 0, "particles entered a body");
    assert_eq!(w.particle_count(), n, "particles lost");
    assert_eq!(
        rill::measure::particles_outside(&w),
        0,
        "particles left the tank"
    );
    assert!(
        bottom < 0.01,
        "the box did not sink to the floor: bottom at {bottom}"
    );
}

#[test]
fn the_liquids_momentum_change_balances_the_bodys() {
    // Zero gravity: a free blob of still water (1 m × 0.6 m, far from the
    // walls of a 2 m × 2 m tank) and a box of 1500 kg/m³ thrown through it
    // at 1 m/s. No wall touches the liquid, so the liquid and the body
    // form a closed system: the momentum the liquid gains is the momentum
    // the body loses. Compared over 0.3 s, while the box is slowed by the
    // liquid's pressure and viscosity.
    let dx = 0.02;
    let mut def = SceneDef::default();
    def.fluid.spacing = dx;
    def.solver.method = SolverMethod::Dfsph;
    def.gravity = [0.0, 0.0];
    def.containers
        .push(ContainerDef::rect([-1.0, -1.0], [1.0, 1.0]));
    def.blocks.push(BlockDef {
        min: [-0.5, -0.3],
        max: [0.5, 0.3],
    });
    let mut b = BodyDef::boxed(0.16, 0.16, 1500.0, [-0.2, 0.0]);
    b.velocity = [1.0, 0.2];
    def.bodies.push(b);
    let mut w = World::new(&def).unwrap();
    let fluid_momentum = |w: &World| {
        let f = w.fluid();
        let (mut x, mut y) = (0.0f64, 0.0f64);
        for v in &f.v {
            x += v.x as f64;
            y += v.y as f64;
        }
        [x * f.mass as f64, y * f.mass as f64]
    };
    let body_momentum = |w: &World| {
        let p = w.bodies()[0].momentum();
        [p.x as f64, p.y as f64]
    };
    let (f0, b0) = (fluid_momentum(&w), body_momentum(&w));
    let mut touched_walls = false;
    while w.time() < 0.3 {
        w.step_frame();
        touched_walls |= w
            .fluid()
            .x
            .iter()
            .any(|p| p.x.abs() > 1.0 - 3.0 * dx || p.y.abs() > 1.0 - 3.0 * dx);
    }
    let (f1, b1) = (fluid_momentum(&w), body_momentum(&w));
    let df = [f1[0] - f0[0], f1[1] - f0[1]];
    let db = [b1[0] - b0[0], b1[1] - b0[1]];
    let lost = (db[0] * db[0] + db[1] * db[1]).sqrt();
    let imbalance = (df[0] + db[0]).hypot_p(df[1] + db[1]);
    eprintln!(
        "momentum over 0.3 s: body {:?} → {:?} (Δ = ({:.4}, {:.4})), liquid Δ = ({:.4}, {:.4}) N·s/m; imbalance {:.2} % of the body's change",
        b0,
        b1,
        db[0],
        db[1],
        df[0],
        df[1],
        100.0 * imbalance / lost
    );
    assert!(!touched_walls, "the liquid reached the walls");
    assert!(
        lost > 0.1 * (b0[0] * b0[0] + b0[1] * b0[1]).sqrt(),
        "the body was hardly slowed: Δp = {lost}"
    );
    assert!(imbalance <= 0.05 * lost, "imbalance {imbalance} of {lost}");
}

fn refused(def: &SceneDef) -> String {
    match World::new(def) {
        Ok(_) => panic!("accepted"),
        Err(e) => e.field,
    }
}

#[test]
fn bad_bodies_are_refused_with_the_field_named() {
    let base = || {
        let mut d = tank(0.01, 0.6, 0.4, 0.2);
        d.bodies.push(BodyDef::boxed(0.1, 0.1, 700.0, [0.3, 0.2]));
        d
    };
    let mut d = base();
    d.bodies[0].density = 0.0;
    assert_eq!(refused(&d), "bodies[0].density");
    let mut d = base();
    d.bodies[0].density = f32::NAN;
    assert_eq!(refused(&d), "bodies[0].density");
    let mut d = base();
    d.bodies[0].shape = BodyShapeDef::Box {
        width: 0.03,
        height: 0.1,
    };
    assert_eq!(refused(&d), "bodies[0].shape.box.width");
    let mut d = base();
    d.bodies[0].shape = BodyShapeDef::Ball { radius: 0.015 };
    assert_eq!(refused(&d), "bodies[0].shape.ball.radius");
    // A concave polygon whose notch leaves it 0.02 m thick (under 4
    // spacings, 0.04 m).
    let mut d = base();
    d.bodies[0].shape = BodyShapeDef::Polygon {
        vertices: vec![[0.0, 0.0], [0.1, 0.0], [0.05, 0.02], [0.1, 0.1], [0.0, 0.1]],
    };
    assert_eq!(refused(&d), "bodies[0].shape.polygon.vertices");
    let mut d = base();
    d.bodies[0].position = [0.58, 0.2];
    assert_eq!(refused(&d), "bodies[0].position");
    let mut d = base();
    d.bodies.push(BodyDef::boxed(0.1, 0.1, 700.0, [0.35, 0.25]));
    assert_eq!(refused(&d), "bodies[1].position");
    let mut d = base();
    d.bodies[0].velocity = [0.0, 1000.0];
    assert_eq!(refused(&d), "bodies[0].velocity[1]");
    let mut d = base();
    d.bodies[0].restitution = 2.0;
    assert_eq!(refused(&d), "bodies[0].restitution");
    // A convex polygon is accepted, and its position is its centroid's.
    let mut d = base();
    d.bodies[0].shape = BodyShapeDef::Polygon {
        vertices: vec![[-0.05, -0.05], [0.05, -0.05], [0.0, 0.05]],
    };
    let w = World::new(&d).unwrap();
    let c = w.bodies()[0].state.position;
    assert!(
        (c.x - 0.3).abs() < 1e-6 && (c.y - (0.2 - 0.05 / 3.0)).abs() < 1e-6,
        "{c:?}"
    );
}

#[test]
fn a_tilting_tank_carries_its_floating_box() {
    // The tank's walls are kinematic for the rigid-body engine too: tilted
    // 30° each way at 90°/s, it pushes the box about, and neither the box
    // nor the liquid leaves it; no liquid enters the box.
    let dx = 0.01;
    let mut def = SceneDef::default();
    def.fluid.spacing = dx;
    def.solver.method = SolverMethod::Dfsph;
    def.gravity_ramp = 0.3;
    def.containers.push(ContainerDef::preset(
        rill::ShapeDef::Rect {
            width: 0.5,
            height: 0.4,
        },
        [0.0, 0.0],
    ));
    def.blocks.push(BlockDef {
        min: [-0.25, -0.2],
        max: [0.25, -0.05],
    });
    def.bodies
        .push(BodyDef::boxed(0.12, 0.06, 600.0, [0.0, -0.05]));
    let mut w = World::new(&def).unwrap();
    let n = w.particle_count();
    let mut worst_inside = 0;
    let mut box_out = false;
    for (target, frames) in [(30.0, 40), (-30.0, 60), (0.0, 40)] {
        w.set_container_pose(0, target, 1.0).unwrap();
        for _ in 0..frames {
            w.step_frame();
            worst_inside = worst_inside.max(inside_bodies(&w));
            let c = &w.containers()[0];
            box_out |= !w.bodies()[0].world_outline().iter().all(|&p| c.contains(p));
            assert_eq!(
                rill::measure::particles_outside(&w),
                0,
                "liquid left the tank"
            );
        }
    }
    eprintln!(
        "tilt: box at {:?}, {worst_inside} particles inside it at worst",
        w.bodies()[0].state.position
    );
    assert!(!box_out, "the box left the tank");
    assert_eq!(worst_inside, 0);
    assert_eq!(w.particle_count(), n);
}

#[test]
fn a_burst_over_a_body_fills_around_it() {
    let dx = 0.01;
    let mut def = tank(dx, 0.6, 0.4, 0.1);
    def.max_particles = Some(10_000);
    def.bodies.push(BodyDef::ball(0.05, 500.0, [0.3, 0.25]));
    let mut w = World::new(&def).unwrap();
    let added = w.burst(rill::Vec2::new(0.3, 0.25), 0.1).unwrap();
    assert!(added > 100, "added {added}");
    assert_eq!(inside_bodies(&w), 0, "a burst put liquid inside the ball");
}

/// Regression: the fill level under a wide floating body read the body's
/// bottom, not the free surface beside it (the app's boat, covering most of
/// the tank, put the level 0.03 m low). With the liquid at rest, the level
/// is the liquid's area plus the body's submerged area (its mass over ρ,
/// by Archimedes) over the tank's width.
#[test]
fn the_fill_level_beside_a_wide_floating_box_is_the_free_surface() {
    let dx = 0.01;
    let mut def = tank(dx, 0.6, 0.5, 0.2);
    // 0.4 m × 0.1 m at 500 kg/m³, started half under: a 0.05 m draft.
    def.bodies.push(BodyDef::boxed(0.4, 0.1, 500.0, [0.3, 0.2]));
    let mut w = World::new(&def).unwrap();
    let mut levels = Vec::new();
    while w.time() < 4.0 - 1e-9 {
        w.step_frame();
        if w.time() > 3.0 {
            let body = rill::measure::main_body(&w, 2.0 * dx);
            levels.push(rill::measure::fill_level(&w, 0, &body).unwrap() as f64);
        }
    }
    let level = levels.iter().sum::<f64>() / levels.len() as f64;
    let n = w.particle_count() as f64;
    let expected = (n * (dx * dx) as f64 + 0.5 * 0.4 * 0.1) / 0.6;
    eprintln!("fill level {level:.4} m, expected {expected:.4} m");
    // Within 1.5 spacings, as for the containers' levels (containers.rs).
    assert!(
        (level - expected).abs() <= 1.5 * dx as f64,
        "fill level {level:.4} m vs {expected:.4} m"
    );
}
