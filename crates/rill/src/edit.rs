//! Edits of a running world's rigid bodies: add, drag, release, clear
//! (the app's Bodies tool), and the states another engine gives the bodies
//! it moves (`BodyDef::external`). Above the state they change, so the state
//! modules need not know the whole simulation.

use crate::bodies::engine::BodyState;
use crate::bodies::{Body, Drag, MAX_BODY_SPEED, MAX_BODY_TURN};
use crate::def::body::{self as def, BodyDef};
use crate::def::DefError;
use crate::geometry::point_in_polygon;
use crate::math::Vec2;
use crate::sim::Sim;

/// Adds the body `d` to a running world; `field` names it in errors
/// (`bodies[5]`). Refused, changing nothing, unless it is valid, wholly
/// inside a closed container at its current pose, clear of the other
/// bodies, and clear of the liquid by half a spacing (drop it above the
/// surface: a body that appeared inside the liquid would have to push it
/// away at once). Returns the body's index.
pub fn add_body(sim: &mut Sim, d: &BodyDef, field: &str) -> Result<usize, DefError> {
    let dx = sim.params.spacing;
    d.validate(field, dx)?;
    if d.motion.is_some() {
        return Err(DefError {
            field: format!("{field}.motion"),
            message: "a body with a prescribed motion is given in the scene, not added while \
                      the world runs (its schedule is in scene time)"
                .into(),
        });
    }
    if sim.bodies.len() >= def::MAX_BODIES {
        return Err(DefError {
            field: field.into(),
            message: format!(
                "there are already {} bodies, the most allowed",
                def::MAX_BODIES
            ),
        });
    }
    let outline = d.world_outline(dx);
    let inside = sim.containers.iter().filter(|c| c.closed).any(|c| {
        outline.iter().all(|&p| c.contains(p))
            && !c
                .world_outline()
                .iter()
                .any(|&q| point_in_polygon(q, &outline))
    });
    let refuse = |message: String| {
        Err(DefError {
            field: format!("{field}.position"),
            message,
        })
    };
    if !inside {
        return refuse("the body is not wholly inside a closed container".into());
    }
    for (j, o) in sim.bodies.list.iter().enumerate() {
        let other = o.world_outline();
        if outline.iter().any(|&q| point_in_polygon(q, &other))
            || other.iter().any(|&q| point_in_polygon(q, &outline))
        {
            return refuse(format!("the body overlaps bodies[{j}]"));
        }
    }
    let probe = Body::new(d, &sim.params);
    let n = covered(sim, &probe);
    if n > 0 {
        return refuse(format!("the body would cover {n} particles of liquid"));
    }
    let k = sim
        .bodies
        .add(d, &sim.params, &sim.containers, &mut sim.boundary)?;
    sim.invalidate_neighbours();
    Ok(k)
}

/// The liquid particles inside `body` or within half a spacing of it.
fn covered(sim: &Sim, body: &Body) -> usize {
    let dx = sim.params.spacing;
    let wet = sim.fluid.x.iter().filter(|&&p| {
        (p - body.state.position).length() <= body.radius + dx
            && (body.contains(p) || body.outline_distance(p) < 0.5 * dx)
    });
    wet.count()
}

/// Checks that body `k` is moved by another engine and that `s` is a
/// state it may take; returns its field name.
fn external_state(sim: &Sim, k: usize, s: &BodyState) -> Result<String, DefError> {
    let field = body_field(sim, k)?;
    if !sim.bodies.list[k].def.external {
        return Err(DefError {
            field: format!("{field}.external"),
            message: "rill moves this body itself; only a body given with \"external\": true \
                      takes its state from another engine"
                .into(),
        });
    }
    let f = format!("{field}.state");
    let range = crate::def::check_range;
    let xy = |v: Vec2| [v.x, v.y];
    let (v, components) = (MAX_BODY_SPEED, crate::def::check_components);
    components(&format!("{f}.position"), xy(s.position), -1e4, 1e4, "m")?;
    range(&format!("{f}.angle"), s.angle, -1e4, 1e4, "rad")?;
    components(&format!("{f}.velocity"), xy(s.velocity), -v, v, "m/s")?;
    range(
        &format!("{f}.omega"),
        s.omega,
        -MAX_BODY_TURN,
        MAX_BODY_TURN,
        "rad/s",
    )?;
    Ok(field)
}

