//! Measurements of a world's state, for the runner, benchmarks and tests.
//! None of these change the simulation.

mod blobs;
pub mod bodies;
mod level;

pub use blobs::{blobs, blobs_and_main_body, blobs_of, Blobs};

use crate::grid::Grid;
use crate::kernel::SmoothingKernel;
use crate::math::{Real, Vec2};
use crate::world::World;

/// Total kinetic energy Σ ½ m v², J per metre of depth.
pub fn kinetic_energy(w: &World) -> f64 {
    let f = w.fluid();
    0.5 * f.mass as f64 * f.v.iter().map(|v| v.length_squared() as f64).sum::<f64>()
}

/// Largest speed, m/s.
pub fn max_speed(w: &World) -> Real {
    w.fluid()
        .v
        .iter()
        .fold(0.0, |m: Real, v| m.max(v.length()))
        .max(0.0)
}

/// Density error as compression, max(ρᵢ − ρ₀, 0)/ρ₀: (mean, max) over all
/// particles. Expansion is not counted: particles at a free surface have a
/// deficient kernel sum and read low without being stretched.
pub fn density_error(w: &World) -> (Real, Real) {
    let f = w.fluid();
    let rho0 = w.params().rest_density;
    if f.is_empty() {
        return (0.0, 0.0);
    }
    let mut sum = 0.0f64;
    let mut max: Real = 0.0;
    for &r in &f.rho {
        let e = ((r - rho0) / rho0).max(0.0);
        sum += e as f64;
        max = max.max(e);
    }
    ((sum / f.len() as f64) as Real, max)
}

/// Labels of the largest connected body of liquid: particles linked when
/// closer than `link` metres. Returns a mask over particle slots.
pub fn main_body(w: &World, link: Real) -> Vec<bool> {
    Components::of(&w.fluid().x, link).largest_mask()
}

/// The connected components of points linked when closer than a distance.
struct Components {
    /// For each point the lowest index in its component.
    label: Vec<u32>,
    /// For each index the points labelled with it (zero for all but the
    /// lowest index of each component).
    size: Vec<u32>,
}

impl Components {
    /// The components of `x`, linked when closer than `link` metres.
    fn of(x: &[Vec2], link: Real) -> Components {
        let n = x.len();
        let mut parent: Vec<u32> = (0..n as u32).collect();
        fn find(p: &mut [u32], mut i: u32) -> u32 {
            while p[i as usize] != i {
                p[i as usize] = p[p[i as usize] as usize];
                i = p[i as usize];
            }
            i
        }
        // Its own grid: the solver's lists may be stale (after a burst).
        for_each_pair_within(x, link, |i, j| {
            let (a, b) = (find(&mut parent, i as u32), find(&mut parent, j as u32));
            if a != b {
                parent[a.max(b) as usize] = a.min(b);
            }
        });
        let label: Vec<u32> = (0..n).map(|i| find(&mut parent, i as u32)).collect();
        let mut size = vec![0u32; n];
        for &r in &label {
            size[r as usize] += 1;
        }
        Components { label, size }
    }

    /// How many components there are.
    fn count(&self) -> usize {
        self.size.iter().filter(|&&s| s > 0).count()
    }

    /// The label of the largest component (of equal ones, the lowest);
    /// `None` with no points.
    fn largest(&self) -> Option<u32> {
        (0..self.size.len())
            .max_by_key(|&i| (self.size[i], core::cmp::Reverse(i)))
            .map(|i| i as u32)
    }

    /// A mask of the largest component's points (empty with no points).
    fn largest_mask(&self) -> Vec<bool> {
        let Some(biggest) = self.largest() else {
            return Vec::new();
        };
        self.label.iter().map(|&r| r == biggest).collect()
    }
}

