//! Container shapes as the scene describes them: the presets' outlines
//! and outlets, the outlets cut into the walls, and the pose (tilt, scale,
//! position) a container is placed by, with its rate of change.
//!
//! A container is defined in its own local frame (presets are centred on the
//! middle of their bounding box, so a tilt turns them about their middle)
//! and placed in the world by a [`Pose`]: world = position + R(θ)·(s·local).

use super::{OutletDef, ShapeDef};
use crate::geometry::Segment;
use crate::math::{Portable, Real, Vec2};

/// Edges on the round bottom of the cylindrical preset (even, so that a
/// vertex sits at the lowest point, where a drain usually goes).
pub const ROUND_SEGMENTS: usize = 16;

/// Largest scale a container can be given: the neighbour grid is sized so
/// that it covers every container at this scale and any tilt.
pub const MAX_SCALE: Real = 2.0;
/// Smallest scale.
pub const MIN_SCALE: Real = 0.5;
/// How fast a container changes its scale towards a new target, per second
/// (relative): 0.5 doubles its size in two seconds.
pub const SCALE_RATE: Real = 0.5;
/// The boundary is sampled anew when the scale has drifted this far
/// (relative) from the scale it was sampled at; in between, the wall
/// particles stretch with the container and their volumes scale with s².
pub const RESAMPLE_DRIFT: Real = 0.05;

/// Local outline of a preset, counter-clockwise, centred on the middle of
/// its bounding box, m.
pub fn preset_outline(shape: &ShapeDef) -> Vec<Vec2> {
    let v = |x: Real, y: Real| Vec2::new(x, y);
    match *shape {
        ShapeDef::Rect { width, height } => {
            let (a, b) = (0.5 * width, 0.5 * height);
            vec![v(-a, -b), v(a, -b), v(a, b), v(-a, b)]
        }
        ShapeDef::Cylinder {
            width,
            height,
            round_bottom,
        } => {
            let (a, hb) = (0.5 * width, 0.5 * height);
            if !round_bottom {
                return vec![v(-a, -hb), v(a, -hb), v(a, hb), v(-a, hb)];
            }
            // The axial cross-section of a round-bottomed trough: a half
            // circle of radius w/2 under vertical walls. A squat vessel
            // (h < 2w/3) gets a half ellipse, so its walls keep a quarter of
            // the height.
            let r = a.min(0.75 * height);
            let mut pts = Vec::with_capacity(ROUND_SEGMENTS + 3);
            for k in 0..=ROUND_SEGMENTS {
                let t = core::f64::consts::PI * (1.0 + k as f64 / ROUND_SEGMENTS as f64);
                pts.push(v(a * t.cos_p() as Real, -hb + r + r * (t.sin_p() as Real)));
            }
            pts.push(v(a, hb));
            pts.push(v(-a, hb));
            pts
        }
        ShapeDef::Cone {
            top_width,
            bottom_width,
            height,
            ..
        } => {
            let (a, c, hb) = (0.5 * top_width, 0.5 * bottom_width, 0.5 * height);
            vec![v(-c, -hb), v(c, -hb), v(a, hb), v(-a, hb)]
        }
        ShapeDef::Ramp {
            width,
            height,
            length,
            angle_deg,
        } => {
            // A basin whose left part is an inclined ramp: it runs down from
            // the left wall at `length·sin θ` above the floor to the floor at
            // `length·cos θ` from the left wall.
            let (a, hb) = (0.5 * width, 0.5 * height);
            let t = angle_deg.to_radians();
            let (dx, dy) = (length * t.cos_p(), length * t.sin_p());
            vec![
                v(-a, -hb + dy),
                v(-a + dx, -hb),
                v(a, -hb),
                v(a, hb),
                v(-a, hb),
            ]
        }
    }
}

/// Outlets a preset brings with it: the cone's bottom opening.
pub fn preset_outlets(shape: &ShapeDef) -> Vec<OutletDef> {
    match *shape {
        ShapeDef::Cone {
            opening, height, ..
        } if opening > 0.0 => vec![OutletDef {
            at: [0.0, -0.5 * height],
            width: opening,
            open: true,
        }],
        _ => Vec::new(),
    }
}

/// Where a container is: world = position + R(angle)·(scale·local).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// m.
    pub position: Vec2,
    /// rad, counter-clockwise.
    pub angle: Real,
    /// Size relative to the outline as given (1: as given).
    pub scale: Real,
}

impl Pose {
    /// At the origin, unturned, at scale 1.
    pub fn identity() -> Pose {
        Pose {
            position: Vec2::ZERO,
            angle: 0.0,
            scale: 1.0,
        }
    }
    /// The pose with its rotation evaluated, for applying it to many points.
    #[inline]
    pub fn frame(&self) -> Frame {
        let a = self.angle as f64;
        Frame {
            pose: *self,
            cos: a.cos_p() as Real,
            sin: a.sin_p() as Real,
        }
    }
    /// Local → world.
    #[inline]
    pub fn apply(&self, l: Vec2) -> Vec2 {
        self.frame().apply(l)
    }
    /// World → local.
    #[inline]
    pub fn inverse(&self, w: Vec2) -> Vec2 {
        self.frame().inverse(w)
    }
    /// A local vector (direction) → world, without translation.
    #[inline]
    pub fn apply_vector(&self, l: Vec2) -> Vec2 {
        self.frame().apply_vector(l)
    }
    /// A world vector → local, without translation.
    #[inline]
    pub fn inverse_vector(&self, d: Vec2) -> Vec2 {
        self.frame().inverse_vector(d)
    }
}

