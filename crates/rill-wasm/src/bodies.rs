//! Rigid bodies for the app: their states for drawing, their outlines, and
//! dropping new ones in (conventions as in the crate's documentation).

use crate::{fail, handle, registered, set_error, WorldId};
use rill::Vec2;
use std::cell::RefCell;

/// f32 per body at [`rill_bodies`].
pub const BODY_FLOATS: usize = 10;

thread_local! {
    /// The last [`rill_bodies`] and [`rill_body_outline`] answers.
    static STATES: RefCell<Vec<f32>> = const { RefCell::new(Vec::new()) };
    static OUTLINE: RefCell<Vec<f32>> = const { RefCell::new(Vec::new()) };
}

/// Body `k` of world `h`, or `None` with the error set for a bad index.
fn body(h: &crate::Handle, k: u32) -> Option<&rill::bodies::Body> {
    let b = h.world.bodies().get(k as usize);
    if b.is_none() {
        set_error(format!(
            "bodies[{k}]: there are only {} bodies",
            h.world.bodies().len()
        ));
    }
    b
}

/// Every body's state, [`BODY_FLOATS`] f32 each: centre of mass x, y (m),
/// angle (rad), velocity x, y (m/s), angular velocity (rad/s), submerged
/// fraction, buoyant force (N/m), drag x, y (N/m) (see
/// `rill::measure::bodies::BodyReadout`). Valid until the next call.
#[no_mangle]
pub extern "C" fn rill_bodies(h: WorldId) -> *const f32 {
    let Some(h) = handle(h) else {
        return std::ptr::null();
    };
    let w = &h.world;
    STATES.with(|s| {
        let mut s = s.borrow_mut();
        s.clear();
        for k in 0..w.bodies().len() {
            let r = rill::measure::bodies::readout(w, k).unwrap_or_default();
            s.extend_from_slice(&[
                r.position.x,
                r.position.y,
                r.angle,
                r.velocity.x,
                r.velocity.y,
                r.omega,
                r.submerged_fraction,
                r.buoyancy,
                r.drag.x,
                r.drag.y,
            ]);
        }
        s.as_ptr()
    })
}

/// Body `k`'s outline as the liquid sees it, x, y pairs in its own frame
/// (centre of mass at the origin, angle 0), m; draw it at the position and
/// angle of [`rill_bodies`]. Its length is [`rill_body_outline_len`]. Null,
/// with the error set, for a bad index. Valid until the next call.
#[no_mangle]
pub extern "C" fn rill_body_outline(h: WorldId, k: u32) -> *const f32 {
    let Some(h) = handle(h) else {
        return std::ptr::null();
    };
    let Some(b) = body(h, k) else {
        return std::ptr::null();
    };
    OUTLINE.with(|o| {
        let mut o = o.borrow_mut();
        o.clear();
        o.extend(b.outline.iter().flat_map(|p| [p.x, p.y]));
        o.as_ptr()
    })
}

/// Number of f32 at [`rill_body_outline`] for body `k` (0 for a bad index).
#[no_mangle]
pub extern "C" fn rill_body_outline_len(h: WorldId, k: u32) -> u32 {
    handle(h)
        .and_then(|h| {
            h.world
                .bodies()
                .get(k as usize)
                .map(|b| 2 * b.outline.len() as u32)
        })
        .unwrap_or(0)
}

/// Drops in a body given as JSON (`len` bytes at `ptr`), the format of an
/// entry of a scene's `bodies`, e.g.
/// `{"shape": {"box": {"width": 0.1, "height": 0.05}}, "density": 600,
/// "position": [0.2, 0.5]}`. Returns its index, or −1 with the error set
/// (a bad field; a body outside every closed container, over another body,
/// or over the liquid).
///
/// The JSON must lie inside a buffer from [`crate::rill_alloc`].
#[no_mangle]
pub extern "C" fn rill_add_body(h: WorldId, ptr: *const u8, len: usize) -> i32 {
    let Some(h) = handle(h) else {
        return -1;
    };
    let Some(bytes) = registered(ptr, len, "body") else {
        return -1;
    };
    let Ok(text) = std::str::from_utf8(bytes) else {
        set_error("body: is not UTF-8 text");
        return -1;
    };
    match rill_scene::body_from_json(text).and_then(|d| h.world.add_body(d)) {
        Ok(k) => k as i32,
        Err(e) => {
            fail(&e);
            -1
        }
    }
}

/// Starts or moves a drag of body `k`: its point (`gx`, `gy`) in the
/// body's own frame (as [`rill_body_outline`]), m, is pulled towards the
/// world point (`tx`, `ty`), m, by a stiff critically damped spring whose
/// force is capped in proportion to the body's mass (see
/// `rill::bodies::Drag`). Call it again as the pointer moves. Returns 1, or
/// 0 with the error set (a bad index, a coordinate not finite or off the
/// body), changing nothing.
#[no_mangle]
pub extern "C" fn rill_drag_body(h: WorldId, k: u32, gx: f32, gy: f32, tx: f32, ty: f32) -> i32 {
    let Some(h) = handle(h) else {
        return 0;
    };
    h.world
        .drag_body(k as usize, Vec2::new(gx, gy), Vec2::new(tx, ty))
        .map_or_else(|e| fail(&e), |()| 1)
}

