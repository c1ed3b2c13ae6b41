//! A coarse pressure projection on a MAC grid (Harlow & Welch 1965; the
//! pressure solve and FLIP update of Bridson, "Fluid Simulation for
//! Computer Graphics", 2nd ed., 2015, chs. 5 and 7), run by PBF on the
//! predicted velocities before its position solve.
//!
//! Why: a Jacobi iteration carries pressure about one neighbour layer per
//! iteration, so with a few iterations per substep PBF cannot build the
//! hydrostatic pressure of a liquid many layers deep: without this step a
//! tank 71 layers deep boiled at 4 substeps per frame, and PBF limited its
//! substep by the liquid's depth instead (README, "PBF's depth limit"). A
//! Poisson solve by conjugate gradients on cells two spacings wide reaches
//! every depth in one solve; the Jacobi iteration that follows corrects
//! only the particle-scale part.
//!
//! One projection, for a substep dt:
//! 1. cells: liquid where a liquid particle is (or, with none, where the
//!    cell is inside the liquid: its four neighbours liquid or solid), solid
//!    where only wall or body particles are, air elsewhere (p = 0); the
//!    grid covers the liquid's bounding box and two cells around it,
//!    aligned to the domain's corner so that cells keep their place from
//!    substep to substep. Each face is open over the part of it that no
//!    wall particle claims on a mask of half-spacing sub-cells (the
//!    fractional faces of Batty, Bertails & Bridson 2007, ACM TOG 26(3)),
//!    so a wall or a slot's edge inside a cell is where it is;
//! 2. face velocities: u* of the particles splatted to the cell faces with
//!    bilinear weights (the MAC layout: u on vertical faces, v on
//!    horizontal ones); faces of solid cells take the wall particles'
//!    velocities, splatted likewise;
//! 3. the pressure: (dt/ρ₀) ∇²p = ∇·u* − d in the liquid cells, each face
//!    weighted by its open fraction, d < 0 only in interior cells below
//!    rest density (the volume correction, `VOLUME_RELAXATION`), p = 0 at the
//!    free surface (half a spacing beyond the outermost particle of a
//!    liquid cell next to air; the ghost-fluid condition),
//!    ∂p/∂n from the wall velocity at solid faces; conjugate gradients
//!    with a MIC(0) preconditioner in f64, from the last projection's pressure,
//!    serial, so the same for any thread count;
//! 4. the particles' velocities: the faces' changes (−(dt/ρ₀)∇p, or to the
//!    wall's velocity at solid faces) interpolated bilinearly and added (the
//!    FLIP update, which keeps the particles' own detail; faces with no
//!    liquid cell beside them left out), and the pressure
//!    at each particle, interpolated from the cell centres, for the
//!    readout.
//!
//! Every pass but the conjugate gradients runs on all threads (`par`), in
//! bands of rows: the particles are binned by cell first (a stable counting
//! sort), so a band finds the particles that reach its rows as one run, and
//! each band writes only its own rows. A node's sum over particles adds
//! them in bin order whatever the bands, so the result is the same for any
//! number of threads.

use crate::math::{Real, Vec2};
use crate::par;

/// Cell side of the projection's grid, in particle spacings: about four
/// particles per cell.
pub const COARSE_CELL: Real = 2.0;

/// ⌊x⌋ of a grid coordinate (|x| < 2³¹; NaN gives 0, which indexes as
/// `NaN as isize` does). `f32::floor` is a call into libm on x86-64
/// without SSE4.1, which has no rounding instruction; WebAssembly has
/// `f32.floor`.
#[inline(always)]
fn floor(x: Real) -> Real {
    let t = x as i32 as Real;
    if t > x {
        t - 1.0
    } else {
        t
    }
}

/// Most conjugate-gradient iterations per projection.
const MAX_ITERATIONS: u32 = 400;

/// Relative residual ‖r‖/‖b‖ at which the conjugate gradients stop.
const TOLERANCE: f64 = 1e-4;

/// Least distance of the free surface from a liquid cell's centre, in
/// cells (Bridson 2015, §5.4: a smaller θ makes the system ill-conditioned
/// for a surface that barely reaches into the cell).
const MIN_THETA: f64 = 0.1;

/// The volume correction's relaxation β: an interior liquid cell whose
/// particles' mean density ρ̄ is below ρ₀ (by more than
/// [`VOLUME_TOLERANCE`]) asks the projection for ∇·u = −β (1 − ρ̄/ρ₀ −
/// tolerance)/dt, a convergent flow that takes back that part of the
/// deficit in one substep: a one-sided form of the density term of
/// Kugelstadt, Longva, Thuerey & Bender (2021), "Implicit density
/// projection for volume conserving liquids", IEEE TVCG 27(4). A
/// divergence-free projection alone keeps a region's density where it is:
/// where a splash has spread the particles out it forbids the flow that
/// brings them together, and PBF's position solve only pushes apart (Λ ≤
/// 0), so a pour swelled (`regression_pbf_projection_pour_swells.rs`).
/// Interior: no air cell in the 3 × 3 block, since the SPH density is
/// deficient next to a free surface. Over-dense cells are the Jacobi
/// iteration's.
const VOLUME_RELAXATION: f64 = 0.5;

/// Density deficit (fraction of ρ₀) the volume correction leaves alone.
const VOLUME_TOLERANCE: f64 = 0.01;

/// Sub-cells per cell side of the solid mask that sets the faces' open
/// fractions: half a particle spacing each at [`COARSE_CELL`] = 2, so a
/// wall's surface is placed within a quarter of a spacing.
const FINE: usize = 4;

/// How far a wall or body particle claims sub-cells, in particle spacings.
/// A sub-cell is solid when such a particle is within this reach and
/// nearer than any liquid particle (so the surface lies halfway between
/// the liquid and the wall, where the wall particles' volumes end). 0.75 is
/// more than the 0.71 spacings from any point to the nearest node of a
/// square lattice of spacing 1 however it is turned, so a band of wall
/// particles masks without gaps.
const SOLID_RADIUS: Real = 0.75;

/// How far a liquid particle keeps sub-cells from counting as clear (air
/// for certain), in particle spacings: more than the widest gap the
/// liquid's lattice leaves at a wall off it (just under one spacing).
const LIQUID_REACH: Real = 1.0;

const AIR: u8 = 0;
const LIQUID: u8 = 1;
const SOLID: u8 = 2;

/// The four bilinear weights of a point at fractional offsets (tx, ty)
/// from the lower-left node (di, dj, weight).
#[inline]
fn bilinear(tx: f64, ty: f64) -> [(isize, isize, f64); 4] {
    [
        (0, 0, (1.0 - tx) * (1.0 - ty)),
        (1, 0, tx * (1.0 - ty)),
        (0, 1, (1.0 - tx) * ty),
        (1, 1, tx * ty),
    ]
}

/// A field on the nodes of a w × h lattice (faces or cell centres).
struct Lattice {
    w: usize,
    h: usize,
}

