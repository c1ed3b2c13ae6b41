//! Regression: walls sampled as one layer of Akinci particles on the wall
//! line gave a fluid particle near the wall the full ρ₀ from the wall alone
//! (the missing half-space is worth only ρ₀/2), so a block at rest against
//! a wall read up to 70 % too dense in corners and exploded on the first
//! step. Walls are now a lattice band one support thick.

use rill::{BlockDef, ContainerDef, SceneDef, World};

#[test]
fn block_in_a_corner_starts_at_rest_density() {
    let def = SceneDef {
        fluid: rill::FluidDef {
            spacing: 0.02,
            ..Default::default()
        },
        containers: vec![ContainerDef::rect([0.0, 0.0], [1.0, 1.0])],
        blocks: vec![BlockDef {
            min: [0.0, 0.0],
            max: [0.4, 0.4],
        }],
        ..Default::default()
    };
    let w = World::new(&def).unwrap();
    let f = w.fluid();
    let rho0 = def.fluid.rest_density;
    let dx = def.fluid.spacing;
    // Particles within two spacings of the walls or the corner; none of
    // them may be compressed (the free surface side reads low, that is fine).
    let mut checked = 0;
    for i in 0..f.len() {
        let p = f.x[i];
        if p.x < 2.0 * dx || p.y < 2.0 * dx {
            checked += 1;
            assert!(
                f.rho[i] <= rho0 * 1.001,
                "particle at ({:.3}, {:.3}) starts at ρ = {} (ρ₀ = {rho0})",
                p.x,
                p.y,
                f.rho[i]
            );
        }
    }
    assert!(checked > 70, "{checked}");
}
