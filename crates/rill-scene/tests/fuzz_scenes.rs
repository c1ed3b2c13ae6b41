//! Property-based fuzz test of the scene reader (issue 16): scenes made by
//! mutating valid ones (numbers pushed to extremes, NaN-like text, values
//! of the wrong type, keys deleted, unknown keys, arrays grown, emptied or
//! duplicated, the text truncated or a byte changed) are either refused
//! with an error that names a field, or run a few frames with every
//! position and velocity finite and every particle accounted for
//! (particles now = initial + added − removed).
//!
//! 2,048 cases (a few seconds) in `./test.sh`; a longer run on demand:
//!
//! ```sh
//! PROPTEST_CASES=20000 cargo test --release -p rill-scene --test fuzz_scenes
//! ```

use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};
use serde_json::{json, Value};
use std::sync::atomic::{AtomicUsize, Ordering::Relaxed};

/// Cases refused by the reader, refused by the world, and run.
static OUTCOMES: [AtomicUsize; 3] = [
    AtomicUsize::new(0),
    AtomicUsize::new(0),
    AtomicUsize::new(0),
];

/// Valid scenes between them using every section and shape.
fn seeds() -> Vec<Value> {
    vec![
        json!({
            "fluid": {"spacing": 0.04, "viscosity": 0.001},
            "solver": {"method": "dfsph"},
            "gravity_ramp": 0.2,
            "containers": [{"outline": [[0, 0], [1.2, 0], [1.2, 0.8], [0, 0.8]]}],
            "blocks": [{"min": [0, 0], "max": [1.2, 0.3]}],
            "bodies": [
                {"shape": {"box": {"width": 0.24, "height": 0.16}}, "density": 500, "position": [0.3, 0.5], "angle_deg": 10},
                {"shape": {"ball": {"radius": 0.08}}, "density": 240, "position": [0.9, 0.5]}
            ]
        }),
        json!({
            "fluid": {"spacing": 0.02},
            "solver": {"method": "pbf", "coarse_projection": true, "substeps": 3, "iterations": 4},
            "frame_dt": 0.01666667,
            "containers": [{"shape": {"rect": {"width": 0.3, "height": 0.4}}, "position": [0, 0.2], "tilt_deg": 0, "scale": 1,
                "outlets": [{"at": [0, -0.2], "width": 0.04, "open": true}], "probes": [[0, -0.17]]}],
            "blocks": [{"min": [-0.15, 0], "max": [0.14, 0.1]}],
            "emitters": [{"position": [0, 0.35], "direction": [0, -1], "width": 0.06, "speed": 1.0, "rate": 100, "total": 100}],
            "max_particles": 400
        }),
        json!({
            "fluid": {"spacing": 0.02, "kernel": "wendland_c2"},
            "solver": {"method": "wcsph", "eos": "tait", "sound_speed": 30},
            "containers": [{"shape": {"cone": {"top_width": 0.3, "bottom_width": 0.1, "height": 0.4}}, "position": [0, 0.2]},
                           {"shape": {"cylinder": {"width": 0.3, "height": 0.3, "round_bottom": true}}, "position": [0.6, 0.15]}],
            "blocks": [{"min": [-0.04, 0.02], "max": [0.04, 0.1]}, {"min": [0.5, 0.06], "max": [0.7, 0.12]}],
            "max_particles": 300
        }),
        json!({
            "fluid": {"spacing": 0.02},
            "solver": {"method": "pbf"},
            "gravity": [0, -3.71],
            "containers": [{"shape": {"ramp": {"width": 0.5, "height": 0.4, "length": 0.3, "angle_deg": 30}}, "position": [0.25, 0.2]}],
            "emitters": [{"position": [0.1, 0.35], "direction": [0.3, -1], "width": 0.05, "speed": 1.5, "rate": 100}],
            "max_particles": 200
        }),
        json!({
            "fluid": {"spacing": 0.02},
            "solver": {"method": "dfsph"},
            "containers": [{"shape": {"cone": {"top_width": 0.3, "bottom_width": 0.1, "height": 0.4}}, "position": [0, 0.2],
                "probes": [[0, -0.15], [0.05, -0.1]]}],
            "fills": [{"container": 0, "level": 0.15}],
            "gauges": [0.0, 0.1]
        }),
        json!({
            "fluid": {"spacing": 0.02},
            "solver": {"method": "dfsph"},
            "containers": [{"outline": [[0, 0], [0.4, 0], [0.4, 0.4], [0, 0.4]]}],
            "blocks": [{"min": [0.3, 0], "max": [0.4, 0.06]}],
            "polygon_blocks": [{"vertices": [[0, 0], [0.3, 0], [0.3, 0.1], [0, 0.16]]},
                               {"vertices": [[0.3, 0.06], [0.4, 0.06], [0.4, 0.1], [0.3, 0.1]]}]
        }),
    ]
}

