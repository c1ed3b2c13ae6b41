//! The public entry point: build a world from a scene, step it by frames.

use crate::boundary::Boundary;
use crate::container::Container;
use crate::def::{DefError, EmitterDef, PeriodicDef, SceneDef, SolverMethod};
use crate::emit::{self, Emitter};
use crate::fluid::Fluid;
use crate::force::NonPressureForce;
use crate::geometry::Segment;
use crate::grid::{Grid, Periodic};
use crate::math::{Portable, Real, Vec2};
use crate::sim::{Params, Sim};
use crate::solver::dfsph::Dfsph;
use crate::solver::pbf::Pbf;
use crate::solver::wcsph::Wcsph;
use crate::solver::PressureSolver;
use crate::viscosity::Viscosity;

/// The shortest step [`World::step`] takes, s. Position-based velocity
/// updates (PBF's v = (x* − x)/dt, and the wall guard's corrections) divide
/// a displacement by the step: when the step's motion is below what an f32
/// position resolves (1.5e-8 m at 0.2 m from the origin), that rounding
/// becomes the velocity. The fuzz test found steps of 1e-9 s giving 7 m/s
/// and 1e-30 s NaN; at 1e-5 s the rounding is below 2e-3 m/s. A solver's
/// own substeps may be shorter (they move particles by a CFL fraction of a
/// spacing, far above the rounding).
pub const MIN_STEP: Real = 1e-5;

/// The fastest an explosion may push a particle, m/s (as a push's
/// largest Δv): faster, the next substeps would be spent on a few
/// particles flying through the walls' guard.
pub const MAX_EXPLOSION_SPEED: Real = 50.0;

/// What one frame did.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FrameStats {
    /// Substeps taken.
    pub substeps: u32,
    /// Shortest substep, s.
    pub dt_min: Real,
    /// Longest substep, s.
    pub dt_max: Real,
    /// Pressure-solve iterations, summed over substeps.
    pub density_iterations: u32,
    /// Divergence-solve iterations, summed over substeps.
    pub divergence_iterations: u32,
    /// Implicit viscosity-solve iterations (BiCGSTAB), summed
    /// over substeps (0 where the viscosity is explicit).
    pub viscosity_iterations: u32,
    /// Particles the wall guard put back on the fluid side.
    pub guard_corrections: u32,
    /// Wall-clock time per stage of the substep, summed over the frame
    /// (zero without a clock, see [`World::set_clock`]).
    pub profile: crate::pipeline::Profile,
}

/// An explosion's weight at `x`: 1 − r/radius within reach, 0 at the
/// centre itself (no direction) and beyond.
fn explosion_weight(x: Vec2, centre: Vec2, radius: Real) -> Real {
    let r = (x - centre).length();
    if r < radius && r > 0.0 {
        1.0 - r / radius
    } else {
        0.0
    }
}

/// Liquid in and out, counted since the start and as rates over the last
/// [`FLOW_WINDOW`] seconds.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Flow {
    /// Particles added by nozzles and bursts since the start.
    pub added: u64,
    /// Particles that left the domain (through an outlet or over a rim)
    /// and were removed, since the start.
    pub removed: u64,
    /// Particles/s added, over the last window.
    pub inflow: Real,
    /// Particles/s removed, over the last window.
    pub outflow: Real,
    /// Volume of one particle, m² per metre of depth (dx²): rates times
    /// this are volume rates, m²/s (m³/s per metre of depth).
    pub particle_volume: Real,
}

pub use crate::grid::GRID_SPLIT;

/// The window of the flow rates, s.
pub const FLOW_WINDOW: f64 = 0.5;

/// Builds a [`World`] (see [`World::builder`]).
pub struct WorldBuilder<'a> {
    def: &'a SceneDef,
    engine: crate::bodies::engine::EngineFactory,
    clock: Option<crate::pipeline::Clock>,
}

