//! Polygon blocks (`SceneDef::polygon_blocks`): liquid at rest in any
//! outline, e.g. a tank released from a sloped surface.

mod common;

use rill::geometry::point_in_polygon;
use rill::{BlockDef, ContainerDef, PolygonBlockDef, SceneDef, ShapeDef, Vec2, World};

/// A tank 0.4 m wide and 0.4 m high, its floor at y = 0, x in [−0.2, 0.2].
fn tank(dx: f32) -> SceneDef {
    let mut d = SceneDef::default();
    d.fluid.spacing = dx;
    d.containers = vec![ContainerDef {
        shape: Some(ShapeDef::Rect {
            width: 0.4,
            height: 0.4,
        }),
        position: [0.0, 0.2],
        ..ContainerDef::default()
    }];
    d
}

/// Liquid from wall to wall with a sloped surface: 0.18 m deep at the left
/// wall, 0.12 m at the right.
fn sloped() -> PolygonBlockDef {
    PolygonBlockDef {
        vertices: vec![[-0.2, 0.0], [0.2, 0.0], [0.2, 0.12], [-0.2, 0.18]],
    }
}

#[test]
fn a_sloped_surface_holds_its_area() {
    // The trapezoid's area is width × mean depth = 0.4 × 0.15 = 0.06 m²;
    // the block holds it less the quarter spacing it keeps clear along
    // its slanted top, √(0.4² + 0.06²) m long, to a particle (as a fill).
    let dx = 0.005;
    let mut d = tank(dx);
    d.polygon_blocks = vec![sloped()];
    d.validate().unwrap();
    let n = d.initial_particles() as f32;
    let (want, slant) = (0.06f32, (0.4f32 * 0.4 + 0.06 * 0.06).sqrt());
    let area = n * dx * dx;
    assert!(
        area <= want + dx * dx && want - area <= 0.25 * dx * slant + dx * dx,
        "{area} m² against {want} m²"
    );
    let w = World::new(&d).unwrap();
    let outline = sloped().outline();
    let x = &w.fluid().x;
    assert_eq!(x.len() as f32, n);
    assert!(x.iter().all(|&p| point_in_polygon(p, &outline)));
    // On the lattice from the lower-left corner, half a spacing in: no two
    // particles closer than a spacing.
    let on_lattice = |v: f32| ((v / dx - 0.5) - (v / dx - 0.5).round()).abs() < 1e-2;
    assert!(x.iter().all(|p| on_lattice(p.x + 0.2) && on_lattice(p.y)));
    // The surface slopes: the top particle by the left wall is 0.06 m above
    // the one by the right wall, to a spacing.
    let top = |left: bool| {
        x.iter()
            .filter(|p| if left { p.x < -0.19 } else { p.x > 0.19 })
            .map(|p| p.y)
            .fold(f32::MIN, f32::max)
    };
    let rise = top(true) - top(false);
    assert!((rise - 0.06).abs() <= dx, "rise {rise} m");
}

#[test]
fn a_rectangular_polygon_is_the_block() {
    // The same rectangle as a polygon and as a block: the same sites.
    let dx = 0.01;
    let key = |p: &Vec2| ((p.x * 1e5).round() as i64, (p.y * 1e5).round() as i64);
    let block = BlockDef {
        min: [-0.2, 0.0],
        max: [0.1, 0.15],
    };
    let mut want: Vec<(i64, i64)> = block.lattice(dx).map(|p| key(&p)).collect();
    let mut d = tank(dx);
    d.polygon_blocks = vec![PolygonBlockDef {
        vertices: vec![[-0.2, 0.0], [0.1, 0.0], [0.1, 0.15], [-0.2, 0.15]],
    }];
    d.validate().unwrap();
    let mut got: Vec<(i64, i64)> = d.polygon_sites().iter().map(key).collect();
    want.sort_unstable();
    got.sort_unstable();
    assert_eq!(got, want);
    assert_eq!(d.initial_particles(), 30 * 15);
}

#[test]
fn a_sloped_surface_released_sloshes_and_stays_in_the_tank() {
    // Linear theory for the first mode of this tank (L = 0.4 m, h =
    // 0.15 m): ω² = g k tanh(k h), k = π/L, a period of 0.79 s. Half a
    // period after release the surface has swung over: the side released
    // high (0.18 m) is below the mean level of 0.15 m and the other side
    // (0.12 m) above it.
    let dx = 0.01;
    let mut d = tank(dx);
    d.polygon_blocks = vec![sloped()];
    let mut w = World::new(&d).unwrap();
    let n = w.particle_count();
    for _ in 0..24 {
        w.step_frame();
    }
    assert_eq!(w.particle_count(), n);
    let c = &w.containers()[0];
    let x = &w.fluid().x;
    assert!(x.iter().all(|&p| c.contains(p)));
    let top = |left: bool| {
        x.iter()
            .filter(|p| if left { p.x < -0.15 } else { p.x > 0.15 })
            .map(|p| p.y)
            .fold(f32::MIN, f32::max)
    };
    let (left, right) = (top(true), top(false));
    assert!(
        left < 0.15 && right > 0.15,
        "tops at {left} m (left) and {right} m (right) after 0.4 s"
    );
}

