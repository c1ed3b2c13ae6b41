//! Regression: with `solver.coarse_projection`, PBF's liquid swelled under
//! a pour: the app's pour at 1,000 particles (`?fill=30&pourRate=200`) read
//! a fill level of 0.298 m against volume ÷ width = 0.205 m after 1.2 s,
//! with the particles' mean density at 0.85 ρ₀ (PBF with the depth limit:
//! 0.208 m against 0.205 m).
//!
//! Cause: the projection makes the grid velocity divergence-free, which
//! also forbids the convergent flow that brings a region the splash has
//! spread out back to rest density, and PBF's position solve only ever
//! pushes particles apart (Λ ≤ 0). The projection now asks each interior
//! liquid cell below rest density for a convergent flow (the volume
//! correction in `solver/coarse.rs`).
//!
//! The check: the same scene as the app writes it; at 1.2 s the liquid's
//! surface is within two spacings of volume ÷ width (the app's e2e bound)
//! and the mean density, surface particles included, is at least 0.93 ρ₀.
//! Measured: 0.219 m against 0.205 m (1.3 spacings), 0.951 ρ₀; without the
//! correction 0.298 m (8.5 spacings), 0.852 ρ₀. The surface is read from
//! the top particles (`measure::surface_height`, the median of gauges two
//! spacings apart), as the fill level was when this was found: the fill
//! level now reads the volume the liquid holds, so it cannot see a swell.

use rill::{measure, World};

const APP_POUR: &str = r#"{
  "name": "the app's pour at 1,000 particles, 30 % full, 200 particles/s",
  "fluid": { "spacing": 0.01095, "viscosity": 0.001 },
  "solver": { "method": "pbf", "coarse_projection": true },
  "gravity": [0, -9.81],
  "frame_dt": 0.01666667,
  "containers": [{
    "shape": { "rect": { "width": 0.3, "height": 0.4 } },
    "position": [0, 0.2],
    "outlets": [{ "at": [0, -0.2], "width": 0.04, "open": false }],
    "probes": [[-0.001875, -0.16715]]
  }],
  "blocks": [{ "min": [-0.15, 0], "max": [0.14565, 0.1095] }],
  "emitters": [{ "position": [0, 0.3562], "direction": [0, -1], "width": 0.066357, "speed": 1.095, "rate": 200 }],
  "max_particles": 1000
}"#;

#[test]
fn a_pour_with_the_coarse_projection_keeps_its_volume() {
    let def = rill_scene::from_json(APP_POUR).unwrap();
    let dx = def.fluid.spacing;
    let mut w = World::new(&def).unwrap();
    while w.time() < 1.2 {
        w.step_frame();
    }
    let body = measure::main_body(&w, 2.0 * dx);
    // Gauges across the tank, clear of its walls (x = ±0.15 m).
    let mut tops: Vec<f32> = (-6..=6)
        .filter_map(|k| measure::surface_height(&w, &body, 0.02 * k as f32))
        .collect();
    tops.sort_by(|a, b| a.total_cmp(b));
    assert_eq!(tops.len(), 13, "liquid under every gauge");
    let level = tops[6];
    let volume = measure::liquid_volume(&w, 0);
    let f = w.fluid();
    let density = f.rho.iter().sum::<f32>() / (f.len() as f32 * def.fluid.rest_density);
    eprintln!(
        "surface {level:.4} m, volume / width {:.4} m, mean density {density:.3} ρ₀",
        volume / 0.3
    );
    assert!(
        (level - volume / 0.3).abs() < 2.0 * dx,
        "surface {level} m against volume / width {} m",
        volume / 0.3
    );
    assert!(density >= 0.93, "mean density {density} ρ₀");
}
