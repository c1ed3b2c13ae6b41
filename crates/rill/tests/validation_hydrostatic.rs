//! Hydrostatic tank at rest (validation.md, "Hydrostatic tank"):
//! p = ρ g (H − y) within 2 % RMS of ρgH away from walls and surface, and
//! the liquid settles: max speed < 1e-3·√(gH).
//!
//! Scene `hydrostatic.json`: 0.5 m of water in a 0.5 m wide tank, dx =
//! 0.025 m (20 × 20 particles, coarse for CI), gravity ramped up over the
//! first 2 s (Adami et al. 2012), 12 s simulated, with both solvers (WCSPH
//! with the default c₀ = 10 √(2gH); DFSPH at its default 0.1 % tolerance).
//! Both keep small oscillations, so the probes average the pressure over
//! the last second.
//!
//! The block is displaced by 1 µm from the wall lattice. A perfectly aligned
//! square lattice is a symmetric state that rounding alone decides to leave
//! or not: aligned, WCSPH at its earlier α = 0.02 read 6e-4 m/s here;
//! displaced by 1 µm, or with the neighbour lists merely summed in another
//! order, it kept 1.2e-2 m/s for 30 s. The test must not rest on that
//! symmetry. At α = 0.1 (between liquid particles) WCSPH settles to
//! 1.2e-3, 1.4e-3, 3.2e-4 and 1.1e-3 m/s displaced by 0, 1 µm, 0.1 mm and
//! 3 mm, and DFSPH to 8.1e-4, 8.1e-4, 5.3e-4 and 1.0e-3 m/s (7.1e-4 at
//! 1 mm).

mod common;
use rill::{measure, SolverMethod, Vec2, World};
use std::sync::OnceLock;

struct Tank {
    world: World,
    /// Depth the particles fill at rest density, m.
    height: f32,
    /// (probe, time-averaged pressure in Pa) over the last second.
    probes: Vec<(Vec2, f64)>,
    /// Largest particle speed during the last second, m/s.
    max_speed: f32,
    /// Largest mean and max density error (compression) of a frame during
    /// the last second, as fractions of ρ₀.
    density_error: (f32, f32),
}

fn tank(method: SolverMethod) -> &'static Tank {
    static WCSPH: OnceLock<Tank> = OnceLock::new();
    static DFSPH: OnceLock<Tank> = OnceLock::new();
    static PBF: OnceLock<Tank> = OnceLock::new();
    let cell = match method {
        SolverMethod::Wcsph => &WCSPH,
        SolverMethod::Dfsph => &DFSPH,
        SolverMethod::Pbf => &PBF,
    };
    cell.get_or_init(|| {
        let mut def = common::scene("hydrostatic.json");
        def.solver.method = method;
        def.blocks[0].min[0] += 1e-6;
        def.blocks[0].max[0] += 1e-6;
        let mut w = World::new(&def).unwrap();
        common::run_until(&mut w, def.duration as f64 - 1.0, |_| {});
        let b = &def.blocks[0];
        let width = b.max[0] - b.min[0];
        let height = w.fluid().len() as f32 * w.fluid().mass / (def.fluid.rest_density * width);
        // Two smoothing lengths from walls and surface (validation.md).
        let margin = 2.0 * w.params().h;
        let mut probes = Vec::new();
        for i in 0..=40 {
            for j in 0..=40 {
                let p = Vec2::new(b.min[0] + width * i as f32 / 40.0, height * j as f32 / 40.0);
                if p.x >= b.min[0] + margin
                    && p.x <= b.max[0] - margin
                    && p.y >= margin
                    && p.y <= height - margin
                {
                    probes.push((p, 0.0f64));
                }
            }
        }
        let frames = (1.0 / def.frame_dt).round() as usize;
        let mut max_speed: f32 = 0.0;
        let mut density_error = (0.0f32, 0.0f32);
        for _ in 0..frames {
            w.step_frame();
            max_speed = max_speed.max(measure::max_speed(&w));
            let (mean, max) = measure::density_error(&w);
            density_error = (density_error.0.max(mean), density_error.1.max(max));
            for (x, sum) in probes.iter_mut() {
                *sum += measure::pressure_at(&w, *x).expect("fluid at every probe") as f64
                    / frames as f64;
            }
        }
        Tank {
            world: w,
            height,
            probes,
            max_speed,
            density_error,
        }
    })
}

fn check_pressure(method: SolverMethod) {
    let limit = 0.02;
    let t = tank(method);
    let def = t.world.def();
    let (rho, g, h) = (
        def.fluid.rest_density as f64,
        def.gravity_magnitude() as f64,
        t.height as f64,
    );
    let se: f64 = t
        .probes
        .iter()
        .map(|(x, p)| {
            let e = p - rho * g * (h - x.y as f64);
            e * e
        })
        .sum();
    let rms = (se / t.probes.len() as f64).sqrt() / (rho * g * h);
    eprintln!(
        "{}: hydrostatic pressure RMS error {:.2} % of ρgH over {} probes",
        method.name(),
        100.0 * rms,
        t.probes.len()
    );
    assert!(t.probes.len() > 100, "too few probes: {}", t.probes.len());
    assert!(
        rms <= limit,
        "pressure RMS error {:.2} % of ρgH (limit {} %)",
        100.0 * rms,
        100.0 * limit
    );
}

