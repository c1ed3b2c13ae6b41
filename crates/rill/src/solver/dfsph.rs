//! Divergence-free SPH: Bender & Koschier (2015), "Divergence-free smoothed
//! particle hydrodynamics", SCA; and (2017) IEEE TVCG 23(3), with Akinci et
//! al. (2012) boundaries.
//!
//! Per substep (Bender & Koschier 2017, Algorithm 1):
//! 1. non-pressure accelerations,
//! 2. time step from the CFL condition dt ≤ λ·dx/v_max,
//! 3. predict velocities v* = v + dt a,
//! 4. constant-density solve: correct v* until the predicted density error
//!    averages below the tolerance,
//! 5. x += dt v*, with the wall guard,
//! 6. neighbours, densities and DFSPH factors αᵢ at the new positions,
//! 7. divergence solve: correct v until the density rate averages below
//!    the tolerance.
//!
//! Both solves apply, per iteration, the stiffness κᵢ of each particle as
//! vᵢ −= dt [Σⱼ mⱼ (κᵢ/ρᵢ + κⱼ/ρⱼ) ∇Wᵢⱼ + Σ_b Ψ_b (κᵢ/ρᵢ) ∇W_ib],
//! a symmetric pressure force with pᵢ = κᵢ ρᵢ. Both are warm-started with
//! half the previous substep's summed κ (see `Dfsph::solve`). The density
//! solve is a relaxed, projected Jacobi iteration (κ may shrink, never
//! below 0), as IISPH's (Ihmsen et al. 2014); the divergence solve is
//! Bender & Koschier's, where κ only grows.

use super::{density_rate, PressureSolver, SubstepStats};
use crate::bodies::Part;
use crate::math::{Real, Vec2};
use crate::neighbourhood::at;
use crate::par;
use crate::sim::Sim;

#[derive(Default)]
pub struct Dfsph {
    /// αᵢ = ρᵢ / (|Σⱼ mⱼ∇Wᵢⱼ + Σ_b Ψ_b∇W_ib|² + Σⱼ |mⱼ∇Wᵢⱼ|²) (2017, eq. 11).
    alpha: Vec<Real>,
    /// Summed stiffness of the density solve, m²/s² (pressure = κ ρ).
    kappa: Vec<Real>,
    /// Summed stiffness of the divergence solve.
    kappa_v: Vec<Real>,
    /// Per-iteration κᵢ/ρᵢ.
    stiffness: Vec<Real>,
    /// Per-iteration residual: predicted density or density rate.
    residual: Vec<Real>,
    /// Per-iteration pressure applied to each fluid particle, κ·ρ, Pa.
    dp: Vec<Real>,
    /// Per-iteration stiffness p_b/ρ₀² of each wall particle.
    wall: Vec<Real>,
}

/// Time constant of the running mean that is DFSPH's pressure readout, s:
/// one 1/60 s frame, many substeps of the ringing it smooths and short
/// against the changes a probe should follow.
pub const PRESSURE_READOUT_TIME: Real = 1.0 / 60.0;

/// Fewest iterations of each solve (Bender & Koschier 2017: two for the
/// density solve, one for the divergence solve).
const MIN_DENSITY_ITERATIONS: u32 = 2;
const MIN_DIVERGENCE_ITERATIONS: u32 = 1;

/// Relaxation ω of the density solve's Jacobi iteration,
/// Δκᵢ = max(−κᵢ, ω rᵢ αᵢ/dt²), as IISPH's (Ihmsen et al. 2014, ω = ½).
///
/// Bender & Koschier's iteration takes ω = 1 and only lets κ grow. That
/// converges in fewer iterations by overshooting: the overshoot expands
/// the liquid, which their error (compression only) does not count, and
/// is never taken back. At rest this kept an incoherent particle noise
/// (`validation_hydrostatic.rs`: 6.3e-2 m/s max, 0.6 % max density error;
/// still 1.1e-2 to 1.5e-2 m/s at a 0.01 % tolerance or with no warm
/// start); relaxed and projected, 8e-4 m/s and 0.17 %. With
/// κ allowed to shrink the iteration must be relaxed: measured in that
/// tank it diverges from ω ≈ 0.8 and rings at 0.7. The cost is iterations:
/// 95 per frame instead of 37 in that tank at rest, 59 instead of 46 in the
/// 10k-particle dam-break benchmark (8 % more time per frame).
const RELAXATION: Real = 0.5;

