//! A minimal game loop: a tank of water with a wooden crate dropped into
//! it, stepped at 60 frames per second, printing what a game would draw
//! (the particles) and read (the crate's pose, the water's level).
//!
//! `cargo run --release -p rill --example game_loop`

use rill::measure;
use rill::prelude::*;

fn main() -> Result<(), DefError> {
    let mut scene = SceneDef::default();
    scene.fluid.spacing = 0.01; // m between particles
    scene.containers = vec![ContainerDef::rect([-0.5, 0.0], [0.5, 0.6])];
    scene.blocks = vec![BlockDef {
        min: [-0.5, 0.0],
        max: [0.5, 0.25],
    }];
    // A 0.12 m × 0.08 m crate of pine (500 kg/m³), dropped from 0.45 m.
    scene.bodies = vec![BodyDef::boxed(0.12, 0.08, 500.0, [0.0, 0.45])];
    let mut world = World::new(&scene)?;

    let frame = 1.0 / 60.0; // s: the game's frame
    for f in 1..=180 {
        let stats = world.step(frame)?;
        // Each frame a game would draw `world.fluid().x` (m) here, e.g. as
        // metaballs, and the crate at its pose.
        if f % 30 == 0 {
            let crate_ = measure::bodies::readout(&world, 0).expect("one body");
            let body = measure::main_body(&world, 2.0 * scene.fluid.spacing);
            let level = measure::fill_level(&world, 0, &body).unwrap_or(0.0);
            println!(
                "t = {:.2} s: {} particles, level {:.3} m, crate at ({:.3}, {:.3}) m, {:.0} % under water, {} substeps",
                world.time(),
                world.fluid().x.len(),
                level,
                crate_.position.x,
                crate_.position.y,
                100.0 * crate_.submerged_fraction,
                stats.substeps
            );
        }
    }
    Ok(())
}
