#![warn(missing_docs)]
//! rill: real-time 2D liquid simulation with smoothed particle hydrodynamics.
//!
//! Build a [`World`] from a [`SceneDef`] and call [`World::step`] once per
//! frame. All quantities are SI: metres, seconds, kilograms, pascals; in 2D
//! masses and densities are per metre of depth.
//!
//! ```
//! use rill::prelude::*;
//!
//! // A 1 m × 1 m tank with a block of water 0.5 m deep, spacing 2 cm.
//! let mut scene = SceneDef::default();
//! scene.containers = vec![ContainerDef::rect([0.0, 0.0], [1.0, 1.0])];
//! scene.blocks = vec![BlockDef { min: [0.0, 0.0], max: [0.5, 0.5] }];
//! let mut world = World::new(&scene)?;
//! for _ in 0..10 {
//!     world.step(1.0 / 60.0)?; // one frame of a 60 Hz game
//! }
//! // The particles, for drawing: positions (m) and velocities (m/s).
//! let fluid = world.fluid();
//! assert_eq!(fluid.x.len(), 625);
//! assert!(fluid.x.iter().all(|p| p.y > 0.0 && p.y < 1.0));
//! # Ok::<(), rill::DefError>(())
//! ```
//!
//! The public surface: [`World`] (and [`WorldBuilder`], which also takes a
//! rigid-body engine of your own, [`RigidEngine`]), the scene definitions
//! ([`def`], re-exported here), the readouts ([`measure`]), [`math`] and
//! [`geometry`]. A bad definition or runtime input is refused with a
//! [`DefError`] naming the field. The modules hidden from these docs are
//! the engine's internals (its solvers, neighbour search and state): the
//! command-line runner, benchmarks and tests reach into them, and they may
//! change in any release.
//!
//! The core has no I/O, no clock and no JSON: scene files are read by the
//! `rill-scene` crate into [`SceneDef`].

#[doc(hidden)]
pub mod bodies;
#[doc(hidden)]
pub mod boundary;
#[doc(hidden)]
pub mod container;
pub mod def;
#[doc(hidden)]
pub mod edit;
#[doc(hidden)]
pub mod emit;
#[doc(hidden)]
pub mod fluid;
#[doc(hidden)]
pub mod force;
pub mod geometry;
#[doc(hidden)]
pub mod grid;
#[doc(hidden)]
pub mod guard;
#[doc(hidden)]
pub mod kernel;
pub mod math;
pub mod measure;
#[doc(hidden)]
pub mod neighbourhood;
#[doc(hidden)]
pub mod par;
#[doc(hidden)]
pub mod params;
#[doc(hidden)]
pub mod pipeline;
#[doc(hidden)]
pub mod sim;
#[doc(hidden)]
pub mod simd;
#[doc(hidden)]
pub mod solver;
#[doc(hidden)]
pub mod viscosity;
pub mod world;

pub use bodies::engine::{BodyState, EngineFactory, MassProperties, RigidEngine};
pub use bodies::FluidForce;
pub use container::Pose;
pub use def::body::{BodyDef, BodyShapeDef};
pub use def::fill::FillDef;
pub use def::polygon::PolygonBlockDef;
pub use def::{
    BlockDef, ContainerDef, DefError, EmitterDef, EquationOfState, EventDef, ExplosionDef,
    FluidDef, MotionDef, OscillationDef, OutletDef, PeriodicDef, SceneDef, ShapeDef,
    SlidingWallDef, SolverDef, SolverMethod, TiltKeyDef, ViscositySolve, WindDef,
};
pub use fluid::Fluid;
pub use kernel::KernelKind;
pub use math::{Real, Vec2};
pub use world::{FrameStats, World, WorldBuilder, MAX_EXPLOSION_SPEED, MIN_STEP};

/// What a game needs, in one `use rill::prelude::*;`.
pub mod prelude {
    pub use crate::{
        BlockDef, BodyDef, BodyShapeDef, BodyState, ContainerDef, DefError, EmitterDef, FluidDef,
        FluidForce, FrameStats, SceneDef, ShapeDef, SolverDef, SolverMethod, Vec2, World,
        WorldBuilder,
    };
}
