//! No-slip walls and a sliding wall, against the exact profile of a
//! lid-driven shallow cavity (scene `shear-cavity.json`).
//!
//! A closed box of length L = 6H, full of liquid, at zero gravity, whose
//! lid slides along itself at U. Away from the ends the flow is parallel,
//! and since no liquid crosses a vertical section, the lid's Couette flow
//! comes with a return flow driven by the pressure that builds at the ends
//! (lubrication theory; e.g. Batchelor, "An Introduction to Fluid
//! Dynamics", §4.8): u(y) = U·(3η² − 2η), η = y/H, for any Reynolds number
//! once developed. It needs no periodic boundary, and it reads both walls:
//! the fixed floor and the sliding lid.
//!
//! H = 0.04 m at dx = H/16, μ = 0.4 Pa·s (ν = 4e-4 m²/s), U = 0.01 m/s:
//! Re = UH/ν = 1. The slowest viscous mode decays as exp(−π²νt/H²), in
//! 0.41 s; the profile is averaged over every frame from t = 2 s to 3 s
//! (five time constants on) across the middle third of the box, in bins
//! one spacing high. Artificial viscosity stays at its defaults: here it
//! adds α c₀ h/8 ≈ 0.7 % of ν between liquid particles.
//!
//! Two figures, for every solver: the RMS difference from the exact
//! profile, in units of U (issue 14: within 2 %), and the slip length: the
//! distance δ beyond each wall line at which the fitted profile
//! U·(3η'² − 2η'), η' = (y + δ)/(H + 2δ), vanishes relative to the wall
//! (issue 14: under 0.1 spacings). Measured with Adami et al. (2012)'s
//! no-slip walls: RMS 0.75 % (DFSPH), 0.44 % (WCSPH), 0.57 % (PBF) of U,
//! slip 0.040, 0.045 and 0.025 spacings. With the wall particles entering
//! the viscous term at their own velocity, as before, the same runs read
//! 4.50, 4.35 and 4.40 % of U, and slipped 0.38, 0.375 and 0.36 spacings.

mod common;
use rill::{SolverMethod, World};

struct Profile {
    /// RMS difference from the exact profile, in units of U.
    rms: f64,
    /// Fitted slip length, in spacings.
    slip: f64,
}

fn cavity(method: SolverMethod) -> Profile {
    let mut def = common::scene("shear-cavity.json");
    def.solver.method = method;
    let dx = def.fluid.spacing as f64;
    let (l, h) = (0.24f64, 0.04f64);
    let u_lid = -(def.containers[0].sliding_walls[0].speed as f64);
    let mut w = World::new(&def).unwrap();
    common::run_until(&mut w, 2.0, |_| {});
    let bins = (h / dx).round() as usize;
    let mut sum = vec![0.0f64; bins];
    let mut count = vec![0usize; bins];
    common::run_until(&mut w, 3.0, |w| {
        let f = w.fluid();
        for (x, v) in f.x.iter().zip(&f.v) {
            let (px, py) = (x.x as f64, x.y as f64);
            if px >= l / 3.0 && px <= 2.0 * l / 3.0 {
                let k = ((py / dx).floor().max(0.0) as usize).min(bins - 1);
                sum[k] += v.x as f64;
                count[k] += 1;
            }
        }
    });
    assert_eq!(w.fluid().len(), 1536, "every particle stays in the box");
    let profile: Vec<(f64, f64)> = (0..bins)
        .map(|k| ((k as f64 + 0.5) * dx, sum[k] / count[k].max(1) as f64))
        .collect();
    let exact = |y: f64, d: f64| {
        let e = (y + d) / (h + 2.0 * d);
        u_lid * (3.0 * e * e - 2.0 * e)
    };
    let residual = |d: f64| {
        profile
            .iter()
            .map(|&(y, u)| (u - exact(y, d)) * (u - exact(y, d)))
            .sum::<f64>()
            / bins as f64
    };
    let rms = residual(0.0).sqrt() / u_lid;
    // Slip by a scan of δ over ±1 spacing in steps of 0.005 spacings.
    let slip = (-200..=200)
        .map(|i| i as f64 * 0.005)
        .min_by(|a, b| residual(a * dx).total_cmp(&residual(b * dx)))
        .unwrap();
    for (y, u) in &profile {
        eprintln!("{method:?} y {y:.5} u {u:+.6} exact {:+.6}", exact(*y, 0.0));
    }
    eprintln!(
        "{method:?}: RMS {:.3} % of U, slip {slip:.3} spacings",
        rms * 100.0
    );
    Profile { rms, slip }
}

fn check(method: SolverMethod) {
    let p = cavity(method);
    assert!(
        p.rms < 0.02,
        "{method:?}: profile {:.2} % RMS of U off u = U(3η² − 2η) (limit 2 %)",
        p.rms * 100.0
    );
    assert!(
        p.slip.abs() < 0.1,
        "{method:?}: slip length {:.3} spacings (limit 0.1)",
        p.slip
    );
}

#[test]
fn dfsph_shear_cavity_matches_the_exact_profile_without_slip() {
    check(SolverMethod::Dfsph);
}

#[test]
fn wcsph_shear_cavity_matches_the_exact_profile_without_slip() {
    check(SolverMethod::Wcsph);
}

#[test]
fn pbf_shear_cavity_matches_the_exact_profile_without_slip() {
    check(SolverMethod::Pbf);
}
