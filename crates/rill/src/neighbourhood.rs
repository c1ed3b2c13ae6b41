//! Neighbour lists, rebuilt once per substep: the one neighbour loop.
//!
//! Fluid particles are sorted into grid-cell order (counting sort), then two
//! passes over the 3×3 cells of each particle build compressed (CSR) lists:
//! the first counts neighbours and sums the SPH density, the second stores
//! each neighbour's index and the kernel gradient ∇ᵢW(xᵢ − xⱼ). Every later
//! pass (forces, solver iterations) walks these lists: positions do not
//! change inside a substep, so gradients are computed once.

use crate::grid::Grid;
use crate::kernel::{KernelKind, SmoothingKernel};
use crate::math::{Real, Vec2};
use crate::par::{self, Scatter};

/// Compressed neighbour lists of one kind (fluid–fluid or fluid–boundary).
#[derive(Clone, Debug, Default)]
pub struct NeighbourList {
    /// Particle i's neighbours are entries `start[i]..start[i+1]`.
    pub start: Vec<u32>,
    /// Index of the neighbour (fluid or boundary particle).
    pub index: Vec<u32>,
    /// ∇ᵢW(xᵢ − xⱼ) in 1/m³.
    pub grad: Vec<Vec2>,
}

impl NeighbourList {
    #[inline(always)]
    pub fn range(&self, i: usize) -> core::ops::Range<usize> {
        self.start[i] as usize..self.start[i + 1] as usize
    }
    /// Iterate `(j, ∇W_ij)` of particle i.
    #[inline(always)]
    pub fn of(&self, i: usize) -> impl Iterator<Item = (usize, Vec2)> + '_ {
        let r = self.range(i);
        self.index[r.clone()]
            .iter()
            .zip(self.grad[r].iter())
            .map(|(&j, &g)| (j as usize, g))
    }
    pub fn count(&self, i: usize) -> usize {
        (self.start[i + 1] - self.start[i]) as usize
    }
    fn bytes(&self) -> usize {
        self.start.capacity() * 4 + self.index.capacity() * 4 + self.grad.capacity() * 8
    }
}

/// Scratch of the neighbour search, owned by the world, reused every step.
#[derive(Clone, Debug)]
pub struct Neighbourhood {
    pub grid: Grid,
    pub fluid: NeighbourList,
    pub boundary: NeighbourList,
    counts: Vec<(u32, u32)>,
}

impl Neighbourhood {
    pub fn new(grid: Grid) -> Self {
        Neighbourhood {
            grid,
            fluid: NeighbourList::default(),
            boundary: NeighbourList::default(),
            counts: Vec::new(),
        }
    }

    pub fn bytes(&self) -> usize {
        self.fluid.bytes() + self.boundary.bytes() + self.counts.capacity() * 8
    }

    /// Builds both lists for sorted fluid positions `x` and writes densities
    /// ρᵢ = Σⱼ m Wᵢⱼ + Σ_b Ψ_b W_ib (Akinci et al. 2012, eq. 6) into `rho`.
    #[allow(clippy::too_many_arguments)]
    pub fn build(
        &mut self,
        kernel: KernelKind,
        support: Real,
        x: &[Vec2],
        mass: Real,
        bx: &[Vec2],
        bgrid: &Grid,
        psi: &[Real],
        rho: &mut [Real],
    ) {
        crate::with_kernel!(kernel, support, |k| self
            .build_with(&k, x, mass, bx, bgrid, psi, rho))
    }

    #[allow(clippy::too_many_arguments)]
    fn build_with<K: SmoothingKernel>(
        &mut self,
        k: &K,
        x: &[Vec2],
        mass: Real,
        bx: &[Vec2],
        bgrid: &Grid,
        psi: &[Real],
        rho: &mut [Real],
    ) {
        let n = x.len();
        let r2max = k.support() * k.support();
        let grid = &self.grid;
        let w0 = k.w(0.0);
        self.counts.resize(n, (0, 0));
        // Pass 1: counts and density.
        par::map2(&mut self.counts, rho, |i| {
            let xi = x[i];
            let mut nf = 0u32;
            let mut wsum = 0.0;
            grid.for_each_neighbour_range(xi, |r| {
                let s = r.start;
                for (o, xj) in x[r].iter().enumerate() {
                    let d = xi - *xj;
                    let r2 = d.length_squared();
                    if r2 < r2max && s + o != i {
                        nf += 1;
                        wsum += k.w(r2.sqrt());
                    }
                }
            });
            let mut nb = 0u32;
            let mut bsum = 0.0;
            bgrid.for_each_neighbour_range(xi, |r| {
                let s = r.start;
                for (o, xb) in bx[r].iter().enumerate() {
                    let d = xi - *xb;
                    let r2 = d.length_squared();
                    if r2 < r2max {
                        nb += 1;
                        bsum += psi[s + o] * k.w(r2.sqrt());
                    }
                }
            });
            ((nf, nb), mass * (w0 + wsum) + bsum)
        });
        // Prefix sums (serial: cheap and deterministic).
        let (fl, bl) = (&mut self.fluid, &mut self.boundary);
        fl.start.resize(n + 1, 0);
        bl.start.resize(n + 1, 0);
        let (mut sf, mut sb) = (0u32, 0u32);
        for (i, &(nf, nb)) in self.counts.iter().enumerate() {
            fl.start[i] = sf;
            bl.start[i] = sb;
            sf += nf;
            sb += nb;
        }
        fl.start[n] = sf;
        bl.start[n] = sb;
        fl.index.resize(sf as usize, 0);
        fl.grad.resize(sf as usize, Vec2::ZERO);
        bl.index.resize(sb as usize, 0);
        bl.grad.resize(sb as usize, Vec2::ZERO);
        // Pass 2: fill. Particle i owns its own ranges of the output arrays.
        let (fi, fg) = (Scatter::new(&mut fl.index), Scatter::new(&mut fl.grad));
        let (bi, bg) = (Scatter::new(&mut bl.index), Scatter::new(&mut bl.grad));
        let (fstart, bstart) = (&fl.start, &bl.start);
        par::for_each(n, |i| {
            let xi = x[i];
            let mut c = fstart[i] as usize;
            grid.for_each_neighbour_range(xi, |r| {
                let s = r.start;
                for (o, xj) in x[r].iter().enumerate() {
                    let d = xi - *xj;
                    let r2 = d.length_squared();
                    if r2 < r2max && s + o != i {
                        // SAFETY: c ∈ start[i]..start[i+1], owned by i alone.
                        unsafe {
                            fi.write(c, (s + o) as u32);
                            fg.write(c, k.grad(d, r2.sqrt()));
                        }
                        c += 1;
                    }
                }
            });
            debug_assert_eq!(c, fstart[i + 1] as usize);
            let mut c = bstart[i] as usize;
            bgrid.for_each_neighbour_range(xi, |r| {
                let s = r.start;
                for (o, xb) in bx[r].iter().enumerate() {
                    let d = xi - *xb;
                    let r2 = d.length_squared();
                    if r2 < r2max {
                        // SAFETY: as above.
                        unsafe {
                            bi.write(c, (s + o) as u32);
                            bg.write(c, k.grad(d, r2.sqrt()));
                        }
                        c += 1;
                    }
                }
            });
            debug_assert_eq!(c, bstart[i + 1] as usize);
        });
    }
}
