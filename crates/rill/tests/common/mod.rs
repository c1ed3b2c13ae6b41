//! Helpers shared by the validation tests.
#![allow(dead_code)]

use rill::{SceneDef, World};

/// Reads a scene from the repository's `scenes/` folder.
pub fn scene(name: &str) -> SceneDef {
    let path = format!("{}/../../scenes/{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    rill_scene::from_json(&text).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// Runs whole frames until `t` seconds (rounded to frames).
pub fn run_until(w: &mut World, t: f64, mut each_frame: impl FnMut(&World)) {
    while w.time() < t - 1e-9 {
        w.step_frame();
        each_frame(w);
    }
}

/// Linear interpolation in a (time, value) series.
pub fn interpolate(series: &[(f64, f64)], t: f64) -> f64 {
    for k in 1..series.len() {
        if series[k].0 >= t {
            let (t0, v0) = series[k - 1];
            let (t1, v1) = series[k];
            return v0 + (t - t0) / (t1 - t0) * (v1 - v0);
        }
    }
    f64::NAN
}
