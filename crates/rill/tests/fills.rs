//! Fills (`SceneDef::fills`): a container filled to a level, for any shape.

use rill::measure;
use rill::{BlockDef, ContainerDef, FillDef, SceneDef, ShapeDef, World};

fn scene(shape: ShapeDef, level: f32, dx: f32) -> SceneDef {
    let mut d = SceneDef::default();
    d.fluid.spacing = dx;
    d.containers = vec![ContainerDef {
        shape: Some(shape),
        position: [0.0, 0.2],
        ..ContainerDef::default()
    }];
    d.fills = vec![FillDef {
        container: 0,
        level,
    }];
    d
}

#[test]
fn a_filled_rectangle_is_the_block_from_wall_to_wall() {
    let d = scene(
        ShapeDef::Rect {
            width: 0.3,
            height: 0.4,
        },
        0.15,
        0.01,
    );
    d.validate().unwrap();
    let block = BlockDef {
        min: [-0.15, 0.0],
        max: [0.15, 0.15],
    };
    let mut want: Vec<(i64, i64)> = block
        .lattice(0.01)
        .map(|p| ((p.x * 1e5).round() as i64, (p.y * 1e5).round() as i64))
        .collect();
    let mut got: Vec<(i64, i64)> = d
        .fill_sites()
        .iter()
        .map(|p| ((p.x * 1e5).round() as i64, (p.y * 1e5).round() as i64))
        .collect();
    want.sort_unstable();
    got.sort_unstable();
    assert_eq!(got, want);
    assert_eq!(d.initial_particles(), 30 * 15);
}

#[test]
fn a_filled_cone_holds_its_cross_section_below_the_level() {
    // A cone 0.3 m across the top, 0.1 m across the bottom, 0.4 m high,
    // filled to h = 0.2 m: the trapezoid under the level has the area
    // h·(b + (b + (t − b)·h/H))/2 = 0.2·(0.1 + 0.2)/2 = 0.03 m², and the
    // fill holds it less the quarter spacing it keeps clear along each
    // slanted wall (2·√(0.05² + 0.2²) m of them), to a particle.
    let dx = 0.004;
    let d = scene(
        ShapeDef::Cone {
            top_width: 0.3,
            bottom_width: 0.1,
            height: 0.4,
            opening: 0.0,
        },
        0.2,
        dx,
    );
    d.validate().unwrap();
    let area = d.initial_particles() as f32 * dx * dx;
    let want = 0.03;
    let slant = 2.0 * (0.05f32 * 0.05 + 0.2 * 0.2).sqrt();
    assert!(
        area <= want + dx * dx && want - area <= 0.25 * dx * slant + dx * dx,
        "{area} m² against {want} m²"
    );
    // Every particle inside the cone, none above the level.
    let w = World::new(&d).unwrap();
    let c = &w.containers()[0];
    assert!(w.fluid().x.iter().all(|&p| c.contains(p) && p.y < 0.2));
}

#[test]
fn a_filled_round_bottom_settles_at_its_level() {
    // The cells along the curved bottom leave gaps of up to a cell, which
    // close as the liquid settles: the level it settles at is the asked
    // one, to a spacing (the surface layers settle a third of one low).
    let dx = 0.01;
    let mut d = scene(
        ShapeDef::Cylinder {
            width: 0.3,
            height: 0.4,
            round_bottom: true,
        },
        0.15,
        dx,
    );
    d.gravity_ramp = 0.5;
    let mut w = World::new(&d).unwrap();
    let n = w.particle_count();
    for _ in 0..180 {
        w.step_frame();
    }
    assert_eq!(w.particle_count(), n);
    let body = measure::main_body(&w, 2.0 * dx);
    let level = measure::fill_level(&w, 0, &body).unwrap();
    assert!(
        (level - 0.15).abs() < dx,
        "settled at {level} m against 0.15 m"
    );
}

#[test]
fn bad_fills_are_refused_with_the_field() {
    let base = scene(
        ShapeDef::Rect {
            width: 0.3,
            height: 0.4,
        },
        0.15,
        0.01,
    );
    let field = |f: &dyn Fn(&mut SceneDef)| {
        let mut d = base.clone();
        f(&mut d);
        d.validate().unwrap_err()
    };
    assert_eq!(
        field(&|d| d.fills[0].container = 3).field,
        "fills[0].container"
    );
    assert_eq!(
        field(&|d| d.fills[0].level = f32::NAN).field,
        "fills[0].level"
    );
    assert_eq!(field(&|d| d.fills[0].level = 0.5).field, "fills[0].level");
    assert_eq!(field(&|d| d.fills[0].level = 0.004).field, "fills[0].level");
    let e = field(&|d| {
        d.blocks = vec![BlockDef {
            min: [-0.15, 0.0],
            max: [0.0, 0.1],
        }]
    });
    assert_eq!(e.field, "fills[0]");
    assert!(e.message.contains("overlaps blocks[0]"), "{e}");
    let e = field(&|d| {
        d.fills.push(FillDef {
            container: 0,
            level: 0.1,
        })
    });
    assert!(e.message.contains("overlaps fills[0]"), "{e}");
    let e = field(&|d| d.containers[0].closed = false);
    assert_eq!(e.field, "fills[0].container");
}
