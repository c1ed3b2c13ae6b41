//! Explosions (`World::explode`, scene `events`): a radial impulse in
//! N·s per metre of depth, shared by the particles within a radius.

use rill::{
    BlockDef, ContainerDef, EventDef, ExplosionDef, SceneDef, Vec2, World, MAX_EXPLOSION_SPEED,
};

/// 0.4 m × 0.4 m of water at rest in zero gravity, centred on the origin,
/// in a 2 m box.
fn pool() -> SceneDef {
    SceneDef {
        gravity: [0.0, 0.0],
        containers: vec![ContainerDef {
            outline: vec![[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]],
            ..ContainerDef::default()
        }],
        blocks: vec![BlockDef {
            min: [-0.2, -0.2],
            max: [0.2, 0.2],
        }],
        ..SceneDef::default()
    }
}

fn momentum(w: &World, centre: Vec2) -> (f64, [f64; 2]) {
    let f = w.fluid();
    let m = f.mass as f64;
    let mut radial = 0.0;
    let mut total = [0.0; 2];
    for (x, v) in f.x.iter().zip(&f.v) {
        let d = *x - centre;
        if d.length() > 0.0 {
            radial += m * (v.dot(d) / d.length()) as f64;
        }
        total[0] += m * v.x as f64;
        total[1] += m * v.y as f64;
    }
    (radial, total)
}

#[test]
fn the_liquid_gets_the_impulse_radially() {
    let mut w = World::new(&pool()).unwrap();
    // Off the lattice's symmetry centre, so one side gets more particles.
    let c = Vec2::new(0.013, -0.021);
    let (j, r) = (2.0, 0.15);
    let n = w.explode(c, j, r).unwrap();
    assert!(n > 100, "{n} particles pushed");
    let (radial, total) = momentum(&w, c);
    assert!(
        (radial - j as f64).abs() < 1e-4 * j as f64,
        "radial momentum {radial} N·s/m against {j}"
    );
    // Radial pushes over a region that is nearly symmetric about the
    // centre: the net momentum is a small part of the impulse.
    assert!(
        (total[0] * total[0] + total[1] * total[1]).sqrt() < 0.05 * j as f64,
        "net momentum {total:?}"
    );
    // The liquid flies apart, finite and all of it kept.
    let before = w.particle_count();
    for _ in 0..10 {
        w.step_frame();
    }
    assert_eq!(w.particle_count(), before);
    assert!(w
        .fluid()
        .x
        .iter()
        .chain(&w.fluid().v)
        .all(|p| p.is_finite()));
}

#[test]
fn too_strong_or_bad_explosions_are_refused_and_change_nothing() {
    let mut w = World::new(&pool()).unwrap();
    let h = w.state_hash();
    let e = w.explode(Vec2::new(0.0, 0.01), 1e4, 0.05).unwrap_err();
    assert_eq!(e.field, "explosion.impulse");
    assert!(
        e.message
            .contains(&format!("more than {MAX_EXPLOSION_SPEED} m/s")),
        "{e}"
    );
    for (c, j, r, field) in [
        (Vec2::new(f32::NAN, 0.0), 1.0, 0.1, "explosion.position[0]"),
        (Vec2::ZERO, -1.0, 0.1, "explosion.impulse"),
        (Vec2::ZERO, f32::INFINITY, 0.1, "explosion.impulse"),
        (Vec2::ZERO, 1.0, 0.0, "explosion.radius"),
        (Vec2::ZERO, 1.0, 11.0, "explosion.radius"),
    ] {
        assert_eq!(w.explode(c, j, r).unwrap_err().field, field);
    }
    assert_eq!(w.state_hash(), h);
    // Nothing within reach: nothing to push.
    assert_eq!(w.explode(Vec2::new(0.8, 0.8), 1.0, 0.1).unwrap(), 0);
    assert_eq!(w.state_hash(), h);
}

#[test]
fn a_scene_event_is_the_same_explosion_at_its_frame() {
    let e = ExplosionDef {
        position: [0.05, 0.0],
        impulse: 1.5,
        radius: 0.12,
    };
    let mut with = pool();
    with.events = vec![EventDef {
        time: 0.11,
        explosion: e.clone(),
    }];
    let (mut a, mut b) = (World::new(&with).unwrap(), World::new(&pool()).unwrap());
    // 0.11 s falls in the seventh frame, [6/60, 7/60) s.
    for frame in 0..12 {
        if frame == 6 {
            b.explode(Vec2::new(0.05, 0.0), 1.5, 0.12).unwrap();
        }
        a.step_frame();
        b.step_frame();
        assert_eq!(a.state_hash(), b.state_hash(), "frame {frame}");
    }
}

#[test]
fn a_refused_event_stops_the_run_with_its_name() {
    let mut d = pool();
    d.events = vec![
        EventDef {
            time: 0.0,
            explosion: ExplosionDef {
                position: [0.0, 0.0],
                impulse: 0.5,
                radius: 0.1,
            },
        },
        EventDef {
            time: 0.0,
            explosion: ExplosionDef {
                position: [0.0, 0.01],
                impulse: 1e4,
                radius: 0.05,
            },
        },
    ];
    let mut w = World::new(&d).unwrap();
    let h = w.state_hash();
    let e = w.step(1.0 / 60.0).unwrap_err();
    assert_eq!(e.field, "events[1].explosion.impulse");
    assert_eq!(w.state_hash(), h, "the first event was not applied either");
    // Bad definitions are refused when the scene is read.
    d.events[1].time = -1.0;
    assert_eq!(d.validate().unwrap_err().field, "events[1].time");
    d.events[1].time = 0.0;
    d.events[1].explosion.radius = f32::NAN;
    assert_eq!(
        d.validate().unwrap_err().field,
        "events[1].explosion.radius"
    );
}
