//! Pressure solvers: one trait, one module per method, chosen by name.

pub mod coarse;
pub mod dfsph;
pub mod pbf;
pub mod wcsph;

use crate::math::{Portable, Real, Vec2};
use crate::neighbourhood::{at, Neighbourhood};
use crate::par;
use crate::sim::{Params, StepContext};
use crate::simd::{gather, gather2, hsum, indices, load, Offsets, F4, LANES};

/// What one substep did.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SubstepStats {
    /// Substep length, s.
    pub dt: Real,
    /// Iterations of the constant-density (pressure) solve.
    pub density_iterations: u32,
    /// Iterations of the divergence solve.
    pub divergence_iterations: u32,
    /// Iterations of the implicit viscosity solve (0: explicit).
    pub viscosity_iterations: u32,
}

/// A pressure solver: the pressure stages of the substep in
/// [`crate::pipeline`], which calls them in this order.
pub trait PressureSolver: Send + Sync {
    /// The name used in scene files (`"solver": {"method": ...}`).
    fn name(&self) -> &'static str;
    /// The solver's per-particle arrays, which follow the particles when
    /// they are sorted (and are resized with them).
    fn per_particle(&mut self) -> Vec<&mut Vec<Real>> {
        Vec::new()
    }
    /// Are the solver's per-particle quantities valid for the current
    /// neighbour lists? (False forces a neighbour search.)
    fn is_current(&self, _sim: &StepContext) -> bool {
        true
    }
    /// After each neighbour search: per-particle factors.
    fn after_neighbours(&mut self, _sim: &StepContext) {}
    /// Does an implicit viscosity solve take the pressure of the readout
    /// as its pressure increment (`viscosity::implicit`)? Only for a
    /// pressure solve after the prediction that restores, to its
    /// tolerance, what the increment takes out again (DFSPH). Not for an
    /// explicit pressure, already in v* (WCSPH), nor for a fixed count of
    /// Jacobi iterations (PBF), which restored only part of it: the liquid
    /// flowed as if its weight were not carried. Default: no.
    fn takes_pressure_increment(&self) -> bool {
        false
    }

    /// Before the time step: an explicit pressure acceleration added to
    /// `sim.acc`.
    fn explicit_pressure(&mut self, _sim: &mut StepContext) {}
    /// The solver's CFL limit on the substep, s, and the acceleration it
    /// integrates explicitly, m/s² (see `Sim::substep_length`), for the
    /// fastest particle or wall at `max_speed` m/s and the accelerations
    /// `acc` of the substep so far.
    fn limits(&self, params: &Params, max_speed: Real, acc: &[Vec2]) -> (Real, Real);
    /// After the prediction v* = v + dt·a: corrects v* towards rest density;
    /// returns its iterations.
    fn correct_density(&mut self, _sim: &mut StepContext, _dt: Real) -> u32 {
        0
    }
    /// After the neighbour search at the new positions: corrects v towards
    /// zero divergence; returns its iterations.
    fn correct_divergence(&mut self, _sim: &mut StepContext, _dt: Real) -> u32 {
        0
    }
    /// Does the solver correct positions (`correct_positions`)?
    fn moves_positions(&self) -> bool {
        false
    }
    /// After the neighbour search at the predicted positions x* = x + dt·v*
    /// (position-based solvers): moves `sim.fluid.x` towards rest density,
    /// changing each velocity by its move over `dt`; returns its
    /// iterations. The pipeline then checks the moves against the walls.
    fn correct_positions(&mut self, _sim: &mut StepContext, _dt: Real) -> u32 {
        0
    }
    /// At the end of the substep: the pressure readout `sim.fluid.p`.
    fn readout(&mut self, _sim: &mut StepContext, _dt: Real) {}
    /// Bytes held in per-particle arrays.
    fn bytes(&self) -> usize;
}

/// Time constant of the running mean that is the pressure readout of the
/// implicit solvers (DFSPH, PBF), s: one 1/60 s frame, many substeps of
/// the ringing it smooths and short against the changes a probe should
/// follow.
pub const PRESSURE_READOUT_TIME: Real = 1.0 / 60.0;

/// The pressure readout `p` as the running mean over
/// [`PRESSURE_READOUT_TIME`] of the substep's pressures `now(i)`, Pa, so
/// that it is the same however the caller cuts time into steps.
pub(crate) fn relax_pressure_readout(
    p: &mut [Real],
    dt: Real,
    now: impl Fn(usize) -> Real + Sync + Send,
) {
    let a = 1.0 - (-dt / PRESSURE_READOUT_TIME).exp_p();
    crate::par::update(p, |i, p| *p += a * (now(i) - *p));
}

