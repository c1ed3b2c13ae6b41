//! Uniform grid with cell size = kernel support, built by counting sort.
//!
//! Particles outside the grid's box are clamped into its border cells. The
//! clamp is monotone and never moves two points further apart in cell units,
//! so a neighbour within the search radius is still within `reach` cells.

use crate::math::{Real, Vec2};

/// Cells per kernel support in the neighbour grid (see [`Grid::for_radius`]).
pub const GRID_SPLIT: usize = 2;

/// Most cells searched on each side of a point's own (`Grid::for_radius`'s
/// `split`).
pub const MAX_REACH: usize = 3;

/// Most row ranges around one point: its own rows and, near the seams of
/// periodic axes, those of up to three images, each searched one cell
/// wider (see [`Grid::neighbour_ranges`]).
pub const MAX_ROWS: usize = 4 * (2 * MAX_REACH + 3);

/// Periodic axes of a domain: an axis with a period wraps positions into
/// `[lo, lo + len)` and makes neighbours of points across its seam
/// (`Grid::neighbour_ranges`), at the offset of the nearest image
/// ([`Periodic::offsets`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Periodic {
    /// Lower end of each periodic axis, m.
    pub lo: Vec2,
    /// Period of each axis, m; zero where the axis is not periodic.
    pub len: Vec2,
}

impl Periodic {
    /// Is neither axis periodic?
    #[inline(always)]
    pub fn is_open(&self) -> bool {
        self.len.x == 0.0 && self.len.y == 0.0
    }

    /// Is `p` inside `[lo, lo + len)` on every periodic axis (the one
    /// copy of a periodic wall, or of a block's particle, that is kept)?
    pub fn holds(&self, p: Vec2) -> bool {
        let one = |x: Real, lo: Real, len: Real| len == 0.0 || (x >= lo && x < lo + len);
        one(p.x, self.lo.x, self.len.x) && one(p.y, self.lo.y, self.len.y)
    }

    /// `p` wrapped into `[lo, lo + len)` on the periodic axes.
    #[inline(always)]
    pub fn wrap_point(&self, p: Vec2) -> Vec2 {
        let one = |x: Real, lo: Real, len: Real| {
            if len == 0.0 || !x.is_finite() {
                return x;
            }
            let mut u = x - lo;
            if !(0.0..len).contains(&u) {
                u -= len * (u / len).floor();
                // Rounding can land exactly on len.
                if u >= len {
                    u -= len;
                }
            }
            lo + u
        };
        Vec2::new(
            one(p.x, self.lo.x, self.len.x),
            one(p.y, self.lo.y, self.len.y),
        )
    }

    /// The nearest-image offsets for the passes over pair lists.
    pub fn offsets(&self) -> crate::simd::MinImage {
        crate::simd::MinImage::new(self.len)
    }
}

/// Runs `$body` with `$w` bound to the offsets of `$periodic` (a
/// [`Periodic`]): [`crate::simd::Open`] where no axis is periodic, so that
/// those scenes run the loops as they were, else its
/// [`crate::simd::MinImage`].
#[macro_export]
#[doc(hidden)]
macro_rules! with_offsets {
    ($periodic:expr, |$w:ident| $body:expr) => {{
        let periodic: $crate::grid::Periodic = $periodic;
        if periodic.is_open() {
            let $w = $crate::simd::Open;
            $body
        } else {
            let $w = periodic.offsets();
            $body
        }
    }};
}

/// Slot ranges of the rows around a point (see [`Grid::neighbour_ranges`]).
#[derive(Clone, Copy, Debug)]
pub struct RowRanges {
    /// (start, end) slots of each row.
    pub ranges: [(u32, u32); MAX_ROWS],
    /// How many of `ranges` are used.
    pub len: usize,
}

