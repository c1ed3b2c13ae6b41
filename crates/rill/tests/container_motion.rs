//! Container motion over time (`containers[].motion`): the pose follows
//! the schedule, the liquid stays in, and bad schedules are refused with
//! their field.

use rill::{BlockDef, ContainerDef, MotionDef, OscillationDef, SceneDef, TiltKeyDef, World};

fn tank(motion: MotionDef) -> SceneDef {
    let mut d = SceneDef::default();
    d.fluid.spacing = 0.02;
    d.containers = vec![ContainerDef {
        motion: Some(motion),
        ..ContainerDef::rect([-0.4, -0.3], [0.4, 0.3])
    }];
    d.blocks = vec![BlockDef {
        min: [-0.4, -0.3],
        max: [0.4, 0.0],
    }];
    d
}

fn tilt(keys: &[(f32, f32)]) -> MotionDef {
    MotionDef {
        tilt: keys
            .iter()
            .map(|&(time, tilt_deg)| TiltKeyDef { time, tilt_deg })
            .collect(),
        ..MotionDef::default()
    }
}

#[test]
fn a_tilt_schedule_is_followed_and_the_liquid_stays_in() {
    // Tilt to 60° over 0.5 s, hold, back to level by 1.5 s.
    let d = tank(tilt(&[(0.5, 60.0), (1.0, 60.0), (1.5, 0.0)]));
    let mut w = World::new(&d).unwrap();
    let n = w.fluid().len();
    let expected = |t: f64| -> f64 {
        if t <= 0.5 {
            120.0 * t
        } else if t <= 1.0 {
            60.0
        } else if t <= 1.5 {
            60.0 - 120.0 * (t - 1.0)
        } else {
            0.0
        }
    };
    while w.time() < 2.0 - 1e-9 {
        w.step_frame();
        let a = (w.containers()[0].pose.angle as f64).to_degrees();
        let e = expected(w.time());
        assert!(
            (a - e).abs() < 1e-3,
            "t = {:.4} s: tilt {a}° against {e}°",
            w.time()
        );
    }
    assert_eq!(w.fluid().len(), n);
    let c = &w.containers()[0];
    assert!(
        w.fluid().x.iter().all(|&p| c.contains(p)),
        "every particle is inside"
    );
}

#[test]
fn an_oscillation_moves_the_walls_and_a_hand_pose_is_refused() {
    let d = tank(MotionDef {
        oscillation: Some(OscillationDef {
            amplitude: [0.05, 0.0],
            period: 1.0,
            start: 0.0,
        }),
        ..MotionDef::default()
    });
    let mut w = World::new(&d).unwrap();
    let n = w.fluid().len();
    while w.time() < 1.25 - 1e-9 {
        w.step_frame();
    }
    // A quarter period on: at the far end, at rest relative to the pivot.
    let x = w.containers()[0].pose.position.x;
    assert!((x - 0.05).abs() < 1e-5, "pivot at {x} m");
    assert_eq!(w.fluid().len(), n);
    let e = w.set_container_pose(0, 10.0, 1.0).unwrap_err().to_string();
    assert!(e.contains("containers[0].motion"), "{e}");
}

#[test]
fn bad_motions_are_refused_with_their_field() {
    let osc = |amplitude: [f32; 2], period: f32, start: f32| MotionDef {
        oscillation: Some(OscillationDef {
            amplitude,
            period,
            start,
        }),
        ..MotionDef::default()
    };
    for (m, field) in [
        (
            osc([f32::NAN, 0.0], 1.0, 0.0),
            "motion.oscillation.amplitude[0]",
        ),
        (
            osc([0.0, 11.0], 1.0, 0.0),
            "motion.oscillation.amplitude[1]",
        ),
        (osc([0.1, 0.0], 0.0, 0.0), "motion.oscillation.period"),
        (osc([0.1, 0.0], 1.0, -1.0), "motion.oscillation.start"),
        // 2π·5 m / 1 s = 31 m/s: faster than 20 m/s.
        (osc([5.0, 0.0], 1.0, 0.0), "motion.oscillation.period"),
        (tilt(&[(1.0, 10.0), (1.0, 20.0)]), "motion.tilt[1].time"),
        (tilt(&[(0.0, 10.0)]), "motion.tilt[0].time"),
        (tilt(&[(1.0, 200.0)]), "motion.tilt[0].tilt_deg"),
        // 90° in 0.1 s: 900°/s.
        (tilt(&[(0.1, 90.0)]), "motion.tilt[0].tilt_deg"),
    ] {
        let e = World::new(&tank(m)).err().expect("refused").to_string();
        assert!(
            e.contains(&format!("containers[0].{field}")),
            "{field}: {e}"
        );
    }
}
