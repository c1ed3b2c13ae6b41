//! Rigid bodies that float and sink: two-way coupling of the liquid with a
//! rigid-body engine, after Akinci et al. (2012), "Versatile rigid-fluid
//! coupling for incompressible SPH", ACM Trans. Graph. 31(4), 62, with the
//! bodies' velocities updated inside the pressure solve as in Gissler et
//! al. (2019), "Interlinked SPH pressure solvers for strong fluid-rigid
//! coupling", ACM Trans. Graph. 38(1), 5.
//!
//! Each body is sampled, once, in its own frame into boundary particles:
//! the lattice points of a band one kernel support deep inside its outline,
//! each with Akinci's mass Ψ_b = ρ₀ / Σ_k W_bk from the lattice around it
//! (as the container walls are, see [`crate::boundary`]). They are entries
//! of the one [`Boundary`], owner `BODY_OWNER | k`, so every solver and
//! force sees them as walls moving with the body's velocity
//! v_b = V + ω × (x_b − c). A substep does, next to the fluid's stages:
//!
//! 1. forces: every pass that gives fluid particle i an acceleration a_ib
//!    from a body particle b (the solvers' pressure terms, the viscosity
//!    terms, see [`crate::force::NonPressureForce::boundary_acceleration`])
//!    gives the body the reaction −mᵢ a_ib at x_b: force, and torque
//!    (x_b − c) × (−mᵢ a_ib) about the centre of mass c. The sums run over
//!    a list of the (i, b) pairs in particle order, in f64, on one thread:
//!    the same result for any thread count;
//! 2. [`Bodies::predict`], beside the fluid's v* = v + dt·a: V += dt (g + F/M),
//!    ω += dt T/I with the explicit forces so far (viscosity; WCSPH's
//!    pressure);
//! 3. DFSPH's solves: each iteration's pressure impulse on the fluid moves
//!    the bodies at once by its reaction, and their particles carry the
//!    new velocity into the next iteration's density prediction (strong
//!    coupling: the solve sees the body give way);
//! 4. `advect`: the rigid-body engine moves the bodies by dt with these
//!    velocities, resolving contacts with walls and each other; the fluid
//!    particles' paths are checked against each body's outline in the
//!    body's frame (the liquid is outside), like the containers' wall
//!    guard, and a corrected particle's momentum change goes to the body;
//!    the bodies' particles move to the new poses.
//!
//! Buoyancy is not added anywhere: it is the pressure part of the force.
//! The liquid's momentum plus the bodies' is conserved but for what walls
//! and contacts exchange with them.

pub mod engine;
#[cfg(feature = "rapier")]
mod rapier;

use crate::boundary::{sample_outline, Boundary, Outline};
use crate::container::{Container, Motion};
use crate::def::body::BodyDef;
use crate::def::DefError;
use crate::geometry::{bounds, point_in_polygon, Segment};
use crate::grid::Grid;
use crate::guard::WallGuard;
use crate::math::{Portable, Real, Vec2};
use crate::neighbourhood::Neighbourhood;
use crate::par::Scatter;
use crate::params::Params;
use engine::{BodyState, EngineFactory, MassProperties, RigidEngine};

/// Set in [`Boundary::owner`] for a body's particles: owner = `BODY_OWNER | k`.
pub const BODY_OWNER: u16 = 0x8000;

/// Which part of the liquid's force a pass adds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Part {
    /// The solver's pressure terms (and the wall guard's corrections).
    Pressure,
    /// Viscosity: physical (Morris) and artificial (Monaghan).
    Viscous,
}

/// Force (or impulse) sums, f64.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Acc {
    pressure: [f64; 2],
    viscous: [f64; 2],
    torque: f64,
}

impl Acc {
    #[inline]
    fn add(&mut self, part: Part, f: Vec2, arm: Vec2) {
        let s = match part {
            Part::Pressure => &mut self.pressure,
            Part::Viscous => &mut self.viscous,
        };
        s[0] += f.x as f64;
        s[1] += f.y as f64;
        self.torque += arm.x as f64 * f.y as f64 - arm.y as f64 * f.x as f64;
    }
    fn add_scaled(&mut self, o: &Acc, s: f64) {
        for a in 0..2 {
            self.pressure[a] += o.pressure[a] * s;
            self.viscous[a] += o.viscous[a] * s;
        }
        self.torque += o.torque * s;
    }
    fn linear(&self) -> Vec2 {
        Vec2::new(
            (self.pressure[0] + self.viscous[0]) as Real,
            (self.pressure[1] + self.viscous[1]) as Real,
        )
    }
}

