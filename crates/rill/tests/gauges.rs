//! Wave gauges (`SceneDef::gauges`, `measure::surface_height`): the
//! free-surface height at fixed x positions.

use rill::measure;
use rill::{BlockDef, ContainerDef, SceneDef, SolverMethod, World};

fn tank(width: f32, block: BlockDef, dx: f32) -> World {
    let d = SceneDef {
        fluid: rill::FluidDef {
            spacing: dx,
            ..Default::default()
        },
        gravity_ramp: 0.5,
        containers: vec![ContainerDef {
            outline: vec![[0.0, 0.0], [width, 0.0], [width, 0.5], [0.0, 0.5]],
            ..ContainerDef::default()
        }],
        blocks: vec![block],
        gauges: vec![0.05, 0.25, 0.45, 0.75],
        ..SceneDef::default()
    };
    World::new(&d).unwrap()
}

fn heights(w: &World) -> Vec<Option<f32>> {
    let body = measure::main_body(w, 2.0 * w.params().spacing);
    w.def()
        .gauges
        .iter()
        .map(|&x| measure::surface_height(w, &body, x))
        .collect()
}

#[test]
fn at_the_start_the_gauges_read_the_blocks_top() {
    // A 0.3 m × 0.2 m block on the lattice: particle centres up to
    // 0.2 − dx/2, so the surface is at 0.2 m; nothing beyond x = 0.3 m.
    let w = tank(
        1.0,
        BlockDef {
            min: [0.0, 0.0],
            max: [0.3, 0.2],
        },
        0.01,
    );
    let h = heights(&w);
    for (k, y) in h[..2].iter().enumerate() {
        let y = y.unwrap();
        assert!((y - 0.2).abs() < 1e-5, "gauge {k}: {y} m");
    }
    assert_eq!(&h[2..], &[None, None]);
}

#[test]
fn a_settled_liquid_is_level_at_its_volume_over_the_width() {
    // 0.25 m × 0.2 m of water released in a 0.5 m tank: at rest its free
    // surface is level (hydrostatics) at area ÷ width = 0.1 m.
    let dx = 0.01;
    let mut w = tank(
        0.5,
        BlockDef {
            min: [0.0, 0.0],
            max: [0.25, 0.2],
        },
        dx,
    );
    assert_eq!(w.def().solver.method, SolverMethod::Dfsph);
    // 15 s: the sloshing left by the release (first mode, period 1.07 s
    // from ω² = gk·tanh(kh)) has died down to millimetres.
    for _ in 0..900 {
        w.step_frame();
    }
    let h = heights(&w);
    let level = 0.25 * 0.2 / 0.5;
    for (k, y) in h[..3].iter().enumerate() {
        let y = y.unwrap();
        // Half a spacing: the surface layers settle about a third of a
        // spacing below the lattice's top (README, fill level; here 0.35).
        assert!(
            (y - level).abs() < 0.5 * dx,
            "gauge {k}: {y} m against {level} m"
        );
    }
    assert_eq!(h[3], None, "x = 0.75 m is outside the tank");
    assert!(
        (h[0].unwrap() - h[2].unwrap()).abs() < 0.1 * dx,
        "not level: {h:?}"
    );
}

#[test]
fn bad_gauges_are_refused_with_the_field() {
    let mut d = SceneDef {
        containers: vec![ContainerDef {
            outline: vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]],
            ..ContainerDef::default()
        }],
        ..SceneDef::default()
    };
    d.gauges = vec![0.5, f32::NAN];
    assert_eq!(d.validate().unwrap_err().field, "gauges[1]");
    d.gauges = vec![2e4];
    assert_eq!(d.validate().unwrap_err().field, "gauges[0]");
    d.gauges = vec![0.5; 257];
    let e = d.validate().unwrap_err();
    assert_eq!(e.field, "gauges");
    assert!(e.message.contains("at most 256"), "{e}");
}
