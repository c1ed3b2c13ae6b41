//! Blobs: how many separate bodies the liquid is in, and the size and
//! shape of the largest (issue 15's readouts for drops and splashes).
//!
//! Particles closer than [`LINK`] spacings belong to one blob (the link of
//! [`super::main_body`] as the tests use it), so a lone particle in a spray
//! is a blob of its own. A blob's area is its particles' N dx², the liquid
//! it holds. Its perimeter P is the length of its outline: the contour at
//! which its colour field c(x) = dx² Σⱼ W(|x − xⱼ|) (the cubic spline with
//! support 3 dx: narrower kernels leave the staircase of a lattice-sampled
//! disk in the contour, 2.3 % too long at 2 dx against 0.6 % at 3 dx)
//! falls to the value it has half a spacing outside a flat surface
//! of the square lattice (the outline of the area the particles stand for),
//! traced by marching squares on a grid of half spacings (Lorensen & Cline
//! 1987's method in 2D) with the crossings interpolated linearly along the
//! cell edges. The circularity 4πA/P² is 1 for a disk, π/4 for a square and
//! 2π/9 for a 2:1 rectangle (a little more: the field rounds corners to
//! a radius of one to two spacings); an outline traced along the particles'
//! staircase instead would read π/4 for every shape. A blob of a few
//! particles, whose field never reaches the level, has no outline: its
//! perimeter and circularity read 0.

use super::Components;
use crate::kernel::{CubicSpline, SmoothingKernel};
use crate::math::{Real, Vec2};
use crate::world::World;

/// Particles closer than this many spacings are in one blob.
pub const LINK: Real = 2.0;

/// The colour field's kernel support, in spacings (see the module).
const FIELD_SUPPORT: Real = 3.0;

/// Samples of the colour field per spacing on the perimeter's grid.
const SAMPLES: usize = 2;

/// Most samples of the perimeter's grid: a blob spread wider than this
/// allows at [`SAMPLES`] per spacing (a compact one of 50,000 particles
/// needs 200,000 samples; a chain of particles flung across the domain
/// could need billions) is sampled more coarsely, so the work stays
/// bounded and its perimeter reads less exactly.
const MAX_SAMPLES: usize = 1 << 22;

/// What [`blobs`] reads.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Blobs {
    /// Separate blobs (a lone particle is one).
    pub count: usize,
    /// Particles of the largest blob.
    pub largest_particles: usize,
    /// The largest blob's area N dx², m² (per metre of depth: m³/m).
    pub largest_area: Real,
    /// Its outline's length, m (0 for a blob too small to have one).
    pub largest_perimeter: Real,
    /// Its circularity 4πA/P² (1 for a disk; 0 without an outline).
    pub largest_circularity: Real,
}

/// The blobs of a world's liquid (see the module).
pub fn blobs(w: &World) -> Blobs {
    blobs_of(&w.fluid().x, w.params().spacing)
}

/// The blobs of a world's liquid and the mask of its largest body, as
/// [`super::main_body`] gives it with a link of 2 spacings, from
/// one pass over the particles.
pub fn blobs_and_main_body(w: &World) -> (Blobs, Vec<bool>) {
    let (x, dx) = (&w.fluid().x, w.params().spacing);
    let c = Components::of(x, LINK * dx);
    (summarise(x, dx, &c), c.largest_mask())
}

/// The blobs of particles at `x` with spacing `dx` m.
pub fn blobs_of(x: &[Vec2], dx: Real) -> Blobs {
    summarise(x, dx, &Components::of(x, LINK * dx))
}

/// The count of `c`'s components, and the size and shape of its largest.
fn summarise(x: &[Vec2], dx: Real, c: &Components) -> Blobs {
    let Some(biggest) = c.largest() else {
        return Blobs::default();
    };
    let members: Vec<Vec2> = x
        .iter()
        .zip(&c.label)
        .filter(|(_, &r)| r == biggest)
        .map(|(p, _)| *p)
        .collect();
    let area = members.len() as Real * dx * dx;
    let perimeter = outline_length(&members, dx);
    Blobs {
        count: c.count(),
        largest_particles: members.len(),
        largest_area: area,
        largest_perimeter: perimeter,
        largest_circularity: if perimeter > 0.0 {
            4.0 * core::f32::consts::PI * area / (perimeter * perimeter)
        } else {
            0.0
        },
    }
}

