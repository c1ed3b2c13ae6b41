//! Neighbour lists, rebuilt once per substep: the one neighbour search.
//!
//! Fluid particles are sorted into grid-cell order (counting sort, in
//! `grid`), then one walk over the cells near each particle builds, chunk by
//! chunk in parallel, compressed (CSR) lists of its fluid and wall
//! neighbours: each neighbour's index and the kernel gradient ∇ᵢW(xᵢ − xⱼ)
//! as separate x and y arrays. The same walk sums what every solver needs
//! at the new positions: the density ρᵢ and the DFSPH factor's denominator.
//! Positions do not change inside a substep, so every later pass (forces,
//! solver iterations) reads gradients from the lists instead of computing
//! kernels again.
//!
//! Each particle's list is padded to a multiple of [`LANES`] entries with
//! zero gradients (fluid: the particle itself; walls: its first wall
//! neighbour), so the loops over it run whole 4-wide vectors: a padded entry
//! adds exactly zero to every gradient-weighted sum. [`NeighbourList::of`]
//! yields only the real entries.
//!
//! The lists of wall particles (`WallList`), the transpose of the
//! fluid–wall pairs with Shepard weights, carry the fluid's pressure to the
//! walls (Adami et al. 2012) without a grid search per solver iteration, and
//! only for the wall particles that have fluid near them.

use crate::grid::{Grid, RowRanges};
use crate::kernel::{KernelKind, SmoothingKernel};
use crate::math::{Real, Vec2};
use crate::par::{self, Scatter};
use crate::simd::{first_lanes, gather, gather2, hsum, indices, load2, store, Offsets, F4, LANES};

pub(crate) use crate::simd::at;

/// Compressed neighbour lists of one kind (fluid–fluid or fluid–wall).
#[derive(Clone, Debug, Default)]
pub struct NeighbourList {
    /// Particle i's entries are `start[i]..end[i]`: its `len[i]` real
    /// entries, then padding up to a multiple of [`LANES`]. Each work unit
    /// of the build writes its particles' lists into its own region of the
    /// arrays, so there may be unused slots between the last particle of
    /// one unit and the first of the next.
    pub start: Vec<u32>,
    /// The end of particle i's entries, padding included.
    pub end: Vec<u32>,
    /// Particle i's real neighbours: the first `len[i]` entries.
    pub len: Vec<u32>,
    /// Index of the neighbour (fluid or boundary particle).
    pub index: Vec<u32>,
    /// ∇ᵢW(xᵢ − xⱼ), x component, 1/m³.
    pub gx: Vec<Real>,
    /// ∇ᵢW(xᵢ − xⱼ), y component, 1/m³.
    pub gy: Vec<Real>,
    /// W(|xᵢ − xⱼ|), 1/m² (kept for the wall list only).
    pub w: Vec<Real>,
}

impl NeighbourList {
    /// Particle i's entries, padding included (for the vector loops).
    #[inline(always)]
    pub fn padded(&self, i: usize) -> core::ops::Range<usize> {
        self.start[i] as usize..self.end[i] as usize
    }
    /// Particle i's real entries.
    #[inline(always)]
    pub fn range(&self, i: usize) -> core::ops::Range<usize> {
        let s = self.start[i] as usize;
        s..s + self.len[i] as usize
    }
    /// The gradient of entry `e`.
    #[inline(always)]
    pub fn grad(&self, e: usize) -> Vec2 {
        Vec2::new(self.gx[e], self.gy[e])
    }
    /// Iterate `(j, ∇W_ij)` over particle i's real neighbours.
    #[inline(always)]
    pub fn of(&self, i: usize) -> impl Iterator<Item = (usize, Vec2)> + '_ {
        self.range(i)
            .map(move |e| (self.index[e] as usize, self.grad(e)))
    }
    /// Real entries, padding left out (pairs of the lists).
    pub fn pairs(&self) -> usize {
        self.len.iter().map(|&l| l as usize).sum()
    }
    /// Entries including padding (what the vector loops visit).
    pub fn entries(&self) -> usize {
        self.start
            .iter()
            .zip(&self.end)
            .map(|(&s, &e)| (e - s) as usize)
            .sum()
    }
    /// Slots of the per-entry arrays (entries, padding and the unused
    /// slots between work units): the length an array indexed like
    /// `index` needs.
    pub fn slots(&self) -> usize {
        self.index.len()
    }
    /// End of the last particle's entries.
    fn last_end(&self) -> u32 {
        self.end.last().copied().unwrap_or(0)
    }
    fn bytes(&self) -> usize {
        (self.start.capacity()
            + self.end.capacity()
            + self.len.capacity()
            + self.index.capacity()
            + self.gx.capacity()
            + self.gy.capacity()
            + self.w.capacity())
            * 4
    }
}

/// For every wall particle b, the fluid particles f near it with the
/// Shepard weights W_bf / Σ_f W_bf: a wall value extrapolated from the
/// fluid is Σ_f weight·value_f. Wall particles with no fluid near them
/// (dry walls) have empty lists.
#[derive(Clone, Debug, Default)]
pub struct WallList {
    /// Wall particle b's entries are `start[b]..start[b+1]`.
    pub start: Vec<u32>,
    /// The fluid particle of each entry.
    pub fluid: Vec<u32>,
    /// Its Shepard weight.
    pub weight: Vec<Real>,
    /// Wall particles with at least one fluid neighbour.
    pub wet: Vec<u32>,
    /// Each band's wet wall particles (scratch of `build`).
    wet_bands: Vec<Vec<u32>>,
}

