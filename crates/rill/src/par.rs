//! The engine's only parallelism: data-parallel loops over particles.
//!
//! Every loop writes each particle's result from a fixed, sequential sum
//! over its own neighbour list, so results are bit-identical for any number
//! of threads. Reductions across particles are done serially by the caller
//! (see [`sum_f64`]) for the same reason. With the `parallel` feature off
//! (WebAssembly) the same loops run on one thread.

#[cfg(feature = "parallel")]
use rayon::prelude::*;

/// Particles per rayon task: large enough to amortise scheduling.
#[cfg(feature = "parallel")]
const MIN_LEN: usize = 512;

/// `out[i] = f(i)` for every i.
#[inline]
pub fn map<T: Send, F: Fn(usize) -> T + Sync + Send>(out: &mut [T], f: F) {
    #[cfg(feature = "parallel")]
    out.par_iter_mut()
        .with_min_len(MIN_LEN)
        .enumerate()
        .for_each(|(i, o)| *o = f(i));
    #[cfg(not(feature = "parallel"))]
    out.iter_mut().enumerate().for_each(|(i, o)| *o = f(i));
}

/// `f(i, &mut a[i])` for every i (update in place).
#[inline]
pub fn update<A: Send, F: Fn(usize, &mut A) + Sync + Send>(a: &mut [A], f: F) {
    #[cfg(feature = "parallel")]
    a.par_iter_mut()
        .with_min_len(MIN_LEN)
        .enumerate()
        .for_each(|(i, x)| f(i, x));
    #[cfg(not(feature = "parallel"))]
    a.iter_mut().enumerate().for_each(|(i, x)| f(i, x));
}

/// `f(i, &mut a[i], &mut b[i])` for every i.
#[inline]
pub fn update2<A: Send, B: Send, F: Fn(usize, &mut A, &mut B) + Sync + Send>(
    a: &mut [A],
    b: &mut [B],
    f: F,
) {
    debug_assert_eq!(a.len(), b.len());
    #[cfg(feature = "parallel")]
    a.par_iter_mut()
        .zip(b.par_iter_mut())
        .with_min_len(MIN_LEN)
        .enumerate()
        .for_each(|(i, (x, y))| f(i, x, y));
    #[cfg(not(feature = "parallel"))]
    a.iter_mut()
        .zip(b.iter_mut())
        .enumerate()
        .for_each(|(i, (x, y))| f(i, x, y));
}

/// `f(i)` for every i in 0..n, for loops that write through [`Scatter`].
#[inline]
pub fn for_each<F: Fn(usize) + Sync + Send>(n: usize, f: F) {
    #[cfg(feature = "parallel")]
    (0..n).into_par_iter().with_min_len(MIN_LEN).for_each(f);
    #[cfg(not(feature = "parallel"))]
    (0..n).for_each(f);
}

/// `f(c)` for every chunk index c in 0..n (one task per chunk).
#[inline]
pub fn for_each_chunk<F: Fn(usize) + Sync + Send>(n: usize, f: F) {
    #[cfg(feature = "parallel")]
    (0..n).into_par_iter().for_each(f);
    #[cfg(not(feature = "parallel"))]
    (0..n).for_each(f);
}

/// Worker threads the loops here run on (1 without the `parallel`
/// feature). Only for splitting work whose result does not depend on the
/// split (integer counts, disjoint copies): floating-point sums are cut
/// into fixed chunks instead (see [`update_chunks_sum`]).
#[inline]
pub fn threads() -> usize {
    #[cfg(feature = "parallel")]
    return rayon::current_num_threads().max(1);
    #[cfg(not(feature = "parallel"))]
    1
}

/// `f(k, &mut items[k])` for every k, one task per item (for a few large
/// pieces of work, such as the bands of [`crate::grid::Grid::sort`]).
#[inline]
pub fn for_each_item<T: Send, F: Fn(usize, &mut T) + Sync + Send>(items: &mut [T], f: F) {
    #[cfg(feature = "parallel")]
    items.par_iter_mut().enumerate().for_each(|(k, x)| f(k, x));
    #[cfg(not(feature = "parallel"))]
    items.iter_mut().enumerate().for_each(|(k, x)| f(k, x));
}

/// The bounds `lo..hi` of `n` consecutive bands of nearly equal length
/// (at least one) over `0..len`.
pub fn band_bounds(len: usize, n: usize) -> impl Iterator<Item = (usize, usize)> {
    let n = n.max(1);
    (0..n).map(move |k| (len * k / n, len * (k + 1) / n))
}

/// `s` cut into the bands of [`band_bounds`], each with the index of its
/// first element: the pieces of work of [`for_each_item`] for a split
/// that does not change the result.
pub fn bands<T>(s: &mut [T], n: usize) -> Vec<(usize, &mut [T])> {
    let mut out = Vec::with_capacity(n.max(1));
    let mut rest = s;
    for (lo, hi) in band_bounds(rest.len(), n) {
        let (band, tail) = core::mem::take(&mut rest).split_at_mut(hi - lo);
        out.push((lo, band));
        rest = tail;
    }
    out
}