/// Lets go of body `k`: it keeps the velocity it has, so a drag can throw
/// it. Returns 1, or 0 with the error set for a bad index.
#[no_mangle]
pub extern "C" fn rill_release_body(h: WorldId, k: u32) -> i32 {
    let Some(h) = handle(h) else {
        return 0;
    };
    h.world
        .release_body(k as usize)
        .map_or_else(|e| fail(&e), |()| 1)
}

/// Gives body `k`, moved by another rigid-body engine (`"external": true`
/// in its JSON), the state that engine has now: centre of mass `x`, `y`
/// (m), `angle` (rad, counter-clockwise), velocity `vx`, `vy` (m/s),
/// angular velocity `omega` (rad/s). In the next [`crate::rill_step`] the
/// body moves freely under gravity and the liquid, meeting no wall; then
/// [`rill_body_force`] gives the liquid's mean force and torque over that
/// step for the other engine to apply in its own (see
/// `rill::World::set_body_state`). Returns 1, or 0 with the error set,
/// changing nothing (a body rill moves itself, a value not finite or out
/// of range, a jump onto the liquid).
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub extern "C" fn rill_set_body_state(
    h: WorldId,
    k: u32,
    x: f32,
    y: f32,
    angle: f32,
    vx: f32,
    vy: f32,
    omega: f32,
) -> i32 {
    let Some(h) = handle(h) else {
        return 0;
    };
    let s = rill::BodyState {
        position: Vec2::new(x, y),
        angle,
        velocity: Vec2::new(vx, vy),
        omega,
    };
    h.world
        .set_body_state(k as usize, s)
        .map_or_else(|e| fail(&e), |()| 1)
}

/// Readout: the liquid's force on body `k`, averaged over the last step,
/// 3 values at [`crate::rill_out`]: force x, y (N per metre of depth) and
/// torque about the centre of mass (N·m per metre, counter-clockwise).
/// Returns 1, or 0 with the error set for a bad index.
#[no_mangle]
pub extern "C" fn rill_body_force(h: WorldId, k: u32) -> i32 {
    let Some(h) = handle(h) else {
        return 0;
    };
    let Some(f) = body(h, k).map(|b| b.fluid_force) else {
        return 0;
    };
    let t = f.total();
    h.put([t.x as f64, t.y as f64, f.torque as f64])
}

/// Removes every body. Returns 1 (0 for a bad handle).
#[no_mangle]
pub extern "C" fn rill_clear_bodies(h: WorldId) -> i32 {
    let Some(h) = handle(h) else {
        return 0;
    };
    h.world.clear_bodies();
    1
}

#[cfg(test)]
mod tests {

    /// Adds the body given as JSON, through a buffer from `rill_alloc` as
    /// JavaScript does.
    fn add_body(h: WorldId, json: &str) -> i32 {
        crate::with_text(json, |p, n| rill_add_body(h, p, n))
    }

    use super::*;
    use crate::last_error;

