//! Regression (issue 16, found by `fuzz_exports.rs`): a step of 1e-9 s
//! moved particles less than an f32 position resolves, and the velocity
//! taken back from the positions (PBF's v = (x* − x)/dt) was that
//! rounding over the step: 7.2 m/s in a tank poured at 1 m/s, 7,200 m/s at
//! 1e-12 s, NaN at 1e-30 s (DFSPH 2.7 and 2,750 m/s). Steps shorter than
//! `MIN_STEP` are refused; at `MIN_STEP` the liquid keeps the speeds
//! physics gives it: the pour's 1 m/s plus what gravity adds.

use rill::{SceneDef, World, MIN_STEP};

const SCENE: &str = r#"{"fluid": {"spacing": 0.02}, "solver": {"method": "pbf"},
    "containers": [{"shape": {"rect": {"width": 0.3, "height": 0.4}}, "position": [0, 0.2]}],
    "blocks": [{"min": [-0.15, 0], "max": [0.14, 0.1]}],
    "emitters": [{"position": [0, 0.35], "direction": [0, -1], "width": 0.06, "speed": 1.0, "rate": 100}],
    "max_particles": 600}"#;

fn world(method: &str) -> World {
    let def: SceneDef =
        rill_scene::from_json(&SCENE.replace("\"pbf\"", &format!("\"{method}\""))).unwrap();
    World::new(&def).unwrap()
}

fn max_speed(w: &World) -> f32 {
    w.fluid().v.iter().map(|v| v.length()).fold(0.0, f32::max)
}

#[test]
fn steps_shorter_than_the_minimum_are_refused() {
    let mut w = world("pbf");
    for dt in [1e-30, 1e-12, 1e-9, 0.99 * MIN_STEP] {
        let e = w.step(dt).unwrap_err();
        assert_eq!(e.field, "frame_dt");
        assert!(
            e.message.contains(&format!("is not in [{MIN_STEP}, 1] s")),
            "{e}"
        );
    }
    assert_eq!(w.time(), 0.0, "a refused step changed the world");
}

#[test]
fn the_shortest_step_keeps_physical_speeds() {
    for method in ["pbf", "dfsph", "wcsph"] {
        let mut w = world(method);
        for _ in 0..200 {
            w.step(MIN_STEP).unwrap();
        }
        // 2 ms: the nozzle's 1 m/s and gravity's 9.81 × 0.002 m/s. The
        // liquid at rest in the tank gets nothing of its own at this scale.
        let bound = 1.0 + 9.81 * 200.0 * MIN_STEP + 5e-3;
        let v = max_speed(&w);
        assert!(
            v.is_finite() && v <= bound,
            "{method}: {v} m/s after 200 steps of {MIN_STEP} s (bound {bound})"
        );
    }
}
