//! What the scene fields' table (`crates/rill/src/def/fields.rs`) generates,
//! and that the table is what the code does.
//!
//! - `scene.schema.json`, the README's scene table, the body table of
//!   `docs/bodies.md` and `web/src/scene-fields.gen.ts` must be what the
//!   table gives; `RILL_BLESS=1 cargo test -p rill-scene --test generated`
//!   writes them.
//! - Every ranged field is checked by `validate()` at the table's bounds:
//!   just inside passes, just outside is refused, naming the field.
//! - Every default in the table is the value a scene that leaves the field
//!   out gets.

use rill::def::fields::{Field, Range, FIELDS};
use rill_scene::schema;
use serde_json::Value;
use std::path::Path;

const ROOT: &str = "../..";

/// Compares `text` with the file at `path` (from the repository root), or
/// writes it there under `RILL_BLESS=1`.
fn check_file(path: &str, text: &str) {
    let file = Path::new(ROOT).join(path);
    if std::env::var_os("RILL_BLESS").is_some() {
        std::fs::write(&file, text).unwrap();
        return;
    }
    let old = std::fs::read_to_string(&file).unwrap_or_default();
    assert!(
        old == text,
        "{path} is not what crates/rill/src/def/fields.rs gives: run \
         `RILL_BLESS=1 cargo test -p rill-scene --test generated` and commit it"
    );
}

/// Replaces the block between a document's markers (see
/// `schema::replace_between`) and checks the document.
fn check_block(path: &str, name: &str, body: &str) {
    let file = Path::new(ROOT).join(path);
    let doc = std::fs::read_to_string(&file).unwrap();
    let new = schema::replace_between(&doc, name, body).unwrap_or_else(|e| panic!("{path}: {e}"));
    check_file(path, &new);
}

#[test]
fn scene_schema_is_generated() {
    let s = schema::scene_schema().unwrap();
    check_file(
        "scene.schema.json",
        &(serde_json::to_string_pretty(&s).unwrap() + "\n"),
    );
}

#[test]
fn readme_and_body_tables_are_generated() {
    check_block(
        "README.md",
        "scene-fields",
        &schema::markdown_table("", &["bodies[]", "$schema"]),
    );
    check_block(
        "docs/bodies.md",
        "body-fields",
        &schema::markdown_table("bodies[].", &[]),
    );
}

#[test]
fn app_ranges_are_generated() {
    check_file("web/src/scene-fields.gen.ts", &schema::typescript());
}

/// A valid scene with one entry in every list and every optional object,
/// each giving only its required fields.
const FULL: &str = r#"{
    "$schema": "../scene.schema.json",
    "fluid": {"spacing": 0.02},
    "containers": [{
        "outline": [[-1, 0], [1, 0], [1, 1], [-1, 1]],
        "outlets": [{"at": [0, 0], "width": 0.1}],
        "probes": [[0, 0.5]],
        "sliding_walls": [{"edge": 0, "speed": 0.1}],
        "motion": {
            "oscillation": {"amplitude": [0.01, 0], "period": 1},
            "tilt": [{"time": 1, "tilt_deg": 0}]
        }
    }],
    "blocks": [{"min": [-0.9, 0.05], "max": [-0.5, 0.3]}],
    "emitters": [{"position": [0.5, 0.8], "width": 0.1, "speed": 1, "rate": 10}],
    "events": [{"time": 0.5, "explosion": {"position": [0, 0.2], "impulse": 1, "radius": 0.1}}],
    "wind": {"velocity": [1, 0]},
    "gauges": [0],
    "bodies": [{"shape": {"box": {"width": 0.1, "height": 0.1}}, "density": 500, "position": [0.5, 0.5]}]
}"#;

/// The concrete path of a table path in `FULL`: every list's first entry.
fn concrete(path: &str) -> String {
    path.replace("[]", "[0]")
}

/// The value at a concrete path, mutably.
fn at<'a>(v: &'a mut Value, path: &str) -> &'a mut Value {
    let mut node = v;
    for part in path.split('.') {
        let (name, index) = match part.split_once('[') {
            Some((n, rest)) => (
                n,
                Some(rest.trim_end_matches(']').parse::<usize>().unwrap()),
            ),
            None => (part, None),
        };
        node = &mut node[name];
        if let Some(k) = index {
            node = &mut node[k];
        }
    }
    node
}

/// Validates `FULL` with the field at `path` set to `value`: the field an
/// error names, or None.
fn refused_at(path: &str, value: Value) -> Option<String> {
    let mut v: Value = serde_json::from_str(FULL).unwrap();
    *at(&mut v, path) = value;
    rill_scene::from_json(&v.to_string()).err().map(|e| e.field)
}

#[test]
fn the_full_scene_is_valid() {
    rill_scene::from_json(FULL).unwrap();
}

