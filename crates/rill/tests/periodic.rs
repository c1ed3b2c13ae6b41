//! Periodic boundaries (`periodic` in the scene): what is refused, with the
//! field and the reason, and that liquid crossing a seam comes back in at
//! the other end with nothing lost.

mod common;
use rill::{BodyDef, World};

fn refused(edit: impl Fn(&mut rill::SceneDef), field: &str, says: &str) {
    let mut def = common::scene("poiseuille.json");
    edit(&mut def);
    let e = World::new(&def)
        .err()
        .unwrap_or_else(|| panic!("accepted: {field}"));
    assert_eq!(e.field, field, "{e}");
    assert!(e.message.contains(says), "{e}");
}

#[test]
fn impossible_periods_are_refused() {
    let set = |x: [f32; 2]| move |d: &mut rill::SceneDef| d.periodic.as_mut().unwrap().x = Some(x);
    refused(set([0.0, 0.041]), "periodic.x", "whole number");
    refused(set([0.0, f32::NAN]), "periodic.x[1]", "finite");
    refused(
        |d| {
            d.periodic.as_mut().unwrap().x = Some([0.0, 0.02]);
            d.containers[0].outline = vec![[0.0, 0.0], [0.02, 0.0]];
            d.containers[1].outline = vec![[0.02, 0.04], [0.0, 0.04]];
            d.blocks[0].max = [0.02, 0.04];
        },
        "periodic.x",
        "shorter than 4 kernel supports",
    );
    refused(
        |d| d.periodic.as_mut().unwrap().x = None,
        "periodic",
        "neither axis",
    );
    refused(set([0.0, 0.03]), "containers[0]", "beyond the period");
    refused(
        |d| d.containers[1].tilt_deg = 5.0,
        "containers[1]",
        "tilt 0",
    );
    refused(
        |d| d.solver.coarse_projection = true,
        "solver.coarse_projection",
        "not periodic",
    );
    refused(
        |d| d.bodies.push(BodyDef::ball(0.01, 500.0, [0.02, 0.02])),
        "bodies",
        "not supported",
    );
}

#[test]
fn bodies_and_poses_are_refused_while_running() {
    let def = common::scene("poiseuille.json");
    let mut w = World::new(&def).unwrap();
    let ball = BodyDef::ball(0.01, 500.0, [0.02, 0.02]);
    let e = w.add_body(ball).unwrap_err();
    assert!(e.message.contains("periodic"), "{e}");
    let e = w.set_container_pose(0, 10.0, 1.0).unwrap_err();
    assert!(e.message.contains("periodic"), "{e}");
    assert!(w.bodies().is_empty());
    assert_eq!(w.def().containers[0].tilt_deg, 0.0);
}

#[test]
fn liquid_crossing_the_seam_comes_back_in() {
    // A strong push along x: in 1 s the liquid travels several periods.
    let mut def = common::scene("poiseuille.json");
    def.gravity = [2.0, 0.0];
    let mut w = World::new(&def).unwrap();
    let n = w.fluid().len();
    let (x0, x1) = (0.0, 0.04);
    common::run_until(&mut w, 1.0, |w| {
        assert!(w
            .fluid()
            .x
            .iter()
            .all(|p| p.x >= x0 - 0.01 && p.x <= x1 + 0.01));
    });
    let f = w.fluid();
    assert_eq!(f.len(), n, "no particle lost");
    let mean_u = f.v.iter().map(|v| v.x as f64).sum::<f64>() / n as f64;
    // The channel's mean speed, (2/3) u_max of the steady profile at most:
    // well past one period per second.
    assert!(mean_u > 0.1, "mean speed {mean_u} m/s");
    let y: Vec<f32> = f.x.iter().map(|p| p.y).collect();
    assert!(y.iter().all(|&y| y > 0.0 && y < 0.04), "between the plates");
}