/// Calls `f(i, j)` once for every pair i < j of points closer than
/// `radius`, through a grid of its own (cells no smaller than `radius`,
/// and at most 2048 × 2048 of them however far a droplet has flown).
fn for_each_pair_within(x: &[Vec2], radius: Real, mut f: impl FnMut(usize, usize)) {
    if x.is_empty() {
        return;
    }
    let (lo, hi) = x
        .iter()
        .fold((x[0], x[0]), |(a, b), p| (a.min(*p), b.max(*p)));
    let cell = radius.max((hi.x - lo.x).max(hi.y - lo.y) / 2048.0);
    let mut g = Grid::new(lo, hi, cell);
    g.sort(x);
    let r2 = radius * radius;
    for &i in &g.order {
        let i = i as usize;
        g.for_each_neighbour_range(x[i], |r| {
            for &j in &g.order[r] {
                let j = j as usize;
                if j > i && (x[i] - x[j]).length_squared() < r2 {
                    f(i, j);
                }
            }
        });
    }
}

/// Dam-break front: the largest x of the main body, m.
pub fn surge_front(w: &World, body: &[bool]) -> Real {
    let f = w.fluid();
    (0..f.len())
        .filter(|&i| body[i])
        .map(|i| f.x[i].x)
        .fold(Real::MIN, Real::max)
}

/// Free-surface height at the world x position `x` (a wave gauge), m: the
/// top of the highest particle of the main body of liquid (half a spacing
/// above its centre) in the column two spacings wide centred on `x`.
/// `None` where that column holds none of it.
pub fn surface_height(w: &World, body: &[bool], x: Real) -> Option<Real> {
    let f = w.fluid();
    let dx = w.params().spacing;
    (0..f.len())
        .filter(|&i| body.get(i).copied().unwrap_or(false) && (f.x[i].x - x).abs() < dx)
        .map(|i| f.x[i].y)
        .reduce(Real::max)
        .map(|y| y + 0.5 * dx)
}

/// Residual column height at a wall at `wall_x`: the highest particle of
/// the main body within two spacings of the wall, m above `floor_y`.
pub fn column_height(w: &World, body: &[bool], wall_x: Real, floor_y: Real) -> Real {
    let f = w.fluid();
    let band = 2.0 * w.params().spacing;
    (0..f.len())
        .filter(|&i| body[i] && (f.x[i].x - wall_x).abs() < band)
        .map(|i| f.x[i].y - floor_y)
        .fold(0.0, Real::max)
}

/// SPH (Shepard-normalised) estimate of the fluid pressure at `x`, Pa:
/// Σⱼ Vⱼ pⱼ Wⱼ / Σⱼ Vⱼ Wⱼ with Vⱼ = m/ρⱼ; `None` where no particle is near.
pub fn pressure_at(w: &World, x: Vec2) -> Option<Real> {
    let f = w.fluid();
    let p = w.params();
    let grid = &w.neighbourhood().grid;
    crate::with_kernel!(p.kernel, p.support, |k| {
        let (mut num, mut den) = (0.0f64, 0.0f64);
        grid.for_each_neighbour_range(x, |r| {
            for j in r {
                let wj = k.w((x - f.x[j]).length());
                if wj > 0.0 {
                    let vj = (f.mass / f.rho[j]) as f64;
                    num += vj * (f.p[j] * wj) as f64;
                    den += vj * wj as f64;
                }
            }
        });
        (den > 0.0).then(|| (num / den) as Real)
    })
}

/// Median, over particles, of the number of other particles within
/// `radius` m: the compression figure of the benchmarks compares it at the
/// start and end of a run.
pub fn median_neighbour_count(w: &World, radius: Real) -> f64 {
    let x = &w.fluid().x;
    if x.is_empty() {
        return 0.0;
    }
    let mut counts = vec![0u32; x.len()];
    for_each_pair_within(x, radius, |i, j| {
        counts[i] += 1;
        counts[j] += 1;
    });
    counts.sort_unstable();
    let n = counts.len();
    if n % 2 == 1 {
        counts[n / 2] as f64
    } else {
        0.5 * (counts[n / 2 - 1] + counts[n / 2]) as f64
    }
}

/// Particles outside every closed container at its current pose. Zero
/// while no outlet is open: the walls must never leak. (Liquid that left
/// through an open outlet and has not yet fallen out of the domain counts.)
pub fn particles_outside(w: &World) -> usize {
    let closed: Vec<_> = w.containers().iter().filter(|c| c.closed).collect();
    if closed.is_empty() {
        return 0;
    }
    w.fluid()
        .x
        .iter()
        .filter(|&&p| !closed.iter().any(|c| c.contains(p)))
        .count()
}

