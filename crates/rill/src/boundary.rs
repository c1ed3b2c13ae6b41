//! Solid walls: boundary particles (Akinci et al. 2012) and the wall guard.
//!
//! Each wall outline is sampled as a band of lattice points (spacing dx)
//! one kernel support thick on its solid side, so a fluid particle touching
//! the wall has a complete kernel support and reads ρ₀ there. (A single
//! layer of Akinci particles on the wall line gives a fluid particle at the
//! line ρ₀ from the wall alone, where the missing half-space is worth ρ₀/2:
//! it overestimates density at walls by up to 70 % in corners and pushes
//! the liquid off them.) Each boundary particle b carries Akinci's volume
//! V_b = 1 / Σ_k W_bk (Akinci et al. 2012, eq. 4), the sum running over the
//! sampled lattice continued across the wall line: m/ρ₀ on a flat wall, and
//! corrected where the band is irregular (corners, slanted and curved
//! walls). Its mass is Ψ_b = ρ₀·V_b. The fluid feels walls through density
//! (ρᵢ += Σ_b Ψ_b W_ib) and the pressure forces.
//!
//! The pressure response keeps particles out in practice, but nothing in SPH
//! guarantees it. The [`crate::guard::WallGuard`] is the last resort: every substep it
//! checks each particle's path against the wall segments near it and puts a
//! particle that crossed one back on the fluid side, counting it.

use crate::container::Container;
use crate::geometry::{nearest_edge_side, point_in_polygon, Segment};
use crate::grid::{permute, Grid};
use crate::kernel::{KernelKind, SmoothingKernel};
use crate::math::{Real, Vec2};
use std::collections::BTreeMap;

/// Boundary particles of all walls, sorted in grid-cell order.
#[derive(Clone, Debug)]
pub struct Boundary {
    /// Positions in m.
    pub x: Vec<Vec2>,
    /// Velocities in m/s: the velocity of the wall they belong to.
    pub v: Vec<Vec2>,
    /// Ψ_b = ρ₀ V_b in kg/m (mass per unit depth in 2D).
    pub psi: Vec<Real>,
    /// Pressure extrapolated from the fluid (Adami et al. 2012), Pa (WCSPH;
    /// see `solver::extrapolate_to_walls`).
    pub p: Vec<Real>,
    /// Velocities the viscous term sees, m/s: for wall particles with fluid
    /// near them, Adami et al. (2012)'s no-slip extrapolation 2·v − ṽ (ṽ
    /// the fluid's Shepard-interpolated velocity there); else `v`. Written
    /// each substep before the forces (`viscosity::Viscosity::prepare`).
    pub v_no_slip: Vec<Vec2>,
    /// Sliding velocity in the owning container's local frame, m/s (zero
    /// but on sliding walls, `def::SlidingWallDef`).
    pub slide: Vec<Vec2>,
    /// Position in the owning container's local frame (scale 1), m.
    pub local: Vec<Vec2>,
    /// Ψ_b at the scale the boundary was sampled at.
    pub psi0: Vec<Real>,
    /// Index of the owning container, or `BODY_OWNER | k` for body k
    /// (see [`crate::bodies`]).
    pub owner: Vec<u16>,
    pub grid: Grid,
    scratch_v: Vec<Vec2>,
    scratch_r: Vec<Real>,
    scratch_u: Vec<u16>,
}

/// One wall outline in the frame it is sampled in, with its edges
/// fluid-on-the-left.
#[derive(Clone, Debug)]
pub struct Outline {
    pub vertices: Vec<Vec2>,
    pub closed: bool,
    /// Every edge, openings included: the outline's sides.
    pub edges: Vec<Segment>,
    /// The parts of the edges that are walls.
    pub walls: Vec<Segment>,
    /// The parts that are open outlets.
    pub openings: Vec<Segment>,
}

fn distance_to(segs: &[Segment], p: Vec2) -> Real {
    segs.iter()
        .map(|s| (p - s.closest_point(p)).length())
        .fold(Real::INFINITY, Real::min)
}