/// Values just outside and just inside a range.
fn probes(f: &Field) -> Option<(Vec<f64>, Vec<f64>)> {
    let step = |x: f64| 1e-3 * x.abs().max(1e-3);
    Some(match f.range {
        Range::Number { lo, hi } | Range::Pair { lo, hi } => {
            let (lo, hi) = (lo as f64, hi as f64);
            (vec![lo - step(lo), hi + step(hi)], vec![lo, hi])
        }
        Range::Positive { hi } => {
            let hi = hi as f64;
            (vec![0.0, hi + step(hi)], vec![hi])
        }
        Range::Integer { lo, hi } => (vec![lo as f64 - 1.0, hi as f64 + 1.0], vec![hi as f64]),
        _ => return None,
    })
}

/// Fields whose bound in range cannot be tried on `FULL` alone, because
/// another check refuses the scene first there (with its own field named):
/// what a value at the bound does to the rest of the scene.
fn other_check_first(path: &str, value: f64) -> bool {
    match path {
        // A spacing of 1 m leaves no particle in the block; 1e-4 m makes a
        // grid larger than 4096² cells over the container.
        "fluid.spacing" => true,
        // The liquid's support of 4 spacings is over DFSPH's limit.
        "fluid.support_ratio" => value > 2.6,
        // Tiny frames or a long duration are fine; a 0.1 s frame is too.
        // The container's oscillation reaches 20 m/s above a 0.0031 s
        // period at 1 cm; its tilt key must come after t = 0 and turn at
        // most 720°/s; bodies and events at far coordinates leave the
        // containers; a container moved far off leaves its block and
        // nozzle outside.
        "containers[].motion.oscillation.period" => value < 0.1,
        "containers[].motion.oscillation.amplitude" => value.abs() > 0.1,
        "containers[].motion.tilt[].time" => value == 0.0,
        "containers[].motion.tilt[].tilt_deg" => value.abs() > 100.0,
        "containers[].position"
        | "containers[].tilt_deg"
        | "containers[].scale"
        | "containers[].outlets[].at"
        | "containers[].probes[]"
        | "blocks[].min"
        | "blocks[].max"
        | "emitters[].position"
        | "bodies[].position" => true,
        // The emitter's rate is capped by (width/dx)(speed/dx): 0.01 m/s
        // allows 2.5 particles/s and the rate is 10.
        "emitters[].speed" => value < 0.1,
        // A period [x, 0] around the scene's containers is refused by the
        // period's own checks (its length, the containers within it).
        "periodic.x" | "periodic.y" => true,
        "emitters[].rate" => value > 1000.0,
        "max_particles" => value < 1000.0,
        _ => false,
    }
}

#[test]
fn validate_checks_every_range_of_the_table() {
    let mut tried = 0;
    for f in FIELDS {
        let Some((outside, inside)) = probes(f) else {
            continue;
        };
        let pair = matches!(f.range, Range::Pair { .. });
        let path = concrete(f.path);
        let set = |x: f64| {
            if pair {
                serde_json::json!([x, 0.0])
            } else if matches!(f.range, Range::Integer { .. }) {
                serde_json::json!(x as i64)
            } else {
                serde_json::json!(x)
            }
        };
        let named = if pair {
            format!("{path}[0]")
        } else {
            path.clone()
        };
        for x in outside {
            // An integer below zero is refused by the parser, at the same
            // path.
            assert_eq!(
                refused_at(&path, set(x)).as_deref(),
                Some(named.as_str()),
                "{}: {x} should be refused there",
                f.path
            );
            tried += 1;
        }
        for x in inside {
            if other_check_first(f.path, x) {
                continue;
            }
            assert_eq!(
                refused_at(&path, set(x)),
                None,
                "{}: {x} should pass",
                f.path
            );
            tried += 1;
        }
    }
    assert!(tried > 100, "only {tried} probes");
}

/// The value at a table path in the serialised scene.
fn get<'a>(v: &'a Value, path: &str) -> Option<&'a Value> {
    let mut node = v;
    for part in path.split('.') {
        let (name, list) = match part.strip_suffix("[]") {
            Some(n) => (n, true),
            None => (part, false),
        };
        node = node.get(name)?;
        if list {
            node = node.get(0)?;
        }
    }
    Some(node)
}

fn same(a: &Value, b: &Value) -> bool {
    match (a, b) {
        // The definitions hold f32: compare at that precision.
        (Value::Number(x), Value::Number(y)) => {
            x.as_f64().map(|x| x as f32) == y.as_f64().map(|y| y as f32)
        }
        (Value::Array(x), Value::Array(y)) => {
            x.len() == y.len() && x.iter().zip(y).all(|(a, b)| same(a, b))
        }
        _ => a == b,
    }
}

#[test]
fn defaults_of_the_table_are_the_definitions_defaults() {
    let def = rill_scene::from_json(FULL).unwrap();
    let v = serde_json::to_value(&def).unwrap();
    let mut checked = 0;
    for (path, want) in schema::defaults() {
        // A flag left out when false (`external`) is not serialised.
        let Some(got) = get(&v, &path).or((want == Value::Bool(false)).then_some(&want)) else {
            panic!("{path}: the table gives a default but the scene has no such value");
        };
        assert!(
            same(got, &want),
            "{path}: the table's default is {want}, a scene that leaves it out gets {got}"
        );
        checked += 1;
    }
    assert!(checked > 30, "only {checked} defaults");
}