    const SCENE: &str = r#"{
        "fluid": { "spacing": 0.02 },
        "solver": { "method": "dfsph" },
        "containers": [ { "outline": [[0, 0], [1, 0], [1, 1], [0, 1]] } ],
        "blocks": [ { "min": [0, 0], "max": [1, 0.3] } ]
    }"#;

    #[test]
    fn a_body_dropped_in_floats_and_is_read_back() {
        let h = crate::tests::world(SCENE);
        assert!(h != 0);
        let body = r#"{"shape": {"box": {"width": 0.2, "height": 0.1}}, "density": 500, "position": [0.5, 0.5]}"#;
        assert_eq!(add_body(h, body), 0);
        // Over the liquid: refused, with the field named.
        let wet =
            r#"{"shape": {"ball": {"radius": 0.05}}, "density": 500, "position": [0.5, 0.1]}"#;
        assert_eq!(add_body(h, wet), -1);
        assert!(last_error().starts_with("bodies[1].position"));
        let bad = r#"{"shape": {"box": {"width": 0.2}}, "density": 500, "position": [0.5, 0.5]}"#;
        assert_eq!(add_body(h, bad), -1);
        assert_eq!(crate::scalars(h).body_count as u32, 1);
        assert_eq!(rill_body_outline_len(h, 0), 8);
        for _ in 0..60 {
            assert_eq!(crate::rill_step(h, 1.0 / 60.0), 1);
        }
        let s = unsafe { std::slice::from_raw_parts(rill_bodies(h), BODY_FLOATS) };
        // Fell 0.15 m onto the water and floats: its centre is near the
        // surface (0.3 m), not on the floor.
        assert!(s[1] > 0.25 && s[1] < 0.4, "y = {}", s[1]);
        crate::rill_world_free(h);
    }

    #[test]
    fn another_engine_sets_an_external_body_and_reads_the_force() {
        // A box moved by "another engine", in the water at half its height.
        let scene = SCENE.replace(
            r#""blocks""#,
            r#""bodies": [{"shape": {"box": {"width": 0.2, "height": 0.1}}, "density": 500,
                "position": [0.5, 0.3], "external": true}], "blocks""#,
        );
        let h = crate::tests::world(&scene);
        assert!(h != 0, "{}", last_error());
        let own = r#"{"shape": {"box": {"width": 0.1, "height": 0.1}}, "density": 500, "position": [0.2, 0.5]}"#;
        assert_eq!(add_body(h, own), 1);
        assert_eq!(rill_set_body_state(h, 1, 0.2, 0.5, 0.0, 0.0, 0.0, 0.0), 0);
        assert!(
            last_error().starts_with("bodies[1].external"),
            "{}",
            last_error()
        );
        assert_eq!(
            rill_set_body_state(h, 0, 0.5, 0.3, f32::NAN, 0.0, 0.0, 0.0),
            0
        );
        assert!(
            last_error().starts_with("bodies[0].state.angle"),
            "{}",
            last_error()
        );
        // A jump into the liquid is refused: the body would trap it.
        assert_eq!(rill_set_body_state(h, 0, 0.8, 0.15, 0.0, 0.0, 0.0, 0.0), 0);
        assert!(
            last_error().contains("particles of liquid"),
            "{}",
            last_error()
        );
        // Held back in the water at half its height every frame: the liquid
        // pushes it up by about the weight of the water it displaces
        // (0.2 × 0.05 m² × 1000 kg/m³ × 9.81 m/s² = 98 N/m).
        let h2 = crate::tests::world(&scene);
        for _ in 0..60 {
            assert_eq!(rill_set_body_state(h2, 0, 0.5, 0.3, 0.0, 0.0, 0.0, 0.0), 1);
            assert_eq!(crate::rill_step(h2, 1.0 / 60.0), 1);
        }
        assert_eq!(rill_body_force(h2, 0), 1);
        let f = unsafe { crate::tests::out(h2) };
        assert_eq!(f.len(), 3);
        assert!(f[1] > 80.0 && f[1] < 110.0, "force {f:?}");
        assert_eq!(rill_body_force(h2, 5), 0);
        crate::rill_world_free(h);
        crate::rill_world_free(h2);
    }

    #[test]
    fn a_body_is_dragged_released_and_cleared() {
        let h = crate::tests::world(SCENE);
        assert!(h != 0);
        let body = r#"{"shape": {"box": {"width": 0.1, "height": 0.1}}, "density": 2700, "position": [0.3, 0.6]}"#;
        assert_eq!(add_body(h, body), 0);
        // Aluminium, held in the air at (0.7, 0.7) by its centre: it does
        // not fall, and ends up there.
        for _ in 0..60 {
            assert_eq!(rill_drag_body(h, 0, 0.0, 0.0, 0.7, 0.7), 1);
            assert_eq!(crate::rill_step(h, 1.0 / 60.0), 1);
        }
        let s = unsafe { std::slice::from_raw_parts(rill_bodies(h), BODY_FLOATS) };
        let off = (s[0] - 0.7).hypot(s[1] - 0.7);
        assert!(off < 0.02, "{off} m from the target");
        // Refusals name the field; nothing changes.
        assert_eq!(rill_drag_body(h, 3, 0.0, 0.0, 0.7, 0.7), 0);
        assert!(last_error().starts_with("bodies[3]"), "{}", last_error());
        assert_eq!(rill_drag_body(h, 0, f32::NAN, 0.0, 0.7, 0.7), 0);
        assert!(
            last_error().starts_with("bodies[0].drag.grab_local.x"),
            "{}",
            last_error()
        );
        assert_eq!(rill_release_body(h, 9), 0);
        assert!(last_error().starts_with("bodies[9]"), "{}", last_error());
        // Let go: it falls, into the water, to the floor.
        assert_eq!(rill_release_body(h, 0), 1);
        for _ in 0..120 {
            assert_eq!(crate::rill_step(h, 1.0 / 60.0), 1);
        }
        let s = unsafe { std::slice::from_raw_parts(rill_bodies(h), BODY_FLOATS) };
        assert!(s[1] < 0.1, "y = {} after release", s[1]);
        assert_eq!(rill_clear_bodies(h), 1);
        assert_eq!(crate::scalars(h).body_count as u32, 0);
        assert_eq!(crate::rill_step(h, 1.0 / 60.0), 1);
        crate::rill_world_free(h);
    }
}
