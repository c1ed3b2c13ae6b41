//! Containers: presets, tilting and scaling walls that never leak, outlets.

use rill::{measure, BlockDef, ContainerDef, SceneDef, ShapeDef, SolverMethod, World};

/// A rect tank 0.3 m × 0.4 m (local frame centred on its middle) at the
/// origin, filled with `depth` m of liquid at rest.
fn tank(dx: f32, depth: f32, method: SolverMethod) -> SceneDef {
    let mut def = SceneDef::default();
    def.fluid.spacing = dx;
    def.solver.method = method;
    def.containers.push(ContainerDef::preset(
        ShapeDef::Rect {
            width: 0.3,
            height: 0.4,
        },
        [0.0, 0.0],
    ));
    def.blocks.push(BlockDef {
        min: [-0.15, -0.2],
        max: [0.15, -0.2 + depth],
    });
    def
}

fn all_finite(w: &World) -> bool {
    w.fluid().x.iter().all(|p| p.is_finite()) && w.fluid().v.iter().all(|v| v.is_finite())
}

#[test]
fn fast_tilt_of_a_full_tank_leaks_nothing() {
    for method in [SolverMethod::Dfsph, SolverMethod::Wcsph] {
        // 0.3 m × 0.3 m of liquid in a 0.3 m × 0.4 m tank at dx = 1 cm:
        // 900 particles, 75 % full; tilted at 360°/s (the wall at the
        // corners moves at 1.6 m/s) to +90°, then −90°, then back.
        let mut def = tank(0.01, 0.3, method);
        def.containers[0].tilt_rate_deg = 360.0;
        let mut w = World::new(&def).unwrap();
        let n = w.particle_count();
        let mut worst = 0;
        for (target, frames) in [(90.0, 45), (-90.0, 60), (0.0, 60)] {
            w.set_container_pose(0, target, 1.0).unwrap();
            for _ in 0..frames {
                w.step_frame();
                assert!(
                    all_finite(&w),
                    "{method:?}: non-finite state at t = {}",
                    w.time()
                );
                worst = worst.max(measure::particles_outside(&w));
            }
            let angle = w.containers()[0].pose.angle.to_degrees();
            assert!(
                (angle - target).abs() < 1e-3,
                "{method:?}: reached {angle}°, wanted {target}°"
            );
        }
        assert_eq!(worst, 0, "{method:?}: particles escaped");
        assert_eq!(w.particle_count(), n, "{method:?}: particles lost");
    }
}
