//! What is generated from the scene fields' table ([`rill::def::fields`]):
//! the JSON Schema of scene files, the Markdown tables of the README and
//! `docs/bodies.md`, and the TypeScript ranges of the browser app.
//!
//! The schema's structure (objects, lists, names, which fields exist)
//! comes from the definitions' serde attributes through schemars; the
//! ranges, defaults and descriptions from the table. Every table path must
//! name a field of the schema and every field of the schema must be in the
//! table, or generation fails.

use rill::def::fields::{Field, Range, FIELDS};
use serde_json::{json, Map, Value};

/// The JSON Schema (draft 2020-12) of scene files.
pub fn scene_schema() -> Result<Value, String> {
    let mut root = schemars::schema_for!(rill::SceneDef).to_value();
    root["title"] = json!("rill scene");
    root["description"] = json!(
        "A rill scene file: containers, liquid, solver, emitters, bodies and events. \
         Generated from the scene fields' table (crates/rill/src/def/fields.rs)."
    );
    let mut uncovered = Vec::new();
    leaves(&root, "", "", &mut uncovered);
    if !uncovered.is_empty() {
        return Err(format!(
            "fields of the scene definitions missing from the table in \
             crates/rill/src/def/fields.rs: {}",
            uncovered.join(", ")
        ));
    }
    for f in FIELDS {
        let ptr = locate(&root, "", &segments(f.path))
            .ok_or_else(|| format!("{}: no such field in the scene definitions", f.path))?;
        if let Range::Names(names) = f.range {
            let found = names_at(&root, &ptr);
            if found != names {
                return Err(format!(
                    "{}: the table names {names:?}, the definitions {found:?}",
                    f.path
                ));
            }
        }
        let node = root.pointer_mut(&ptr).expect("located above");
        apply(f, node)?;
    }
    // The defaults of whole objects (`fluid`, `solver`) repeat their
    // fields' defaults, in f32 noise (0.019999999552965164): left out.
    strip_object_defaults(&mut root);
    Ok(root)
}

/// The names an enum node takes (`enum`, or `oneOf` of `const`s).
fn names_at(root: &Value, ptr: &str) -> Vec<String> {
    let at = resolve(root, ptr.to_string());
    let node = root.pointer(&at).cloned().unwrap_or(Value::Null);
    let mut out: Vec<String> = node
        .get("enum")
        .and_then(Value::as_array)
        .into_iter()
        .flatten()
        .filter_map(|v| v.as_str().map(String::from))
        .collect();
    for alt in node
        .get("oneOf")
        .and_then(Value::as_array)
        .into_iter()
        .flatten()
    {
        out.extend(
            alt.get("const")
                .or_else(|| alt.get("enum").and_then(|e| e.get(0)))
                .and_then(Value::as_str)
                .map(String::from),
        );
    }
    out
}

fn strip_object_defaults(v: &mut Value) {
    match v {
        Value::Object(map) => {
            if map.get("default").is_some_and(Value::is_object) {
                map.remove("default");
            }
            map.values_mut().for_each(strip_object_defaults);
        }
        Value::Array(list) => list.iter_mut().for_each(strip_object_defaults),
        _ => {}
    }
}

/// `containers[].tilt_deg` → `containers`, `[]`, `tilt_deg`.
fn segments(path: &str) -> Vec<&str> {
    let mut out = Vec::new();
    for part in path.split('.') {
        match part.strip_suffix("[]") {
            Some(name) => {
                out.push(name);
                out.push("[]");
            }
            None => out.push(part),
        }
    }
    out
}

/// Follows `$ref`s into `$defs` from the node at `ptr`.
fn resolve(root: &Value, mut ptr: String) -> String {
    while let Some(r) = root
        .pointer(&ptr)
        .and_then(|n| n.get("$ref"))
        .and_then(Value::as_str)
    {
        ptr = r.trim_start_matches('#').to_string();
    }
    ptr
}

/// The alternatives of a node (`anyOf`, `oneOf`) other than `null`.
fn alternatives(root: &Value, ptr: &str) -> Vec<String> {
    let mut out = Vec::new();
    for key in ["anyOf", "oneOf"] {
        if let Some(list) = root.pointer(ptr).and_then(|n| n.get(key)) {
            for (k, alt) in list.as_array().into_iter().flatten().enumerate() {
                if alt.get("type") != Some(&json!("null")) {
                    out.push(format!("{ptr}/{key}/{k}"));
                }
            }
        }
    }
    out
}