impl RowRanges {
    /// The used ranges.
    #[inline(always)]
    pub fn iter(&self) -> impl Iterator<Item = core::ops::Range<usize>> + '_ {
        self.ranges[..self.len]
            .iter()
            .map(|&(s, e)| s as usize..e as usize)
    }
    /// Slots in all of them.
    #[inline(always)]
    pub fn total(&self) -> usize {
        self.ranges[..self.len]
            .iter()
            .map(|&(s, e)| (e - s) as usize)
            .sum()
    }
}

#[derive(Clone, Debug)]
pub struct Grid {
    origin: Vec2,
    /// Upper corner of the box the grid was made for.
    max: Vec2,
    inv_cell: Real,
    cell: Real,
    /// Cells searched on each side of a point's own: the search radius is
    /// at most `reach·cell`.
    reach: usize,
    nx: usize,
    ny: usize,
    /// `cell_start[c]..cell_start[c+1]` are the sorted slots of cell c.
    pub cell_start: Vec<u32>,
    /// After [`Grid::sort`], sorted slot k holds old index `order[k]`.
    pub order: Vec<u32>,
    cell_of: Vec<u32>,
    periodic: Periodic,
}

impl Grid {
    /// A grid covering `[min, max]` with square cells of side `cell`.
    pub fn new(min: Vec2, max: Vec2, cell: Real) -> Self {
        let nx = (((max.x - min.x) / cell).ceil() as usize).max(1) + 1;
        let ny = (((max.y - min.y) / cell).ceil() as usize).max(1) + 1;
        Grid {
            origin: min,
            max,
            inv_cell: 1.0 / cell,
            cell,
            reach: 1,
            nx,
            ny,
            cell_start: vec![0; nx * ny + 1],
            order: Vec::new(),
            cell_of: Vec::new(),
            periodic: Periodic::default(),
        }
    }

    /// The grid with periodic axes `p`, whose `[lo, lo + len)` it must
    /// cover with one kernel support to spare on each side (the images of
    /// points near a seam), each period at least four supports (two
    /// images of one point are then never in the same search).
    pub fn with_periodic(mut self, p: Periodic) -> Self {
        self.periodic = p;
        self
    }

    /// Its periodic axes.
    #[inline(always)]
    pub fn periodic(&self) -> Periodic {
        self.periodic
    }

    /// A grid for neighbour searches within `radius`, with cells of
    /// radius/`split` searched `split` cells to each side. Finer cells
    /// visit fewer far-away candidates: (2·split+1)²/split² cells of
    /// radius² against 9 for `split` = 1 (6.25 for 2).
    pub fn for_radius(min: Vec2, max: Vec2, radius: Real, split: usize) -> Self {
        let split = split.clamp(1, MAX_REACH);
        let mut g = Grid::new(min, max, radius / split as Real);
        g.reach = split;
        g
    }

    /// The box the grid was made for, (min, max), m.
    pub fn bounds(&self) -> (Vec2, Vec2) {
        (self.origin, self.max)
    }

    /// Is `p` inside the grid's box (NaN is not)?
    #[inline]
    pub fn contains(&self, p: Vec2) -> bool {
        p.x >= self.origin.x && p.x <= self.max.x && p.y >= self.origin.y && p.y <= self.max.y
    }

    pub fn cell_size(&self) -> Real {
        self.cell
    }
    pub fn dims(&self) -> (usize, usize) {
        (self.nx, self.ny)
    }

    /// Cell coordinates of `p`, clamped to the grid.
    #[inline(always)]
    pub fn coords(&self, p: Vec2) -> (usize, usize) {
        // For x ≥ 0, truncation is floor; `max` also maps NaN to 0, and
        // `as usize` saturates, so every input lands in the grid.
        let fx = ((p.x - self.origin.x) * self.inv_cell).max(0.0);
        let fy = ((p.y - self.origin.y) * self.inv_cell).max(0.0);
        let cx = (fx as usize).min(self.nx - 1);
        let cy = (fy as usize).min(self.ny - 1);
        (cx, cy)
    }