impl WallList {
    /// Wall particle b's entries.
    #[inline(always)]
    pub fn range(&self, b: usize) -> core::ops::Range<usize> {
        self.start[b] as usize..self.start[b + 1] as usize
    }

    /// The transpose of `bl` (fluid → wall) for `n_walls` wall particles,
    /// in fluid order within each wall particle's list: a stable sort of
    /// the entries by wall particle, in parallel over bands of wall
    /// particles ([`par::sort_by_key_in_bands`]), so the lists, and every
    /// sum over them, are the same for any thread count.
    fn build(&mut self, bl: &NeighbourList, n_walls: usize) {
        self.build_in_bands(bl, n_walls, par::threads());
    }

    fn build_in_bands(&mut self, bl: &NeighbourList, n_walls: usize, bands: usize) {
        let n_bands = bands.clamp(1, n_walls.max(1));
        self.start.clear();
        self.start.resize(n_walls + 1, 0);
        // Every entry names a wall particle below `n_walls`: all are placed.
        let total = bl.pairs();
        self.fluid.resize(total, 0);
        self.weight.resize(total, 0.0);
        let (fluid, weight) = (
            Scatter::new(&mut self.fluid),
            Scatter::new(&mut self.weight),
        );
        par::sort_by_key_in_bands(
            &WallEntries(bl),
            &mut self.start[..n_walls],
            n_bands,
            // SAFETY: each slot is placed once, by the band that owns it.
            |slot, (i, e)| unsafe {
                fluid.write(slot, i);
                weight.write(slot, bl.w[e]);
            },
        );
        self.start[n_walls] = total as u32;
        // Shepard weights and the wet list, per band of wall particles
        // (their entries are contiguous), the bands' wet lists joined in
        // order.
        let start = &self.start;
        self.wet_bands.resize_with(n_bands, Vec::new);
        let mut pieces: Vec<(usize, usize, &mut [Real], &mut Vec<u32>)> =
            Vec::with_capacity(n_bands);
        let mut rest = &mut self.weight[..];
        let bounds = par::band_bounds(n_walls, n_bands);
        for (wet, (lo, hi)) in self.wet_bands[..n_bands].iter_mut().zip(bounds) {
            let len = (start[hi] - start[lo]) as usize;
            let (piece, tail) = rest.split_at_mut(len);
            wet.clear();
            pieces.push((lo, hi, piece, wet));
            rest = tail;
        }
        par::for_each_item(&mut pieces, |_, (lo, hi, weight, wet)| {
            let base = start[*lo] as usize;
            for b in *lo..*hi {
                let r = start[b] as usize - base..start[b + 1] as usize - base;
                let sum: Real = weight[r.clone()].iter().sum();
                // A listed pair may have W = 0: r² < R² with r/h rounded up to
                // 2 (the cubic spline's edge). A wall particle whose only fluid
                // neighbours are such pairs stays dry: its weights 1/0 would be
                // NaN, and they made a particle's velocity NaN in a corner.
                if sum <= 0.0 {
                    weight[r].iter_mut().for_each(|w| *w = 0.0);
                    continue;
                }
                wet.push(b as u32);
                let inv = 1.0 / sum;
                weight[r].iter_mut().for_each(|w| *w *= inv);
            }
        });
        self.wet.clear();
        for p in &pieces {
            self.wet.extend_from_slice(p.3);
        }
    }

    fn bytes(&self) -> usize {
        (self.start.capacity()
            + self.fluid.capacity()
            + self.weight.capacity()
            + self.wet.capacity()
            + self.wet_bands.iter().map(|w| w.capacity()).sum::<usize>())
            * 4
    }
}

/// The fluid–wall entries as the items of the wall lists' sort: keyed
/// by wall particle, carrying (fluid particle, entry).
struct WallEntries<'a>(&'a NeighbourList);

impl par::Keyed for WallEntries<'_> {
    type Item = (u32, usize);
    #[inline(always)]
    fn each(&self, reverse: bool, mut f: impl FnMut(u32, (u32, usize))) {
        let l = self.0;
        let mut visit = |i: usize| {
            let r = l.range(i);
            let mut one = |e: usize| f(l.index[e], (i as u32, e));
            if reverse {
                r.rev().for_each(&mut one);
            } else {
                r.for_each(&mut one);
            }
        };
        if reverse {
            (0..l.len.len()).rev().for_each(&mut visit);
        } else {
            (0..l.len.len()).for_each(&mut visit);
        }
    }
}

/// Particles per work unit of the neighbour search and of the solver
/// passes that reduce across particles: fixed, so results do not depend on
/// the thread count.
pub const CHUNK: usize = 1024;

/// Free slots a work unit's region keeps beyond its lists of the last
/// build, besides an eighth more (see [`Neighbourhood::build`]): room for
/// one particle's candidates, several times over.
const REGION_MARGIN: usize = 64 * LANES;

/// One work unit's region of one kind of lists (fluid or wall): the slots
/// `base..base + index.len()` of the list arrays, and its particles' starts
/// and lengths.
struct Region<'a> {
    base: usize,
    index: &'a mut [u32],
    gx: &'a mut [Real],
    gy: &'a mut [Real],
    /// Kernel values (wall lists only; empty for the fluid's).
    w: &'a mut [Real],
    start: &'a mut [u32],
    end: &'a mut [u32],
    len: &'a mut [u32],
    /// Slots used so far, from the region's first.
    used: usize,
}

