//! Draining through a slot in the floor against the 2D Torricelli law
//! (validation.md, "Draining through a slot"):
//!
//!   W dh/dt = −C_d w √(2gh)  ⇒  h(t) = (√h0 − C_d (w/W) √(g/2) t)².
//!
//! Scene `drain.json`: a tank W = 0.2 m wide with water h0 = 0.1 m deep and
//! a slot w = 0.02 m wide in the middle of its floor, resolved by 10
//! particles (dx = 2 mm, 5,000 particles), DFSPH. The law is
//! scale-free in w/W and h/W, so this is the validation.md example
//! (W = 1 m, w = 0.05 m) at w/W = 0.1 instead of 0.05, shrunk so that the
//! test runs in seconds.
//!
//! The level is the engine's fill level (the median over columns of the
//! free surface of the main body), not the volume: it is what a user reads.

mod common;
use rill::{measure, SolverMethod, World};

const G: f64 = 9.81;
const W: f64 = 0.2;
const SLOT: f64 = 0.02;
const H0: f64 = 0.1;

/// Where the drain time is measured to: half the slot width. The law is
/// for orifice flow, with a head large against the slot; once the level is
/// comparable with the slot width the outflow is weir flow over its edges,
/// slower than the law, and the last film of a particle or two on the flat
/// floor drains slower still (to 2 dx: 2.10 s here against 1.87 s).
const H_END: f64 = 0.5 * SLOT;

/// (time, fill level) every frame until `t_end` s.
fn drain(method: SolverMethod, projection: bool, t_end: f64) -> (Vec<(f64, f64)>, u64) {
    let mut def = common::scene("drain.json");
    def.solver.method = method;
    def.solver.coarse_projection = projection;
    let mut w = World::new(&def).unwrap();
    let mut series = Vec::new();
    common::run_until(&mut w, t_end, |w| {
        let body = measure::main_body(w, 2.0 * w.params().spacing);
        let h = measure::fill_level(w, 0, &body).unwrap_or(0.0) as f64;
        series.push((w.time(), h));
    });
    (series, w.flow().removed)
}

/// Least-squares slope of √h against t over the points with h in
/// [lo, hi]: √h = √h0 − k t with k = C_d (w/W) √(g/2).
fn fitted_discharge_coefficient(series: &[(f64, f64)], lo: f64, hi: f64) -> f64 {
    let pts: Vec<(f64, f64)> = series
        .iter()
        .filter(|(_, h)| *h >= lo && *h <= hi)
        .map(|&(t, h)| (t, h.sqrt()))
        .collect();
    let n = pts.len() as f64;
    let (st, sy) = pts.iter().fold((0.0, 0.0), |(a, b), p| (a + p.0, b + p.1));
    let (mt, my) = (st / n, sy / n);
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for (t, y) in &pts {
        sxy += (t - mt) * (y - my);
        sxx += (t - mt) * (t - mt);
    }
    let k = -sxy / sxx;
    k / ((SLOT / W) * (G / 2.0).sqrt())
}

#[test]
fn draining_follows_torricelli() {
    check_torricelli(SolverMethod::Dfsph, 0.10);
}

/// PBF at its defaults (10–12 substeps here: the depth limit of
/// `solver/pbf.rs` binds at dx = 2 mm): fitted C_d 0.683, drain time to
/// half the slot's width 8.4 % short of the law (1.467 s against 1.601 s),
/// within the same 10 % as DFSPH. (Before the depth limit, at 5 substeps, it
/// was 11.5 % short, and PBF had its own bound of 15 %.)
#[test]
fn pbf_draining_follows_torricelli() {
    check_torricelli(SolverMethod::Pbf, 0.10);
}

/// PBF with `solver.coarse_projection` (4 substeps, PBF's force limit):
/// fitted C_d 0.670, drain time to half the slot's width 7.4 % short of the
/// law (1.483 s against 1.601 s; at 5 substeps, under the other solvers'
/// force limit, 0.667 and 7.4 %, and 0.665 and 6.3 % before the
/// projection's volume correction). The slot is five of the projection's
/// cells wide with its edges in mid-cell. Before the cells' faces took
/// their open fractions from the walls' particles, the grid's slot was a
/// cell wider than the slot (C_d 0.758); with the faces beside the slot's
/// sides closed wherever a wall particle was in the next cell, the jet kept
/// to the sides instead of coming away from them (0.778).
#[test]
fn pbf_with_coarse_projection_draining_follows_torricelli() {
    check_torricelli_projected(SolverMethod::Pbf, true, 0.10);
}

/// The fitted discharge coefficient within 0.55–0.70 and the drain time
/// within `time_bound` of the law's.
fn check_torricelli(method: SolverMethod, time_bound: f64) {
    check_torricelli_projected(method, false, time_bound);
}

/// As [`check_torricelli`], with `solver.coarse_projection` set to
/// `projection`.
fn check_torricelli_projected(method: SolverMethod, projection: bool, time_bound: f64) {
    let (series, removed) = drain(method, projection, 2.2);
    // Fit over 90 % … 10 % of the initial depth: the start has the
    // transient of the slot opening at once, the end the film.
    let cd = fitted_discharge_coefficient(&series, 0.1 * H0, 0.9 * H0);
    eprintln!("{}: fitted C_d = {cd:.3}", method.name());
    assert!(
        (0.55..=0.70).contains(&cd),
        "discharge coefficient {cd:.3} outside 0.55–0.70"
    );

    // Drain time against the law with C_d = 0.61.
    let k = 0.61 * (SLOT / W) * (G / 2.0).sqrt();
    let h_end = H_END;
    let t_law = (H0.sqrt() - h_end.sqrt()) / k;
    let t_sim = series
        .iter()
        .find(|(_, h)| *h <= h_end)
        .map(|p| p.0)
        .expect("the tank never drained");
    eprintln!("drain time to {h_end} m: {t_sim:.3} s, law {t_law:.3} s");
    assert!(
        ((t_sim - t_law) / t_law).abs() <= time_bound,
        "drain time {t_sim:.3} s vs {t_law:.3} s from the law"
    );

    // Every particle that left was counted as outflow.
    assert!(removed > 4000, "only {removed} particles counted out");
}
