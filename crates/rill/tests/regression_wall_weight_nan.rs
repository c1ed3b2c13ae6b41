//! Regression: a particle's velocity became NaN in DFSPH's divergence solve
//! while the seed's worked example poured (`scenes/worked-example.json`,
//! t = 1.55 s: a particle of ρ = 336 kg/m² in the floor's corner), and the
//! grid sort then dropped it as outside the domain, so the pour ended 2
//! particles short of its 2,083.
//!
//! Cause: the Shepard weights W_bf / Σ_f W_bf that carry the liquid's
//! pressure to a wall particle (Adami et al. 2012) divided by zero when the
//! wall particle's only fluid neighbour was listed (r² < R²) but had W = 0
//! (r/h rounded up to the cubic spline's edge, 2). The wall particle now
//! stays dry (the unit test in `neighbourhood.rs` has the exact case).
//!
//! The check: the worked example's first 2 s stay finite, with no particle
//! dropped and every particle poured so far still there.

mod common;

use rill::{measure, World};

#[test]
fn the_worked_examples_pour_stays_finite_in_the_corner() {
    let mut w = World::new(&common::scene("worked-example.json")).unwrap();
    while w.time() < 2.0 {
        w.step_frame();
        let f = w.fluid();
        assert!(
            f.x.iter()
                .zip(&f.v)
                .all(|(x, v)| x.is_finite() && v.is_finite()),
            "a particle is not finite at t = {:.3} s",
            w.time()
        );
    }
    assert_eq!(w.flow().removed, 0, "particles dropped");
    assert_eq!(measure::particles_outside(&w), 0);
}