/// Predicted density deficit, as a fraction of ρ₀, beyond which a particle
/// is taken to be at a free surface and starts the density solve at κ = 0
/// (its pressure is 0) instead of the warm start. Interior particles a
/// little below ρ₀ keep theirs: zeroing the pressure of every particle
/// momentarily expanded by 0.01 % punched pressure holes into resting
/// liquid (2.6e-2 m/s of noise in the tank). Keeping the warm start of
/// particles well below ρ₀ (a spray, liquid leaving a wall) gave them a
/// stale pressure: a sunk box lifted 5 mm off the floor.
const FREE_SURFACE_DEFICIT: Real = 0.01;

/// Fraction of the last substep's κ used as the warm start. The authors'
/// SPlisHSPlasH uses ½, and so does IISPH (Ihmsen et al. 2014). Measured
/// in the hydrostatic tank with the iteration above, 0.6 to 0.9 settled
/// worse or not at all (1.3e-3 to 0.25 m/s) and a full warm start rang at
/// 0.3 m/s: the carried κ acts as an integrator of the density error.
const WARM_START: Real = 0.5;

impl Dfsph {
    fn resize(&mut self, n: usize) {
        for a in [
            &mut self.alpha,
            &mut self.kappa,
            &mut self.kappa_v,
            &mut self.stiffness,
            &mut self.residual,
            &mut self.dp,
        ] {
            a.resize(n, 0.0);
        }
    }

    /// CFL limit dt ≤ λ·dx/v_max, and dt ≤ dx/v_ref with v_ref = √(2gH)
    /// of the deepest liquid the scene can hold (`Params::reference_speed`).
    /// The second holds liquid at rest: without it a tank 40 spacings deep
    /// at dt = 1/120 s, at rest, rang up to 0.6 m/s, and one 80 spacings
    /// deep at 1/240 s to 1.7 m/s. Both failed at dt·√(2gH)/dx ≈ 2.3 and
    /// held at 1.2 (`regression_dfsph_deep_tank_at_rest.rs`). The force
    /// limit (see `substep`) is for body forces, gravity: the viscous
    /// accelerations, which spike at impacts, are dissipative and held by
    /// the viscous limit, and pressure is implicit here.
    fn cfl_limit(sim: &Sim) -> Real {
        let p = &sim.params;
        let v_max = sim.max_speed();
        let rest = if p.reference_speed > 0.0 {
            p.spacing / p.reference_speed
        } else {
            Real::INFINITY
        };
        if v_max > 0.0 {
            (p.cfl * p.spacing / v_max).min(rest)
        } else {
            rest
        }
    }

    /// Stage 6: neighbours, densities, factors.
    fn find_neighbours_and_factors(&mut self, sim: &mut Sim) {
        self.resize(sim.len());
        sim.find_neighbours(&mut [&mut self.kappa, &mut self.kappa_v]);
        // Particles that left the domain were dropped by the search.
        self.resize(sim.len());
        let m = sim.fluid.mass;
        let floor = 0.25 * lattice_denominator(&sim.params, m);
        let psi = &sim.boundary.psi;
        let (fl, bl, rho) = (&sim.nb.fluid, &sim.nb.boundary, &sim.fluid.rho);
        par::map(&mut self.alpha, |i| {
            let mut sum = Vec2::ZERO;
            let mut sum_sq = 0.0;
            for (_, g) in fl.of(i) {
                let mg = g * m;
                sum += mg;
                sum_sq += mg.length_squared();
            }
            let mut bsum = Vec2::ZERO;
            for (b, g) in bl.of(i) {
                bsum += g * psi[b];
            }
            let denom = (sum + bsum).length_squared() + sum_sq;
            // Few fluid neighbours and wall gradients that nearly cancel (a
            // droplet in a corner) make the denominator tiny and the step
            // αᵢ enormous; bound it by a quarter of the full-lattice value.
            rho[i] / denom.max(floor)
        });
    }

    /// vᵢ −= dt [Σⱼ mⱼ (sᵢ + sⱼ) ∇Wᵢⱼ + Σ_b Ψ_b (sᵢ + s_b) ∇W_ib], with
    /// s = κ/ρ for the fluid and s_b = p_b/ρ₀² for wall particles, whose
    /// pressure p_b is extrapolated from the fluid (see `wall_stiffness`).
    fn apply_stiffness(sim: &mut Sim, s: &[Real], sb: &[Real], dt: Real) {
        let m = sim.fluid.mass;
        let psi = &sim.boundary.psi;
        let (fl, bl) = (&sim.nb.fluid, &sim.nb.boundary);
        par::update(&mut sim.fluid.v, |i, v| {
            let si = s[i];
            let mut f = Vec2::ZERO;
            for (j, g) in fl.of(i) {
                f += g * (si + at(s, j));
            }
            let mut b = Vec2::ZERO;
            for (k, g) in bl.of(i) {
                b += g * (at(psi, k) * (si + at(sb, k)));
            }
            *v -= (f * m + b) * dt;
        });
        // The boundary term's reaction on rigid bodies, which move at once.
        if !sim.bodies.is_empty() {
            let psi = &sim.boundary.psi;
            sim.bodies.react(
                &sim.nb,
                &sim.boundary,
                m,
                Part::Pressure,
                Some(dt),
                |i, k, g| g * -(psi[k] * (s[i] + sb[k])),
            );
            sim.bodies.refresh_velocities(&mut sim.boundary);
        }
    }

