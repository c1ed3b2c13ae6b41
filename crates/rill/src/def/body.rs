//! Scene definitions of rigid bodies: plain data with documented units,
//! defaults and ranges, checked by [`BodyDef::validate`].

use super::{check_range, err, fields, DefError, MotionDef};
use crate::geometry::{centroid, signed_area};
use crate::math::{Portable, Real, Vec2};

#[cfg(feature = "serde")]
use serde::{Deserialize, Serialize};

/// Most bodies a scene may hold.
pub const MAX_BODIES: usize = 1000;

/// Smallest body: its narrowest width, in particle spacings. A body
/// narrower than this has too few boundary particles across it for the
/// liquid to see it as solid.
pub const MIN_BODY_SPACINGS: Real = 4.0;

/// The shape of a body in its local frame, centred on its middle, named in
/// scene files, e.g. `"shape": {"box": {"width": 0.2, "height": 0.1}}`.
/// Lengths in m.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(Deserialize, Serialize))]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[cfg_attr(
    feature = "serde",
    serde(rename_all = "snake_case", deny_unknown_fields)
)]
pub enum BodyShapeDef {
    /// A rectangle width × height, both at least 4 particle spacings and
    /// at most 100 m.
    Box {
        /// Width, m.
        width: Real,
        /// Height, m.
        height: Real,
    },
    /// A disc; radius at least 2 spacings (a diameter of 4) and at most 50 m.
    Ball {
        /// Radius, m.
        radius: Real,
    },
    /// A simple polygon, convex or not (a boat's hull, an L), vertices in
    /// the local frame (either winding), m; 3 to 64 vertices. A convex one
    /// is at least 4 spacings wide in every direction; a concave one at
    /// least 4 spacings thick everywhere ([`min_thickness`]). The body's
    /// position is that of its centroid (see [`BodyDef::position`]).
    Polygon {
        /// The outline in the body's frame, m.
        vertices: Vec<[Real; 2]>,
    },
}

/// Edges of the polygon that stands for a ball's outline on the liquid's
/// side: as many as make each about half a particle spacing long, at least
/// this many.
pub const MIN_BALL_SEGMENTS: usize = 24;

/// A rigid body: floats, sinks and is pushed by the liquid, and pushes it
/// (two-way coupled), collides with the walls and the other bodies.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(Deserialize, Serialize))]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct BodyDef {
    /// Its outline.
    pub shape: BodyShapeDef,
    /// Density, kg/m³ (its mass per metre of depth is density × area);
    /// range [1, 20000]. Lighter than the liquid floats, heavier sinks.
    pub density: Real,
    /// Where the body's centre of mass (its centroid) starts, m. For a
    /// polygon, the local origin of its vertices is placed here and the
    /// centroid follows; readouts give the centroid.
    pub position: [Real; 2],
    /// Starting angle, degrees counter-clockwise. Default 0; range [−180, 180].
    #[cfg_attr(feature = "serde", serde(default))]
    pub angle_deg: Real,
    /// Starting velocity of the centre of mass, m/s. Default [0, 0]; each
    /// component in [−100, 100].
    #[cfg_attr(feature = "serde", serde(default))]
    pub velocity: [Real; 2],
    /// Starting angular velocity, degrees/s counter-clockwise. Default 0;
    /// range [−3600, 3600].
    #[cfg_attr(feature = "serde", serde(default))]
    pub angular_velocity_deg: Real,
    /// Coulomb friction coefficient against walls and other bodies.
    /// Default 0.5; range [0, 10].
    #[cfg_attr(feature = "serde", serde(default = "default_friction"))]
    pub friction: Real,
    /// Restitution (bounciness) against walls and other bodies. Default 0;
    /// range [0, 1].
    #[cfg_attr(feature = "serde", serde(default))]
    pub restitution: Real,
    /// A prescribed motion (a wave maker's paddle, a stirrer, an obstacle
    /// held in place): with one the body is kinematic. Its centre follows
    /// `position` + the oscillation and its angle the tilt keyframes from
    /// `angle_deg` (as a container's [`MotionDef`], times in scene seconds;
    /// `{}` holds it still). Nothing moves it: it pushes the liquid and the
    /// other bodies, and the liquid's force on it is still measured. Its
    /// `velocity` and `angular_velocity_deg` must then be 0; the disc it
    /// sweeps (its extent from its centre plus the oscillation's
    /// amplitude) must lie inside a closed container that does not move,
    /// clear of the other kinematic bodies' discs; it is given in the scene
    /// only (`World::add_body` refuses it). Default none (a free body).
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub motion: Option<MotionDef>,
    /// Moved by another rigid-body engine (a game's Box2D, planck.js or
    /// rapier), which resolves its contacts: each frame the caller gives
    /// rill the state that engine has (`World::set_body_state`); over
    /// rill's step the body moves freely under gravity and the liquid
    /// (meeting no wall or other body), and `Body::fluid_force` is then the
    /// liquid's mean force and torque on it for the other engine to apply
    /// in its own step. Its `density` must give the other engine's mass
    /// (per metre of depth: density × area). Default false; not with a
    /// `motion`.
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "core::ops::Not::not")
    )]
    pub external: bool,
}