impl<'a> Region<'a> {
    /// `l`'s arrays cut into the regions of the work units, `caps[c]`
    /// slots each, and its particles' starts and lengths into units of
    /// [`CHUNK`].
    fn split(l: &'a mut NeighbourList, caps: &[usize], with_w: bool) -> Vec<Region<'a>> {
        /// The first `n` elements of `s`, which keeps the rest.
        fn cut<'b, T>(s: &mut &'b mut [T], n: usize) -> &'b mut [T] {
            let (head, tail) = core::mem::take(s).split_at_mut(n);
            *s = tail;
            head
        }
        let (mut index, mut gx, mut gy) = (&mut l.index[..], &mut l.gx[..], &mut l.gy[..]);
        let mut w = &mut l.w[..];
        let (mut start, mut end) = (&mut l.start[..], &mut l.end[..]);
        let mut len = &mut l.len[..];
        let mut base = 0;
        let mut out = Vec::with_capacity(caps.len());
        for &cap in caps {
            let m = CHUNK.min(len.len());
            out.push(Region {
                base,
                index: cut(&mut index, cap),
                gx: cut(&mut gx, cap),
                gy: cut(&mut gy, cap),
                w: cut(&mut w, if with_w { cap } else { 0 }),
                start: cut(&mut start, m),
                end: cut(&mut end, m),
                len: cut(&mut len, m),
                used: 0,
            });
            base += cap;
        }
        out
    }
}

/// A work unit of the build: its regions of the fluid and wall lists, its
/// particles' densities and factor denominators, and whether its regions
/// held its lists.
struct Unit<'a> {
    fluid: Region<'a>,
    walls: Region<'a>,
    rho: &'a mut [Real],
    den: &'a mut [Real],
    rate: &'a mut [Real],
    ok: bool,
}

/// The wall particles a build sees: positions, velocities and masses Ψ_b.
struct Walls<'a> {
    x: &'a [Vec2],
    v: &'a [Vec2],
    psi: &'a [Real],
}

/// The next build's region for a work unit that used `used` slots of
/// `cap` in this one: kept while it has room and is not more than half
/// empty, so the arrays seldom change size.
fn next_cap(cap: usize, used: usize) -> usize {
    if used + REGION_MARGIN / 2 > cap || 2 * cap > 3 * used + 2 * REGION_MARGIN {
        used + used / 8 + REGION_MARGIN
    } else {
        cap
    }
}

/// What the walk sums for each particle besides its lists.
#[derive(Clone, Copy, Debug, Default)]
pub struct Sums {
    /// ρᵢ = Σⱼ m Wᵢⱼ + Σ_b Ψ_b W_ib (Akinci et al. 2012, eq. 6), kg/m².
    pub rho: Real,
    /// |Σⱼ m∇Wᵢⱼ + Σ_b Ψ_b∇W_ib|² + Σⱼ |m∇Wᵢⱼ|²: the denominator of the
    /// DFSPH factor (Bender & Koschier 2017, eq. 11), kg²/m⁸.
    pub factor_denominator: Real,
    /// Dρᵢ/Dt = Σⱼ m (vᵢ − vⱼ)·∇Wᵢⱼ + Σ_b Ψ_b (vᵢ − v_b)·∇W_ib at the
    /// velocities of the build, kg/(m²·s), summed in the order of
    /// `solver::density_rate` (so it is the same number): the test of
    /// DFSPH's divergence warm start, without a pass of its own.
    pub density_rate: Real,
}

/// Scratch of the neighbour search, owned by the world, reused every step.
#[derive(Clone, Debug)]
pub struct Neighbourhood {
    /// The fluid's grid (its particles are in this grid's cell order).
    pub grid: Grid,
    /// Fluid–fluid lists.
    pub fluid: NeighbourList,
    /// Fluid–wall lists (wall and body particles).
    pub boundary: NeighbourList,
    /// Wall–fluid lists with Shepard weights.
    pub wall: WallList,
    /// Per fluid particle: the DFSPH factor's denominator (see [`Sums`]).
    pub factor_denominator: Vec<Real>,
    /// Per fluid particle: the density rate at the build (see [`Sums`]).
    pub density_rate: Vec<Real>,
    /// Slots of each work unit's region, fluid and wall lists, from the
    /// last build.
    caps: Vec<(usize, usize)>,
}

impl Neighbourhood {
    /// Empty lists over `grid`.
    pub fn new(grid: Grid) -> Self {
        Neighbourhood {
            grid,
            fluid: NeighbourList::default(),
            boundary: NeighbourList::default(),
            wall: WallList::default(),
            factor_denominator: Vec::new(),
            density_rate: Vec::new(),
            caps: Vec::new(),
        }
    }

    /// Gives particles from the lists' count up to `n` empty lists (they
    /// were appended since the build; see `Sim::extend_lists`).
    pub fn extend_empty(&mut self, n: usize) {
        for l in [&mut self.fluid, &mut self.boundary] {
            let end = l.last_end();
            while l.len.len() < n {
                l.len.push(0);
                l.start.push(end);
                l.end.push(end);
            }
        }
        self.factor_denominator.resize(n, 0.0);
        self.density_rate.resize(n, 0.0);
    }

    /// Bytes held.
    pub fn bytes(&self) -> usize {
        self.fluid.bytes()
            + self.boundary.bytes()
            + self.wall.bytes()
            + self.factor_denominator.capacity() * 4
            + self.density_rate.capacity() * 4
            + self.caps.capacity() * 16
    }

