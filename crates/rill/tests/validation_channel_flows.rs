//! Plane Poiseuille and Couette flow through a periodic channel, from rest,
//! against their exact transient series (Morris, Fox & Zhu 1997, "Modeling
//! low Reynolds number incompressible flows using SPH", J. Comput. Phys.
//! 136, sec. 4.1 and 4.2; scenes `poiseuille.json` and `couette.json`).
//!
//! Two fixed plates H = 0.04 m apart (dx = H/16), the channel periodic along
//! x over 0.04 m, liquid of ν = 4e-4 m²/s (μ = 0.4 Pa·s) at rest at t = 0.
//! Poiseuille: a body force F = 0.02 m/s² along x from t = 0, so
//!   u(y, t) = F y (H − y)/(2ν)
//!           − Σₙ 4FH²/(νπ³(2n+1)³) sin((2n+1)πy/H) exp(−(2n+1)²π²νt/H²),
//! u_max = FH²/(8ν) = 0.01 m/s. Couette: the upper plate slides at U =
//! 0.01 m/s from t = 0, so
//!   u(y, t) = U y/H + Σₙ 2U(−1)ⁿ/(nπ) sin(nπy/H) exp(−n²π²νt/H²).
//! Morris et al. ran H = 1 mm, ν = 1e-6 m²/s (Re = 0.0125); here Re = u_max
//! H/ν = 1, which the parallel flows do not feel (their inertial term
//! vanishes), at a spacing the solvers' other validation shares
//! (`validation_shear_cavity.rs`). The slowest mode decays in H²/(π²ν) =
//! 0.41 s: the profiles are read at t = 0.1, 0.2 and 0.4 s (the transient)
//! and averaged from 2 s to 3 s (steady).
//!
//! Issue 14's bound, for every solver: within 2 % RMS of u_max (here of
//! u_max or U), in bins one spacing high averaged over the whole period, and
//! a slip length under 0.1 spacings at the steady state (fitted as in the
//! shear cavity). Artificial viscosity stays at its default, as in the
//! shear cavity (there α c₀ h/8 ≈ 0.7 % of ν).

mod common;
use rill::{SolverMethod, ViscositySolve, World};

/// H, m.
const H: f64 = 0.04;
/// ν, m²/s.
const NU: f64 = 4e-4;
/// Poiseuille's body force F, m/s², and Couette's plate speed U, m/s.
const F: f64 = 0.02;
const U: f64 = 0.01;
const PI: f64 = core::f64::consts::PI;

#[derive(Clone, Copy, Debug, PartialEq)]
enum Flow {
    Poiseuille,
    Couette,
}

/// A flow at a liquid: ν (m²/s) and its drive (F, m/s², or U, m/s).
#[derive(Clone, Copy, Debug)]
struct Case {
    flow: Flow,
    nu: f64,
    drive: f64,
}

impl Case {
    /// The scenes' case: ν = 4e-4 m²/s, F = 0.02 m/s² or U = 0.01 m/s.
    fn of(flow: Flow) -> Case {
        let drive = match flow {
            Flow::Poiseuille => F,
            Flow::Couette => U,
        };
        Case {
            flow,
            nu: NU,
            drive,
        }
    }
}

impl Flow {
    fn scene(self) -> &'static str {
        match self {
            Flow::Poiseuille => "poiseuille.json",
            Flow::Couette => "couette.json",
        }
    }
}

impl Case {
    /// The velocity scale the RMS is given in: u_max or U, m/s.
    fn scale(self) -> f64 {
        match self.flow {
            Flow::Poiseuille => self.drive * H * H / (8.0 * self.nu),
            Flow::Couette => self.drive,
        }
    }
    /// The exact u(y, t), m/s, with the walls moved out by `slip` m on
    /// each side (0: the plates' lines); 200 terms of the series (the
    /// first left out is below 1e-9 of the scale at t ≥ 0.1 s).
    fn exact(self, y: f64, t: f64, slip: f64) -> f64 {
        let (nu, drive) = (self.nu, self.drive);
        let h = H + 2.0 * slip;
        let y = y + slip;
        let decay = |k: f64| libm::exp(-k * k * PI * PI * nu * t / (h * h));
        match self.flow {
            Flow::Poiseuille => {
                let mut u = drive * y * (h - y) / (2.0 * nu);
                for n in 0..200 {
                    let k = (2 * n + 1) as f64;
                    u -= 4.0 * drive * h * h / (nu * PI * PI * PI * k * k * k)
                        * libm::sin(k * PI * y / h)
                        * decay(k);
                }
                u
            }
            Flow::Couette => {
                let mut u = drive * y / h;
                for n in 1..200 {
                    let k = n as f64;
                    let sign = if n % 2 == 0 { 1.0 } else { -1.0 };
                    u += 2.0 * drive * sign / (k * PI) * libm::sin(k * PI * y / h) * decay(k);
                }
                u
            }
        }
    }
}

