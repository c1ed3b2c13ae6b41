//! Laminar viscosity of Morris, Fox & Zhu (1997), "Modeling low Reynolds
//! number incompressible flows using SPH", J. Comput. Phys. 136, eq. (8):
//!
//!   aᵢ = Σⱼ mⱼ (μᵢ + μⱼ)/(ρᵢ ρⱼ) · (xᵢⱼ·∇ᵢWᵢⱼ)/(|xᵢⱼ|² + 0.01 h²) · vᵢⱼ
//!
//! a consistent SPH estimate of (1/ρ) ∇·(μ∇v) = ν∇²v in any dimension, with
//! μ the dynamic viscosity in Pa·s. Boundary particles enter with density
//! ρ₀ (mass Ψ_b) and their no-slip velocity (see [`super`]).
//!
//! The pass over the neighbour lists is fused with the artificial viscosity
//! in [`super::Viscosity`]; this is the term of one pair.

use crate::math::{Real, Vec2};

/// The acceleration of particle i (density `rho_i`) from one neighbour of
/// mass `m_j` and density `rho_j` at offset `d` = xᵢ − xⱼ with relative
/// velocity `v` = vᵢ − vⱼ and kernel gradient `g`; `two_mu` = 2μ, Pa·s;
/// `eta2` = 0.01 h², m². In m/s².
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn pair(
    two_mu: Real,
    eta2: Real,
    rho_i: Real,
    m_j: Real,
    rho_j: Real,
    d: Vec2,
    v: Vec2,
    g: Vec2,
) -> Vec2 {
    v * (m_j / rho_j * d.dot(g) / (d.length_squared() + eta2) * (two_mu / rho_i))
}
