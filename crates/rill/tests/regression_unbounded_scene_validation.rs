//! Regression: validating a scene could take unbounded time. A
//! 100,000-vertex outline hung `rill check` (its crossing test is O(n²)),
//! and a million blocks took minutes (each block's particles are checked
//! against the containers) before the particle cap was looked at. Each
//! list now has a cap, checked before anything proportional to it runs,
//! and the particle cap comes before the blocks' particles are visited.

use rill::math::Portable;
use rill::{BlockDef, ContainerDef, SceneDef, World};

fn tank() -> SceneDef {
    SceneDef {
        containers: vec![ContainerDef::rect([0.0, 0.0], [1.0, 1.0])],
        blocks: vec![BlockDef {
            min: [0.0, 0.0],
            max: [0.5, 0.5],
        }],
        ..Default::default()
    }
}

fn refused(def: &SceneDef) -> (String, String) {
    let e = World::new(def).err().expect("accepted");
    (e.field, e.message)
}

#[test]
fn an_outline_of_100000_vertices_is_refused_by_its_count() {
    let mut def = tank();
    let n = 100_000;
    let outline: Vec<[f32; 2]> = (0..n)
        .map(|k| {
            let a = std::f32::consts::TAU * k as f32 / n as f32;
            [0.5 + 0.5 * a.cos_p(), 0.5 + 0.5 * a.sin_p()]
        })
        .collect();
    def.containers[0] = ContainerDef {
        outline,
        ..ContainerDef::rect([0.0, 0.0], [1.0, 1.0])
    };
    def.containers[0].shape = None;
    let (field, message) = refused(&def);
    assert_eq!(field, "containers[0].outline");
    assert_eq!(message, "100000 vertices, at most 1024");
}

#[test]
fn a_million_blocks_are_refused_by_their_count() {
    let mut def = tank();
    // A particle each, a million in all: the blocks tile the tank.
    def.fluid.spacing = 1e-3;
    def.blocks = (0..1_000_000)
        .map(|k| {
            let x = (k % 1000) as f32 * 1e-3;
            let y = (k / 1000) as f32 * 1e-3;
            BlockDef {
                min: [x, y],
                max: [x + 1e-3, y + 1e-3],
            }
        })
        .collect();
    let (field, message) = refused(&def);
    assert_eq!(field, "blocks");
    assert_eq!(message, "1000000 blocks, at most 1024");
}

#[test]
fn too_many_particles_are_refused() {
    let mut def = tank();
    // 1 m² at 0.4 mm: 6.25 million particles, over the 4 million cap, in a
    // container the grid still fits.
    def.fluid.spacing = 4e-4;
    def.blocks[0].max = [1.0, 1.0];
    let (field, message) = refused(&def);
    assert_eq!(field, "blocks");
    assert!(message.contains("more than 4000000"), "{message}");
}