#[test]
fn bad_polygon_blocks_are_refused_with_the_field() {
    let mut base = tank(0.01);
    base.polygon_blocks = vec![sloped()];
    base.validate().unwrap();
    let refused = |f: &dyn Fn(&mut SceneDef)| {
        let mut d = base.clone();
        f(&mut d);
        d.validate().unwrap_err()
    };
    let set = |v: Vec<[f32; 2]>| move |d: &mut SceneDef| d.polygon_blocks[0].vertices = v.clone();
    let e = refused(&set(vec![[-0.1, 0.0], [0.1, 0.0]]));
    assert_eq!(e.field, "polygon_blocks[0].vertices");
    assert!(e.message.contains("3 to 1024"), "{e}");
    let e = refused(&set(vec![[-0.1, 0.0], [f32::NAN, 0.0], [0.0, 0.1]]));
    assert_eq!(e.field, "polygon_blocks[0].vertices[1][0]");
    // A bow tie.
    let e = refused(&set(vec![[-0.1, 0.0], [0.1, 0.1], [0.1, 0.0], [-0.1, 0.1]]));
    assert_eq!(e.field, "polygon_blocks[0].vertices");
    assert!(e.message.contains("self-intersects"), "{e}");
    // Smaller than a particle.
    let e = refused(&set(vec![[0.0, 0.0], [0.004, 0.0], [0.0, 0.004]]));
    assert!(e.message.contains("holds no particle"), "{e}");
    // Out through the right wall.
    let e = refused(&set(vec![[0.1, 0.0], [0.3, 0.0], [0.3, 0.1], [0.1, 0.1]]));
    assert!(e.message.contains("outside every closed container"), "{e}");
    // Over a block, over another polygon block.
    let e = refused(&|d| {
        d.blocks = vec![BlockDef {
            min: [0.0, 0.0],
            max: [0.1, 0.05],
        }]
    });
    assert_eq!(e.field, "polygon_blocks[0]");
    assert!(e.message.contains("overlaps blocks[0]"), "{e}");
    let e = refused(&|d| {
        d.polygon_blocks.push(PolygonBlockDef {
            vertices: vec![[-0.05, 0.05], [0.05, 0.05], [0.0, 0.1]],
        })
    });
    assert_eq!(e.field, "polygon_blocks[1]");
    assert!(e.message.contains("overlaps polygon_blocks[0]"), "{e}");
    // A small triangle first, then the sloped block around it: the small
    // one holds a site, none of the big one's sites may fall inside it,
    // but its corners lie well inside the big one.
    let mut d = base.clone();
    d.polygon_blocks = vec![
        PolygonBlockDef {
            vertices: vec![[0.0, 0.05], [0.02, 0.05], [0.0, 0.07]],
        },
        sloped(),
    ];
    let e = d.validate().unwrap_err();
    assert_eq!(e.field, "polygon_blocks[1]");
    assert!(e.message.contains("overlaps polygon_blocks[0]"), "{e}");
    // Liquid on top of the sloped block, meeting it along its surface: fine.
    let mut d = base.clone();
    d.polygon_blocks.push(PolygonBlockDef {
        vertices: vec![[-0.2, 0.18], [0.2, 0.12], [0.2, 0.2], [-0.2, 0.2]],
    });
    d.validate().unwrap();
    // Beyond the particle cap.
    let e = refused(&|d| d.max_particles = Some(100));
    assert_eq!(e.field, "max_particles");
}

#[test]
fn the_sloshing_scene_is_a_tank_half_full() {
    // scenes/sloshing.json: a 1 m tank released from a sloped surface,
    // 0.5 m deep on average: 0.5 m² of liquid, less the quarter spacing
    // kept clear along the 1 m slanted top, to a particle.
    let d = common::scene("sloshing.json");
    d.validate().unwrap();
    let dx = d.fluid.spacing;
    let area = d.initial_particles() as f32 * dx * dx;
    assert!(
        area <= 0.5 + dx * dx && 0.5 - area <= 0.25 * dx * 1.0008 + dx * dx,
        "{area} m²"
    );
}