impl Lattice {
    /// Index of node (i, j), if inside.
    #[inline]
    fn at(&self, i: isize, j: isize) -> Option<usize> {
        (i >= 0 && j >= 0 && (i as usize) < self.w && (j as usize) < self.h)
            .then(|| j as usize * self.w + i as usize)
    }
    /// Adds `val` with bilinear weights at lattice coordinates (gx, gy)
    /// into `a`, and the weights into `w`, where `a` and `w` are the rows
    /// from `first` on (a band, see [`row_bands`]): nodes in other rows are
    /// left out.
    fn splat(&self, w: &mut [f64], a: &mut [f64], first: usize, gx: Real, gy: Real, val: Real) {
        let (fx, fy) = (floor(gx), floor(gy));
        let (i, j) = (fx as isize, fy as isize);
        let start = first * self.w;
        for (di, dj, wt) in bilinear((gx - fx) as f64, (gy - fy) as f64) {
            if let Some(k) = self.at(i + di, j + dj) {
                if let Some(k) = k.checked_sub(start).filter(|&k| k < a.len()) {
                    w[k] += wt;
                    a[k] += wt * val as f64;
                }
            }
        }
    }
    /// `a` interpolated bilinearly at (gx, gy) over the nodes where `valid`
    /// (the weights renormalised; 0 with none).
    fn sample(&self, a: &[f64], valid: &[bool], gx: Real, gy: Real) -> f64 {
        let (fx, fy) = (floor(gx), floor(gy));
        let (i, j) = (fx as isize, fy as isize);
        let (mut s, mut w) = (0.0, 0.0);
        for (di, dj, wt) in bilinear((gx - fx) as f64, (gy - fy) as f64) {
            if let Some(k) = self.at(i + di, j + dj) {
                if valid[k] {
                    s += wt * a[k];
                    w += wt;
                }
            }
        }
        if w > 0.0 {
            s / w
        } else {
            0.0
        }
    }
}

/// Bands of rows per thread in the banded passes (see [`row_bands`]):
/// enough for the threads to even out uneven bands.
const BANDS_PER_THREAD: usize = 4;

/// Particles per task of the bounding box.
const BOX_CHUNK: usize = 4096;

/// `a`, a lattice `w` nodes wide, cut into bands of `rows` rows, each with
/// its first row: the pieces of work of the banded passes. Each band
/// writes only its own rows, and every node gets its terms in the order of
/// [`Bins`] whatever the bands, so the result does not depend on the
/// number of threads.
fn row_bands<T>(a: &mut [T], w: usize, rows: usize) -> impl Iterator<Item = (usize, &mut [T])> {
    a.chunks_mut((w * rows).max(1))
        .enumerate()
        .map(move |(k, band)| (k * rows, band))
}

/// `a` at length `len`, its contents left as they are: for arrays that the
/// banded passes fill, each band its own rows, so that the filling runs on
/// every thread rather than before the bands on one.
fn sized<T: Clone + Default>(a: &mut Vec<T>, len: usize) {
    a.resize(len, T::default());
}

/// Points binned by the projection's cells, over the grid and one cell
/// around it (a counting sort, stable: each cell's points in index order),
/// so that a band of rows finds the points that reach it as one run.
#[derive(Default)]
struct Bins {
    /// Bins per row (the grid's columns and one each side).
    w: usize,
    /// Each point's bin (`u32::MAX`: off the binned cells, or NaN).
    bin: Vec<u32>,
    /// Offsets into `order` of each bin's points (one more at the end),
    /// and the next free slot of each bin while filling.
    start: Vec<u32>,
    next: Vec<u32>,
    /// The points' indices, bin by bin.
    order: Vec<u32>,
}

impl Bins {
    /// Bins the points `pts`, at `local` in cell units, on `nx` × `ny`
    /// cells and one around them.
    fn fill(
        &mut self,
        pts: &[Vec2],
        nx: usize,
        ny: usize,
        local: impl Fn(Vec2) -> (Real, Real) + Sync,
    ) {
        let (w, h) = (nx + 2, ny + 2);
        self.w = w;
        self.bin.clear();
        self.bin.resize(pts.len(), u32::MAX);
        par::map(&mut self.bin, |k| {
            let (gx, gy) = local(pts[k]);
            if !(gx.is_finite() && gy.is_finite()) {
                return u32::MAX;
            }
            let (i, j) = (floor(gx) as i64 + 1, floor(gy) as i64 + 1);
            if i >= 0 && j >= 0 && (i as usize) < w && (j as usize) < h {
                (j as usize * w + i as usize) as u32
            } else {
                u32::MAX
            }
        });
        self.start.clear();
        self.start.resize(w * h + 1, 0);
        for &b in &self.bin {
            if b != u32::MAX {
                self.start[b as usize + 1] += 1;
            }
        }
        for k in 1..self.start.len() {
            self.start[k] += self.start[k - 1];
        }
        self.next.clear();
        self.next.extend_from_slice(&self.start[..w * h]);
        self.order.clear();
        self.order.resize(self.start[w * h] as usize, 0);
        for (k, &b) in self.bin.iter().enumerate() {
            if b != u32::MAX {
                let slot = &mut self.next[b as usize];
                self.order[*slot as usize] = k as u32;
                *slot += 1;
            }
        }
    }

    /// The points in the grid's cell rows `j0..j1` (−1 to ny, clamped), in
    /// bin order.
    fn rows(&self, j0: isize, j1: isize) -> &[u32] {
        let rows = self.start.len().saturating_sub(1) / self.w.max(1);
        let at =
            |j: isize| self.start[((j + 1).clamp(0, rows as isize) as usize) * self.w] as usize;
        &self.order[at(j0)..at(j1).max(at(j0))]
    }

    fn bytes(&self) -> usize {
        4 * (self.bin.capacity()
            + self.start.capacity()
            + self.next.capacity()
            + self.order.capacity())
    }
}

/// The projection's grid and scratch, kept between substeps.
#[derive(Default)]
pub struct CoarseProjection {
    /// Cells, and the first cell's index in the domain's lattice of cells.
    nx: usize,
    ny: usize,
    offset: (i64, i64),
    kind: Vec<u8>,
    /// Face velocities (as splatted), their weights, the solid velocities
    /// and their weights: u on the (nx+1)·ny vertical faces, v on the
    /// nx·(ny+1) horizontal ones.
    u: [Vec<f64>; 4],
    v: [Vec<f64>; 4],
    /// The liquid particles and the wall and body particles, binned by
    /// cell for the banded passes.
    liquid_bins: Bins,
    wall_bins: Bins,
    /// Each chunk's part of the liquid's box (see `project`).
    boxes: Vec<((i64, i64), (i64, i64))>,
    /// Cells with a wall or body particle in them.
    walled: Vec<bool>,
    /// Liquid cells whose eight neighbours are liquid cells without a wall
    /// particle (their particles are too far from anything but liquid to
    /// matter to the solid mask).
    interior: Vec<bool>,
    /// On sub-cells ([`FINE`] per cell side): the squared distance, in
    /// sub-cells, to the nearest wall or body particle and to the nearest
    /// liquid particle within reach (infinite: none). A sub-cell is solid
    /// where the first is the smaller.
    wall_d2: Vec<Real>,
    liquid_d2: Vec<Real>,
    /// Each face's open fraction: the part of its length with no solid
    /// sub-cell on either side (the fractional faces of Batty, Bertails &
    /// Bridson 2007, so that a wall or a slot edge inside a cell is where
    /// it is, not at the cell's face).
    open_u: Vec<f64>,
    open_v: Vec<f64>,
    /// Each unknown's coupling to its neighbours (left, right, down, up):
    /// the open fraction of the face between them, 0 where the neighbour
    /// is not liquid.
    coupling: Vec<[f64; 4]>,
    /// Unknown of each cell (`u32::MAX`: none), the cell of each unknown,
    /// and each unknown's neighbours' unknowns (left, right, down, up; the
    /// unknowns' count, the zero slot, for none).
    unknown: Vec<u32>,
    cells: Vec<u32>,
    /// The column and row of each unknown's cell.
    cell_ij: Vec<[u32; 2]>,
    neighbours: Vec<[u32; 4]>,
    /// Each cell's sum of its particles' densities, kg/m², and their count
    /// (the volume correction).
    density: Vec<(f64, u32)>,
    /// Each liquid cell's particle extent (see `project`), and each
    /// unknown's surface distance θ towards each side (1: no surface).
    extent: Vec<[Real; 4]>,
    theta: Vec<[f64; 4]>,
    /// Each unknown's pressure slopes for the readout (see `project`).
    slopes: Vec<[(f64, f64); 4]>,
    /// Conjugate gradients: right-hand side, pressure (with the zero slot,
    /// see `conjugate_gradients`), residual, preconditioned residual,
    /// direction, A·direction, diagonal.
    b: Vec<f64>,
    p: Vec<f64>,
    r: Vec<f64>,
    z: Vec<f64>,
    d: Vec<f64>,
    q: Vec<f64>,
    diag: Vec<f64>,
    precon: Vec<f64>,
    /// The last projection's cell pressures (the next one's start), Pa,
    /// with its grid's size and offset.
    last: Vec<f64>,
    last_grid: (usize, usize, i64, i64),
    /// Face velocity changes, and the faces that have one (next to a
    /// liquid cell).
    du: Vec<f64>,
    dv: Vec<f64>,
    du_valid: Vec<bool>,
    dv_valid: Vec<bool>,
}