/// The liquid's force on a body, averaged over the last frame, N per metre
/// of depth (N/m).
///
/// Definitions: `pressure` is the sum of the solver's pressure terms
/// between the body's particles and the liquid (plus the wall guard's
/// corrections); `viscous` that of the viscosity terms. The buoyant force
/// is the pressure part along "up" (against gravity): for a body at rest it
/// is Archimedes' ρ g A_submerged, but it is measured, never imposed. The
/// drag is all the rest of the liquid's force: the total minus the buoyant
/// force along up, i.e. the horizontal pressure force plus all of the
/// viscous force (for a body moving through still liquid it opposes the
/// motion).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FluidForce {
    /// The pressure part, N/m.
    pub pressure: Vec2,
    /// The viscous part, N/m.
    pub viscous: Vec2,
    /// Torque of both about the centre of mass, N·m/m, counter-clockwise.
    pub torque: Real,
}

impl FluidForce {
    /// The whole force, N/m.
    pub fn total(&self) -> Vec2 {
        self.pressure + self.viscous
    }
    /// Buoyant force along `up` (unit), N/m.
    pub fn buoyancy(&self, up: Vec2) -> Real {
        self.pressure.dot(up)
    }
    /// Drag: the liquid's force less the buoyant force, N/m.
    pub fn drag(&self, up: Vec2) -> Vec2 {
        self.total() - up * self.buoyancy(up)
    }
}

/// A rotation and translation with its sine and cosine computed once.
#[derive(Clone, Copy, Debug, Default)]
struct Frame {
    c: Vec2,
    cos: Real,
    sin: Real,
}

impl Frame {
    fn of(s: &BodyState) -> Frame {
        let a = s.angle as f64;
        Frame {
            c: s.position,
            cos: a.cos_p() as Real,
            sin: a.sin_p() as Real,
        }
    }
    #[inline]
    fn to_local(self, w: Vec2) -> Vec2 {
        self.vec_to_local(w - self.c)
    }
    #[inline]
    fn vec_to_local(self, d: Vec2) -> Vec2 {
        Vec2::new(
            self.cos * d.x + self.sin * d.y,
            -self.sin * d.x + self.cos * d.y,
        )
    }
    #[inline]
    fn to_world(self, l: Vec2) -> Vec2 {
        self.c + self.vec_to_world(l)
    }
    #[inline]
    fn vec_to_world(self, l: Vec2) -> Vec2 {
        Vec2::new(
            self.cos * l.x - self.sin * l.y,
            self.sin * l.x + self.cos * l.y,
        )
    }
}

/// The fastest an external body may move, m/s (what `BodyDef` allows for
/// a starting velocity).
pub const MAX_BODY_SPEED: Real = 100.0;

/// The fastest an external body may turn, rad/s (3600°/s, as `BodyDef`).
pub const MAX_BODY_TURN: Real = 20.0 * core::f32::consts::PI;

/// One rigid body.
pub struct Body {
    pub def: BodyDef,
    /// The outline the liquid sees, local (centroid at the origin),
    /// counter-clockwise, m.
    pub outline: Vec<Vec2>,
    /// Area of the exact shape, m².
    pub area: Real,
    /// Largest distance of the outline from the centre of mass, m.
    pub radius: Real,
    pub mass: MassProperties,
    pub state: BodyState,
    /// The liquid's force over the last frame.
    pub fluid_force: FluidForce,
    /// The pull of a pointer that holds the body, if one does (see
    /// [`Drag`]).
    pub drag: Option<Drag>,
    /// The prescribed motion of a kinematic body (`BodyDef::motion`).
    pub motion: Option<Motion>,
    /// Boundary particles, local, m, and their Ψ_b, kg/m.
    samples: Vec<Vec2>,
    psi: Vec<Real>,
    /// The outline's edges with the liquid (outside) on their left, local.
    guard: WallGuard,
}

