//! Walls never leak: no particle ends up outside its container, at any
//! gravity from 0 to 15 m/s², in any direction.

mod common;
use rill::{measure, SolverMethod, World};

fn run_with_gravity(g: [f32; 2], seconds: f64) -> (usize, u64) {
    let wcsph = run_with(SolverMethod::Wcsph, g, seconds);
    let dfsph = run_with(SolverMethod::Dfsph, g, seconds);
    let pbf = run_with(SolverMethod::Pbf, g, seconds);
    (wcsph.0.max(dfsph.0).max(pbf.0), wcsph.1 + dfsph.1 + pbf.1)
}

fn run_with(method: SolverMethod, g: [f32; 2], seconds: f64) -> (usize, u64) {
    let mut def = common::scene("dam-break.json");
    def.solver.method = method;
    def.fluid.spacing = 0.04;
    def.gravity = g;
    let mut w = World::new(&def).unwrap();
    let mut worst = 0;
    let mut guard = 0u64;
    while w.time() < seconds {
        guard += w.step_frame().guard_corrections as u64;
        worst = worst.max(measure::particles_outside(&w));
        assert!(
            w.fluid().x.iter().all(|p| p.is_finite()),
            "non-finite position at t = {}",
            w.time()
        );
    }
    (worst, guard)
}

#[test]
fn no_leak_at_maximum_gravity() {
    let (outside, _) = run_with_gravity([0.0, -15.0], 2.0);
    assert_eq!(outside, 0);
}

#[test]
fn no_leak_with_sideways_and_upward_gravity() {
    // The liquid slams into the right wall, then into the ceiling corner.
    assert_eq!(run_with_gravity([15.0, 0.0], 1.0).0, 0);
    assert_eq!(run_with_gravity([-10.0, 11.0], 1.0).0, 0);
}

#[test]
fn no_leak_in_zero_gravity() {
    assert_eq!(run_with_gravity([0.0, 0.0], 0.5).0, 0);
}
