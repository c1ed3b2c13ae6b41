//! Liquid levels read from the volume the liquid holds in columns, not
//! from its top particle.
//!
//! SPH liquid at rest is not a lattice of spacing dx: next to walls and
//! at the free surface its particles sit closer than dx, so "the top
//! particle plus half a spacing" reads below the liquid's level by a
//! fraction of a spacing (more for PBF than DFSPH; docs/validation.md).
//! The volume a column holds, m/ρ₀ per particle, does not depend on how
//! its particles are packed. The level of a column is the height at which
//! the container's cross-section in that column holds that volume. For
//! liquid at rest in a flat tank that is N·(m/ρ₀)/width, which is also the
//! depth hydrostatics gives from the floor's load (p = ρ₀ g h at the
//! floor carries the weight of all N particles).
//!
//! Columns carry tent (hat) weights, 1 − |u − c|/s, centred s apart: a
//! partition of unity. A row of particles then puts the same weight into
//! a column at any offset, where a hard strip gains or loses a whole
//! particle each time a row shifts across its edge.

use crate::geometry::{centroid, clip_half_plane, signed_area};
use crate::math::{Real, Vec2};

/// A row of columns along `across`: centres `first + k·step` for k in
/// `0..count`, each with tent weights of half-width `step`.
pub(crate) struct Columns {
    /// The level's direction (against gravity), unit.
    pub up: Vec2,
    /// Across the columns: a unit vector perpendicular to `up`.
    pub across: Vec2,
    /// Centre of column 0 along `across`, m.
    pub first: Real,
    /// Distance between centres, and the tents' half-width, m.
    pub step: Real,
    /// Number of columns.
    pub count: usize,
}

impl Columns {
    /// Column k's centre along `across`, m.
    pub fn centre(&self, k: usize) -> Real {
        self.first + k as Real * self.step
    }

    /// Column k's support along `across`: where its weight is not zero, m.
    pub fn span(&self, k: usize) -> (Real, Real) {
        let c = self.centre(k);
        (c - self.step, c + self.step)
    }

    /// The level of each column along `up` (a height: the dot product of a
    /// point on it with `up`), m, for liquid particles at `points` of area
    /// `area` (m/ρ₀, m²) each; `None` where a column holds no liquid.
    ///
    /// In each column only the liquid that rises from its lowest particle
    /// without a gap of more than `gap` m counts: droplets and spray above
    /// the pool are not its level. The column's floor is the container
    /// `outline` (world vertices); without one (an open outline), a flat
    /// floor half a particle (√area / 2) below the column's lowest particle.
    pub fn levels(
        &self,
        outline: Option<&[Vec2]>,
        points: impl Iterator<Item = Vec2>,
        area: Real,
        gap: Real,
    ) -> Vec<Option<Real>> {
        self.levels_above(outline, None, points, area, gap)
    }

    /// [`Columns::levels`] counting only the liquid above the height
    /// `cut` along `up` (m), and the region above it: a particle is taken
    /// as a square of its area, so one that straddles the cut counts for
    /// the part of it above. Beside a floating body, cut at its bottom,
    /// this reads the layer the body displaces, whatever the liquid below
    /// it does.
    pub fn levels_above(
        &self,
        outline: Option<&[Vec2]>,
        cut: Option<Real>,
        points: impl Iterator<Item = Vec2>,
        area: Real,
        gap: Real,
    ) -> Vec<Option<Real>> {
        let side = area.sqrt();
        let share = |h: Real| match cut {
            Some(c) => ((h + 0.5 * side - c) / side).clamp(0.0, 1.0),
            None => 1.0,
        };
        let mut samples: Vec<Vec<(Real, Real)>> = vec![Vec::new(); self.count];
        for p in points {
            let t = (p.dot(self.across) - self.first) / self.step;
            if !(t > -1.0 && t < self.count as Real) {
                continue;
            }
            let k = t.floor();
            let frac = t - k;
            let h = p.dot(self.up);
            let above = share(h);
            if above <= 0.0 {
                continue;
            }
            let k = k as isize;
            if k >= 0 {
                samples[k as usize].push((h, (1.0 - frac) * above));
            }
            if k + 1 < self.count as isize {
                samples[(k + 1) as usize].push((h, frac * above));
            }
        }
        samples
            .into_iter()
            .enumerate()
            .map(|(k, mut s)| {
                s.sort_by(|a, b| a.0.total_cmp(&b.0));
                let (&(lowest, _), _) = s.split_first()?;
                let mut top = lowest;
                let mut weight = 0.0;
                for &(h, w) in &s {
                    if h - top > gap {
                        break;
                    }
                    top = h;
                    weight += w;
                }
                let floor = outline.map(<[Vec2]>::to_vec).unwrap_or_else(|| {
                    let bottom = cut.unwrap_or(lowest - 0.5 * side);
                    let (a, b) = self.span(k);
                    // Headroom: packed closer than their area, the
                    // particles may hold more than the span they cover.
                    let height = top - bottom + 4.0 * gap + 1.0;
                    [
                        (a, bottom),
                        (b, bottom),
                        (b, bottom + height),
                        (a, bottom + height),
                    ]
                    .map(|(u, h)| self.across * u + self.up * h)
                    .to_vec()
                });
                let floor = match cut {
                    Some(c) => clip_half_plane(&floor, -self.up, -c),
                    None => floor,
                };
                self.level_holding(k, &floor, weight * area)
            })
            .collect()
    }

