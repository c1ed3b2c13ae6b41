//! The simulation state shared by every solver, and the stages that
//! `pipeline` composes into a substep: sort and find neighbours (and
//! densities), accumulate non-pressure accelerations, choose the time step,
//! advect with the wall guard.

use crate::bodies::{Bodies, Coupling};
use crate::boundary::Boundary;
use crate::container::{Container, Frame, RESAMPLE_DRIFT};
use crate::fluid::Fluid;
use crate::grid::{permute, Grid};
use crate::math::{Real, Vec2};
use crate::neighbourhood::Neighbourhood;
use crate::par;
pub use crate::params::Params;
use core::sync::atomic::{AtomicU32, Ordering};

/// What a stage of a force or a solver sees: borrowed parts of the state
/// (parameters, particles, walls, neighbour lists, the rigid coupling),
/// not the whole simulation (`Sim::context`).
pub struct StepContext<'a> {
    /// Constants of the scene.
    pub params: &'a Params,
    /// The fluid particles.
    pub fluid: &'a mut Fluid,
    /// Wall and body particles.
    pub boundary: &'a mut Boundary,
    /// Neighbour lists, valid for the current positions.
    pub nb: &'a Neighbourhood,
    /// Accelerations of the current substep, m/s².
    pub acc: &'a mut Vec<Vec2>,
    /// The last substep's pressure acceleration, x and y, m/s²
    /// ([`Sim::pressure_acc`]; empty unless the viscosity is implicit).
    pub pressure_acc: &'a [Vec<Real>; 2],
    /// The reaction on rigid bodies.
    pub coupling: &'a mut dyn Coupling,
}

impl StepContext<'_> {
    /// Fluid particles.
    pub fn len(&self) -> usize {
        self.fluid.len()
    }
    /// No fluid particles?
    pub fn is_empty(&self) -> bool {
        self.fluid.is_empty()
    }
}
/// State and scratch shared by the solvers.
pub struct Sim {
    pub params: Params,
    pub fluid: Fluid,
    pub boundary: Boundary,
    pub nb: Neighbourhood,
    /// The containers: their walls, poses and wall guards.
    pub containers: Vec<Container>,
    /// Rigid bodies, two-way coupled (their particles are in `boundary`).
    pub bodies: Bodies,
    /// Where the wall lattice is anchored (it continues the fluid blocks'
    /// lattice), m.
    pub lattice_origin: Vec2,
    /// Non-pressure accelerations of the current substep, m/s².
    pub acc: Vec<Vec2>,
    /// The pressure acceleration −∇p/ρ of the pressure readout (x and
    /// y), m/s², that the implicit viscosity solve takes as its pressure
    /// increment (see `viscosity::implicit`); empty unless the viscosity
    /// is implicit and the solver takes the increment
    /// (`PressureSolver::takes_pressure_increment`).
    pub pressure_acc: [Vec<Real>; 2],
    /// Scratch of `pressure_acc`: p/ρ² of fluid and wall particles, and the
    /// walls' pressure.
    pub pressure_scratch: [Vec<Real>; 3],
    /// Are `nb` and `fluid.rho` valid for the current positions?
    pub neighbours_valid: bool,
    /// Were particles only appended since the lists were built (so that
    /// the lists still hold for the others, see [`Sim::extend_lists`])?
    appended_only: bool,
    guard_corrections: AtomicU32,
    /// Particles that left the domain (the grid's box) and were removed,
    /// since the start.
    pub removed: u64,
    scratch: Vec<Real>,
    /// Positions before a position solve (`keep_positions`), m.
    before: Vec<Vec2>,
    /// Each container's frame at the start and at the end of the move the
    /// wall guards check (scratch of `advect` and `guard_moves`).
    frames: Vec<(Frame, Frame)>,
    moved: Vec<bool>,
}

impl Sim {
    pub fn new(
        params: Params,
        fluid: Fluid,
        mut containers: Vec<Container>,
        lattice_origin: Vec2,
        grid: Grid,
    ) -> Sim {
        let cap = fluid.capacity();
        let boundary = Boundary::sample(
            &mut containers,
            lattice_origin,
            params.spacing,
            params.rest_density,
            params.kernel,
            params.support,
            grid.clone(),
        );
        let n = containers.len();
        Sim {
            params,
            fluid,
            boundary,
            nb: Neighbourhood::new(grid),
            containers,
            bodies: Bodies::default(),
            lattice_origin,
            acc: Vec::with_capacity(cap),
            pressure_acc: [Vec::new(), Vec::new()],
            pressure_scratch: [Vec::new(), Vec::new(), Vec::new()],
            neighbours_valid: false,
            appended_only: false,
            guard_corrections: AtomicU32::new(0),
            removed: 0,
            scratch: Vec::with_capacity(cap),
            before: Vec::new(),
            frames: Vec::with_capacity(n),
            moved: vec![false; n],
        }
    }

