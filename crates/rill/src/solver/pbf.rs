//! Position Based Fluids: Macklin & Müller (2013), "Position based fluids",
//! ACM TOG 32(4), with Akinci et al. (2012) boundaries.
//!
//! Per substep (the paper's Algorithm 1; the pipeline runs these stages,
//! the solver supplies 2b, 4 and 6):
//! 1. non-pressure accelerations (gravity, viscosity), with the neighbour
//!    lists of the last substep,
//! 2. v* = v + dt a; 2b. with `solver.coarse_projection` (not with rigid
//!    bodies), v* projected on a coarse grid (`super::coarse`),
//!    which gives the liquid its deep, smooth pressure in one solve, so
//!    that the Jacobi iteration below corrects only what is left;
//!    x* = x + dt v* (with the wall guard),
//! 3. neighbours at x*,
//! 4. a warm start, then a fixed number of Jacobi iterations of the
//!    density constraint Cᵢ = ρᵢ/ρ₀ − 1: λᵢ and Δxᵢ (eqs. 11–14),
//!    x* += Δx, and v += Δx/dt (so that v = (x* − x)/dt at the end, the
//!    paper's velocity update, line 21),
//! 5. the wall guard on the solve's moves,
//! 6. vorticity confinement (eqs. 15–16), if on.
//!
//! The substep is `frame_dt / substeps`, shorter only where the force limit
//! of every solver or, without the projection, PBF's depth limit binds
//! (see `limits`); there is no
//! CFL limit: the constraint is on positions, so a particle may move
//! several spacings in one substep. The neighbours are searched at x* and
//! the kernels evaluated anew at the moving positions in every iteration
//! (the paper's nonlinear iteration); pairs that come within the support
//! during the solve are not seen until the next substep.
//!
//! Masses: with every fluid particle of mass m and wall particles of
//! volume-weighted mass Ψ_b (Akinci et al. 2012),
//!   ρᵢ = Σⱼ m Wᵢⱼ + Σ_b Ψ_b W_ib,
//!   ∇ᵢCᵢ = (1/ρ₀)(Σⱼ m ∇Wᵢⱼ + Σ_b Ψ_b ∇W_ib),  ∇ⱼCᵢ = −(m/ρ₀)∇Wᵢⱼ,
//!   λᵢ = −Cᵢ / ((1/m) Σ_k |∇_k Cᵢ|² + ε_abs), kg·m²,
//!   Δxᵢ = (1/ρ₀) Σⱼ (λᵢ + λⱼ + s_corr) ∇Wᵢⱼ + 1/(m ρ₀) Σ_b Ψ_b (λᵢ + λ_b) ∇W_ib,
//! the paper's equations with the inverse masses of the constraint
//! projection written out (the paper takes m = 1); (1/m)Σ_k|∇_k Cᵢ|² is
//! the DFSPH factor's denominator over m ρ₀², which the neighbour build
//! sums.
//!
//! Walls: the constraint's own gradient gives the wall term λᵢ alone (the
//! pressure mirroring of Akinci et al. 2012). With it the walls carried only
//! part of the liquid's weight: in the hydrostatic tank the particles next
//! to the floor and walls were squeezed onto the wall line, where the wall
//! guard caught them every substep, and the tank never came to rest (6.3e-2
//! m/s; 1,600 guard corrections in the first 0.5 s of `dam-break.json`).
//! So, as DFSPH here, each wall particle gets the multiplier λ_b of the
//! pressure extrapolated from the liquid by the generalised wall condition
//! of Adami, Hu & Adams (2012) (`super::extrapolate_to_walls`), with its
//! hydrostatic term in the warm start: the tank settles to 3.8e-4 m/s, and
//! the dam break has no guard correction.
//!
//! Where this differs from the paper: the multipliers are accumulated over
//! the iterations (Λᵢ = Σ λᵢ, each iteration's λ an increment, as in XPBD,
//! Macklin et al. 2016) and projected, Λᵢ ≤ 0: an iteration may take back
//! a push that overshot, never pull particles together (the paper clamps
//! Cᵢ at 0 instead, so an overshoot stays). The projection needs the
//! relaxation ω = ½ (`RELAXATION`); and half of the last substep's Λ is
//! applied first (`WARM_START`): with four iterations the liquid's
//! weight cannot travel down a column of twenty particles within one
//! substep, so without it the bottom layers stayed compressed and bounced.
//!
//! Pressure (the readout): Δxᵢ is the displacement that the symmetric SPH
//! pressure force −Σⱼ m (pᵢ/ρᵢ² + pⱼ/ρⱼ²) ∇Wᵢⱼ gives in dt², so
//! pᵢ = −Λᵢ ρᵢ²/(m ρ₀ dt²), with Λᵢ the sum of particle i's λ over the
//! substep and ρᵢ its density at the end, plus the projection's pressure
//! at the particle. (With ρ₀² for ρᵢ² the tank's
//! pressure, 2 % compressed, read 4.3 % RMS of ρgH off; as written, 1.7 %.)