impl Body {
    pub(crate) fn new(def: &BodyDef, p: &Params) -> Body {
        let dx = p.spacing;
        let outline = def.local_outline(dx);
        let n = outline.len();
        // Edges reversed: the outline is counter-clockwise, the liquid is
        // outside, on the left of the reversed edges.
        let edges: Vec<Segment> = (0..n)
            .map(|i| Segment {
                a: outline[(i + 1) % n],
                b: outline[i],
            })
            .collect();
        let o = Outline {
            vertices: outline.clone(),
            // An open outline's side test is by the nearest edge, which
            // puts the fluid outside.
            closed: false,
            edges: edges.clone(),
            walls: edges.clone(),
            openings: Vec::new(),
        };
        let (lo, hi) = bounds(outline.iter().copied());
        let (samples, psi) = sample_outline(&o, lo, dx, p.rest_density, p.kernel, p.support);
        let m = Vec2::new(2.0 * p.support, 2.0 * p.support);
        let grid = Grid::new(lo - m, hi + m, p.support);
        let radius = crate::def::body::extent(&outline);
        let t = def.angle_deg.to_radians();
        Body {
            def: def.clone(),
            outline,
            area: def.area(),
            radius,
            mass: MassProperties::default(),
            state: BodyState {
                position: def.centre(),
                angle: t,
                velocity: Vec2::new(def.velocity[0], def.velocity[1]),
                omega: def.angular_velocity_deg.to_radians(),
            },
            fluid_force: FluidForce::default(),
            drag: None,
            motion: def
                .motion
                .as_ref()
                .map(|m| Motion::new(m, def.centre(), def.angle_deg)),
            samples,
            psi,
            guard: WallGuard::new(edges, grid, dx),
        }
    }

    /// Is it kinematic (it follows a prescribed motion)?
    pub fn is_kinematic(&self) -> bool {
        self.motion.is_some()
    }

    /// A kinematic body's pose at scene time `t`, s: centre (m) and angle
    /// (rad).
    fn scheduled_pose(&self, t: f64) -> Option<(Vec2, Real)> {
        let m = self.motion.as_ref()?;
        let angle = m
            .tilt_at(t)
            .map_or(self.def.angle_deg.to_radians(), |(a, _)| a);
        Some((m.position_at(t).0, angle))
    }

    /// The outline at the current pose, m.
    pub fn world_outline(&self) -> Vec<Vec2> {
        let f = Frame::of(&self.state);
        self.outline.iter().map(|&l| f.to_world(l)).collect()
    }

    /// Is the world point `p` inside the body?
    pub fn contains(&self, p: Vec2) -> bool {
        let l = Frame::of(&self.state).to_local(p);
        l.length_squared() <= self.radius * self.radius && point_in_polygon(l, &self.outline)
    }

    /// Distance from the world point `p` to the outline, m.
    pub fn outline_distance(&self, p: Vec2) -> Real {
        let l = Frame::of(&self.state).to_local(p);
        let n = self.outline.len();
        (0..n)
            .map(|i| {
                let s = Segment {
                    a: self.outline[i],
                    b: self.outline[(i + 1) % n],
                };
                (l - s.closest_point(l)).length()
            })
            .fold(Real::INFINITY, Real::min)
    }

    /// Linear momentum, kg·m/s per metre of depth.
    pub fn momentum(&self) -> Vec2 {
        self.state.velocity * self.mass.mass
    }

    /// Number of boundary particles.
    pub fn particle_count(&self) -> usize {
        self.samples.len()
    }

    /// The wall guard in the body's frame, which goes from `from` to the
    /// current state during the move `p0 → *p1`: a particle that crossed
    /// the outline is put back outside, its velocity relative to the body
    /// no longer pointing in. Returns true then.
    #[inline]
    fn guard(&self, from: &Frame, to: &Frame, p0: Vec2, p1: &mut Vec2, v: &mut Vec2) -> bool {
        let l0 = from.to_local(p0);
        let mut l1 = to.to_local(*p1);
        let vw = self.state.velocity_at(*p1);
        let mut vl = to.vec_to_local(*v - vw);
        if self.guard.correct(l0, &mut l1, &mut vl) {
            *p1 = to.to_world(l1);
            *v = to.vec_to_world(vl) + self.state.velocity_at(*p1);
            true
        } else {
            false
        }
    }
}

/// What the solvers and forces see of the rigid coupling: the reaction of
/// their boundary terms on whatever the boundary particles belong to.
/// [`NoCoupling`] is the no-op; [`Bodies`] is the two-way coupling with a
/// [`RigidEngine`] (itself a no-op while there are no bodies).
pub trait Coupling: Send + Sync {
    /// Is anything coupled? (Passes skip building their reaction if not.)
    fn is_active(&self) -> bool;
    /// The reaction of one pass: `pair(i, b, ∇W_ib)` is the acceleration
    /// the pass gave fluid particle i (of `mass` kg/m) from boundary
    /// particle b, m/s²; what b belongs to takes −mᵢ times it. With `dt`
    /// the pass changed velocities (a solver iteration), and the reaction
    /// is an impulse applied at once; without, a force integrated at the
    /// next prediction.
    #[allow(clippy::too_many_arguments)]
    fn react(
        &mut self,
        nb: &Neighbourhood,
        boundary: &Boundary,
        mass: Real,
        part: Part,
        dt: Option<Real>,
        pair: &dyn Fn(usize, usize, Vec2) -> Vec2,
    );
    /// Gives the coupled boundary particles the velocities of what they
    /// belong to (after an impulse).
    fn refresh_velocities(&self, boundary: &mut Boundary);
}

