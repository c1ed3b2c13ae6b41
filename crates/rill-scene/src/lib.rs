//! Scene files: JSON text → [`rill::SceneDef`], checked.
//!
//! Every error names the field (`fluid.spacing`, `containers[0].outline`)
//! and what is wrong with it: a wrong type, an unknown field or method name,
//! a value out of range, impossible geometry.

pub mod schema;

use rill::{DefError, SceneDef};

/// Parses and validates a scene. The error's `field` is the JSON path.
pub fn from_json(text: &str) -> Result<SceneDef, DefError> {
    let de = &mut serde_json::Deserializer::from_str(text);
    let def: SceneDef = serde_path_to_error::deserialize(de).map_err(|e| {
        let path = e.path().to_string();
        let inner = e.into_inner();
        // serde_json reports positions; keep them, they help in long files.
        DefError {
            // "." is the root; "?" a syntax error before any field; ""
            // an unknown field named "" at the root.
            field: if path.is_empty() || path == "." || path == "?" {
                "(scene)".to_string()
            } else {
                path
            },
            message: inner.to_string(),
        }
    })?;
    def.validate()?;
    Ok(def)
}

/// Parses one body (the JSON of an entry of a scene's `bodies`), e.g. for
/// `World::add_body`. The error's `field` is the JSON path under `body`;
/// the world checks the values when the body is added.
pub fn body_from_json(text: &str) -> Result<rill::BodyDef, DefError> {
    let de = &mut serde_json::Deserializer::from_str(text);
    serde_path_to_error::deserialize(de).map_err(|e| {
        let path = e.path().to_string();
        DefError {
            field: if path.is_empty() || path == "." || path == "?" {
                "body".to_string()
            } else {
                format!("body.{path}")
            },
            message: e.into_inner().to_string(),
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const OK: &str = r#"{
        "fluid": {"spacing": 0.05},
        "containers": [{"outline": [[0,0],[1,0],[1,1],[0,1]]}],
        "blocks": [{"min": [0,0], "max": [0.5,0.5]}]
    }"#;

    fn field_of(text: &str) -> String {
        from_json(text).unwrap_err().field
    }

    #[test]
    fn accepts_a_good_scene() {
        let d = from_json(OK).unwrap();
        assert_eq!(d.initial_particles(), 100);
    }

    #[test]
    fn wrong_type_names_the_field() {
        let e = from_json(&OK.replace(r#""spacing": 0.05"#, r#""spacing": "small""#)).unwrap_err();
        assert_eq!(e.field, "fluid.spacing");
        assert!(e.message.contains("invalid type"), "{e}");
    }

    #[test]
    fn nan_and_negative_spacing_are_refused() {
        // JSON has no NaN literal: the parser refuses it at the field.
        assert_eq!(field_of(&OK.replace("0.05", "NaN")), "fluid.spacing");
        let e = from_json(&OK.replace("0.05", "-0.05")).unwrap_err();
        assert_eq!(e.field, "fluid.spacing");
        assert!(e.message.contains("out of range"), "{e}");
    }

    #[test]
    fn unknown_method_and_field_are_refused() {
        let e = from_json(&OK.replace(r#""fluid""#, r#""solver": {"method": "sph9000"}, "fluid""#))
            .unwrap_err();
        assert_eq!(e.field, "solver.method");
        assert!(e.message.contains("unknown variant"), "{e}");
        let e = from_json(&OK.replace(r#""spacing""#, r#""spacnig""#)).unwrap_err();
        assert!(e.message.contains("unknown field"), "{e}");
    }

    #[test]
    fn an_unknown_field_named_nothing_is_refused_at_the_top() {
        // Found by `fuzz_scenes.rs` (a quote inserted before a key): the
        // path of an unknown key "" at the root is empty, and the error
        // named no field.
        let e = from_json(&OK.replacen('{', r#"{"": 1,"#, 1)).unwrap_err();
        assert_eq!(e.field, "(scene)");
        assert!(e.message.contains("unknown field"), "{e}");
        let e = body_from_json(r#"{"": 1}"#).unwrap_err();
        assert_eq!(e.field, "body");
    }

    #[test]
    fn self_intersecting_container_is_refused() {
        let e = from_json(&OK.replace("[[0,0],[1,0],[1,1],[0,1]]", "[[0,0],[1,1],[1,0],[0,1]]"))
            .unwrap_err();
        assert_eq!(e.field, "containers[0].outline");
        assert!(e.message.contains("self-intersects"), "{e}");
    }

    #[test]
    fn block_outside_container_is_refused() {
        let e = from_json(&OK.replace(r#""max": [0.5,0.5]"#, r#""max": [1.5,0.5]"#)).unwrap_err();
        assert_eq!(e.field, "blocks[0]");
    }

    #[test]
    fn a_world_too_large_for_memory_is_refused() {
        let e = from_json(&OK.replace(
            "[[0,0],[1,0],[1,1],[0,1]]",
            "[[0,0],[9000,0],[9000,9000],[0,9000]]",
        ))
        .unwrap_err();
        assert_eq!(e.field, "containers");
        assert!(e.message.contains("grid cells"), "{e}");
    }

    #[test]
    fn out_of_range_gravity_is_refused() {
        let e =
            from_json(&OK.replace(r#""fluid""#, r#""gravity": [0, -1000], "fluid""#)).unwrap_err();
        assert_eq!(e.field, "gravity[1]");
    }
}