/// Items for [`sort_by_key_in_bands`]: each has a key and carries a value
/// to the slot it is sorted into.
pub trait Keyed: Sync {
    /// What an item carries to its slot.
    type Item: Copy;
    /// Calls `f(key, item)` for every item, in their order, or backwards
    /// if `reverse`.
    fn each(&self, reverse: bool, f: impl FnMut(u32, Self::Item));
}

/// A stable counting sort of `items` by key into `starts.len()` keys, in
/// parallel over `n_bands` bands of keys: each band scans every item,
/// counts and places only the items of its own keys (backwards, each
/// taking the slot before its key's end, so they keep their order), and
/// writes only its keys' entries of `starts` and its own slots. Afterwards
/// `starts[k]` is the first slot of key k; items with keys beyond the last
/// are left out. `place(slot, item)` is called once for each slot filled.
/// Returns how many were placed. The stable order is unique and counts
/// are integers, so the result is the same for any band count.
pub fn sort_by_key_in_bands<K: Keyed>(
    items: &K,
    starts: &mut [u32],
    n_bands: usize,
    place: impl Fn(usize, K::Item) + Sync,
) -> usize {
    let n_bands = n_bands.clamp(1, starts.len().max(1));
    // Band: its first key, its slice of `starts`, its number of items.
    let mut bands: Vec<(usize, &mut [u32], u32)> = bands(starts, n_bands)
        .into_iter()
        .map(|(lo, b)| (lo, b, 0))
        .collect();
    for_each_item(&mut bands, |_, (lo, starts, count)| {
        starts.iter_mut().for_each(|s| *s = 0);
        let (lo, len) = (*lo, starts.len());
        items.each(false, |key, _| {
            let j = (key as usize).wrapping_sub(lo);
            if j < len {
                starts[j] += 1;
            }
        });
        *count = starts.iter().sum();
    });
    let firsts = offsets(bands.iter().map(|b| b.2));
    for_each_item(&mut bands, |k, (lo, starts, _)| {
        // Inclusive prefix sums: `starts[j]` = the end of key lo + j.
        let mut end = firsts[k];
        for s in starts.iter_mut() {
            end += *s;
            *s = end;
        }
        let (lo, len) = (*lo, starts.len());
        items.each(true, |key, item| {
            let j = (key as usize).wrapping_sub(lo);
            if j < len {
                starts[j] -= 1;
                place(starts[j] as usize, item);
            }
        });
    });
    bands.iter().map(|b| b.2 as usize).sum()
}

/// Where each of consecutive pieces of the given lengths begins.
pub fn offsets(lengths: impl Iterator<Item = u32>) -> Vec<u32> {
    let mut first = 0;
    lengths
        .map(|l| {
            let f = first;
            first += l;
            f
        })
        .collect()
}

/// Deterministic sum in f64, in index order, whatever the thread count.
#[inline]
pub fn sum_f64(values: impl Iterator<Item = f64>) -> f64 {
    values.fold(0.0, |a, b| a + b)
}

/// A slice that parallel loops write into at disjoint indices (the CSR
/// neighbour lists, where particle i owns `start[i]..end[i]`).
pub struct Scatter<'a, T> {
    ptr: *mut T,
    len: usize,
    _marker: core::marker::PhantomData<&'a mut [T]>,
}

// SAFETY: `Scatter` only hands out writes; callers guarantee disjoint indices.
unsafe impl<T: Send> Sync for Scatter<'_, T> {}
unsafe impl<T: Send> Send for Scatter<'_, T> {}

impl<'a, T> Scatter<'a, T> {
    pub fn new(s: &'a mut [T]) -> Self {
        Scatter {
            ptr: s.as_mut_ptr(),
            len: s.len(),
            _marker: core::marker::PhantomData,
        }
    }
    /// Copy `src` to `[at, at + src.len())`.
    ///
    /// # Safety
    /// No concurrent call may write an overlapping range.
    #[inline]
    pub unsafe fn copy_from(&self, at: usize, src: &[T])
    where
        T: Copy,
    {
        assert!(at + src.len() <= self.len);
        unsafe { core::ptr::copy_nonoverlapping(src.as_ptr(), self.ptr.add(at), src.len()) }
    }

    /// Write `v` at `i`.
    ///
    /// # Safety
    /// No two concurrent calls may use the same `i`.
    #[inline(always)]
    pub unsafe fn write(&self, i: usize, v: T) {
        assert!(i < self.len);
        unsafe { self.ptr.add(i).write(v) }
    }
}

/// `f(first, &mut out[first..first + chunk])` for consecutive chunks of
/// `chunk` elements, in parallel; returns the sum of the chunks' results,
/// added in chunk order, so the same whatever the thread count.
#[inline]
pub fn update_chunks_sum<T: Send, F: Fn(usize, &mut [T]) -> f64 + Sync + Send>(
    out: &mut [T],
    chunk: usize,
    f: F,
) -> f64 {
    #[cfg(feature = "parallel")]
    let parts: Vec<f64> = out
        .par_chunks_mut(chunk)
        .enumerate()
        .map(|(c, s)| f(c * chunk, s))
        .collect();
    #[cfg(not(feature = "parallel"))]
    let parts: Vec<f64> = out
        .chunks_mut(chunk)
        .enumerate()
        .map(|(c, s)| f(c * chunk, s))
        .collect();
    parts.iter().fold(0.0, |a, b| a + b)
}
