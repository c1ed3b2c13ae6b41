//! Soak benchmark (issue 16): the app's calls for a long session, natively
//! on one thread as in the browser. A 0.3 m × 0.4 m tank (PBF, dx 6 mm,
//! at most 3,000 particles) goes through a 20 s cycle, again and again:
//! pour, a burst, a floating box dropped in, tilts and a resize, a push,
//! the pour stopped and the outlet opened until it drains, the box cleared.
//! Every 1,000 frames it writes one CSV row: particles, bodies, values that
//! are not finite, resident memory and ms per frame.
//!
//! ```sh
//! cargo run --release -p rill-wasm --example soak -- 100000 > bench/soak.csv
//! ```

use rill_wasm::bodies::{rill_add_body, rill_clear_bodies};
use rill_wasm::*;
use std::time::Instant;

const SCENE: &str = r#"{
    "name": "soak: the app's tank",
    "fluid": {"spacing": 0.006, "viscosity": 0.001},
    "solver": {"method": "pbf", "coarse_projection": true},
    "containers": [{"shape": {"rect": {"width": 0.3, "height": 0.4}}, "position": [0, 0.2],
        "outlets": [{"at": [0, -0.2], "width": 0.04, "open": false}]}],
    "blocks": [{"min": [-0.15, 0], "max": [0.15, 0.06]}],
    "emitters": [{"position": [0, 0.36], "direction": [0, -1], "width": 0.05, "speed": 1.0, "rate": 0}],
    "max_particles": 3000
}"#;

const BODY: &str = r#"{"shape": {"box": {"width": 0.06, "height": 0.04}}, "density": 600, "position": [0.05, 0.34]}"#;

/// Frames in one cycle of the script (20 s at 60 frames/s).
const CYCLE: u64 = 1200;

/// Resident memory of this process, MiB (Linux; NaN elsewhere).
fn resident_mib() -> f64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmRSS:"))
                .and_then(|l| l.split_whitespace().nth(1)?.parse::<f64>().ok())
        })
        .map_or(f64::NAN, |kib| kib / 1024.0)
}

/// The script's calls at frame `k` of a cycle; returns the calls refused
/// (a box that finds no room, say), which the row counts.
fn script(h: WorldId, k: u64) -> u32 {
    let ok = |r: bool| u32::from(!r);
    match k {
        0 => {
            ok(rill_set_outlet(h, 0, 0, 0, 0.04) == 1) + ok(rill_set_emitter_rate(h, 0, 300.0) == 1)
        }
        200 => ok(rill_burst(h, 0.05, 0.3, 0.03) >= 0),
        300 => ok(with_text(BODY, |p, n| rill_add_body(h, p, n)) >= 0),
        400 => ok(rill_set_container_pose(h, 0, 30.0, 1.0) == 1),
        500 => ok(rill_set_container_pose(h, 0, -20.0, 1.3) == 1),
        600 => ok(rill_set_container_pose(h, 0, 0.0, 1.0) == 1),
        700 => ok(rill_push(h, 0.0, 0.05, 0.06, 1.0, 1.5) == 1),
        800 => {
            ok(rill_set_emitter_rate(h, 0, 0.0) == 1) + ok(rill_set_outlet(h, 0, 0, 1, 0.04) == 1)
        }
        1100 => ok(rill_clear_bodies(h) == 1),
        _ => 0,
    }
}

fn main() {
    let frames: u64 = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(100_000);
    let h = with_text(SCENE, |p, n| rill_world_new(p, n));
    assert!(h != 0, "the soak scene is refused");
    println!("frame,sim_time_s,particles,bodies,not_finite,refused_calls,resident_mib,ms_per_frame_median,ms_per_frame_max");
    let (mut times, mut refused) = (Vec::with_capacity(1000), 0u32);
    for f in 0..frames {
        refused += script(h, f % CYCLE);
        let t = Instant::now();
        assert_eq!(rill_step(h, 1.0 / 60.0), 1, "frame {f}: the step failed");
        times.push(t.elapsed().as_secs_f64() * 1e3);
        if (f + 1) % 1000 == 0 {
            let n = scalars(h).count as usize;
            // SAFETY: positions and velocities hold 2·count f32.
            let bad = unsafe {
                let x = std::slice::from_raw_parts(rill_positions(h), 2 * n);
                let v = std::slice::from_raw_parts(rill_velocities(h), 2 * n);
                x.iter().chain(v).filter(|a| !a.is_finite()).count()
            };
            times.sort_by(f64::total_cmp);
            println!(
                "{},{:.1},{n},{},{bad},{refused},{:.1},{:.3},{:.3}",
                f + 1,
                scalars(h).time,
                (scalars(h).body_count as u32),
                resident_mib(),
                times[times.len() / 2],
                times[times.len() - 1]
            );
            times.clear();
        }
    }
    rill_world_free(h);
}
