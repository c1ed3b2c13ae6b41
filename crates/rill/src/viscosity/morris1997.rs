//! Laminar viscosity of Morris, Fox & Zhu (1997), "Modeling low Reynolds
//! number incompressible flows using SPH", J. Comput. Phys. 136, eq. (8):
//!
//!   aᵢ = Σⱼ mⱼ (μᵢ + μⱼ)/(ρᵢ ρⱼ) · (xᵢⱼ·∇ᵢWᵢⱼ)/(|xᵢⱼ|² + 0.01 h²) · vᵢⱼ
//!
//! a consistent SPH estimate of (1/ρ) ∇·(μ∇v) = ν∇²v in any dimension, with
//! μ the dynamic viscosity in Pa·s. Walls are no-slip: boundary particles
//! enter with their own velocity and density ρ₀ (mass Ψ_b).

use crate::force::NonPressureForce;
use crate::math::Vec2;
use crate::neighbourhood::at;
use crate::par;
use crate::sim::Sim;

pub struct Morris1997;

impl NonPressureForce for Morris1997 {
    fn name(&self) -> &'static str {
        "morris1997"
    }

    fn accumulate(&self, sim: &Sim, acc: &mut [Vec2]) {
        let p = &sim.params;
        if p.viscosity == 0.0 {
            return;
        }
        let (x, v, rho) = (&sim.fluid.x, &sim.fluid.v, &sim.fluid.rho);
        let (bx, bv, psi) = (&sim.boundary.x, &sim.boundary.v, &sim.boundary.psi);
        let m = sim.fluid.mass;
        let two_mu = 2.0 * p.viscosity;
        let eta2 = 0.01 * p.h * p.h;
        let rho0 = p.rest_density;
        let (fl, bl) = (&sim.nb.fluid, &sim.nb.boundary);
        par::update(acc, |i, a| {
            let (xi, vi) = (x[i], v[i]);
            let mut s = Vec2::ZERO;
            for (j, g) in fl.of(i) {
                let d = xi - at(x, j);
                s += (vi - at(v, j)) * (m / at(rho, j) * d.dot(g) / (d.length_squared() + eta2));
            }
            for (b, g) in bl.of(i) {
                let d = xi - at(bx, b);
                s +=
                    (vi - at(bv, b)) * (at(psi, b) / rho0 * d.dot(g) / (d.length_squared() + eta2));
            }
            *a += s * (two_mu / rho[i]);
        });
    }

    /// The boundary term of the loop above for the one pair (i, b).
    fn boundary_acceleration(&self, sim: &Sim, i: usize, b: usize, g: Vec2) -> Vec2 {
        let p = &sim.params;
        if p.viscosity == 0.0 {
            return Vec2::ZERO;
        }
        let (x, v, rho) = (&sim.fluid.x, &sim.fluid.v, &sim.fluid.rho);
        let bd = &sim.boundary;
        let d = x[i] - bd.x[b];
        let eta2 = 0.01 * p.h * p.h;
        (v[i] - bd.v[b])
            * (bd.psi[b] / p.rest_density * d.dot(g) / (d.length_squared() + eta2))
            * (2.0 * p.viscosity / rho[i])
    }
}