impl WorldBuilder<'_> {
    /// The rigid-body engine for the world's bodies (default: the build's,
    /// rapier2d with the `rapier` feature); a factory returning `None`
    /// makes scenes with bodies refused.
    pub fn rigid_engine(mut self, factory: crate::bodies::engine::EngineFactory) -> Self {
        self.engine = factory;
        self
    }
    /// A monotonic clock in seconds for the stage profile (see
    /// [`World::set_clock`]).
    pub fn clock(mut self, clock: crate::pipeline::Clock) -> Self {
        self.clock = Some(clock);
        self
    }
    /// The world, or which field of the scene is wrong.
    pub fn build(self) -> Result<World, DefError> {
        World::build(self.def, self.engine, self.clock)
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
    added: u64,
    /// (time, added, removed) at the end of recent frames, oldest first.
    flow_log: std::collections::VecDeque<(f64, u64, u64)>,
    /// The embedder's clock for the stage profile, if any.
    clock: Option<crate::pipeline::Clock>,
    /// The non-pressure forces, in the order they are summed.
    forces: Vec<Box<dyn NonPressureForce>>,
}

impl World {
    /// Builds a world with the build's rigid-body engine and no clock, or
    /// says which field of `def` is wrong (`World::builder(def).build()`).
    pub fn new(def: &SceneDef) -> Result<World, DefError> {
        World::builder(def).build()
    }