/// No coupling: walls only.
pub struct NoCoupling;

impl Coupling for NoCoupling {
    fn is_active(&self) -> bool {
        false
    }
    fn react(
        &mut self,
        _: &Neighbourhood,
        _: &Boundary,
        _: Real,
        _: Part,
        _: Option<Real>,
        _: &dyn Fn(usize, usize, Vec2) -> Vec2,
    ) {
    }
    fn refresh_velocities(&self, _: &mut Boundary) {}
}

impl Coupling for Bodies {
    fn is_active(&self) -> bool {
        !self.list.is_empty()
    }
    fn react(
        &mut self,
        nb: &Neighbourhood,
        boundary: &Boundary,
        mass: Real,
        part: Part,
        dt: Option<Real>,
        pair: &dyn Fn(usize, usize, Vec2) -> Vec2,
    ) {
        self.react_pairs(nb, boundary, mass, part, dt, pair);
    }
    fn refresh_velocities(&self, boundary: &mut Boundary) {
        Bodies::refresh_velocities(self, boundary);
    }
}

/// A guard correction: (body + 1, or 0 for none; velocity change; where).
type Hit = (u16, Vec2, Vec2);

/// The bodies of a world, their engine and the coupling's bookkeeping.
#[derive(Default)]
pub struct Bodies {
    pub list: Vec<Body>,
    engine: Option<Box<dyn RigidEngine>>,
    /// Makes the engine when the first body comes (the build's default
    /// where unset).
    factory: Option<EngineFactory>,
    /// (fluid particle, entry of `nb.boundary`) of every fluid–body pair,
    /// in particle order.
    pairs: Vec<(u32, u32)>,
    /// Explicit forces of the current substep so far (viscosity; WCSPH's
    /// pressure), integrated into the velocities by [`predict`].
    pub(crate) now: Vec<Acc>,
    /// Impulses of the current frame, and its length so far, s.
    frame: Vec<Acc>,
    frame_time: f64,
    from: Vec<Frame>,
    to: Vec<Frame>,
    hits: Vec<Hit>,
    states: Vec<BodyState>,
    /// Scene time at the start of the substep under way, s (kinematic
    /// bodies' schedules).
    time: f64,
}

impl Bodies {
    /// The bodies of `defs` (validated), with the containers' walls given to
    /// the engine; refused if this build has no rigid-body engine.
    pub fn new(
        defs: &[BodyDef],
        p: &Params,
        containers: &[Container],
        factory: EngineFactory,
    ) -> Result<Bodies, DefError> {
        if defs.is_empty() {
            return Ok(Bodies {
                factory: Some(factory),
                ..Bodies::default()
            });
        }
        let Some(mut engine) = factory(p.spacing) else {
            return Err(DefError {
                field: "bodies".into(),
                message: "this build of rill has no rigid-body engine (cargo feature `rapier`)"
                    .into(),
            });
        };
        let mut list = Vec::with_capacity(defs.len());
        for d in defs {
            let mut b = Body::new(d, p);
            b.mass = engine.add_body(d, &b.outline, b.state);
            list.push(b);
        }
        for (i, c) in containers.iter().enumerate() {
            engine.set_container(i, &c.pose, &c.walls);
        }
        let n = list.len();
        Ok(Bodies {
            list,
            engine: Some(engine),
            factory: Some(factory),
            now: vec![Acc::default(); n],
            frame: vec![Acc::default(); n],
            ..Bodies::default()
        })
    }

    pub fn len(&self) -> usize {
        self.list.len()
    }

    /// No bodies, with the same engine factory.
    pub fn emptied(&self) -> Bodies {
        Bodies {
            factory: self.factory,
            ..Bodies::default()
        }
    }
    pub fn is_empty(&self) -> bool {
        self.list.is_empty()
    }

