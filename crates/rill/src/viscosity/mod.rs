//! Viscosity: the laminar (physical) viscosity of Morris et al. (1997) and
//! the artificial viscosity of Monaghan (1992), in one pass over the
//! neighbour lists (both read the same offsets, velocities and densities).
//!
//! Walls are no-slip for the laminar term by Adami, Hu & Adams (2012), "A
//! generalized wall boundary condition for smoothed particle
//! hydrodynamics", J. Comput. Phys. 231, eq. (22)–(23): a wall particle b
//! enters with 2·v_b − ṽ_b, where ṽ_b = Σ_f v_f W_bf / Σ_f W_bf is the
//! fluid's velocity interpolated at b. The fluid's velocity, mirrored
//! through the wall's, vanishes relative to it at the wall line itself; a
//! wall particle that enters with its own velocity puts the zero further
//! out, inside the wall band, and the liquid slips. The artificial term
//! keeps the wall's own velocity: it damps approach, not shear.
//!
//! Thick liquids: where `Params::implicit_viscosity` is set (by
//! `solver.viscosity_solve`), the laminar term leaves the explicit pass
//! and is integrated by backward Euler after the prediction (`implicit`),
//! free of the viscous limit dt ≤ h²/(8ν); the artificial term stays
//! explicit.

pub mod implicit;
pub mod monaghan1992;
pub mod morris1997;

use crate::force::NonPressureForce;
use crate::math::{Real, Vec2};
use crate::par;
use crate::sim::StepContext;
use crate::simd::{gather, gather2, hsum, indices, load, Offsets, F4, LANES};

/// Morris 1997 + Monaghan 1992, fused; the laminar term implicit for
/// thick liquids.
#[derive(Default)]
pub struct Viscosity {
    /// The implicit solve's scratch (a lock, as forces are shared).
    implicit: std::sync::Mutex<implicit::Scratch>,
}