    /// The height along `up` at which column k's part of the region
    /// `outline` below it holds the tent-weighted area `volume`, m (the
    /// held area only grows with the height, so the root is bracketed); the top of
    /// the region where it holds less. `None` where the column misses the
    /// region or `volume` is zero.
    fn level_holding(&self, k: usize, outline: &[Vec2], volume: Real) -> Option<Real> {
        let c = self.centre(k);
        // The tent is linear on either side of its centre, and the integral
        // of a linear function over a polygon is its area times the value
        // at its centroid.
        let halves = [
            clip_half_plane(
                &clip_half_plane(outline, self.across, c),
                -self.across,
                -(c - self.step),
            ),
            clip_half_plane(
                &clip_half_plane(outline, -self.across, -c),
                self.across,
                c + self.step,
            ),
        ];
        let held = |h: Real| -> Real {
            halves
                .iter()
                .map(|half| {
                    let part = clip_half_plane(half, self.up, h);
                    let a = signed_area(&part).abs();
                    if a <= 0.0 {
                        return 0.0;
                    }
                    let u = centroid(&part).dot(self.across);
                    a * (1.0 - (u - c).abs() / self.step).max(0.0)
                })
                .sum()
        };
        let (lo, hi) = halves
            .iter()
            .flatten()
            .fold((Real::MAX, Real::MIN), |(a, b), p| {
                (a.min(p.dot(self.up)), b.max(p.dot(self.up)))
            });
        if volume <= 0.0 || lo > hi {
            return None;
        }
        let full = held(hi);
        if full <= volume {
            return Some(hi);
        }
        // Regula falsi with the Illinois rule: the held area is linear in
        // the height wherever the walls are straight, so a few evaluations
        // do what bisection takes 20–40 for. Stops at 1e-5 of the volume.
        let (mut a, mut fa) = (lo, -volume);
        let (mut b, mut fb) = (hi, full - volume);
        let mut last = 0i8;
        for _ in 0..60 {
            let c = (a * fb - b * fa) / (fb - fa);
            let c = if c > a && c < b { c } else { 0.5 * (a + b) };
            if c <= a || c >= b {
                break;
            }
            let fc = held(c) - volume;
            if fc.abs() <= 1e-5 * volume {
                return Some(c);
            }
            if fc < 0.0 {
                (a, fa) = (c, fc);
                if last < 0 {
                    fb *= 0.5;
                }
                last = -1;
            } else {
                (b, fb) = (c, fc);
                if last > 0 {
                    fa *= 0.5;
                }
                last = 1;
            }
        }
        Some(0.5 * (a + b))
    }
}