    /// Is `p` inside a body or within `margin` m of its outline?
    pub fn covers(&self, p: Vec2, margin: Real) -> bool {
        self.list.iter().any(|b| {
            (p - b.state.position).length() <= b.radius + margin
                && (b.contains(p) || b.outline_distance(p) < margin)
        })
    }

    /// Adds every body's particles to `b` at the bodies' poses.
    pub fn append_particles(&self, b: &mut Boundary) {
        for k in 0..self.list.len() {
            self.push_particles(k, b);
        }
        b.sort();
    }

    fn push_particles(&self, k: usize, b: &mut Boundary) {
        let body = &self.list[k];
        let f = Frame::of(&body.state);
        for (l, &psi) in body.samples.iter().zip(&body.psi) {
            let x = f.to_world(*l);
            b.x.push(x);
            b.v.push(body.state.velocity_at(x));
            b.psi.push(psi);
            b.psi0.push(psi);
            b.p.push(0.0);
            b.local.push(*l);
            b.slide.push(Vec2::ZERO);
            b.owner.push(BODY_OWNER | k as u16);
        }
    }

    /// Adds a body while the world runs (see [`add_body`]).
    pub(crate) fn add(
        &mut self,
        d: &BodyDef,
        p: &Params,
        containers: &[Container],
        b: &mut Boundary,
    ) -> Result<usize, DefError> {
        if self.engine.is_none() {
            let factory = self.factory.unwrap_or(engine::default_engine);
            *self = Bodies::new(core::slice::from_ref(d), p, containers, factory)?;
        } else {
            let mut body = Body::new(d, p);
            if let Some(e) = self.engine.as_mut() {
                body.mass = e.add_body(d, &body.outline, body.state);
            }
            self.list.push(body);
            self.now.push(Acc::default());
            self.frame.push(Acc::default());
        }
        let k = self.list.len() - 1;
        self.push_particles(k, b);
        b.sort();
        Ok(k)
    }

    /// Gives the bodies' particles in `b` their bodies' velocities.
    pub fn refresh_velocities(&self, b: &mut Boundary) {
        if self.list.is_empty() {
            return;
        }
        for i in 0..b.x.len() {
            let o = b.owner[i];
            if o & BODY_OWNER != 0 {
                b.v[i] = self.list[(o & !BODY_OWNER) as usize]
                    .state
                    .velocity_at(b.x[i]);
            }
        }
    }

    /// Moves the bodies' particles in `b` to the bodies' poses, with their
    /// velocities.
    fn update_particles(&mut self, b: &mut Boundary) {
        for k in 0..self.list.len() {
            self.to[k] = Frame::of(&self.list[k].state);
        }
        for i in 0..b.x.len() {
            let o = b.owner[i];
            if o & BODY_OWNER == 0 {
                continue;
            }
            let k = (o & !BODY_OWNER) as usize;
            let x = self.to[k].to_world(b.local[i]);
            b.x[i] = x;
            b.v[i] = self.list[k].state.velocity_at(x);
        }
        b.sort();
    }

    /// Lists the fluid–body pairs of the neighbour lists just built.
    pub fn collect_pairs(&mut self, nb: &Neighbourhood, b: &Boundary) {
        self.pairs.clear();
        if self.list.is_empty() {
            return;
        }
        let bl = &nb.boundary;
        let n = bl.len.len();
        for i in 0..n {
            for e in bl.range(i) {
                if b.owner[bl.index[e] as usize] & BODY_OWNER != 0 {
                    self.pairs.push((i as u32, e as u32));
                }
            }
        }
    }

    /// Adds the reaction of a pass to the bodies: `pair(i, b, ∇W_ib)` is the
    /// acceleration the pass gave fluid particle i from body particle b,
    /// m/s²; the body gets −mᵢ times it, at x_b.
    ///
    /// With `dt`, the pass was a velocity change of the fluid (DFSPH's
    /// solves): the bodies' velocities change at once by the reaction's
    /// impulse, so the next iteration of the solve sees them move (the
    /// coupling is implicit in the solve, as in Gissler et al. 2019,
    /// "Interlinked SPH pressure solvers for strong fluid-rigid coupling",
    /// ACM TOG 38(1)); call [`Bodies::refresh_velocities`] after. Without,
    /// the reaction is a force that [`Bodies::predict`] integrates.
    pub fn react_pairs(
        &mut self,
        nb: &Neighbourhood,
        b: &Boundary,
        mass: Real,
        part: Part,
        dt: Option<Real>,
        pair: impl Fn(usize, usize, Vec2) -> Vec2,
    ) {
        match dt {
            None => {
                let mut now = core::mem::take(&mut self.now);
                self.react_into(&mut now, nb, b, mass, part, pair);
                self.now = now;
            }
            Some(dt) => {
                let mut acc = vec![Acc::default(); self.list.len()];
                self.react_into(&mut acc, nb, b, mass, part, pair);
                for (k, a) in acc.iter().enumerate() {
                    self.frame[k].add_scaled(a, dt as f64);
                    self.kick(k, a, dt);
                }
            }
        }
    }