    #[inline(always)]
    pub fn cell_index(&self, p: Vec2) -> usize {
        let (cx, cy) = self.coords(p);
        cy * self.nx + cx
    }

    /// Counting sort of `positions` by cell (stable, so deterministic).
    /// Fills `order` and `cell_start`; the caller permutes its arrays.
    pub fn sort(&mut self, positions: &[Vec2]) {
        self.sort_impl(positions, false, crate::par::threads());
    }

    /// Like [`Grid::sort`], but leaves the points outside the grid's box out
    /// of `order` (so permuting by it drops them). Returns how many were left
    /// out.
    pub fn sort_inside(&mut self, positions: &[Vec2]) -> usize {
        self.sort_impl(positions, true, crate::par::threads())
    }

    /// A stable counting sort by cell, in parallel over bands of cells, one
    /// per thread ([`crate::par::sort_by_key_in_bands`]): the same `order`
    /// and `cell_start` for any number of bands.
    fn sort_impl(&mut self, positions: &[Vec2], drop_outside: bool, bands: usize) -> usize {
        const OUT: u32 = u32::MAX;
        let n = positions.len();
        let cells = self.nx * self.ny;
        self.cell_of.resize(n, 0);
        {
            let mut cell_of = core::mem::take(&mut self.cell_of);
            let g = &*self;
            crate::par::map(&mut cell_of, |i| {
                let p = positions[i];
                if drop_outside && !g.contains(p) {
                    OUT
                } else {
                    g.cell_index(p) as u32
                }
            });
            self.cell_of = cell_of;
        }
        // Room for every point; the ones outside (OUT) are not placed.
        self.order.resize(n, 0);
        let order = crate::par::Scatter::new(&mut self.order);
        let placed = crate::par::sort_by_key_in_bands(
            &Cells(&self.cell_of),
            &mut self.cell_start[..cells],
            bands,
            // SAFETY: each slot is placed once, by the band that owns it.
            |slot, i| unsafe { order.write(slot, i) },
        );
        self.order.truncate(placed);
        self.cell_start[cells] = placed as u32;
        n - placed
    }

    /// The contiguous slot ranges (one per row, empty ones left out) that
    /// cover the cells within `reach` of `p`'s, as [`Grid::for_each_neighbour_range`]
    /// visits them: a fixed array, so a caller's loop over them keeps its
    /// counters in registers. `reach` is at most [`MAX_REACH`].
    #[inline(always)]
    pub fn neighbour_ranges(&self, p: Vec2) -> RowRanges {
        let mut out = RowRanges {
            ranges: [(0, 0); MAX_ROWS],
            len: 0,
        };
        let (cx, cy) = self.coords(p);
        self.push_rows(&mut out, (cx, cy), self.reach);
        if !self.periodic.is_open() {
            self.push_images(&mut out, (cx, cy));
        }
        out
    }

    /// Appends the rows of the cells within `r` of cell `(cx, cy)`.
    #[inline(always)]
    fn push_rows(&self, out: &mut RowRanges, (cx, cy): (usize, usize), r: usize) {
        let x0 = cx.saturating_sub(r);
        let x1 = (cx + r).min(self.nx - 1);
        let y0 = cy.saturating_sub(r);
        let y1 = (cy + r).min(self.ny - 1);
        for y in y0..=y1 {
            let row = y * self.nx;
            let s = self.cell_start[row + x0];
            let e = self.cell_start[row + x1 + 1];
            if s < e {
                out.ranges[out.len] = (s, e);
                out.len += 1;
            }
        }
    }

