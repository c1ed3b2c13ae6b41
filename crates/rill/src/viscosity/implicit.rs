//! Implicit laminar viscosity: backward Euler on the operator of Morris,
//! Fox & Zhu (1997), solved matrix-free by BiCGSTAB, after the
//! prediction v* = v + dt a and before the pressure solve (the place
//! Weiler, Koschier, Brand & Bender (2018), "A physically consistent
//! implicit viscosity solver for SPH fluids", Comput. Graph. Forum 37(2),
//! give their solve).
//!
//! Explicitly, the laminar term (`morris1997`) limits the substep to
//! dt ≤ h²/(8ν): honey (ν ≈ 0.01 m²/s) at the app's spacings would take
//! about 80 substeps a frame where water takes 2–3. Written with
//! kᵢⱼ = −2μ m (xᵢⱼ·∇Wᵢⱼ) / (ρᵢ ρⱼ (|xᵢⱼ|² + 0.01 h²)) ≥ 0 (1/s, symmetric,
//! every fluid particle of mass m) and, for a wall particle b,
//! k_ib = −2μ Ψ_b (x_ib·∇W_ib) / (ρᵢ ρ₀ (|x_ib|² + 0.01 h²)), the laminar
//! acceleration is aᵢ = −Σⱼ kᵢⱼ (vᵢ − vⱼ) − Σ_b k_ib (vᵢ − w_b), and
//! backward Euler asks for the velocities v with
//!
//!   vᵢ + dt Σⱼ kᵢⱼ (vᵢ − vⱼ) + dt Σ_b k_ib vᵢ = v*ᵢ + dt Σ_b k_ib w_b,
//!
//! one system for each velocity component with the same matrix
//! A = I + dt (graph Laplacian of k + the walls' terms). Backward Euler
//! damps every mode for any dt, and its steady state is the explicit
//! scheme's, whatever dt.
//!
//! Walls: w_b is Adami et al. (2012)'s no-slip velocity 2 v_b − ṽ_b, with
//! ṽ_b = Σ_f ω_bf v_f the fluid's velocity interpolated at b (Shepard
//! weights ω of the wall lists) taken at the solved velocities, inside the
//! system: A gains the term dt Σ_b k_ib ṽ_b(v), and is no longer
//! symmetric, so the solve is BiCGSTAB (van der Vorst 1992, "Bi-CGSTAB: a
//! fast and smoothly converging variant of Bi-CG", SIAM J. Sci. Stat.
//! Comput. 13(2)) with A's diagonal as preconditioner. Taking ṽ_b from the
//! start of the substep instead (a symmetric A and conjugate gradients)
//! is unconditionally stable but, at dt k_ib ≫ 1, leaves a near-wall
//! oscillation of period two substeps that decays as
//! (1 − dt k_b)/(1 + dt k_b) per substep: honey in the shear cavity slipped
//! 0.47 spacings (5.6 % RMS of U off the exact profile).
//!
//! The pressure increment. The solve sees v*, without the pressure the
//! solver adds after it, and at dt k ≫ 1 its answer is the viscous flow
//! without pressure (for a shear cavity, pure Couette flow); the pressure
//! solve then has to bring back the return flow, and the steady state of
//! the two steps in turn is not the Stokes flow: near a no-slip wall the
//! solve does not commute with the pressure gradient, and the error does
//! not vanish as dt grows (honey in the shear cavity with DFSPH: 8.7 % RMS
//! of U, slip 0.69 spacings). As in incremental pressure-correction schemes
//! (Van Kan 1986, "A second-order accurate pressure-correction scheme for
//! viscous incompressible flow", SIAM J. Sci. Stat. Comput. 7(3)), the
//! solve takes the last pressure gradient as known: it solves for
//! v* + dt a_p and takes dt a_p out again, a_p = −∇p/ρ of the pressure
//! readout (`solver::readout_pressure_acceleration`), so that the pressure
//! solve restores what it supplies. Then the Stokes flow is the fixed point
//! (0.68 % RMS, 0.05 spacings). The pipeline passes a_p only to solvers that
//! restore it to a tolerance (`PressureSolver::takes_pressure_increment`:
//! DFSPH); WCSPH's pressure is already in v*. Taking the increment from the
//! substep's own velocity change instead of the readout fed its particle
//! noise back and blew up.
//!
//! Rigid bodies take the reaction of the wall terms at the solved
//! velocities as an impulse (`Part::Viscous`).

use crate::bodies::Part;
use crate::math::{Real, Vec2};
use crate::neighbourhood::{NeighbourList, WallList};
use crate::par;
use crate::sim::StepContext;
use crate::simd::{gather, gather2, hsum, indices, load, Offsets, F4, LANES};