impl NonPressureForce for Viscosity {
    fn name(&self) -> &'static str {
        "morris1997+monaghan1992"
    }

    /// `boundary.v_no_slip`: Adami's 2·v_b − ṽ_b for the wall particles
    /// with fluid near them (from the wall lists' Shepard weights), the
    /// wall's own velocity for the rest.
    fn prepare(&self, sim: &mut StepContext) {
        let bd = &mut *sim.boundary;
        bd.v_no_slip.clear();
        bd.v_no_slip.extend_from_slice(&bd.v);
        let wall = &sim.nb.wall;
        if sim.params.viscosity == 0.0 || wall.start.len() != bd.v.len() + 1 {
            return;
        }
        let v = &sim.fluid.v;
        for &b in &wall.wet {
            let b = b as usize;
            let mut interpolated = Vec2::ZERO;
            for e in wall.range(b) {
                interpolated += v[wall.fluid[e] as usize] * wall.weight[e];
            }
            bd.v_no_slip[b] = bd.v[b] * 2.0 - interpolated;
        }
    }

    fn accumulate(&self, sim: &StepContext, acc: &mut [Vec2]) {
        let p = &sim.params;
        // The laminar μ of the explicit pass (0: integrated implicitly).
        let laminar = if p.implicit_viscosity {
            0.0
        } else {
            p.viscosity
        };
        if laminar == 0.0 && p.artificial_viscosity == 0.0 && p.wall_artificial_viscosity == 0.0 {
            return;
        }
        let (x, v, rho) = (&sim.fluid.x, &sim.fluid.v, &sim.fluid.rho);
        let (bx, bv, psi) = (&sim.boundary.x, &sim.boundary.v, &sim.boundary.psi);
        let bw = &sim.boundary.v_no_slip;
        let m = F4::splat(sim.fluid.mass);
        let k = F4::splat(p.artificial_viscosity * p.sound_speed * p.h);
        let kw = F4::splat(p.wall_artificial_viscosity * p.sound_speed * p.h);
        let eta2 = F4::splat(0.01 * p.h * p.h);
        let rho0 = F4::splat(p.rest_density);
        let half = F4::splat(0.5);
        let (fl, bl) = (&sim.nb.fluid, &sim.nb.boundary);
        crate::with_offsets!(sim.nb.grid.periodic(), |wrap| par::update(acc, |i, a| {
            let (xi, vi, ri) = (x[i], v[i], rho[i]);
            let (xix, xiy, vix, viy) = (
                F4::splat(xi.x),
                F4::splat(xi.y),
                F4::splat(vi.x),
                F4::splat(vi.y),
            );
            let rhoi = F4::splat(ri);
            // Morris: Σ (vᵢ − vⱼ) mⱼ/ρⱼ (d·g)/(|d|² + η²), times 2μ/ρᵢ below.
            let (mut lx, mut ly) = (F4::ZERO, F4::ZERO);
            // Monaghan: −Σ mⱼ Πᵢⱼ ∇W (branch-free: receding pairs add 0).
            let (mut ax, mut ay) = (F4::ZERO, F4::ZERO);
            let mut e = fl.padded(i).start;
            let end = fl.padded(i).end;
            while e < end {
                let j = indices(&fl.index, e);
                let (gx, gy) = (load(&fl.gx, e), load(&fl.gy, e));
                let (xjx, xjy) = gather2(x, j);
                let (vjx, vjy) = gather2(v, j);
                let rj = gather(rho, j);
                let (dx, dy) = wrap.wrap4(xix - xjx, xiy - xjy);
                let (ux, uy) = (vix - vjx, viy - vjy);
                let r2e = dx * dx + dy * dy + eta2;
                let c = m / rj * (dx * gx + dy * gy) / r2e;
                lx += ux * c;
                ly += uy * c;
                let vd = (ux * dx + uy * dy).min(F4::ZERO);
                let pi = k * vd / (r2e * half * (rhoi + rj));
                // −mⱼ Πᵢⱼ with Πᵢⱼ = −k·vd/(…): + m·pi.
                ax += gx * (m * pi);
                ay += gy * (m * pi);
                e += LANES;
            }
            let mut e = bl.padded(i).start;
            let end = bl.padded(i).end;
            while e < end {
                let b = indices(&bl.index, e);
                let (gx, gy) = (load(&bl.gx, e), load(&bl.gy, e));
                let (xbx, xby) = gather2(bx, b);
                let (vbx, vby) = gather2(bv, b);
                let (wbx, wby) = gather2(bw, b);
                let ps = gather(psi, b);
                let (dx, dy) = wrap.wrap4(xix - xbx, xiy - xby);
                let (ux, uy) = (vix - vbx, viy - vby);
                let r2e = dx * dx + dy * dy + eta2;
                let c = ps / rho0 * (dx * gx + dy * gy) / r2e;
                lx += (vix - wbx) * c;
                ly += (viy - wby) * c;
                let vd = (ux * dx + uy * dy).min(F4::ZERO);
                let pi = kw * vd / (r2e * half * (rhoi + rho0));
                ax += gx * (ps * pi);
                ay += gy * (ps * pi);
                e += LANES;
            }
            let f = 2.0 * laminar / ri;
            *a += Vec2::new(hsum(lx) * f + hsum(ax), hsum(ly) * f + hsum(ay));
        }));
    }

    /// The boundary term of the loop above for the one pair (i, b).
    fn boundary_acceleration(&self, sim: &StepContext, i: usize, b: usize, g: Vec2) -> Vec2 {
        let p = &sim.params;
        let (x, v, rho) = (&sim.fluid.x, &sim.fluid.v, &sim.fluid.rho);
        let bd = &sim.boundary;
        let d = x[i] - bd.x[b];
        let u = v[i] - bd.v[b];
        let eta2 = 0.01 * p.h * p.h;
        let (rho0, psi) = (p.rest_density, bd.psi[b]);
        let mut a = Vec2::ZERO;
        if p.viscosity != 0.0 && !p.implicit_viscosity {
            let u = v[i] - bd.v_no_slip[b];
            a += morris1997::pair(2.0 * p.viscosity, eta2, rho[i], psi, rho0, d, u, g);
        }
        if p.wall_artificial_viscosity != 0.0 {
            let kw = p.wall_artificial_viscosity * p.sound_speed * p.h;
            a += monaghan1992::pair(kw, eta2, rho[i], psi, rho0, d, u, g);
        }
        a
    }

    /// The laminar term by backward Euler (`implicit::solve`), where
    /// `Params::implicit_viscosity` is set.
    fn integrate_implicitly(&self, sim: &mut StepContext, dt: Real) -> u32 {
        if !sim.params.implicit_viscosity {
            return 0;
        }
        let mut s = self.implicit.lock().unwrap_or_else(|e| e.into_inner());
        implicit::solve(sim, dt, &mut s)
    }

    fn bytes(&self) -> usize {
        self.implicit.lock().map_or(0, |s| s.bytes())
    }
}