use super::coarse::CoarseProjection;
use super::{lattice_denominator, relax_pressure_readout, PressureSolver};
use crate::bodies::Part;
use crate::kernel::SmoothingKernel;
use crate::math::{Real, Vec2};
use crate::neighbourhood::NeighbourList;
use crate::par;
use crate::sim::{Params, StepContext};
use crate::simd::{first_lanes, gather, gather2, hsum, indices, load, Offsets, F4, LANES};

/// Fraction of the last substep's Λ applied as the warm start, as DFSPH's
/// (and IISPH's) ½. Measured in the hydrostatic tank (`hydrostatic.json`,
/// 2 substeps × 4 iterations, ω = ½), kinetic energy over the last second:
/// 6.8e-2 J/m with no warm start, 3.8e-3 with ½, 34 with 0.8 and 670 with
/// a full warm start, which acts as an integrator of the density error and
/// rings up.
const WARM_START: Real = 0.5;

/// Relaxation ω of the Jacobi iteration. The iteration is signed (Λ may
/// shrink, never above 0), as DFSPH's density solve, and like it diverges
/// unrelaxed: the tank above rose to 4e2 J/m at ω = 1.
const RELAXATION: Real = 0.5;

/// The depth limit's number: the substep is at most
/// `DEPTH_LIMIT`·√iterations · h/√(|g| D) for a liquid D deep (see
/// [`Pbf::limits`]).
const DEPTH_LIMIT: Real = 0.3;

/// Density deficit (fraction of ρ₀) at x* below which a particle is taken
/// to be at a free surface and gets no warm start (as DFSPH's).
const FREE_SURFACE_DEFICIT: Real = 0.01;

/// PBF's substep before its depth limit, s: the scene's, `frame_dt /
/// substeps`, a hair longer, so that a frame divides into exactly
/// `substeps` (in f32, (1/60)/(1/180) is 3.0000002, which would make it 4).
pub fn substep_limit(p: &Params) -> Real {
    p.pbf_dt * (1.0 + 1e-4)
}

/// The solver's state: Λ of the last substep (the next one's warm start,
/// which follows the particles when they are sorted), and scratch.
#[derive(Default)]
pub struct Pbf {
    /// Δλᵢ of the current pass, kg·m².
    lambda: Vec<Real>,
    /// Λᵢ, the sum of the substep's Δλᵢ, kg·m² (the warm start and the
    /// pressure readout).
    lambda_sum: Vec<Real>,
    /// Kernel gradients ∇Wᵢⱼ (x, y) and values Wᵢⱼ (only with s_corr) of
    /// the fluid lists' entries at the current positions (the neighbour
    /// build's are at x*).
    gx: Vec<Real>,
    gy: Vec<Real>,
    w: Vec<Real>,
    /// The same for the wall entries.
    bgx: Vec<Real>,
    bgy: Vec<Real>,
    /// Vorticity ω (the z component), 1/s.
    omega: Vec<Real>,
    /// The wall particles' λ_b of the current pass (Adami walls), kg·m².
    wall: Vec<Real>,
    /// |g|·D for the liquid's depth D along gravity at the last search's
    /// positions (`liquid_depth`), m²/s².
    depth: Real,
    /// The last substep, s (Λ scales with dt², so the warm start rescales).
    last_dt: Real,
    /// Scratch of the depth search, one entry per grid cell.
    cells: Vec<Real>,
    /// The coarse projection (`solver.coarse_projection`).
    coarse: CoarseProjection,
    /// Its pressure at each particle, Pa (part of the readout; follows the
    /// particles when they are sorted; empty while not projecting).
    coarse_p: Vec<Real>,
    /// Do the substeps project (`solver.coarse_projection`, and no rigid
    /// bodies)? Set at each neighbour search, before the first substep's
    /// limits.
    projecting: bool,
}