/// The solve stops when the residual's 2-norm is below this fraction of
/// the right-hand side's: 1e-4 of the velocities, a hundredth of the 1 %
/// that the channel-flow tests resolve.
pub const TOLERANCE: f64 = 1e-4;

/// The most BiCGSTAB iterations of one solve (bounded work; a
/// capped solve still damps, see the module).
pub const MAX_ITERATIONS: u32 = 500;

/// Particles per chunk of the reductions: sums are added in chunk order,
/// the same for any thread count.
const CHUNK: usize = 512;

/// Scratch of the solve, kept between substeps.
#[derive(Default)]
pub struct Scratch {
    /// kᵢⱼ of every fluid list entry (0 in the padding), 1/s.
    k: Vec<Real>,
    /// k_ib of every wall list entry, 1/s.
    kb: Vec<Real>,
    /// The diagonal of A without the walls' interpolation.
    diag: Vec<Real>,
    /// BiCGSTAB's vectors (van der Vorst 1992's names).
    r: Vec<Vec2>,
    r0: Vec<Vec2>,
    p: Vec<Vec2>,
    v: Vec<Vec2>,
    y: Vec<Vec2>,
    t: Vec<Vec2>,
    /// ṽ_b of a vector, per wall particle.
    tilde: Vec<Vec2>,
}

impl Scratch {
    /// Bytes held.
    pub fn bytes(&self) -> usize {
        4 * (self.k.capacity() + self.kb.capacity() + self.diag.capacity())
            + 8 * [
                &self.r,
                &self.r0,
                &self.p,
                &self.v,
                &self.y,
                &self.t,
                &self.tilde,
            ]
            .iter()
            .map(|a| a.capacity())
            .sum::<usize>()
    }
}

/// The wall coupling k_ib (1/s) of fluid particle i with density `rho_i`
/// and wall particle b of volume-weighted mass `psi` at offset `d` =
/// xᵢ − x_b, kernel gradient `g`; `two_mu` = 2μ, `eta2` = 0.01 h².
#[inline(always)]
fn wall_k(two_mu: Real, eta2: Real, rho0: Real, rho_i: Real, psi: Real, d: Vec2, g: Vec2) -> Real {
    (-two_mu * psi * d.dot(g) / (rho_i * rho0 * (d.length_squared() + eta2))).max(0.0)
}

/// The operator A of the module's notes, over borrowed lists.
struct Operator<'a> {
    fl: &'a NeighbourList,
    bl: &'a NeighbourList,
    wall: Option<&'a WallList>,
    k: &'a [Real],
    kb: &'a [Real],
    diag: &'a [Real],
    dt: Real,
}

impl Operator<'_> {
    /// ṽ_b of `u` for every wet wall particle, into `tilde`.
    fn apply_tilde(&self, u: &[Vec2], wall: &WallList, tilde: &mut Vec<Vec2>) {
        tilde.resize(wall.start.len() - 1, Vec2::ZERO);
        let t = par::Scatter::new(tilde);
        par::for_each(wall.wet.len(), |w| {
            let b = wall.wet[w] as usize;
            let mut s = Vec2::ZERO;
            for e in wall.range(b) {
                s += u[wall.fluid[e] as usize] * wall.weight[e];
            }
            // SAFETY: each wet wall particle is listed once.
            unsafe { t.write(b, s) };
        });
    }

    /// out = A u (`tilde`: scratch of the walls' interpolation).
    fn apply(&self, u: &[Vec2], tilde: &mut Vec<Vec2>, out: &mut [Vec2]) {
        let (fl, bl, k, kb, diag, dt) = (self.fl, self.bl, self.k, self.kb, self.diag, self.dt);
        if let Some(wall) = self.wall {
            self.apply_tilde(u, wall, tilde);
        }
        let tilde = &*tilde;
        let with_walls = self.wall.is_some();
        par::update(out, |i, o| {
            let (mut sx, mut sy) = (F4::ZERO, F4::ZERO);
            let r = fl.padded(i);
            let mut e = r.start;
            while e < r.end {
                let (ux, uy) = gather2(u, indices(&fl.index, e));
                let ke = load(k, e);
                sx += ke * ux;
                sy += ke * uy;
                e += LANES;
            }
            let mut a = u[i] * diag[i] - Vec2::new(hsum(sx), hsum(sy)) * dt;
            if with_walls {
                let mut w = Vec2::ZERO;
                for e in bl.range(i) {
                    w += tilde[bl.index[e] as usize] * kb[e];
                }
                a += w * dt;
            }
            *o = a;
        });
    }
}