impl CoarseProjection {
    /// Projects the velocities `v` of the liquid particles at `x` (particle
    /// spacing `spacing`, SPH densities `rho` in kg/m², for the volume
    /// correction) for a substep `dt`, with walls and bodies at `bx`
    /// moving at `bv`, on cells of side [`COARSE_CELL`]·`spacing` aligned
    /// to `domain.0`; writes each particle's
    /// pressure, Pa, into `pressure`. Returns the conjugate-gradient
    /// iterations.
    #[allow(clippy::too_many_arguments)]
    pub fn project(
        &mut self,
        x: &[Vec2],
        v: &mut [Vec2],
        rho: &[Real],
        bx: &[Vec2],
        bv: &[Vec2],
        rho0: Real,
        dt: Real,
        spacing: Real,
        domain: (Vec2, Vec2),
        pressure: &mut Vec<Real>,
    ) -> u32 {
        debug_assert_eq!(rho.len(), x.len());
        let cell = COARSE_CELL * spacing;
        pressure.clear();
        pressure.resize(x.len(), 0.0);
        let inv = 1.0 / cell;
        let origin = domain.0;
        // The liquid's box, in the domain's cell lattice, two cells wider
        // (in chunks, then their union: integers, so in any order).
        let empty = ((i64::MAX, i64::MAX), (i64::MIN, i64::MIN));
        self.boxes.clear();
        self.boxes.resize(x.len().div_ceil(BOX_CHUNK), empty);
        par::for_each_item(&mut self.boxes, |k, (lo, hi)| {
            for p in &x[k * BOX_CHUNK..((k + 1) * BOX_CHUNK).min(x.len())] {
                let (gx, gy) = (floor((p.x - origin.x) * inv), floor((p.y - origin.y) * inv));
                if gx.is_finite() && gy.is_finite() {
                    *lo = (lo.0.min(gx as i64), lo.1.min(gy as i64));
                    *hi = (hi.0.max(gx as i64), hi.1.max(gy as i64));
                }
            }
        });
        let (lo, hi) = self.boxes.iter().fold(empty, |(lo, hi), &(l, h)| {
            (
                (lo.0.min(l.0), lo.1.min(l.1)),
                (hi.0.max(h.0), hi.1.max(h.1)),
            )
        });
        if lo.0 > hi.0 || dt <= 0.0 {
            return 0;
        }
        self.offset = (lo.0 - 2, lo.1 - 2);
        self.nx = (hi.0 - lo.0 + 5) as usize;
        self.ny = (hi.1 - lo.1 + 5) as usize;
        let (nx, ny) = (self.nx, self.ny);
        let base = origin + Vec2::new(self.offset.0 as Real, self.offset.1 as Real) * cell;
        // Position in cell units from the grid's corner.
        let local = |p: Vec2| ((p.x - base.x) * inv, (p.y - base.y) * inv);
        let cells = Lattice { w: nx, h: ny };
        // The cell at local coordinates, and its column and row (none
        // outside, or at NaN).
        let cell_at = |(gx, gy): (Real, Real)| {
            if gx.is_finite() && gy.is_finite() {
                let (i, j) = (floor(gx) as isize, floor(gy) as isize);
                cells.at(i, j).map(|c| (c, i, j))
            } else {
                None
            }
        };
        // The passes over particles run in bands of rows, each over the
        // particles binned in and beside its rows (see [`row_bands`]).
        self.liquid_bins.fill(x, nx, ny, local);
        self.wall_bins.fill(bx, nx, ny, local);
        let (liquid_bins, wall_bins) = (&self.liquid_bins, &self.wall_bins);
        // One band on one thread (the bands' overlap is then work for
        // nothing); several per thread otherwise.
        let band_count = match par::threads() {
            1 => 1,
            t => BANDS_PER_THREAD * t,
        };
        let rows = ny.div_ceil(band_count).max(1);
        // Each liquid cell's particle extent, in cell units from the cell's
        // centre: (−min x, max x, −min y, max y), for the free surface.
        sized(&mut self.kind, nx * ny);
        sized(&mut self.extent, nx * ny);
        sized(&mut self.density, nx * ny);
        sized(&mut self.walled, nx * ny);
        let mut bands: Vec<_> = row_bands(&mut self.kind, nx, rows)
            .zip(row_bands(&mut self.extent, nx, rows))
            .zip(row_bands(&mut self.density, nx, rows))
            .zip(row_bands(&mut self.walled, nx, rows))
            .collect();
        par::for_each_item(
            &mut bands,
            |_, ((((j0, kind), (_, extent)), (_, density)), (_, walled))| {
                let (j1, first) = (*j0 + kind.len() / nx, *j0 * nx);
                kind.fill(AIR);
                extent.fill([Real::NEG_INFINITY; 4]);
                density.fill((0.0, 0));
                walled.fill(false);
                for &i in liquid_bins.rows(*j0 as isize, j1 as isize) {
                    let (gx, gy) = local(x[i as usize]);
                    if let Some((c, ci, cj)) = cell_at((gx, gy)) {
                        let c = c - first;
                        // A particle without a density marks its cell all the same.
                        if let Some(&r) = rho.get(i as usize) {
                            density[c].0 += r as f64;
                            density[c].1 += 1;
                        }
                        kind[c] = LIQUID;
                        let (ox, oy) = (gx - (ci as Real + 0.5), gy - (cj as Real + 0.5));
                        let e = &mut extent[c];
                        *e = [e[0].max(-ox), e[1].max(ox), e[2].max(-oy), e[3].max(oy)];
                    }
                }
                for &i in wall_bins.rows(*j0 as isize, j1 as isize) {
                    if let Some((c, _, _)) = cell_at(local(bx[i as usize])) {
                        walled[c - first] = true;
                        if kind[c - first] == AIR {
                            kind[c - first] = SOLID;
                        }
                    }
                }
            },
        );
        let (uf, vf) = (Lattice { w: nx + 1, h: ny }, Lattice { w: nx, h: ny + 1 });
        for a in &mut self.u {
            sized(a, uf.w * uf.h);
        }
        for a in &mut self.v {
            sized(a, vf.w * vf.h);
        }
        // u faces sit at (i, j + ½) in cell units, v faces at (i + ½, j);
        // a face row j gets the particles of cell rows j − 1 to j + 1.
        let [u, uw, su, suw] = &mut self.u;
        let [vv, vw, sv, svw] = &mut self.v;
        let vel = &*v;
        // Each lattice with its weights, whether it is the walls' and
        // whether it is the u faces'.
        let mut bands: Vec<_> = [
            (&mut *u, &mut *uw, &uf, false, true),
            (&mut *vv, &mut *vw, &vf, false, false),
            (&mut *su, &mut *suw, &uf, true, true),
            (&mut *sv, &mut *svw, &vf, true, false),
        ]
        .into_iter()
        .flat_map(|(a, w, lattice, wall, is_u)| {
            row_bands(a, lattice.w, rows)
                .zip(row_bands(w, lattice.w, rows))
                .map(move |((j0, a), (_, w))| (j0, a, w, lattice, wall, is_u))
        })
        .collect();
        par::for_each_item(&mut bands, |_, (j0, a, w, lattice, wall, is_u)| {
            let j0 = *j0;
            let j1 = j0 + a.len() / lattice.w;
            a.fill(0.0);
            w.fill(0.0);
            let (bins, pts, vels) = if *wall {
                (wall_bins, bx, bv)
            } else {
                (liquid_bins, x, vel)
            };
            for &i in bins.rows(j0 as isize - 1, j1 as isize + 1) {
                let (gx, gy) = local(pts[i as usize]);
                if !(gx.is_finite() && gy.is_finite()) || (*wall && !(gx > -1.0 && gy > -1.0)) {
                    continue;
                }
                let q = vels[i as usize];
                if *is_u {
                    lattice.splat(w, a, j0, gx, gy - 0.5, q.x);
                } else {
                    lattice.splat(w, a, j0, gx - 0.5, gy, q.y);
                }
            }
            for (a, &w) in a.iter_mut().zip(w.iter()) {
                if w > 0.0 {
                    *a /= w;
                }
            }
        });
        let (u, su, vv, sv) = (&*u, &*su, &*vv, &*sv);
        // The solid mask on sub-cells: solid where the nearest particle
        // within reach is a wall or body particle.
        let (mw, mh) = (FINE * nx, FINE * ny);
        let sub = FINE as Real;
        let radius = SOLID_RADIUS * spacing * inv * sub;
        // The squared distance, in sub-cells, of each sub-cell's centre to
        // its nearest wall particle and to its nearest liquid particle.
        // In bands of sub-cell rows, each over the particles of its cell
        // rows and the row each side (the reach is under a cell); a minimum,
        // so the same in any order.
        const { assert!(SOLID_RADIUS < COARSE_CELL && LIQUID_REACH < COARSE_CELL) };
        let nearest = |d2: &mut Vec<Real>,
                       bins: &Bins,
                       pts: &[Vec2],
                       keep: &(dyn Fn(Vec2) -> bool + Sync),
                       radius: Real| {
            sized(d2, mw * mh);
            let mut bands: Vec<_> = row_bands(d2, mw, FINE * rows).collect();
            par::for_each_item(&mut bands, |_, (lo, d2)| {
                d2.fill(Real::INFINITY);
                let (lo, hi) = (*lo, *lo + d2.len() / mw);
                for &i in bins.rows((lo / FINE) as isize - 1, hi.div_ceil(FINE) as isize + 1) {
                    let p = pts[i as usize];
                    if !keep(p) {
                        continue;
                    }
                    let (gx, gy) = local(p);
                    let (fx, fy) = (gx * sub, gy * sub);
                    if !(fx.is_finite() && fy.is_finite()) {
                        continue;
                    }
                    let (a0, a1) = (floor(fx - radius).max(0.0), floor(fx + radius));
                    let (b0, b1) = (floor(fy - radius).max(0.0), floor(fy + radius));
                    if a1 < 0.0 || b1 < 0.0 {
                        continue;
                    }
                    let (a1, b1) = ((a1 as usize).min(mw - 1), (b1 as usize).min(hi - 1));
                    for b in (b0 as usize).max(lo)..=b1 {
                        for a in a0 as usize..=a1 {
                            let (dx, dy) = (a as Real + 0.5 - fx, b as Real + 0.5 - fy);
                            let r2 = dx * dx + dy * dy;
                            let m = &mut d2[(b - lo) * mw + a];
                            if r2 <= radius * radius && r2 < *m {
                                *m = r2;
                            }
                        }
                    }
                }
            });
        };
        nearest(&mut self.wall_d2, wall_bins, bx, &|_| true, radius);
        // Only the liquid near walls or next to cells that are not liquid
        // matters (the distances are read where a wall particle is within
        // reach, in cells of wall particles and no liquid, and in cells with
        // no particle), so the rest is left out: all reach less than a cell.
        // Whether each cell and the eight around it are liquid with no wall
        // particle, decided once per cell rather than once per particle.
        let (kind, walled) = (&self.kind, &self.walled);
        sized(&mut self.interior, nx * ny);
        let mut bands: Vec<_> = row_bands(&mut self.interior, nx, rows).collect();
        par::for_each_item(&mut bands, |_, (j0, interior)| {
            interior.fill(false);
            for (r, row) in interior.chunks_mut(nx).enumerate() {
                let cj = *j0 + r;
                if cj == 0 || cj == ny - 1 {
                    continue;
                }
                for ci in 1..nx - 1 {
                    row[ci] = kind[cj * nx + ci] == LIQUID
                        && (cj - 1..=cj + 1).all(|j| {
                            (ci - 1..=ci + 1)
                                .all(|i| kind[j * nx + i] == LIQUID && !walled[j * nx + i])
                        });
                }
            }
        });
        let interior = &self.interior;
        let inside = |p: Vec2| cell_at(local(p)).is_some_and(|(c, _, _)| interior[c]);
        nearest(
            &mut self.liquid_d2,
            liquid_bins,
            x,
            &|p| !inside(p),
            LIQUID_REACH * spacing * inv * sub,
        );
        // A cell with no liquid particle inside the liquid (its four
        // neighbours liquid or solid, and part of it nearer the liquid than
        // any wall) is liquid: a hole in the lattice, or in the column of
        // liquid beside a wall, read as air (p = 0) let the liquid around
        // it fall in.
        for (ci, cj) in (1..ny - 1).flat_map(|j| (1..nx - 1).map(move |i| (i, j))) {
            let c = cj * nx + ci;
            if self.kind[c] == LIQUID {
                continue;
            }
            let enclosed = [c - 1, c + 1, c - nx, c + nx]
                .iter()
                .all(|&n| self.kind[n] != AIR);
            let wet = || {
                (0..FINE * FINE).any(|k| {
                    let m = (FINE * cj + k / FINE) * mw + FINE * ci + k % FINE;
                    self.liquid_d2[m] < self.wall_d2[m]
                })
            };
            if enclosed && wet() {
                self.kind[c] = LIQUID;
            }
        }
        let (wall_d2, liquid_d2) = (&self.wall_d2, &self.liquid_d2);
        let solid_at = |a: usize, b: usize| wall_d2[b * mw + a] < liquid_d2[b * mw + a];
        // Clear of every particle: air for certain.
        let clear_at = |a: usize, b: usize| {
            wall_d2[b * mw + a].is_infinite() && liquid_d2[b * mw + a].is_infinite()
        };
        let share = 1.0 / FINE as f64;
        let kind = &self.kind;
        // The sub-cell one further from the face than `c`, `step` away,
        // solid (or off the grid)?
        let solid_beyond = |c: (usize, usize), step: (isize, isize)| {
            let (a, b) = (c.0 as isize + step.0, c.1 as isize + step.1);
            a < 0
                || b < 0
                || a as usize >= mw
                || b as usize >= mh
                || solid_at(a as usize, b as usize)
        };
        // The open fraction of the face between cells `lo` and `hi`: of its
        // FINE sub-faces (sub-face `s` between sub-cells `sub(s)` = (lo's,
        // hi's), `step` from lo's to hi's), those with neither sub-cell
        // solid. Towards a cell of wall particles and no liquid a sub-face
        // is also closed across a slit: where that cell's sub-cell is within
        // reach of a particle and the one beyond it is solid. Such a slit,
        // under a spacing wide, is what the liquid's lattice leaves at a wall
        // off it; read as air (p = 0), it drew in the liquid beside it.
        // Elsewhere (beside a jet that has come away from a slot's side, or
        // above the liquid along a wall) such a sub-face is open to air:
        // with these closed too, liquid hung on the dam break's wall (H*
        // 0.13 above Martin & Moyce's at τ = 2.7) and the slot's jet kept
        // to its sides (C_d 0.778). Faces on the grid's edge are closed.
        let open_fraction =
            |lo: usize,
             hi: usize,
             step: (isize, isize),
             sub: &dyn Fn(usize) -> ((usize, usize), (usize, usize))| {
                let (kl, kh) = (kind[lo], kind[hi]);
                let open = (0..FINE)
                    .filter(|&s| {
                        let (l, h) = sub(s);
                        if solid_at(l.0, l.1) || solid_at(h.0, h.1) {
                            return false;
                        }
                        match (kl, kh) {
                            (LIQUID, SOLID) => clear_at(h.0, h.1) || !solid_beyond(h, step),
                            (SOLID, LIQUID) => {
                                clear_at(l.0, l.1) || !solid_beyond(l, (-step.0, -step.1))
                            }
                            _ => true,
                        }
                    })
                    .count();
                open as f64 * share
            };
        // Only faces beside a liquid cell are read (the flux and the
        // matrix of the liquid cells, and `change`, which gives the others
        // no change before it looks at the face): the rest stay closed.
        let wet_face = |lo: usize, hi: usize| kind[lo] == LIQUID || kind[hi] == LIQUID;
        sized(&mut self.open_u, uf.w * uf.h);
        sized(&mut self.open_v, vf.w * vf.h);
        let mut bands: Vec<_> = row_bands(&mut self.open_u, uf.w, rows)
            .map(|(j0, open)| (j0, open, true))
            .chain(row_bands(&mut self.open_v, vf.w, rows).map(|(j0, open)| (j0, open, false)))
            .collect();
        par::for_each_item(&mut bands, |_, (j0, open, is_u)| {
            open.fill(0.0);
            if *is_u {
                for (r, row) in open.chunks_mut(uf.w).enumerate() {
                    let j = *j0 + r;
                    for (i, face) in row.iter_mut().enumerate().take(nx).skip(1) {
                        let (lo, hi) = (j * nx + i - 1, j * nx + i);
                        if wet_face(lo, hi) {
                            *face = open_fraction(lo, hi, (1, 0), &|s| {
                                let b = FINE * j + s;
                                ((FINE * i - 1, b), (FINE * i, b))
                            });
                        }
                    }
                }
            } else {
                for (r, row) in open.chunks_mut(vf.w).enumerate() {
                    let j = *j0 + r;
                    if j == 0 || j == ny {
                        continue;
                    }
                    for (i, face) in row.iter_mut().enumerate() {
                        let (lo, hi) = ((j - 1) * nx + i, j * nx + i);
                        if wet_face(lo, hi) {
                            *face = open_fraction(lo, hi, (0, 1), &|s| {
                                let a = FINE * i + s;
                                ((a, FINE * j - 1), (a, FINE * j))
                            });
                        }
                    }
                }
            }
        });
        let (open_u, open_v) = (&self.open_u, &self.open_v);
        let kind = &self.kind;
        let k_at = |i: isize, j: isize| cells.at(i, j).map_or(SOLID, |c| kind[c]);
        // The flux the solve sees: the liquid's velocity over the open part
        // of the face, the wall's over the rest.
        let face_u = |i: isize, j: isize| {
            let f = j as usize * uf.w + i as usize;
            open_u[f] * u[f] + (1.0 - open_u[f]) * su[f]
        };
        let face_v = |i: isize, j: isize| {
            let f = j as usize * vf.w + i as usize;
            open_v[f] * vv[f] + (1.0 - open_v[f]) * sv[f]
        };
        // The open fraction of cell (i, j)'s face towards `side` (left,
        // right, down, up).
        let open_at = |i: isize, j: isize, side: usize| match side {
            0 => open_u[j as usize * uf.w + i as usize],
            1 => open_u[j as usize * uf.w + i as usize + 1],
            2 => open_v[j as usize * vf.w + i as usize],
            _ => open_v[(j as usize + 1) * vf.w + i as usize],
        };
        // Unknowns: the liquid cells, in cell order.
        self.unknown.clear();
        self.unknown.resize(nx * ny, u32::MAX);
        self.cells.clear();
        self.cell_ij.clear();
        for j in 0..ny {
            for i in 0..nx {
                let c = j * nx + i;
                if kind[c] == LIQUID {
                    self.unknown[c] = self.cells.len() as u32;
                    self.cells.push(c as u32);
                    self.cell_ij.push([i as u32, j as u32]);
                }
            }
        }
        let n = self.cells.len();
        // One more: the zero slot of a missing neighbour (`conjugate_gradients`).
        self.p.clear();
        self.p.resize(n + 1, 0.0);
        // A p = b, with (A p)_c = Σ over the faces to liquid cells of
        // f (p_c − p_n), and of f p_c/θ to the others (air beyond the
        // open part, the surface θ cells away), f the face's open
        // fraction, and b_c = −(ρ₀ Δ/dt) Σ_faces u·n, so that
        // (dt/(ρ₀Δ²)) A p = −∇·u and p is in pascals (Batty et al. 2007).
        let scale = -(rho0 as f64) * cell as f64 / dt as f64;
        let unknown = &self.unknown;
        let unknown_at = |i: isize, j: isize| cells.at(i, j).map_or(u32::MAX, |c| unknown[c]);
        let none = n as u32;
        // The free surface towards an air side: half a spacing beyond the
        // cell's outermost particle on that side, at θ cells from the
        // centre (the ghost-fluid condition of Gibou et al. 2002), θ at
        // least `MIN_THETA`.
        let half = 0.5 * spacing * inv;
        let extent = &self.extent;
        let theta = |c: usize, side: usize| -> f64 {
            ((extent[c][side] + half) as f64).clamp(MIN_THETA, 1.0)
        };
        let density = &self.density;
        // Each unknown's equation, in chunks of unknowns; every entry is
        // written below.
        for a in [&mut self.b, &mut self.diag] {
            sized(a, n);
        }
        sized(&mut self.theta, n);
        sized(&mut self.coupling, n);
        sized(&mut self.neighbours, n);
        let per = n.div_ceil(band_count).max(1);
        let mut chunks: Vec<_> = self
            .b
            .chunks_mut(per)
            .zip(self.diag.chunks_mut(per))
            .zip(self.theta.chunks_mut(per))
            .zip(self.coupling.chunks_mut(per))
            .zip(self.neighbours.chunks_mut(per))
            .collect();
        let (cell_of, cell_ij) = (&self.cells, &self.cell_ij);
        par::for_each_item(
            &mut chunks,
            |m, ((((b, diag), theta_out), coupling), neighbours)| {
                for r in 0..b.len() {
                    let k = m * per + r;
                    let (c, [i, j]) = (cell_of[k], cell_ij[k]);
                    let (i, j) = (i as isize, j as isize);
                    let mut flux =
                        face_u(i + 1, j) - face_u(i, j) + face_v(i, j + 1) - face_v(i, j);
                    // The volume correction: an interior cell whose particles are
                    // below rest density asks for a convergent flow, ∇·u =
                    // −β (1 − ρ̄/ρ₀ − tolerance)/dt (see [`VOLUME_RELAXATION`]).
                    let (sum, count) = density[c as usize];
                    if count > 0 {
                        let deficit = 1.0 - sum / (count as f64 * rho0 as f64) - VOLUME_TOLERANCE;
                        let interior =
                            || (-1..=1).all(|dj| (-1..=1).all(|di| k_at(i + di, j + dj) != AIR));
                        if deficit > 0.0 && interior() {
                            flux += VOLUME_RELAXATION * deficit * cell as f64 / dt as f64;
                        }
                    }
                    let sides = [(i - 1, j), (i + 1, j), (i, j - 1), (i, j + 1)];
                    let mut th = [1.0; 4];
                    let mut w = [0.0; 4];
                    let mut nb = [none; 4];
                    let mut dg = 0.0;
                    for (side, &(a, b)) in sides.iter().enumerate() {
                        let f = open_at(i, j, side);
                        if f == 0.0 {
                            continue;
                        }
                        if k_at(a, b) == LIQUID {
                            dg += f;
                            w[side] = f;
                            nb[side] = unknown_at(a, b);
                        } else {
                            th[side] = theta(c as usize, side);
                            dg += f / th[side];
                        }
                    }
                    (theta_out[r], coupling[r], neighbours[r]) = (th, w, nb);
                    diag[r] = dg;
                    b[r] = if dg == 0.0 { 0.0 } else { scale * flux };
                }
            },
        );
        // Start from the last projection's pressure, cell by cell.
        let (lnx, lny, lox, loy) = self.last_grid;
        for (k, &[i, j]) in self.cell_ij.iter().enumerate() {
            let gi = i as i64 + self.offset.0 - lox;
            let gj = j as i64 + self.offset.1 - loy;
            if gi >= 0 && gj >= 0 && (gi as usize) < lnx && (gj as usize) < lny {
                self.p[k] = self.last[gj as usize * lnx + gi as usize];
            }
        }
        let iterations = conjugate_gradients(
            &self.neighbours,
            &self.coupling,
            &self.diag,
            &self.b,
            &mut self.p,
            [
                &mut self.r,
                &mut self.z,
                &mut self.d,
                &mut self.q,
                &mut self.precon,
            ],
        );
        // Cell pressures, kept for the next projection.
        self.last.clear();
        self.last.resize(nx * ny, 0.0);
        for (k, &c) in self.cells.iter().enumerate() {
            self.last[c as usize] = self.p[k];
        }
        self.last_grid = (nx, ny, self.offset.0, self.offset.1);
        let pc = &self.last;
        let p_at = |i: isize, j: isize| cells.at(i, j).map_or(0.0, |c| pc[c]);
        // Face changes: −(dt/ρ₀)∇p between liquid and liquid or air; to
        // the wall's velocity at the faces of solid cells next to liquid.
        let g = -(dt as f64) / (rho0 as f64 * cell as f64);
        // θ of the surface between liquid cell `c` (side `side`) and air.
        let (unknown, thetas) = (&self.unknown, &self.theta);
        let surface =
            |c: Option<usize>, side: usize| c.map_or(1.0, |c| thetas[unknown[c] as usize][side]);
        // The change of the face between cells `lo` and `hi` (left and
        // right, or below and above), whose sides towards each other are
        // `lo_side` and `hi_side`, with open fraction `open`, wall velocity
        // `wall` and splatted velocity `own`; and whether it has one (a
        // liquid cell beside it). A closed face takes the wall's velocity;
        // an open one the pressure's change, towards air over θ.
        let change = |lo: (isize, isize),
                      hi: (isize, isize),
                      (lo_side, hi_side): (usize, usize),
                      open: f64,
                      wall: f64,
                      own: f64| {
            let (a, b) = (k_at(lo.0, lo.1), k_at(hi.0, hi.1));
            let dp = || p_at(hi.0, hi.1) - p_at(lo.0, lo.1);
            let du = if a != LIQUID && b != LIQUID {
                0.0
            } else if open == 0.0 {
                wall - own
            } else if a != LIQUID {
                g * dp() / surface(cells.at(hi.0, hi.1), hi_side)
            } else if b != LIQUID {
                g * dp() / surface(cells.at(lo.0, lo.1), lo_side)
            } else {
                g * dp()
            };
            (du, a == LIQUID || b == LIQUID)
        };
        for (d, valid, len) in [
            (&mut self.du, &mut self.du_valid, uf.w * uf.h),
            (&mut self.dv, &mut self.dv_valid, vf.w * vf.h),
        ] {
            // Every face is written below.
            sized(d, len);
            sized(valid, len);
        }
        let mut bands: Vec<_> = row_bands(&mut self.du, uf.w, rows)
            .zip(row_bands(&mut self.du_valid, uf.w, rows))
            .map(|((j0, d), (_, valid))| (j0, d, valid, true))
            .chain(
                row_bands(&mut self.dv, vf.w, rows)
                    .zip(row_bands(&mut self.dv_valid, vf.w, rows))
                    .map(|((j0, d), (_, valid))| (j0, d, valid, false)),
            )
            .collect();
        par::for_each_item(&mut bands, |_, (j0, d, valid, is_u)| {
            let w = if *is_u { uf.w } else { vf.w };
            for r in 0..d.len() / w {
                let j = (*j0 + r) as isize;
                for i in 0..w as isize {
                    let (f, at) = (j as usize * w + i as usize, r * w + i as usize);
                    (d[at], valid[at]) = if *is_u {
                        change((i - 1, j), (i, j), (1, 0), open_u[f], su[f], u[f])
                    } else {
                        change((i, j - 1), (i, j), (3, 2), open_v[f], sv[f], vv[f])
                    };
                }
            }
        });
        // Each unknown's pressure slope towards each side, as (a, d): the
        // change over a whole cell is a/d, so that a particle o cells
        // from the centre reads (a·|o|)/d: to the neighbour's value
        // (liquid: p_n − p, 1), to 0 at the surface θ cells away (air
        // beyond an open face: −p, θ), flat (a closed face: 0, 1).
        self.slopes.clear();
        self.slopes.resize(n, [(0.0, 0.0); 4]);
        let (cell_of, cell_ij) = (&self.cells, &self.cell_ij);
        par::map(&mut self.slopes, |k| {
            let (c, [i, j]) = (cell_of[k], cell_ij[k]);
            let (i, j, c) = (i as isize, j as isize, c as usize);
            let p0 = pc[c];
            let side = |s: usize, (a, b): (isize, isize)| {
                if open_at(i, j, s) == 0.0 {
                    (0.0, 1.0)
                } else if k_at(a, b) == LIQUID {
                    (p_at(a, b) - p0, 1.0)
                } else {
                    (-p0, thetas[k][s])
                }
            };
            [
                side(0, (i - 1, j)),
                side(1, (i + 1, j)),
                side(2, (i, j - 1)),
                side(3, (i, j + 1)),
            ]
        });
        let (slopes, du, dv) = (&self.slopes, &self.du, &self.dv);
        let (du_valid, dv_valid) = (&self.du_valid, &self.dv_valid);
        par::update2(v, pressure, |i, vel, out| {
            let (gx, gy) = local(x[i]);
            let Some((own, ci, cj)) = cell_at((gx, gy)) else {
                return;
            };
            vel.x += uf.sample(du, du_valid, gx, gy - 0.5) as Real;
            vel.y += vf.sample(dv, dv_valid, gx - 0.5, gy) as Real;
            // The pressure: the own cell's, linear towards the neighbour on
            // the particle's side along each axis: to the neighbour's value
            // (liquid), to 0 at the surface θ cells away (air beyond an
            // open face), flat (a closed face, ∂p/∂n = 0). Exact for a
            // linear field such as ρ₀g(H − y).
            if kind[own] != LIQUID {
                return;
            }
            let k = unknown[own] as usize;
            let p0 = pc[own];
            let (ox, oy) = (
                (gx - (ci as Real + 0.5)) as f64,
                (gy - (cj as Real + 0.5)) as f64,
            );
            let [(al, dl), (ar, dr), (ad, dd), (au, du)] = slopes[k];
            let slope = |o: f64, (a, d): (f64, f64)| {
                let s = a * o.abs();
                if d == 1.0 {
                    s
                } else {
                    s / d
                }
            };
            let sx = if ox < 0.0 {
                slope(ox, (al, dl))
            } else {
                slope(ox, (ar, dr))
            };
            let sy = if oy < 0.0 {
                slope(oy, (ad, dd))
            } else {
                slope(oy, (au, du))
            };
            let s = p0 + sx + sy;
            *out = s.max(0.0) as Real;
        });
        iterations
    }