/// Puts external body `k` at `s` (see `World::set_body_state`). Refused,
/// changing nothing, for a body rill moves itself, a value that is not
/// finite or out of range, and a jump of over two spacings onto liquid.
pub fn set_body_state(sim: &mut Sim, k: usize, s: BodyState) -> Result<(), DefError> {
    let field = external_state(sim, k, &s)?;
    let dx = sim.params.spacing;
    let jump = (s.position - sim.bodies.list[k].state.position).length();
    // The other engine's state differs from rill's own integration by its
    // contacts and its integrator, a fraction of a spacing a frame; a
    // longer jump is a teleport, and must not land on the liquid.
    if jump > 2.0 * dx {
        let old = core::mem::replace(&mut sim.bodies.list[k].state, s);
        let n = covered(sim, &sim.bodies.list[k]);
        sim.bodies.list[k].state = old;
        if n > 0 {
            return Err(DefError {
                field: format!("{field}.state.position"),
                message: format!(
                    "a jump of {jump} m onto {n} particles of liquid, which the body would \
                     trap; move it there through the liquid, or put it above the surface"
                ),
            });
        }
    }
    sim.bodies.place(k, s, &mut sim.boundary);
    // The lists the next substep's forces start from hold for moves within
    // half a spacing, as a substep's own moves.
    if jump > 0.5 * dx {
        sim.invalidate_neighbours();
    }
    Ok(())
}

/// Body `k` of `sim`, or an error naming it if there is none.
fn body_field(sim: &Sim, k: usize) -> Result<String, DefError> {
    let n = sim.bodies.len();
    if k < n {
        Ok(format!("bodies[{k}]"))
    } else {
        Err(DefError {
            field: format!("bodies[{k}]"),
            message: format!("there are only {n} bodies"),
        })
    }
}

/// Starts or moves a drag of body `k` (see [`Drag`]): its point
/// `grab_local` (body frame, m, within the body's extent) is pulled
/// towards `target` (world, m) from the next substep on. Refused, changing
/// nothing, for a bad index or a coordinate that is not finite or out of
/// range.
pub fn drag_body(sim: &mut Sim, k: usize, grab_local: Vec2, target: Vec2) -> Result<(), DefError> {
    let field = body_field(sim, k)?;
    let b = &sim.bodies.list[k];
    if b.def.external {
        return Err(DefError {
            field: format!("{field}.external"),
            message: "another engine moves the body: drag it there".into(),
        });
    }
    if b.is_kinematic() {
        return Err(DefError {
            field: format!("{field}.motion"),
            message: "the body follows its prescribed motion: it cannot be dragged".into(),
        });
    }
    for (a, v) in [("x", grab_local.x), ("y", grab_local.y)] {
        crate::def::check_range(
            &format!("{field}.drag.grab_local.{a}"),
            v,
            -b.radius,
            b.radius,
            "m",
        )?;
    }
    if grab_local.length() > b.radius {
        return Err(DefError {
            field: format!("{field}.drag.grab_local"),
            message: format!(
                "({}, {}) m is farther than {} m (the body's extent) from its centre",
                grab_local.x, grab_local.y, b.radius
            ),
        });
    }
    for (a, v) in [("x", target.x), ("y", target.y)] {
        crate::def::check_range(&format!("{field}.drag.target.{a}"), v, -1e4, 1e4, "m")?;
    }
    sim.bodies.list[k].drag = Some(Drag { grab_local, target });
    Ok(())
}

/// Ends the drag of body `k`, if any: it goes on with the velocity it has
/// (a drag that moved it throws it). Refused for a bad index.
pub fn release_body(sim: &mut Sim, k: usize) -> Result<(), DefError> {
    body_field(sim, k)?;
    sim.bodies.list[k].drag = None;
    Ok(())
}

/// Removes every body (and the rigid-body engine with them); the walls are
/// sampled anew without the bodies' particles.
pub fn clear_bodies(sim: &mut Sim) {
    if sim.bodies.is_empty() {
        return;
    }
    sim.bodies = sim.bodies.emptied();
    sim.resample_walls();
}
