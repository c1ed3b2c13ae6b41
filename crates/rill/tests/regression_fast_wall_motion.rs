//! Regression (issue 16): PBF takes a fixed number of substeps per frame,
//! and a container turning at its fastest (720°/s) moved its walls 3.5
//! spacings per substep (0.25 m from the pivot × 12.6 rad/s × 5.6 ms at dx
//! 5 mm), far more than the liquid beside them can follow. A moving wall
//! now limits the substep for every solver to `WALL_STEP` spacings of wall
//! travel (`Sim::stability_limit`). The wall speed here is computed from
//! the definition (ω·r for the rectangle's half-diagonal r), not read
//! from the engine.

use rill::params::WALL_STEP;
use rill::{BlockDef, ContainerDef, SceneDef, ShapeDef, SolverMethod, World};

const DX: f32 = 0.005;
const RATE_DEG: f32 = 720.0;

fn tank(method: SolverMethod) -> World {
    let mut d = SceneDef::default();
    d.fluid.spacing = DX;
    d.solver.method = method;
    d.containers = vec![ContainerDef {
        shape: Some(ShapeDef::Rect {
            width: 0.3,
            height: 0.4,
        }),
        position: [0.0, 0.2],
        tilt_rate_deg: RATE_DEG,
        ..ContainerDef::default()
    }];
    d.blocks = vec![BlockDef {
        min: [-0.15, 0.0],
        max: [0.15, 0.1],
    }];
    World::new(&d).unwrap()
}

#[test]
fn a_fast_tilt_moves_the_walls_at_most_half_a_spacing_per_substep() {
    // Half the diagonal of 0.3 m × 0.4 m: the corners, the fastest points.
    let r = 0.25_f32;
    let omega = RATE_DEG.to_radians();
    for method in [SolverMethod::Pbf, SolverMethod::Dfsph, SolverMethod::Wcsph] {
        let mut w = tank(method);
        for _ in 0..10 {
            w.step_frame();
        }
        let n = w.particle_count();
        w.set_container_pose(0, 60.0, 1.0).unwrap();
        // 60° at 720°/s: 5 frames of turning.
        let mut turning = 0;
        for frame in 0..8 {
            let s = w.step_frame();
            if w.containers()[0].pose.angle.to_degrees() < 59.9 || frame == 0 {
                turning += 1;
                let travel = omega * r * s.dt_max / DX;
                assert!(
                    travel <= WALL_STEP * 1.001,
                    "{method:?}, frame {frame}: the corners moved {travel:.2} spacings in a substep of {:.2} ms ({} substeps)",
                    s.dt_max * 1e3,
                    s.substeps
                );
            }
        }
        assert!(turning >= 4, "{method:?}: the tilt took {turning} frames");
        assert_eq!(w.particle_count(), n, "{method:?}: particles lost");
        assert!(
            w.fluid().x.iter().all(|&p| w.containers()[0].contains(p)),
            "{method:?}: liquid outside the tank"
        );
    }
}