    /// Puts body k at `state` at once, its particles with it.
    pub(crate) fn place(&mut self, k: usize, state: BodyState, b: &mut Boundary) {
        let body = &mut self.list[k];
        body.state = state;
        if self.to.len() != self.list.len() {
            self.to.resize(self.list.len(), Frame::default());
        }
        self.update_particles(b);
    }

    /// The scene time at the start of the coming substep, s.
    pub fn set_time(&mut self, t: f64) {
        self.time = t;
    }

    /// Changes body k's velocities by the impulse of the forces `a` over
    /// `dt` (a kinematic body's not: nothing moves it).
    fn kick(&mut self, k: usize, a: &Acc, dt: Real) {
        let b = &mut self.list[k];
        if b.is_kinematic() {
            return;
        }
        if b.mass.mass > 0.0 {
            b.state.velocity += a.linear() * (dt / b.mass.mass);
        }
        if b.mass.inertia > 0.0 {
            b.state.omega += (a.torque * dt as f64 / b.mass.inertia as f64) as Real;
        }
    }

    pub(crate) fn react_into(
        &self,
        out: &mut [Acc],
        nb: &Neighbourhood,
        b: &Boundary,
        mass: Real,
        part: Part,
        pair: impl Fn(usize, usize, Vec2) -> Vec2,
    ) {
        let bl = &nb.boundary;
        for &(i, e) in &self.pairs {
            let (i, e) = (i as usize, e as usize);
            let bi = bl.index[e] as usize;
            let f = pair(i, bi, bl.grad(e)) * -mass;
            let k = (b.owner[bi] & !BODY_OWNER) as usize;
            out[k].add(part, f, b.x[bi] - self.list[k].state.position);
        }
    }

    /// The bodies' velocity prediction of a substep of `dt`, as the fluid's
    /// v* = v + dt·a: gravity and the explicit forces so far.
    pub fn predict(&mut self, dt: Real, gravity: Vec2) {
        for k in 0..self.list.len() {
            let a = core::mem::take(&mut self.now[k]);
            self.frame[k].add_scaled(&a, dt as f64);
            let b = &mut self.list[k];
            if let Some(to) = b.scheduled_pose(self.time + dt as f64) {
                // Kinematic: the velocities that take it to its scheduled
                // pose at the end of the substep (the pose itself is set
                // after the engine's step, so that it does not drift).
                let inv = 1.0 / dt;
                b.state.velocity = (to.0 - b.state.position) * inv;
                b.state.omega = (to.1 - b.state.angle) * inv;
                continue;
            }
            self.kick(k, &a, dt);
            self.list[k].state.velocity += gravity * dt;
            // After gravity and the explicit forces: the pull holds the
            // body against them (and the pressure solve that follows sees
            // the body where the pull is taking it).
            pull(&mut self.list[k], dt);
        }
        self.frame_time += dt as f64;
    }

    /// Before the fluid moves: the engine moves the bodies by `dt` with
    /// their velocities (resolving contacts); the containers are at their
    /// poses after the move.
    pub fn begin_advect(&mut self, dt: Real, containers: &[Container]) {
        if self.list.is_empty() {
            return;
        }
        let Some(engine) = self.engine.as_mut() else {
            return;
        };
        for (i, c) in containers.iter().enumerate() {
            engine.set_container(i, &c.pose, &c.walls);
        }
        self.states.clear();
        self.states.extend(self.list.iter().map(|b| b.state));
        engine.step(dt, &self.states);
        self.from.clear();
        self.to.clear();
        let end = self.time + dt as f64;
        for (k, b) in self.list.iter_mut().enumerate() {
            self.from.push(Frame::of(&b.state));
            // A kinematic body is put exactly at its scheduled pose, which
            // `predict` gave it the velocities to reach.
            match b.scheduled_pose(end) {
                Some(to) => (b.state.position, b.state.angle) = to,
                // Moved by another engine, which resolves its contacts:
                // here it moves freely, at the velocities the liquid and
                // gravity gave it (`BodyDef::external`).
                None if b.def.external => {
                    b.state.position += b.state.velocity * dt;
                    b.state.angle += b.state.omega * dt;
                }
                None => b.state = engine.state(k),
            }
            self.to.push(Frame::of(&b.state));
        }
    }

