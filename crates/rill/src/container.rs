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

use crate::def::shape::angle_diff;
pub use crate::def::shape::{
    cut_outlets, preset_outlets, preset_outline, Frame, Pose, PoseRate, MAX_SCALE, MIN_SCALE,
    RESAMPLE_DRIFT, ROUND_SEGMENTS, SCALE_RATE,
};
use crate::def::{ContainerDef, DefError, MotionDef, OutletDef};
use crate::geometry::{outline_segments, point_in_polygon, Segment};
use crate::grid::Grid;
use crate::guard::WallGuard;
use crate::math::Portable;
use crate::math::{Real, Vec2};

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
    /// Sliding walls: local segments (scale 1) and their velocities along
    /// themselves in the local frame, m/s.
    pub slides: Vec<(Segment, Vec2)>,
    pub pose: Pose,
    pub target: Pose,
    pub rate: PoseRate,
    /// Fastest tilt, rad/s.
    pub tilt_rate: Real,
    /// Scale the boundary particles were sampled at.
    pub sampled_scale: Real,
    /// The wall guard, in the local frame (scale 1).
    pub guard: WallGuard,
    /// Its motion over time, if the scene gives one.
    pub motion: Option<Motion>,
    /// The time at the start of the substep its motion was planned for, s.
    pub clock: f64,
}

/// A container's motion over time (`def::MotionDef`): where its pivot is
/// and how it is tilted at time t.
#[derive(Clone, Debug)]
pub struct Motion {
    /// The pivot at rest, m.
    pub base: Vec2,
    /// The oscillation's amplitude A (m), angular frequency 2π/period
    /// (rad/s) and start (s).
    pub oscillation: Option<(Vec2, f64, f64)>,
    /// Tilt keyframes (s, rad), the first the starting tilt at t = 0; empty
    /// where the motion does not drive the tilt.
    pub keys: Vec<(f64, f64)>,
}

impl Motion {
    /// From its definition, for a container at rest at `position` (m) and
    /// `tilt_deg` (°).
    pub fn new(def: &MotionDef, position: Vec2, tilt_deg: Real) -> Motion {
        let mut keys = Vec::new();
        if !def.tilt.is_empty() {
            keys.push((0.0, (tilt_deg as f64).to_radians()));
            keys.extend(
                def.tilt
                    .iter()
                    .map(|k| (k.time as f64, (k.tilt_deg as f64).to_radians())),
            );
        }
        Motion {
            base: position,
            oscillation: def.oscillation.as_ref().map(|o| {
                (
                    Vec2::new(o.amplitude[0], o.amplitude[1]),
                    core::f64::consts::TAU / o.period as f64,
                    o.start as f64,
                )
            }),
            keys,
        }
    }

    /// The pivot and its velocity at time `t` (s): m, m/s.
    pub fn position_at(&self, t: f64) -> (Vec2, Vec2) {
        match self.oscillation {
            Some((a, w, start)) if t > start => {
                let phase = w * (t - start);
                (
                    self.base + a * phase.sin_p() as Real,
                    a * (w * phase.cos_p()) as Real,
                )
            }
            _ => (self.base, Vec2::ZERO),
        }
    }

