//! Regression: a nozzle wider than its container was accepted, since only
//! its centre was checked, and poured nothing (every row reached the
//! walls). The whole exit must now be inside a closed container.

use rill::{ContainerDef, EmitterDef, SceneDef, World};

fn scene(width: f32, direction: [f32; 2], y: f32) -> SceneDef {
    SceneDef {
        containers: vec![ContainerDef::rect([0.0, 0.0], [0.3, 1.0])],
        emitters: vec![EmitterDef {
            position: [0.15, y],
            direction,
            width,
            speed: 1.0,
            rate: 100.0,
            total: None,
        }],
        max_particles: Some(1000),
        ..Default::default()
    }
}

#[test]
fn a_nozzle_wider_than_its_container_is_refused() {
    let e = World::new(&scene(0.5, [0.0, -1.0], 0.8))
        .err()
        .expect("accepted");
    assert_eq!(e.field, "emitters[0].width");
    assert!(
        e.message.contains("0.5 m nozzle") && e.message.contains("outside every closed container"),
        "{}",
        e.message
    );
    // Turned sideways, halfway up, the same nozzle spans 0.25–0.75 m of
    // the container's height: inside.
    assert!(World::new(&scene(0.5, [1.0, 0.0], 0.5)).is_ok());
    // A nozzle that fits pours.
    let mut w = World::new(&scene(0.1, [0.0, -1.0], 0.8)).unwrap();
    for _ in 0..30 {
        w.step_frame();
    }
    assert!(w.particle_count() > 20, "{} particles", w.particle_count());
}
