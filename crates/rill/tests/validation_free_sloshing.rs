//! Free sloshing of the first mode of a rectangular tank against linear
//! theory (scene `sloshing.json`): issue 14 asks for the frequency within
//! 2 % and a damping ratio at most 3× the physical one. Not met yet: the
//! tests are kept, ignored, with the figures, to measure the next change
//! against.
//!
//! A tank L = 1 m wide holds water h = 0.5 m deep, released at rest from a
//! surface sloped 0.04 m from wall to wall (dx = 1 cm, 5,000 particles): the
//! slope excites the odd modes, mostly the first (k = π/L), whose frequency
//! is ω₁² = g k tanh(k h) (T₁ = 1.1818 s). The liquid's horizontal momentum
//! P(t) = Σ m vₓ carries it (the odd modes' momentum falls as 1/n³). P is
//! smoothed over 9 frames (0.15 s: WCSPH's and PBF's particle noise), its
//! period is the mean spacing of its upward zero crossings after the first,
//! and the damping ratio ζ = δ/√(4π² + δ²) from the logarithmic decrement δ
//! of its peaks over 8 s.
//!
//! The physical damping, for a 2D tank (no front and back walls), is the
//! laminar (Stokes) boundary layers' on the floor and the side walls under
//! the potential flow of the mode: with the time-averaged dissipation
//! ½ρ√(νω/2)U² per unit wall area (U the slip velocity's amplitude) and the
//! mode's energy, the amplitude decays at
//!   γ = 2√(νω/2) k [L/2 + sinh(2kh)/(2k) − h] / (L sinh 2kh),
//! ζ = γ/ω = 3.07e-4 for water (ν = 1e-6 m²/s); the bulk's 2νk²/ω (Lamb,
//! Hydrodynamics, §348) adds 4e-6. The bound is 3× their sum: 9.3e-4.
//!
//! Measured (2026-12-25, dx = 1 cm, defaults α = 0.1 between liquid
//! particles, 0.02 at walls): DFSPH ω +3.9 % of theory, ζ 0.024; WCSPH
//! +3.2 %, ζ 0.070 (5 s); PBF +6.6 %, ζ 0.057. The frequency is too high,
//! not too low, and not from the damping (which would lower it): DFSPH at
//! α = 0.02 reads +3.7 % (ζ 0.019), at α = 0 +3.35 % (ζ 0.017), at α = 0
//! with no wall α +3.6 % (ζ 0.016), and at α = 0 with dx = 2 cm +2.85 % (ζ
//! 0.037): the error grows with resolution. WCSPH at α = 0 is too noisy to
//! read. The deep-water limit ω² = gk is +4.4 %: the liquid moves as if the
//! floor constrained it less than it does (a clue, not a finding).

mod common;
use rill::{SolverMethod, World};

const PI: f64 = core::f64::consts::PI;

struct Sloshing {
    /// ω measured over ω of linear theory, minus one.
    frequency_error: f64,
    /// Damping ratio.
    zeta: f64,
}

/// tanh, sinh from e^x.
fn tanh(x: f64) -> f64 {
    let e = libm::exp(-2.0 * x);
    (1.0 - e) / (1.0 + e)
}
fn sinh(x: f64) -> f64 {
    0.5 * (libm::exp(x) - libm::exp(-x))
}

/// The physical damping ratio of the first mode (see the module's notes).
fn physical_zeta(l: f64, h: f64, g: f64, nu: f64) -> f64 {
    let k = PI / l;
    let omega = libm::sqrt(g * k * tanh(k * h));
    let s = sinh(2.0 * k * h);
    let gamma = 2.0 * libm::sqrt(nu * omega / 2.0) * k * (l / 2.0 + s / (2.0 * k) - h) / (l * s);
    gamma / omega + 2.0 * nu * k * k / omega
}

