//! Dragging bodies (the app's pointer): a dragged body reaches its target
//! in bounded time and is held there, cannot be pulled through a wall,
//! lets no liquid into it when pushed under, is thrown with the velocity
//! it has when let go; bad input is refused with the field named; the
//! same drag gives the same result twice.

use rill::math::Vec2;
use rill::{BlockDef, BodyDef, ContainerDef, SceneDef, SolverMethod, World};

const DX: f32 = 0.01;
/// Tank 0.6 m × 0.4 m, water 0.15 m deep.
const WIDTH: f32 = 0.6;
const DEPTH: f32 = 0.15;

fn world_with_box(density: f32, at: [f32; 2]) -> World {
    let mut def = SceneDef::default();
    def.fluid.spacing = DX;
    def.solver.method = SolverMethod::Dfsph;
    def.containers
        .push(ContainerDef::rect([0.0, 0.0], [WIDTH, 0.4]));
    def.blocks.push(BlockDef {
        min: [0.0, 0.0],
        max: [WIDTH, DEPTH],
    });
    let mut w = World::new(&def).unwrap();
    // Dropped in while running, as the app does.
    w.add_body(BodyDef::boxed(0.08, 0.04, density, at)).unwrap();
    w
}

fn liquid_inside(w: &World) -> usize {
    w.fluid()
        .x
        .iter()
        .filter(|&&p| w.bodies().iter().any(|b| b.contains(p)))
        .count()
}

fn speed(w: &World) -> f32 {
    w.bodies()[0].state.velocity.length()
}

#[test]
fn a_dragged_body_reaches_its_target_and_is_held_there() {
    // A wood box in the air over the water, grabbed at its centre and
    // pulled 0.27 m across and up.
    let mut w = world_with_box(600.0, [0.15, 0.25]);
    let target = Vec2::new(0.42, 0.3);
    w.drag_body(0, Vec2::ZERO, target).unwrap();
    let mut reached = None;
    let mut worst_after = 0.0f32;
    let mut fastest = 0.0f32;
    while w.time() < 1.5 {
        w.step_frame();
        assert_eq!(liquid_inside(&w), 0, "liquid inside at t = {}", w.time());
        let d = (w.bodies()[0].state.position - target).length();
        fastest = fastest.max(speed(&w));
        if reached.is_none() && d < 0.02 {
            reached = Some(w.time());
        }
        if reached.is_some() {
            worst_after = worst_after.max(d);
        }
    }
    let t = reached.expect("never came within 2 cm of the target");
    eprintln!(
        "dragged 0.27 m: within 2 cm after {t:.3} s, then at most {:.4} m off; top speed {fastest:.2} m/s",
        worst_after
    );
    // A 5 Hz critically damped spring: a few tenths of a second.
    assert!(t < 0.6, "took {t} s");
    // Held: the sag under gravity is g/ω² ≈ 1 cm.
    assert!(worst_after < 0.02, "drifted {worst_after} m off");
    // Capped force: no absurd speed on the way.
    assert!(fastest < 3.0, "top speed {fastest} m/s");
}

#[test]
fn a_body_pulled_at_a_wall_stays_inside() {
    // The target is 0.2 m beyond the right wall: the box is pressed
    // against the wall, never through it.
    let mut w = world_with_box(2700.0, [0.3, 0.3]);
    w.drag_body(0, Vec2::new(0.02, 0.0), Vec2::new(WIDTH + 0.2, 0.3))
        .unwrap();
    let mut right = f32::MIN;
    while w.time() < 1.5 {
        w.step_frame();
        assert_eq!(liquid_inside(&w), 0);
        let x = w.bodies()[0]
            .world_outline()
            .iter()
            .map(|p| p.x)
            .fold(f32::MIN, f32::max);
        right = right.max(x);
    }
    eprintln!("pulled at the wall: right edge reached x = {right:.4} m (wall at {WIDTH} m)");
    assert!(right <= WIDTH + 0.5 * DX, "right edge at {right} m");
    // And it did get there: the pull is not too weak to cross the tank.
    assert!(right > WIDTH - 0.5 * DX, "right edge only at {right} m");
}

#[test]
fn a_body_pushed_under_lets_no_liquid_in() {
    // A wood box floats; the drag pushes it to the bottom of the tank
    // against its buoyancy (1000/600 − 1 = 0.67 g net up, under the cap).
    let mut w = world_with_box(600.0, [0.3, 0.2]);
    while w.time() < 0.5 {
        w.step_frame();
    }
    let target = Vec2::new(0.3, 0.05);
    w.drag_body(0, Vec2::ZERO, target).unwrap();
    let mut inside = 0;
    let mut lowest = f32::MAX;
    while w.time() < 2.5 {
        w.step_frame();
        inside = inside.max(liquid_inside(&w));
        lowest = lowest.min(w.bodies()[0].state.position.y);
    }
    eprintln!("pushed under: centre down to y = {lowest:.4} m (target 0.05 m), most particles inside {inside}");
    assert_eq!(inside, 0);
    assert!(lowest < target.y + 0.03, "only down to {lowest} m");
    // Let go, it comes back up and floats.
    w.release_body(0).unwrap();
    while w.time() < 4.5 {
        w.step_frame();
        assert_eq!(liquid_inside(&w), 0);
    }
    let y = w.bodies()[0].state.position.y;
    eprintln!("released: floats at y = {y:.4} m");
    assert!(y > DEPTH - 0.04, "did not come back up: y = {y}");
}

