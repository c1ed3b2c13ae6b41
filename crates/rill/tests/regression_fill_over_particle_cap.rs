//! Regression: a fill that took the particle count over the cap was
//! refused as `blocks`, which the user had not touched, and each fill was
//! laid out twice by the validation.

use rill::{BlockDef, ContainerDef, FillDef, SceneDef, ShapeDef};

/// The particle cap counts the fills' particles with the blocks', and the
/// refusal names the fill that goes over it (it used to name `blocks`);
/// `max_particles` below the two together is refused.
#[test]
fn a_fill_over_the_particle_cap_is_refused_with_its_field() {
    let dx = 1e-3;
    let mut d = SceneDef::default();
    d.fluid.spacing = dx;
    d.containers = vec![ContainerDef {
        shape: Some(ShapeDef::Rect {
            width: 3.0,
            height: 2.4,
        }),
        position: [0.0, 1.2],
        ..ContainerDef::default()
    }];
    d.fills = vec![FillDef {
        container: 0,
        level: 0.1,
    }];
    // 3,900,000 particles in a block (counted, never laid out: the fill
    // is refused first), and the fill's 3,000 × 100 = 300,000 on top.
    d.blocks = vec![BlockDef {
        min: [-1.5, 0.4],
        max: [0.5, 2.35],
    }];
    assert_eq!(d.blocks[0].count(dx), 3_900_000);
    let e = d.validate().unwrap_err();
    assert_eq!(e.field, "fills[0].level", "{e}");
    assert!(e.message.contains("300000 particles"), "{e}");
    assert!(e.message.contains("4000000"), "{e}");
    // The fill alone fits; max_particles must hold it.
    d.blocks.clear();
    d.validate().unwrap();
    d.max_particles = Some(1_000);
    let e = d.validate().unwrap_err();
    assert_eq!(e.field, "max_particles");
    assert!(
        e.message
            .contains("300000 particles of the blocks, fills and polygon blocks"),
        "{e}"
    );
}
