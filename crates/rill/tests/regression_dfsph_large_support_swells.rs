//! Regression: DFSPH with a large kernel support swelled a block of liquid
//! at rest. Cause: with 30+ neighbours the Jacobi iteration of the density
//! solve overshoots, and since κ only grows within a solve and only
//! compression is corrected, the excess pressure is never taken back. A
//! 0.5 × 0.2 m block of 1 cm spacing lost 6 % of its mean density in 1 s
//! with the cubic spline at 2.8 spacings, 11 % at 3.0, and 18 % with the
//! Wendland kernel at 3.5. Such supports are now refused for `dfsph`
//! (`rill::def::dfsph_max_support_ratio`); at the largest accepted support
//! the block holds. The density solve's later relaxed, projected iteration
//! still fails beyond the limit (the cubic spline loses 16 % at 3.0), so
//! the refusal stays.

use rill::def::dfsph_max_support_ratio;
use rill::{KernelKind, World};

fn block(kernel: &str, support: f32, solver: &str) -> String {
    format!(
        r#"{{ "fluid": {{ "spacing": 0.01, "support_ratio": {support}, "kernel": "{kernel}" }},
            "solver": {{ "method": "{solver}" }},
            "containers": [ {{ "outline": [[0, 0], [0.5, 0], [0.5, 0.5], [0, 0.5]] }} ],
            "blocks": [ {{ "min": [0, 0], "max": [0.5, 0.2] }} ] }}"#
    )
}

#[test]
fn dfsph_holds_a_block_at_its_largest_support() {
    for (kernel, kind) in [
        ("cubic_spline", KernelKind::CubicSpline),
        ("wendland_c2", KernelKind::WendlandC2),
    ] {
        let s = dfsph_max_support_ratio(kind);
        let def = rill_scene::from_json(&block(kernel, s, "dfsph")).unwrap();
        let mut w = World::new(&def).unwrap();
        for _ in 0..180 {
            w.step_frame();
        }
        let rho = &w.fluid().rho;
        let mean = rho.iter().map(|&r| r as f64).sum::<f64>() / rho.len() as f64;
        let top = w.fluid().x.iter().map(|x| x.y).fold(0.0, f32::max);
        eprintln!("{kernel} at {s} spacings: mean density {mean:.2} kg/m³, top {top:.4} m");
        // A swelling liquid reads low here and rises; a block at rest keeps
        // its summed density within 1 % (the free surface's deficit is part
        // of the mean) and its top within one spacing of 0.2 m less half a
        // spacing (particles sit at cell centres).
        assert!(
            (mean - 1000.0).abs() < 10.0,
            "{kernel} at {s}: mean density {mean:.2}"
        );
        assert!(
            (top - 0.195).abs() < 0.01,
            "{kernel} at {s}: top of the block at {top} m"
        );
    }
}

#[test]
fn dfsph_refuses_larger_supports_and_wcsph_takes_them() {
    for kernel in ["cubic_spline", "wendland_c2"] {
        let e = rill_scene::from_json(&block(kernel, 3.5, "dfsph")).unwrap_err();
        let msg = e.to_string();
        assert!(
            msg.contains("fluid.support_ratio") && msg.contains("swells"),
            "{msg}"
        );
        assert!(rill_scene::from_json(&block(kernel, 3.5, "wcsph")).is_ok());
    }
}