/// The JSON pointer of the schema node at `segs` below `ptr`.
fn locate(root: &Value, ptr: &str, segs: &[&str]) -> Option<String> {
    let Some((seg, rest)) = segs.split_first() else {
        return Some(ptr.to_string());
    };
    let at = resolve(root, ptr.to_string());
    let node = root.pointer(&at)?;
    if *seg == "[]" {
        if node.get("items").is_some() {
            return locate(root, &format!("{at}/items"), rest);
        }
    } else if node.get("properties").and_then(|p| p.get(*seg)).is_some() {
        return locate(root, &format!("{at}/properties/{seg}"), rest);
    }
    alternatives(root, &at)
        .iter()
        .find_map(|alt| locate(root, alt, segs))
}

/// Collects into `out` the paths of fields below `ptr` (at `path`) that
/// no table entry covers.
fn leaves(root: &Value, ptr: &str, path: &str, out: &mut Vec<String>) {
    let at = resolve(root, ptr.to_string());
    let Some(node) = root.pointer(&at) else {
        return;
    };
    if let Some(props) = node.get("properties").and_then(Value::as_object) {
        for key in props.keys() {
            let p = if path.is_empty() {
                key.clone()
            } else {
                format!("{path}.{key}")
            };
            let list = format!("{p}[]");
            if FIELDS.iter().any(|f| f.path == p || f.path == list) {
                continue;
            }
            let below = format!("{at}/properties/{key}");
            let before = out.len();
            let mut inner = Vec::new();
            descend(root, &below, &p, &mut inner);
            if inner.is_empty() {
                // Nothing below it that is an object: a leaf the table lacks.
                out.truncate(before);
                out.push(p);
            } else {
                out.extend(inner.into_iter().flatten());
            }
        }
    }
    for alt in alternatives(root, &at) {
        leaves(root, &alt, path, out);
    }
}

/// The uncovered fields of the objects under the node at `ptr`: one
/// entry per object found (empty where all its fields are covered), none
/// where the node holds no object (it is a leaf).
fn descend(root: &Value, ptr: &str, path: &str, found: &mut Vec<Vec<String>>) {
    let at = resolve(root, ptr.to_string());
    let Some(node) = root.pointer(&at) else {
        return;
    };
    if node.get("properties").is_some() {
        let mut out = Vec::new();
        leaves(root, &at, path, &mut out);
        found.push(out);
        return;
    }
    if node.get("items").is_some() {
        descend(root, &format!("{at}/items"), &format!("{path}[]"), found);
    }
    for alt in alternatives(root, &at) {
        descend(root, &alt, path, found);
    }
}

/// A table bound as a JSON number: the f32's shortest decimal (0.1, not
/// 0.10000000149011612).
fn bound(v: f32) -> Value {
    let x: f64 = v.to_string().parse().expect("a float's Display parses");
    json!(x)
}

/// Writes the field's range, default and description into its node.
fn apply(f: &Field, node: &mut Value) -> Result<(), String> {
    let obj = node
        .as_object_mut()
        .ok_or_else(|| format!("{}: its schema is not an object", f.path))?;
    match f.range {
        Range::Number { lo, hi } => {
            obj.insert("minimum".into(), bound(lo));
            obj.insert("maximum".into(), bound(hi));
        }
        Range::Positive { hi } => {
            obj.insert("exclusiveMinimum".into(), json!(0));
            obj.insert("maximum".into(), bound(hi));
        }
        Range::Integer { lo, hi } => {
            obj.insert("minimum".into(), json!(lo));
            obj.insert("maximum".into(), json!(hi));
        }
        Range::Pair { lo, hi } => {
            let items = obj
                .get_mut("items")
                .and_then(Value::as_object_mut)
                .ok_or_else(|| format!("{}: a pair, but its schema is not a list", f.path))?;
            items.insert("minimum".into(), bound(lo));
            items.insert("maximum".into(), bound(hi));
        }
        Range::Names(_) | Range::Bool | Range::Described => {}
    }
    match f.default.json() {
        Some(json) => {
            let v: Value = serde_json::from_str(json)
                .map_err(|e| format!("{}: its default {json} is not JSON: {e}", f.path))?;
            obj.insert("default".into(), v);
        }
        None => {
            obj.remove("default");
        }
    }
    obj.insert("description".into(), json!(description(f)));
    Ok(())
}

/// The field's description: its note, unit, range and default in one
/// line (what an editor shows on hover).
pub fn description(f: &Field) -> String {
    let mut parts = vec![plain(f.note)];
    if !f.unit.is_empty() && f.unit != "name" && f.unit != "bool" {
        parts.push(format!("Unit: {}.", plain(f.unit)));
    }
    let range = f.range.text();
    if !range.is_empty() {
        parts.push(format!("Range: {}.", plain(&range)));
    }
    let default = f.default.text();
    if default != "–" {
        parts.push(format!("Default: {}.", plain(&default)));
    }
    // A sentence starts with a capital, unless its first word is a symbol
    // (ρ_air, s_corr's).
    let word = parts[0].split(' ').next().unwrap_or("");
    if word.bytes().all(|b| b.is_ascii_alphabetic() || b == b'\'') {
        let mut c = parts[0].chars();
        if let Some(first) = c.next() {
            parts[0] = first.to_ascii_uppercase().to_string() + c.as_str();
        }
    }
    if !parts[0].ends_with('.') {
        parts[0].push('.');
    }
    parts.join(" ")
}