    /// The domain for containers at their poses: their bounding box, and
    /// for one that is turning or growing the disc it sweeps at its larger
    /// scale, plus two kernel supports, m.
    fn domain_needed(&self) -> (Vec2, Vec2) {
        let mut lo = Vec2::new(Real::MAX, Real::MAX);
        let mut hi = Vec2::new(Real::MIN, Real::MIN);
        for c in &self.containers {
            if c.is_moving() || c.pose != c.target {
                let r = c.radius() * c.pose.scale.max(c.target.scale);
                lo = lo.min(c.pose.position - Vec2::new(r, r));
                hi = hi.max(c.pose.position + Vec2::new(r, r));
            } else {
                for p in c.world_outline() {
                    lo = lo.min(p);
                    hi = hi.max(p);
                }
            }
        }
        let m = Vec2::new(2.0 * self.params.support, 2.0 * self.params.support);
        (lo - m, hi + m)
    }

    /// Grows the neighbour grid (and with it the domain) if a container's
    /// motion would take it outside; returns true if it did.
    fn cover_containers(&mut self) -> bool {
        let (lo, hi) = self.domain_needed();
        let (glo, ghi) = self.nb.grid.bounds();
        if lo.x >= glo.x && lo.y >= glo.y && hi.x <= ghi.x && hi.y <= ghi.y {
            return false;
        }
        let grid = Grid::for_radius(
            glo.min(lo),
            ghi.max(hi),
            self.params.support,
            crate::grid::GRID_SPLIT,
        )
        .with_periodic(self.nb.grid.periodic());
        self.nb.grid = grid.clone();
        self.boundary.set_grid(grid);
        self.invalidate_neighbours();
        true
    }

    /// Stage: the walls' motion for the coming substep, which starts at
    /// time `t` s (each container follows its scheduled motion, or turns
    /// and scales towards its target at its rates); gives the wall
    /// particles the new velocities.
    pub fn plan_wall_motion(&mut self, t: f64) {
        let mut changed = false;
        for (c, m) in self.containers.iter_mut().zip(self.moved.iter_mut()) {
            let old = c.rate;
            c.plan_motion(t);
            *m = c.rate != old;
            changed |= *m;
        }
        if changed {
            self.cover_containers();
            let moved = core::mem::take(&mut self.moved);
            self.boundary.follow(&self.containers, &moved);
            self.moved = moved;
        }
    }

    /// Largest speed of the walls, m/s.
    pub fn max_wall_speed(&self) -> Real {
        if !self.bodies.is_empty() || self.containers.iter().any(|c| c.is_moving()) {
            self.boundary.max_speed()
        } else {
            0.0
        }
    }

    /// Samples the wall particles anew (after an outlet opened or closed,
    /// or the scale drifted from the sampled one).
    pub fn resample_walls(&mut self) {
        let grid = self.boundary.grid.clone();
        self.boundary = Boundary::sample(
            &mut self.containers,
            self.lattice_origin,
            self.params.spacing,
            self.params.rest_density,
            self.params.kernel,
            self.params.support,
            grid,
        );
        self.bodies.append_particles(&mut self.boundary);
        self.invalidate_neighbours();
    }