impl Outline {
    /// The outline of `c` scaled by `scale` (its local frame, stretched).
    pub fn of(c: &Container, scale: Real) -> Outline {
        let sc = |v: &[Segment]| -> Vec<Segment> {
            v.iter()
                .map(|s| Segment {
                    a: s.a * scale,
                    b: s.b * scale,
                })
                .collect()
        };
        Outline {
            vertices: c.local.iter().map(|p| *p * scale).collect(),
            closed: c.closed,
            edges: sc(&c.edges),
            walls: sc(&c.walls),
            openings: sc(&c.openings),
        }
    }

    /// Is `p` on the fluid side of the outline?
    fn fluid_side(&self, p: Vec2) -> bool {
        if self.closed {
            return point_in_polygon(p, &self.vertices);
        }
        nearest_edge_side(self.edges.iter().copied(), p) >= 0.0
    }
}

impl Boundary {
    /// Samples the walls of every container, each in its own frame at its
    /// current scale, on the lattice `origin + (i+½, j+½)·dx` carried into
    /// that frame, and computes Akinci volumes.
    pub fn sample(
        containers: &mut [Container],
        origin: Vec2,
        dx: Real,
        rest_density: Real,
        kernel: KernelKind,
        support: Real,
        grid: Grid,
    ) -> Boundary {
        let mut b = Boundary {
            x: Vec::new(),
            v: Vec::new(),
            psi: Vec::new(),
            p: Vec::new(),
            v_no_slip: Vec::new(),
            slide: Vec::new(),
            local: Vec::new(),
            psi0: Vec::new(),
            owner: Vec::new(),
            grid,
            scratch_v: Vec::new(),
            scratch_r: Vec::new(),
            scratch_u: Vec::new(),
        };
        // Along a periodic axis the walls are sampled once per period: the
        // band's lattice points beyond the period's ends are the images of
        // those kept (and count in their volumes, as the band always does).
        let periodic = b.grid.periodic();
        for (ci, c) in containers.iter_mut().enumerate() {
            let s = c.pose.scale;
            c.sampled_scale = s;
            c.rebuild_guard(dx, support);
            let outline = Outline::of(c, s);
            let o = c.pose.inverse(origin) * s;
            let (pts, psi) = sample_outline(&outline, o, dx, rest_density, kernel, support);
            for (p, ps) in pts.into_iter().zip(psi) {
                let l = p / s;
                if !periodic.holds(c.pose.apply(l)) {
                    continue;
                }
                let slide = c.slide_at(l);
                b.local.push(l);
                b.slide.push(slide);
                b.psi0.push(ps);
                b.psi.push(ps);
                b.owner.push(ci as u16);
                b.x.push(c.pose.apply(l));
                b.v.push(c.wall_velocity(&c.pose.frame(), l, slide));
            }
        }
        b.p = vec![0.0; b.x.len()];
        b.sort();
        b
    }

    /// Sorts the particles into grid-cell order.
    pub(crate) fn sort(&mut self) {
        self.grid.sort(&self.x);
        let order = &self.grid.order;
        permute(&mut self.x, &mut self.scratch_v, order);
        permute(&mut self.v, &mut self.scratch_v, order);
        permute(&mut self.local, &mut self.scratch_v, order);
        permute(&mut self.slide, &mut self.scratch_v, order);
        permute(&mut self.psi, &mut self.scratch_r, order);
        permute(&mut self.psi0, &mut self.scratch_r, order);
        permute(&mut self.p, &mut self.scratch_r, order);
        permute(&mut self.owner, &mut self.scratch_u, order);
    }

    /// Moves the particles of every container to its pose and gives them
    /// its velocity; `moved[c]` says which containers to update.
    pub fn follow(&mut self, containers: &[Container], moved: &[bool]) {
        let frames: Vec<_> = containers.iter().map(|c| c.pose.frame()).collect();
        for b in 0..self.x.len() {
            let ci = self.owner[b] as usize;
            // Bodies' particles (owner flag `BODY_OWNER`) follow their body.
            if !moved.get(ci).copied().unwrap_or(false) {
                continue;
            }
            let (c, f) = (&containers[ci], &frames[ci]);
            self.x[b] = f.apply(self.local[b]);
            self.v[b] = c.wall_velocity(f, self.local[b], self.slide[b]);
            let r = c.pose.scale / c.sampled_scale;
            self.psi[b] = self.psi0[b] * r * r;
        }
        self.sort();
    }