/// One edit of a scene. `at` picks a node of the JSON tree (modulo its
/// node count) in depth-first order.
#[derive(Clone, Debug)]
enum Mutation {
    /// A number set to an extreme or a scaled value.
    Number { at: usize, to: f64 },
    /// A value replaced by one of another type.
    Retype { at: usize, kind: u8 },
    /// A key removed from an object or an entry from an array.
    Remove { at: usize },
    /// An unknown key added to an object.
    Unknown { at: usize },
    /// An array entry repeated `times` times.
    Repeat { at: usize, times: usize },
    /// The text cut at a fraction of its length.
    Truncate { frac: f64 },
    /// One byte of the text replaced.
    Byte { frac: f64, byte: u8 },
}

fn number() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(0.0),
        Just(-0.0),
        Just(-1.0),
        Just(1e-30),
        Just(-1e30),
        Just(1e30),
        Just(3.4e38),
        Just(1e300),
        Just(f64::from(u32::MAX)),
        Just(1e-6),
        -1e3..1e3f64,
        0.0..2.0f64,
    ]
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        4 => (any::<usize>(), number()).prop_map(|(at, to)| Mutation::Number { at, to }),
        2 => (any::<usize>(), 0u8..6).prop_map(|(at, kind)| Mutation::Retype { at, kind }),
        2 => any::<usize>().prop_map(|at| Mutation::Remove { at }),
        1 => any::<usize>().prop_map(|at| Mutation::Unknown { at }),
        1 => (any::<usize>(), 1usize..40).prop_map(|(at, times)| Mutation::Repeat { at, times }),
        1 => (0.0..1.0f64).prop_map(|frac| Mutation::Truncate { frac }),
        1 => (0.0..1.0f64, any::<u8>()).prop_map(|(frac, byte)| Mutation::Byte { frac, byte }),
    ]
}

/// The nodes of `v` in depth-first order, as paths of keys and indices.
fn paths(v: &Value, here: &mut Vec<Step>, out: &mut Vec<Vec<Step>>) {
    out.push(here.clone());
    match v {
        Value::Object(m) => {
            for (k, c) in m {
                here.push(Step::Key(k.clone()));
                paths(c, here, out);
                here.pop();
            }
        }
        Value::Array(a) => {
            for (i, c) in a.iter().enumerate() {
                here.push(Step::Index(i));
                paths(c, here, out);
                here.pop();
            }
        }
        _ => {}
    }
}

#[derive(Clone, Debug)]
enum Step {
    Key(String),
    Index(usize),
}

fn node<'a>(v: &'a mut Value, path: &[Step]) -> &'a mut Value {
    path.iter().fold(v, |v, s| match s {
        Step::Key(k) => &mut v[k.as_str()],
        Step::Index(i) => &mut v[*i],
    })
}

fn pick(v: &Value, at: usize) -> Vec<Step> {
    let mut all = Vec::new();
    paths(v, &mut Vec::new(), &mut all);
    all.swap_remove(at % all.len())
}

