//! Regression: DFSPH's pressure readout was the last substep's (κ + κᵥ)ρ,
//! which rings from substep to substep (the half warm start). Read once a
//! frame it was 3.5 % low at the bottom of a poured tank; the browser app,
//! which steps one stable substep at a time when it runs behind real time,
//! read its bottom probe about 20 % below ρgh during a pour. The readout is
//! now a running mean over 1/60 s of simulated time: the same however the
//! caller cuts time into steps, and hydrostatic either way.

use rill::{measure, World};

/// 1,500 particles of 4 mm at rest in a tank 0.2 m wide, 0.12 m deep, a
/// probe 12 mm above the floor.
const SCENE: &str = r#"{
    "fluid": { "spacing": 0.004 },
    "solver": { "method": "dfsph" },
    "containers": [ { "shape": { "rect": { "width": 0.2, "height": 0.3 } },
                      "position": [0.0, 0.15], "probes": [ [0.0, -0.138] ] } ],
    "blocks": [ { "min": [-0.1, 0.0], "max": [0.1, 0.12] } ]
}"#;

/// Mean probe pressure and mean ρg(h − y) over t ∈ [2, 3] s, sampled every
/// 1/60 s, stepping each 1/60 s either whole or in stable substeps.
fn probe(pieces: bool) -> (f64, f64) {
    let def = rill_scene::from_json(SCENE).unwrap();
    let mut w = World::new(&def).unwrap();
    let frame = 1.0 / 60.0;
    let (mut p, mut theory, mut n) = (0.0, 0.0, 0);
    for k in 1..=180 {
        if pieces {
            let end = k as f64 * frame as f64;
            while w.time() < end - 1e-7 {
                let left = (end - w.time()) as f32;
                w.step(w.stable_dt().min(left)).unwrap();
            }
        } else {
            w.step(frame).unwrap();
        }
        if k > 120 {
            let body = measure::main_body(&w, 2.0 * w.params().spacing);
            let level = measure::fill_level(&w, 0, &body).unwrap() as f64;
            p += measure::probe_pressures(&w, 0)[0].unwrap() as f64;
            theory += 1000.0 * 9.81 * (level - 0.012);
            n += 1;
        }
    }
    (p / n as f64, theory / n as f64)
}

#[test]
fn pressure_readout_is_hydrostatic_however_time_is_stepped() {
    let (whole, theory) = probe(false);
    let (pieces, theory_pieces) = probe(true);
    eprintln!(
        "probe stepped by frames {whole:.1} Pa, by substeps {pieces:.1} Pa; ρg(h − y) {theory:.1} / {theory_pieces:.1} Pa"
    );
    // validation.md's hydrostatic bound at a probe (issue 5): 3 %.
    for (p, t) in [(whole, theory), (pieces, theory_pieces)] {
        assert!(
            (p - t).abs() <= 0.03 * t,
            "probe {p:.1} Pa vs ρg(h − y) {t:.1} Pa"
        );
    }
}
