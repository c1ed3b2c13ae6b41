//! Native timing of the same C-ABI calls the browser makes, for the
//! wasm-vs-native comparison (`web/scripts/bench-wasm.ts` runs both).
//!
//! ```sh
//! cargo run --release -p rill-wasm --example step_time -- scenes/pour-rect.json 120
//! ```
//!
//! Prints one line: `frames,seconds_per_frame_median,particles_end`. One
//! thread (the `parallel` feature is off here, as in the single-thread
//! module); with `--features threads`, rayon on `RAYON_NUM_THREADS` threads,
//! as the threaded module's pool (`web/scripts/bench-threads.ts`).

use rill_wasm::*;
use std::time::Instant;

fn main() {
    let mut args = std::env::args().skip(1);
    let (Some(path), frames) = (args.next(), args.next()) else {
        eprintln!("usage: step_time SCENE.json [FRAMES]");
        std::process::exit(2);
    };
    let frames: usize = frames.and_then(|f| f.parse().ok()).unwrap_or(120);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| {
        eprintln!("cannot read {path}: {e}");
        std::process::exit(1)
    });
    let h = with_text(&text, |p, n| rill_world_new(p, n));
    if h == 0 {
        eprintln!("{path}: {}", last_error());
        std::process::exit(2);
    }
    let mut times = Vec::with_capacity(frames);
    for _ in 0..frames {
        let t = Instant::now();
        if rill_step(h, 1.0 / 60.0) != 1 {
            eprintln!("step: {}", last_error());
            std::process::exit(1);
        }
        times.push(t.elapsed().as_secs_f64());
    }
    times.sort_by(f64::total_cmp);
    println!("{frames},{:.6},{}", times[frames / 2], scalars(h).count);
    rill_world_free(h);
}
