//! Bodies with a prescribed motion (`BodyDef::motion`, issue 14 item 4):
//! kinematic bodies that push the liquid and are not pushed by it.
//!
//! - A box held still at mid-depth carries Archimedes' force ρ₀ g A from
//!   the liquid's pressure alone (nothing imposes it), and stays put.
//! - A piston paddle (`scenes/wave-maker.json`) follows its schedule
//!   exactly, lets no liquid through, and makes waves of the height that
//!   linear wavemaker theory gives (Biesel 1951; Dean & Dalrymple, "Water
//!   Wave Mechanics for Engineers and Scientists", 1991, §6.2):
//!   H/S = 2(cosh 2kh − 1)/(sinh 2kh + 2kh), S the stroke, k from
//!   ω² = g k tanh(kh).
//! - What cannot be prescribed safely is refused, with the field named.

mod common;

use rill::math::Portable;
use rill::{BlockDef, BodyDef, ContainerDef, MotionDef, SceneDef, SolverMethod, World};

/// Water 0.5 m deep in a 0.5 m × 0.8 m tank (`hydrostatic.json`'s, at half
/// its spacing), DFSPH, gravity ramped over 2 s, and a 0.15 m × 0.1 m box
/// held still with its centre at mid-depth.
fn held_box() -> SceneDef {
    let mut def = SceneDef::default();
    def.fluid.spacing = 0.0125;
    def.solver.method = SolverMethod::Dfsph;
    def.gravity_ramp = 2.0;
    def.containers
        .push(ContainerDef::rect([0.0, 0.0], [0.5, 0.8]));
    def.blocks.push(BlockDef {
        min: [0.0, 0.0],
        max: [0.5, 0.5],
    });
    let mut b = BodyDef::boxed(0.15, 0.1, 500.0, [0.25, 0.25]);
    b.motion = Some(MotionDef::default());
    def.bodies.push(b);
    def
}

#[test]
fn a_box_held_under_water_carries_archimedes_force() {
    let mut w = World::new(&held_box()).unwrap();
    let (mut up, mut side, mut n) = (0.0f64, 0.0f64, 0);
    common::run_until(&mut w, 5.0, |w| {
        let b = &w.bodies()[0];
        // Held still, whatever the liquid does: exactly.
        assert_eq!(b.state.position.x, 0.25);
        assert_eq!(b.state.position.y, 0.25);
        assert_eq!(b.state.angle, 0.0);
        if w.time() > 4.0 {
            let f = b.fluid_force.total();
            up += f.y as f64;
            side += f.x as f64;
            n += 1;
        }
    });
    let (up, side) = (up / n as f64, side / n as f64);
    let archimedes = 1000.0 * 9.81 * 0.15 * 0.1;
    // Measured: 148.35 N/m, +0.8 %; sideways 0.69 N/m (0.5 %), from the
    // liquid's settling motion (5e-3 m/s at 5 s).
    assert!(
        (up / archimedes - 1.0).abs() < 0.02,
        "upward force {up:.2} N/m against ρ₀gA = {archimedes:.2} N/m"
    );
    assert!(
        side.abs() < 0.02 * archimedes,
        "sideways force {side:.3} N/m"
    );
}

/// Biesel's wave height for a piston of stroke `stroke` (m) at period `t`
/// (s) in water `h` deep (m).
fn biesel_height(stroke: f64, t: f64, h: f64) -> f64 {
    // The hyperbolic functions from `exp` (the portable one: clippy refuses
    // the platform's).
    let cosh = |x: f64| 0.5 * (x.exp_p() + (-x).exp_p());
    let sinh = |x: f64| 0.5 * (x.exp_p() - (-x).exp_p());
    let (g, w) = (9.81, core::f64::consts::TAU / t);
    let mut k = w * w / g;
    for _ in 0..200 {
        k = w * w / (g * sinh(k * h) / cosh(k * h));
    }
    let kh2 = 2.0 * k * h;
    stroke * 2.0 * (cosh(kh2) - 1.0) / (sinh(kh2) + kh2)
}

