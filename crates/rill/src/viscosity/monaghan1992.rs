//! Artificial viscosity of Monaghan (1992), "Smoothed particle
//! hydrodynamics", Annu. Rev. Astron. Astrophys. 30, eq. (4.2), without the
//! β (shock) term:
//!
//!   Πᵢⱼ = −α c₀ h (vᵢⱼ·xᵢⱼ) / ((|xᵢⱼ|² + 0.01 h²) ρ̄ᵢⱼ)   when vᵢⱼ·xᵢⱼ < 0
//!   aᵢ = −Σⱼ mⱼ Πᵢⱼ ∇ᵢWᵢⱼ
//!
//! It damps only approaching pairs: a numerical stabiliser of pressure waves
//! and impacts, not a physical viscosity (its effective kinematic viscosity
//! is about α c₀ h / 8 in 2D). The physical one is [`super::morris1997`].
//! Against wall and body particles it uses its own, smaller α
//! (`FluidDef::wall_artificial_viscosity`), since there it acts as a wall
//! friction.
//!
//! The pass over the neighbour lists is fused with the laminar viscosity
//! in [`super::Viscosity`]; this is the term of one pair.

use crate::math::{Real, Vec2};

/// The acceleration of particle i (density `rho_i`) from one neighbour of
/// mass `m_j` and density `rho_j` at offset `d` = xᵢ − xⱼ with relative
/// velocity `v` = vᵢ − vⱼ and kernel gradient `g`; `k` = α c₀ h, m²/s;
/// `eta2` = 0.01 h², m². Receding pairs (v·d ≥ 0) give exactly zero. In
/// m/s².
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn pair(
    k: Real,
    eta2: Real,
    rho_i: Real,
    m_j: Real,
    rho_j: Real,
    d: Vec2,
    v: Vec2,
    g: Vec2,
) -> Vec2 {
    let vd = v.dot(d).min(0.0);
    let pi = -k * vd / ((d.length_squared() + eta2) * 0.5 * (rho_i + rho_j));
    g * -(m_j * pi)
}