/// x += a·d and r −= a·q: a step of BiCGSTAB along d, whose image is q.
fn step(x: &mut [Vec2], r: &mut [Vec2], d: &[Vec2], q: &[Vec2], a: Real) {
    par::update2(x, r, |i, x, r| {
        *x += d[i] * a;
        *r -= q[i] * a;
    });
}

/// v += dt (ax, ay): the pressure increment in (dt > 0) or out (dt < 0).
fn shift(v: &mut [Vec2], ax: &[Real], ay: &[Real], dt: Real) {
    par::update(v, |i, v| *v += Vec2::new(ax[i], ay[i]) * dt);
}

/// Σ a·b over the particles, in chunk order.
fn dot(a: &[Vec2], b: &[Vec2]) -> f64 {
    let mut parts = vec![0.0f64; a.len().div_ceil(CHUNK)];
    par::map(&mut parts, |c| {
        let (lo, hi) = (c * CHUNK, ((c + 1) * CHUNK).min(a.len()));
        a[lo..hi]
            .iter()
            .zip(&b[lo..hi])
            .map(|(x, y)| x.dot(*y) as f64)
            .sum()
    });
    par::sum_f64(parts.into_iter())
}

/// Integrates the laminar viscosity of the substep `dt` implicitly: the
/// velocities `sim.fluid.v` (v*, on entry) become the solution of the
/// system in the module's notes. Returns the iterations.
pub fn solve(sim: &mut StepContext, dt: Real, s: &mut Scratch) -> u32 {
    let p = sim.params;
    let n = sim.fluid.len();
    if n == 0 || p.viscosity == 0.0 || dt <= 0.0 {
        return 0;
    }
    let two_mu = 2.0 * p.viscosity;
    let eta2 = 0.01 * p.h * p.h;
    let (rho0, m) = (p.rest_density, sim.fluid.mass);
    let (fl, bl) = (&sim.nb.fluid, &sim.nb.boundary);
    let wall = &sim.nb.wall;
    let wall = (wall.start.len() == sim.boundary.x.len() + 1).then_some(wall);
    let (x, rho) = (&sim.fluid.x, &sim.fluid.rho);
    let (bx, bv, psi) = (&sim.boundary.x, &sim.boundary.v, &sim.boundary.psi);
    // Without the wall lists, the walls enter at their lagged no-slip
    // velocity (`prepare`), as a known term.
    let w_known = &sim.boundary.v_no_slip;
    // kᵢⱼ and k_ib per entry.
    s.k.clear();
    s.k.resize(fl.slots(), 0.0);
    s.kb.clear();
    s.kb.resize(bl.slots(), 0.0);
    {
        let (k, kb) = (par::Scatter::new(&mut s.k), par::Scatter::new(&mut s.kb));
        let (eta2v, tm) = (F4::splat(eta2), F4::splat(-two_mu * m));
        crate::with_offsets!(sim.nb.grid.periodic(), |wrap| par::for_each(n, |i| {
            let (xi, ri) = (x[i], rho[i]);
            let (xix, xiy) = (F4::splat(xi.x), F4::splat(xi.y));
            let scale = tm / F4::splat(ri);
            let r = fl.padded(i);
            let mut e = r.start;
            while e < r.end {
                let j = indices(&fl.index, e);
                let (xjx, xjy) = gather2(x, j);
                let rj = gather(rho, j);
                let (dx, dy) = wrap.wrap4(xix - xjx, xiy - xjy);
                let c = (dx * load(&fl.gx, e) + dy * load(&fl.gy, e)) / (dx * dx + dy * dy + eta2v);
                let ke = (scale * c / rj).max(F4::ZERO);
                // SAFETY: particle i writes only its own entries.
                unsafe { k.copy_from(e, &ke.to_array()) };
                e += LANES;
            }
            for e in bl.range(i) {
                let b = bl.index[e] as usize;
                let g = bl.grad(e);
                let d = wrap.wrap(xi - bx[b]);
                // SAFETY: as above.
                unsafe { kb.write(e, wall_k(two_mu, eta2, rho0, ri, psi[b], d, g)) };
            }
        }));
    }
    // The pressure increment: v* + dt a_p (a_p the last substep's pressure
    // acceleration) in, dt a_p out again after the solve.
    let [pax, pay] = sim.pressure_acc;
    let increment = pax.len() == n && pay.len() == n;
    if increment {
        shift(&mut sim.fluid.v, pax, pay, dt);
    }
    // The diagonal, and b = v* + dt Σ_b k_ib (2 v_b), or with the lagged
    // no-slip velocity where there are no wall lists.
    s.diag.resize(n, 0.0);
    s.r.resize(n, Vec2::ZERO);
    {
        let (k, kb, v) = (&s.k, &s.kb, &sim.fluid.v);
        let lagged = wall.is_none();
        par::update2(&mut s.diag, &mut s.r, |i, d, b| {
            let mut sum: Real = fl.padded(i).map(|e| k[e]).sum();
            let mut rhs = v[i];
            for e in bl.range(i) {
                let bi = bl.index[e] as usize;
                sum += kb[e];
                let w = if lagged { w_known[bi] } else { bv[bi] * 2.0 };
                rhs += w * (dt * kb[e]);
            }
            *d = 1.0 + dt * sum;
            *b = rhs;
        });
    }
    let bb = dot(&s.r, &s.r);
    if bb == 0.0 {
        // v* + dt a_p is zero, and so the solution.
        if increment {
            shift(&mut sim.fluid.v, pax, pay, -dt);
        }
        return 0;
    }
    let a = Operator {
        fl,
        bl,
        wall,
        k: &s.k,
        kb: &s.kb,
        diag: &s.diag,
        dt,
    };
    let v = &mut sim.fluid.v;
    for q in [&mut s.r0, &mut s.p, &mut s.v, &mut s.y, &mut s.t] {
        q.clear();
        q.resize(n, Vec2::ZERO);
    }
    // r = b − A v*; r̂ = r.
    a.apply(v, &mut s.tilde, &mut s.t);
    {
        let t = &s.t;
        par::update(&mut s.r, |i, r| *r -= t[i]);
    }
    s.r0.copy_from_slice(&s.r);
    let limit = TOLERANCE * TOLERANCE * bb;
    let (mut rho_old, mut alpha, mut omega) = (1.0f64, 1.0f64, 1.0f64);
    let mut rr = dot(&s.r, &s.r);
    let mut it = 0;
    let diag = &s.diag;
    while rr > limit && it < MAX_ITERATIONS {
        it += 1;
        let rho_new = dot(&s.r0, &s.r);
        if rho_new == 0.0 || omega == 0.0 {
            break;
        }
        let beta = ((rho_new / rho_old) * (alpha / omega)) as Real;
        rho_old = rho_new;
        {
            let (r, vv, om) = (&s.r, &s.v, omega as Real);
            par::update2(&mut s.p, &mut s.y, |i, p, y| {
                *p = r[i] + (*p - vv[i] * om) * beta;
                *y = *p * (1.0 / diag[i]);
            });
        }
        a.apply(&s.y, &mut s.tilde, &mut s.v);
        let r0v = dot(&s.r0, &s.v);
        if r0v == 0.0 {
            break;
        }
        alpha = rho_new / r0v;
        // x += α y; s = r − α v (into r).
        step(v, &mut s.r, &s.y, &s.v, alpha as Real);
        rr = dot(&s.r, &s.r);
        if rr <= limit {
            break;
        }
        // z = s / diag (into y); t = A z; ω = (t·s)/(t·t).
        {
            let r = &s.r;
            par::update(&mut s.y, |i, y| *y = r[i] * (1.0 / diag[i]));
        }
        a.apply(&s.y, &mut s.tilde, &mut s.t);
        let (ts, tt) = (dot(&s.t, &s.r), dot(&s.t, &s.t));
        if tt == 0.0 {
            break;
        }
        omega = ts / tt;
        step(v, &mut s.r, &s.y, &s.t, omega as Real);
        rr = dot(&s.r, &s.r);
    }
    // The walls' share, at the solved velocities, as an impulse on bodies.
    if sim.coupling.is_active() {
        if let Some(wall) = wall {
            a.apply_tilde(&sim.fluid.v, wall, &mut s.tilde);
        }
        let (v, tilde, lagged) = (&sim.fluid.v, &s.tilde, wall.is_none());
        sim.coupling.react(
            sim.nb,
            sim.boundary,
            m,
            Part::Viscous,
            Some(dt),
            &|i, b, g| {
                let kb = wall_k(two_mu, eta2, rho0, rho[i], psi[b], x[i] - bx[b], g);
                let w = if lagged {
                    w_known[b]
                } else {
                    bv[b] * 2.0 - tilde[b]
                };
                (w - v[i]) * kb
            },
        );
        sim.coupling.refresh_velocities(sim.boundary);
    }
    if increment {
        shift(&mut sim.fluid.v, pax, pay, -dt);
    }
    it
}
