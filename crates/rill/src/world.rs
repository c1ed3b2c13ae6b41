//! The public entry point: build a world from a scene, step it by frames.

use crate::boundary::{Boundary, Outline, WallGuard};
use crate::def::{DefError, SceneDef, SolverMethod};
use crate::fluid::Fluid;
use crate::geometry::{outline_segments, Segment};
use crate::grid::Grid;
use crate::math::{Real, Vec2};
use crate::sim::{Params, Sim};
use crate::solver::dfsph::Dfsph;
use crate::solver::wcsph::Wcsph;
use crate::solver::PressureSolver;
use crate::viscosity::{monaghan1992::Monaghan1992, morris1997::Morris1997};

/// What one frame did.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FrameStats {
    /// Substeps taken.
    pub substeps: u32,
    /// Shortest and longest substep, s.
    pub dt_min: Real,
    pub dt_max: Real,
    /// Pressure-solve iterations, summed over substeps.
    pub density_iterations: u32,
    /// Divergence-solve iterations, summed over substeps.
    pub divergence_iterations: u32,
    /// Particles the wall guard put back on the fluid side.
    pub guard_corrections: u32,
}

/// A fluid simulation.
pub struct World {
    sim: Sim,
    solver: Box<dyn PressureSolver>,
    def: SceneDef,
    time: f64,
    frames: u64,
    last: FrameStats,
}

impl World {
    /// Builds a world, or says which field of `def` is wrong.
    pub fn new(def: &SceneDef) -> Result<World, DefError> {
        def.validate()?;
        let params = Params::from_def(def);
        let dx = params.spacing;
        let mut segments: Vec<Segment> = Vec::new();
        let mut outlines = Vec::new();
        let (mut lo, mut hi) = (
            Vec2::new(Real::MAX, Real::MAX),
            Vec2::new(Real::MIN, Real::MIN),
        );
        for c in &def.containers {
            let v = c.vertices();
            // Validated above; the error cannot occur here.
            let segs = outline_segments(&v, c.closed).map_err(|e| DefError {
                field: "containers".into(),
                message: e.to_string(),
            })?;
            for p in &v {
                lo = lo.min(*p);
                hi = hi.max(*p);
            }
            segments.extend_from_slice(&segs);
            outlines.push(Outline {
                vertices: v,
                closed: c.closed,
                segments: segs,
            });
        }
        let margin = Vec2::new(2.0 * params.support, 2.0 * params.support);
        let grid = Grid::new(lo - margin, hi + margin, params.support);
        // The wall lattice continues the fluid blocks' lattice when blocks
        // start at a container corner (the usual case).
        let origin = def
            .blocks
            .first()
            .map(|b| Vec2::new(b.min[0], b.min[1]))
            .unwrap_or(lo);
        let boundary = Boundary::sample(
            &outlines,
            origin,
            dx,
            params.rest_density,
            params.kernel,
            params.support,
            grid.clone(),
        );
        let guard = WallGuard::new(segments, grid.clone(), dx);
        let n0 = def.initial_particles() as usize;
        let capacity = def.max_particles.map(|m| m as usize).unwrap_or(n0).max(n0);
        let mut fluid = Fluid::with_capacity(capacity, params.mass);
        for b in &def.blocks {
            for p in b.lattice(dx) {
                fluid.push(p, Vec2::ZERO, params.rest_density);
            }
        }
        let solver: Box<dyn PressureSolver> = match params.method {
            SolverMethod::Dfsph => Box::new(Dfsph::default()),
            SolverMethod::Wcsph => Box::new(Wcsph),
        };
        let mut sim = Sim::new(params, fluid, boundary, grid, guard);
        sim.forces.push(Box::new(Morris1997));
        sim.forces.push(Box::new(Monaghan1992));
        sim.find_neighbours(&mut []);
        Ok(World {
            sim,
            solver,
            def: def.clone(),
            time: 0.0,
            frames: 0,
            last: FrameStats::default(),
        })
    }

    /// Advances by `frame_dt` seconds in as many substeps as stability needs.
    pub fn step(&mut self, frame_dt: Real) -> Result<FrameStats, DefError> {
        if !frame_dt.is_finite() || frame_dt <= 0.0 || frame_dt > 1.0 {
            return Err(DefError {
                field: "frame_dt".into(),
                message: format!("{frame_dt} s is not in (0, 1] s"),
            });
        }
        let mut stats = FrameStats {
            dt_min: Real::INFINITY,
            ..FrameStats::default()
        };
        let mut remaining = frame_dt;
        while remaining > 0.0 {
            let s = self.solver.substep(&mut self.sim, remaining);
            stats.substeps += 1;
            stats.dt_min = stats.dt_min.min(s.dt);
            stats.dt_max = stats.dt_max.max(s.dt);
            stats.density_iterations += s.density_iterations;
            stats.divergence_iterations += s.divergence_iterations;
            self.time += s.dt as f64;
            // `substep_length` returns exactly `remaining` for the last one.
            remaining = if s.dt >= remaining {
                0.0
            } else {
                remaining - s.dt
            };
        }
        stats.guard_corrections = self.sim.take_guard_corrections();
        self.frames += 1;
        self.last = stats;
        Ok(stats)
    }

    /// Advances one frame of the scene's `frame_dt`.
    pub fn step_frame(&mut self) -> FrameStats {
        let dt = self.def.frame_dt;
        // `frame_dt` was validated at construction.
        self.step(dt).unwrap_or_default()
    }

    /// Simulated time, s.
    pub fn time(&self) -> f64 {
        self.time
    }
    pub fn frames(&self) -> u64 {
        self.frames
    }
    pub fn last_frame(&self) -> FrameStats {
        self.last
    }
    pub fn def(&self) -> &SceneDef {
        &self.def
    }
    pub fn params(&self) -> &Params {
        &self.sim.params
    }
    pub fn solver_name(&self) -> &'static str {
        self.solver.name()
    }
    /// Fluid particles (in grid order; `id` identifies them).
    pub fn fluid(&self) -> &Fluid {
        &self.sim.fluid
    }
    pub fn boundary(&self) -> &Boundary {
        &self.sim.boundary
    }
    pub fn wall_segments(&self) -> &[Segment] {
        self.sim.guard.segments()
    }
    /// Neighbour lists, valid for the current positions after every frame.
    pub fn neighbourhood(&self) -> &crate::neighbourhood::Neighbourhood {
        &self.sim.nb
    }
    pub fn particle_count(&self) -> usize {
        self.sim.fluid.len()
    }

    /// Bytes held by every buffer of the world.
    pub fn memory_bytes(&self) -> usize {
        self.sim.bytes() + self.solver.bytes()
    }

    /// FNV-1a hash of positions and velocities in particle-id order: equal
    /// hashes mean bit-identical states.
    pub fn state_hash(&self) -> u64 {
        let f = &self.sim.fluid;
        let mut by_id: Vec<usize> = (0..f.len()).collect();
        by_id.sort_by_key(|&i| f.id[i]);
        let mut h: u64 = 0xcbf29ce484222325;
        let mut eat = |v: u32| {
            for b in v.to_le_bytes() {
                h ^= b as u64;
                h = h.wrapping_mul(0x100000001b3);
            }
        };
        for i in by_id {
            eat(f.id[i]);
            eat(f.x[i].x.to_bits());
            eat(f.x[i].y.to_bits());
            eat(f.v[i].x.to_bits());
            eat(f.v[i].y.to_bits());
        }
        h
    }
}
