//! The native half of the lockstep test: runs the scripted calls of
//! `crates/rill-wasm/tests/lockstep.json` through the same C-ABI exports
//! the browser calls, natively, and prints the state hashes it reaches.
//! `web/test/unit/lockstep.test.ts` runs the same script through the
//! WebAssembly module and compares.
//!
//! ```sh
//! cargo run --release -p rill-wasm --example lockstep -- crates/rill-wasm/tests/lockstep.json
//! ```
//!
//! Prints one JSON object: `{"<case name>": {"<frame>": "<16 hex digits>"}}`.

use rill_wasm::bodies::{rill_add_body, rill_drag_body, rill_release_body};
use rill_wasm::*;
use serde_json::{Map, Value};

fn fail(what: &str) -> ! {
    eprintln!("{what}: {}", last_error());
    std::process::exit(1)
}

fn args(v: &Value) -> Vec<f64> {
    v.as_array()
        .map(|a| a.iter().filter_map(Value::as_f64).collect())
        .unwrap_or_default()
}

/// Applies one scripted call; `Err` names an unknown operation.
fn apply(h: WorldId, op: &str, v: &Value) -> Result<(), String> {
    let a = args(v);
    let f = |k: usize| a.get(k).copied().unwrap_or(0.0) as f32;
    let u = |k: usize| a.get(k).copied().unwrap_or(0.0) as u32;
    let ok = match op {
        "tilt" => rill_set_container_pose(h, u(0), f(1), f(2)) == 1,
        "burst" => rill_burst(h, f(0), f(1), f(2)) >= 0,
        "push" => rill_push(h, f(0), f(1), f(2), f(3), f(4)) == 1,
        "explode" => rill_explode(h, f(0), f(1), f(2), f(3)) >= 0,
        "outlet" => rill_set_outlet(h, u(0), u(1), u(2) as i32, f(3)) == 1,
        "viscosity" => rill_set_viscosity(h, f(0)) == 1,
        "gravity" => rill_set_gravity(h, f(0), f(1)) == 1,
        "add_body" => with_text(&v.to_string(), |p, n| rill_add_body(h, p, n)) >= 0,
        "drag" => rill_drag_body(h, u(0), f(1), f(2), f(3), f(4)) == 1,
        "release" => rill_release_body(h, u(0)) == 1,
        other => return Err(format!("unknown operation {other:?}")),
    };
    if ok {
        Ok(())
    } else {
        Err(format!("{op}: {}", last_error()))
    }
}

fn main() {
    let Some(path) = std::env::args().nth(1) else {
        eprintln!("usage: lockstep SCRIPT.json");
        std::process::exit(2);
    };
    let script: Value = std::fs::read_to_string(&path)
        .map_err(|e| e.to_string())
        .and_then(|t| serde_json::from_str(&t).map_err(|e| e.to_string()))
        .unwrap_or_else(|e| {
            eprintln!("{path}: {e}");
            std::process::exit(2)
        });
    let dt = script["dt"].as_f64().unwrap_or(1.0 / 60.0) as f32;
    let mut out = Map::new();
    for case in script["cases"].as_array().into_iter().flatten() {
        let name = case["name"].as_str().unwrap_or("?").to_string();
        let h = with_text(&case["scene"].to_string(), |p, n| rill_world_new(p, n));
        if h == 0 {
            fail(&name);
        }
        let marks: Vec<u64> = case["hashes"]
            .as_array()
            .into_iter()
            .flatten()
            .filter_map(Value::as_u64)
            .collect();
        let events = case["events"].as_array().cloned().unwrap_or_default();
        let mut hashes = Map::new();
        for k in 0..marks.iter().copied().max().unwrap_or(0) {
            for e in events.iter().filter(|e| e["frame"].as_u64() == Some(k)) {
                let e = e.as_object().into_iter().flatten();
                for (op, v) in e.filter(|(op, _)| op.as_str() != "frame") {
                    apply(h, op, v).unwrap_or_else(|m| {
                        eprintln!("{name}, frame {k}: {m}");
                        std::process::exit(1)
                    });
                }
            }
            if rill_step(h, dt) != 1 {
                fail(&format!("{name}, frame {k}"));
            }
            if marks.contains(&(k + 1)) {
                if rill_state_hash(h) != 1 {
                    fail(&name);
                }
                // SAFETY: the readout left rill_out_len f64 at rill_out.
                let v =
                    unsafe { std::slice::from_raw_parts(rill_out(h), rill_out_len(h) as usize) };
                let hex = format!("{:08x}{:08x}", v[0] as u64, v[1] as u64);
                hashes.insert((k + 1).to_string(), Value::String(hex));
            }
        }
        rill_world_free(h);
        out.insert(name, Value::Object(hashes));
    }
    println!("{}", Value::Object(out));
}