/// A [`Pose`] with cos and sin of its angle: the same maps, without a
/// sine and cosine per point (the wall guard maps every particle).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    /// The pose it maps by.
    pub pose: Pose,
    cos: Real,
    sin: Real,
}

impl Frame {
    /// Local → world.
    #[inline]
    pub fn apply(&self, l: Vec2) -> Vec2 {
        self.pose.position + self.apply_vector(l)
    }
    /// World → local.
    #[inline]
    pub fn inverse(&self, w: Vec2) -> Vec2 {
        self.inverse_vector(w - self.pose.position)
    }
    /// A local vector (direction) → world, without translation.
    #[inline]
    pub fn apply_vector(&self, l: Vec2) -> Vec2 {
        let (c, s) = (self.cos, self.sin);
        let p = l * self.pose.scale;
        Vec2::new(c * p.x - s * p.y, s * p.x + c * p.y)
    }
    /// A world vector → local, without translation.
    #[inline]
    pub fn inverse_vector(&self, d: Vec2) -> Vec2 {
        let (c, s) = (self.cos, self.sin);
        let l = Vec2::new(c * d.x + s * d.y, -s * d.x + c * d.y);
        // x/1 is x: the division (the guard maps every particle) is left
        // out at scale 1, with the same result.
        if self.pose.scale == 1.0 {
            l
        } else {
            l / self.pose.scale
        }
    }
}

/// How a pose is changing: ω in rad/s, ṡ in 1/s (absolute scale per
/// second), the pivot's velocity in m/s.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PoseRate {
    /// Angular velocity ω, rad/s, counter-clockwise.
    pub omega: Real,
    /// Rate of the scale ṡ, 1/s.
    pub scale_rate: Real,
    /// Velocity of the pivot (the pose's position), m/s.
    pub velocity: Vec2,
}

impl PoseRate {
    /// At rest?
    pub fn is_zero(&self) -> bool {
        self.omega == 0.0 && self.scale_rate == 0.0 && self.velocity == Vec2::ZERO
    }
    /// Velocity of the world point `w` moving with a container at `pose`, m/s.
    #[inline]
    pub fn velocity_at(&self, pose: &Pose, w: Vec2) -> Vec2 {
        let d = w - pose.position;
        self.velocity + d.perp() * self.omega + d * (self.scale_rate / pose.scale)
    }
}

/// Signed angle difference `to − from` wrapped into (−π, π].
pub(crate) fn angle_diff(from: Real, to: Real) -> Real {
    let tau = core::f64::consts::TAU;
    let mut d = (to as f64 - from as f64) % tau;
    if d > core::f64::consts::PI {
        d -= tau;
    } else if d <= -core::f64::consts::PI {
        d += tau;
    }
    d as Real
}

/// Cuts `segments` (a polyline, in order) where they pass through the
/// openings: returns (walls, openings). Each outlet is centred on the point
/// of the outline nearest to `at` and spans `width` metres of the outline's
/// length (around corners too).
pub fn cut_outlets(segments: &[Segment], outlets: &[OutletDef]) -> (Vec<Segment>, Vec<Segment>) {
    // Arc length at the start of each segment.
    let mut start = Vec::with_capacity(segments.len() + 1);
    let mut acc = 0.0;
    for s in segments {
        start.push(acc);
        acc += s.length();
    }
    start.push(acc);
    let total = acc;
    let mut spans: Vec<(Real, Real)> = Vec::new();
    for o in outlets.iter().filter(|o| o.open) {
        let at = Vec2::new(o.at[0], o.at[1]);
        let (mut best_d, mut best_s) = (Real::INFINITY, 0.0);
        for (k, s) in segments.iter().enumerate() {
            let c = s.closest_point(at);
            let d = (c - at).length();
            if d < best_d {
                best_d = d;
                best_s = start[k] + (c - s.a).length();
            }
        }
        let (a, b) = (best_s - 0.5 * o.width, best_s + 0.5 * o.width);
        spans.push((a, b));
        // On a closed loop an opening may wrap past the start.
        if a < 0.0 {
            spans.push((a + total, total));
        }
        if b > total {
            spans.push((0.0, b - total));
        }
    }
    let in_opening = |t: Real| spans.iter().any(|&(a, b)| t > a && t < b);
    let (mut walls, mut openings) = (Vec::new(), Vec::new());
    for (k, s) in segments.iter().enumerate() {
        // Break points on this segment: its ends and every span edge inside.
        let (s0, s1) = (start[k], start[k + 1]);
        let mut cuts = vec![s0, s1];
        for &(a, b) in &spans {
            for t in [a, b] {
                if t > s0 && t < s1 {
                    cuts.push(t);
                }
            }
        }
        cuts.sort_by(|a, b| a.total_cmp(b));
        let len = s1 - s0;
        for w in cuts.windows(2) {
            let (t0, t1) = (w[0], w[1]);
            if t1 - t0 <= 1e-9 * len.max(1.0) {
                continue;
            }
            let p = |t: Real| s.a + (s.b - s.a) * ((t - s0) / len);
            let piece = Segment { a: p(t0), b: p(t1) };
            if in_opening(0.5 * (t0 + t1)) {
                openings.push(piece);
            } else {
                walls.push(piece);
            }
        }
    }
    (walls, openings)
}
