//! The wall guard: the last resort that keeps particles inside walls.
//!
//! The pressure response keeps particles out in practice, but nothing in SPH
//! guarantees it. Every substep the guard checks each particle's path
//! against the wall segments near it and puts a particle that crossed one
//! back on the fluid side, counting it.

use crate::geometry::{path_hits_segment, Segment};
use crate::grid::Grid;
use crate::math::{Real, Vec2};

/// Finds particles whose path crossed a wall and puts them back.
#[derive(Clone, Debug)]
pub struct WallGuard {
    segments: Vec<Segment>,
    /// Segment indices per grid cell (CSR); a segment is listed in every cell
    /// its bounding box, grown by one cell, touches.
    cell_start: Vec<u32>,
    cell_segments: Vec<u32>,
    grid: Grid,
    /// Extra distance a put-back particle is moved past its mirror image, m.
    offset: Real,
}

impl WallGuard {
    pub fn new(segments: Vec<Segment>, grid: Grid, spacing: Real) -> Self {
        let (nx, ny) = grid.dims();
        let mut lists: Vec<Vec<u32>> = vec![Vec::new(); nx * ny];
        for (si, s) in segments.iter().enumerate() {
            let lo = s.a.min(s.b);
            let hi = s.a.max(s.b);
            let (x0, y0) = grid.coords(lo);
            let (x1, y1) = grid.coords(hi);
            for cy in y0.saturating_sub(1)..=(y1 + 1).min(ny - 1) {
                for cx in x0.saturating_sub(1)..=(x1 + 1).min(nx - 1) {
                    lists[cy * nx + cx].push(si as u32);
                }
            }
        }
        let mut cell_start = Vec::with_capacity(nx * ny + 1);
        let mut cell_segments = Vec::new();
        cell_start.push(0);
        for l in &lists {
            cell_segments.extend_from_slice(l);
            cell_start.push(cell_segments.len() as u32);
        }
        WallGuard {
            segments,
            cell_start,
            cell_segments,
            grid,
            offset: 0.05 * spacing,
        }
    }

    pub fn segments(&self) -> &[Segment] {
        &self.segments
    }

    /// First wall crossed on the way `p0 → p1`, as (segment, path parameter).
    #[inline]
    fn first_hit(&self, p0: Vec2, p1: Vec2) -> Option<(usize, Real)> {
        let c = self.grid.cell_index(p1);
        let near =
            &self.cell_segments[self.cell_start[c] as usize..self.cell_start[c + 1] as usize];
        // The cell lists are complete for moves shorter than one cell; a
        // longer move (never under the CFL limit) checks every segment.
        let long = (p1 - p0).length_squared() >= self.grid.cell_size() * self.grid.cell_size();
        if long {
            self.first_hit_among(p0, p1, 0..self.segments.len() as u32)
        } else if near.is_empty() {
            // Most particles: no wall near the end of their move.
            None
        } else {
            self.first_hit_among(p0, p1, near.iter().copied())
        }
    }

    /// [`WallGuard::first_hit`] among the segments `candidates`.
    fn first_hit_among(
        &self,
        p0: Vec2,
        p1: Vec2,
        candidates: impl Iterator<Item = u32>,
    ) -> Option<(usize, Real)> {
        let mut best: Option<(usize, Real)> = None;
        for si in candidates {
            let s = &self.segments[si as usize];
            // Only crossings from the fluid side count; a particle already on
            // a wall's back side (e.g. outside an open outline) may move freely.
            if s.side(p0) < 0.0 || s.side(p1) >= 0.0 {
                continue;
            }
            if let Some(t) = path_hits_segment(p0, p1, s) {
                if best.is_none_or(|(_, bt)| t < bt) {
                    best = Some((si as usize, t));
                }
            }
        }
        best
    }

    /// Checks the move `p0 → *p1`; if it crossed a wall, moves the particle
    /// back to the fluid side, removes its velocity into the wall and
    /// returns true. Movement per substep is below one cell (CFL), which is
    /// what makes the one-cell lookup complete.
    #[inline]
    pub fn correct(&self, p0: Vec2, p1: &mut Vec2, v: &mut Vec2) -> bool {
        if self.segments.is_empty() {
            return false;
        }
        let mut corrected = false;
        for _ in 0..4 {
            let Some((si, _)) = self.first_hit(p0, *p1) else {
                return corrected;
            };
            let s = &self.segments[si];
            let n = s.normal();
            // Mirror the overshoot back into the fluid (plus a small offset),
            // rather than projecting onto the wall: two particles that cross
            // at different depths stay apart instead of landing on the same
            // point, where the kernel gradient vanishes and they would stick.
            let depth = -s.side(*p1);
            *p1 += n * (2.0 * depth + self.offset);
            let vn = v.dot(n);
            if vn < 0.0 {
                *v -= n * vn;
            }
            corrected = true;
        }
        // Still crossing after four corrections (a sharp corner): return to
        // the start of the substep, which was on the fluid side.
        if self.first_hit(p0, *p1).is_some() {
            *p1 = p0;
            *v = Vec2::ZERO;
        }
        true
    }
}