    /// The guard of the fluid's move, and where it records corrections for
    /// `n` fluid particles.
    pub fn guard(&mut self, n: usize, support: Real) -> (BodyGuard<'_>, Scatter<'_, Hit>) {
        let n = if self.list.is_empty() { 0 } else { n };
        self.hits.resize(n, (0, Vec2::ZERO, Vec2::ZERO));
        (
            BodyGuard {
                list: &self.list,
                from: &self.from,
                to: &self.to,
                support,
            },
            Scatter::new(&mut self.hits),
        )
    }

    /// The guard of a move of the fluid while the bodies stay where the last
    /// advect left them (a position solve); [`Bodies::end_advect`] after.
    pub fn guard_at_rest(&mut self, n: usize, support: Real) -> (BodyGuard<'_>, Scatter<'_, Hit>) {
        let n = if self.list.is_empty() || self.to.len() != self.list.len() {
            0
        } else {
            n
        };
        self.hits.resize(n, (0, Vec2::ZERO, Vec2::ZERO));
        let list = if n == 0 {
            &self.list[..0]
        } else {
            &self.list[..]
        };
        (
            BodyGuard {
                list,
                from: &self.to,
                to: &self.to,
                support,
            },
            Scatter::new(&mut self.hits),
        )
    }

    /// After the fluid moved: the guard's corrections of fluid particles of
    /// `mass` kg/m change the bodies' velocities by their reaction, and the
    /// bodies' particles move with them.
    pub fn end_advect(&mut self, b: &mut Boundary, mass: Real) {
        if self.list.is_empty() {
            return;
        }
        let hits = core::mem::take(&mut self.hits);
        for &(k, dv, x) in &hits {
            if k == 0 {
                continue;
            }
            let k = k as usize - 1;
            let mut a = Acc::default();
            a.add(Part::Pressure, dv * -mass, x - self.list[k].state.position);
            self.frame[k].add_scaled(&a, 1.0);
            self.kick(k, &a, 1.0);
        }
        self.hits = hits;
        self.update_particles(b);
    }

    /// At the end of a frame: the readouts are the frame's impulses over
    /// its length.
    pub fn end_frame(&mut self) {
        if self.list.is_empty() || self.frame_time <= 0.0 {
            return;
        }
        let t = self.frame_time;
        for (b, a) in self.list.iter_mut().zip(&mut self.frame) {
            let s = core::mem::take(a);
            b.fluid_force = FluidForce {
                pressure: Vec2::new((s.pressure[0] / t) as Real, (s.pressure[1] / t) as Real),
                viscous: Vec2::new((s.viscous[0] / t) as Real, (s.viscous[1] / t) as Real),
                torque: (s.torque / t) as Real,
            };
        }
        self.frame_time = 0.0;
    }
}

/// The bodies' wall guard during one move of the fluid.
pub struct BodyGuard<'a> {
    list: &'a [Body],
    from: &'a [Frame],
    to: &'a [Frame],
    support: Real,
}

impl BodyGuard<'_> {
    /// Checks particle i's move `p0 → *p1` against every body near it,
    /// recording a correction in `hits[i]`. Returns true if there was one.
    #[inline]
    pub fn apply(
        &self,
        i: usize,
        p0: Vec2,
        p1: &mut Vec2,
        v: &mut Vec2,
        hits: &Scatter<'_, Hit>,
    ) -> bool {
        if self.list.is_empty() {
            return false;
        }
        let mut hit: Hit = (0, Vec2::ZERO, Vec2::ZERO);
        for (k, b) in self.list.iter().enumerate() {
            let r = b.radius + 2.0 * self.support;
            if (*p1 - self.to[k].c).length_squared() > r * r {
                continue;
            }
            let v0 = *v;
            if b.guard(&self.from[k], &self.to[k], p0, p1, v) {
                hit = (k as u16 + 1, hit.1 + (*v - v0), *p1);
            }
        }
        // SAFETY: particle i writes only its own slot.
        unsafe { hits.write(i, hit) };
        hit.0 != 0
    }
}

