//! The public entry point: build a world from a scene, step it by frames.

use crate::boundary::{Boundary, Outline, WallGuard};
use crate::def::{DefError, SceneDef, SolverMethod};
use crate::emit::{self, Emitter};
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

/// Radius of a burst or push: (0, 10] m.
fn check_radius(field: &str, radius: Real) -> Result<(), DefError> {
    if radius.is_finite() && radius > 0.0 && radius <= 10.0 {
        Ok(())
    } else {
        Err(DefError {
            field: field.into(),
            message: format!("{radius} m is not in (0, 10] m"),
        })
    }
}

/// A fluid simulation.
pub struct World {
    sim: Sim,
    solver: Box<dyn PressureSolver>,
    emitters: Vec<Emitter>,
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
            emitters: def.emitters.iter().cloned().map(Emitter::new).collect(),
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
            self.sim.params.gravity = self.gravity_now();
            let s = self.solver.substep(&mut self.sim, remaining);
            stats.substeps += 1;
            stats.dt_min = stats.dt_min.min(s.dt);
            stats.dt_max = stats.dt_max.max(s.dt);
            stats.density_iterations += s.density_iterations;
            stats.divergence_iterations += s.divergence_iterations;
            self.time += s.dt as f64;
            for e in &mut self.emitters {
                e.advance(&mut self.sim, &self.def, s.dt);
            }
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

    /// Gravity in effect now, m/s² (see `SceneDef::gravity_ramp`).
    pub fn gravity_now(&self) -> Vec2 {
        let g = Vec2::new(self.def.gravity[0], self.def.gravity[1]);
        let ramp = self.def.gravity_ramp as f64;
        if ramp > 0.0 && self.time < ramp {
            let s = 0.5 * (1.0 + (core::f64::consts::PI * (self.time / ramp - 0.5)).sin());
            g * s as Real
        } else {
            g
        }
    }

    /// Gravity, m/s²; each component in [−100, 100].
    pub fn set_gravity(&mut self, g: [Real; 2]) -> Result<(), DefError> {
        let mut def = self.def.clone();
        def.gravity = g;
        def.validate()?;
        let auto_c = self.def.solver.sound_speed.is_none();
        self.def = def;
        self.sim.params.gravity = self.gravity_now();
        if auto_c {
            // Keep the compressibility bound gH/c₀² as the gravity changes.
            self.sim.params.sound_speed = Params::from_def(&self.def).sound_speed;
        }
        Ok(())
    }

    /// Dynamic viscosity μ, Pa·s; range [0, 100].
    pub fn set_viscosity(&mut self, mu: Real) -> Result<(), DefError> {
        let mut def = self.def.clone();
        def.fluid.viscosity = mu;
        def.validate()?;
        self.def = def;
        self.sim.params.viscosity = mu;
        Ok(())
    }

    /// Pour rate of emitter `index`, particles/s.
    pub fn set_emitter_rate(&mut self, index: usize, rate: Real) -> Result<(), DefError> {
        let field = format!("emitters[{index}].rate");
        let Some(e) = self.emitters.get_mut(index) else {
            return Err(DefError {
                field,
                message: format!("there are only {} emitters", self.def.emitters.len()),
            });
        };
        let mut d = e.def.clone();
        d.rate = rate;
        d.validate(&format!("emitters[{index}]"), self.sim.params.spacing)?;
        e.def = d.clone();
        self.def.emitters[index] = d;
        Ok(())
    }

    /// Drops a disc of liquid (radius in m) centred at `centre`, on a lattice
    /// of the particle spacing, skipping places taken by liquid or walls and
    /// stopping at capacity. Returns particles added.
    pub fn burst(&mut self, centre: Vec2, radius: Real) -> Result<usize, DefError> {
        if !centre.is_finite() {
            return Err(DefError {
                field: "burst.centre".into(),
                message: "must be finite".into(),
            });
        }
        check_radius("burst.radius", radius)?;
        Ok(emit::burst(&mut self.sim, &self.def, centre, radius))
    }

    /// User force: adds `delta_v` (m/s) to the particles within `radius` m
    /// of `centre`, weighted by (1 − r/radius)² so the push has no edge.
    pub fn push(&mut self, centre: Vec2, radius: Real, delta_v: Vec2) -> Result<(), DefError> {
        if !centre.is_finite() || !delta_v.is_finite() {
            return Err(DefError {
                field: "push".into(),
                message: "centre and velocity must be finite".into(),
            });
        }
        check_radius("push.radius", radius)?;
        if delta_v.length() > 50.0 {
            return Err(DefError {
                field: "push.delta_v".into(),
                message: "more than 50 m/s".into(),
            });
        }
        let f = &mut self.sim.fluid;
        for i in 0..f.len() {
            let r = (f.x[i] - centre).length();
            if r < radius {
                let w = 1.0 - r / radius;
                f.v[i] += delta_v * (w * w);
            }
        }
        Ok(())
    }

    /// The substep the solver would take next, s: step by a multiple of it
    /// (times 0.999, against rounding) to advance in whole substeps. A
    /// caller that steps in pieces shorter than a frame should size them
    /// from this, not from the last substep taken: a piece slightly longer
    /// than one stable substep is split into two half-length ones.
    pub fn stable_dt(&self) -> Real {
        self.solver.stable_dt(&self.sim)
    }

    /// Particle capacity (max particles).
    pub fn capacity(&self) -> usize {
        self.sim.fluid.capacity()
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
