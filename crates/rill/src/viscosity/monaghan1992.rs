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

use crate::force::NonPressureForce;
use crate::math::Vec2;
use crate::neighbourhood::at;
use crate::par;
use crate::sim::Sim;

pub struct Monaghan1992;

impl NonPressureForce for Monaghan1992 {
    fn name(&self) -> &'static str {
        "monaghan1992"
    }

    fn accumulate(&self, sim: &Sim, acc: &mut [Vec2]) {
        let p = &sim.params;
        if p.artificial_viscosity == 0.0 && p.wall_artificial_viscosity == 0.0 {
            return;
        }
        let (x, v, rho) = (&sim.fluid.x, &sim.fluid.v, &sim.fluid.rho);
        let (bx, bv, psi) = (&sim.boundary.x, &sim.boundary.v, &sim.boundary.psi);
        let m = sim.fluid.mass;
        let k = p.artificial_viscosity * p.sound_speed * p.h;
        let kw = p.wall_artificial_viscosity * p.sound_speed * p.h;
        let eta2 = 0.01 * p.h * p.h;
        let rho0 = p.rest_density;
        let (fl, bl) = (&sim.nb.fluid, &sim.nb.boundary);
        par::update(acc, |i, a| {
            let (xi, vi, ri) = (x[i], v[i], rho[i]);
            let mut s = Vec2::ZERO;
            // Branch-free: receding pairs (vᵢⱼ·xᵢⱼ ≥ 0) add exactly zero.
            // Which pairs approach is unpredictable, and the branch cost
            // more than the division it skipped.
            for (j, g) in fl.of(i) {
                let d = xi - at(x, j);
                let vd = (vi - at(v, j)).dot(d).min(0.0);
                let pi = -k * vd / ((d.length_squared() + eta2) * 0.5 * (ri + at(rho, j)));
                s -= g * (m * pi);
            }
            for (b, g) in bl.of(i) {
                let d = xi - at(bx, b);
                let vd = (vi - at(bv, b)).dot(d).min(0.0);
                let pi = -kw * vd / ((d.length_squared() + eta2) * 0.5 * (ri + rho0));
                s -= g * (at(psi, b) * pi);
            }
            *a += s;
        });
    }

    /// The boundary term of the loop above for the one pair (i, b).
    fn boundary_acceleration(&self, sim: &Sim, i: usize, b: usize, g: Vec2) -> Vec2 {
        let p = &sim.params;
        if p.wall_artificial_viscosity == 0.0 {
            return Vec2::ZERO;
        }
        let (x, v, rho) = (&sim.fluid.x, &sim.fluid.v, &sim.fluid.rho);
        let bd = &sim.boundary;
        let d = x[i] - bd.x[b];
        let vd = (v[i] - bd.v[b]).dot(d);
        if vd >= 0.0 {
            return Vec2::ZERO;
        }
        let k = p.wall_artificial_viscosity * p.sound_speed * p.h;
        let eta2 = 0.01 * p.h * p.h;
        let pi = -k * vd / ((d.length_squared() + eta2) * 0.5 * (rho[i] + p.rest_density));
        g * -(bd.psi[b] * pi)
    }
}
