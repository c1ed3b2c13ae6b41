//! Containers: preset shapes, outlets cut into their walls, and the pose
//! (tilt and scale) they move through while the simulation runs.
//!
//! A container is defined in its own local frame (presets are centred on the
//! middle of their bounding box, so a tilt turns them about their middle)
//! and placed in the world by a [`Pose`]: world = position + R(θ)·(s·local).
//! Walls that move are kinematic: the boundary particles follow the pose and
//! carry its velocity, so the fluid feels a moving wall through pressure and
//! viscosity, and the wall guard checks every particle's path in the
//! container's own frame, where the walls stand still.

use crate::boundary::WallGuard;
use crate::def::{ContainerDef, DefError, OutletDef, ShapeDef};
use crate::geometry::{outline_segments, point_in_polygon, Segment};
use crate::grid::Grid;
use crate::math::{Real, Vec2};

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
                pts.push(v(a * t.cos() as Real, -hb + r + r * (t.sin() as Real)));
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
            let (dx, dy) = (length * t.cos(), length * t.sin());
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
    pub scale: Real,
}

impl Pose {
    pub fn identity() -> Pose {
        Pose {
            position: Vec2::ZERO,
            angle: 0.0,
            scale: 1.0,
        }
    }
    #[inline]
    fn rot(&self) -> (Real, Real) {
        let a = self.angle as f64;
        (a.cos() as Real, a.sin() as Real)
    }
    /// Local → world.
    #[inline]
    pub fn apply(&self, l: Vec2) -> Vec2 {
        let (c, s) = self.rot();
        let p = l * self.scale;
        self.position + Vec2::new(c * p.x - s * p.y, s * p.x + c * p.y)
    }
    /// World → local.
    #[inline]
    pub fn inverse(&self, w: Vec2) -> Vec2 {
        let (c, s) = self.rot();
        let d = w - self.position;
        Vec2::new(c * d.x + s * d.y, -s * d.x + c * d.y) / self.scale
    }
    /// A local vector (direction) → world, without translation.
    #[inline]
    pub fn apply_vector(&self, l: Vec2) -> Vec2 {
        let (c, s) = self.rot();
        let p = l * self.scale;
        Vec2::new(c * p.x - s * p.y, s * p.x + c * p.y)
    }
    /// A world vector → local, without translation.
    #[inline]
    pub fn inverse_vector(&self, d: Vec2) -> Vec2 {
        let (c, s) = self.rot();
        Vec2::new(c * d.x + s * d.y, -s * d.x + c * d.y) / self.scale
    }
}

/// How a pose is changing: ω in rad/s, ṡ in 1/s (absolute scale per second).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PoseRate {
    pub omega: Real,
    pub scale_rate: Real,
}

impl PoseRate {
    pub fn is_zero(&self) -> bool {
        self.omega == 0.0 && self.scale_rate == 0.0
    }
    /// Velocity of the world point `w` moving with a container at `pose`, m/s.
    #[inline]
    pub fn velocity_at(&self, pose: &Pose, w: Vec2) -> Vec2 {
        let d = w - pose.position;
        d.perp() * self.omega + d * (self.scale_rate / pose.scale)
    }
}

