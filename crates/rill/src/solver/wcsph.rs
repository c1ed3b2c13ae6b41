//! Weakly compressible SPH (Monaghan 1994, "Simulating free surface flows
//! with SPH", J. Comput. Phys. 110; Becker & Teschner 2007 for the Tait
//! form in graphics), with Akinci et al. (2012) boundaries.
//!
//! Per substep:
//! 1. pressure from the equation of state,
//! 2. non-pressure accelerations (gravity, viscosity),
//! 3. symmetric pressure accelerations
//!    aᵢ −= Σⱼ mⱼ (pᵢ/ρᵢ² + pⱼ/ρⱼ²) ∇Wᵢⱼ + Σ_b Ψ_b (pᵢ/ρᵢ² + p_b/ρ₀²) ∇W_ib,
//!    with wall pressures p_b extrapolated from the fluid (Adami et al. 2012),
//! 4. time step from the acoustic CFL limit dt ≤ λ h/(c₀ + v_max),
//! 5. symplectic Euler: v += dt a, then x += dt v,
//! 6. neighbours and densities at the new positions.

use super::{PressureSolver, SubstepStats};
use crate::bodies::Part;
use crate::def::EquationOfState;
use crate::math::{max_length, Real, Vec2};
use crate::neighbourhood::at;
use crate::par;
use crate::sim::Sim;

#[derive(Default)]
pub struct Wcsph;

impl Wcsph {
    /// Pressure from density, Pa. Negative pressures are set to zero: at a
    /// free surface the kernel sum is deficient, and tension there would
    /// clump particles (the tensile instability).
    fn equation_of_state(sim: &mut Sim) {
        let p = &sim.params;
        let (rho0, c2) = (p.rest_density, p.sound_speed * p.sound_speed);
        let rho = &sim.fluid.rho;
        match p.eos {
            EquationOfState::Linear => {
                par::map(&mut sim.fluid.p, |i| (c2 * (rho[i] - rho0)).max(0.0))
            }
            EquationOfState::Tait => {
                let b = rho0 * c2 / 7.0;
                par::map(&mut sim.fluid.p, |i| {
                    (b * ((rho[i] / rho0).powi(7) - 1.0)).max(0.0)
                })
            }
        }
    }

    fn add_pressure_accelerations(sim: &mut Sim) {
        let prm = &sim.params;
        sim.boundary.extrapolate_pressure(
            prm.kernel,
            prm.support,
            &sim.nb.grid,
            &sim.fluid.x,
            &sim.fluid.p,
            &sim.fluid.rho,
            prm.gravity,
        );
        let (p, rho, m) = (&sim.fluid.p, &sim.fluid.rho, sim.fluid.mass);
        let (psi, pb) = (&sim.boundary.psi, &sim.boundary.p);
        let rho0 = prm.rest_density;
        let (fl, bl) = (&sim.nb.fluid, &sim.nb.boundary);
        par::update(&mut sim.acc, |i, a| {
            let pi = p[i] / (rho[i] * rho[i]);
            let mut s = Vec2::ZERO;
            for (j, g) in fl.of(i) {
                let rj = at(rho, j);
                s += g * (pi + at(p, j) / (rj * rj));
            }
            let mut sb = Vec2::ZERO;
            for (b, g) in bl.of(i) {
                sb += g * (at(psi, b) * (pi + at(pb, b) / (rho0 * rho0)));
            }
            *a -= s * m + sb;
        });
        // The boundary term's reaction on rigid bodies.
        if !sim.bodies.is_empty() {
            let (p, rho, psi, pb) = (
                &sim.fluid.p,
                &sim.fluid.rho,
                &sim.boundary.psi,
                &sim.boundary.p,
            );
            sim.bodies.react(
                &sim.nb,
                &sim.boundary,
                m,
                Part::Pressure,
                None,
                |i, b, g| g * -(psi[b] * (p[i] / (rho[i] * rho[i]) + pb[b] / (rho0 * rho0))),
            );
        }
    }
}

impl PressureSolver for Wcsph {
    fn name(&self) -> &'static str {
        "wcsph"
    }

    fn substep(&mut self, sim: &mut Sim, remaining: Real) -> SubstepStats {
        if !sim.neighbours_valid {
            sim.find_neighbours(&mut []);
        }
        Self::equation_of_state(sim);
        sim.non_pressure_accelerations();
        Self::add_pressure_accelerations(sim);
        let (h, c0, cfl) = (sim.params.h, sim.params.sound_speed, sim.params.cfl);
        let dt = sim.substep_length(
            cfl * h / (c0 + sim.max_speed()),
            max_length(&sim.acc),
            remaining,
        );
        let acc = &sim.acc;
        par::update(&mut sim.fluid.v, |i, v| *v += acc[i] * dt);
        crate::bodies::predict(sim, dt);
        sim.advect(dt);
        sim.find_neighbours(&mut []);
        SubstepStats {
            dt,
            density_iterations: 0,
            divergence_iterations: 0,
        }
    }

    fn stable_dt(&self, sim: &Sim) -> Real {
        let (h, c0, cfl) = (sim.params.h, sim.params.sound_speed, sim.params.cfl);
        let a_max = max_length(&sim.acc).max(sim.params.gravity.length());
        sim.stability_limit(cfl * h / (c0 + sim.max_speed()), a_max)
    }

    fn bytes(&self) -> usize {
        0
    }
}
