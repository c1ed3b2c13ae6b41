//! Regression: DFSPH rang up and blew apart a deep tank at rest.
//!
//! Cause: nothing limited DFSPH's substep at rest but `max_dt` (1/120 s) and
//! the body-force limit, and its solves go unstable once dt·√(2gH)/dx is
//! about 2: a tank 40 spacings deep reached 4.5 m/s (helper report; 0.6 m/s
//! rms here), one 80 deep did so even at 1/240 s. The fix bounds the substep
//! by dx/√(2gH) for the deepest liquid of the scene (`solver::dfsph::cfl_limit`).
//!
//! The check: 0.4 m of water at dx = 1 cm (40 spacings, 4,800 particles),
//! released at rest with full gravity, stays at rest within a tenth of
//! √(2gH) = 2.8 m/s over 2 s (measured: it sloshes at up to 0.05 m/s).

use rill::{measure, BlockDef, ContainerDef, SceneDef, SolverMethod, World};

#[test]
fn a_deep_tank_at_rest_stays_at_rest() {
    let mut def = SceneDef::default();
    def.fluid.spacing = 0.01;
    def.solver.method = SolverMethod::Dfsph;
    def.containers
        .push(ContainerDef::rect([0.0, 0.0], [1.2, 0.6]));
    def.blocks.push(BlockDef {
        min: [0.0, 0.0],
        max: [1.2, 0.4],
    });
    let mut w = World::new(&def).unwrap();
    let limit = 0.1 * (2.0 * 9.81f32 * 0.4).sqrt();
    let mut worst: f32 = 0.0;
    while w.time() < 2.0 {
        w.step_frame();
        worst = worst.max(measure::max_speed(&w));
    }
    eprintln!("max speed {worst:.3} m/s (limit {limit:.3})");
    assert!(worst < limit, "max speed {worst} m/s, limit {limit}");
}