    /// Builds the lists for sorted fluid positions `x` (velocities `v`) and
    /// wall particles `bx` (velocities `bv`, sorted in `bgrid`, masses
    /// `psi`), and writes densities into `rho`, the DFSPH denominators into
    /// `factor_denominator` and the density rates into `density_rate`.
    #[allow(clippy::too_many_arguments)]
    pub fn build(
        &mut self,
        kernel: KernelKind,
        support: Real,
        (x, v): (&[Vec2], &[Vec2]),
        mass: Real,
        (bx, bv): (&[Vec2], &[Vec2]),
        bgrid: &Grid,
        psi: &[Real],
        rho: &mut [Real],
    ) {
        let walls = Walls { x: bx, v: bv, psi };
        crate::with_kernel!(kernel, support, |k| crate::with_offsets!(
            self.grid.periodic(),
            |w| self.build_with(&k, w, (x, v), mass, &walls, bgrid, rho)
        ));
        self.wall.build(&self.boundary, bx.len());
    }

    /// The build proper. Each work unit of [`CHUNK`] particles writes its
    /// lists straight into its region of the list arrays, sized from its
    /// last build (see [`next_cap`]). A unit whose region fills up stops;
    /// then the regions that filled are enlarged (at least doubled) and
    /// the whole build runs again. Where the lists lie in the arrays
    /// changes nothing that is computed from them.
    #[allow(clippy::too_many_arguments)]
    fn build_with<K: SmoothingKernel, W: Offsets>(
        &mut self,
        k: &K,
        wrap: W,
        (x, v): (&[Vec2], &[Vec2]),
        mass: Real,
        walls: &Walls,
        bgrid: &Grid,
        rho: &mut [Real],
    ) {
        let n = x.len();
        let n_chunks = n.div_ceil(CHUNK);
        self.factor_denominator.resize(n, 0.0);
        self.density_rate.resize(n, 0.0);
        // Units without a region of their own yet: as many slots per
        // particle as the others' regions hold, or a lattice's worth.
        let (known, held): (usize, (usize, usize)) = self
            .caps
            .iter()
            .take(n_chunks)
            .fold((0, (0, 0)), |(k, (f, b)), c| (k + 1, (f + c.0, b + c.1)));
        let per = if known > 0 {
            (held.0 / (known * CHUNK) + 1, held.1 / (known * CHUNK) + 1)
        } else {
            (32, 8)
        };
        self.caps.resize(
            n_chunks,
            (per.0 * CHUNK + REGION_MARGIN, per.1 * CHUNK + REGION_MARGIN),
        );
        let grid = &self.grid;
        loop {
            let (fl, bl) = (&mut self.fluid, &mut self.boundary);
            let total_f: usize = self.caps.iter().map(|c| c.0).sum();
            let total_b: usize = self.caps.iter().map(|c| c.1).sum();
            for l in [&mut *fl, &mut *bl] {
                l.start.resize(n, 0);
                l.end.resize(n, 0);
                l.len.resize(n, 0);
            }
            fl.index.resize(total_f, 0);
            fl.gx.resize(total_f, 0.0);
            fl.gy.resize(total_f, 0.0);
            fl.w.clear();
            bl.index.resize(total_b, 0);
            bl.gx.resize(total_b, 0.0);
            bl.gy.resize(total_b, 0.0);
            bl.w.resize(total_b, 0.0);
            let caps_f: Vec<usize> = self.caps.iter().map(|c| c.0).collect();
            let caps_b: Vec<usize> = self.caps.iter().map(|c| c.1).collect();
            let mut units: Vec<Unit> = Region::split(fl, &caps_f, false)
                .into_iter()
                .zip(Region::split(bl, &caps_b, true))
                .zip(rho.chunks_mut(CHUNK))
                .zip(self.factor_denominator.chunks_mut(CHUNK))
                .zip(self.density_rate.chunks_mut(CHUNK))
                .map(|((((fluid, walls), rho), den), rate)| Unit {
                    fluid,
                    walls,
                    rho,
                    den,
                    rate,
                    ok: true,
                })
                .collect();
            par::for_each_item(&mut units, |c, u| {
                let Unit {
                    fluid: f,
                    walls: b,
                    rho,
                    den,
                    rate,
                    ok,
                } = u;
                // Particles are in cell order: consecutive ones mostly
                // share a cell, and with it the rows to search.
                let mut rows = Rows::default();
                let out = rho.iter_mut().zip(den.iter_mut()).zip(rate.iter_mut());
                for (o, ((r, d), dr)) in out.enumerate() {
                    let i = c * CHUNK + o;
                    rows.update(grid, bgrid, x[i]);
                    match walk(k, wrap, i, o, (x, v), mass, &rows, walls, f, b) {
                        Some(s) => {
                            *r = s.rho;
                            *d = s.factor_denominator;
                            *dr = s.density_rate;
                        }
                        None => {
                            *ok = false;
                            return;
                        }
                    }
                }
            });
            let mut full = false;
            let next: Vec<(usize, usize)> = units
                .iter()
                .zip(&self.caps)
                .map(|(u, &(cf, cb))| {
                    if u.ok {
                        (next_cap(cf, u.fluid.used), next_cap(cb, u.walls.used))
                    } else {
                        // Which of its regions filled up is not kept:
                        // both grow.
                        full = true;
                        (2 * cf, 2 * cb)
                    }
                })
                .collect();
            drop(units);
            self.caps = next;
            if !full {
                return;
            }
        }
    }
}