/// What one density pass sums for particle i: ρᵢ, and the denominator
/// |Σⱼ m∇Wᵢⱼ + Σ_b Ψ_b∇W_ib|² + Σⱼ |m∇Wᵢⱼ|² (see `neighbourhood::Sums`).
struct Density {
    rho: Real,
    denominator: Real,
}

/// Constants of the iteration.
struct Constants {
    m: Real,
    rho0: Real,
    /// ε_abs: the constraint-force mixing in the denominator's units
    /// (kg²/m⁶, the units of `Density::denominator`).
    cfm: Real,
    /// s_corr = −k (W/W(Δq))ⁿ in λ's units: k λ₁ with λ₁ = m ρ₀² / D₀ the
    /// magnitude of λ of a bulk particle at C = 1 (0: off).
    tensile: Real,
    inv_w_dq: Real,
    tensile_n: u32,
}

impl Constants {
    fn new<K: SmoothingKernel>(p: &Params, m: Real, k: &K) -> Constants {
        let d0 = lattice_denominator(p, m);
        Constants {
            m,
            rho0: p.rest_density,
            cfm: p.pbf_cfm * d0,
            tensile: p.tensile_k * m * p.rest_density * p.rest_density / d0,
            inv_w_dq: 1.0 / k.w(p.tensile_dq),
            tensile_n: p.tensile_n,
        }
    }

    /// The multiplier that projects the constraint Cᵢ = ρᵢ/ρ₀ − 1 (signed)
    /// for density ρ and denominator D (kg²/m⁶).
    #[inline(always)]
    fn lambda(&self, d: &Density) -> Real {
        let c = d.rho / self.rho0 - 1.0;
        -c * self.m * self.rho0 * self.rho0 / (d.denominator + self.cfm)
    }

    /// s_corr for kernel values `w` (λ's units, ≤ 0).
    #[inline(always)]
    fn s_corr(&self, w: F4) -> F4 {
        let q = w * F4::splat(self.inv_w_dq);
        let mut p = q;
        for _ in 1..self.tensile_n {
            p *= q;
        }
        p * F4::splat(-self.tensile)
    }
}

/// Lanes of entries `e..e+4` that are real entries of a range with `len`
/// of them from `start`.
#[inline(always)]
fn real_lanes(start: usize, len: usize, e: usize) -> F4 {
    first_lanes((start + len).saturating_sub(e))
}

impl Pbf {
    fn resize(&mut self, n: usize, fluid_entries: usize, wall_entries: usize, tensile: bool) {
        self.lambda.resize(n, 0.0);
        self.lambda_sum.resize(n, 0.0);
        for a in [&mut self.gx, &mut self.gy] {
            a.resize(fluid_entries, 0.0);
        }
        self.w.resize(if tensile { fluid_entries } else { 0 }, 0.0);
        for a in [&mut self.bgx, &mut self.bgy] {
            a.resize(wall_entries, 0.0);
        }
    }