#[cfg(feature = "serde")]
fn default_friction() -> Real {
    0.5
}

impl BodyDef {
    /// A box of `width` × `height` m and `density` kg/m³ with its centre at
    /// `position`, at rest.
    pub fn boxed(width: Real, height: Real, density: Real, position: [Real; 2]) -> BodyDef {
        BodyDef {
            shape: BodyShapeDef::Box { width, height },
            density,
            position,
            angle_deg: 0.0,
            velocity: [0.0, 0.0],
            angular_velocity_deg: 0.0,
            friction: 0.5,
            restitution: 0.0,
            motion: None,
            external: false,
        }
    }

    /// A ball of `radius` m and `density` kg/m³ centred at `position`, at rest.
    pub fn ball(radius: Real, density: Real, position: [Real; 2]) -> BodyDef {
        BodyDef {
            shape: BodyShapeDef::Ball { radius },
            ..BodyDef::boxed(1.0, 1.0, density, position)
        }
    }

    /// The outline the liquid sees, counter-clockwise, in the local frame
    /// with the centroid at the origin, m; `dx` sets how finely a ball is
    /// cut into edges.
    pub fn local_outline(&self, dx: Real) -> Vec<Vec2> {
        let mut v: Vec<Vec2> = match &self.shape {
            BodyShapeDef::Box { width, height } => {
                let (a, b) = (0.5 * width, 0.5 * height);
                vec![
                    Vec2::new(-a, -b),
                    Vec2::new(a, -b),
                    Vec2::new(a, b),
                    Vec2::new(-a, b),
                ]
            }
            BodyShapeDef::Ball { radius } => {
                let n = ball_segments(*radius, dx);
                (0..n)
                    .map(|k| {
                        let t = core::f64::consts::TAU * k as f64 / n as f64;
                        Vec2::new(
                            (*radius as f64 * t.cos_p()) as Real,
                            (*radius as f64 * t.sin_p()) as Real,
                        )
                    })
                    .collect()
            }
            BodyShapeDef::Polygon { vertices } => {
                vertices.iter().map(|p| Vec2::new(p[0], p[1])).collect()
            }
        };
        if signed_area(&v) < 0.0 {
            v.reverse();
        }
        let c = centroid(&v);
        v.iter_mut().for_each(|p| *p -= c);
        v
    }

    /// The centroid of the shape in the frame its vertices are given in, m
    /// (zero for boxes and balls).
    pub fn shape_centroid(&self) -> Vec2 {
        match &self.shape {
            BodyShapeDef::Polygon { vertices } => {
                let v: Vec<Vec2> = vertices.iter().map(|p| Vec2::new(p[0], p[1])).collect();
                centroid(&v)
            }
            _ => Vec2::ZERO,
        }
    }

    /// Where the centre of mass starts, m.
    pub fn centre(&self) -> Vec2 {
        let c = self.shape_centroid();
        let (s, co) = (
            self.angle_deg.to_radians().sin_p(),
            self.angle_deg.to_radians().cos_p(),
        );
        Vec2::new(
            self.position[0] + co * c.x - s * c.y,
            self.position[1] + s * c.x + co * c.y,
        )
    }

    /// Area, m² (per metre of depth): of the exact shape (a ball is a disc).
    pub fn area(&self) -> Real {
        match &self.shape {
            BodyShapeDef::Box { width, height } => width * height,
            BodyShapeDef::Ball { radius } => core::f32::consts::PI * radius * radius,
            BodyShapeDef::Polygon { vertices } => {
                let v: Vec<Vec2> = vertices.iter().map(|p| Vec2::new(p[0], p[1])).collect();
                signed_area(&v).abs()
            }
        }
    }