/// Density-weighted sum of velocity differences along kernel gradients:
/// Dρᵢ/Dt = Σⱼ mⱼ (vᵢ − vⱼ)·∇Wᵢⱼ + Σ_b Ψ_b (vᵢ − v_b)·∇W_ib, kg/(m²·s)
/// (the SPH continuity equation with Akinci boundaries).
#[inline(always)]
pub(crate) fn density_rate(
    nb: &Neighbourhood,
    v: &[Vec2],
    mass: Real,
    bv: &[Vec2],
    psi: &[Real],
    i: usize,
) -> Real {
    let vi = v[i];
    let (vix, viy) = (F4::splat(vi.x), F4::splat(vi.y));
    let fl = &nb.fluid;
    let mut s = F4::ZERO;
    let r = fl.padded(i);
    let mut e = r.start;
    while e < r.end {
        let j = indices(&fl.index, e);
        let (vjx, vjy) = gather2(v, j);
        s += (vix - vjx) * load(&fl.gx, e) + (viy - vjy) * load(&fl.gy, e);
        e += LANES;
    }
    let bl = &nb.boundary;
    let mut sb = F4::ZERO;
    let r = bl.padded(i);
    let mut e = r.start;
    while e < r.end {
        let b = indices(&bl.index, e);
        let (vbx, vby) = gather2(bv, b);
        sb += gather(psi, b) * ((vix - vbx) * load(&bl.gx, e) + (viy - vby) * load(&bl.gy, e));
        e += LANES;
    }
    mass * hsum(s) + hsum(sb)
}

/// For the pressures `sim.fluid.p`: the walls' pressure `pb` extrapolated
/// from the liquid by Adami et al. (2012) (`extrapolate_to_walls`, with
/// its hydrostatic term), and s = p/ρ² of the fluid (`s`) and wall (`sb`,
/// at ρ₀) particles, Pa·m⁴/kg², for `pressure_gradient`.
pub(crate) fn specific_pressures(
    sim: &StepContext,
    pb: &mut Vec<Real>,
    s: &mut Vec<Real>,
    sb: &mut Vec<Real>,
) {
    let prm = sim.params;
    let rho0 = prm.rest_density;
    let (p, rho) = (&sim.fluid.p, &sim.fluid.rho);
    extrapolate_to_walls(
        sim.nb,
        &sim.fluid.x,
        rho,
        &sim.boundary.x,
        prm.gravity,
        true,
        1.0,
        |f| p[f],
        pb,
    );
    s.resize(sim.fluid.len(), 0.0);
    par::map(s, |i| p[i] / (rho[i] * rho[i]));
    sb.resize(sim.boundary.len(), 0.0);
    let pb = &*pb;
    par::map(sb, |b| pb[b] / (rho0 * rho0));
}

/// The pressure acceleration −∇p/ρ of the pressure readout
/// `sim.fluid.p`, m/s², into `out` (x, y): the symmetric SPH pressure
/// force per unit mass (`pressure_gradient`) with the walls' pressure
/// extrapolated from the liquid by Adami et al. (2012)
/// (`extrapolate_to_walls`, with its hydrostatic term). `scratch`: p/ρ² of
/// the fluid and wall particles, and the walls' pressure.
pub fn readout_pressure_acceleration(
    sim: &StepContext,
    scratch: &mut [Vec<Real>; 3],
    out: &mut [Vec<Real>; 2],
) {
    let [s, sb, pb] = scratch;
    specific_pressures(sim, pb, s, sb);
    let (m, nb, psi, s, sb) = (sim.fluid.mass, sim.nb, &sim.boundary.psi, &*s, &*sb);
    let [ax, ay] = out;
    for a in [&mut *ax, &mut *ay] {
        a.clear();
        a.resize(sim.fluid.len(), 0.0);
    }
    par::update2(ax, ay, |i, ax, ay| {
        let g = pressure_gradient(nb, s, sb, m, psi, i);
        *ax = -g.x;
        *ay = -g.y;
    });
}

/// The pressure-gradient term of particle i:
/// Σⱼ mⱼ (sᵢ + sⱼ) ∇Wᵢⱼ + Σ_b Ψ_b (sᵢ + s_b) ∇W_ib, with s = p/ρ² of the
/// fluid (`s`) and of the wall particles (`sb`), in m/s² (the symmetric
/// SPH pressure force per unit mass, with a minus sign left to the caller).
#[inline(always)]
pub(crate) fn pressure_gradient(
    nb: &Neighbourhood,
    s: &[Real],
    sb: &[Real],
    mass: Real,
    psi: &[Real],
    i: usize,
) -> Vec2 {
    let si = F4::splat(s[i]);
    let fl = &nb.fluid;
    let (mut fx, mut fy) = (F4::ZERO, F4::ZERO);
    let r = fl.padded(i);
    let mut e = r.start;
    while e < r.end {
        let c = si + gather(s, indices(&fl.index, e));
        fx += load(&fl.gx, e) * c;
        fy += load(&fl.gy, e) * c;
        e += LANES;
    }
    let bl = &nb.boundary;
    let (mut bx, mut by) = (F4::ZERO, F4::ZERO);
    let r = bl.padded(i);
    let mut e = r.start;
    while e < r.end {
        let b = indices(&bl.index, e);
        let c = gather(psi, b) * (si + gather(sb, b));
        bx += load(&bl.gx, e) * c;
        by += load(&bl.gy, e) * c;
        e += LANES;
    }
    Vec2::new(hsum(fx) * mass + hsum(bx), hsum(fy) * mass + hsum(by))
}