    /// The tilt and its rate at time `t` (s): rad, rad/s (the rate of the
    /// segment that starts at t, at a keyframe); `None` where the motion
    /// does not drive the tilt.
    pub fn tilt_at(&self, t: f64) -> Option<(Real, Real)> {
        let last = *self.keys.last()?;
        let k = self.keys.iter().rposition(|&(tk, _)| tk <= t).unwrap_or(0);
        if t >= last.0 || k + 1 >= self.keys.len() {
            return Some((last.1 as Real, 0.0));
        }
        let ((t0, a0), (t1, a1)) = (self.keys[k], self.keys[k + 1]);
        let rate = (a1 - a0) / (t1 - t0);
        Some(((a0 + rate * (t - t0)) as Real, rate as Real))
    }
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
            slides: def.sliding_segments(),
            pose,
            target: pose,
            rate: PoseRate::default(),
            tilt_rate: def.tilt_rate_deg.to_radians(),
            sampled_scale: pose.scale,
            guard: WallGuard::new(Vec::new(), Grid::new(Vec2::ZERO, Vec2::ONE, 1.0), dx),
            motion: def
                .motion
                .as_ref()
                .map(|m| Motion::new(m, pose.position, def.tilt_deg)),
            clock: 0.0,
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
        crate::geometry::bounds(self.local.iter().copied())
    }

    /// Largest distance of the outline from the pivot at scale 1, m.
    pub fn radius(&self) -> Real {
        self.local.iter().fold(0.0, |r: Real, p| r.max(p.length()))
    }

    /// Fastest any point of the outline moves under the planned motion
    /// (turning at ω about the pivot and scaling at ṡ), m/s:
    /// (|ω|·s + |ṡ|)·r for the outline's radius r at scale 1.
    pub fn max_wall_speed(&self) -> Real {
        if !self.is_moving() {
            return 0.0;
        }
        (self.rate.omega.abs() * self.pose.scale + self.rate.scale_rate.abs()) * self.radius()
            + self.rate.velocity.length()
    }

    /// The sliding velocity (local frame, m/s) of a boundary particle at
    /// the local point `l` (scale 1): that of the sliding edge nearest to
    /// it if no other edge is nearer (a corner particle goes with the
    /// sliding edge), else zero.
    pub fn slide_at(&self, l: Vec2) -> Vec2 {
        if self.slides.is_empty() {
            return Vec2::ZERO;
        }
        let d = |s: &Segment| (l - s.closest_point(l)).length();
        let nearest = self.edges.iter().map(d).fold(Real::INFINITY, Real::min);
        // The slides are the outline's own edges: the same distances up to
        // the edges' orientation (reversed for clockwise outlines).
        let tol = 1e-6 * (1.0 + nearest);
        self.slides
            .iter()
            .find(|(s, _)| d(s) <= nearest + tol)
            .map(|(_, v)| *v)
            .unwrap_or(Vec2::ZERO)
    }

    /// Velocity of a wall particle at the local point `l` (scale 1) with
    /// sliding velocity `slide` (local frame), m/s: the container's motion
    /// there plus the slide, turned with the container (a slide's speed
    /// does not scale). `f` is `self.pose.frame()`.
    pub fn wall_velocity(&self, f: &Frame, l: Vec2, slide: Vec2) -> Vec2 {
        let moving = self.rate.velocity_at(&self.pose, f.apply(l));
        if slide == Vec2::ZERO {
            return moving;
        }
        moving + f.apply_vector(slide) / self.pose.scale
    }

    /// World vertices at the current pose.
    pub fn world_outline(&self) -> Vec<Vec2> {
        self.local.iter().map(|&p| self.pose.apply(p)).collect()
    }

    /// Is the world point `p` inside (closed containers only)?
    pub fn contains(&self, p: Vec2) -> bool {
        self.closed && point_in_polygon(self.pose.inverse(p), &self.local)
    }

    /// The liquid inside, m² per metre of depth: the particles at `x` inside
    /// (see [`Container::contains`]) times their area dx² (`spacing` m).
    pub fn liquid_volume(&self, x: &[Vec2], spacing: Real) -> Real {
        let n = x.iter().filter(|&&p| self.contains(p)).count();
        n as Real * spacing * spacing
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

    /// Sets the motion for the coming substep, which starts at time `t`
    /// (s): a scheduled motion's rates at t, else full tilt rate (or scale
    /// rate) until the target is reached.
    pub fn plan_motion(&mut self, t: f64) {
        self.clock = t;
        let da = angle_diff(self.pose.angle, self.target.angle);
        let ds = self.target.scale - self.pose.scale;
        let mut rate = PoseRate {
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
            velocity: Vec2::ZERO,
        };
        if let Some(m) = &self.motion {
            rate.velocity = m.position_at(t).1;
            if let Some((_, omega)) = m.tilt_at(t) {
                rate.omega = omega;
            }
        }
        self.rate = rate;
    }

    /// The pose after `dt` seconds of the planned motion (stopping at the
    /// target); a scheduled motion's pose at the substep's end, exactly.
    pub fn advanced(&self, dt: Real) -> Pose {
        if let Some(m) = &self.motion {
            let t = self.clock + dt as f64;
            let mut p = self.pose;
            p.position = m.position_at(t).0;
            if let Some((angle, _)) = m.tilt_at(t) {
                p.angle = angle;
            }
            return p;
        }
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
    ///
    /// `to` is `self.pose.frame()`, evaluated once by the caller for all
    /// particles.
    #[inline]
    pub fn guard(&self, from: &Frame, to: &Frame, p0: Vec2, p1: &mut Vec2, v: &mut Vec2) -> bool {
        debug_assert_eq!(to.pose, self.pose);
        // The guard's segments are the walls in the local frame (scale 1).
        // At rest, the walls' velocity is zero (velocity_at would give a
        // signed zero, after a division).
        let at_rest = self.rate.is_zero();
        let wall_velocity = |p: Vec2| {
            if at_rest {
                Vec2::ZERO
            } else {
                self.rate.velocity_at(&to.pose, p)
            }
        };
        let l0 = from.inverse(p0);
        let mut l1 = to.inverse(*p1);
        let mut vl = to.inverse_vector(*v - wall_velocity(*p1));
        if self.guard.correct(l0, &mut l1, &mut vl) {
            *p1 = to.apply(l1);
            *v = to.apply_vector(vl) + wall_velocity(*p1);
            true
        } else {
            false
        }
    }
}
