//! Regression: a nozzle poured below its rate when PBF's substep was longer
//! than the nozzle's row period (dx/speed).
//!
//! Cause: the emitter added at most one row per substep, on the assumption
//! that the CFL limit keeps substeps shorter than a row period. PBF has no
//! CFL limit: at 1 substep per 1/60 s frame (the coarse projection with the
//! force limit lifted, an experiment), the app's half-full pour at 10,000
//! particles (dx = 3.46 mm, 0.5 m/s, a row due every 6.9 ms) emitted 5,525
//! particles in 3 s where 2 substeps emitted 6,149 (500 particles/s asked
//! for). Every due row is now added, each where it has travelled since it
//! was due.
//!
//! The check: under g = 1 m/s² (so that no force limit shortens PBF's
//! substeps), a nozzle of 5 slots at 2 m/s and dx = 1 cm (a row due every
//! 5 ms, 2.5 particles per row at 500/s) pours 200 ± 5 particles (two rows)
//! in 0.4 s, for PBF with the coarse projection at 1, 2 and 4 substeps per
//! frame (16.7, 8.3 and 4.2 ms: 3.3, 1.7 and 0.8 rows per substep) and for
//! DFSPH, and after the first frame (up to four rows, just placed) no
//! particle is closer to another than the emitter's minimum gap (0.75 dx).

use rill::{ContainerDef, EmitterDef, SceneDef, SolverMethod, World};

/// The particle count after 0.4 s (before the splash rises to the nozzle,
/// where a particle in the way is not placed) and the closest pair (in
/// spacings) after the first frame, when every particle is a row just
/// placed.
fn pour(method: SolverMethod, substeps: u32) -> (f32, f32) {
    let mut def = SceneDef {
        fluid: rill::FluidDef {
            spacing: 0.01,
            ..Default::default()
        },
        containers: vec![ContainerDef::rect([0.0, 0.0], [0.4, 0.6])],
        emitters: vec![EmitterDef {
            position: [0.2, 0.5],
            direction: [0.0, -1.0],
            width: 0.05,
            speed: 2.0,
            rate: 500.0,
            total: None,
        }],
        gravity: [0.0, -1.0],
        max_particles: Some(10_000),
        duration: 1.0,
        ..Default::default()
    };
    def.solver.method = method;
    def.solver.substeps = substeps;
    // PBF with the projection keeps the scene's substeps (no depth limit).
    def.solver.coarse_projection = method == SolverMethod::Pbf;
    let mut w = World::new(&def).unwrap();
    let mut gap = 0.0;
    for frame in 1..=24 {
        let s = w.step_frame();
        if method == SolverMethod::Pbf {
            assert_eq!(s.substeps, substeps, "frame {frame}");
        }
        if frame == 1 {
            gap = closest_pair(&w) / 0.01;
        }
    }
    (w.particle_count() as f32, gap)
}

fn closest_pair(w: &World) -> f32 {
    let x = &w.fluid().x;
    let mut m = f32::MAX;
    for i in 0..x.len() {
        for j in 0..i {
            m = m.min((x[i] - x[j]).length());
        }
    }
    m
}

#[test]
fn a_nozzle_keeps_its_rate_when_substeps_are_longer_than_its_row_period() {
    for (method, substeps) in [
        (SolverMethod::Pbf, 1),
        (SolverMethod::Pbf, 2),
        (SolverMethod::Pbf, 4),
        (SolverMethod::Dfsph, 2),
    ] {
        let (n, gap) = pour(method, substeps);
        eprintln!(
            "{method:?}, {substeps} substeps: {n} particles in 0.4 s, closest pair {gap:.2} dx"
        );
        assert!(
            (n - 200.0).abs() <= 5.0,
            "{method:?} at {substeps} substeps: {n} particles in 0.4 s at 500/s"
        );
        assert!(gap >= 0.75, "{method:?}: particles {gap} spacings apart");
    }
}
