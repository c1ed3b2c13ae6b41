//! The narrow interface between rill and a rigid-body engine: only rill's
//! own types cross it. The engine integrates the bodies' motion under
//! gravity, the liquid's forces (given to it as impulses) and contacts with
//! the container walls and each other.

use crate::container::Pose;
use crate::def::body::BodyDef;
use crate::geometry::Segment;
use crate::math::{Real, Vec2};

/// Where a body is and how it moves.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BodyState {
    /// Centre of mass, m.
    pub position: Vec2,
    /// rad, counter-clockwise.
    pub angle: Real,
    /// Velocity of the centre of mass, m/s.
    pub velocity: Vec2,
    /// Angular velocity, rad/s counter-clockwise.
    pub omega: Real,
}

impl BodyState {
    /// The pose (scale 1) of the body's local frame, whose origin is the
    /// centre of mass.
    pub fn pose(&self) -> Pose {
        Pose {
            position: self.position,
            angle: self.angle,
            scale: 1.0,
        }
    }
    /// Velocity of the world point `x` moving with the body, m/s.
    #[inline]
    pub fn velocity_at(&self, x: Vec2) -> Vec2 {
        self.velocity + (x - self.position).perp() * self.omega
    }
}

/// Mass properties the engine computed from the shape and density.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MassProperties {
    /// kg (per metre of depth).
    pub mass: Real,
    /// Moment of inertia about the centre of mass, kg·m² (per metre of depth).
    pub inertia: Real,
}

/// A rigid-body engine.
pub trait RigidEngine: Send + Sync {
    /// Adds a body (index = the number added before) with its outline on
    /// the liquid's side (local, centroid at the origin, counter-clockwise)
    /// and its starting state.
    fn add_body(&mut self, def: &BodyDef, outline: &[Vec2], state: BodyState) -> MassProperties;
    /// Places container `index`'s walls (segments in its local frame at
    /// scale 1) at `pose`, which it reaches at the end of the next step;
    /// containers are added by the first call with their index.
    fn set_container(&mut self, index: usize, pose: &Pose, walls: &[Segment]);
    /// Gives body k the velocities of `states[k]` and advances by `dt`
    /// seconds: contacts and motion only, since gravity and the liquid's
    /// forces are already in the velocities.
    fn step(&mut self, dt: Real, states: &[BodyState]);
    /// Body k's state now.
    fn state(&self, k: usize) -> BodyState;
}

/// Makes the rigid-body engine of a world for a particle spacing (m), or
/// `None` where there is none: given to `World::builder(..).rigid_engine`,
/// and called when the first body is added.
pub type EngineFactory = fn(spacing: Real) -> Option<Box<dyn RigidEngine>>;

/// The engine of this build (rapier2d with the `rapier` feature), if it
/// has one: the default [`EngineFactory`].
pub fn default_engine(spacing: Real) -> Option<Box<dyn RigidEngine>> {
    #[cfg(feature = "rapier")]
    {
        Some(Box::new(super::rapier::Rapier::new(spacing)))
    }
    #[cfg(not(feature = "rapier"))]
    {
        let _ = spacing;
        None
    }
}