    /// Checks every field; `field` is the body's path (`bodies[3]`), `dx`
    /// the particle spacing, m.
    pub fn validate(&self, field: &str, dx: Real) -> Result<(), DefError> {
        let min = MIN_BODY_SPACINGS * dx;
        match &self.shape {
            BodyShapeDef::Box { width, height } => {
                check_range(&format!("{field}.shape.box.width"), *width, min, 100.0, "m")?;
                check_range(
                    &format!("{field}.shape.box.height"),
                    *height,
                    min,
                    100.0,
                    "m",
                )?;
            }
            BodyShapeDef::Ball { radius } => {
                check_range(
                    &format!("{field}.shape.ball.radius"),
                    *radius,
                    0.5 * min,
                    50.0,
                    "m",
                )?;
            }
            BodyShapeDef::Polygon { vertices } => {
                let f = format!("{field}.shape.polygon.vertices");
                let v = super::check_polygon(&f, vertices, 64, 100.0)?;
                let (w, what) = if is_convex(&v) {
                    (min_width(&v), "across at its narrowest")
                } else {
                    (min_thickness(&v), "thick at its thinnest")
                };
                if w < min {
                    return Err(err(
                        &f,
                        format!(
                            "the polygon is {w:.4} m {what}, less than {MIN_BODY_SPACINGS} particle spacings ({min} m)"
                        ),
                    ));
                }
            }
        }
        fields::BODY_DENSITY.check_at(&format!("{field}.density"), self.density)?;
        fields::BODY_POSITION.check_pair_at(&format!("{field}.position"), self.position)?;
        fields::BODY_VELOCITY.check_pair_at(&format!("{field}.velocity"), self.velocity)?;
        fields::BODY_ANGLE.check_at(&format!("{field}.angle_deg"), self.angle_deg)?;
        fields::BODY_SPIN.check_at(
            &format!("{field}.angular_velocity_deg"),
            self.angular_velocity_deg,
        )?;
        if self.external && self.motion.is_some() {
            return Err(err(
                format!("{field}.external"),
                "a body moved by another engine cannot also have a prescribed motion; \
                 give one or the other",
            ));
        }
        if let Some(m) = &self.motion {
            let still = |f: &str, v: Real, unit: &str| {
                if v != 0.0 {
                    Err(err(
                        format!("{field}.{f}"),
                        format!(
                            "{v} {unit}: a body with a motion moves only by it; give its speed in the motion"
                        ),
                    ))
                } else {
                    Ok(())
                }
            };
            still("velocity[0]", self.velocity[0], "m/s")?;
            still("velocity[1]", self.velocity[1], "m/s")?;
            still("angular_velocity_deg", self.angular_velocity_deg, "°/s")?;
            m.validate(&format!("{field}.motion"), self.angle_deg)?;
        }
        fields::BODY_FRICTION.check_at(&format!("{field}.friction"), self.friction)?;
        fields::BODY_RESTITUTION.check_at(&format!("{field}.restitution"), self.restitution)?;
        Ok(())
    }

    /// The outline in world coordinates at the starting pose.
    pub fn world_outline(&self, dx: Real) -> Vec<Vec2> {
        let c = self.centre();
        let t = self.angle_deg.to_radians();
        let (s, co) = (t.sin_p(), t.cos_p());
        self.local_outline(dx)
            .into_iter()
            .map(|p| c + Vec2::new(co * p.x - s * p.y, s * p.x + co * p.y))
            .collect()
    }
}

/// Edges of the polygon standing for a ball of `radius` at spacing `dx`.
pub fn ball_segments(radius: Real, dx: Real) -> usize {
    let n = (core::f64::consts::TAU * radius as f64 / (0.5 * dx as f64)).ceil() as usize;
    n.clamp(MIN_BALL_SEGMENTS, 4096)
}

/// Is the (simple) polygon convex: every turn the same way?
pub fn is_convex(v: &[Vec2]) -> bool {
    let n = v.len();
    let mut sign = 0.0f64;
    for i in 0..n {
        let (a, b, c) = (v[i], v[(i + 1) % n], v[(i + 2) % n]);
        let t = ((b.x - a.x) as f64) * ((c.y - b.y) as f64)
            - ((b.y - a.y) as f64) * ((c.x - b.x) as f64);
        if t == 0.0 {
            continue;
        }
        if sign == 0.0 {
            sign = t.signum();
        } else if t.signum() != sign {
            return false;
        }
    }
    true
}