/// Particle i's walk (the `o`-th of its work unit): appends its fluid and
/// wall lists to the unit's regions `fl` and `bl` and returns its sums, or
/// `None` where a region has no room left for its candidates. The candidates within the support are found four at a time
/// (`candidates`); then the kernel is evaluated four pairs at a time, at
/// distances computed again from the gathered positions.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn walk<K: SmoothingKernel, W: Offsets>(
    k: &K,
    wrap: W,
    i: usize,
    o: usize,
    (x, v): (&[Vec2], &[Vec2]),
    mass: Real,
    rows: &Rows,
    walls: &Walls,
    fl: &mut Region,
    bl: &mut Region,
) -> Option<Sums> {
    let (bx, bv, psi) = (walls.x, walls.v, walls.psi);
    let r2max = k.support() * k.support();
    let xi = x[i];
    let (xix, xiy) = (F4::splat(xi.x), F4::splat(xi.y));
    let (vix, viy) = (F4::splat(v[i].x), F4::splat(v[i].y));
    let m = F4::splat(mass);
    // Fluid neighbours.
    let f0 = fl.used;
    let nf = candidates(wrap, &rows.fluid, x, xi, r2max, Some(i), fl, o)?;
    let f1 = fl.used;
    let (mut wsum, mut sx, mut sy, mut sq) = (F4::ZERO, F4::ZERO, F4::ZERO, F4::ZERO);
    let mut rate = F4::ZERO;
    let mut e = f0;
    while e < f1 {
        let valid = first_lanes(f0 + nf - e.min(f0 + nf));
        let j = indices(fl.index, e);
        let (xjx, xjy) = gather2(x, j);
        let (dx, dy) = wrap.wrap4(xix - xjx, xiy - xjy);
        let (w, f) = k.w_grad4((dx * dx + dy * dy).sqrt());
        let (w, f) = (w & valid, f & valid);
        let gx = dx * f;
        let gy = dy * f;
        store(fl.gx, e, gx);
        store(fl.gy, e, gy);
        let (vjx, vjy) = gather2(v, j);
        rate += (vix - vjx) * gx + (viy - vjy) * gy;
        wsum += w;
        let (mx, my) = (gx * m, gy * m);
        sx += mx;
        sy += my;
        sq += mx * mx + my * my;
        e += LANES;
    }
    // Wall neighbours.
    let b0 = bl.used;
    let nb = candidates(wrap, &rows.boundary, bx, xi, r2max, None, bl, o)?;
    let b1 = bl.used;
    let (mut bsum, mut bsx, mut bsy) = (F4::ZERO, F4::ZERO, F4::ZERO);
    let mut brate = F4::ZERO;
    let mut e = b0;
    while e < b1 {
        let valid = first_lanes(b0 + nb - e.min(b0 + nb));
        let b = indices(bl.index, e);
        let (xbx, xby) = gather2(bx, b);
        let (dx, dy) = wrap.wrap4(xix - xbx, xiy - xby);
        let (w, f) = k.w_grad4((dx * dx + dy * dy).sqrt());
        let (w, f) = (w & valid, f & valid);
        let gx = dx * f;
        let gy = dy * f;
        store(bl.gx, e, gx);
        store(bl.gy, e, gy);
        store(bl.w, e, w);
        let ps = gather(psi, b);
        bsum += ps * w;
        bsx += ps * gx;
        bsy += ps * gy;
        let (vbx, vby) = gather2(bv, b);
        brate += ps * ((vix - vbx) * gx + (viy - vby) * gy);
        e += LANES;
    }
    let (tx, ty) = (hsum(sx) + hsum(bsx), hsum(sy) + hsum(bsy));
    Some(Sums {
        rho: mass * (k.w(0.0) + hsum(wsum)) + hsum(bsum),
        factor_denominator: tx * tx + ty * ty + hsum(sq),
        density_rate: mass * hsum(rate) + hsum(brate),
    })
}

/// The rows of the fluid's and the walls' grids around the current cell.
#[derive(Clone, Copy, Debug)]
struct Rows {
    cell: (usize, usize),
    fluid: RowRanges,
    boundary: RowRanges,
}

impl Default for Rows {
    fn default() -> Self {
        let empty = RowRanges {
            ranges: [(0, 0); crate::grid::MAX_ROWS],
            len: 0,
        };
        Rows {
            cell: (usize::MAX, usize::MAX),
            fluid: empty,
            boundary: empty,
        }
    }
}

impl Rows {
    /// The rows for a particle at `p`, searched anew when its cell (in
    /// either grid) differs from the last one's.
    #[inline(always)]
    fn update(&mut self, grid: &Grid, bgrid: &Grid, p: Vec2) {
        let cell = (grid.cell_index(p), bgrid.cell_index(p));
        if cell != self.cell {
            self.cell = cell;
            self.fluid = grid.neighbour_ranges(p);
            self.boundary = bgrid.neighbour_ranges(p);
        }
    }
}

/// The lanes of each 4-bit mask in order, then lane 0 (`candidates`).
const PACK: [[u32; LANES]; 16] = {
    let mut t = [[0u32; LANES]; 16];
    let mut m = 0;
    while m < 16 {
        let (mut l, mut k) = (0, 0);
        while l < LANES {
            if m & (1 << l) != 0 {
                t[m][k] = l as u32;
                k += 1;
            }
            l += 1;
        }
        m += 1;
    }
    t
};

/// The set bits of each 4-bit mask (a table: x86-64's baseline has no
/// `popcnt`).
const COUNT: [u8; 16] = [0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4];

/// The mask of the first `n` lanes, n ≤ 4.
const FIRST: [u32; LANES + 1] = [0b0000, 0b0001, 0b0011, 0b0111, 0b1111];