/// Applies the tree mutations, then the text ones; returns the text.
fn mutate(mut v: Value, ms: &[Mutation]) -> String {
    let mut text_edits = Vec::new();
    for m in ms {
        match m {
            Mutation::Number { at, to } => {
                let p = pick(&v, *at);
                let n = node(&mut v, &p);
                if n.is_number() || n.is_null() {
                    *n = serde_json::Number::from_f64(*to).map_or(Value::Null, Value::Number);
                }
            }
            Mutation::Retype { at, kind } => {
                let p = pick(&v, *at);
                *node(&mut v, &p) = match kind {
                    0 => Value::Null,
                    1 => json!("NaN"),
                    2 => json!(true),
                    3 => json!([]),
                    4 => json!({}),
                    _ => json!([1e9, -1e9, 0]),
                };
            }
            Mutation::Remove { at } => {
                let p = pick(&v, *at);
                if let Some((last, parent)) = p.split_last() {
                    match (node(&mut v, parent), last) {
                        (Value::Object(m), Step::Key(k)) => {
                            m.remove(k);
                        }
                        (Value::Array(a), Step::Index(i)) => {
                            a.remove(*i);
                        }
                        _ => {}
                    }
                }
            }
            Mutation::Unknown { at } => {
                let p = pick(&v, *at);
                if let Value::Object(m) = node(&mut v, &p) {
                    m.insert("surplus_key".into(), json!(1));
                }
            }
            Mutation::Repeat { at, times } => {
                let p = pick(&v, *at);
                if let Value::Array(a) = node(&mut v, &p) {
                    if let Some(first) = a.first().cloned() {
                        a.extend(std::iter::repeat_n(first, *times));
                    }
                }
            }
            Mutation::Truncate { .. } | Mutation::Byte { .. } => text_edits.push(m.clone()),
        }
    }
    let mut text = v.to_string().into_bytes();
    for m in text_edits {
        match m {
            Mutation::Truncate { frac } => text.truncate((frac * text.len() as f64) as usize),
            Mutation::Byte { frac, byte } if !text.is_empty() => {
                let i = ((frac * text.len() as f64) as usize).min(text.len() - 1);
                text[i] = byte;
            }
            _ => {}
        }
    }
    String::from_utf8_lossy(&text).into_owned()
}

/// Scenes up to this many particles (initial and capacity) are run; larger
/// valid ones are only read and checked (their frames would take the
/// test's time, not test more code).
const RUN_UP_TO: u64 = 3000;

fn check(text: &str) -> Result<(), TestCaseError> {
    let def = match rill_scene::from_json(text) {
        Ok(d) => d,
        Err(e) => {
            prop_assert!(
                !e.field.is_empty() && !e.message.is_empty(),
                "unnamed error: {e:?}"
            );
            OUTCOMES[0].fetch_add(1, Relaxed);
            return Ok(());
        }
    };
    let cap = def.max_particles.map_or(0, u64::from);
    if def.initial_particles() > RUN_UP_TO || cap > RUN_UP_TO {
        return Ok(());
    }
    let mut w = match rill::World::new(&def) {
        Ok(w) => w,
        Err(e) => {
            prop_assert!(
                !e.field.is_empty() && !e.message.is_empty(),
                "unnamed error: {e:?}"
            );
            OUTCOMES[1].fetch_add(1, Relaxed);
            return Ok(());
        }
    };
    OUTCOMES[2].fetch_add(1, Relaxed);
    let initial = w.particle_count();
    for frame in 0..4 {
        w.step_frame();
        let f = w.flow();
        prop_assert_eq!(
            w.particle_count() as i64,
            initial as i64 + f.added as i64 - f.removed as i64,
            "frame {}: particles unaccounted for",
            frame
        );
        let fl = w.fluid();
        prop_assert!(
            fl.x.iter().chain(&fl.v).all(|p| p.is_finite()),
            "frame {}: a position or velocity is not finite",
            frame
        );
    }
    Ok(())
}

/// Cases: `PROPTEST_CASES` or 2,048.
fn cases() -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|c| c.parse().ok())
        .unwrap_or(2048)
}

#[test]
fn mutated_scenes_are_refused_by_name_or_run_finite() {
    // A failing case is saved under proptest-regressions/ and replayed first.
    let config = Config {
        source_file: Some(file!()),
        ..Config::with_cases(cases())
    };
    let mut runner = TestRunner::new(config);
    let scenes = seeds();
    let strategy = (0..scenes.len(), prop::collection::vec(mutation(), 1..4));
    runner
        .run(&strategy, |(seed, ms)| {
            check(&mutate(scenes[seed].clone(), &ms))
        })
        .unwrap_or_else(|e| panic!("{e}"));
    // A fuzz whose mutants never get past the reader tests only the
    // reader: at least a tenth must run.
    let [read, built, ran] = OUTCOMES.each_ref().map(|o| o.load(Relaxed));
    eprintln!("{read} refused by the reader, {built} by the world, {ran} ran");
    assert!(
        10 * ran >= read + built + ran,
        "only {ran} of {} cases ran",
        read + built + ran
    );
}

#[test]
fn every_seed_is_valid_and_runs() {
    for (k, s) in seeds().into_iter().enumerate() {
        let text = s.to_string();
        let def = rill_scene::from_json(&text).unwrap_or_else(|e| panic!("seed {k}: {e}"));
        assert!(def.initial_particles() <= RUN_UP_TO, "seed {k}");
        check(&text).unwrap_or_else(|e| panic!("seed {k}: {e}"));
    }
}