    /// Replaces the grid (when the domain grows) and re-sorts.
    pub fn set_grid(&mut self, grid: Grid) {
        self.grid = grid;
        self.sort();
    }

    /// Largest wall speed, m/s.
    pub fn max_speed(&self) -> Real {
        crate::math::max_length(&self.v)
    }

    pub fn len(&self) -> usize {
        self.x.len()
    }
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }
    pub fn bytes(&self) -> usize {
        (self.x.capacity()
            + self.v.capacity()
            + self.v_no_slip.capacity()
            + self.slide.capacity()
            + self.local.capacity()
            + self.scratch_v.capacity())
            * 8
            + (self.psi.capacity()
                + self.psi0.capacity()
                + self.p.capacity()
                + self.scratch_r.capacity())
                * 4
            + (self.owner.capacity() + self.scratch_u.capacity()) * 2
    }
}

/// Boundary particles of one outline: solid-side lattice points within one
/// kernel support of a wall (not of an opening), with their Akinci masses
/// Ψ_b = ρ₀ / Σ_k W_bk. Volume sums also count lattice points one further
/// support out, on both sides, as if the lattice continued, so the wall
/// particles' volumes are not inflated by the band's own edges.
pub(crate) fn sample_outline(
    o: &Outline,
    origin: Vec2,
    dx: Real,
    rest_density: Real,
    kernel: KernelKind,
    support: Real,
) -> (Vec<Vec2>, Vec<Real>) {
    let thickness = support;
    let reach = 2.0 * support;
    let mut points: BTreeMap<(i64, i64), bool> = BTreeMap::new();
    let to_lattice = |p: Vec2| ((p.x - origin.x) / dx - 0.5, (p.y - origin.y) / dx - 0.5);
    let at = |i: i64, j: i64| origin + Vec2::new((i as Real + 0.5) * dx, (j as Real + 0.5) * dx);
    for s in &o.walls {
        let lo = s.a.min(s.b) - Vec2::new(reach, reach);
        let hi = s.a.max(s.b) + Vec2::new(reach, reach);
        let (i0, j0) = to_lattice(lo);
        let (i1, j1) = to_lattice(hi);
        for j in (j0.floor() as i64)..=(j1.ceil() as i64) {
            for i in (i0.floor() as i64)..=(i1.ceil() as i64) {
                let p = at(i, j);
                if (p - s.closest_point(p)).length() > reach {
                    continue;
                }
                let e = points.entry((i, j)).or_insert(false);
                if *e {
                    continue;
                }
                let d_wall = distance_to(&o.walls, p);
                // Under an opening the nearest part of the outline is the
                // opening: no wall particle there.
                let solid = d_wall <= thickness
                    && d_wall <= distance_to(&o.openings, p)
                    && !o.fluid_side(p);
                *e = solid;
            }
        }
    }
    let all: Vec<(Vec2, bool)> = points
        .iter()
        .map(|(&(i, j), &solid)| (at(i, j), solid))
        .collect();
    let x: Vec<Vec2> = all.iter().filter(|(_, s)| *s).map(|(p, _)| *p).collect();
    if x.is_empty() {
        return (x, Vec::new());
    }
    // Volumes: sum over every band point (solid or virtual) near b.
    let band: Vec<Vec2> = all.iter().map(|(p, _)| *p).collect();
    let (lo, hi) = band
        .iter()
        .fold((band[0], band[0]), |(a, b), p| (a.min(*p), b.max(*p)));
    let mut vgrid = Grid::new(lo, hi, support);
    vgrid.sort(&band);
    let band_sorted: Vec<Vec2> = vgrid.order.iter().map(|&o| band[o as usize]).collect();
    let r2max = support * support;
    let psi = crate::with_kernel!(kernel, support, |k| {
        x.iter()
            .map(|&xb| {
                let mut sum = 0.0;
                vgrid.for_each_neighbour_range(xb, |r| {
                    for xk in &band_sorted[r] {
                        let r2 = (xb - *xk).length_squared();
                        if r2 < r2max {
                            sum += k.w(r2.sqrt());
                        }
                    }
                });
                rest_density / sum
            })
            .collect::<Vec<Real>>()
    });
    (x, psi)
}
