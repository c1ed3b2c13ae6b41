//! Regression: overlapping blocks were accepted and stacked particles on
//! the same lattice sites: ten copies of the dam-break block started with
//! 8.4e6 J/m of kinetic energy in the first frame (4.9 J/m for one) and a
//! density error of 250 %. Such blocks are refused, naming the pair;
//! blocks that meet edge to edge (the app's staircases in round and
//! conical containers) are not.

use rill::{BlockDef, ContainerDef, SceneDef, World};

fn scene(blocks: Vec<BlockDef>) -> SceneDef {
    SceneDef {
        containers: vec![ContainerDef::rect([0.0, 0.0], [1.0, 1.0])],
        blocks,
        ..Default::default()
    }
}

fn block(min: [f32; 2], max: [f32; 2]) -> BlockDef {
    BlockDef { min, max }
}

#[test]
fn overlapping_blocks_are_refused() {
    let def = scene(vec![
        block([0.0, 0.0], [0.4, 0.4]),
        block([0.6, 0.0], [0.8, 0.2]),
        block([0.3, 0.3], [0.5, 0.5]),
    ]);
    let e = World::new(&def).err().expect("accepted");
    assert_eq!(e.field, "blocks[2]");
    assert!(e.message.starts_with("overlaps blocks[0]"), "{}", e.message);
    let copies = scene(vec![block([0.0, 0.0], [0.5, 1.0]); 10]);
    assert_eq!(
        World::new(&copies).err().expect("accepted").field,
        "blocks[1]"
    );
}

#[test]
fn blocks_meeting_edge_to_edge_are_accepted_and_start_at_rest_density() {
    let def = scene(vec![
        block([0.0, 0.0], [0.4, 0.2]),
        block([0.0, 0.2], [0.2, 0.4]),
        block([0.4, 0.0], [0.6, 0.1]),
    ]);
    let w = World::new(&def).unwrap();
    let (rho0, f) = (def.fluid.rest_density, w.fluid());
    let max = f.rho.iter().fold(0.0f32, |a, &r| a.max(r));
    assert!(max <= 1.001 * rho0, "max density {max}");
}