    /// The density pass at the current positions: for every particle its
    /// ρᵢ (into `sim.fluid.rho`) and λᵢ (into `lambda`), and the kernel
    /// values and gradients of its entries (into the solver's arrays), for
    /// the correction pass that follows.
    fn density_pass<K: SmoothingKernel, const GRAD: bool, const W: bool>(
        &mut self,
        sim: &mut StepContext,
        k: &K,
        c: &Constants,
        update: impl Fn(usize, &Density) -> Real + Sync + Send,
    ) {
        let (fl, bl) = (&sim.nb.fluid, &sim.nb.boundary);
        let x = &sim.fluid.x;
        let (bx, psi) = (&sim.boundary.x, &sim.boundary.psi);
        let (g, gy, w) = (
            par::Scatter::new(&mut self.gx),
            par::Scatter::new(&mut self.gy),
            par::Scatter::new(&mut self.w),
        );
        let (bg, bgy) = (
            par::Scatter::new(&mut self.bgx),
            par::Scatter::new(&mut self.bgy),
        );
        let support = F4::splat(k.support());
        let w0 = k.w(0.0);
        let (rho, lambdas) = (&mut sim.fluid.rho, &mut self.lambda);
        crate::with_offsets!(sim.nb.grid.periodic(), |wrap| par::update2(
            rho,
            lambdas,
            |i, rho, lambda| {
                // SAFETY: particle i writes only its own entries.
                let d = unsafe {
                    entries_at::<K, _, GRAD, W>(
                        k, wrap, i, x, fl, bx, bl, psi, c.m, w0, support, &g, &gy, &w, &bg, &bgy,
                    )
                };
                *rho = d.rho;
                *lambda = update(i, &d);
            }
        ));
    }

    /// The correction pass: Δxᵢ from the λ of this iteration and the kernel
    /// values in (`gx`, `gy`, `w`) and (`bgx`, `bgy`); x += Δx, v += Δx/dt.
    /// Reads no positions, so it updates them in place (a Jacobi step).
    #[allow(clippy::too_many_arguments)]
    fn correction_pass(
        sim: &mut StepContext,
        c: &Constants,
        lambda: &[Real],
        gx: &[Real],
        gy: &[Real],
        w: Option<&[Real]>,
        bgx: &[Real],
        bgy: &[Real],
        dt: Real,
        lb: &[Real],
    ) {
        let (fl, bl) = (&sim.nb.fluid, &sim.nb.boundary);
        let psi = &sim.boundary.psi;
        let inv_rho0 = 1.0 / c.rho0;
        let wall = 1.0 / (c.m * c.rho0);
        let inv_dt = 1.0 / dt;
        par::update2(&mut sim.fluid.x, &mut sim.fluid.v, |i, x, v| {
            let li = F4::splat(lambda[i]);
            let (mut sx, mut sy) = (F4::ZERO, F4::ZERO);
            let r = fl.padded(i);
            let mut e = r.start;
            while e < r.end {
                let mut s = li + gather(lambda, indices(&fl.index, e));
                if let Some(w) = w {
                    s += c.s_corr(load(w, e));
                }
                sx += load(gx, e) * s;
                sy += load(gy, e) * s;
                e += LANES;
            }
            let (mut bsx, mut bsy) = (F4::ZERO, F4::ZERO);
            let (mut lsx, mut lsy) = (F4::ZERO, F4::ZERO);
            let r = bl.padded(i);
            let mut e = r.start;
            while e < r.end {
                let b = indices(&bl.index, e);
                let ps = gather(psi, b);
                bsx += load(bgx, e) * ps;
                bsy += load(bgy, e) * ps;
                let pl = ps * gather(lb, b);
                lsx += load(bgx, e) * pl;
                lsy += load(bgy, e) * pl;
                e += LANES;
            }
            let d = Vec2::new(hsum(sx), hsum(sy)) * inv_rho0
                + Vec2::new(hsum(bsx), hsum(bsy)) * (lambda[i] * wall)
                + Vec2::new(hsum(lsx), hsum(lsy)) * wall;
            *x += d;
            *v += d * inv_dt;
        });
        // The walls' share of the correction is a change of momentum of the
        // liquid; its reaction is an impulse on the bodies (Δx/dt² is the
        // acceleration it stands for).
        if sim.coupling.is_active() {
            let a = wall * inv_dt * inv_dt;
            sim.coupling.react(
                sim.nb,
                sim.boundary,
                c.m,
                Part::Pressure,
                Some(dt),
                &|i, b, g| g * ((lambda[i] + lb[b]) * psi[b] * a),
            );
            sim.coupling.refresh_velocities(sim.boundary);
        }
    }

