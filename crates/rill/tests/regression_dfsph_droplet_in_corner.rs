//! Regression: DFSPH's factor αᵢ = ρᵢ / (|Σ m∇W + Σ Ψ∇W|² + Σ |m∇W|²) grew
//! without bound for a droplet with few fluid neighbours whose wall
//! gradients nearly cancel (in a corner), and one huge pressure step blew
//! the dam break up at t ≈ 0.95 s. The denominator now has a floor.

use rill::{ContainerDef, SceneDef, SolverMethod, Vec2, World};

#[test]
fn droplets_thrown_into_corners_stay_finite_and_inside() {
    let def = SceneDef {
        fluid: rill::FluidDef {
            spacing: 0.02,
            ..Default::default()
        },
        solver: rill::SolverDef {
            method: SolverMethod::Dfsph,
            ..Default::default()
        },
        containers: vec![ContainerDef::rect([0.0, 0.0], [0.5, 0.5])],
        gravity: [0.0, 0.0],
        max_particles: Some(100),
        ..Default::default()
    };
    let mut w = World::new(&def).unwrap();
    // Small clusters flung at all four corners.
    for (c, v) in [
        (Vec2::new(0.1, 0.1), Vec2::new(-3.0, -3.0)),
        (Vec2::new(0.4, 0.1), Vec2::new(3.0, -3.0)),
        (Vec2::new(0.4, 0.4), Vec2::new(3.0, 3.0)),
        (Vec2::new(0.1, 0.4), Vec2::new(-3.0, 3.0)),
    ] {
        w.burst(c, 0.02).unwrap();
        w.push(c, 0.05, v).unwrap();
    }
    for _ in 0..120 {
        w.step_frame();
        let f = w.fluid();
        assert!(
            f.x.iter().all(|p| p.is_finite()),
            "non-finite at t = {}",
            w.time()
        );
        assert!(
            rill::measure::max_speed(&w) < 10.0,
            "speed {} at t = {}",
            rill::measure::max_speed(&w),
            w.time()
        );
        assert_eq!(rill::measure::particles_outside(&w), 0);
    }
}
