//! A container's motion over time (`containers[].motion`) against linear
//! sloshing theory: a tank shaken sideways (scene `forced-sloshing.json`).
//!
//! A rectangular tank of width L = 1 m holds water h = 0.5 m deep and is
//! moved as x_t(t) = A sin ωt, A = 2 cm, at half its first mode's
//! frequency (ω₁² = g k₁ tanh(k₁h), k₁ = π/L: T₁ = 1.18 s, so T = 2.36 s),
//! from t = 1 s. Linear potential theory splits the liquid into a part
//! that moves with the tank and sloshing masses mₙ on springs of
//! frequency ωₙ (Abramson 1966, NASA SP-106, §6; Ibrahim 2005, "Liquid
//! Sloshing Dynamics", §3): mₙ/M = 8 tanh(kₙh)/(kₙ³ L² h) for the odd
//! modes, kₙ = nπ/L. Driven at ω, the liquid's horizontal momentum in the
//! steady state is P = G·M·ẋ_t, with
//!
//!   G(ω) = 1 + Σₙ (mₙ/M)·ω²/(ωₙ² − ω²)    (m₁/M = 0.473 here: G = 1.158).
//!
//! The start excites the free first mode too, which SPH damps slowly, so
//! the test fits P(t) over the last four forcing periods with
//! a·cos ωt + b·sin ωt + c·cos ω₁t + d·sin ω₁t (least squares, ω₁ from the
//! theory) and compares a/(MAω) with G, and b (out of phase: damping)
//! with zero. dx = 2 cm (1,250 particles, coarse for CI).

mod common;
use rill::math::Portable;
use rill::{SolverMethod, World};

/// tanh x from e^x (x ≥ 0 here).
fn tanh(x: f64) -> f64 {
    let e = (-2.0 * x).exp_p();
    (1.0 - e) / (1.0 + e)
}

/// Linear theory's G(ω) for a tank of width `l`, depth `h`.
fn gain(omega: f64, l: f64, h: f64, g: f64) -> f64 {
    let mut sum = 0.0;
    for n in (1..40).step_by(2) {
        let k = n as f64 * std::f64::consts::PI / l;
        let wn2 = g * k * tanh(k * h);
        let mass = 8.0 * tanh(k * h) / (k * k * k * l * l * h);
        sum += mass * omega * omega / (wn2 - omega * omega);
    }
    1.0 + sum
}

/// Least squares for `rows` of (basis values, y): the coefficients.
fn fit<const N: usize>(rows: &[([f64; N], f64)]) -> [f64; N] {
    let mut a = [[0.0f64; N]; N];
    let mut r = [0.0f64; N];
    for (x, y) in rows {
        for i in 0..N {
            r[i] += x[i] * y;
            for j in 0..N {
                a[i][j] += x[i] * x[j];
            }
        }
    }
    // Gaussian elimination with partial pivoting.
    for c in 0..N {
        let p = (c..N)
            .max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))
            .unwrap();
        a.swap(c, p);
        r.swap(c, p);
        for i in c + 1..N {
            let f = a[i][c] / a[c][c];
            let pivot = a[c];
            for (x, p) in a[i][c..].iter_mut().zip(&pivot[c..]) {
                *x -= f * p;
            }
            r[i] -= f * r[c];
        }
    }
    let mut x = [0.0f64; N];
    for i in (0..N).rev() {
        let s: f64 = (i + 1..N).map(|j| a[i][j] * x[j]).sum();
        x[i] = (r[i] - s) / a[i][i];
    }
    x
}

/// G within `bound` (a fraction) of the theory's, and the out-of-phase
/// part under 0.08 of M·A·ω.
fn check(method: SolverMethod, bound: f64) {
    let mut def = common::scene("forced-sloshing.json");
    def.solver.method = method;
    let osc = def.containers[0]
        .motion
        .as_ref()
        .and_then(|m| m.oscillation.clone())
        .unwrap();
    let (a, period, start) = (osc.amplitude[0] as f64, osc.period as f64, osc.start as f64);
    let omega = std::f64::consts::TAU / period;
    let (l, h, g) = (1.0, 0.5, 9.81);
    let k1 = std::f64::consts::PI / l;
    let omega1 = (g * k1 * tanh(k1 * h)).sqrt();
    let mut w = World::new(&def).unwrap();
    let n = w.fluid().len();
    let mass = n as f64 * w.fluid().mass as f64;
    let from = def.duration as f64 - 4.0 * period;
    let mut rows = Vec::new();
    let mut worst_pose = 0.0f64;
    common::run_until(&mut w, def.duration as f64, |w| {
        let t = w.time();
        // The container is where its motion puts it.
        let x_t = if t > start {
            a * (omega * (t - start)).sin_p()
        } else {
            0.0
        };
        let pose = w.containers()[0].pose;
        worst_pose = worst_pose.max((pose.position.x as f64 - x_t).abs());
        if t >= from {
            let f = w.fluid();
            let p: f64 = f.v.iter().map(|v| v.x as f64).sum::<f64>() * f.mass as f64;
            let (s, s1) = (omega * (t - start), omega1 * (t - start));
            rows.push(([s.cos_p(), s.sin_p(), s1.cos_p(), s1.sin_p()], p));
        }
    });
    assert_eq!(w.fluid().len(), n, "no particle leaves the tank");
    assert!(worst_pose < 1e-5, "the tank is {worst_pose} m off x_t(t)");
    let c = fit(&rows);
    let expected = gain(omega, l, h, g);
    let in_phase = c[0] / (mass * a * omega);
    let out_of_phase = c[1] / (mass * a * omega);
    let free = (c[2] * c[2] + c[3] * c[3]).sqrt() / (mass * a * omega);
    eprintln!(
        "{method:?}: P = G·M·ẋ_t with G {in_phase:.4} against {expected:.4} ({:+.2} %), out of phase {out_of_phase:+.4}, free mode {free:.4}",
        (in_phase / expected - 1.0) * 100.0
    );
    assert!(
        (in_phase / expected - 1.0).abs() < bound,
        "{method:?}: G = {in_phase:.4} against linear theory's {expected:.4} (limit ±{} %)",
        bound * 100.0
    );
    assert!(
        out_of_phase.abs() < 0.08,
        "{method:?}: out of phase {out_of_phase:.4} of M·A·ω"
    );
}

// Measured at dx = 2 cm: G 1.1405 (DFSPH, −1.67 %), 1.1410 (WCSPH,
// −1.63 %), 1.1525 (PBF, −0.64 %) against 1.1599; out of phase +0.038,
// +0.028 and +0.044; the free first mode left at 0.13, 0.12 and 0.10 of
// M·A·ω. A liquid that moved rigidly with the tank would read G = 1
// (−13.8 %).

#[test]
fn dfsph_shaken_tank_follows_linear_sloshing_theory() {
    check(SolverMethod::Dfsph, 0.03);
}

#[test]
fn wcsph_shaken_tank_follows_linear_sloshing_theory() {
    check(SolverMethod::Wcsph, 0.03);
}

#[test]
fn pbf_shaken_tank_follows_linear_sloshing_theory() {
    check(SolverMethod::Pbf, 0.03);
}