    /// The wall particles' multipliers λ_b for the increments `lambda`, by
    /// the generalised wall condition of Adami et al. (2012) on the pressure
    /// they stand for, p = −λ ρ₀/(m dt²), with its hydrostatic term when
    /// `hydrostatic` (the warm start's, as DFSPH's).
    fn wall_lambda(&mut self, sim: &StepContext, dt: Real, hydrostatic: bool) {
        let p = sim.params;
        let (m, rho0) = (sim.fluid.mass, p.rest_density);
        let to_p = -rho0 / (m * dt * dt);
        let g = if hydrostatic { p.gravity } else { Vec2::ZERO };
        let lambda = &self.lambda;
        super::extrapolate_to_walls(
            sim.nb,
            &sim.fluid.x,
            &sim.fluid.rho,
            &sim.boundary.x,
            g,
            hydrostatic,
            1.0 / to_p,
            |f| lambda[f] * to_p,
            &mut self.wall,
        );
    }

    /// Vorticity confinement (Macklin & Müller 2013, eqs. 15–16, after Fedkiw
    /// et al. 2001): ωᵢ = Σⱼ (m/ρⱼ) (vⱼ − vᵢ) × ∇Wᵢⱼ, N = ∇|ω| / |∇|ω||,
    /// v += dt ε (N × ω), with the gradients of the last iteration.
    fn vorticity(&mut self, sim: &mut StepContext, dt: Real) {
        let eps = sim.params.vorticity;
        let fl = &sim.nb.fluid;
        let (v, rho, m) = (&sim.fluid.v, &sim.fluid.rho, sim.fluid.mass);
        let (gx, gy) = (&self.gx, &self.gy);
        self.omega.resize(sim.fluid.len(), 0.0);
        par::map(&mut self.omega, |i| {
            let vi = v[i];
            let (vix, viy) = (F4::splat(vi.x), F4::splat(vi.y));
            let mut s = F4::ZERO;
            let r = fl.padded(i);
            let mut e = r.start;
            while e < r.end {
                let j = indices(&fl.index, e);
                let (vjx, vjy) = gather2(v, j);
                let vol = F4::splat(m) / gather(rho, j);
                s += vol * ((vjx - vix) * load(gy, e) - (vjy - viy) * load(gx, e));
                e += LANES;
            }
            hsum(s)
        });
        let omega = &self.omega;
        par::update(&mut sim.fluid.v, |i, v| {
            let oi = omega[i].abs();
            let (mut nx, mut ny) = (F4::ZERO, F4::ZERO);
            let r = fl.padded(i);
            let mut e = r.start;
            while e < r.end {
                let j = indices(&fl.index, e);
                let vol = F4::splat(m) / gather(rho, j);
                let d = vol * (gather(omega, j).abs() - F4::splat(oi));
                nx += d * load(gx, e);
                ny += d * load(gy, e);
                e += LANES;
            }
            let n = Vec2::new(hsum(nx), hsum(ny));
            let len = n.length();
            if len > 0.0 {
                let n = n * (1.0 / len);
                // N × (ω ẑ) = (N_y ω, −N_x ω).
                *v += Vec2::new(n.y * omega[i], -n.x * omega[i]) * (eps * dt);
            }
        });
    }
}

/// |g|·D, m²/s², for the liquid's depth D along gravity (gravity's
/// components along periodic axes left out) at the sorted positions of `sim`:
/// for gravity along −y, the deepest particle below the top of its grid
/// column's liquid (see `Grid::deepest_below_run_top`), plus the half
/// spacing by which the surface stands above the top particles; for any
/// other direction, the liquid's extent along it (which counts a drop
/// above the liquid in: more substeps than needed, never fewer); 0 in
/// zero gravity.
fn liquid_depth(sim: &StepContext, scratch: &mut Vec<Real>) -> Real {
    let p = sim.params;
    // Along a periodic axis no hydrostatic pressure builds up: only
    // gravity's other component counts.
    let per = sim.nb.grid.periodic();
    let g = Vec2::new(
        if per.len.x > 0.0 { 0.0 } else { p.gravity.x },
        if per.len.y > 0.0 { 0.0 } else { p.gravity.y },
    );
    let x = &sim.fluid.x;
    if x.is_empty() || g.length_squared() == 0.0 {
        return 0.0;
    }
    let below = if g.x == 0.0 && g.y < 0.0 {
        sim.nb.grid.deepest_below_run_top(x, scratch)
    } else {
        let up = -g * (1.0 / g.length());
        let (lo, hi) = x.iter().fold((Real::MAX, Real::MIN), |(lo, hi), q| {
            let h = q.dot(up);
            (lo.min(h), hi.max(h))
        });
        hi - lo
    };
    (below + 0.5 * p.spacing) * g.length()
}