/// Natural frequency of a drag's spring, Hz: the grabbed point follows the
/// pointer within about 1/(2π·5) ≈ 0.03 s, quick to the eye yet slow
/// against a substep (ω·dt ≪ 1 even at the longest substep).
pub const DRAG_FREQUENCY_HZ: f64 = 5.0;

/// Damping ratio of a drag's spring: critical, so the body comes to the
/// pointer without ringing round it.
pub const DRAG_DAMPING_RATIO: f64 = 1.0;

/// The most a drag may accelerate a body's grabbed point, m/s²: the force
/// is capped at this times the body's mass (4 g). Enough to lift the
/// heaviest body out of the liquid against gravity and to throw it; not
/// enough to launch it at absurd speeds or through a wall from one jerk of
/// the pointer (a 1 m jump of the target gives at most √(2·40·1) ≈ 9 m/s).
pub const DRAG_MAX_ACCELERATION: f64 = 40.0;

/// A pointer pulling body k's point `grab_local` towards `target`: a stiff
/// spring-damper (a "mouse joint") at [`DRAG_FREQUENCY_HZ`], critically
/// damped, whose force is capped at [`DRAG_MAX_ACCELERATION`] × the body's
/// mass. Applied to the body's velocities in each substep's prediction,
/// next to gravity and the liquid's explicit forces, so the liquid and the
/// walls see the body move as they see the fluid push it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Drag {
    /// The grabbed point in the body's frame (centre of mass at the
    /// origin, angle 0), m.
    pub grab_local: Vec2,
    /// Where the grabbed point is pulled to, world, m.
    pub target: Vec2,
}

/// The velocity change of one substep of `dt` s that a drag gives body `b`.
///
/// A soft point constraint C = x_grab − target, solved implicitly as in
/// Catto (2011), "Soft constraints", GDC, and Box2D's mouse joint: with the
/// spring's stiffness k = M ω² and damping c = 2 M ζ ω (M the body's mass,
/// ω = 2π f), γ = 1/(dt (c + dt k)) and β = dt k γ, the impulse is
/// P = −K⁻¹ (Ċ + β C), K the point's effective-mass matrix plus γ·I.
/// Implicit, it stays stable however stiff against the substep; its size
/// is capped at dt × [`DRAG_MAX_ACCELERATION`] × M. Computed in f64.
fn pull(b: &mut Body, dt: Real) {
    let Some(d) = b.drag else {
        return;
    };
    let m = b.mass.mass as f64;
    if m <= 0.0 || dt <= 0.0 {
        return;
    }
    let h = dt as f64;
    let inv_m = 1.0 / m;
    let inv_i = if b.mass.inertia > 0.0 {
        1.0 / b.mass.inertia as f64
    } else {
        0.0
    };
    let w = core::f64::consts::TAU * DRAG_FREQUENCY_HZ;
    let k = m * w * w;
    let c = 2.0 * m * DRAG_DAMPING_RATIO * w;
    let gamma = 1.0 / (h * (c + h * k));
    let beta = h * k * gamma;
    let r = Frame::of(&b.state).vec_to_world(d.grab_local);
    let (rx, ry) = (r.x as f64, r.y as f64);
    let s = &b.state;
    let err = [
        (s.position.x + r.x - d.target.x) as f64,
        (s.position.y + r.y - d.target.y) as f64,
    ];
    let om = s.omega as f64;
    let cdot = [s.velocity.x as f64 - om * ry, s.velocity.y as f64 + om * rx];
    // K = (1/M) I + (1/I) [r]ₓᵀ[r]ₓ + γ I, symmetric positive definite.
    let (k11, k12, k22) = (
        inv_m + inv_i * ry * ry + gamma,
        -inv_i * rx * ry,
        inv_m + inv_i * rx * rx + gamma,
    );
    let det = k11 * k22 - k12 * k12;
    if det <= 0.0 {
        return;
    }
    let rhs = [cdot[0] + beta * err[0], cdot[1] + beta * err[1]];
    let mut p = [
        -(k22 * rhs[0] - k12 * rhs[1]) / det,
        -(k11 * rhs[1] - k12 * rhs[0]) / det,
    ];
    let most = h * DRAG_MAX_ACCELERATION * m;
    let len = p[0].hypot_p(p[1]);
    if len > most {
        p = [p[0] * most / len, p[1] * most / len];
    }
    let st = &mut b.state;
    st.velocity.x += (p[0] * inv_m) as Real;
    st.velocity.y += (p[1] * inv_m) as Real;
    st.omega += (inv_i * (rx * p[1] - ry * p[0])) as Real;
}
