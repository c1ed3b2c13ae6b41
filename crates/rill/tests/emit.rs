//! Pouring and bursts: the rate is kept, particles never overlap, walls
//! and capacity are respected, bad values are refused and change nothing.

use rill::{measure, ContainerDef, EmitterDef, SceneDef, Vec2, World};

fn pour_scene(rate: f32, max: u32) -> SceneDef {
    SceneDef {
        fluid: rill::FluidDef {
            spacing: 0.01,
            ..Default::default()
        },
        containers: vec![ContainerDef::rect([0.0, 0.0], [0.3, 0.4])],
        emitters: vec![EmitterDef {
            position: [0.15, 0.35],
            direction: [0.0, -1.0],
            width: 0.03,
            speed: 1.0,
            rate,
            total: None,
        }],
        max_particles: Some(max),
        duration: 1.0,
        ..Default::default()
    }
}

/// Closest distance from a particle with id ≥ `first_new` to any other.
fn closest_to_new(w: &World, first_new: u32) -> f32 {
    let f = w.fluid();
    let mut m = f32::MAX;
    for i in 0..f.len() {
        if f.id[i] >= first_new {
            for j in 0..f.len() {
                if j != i {
                    m = m.min((f.x[i] - f.x[j]).length());
                }
            }
        }
    }
    m
}

#[test]
fn pour_keeps_its_rate() {
    let rate = 150.0;
    let mut w = World::new(&pour_scene(rate, 25_000)).unwrap();
    for _ in 0..60 {
        w.step_frame();
    }
    // One second at 150/s; a row holds at most 3 particles.
    let n = w.particle_count() as f32;
    assert!(
        (n - rate).abs() <= 3.0,
        "{n} particles after 1 s at {rate}/s"
    );
    assert_eq!(measure::particles_outside(&w), 0);
}

#[test]
fn pour_stops_at_capacity_and_never_overlaps() {
    let mut w = World::new(&pour_scene(300.0, 200)).unwrap();
    let mut closest = f32::MAX;
    for _ in 0..90 {
        let before = w.particle_count() as u32;
        w.step_frame();
        // Particles emitted during this frame, checked before they splash.
        if w.particle_count() as u32 > before {
            closest = closest.min(closest_to_new(&w, before));
        }
    }
    assert_eq!(w.particle_count(), 200);
    // Placed ≥ 0.75 dx from everything; within one frame of the nozzle the
    // stream keeps its spacing.
    assert!(
        closest > 0.7 * 0.01,
        "a new particle {closest} m from another"
    );
}

#[test]
fn burst_fills_a_disc_inside_the_walls() {
    let mut def = pour_scene(0.0, 10_000);
    def.emitters.clear();
    let mut w = World::new(&def).unwrap();
    let added = w.burst(Vec2::new(0.15, 0.2), 0.03).unwrap();
    // π r²/dx² ≈ 28 lattice points in the disc.
    assert!((25..=32).contains(&added), "{added}");
    // A second burst at the same place finds it full.
    assert_eq!(w.burst(Vec2::new(0.15, 0.2), 0.03).unwrap(), 0);
    // A burst over the wall only places particles inside the container.
    let n0 = w.particle_count();
    w.burst(Vec2::new(0.0, 0.2), 0.03).unwrap();
    assert!(w.particle_count() > n0);
    assert_eq!(measure::particles_outside(&w), 0);
    assert!(w.fluid().x.iter().all(|p| p.x >= 0.005 - 1e-6));
    // Measurements right after a burst (solver lists stale) still work.
    let body = measure::main_body(&w, 0.02);
    assert_eq!(body.len(), w.particle_count());
    assert!(measure::surge_front(&w, &body).is_finite());
    w.step_frame();
    assert_eq!(measure::particles_outside(&w), 0);
}

#[test]
fn bad_values_are_refused_and_change_nothing() {
    let mut w = World::new(&pour_scene(100.0, 1000)).unwrap();
    assert_eq!(
        w.set_gravity([0.0, f32::NAN]).unwrap_err().field,
        "gravity[1]"
    );
    assert_eq!(
        w.set_gravity([0.0, -200.0]).unwrap_err().field,
        "gravity[1]"
    );
    assert_eq!(w.def().gravity, [0.0, -9.81]);
    assert_eq!(w.set_viscosity(-1.0).unwrap_err().field, "fluid.viscosity");
    assert_eq!(w.def().fluid.viscosity, 0.001);
    // 3 slots × 100 rows/s = 300/s at most.
    let e = w.set_emitter_rate(0, 1000.0).unwrap_err();
    assert_eq!(e.field, "emitters[0].rate");
    assert!(e.message.contains("do not fit"), "{e}");
    assert_eq!(w.def().emitters[0].rate, 100.0);
    assert!(w.set_emitter_rate(1, 10.0).is_err());
    assert!(w.burst(Vec2::new(f32::INFINITY, 0.0), 0.1).is_err());
    assert!(w.push(Vec2::new(0.1, 0.1), -1.0, Vec2::ZERO).is_err());
    assert!(w.step(f32::NAN).is_err());
    assert!(w.step(0.0).is_err());
    // Valid changes apply.
    w.set_gravity([0.0, -15.0]).unwrap();
    w.set_emitter_rate(0, 200.0).unwrap();
    assert_eq!(w.def().emitters[0].rate, 200.0);
}

