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

/// `s[j]` for a neighbour index `j`, without a bounds check in the inner
/// loops.
///
/// Neighbour indices are below the particle count of the build that made
/// the list, and every per-particle array has that length while the lists
/// are valid (`Sim::neighbours_valid`: anything that adds particles clears
/// it, and the solvers rebuild before using the lists). Debug builds check.
#[inline(always)]
pub(crate) fn at<T: Copy>(s: &[T], j: usize) -> T {
    debug_assert!(j < s.len(), "neighbour index {j} out of {}", s.len());
    // SAFETY: see above.
    unsafe { *s.get_unchecked(j) }
}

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
    fn bytes(&self) -> usize {
        self.start.capacity() * 4 + self.index.capacity() * 4 + self.grad.capacity() * 8
    }
}

/// Particles per work unit of the neighbour search: fixed, so the result
/// does not depend on the thread count.
const CHUNK: usize = 1024;

/// One work unit's lists, kept between steps so a step allocates nothing
/// once the buffers have grown to the liquid's needs.
#[derive(Clone, Debug, Default)]
struct ChunkLists {
    counts: Vec<(u32, u32)>,
    fluid_index: Vec<u32>,
    fluid_grad: Vec<Vec2>,
    boundary_index: Vec<u32>,
    boundary_grad: Vec<Vec2>,
}

/// Scratch of the neighbour search, owned by the world, reused every step.
#[derive(Clone, Debug)]
pub struct Neighbourhood {
    pub grid: Grid,
    pub fluid: NeighbourList,
    pub boundary: NeighbourList,
    chunks: Vec<ChunkLists>,
}

impl Neighbourhood {
    pub fn new(grid: Grid) -> Self {
        Neighbourhood {
            grid,
            fluid: NeighbourList::default(),
            boundary: NeighbourList::default(),
            chunks: Vec::new(),
        }
    }

    pub fn bytes(&self) -> usize {
        self.fluid.bytes()
            + self.boundary.bytes()
            + self
                .chunks
                .iter()
                .map(|c| {
                    c.counts.capacity() * 8
                        + (c.fluid_index.capacity() + c.boundary_index.capacity()) * 4
                        + (c.fluid_grad.capacity() + c.boundary_grad.capacity()) * 8
                })
                .sum::<usize>()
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

    /// One pass over the 3×3 cells of every particle, chunk by chunk in
    /// parallel, then the chunks' lists are concatenated.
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
        let n_chunks = n.div_ceil(CHUNK);
        self.chunks
            .resize_with(n_chunks.max(self.chunks.len()), ChunkLists::default);
        let fill = |c: usize, buf: &mut ChunkLists, rho: &mut [Real]| {
            buf.counts.clear();
            buf.fluid_index.clear();
            buf.fluid_grad.clear();
            buf.boundary_index.clear();
            buf.boundary_grad.clear();
            for (o, r) in rho.iter_mut().enumerate() {
                let i = c * CHUNK + o;
                let xi = x[i];
                let (f0, b0) = (buf.fluid_index.len(), buf.boundary_index.len());
                let mut wsum = 0.0;
                grid.for_each_neighbour_range(xi, |range| {
                    let s = range.start;
                    for (q, xj) in x[range].iter().enumerate() {
                        let d = xi - *xj;
                        let r2 = d.length_squared();
                        if r2 < r2max && s + q != i {
                            let rr = r2.sqrt();
                            wsum += k.w(rr);
                            buf.fluid_index.push((s + q) as u32);
                            buf.fluid_grad.push(k.grad(d, rr));
                        }
                    }
                });
                let mut bsum = 0.0;
                bgrid.for_each_neighbour_range(xi, |range| {
                    let s = range.start;
                    for (q, xb) in bx[range].iter().enumerate() {
                        let d = xi - *xb;
                        let r2 = d.length_squared();
                        if r2 < r2max {
                            let rr = r2.sqrt();
                            bsum += psi[s + q] * k.w(rr);
                            buf.boundary_index.push((s + q) as u32);
                            buf.boundary_grad.push(k.grad(d, rr));
                        }
                    }
                });
                buf.counts.push((
                    (buf.fluid_index.len() - f0) as u32,
                    (buf.boundary_index.len() - b0) as u32,
                ));
                *r = mass * (w0 + wsum) + bsum;
            }
        };
        let chunks = &mut self.chunks[..n_chunks];
        #[cfg(feature = "parallel")]
        {
            use rayon::prelude::*;
            chunks
                .par_iter_mut()
                .zip(rho.par_chunks_mut(CHUNK))
                .enumerate()
                .for_each(|(c, (buf, r))| fill(c, buf, r));
        }
        #[cfg(not(feature = "parallel"))]
        chunks
            .iter_mut()
            .zip(rho.chunks_mut(CHUNK))
            .enumerate()
            .for_each(|(c, (buf, r))| fill(c, buf, r));
        // Offsets (serial: cheap and deterministic), then copy the chunks.
        let (fl, bl) = (&mut self.fluid, &mut self.boundary);
        fl.start.resize(n + 1, 0);
        bl.start.resize(n + 1, 0);
        let (mut sf, mut sb) = (0u32, 0u32);
        let mut i = 0;
        for buf in chunks.iter() {
            for &(nf, nb) in &buf.counts {
                fl.start[i] = sf;
                bl.start[i] = sb;
                sf += nf;
                sb += nb;
                i += 1;
            }
        }
        fl.start[n] = sf;
        bl.start[n] = sb;
        fl.index.resize(sf as usize, 0);
        fl.grad.resize(sf as usize, Vec2::ZERO);
        bl.index.resize(sb as usize, 0);
        bl.grad.resize(sb as usize, Vec2::ZERO);
        let (fi, fg) = (Scatter::new(&mut fl.index), Scatter::new(&mut fl.grad));
        let (bi, bg) = (Scatter::new(&mut bl.index), Scatter::new(&mut bl.grad));
        let (fstart, bstart) = (&fl.start, &bl.start);
        let chunks: &[ChunkLists] = chunks;
        par::for_each_chunk(n_chunks, |c| {
            let buf = &chunks[c];
            let (f0, b0) = (fstart[c * CHUNK] as usize, bstart[c * CHUNK] as usize);
            // SAFETY: chunk c owns entries start[c·CHUNK]..start[(c+1)·CHUNK].
            unsafe {
                fi.copy_from(f0, &buf.fluid_index);
                fg.copy_from(f0, &buf.fluid_grad);
                bi.copy_from(b0, &buf.boundary_index);
                bg.copy_from(b0, &buf.boundary_grad);
            }
        });
    }
}