/// Writes `v` at entries `e..e+4`.
///
/// # Safety
/// No concurrent call may write the same entries.
#[inline(always)]
unsafe fn put(s: &par::Scatter<Real>, e: usize, v: F4) {
    unsafe { s.copy_from(e, &v.to_array()) }
}

/// Particle i's density sums at the current positions, writing the kernel
/// values and gradients of its entries.
///
/// # Safety
/// Each particle's entries are written by that particle only.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
unsafe fn entries_at<K: SmoothingKernel, O: Offsets, const GRAD: bool, const W: bool>(
    k: &K,
    wrap: O,
    i: usize,
    x: &[Vec2],
    fl: &NeighbourList,
    bx: &[Vec2],
    bl: &NeighbourList,
    psi: &[Real],
    m: Real,
    w0: Real,
    support: F4,
    g: &par::Scatter<Real>,
    gy: &par::Scatter<Real>,
    w: &par::Scatter<Real>,
    bg: &par::Scatter<Real>,
    bgy: &par::Scatter<Real>,
) -> Density {
    let xi = x[i];
    let (xix, xiy) = (F4::splat(xi.x), F4::splat(xi.y));
    let mf = F4::splat(m);
    let (mut ws, mut sx, mut sy, mut sq) = (F4::ZERO, F4::ZERO, F4::ZERO, F4::ZERO);
    let (start, len) = (fl.start[i] as usize, fl.len[i] as usize);
    let r = fl.padded(i);
    let mut e = r.start;
    while e < r.end {
        let (xjx, xjy) = gather2(x, indices(&fl.index, e));
        let (dx, dy) = wrap.wrap4(xix - xjx, xiy - xjy);
        let d = (dx * dx + dy * dy).sqrt();
        let valid = real_lanes(start, len, e) & d.simd_lt(support);
        let (wk, f) = k.w_grad4(d);
        let (wk, f) = (wk & valid, f & valid);
        ws += wk;
        if W {
            put(w, e, wk);
        }
        if GRAD {
            let (gxe, gye) = (dx * f, dy * f);
            put(g, e, gxe);
            put(gy, e, gye);
            let (mx, my) = (gxe * mf, gye * mf);
            sx += mx;
            sy += my;
            sq += mx * mx + my * my;
        }
        e += LANES;
    }
    let (start, len) = (bl.start[i] as usize, bl.len[i] as usize);
    let (mut bw, mut bsx, mut bsy) = (F4::ZERO, F4::ZERO, F4::ZERO);
    let r = bl.padded(i);
    let mut e = r.start;
    while e < r.end {
        let b = indices(&bl.index, e);
        let (xbx, xby) = gather2(bx, b);
        let (dx, dy) = wrap.wrap4(xix - xbx, xiy - xby);
        let d = (dx * dx + dy * dy).sqrt();
        let valid = real_lanes(start, len, e) & d.simd_lt(support);
        let (wk, f) = k.w_grad4(d);
        let (wk, f) = (wk & valid, f & valid);
        let ps = gather(psi, b);
        bw += ps * wk;
        if GRAD {
            let (gxe, gye) = (dx * f, dy * f);
            put(bg, e, gxe);
            put(bgy, e, gye);
            bsx += ps * gxe;
            bsy += ps * gye;
        }
        e += LANES;
    }
    let (tx, ty) = (hsum(sx) + hsum(bsx), hsum(sy) + hsum(bsy));
    Density {
        rho: m * (w0 + hsum(ws)) + hsum(bw),
        denominator: tx * tx + ty * ty + hsum(sq),
    }
}