    /// A builder for a world of `def`, to give it a rigid-body engine of the
    /// embedder's or a clock for the stage profile.
    pub fn builder(def: &SceneDef) -> WorldBuilder<'_> {
        WorldBuilder {
            def,
            engine: crate::bodies::engine::default_engine,
            clock: None,
        }
    }

    fn build(
        def: &SceneDef,
        engine: crate::bodies::engine::EngineFactory,
        clock: Option<crate::pipeline::Clock>,
    ) -> Result<World, DefError> {
        def.validate()?;
        let params = Params::from_def(def);
        let dx = params.spacing;
        let mut containers = Vec::with_capacity(def.containers.len());
        for (i, c) in def.containers.iter().enumerate() {
            // Validated above; an error here names the container anyway.
            let c = Container::new(c, dx, params.support).map_err(|e| DefError {
                field: format!("containers[{i}]"),
                message: e.message,
            })?;
            containers.push(c);
        }
        let (lo, hi) = def.containers_bounds();
        let margin = Vec2::new(2.0 * params.support, 2.0 * params.support);
        let periodic = def
            .periodic
            .as_ref()
            .map_or_else(Periodic::default, PeriodicDef::axes);
        let grid = Grid::for_radius(lo - margin, hi + margin, params.support, GRID_SPLIT)
            .with_periodic(periodic);
        // The wall lattice continues the fluid blocks' lattice when blocks
        // start at a container corner (the usual case).
        let mut origin = def
            .blocks
            .first()
            .map(|b| Vec2::new(b.min[0], b.min[1]))
            .or_else(|| def.fills.first().map(|f| f.extent(def).0))
            .or_else(|| {
                def.polygon_blocks
                    .first()
                    .map(|b| crate::geometry::bounds(b.outline()).0)
            })
            .unwrap_or(lo);
        // Along a periodic axis it starts at the period's lower end, so that
        // the walls' lattice continues across the seam.
        if periodic.len.x > 0.0 {
            origin.x = periodic.lo.x;
        }
        if periodic.len.y > 0.0 {
            origin.y = periodic.lo.y;
        }
        // The fills' and polygon blocks' sites once (`initial_particles`
        // would lay them out again).
        let fill_sites = def.fill_sites();
        let polygon_sites = def.polygon_sites();
        let n0 = def.block_particles() as usize + fill_sites.len() + polygon_sites.len();
        let capacity = def.max_particles.map(|m| m as usize).unwrap_or(n0).max(n0);
        let bodies = crate::bodies::Bodies::new(&def.bodies, &params, &containers, engine)?;
        let mut fluid = Fluid::with_capacity(capacity, params.mass);
        // A body displaces the liquid it covers.
        let sites = def
            .blocks
            .iter()
            .flat_map(|b| b.lattice(dx))
            .chain(fill_sites)
            .chain(polygon_sites);
        for p in sites.filter(|&p| !bodies.covers(p, 0.5 * dx)) {
            fluid.push(p, Vec2::ZERO, params.rest_density);
        }
        let mut solver: Box<dyn PressureSolver> = match params.method {
            SolverMethod::Dfsph => Box::new(Dfsph::default()),
            SolverMethod::Wcsph => Box::new(Wcsph::default()),
            SolverMethod::Pbf => Box::new(Pbf::default()),
        };
        let mut sim = Sim::new(params, fluid, containers, origin, grid);
        sim.bodies = bodies;
        sim.bodies.append_particles(&mut sim.boundary);

        sim.find_neighbours(&mut []);
        // As after every search (PBF's depth limit holds from the first substep).
        solver.after_neighbours(&sim.context());
        Ok(World {
            sim,
            solver,
            emitters: def.emitters.iter().cloned().map(Emitter::new).collect(),
            def: def.clone(),
            time: 0.0,
            frames: 0,
            last: FrameStats::default(),
            added: 0,
            flow_log: std::collections::VecDeque::with_capacity(64),
            clock,
            forces: vec![
                Box::new(Viscosity::default()),
                Box::new(crate::force::wind::Wind),
            ],
        })
    }

    /// Advances by `frame_dt` seconds, in [`MIN_STEP`, 1] s, in as many
    /// substeps as stability needs.
    pub fn step(&mut self, frame_dt: Real) -> Result<FrameStats, DefError> {
        if !frame_dt.is_finite() || !(MIN_STEP..=1.0).contains(&frame_dt) {
            return Err(DefError {
                field: "frame_dt".into(),
                message: format!("{frame_dt} s is not in [{MIN_STEP}, 1] s"),
            });
        }
        self.apply_events(frame_dt)?;
        let mut stats = FrameStats {
            dt_min: Real::INFINITY,
            ..FrameStats::default()
        };
        let mut remaining = frame_dt;
        while remaining > 0.0 {
            self.sim.params.gravity = self.gravity_now();
            self.sim.plan_wall_motion(self.time);
            self.sim.bodies.set_time(self.time);
            let s = crate::pipeline::substep(
                &mut self.sim,
                self.solver.as_mut(),
                &self.forces,
                remaining,
                self.clock,
                &mut stats.profile,
            );
            stats.substeps += 1;
            stats.dt_min = stats.dt_min.min(s.dt);
            stats.dt_max = stats.dt_max.max(s.dt);
            stats.density_iterations += s.density_iterations;
            stats.divergence_iterations += s.divergence_iterations;
            stats.viscosity_iterations += s.viscosity_iterations;
            self.time += s.dt as f64;
            for e in &mut self.emitters {
                self.added += e.advance(&mut self.sim, s.dt) as u64;
            }
            // `substep_length` returns exactly `remaining` for the last one.
            remaining = if s.dt >= remaining {
                0.0
            } else {
                remaining - s.dt
            };
        }
        self.sim.bodies.end_frame();
        stats.guard_corrections = self.sim.take_guard_corrections();
        self.flow_log
            .push_back((self.time, self.added, self.sim.removed));
        while self
            .flow_log
            .front()
            .is_some_and(|&(t, _, _)| t < self.time - FLOW_WINDOW - 1e-9)
        {
            self.flow_log.pop_front();
        }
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
            let s = 0.5 * (1.0 + (core::f64::consts::PI * (self.time / ramp - 0.5)).sin_p());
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
        self.sim.params.choose_viscosity_solve();
        Ok(())
    }

    /// The wind over the liquid (`None`: calm); see [`crate::def::WindDef`]
    /// for units and ranges. Refused, changing nothing, if out of range.
    pub fn set_wind(&mut self, wind: Option<crate::def::WindDef>) -> Result<(), DefError> {
        let mut def = self.def.clone();
        def.wind = wind;
        def.validate()?;
        let p = Params::from_def(&def);
        self.sim.params.wind_velocity = p.wind_velocity;
        self.sim.params.wind_stress_coefficient = p.wind_stress_coefficient;
        self.def = def;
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
        crate::def::check_radius("burst.radius", radius)?;
        let n = emit::burst(&mut self.sim, centre, radius);
        self.added += n as u64;
        Ok(n)
    }

    /// An explosion (`ExplosionDef`): gives the particles within
    /// `radius` m of `centre` a push away from it, Δvᵢ = J·wᵢ/(Σⱼ m wⱼ)·r̂ᵢ
    /// with wᵢ = 1 − rᵢ/radius, so the radial momentum it adds, Σ m Δv·r̂,
    /// is the impulse J (N·s per metre of depth); a particle exactly at the
    /// centre has no direction and gets nothing. Refused, with nothing
    /// changed, where it would push a particle faster than
    /// [`MAX_EXPLOSION_SPEED`] (too much impulse for the liquid there).
    /// Returns the particles pushed.
    pub fn explode(
        &mut self,
        centre: Vec2,
        impulse: Real,
        radius: Real,
    ) -> Result<usize, DefError> {
        let per = self.explosion_share(centre, impulse, radius)?;
        Ok(self.push_radially(centre, radius, per))
    }

    /// Adds per·wᵢ·r̂ᵢ to the velocities of the particles within `radius`
    /// of `centre` (an explosion whose share `per` is checked); returns
    /// how many.
    fn push_radially(&mut self, centre: Vec2, radius: Real, per: Real) -> usize {
        let f = &mut self.sim.fluid;
        let mut pushed = 0;
        for i in 0..f.len() {
            let w = explosion_weight(f.x[i], centre, radius);
            if w > 0.0 {
                let d = f.x[i] - centre;
                f.v[i] += d * (per * w / d.length());
                pushed += 1;
            }
        }
        pushed
    }

    /// J/(Σⱼ m wⱼ) of [`World::explode`], m/s, after its checks (0 where no
    /// particle is within reach). Reads only positions and masses.
    fn explosion_share(&self, centre: Vec2, impulse: Real, radius: Real) -> Result<Real, DefError> {
        let e = crate::def::ExplosionDef {
            position: [centre.x, centre.y],
            impulse,
            radius,
        };
        e.validate("explosion")?;
        let f = &self.sim.fluid;
        let w = |x: Vec2| explosion_weight(x, centre, radius);
        // Σ m w and the largest w, in one pass.
        let (total, w_max) = f.x.iter().fold((0.0f64, 0.0 as Real), |(t, m), &x| {
            let wx = w(x);
            (t + (f.mass * wx) as f64, m.max(wx))
        });
        if total == 0.0 {
            return Ok(0.0);
        }
        let per = (impulse as f64 / total) as Real;
        let fastest = per * w_max;
        if fastest > MAX_EXPLOSION_SPEED {
            return Err(DefError {
                field: "explosion.impulse".into(),
                message: format!(
                    "{impulse} N·s/m over the {total:.3} kg/m of weighted liquid within {radius} m would push particles at up to {fastest:.1} m/s, more than {MAX_EXPLOSION_SPEED} m/s"
                ),
            });
        }
        Ok(per)
    }

    /// The scene's events due in the frame [t, t + frame_dt), in their
    /// order in the scene; a refused one stops the step before it changes
    /// anything, with the event named.
    fn apply_events(&mut self, frame_dt: Real) -> Result<(), DefError> {
        let (t0, t1) = (self.time, self.time + frame_dt as f64);
        let due: Vec<(usize, crate::def::ExplosionDef)> = (self.def.events.iter().enumerate())
            .filter(|(_, e)| (t0..t1).contains(&(e.time as f64)))
            .map(|(k, e)| (k, e.explosion.clone()))
            .collect();
        // Every check first (they read positions only, which the events
        // do not move), so a refused event leaves the world as it was.
        let mut shares = Vec::with_capacity(due.len());
        for (k, e) in &due {
            let c = Vec2::new(e.position[0], e.position[1]);
            let per = self
                .explosion_share(c, e.impulse, e.radius)
                .map_err(|err| DefError {
                    field: format!("events[{k}].{}", err.field),
                    message: err.message,
                })?;
            shares.push((c, e.radius, per));
        }
        for (c, radius, per) in shares {
            self.push_radially(c, radius, per);
        }
        Ok(())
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
        crate::def::check_radius("push.radius", radius)?;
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
        crate::pipeline::stable_dt(&self.sim, self.solver.as_ref())
    }

    /// Gives the world a monotonic clock (seconds) so that every frame's
    /// [`FrameStats::profile`] records the time spent in each stage of the
    /// substep. The engine has no clock of its own (it runs where there is
    /// none, as in WebAssembly without imports); `None` turns timing off.
    pub fn set_clock(&mut self, clock: Option<crate::pipeline::Clock>) {
        self.clock = clock;
    }

    /// Liquid in and out.
    pub fn flow(&self) -> Flow {
        let (mut inflow, mut outflow) = (0.0, 0.0);
        if let (Some(a), Some(b)) = (self.flow_log.front(), self.flow_log.back()) {
            let dt = b.0 - a.0;
            if dt > 0.0 {
                inflow = ((b.1 - a.1) as f64 / dt) as Real;
                outflow = ((b.2 - a.2) as f64 / dt) as Real;
            }
        }
        Flow {
            added: self.added,
            removed: self.sim.removed,
            inflow,
            outflow,
            particle_volume: self.sim.params.spacing * self.sim.params.spacing,
        }
    }

    /// The rigid bodies, with their current states and the liquid's force
    /// on them over the last frame.
    pub fn bodies(&self) -> &[crate::bodies::Body] {
        &self.sim.bodies.list
    }

    /// Adds a rigid body while the world runs (a drop tool); see
    /// [`crate::edit::add_body`] for what is refused. Returns its index.
    pub fn add_body(&mut self, body: crate::BodyDef) -> Result<usize, DefError> {
        let field = format!("bodies[{}]", self.sim.bodies.len());
        if self.def.periodic.is_some() {
            return Err(DefError {
                field,
                message: "rigid bodies are not supported with periodic boundaries".into(),
            });
        }
        let k = crate::edit::add_body(&mut self.sim, &body, &field)?;
        self.def.bodies.push(body);
        Ok(k)
    }

    /// Starts or moves a drag of body `k`: its point `grab_local` (in the
    /// body's frame, centre of mass at the origin, m) is pulled towards the
    /// world point `target` (m) by a critically damped spring whose force
    /// is capped in proportion to the body's mass (see
    /// [`crate::bodies::Drag`]). Call again as the pointer moves; refused,
    /// changing nothing, for a bad index or coordinate.
    pub fn drag_body(&mut self, k: usize, grab_local: Vec2, target: Vec2) -> Result<(), DefError> {
        crate::edit::drag_body(&mut self.sim, k, grab_local, target)
    }

    /// Lets go of body `k` (it keeps its velocity: a drag can throw it).
    pub fn release_body(&mut self, k: usize) -> Result<(), DefError> {
        crate::edit::release_body(&mut self.sim, k)
    }

    /// Gives body `k`, moved by another rigid-body engine
    /// ([`crate::BodyDef::external`]), the state that engine has now: rill
    /// puts it there at once. In the next [`World::step`] it moves freely
    /// under gravity and the liquid's pressure and viscosity (coupled
    /// inside the pressure solve, as rill's own bodies are) but meets no
    /// wall or other body; after the step its `fluid_force`
    /// ([`World::bodies`]) is the liquid's mean force and torque on it
    /// over the step. The other engine applies that force with gravity in
    /// its own step of the same length, which resolves the contacts, and
    /// gives rill its new state: the loop of `examples/other_engine.rs`.
    ///
    /// Refused, changing nothing, for a body rill moves itself, a value
    /// that is not finite, a position beyond ±10 km, an angle beyond ±10⁴
    /// rad, a velocity over 100 m/s or a spin over 3600°/s, and a jump of
    /// more than two spacings from where rill has the body onto liquid (it
    /// would trap the liquid inside the body).
    ///
    /// ```
    /// use rill::prelude::*;
    /// let mut scene = SceneDef::default();
    /// scene.containers = vec![ContainerDef::rect([0.0, 0.0], [1.0, 1.0])];
    /// scene.blocks = vec![BlockDef { min: [0.0, 0.0], max: [1.0, 0.3] }];
    /// let mut crate_box = BodyDef::boxed(0.2, 0.1, 500.0, [0.5, 0.6]);
    /// crate_box.external = true; // the game's engine moves it
    /// scene.bodies = vec![crate_box];
    /// let mut world = World::new(&scene)?;
    /// // Where the game's engine has the box, falling at 0.6 m/s.
    /// let s = BodyState {
    ///     position: Vec2::new(0.5, 0.59),
    ///     angle: 0.0,
    ///     velocity: Vec2::new(0.0, -0.6),
    ///     omega: 0.0,
    /// };
    /// world.set_body_state(0, s)?;
    /// world.step(1.0 / 60.0)?;
    /// // Still above the water: no force from the liquid for the game's
    /// // engine to apply.
    /// assert_eq!(world.bodies()[0].fluid_force.total(), Vec2::ZERO);
    /// # Ok::<(), rill::DefError>(())
    /// ```
    pub fn set_body_state(
        &mut self,
        k: usize,
        state: crate::bodies::engine::BodyState,
    ) -> Result<(), DefError> {
        crate::edit::set_body_state(&mut self.sim, k, state)
    }

    /// Removes every body.
    pub fn clear_bodies(&mut self) {
        crate::edit::clear_bodies(&mut self.sim);
        self.def.bodies.clear();
    }

    /// The containers, with their current poses.
    pub fn containers(&self) -> &[Container] {
        &self.sim.containers
    }

    fn container_field(&self, index: usize) -> Result<String, DefError> {
        if index < self.sim.containers.len() {
            Ok(format!("containers[{index}]"))
        } else {
            Err(DefError {
                field: format!("containers[{index}]"),
                message: format!("there are only {} containers", self.sim.containers.len()),
            })
        }
    }

    /// Turns and scales container `index` towards `tilt_deg` (degrees,
    /// [−180, 180]) and `scale` ([0.5, 2]) at its tilt rate and
    /// [`crate::container::SCALE_RATE`]; the walls move kinematically while
    /// the simulation runs. Refused, changing nothing, if the liquid in a
    /// closed container would not fit at the new scale.
    pub fn set_container_pose(
        &mut self,
        index: usize,
        tilt_deg: Real,
        scale: Real,
    ) -> Result<(), DefError> {
        let field = self.container_field(index)?;
        if self.def.periodic.is_some() {
            return Err(DefError {
                field: format!("{field}.tilt_deg"),
                message: "with periodic boundaries the walls stay as sampled: not posed by hand"
                    .into(),
            });
        }
        if self.def.containers[index].motion.is_some() {
            return Err(DefError {
                field: format!("{field}.motion"),
                message: "the container follows its scheduled motion: it is not posed by hand"
                    .into(),
            });
        }
        let walls = self.sim.containers[index].world_outline();
        let held = self.sim.bodies.list.iter().position(|b| {
            b.is_kinematic() && crate::geometry::point_in_polygon(b.state.position, &walls)
        });
        if let Some(k) = held {
            return Err(DefError {
                field: format!("{field}.tilt_deg"),
                message: format!(
                    "bodies[{k}] follows a prescribed motion inside this container: its walls \
                     would run into it"
                ),
            });
        }
        let mut d = self.def.containers[index].clone();
        d.tilt_deg = tilt_deg;
        d.scale = scale;
        d.validate(&field, self.sim.params.spacing)?;
        let c = &self.sim.containers[index];
        if c.closed {
            let volume = c.liquid_volume(&self.sim.fluid.x, self.sim.params.spacing);
            let area = c.area() / (c.pose.scale * c.pose.scale) * scale * scale;
            // The liquid needs its area plus a margin for the wall layer and
            // compression.
            if volume > 0.9 * area {
                return Err(DefError {
                    field: format!("{field}.scale"),
                    message: format!(
                        "the {volume:.4} m² of liquid inside would not fit: at scale {scale} the container holds {area:.4} m²"
                    ),
                });
            }
        }
        let r = c.radius() * scale.max(c.pose.scale);
        let p = c.pose.position;
        let m = Vec2::new(r, r);
        crate::def::check_grid_size(
            &format!("{field}.scale"),
            p - m,
            p + m,
            self.sim.params.support,
            self.sim.params.spacing,
        )?;
        let c = &mut self.sim.containers[index];
        c.target.angle = tilt_deg.to_radians();
        c.target.scale = scale;
        self.def.containers[index].tilt_deg = tilt_deg;
        self.def.containers[index].scale = scale;
        Ok(())
    }

    /// Opens or closes outlet `outlet` of container `index` and sets its
    /// width (m, local, [spacing, half the outline]); the walls are sampled
    /// anew. Outlets are counted after the preset's own (the cone's opening
    /// is outlet 0 of a cone with an opening).
    pub fn set_outlet(
        &mut self,
        index: usize,
        outlet: usize,
        open: bool,
        width: Real,
    ) -> Result<(), DefError> {
        let field = self.container_field(index)?;
        let n = self.sim.containers[index].outlets.len();
        if outlet >= n {
            return Err(DefError {
                field: format!("{field}.outlets[{outlet}]"),
                message: format!("the container has {n} outlets"),
            });
        }
        let mut d = self.def.containers[index].clone();
        // The container keeps every outlet, open or not: the preset's own
        // first (a closed cone opening is `opening: 0` in the definition).
        let preset = n - d.outlets.len();
        if outlet < preset {
            // The cone's own opening: its width is the shape's `opening`.
            if let Some(crate::def::ShapeDef::Cone { opening, .. }) = d.shape.as_mut() {
                *opening = if open { width } else { 0.0 };
            }
        } else {
            d.outlets[outlet - preset].open = open;
            d.outlets[outlet - preset].width = width;
        }
        d.validate(&field, self.sim.params.spacing)?;
        if !width.is_finite() || width < self.sim.params.spacing {
            return Err(DefError {
                field: format!("{field}.outlets[{outlet}].width"),
                message: format!(
                    "{width} m is narrower than one particle spacing ({} m)",
                    self.sim.params.spacing
                ),
            });
        }
        self.def.containers[index] = d;
        let c = &mut self.sim.containers[index];
        c.outlets[outlet].open = open;
        c.outlets[outlet].width = width;
        c.cut();
        self.sim.resample_walls();
        Ok(())
    }

    /// Replaces nozzle `index` (position, direction, width, speed, rate);
    /// checked like a scene's emitter.
    pub fn set_emitter(&mut self, index: usize, def: EmitterDef) -> Result<(), DefError> {
        let field = format!("emitters[{index}]");
        let Some(e) = self.emitters.get_mut(index) else {
            return Err(DefError {
                field,
                message: format!("there are only {} emitters", self.def.emitters.len()),
            });
        };
        def.validate(&field, self.sim.params.spacing)?;
        let p = Vec2::new(def.position[0], def.position[1]);
        if !self.sim.containers.iter().any(|c| c.contains(p)) {
            return Err(DefError {
                field: format!("{field}.position"),
                message: "is outside every closed container".into(),
            });
        }
        e.def = def.clone();
        self.def.emitters[index] = def;
        Ok(())
    }

    /// Most particles the world may hold: at least the particles there are,
    /// at most [`crate::def::MAX_PARTICLES`]. Raising it past the capacity
    /// allocates once, here.
    pub fn set_max_particles(&mut self, max: u32) -> Result<(), DefError> {
        let n = self.sim.fluid.len();
        if !(1..=crate::def::MAX_PARTICLES).contains(&max) || (max as usize) < n {
            return Err(DefError {
                field: "max_particles".into(),
                message: format!(
                    "{max} is out of range [{}, {}] (there are {n} particles)",
                    n.max(1),
                    crate::def::MAX_PARTICLES
                ),
            });
        }
        self.sim.fluid.set_limit(max as usize);
        self.def.max_particles = Some(max);
        Ok(())
    }

    /// Particle capacity (max particles).
    pub fn capacity(&self) -> usize {
        self.sim.fluid.limit()
    }

    /// Simulated time, s.
    pub fn time(&self) -> f64 {
        self.time
    }
    /// Frames stepped since the start.
    pub fn frames(&self) -> u64 {
        self.frames
    }
    /// What the last frame did (substeps, iterations, stage times).
    pub fn last_frame(&self) -> FrameStats {
        self.last
    }
    /// The scene as it stands (runtime changes included).
    pub fn def(&self) -> &SceneDef {
        &self.def
    }
    /// The constants derived from the scene (mass, support, sound speed).
    pub fn params(&self) -> &Params {
        &self.sim.params
    }
    /// The pressure solver's name (`dfsph`, `wcsph`, `pbf`).
    pub fn solver_name(&self) -> &'static str {
        self.solver.name()
    }
    /// Fluid particles (in grid order; `id` identifies them).
    pub fn fluid(&self) -> &Fluid {
        &self.sim.fluid
    }
    /// Wall and body particles.
    pub fn boundary(&self) -> &Boundary {
        &self.sim.boundary
    }
    /// The walls of every container at their current poses, m (outlets
    /// left out).
    pub fn wall_segments(&self) -> Vec<Segment> {
        self.sim
            .containers
            .iter()
            .flat_map(|c| {
                c.walls.iter().map(|s| Segment {
                    a: c.pose.apply(s.a),
                    b: c.pose.apply(s.b),
                })
            })
            .collect()
    }
    /// Neighbour lists, valid for the current positions after every frame.
    pub fn neighbourhood(&self) -> &crate::neighbourhood::Neighbourhood {
        &self.sim.nb
    }
    /// Fluid particles now.
    pub fn particle_count(&self) -> usize {
        self.sim.fluid.len()
    }

    /// Bytes held by every buffer of the world.
    pub fn memory_bytes(&self) -> usize {
        self.sim.bytes()
            + self.solver.bytes()
            + self.forces.iter().map(|f| f.bytes()).sum::<usize>()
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
        for b in &self.sim.bodies.list {
            let s = &b.state;
            for v in [
                s.position.x,
                s.position.y,
                s.angle,
                s.velocity.x,
                s.velocity.y,
                s.omega,
            ] {
                eat(v.to_bits());
            }
        }
        h
    }
}
