//! Wind (`wind`, `World::set_wind`): the stress τ = ρ_air C_D |U − v|(U − v)
//! on the free surface, against what it must add up to.

use rill::{BlockDef, ContainerDef, SceneDef, Vec2, WindDef, World};

fn momentum(w: &World) -> Vec2 {
    let f = w.fluid();
    f.v.iter().fold(Vec2::ZERO, |s, v| s + *v) * f.mass
}

/// A slab of liquid 1 m wide and 0.1 m thick at zero gravity, from wall
/// to wall of a tall box, in a 10 m/s wind across it (along +y) with
/// C_D = 0.01: its momentum after 0.1 s against ∫τ·2L dt, the stress over
/// its two free surfaces (the walls carry no y-force but friction), with τ
/// at the liquid's mean speed. Both surfaces are flat, which is what the
/// colour gradient is normalised by (`force::wind::flat_surface_measure`).
/// Measured: ratio 0.994 (limit ±5 %). In the same wind a square of side
/// 0.2 m read 0.974 against its outline 4a, and a disc of radius 0.1 m
/// laid on the lattice 0.960 against 2πR.
///
/// With C_D = 1 (a = 18 m/s² on the surface layer against the bulk's 2.4)
/// the downwind surface layer is pulled off the slab, there being no
/// cohesion yet (issue 15's surface tension), and the measure of the torn
/// surface grows: 1.20 after 0.1 s.
#[test]
fn a_slab_in_the_wind_takes_the_stress_over_its_surfaces() {
    let mut d = SceneDef::default();
    d.fluid.spacing = 0.01;
    d.gravity = [0.0, 0.0];
    d.containers = vec![ContainerDef::rect([-0.5, -1.0], [0.5, 1.0])];
    d.blocks = vec![BlockDef {
        min: [-0.5, -0.05],
        max: [0.5, 0.05],
    }];
    let (u, cd, rho_air) = (10.0f32, 0.01f32, 1.2f32);
    d.wind = Some(WindDef {
        velocity: [0.0, u],
        drag_coefficient: cd,
        air_density: rho_air,
    });
    let mut w = World::new(&d).unwrap();
    let mut impulse = 0.0f32;
    let mut t = 0.0f32;
    while w.time() < 0.1 - 1e-9 {
        // τ at the liquid's mean speed over the frame (midpoint rule).
        let before = momentum(&w).y / (w.fluid().len() as f32 * w.fluid().mass);
        w.step_frame();
        let after = momentum(&w).y / (w.fluid().len() as f32 * w.fluid().mass);
        let rel = u - 0.5 * (before + after);
        impulse += rho_air * cd * rel * rel * 2.0 * 1.0 * d.frame_dt;
        t += d.frame_dt;
    }
    let p = momentum(&w);
    let ratio = p.y / impulse;
    eprintln!("t {t:.3} s: momentum {p:?} N·s/m, ∫τ·2L dt = {impulse:.4}: ratio {ratio:.4}");
    assert!(
        (ratio - 1.0).abs() < 0.05,
        "momentum {:.4} N·s/m against ∫τ·2L dt = {impulse:.4} (ratio {ratio:.3}, limit ±5 %)",
        p.y
    );
    assert!(p.x.abs() < 0.02 * p.y, "the wind blows along y: {p:?}");
}

/// A layer 5 cm deep in a 1 m tank under a 10 m/s wind: its top moves
/// downwind, and (the tank being closed) the liquid beneath returns
/// upwind. Without wind the same layer stays at rest.
#[test]
fn wind_drags_the_top_of_a_layer_downwind() {
    let layer = |wind: Option<WindDef>| {
        let mut d = SceneDef::default();
        d.fluid.spacing = 0.005;
        d.containers = vec![ContainerDef::rect([0.0, 0.0], [1.0, 0.2])];
        d.blocks = vec![BlockDef {
            min: [0.0, 0.0],
            max: [1.0, 0.05],
        }];
        d.wind = wind;
        let mut w = World::new(&d).unwrap();
        while w.time() < 1.0 - 1e-9 {
            w.step_frame();
        }
        // Mean horizontal velocity of the top and bottom fifths, away
        // from the end walls.
        let f = w.fluid();
        let (mut top, mut bottom) = ((0.0f32, 0), (0.0f32, 0));
        for (x, v) in f.x.iter().zip(&f.v) {
            if x.x < 0.2 || x.x > 0.8 {
                continue;
            }
            if x.y > 0.04 {
                top = (top.0 + v.x, top.1 + 1);
            } else if x.y < 0.01 {
                bottom = (bottom.0 + v.x, bottom.1 + 1);
            }
        }
        (top.0 / top.1 as f32, bottom.0 / bottom.1 as f32)
    };
    let (calm_top, calm_bottom) = layer(None);
    let (top, bottom) = layer(Some(WindDef {
        velocity: [10.0, 0.0],
        drag_coefficient: 0.05,
        air_density: 1.2,
    }));
    eprintln!("calm: top {calm_top:+.5} bottom {calm_bottom:+.5}; wind: top {top:+.5} bottom {bottom:+.5} m/s");
    assert!(calm_top.abs() < 2e-3 && calm_bottom.abs() < 2e-3);
    assert!(top > 0.01, "the top moves downwind: {top} m/s");
    assert!(bottom < 0.0, "the bottom returns upwind: {bottom} m/s");
}

#[test]
fn bad_wind_is_refused_with_its_field() {
    let d = SceneDef {
        containers: vec![ContainerDef::rect([0.0, 0.0], [1.0, 1.0])],
        blocks: vec![BlockDef {
            min: [0.0, 0.0],
            max: [0.5, 0.5],
        }],
        ..SceneDef::default()
    };
    let mut w = World::new(&d).unwrap();
    for (wind, field) in [
        (WindDef::new([f32::NAN, 0.0]), "wind.velocity[0]"),
        (WindDef::new([0.0, 101.0]), "wind.velocity[1]"),
        (
            WindDef {
                drag_coefficient: -1.0,
                ..WindDef::new([1.0, 0.0])
            },
            "wind.drag_coefficient",
        ),
        (
            WindDef {
                air_density: f32::INFINITY,
                ..WindDef::new([1.0, 0.0])
            },
            "wind.air_density",
        ),
    ] {
        let e = w.set_wind(Some(wind.clone())).unwrap_err().to_string();
        assert!(e.contains(field), "{e}");
        assert!(w.def().wind.is_none(), "a refused wind changes nothing");
        let mut d2 = d.clone();
        d2.wind = Some(wind);
        let e = World::new(&d2).err().expect("refused").to_string();
        assert!(e.contains(field), "{e}");
    }
    w.set_wind(Some(WindDef::new([5.0, 0.0]))).unwrap();
    assert_eq!(w.params().wind_velocity, Vec2::new(5.0, 0.0));
    w.set_wind(None).unwrap();
    assert_eq!(w.params().wind_stress_coefficient, 0.0);
}
