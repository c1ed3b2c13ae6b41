//! Pouring a known volume (scene `pour-fill.json`): 1,500 particles of
//! dx = 4 mm, i.e. 0.024 m² per metre of depth, poured at 300 particles/s
//! into a tank 0.2 m wide, then left to settle.
//!
//! - The fill level equals volume ÷ width = 0.12 m within one particle
//!   spacing (issue 5): in 2D the volume per metre of depth is an area.
//! - The pressure at a probe three spacings above the floor equals
//!   ρ g (h − y) for the measured level h within 3 %.
//!
//! Both read as the mean over the last simulated second, so that the
//! ripples left by the pour do not decide them.

mod common;
use rill::{measure, World};

/// (mean fill level, mean probe pressure) over the last second, and the
/// world at the end.
fn pour() -> (f64, f64, World) {
    let def = common::scene("pour-fill.json");
    let mut w = World::new(&def).unwrap();
    let (mut levels, mut pressures) = (Vec::new(), Vec::new());
    common::run_until(&mut w, 8.0, |w| {
        if w.time() > 7.0 {
            let body = measure::main_body(w, 2.0 * w.params().spacing);
            levels.push(measure::fill_level(w, 0, &body).unwrap() as f64);
            pressures.push(measure::probe_pressures(w, 0)[0].unwrap() as f64);
        }
    });
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    (mean(&levels), mean(&pressures), w)
}

#[test]
fn poured_volume_gives_its_level() {
    let (level, _, w) = pour();
    let dx = w.params().spacing as f64;
    let n = w.particle_count();
    assert_eq!(n, 1500, "the pour stops at max_particles");
    assert_eq!(measure::particles_outside(&w), 0);
    let expected = n as f64 * dx * dx / 0.2;
    eprintln!("fill level {level:.4} m, volume/width {expected:.4} m");
    assert!(
        (level - expected).abs() <= dx,
        "fill level {level:.4} m vs {expected:.4} m: more than one spacing ({dx} m) apart"
    );
}

/// Regression: DFSPH's pressure readout was the last substep's (κ + κᵥ)ρ,
/// which rings from substep to substep; it read 1,009 Pa here against
/// 1,045 Pa (−3.5 %). It is now a running mean over 1/60 s (see
/// `regression_dfsph_pressure_readout_per_substep.rs`).
#[test]
fn poured_volume_gives_hydrostatic_pressure_at_the_probe() {
    let (level, p, w) = pour();
    let def = w.def();
    let rho = def.fluid.rest_density as f64;
    let g = def.gravity_magnitude() as f64;
    let floor_y = 0.0;
    let probe_y = def.containers[0].position[1] as f64 + def.containers[0].probes[0][1] as f64;
    let p_theory = rho * g * (floor_y + level - probe_y);
    eprintln!("probe {p:.1} Pa, ρg(h − y) {p_theory:.1} Pa");
    assert!(
        ((p - p_theory) / p_theory).abs() <= 0.03,
        "probe pressure {p:.1} Pa vs ρg(h − y) = {p_theory:.1} Pa"
    );
}
