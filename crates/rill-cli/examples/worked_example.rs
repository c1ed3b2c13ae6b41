//! The seed's worked example (issue 5): pour 2 L of water into a
//! 300 × 200 × 400 mm container at 150 particles/s, once with water
//! (0.001 Pa·s) and once at 0.05 Pa·s, and report what the simulation
//! gives next to the physically expected column height.
//!
//! `cargo run --release -p rill-cli --example worked_example` prints a
//! table and writes `bench/worked-example.csv` (one row per viscosity) and
//! `bench/worked-example-series.csv` (a row every 0.1 s).
//!
//! Definitions (all measured by the engine's `measure` functions):
//! - fill time: from the start until the nozzle has poured its 2,083
//!   particles (2 L);
//! - splash crown: the highest liquid above the free surface while
//!   pouring, leaving out the falling stream itself (particles within two
//!   spacings of the stream's width around the nozzle's x);
//! - time to settle: after the pour ends, until the fastest particle stays
//!   below 5 cm/s (the impact speed is 2.7 m/s) for the rest of the run;
//! - final column: the fill level, mean over the last second.

use rill::{measure, World};
use std::io::Write;

const DEPTH: f64 = 0.2; // m: the container's depth, out of the 2D plane
const SETTLED_SPEED: f32 = 0.05; // m/s

struct Outcome {
    viscosity: f32,
    fill_time: f64,
    crown: f64,
    settle: Option<f64>,
    column: f64,
    expected: f64,
    guard: u64,
    outside: usize,
}

fn run(viscosity: f32, series: &mut impl Write) -> Outcome {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenes/worked-example.json"
    );
    let text = std::fs::read_to_string(path).expect("scenes/worked-example.json");
    let mut def = rill_scene::from_json(&text).expect("valid scene");
    def.fluid.viscosity = viscosity;
    let dx = def.fluid.spacing;
    let total = def.emitters[0].total.unwrap_or(0) as usize;
    let nozzle_x = def.emitters[0].position[0];
    let stream_half = 0.5 * def.emitters[0].width + 2.0 * dx;
    let floor = def.containers[0]
        .vertices()
        .iter()
        .map(|p| p.y)
        .fold(f32::MAX, f32::min);
    let width = 0.3;
    let mut w = World::new(&def).expect("world");
    let (mut fill_time, mut crown, mut last_fast, mut guard) = (None, 0.0f64, 0.0f64, 0u64);
    let mut tail = Vec::new();
    let mut next_row = 0.0;
    while w.time() < def.duration as f64 - 1e-9 {
        guard += w.step_frame().guard_corrections as u64;
        let t = w.time();
        let body = measure::main_body(&w, 2.0 * dx);
        let level = measure::fill_level(&w, 0, &body).unwrap_or(0.0);
        let f = w.fluid();
        let pouring = fill_time.is_none();
        if pouring {
            let surface = floor + level;
            let top =
                f.x.iter()
                    .filter(|p| (p.x - nozzle_x).abs() > stream_half)
                    .map(|p| p.y - surface)
                    .fold(0.0f32, f32::max);
            crown = crown.max(top as f64);
            if w.particle_count() >= total {
                fill_time = Some(t);
            }
        }
        let vmax = measure::max_speed(&w);
        if pouring || vmax >= SETTLED_SPEED {
            last_fast = t;
        }
        if t > def.duration as f64 - 1.0 {
            tail.push(level as f64);
        }
        if t >= next_row - 1e-9 {
            next_row += 0.1;
            let _ = writeln!(
                series,
                "{viscosity},{t:.3},{},{level:.5},{vmax:.4},{:.1}",
                w.particle_count(),
                measure::probe_pressures(&w, 0)[0].unwrap_or(0.0)
            );
        }
    }
    let fill_time = fill_time.unwrap_or(f64::NAN);
    let settled = last_fast < def.duration as f64 - 1.0;
    Outcome {
        viscosity,
        fill_time,
        crown,
        settle: settled.then_some(last_fast - fill_time),
        column: tail.iter().sum::<f64>() / tail.len().max(1) as f64,
        expected: total as f64 * (dx as f64).powi(2) / width,
        guard,
        outside: measure::particles_outside(&w),
    }
}

fn main() {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../../bench");
    let mut series = std::fs::File::create(format!("{root}/worked-example-series.csv"))
        .expect("bench/worked-example-series.csv");
    writeln!(
        series,
        "viscosity_pa_s,time_s,particles,fill_level_m,max_speed_m_per_s,probe_pressure_pa"
    )
    .unwrap();
    let outcomes: Vec<Outcome> = [0.001, 0.05]
        .into_iter()
        .map(|mu| run(mu, &mut series))
        .collect();
    let mut csv = std::fs::File::create(format!("{root}/worked-example.csv")).expect("csv");
    writeln!(
        csv,
        "viscosity_pa_s,volume_l,fill_time_s,splash_crown_mm,settle_time_s,final_column_mm,expected_column_mm,guard_corrections,particles_outside"
    )
    .unwrap();
    println!("| viscosity | fill time | splash crown above surface | time to settle after the pour | final column | expected (2 L / 300 × 200 mm) |");
    println!("|---|---|---|---|---|---|");
    for o in &outcomes {
        let settle = o
            .settle
            .map_or("not within the run".to_string(), |s| format!("{s:.1} s"));
        println!(
            "| {} Pa·s | {:.1} s | {:.0} mm | {} | {:.1} mm | {:.1} mm |",
            o.viscosity,
            o.fill_time,
            1000.0 * o.crown,
            settle,
            1000.0 * o.column,
            1000.0 * o.expected
        );
        writeln!(
            csv,
            "{},{:.4},{:.3},{:.1},{},{:.2},{:.2},{},{}",
            o.viscosity,
            o.expected * 0.3 * DEPTH * 1000.0,
            o.fill_time,
            1000.0 * o.crown,
            o.settle.map_or(String::new(), |s| format!("{s:.2}")),
            1000.0 * o.column,
            1000.0 * o.expected,
            o.guard,
            o.outside
        )
        .unwrap();
    }
}
