//! Non-pressure forces: one trait, one module per published method.

use crate::math::Vec2;
use crate::sim::Sim;

/// A force that does not depend on the pressure solve (viscosity, surface
/// tension, user forces). Adds accelerations (m/s²) to `acc`.
pub trait NonPressureForce: Send + Sync {
    /// The name used in scene files and reports.
    fn name(&self) -> &'static str;
    /// `acc[i] += aᵢ` for every fluid particle, from the neighbour lists in
    /// `sim.nb` (valid for the current positions).
    fn accumulate(&self, sim: &Sim, acc: &mut [Vec2]);
}