struct Reading {
    /// RMS off the exact profile at t = 0.1, 0.2 and 0.4 s, in units of
    /// the scale.
    transient: [f64; 3],
    /// RMS of the profile averaged over 2–3 s off the steady one.
    steady: f64,
    /// Fitted slip length of the steady profile, spacings.
    slip: f64,
    /// The most substeps of a frame while averaging the steady profile.
    substeps: u32,
}

/// Each bin's mean: `sum` over `count` (0 for an empty bin).
fn means(sum: &[f64], count: &[usize]) -> Vec<f64> {
    sum.iter()
        .zip(count)
        .map(|(s, &c)| s / c.max(1) as f64)
        .collect()
}

/// The sum of u and the count of particles in each bin one spacing high.
fn profile(w: &World, bins: usize, dx: f64) -> (Vec<f64>, Vec<usize>) {
    let mut sum = vec![0.0f64; bins];
    let mut count = vec![0usize; bins];
    let f = w.fluid();
    for (x, v) in f.x.iter().zip(&f.v) {
        let k = ((x.y as f64 / dx).floor().max(0.0) as usize).min(bins - 1);
        sum[k] += v.x as f64;
        count[k] += 1;
    }
    (sum, count)
}

fn rms(flow: Case, u: &[f64], dx: f64, t: f64, slip: f64) -> f64 {
    let s: f64 = u
        .iter()
        .enumerate()
        .map(|(k, &u)| {
            let d = u - flow.exact((k as f64 + 0.5) * dx, t, slip);
            d * d
        })
        .sum();
    (s / u.len() as f64).sqrt() / flow.scale()
}

fn channel(flow: Flow, method: SolverMethod, solve: ViscositySolve) -> Reading {
    channel_at(Case::of(flow), method, solve, [0.1, 0.2, 0.4], (2.0, 3.0))
}

/// `case` in its flow's scene by `method` with the viscosity integrated as
/// `solve`: the profile at the `transient` times (s) and averaged over the
/// frames of `steady` (s).
fn channel_at(
    case: Case,
    method: SolverMethod,
    solve: ViscositySolve,
    transient_at: [f64; 3],
    steady: (f64, f64),
) -> Reading {
    let flow = case.flow;
    let mut def = common::scene(flow.scene());
    def.solver.method = method;
    def.solver.viscosity_solve = solve;
    def.fluid.viscosity = (case.nu * def.fluid.rest_density as f64) as f32;
    match flow {
        Flow::Poiseuille => def.gravity = [case.drive as f32, 0.0],
        Flow::Couette => def.containers[1].sliding_walls[0].speed = -case.drive as f32,
    }
    let dx = def.fluid.spacing as f64;
    let bins = (H / dx).round() as usize;
    let mut w = World::new(&def).unwrap();
    let n = w.fluid().len();
    let mut transient = [0.0; 3];
    for (k, t) in transient_at.into_iter().enumerate() {
        common::run_until(&mut w, t, |_| {});
        let (s, c) = profile(&w, bins, dx);
        let u = means(&s, &c);
        transient[k] = rms(case, &u, dx, w.time(), 0.0);
    }
    common::run_until(&mut w, steady.0, |_| {});
    let (mut sum, mut count) = (vec![0.0; bins], vec![0usize; bins]);
    let mut substeps = 0;
    common::run_until(&mut w, steady.1, |w| {
        substeps = substeps.max(w.last_frame().substeps);
        let (s, c) = profile(w, bins, dx);
        for k in 0..bins {
            sum[k] += s[k];
            count[k] += c[k];
        }
    });
    assert_eq!(
        w.fluid().len(),
        n,
        "{flow:?} {method:?}: every particle stays"
    );
    let u = means(&sum, &count);
    let steady = rms(case, &u, dx, 1e3, 0.0);
    // Slip by a scan of δ over ±1 spacing in steps of 0.005 spacings.
    let slip = (-200..=200)
        .map(|i| i as f64 * 0.005)
        .min_by(|a, b| rms(case, &u, dx, 1e3, a * dx).total_cmp(&rms(case, &u, dx, 1e3, b * dx)))
        .unwrap();
    for (k, u) in u.iter().enumerate() {
        let y = (k as f64 + 0.5) * dx;
        eprintln!(
            "{flow:?} {method:?} y {y:.5} u {u:+.6} exact {:+.6}",
            case.exact(y, 1e3, 0.0)
        );
    }
    eprintln!(
        "{flow:?} ν {} {method:?} {solve:?}: RMS at {transient_at:?} s {:.3}/{:.3}/{:.3} %, steady {:.3} % of the scale, slip {slip:.3} spacings, {substeps} substeps",
        case.nu,
        transient[0] * 100.0,
        transient[1] * 100.0,
        transient[2] * 100.0,
        steady * 100.0
    );
    Reading {
        transient,
        steady,
        slip,
        substeps,
    }
}

