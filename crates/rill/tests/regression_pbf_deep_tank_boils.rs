//! Regression: PBF boiled a tank 71 particle layers deep (the app's tank at
//! 10,000 particles) at 2–4 substeps per frame.
//!
//! Cause: a Jacobi iteration of the density constraint carries pressure
//! about one neighbour layer per iteration, so with 4 iterations per
//! substep the liquid's weight never reached the floor as pressure: the
//! column compressed while gravity ramped in (its top sank at 0.3 m/s at
//! t = 0.4 s) until the bottom layers burst (8 m/s, 9.9 % compression,
//! 92,211 wall-guard corrections in 4 s). The first fix limited PBF's
//! substep by the depth (11 substeps here); `solver.coarse_projection`
//! projects the predicted velocities on a coarse grid first
//! (`solver::coarse`), which builds the deep pressure in one solve, at the
//! scene's own substeps. This test is for the projection (the depth limit
//! has its own in `pbf_parameters.rs`).
//!
//! The check: 0.25 m of water at dx = 3.5 mm in a tank 85 spacings
//! (0.2975 m) wide, gravity ramped in over 1 s, 4 s: no more than 4
//! substeps per frame; over the last second no particle faster than 1 % of
//! √(gH) = 1.57 m/s; the mean
//! compression under 0.5 % (the hydrostatic test's PBF bound at rest is
//! 2.5 %); and the pressure within 2 % RMS of ρg(H − y) (the hydrostatic
//! test's bound) over the particles more than 5 spacings from the walls and
//! the surface. Measured: 3 substeps (PBF's force limit), 1.07e-5 m/s
//! over the last second, 0.000 % mean compression, pressure under 0.001 %
//! RMS (at 4 substeps, under the other solvers' force limit, 1.2e-5 m/s).
//!
//! The width is a whole number of spacings so that the liquid's lattice
//! meets both walls as it does at rest. In a 0.3 m tank (85.7 spacings)
//! the 85 columns leave a slit of 0.7 spacings at the right wall, since the
//! wall's particles continue the liquid's lattice, and the liquid slumps
//! into it: over the last second 3.97e-2 m/s here (DFSPH 9.96e-3 against
//! 1.57e-3 at 85 spacings; PBF with the depth limit 0.114 against 4.35e-2).
//! The projection's build before its fractional faces read 1.1e-5 m/s at
//! 0.3 m: its closed faces along the walls held the slit open, and also
//! held liquid on the dam break's wall (`validation_dam_break.rs`).

use rill::{measure, BlockDef, ContainerDef, SceneDef, SolverMethod, World};

#[test]
fn a_tank_71_layers_deep_settles_at_the_scenes_substeps() {
    let (dx, depth, g, rho0) = (0.0035_f32, 0.25_f32, 9.81_f32, 1000.0_f32);
    let width = 85.0 * dx;
    let mut def = SceneDef::default();
    def.fluid.spacing = dx;
    def.solver.method = SolverMethod::Pbf;
    def.solver.coarse_projection = true;
    def.gravity_ramp = 1.0;
    def.containers
        .push(ContainerDef::rect([0.0, 0.0], [width, 0.4]));
    def.blocks.push(BlockDef {
        min: [0.0, 0.0],
        max: [width, depth],
    });
    let mut w = World::new(&def).unwrap();
    let (mut fastest, mut substeps) = (0.0_f32, 0);
    while w.time() < 4.0 {
        let s = w.step_frame();
        substeps = substeps.max(s.substeps);
        if w.time() > 3.0 {
            fastest = fastest.max(measure::max_speed(&w));
        }
    }
    let f = w.fluid();
    let compression = f
        .rho
        .iter()
        .map(|&r| (r / rho0 - 1.0).max(0.0))
        .sum::<f32>()
        / f.len() as f32;
    // The liquid's level: its area over the width.
    let level = f.len() as f32 * dx * dx / width;
    let margin = 5.0 * dx;
    let (mut se, mut count) = (0.0_f64, 0);
    for (x, &p) in f.x.iter().zip(&f.p) {
        if x.x > margin && x.x < width - margin && x.y > margin && x.y < level - margin {
            let want = rho0 * g * (level - x.y);
            se += ((p - want) as f64) * ((p - want) as f64);
            count += 1;
        }
    }
    let rms = (se / count as f64).sqrt() as f32 / (rho0 * g * level);
    eprintln!(
        "{substeps} substeps, fastest {fastest:.2e} m/s over the last second, \
         compression {:.3} %, pressure {:.3} % RMS of ρgH over {count} particles",
        100.0 * compression,
        100.0 * rms
    );
    assert!(substeps <= 4, "{substeps} substeps per frame");
    assert!(fastest < 0.01 * (g * depth).sqrt(), "fastest {fastest} m/s");
    assert!(compression < 0.005, "mean compression {compression}");
    assert!(rms < 0.02, "pressure {rms} of ρgH RMS");
}