/// Narrowest width of a convex polygon: the least, over its edges, of the
/// largest distance of a vertex from the edge's line, m.
pub fn min_width(v: &[Vec2]) -> Real {
    let n = v.len();
    let mut best = Real::INFINITY;
    for i in 0..n {
        let (a, b) = (v[i], v[(i + 1) % n]);
        let d = b - a;
        let l = d.length();
        if l == 0.0 {
            continue;
        }
        let far = v
            .iter()
            .map(|p| (d.cross(*p - a) / l).abs())
            .fold(0.0, Real::max);
        best = best.min(far);
    }
    best
}

/// Thinnest part of a simple polygon (either winding), m: the least
/// distance, through the polygon, from a vertex to an edge it faces (its
/// foot on the edge, the way between them inside). A U-shaped hull's is
/// the thickness of its walls and floor; a convex polygon's is at least
/// its [`min_width`].
pub fn min_thickness(v: &[Vec2]) -> Real {
    let n = v.len();
    let ccw = crate::geometry::signed_area(v) > 0.0;
    let mut best = Real::INFINITY;
    for i in 0..n {
        let (a, b) = (v[i], v[(i + 1) % n]);
        let d = b - a;
        let l2 = d.length_squared();
        if l2 == 0.0 {
            continue;
        }
        // Inward normal: left of a→b for a counter-clockwise polygon.
        let inward = if ccw { d.perp() } else { -d.perp() } * (1.0 / l2.sqrt());
        for (j, &p) in v.iter().enumerate() {
            if j == i || j == (i + 1) % n {
                continue;
            }
            let t = (p - a).dot(d) / l2;
            let depth = (p - a).dot(inward);
            if !(0.0..=1.0).contains(&t) || depth <= 0.0 || depth >= best {
                continue;
            }
            let foot = a + d * t;
            if crate::geometry::point_in_polygon((foot + p) * 0.5, v) {
                best = depth;
            }
        }
    }
    best
}

/// Triangles of a simple polygon by ear clipping, as vertex indices
/// (counter-clockwise), for a rigid-body engine that wants convex parts.
/// Exact (the triangles cover the polygon and nothing else), so mass and
/// inertia come out as the polygon's. Empty for a degenerate polygon.
pub fn triangulate(v: &[Vec2]) -> Vec<[usize; 3]> {
    let mut idx: Vec<usize> = (0..v.len()).collect();
    if crate::geometry::signed_area(v) < 0.0 {
        idx.reverse();
    }
    let p = |k: usize| (v[k].x as f64, v[k].y as f64);
    let cross = |a: usize, b: usize, c: usize| {
        let ((ax, ay), (bx, by), (cx, cy)) = (p(a), p(b), p(c));
        (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)
    };
    let mut out = Vec::with_capacity(v.len().saturating_sub(2));
    while idx.len() > 3 {
        let m = idx.len();
        let ear = (0..m).find(|&k| {
            let (a, b, c) = (idx[(k + m - 1) % m], idx[k], idx[(k + 1) % m]);
            cross(a, b, c) > 0.0
                && idx.iter().all(|&q| {
                    q == a
                        || q == b
                        || q == c
                        || cross(a, b, q) < 0.0
                        || cross(b, c, q) < 0.0
                        || cross(c, a, q) < 0.0
                })
        });
        let Some(k) = ear else {
            return Vec::new();
        };
        out.push([idx[(k + m - 1) % m], idx[k], idx[(k + 1) % m]]);
        idx.remove(k);
    }
    if idx.len() == 3 && cross(idx[0], idx[1], idx[2]) > 0.0 {
        out.push([idx[0], idx[1], idx[2]]);
    }
    out
}