/// Max speed over the last second below 1e-3·√(gH).
fn check_settles(method: SolverMethod) {
    let t = tank(method);
    let limit = 1e-3 * (t.world.def().gravity_magnitude() * t.height).sqrt();
    eprintln!(
        "{}: max speed in the last second {:.2e} m/s (limit {limit:.2e})",
        method.name(),
        t.max_speed
    );
    assert!(
        t.max_speed < limit,
        "max speed {} m/s, limit {limit}",
        t.max_speed
    );
}

#[test]
fn wcsph_pressure_is_hydrostatic() {
    check_pressure(SolverMethod::Wcsph);
}

#[test]
fn dfsph_pressure_is_hydrostatic() {
    check_pressure(SolverMethod::Dfsph);
}

/// Met since WCSPH's artificial viscosity between liquid particles is 0.1
/// (it was 0.02, with which the displaced lattice kept 1.6e-2 m/s).
#[test]
fn wcsph_tank_settles() {
    check_settles(SolverMethod::Wcsph);
}

/// Met since DFSPH's density solve lets κ shrink (a relaxed, projected
/// Jacobi iteration, `solver/dfsph.rs`) and α is 0.1 for both solvers: it
/// settles to 8e-4 m/s (5e-4 to 1.0e-3 m/s displaced by 0, 0.1 mm, 1 mm and
/// 3 mm). With Bender & Koschier's grow-only iteration it kept 6.3e-2 m/s.
#[test]
fn dfsph_tank_settles() {
    check_settles(SolverMethod::Dfsph);
}

/// Issue 3's accuracy at rest: DFSPH at its default tolerance (0.1 % mean)
/// holds the mean density error ≤ 0.1 % and the max ≤ 1 % in every frame
/// of the last second. Measured: 0.0997 % and 0.171 % (0.62 % max with the
/// grow-only iteration).
#[test]
fn dfsph_density_error_at_rest() {
    check_density_error_at_rest(SolverMethod::Dfsph, 1e-3, 1e-2);
}

/// The worst frame's mean and max compression over the last second at most
/// `mean_bound` and `max_bound` (fractions of ρ₀).
fn check_density_error_at_rest(method: SolverMethod, mean_bound: f32, max_bound: f32) {
    let (mean, max) = tank(method).density_error;
    eprintln!(
        "{}: density error at rest, worst frame: mean {:.4} %, max {:.3} %",
        method.name(),
        100.0 * mean,
        100.0 * max
    );
    assert!(
        mean <= mean_bound,
        "mean density error {:.4} %",
        100.0 * mean
    );
    assert!(max <= max_bound, "max density error {:.3} %", 100.0 * max);
}

/// PBF at its defaults (2 substeps × 4 iterations per 1/60 s frame), the
/// same bound: measured 1.7 % RMS of ρgH. Its walls take the pressure
/// extrapolated from the liquid (Adami et al. 2012) and its readout is
/// pᵢ = −Λᵢρᵢ²/(mρ₀dt²) (`solver/pbf.rs`); with the constraint's own wall
/// term (Akinci's mirroring) it read 5.1 %, and with ρ₀² for ρᵢ² 4.3 %.
#[test]
fn pbf_pressure_is_hydrostatic() {
    check_pressure(SolverMethod::Pbf);
}

/// The same bound: measured 3.8e-4 m/s. With Akinci's mirroring it kept
/// 6.3e-2 m/s: the walls did not carry the weight of the particles next to
/// them, which sat on the wall line and were put back by the guard every
/// substep.
#[test]
fn pbf_tank_settles() {
    check_settles(SolverMethod::Pbf);
}

/// PBF's compression at rest, worst frame of the last second: measured
/// mean 2.1 %, max 3.9 %; PBF's own bounds 2.5 % and 6 % (DFSPH's 0.1 % and
/// 1 % are its tolerance's). Four Jacobi iterations cannot carry the weight
/// of 20 layers down the column within a substep, and the warm start
/// carries half of it over (a larger share rings): the liquid stays
/// compressed by about 2 %.
#[test]
fn pbf_density_error_at_rest() {
    check_density_error_at_rest(SolverMethod::Pbf, 0.025, 0.06);
}

#[test]
fn mass_and_count_are_exact_and_nothing_leaves_the_tank() {
    let w = &tank(SolverMethod::Wcsph).world;
    let f = w.fluid();
    let n0 = w.def().initial_particles() as usize;
    assert_eq!(f.len(), n0);
    let ids: std::collections::BTreeSet<u32> = f.id.iter().copied().collect();
    assert_eq!(ids.len(), n0, "particle ids must stay unique");
    assert_eq!(measure::particles_outside(w), 0);
}
