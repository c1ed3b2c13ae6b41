//! Wind: air moving over the liquid drags its free surface.
//!
//! The stress of the air on the surface is the bulk aerodynamic formula
//! τ = ρ_air C_D |U − v|(U − v) (e.g. Large & Pond 1981), U the air's
//! velocity and v the liquid's there. The surface is where the liquid's
//! colour field c = Σⱼ (mⱼ/ρⱼ) Wᵢⱼ + Σ_b (Ψ_b/ρ₀) W_ib falls from one to
//! zero: |∇c| is a smoothed delta function of the interface (Brackbill,
//! Kothe & Zemach 1992, "A continuum method for modeling surface
//! tension", J. Comput. Phys. 100), so Σᵢ Vᵢ |∇cᵢ| is the surface's
//! length, and a particle's share of the stress is the force
//! Vᵢ |∇cᵢ| τ (N per metre of depth), the acceleration |∇cᵢ| τ/ρᵢ. Walls
//! count in c, so a liquid's contact with a wall is not a surface.
//!
//! Only the liquid side of the interface has particles, so Σᵢ Vᵢ |∇cᵢ|
//! counts only part of the delta function (0.66 of a flat surface's
//! length with the cubic spline at 2.4 spacings). [`flat_surface_measure`]
//! sums it for a flat surface of the square lattice, exactly, from the
//! kernel; dividing by it gives a flat surface of length L the measure L.
//!
//! The stress acts wherever the liquid meets the air, along the air's
//! velocity relative to it: a drop is pushed on its whole outline, a pool
//! on its top. Sheltering (the lee of a wave or of a drop) is not modelled.

use crate::force::NonPressureForce;
use crate::kernel::{KernelKind, SmoothingKernel};
use crate::math::{Real, Vec2};
use crate::par;
use crate::sim::StepContext;

/// The wind stress on the free surface (see the module).
pub struct Wind;

impl NonPressureForce for Wind {
    fn name(&self) -> &'static str {
        "wind"
    }

    fn accumulate(&self, sim: &StepContext, acc: &mut [Vec2]) {
        let p = &sim.params;
        let (u, k) = (p.wind_velocity, p.wind_stress_coefficient);
        if k == 0.0 || u == Vec2::ZERO {
            return;
        }
        let (v, rho) = (&sim.fluid.v, &sim.fluid.rho);
        let (m, rho0, psi) = (sim.fluid.mass, p.rest_density, &sim.boundary.psi);
        let (fl, bl) = (&sim.nb.fluid, &sim.nb.boundary);
        let k = k / flat_surface_measure(p.kernel, p.support, p.spacing, m);
        par::update(acc, |i, a| {
            let mut grad = Vec2::ZERO;
            for (j, g) in fl.of(i) {
                grad += g * (m / rho[j]);
            }
            for (b, g) in bl.of(i) {
                grad += g * (psi[b] / rho0);
            }
            let rel = u - v[i];
            *a += rel * (k * rel.length() * grad.length() / rho[i]);
        });
    }
}

/// The wind's force on the liquid, N per metre of depth: Σᵢ mᵢ aᵢ of
/// [`Wind`], for a readout or a test of its momentum.
pub fn total_force(sim: &StepContext) -> Vec2 {
    let mut acc = vec![Vec2::ZERO; sim.fluid.len()];
    Wind.accumulate(sim, &mut acc);
    acc.iter().fold(Vec2::ZERO, |s, a| s + *a) * sim.fluid.mass
}

/// Σᵢ Vᵢ |∇cᵢ| per metre of a flat free surface of the square lattice
/// (spacing `dx` m, particle mass `mass`, rows y = 0, −dx, −2dx, … filled,
/// every row infinite), with the densities the lattice sums give, the way
/// [`Wind`] computes them: the fraction of the interface's delta function
/// that the liquid's particles hold.
pub fn flat_surface_measure(kernel: KernelKind, support: Real, dx: Real, mass: Real) -> Real {
    crate::with_kernel!(kernel, support, |k| {
        let n = (support / dx).ceil() as i32;
        // Rows 0..=2n deep: below that the gradient is zero.
        let rows = 2 * n + 1;
        let rho: Vec<Real> = (0..rows)
            .map(|l| {
                let mut sum = 0.0;
                for l2 in (l - n).max(0)..=l + n {
                    for i in -n..=n {
                        let d = Vec2::new(i as Real, (l2 - l) as Real) * dx;
                        sum += k.w(d.length());
                    }
                }
                mass * sum
            })
            .collect();
        let mut measure = 0.0;
        for l in 0..n + 1 {
            let mut grad = Vec2::ZERO;
            for l2 in (l - n).max(0)..(l + n + 1).min(rows) {
                for i in -n..=n {
                    let d = Vec2::new(-(i as Real), (l2 - l) as Real) * dx;
                    let r = d.length();
                    if r > 0.0 {
                        grad += k.grad(d, r) * (mass / rho[l2 as usize]);
                    }
                }
            }
            measure += mass / rho[l as usize] * grad.length() / dx;
        }
        measure
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_flat_surface_holds_part_of_the_delta_function() {
        // The measure is a property of the kernel and the lattice: between
        // a half and all of it, and the same at any spacing.
        for kernel in [KernelKind::CubicSpline, KernelKind::WendlandC2] {
            for ratio in [2.0, 2.4, 3.0] {
                let a = flat_surface_measure(kernel, ratio * 0.01, 0.01, 1000.0 * 1e-4);
                let b = flat_surface_measure(kernel, ratio * 0.002, 0.002, 1000.0 * 4e-6);
                assert!(a > 0.5 && a < 1.0, "{kernel:?} {ratio}: {a}");
                assert!((a - b).abs() < 1e-4 * a, "{a} {b}");
            }
        }
    }
}