/// Checks a scene's bodies: each one's fields, and that it starts inside a
/// closed container, clear of the walls and of the other bodies.
pub fn validate_bodies(scene: &crate::def::SceneDef) -> Result<(), DefError> {
    let dx = scene.fluid.spacing;
    if scene.bodies.len() > MAX_BODIES {
        return Err(err(
            "bodies",
            format!("{} bodies, at most {MAX_BODIES}", scene.bodies.len()),
        ));
    }
    let outlines: Vec<Vec<Vec2>> = scene.bodies.iter().map(|b| b.world_outline(dx)).collect();
    // The discs of the bodies with a motion, once each (`validate_sweep`
    // compares every pair).
    let discs: Vec<Option<(Vec2, Real)>> = scene
        .bodies
        .iter()
        .map(|b| b.motion.as_ref().map(|_| swept_disc(b, dx)))
        .collect();
    for (i, b) in scene.bodies.iter().enumerate() {
        let field = format!("bodies[{i}]");
        b.validate(&field, dx)?;
        let o = &outlines[i];
        let inside = scene.containers.iter().filter(|c| c.closed).any(|c| {
            let v = c.vertices();
            o.iter().all(|&p| crate::geometry::point_in_polygon(p, &v))
                && !v.iter().any(|&q| crate::geometry::point_in_polygon(q, o))
        });
        if !inside {
            return Err(err(
                format!("{field}.position"),
                "the body is not wholly inside a closed container",
            ));
        }
        for (j, p) in outlines.iter().enumerate().take(i) {
            let overlap = o.iter().any(|&q| crate::geometry::point_in_polygon(q, p))
                || p.iter().any(|&q| crate::geometry::point_in_polygon(q, o));
            if overlap {
                return Err(err(
                    format!("{field}.position"),
                    format!("the body overlaps bodies[{j}]"),
                ));
            }
        }
        if let Some(disc) = discs[i] {
            validate_sweep(scene, i, o, disc, &discs[..i])?;
        }
    }
    Ok(())
}

/// Largest distance of a local outline (centroid at the origin) from its
/// centre, m: a body's extent.
pub fn extent(outline: &[Vec2]) -> Real {
    outline.iter().fold(0.0, |r: Real, q| r.max(q.length()))
}

/// The disc a body with a motion may sweep: its centre at the start and
/// the radius of its outline about it plus the oscillation's amplitude, m
/// (any turn and any point of the oscillation stay inside it; a
/// conservative bound, used for bodies that turn and between kinematic
/// bodies).
pub fn swept_disc(b: &BodyDef, dx: Real) -> (Vec2, Real) {
    let r = extent(&b.local_outline(dx));
    let reach = b.motion.as_ref().map_or(0.0, |m| m.reach());
    (b.centre(), r + reach)
}

/// Does the outline `o` (world, m), moved anywhere along the segment from
/// −`a` to +`a`, stay inside the polygon `v`? Each vertex's path stays
/// inside, and no vertex of `v` is ever inside the moving outline.
fn translation_stays_inside(o: &[Vec2], a: Vec2, v: &[Vec2]) -> bool {
    use crate::geometry::{closed_edges, path_hits_segment, point_in_polygon};
    let crosses = |p: Vec2, poly: &[Vec2]| {
        closed_edges(poly).any(|e| path_hits_segment(p - a, p + a, &e).is_some())
    };
    o.iter()
        .all(|&q| point_in_polygon(q - a, v) && point_in_polygon(q + a, v) && !crosses(q, v))
        && !v
            .iter()
            .any(|&p| point_in_polygon(p - a, o) || point_in_polygon(p + a, o) || crosses(p, o))
}

