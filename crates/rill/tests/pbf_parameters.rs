//! PBF's scene fields are range-checked: a bad value is refused with the
//! field's path, and nothing is built.

mod common;
use rill::{SolverMethod, World};

fn refused(edit: impl Fn(&mut rill::SceneDef)) -> String {
    let mut def = common::scene("dam-break.json");
    def.solver.method = SolverMethod::Pbf;
    edit(&mut def);
    match World::new(&def) {
        Ok(_) => panic!("accepted"),
        Err(e) => e.to_string(),
    }
}

/// An edit of a scene.
type Edit = Box<dyn Fn(&mut rill::SceneDef)>;

#[test]
fn out_of_range_pbf_fields_are_refused_with_their_path() {
    let cases: [(&str, Edit); 8] = [
        ("solver.substeps", Box::new(|d| d.solver.substeps = 0)),
        ("solver.substeps", Box::new(|d| d.solver.substeps = 21)),
        ("solver.iterations", Box::new(|d| d.solver.iterations = 0)),
        ("solver.cfm", Box::new(|d| d.solver.cfm = f32::NAN)),
        ("solver.cfm", Box::new(|d| d.solver.cfm = -1.0)),
        ("solver.tensile_k", Box::new(|d| d.solver.tensile_k = 2.0)),
        (
            "solver.tensile_dq",
            Box::new(|d| d.solver.tensile_dq = f32::INFINITY),
        ),
        ("solver.vorticity", Box::new(|d| d.solver.vorticity = 11.0)),
    ];
    for (field, edit) in cases {
        let e = refused(edit);
        assert!(e.starts_with(field), "{field}: got {e:?}");
    }
}

#[test]
fn pbf_takes_its_substeps_per_frame() {
    // In zero gravity the depth limit does not apply: exactly `substeps`.
    let mut def = common::scene("dam-break.json");
    def.solver.method = SolverMethod::Pbf;
    def.solver.substeps = 3;
    def.gravity = [0.0, 0.0];
    let mut w = World::new(&def).unwrap();
    for _ in 0..3 {
        let s = w.step_frame();
        assert_eq!(s.substeps, 3);
        assert_eq!(s.density_iterations, 3 * def.solver.iterations);
        assert!((s.dt_max - def.frame_dt / 3.0).abs() < 1e-7);
    }
}

/// Without the coarse projection, the depth limit: dt ≤ 0.3 √iterations ·
/// h / √(|g| D) for a liquid D deep (`solver/pbf.rs`, `Pbf::limits`;
/// without either a tank 70 spacings deep boils at 2 substeps × 4
/// iterations).
#[test]
fn pbf_takes_more_substeps_in_a_deep_liquid_without_the_projection() {
    let mut def = common::scene("hydrostatic.json");
    def.solver.method = SolverMethod::Pbf;
    def.solver.coarse_projection = false;
    def.gravity_ramp = 0.0;
    def.solver.substeps = 2;
    let (depth, g) = (0.5_f32, 9.81_f32);
    let h = 0.5 * def.fluid.support_ratio * def.fluid.spacing;
    let limit = 0.3 * (def.solver.iterations as f32).sqrt() * h / (g * depth).sqrt();
    assert!(
        limit < def.frame_dt / 2.0,
        "the scene must be deep enough to test"
    );
    let mut w = World::new(&def).unwrap();
    w.step_frame();
    let s = w.step_frame();
    let expected = (def.frame_dt / limit).ceil() as u32;
    assert!(
        s.substeps == expected || s.substeps == expected + 1,
        "{} substeps, expected {expected} (dt limit {limit} s)",
        s.substeps
    );
    assert!(
        s.dt_max <= limit * 1.01,
        "dt {} s over the limit {limit} s",
        s.dt_max
    );
}