    /// Appends the rows around the images of cell `c` one period away
    /// across the seams its search reaches. Which images, and their cells,
    /// follow from the cell alone (a caller may reuse the ranges for every
    /// point of a cell): an image is searched where the cell's
    /// search comes within a cell of the seam, around the image of the
    /// cell's centre, one cell wider than a point's own search.
    #[cold]
    fn push_images(&self, out: &mut RowRanges, c: (usize, usize)) {
        let per = self.periodic;
        let r = self.reach;
        let centre = self.origin
            + Vec2::new(
                (c.0 as Real + 0.5) * self.cell,
                (c.1 as Real + 0.5) * self.cell,
            );
        // Per axis: no shift, then a shift of one period towards each seam
        // within reach (at most one of them: a period is longer than the
        // search).
        let shifts = |ci: usize, lo: Real, len: Real, o: Real| -> ([Real; 2], usize) {
            if len == 0.0 {
                return ([0.0, 0.0], 1);
            }
            let (ci, reach) = (ci as isize, r as isize + 1);
            let low = ((lo - o) * self.inv_cell).floor() as isize;
            let high = ((lo + len - o) * self.inv_cell).floor() as isize;
            if ci - reach <= low {
                ([0.0, len], 2)
            } else if ci + reach >= high {
                ([0.0, -len], 2)
            } else {
                ([0.0, 0.0], 1)
            }
        };
        let (sx, nx) = shifts(c.0, per.lo.x, per.len.x, self.origin.x);
        let (sy, ny) = shifts(c.1, per.lo.y, per.len.y, self.origin.y);
        for (i, &dx) in sx[..nx].iter().enumerate() {
            for (j, &dy) in sy[..ny].iter().enumerate() {
                if i + j > 0 {
                    let img = self.coords(centre + Vec2::new(dx, dy));
                    self.push_rows(out, img, r + 1);
                }
            }
        }
    }

    /// For points `x` sorted by [`Grid::sort`], the largest depth of a point
    /// below the top of its cell column's run of occupied cells (+y up),
    /// m: a liquid's depth that a drop above it does not add to. A run goes
    /// on across one empty cell (a cell of the fluid's grid is larger than
    /// a spacing, so one inside the liquid is seldom empty) and ends at two.
    /// `top` is scratch, one entry per cell.
    pub fn deepest_below_run_top(&self, x: &[Vec2], top: &mut Vec<Real>) -> Real {
        let (nx, ny) = (self.nx, self.ny);
        top.clear();
        top.resize(nx * ny, Real::NEG_INFINITY);
        for (c, t) in top.iter_mut().enumerate() {
            let (s, e) = (self.cell_start[c] as usize, self.cell_start[c + 1] as usize);
            *t = x[s..e].iter().fold(*t, |a, p| a.max(p.y));
        }
        let mut deepest: Real = 0.0;
        for cx in 0..nx {
            let (mut run, mut gap) = (Real::NEG_INFINITY, 2);
            for cy in (0..ny).rev() {
                let c = cy * nx + cx;
                if top[c] == Real::NEG_INFINITY {
                    gap += 1;
                    continue;
                }
                if gap >= 2 {
                    run = top[c];
                }
                gap = 0;
                let (s, e) = (self.cell_start[c] as usize, self.cell_start[c + 1] as usize);
                deepest = x[s..e].iter().fold(deepest, |d, p| d.max(run - p.y));
            }
        }
        deepest
    }

    /// Calls `f(range)` for the contiguous slot ranges (one per row) that
    /// cover the cells within `reach` of `p`'s (3×3 for reach 1).
    #[inline(always)]
    pub fn for_each_neighbour_range(&self, p: Vec2, f: impl FnMut(core::ops::Range<usize>)) {
        self.neighbour_ranges(p).iter().for_each(f);
    }
}

/// The points' cells as the keys of the sort (the item is the point's index).
struct Cells<'a>(&'a [u32]);

impl crate::par::Keyed for Cells<'_> {
    type Item = u32;
    #[inline(always)]
    fn each(&self, reverse: bool, mut f: impl FnMut(u32, u32)) {
        if reverse {
            (0..self.0.len()).rev().for_each(|i| f(self.0[i], i as u32));
        } else {
            (0..self.0.len()).for_each(|i| f(self.0[i], i as u32));
        }
    }
}

