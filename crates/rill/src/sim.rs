//! The simulation state shared by every solver, and the stages they compose.
//!
//! A pressure solver's `substep` is written as the paper's algorithm in
//! terms of these stages: find neighbours (and densities), accumulate
//! non-pressure accelerations, choose the time step, advect with the wall
//! guard.

use crate::boundary::{Boundary, WallGuard};
use crate::def::{EquationOfState, SceneDef, SolverMethod};
use crate::fluid::Fluid;
use crate::force::NonPressureForce;
use crate::grid::{permute, Grid};
use crate::kernel::KernelKind;
use crate::math::{Real, Vec2};
use crate::neighbourhood::Neighbourhood;
use crate::par;
use core::sync::atomic::{AtomicU32, Ordering};

/// Constants derived from the scene, in SI units.
#[derive(Clone, Debug)]
pub struct Params {
    /// Particle spacing dx, m.
    pub spacing: Real,
    /// Rest density ρ₀, kg/m³ (kg/m² per unit depth in 2D).
    pub rest_density: Real,
    /// Particle mass m = ρ₀ dx² scaled so a lattice at rest sums to ρ₀, kg/m.
    pub mass: Real,
    pub kernel: KernelKind,
    /// Support radius R, m.
    pub support: Real,
    /// Smoothing length h = R/2, m (the length in the time-step limits).
    pub h: Real,
    /// Dynamic viscosity μ, Pa·s.
    pub viscosity: Real,
    /// Monaghan artificial viscosity α.
    pub artificial_viscosity: Real,
    /// Numerical sound speed c₀, m/s.
    pub sound_speed: Real,
    pub gravity: Vec2,
    pub method: SolverMethod,
    pub eos: EquationOfState,
    pub cfl: Real,
    pub max_dt: Real,
    pub density_tolerance: Real,
    pub divergence_tolerance: Real,
    pub max_iterations: u32,
}

impl Params {
    pub fn from_def(def: &SceneDef) -> Params {
        let f = &def.fluid;
        let s = &def.solver;
        let dx = f.spacing;
        let support = f.support_ratio * dx;
        let gravity = Vec2::new(def.gravity[0], def.gravity[1]);
        // Reference speed of the flow: free fall over the tallest block, or
        // from the highest nozzle to the lowest floor plus its exit speed.
        let g = gravity.length().max(0.1);
        let height = def
            .blocks
            .iter()
            .map(|b| b.max[1] - b.min[1])
            .fold(0.0, Real::max)
            .max(10.0 * dx);
        let floor = def
            .containers
            .iter()
            .flat_map(|c| c.outline.iter().map(|p| p[1]))
            .fold(Real::MAX, Real::min);
        let v_pour = def
            .emitters
            .iter()
            .map(|e| (2.0 * g * (e.position[1] - floor).max(0.0)).sqrt() + e.speed)
            .fold(0.0, Real::max);
        let v_ref = (2.0 * g * height).sqrt().max(v_pour);
        let sound_speed = s.sound_speed.unwrap_or(10.0 * v_ref);
        // Mass so that the interior of the initial lattice is at ρ₀ exactly
        // (the lattice sum of the kernel is 1 only up to quadrature error).
        let lattice_sum = crate::with_kernel!(f.kernel, support, |k| {
            use crate::kernel::SmoothingKernel;
            let n = f.support_ratio.ceil() as i32;
            let mut sum = 0.0;
            for i in -n..=n {
                for j in -n..=n {
                    sum += k.w(Vec2::new(i as Real * dx, j as Real * dx).length());
                }
            }
            sum
        });
        Params {
            spacing: dx,
            rest_density: f.rest_density,
            mass: f.rest_density / lattice_sum,
            kernel: f.kernel,
            support,
            h: 0.5 * support,
            viscosity: f.viscosity,
            artificial_viscosity: f.artificial_viscosity,
            sound_speed,
            gravity,
            method: s.method,
            eos: s.eos,
            cfl: s.cfl.unwrap_or(match s.method {
                SolverMethod::Wcsph => 0.25,
                SolverMethod::Dfsph => 0.4,
            }),
            max_dt: s.max_dt,
            density_tolerance: s.density_tolerance,
            divergence_tolerance: s.divergence_tolerance,
            max_iterations: s.max_iterations,
        }
    }
}