#[test]
fn emitter_outside_the_container_is_refused() {
    let mut def = pour_scene(100.0, 1000);
    def.emitters[0].position = [0.5, 0.2];
    assert_eq!(
        World::new(&def).err().unwrap().field,
        "emitters[0].position"
    );
}

#[test]
fn push_moves_the_liquid() {
    let mut def = pour_scene(0.0, 10_000);
    def.emitters.clear();
    def.blocks = vec![rill::BlockDef {
        min: [0.0, 0.0],
        max: [0.3, 0.05],
    }];
    let mut w = World::new(&def).unwrap();
    w.push(Vec2::new(0.15, 0.025), 0.05, Vec2::new(1.0, 0.0))
        .unwrap();
    let px: f32 = w.fluid().v.iter().map(|v| v.x).sum();
    assert!(px > 1.0, "momentum {px}");
}

#[test]
fn a_thin_pour_falls_as_a_straight_stream() {
    // 1 m/s through a 3 cm nozzle at dx = 1 cm: 100 rows/s, so 100/s is one
    // particle a row. It must leave from the centre every time, not wander
    // across the nozzle and draw a staircase.
    let mut w = World::new(&pour_scene(100.0, 1000)).unwrap();
    for _ in 0..15 {
        w.step_frame();
    }
    let f = w.fluid();
    assert!(f.len() >= 20);
    // The stream reaches the floor after 11 frames; the particles still
    // falling (over 5 cm up) are the stream.
    let falling: Vec<_> = f.x.iter().filter(|p| p.y > 0.05).collect();
    assert!(falling.len() >= 10);
    for p in falling {
        assert!((p.x - 0.15).abs() < 1e-3, "stream particle at x = {}", p.x);
    }
}

#[test]
fn a_measured_pour_stops_at_its_total() {
    let mut def = pour_scene(200.0, 1000);
    def.emitters[0].total = Some(123);
    let mut w = World::new(&def).unwrap();
    for _ in 0..90 {
        w.step_frame();
    }
    assert_eq!(w.particle_count(), 123);
    assert_eq!(w.flow().added, 123);
}

#[test]
fn nozzle_and_max_particles_change_while_running() {
    let mut w = World::new(&pour_scene(200.0, 50)).unwrap();
    for _ in 0..60 {
        w.step_frame();
    }
    assert_eq!(w.particle_count(), 50, "stops at max particles");
    // Raising the limit lets the pour go on; lowering it under the count is
    // refused and changes nothing.
    w.set_max_particles(120).unwrap();
    assert_eq!(w.set_max_particles(10).unwrap_err().field, "max_particles");
    assert_eq!(w.capacity(), 120);
    // Move the nozzle to the left and make it pour sideways.
    let mut e = w.def().emitters[0].clone();
    e.position = [0.05, 0.3];
    e.direction = [1.0, 0.0];
    w.set_emitter(0, e.clone()).unwrap();
    let before = w.particle_count();
    for _ in 0..30 {
        w.step_frame();
    }
    assert_eq!(w.particle_count(), 120);
    let f = w.fluid();
    let new_near_nozzle = (0..f.len())
        .filter(|&i| f.id[i] as usize >= before && f.x[i].x < 0.15)
        .count();
    assert!(
        new_near_nozzle > 0,
        "the moved nozzle pours from its new place"
    );
    // Bad nozzles are refused with the field and change nothing.
    let mut bad = e.clone();
    bad.speed = f32::NAN;
    assert_eq!(
        w.set_emitter(0, bad).unwrap_err().field,
        "emitters[0].speed"
    );
    let mut outside = e.clone();
    outside.position = [0.5, 0.3];
    assert_eq!(
        w.set_emitter(0, outside).unwrap_err().field,
        "emitters[0].position"
    );
    assert_eq!(w.def().emitters[0], e);
}