/// The colour field's value half a spacing outside a flat surface of the
/// square lattice (rows y = 0, −dx, −2dx, … filled), averaged along it.
fn surface_level(k: &CubicSpline, dx: Real) -> Real {
    let reach = (k.support() / dx).ceil() as i32 + 1;
    let samples = 16;
    let mut sum = 0.0;
    for s in 0..samples {
        let p = Vec2::new((s as Real + 0.5) / samples as Real * dx, 0.5 * dx);
        for row in 0..=reach {
            for col in -reach..=reach + 1 {
                let q = Vec2::new(col as Real * dx, -(row as Real) * dx);
                sum += k.w((p - q).length());
            }
        }
    }
    sum * dx * dx / samples as Real
}

/// The length of the outline of particles `x` (spacing `dx`), m: the
/// contour of their colour field at [`surface_level`] (see the module).
fn outline_length(x: &[Vec2], dx: Real) -> Real {
    let k = CubicSpline::new(FIELD_SUPPORT * dx);
    let level = surface_level(&k, dx);
    let (lo, hi) = x
        .iter()
        .fold((x[0], x[0]), |(a, b), p| (a.min(*p), b.max(*p)));
    let span = (hi - lo) + Vec2::new(4.0, 4.0) * k.support();
    let step = (dx / SAMPLES as Real).max((span.x * span.y / MAX_SAMPLES as Real).sqrt());
    let margin = k.support() + step;
    let origin = lo - Vec2::new(margin, margin);
    let w = ((hi.x - lo.x + 2.0 * margin) / step).ceil() as usize + 1;
    let h = ((hi.y - lo.y + 2.0 * margin) / step).ceil() as usize + 1;
    let mut c = vec![0.0 as Real; w * h];
    let reach = (k.support() / step).ceil() as isize;
    let scale = dx * dx;
    for p in x {
        let (ci, cj) = (
            ((p.x - origin.x) / step).round() as isize,
            ((p.y - origin.y) / step).round() as isize,
        );
        for j in (cj - reach).max(0)..=(cj + reach).min(h as isize - 1) {
            for i in (ci - reach).max(0)..=(ci + reach).min(w as isize - 1) {
                let q = origin + Vec2::new(i as Real * step, j as Real * step);
                c[j as usize * w + i as usize] += k.w((q - *p).length()) * scale;
            }
        }
    }
    let mut length = 0.0;
    for j in 0..h - 1 {
        for i in 0..w - 1 {
            let at = |di: usize, dj: usize| c[(j + dj) * w + i + di] - level;
            length += cell_contour(at(0, 0), at(1, 0), at(1, 1), at(0, 1)) * step;
        }
    }
    length
}