#[test]
fn a_piston_paddle_makes_biesels_waves_and_keeps_to_its_schedule() {
    let mut def = common::scene("wave-maker.json");
    def.duration = 3.5;
    let body = def.bodies[0].clone();
    let osc = body.motion.as_ref().unwrap().oscillation.clone().unwrap();
    let (a, period, start) = (osc.amplitude[0] as f64, osc.period as f64, osc.start as f64);
    let x0 = body.position[0] as f64;
    let back = x0 - 0.5 * 0.05 - a;
    let mut w = World::new(&def).unwrap();
    let gauge = def.gauges[0];
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    common::run_until(&mut w, 3.5, |w| {
        let t = w.time();
        let b = &w.bodies()[0];
        let scheduled = if t > start {
            x0 + a * (core::f64::consts::TAU * (t - start) / period).sin_p()
        } else {
            x0
        };
        assert!(
            (b.state.position.x as f64 - scheduled).abs() < 1e-5,
            "t = {t:.3} s: paddle at {} m, scheduled {scheduled:.6} m",
            b.state.position.x
        );
        let leaked = w.fluid().x.iter().filter(|p| (p.x as f64) < back).count();
        assert_eq!(leaked, 0, "t = {t:.3} s: liquid behind the paddle");
        // One period, once the front has passed the gauge.
        if t >= 2.3 {
            let body = rill::measure::main_body(w, 2.0 * w.params().spacing);
            let y = rill::measure::surface_height(w, &body, gauge).unwrap() as f64;
            lo = lo.min(y);
            hi = hi.max(y);
        }
    });
    let h = biesel_height(2.0 * a, period, 0.3);
    let measured = hi - lo;
    // Bound 15 %. Measured over t = 2.3–3.5 s at x = 0.8 m (0.5 m from the
    // paddle, 0.28 wavelengths), dx = 1.25 cm (24 spacings deep): 0.0385 m
    // against Biesel's 0.0416 m (−7.5 %). Over the same period the height
    // is 0.0346 m at 1.2 m (−17 %) and 0.0315 m at 1.6 m (−24 %): the
    // liquid's numerical damping (artificial viscosity α = 0.1, issue 14
    // item 2) takes height off as the wave travels, so the gauge nearest
    // the paddle is the one compared.
    assert!(
        (measured / h - 1.0).abs() < 0.15,
        "wave height {measured:.4} m at x = {gauge} m against Biesel's {h:.4} m"
    );
}

/// A sideways oscillation of `amplitude` m and `period` s from t = 0.
fn shaking(amplitude: f32, period: f32) -> MotionDef {
    MotionDef {
        oscillation: Some(rill::OscillationDef {
            amplitude: [amplitude, 0.0],
            period,
            start: 0.0,
        }),
        tilt: Vec::new(),
    }
}

/// The error of building a world of `def`, which must be refused.
fn refused(def: &SceneDef) -> (String, String) {
    match World::new(def) {
        Ok(_) => panic!("the scene was accepted"),
        Err(e) => (e.field, e.message),
    }
}

#[test]
fn what_a_prescribed_motion_cannot_do_is_refused() {
    // A speed of its own besides the motion.
    let mut def = held_box();
    def.bodies[0].velocity = [0.1, 0.0];
    assert_eq!(refused(&def).0, "bodies[0].velocity[0]");
    // An oscillation that would run it into the tank's wall.
    let mut def = held_box();
    def.bodies[0].motion = Some(shaking(0.2, 2.0));
    let (field, message) = refused(&def);
    assert_eq!(field, "bodies[0].motion");
    assert!(message.contains("path"), "{message}");
    // A turn whose disc reaches the floor: the box's half-diagonal is
    // 0.09 m, its centre 0.08 m above the floor.
    let mut def = held_box();
    def.bodies[0].position = [0.25, 0.08];
    def.bodies[0].motion = Some(MotionDef {
        oscillation: None,
        tilt: vec![rill::TiltKeyDef {
            time: 1.0,
            tilt_deg: 30.0,
        }],
    });
    let (field, message) = refused(&def);
    assert_eq!(field, "bodies[0].motion");
    assert!(message.contains("disc"), "{message}");
    // In a container that moves.
    let mut def = held_box();
    def.containers[0].motion = Some(shaking(0.01, 1.0));
    let (field, message) = refused(&def);
    assert_eq!(field, "bodies[0].motion");
    assert!(message.contains("containers[0]"), "{message}");
}

#[test]
fn a_running_world_neither_adds_nor_drags_nor_tilts_around_a_kinematic_body() {
    let mut w = World::new(&held_box()).unwrap();
    let mut extra = BodyDef::boxed(0.06, 0.06, 500.0, [0.25, 0.65]);
    extra.motion = Some(MotionDef::default());
    assert_eq!(w.add_body(extra).unwrap_err().field, "bodies[1].motion");
    let e = w
        .drag_body(0, rill::Vec2::ZERO, rill::Vec2::new(0.25, 0.3))
        .unwrap_err();
    assert_eq!(e.field, "bodies[0].motion");
    let e = w.set_container_pose(0, 10.0, 1.0).unwrap_err();
    assert!(e.message.contains("bodies[0]"), "{}", e.message);
    // A free body is still added as before.
    w.add_body(BodyDef::boxed(0.06, 0.06, 500.0, [0.25, 0.65]))
        .unwrap();
}
