//! Containers: presets, tilting and scaling walls that never leak, outlets.

use rill::{measure, BlockDef, ContainerDef, OutletDef, SceneDef, ShapeDef, SolverMethod, World};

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

/// Height above the lowest vertex at which the area below is `area`.
fn level_for_area(poly: &[rill::Vec2], area: f32) -> f32 {
    let floor = poly.iter().map(|p| p.y).fold(f32::MAX, f32::min);
    let (mut lo, mut hi) = (floor, poly.iter().map(|p| p.y).fold(f32::MIN, f32::max));
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if rill::geometry::area_below(poly, mid) < area {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi) - floor
}

fn all_finite(w: &World) -> bool {
    w.fluid().x.iter().all(|p| p.is_finite()) && w.fluid().v.iter().all(|v| v.is_finite())
}

#[test]
fn fast_tilt_of_a_full_tank_leaks_nothing() {
    for method in [SolverMethod::Dfsph, SolverMethod::Wcsph, SolverMethod::Pbf] {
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

#[test]
fn every_preset_holds_its_liquid() {
    let shapes = [
        ShapeDef::Rect {
            width: 0.3,
            height: 0.3,
        },
        ShapeDef::Cylinder {
            width: 0.3,
            height: 0.3,
            round_bottom: true,
        },
        ShapeDef::Cone {
            top_width: 0.4,
            bottom_width: 0.1,
            height: 0.3,
            opening: 0.0,
        },
        ShapeDef::Ramp {
            width: 0.4,
            height: 0.3,
            length: 0.2,
            angle_deg: 30.0,
        },
    ];
    for shape in shapes {
        let mut def = SceneDef::default();
        def.fluid.spacing = 0.01;
        def.solver.method = SolverMethod::Dfsph;
        def.containers
            .push(ContainerDef::preset(shape.clone(), [0.0, 0.15]));
        def.emitters.push(rill::EmitterDef {
            position: [0.0, 0.25],
            direction: [0.0, -1.0],
            width: 0.05,
            speed: 1.0,
            rate: 200.0,
            total: None,
        });
        def.max_particles = Some(300);
        let mut w = World::new(&def).unwrap_or_else(|e| panic!("{shape:?}: {e}"));
        for _ in 0..150 {
            w.step_frame();
            assert!(all_finite(&w), "{shape:?}");
            assert_eq!(measure::particles_outside(&w), 0, "{shape:?} leaked");
        }
        assert_eq!(w.particle_count(), 300, "{shape:?}: the pour stops at max");
        // The level is where the container's cross-section below it holds
        // the poured area (300 dx²), within 0.2 spacings (1.5 while the
        // level was read from the top particle; measured now: 0.3 mm at
        // most, in the round-bottomed cylinder).
        let body = measure::main_body(&w, 0.02);
        let level = measure::fill_level(&w, 0, &body).unwrap();
        let outline = w.containers()[0].world_outline();
        let expected = level_for_area(&outline, 300.0 * 0.01 * 0.01);
        eprintln!("{shape:?}: fill level {level:.4} m, from geometry {expected:.4} m");
        assert!(
            (level - expected).abs() <= 0.002,
            "{shape:?}: level {level} m, geometry says {expected} m"
        );
    }
}

#[test]
fn scaling_while_running_keeps_the_liquid_in() {
    let mut def = tank(0.01, 0.15, SolverMethod::Dfsph);
    def.containers[0].tilt_rate_deg = 180.0;
    let mut w = World::new(&def).unwrap();
    let n = w.particle_count();
    // Grow by 40 % while tilting, then shrink to 0.8.
    w.set_container_pose(0, 30.0, 1.4).unwrap();
    for _ in 0..60 {
        w.step_frame();
        assert_eq!(measure::particles_outside(&w), 0);
    }
    assert!((w.containers()[0].pose.scale - 1.4).abs() < 1e-4);
    w.set_container_pose(0, 0.0, 0.8).unwrap();
    for _ in 0..90 {
        w.step_frame();
        assert!(all_finite(&w));
        assert_eq!(measure::particles_outside(&w), 0);
    }
    assert!((w.containers()[0].pose.scale - 0.8).abs() < 1e-4);
    assert_eq!(w.particle_count(), n);
    // 0.045 m² of liquid does not fit in 0.3·0.4·0.6² = 0.043 m².
    let e = w.set_container_pose(0, 0.0, 0.6).unwrap_err();
    assert_eq!(e.field, "containers[0].scale", "{e}");
    assert!(
        (w.containers()[0].target.scale - 0.8).abs() < 1e-6,
        "a refused pose changes nothing"
    );
}

#[test]
fn an_outlet_drains_only_while_open() {
    let mut def = tank(0.01, 0.2, SolverMethod::Dfsph);
    def.containers[0].outlets.push(OutletDef {
        at: [0.0, -0.2],
        width: 0.05,
        open: false,
    });
    let mut w = World::new(&def).unwrap();
    let n = w.particle_count();
    for _ in 0..30 {
        w.step_frame();
    }
    assert_eq!(w.flow().removed, 0, "a closed outlet is a wall");
    assert_eq!(measure::particles_outside(&w), 0);
    w.set_outlet(0, 0, true, 0.05).unwrap();
    for _ in 0..30 {
        w.step_frame();
    }
    let out = w.flow();
    assert!(out.removed > 50 && out.outflow > 0.0, "{out:?}");
    assert_eq!(
        w.particle_count() as u64 + out.removed,
        n as u64,
        "removed particles are counted"
    );
    w.set_outlet(0, 0, false, 0.05).unwrap();
    for _ in 0..30 {
        w.step_frame();
    }
    let after = w.flow().removed;
    for _ in 0..30 {
        w.step_frame();
    }
    assert_eq!(
        w.flow().removed,
        after,
        "closing the outlet stops the outflow"
    );
}

#[test]
fn a_cone_with_an_opening_is_a_funnel() {
    let mut def = SceneDef::default();
    def.fluid.spacing = 0.005;
    def.solver.method = SolverMethod::Dfsph;
    def.containers.push(ContainerDef::preset(
        ShapeDef::Cone {
            top_width: 0.3,
            bottom_width: 0.06,
            height: 0.2,
            opening: 0.03,
        },
        [0.0, 0.1],
    ));
    def.blocks.push(BlockDef {
        min: [-0.06, 0.05],
        max: [0.06, 0.15],
    });
    let mut w = World::new(&def).unwrap();
    let n = w.particle_count() as u64;
    // Closed, the funnel holds its liquid; opened, it empties.
    w.set_outlet(0, 0, false, 0.03).unwrap();
    for _ in 0..30 {
        w.step_frame();
    }
    assert_eq!(w.flow().removed, 0);
    w.set_outlet(0, 0, true, 0.03).unwrap();
    for _ in 0..120 {
        w.step_frame();
    }
    let removed = w.flow().removed;
    assert!(removed > n / 2, "{removed} of {n} left through the opening");
    assert_eq!(w.particle_count() as u64 + removed, n);
}

#[test]
fn bad_containers_are_refused_with_the_field() {
    let base = tank(0.01, 0.1, SolverMethod::Dfsph);
    let refuse = |f: &dyn Fn(&mut SceneDef), field: &str| {
        let mut d = base.clone();
        f(&mut d);
        let e = World::new(&d)
            .err()
            .unwrap_or_else(|| panic!("accepted: {field}"));
        assert_eq!(e.field, field, "{e}");
    };
    refuse(
        &|d| d.containers[0].tilt_deg = f32::NAN,
        "containers[0].tilt_deg",
    );
    refuse(&|d| d.containers[0].scale = 3.0, "containers[0].scale");
    refuse(
        &|d| {
            d.containers[0].outline = vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]];
        },
        "containers[0]",
    );
    refuse(
        &|d| {
            d.containers[0].outlets.push(OutletDef {
                at: [0.0, 0.0],
                width: 0.05,
                open: true,
            })
        },
        "containers[0].outlets[0].at",
    );
    refuse(
        &|d| {
            d.containers[0].outlets.push(OutletDef {
                at: [0.0, -0.2],
                width: 0.001,
                open: true,
            })
        },
        "containers[0].outlets[0].width",
    );
    refuse(
        &|d| {
            d.containers[0].shape = Some(ShapeDef::Ramp {
                width: 0.3,
                height: 0.4,
                length: 0.5,
                angle_deg: 20.0,
            })
        },
        "containers[0].shape.length",
    );
    refuse(
        &|d| {
            d.containers[0].shape = Some(ShapeDef::Rect {
                width: -0.3,
                height: 0.4,
            })
        },
        "containers[0].shape.width",
    );
    let mut w = World::new(&base).unwrap();
    assert_eq!(
        w.set_container_pose(0, 200.0, 1.0).unwrap_err().field,
        "containers[0].tilt_deg"
    );
    assert_eq!(
        w.set_container_pose(1, 0.0, 1.0).unwrap_err().field,
        "containers[1]"
    );
    assert_eq!(
        w.set_outlet(0, 0, true, 0.05).unwrap_err().field,
        "containers[0].outlets[0]"
    );
}

#[test]
fn fast_tilt_at_the_apps_particle_budget_leaks_nothing() {
    // The app's setting at 25,000 max particles: dx = √(0.3·0.4/25,000),
    // the tank 80 % full (20,000 particles), tilted to 60° and back at
    // 360°/s while the liquid sloshes.
    let dx = (0.3f32 * 0.4 / 25_000.0).sqrt();
    let mut def = tank(dx, 0.32, SolverMethod::Dfsph);
    def.containers[0].tilt_rate_deg = 360.0;
    let mut w = World::new(&def).unwrap();
    let n = w.particle_count();
    assert!(n > 19_000, "{n} particles");
    let mut worst = 0;
    for (target, frames) in [(60.0, 20), (0.0, 25)] {
        w.set_container_pose(0, target, 1.0).unwrap();
        for _ in 0..frames {
            w.step_frame();
            assert!(all_finite(&w));
            worst = worst.max(measure::particles_outside(&w));
        }
    }
    assert_eq!(worst, 0, "particles escaped");
    assert_eq!(w.particle_count(), n);
}
