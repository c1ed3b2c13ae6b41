//! Scene definitions of rigid bodies: plain data with documented units,
//! defaults and ranges, checked by [`BodyDef::validate`].

use crate::def::{check_range, err, DefError};
use crate::geometry::{outline_segments, signed_area};
use crate::math::{Real, Vec2};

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
#[cfg_attr(
    feature = "serde",
    serde(rename_all = "snake_case", deny_unknown_fields)
)]
pub enum BodyShapeDef {
    /// A rectangle width × height, both at least 4 particle spacings and
    /// at most 100 m.
    Box { width: Real, height: Real },
    /// A disc; radius at least 2 spacings (a diameter of 4) and at most 50 m.
    Ball { radius: Real },
    /// A convex polygon, vertices in the local frame (either winding), m;
    /// 3 to 64 vertices, at least 4 spacings wide in every direction. The
    /// body's position is that of its centroid (see [`BodyDef::position`]).
    Polygon { vertices: Vec<[Real; 2]> },
}

/// Edges of the polygon that stands for a ball's outline on the liquid's
/// side: as many as make each about half a particle spacing long, at least
/// this many.
pub const MIN_BALL_SEGMENTS: usize = 24;

/// A rigid body: floats, sinks and is pushed by the liquid, and pushes it
/// (two-way coupled), collides with the walls and the other bodies.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(Deserialize, Serialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct BodyDef {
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
                            (*radius as f64 * t.cos()) as Real,
                            (*radius as f64 * t.sin()) as Real,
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
            self.angle_deg.to_radians().sin(),
            self.angle_deg.to_radians().cos(),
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
                if !(3..=64).contains(&vertices.len()) {
                    return Err(err(
                        &f,
                        format!("needs 3 to 64 vertices, got {}", vertices.len()),
                    ));
                }
                for (k, p) in vertices.iter().enumerate() {
                    for (a, &c) in p.iter().enumerate() {
                        check_range(&format!("{f}[{k}][{a}]"), c, -100.0, 100.0, "m")?;
                    }
                }
                let v: Vec<Vec2> = vertices.iter().map(|p| Vec2::new(p[0], p[1])).collect();
                outline_segments(&v, true).map_err(|e| err(&f, e.to_string()))?;
                if !is_convex(&v) {
                    return Err(err(&f, "the polygon must be convex"));
                }
                let w = min_width(&v);
                if w < min {
                    return Err(err(
                        &f,
                        format!(
                            "the polygon is {w:.4} m across at its narrowest, less than {MIN_BODY_SPACINGS} particle spacings ({min} m)"
                        ),
                    ));
                }
            }
        }
        check_range(
            &format!("{field}.density"),
            self.density,
            1.0,
            20_000.0,
            "kg/m³",
        )?;
        for a in 0..2 {
            check_range(
                &format!("{field}.position[{a}]"),
                self.position[a],
                -1e4,
                1e4,
                "m",
            )?;
            check_range(
                &format!("{field}.velocity[{a}]"),
                self.velocity[a],
                -100.0,
                100.0,
                "m/s",
            )?;
        }
        check_range(
            &format!("{field}.angle_deg"),
            self.angle_deg,
            -180.0,
            180.0,
            "°",
        )?;
        check_range(
            &format!("{field}.angular_velocity_deg"),
            self.angular_velocity_deg,
            -3600.0,
            3600.0,
            "°/s",
        )?;
        check_range(&format!("{field}.friction"), self.friction, 0.0, 10.0, "")?;
        check_range(
            &format!("{field}.restitution"),
            self.restitution,
            0.0,
            1.0,
            "",
        )?;
        Ok(())
    }

    /// The outline in world coordinates at the starting pose.
    pub fn world_outline(&self, dx: Real) -> Vec<Vec2> {
        let c = self.centre();
        let t = self.angle_deg.to_radians();
        let (s, co) = (t.sin(), t.cos());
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

/// Centroid of a simple polygon (either winding), m.
pub fn centroid(v: &[Vec2]) -> Vec2 {
    let (mut a, mut cx, mut cy) = (0.0f64, 0.0f64, 0.0f64);
    for i in 0..v.len() {
        let (p, q) = (v[i], v[(i + 1) % v.len()]);
        let c = p.x as f64 * q.y as f64 - q.x as f64 * p.y as f64;
        a += c;
        cx += (p.x as f64 + q.x as f64) * c;
        cy += (p.y as f64 + q.y as f64) * c;
    }
    if a == 0.0 {
        return Vec2::ZERO;
    }
    Vec2::new((cx / (3.0 * a)) as Real, (cy / (3.0 * a)) as Real)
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
    }
    Ok(())
}
