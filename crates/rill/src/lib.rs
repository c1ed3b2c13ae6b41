//! rill: real-time 2D liquid simulation with smoothed particle hydrodynamics.
//!
//! Build a [`World`] from a [`SceneDef`] and call [`World::step`] once per
//! frame. All quantities are SI: metres, seconds, kilograms, pascals; in 2D
//! masses and densities are per metre of depth.
//!
//! The core has no I/O, no clock and no JSON: scene files are read by the
//! `rill-scene` crate into [`SceneDef`].

pub mod bodies;
pub mod boundary;
pub mod container;
pub mod def;
pub mod edit;
pub mod emit;
pub mod fluid;
pub mod force;
pub mod geometry;
pub mod grid;
pub mod guard;
pub mod kernel;
pub mod math;
pub mod measure;
pub mod neighbourhood;
pub mod par;
pub mod params;
pub mod pipeline;
pub mod sim;
pub mod simd;
pub mod solver;
pub mod viscosity;
pub mod world;

pub use def::body::{BodyDef, BodyShapeDef};
pub use def::fill::FillDef;
pub use def::polygon::PolygonBlockDef;
pub use def::{
    BlockDef, ContainerDef, DefError, EmitterDef, EquationOfState, EventDef, ExplosionDef,
    FluidDef, MotionDef, OscillationDef, OutletDef, SceneDef, ShapeDef, SlidingWallDef, SolverDef,
    SolverMethod, TiltKeyDef, WindDef,
};
pub use kernel::KernelKind;
pub use math::{Real, Vec2};
pub use world::{FrameStats, World, WorldBuilder, MAX_EXPLOSION_SPEED, MIN_STEP};