/// Appends to the region `l`, as the list of its `o`-th particle, the
/// points of `pts` within √`r2max` of `xi` (in the grid rows `rows`),
/// leaving out `skip`: the indices, with room for the gradients, which the
/// walk computes. Pads the list to a multiple of [`LANES`] with the first
/// neighbour's index (or `skip`'s, for the fluid). Returns the real count,
/// or `None` (writing nothing) if the region has no room for every
/// candidate.
///
/// About half of the 5×5 cells' candidates are within the support, in no
/// predictable order, so the test is branch-free (below).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn candidates<W: Offsets>(
    wrap: W,
    rows: &RowRanges,
    pts: &[Vec2],
    xi: Vec2,
    r2max: Real,
    skip: Option<usize>,
    l: &mut Region,
    o: usize,
) -> Option<usize> {
    let skip_i = skip.unwrap_or(usize::MAX);
    let need = rows.total() + LANES;
    let base = l.used;
    if base + need > l.index.len() {
        return None;
    }
    let ci = &mut l.index[base..base + need];
    // Four candidates at a time: their squared distances in one vector, the
    // accepted ones' lanes as a bit mask, their slots packed to the front
    // of the group by a table and stored, four each time, over the slot
    // after the last accepted one. The lanes compute the scalar
    // expression, in the same order, so the lists are a pair-by-pair
    // scan's; `walk` computes the distances of the accepted ones again
    // from the positions it gathers (cheaper than storing them here).
    let (px, py, r2v) = (F4::splat(xi.x), F4::splat(xi.y), F4::splat(r2max));
    // n + LANES stays within `need`: n counts accepted candidates before
    // the current group, which holds at least one of the `total`.
    let mut n = 0;
    for range in rows.iter() {
        let (mut k, end) = (range.start, range.end);
        while k < end {
            let (qx, qy) = if k + LANES <= pts.len() {
                load2(pts, k)
            } else {
                let q = |l: usize| pts.get(k + l).copied().unwrap_or(Vec2::ZERO);
                let (a, b, c, d) = (q(0), q(1), q(2), q(3));
                (F4::new([a.x, b.x, c.x, d.x]), F4::new([a.y, b.y, c.y, d.y]))
            };
            let (dx, dy) = wrap.wrap4(px - qx, py - qy);
            let d2 = dx * dx + dy * dy;
            let mut mask = d2.simd_lt(r2v).to_bitmask() & FIRST[(end - k).min(LANES)];
            let skip_lane = skip_i.wrapping_sub(k);
            if skip_lane < LANES {
                mask &= !(1 << skip_lane);
            }
            let lanes = &PACK[mask as usize];
            let k32 = k as u32;
            ci[n..n + LANES].copy_from_slice(&[
                k32 + lanes[0],
                k32 + lanes[1],
                k32 + lanes[2],
                k32 + lanes[3],
            ]);
            n += COUNT[mask as usize] as usize;
            k += LANES;
        }
    }
    let padded = n.div_ceil(LANES) * LANES;
    let pad_index = match skip {
        Some(i) => i as u32,
        None if n > 0 => ci[0],
        None => 0,
    };
    ci[n..padded].fill(pad_index);
    l.len[o] = n as u32;
    l.start[o] = (l.base + base) as u32;
    l.end[o] = (l.base + base + padded) as u32;
    l.used = base + padded;
    Some(n)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Periodic;
    use crate::math::Portable;

    /// Tiny deterministic generator for test data (xorshift), in [0, 1).
    fn rng(seed: &mut u64) -> Real {
        *seed ^= *seed << 13;
        *seed ^= *seed >> 7;
        *seed ^= *seed << 17;
        (*seed >> 40) as Real / (1u64 << 24) as Real
    }

    /// Builds the lists of `raw` liquid and `raw_walls` wall points in `nb`
    /// (a grid over `min`..`max` for `support`) and checks them against a
    /// brute-force search: the same neighbours in ascending index order
    /// (the grid's rows in order), gradients and densities as the scalar
    /// kernel gives them, and zero gradients in the padding. Returns the
    /// fluid and wall pairs found.
    fn build_and_check(
        nb: &mut Neighbourhood,
        raw: &[Vec2],
        raw_walls: &[Vec2],
        support: Real,
        box_: (Vec2, Vec2),
    ) -> (usize, usize) {
        build_and_check_periodic(nb, raw, raw_walls, support, box_, Periodic::default())
    }

    /// As [`build_and_check`], with periodic axes `per`: the brute force
    /// takes every offset to its nearest image, and the lists are compared
    /// as sets (the images' rows come after a point's own).
    fn build_and_check_periodic(
        nb: &mut Neighbourhood,
        raw: &[Vec2],
        raw_walls: &[Vec2],
        support: Real,
        (min, max): (Vec2, Vec2),
        per: Periodic,
    ) -> (usize, usize) {
        use crate::kernel::{CubicSpline, SmoothingKernel};
        use crate::simd::Offsets;
        let wrap = per.offsets();
        let mass = 0.01;
        let sorted = |pts: &[Vec2]| {
            let mut g =
                Grid::for_radius(min, max, support, crate::grid::GRID_SPLIT).with_periodic(per);
            g.sort(pts);
            let s: Vec<Vec2> = g.order.iter().map(|&o| pts[o as usize]).collect();
            (g, s)
        };
        let (grid, x) = sorted(raw);
        let (bgrid, bx) = sorted(raw_walls);
        let psi: Vec<Real> = (0..bx.len()).map(|b| 0.002 * (b + 1) as Real).collect();
        nb.grid = grid;
        let mut rho = vec![0.0; x.len()];
        let kind = KernelKind::CubicSpline;
        // A velocity field of position alone, so that it follows the sort.
        let vel = |p: &Vec2| Vec2::new((7.0 * p.y).sin_p(), p.x * p.x - 0.3);
        let v: Vec<Vec2> = x.iter().map(vel).collect();
        let bv: Vec<Vec2> = bx.iter().map(|p| vel(p) * 0.5).collect();
        nb.build(
            kind,
            support,
            (&x, &v),
            mass,
            (&bx, &bv),
            &bgrid,
            &psi,
            &mut rho,
        );
        let k = CubicSpline::new(support);
        let near = |a: Vec2, b: Vec2| wrap.wrap(a - b).length_squared() < support * support;
        let close = |a: Real, b: Real, scale: Real| (a - b).abs() <= 1e-5 * scale;
        let (mut pairs, mut wall_pairs) = (0, 0);
        for (i, &xi) in x.iter().enumerate() {
            let fluid: Vec<usize> = (0..x.len()).filter(|&j| j != i && near(xi, x[j])).collect();
            let walls: Vec<usize> = (0..bx.len()).filter(|&b| near(xi, bx[b])).collect();
            let mut listed: Vec<usize> = nb.fluid.of(i).map(|(j, _)| j).collect();
            let mut listed_walls: Vec<usize> = nb.boundary.of(i).map(|(b, _)| b).collect();
            if !per.is_open() {
                listed.sort();
                listed_walls.sort();
            }
            assert_eq!(listed, fluid, "fluid neighbours of {i}");
            assert_eq!(listed_walls, walls, "wall neighbours of {i}");
            pairs += fluid.len();
            wall_pairs += walls.len();
            let g_scale = k.grad_factor(0.5 * support).abs() * support;
            let mut density = mass * k.w(0.0);
            // The continuity equation's sum, and a scale for its rounding.
            let (mut rate, mut rate_scale) = (0.0, 0.0);
            for (j, g) in nb.fluid.of(i) {
                let d = wrap.wrap(xi - x[j]);
                let want = k.grad(d, d.length());
                assert!(close(g.x, want.x, g_scale) && close(g.y, want.y, g_scale));
                density += mass * k.w(d.length());
                let term = mass * (v[i] - v[j]).dot(want);
                rate += term;
                rate_scale += term.abs();
            }
            for e in nb.boundary.range(i) {
                let b = nb.boundary.index[e] as usize;
                let d = wrap.wrap(xi - bx[b]);
                assert!(close(nb.boundary.w[e], k.w(d.length()), k.w(0.0)));
                density += psi[b] * k.w(d.length());
                let term = psi[b] * (v[i] - bv[b]).dot(k.grad(d, d.length()));
                rate += term;
                rate_scale += term.abs();
            }
            assert!(close(rho[i], density, density), "density of {i}");
            let got = nb.density_rate[i];
            assert!(
                close(got, rate, rate_scale.max(1e-30)),
                "density rate of {i}: {got}, brute force {rate}"
            );
            for l in [&nb.fluid, &nb.boundary] {
                let (real, padded) = (l.range(i), l.padded(i));
                assert_eq!(padded.len() % LANES, 0);
                assert!(padded.len() - real.len() < LANES);
                for e in real.end..padded.end {
                    assert_eq!((l.gx[e], l.gy[e]), (0.0, 0.0), "padding of {i}");
                }
            }
        }
        (pairs, wall_pairs)
    }

    /// The lists of random liquid and wall points against a brute-force
    /// search (`build_and_check`). Few wall points, and liquid up to the
    /// grid's last cells, so the candidate scan's groups of four run past
    /// the end of the arrays.
    #[test]
    fn lists_match_brute_force() {
        let box_ = (Vec2::new(0.0, 0.0), Vec2::new(1.0, 0.6));
        let mut seed = 0x9e3779b97f4a7c15u64;
        let pt = |s: &mut u64| Vec2::new(rng(s), 0.6 * rng(s));
        let raw: Vec<Vec2> = (0..700).map(|_| pt(&mut seed)).collect();
        let raw_walls: Vec<Vec2> = (0..6).map(|_| pt(&mut seed)).collect();
        let mut nb = Neighbourhood::new(Grid::new(box_.0, box_.1, 0.1));
        let (pairs, wall_pairs) = build_and_check(&mut nb, &raw, &raw_walls, 0.1, box_);
        // The test has teeth: enough pairs of both kinds.
        assert!(
            pairs > 10 * raw.len() && wall_pairs > 20,
            "{pairs} {wall_pairs}"
        );
    }

    /// Periodic axes (x, y, both): the lists against a brute-force search
    /// at the nearest image, with the liquid and walls filling the periods
    /// to their seams, where points near one end must find those near the
    /// other (and the corner's three images where both axes are periodic).
    #[test]
    fn periodic_lists_match_brute_force() {
        let box_ = (Vec2::new(-0.2, -0.2), Vec2::new(1.2, 0.8));
        let (lo, len) = (Vec2::new(0.0, 0.0), Vec2::new(1.0, 0.6));
        for axes in [Vec2::new(len.x, 0.0), Vec2::new(0.0, len.y), len] {
            let per = Periodic { lo, len: axes };
            let mut seed = 0x2545f4914f6cdd1du64;
            let pt = |s: &mut u64| Vec2::new(rng(s), 0.6 * rng(s));
            let raw: Vec<Vec2> = (0..900).map(|_| pt(&mut seed)).collect();
            let raw_walls: Vec<Vec2> = (0..30).map(|_| pt(&mut seed)).collect();
            let mut nb = Neighbourhood::new(Grid::new(box_.0, box_.1, 0.1));
            let (pairs, wall_pairs) =
                build_and_check_periodic(&mut nb, &raw, &raw_walls, 0.1, box_, per);
            // Teeth: pairs across the seam were found (the open search
            // finds fewer).
            let mut open = Neighbourhood::new(Grid::new(box_.0, box_.1, 0.1));
            let (open_pairs, _) = build_and_check(&mut open, &raw, &raw_walls, 0.1, box_);
            assert!(
                pairs > open_pairs + 100 && wall_pairs > 50,
                "{axes:?}: {pairs} pairs, {open_pairs} without the period, {wall_pairs}"
            );
        }
    }

    /// Work units whose lists outgrow their regions: 2,500 points (three
    /// units) built spread out, then squeezed into a quarter of the box
    /// (four times the neighbours: every region fills up and the build runs
    /// again with larger ones), then spread out again (the regions shrink).
    /// Each time the lists are the brute-force search's.
    #[test]
    fn lists_match_brute_force_when_work_units_outgrow_their_regions() {
        let box_ = (Vec2::new(0.0, 0.0), Vec2::new(1.0, 0.6));
        let mut seed = 0x5851f42d4c957f2du64;
        let raw: Vec<Vec2> = (0..2500)
            .map(|_| Vec2::new(rng(&mut seed), 0.6 * rng(&mut seed)))
            .collect();
        let squeezed: Vec<Vec2> = raw.iter().map(|&p| p * 0.5).collect();
        let walls: Vec<Vec2> = (0..40).map(|k| Vec2::new(0.01 * k as Real, 0.0)).collect();
        let mut nb = Neighbourhood::new(Grid::new(box_.0, box_.1, 0.1));
        let slots = |nb: &Neighbourhood| nb.caps.iter().map(|c| c.0).sum::<usize>();
        let (spread, _) = build_and_check(&mut nb, &raw, &walls, 0.05, box_);
        let spread_slots = slots(&nb);
        let (dense, wall_pairs) = build_and_check(&mut nb, &squeezed, &walls, 0.05, box_);
        assert!(
            dense > 3 * spread && wall_pairs > 100,
            "{spread} {dense} {wall_pairs}"
        );
        assert!(
            slots(&nb) > 3 * spread_slots,
            "{} {spread_slots}",
            slots(&nb)
        );
        build_and_check(&mut nb, &raw, &walls, 0.05, box_);
        assert!(
            slots(&nb) < 2 * spread_slots,
            "{} {spread_slots}",
            slots(&nb)
        );
    }

    /// The wall lists built in 1 to 6 bands (what thread counts give)
    /// against a plain transpose: each wall particle's fluid neighbours in
    /// fluid order, its weights W normalised to sum to 1, and the wet
    /// list, for random fluid–wall lists with dry wall particles among
    /// them.
    #[test]
    fn wall_lists_are_the_transpose_for_any_band_count() {
        let (n, n_walls) = (500, 97);
        let mut seed = 0x853c49e6748fea9bu64;
        let mut bl = NeighbourList::default();
        for _ in 0..n {
            let mut walls: Vec<u32> = (0..n_walls as u32)
                .filter(|&b| b % 7 != 3 && rng(&mut seed) < 0.03)
                .collect();
            walls.sort();
            let padded = walls.len().div_ceil(LANES) * LANES;
            bl.len.push(walls.len() as u32);
            bl.start.push(bl.index.len() as u32);
            for k in 0..padded {
                bl.index.push(walls.get(k).copied().unwrap_or(0));
                bl.w.push(if k < walls.len() {
                    0.1 + rng(&mut seed)
                } else {
                    0.0
                });
            }
            bl.end.push(bl.index.len() as u32);
        }
        let mut want: Vec<Vec<(u32, Real)>> = vec![Vec::new(); n_walls];
        for i in 0..n {
            for e in bl.range(i) {
                want[bl.index[e] as usize].push((i as u32, bl.w[e]));
            }
        }
        let want_wet: Vec<u32> = (0..n_walls as u32)
            .filter(|&b| !want[b as usize].is_empty())
            .collect();
        assert!(want_wet.len() > 50 && want_wet.len() < n_walls);
        for bands in 1..=6 {
            let mut wl = WallList::default();
            wl.build_in_bands(&bl, n_walls, bands);
            assert_eq!(wl.wet, want_wet, "{bands} bands");
            for (b, list) in want.iter().enumerate() {
                let r = wl.range(b);
                let fluid: Vec<u32> = list.iter().map(|p| p.0).collect();
                assert_eq!(wl.fluid[r.clone()], fluid[..], "wall {b}, {bands} bands");
                let sum: Real = list.iter().map(|p| p.1).sum();
                for (w, p) in wl.weight[r].iter().zip(list) {
                    assert!((w - p.1 / sum).abs() < 1e-6, "wall {b}, {bands} bands");
                }
            }
        }
    }

    /// A fluid particle whose pair with wall particle 0 has W = 0 (r/h
    /// rounded to the cubic spline's edge) and with wall particle 1 W > 0.
    #[test]
    fn a_wall_particle_with_only_zero_weights_stays_dry_and_finite() {
        let bl = NeighbourList {
            start: vec![0],
            end: vec![4],
            len: vec![2],
            index: vec![0, 1, 0, 0],
            gx: vec![0.0; 4],
            gy: vec![0.0; 4],
            w: vec![0.0, 0.5, 0.0, 0.0],
        };
        let mut wl = WallList::default();
        wl.build(&bl, 3);
        assert_eq!(wl.wet, vec![1]);
        assert!(wl.weight.iter().all(|w| w.is_finite()), "{:?}", wl.weight);
        assert_eq!(wl.weight[wl.range(1)], [1.0]);
    }
}