/// Markdown without its code marks and escapes, for plain-text tooltips.
fn plain(s: &str) -> String {
    s.replace('`', "").replace("\\|", "|")
}

/// The Markdown table of the fields whose paths start with `prefix`
/// (shown without it), leaving out those that start with any of `skip`.
pub fn markdown_table(prefix: &str, skip: &[&str]) -> String {
    let mut out = String::from("| field | unit | default | range |\n|---|---|---|---|\n");
    for f in FIELDS {
        let Some(path) = f.path.strip_prefix(prefix) else {
            continue;
        };
        if skip.iter().any(|s| f.path.starts_with(s)) {
            continue;
        }
        let range = f.range.text();
        let range = match (range.is_empty(), f.note.is_empty()) {
            (true, _) => f.note.to_string(),
            (false, true) => range,
            (false, false) => format!("{range}; {}", f.note),
        };
        let unit = if f.unit.is_empty() { "–" } else { f.unit };
        out.push_str(&format!(
            "| `{path}` | {unit} | {} | {range} |\n",
            f.default.text()
        ));
    }
    out
}

/// Replaces what lies between the `<!-- NAME:begin -->` and
/// `<!-- NAME:end -->` lines of `doc` with `body`.
pub fn replace_between(doc: &str, name: &str, body: &str) -> Result<String, String> {
    let (begin, end) = (
        format!("<!-- {name}:begin -->\n"),
        format!("<!-- {name}:end -->"),
    );
    let a = doc
        .find(&begin)
        .ok_or_else(|| format!("no `{}` line", begin.trim_end()))?
        + begin.len();
    let b = doc[a..]
        .find(&end)
        .ok_or_else(|| format!("no `{end}` line after the begin line"))?
        + a;
    Ok(format!("{}{body}{}", &doc[..a], &doc[b..]))
}

/// TypeScript: every numeric field's unit, range and default, for the
/// browser app to check its own parameter ranges against.
pub fn typescript() -> String {
    let mut out = String::from(
        "// Generated from crates/rill/src/def/fields.rs by\n\
         // `RILL_BLESS=1 cargo test -p rill-scene --test generated`; do not edit.\n\
         // The scene fields' units, ranges and defaults, for the app's parameters\n\
         // to be checked against (web/test/unit/scene-fields.test.ts).\n\n\
         /** A numeric scene field: its range [min, max] (each component, for a\n \
         * pair), `exclusiveMin` where the range is (min, max]. */\n\
         export interface SceneField {\n  readonly unit: string;\n  readonly min: number;\n  \
         readonly max: number;\n  readonly exclusiveMin: boolean;\n  readonly integer: boolean;\n  \
         readonly default?: number | readonly number[];\n}\n\n\
         export const SCENE_FIELDS = {\n",
    );
    for f in FIELDS {
        let (min, max, excl, int) = match f.range {
            Range::Number { lo, hi } | Range::Pair { lo, hi } => {
                (bound(lo), bound(hi), false, false)
            }
            Range::Positive { hi } => (json!(0), bound(hi), true, false),
            Range::Integer { lo, hi } => (json!(lo), json!(hi), false, true),
            _ => continue,
        };
        let default = match f.default.json() {
            Some(j) => format!(", default: {}", j.replace(',', ", ").replace(",  ", ", ")),
            None => String::new(),
        };
        out.push_str(&format!(
            "  '{}': {{ unit: {}, min: {min}, max: {max}, exclusiveMin: {excl}, integer: {int}{default} }},\n",
            f.path,
            serde_json::to_string(f.unit).expect("a string serialises"),
        ));
    }
    out.push_str("} as const satisfies Record<string, SceneField>;\n\n");
    out.push_str("/** The path of a numeric scene field. */\n");
    out.push_str("export type SceneFieldPath = keyof typeof SCENE_FIELDS;\n");
    out
}

/// The default of every field that has one, as a JSON value, by path.
pub fn defaults() -> Map<String, Value> {
    FIELDS
        .iter()
        .filter_map(|f| {
            let j = f.default.json()?;
            Some((
                f.path.to_string(),
                serde_json::from_str(j).expect("defaults are JSON (checked by scene_schema)"),
            ))
        })
        .collect()
}
