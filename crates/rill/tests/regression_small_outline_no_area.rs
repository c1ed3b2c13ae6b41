//! Regression (issue 14): an outline's "encloses no area" test used an
//! absolute threshold, 1.2e-4 m², so a 1 cm × 1 cm cup (1e-4 m²) was
//! refused at any spacing, even 0.1 mm (10,000 particles would fit). The
//! threshold is now relative to the outline's size, and what is too small
//! is judged against the spacing.

use rill::{BlockDef, ContainerDef, SceneDef, World};

fn cup(side: f32, dx: f32) -> SceneDef {
    let mut d = SceneDef::default();
    d.fluid.spacing = dx;
    d.containers = vec![ContainerDef {
        outline: vec![[0.0, 0.0], [side, 0.0], [side, side], [0.0, side]],
        ..ContainerDef::default()
    }];
    d.blocks = vec![BlockDef {
        min: [0.0, 0.0],
        max: [side, 0.5 * side],
    }];
    d
}

#[test]
fn a_one_centimetre_cup_is_accepted_at_a_fine_spacing() {
    let d = cup(0.01, 1e-4);
    d.validate().unwrap();
    assert_eq!(d.initial_particles(), 100 * 50);
    let mut w = World::new(&d).unwrap();
    w.step_frame();
    assert_eq!(w.particle_count(), 5000);
    assert!(w.fluid().x.iter().all(|p| p.is_finite()));
}

#[test]
fn a_cup_smaller_than_a_few_particles_is_refused_against_the_spacing() {
    // 1 cm² at a 1 cm spacing: one particle's area.
    let mut d = cup(0.01, 0.01);
    d.blocks.clear();
    let e = d.validate().unwrap_err();
    assert_eq!(e.field, "containers[0].outline");
    assert!(e.message.contains("smaller than a few particles"), "{e}");
}

#[test]
fn a_flat_outline_still_encloses_no_area() {
    let mut d = cup(0.01, 1e-4);
    d.blocks.clear();
    d.containers[0].outline = vec![[0.0, 0.0], [0.01, 0.0], [0.02, 1e-9], [0.03, 0.0]];
    let e = d.validate().unwrap_err();
    assert_eq!(e.field, "containers[0].outline");
}