/// The median of `v` (sorted in place); `None` when empty.
pub(crate) fn median(v: &mut [Real]) -> Option<Real> {
    v.sort_by(|a, b| a.total_cmp(b));
    let m = v.len();
    match m {
        0 => None,
        _ if m % 2 == 1 => Some(v[m / 2]),
        _ => Some(0.5 * (v[m / 2 - 1] + v[m / 2])),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn columns(first: Real, step: Real, count: usize) -> Columns {
        Columns {
            up: Vec2::new(0.0, 1.0),
            across: Vec2::new(1.0, 0.0),
            first,
            step,
            count,
        }
    }

    /// A lattice of spacing `dx` filling [x0, x1] × [0, depth].
    fn lattice(x0: Real, x1: Real, depth: Real, dx: Real, offset: Real) -> Vec<Vec2> {
        let (nx, ny) = (
            ((x1 - x0) / dx).round() as usize,
            (depth / dx).round() as usize,
        );
        (0..ny)
            .flat_map(|j| {
                (0..nx)
                    .map(move |i| Vec2::new(x0 + (i as Real + offset) * dx, (j as Real + 0.5) * dx))
            })
            .collect()
    }

    #[test]
    fn a_lattice_reads_its_depth_in_every_column_at_any_offset() {
        // A tank 0.3 m wide, 0.15 m of liquid at dx = 0.01: every column,
        // the ones centred on the walls included, reads 0.15 m, with the
        // lattice shifted by any part of a spacing (a hard strip two
        // spacings wide would gain or lose a particle per row).
        let tank = [
            Vec2::new(0.0, 0.0),
            Vec2::new(0.3, 0.0),
            Vec2::new(0.3, 0.4),
            Vec2::new(0.0, 0.4),
        ];
        for offset in [0.5, 0.3, 0.7] {
            let pts = lattice(0.0, 0.3, 0.15, 0.01, offset);
            let cols = columns(0.0, 0.02, 16);
            let levels = cols.levels(Some(&tank), pts.into_iter(), 1e-4, 0.02);
            for (k, l) in levels.iter().enumerate().skip(1).take(14) {
                let l = l.expect("liquid in every column");
                assert!((l - 0.15).abs() < 1e-4, "offset {offset}, column {k}: {l}");
            }
        }
    }

    #[test]
    fn a_sloped_floor_is_followed() {
        // A wedge floor y = 0.5·x: a column centred at x = 0.2 holding
        // liquid up to y = 0.3 has tent-weighted area 0.02·(0.3 − 0.1)
        // (the floor is linear, so the tent's mean floor is its centre's).
        let wedge = [
            Vec2::new(0.0, 0.0),
            Vec2::new(0.4, 0.2),
            Vec2::new(0.4, 1.0),
            Vec2::new(0.0, 1.0),
        ];
        let cols = columns(0.2, 0.02, 1);
        let l = cols.level_holding(0, &wedge, 0.02 * 0.2).unwrap();
        assert!((l - 0.3).abs() < 1e-5, "{l}");
    }

    #[test]
    fn spray_above_a_gap_is_not_level() {
        let tank = [
            Vec2::new(0.0, 0.0),
            Vec2::new(0.3, 0.0),
            Vec2::new(0.3, 0.4),
            Vec2::new(0.0, 0.4),
        ];
        let mut pts = lattice(0.0, 0.3, 0.1, 0.01, 0.5);
        pts.extend((0..30).map(|i| Vec2::new(0.005 + 0.01 * i as Real, 0.3)));
        let levels = columns(0.0, 0.02, 16).levels(Some(&tank), pts.into_iter(), 1e-4, 0.02);
        let l = levels[7].unwrap();
        assert!((l - 0.1).abs() < 1e-4, "{l}");
    }

    #[test]
    fn without_an_outline_the_floor_is_under_the_lowest_particle() {
        let pts = lattice(0.0, 0.3, 0.15, 0.01, 0.5);
        let l = columns(0.1, 0.02, 1).levels(None, pts.into_iter(), 1e-4, 0.02)[0].unwrap();
        assert!((l - 0.15).abs() < 1e-4, "{l}");
    }

    #[test]
    fn median_of_odd_and_even() {
        assert_eq!(median(&mut [3.0, 1.0, 2.0]), Some(2.0));
        assert_eq!(median(&mut [4.0, 1.0, 2.0, 3.0]), Some(2.5));
        assert_eq!(median(&mut []), None);
    }
}