#[test]
fn a_released_body_keeps_its_velocity() {
    // The target sweeps right at 1 m/s for 0.4 s, then the box is let go
    // in mid-air: it flies on to the right.
    let mut w = world_with_box(600.0, [0.1, 0.3]);
    let dt = 1.0 / 60.0;
    for f in 0..24 {
        let t = (f + 1) as f32 * dt;
        w.drag_body(0, Vec2::ZERO, Vec2::new(0.1 + t, 0.3)).unwrap();
        w.step(dt).unwrap();
    }
    let v0 = w.bodies()[0].state.velocity;
    w.release_body(0).unwrap();
    assert!(w.bodies()[0].drag.is_none());
    w.step(dt).unwrap();
    let v1 = w.bodies()[0].state.velocity;
    eprintln!(
        "thrown: v = ({:.3}, {:.3}) m/s at release, ({:.3}, {:.3}) one frame later",
        v0.x, v0.y, v1.x, v1.y
    );
    assert!(v0.x > 0.7 && v0.x < 1.3, "vx at release {}", v0.x);
    // One free frame: the same horizontal velocity, falling.
    assert!((v1.x - v0.x).abs() < 0.05, "vx {} → {}", v0.x, v1.x);
    assert!(v1.y < v0.y, "not falling: vy {} → {}", v0.y, v1.y);
}

#[test]
fn bad_drags_are_refused_with_the_field_named() {
    let mut w = world_with_box(600.0, [0.3, 0.3]);
    let msg = |e: rill::DefError| e.to_string();
    let e = w.drag_body(1, Vec2::ZERO, Vec2::new(0.3, 0.3)).unwrap_err();
    assert_eq!(e.field, "bodies[1]", "{}", msg(e.clone()));
    let e = w
        .drag_body(0, Vec2::new(f32::NAN, 0.0), Vec2::new(0.3, 0.3))
        .unwrap_err();
    assert_eq!(e.field, "bodies[0].drag.grab_local.x", "{}", msg(e.clone()));
    let e = w
        .drag_body(0, Vec2::ZERO, Vec2::new(0.3, f32::INFINITY))
        .unwrap_err();
    assert_eq!(e.field, "bodies[0].drag.target.y", "{}", msg(e.clone()));
    // Off the body: a corner is 0.045 m from the centre of a 0.08 × 0.04 box.
    let e = w
        .drag_body(0, Vec2::new(0.04, 0.03), Vec2::new(0.3, 0.3))
        .unwrap_err();
    assert_eq!(e.field, "bodies[0].drag.grab_local", "{}", msg(e.clone()));
    assert!(
        w.bodies()[0].drag.is_none(),
        "a refused drag changes nothing"
    );
    assert_eq!(w.release_body(7).unwrap_err().field, "bodies[7]");
}

#[test]
fn bodies_can_be_cleared_and_dropped_again() {
    let mut w = world_with_box(600.0, [0.3, 0.3]);
    w.add_body(BodyDef::boxed(0.05, 0.05, 2700.0, [0.1, 0.3]))
        .unwrap();
    for _ in 0..10 {
        w.step_frame();
    }
    w.clear_bodies();
    assert!(w.bodies().is_empty());
    for _ in 0..10 {
        w.step_frame();
    }
    // Where the old ones were: nothing in the way.
    assert_eq!(
        w.add_body(BodyDef::boxed(0.08, 0.04, 920.0, [0.3, 0.3]))
            .unwrap(),
        0
    );
    for _ in 0..30 {
        w.step_frame();
    }
    assert_eq!(liquid_inside(&w), 0);
    assert!(w.fluid().x.iter().all(|p| p.y > -DX));
}

#[test]
fn the_same_drag_gives_the_same_result() {
    let run = || {
        let mut w = world_with_box(920.0, [0.2, 0.3]);
        for f in 0..60 {
            let s = f as f32 / 60.0;
            w.drag_body(
                0,
                Vec2::new(0.02, 0.01),
                Vec2::new(0.2 + 0.2 * s, 0.3 - 0.2 * s),
            )
            .unwrap();
            w.step_frame();
        }
        w.release_body(0).unwrap();
        for _ in 0..20 {
            w.step_frame();
        }
        w.bodies()[0].state
    };
    assert_eq!(run(), run());
}