    /// The parts a force's or a solver's stage sees.
    pub fn context(&mut self) -> StepContext<'_> {
        StepContext {
            params: &self.params,
            fluid: &mut self.fluid,
            boundary: &mut self.boundary,
            nb: &self.nb,
            acc: &mut self.acc,
            pressure_acc: &self.pressure_acc,
            coupling: &mut self.bodies,
        }
    }

    pub fn len(&self) -> usize {
        self.fluid.len()
    }
    pub fn is_empty(&self) -> bool {
        self.fluid.is_empty()
    }

    /// Stage: sort particles into cell order (also reordering the solver's
    /// own per-particle arrays `extra`, which are resized to the new count).
    ///
    /// Particles outside the domain (the grid's box: the containers plus two
    /// supports) are dropped here, and counted in `removed`: liquid that
    /// left through an outlet or over a rim and fell away.
    pub fn sort_particles(&mut self, extra: &mut [&mut Vec<Real>]) {
        let n = self.fluid.len();
        // Particles that crossed a periodic seam come in through the other.
        let periodic = self.nb.grid.periodic();
        if !periodic.is_open() {
            par::update(&mut self.fluid.x, |_, x| *x = periodic.wrap_point(*x));
        }
        self.removed += self.nb.grid.sort_inside(&self.fluid.x) as u64;
        let order = &self.nb.grid.order;
        self.fluid.permute(order);
        for a in extra.iter_mut() {
            a.resize(n, 0.0);
            permute(a, &mut self.scratch, order);
        }

        self.invalidate_neighbours();
    }

    /// Stage: neighbour lists and densities for the sorted particles, and
    /// the fluid–body pairs among them.
    pub fn build_lists(&mut self) {
        let p = &self.params;
        let b = &self.boundary;
        self.fluid.rho.resize(self.fluid.x.len(), 0.0);
        self.nb.build(
            p.kernel,
            p.support,
            (&self.fluid.x, &self.fluid.v),
            self.fluid.mass,
            (&b.x, &b.v),
            &b.grid,
            &b.psi,
            &mut self.fluid.rho,
        );
        self.bodies.collect_pairs(&self.nb, &self.boundary);
        self.neighbours_valid = true;
        self.appended_only = false;
    }

    /// The lists no longer hold (particles moved, were sorted or removed,
    /// or the walls changed).
    pub fn invalidate_neighbours(&mut self) {
        self.neighbours_valid = false;
        self.appended_only = false;
    }

    /// Particles were appended at the end (a nozzle, a burst): the lists
    /// are stale, but still hold for the particles before them.
    pub fn note_appended(&mut self) {
        if self.neighbours_valid {
            self.appended_only = true;
        }
        self.neighbours_valid = false;
    }

    /// If particles were only appended since the lists were built, gives
    /// the new ones empty lists (and keeps the density they were created
    /// with): the lists are then valid again, at the cost of the new
    /// particles seeing no neighbours until the next search. A
    /// position-based solver, which searches after its prediction in every
    /// substep, uses this to skip the search before its forces.
    pub fn extend_lists(&mut self) {
        if self.neighbours_valid || !self.appended_only {
            return;
        }
        let n = self.fluid.len();
        self.nb.extend_empty(n);
        self.neighbours_valid = true;
        self.appended_only = false;
    }

    /// Both stages: [`Sim::sort_particles`] then [`Sim::build_lists`].
    pub fn find_neighbours(&mut self, extra: &mut [&mut Vec<Real>]) {
        self.sort_particles(extra);
        self.build_lists();
    }

    /// Largest speed of a particle or a moving wall, m/s: what the CFL
    /// condition limits.
    pub fn max_speed(&self) -> Real {
        self.fluid.max_speed().max(self.max_wall_speed())
    }

    /// Stage: the substep length from the stability limits (validation.md,
    /// "Stability and time step"), fitted to the rest of the frame.
    ///
    /// `velocity_limit` is the solver's CFL limit and `max_accel` the force
    /// per unit mass the solver integrates explicitly; the viscous limit
    /// dt ≤ 0.125 h²/ν, with ν the physical kinematic viscosity plus the
    /// artificial one (α c₀ h/8 in 2D, Monaghan 1992), and the force limit
    /// dt ≤ c √(h/|a|) (c = `Params::force_limit`, 0.25; PBF's 0.35) and
    /// the wall limit dt ≤ `WALL_STEP`·dx/|v_wall| (a moving container's
    /// fastest wall point) apply to every solver. The result divides
    /// `remaining` into equal parts, so a frame never ends with a sliver.
    pub fn substep_length(&self, velocity_limit: Real, max_accel: Real, remaining: Real) -> Real {
        let dt = self.stability_limit(velocity_limit, max_accel);
        let n = (remaining / dt).ceil().max(1.0);
        remaining / n
    }

    /// The longest stable substep under the limits of [`Sim::substep_length`].
    pub fn stability_limit(&self, velocity_limit: Real, max_accel: Real) -> Real {
        let wall = self
            .containers
            .iter()
            .map(Container::max_wall_speed)
            .fold(0.0, Real::max);
        self.params.stability_limit(velocity_limit, max_accel, wall)
    }

    /// Stage: x += dt·v, walls move on by their planned motion, and the
    /// wall guard checks every move against the walls (in each container's
    /// frame, so moving walls are checked as they move).
    pub fn advect(&mut self, dt: Real) {
        self.frames.clear();
        let mut any_moved = false;
        for (c, m) in self.containers.iter_mut().zip(self.moved.iter_mut()) {
            let from = c.pose.frame();
            *m = c.is_moving();
            if *m {
                c.pose = c.advanced(dt);
                any_moved = true;
            }
            self.frames.push((from, c.pose.frame()));
        }
        // Rigid bodies step with the liquid's forces so far; their guard
        // runs before the walls', which have the last word.
        self.bodies.begin_advect(dt, &self.containers);
        let (containers, frames) = (&self.containers, &self.frames);
        let count = &self.guard_corrections;
        let n = self.fluid.x.len();
        let (bodies, hits) = self.bodies.guard(n, self.params.support);
        par::update2(&mut self.fluid.x, &mut self.fluid.v, |i, x, v| {
            let p0 = *x;
            let mut p1 = p0 + *v * dt;
            let body = bodies.apply(i, p0, &mut p1, v, &hits) as u32;
            count_corrections(
                count,
                body + guard_walls(containers, frames, p0, &mut p1, v),
            );
            *x = p1;
        });
        if any_moved {
            let drift = self
                .containers
                .iter()
                .any(|c| (c.pose.scale / c.sampled_scale - 1.0).abs() > RESAMPLE_DRIFT);
            if drift {
                self.resample_walls();
            } else {
                let moved = core::mem::take(&mut self.moved);
                self.boundary.follow(&self.containers, &moved);
                self.moved = moved;
            }
        }
        self.bodies.end_advect(&mut self.boundary, self.fluid.mass);
        self.invalidate_neighbours();
    }

    /// Keeps the positions before a position solve, for [`Sim::guard_moves`].
    pub fn keep_positions(&mut self) {
        self.before.clear();
        self.before.extend_from_slice(&self.fluid.x);
    }

    /// Stage: the body and wall guards on the moves a position solve made
    /// since [`Sim::keep_positions`] (walls and bodies are at rest
    /// meanwhile); the bodies get the reaction of their corrections.
    pub fn guard_moves(&mut self) {
        self.frames.clear();
        self.frames.extend(
            self.containers
                .iter()
                .map(|c| (c.pose.frame(), c.pose.frame())),
        );
        let (containers, frames, before) = (&self.containers, &self.frames, &self.before);
        let count = &self.guard_corrections;
        let n = self.fluid.x.len();
        let (bodies, hits) = self.bodies.guard_at_rest(n, self.params.support);
        par::update2(&mut self.fluid.x, &mut self.fluid.v, |i, x, v| {
            let p0 = before[i];
            let body = bodies.apply(i, p0, x, v, &hits) as u32;
            count_corrections(count, body + guard_walls(containers, frames, p0, x, v));
        });
        self.bodies.end_advect(&mut self.boundary, self.fluid.mass);
    }

    /// Wall-guard corrections since the last call, and reset.
    pub fn take_guard_corrections(&mut self) -> u32 {
        self.guard_corrections.swap(0, Ordering::Relaxed)
    }

    pub fn bytes(&self) -> usize {
        self.fluid.bytes()
            + self.boundary.bytes()
            + self.nb.bytes()
            + self.acc.capacity() * 8
            + self.scratch.capacity() * 4
            + self.before.capacity() * 8
            + 4 * self
                .pressure_acc
                .iter()
                .chain(&self.pressure_scratch)
                .map(Vec::capacity)
                .sum::<usize>()
    }
}

/// Every container's wall guard on the move `p0 → *p1`, each container
/// going between its `frames` entry's two frames; returns how many
/// corrected it.
#[inline]
fn guard_walls(
    containers: &[Container],
    frames: &[(Frame, Frame)],
    p0: Vec2,
    p1: &mut Vec2,
    v: &mut Vec2,
) -> u32 {
    containers
        .iter()
        .zip(frames)
        .map(|(c, (from, to))| c.guard(from, to, p0, p1, v) as u32)
        .sum()
}

/// Adds `n` guard corrections to the count (no atomic write for none).
#[inline]
fn count_corrections(count: &AtomicU32, n: u32) {
    if n > 0 {
        count.fetch_add(n, Ordering::Relaxed);
    }
}