/// Checks that body `i` of `scene`, which has a motion, sweeps only the
/// inside of a closed container that does not move, clear of the discs of
/// the other bodies with a motion (nothing stops it: a wall or another such
/// body in its way would squeeze the liquid between them). A motion that
/// only translates is checked along its path; one that turns, by the disc
/// of [`swept_disc`]. `outline` is its world outline at the start,
/// `(c, r)` its disc and `before` the discs of the bodies before it
/// (`None`: no motion).
fn validate_sweep(
    scene: &crate::def::SceneDef,
    i: usize,
    outline: &[Vec2],
    (c, r): (Vec2, Real),
    before: &[Option<(Vec2, Real)>],
) -> Result<(), DefError> {
    let b = &scene.bodies[i];
    let field = format!("bodies[{i}].motion");
    let turns = b.motion.as_ref().is_some_and(|m| !m.tilt.is_empty());
    let amplitude = b
        .motion
        .as_ref()
        .and_then(|m| m.oscillation.as_ref())
        .map_or(Vec2::ZERO, |o| Vec2::new(o.amplitude[0], o.amplitude[1]));
    let holder = scene.containers.iter().position(|k| {
        let v = k.vertices();
        k.closed
            && if turns {
                crate::geometry::point_in_polygon(c, &v)
                    && crate::geometry::closed_edges(&v)
                        .all(|e| (e.closest_point(c) - c).length() >= r)
            } else {
                translation_stays_inside(outline, amplitude, &v)
            }
    });
    let Some(k) = holder else {
        let what = if turns {
            format!(
                "the body may sweep a disc of {r:.4} m about ({}, {}) (its extent from its \
                 centre plus the oscillation's amplitude) as it turns",
                c.x, c.y
            )
        } else {
            "the body's path".to_string()
        };
        return Err(err(
            field,
            format!(
                "{what} is not wholly inside a closed container: move it away from the walls \
                 or make the motion smaller"
            ),
        ));
    };
    if scene.containers[k].motion.is_some() {
        return Err(err(
            field,
            format!(
                "the body is in containers[{k}], which has a motion: its walls would run into it"
            ),
        ));
    }
    for (j, other) in before.iter().enumerate() {
        if let Some((oc, or)) = *other {
            if (oc - c).length() < r + or {
                return Err(err(
                    field,
                    format!("the discs this body and bodies[{j}] may sweep overlap"),
                ));
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(p: &[[Real; 2]]) -> Vec<Vec2> {
        p.iter().map(|q| Vec2::new(q[0], q[1])).collect()
    }

    /// A U: 0.4 × 0.2 with walls and floor 0.05 thick, counter-clockwise.
    fn hull() -> Vec<Vec2> {
        v(&[
            [-0.2, -0.1],
            [0.2, -0.1],
            [0.2, 0.1],
            [0.15, 0.1],
            [0.15, -0.05],
            [-0.15, -0.05],
            [-0.15, 0.1],
            [-0.2, 0.1],
        ])
    }

    #[test]
    fn triangles_cover_a_concave_polygon_exactly() {
        for mut p in [hull(), v(&[[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])] {
            for _ in 0..2 {
                let tris = triangulate(&p);
                assert_eq!(tris.len(), p.len() - 2);
                let sum: Real = tris
                    .iter()
                    .map(|t| crate::geometry::signed_area(&[p[t[0]], p[t[1]], p[t[2]]]))
                    .sum();
                let area = crate::geometry::signed_area(&p).abs();
                // Every triangle counter-clockwise, together the polygon.
                assert!(tris
                    .iter()
                    .all(|t| crate::geometry::signed_area(&[p[t[0]], p[t[1]], p[t[2]]]) > 0.0));
                assert!((sum - area).abs() < 1e-6 * area, "{sum} vs {area}");
                p.reverse();
            }
        }
    }

    #[test]
    fn thickness_of_a_hull_is_its_walls() {
        let t = min_thickness(&hull());
        assert!((t - 0.05).abs() < 1e-6, "{t}");
        let mut h = hull();
        h.reverse();
        assert!((min_thickness(&h) - 0.05).abs() < 1e-6);
        // A gap outside the polygon does not count: an L's arm 0.3 from
        // its other arm's tip across empty space is 0.1 thick.
        let l = v(&[
            [0.0, 0.0],
            [0.4, 0.0],
            [0.4, 0.1],
            [0.1, 0.1],
            [0.1, 0.4],
            [0.0, 0.4],
        ]);
        assert!(
            (min_thickness(&l) - 0.1).abs() < 1e-6,
            "{}",
            min_thickness(&l)
        );
    }

    #[test]
    fn concave_bodies_are_checked_for_thickness() {
        let d = |vertices: Vec<[Real; 2]>| BodyDef {
            shape: BodyShapeDef::Polygon { vertices },
            ..BodyDef::boxed(1.0, 1.0, 500.0, [0.0, 0.0])
        };
        let u: Vec<[Real; 2]> = hull().iter().map(|p| [p.x, p.y]).collect();
        // 0.05 m walls: fine at 1 cm spacing (4 spacings: 0.04 m), too
        // thin at 2 cm (0.08 m), refused with the thinnest part named.
        assert!(d(u.clone()).validate("bodies[0]", 0.01).is_ok());
        let e = d(u).validate("bodies[0]", 0.02).unwrap_err();
        assert_eq!(e.field, "bodies[0].shape.polygon.vertices");
        assert!(e.message.contains("thick at its thinnest"), "{}", e.message);
    }
}