/// The length of the zero contour in a unit square with corner values a
/// (0, 0), b (1, 0), c (1, 1), d (0, 1): marching squares, the crossings
/// linear along the edges, a saddle resolved by the mean of the corners.
fn cell_contour(a: Real, b: Real, c: Real, d: Real) -> Real {
    let cross = |u: Real, v: Real| (u >= 0.0) != (v >= 0.0);
    let t = |u: Real, v: Real| u / (u - v);
    // Crossings on the edges, counter-clockwise from the bottom.
    let mut pts = [Vec2::ZERO; 4];
    let mut n = 0;
    if cross(a, b) {
        pts[n] = Vec2::new(t(a, b), 0.0);
        n += 1;
    }
    if cross(b, c) {
        pts[n] = Vec2::new(1.0, t(b, c));
        n += 1;
    }
    if cross(c, d) {
        pts[n] = Vec2::new(1.0 - t(c, d), 1.0);
        n += 1;
    }
    if cross(d, a) {
        pts[n] = Vec2::new(0.0, 1.0 - t(d, a));
        n += 1;
    }
    match n {
        2 => (pts[1] - pts[0]).length(),
        4 => {
            // A saddle: the corners inside (a and c, or b and d) are joined
            // through the middle if the mean is on their side, and the
            // contour cuts off each corner of the other pair; else the
            // other way round. Cut-off corners pair each crossing with its
            // neighbour along the square's edges.
            let centre_in = (a + b + c + d) >= 0.0;
            let a_in = a >= 0.0;
            if centre_in == a_in {
                // Corners b and d cut off: (bottom, right), (top, left).
                (pts[1] - pts[0]).length() + (pts[3] - pts[2]).length()
            } else {
                // Corners a and c cut off: (left, bottom), (right, top).
                (pts[0] - pts[3]).length() + (pts[2] - pts[1]).length()
            }
        }
        _ => 0.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DX: Real = 0.01;

    /// Lattice points (spacing `DX`, cell-centred) inside `inside`, over
    /// [−half, half]².
    fn sample(half: Real, inside: impl Fn(Vec2) -> bool) -> Vec<Vec2> {
        let n = (half / DX).ceil() as i32;
        let mut x = Vec::new();
        for j in -n..n {
            for i in -n..n {
                let p = Vec2::new((i as Real + 0.5) * DX, (j as Real + 0.5) * DX);
                if inside(p) {
                    x.push(p);
                }
            }
        }
        x
    }

    /// 4πA/P² of a w × h rectangle whose outline's corners are rounded to
    /// radius ρ (P = 2(w + h) − (8 − 2π)ρ), A = wh.
    fn rounded(w: Real, h: Real, rho: Real) -> Real {
        let p = 2.0 * (w + h) - (8.0 - 2.0 * core::f32::consts::PI) * rho;
        4.0 * core::f32::consts::PI * w * h / (p * p)
    }

    #[test]
    fn a_disk_reads_round_and_a_square_and_a_rectangle_as_theory_has_them() {
        // 4πA/P²: 1 for a disk, π/4 for a square, 2π/9 for a 2:1
        // rectangle, less at their corners, which the colour field rounds
        // to about its half reach (one to two spacings): within the
        // circularities of those outlines.
        let r = 30.0 * DX;
        let disk = blobs_of(&sample(r + DX, |p| p.length() < r), DX);
        assert_eq!(disk.count, 1);
        assert!(
            (disk.largest_circularity - 1.0).abs() < 0.02,
            "disk: {disk:?}"
        );
        let circumference = 2.0 * core::f32::consts::PI * r;
        assert!(
            (disk.largest_perimeter / circumference - 1.0).abs() < 0.01,
            "disk perimeter {} against 2πR {circumference}",
            disk.largest_perimeter
        );
        let l = 40.0 * DX;
        for (w, h) in [(l, l), (l, 0.5 * l)] {
            let b = blobs_of(
                &sample(l, |p| p.x.abs() < 0.5 * w && p.y.abs() < 0.5 * h),
                DX,
            );
            assert!((b.largest_area - w * h).abs() < 1e-5, "{b:?}");
            let (lo, hi) = (rounded(w, h, DX), rounded(w, h, 2.0 * DX));
            assert!(
                b.largest_circularity > lo && b.largest_circularity < hi,
                "{w} × {h}: {b:?}, against {lo}–{hi} (sharp corners: {})",
                rounded(w, h, 0.0)
            );
        }
    }

    #[test]
    fn separate_bodies_are_counted_and_the_largest_is_measured() {
        // Two squares three spacings apart, and a lone particle.
        let mut x = sample(0.5, |p| {
            let a = p.x > -0.2 && p.x < 0.0 && p.y.abs() < 0.1;
            let b = p.x > 0.03 && p.x < 0.13 && p.y.abs() < 0.05;
            a || b
        });
        x.push(Vec2::new(0.4, 0.4));
        let b = blobs_of(&x, DX);
        assert_eq!(b.count, 3, "{b:?}");
        assert_eq!(b.largest_particles, 20 * 20);
        // Squares touching at a corner (particles √2 dx apart): one blob.
        let touching = sample(0.5, |p| {
            (p.x > -0.2 && p.x < 0.0 && p.y > 0.0 && p.y < 0.1)
                || (p.x > 0.0 && p.x < 0.1 && p.y > -0.1 && p.y < 0.0)
        });
        assert_eq!(blobs_of(&touching, DX).count, 1);
        assert_eq!(blobs_of(&[], DX), Blobs::default());
        // A lone particle is a blob, too small for an outline: its colour
        // field peaks below the surface level.
        let one = blobs_of(&[Vec2::ZERO], DX);
        assert_eq!((one.count, one.largest_particles), (1, 1));
        assert_eq!((one.largest_perimeter, one.largest_circularity), (0.0, 0.0));
    }

    #[test]
    fn a_chain_across_the_domain_is_one_blob_measured_in_bounded_work() {
        // 20,000 particles 1.8 spacings apart on a diagonal: its box is
        // 25,000 spacings square, 2.6e9 samples at two per spacing.
        let n = 20_000;
        let x: Vec<Vec2> = (0..n)
            .map(|k| Vec2::new(1.0, 1.0) * (k as Real * 1.8 * DX / 2f32.sqrt()))
            .collect();
        let b = blobs_of(&x, DX);
        assert_eq!((b.count, b.largest_particles), (1, n));
        assert!(b.largest_circularity.is_finite() && b.largest_perimeter.is_finite());
    }

    #[test]
    fn the_surface_level_is_half_the_bulk() {
        // The colour field is about 1 in the bulk (the lattice sum of a
        // normalised kernel) and so about ½ half a spacing outside a flat
        // surface, where half the kernel's area is covered.
        let k = CubicSpline::new(FIELD_SUPPORT * DX);
        let level = surface_level(&k, DX);
        assert!((level - 0.5).abs() < 0.02, "{level}");
    }
}
