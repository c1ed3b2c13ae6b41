//! Water in a game whose own rigid-body engine (Box2D, planck.js, rapier)
//! moves the bodies: a crate the game's engine owns, dropped into rill's
//! water. Each frame:
//!
//! 1. rill gets the state the game's engine has for the crate
//!    (`World::set_body_state`) and steps; over its step the crate moves
//!    freely under gravity and the liquid;
//! 2. the game's engine applies the liquid's mean force and torque over
//!    that step (`fluid_force`) with gravity, steps over the same 1/60 s,
//!    and resolves its contacts.
//!
//! The "engine" here is the few lines such engines run for a free body
//! (semi-implicit Euler) with a floor. `cargo run --release -p rill
//! --example other_engine`

use rill::prelude::*;

fn main() -> Result<(), DefError> {
    let mut scene = SceneDef::default();
    scene.fluid.spacing = 0.01; // m between particles
    scene.containers = vec![ContainerDef::rect([-0.5, 0.0], [0.5, 0.6])];
    scene.blocks = vec![BlockDef {
        min: [-0.5, 0.0],
        max: [0.5, 0.25],
    }];
    // A 0.12 m × 0.08 m crate of pine (500 kg/m³), dropped from 0.45 m;
    // the game's engine gives it the same density.
    let (w, h, density) = (0.12, 0.08, 500.0);
    let mut crate_def = BodyDef::boxed(w, h, density, [0.0, 0.45]);
    crate_def.external = true;
    scene.bodies = vec![crate_def];
    let mut world = World::new(&scene)?;

    // The game's engine: mass and moment of inertia per metre of depth.
    let m = density * w * h;
    let inertia = m * (w * w + h * h) / 12.0;
    let mut s = world.bodies()[0].state;
    let dt = 1.0 / 60.0;
    for f in 1..=180 {
        world.set_body_state(0, s)?;
        world.step(dt)?;
        let force = world.bodies()[0].fluid_force;
        // The game's engine steps with the liquid's force and gravity.
        s.velocity += (world.gravity_now() + force.total() * (1.0 / m)) * dt;
        s.omega += force.torque / inertia * dt;
        s.position += s.velocity * dt;
        s.angle += s.omega * dt;
        if s.position.y < 0.5 * h {
            (s.position.y, s.velocity.y) = (0.5 * h, 0.0); // the floor
        }
        if f % 30 == 0 {
            println!(
                "t = {:.2} s: crate at y = {:.3} m, v = {:.3} m/s, liquid's force {:.1} N/m",
                world.time(),
                s.position.y,
                s.velocity.y,
                force.total().y,
            );
        }
    }
    // Pine floats with 50 % of its height under water.
    println!("the weight of the crate: {:.1} N/m", m * 9.81);
    Ok(())
}