/// Gathers `v` into the order of `order` using `scratch`, without allocating
/// once both have reached capacity. An `order` shorter than `v` drops the
/// entries it does not name.
pub fn permute<T: Copy + Send + Sync + Default>(
    v: &mut Vec<T>,
    scratch: &mut Vec<T>,
    order: &[u32],
) {
    debug_assert!(order.len() <= v.len());
    scratch.clear();
    scratch.resize(order.len(), T::default());
    let src: &[T] = v;
    // A gather: each slot reads its own source, so in parallel it is the
    // same for any thread count.
    crate::par::map(scratch, |k| src[order[k] as usize]);
    core::mem::swap(v, scratch);
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Tiny deterministic generator for test data (xorshift).
    fn rng(seed: &mut u64) -> Real {
        *seed ^= *seed << 13;
        *seed ^= *seed >> 7;
        *seed ^= *seed << 17;
        (*seed >> 40) as Real / (1u64 << 24) as Real
    }

    fn check_against_brute_force(points: &[Vec2], grid_min: Vec2, grid_max: Vec2, radius: Real) {
        for split in [1, 2, 3] {
            check_split(points, grid_min, grid_max, radius, split);
        }
    }

    fn check_split(points: &[Vec2], grid_min: Vec2, grid_max: Vec2, radius: Real, split: usize) {
        let mut g = Grid::for_radius(grid_min, grid_max, radius, split);
        g.sort(points);
        let sorted: Vec<Vec2> = g.order.iter().map(|&o| points[o as usize]).collect();
        for (k, &p) in sorted.iter().enumerate() {
            let mut found = Vec::new();
            g.for_each_neighbour_range(p, |r| {
                for j in r {
                    if (sorted[j] - p).length_squared() < radius * radius {
                        found.push(g.order[j]);
                    }
                }
            });
            found.sort();
            let mut brute: Vec<u32> = (0..points.len() as u32)
                .filter(|&j| (points[j as usize] - p).length_squared() < radius * radius)
                .collect();
            brute.sort();
            assert_eq!(found, brute, "particle {} at {p:?}", g.order[k]);
        }
    }

    #[test]
    fn matches_brute_force_on_random_points() {
        let mut s = 0x9E3779B97F4A7C15u64;
        let pts: Vec<Vec2> = (0..2000)
            .map(|_| Vec2::new(rng(&mut s) * 3.0 - 1.0, rng(&mut s) * 2.0))
            .collect();
        check_against_brute_force(&pts, Vec2::new(-1.0, 0.0), Vec2::new(2.0, 2.0), 0.1);
        // A grid smaller than the cloud: outside points are clamped to the border.
        check_against_brute_force(&pts, Vec2::new(-0.5, 0.5), Vec2::new(1.0, 1.5), 0.1);
    }

    #[test]
    fn matches_brute_force_on_cell_edges() {
        // Points exactly on cell boundaries and corners, spaced by fractions
        // of the cell so that distances equal to the radius occur.
        let h = 0.25;
        let mut pts = Vec::new();
        for i in 0..=16 {
            for j in 0..=16 {
                pts.push(Vec2::new(i as Real * h * 0.5, j as Real * h * 0.5));
            }
        }
        check_against_brute_force(&pts, Vec2::new(0.0, 0.0), Vec2::new(2.0, 2.0), h);
    }

    #[test]
    fn sort_inside_drops_points_outside_the_box() {
        let pts = vec![
            Vec2::new(0.9, 0.9),
            Vec2::new(-0.1, 0.5),
            Vec2::new(0.2, 0.1),
            Vec2::new(0.5, Real::NAN),
            Vec2::new(0.5, 1.2),
        ];
        let mut g = Grid::new(Vec2::ZERO, Vec2::new(1.0, 1.0), 0.5);
        assert_eq!(g.sort_inside(&pts), 3);
        assert_eq!(g.order, vec![2, 0]);
        let mut v = vec![10, 11, 12, 13, 14];
        permute(&mut v, &mut Vec::new(), &g.order);
        assert_eq!(v, vec![12, 10]);
    }

    /// The banded sort against a plain stable sort by cell, for 1 to 7
    /// bands (what thread counts give): the same order and cell starts,
    /// with points outside the box dropped.
    #[test]
    fn banded_sort_is_the_stable_sort_for_any_band_count() {
        let mut s = 0x2545F4914F6CDD1Du64;
        let mut pts: Vec<Vec2> = (0..3000)
            .map(|_| Vec2::new(rng(&mut s) * 1.2 - 0.1, rng(&mut s) * 1.2 - 0.1))
            .collect();
        pts[17] = Vec2::new(Real::NAN, 0.5);
        let mut g = Grid::new(Vec2::ZERO, Vec2::new(1.0, 1.0), 0.07);
        let inside: Vec<u32> = (0..pts.len() as u32)
            .filter(|&i| g.contains(pts[i as usize]))
            .collect();
        let mut want = inside.clone();
        want.sort_by_key(|&i| (g.cell_index(pts[i as usize]), i));
        let (nx, ny) = g.dims();
        let mut want_start = vec![0u32; nx * ny + 1];
        for &i in &inside {
            want_start[g.cell_index(pts[i as usize]) + 1] += 1;
        }
        for c in 0..nx * ny {
            want_start[c + 1] += want_start[c];
        }
        assert!(inside.len() < pts.len() && inside.len() > 2000);
        for bands in 1..=7 {
            let dropped = g.sort_impl(&pts, true, bands);
            assert_eq!(dropped, pts.len() - inside.len(), "{bands} bands");
            assert_eq!(g.order, want, "{bands} bands");
            assert_eq!(g.cell_start, want_start, "{bands} bands");
        }
    }

    #[test]
    fn sort_is_a_stable_permutation() {
        let pts = vec![
            Vec2::new(0.9, 0.9),
            Vec2::new(0.1, 0.1),
            Vec2::new(0.15, 0.12),
            Vec2::new(0.9, 0.1),
        ];
        let mut g = Grid::new(Vec2::ZERO, Vec2::new(1.0, 1.0), 0.5);
        g.sort(&pts);
        assert_eq!(g.order, vec![1, 2, 3, 0]);
    }

    #[test]
    fn deepest_below_run_top_leaves_out_drops_above_a_gap() {
        // A pool 0.4 m deep on a 0.02 m lattice, and a drop at 0.7 m: two
        // empty 0.05 m cells and more between them.
        let dx = 0.02;
        let mut pts = Vec::new();
        for i in 0..20 {
            for j in 0..20 {
                pts.push(Vec2::new(0.01 + i as Real * dx, 0.01 + j as Real * dx));
            }
        }
        pts.push(Vec2::new(0.2, 0.7));
        let sorted = |g: &mut Grid, pts: &[Vec2]| -> Vec<Vec2> {
            g.sort(pts);
            g.order.iter().map(|&k| pts[k as usize]).collect()
        };
        let mut g = Grid::new(Vec2::ZERO, Vec2::new(1.0, 1.0), 0.05);
        let x = sorted(&mut g, &pts);
        let d = g.deepest_below_run_top(&x, &mut Vec::new());
        assert!((d - 0.38).abs() < 1e-6, "pool depth {d}, expected 0.38 m");
        // A drop one empty cell above the pool joins it (the run goes on).
        pts.pop();
        pts.push(Vec2::new(0.2, 0.47));
        let x = sorted(&mut g, &pts);
        let d = g.deepest_below_run_top(&x, &mut Vec::new());
        assert!((d - 0.46).abs() < 1e-6, "depth {d}, expected 0.46 m");
    }
}