/// Both ways of integrating the viscosity: at 0.4 Pa·s `auto` is
/// implicit (`viscosity::implicit`), and the explicit pass has its own
/// loops across the seam.
fn check(flow: Flow, method: SolverMethod) {
    for solve in [ViscositySolve::Auto, ViscositySolve::Explicit] {
        let r = channel(flow, method, solve);
        for (t, e) in [0.1, 0.2, 0.4].into_iter().zip(r.transient) {
            assert!(
                e < 0.02,
                "{flow:?} {method:?} {solve:?}: at t = {t} s the profile is {:.2} % RMS off the series (limit 2 %)",
                e * 100.0
            );
        }
        assert!(
            r.steady < 0.02,
            "{flow:?} {method:?} {solve:?}: steady profile {:.2} % RMS off (limit 2 %)",
            r.steady * 100.0
        );
        assert!(
            r.slip.abs() < 0.1,
            "{flow:?} {method:?} {solve:?}: slip length {:.3} spacings (limit 0.1)",
            r.slip
        );
    }
}

#[test]
fn poiseuille_dfsph() {
    check(Flow::Poiseuille, SolverMethod::Dfsph);
}

#[test]
fn poiseuille_wcsph() {
    check(Flow::Poiseuille, SolverMethod::Wcsph);
}

#[test]
fn poiseuille_pbf() {
    check(Flow::Poiseuille, SolverMethod::Pbf);
}

#[test]
fn couette_dfsph() {
    check(Flow::Couette, SolverMethod::Dfsph);
}

#[test]
fn couette_wcsph() {
    check(Flow::Couette, SolverMethod::Wcsph);
}

#[test]
fn couette_pbf() {
    check(Flow::Couette, SolverMethod::Pbf);
}

/// Thick liquids (issue 15): honey, 10 Pa·s (ν = 0.01 m²/s), in the
/// Poiseuille channel driven at F = 0.5 m/s² (u_max = 1 cm/s again, Re =
/// 0.04). The slowest mode decays in H²/(π²ν) = 16 ms, so the steady
/// profile is averaged from t = 0.3 s to 0.6 s. The explicit viscous limit
/// h²/(8ν) would be 0.11 ms (150 substeps a frame); the implicit solve
/// must hold the steady profile within 2 % of u_max, the slip under 0.1
/// spacings, at no more substeps than water (μ = 0.001 Pa·s) takes in the
/// same channel under the same drive. (The transient is not asserted: at 2 substeps a frame
/// backward Euler steps 8 ms across a 16 ms decay, which it follows as
/// 1/(1 + λdt) per substep; the figures are printed.)
fn check_honey(method: SolverMethod) {
    let honey = Case {
        flow: Flow::Poiseuille,
        nu: 0.01,
        drive: 0.5,
    };
    // Water in the same scene (the same drive, so the same sound speed
    // for WCSPH); its profile is not read.
    let water = Case { nu: 1e-6, ..honey };
    let times = [0.02, 0.04, 0.06];
    let r = channel_at(honey, method, ViscositySolve::Auto, times, (0.3, 0.6));
    let w = channel_at(water, method, ViscositySolve::Auto, times, (0.3, 0.6));
    assert!(
        r.steady < 0.02,
        "{method:?}: honey's steady profile {:.2} % RMS off (limit 2 %)",
        r.steady * 100.0
    );
    assert!(
        r.slip.abs() < 0.1,
        "{method:?}: honey's slip length {:.3} spacings (limit 0.1)",
        r.slip
    );
    assert!(
        r.substeps <= w.substeps,
        "{method:?}: honey took {} substeps a frame, water {}",
        r.substeps,
        w.substeps
    );
}

#[test]
fn honey_poiseuille_dfsph() {
    check_honey(SolverMethod::Dfsph);
}

#[test]
fn honey_poiseuille_wcsph() {
    check_honey(SolverMethod::Wcsph);
}

#[test]
fn honey_poiseuille_pbf() {
    check_honey(SolverMethod::Pbf);
}