fn slosh(method: SolverMethod, seconds: f64) -> Sloshing {
    let mut def = common::scene("sloshing.json");
    def.solver.method = method;
    let mut w = World::new(&def).unwrap();
    let mut raw = Vec::new();
    common::run_until(&mut w, seconds, |w| {
        let f = w.fluid();
        let p: f64 = f.v.iter().map(|v| v.x as f64).sum::<f64>() * f.mass as f64;
        raw.push((w.time(), p));
    });
    let half = 4;
    let p: Vec<(f64, f64)> = (half..raw.len() - half)
        .map(|k| {
            let s: f64 = raw[k - half..=k + half].iter().map(|q| q.1).sum();
            (raw[k].0, s / (2 * half + 1) as f64)
        })
        .collect();
    let ups: Vec<f64> = p
        .windows(2)
        .filter(|q| q[0].1 < 0.0 && q[1].1 >= 0.0)
        .map(|q| q[0].0 + (q[1].0 - q[0].0) * (-q[0].1) / (q[1].1 - q[0].1))
        .collect();
    assert!(ups.len() >= 4, "{method:?}: {} upward crossings", ups.len());
    let period = (ups[ups.len() - 1] - ups[1]) / (ups.len() - 2) as f64;
    // Peaks of |P| in each half cycle.
    let mut peaks = Vec::new();
    let (mut peak, mut sign) = (0.0f64, 0.0f64);
    for &(_, q) in &p {
        if q.signum() != sign {
            if peak > 0.0 {
                peaks.push(peak);
            }
            (peak, sign) = (0.0, q.signum());
        }
        peak = peak.max(q.abs());
    }
    let n = peaks.len();
    let delta = libm::log(peaks[1] / peaks[n - 2]) / ((n - 3) as f64 / 2.0);
    let zeta = delta / libm::sqrt(4.0 * PI * PI + delta * delta);
    let (l, h, g) = (1.0, 0.5, 9.81);
    let omega = libm::sqrt(g * (PI / l) * tanh(PI / l * h));
    let r = Sloshing {
        frequency_error: 2.0 * PI / period / omega - 1.0,
        zeta,
    };
    eprintln!(
        "{method:?}: period {period:.4} s (theory {:.4}), ω {:+.2} %, ζ {zeta:.4} (physical {:.1e})",
        2.0 * PI / omega,
        r.frequency_error * 100.0,
        physical_zeta(l, h, g, 1e-6)
    );
    r
}

fn check(method: SolverMethod, seconds: f64) {
    let s = slosh(method, seconds);
    assert!(
        s.frequency_error.abs() < 0.02,
        "{method:?}: ω {:+.2} % off linear theory (limit 2 %)",
        s.frequency_error * 100.0
    );
    let bound = 3.0 * physical_zeta(1.0, 0.5, 9.81, 1e-6);
    assert!(
        s.zeta <= bound,
        "{method:?}: damping ratio {:.4}, more than 3× the physical {:.1e}",
        s.zeta,
        bound / 3.0
    );
}

#[test]
fn the_physical_damping_is_the_boundary_layers() {
    // The formula against its evaluation by hand for this tank (k = π,
    // kh = π/2, ω = 5.317 rad/s, sinh π = 11.549: γ = 1.631e-3 s⁻¹ from the
    // boundary layers, ζ = 3.07e-4, plus 3.7e-6 from the bulk), and the
    // boundary layers' √ν: a hundredfold ν, tenfold their share.
    let a = physical_zeta(1.0, 0.5, 9.81, 1e-6);
    assert!((a - 3.107e-4).abs() < 0.01e-4, "{a}");
    let bulk = |nu: f64| 2.0 * nu * PI * PI / 5.317;
    let b = physical_zeta(1.0, 0.5, 9.81, 1e-4);
    let ratio = (b - bulk(1e-4)) / (a - bulk(1e-6));
    assert!((ratio - 10.0).abs() < 0.01, "{ratio}");
}

#[test]
#[ignore = "not met: ω +3.9 % of linear theory, ζ 0.024 (bound 9.3e-4) at dx = 1 cm (2026-12-25)"]
fn dfsph_first_mode() {
    check(SolverMethod::Dfsph, 8.0);
}

#[test]
#[ignore = "not met: ω +3.2 % of linear theory, ζ 0.070 (bound 9.3e-4) at dx = 1 cm (2026-12-25)"]
fn wcsph_first_mode() {
    check(SolverMethod::Wcsph, 5.0);
}

#[test]
#[ignore = "not met: ω +6.6 % of linear theory, ζ 0.057 (bound 9.3e-4) at dx = 1 cm (2026-12-25)"]
fn pbf_first_mode() {
    check(SolverMethod::Pbf, 8.0);
}