/// Wall values extrapolated from the fluid, by the generalised wall
/// condition of Adami, Hu & Adams (2012), "A generalized wall boundary
/// condition for smoothed particle hydrodynamics", J. Comput. Phys. 231,
/// eq. (27), for walls at rest:
///
///   out_b = scale · Σ_f [p_f + ρ_f g·(x_b − x_f)] W_bf / Σ_f W_bf
///
/// over the wall lists (wet wall particles only; dry ones get 0), with
/// `p_f` = `pf(f)`; clamped at 0 if `clamp` (pressures, not increments).
/// The hydrostatic term is what lets a wall carry the weight of the liquid
/// beside it: with p_b = pᵢ (plain mirroring) the particles along a vertical
/// wall feel only half the vertical pressure gradient and slide down it.
#[allow(clippy::too_many_arguments)]
pub(crate) fn extrapolate_to_walls(
    nb: &Neighbourhood,
    x: &[Vec2],
    rho: &[Real],
    bx: &[Vec2],
    gravity: Vec2,
    clamp: bool,
    scale: Real,
    pf: impl Fn(usize) -> Real + Sync + Send,
    out: &mut Vec<Real>,
) {
    out.clear();
    out.resize(bx.len(), 0.0);
    let wl = &nb.wall;
    let hydro = gravity != Vec2::ZERO;
    // Across a periodic seam x_b − x_f is the nearest image's offset.
    let wrap = nb.grid.periodic().offsets();
    let o = crate::par::Scatter::new(out);
    crate::par::for_each(wl.wet.len(), |k| {
        let b = wl.wet[k] as usize;
        let xb = bx[b];
        let mut sum: Real = 0.0;
        for e in wl.range(b) {
            let f = at(&wl.fluid, e) as usize;
            let mut p = pf(f);
            if hydro {
                p += at(rho, f) * gravity.dot(wrap.wrap(xb - at(x, f)));
            }
            sum += at(&wl.weight, e) * p;
        }
        let v = if clamp { sum.max(0.0) } else { sum };
        // SAFETY: each wet wall particle is listed once.
        unsafe { o.write(b, v * scale) };
    });
}

/// Σⱼ |m ∇Wᵢⱼ|² for a particle inside a full square lattice of the
/// spacing (where |Σⱼ m ∇Wᵢⱼ| = 0): the DFSPH denominator of bulk liquid.
pub(crate) fn lattice_denominator(p: &crate::sim::Params, m: Real) -> Real {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::{Grid, GRID_SPLIT};
    use crate::kernel::KernelKind;
    use crate::math::Portable;

    /// The density rate the neighbour build sums (the DFSPH warm starts'
    /// test) is bit for bit the one `density_rate` sums over the lists, so
    /// reading it from the build changes no result.
    #[test]
    fn build_density_rate_is_the_pass_rate_bit_for_bit() {
        let (min, max, support) = (Vec2::new(0.0, 0.0), Vec2::new(1.0, 0.6), 0.05);
        let mut seed = 0x2545f4914f6cdd1du64;
        let mut rnd = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 40) as Real / (1u64 << 24) as Real
        };
        let mut pts =
            |n: usize| -> Vec<Vec2> { (0..n).map(|_| Vec2::new(rnd(), 0.6 * rnd())).collect() };
        let (raw, raw_walls) = (pts(2000), pts(300));
        let sorted = |p: &[Vec2]| {
            let mut g = Grid::for_radius(min, max, support, GRID_SPLIT);
            g.sort(p);
            let s: Vec<Vec2> = g.order.iter().map(|&o| p[o as usize]).collect();
            (g, s)
        };
        let (grid, x) = sorted(&raw);
        let (bgrid, bx) = sorted(&raw_walls);
        let vel = |p: &Vec2| Vec2::new((9.0 * p.y).sin_p(), p.x - 0.4 * p.y);
        let v: Vec<Vec2> = x.iter().map(vel).collect();
        let bv: Vec<Vec2> = bx.iter().map(|p| vel(p) * -0.3).collect();
        let psi: Vec<Real> = (0..bx.len()).map(|b| 0.1 + 1e-3 * b as Real).collect();
        let mut nb = Neighbourhood::new(grid);
        let mut rho = vec![0.0; x.len()];
        let m = 0.7;
        let kind = KernelKind::CubicSpline;
        nb.build(
            kind,
            support,
            (&x, &v),
            m,
            (&bx, &bv),
            &bgrid,
            &psi,
            &mut rho,
        );
        assert!(nb.fluid.pairs() > 20 * x.len() && nb.boundary.pairs() > x.len());
        for i in 0..x.len() {
            let pass = density_rate(&nb, &v, m, &bv, &psi, i);
            assert_eq!(nb.density_rate[i].to_bits(), pass.to_bits(), "particle {i}");
        }
        assert!(nb.density_rate.iter().any(|&r| r.abs() > 1.0));
    }
}