impl PressureSolver for Pbf {
    fn name(&self) -> &'static str {
        "pbf"
    }

    fn per_particle(&mut self) -> Vec<&mut Vec<Real>> {
        if self.projecting {
            vec![&mut self.lambda_sum, &mut self.coarse_p]
        } else {
            vec![&mut self.lambda_sum]
        }
    }

    /// The substep is `frame_dt / substeps`, or shorter where one of two
    /// limits binds:
    /// - the force limit dt ≤ c √(h/|g|) of every solver
    ///   (`Sim::substep_length`; PBF's c = `params::PBF_FORCE_LIMIT`, 0.35),
    ///   where each substep's fall g·dt² would be a large part of a spacing
    ///   (fine resolutions). The projection does
    ///   not lift it: without it, Torricelli's draining at 2 substeps read
    ///   C_d = 0.729 (0.665 with it; the bound is 0.55–0.70), though every
    ///   tank at rest settled (README, "PBF's coarse projection");
    /// - the depth limit dt ≤ κ h/√(|g| D), κ = `DEPTH_LIMIT`·√iterations,
    ///   for a liquid D deep (`liquid_depth`, at the last search's positions),
    ///   only where the substeps do not project (`coarse_projection` off, or
    ///   rigid bodies in the scene).
    ///   ρ₀|g|D is the pressure at the floor, and √(|g|D) the speed of its
    ///   waves. With κ too large the Jacobi iteration does not hold a deep
    ///   column: the layers at the floor and walls boil, the bulk is
    ///   compressed. More iterations allow a longer substep. README, "PBF's
    ///   depth limit", has the measurements that set κ.
    fn limits(&self, params: &Params, _max_speed: Real, _acc: &[Vec2]) -> (Real, Real) {
        let mut dt = substep_limit(params);
        let g = params.gravity.length();
        if !self.projecting && self.depth > 0.0 {
            let kappa = DEPTH_LIMIT * (params.pbf_iterations as Real).sqrt();
            dt = dt.min(kappa * params.h / self.depth.sqrt());
        }
        (dt, g)
    }

    /// Whether the coming substeps project, and without the projection the
    /// liquid's depth for the depth limit, at the positions just sorted
    /// (x*, or the start positions before the first substep, so that the
    /// first substep is limited too).
    fn after_neighbours(&mut self, sim: &StepContext) {
        // Not with rigid bodies: the projection's pressure does not act on
        // them (a box of 500 kg/m³ went under), so there the Jacobi
        // iteration carries all of it, under the depth limit.
        self.projecting = sim.params.pbf_coarse && !sim.coupling.is_active();
        if !self.projecting {
            self.depth = liquid_depth(sim, &mut self.cells);
        }
    }

    fn moves_positions(&self) -> bool {
        true
    }

    /// Stage 5, with `solver.coarse_projection`: the predicted velocities
    /// v* projected on the coarse grid (`super::coarse`), before x* =
    /// x + dt v*. Returns 0: the frame's iteration counts are the Jacobi
    /// iterations', not the projection's conjugate gradients.
    fn correct_density(&mut self, sim: &mut StepContext, dt: Real) -> u32 {
        let p = sim.params;
        if !self.projecting {
            self.coarse_p.clear();
            return 0;
        }
        self.coarse.project(
            &sim.fluid.x,
            &mut sim.fluid.v,
            &sim.fluid.rho,
            &sim.boundary.x,
            &sim.boundary.v,
            p.rest_density,
            dt,
            p.spacing,
            sim.nb.grid.bounds(),
            &mut self.coarse_p,
        );
        0
    }

    /// Stage 4: the Jacobi iterations of the density constraint, then the
    /// densities at the final positions (for the readouts and the next
    /// substep's forces), then vorticity confinement.
    fn correct_positions(&mut self, sim: &mut StepContext, dt: Real) -> u32 {
        let p = sim.params;
        let iterations = p.pbf_iterations;
        let tensile = p.tensile_k > 0.0;
        let (fluid_entries, wall_entries) = (sim.nb.fluid.slots(), sim.nb.boundary.slots());
        self.resize(sim.len(), fluid_entries, wall_entries, tensile);
        crate::with_kernel!(p.kernel, p.support, |k| {
            let c = Constants::new(p, sim.fluid.mass, &k);
            // Warm start: the kept part of the last substep's Λ, applied
            // with the build's gradients at x*, except at a free surface.
            // Λ scales with dt² (p = −Λρ²/(mρ₀dt²)): a warm start from a
            // substep of another length is rescaled.
            {
                let (rho, prev) = (&sim.fluid.rho, &self.lambda_sum);
                let keep = (1.0 - FREE_SURFACE_DEFICIT) * c.rho0;
                let r = if self.last_dt > 0.0 {
                    dt / self.last_dt
                } else {
                    1.0
                };
                let warm = WARM_START * r * r;
                par::map(&mut self.lambda, |i| {
                    if rho[i] > keep {
                        warm * prev[i]
                    } else {
                        0.0
                    }
                });
            }
            self.lambda_sum.copy_from_slice(&self.lambda);
            // With the projection, the liquid's weight is already taken off its
            // velocities, floor faces included: the walls get no hydrostatic
            // term of their own.
            let hydrostatic = !self.projecting;
            self.wall_lambda(sim, dt, hydrostatic);
            let nb = sim.nb;
            let (fl, bl) = (&nb.fluid, &nb.boundary);
            let lb = core::mem::take(&mut self.wall);
            Self::correction_pass(
                sim,
                &c,
                &self.lambda,
                &fl.gx,
                &fl.gy,
                None,
                &bl.gx,
                &bl.gy,
                dt,
                &lb,
            );
            self.wall = lb;
            for _ in 0..iterations {
                // Projected: Λ stays ≤ 0 (the constraint only pushes apart),
                // relaxed by ω.
                let total = core::mem::take(&mut self.lambda_sum);
                if tensile {
                    self.density_pass::<_, true, true>(sim, &k, &c, |i, d| {
                        (RELAXATION * c.lambda(d)).min(-total[i])
                    });
                } else {
                    self.density_pass::<_, true, false>(sim, &k, &c, |i, d| {
                        (RELAXATION * c.lambda(d)).min(-total[i])
                    });
                }
                self.lambda_sum = total;
                for (s, l) in self.lambda_sum.iter_mut().zip(&self.lambda) {
                    *s += l;
                }
                self.wall_lambda(sim, dt, false);
                let w = tensile.then_some(&self.w[..]);
                Self::correction_pass(
                    sim,
                    &c,
                    &self.lambda,
                    &self.gx,
                    &self.gy,
                    w,
                    &self.bgx,
                    &self.bgy,
                    dt,
                    &self.wall,
                );
            }
            // The densities at the final positions: no gradients needed.
            self.density_pass::<_, false, false>(sim, &k, &c, |_, _| 0.0);
        });
        if p.vorticity > 0.0 {
            self.vorticity(sim, dt);
        }
        self.last_dt = dt;
        iterations
    }

    /// Pressure pᵢ = −Λᵢ ρᵢ²/(m ρ₀ dt²) (see the module's notes), as a running
    /// mean over `PRESSURE_READOUT_TIME` like DFSPH's.
    fn readout(&mut self, sim: &mut StepContext, dt: Real) {
        let scale = -1.0 / (sim.params.rest_density * sim.fluid.mass * dt * dt);
        let (l, rho, pc) = (&self.lambda_sum, &sim.fluid.rho, &self.coarse_p);
        if pc.is_empty() {
            relax_pressure_readout(&mut sim.fluid.p, dt, |i| l[i] * rho[i] * rho[i] * scale);
        } else {
            relax_pressure_readout(&mut sim.fluid.p, dt, |i| {
                l[i] * rho[i] * rho[i] * scale + pc[i]
            });
        }
    }

    fn bytes(&self) -> usize {
        4 * (self.lambda.capacity()
            + self.lambda_sum.capacity()
            + self.gx.capacity()
            + self.gy.capacity()
            + self.w.capacity()
            + self.bgx.capacity()
            + self.bgy.capacity()
            + self.omega.capacity()
            + self.wall.capacity()
            + self.coarse_p.capacity())
            + self.coarse.bytes()
    }
}