    /// Bytes held.
    pub fn bytes(&self) -> usize {
        let f64s = self
            .u
            .iter()
            .chain(&self.v)
            .map(Vec::capacity)
            .sum::<usize>()
            + [
                &self.b,
                &self.p,
                &self.r,
                &self.z,
                &self.d,
                &self.q,
                &self.diag,
                &self.precon,
                &self.last,
            ]
            .iter()
            .map(|a| a.capacity())
            .sum::<usize>()
            + self.du.capacity()
            + self.dv.capacity()
            + self.open_u.capacity()
            + self.open_v.capacity()
            + 4 * self.coupling.capacity();
        8 * f64s
            + self.kind.capacity()
            + 4 * (self.unknown.capacity() + self.cells.capacity())
            + 8 * self.cell_ij.capacity()
            + 16 * self.neighbours.capacity()
            + 16 * self.extent.capacity()
            + 32 * self.theta.capacity()
            + 64 * self.slopes.capacity()
            + self.du_valid.capacity()
            + self.dv_valid.capacity()
            + self.walled.capacity()
            + self.interior.capacity()
            + 4 * (self.wall_d2.capacity() + self.liquid_d2.capacity())
            + 16 * self.density.capacity()
            + self.liquid_bins.bytes()
            + self.wall_bins.bytes()
            + 32 * self.boxes.capacity()
    }
}

