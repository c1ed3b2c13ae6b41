//! Pressure solvers: one trait, one module per method, chosen by name.

pub mod dfsph;
pub mod wcsph;

use crate::math::Real;
use crate::neighbourhood::at;
use crate::sim::Sim;

/// What one substep did.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SubstepStats {
    /// Substep length, s.
    pub dt: Real,
    /// Iterations of the constant-density (pressure) solve.
    pub density_iterations: u32,
    /// Iterations of the divergence solve.
    pub divergence_iterations: u32,
}

/// A pressure solver advances the whole fluid by one substep.
pub trait PressureSolver: Send + Sync {
    /// The name used in scene files (`"solver": {"method": ...}`).
    fn name(&self) -> &'static str;
    /// Advances by one substep no longer than `remaining` seconds (the rest
    /// of the frame), chosen by the solver's stability limits.
    fn substep(&mut self, sim: &mut Sim, remaining: Real) -> SubstepStats;
    /// The substep this solver would take now if the frame allowed it, s:
    /// its stability limit for the current state (accelerations from the
    /// last substep where the limit needs them).
    fn stable_dt(&self, sim: &Sim) -> Real;
    /// Bytes held in per-particle arrays.
    fn bytes(&self) -> usize;
}

/// Density-weighted sum of velocity differences along kernel gradients:
/// Dρᵢ/Dt = Σⱼ mⱼ (vᵢ − vⱼ)·∇Wᵢⱼ + Σ_b Ψ_b (vᵢ − v_b)·∇W_ib, kg/(m²·s)
/// (the SPH continuity equation with Akinci boundaries).
#[inline(always)]
pub(crate) fn density_rate(sim: &Sim, i: usize) -> Real {
    let v = &sim.fluid.v;
    let vi = v[i];
    let mut s = 0.0;
    for (j, g) in sim.nb.fluid.of(i) {
        s += (vi - at(v, j)).dot(g);
    }
    let mut sb = 0.0;
    let (bv, psi) = (&sim.boundary.v, &sim.boundary.psi);
    for (b, g) in sim.nb.boundary.of(i) {
        sb += at(psi, b) * (vi - at(bv, b)).dot(g);
    }
    sim.fluid.mass * s + sb
}