    /// Wall stiffness s_b = p_b/ρ₀² from the pressure `dp` just applied to
    /// the fluid, by the generalised wall condition of Adami et al. (2012)
    /// (`Boundary::extrapolate`). The hydrostatic term ρ g·(x_b − x_f) is
    /// part of the total pressure of the density solve, so it is added once,
    /// with the warm start; later iterations extrapolate their increments.
    /// Without it the particles along a vertical wall get half the vertical
    /// pressure gradient and slide down the wall.
    fn wall_stiffness(&mut self, sim: &Sim, hydrostatic: bool) {
        let p = &sim.params;
        let g = if hydrostatic { p.gravity } else { Vec2::ZERO };
        sim.boundary.extrapolate(
            p.kernel,
            p.support,
            &sim.nb.grid,
            &sim.fluid.x,
            &self.dp,
            &sim.fluid.rho,
            g,
            hydrostatic,
            &mut self.wall,
        );
        let inv = 1.0 / (p.rest_density * p.rest_density);
        self.wall.iter_mut().for_each(|s| *s *= inv);
    }

    /// Residual rᵢ of the solve: predicted density error ρᵢ + dt·Dρᵢ/Dt − ρ₀
    /// (density solve, signed: κ ≥ 0 keeps a free surface free to expand)
    /// or the density rate Dρᵢ/Dt (divergence solve), kg/m² (per s),
    /// counting compression only.
    fn residuals(&mut self, sim: &Sim, dt: Real, which: Solve) {
        let rho = &sim.fluid.rho;
        let rho0 = sim.params.rest_density;
        match which {
            Solve::Density => par::map(&mut self.residual, |i| {
                rho[i] + dt * density_rate(sim, i) - rho0
            }),
            Solve::Divergence => par::map(&mut self.residual, |i| density_rate(sim, i).max(0.0)),
        }
    }

    /// One of the two solves (Bender & Koschier 2017, Algorithms 2 and 3),
    /// a Jacobi iteration on the stiffness κ: each iteration sets
    /// Δκᵢ = max(−κᵢ, ω rᵢ αᵢ/dt²) (density, see [`RELAXATION`]) or
    /// rᵢ αᵢ/dt (divergence), applies it, and adds it to the summed κ,
    /// until the mean compression is below tolerance.
    ///
    /// Warm start (2017, sec. 4.3) as in the authors' SPlisHSPlasH: half the
    /// last substep's κ; for the divergence solve only for particles
    /// predicted to compress, for the density solve for all but those at a
    /// free surface (see [`FREE_SURFACE_DEFICIT`]).
    fn solve(&mut self, sim: &mut Sim, dt: Real, which: Solve) -> u32 {
        let p = &sim.params;
        let rho0 = p.rest_density;
        let max_iterations = p.max_iterations;
        // The warm start's threshold on the residual, and the relaxation.
        let (min_iterations, tolerance, scale, keep_above, omega) = match which {
            Solve::Density => (
                MIN_DENSITY_ITERATIONS,
                p.density_tolerance * rho0,
                1.0 / (dt * dt),
                -FREE_SURFACE_DEFICIT * rho0,
                RELAXATION,
            ),
            Solve::Divergence => (
                MIN_DIVERGENCE_ITERATIONS,
                p.divergence_tolerance * rho0 / dt,
                1.0 / dt,
                0.0,
                1.0,
            ),
        };
        let mut kappa = core::mem::take(match which {
            Solve::Density => &mut self.kappa,
            Solve::Divergence => &mut self.kappa_v,
        });
        self.residuals(sim, dt, which);
        {
            let (rho, res) = (&sim.fluid.rho, &self.residual);
            par::update2(&mut self.stiffness, &mut kappa, |i, s, k| {
                *k = if res[i] > keep_above {
                    WARM_START * *k
                } else {
                    0.0
                };
                *s = *k / rho[i];
            });
            let k: &[Real] = &kappa;
            par::map(&mut self.dp, |i| k[i] * rho[i]);
        }
        self.wall_stiffness(sim, matches!(which, Solve::Density));
        Self::apply_stiffness(sim, &self.stiffness, &self.wall, dt);
        let mut iterations = 0;
        loop {
            self.residuals(sim, dt, which);
            let err = par::sum_f64(self.residual.iter().map(|&r| r.max(0.0) as f64))
                / self.residual.len().max(1) as f64;
            if (iterations >= min_iterations && err <= tolerance as f64)
                || iterations >= max_iterations
            {
                break;
            }
            {
                let (rho, alpha, res) = (&sim.fluid.rho, &self.alpha, &self.residual);
                par::update2(&mut self.stiffness, &mut kappa, |i, s, k| {
                    // The divergence residual is ≥ 0, so there κ only grows.
                    let dk = (omega * res[i] * alpha[i] * scale).max(-*k);
                    *s = dk / rho[i];
                    *k += dk;
                });
                let st = &self.stiffness;
                par::map(&mut self.dp, |i| st[i] * rho[i] * rho[i]);
            }
            self.wall_stiffness(sim, false);
            Self::apply_stiffness(sim, &self.stiffness, &self.wall, dt);
            iterations += 1;
        }
        *match which {
            Solve::Density => &mut self.kappa,
            Solve::Divergence => &mut self.kappa_v,
        } = kappa;
        iterations
    }
}

