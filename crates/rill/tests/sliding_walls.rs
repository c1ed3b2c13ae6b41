//! Sliding walls (`containers[].sliding_walls`): what the scene accepts,
//! and that the wall particles carry the velocity while the outline stays.

use rill::{ContainerDef, SceneDef, ShapeDef, SlidingWallDef, World};

fn scene(walls: Vec<SlidingWallDef>) -> SceneDef {
    let mut d = SceneDef::default();
    d.fluid.spacing = 0.01;
    d.containers = vec![ContainerDef {
        sliding_walls: walls,
        ..ContainerDef::rect([0.0, 0.0], [0.4, 0.2])
    }];
    d.blocks = vec![rill::BlockDef {
        min: [0.0, 0.0],
        max: [0.4, 0.1],
    }];
    d
}

fn error(d: &SceneDef) -> String {
    match World::new(d) {
        Ok(_) => panic!("accepted"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn the_floor_slides_and_the_other_walls_stand() {
    // Edge 0 runs from (0, 0) to (0.4, 0): the floor, sliding in +x.
    let d = scene(vec![SlidingWallDef {
        edge: 0,
        speed: 0.3,
    }]);
    let w = World::new(&d).unwrap();
    let b = w.boundary();
    let (mut floor, mut rest) = (0, 0);
    for (x, v) in b.x.iter().zip(&b.v) {
        // Floor particles lie below y = 0, clear of the side walls' bands.
        if x.y < 0.0 && x.x > 0.05 && x.x < 0.35 {
            assert_eq!((v.x, v.y), (0.3, 0.0), "floor particle at {x:?}");
            floor += 1;
        } else if x.y > 0.0 {
            // Side walls and lid (corner particles of the floor are
            // equidistant from two edges and go with the sliding one).
            assert_eq!((v.x, v.y), (0.0, 0.0), "wall particle at {x:?}");
            rest += 1;
        }
    }
    assert!(floor > 50 && rest > 50, "floor {floor}, others {rest}");
    // The outline does not move.
    let w2 = {
        let mut w = World::new(&d).unwrap();
        for _ in 0..10 {
            w.step_frame();
        }
        w
    };
    assert_eq!(
        w2.containers()[0].world_outline(),
        w.containers()[0].world_outline()
    );
}

#[test]
fn a_tilted_container_turns_its_slide() {
    let mut d = scene(vec![SlidingWallDef {
        edge: 0,
        speed: 1.0,
    }]);
    d.containers[0].tilt_deg = 90.0;
    d.containers[0].position = [0.0, 0.0];
    d.blocks[0] = rill::BlockDef {
        min: [-0.09, 0.01],
        max: [-0.01, 0.39],
    };
    let w = World::new(&d).unwrap();
    let b = w.boundary();
    // The floor, turned by 90°, is the wall at x > 0, sliding in +y.
    let turned: Vec<_> =
        b.x.iter()
            .zip(&b.v)
            .filter(|(x, _)| x.x > 0.0 && x.y > 0.05 && x.y < 0.35)
            .collect();
    assert!(turned.len() > 50);
    for (x, v) in turned {
        assert!(v.x.abs() < 1e-6 && (v.y - 1.0).abs() < 1e-6, "{x:?}: {v:?}");
    }
}

#[test]
fn bad_sliding_walls_are_refused_with_their_field() {
    let one = |edge, speed| vec![SlidingWallDef { edge, speed }];
    let e = error(&scene(one(4, 0.1)));
    assert!(
        e.contains("containers[0].sliding_walls[0].edge") && e.contains("4 edges"),
        "{e}"
    );
    let e = error(&scene(one(0, f32::NAN)));
    assert!(e.contains("containers[0].sliding_walls[0].speed"), "{e}");
    let e = error(&scene(one(0, 51.0)));
    assert!(e.contains("containers[0].sliding_walls[0].speed"), "{e}");
    let e = error(&scene(vec![
        SlidingWallDef {
            edge: 1,
            speed: 0.1,
        },
        SlidingWallDef {
            edge: 1,
            speed: 0.2,
        },
    ]));
    assert!(
        e.contains("containers[0].sliding_walls[1].edge") && e.contains("twice"),
        "{e}"
    );
    let mut d = scene(one(0, 0.1));
    d.containers[0] = ContainerDef {
        sliding_walls: one(0, 0.1),
        ..ContainerDef::preset(
            ShapeDef::Rect {
                width: 0.4,
                height: 0.2,
            },
            [0.2, 0.1],
        )
    };
    let e = error(&d);
    assert!(
        e.contains("containers[0].sliding_walls") && e.contains("outline"),
        "{e}"
    );
}