/// Signed angle difference `to − from` wrapped into (−π, π].
fn angle_diff(from: Real, to: Real) -> Real {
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

/// A container's runtime state: its outline and walls in the local frame,
/// where it is, and where it is going.
#[derive(Clone, Debug)]
pub struct Container {
    /// Local outline vertices (at scale 1), m.
    pub local: Vec<Vec2>,
    pub closed: bool,
    /// Local outline edges with the fluid on their left, outlets included.
    pub edges: Vec<Segment>,
    /// The edges with the open outlets cut out: what the walls are.
    pub walls: Vec<Segment>,
    /// The open outlets' spans.
    pub openings: Vec<Segment>,
    pub outlets: Vec<OutletDef>,
    /// Pressure probes, local, m.
    pub probes: Vec<Vec2>,
    pub pose: Pose,
    pub target: Pose,
    pub rate: PoseRate,
    /// Fastest tilt, rad/s.
    pub tilt_rate: Real,
    /// Scale the boundary particles were sampled at.
    pub sampled_scale: Real,
    /// The wall guard, in the local frame (scale 1).
    pub guard: WallGuard,
}

impl Container {
    /// Builds a container from its (already validated) definition; `support`
    /// is the kernel support and `dx` the particle spacing, m.
    pub fn new(def: &ContainerDef, dx: Real, support: Real) -> Result<Container, DefError> {
        let local = def.local_outline();
        let edges = outline_segments(&local, def.closed).map_err(|e| DefError {
            field: "containers".into(),
            message: e.to_string(),
        })?;
        let pose = def.pose();
        let mut c = Container {
            local,
            closed: def.closed,
            edges,
            walls: Vec::new(),
            openings: Vec::new(),
            outlets: def.all_outlets(),
            probes: def.probes.iter().map(|p| Vec2::new(p[0], p[1])).collect(),
            pose,
            target: pose,
            rate: PoseRate::default(),
            tilt_rate: def.tilt_rate_deg.to_radians(),
            sampled_scale: pose.scale,
            guard: WallGuard::new(Vec::new(), Grid::new(Vec2::ZERO, Vec2::ONE, 1.0), dx),
        };
        c.cut();
        c.rebuild_guard(dx, support);
        Ok(c)
    }

    /// Recomputes walls and openings from the outlets.
    pub fn cut(&mut self) {
        let (w, o) = cut_outlets(&self.edges, &self.outlets);
        self.walls = w;
        self.openings = o;
    }

    /// The guard works in the local frame (scale 1): its cells are one
    /// support wide and its offset a twentieth of a spacing at the sampled
    /// scale.
    pub fn rebuild_guard(&mut self, dx: Real, support: Real) {
        let s = self.sampled_scale;
        let (lo, hi) = self.local_bounds();
        let m = Vec2::new(2.0 * support / s, 2.0 * support / s);
        let grid = Grid::new(lo - m, hi + m, support / s);
        self.guard = WallGuard::new(self.walls.clone(), grid, dx / s);
    }

    pub fn local_bounds(&self) -> (Vec2, Vec2) {
        self.local.iter().fold(
            (
                Vec2::new(Real::MAX, Real::MAX),
                Vec2::new(Real::MIN, Real::MIN),
            ),
            |(lo, hi), p| (lo.min(*p), hi.max(*p)),
        )
    }

    /// Largest distance of the outline from the pivot at scale 1, m.
    pub fn radius(&self) -> Real {
        self.local.iter().fold(0.0, |r: Real, p| r.max(p.length()))
    }

    /// World vertices at the current pose.
    pub fn world_outline(&self) -> Vec<Vec2> {
        self.local.iter().map(|&p| self.pose.apply(p)).collect()
    }

    /// Is the world point `p` inside (closed containers only)?
    pub fn contains(&self, p: Vec2) -> bool {
        self.closed && point_in_polygon(self.pose.inverse(p), &self.local)
    }

    /// Distance from the world point `p` to the nearest wall, m.
    pub fn wall_distance(&self, p: Vec2) -> Real {
        let l = self.pose.inverse(p);
        self.walls
            .iter()
            .map(|s| (l - s.closest_point(l)).length())
            .fold(Real::INFINITY, Real::min)
            * self.pose.scale
    }

    /// Area enclosed at the current scale, m² (per metre of depth).
    pub fn area(&self) -> Real {
        crate::geometry::signed_area(&self.local).abs() * self.pose.scale * self.pose.scale
    }

    /// Sets the motion towards the target for the coming substep: full
    /// tilt rate (or scale rate) until the target is reached.
    pub fn plan_motion(&mut self) {
        let da = angle_diff(self.pose.angle, self.target.angle);
        let ds = self.target.scale - self.pose.scale;
        self.rate = PoseRate {
            omega: if da == 0.0 {
                0.0
            } else {
                self.tilt_rate * da.signum()
            },
            scale_rate: if ds == 0.0 {
                0.0
            } else {
                SCALE_RATE * ds.signum()
            },
        };
    }

    /// The pose after `dt` seconds of the planned motion (stopping at the
    /// target).
    pub fn advanced(&self, dt: Real) -> Pose {
        let mut p = self.pose;
        let da = angle_diff(p.angle, self.target.angle);
        p.angle = if da.abs() <= self.rate.omega.abs() * dt {
            self.target.angle
        } else {
            p.angle + self.rate.omega * dt
        };
        let ds = self.target.scale - p.scale;
        p.scale = if ds.abs() <= self.rate.scale_rate.abs() * dt {
            self.target.scale
        } else {
            p.scale + self.rate.scale_rate * dt
        };
        p
    }

    pub fn is_moving(&self) -> bool {
        !self.rate.is_zero()
    }

    /// Checks the move `p0 → *p1` of a particle against the walls, with the
    /// container going from `from` to `self.pose` during it, and puts the
    /// particle back on the fluid side (with its velocity relative to the
    /// wall no longer pointing into it) if it crossed. Returns true then.
    #[inline]
    pub fn guard(&self, from: &Pose, p0: Vec2, p1: &mut Vec2, v: &mut Vec2) -> bool {
        let to = &self.pose;
        // The guard's segments are the walls in the local frame (scale 1).
        let l0 = from.inverse(p0);
        let mut l1 = to.inverse(*p1);
        let vw = self.rate.velocity_at(to, *p1);
        let mut vl = to.inverse_vector(*v - vw);
        if self.guard.correct(l0, &mut l1, &mut vl) {
            *p1 = to.apply(l1);
            *v = to.apply_vector(vl) + self.rate.velocity_at(to, *p1);
            true
        } else {
            false
        }
    }
}