/// Conjugate gradients preconditioned by MIC(0) on A p = b (A given by each
/// unknown's `diag`, its `neighbours` (left, right, down, up) and the
/// off-diagonal entries −`w` towards them), from the `p` given, to
/// [`TOLERANCE`] or [`MAX_ITERATIONS`], with scratch r, z, d, q and the
/// factor. Returns the iterations.
///
/// A missing neighbour is the slot `n` (the unknowns' count), with w = 0:
/// every vector has that one more entry, held at 0, so the loops have no
/// branch per neighbour (0·0 changes no sum).
fn conjugate_gradients(
    nb: &[[u32; 4]],
    w: &[[f64; 4]],
    diag: &[f64],
    b: &[f64],
    p: &mut [f64],
    [r, z, d, q, precon]: [&mut Vec<f64>; 5],
) -> u32 {
    let n = diag.len();
    debug_assert!(p.len() == n + 1 && p[n] == 0.0);
    for a in [&mut *r, &mut *z, &mut *d, &mut *q] {
        a.clear();
        a.resize(n + 1, 0.0);
    }
    // A·s into `out`, and s·(A s) (summed in unknown order).
    let apply = |s: &[f64], out: &mut [f64]| {
        let mut sq = -0.0;
        for k in 0..n {
            let [l, rt, dn, up] = nb[k];
            let [wl, wr, wd, wu] = w[k];
            let sk = s[k];
            let a = diag[k] * sk
                - wl * s[l as usize]
                - wr * s[rt as usize]
                - wd * s[dn as usize]
                - wu * s[up as usize];
            out[k] = a;
            sq += sk * a;
        }
        sq
    };
    let dot = |a: &[f64], b: &[f64]| a[..n].iter().zip(&b[..n]).map(|(x, y)| x * y).sum::<f64>();
    // The modified incomplete Cholesky factor MIC(0) (Bridson 2015, §5.3,
    // τ = 0.97, σ = 0.25), over the unknowns in cell order (left and down
    // neighbours come first). A cell walled in on four sides has diagonal 0
    // and no equation (its right-hand side is 0).
    const TAU: f64 = 0.97;
    const SIGMA: f64 = 0.25;
    let none = n as u32;
    precon.clear();
    precon.resize(n + 1, 0.0);
    for k in 0..n {
        if diag[k] == 0.0 {
            continue;
        }
        let [l, _, dn, _] = nb[k];
        let mut e = diag[k];
        if l != none {
            // The left neighbour's couplings to its right (this unknown)
            // and up.
            let (pl, [_, r, _, u]) = (precon[l as usize], w[l as usize]);
            e -= (r * pl) * (r * pl) + TAU * r * u * pl * pl;
        }
        if dn != none {
            let (pd, [_, r, _, u]) = (precon[dn as usize], w[dn as usize]);
            e -= (u * pd) * (u * pd) + TAU * u * r * pd * pd;
        }
        if e < SIGMA * diag[k] {
            e = diag[k];
        }
        precon[k] = 1.0 / e.sqrt();
    }
    // z = M⁻¹ r: forward, L q = r (into z), then backward, Lᵀ z = q;
    // returns r·z.
    let precondition = |r: &[f64], z: &mut [f64]| {
        for k in 0..n {
            let [l, _, dn, _] = nb[k];
            let mut t = r[k];
            if l != none {
                t += w[l as usize][1] * precon[l as usize] * z[l as usize];
            }
            if dn != none {
                t += w[dn as usize][3] * precon[dn as usize] * z[dn as usize];
            }
            z[k] = t * precon[k];
        }
        for k in (0..n).rev() {
            let [_, rt, _, up] = nb[k];
            let [_, wr, _, wu] = w[k];
            let mut t = z[k];
            if rt != none {
                t += wr * precon[k] * z[rt as usize];
            }
            if up != none {
                t += wu * precon[k] * z[up as usize];
            }
            z[k] = t * precon[k];
        }
        dot(r, z)
    };
    apply(p, q);
    for k in 0..n {
        r[k] = b[k] - q[k];
    }
    let stop = TOLERANCE * dot(b, b).sqrt();
    let mut iterations = 0;
    if dot(r, r).sqrt() <= stop {
        return 0;
    }
    let mut rz = precondition(r, z);
    d.copy_from_slice(z);
    while iterations < MAX_ITERATIONS {
        let dq = apply(d, q);
        if dq <= 0.0 || rz <= 0.0 {
            break;
        }
        let alpha = rz / dq;
        let mut rr = -0.0;
        for k in 0..n {
            p[k] += alpha * d[k];
            r[k] -= alpha * q[k];
            rr += r[k] * r[k];
        }
        iterations += 1;
        if rr.sqrt() <= stop {
            break;
        }
        let rz1 = precondition(r, z);
        let beta = rz1 / rz;
        rz = rz1;
        for k in 0..n {
            d[k] = z[k] + beta * d[k];
        }
    }
    iterations
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The written-out floor is `f32::floor` over grid coordinates:
    /// integers, fractions either side of them and tiny negatives.
    #[test]
    fn floor_is_the_standard_floor() {
        let mut xs = vec![
            0.0, -0.0, -1e-7, 1e-7, -0.5, 0.5, -1.0, 1.0, 4095.999, -4095.999,
        ];
        for k in -5000..5000 {
            let b = k as Real * 0.37;
            xs.extend([b, b - 1e-3, b + 1e-3, k as Real, k as Real - 1e-4]);
        }
        for x in xs {
            assert_eq!(floor(x), x.floor(), "floor({x})");
        }
        assert_eq!(floor(Real::NAN), 0.0);
    }

    /// Rest density for every particle of `x`, kg/m².
    fn rest(x: &[Vec2]) -> Vec<Real> {
        vec![1000.0; x.len()]
    }

    /// A tank of liquid at rest whose velocities have just taken a substep
    /// of gravity, v* = −g dt: the projection's pressure is hydrostatic,
    /// ρ₀ g (H − y), and it takes the fall back out, v = 0.
    /// A w × h block of liquid on a lattice of spacing dx from the origin,
    /// less the points `keep` refuses, and walls of three layers below its
    /// floor and beside its sides, the right wall's `right` spacings off the
    /// lattice.
    fn tank(
        dx: Real,
        w: Real,
        h: Real,
        right: Real,
        keep: impl Fn(Vec2) -> bool,
    ) -> (Vec<Vec2>, Vec<Vec2>) {
        let mut x = Vec::new();
        for j in 0..(h / dx).round() as usize {
            for i in 0..(w / dx).round() as usize {
                let q = Vec2::new((i as Real + 0.5) * dx, (j as Real + 0.5) * dx);
                if keep(q) {
                    x.push(q);
                }
            }
        }
        let mut bx = Vec::new();
        for l in 0..3 {
            let o = (l as Real + 0.5) * dx;
            for i in 0..((w + 0.06) / dx).round() as usize {
                bx.push(Vec2::new(-0.03 + (i as Real + 0.5) * dx, -o));
            }
            for j in 0..((h + 0.2) / dx).round() as usize {
                let y = (j as Real + 0.5) * dx;
                bx.push(Vec2::new(-o, y));
                bx.push(Vec2::new(w + o + right * dx, y));
            }
        }
        (x, bx)
    }

    #[test]
    fn a_tank_at_rest_gets_hydrostatic_pressure_and_stays_at_rest() {
        let (dx, w, h, g, dt, rho0): (Real, Real, Real, Real, Real, Real) =
            (0.01, 0.4, 0.6, 9.81, 1.0 / 120.0, 1000.0);
        let (x, bx) = tank(dx, w, h, 0.0, |_| true);
        let bv = vec![Vec2::ZERO; bx.len()];
        let rho = rest(&x);
        let project = |c: &mut CoarseProjection, v: &mut [Vec2], p: &mut Vec<Real>, domain| {
            c.project(&x, v, &rho, &bx, &bv, rho0, dt, dx, domain, p)
        };
        // The surface at a cell face, and a quarter and half a cell into
        // one: the ghost-fluid condition puts it half a spacing above the
        // top particles in every case.
        for shift in [0.0, 0.25, 0.5] {
            let mut c = CoarseProjection::default();
            let mut p = Vec::new();
            let lo = Vec2::new(-0.1, -0.1 - shift * 2.0 * dx);
            let domain = (lo, Vec2::new(w + 0.1, h + 0.3));
            let mut v = vec![Vec2::new(0.0, -g * dt); x.len()];
            let it = project(&mut c, &mut v, &mut p, domain);
            let worst = x
                .iter()
                .zip(&p)
                .map(|(q, &pi)| (pi - rho0 * g * (h - q.y)).abs() / (rho0 * g * h))
                .fold(0.0, Real::max);
            assert!(
                worst < 0.01,
                "shift {shift}: pressure off by {worst} of ρ₀gH ({it} iterations)"
            );
            let fastest = v.iter().map(|v| v.length()).fold(0.0, Real::max);
            assert!(
                fastest < 1e-3 * g * dt,
                "shift {shift}: fastest particle {fastest} m/s after"
            );
            // The next projection starts from this pressure and has little
            // left to do.
            let mut v = vec![Vec2::new(0.0, -g * dt); x.len()];
            let again = project(&mut c, &mut v, &mut p, domain);
            assert!(
                again < it / 4,
                "{again} iterations from the last pressure, {it} from 0"
            );
        }
    }

    /// A tank whose lattice has a hole as large as a cell (four particles
    /// missing in its middle) and whose right wall is off the lattice by
    /// 0.3 spacings: the empty cell counts as liquid, not air (p = 0), and
    /// the wall's surface lies within its cell, so the pressure is still
    /// hydrostatic and the liquid stays at rest.
    #[test]
    fn a_hole_in_the_liquid_and_a_wall_off_the_lattice_change_nothing() {
        let (dx, w, h, g, dt, rho0): (Real, Real, Real, Real, Real, Real) =
            (0.01, 0.4, 0.6, 9.81, 1.0 / 120.0, 1000.0);
        // The hole is one cell of the grid from (−0.1, −0.1).
        let hole = |q: Vec2| (q.x - 0.19).abs() < dx && (q.y - 0.29).abs() < dx;
        let (x, bx) = tank(dx, w, h, 0.3, |q| !hole(q));
        assert_eq!(x.len(), 40 * 60 - 4);
        let bv = vec![Vec2::ZERO; bx.len()];
        let mut c = CoarseProjection::default();
        let mut p = Vec::new();
        let domain = (Vec2::new(-0.1, -0.1), Vec2::new(w + 0.1, h + 0.3));
        let mut v = vec![Vec2::new(0.0, -g * dt); x.len()];
        c.project(
            &x,
            &mut v,
            &rest(&x),
            &bx,
            &bv,
            rho0,
            dt,
            dx,
            domain,
            &mut p,
        );
        let worst = x
            .iter()
            .zip(&p)
            .map(|(q, &pi)| (pi - rho0 * g * (h - q.y)).abs() / (rho0 * g * h))
            .fold(0.0, Real::max);
        assert!(worst < 0.01, "pressure off by {worst} of ρ₀gH");
        let fastest = v.iter().map(|v| v.length()).fold(0.0, Real::max);
        assert!(
            fastest < 1e-3 * g * dt,
            "fastest particle {fastest} m/s after"
        );
    }

    /// A tank at rest whose particles are 10 % below rest density, gravity
    /// off: the volume correction draws the liquid together (v points
    /// inwards on average); at rest density nothing moves (the tests
    /// above).
    #[test]
    fn an_expanded_liquid_is_drawn_together() {
        let (dx, w, h, dt, rho0): (Real, Real, Real, Real, Real) =
            (0.01, 0.4, 0.6, 1.0 / 120.0, 1000.0);
        let (x, bx) = tank(dx, w, h, 0.0, |_| true);
        let bv = vec![Vec2::ZERO; bx.len()];
        let mut c = CoarseProjection::default();
        let mut p = Vec::new();
        let domain = (Vec2::new(-0.1, -0.1), Vec2::new(w + 0.1, h + 0.3));
        let mut v = vec![Vec2::ZERO; x.len()];
        let rho = vec![0.9 * rho0; x.len()];
        c.project(&x, &mut v, &rho, &bx, &bv, rho0, dt, dx, domain, &mut p);
        let centre = x.iter().fold(Vec2::ZERO, |a, &q| a + q) * (1.0 / x.len() as Real);
        let inward: Real = x.iter().zip(&v).map(|(&q, &u)| -u.dot(q - centre)).sum();
        assert!(inward > 0.0, "Σ −v·(x − centre) = {inward}");
        // About ½·(10 % − 1 %)/dt of convergence over the interior: the
        // liquid's top comes down, not up.
        let top: Vec<_> = x
            .iter()
            .zip(&v)
            .filter(|(q, _)| q.y > h - 0.1)
            .map(|(_, u)| u.y)
            .collect();
        let mean = top.iter().sum::<Real>() / top.len() as Real;
        assert!(
            mean < 0.0,
            "the top layers' mean vertical velocity {mean} m/s"
        );
    }

    /// Nothing to project: no particles, or particles at NaN.
    #[test]
    fn no_liquid_or_nan_positions_change_nothing() {
        let mut c = CoarseProjection::default();
        let mut p = vec![1.0];
        let domain = (Vec2::ZERO, Vec2::ONE);
        let mut project = |x: &[Vec2], v: &mut [Vec2], rho: &[Real], p: &mut Vec<Real>| {
            c.project(x, v, rho, &[], &[], 1000.0, 0.01, 0.01, domain, p)
        };
        assert_eq!(project(&[], &mut [], &[], &mut p), 0);
        assert!(p.is_empty());
        let x = [Vec2::new(Real::NAN, 0.5)];
        let mut v = [Vec2::new(0.0, -0.1)];
        project(&x, &mut v, &[1000.0], &mut p);
        assert_eq!(v[0], Vec2::new(0.0, -0.1));
        assert_eq!(p, vec![0.0]);
    }
}