/// Liquid in closed container `index`: the particles inside times the
/// volume of one (dx²), m² per metre of depth (m³ per metre). Zero for an
/// open outline or an index past the end.
pub fn liquid_volume(w: &World, index: usize) -> Real {
    let Some(c) = w.containers().get(index) else {
        return 0.0;
    };
    c.liquid_volume(&w.fluid().x, w.params().spacing)
}

/// "Up" for the fill level: against gravity, or the container's own up when
/// there is almost none.
fn up_direction(w: &World, index: usize) -> Vec2 {
    let g = w.gravity_now();
    if g.length() > 1e-3 {
        -g.normalized_or_zero()
    } else {
        let c = &w.containers()[index];
        c.pose
            .apply_vector(Vec2::new(0.0, 1.0))
            .normalized_or_zero()
    }
}

/// Width of the columns the fill level is read in (the spacing of their
/// centres), in particle spacings.
pub const FILL_COLUMN_SPACINGS: Real = 2.0;

/// Fill level of closed container `index`, m: the height of the free
/// surface above the container's lowest point, measured along "up"
/// (against gravity).
///
/// The container is cut into columns about two spacings apart; in each,
/// the level is the height at which the container's cross-section holds
/// the column's share of the main body of liquid, m/ρ₀ per particle
/// (`measure/level.rs` says why: reading the top particle sits low). The fill level
/// is the median over the columns that hold liquid: droplets are not part
/// of the main body, and a splash or the falling jet raises a few columns,
/// not the median. Columns under a floating body are left out (the liquid
/// there ends at its hull), unless all are.
/// `None` when the container holds no liquid.
pub fn fill_level(w: &World, index: usize, body: &[bool]) -> Option<Real> {
    let c = w.containers().get(index)?;
    if !c.closed {
        return None;
    }
    let dx = w.params().spacing;
    let up = up_direction(w, index);
    let across = up.perp();
    let outline = c.world_outline();
    let floor = outline.iter().map(|p| p.dot(up)).fold(Real::MAX, Real::min);
    let (u0, u1) = bodies::extent(&outline, across);
    let count = ((u1 - u0) / (FILL_COLUMN_SPACINGS * dx)).ceil().max(1.0) as usize;
    let columns = level::Columns {
        up,
        across,
        first: u0,
        step: (u1 - u0) / count as Real,
        count: count + 1,
    };
    let f = w.fluid();
    let liquid = (0..f.len())
        .filter(|&i| body.get(i).copied().unwrap_or(false) && c.contains(f.x[i]))
        .map(|i| f.x[i]);
    let area = f.mass / w.params().rest_density;
    let levels = columns.levels(Some(&outline), liquid, area, 2.0 * dx);
    // Columns under or over a body: the liquid there ends at the body's
    // hull, not at the free surface (a boat covering most of the tank would
    // otherwise give the level of its bottom). Left out unless every
    // column with liquid is covered.
    let spans: Vec<(Real, Real)> = w
        .bodies()
        .iter()
        .map(|bd| bodies::extent(&bd.world_outline(), across))
        .collect();
    let covered = |k: usize| {
        let (a, b) = columns.span(k);
        spans.iter().any(|&(lo, hi)| lo < b && hi > a)
    };
    let mut open: Vec<Real> = (0..columns.count)
        .filter(|&k| !covered(k))
        .filter_map(|k| levels[k])
        .collect();
    if open.is_empty() {
        open = levels.into_iter().flatten().collect();
    }
    level::median(&mut open).map(|m| m - floor)
}

/// Pressure at each probe of container `index` (at its current pose), Pa.
pub fn probe_pressures(w: &World, index: usize) -> Vec<Option<Real>> {
    let Some(c) = w.containers().get(index) else {
        return Vec::new();
    };
    c.probes
        .iter()
        .map(|&p| pressure_at(w, c.pose.apply(p)))
        .collect()
}