/// Σⱼ |m ∇Wᵢⱼ|² for a particle inside a full square lattice of the
/// spacing (where |Σⱼ m ∇Wᵢⱼ| = 0): the DFSPH denominator of bulk liquid.
fn lattice_denominator(p: &crate::sim::Params, m: Real) -> Real {
    use crate::kernel::SmoothingKernel;
    let dx = p.spacing;
    crate::with_kernel!(p.kernel, p.support, |k| {
        let n = (p.support / dx).ceil() as i32;
        let mut sum = 0.0;
        for i in -n..=n {
            for j in -n..=n {
                let x = Vec2::new(i as Real * dx, j as Real * dx);
                sum += (k.grad(x, x.length()) * m).length_squared();
            }
        }
        sum
    })
}

#[derive(Clone, Copy)]
enum Solve {
    Density,
    Divergence,
}

impl PressureSolver for Dfsph {
    fn name(&self) -> &'static str {
        "dfsph"
    }

    fn substep(&mut self, sim: &mut Sim, remaining: Real) -> SubstepStats {
        if !sim.neighbours_valid || self.alpha.len() != sim.len() {
            self.find_neighbours_and_factors(sim);
        }
        // 1. non-pressure accelerations
        sim.non_pressure_accelerations();
        // 2. time step
        let dt = sim.substep_length(Self::cfl_limit(sim), sim.params.gravity.length(), remaining);
        // 3. predict velocities
        let acc = &sim.acc;
        par::update(&mut sim.fluid.v, |i, v| *v += acc[i] * dt);
        crate::bodies::predict(sim, dt);
        // 4. constant-density solve
        let density_iterations = self.solve(sim, dt, Solve::Density);
        // 5. advect
        sim.advect(dt);
        // 6. neighbours, densities, factors
        self.find_neighbours_and_factors(sim);
        // 7. divergence solve
        let divergence_iterations = self.solve(sim, dt, Solve::Divergence);
        // Pressure for readouts and probes: both solves applied a pressure
        // acceleration of the same form in this substep, so the pressure
        // that acted is p = (κ + κᵥ) ρ. It rings from substep to substep
        // (the half warm start), so the readout is its running mean over
        // `PRESSURE_READOUT_TIME` of simulated time, however the caller
        // cuts time into steps. The last substep alone read the bottom of
        // a poured tank 3.5 % low and made up a lateral pressure gradient
        // of 50 % across it (`validation_pour.rs`); the app, which steps a
        // substep at a time when it runs behind, read 20 % low.
        let (kappa, kappa_v, rho) = (&self.kappa, &self.kappa_v, &sim.fluid.rho);
        let a = 1.0 - (-dt / PRESSURE_READOUT_TIME).exp();
        par::update(&mut sim.fluid.p, |i, p| {
            *p += a * ((kappa[i] + kappa_v[i]) * rho[i] - *p)
        });
        SubstepStats {
            dt,
            density_iterations,
            divergence_iterations,
        }
    }

    fn stable_dt(&self, sim: &Sim) -> Real {
        sim.stability_limit(Self::cfl_limit(sim), sim.params.gravity.length())
    }

    fn bytes(&self) -> usize {
        4 * (self.alpha.capacity()
            + self.kappa.capacity()
            + self.kappa_v.capacity()
            + self.stiffness.capacity()
            + self.residual.capacity())
    }
}