/// State and scratch shared by the solvers.
pub struct Sim {
    pub params: Params,
    pub fluid: Fluid,
    pub boundary: Boundary,
    pub nb: Neighbourhood,
    pub guard: WallGuard,
    pub forces: Vec<Box<dyn NonPressureForce>>,
    /// Non-pressure accelerations of the current substep, m/s².
    pub acc: Vec<Vec2>,
    /// Are `nb` and `fluid.rho` valid for the current positions?
    pub neighbours_valid: bool,
    guard_corrections: AtomicU32,
    scratch: Vec<Real>,
}

impl Sim {
    pub fn new(
        params: Params,
        fluid: Fluid,
        boundary: Boundary,
        grid: Grid,
        guard: WallGuard,
    ) -> Sim {
        let cap = fluid.capacity();
        Sim {
            params,
            fluid,
            boundary,
            nb: Neighbourhood::new(grid),
            guard,
            forces: Vec::new(),
            acc: Vec::with_capacity(cap),
            neighbours_valid: false,
            guard_corrections: AtomicU32::new(0),
            scratch: Vec::with_capacity(cap),
        }
    }

    pub fn len(&self) -> usize {
        self.fluid.len()
    }
    pub fn is_empty(&self) -> bool {
        self.fluid.is_empty()
    }

    /// Stage: sort particles into cell order (also reordering the solver's
    /// own per-particle arrays `extra`), build neighbour lists, sum densities.
    pub fn find_neighbours(&mut self, extra: &mut [&mut Vec<Real>]) {
        self.nb.grid.sort(&self.fluid.x);
        let order = &self.nb.grid.order;
        self.fluid.permute(order);
        for a in extra.iter_mut() {
            permute(a, &mut self.scratch, order);
        }
        let p = &self.params;
        let b = &self.boundary;
        self.nb.build(
            p.kernel,
            p.support,
            &self.fluid.x,
            self.fluid.mass,
            &b.x,
            &b.grid,
            &b.psi,
            &mut self.fluid.rho,
        );
        self.neighbours_valid = true;
    }

    /// Stage: `acc` = gravity + every non-pressure force.
    pub fn non_pressure_accelerations(&mut self) {
        let g = self.params.gravity;
        self.acc.clear();
        self.acc.resize(self.fluid.len(), g);
        let mut acc = core::mem::take(&mut self.acc);
        for f in &self.forces {
            f.accumulate(self, &mut acc);
        }
        self.acc = acc;
    }

    /// Largest particle speed, m/s.
    pub fn max_speed(&self) -> Real {
        self.fluid.max_speed()
    }

    /// Stage: the substep length from the stability limits (validation.md,
    /// "Stability and time step"), fitted to the rest of the frame.
    ///
    /// `velocity_limit` is the solver's CFL limit and `max_accel` the force
    /// per unit mass the solver integrates explicitly; the viscous limit
    /// dt ≤ 0.125 h²/ν, with ν the physical kinematic viscosity plus the
    /// artificial one (α c₀ h/8 in 2D, Monaghan 1992), and the force limit
    /// dt ≤ 0.25 √(h/|a|) apply to every solver. The result divides
    /// `remaining` into equal parts, so a frame never ends with a sliver.
    pub fn substep_length(&self, velocity_limit: Real, max_accel: Real, remaining: Real) -> Real {
        let dt = self.stability_limit(velocity_limit, max_accel);
        let n = (remaining / dt).ceil().max(1.0);
        remaining / n
    }

    /// The longest stable substep under the limits of [`Sim::substep_length`].
    pub fn stability_limit(&self, velocity_limit: Real, max_accel: Real) -> Real {
        let p = &self.params;
        let mut dt = velocity_limit.min(p.max_dt);
        let nu = p.viscosity / p.rest_density + p.artificial_viscosity * p.sound_speed * p.h / 8.0;
        if nu > 0.0 {
            dt = dt.min(0.125 * p.h * p.h / nu);
        }
        if max_accel > 0.0 {
            dt = dt.min(0.25 * (p.h / max_accel).sqrt());
        }
        dt
    }

    /// Stage: x += dt·v, with the wall guard on every move.
    pub fn advect(&mut self, dt: Real) {
        let guard = &self.guard;
        let count = &self.guard_corrections;
        par::update2(&mut self.fluid.x, &mut self.fluid.v, |_, x, v| {
            let p0 = *x;
            let mut p1 = p0 + *v * dt;
            if guard.correct(p0, &mut p1, v) {
                count.fetch_add(1, Ordering::Relaxed);
            }
            *x = p1;
        });
        self.neighbours_valid = false;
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
    }
}
