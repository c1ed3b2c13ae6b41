//! Four-lane vectors for the neighbour loops, over the `wide` crate: SSE on
//! x86-64, SIMD128 in WebAssembly (built with `+simd128`), scalar elsewhere.
//!
//! Neighbour lists are padded to a multiple of [`LANES`] entries per
//! particle (see `neighbourhood`), so every loop over a particle's list runs
//! whole vectors with no scalar tail. Sums are reduced lane by lane in a
//! fixed order ([`hsum`]), so a particle's result depends only on its list,
//! never on the thread count. No fused multiply-add is used: `a*b + c` is
//! rounded twice on every target alike.

pub use wide::f32x4 as F4;

/// Lanes per vector.
pub const LANES: usize = 4;

/// `s[k..k+4]` as a vector.
///
/// Callers pass `k` from a padded neighbour range, whose every group of
/// four lies inside the list's arrays; debug builds check.
#[inline(always)]
pub fn load(s: &[f32], k: usize) -> F4 {
    debug_assert!(k + LANES <= s.len(), "load {k}+4 out of {}", s.len());
    // SAFETY: see above.
    unsafe {
        F4::new([
            *s.get_unchecked(k),
            *s.get_unchecked(k + 1),
            *s.get_unchecked(k + 2),
            *s.get_unchecked(k + 3),
        ])
    }
}

/// Stores `v` at `s[k..k+4]` (same contract as [`load`]).
#[inline(always)]
pub fn store(s: &mut [f32], k: usize, v: F4) {
    debug_assert!(k + LANES <= s.len(), "store {k}+4 out of {}", s.len());
    let a = v.to_array();
    // SAFETY: see `load`.
    unsafe {
        *s.get_unchecked_mut(k) = a[0];
        *s.get_unchecked_mut(k + 1) = a[1];
        *s.get_unchecked_mut(k + 2) = a[2];
        *s.get_unchecked_mut(k + 3) = a[3];
    }
}

/// The four neighbour indices `idx[k..k+4]`.
#[inline(always)]
pub fn indices(idx: &[u32], k: usize) -> [usize; 4] {
    debug_assert!(k + LANES <= idx.len());
    // SAFETY: see `load`.
    unsafe {
        [
            *idx.get_unchecked(k) as usize,
            *idx.get_unchecked(k + 1) as usize,
            *idx.get_unchecked(k + 2) as usize,
            *idx.get_unchecked(k + 3) as usize,
        ]
    }
}

/// `s[j]` for a neighbour index `j`, without a bounds check in the inner
/// loops.
///
/// Neighbour indices are below the particle count of the build that made
/// the list, and every per-particle array has that length while the lists
/// are valid (anything that adds or removes particles invalidates them, and
/// the pipeline rebuilds before using them). Debug builds check.
#[inline(always)]
pub fn at<T: Copy>(s: &[T], j: usize) -> T {
    debug_assert!(j < s.len(), "neighbour index {j} out of {}", s.len());
    // SAFETY: see above.
    unsafe { *s.get_unchecked(j) }
}

/// `[s[j0], s[j1], s[j2], s[j3]]` (see [`at`]).
#[inline(always)]
pub fn gather(s: &[f32], j: [usize; 4]) -> F4 {
    F4::new([at(s, j[0]), at(s, j[1]), at(s, j[2]), at(s, j[3])])
}

/// [x0, y0, x1, y1] and [x2, y2, x3, y3] as ([x0..x3], [y0..y3]).
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn deinterleave(a: core::arch::x86_64::__m128, b: core::arch::x86_64::__m128) -> (F4, F4) {
    use core::arch::x86_64::*;
    // SAFETY: SSE is part of x86-64; `F4` is a 16-byte `__m128`.
    unsafe {
        let x = _mm_shuffle_ps::<0b10_00_10_00>(a, b);
        let y = _mm_shuffle_ps::<0b11_01_11_01>(a, b);
        (
            core::mem::transmute::<__m128, F4>(x),
            core::mem::transmute::<__m128, F4>(y),
        )
    }
}

/// [x0, y0, x1, y1] and [x2, y2, x3, y3] as ([x0..x3], [y0..y3]).
#[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
#[inline(always)]
fn deinterleave(a: core::arch::wasm32::v128, b: core::arch::wasm32::v128) -> (F4, F4) {
    use core::arch::wasm32::*;
    let x = i32x4_shuffle::<0, 2, 4, 6>(a, b);
    let y = i32x4_shuffle::<1, 3, 5, 7>(a, b);
    // SAFETY: `F4` is a 16-byte `v128` here.
    unsafe {
        (
            core::mem::transmute::<v128, F4>(x),
            core::mem::transmute::<v128, F4>(y),
        )
    }
}

/// The x and y components of four gathered 2D vectors (see [`at`]).
///
/// Each `Vec2` is loaded whole (64 bits) and the four are deinterleaved
/// with two shuffles: a quarter of the instructions of gathering eight
/// scalars, and the loop that reads neighbours' positions and velocities
/// spent most of its time building vectors.
#[inline(always)]
pub fn gather2(s: &[crate::math::Vec2], j: [usize; 4]) -> (F4, F4) {
    debug_assert!(j.iter().all(|&k| k < s.len()), "gather2 out of {}", s.len());
    #[cfg(target_arch = "x86_64")]
    {
        use core::arch::x86_64::*;
        // SAFETY: the indices are in bounds (see `at`); SSE2 is part of
        // x86-64; the loads need no alignment; `F4` is a 16-byte `__m128`.
        unsafe {
            let p = s.as_ptr();
            let l = |k: usize| _mm_loadl_epi64(p.add(k) as *const __m128i);
            let a = _mm_castsi128_ps(_mm_unpacklo_epi64(l(j[0]), l(j[1])));
            let b = _mm_castsi128_ps(_mm_unpacklo_epi64(l(j[2]), l(j[3])));
            deinterleave(a, b)
        }
    }
    #[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
    {
        use core::arch::wasm32::*;
        // SAFETY: as above; `F4` is a 16-byte `v128` here.
        unsafe {
            let p = s.as_ptr();
            let l = |k: usize| v128_load64_zero(p.add(k) as *const u64);
            let a = i64x2_shuffle::<0, 2>(l(j[0]), l(j[1]));
            let b = i64x2_shuffle::<0, 2>(l(j[2]), l(j[3]));
            deinterleave(a, b)
        }
    }
    #[cfg(not(any(
        target_arch = "x86_64",
        all(target_arch = "wasm32", target_feature = "simd128")
    )))]
    {
        let a = at(s, j[0]);
        let b = at(s, j[1]);
        let c = at(s, j[2]);
        let d = at(s, j[3]);
        (F4::new([a.x, b.x, c.x, d.x]), F4::new([a.y, b.y, c.y, d.y]))
    }
}

/// The x and y components of the four consecutive points `s[k..k+4]`: two
/// 128-bit loads and two shuffles (the candidate scan of the neighbour
/// search reads the grid's rows this way).
///
/// Callers check `k + 4 <= s.len()`; debug builds check again.
#[inline(always)]
pub fn load2(s: &[crate::math::Vec2], k: usize) -> (F4, F4) {
    debug_assert!(k + LANES <= s.len(), "load2 {k}+4 out of {}", s.len());
    #[cfg(target_arch = "x86_64")]
    {
        use core::arch::x86_64::*;
        // SAFETY: in bounds (above); `Vec2` is two `f32`s (`repr(C)`), so
        // four of them are 32 contiguous bytes; the loads need no alignment.
        unsafe {
            let p = s.as_ptr().add(k) as *const f32;
            deinterleave(_mm_loadu_ps(p), _mm_loadu_ps(p.add(4)))
        }
    }
    #[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
    {
        use core::arch::wasm32::*;
        // SAFETY: as above.
        unsafe {
            let p = s.as_ptr().add(k) as *const v128;
            deinterleave(v128_load(p), v128_load(p.add(1)))
        }
    }
    #[cfg(not(any(
        target_arch = "x86_64",
        all(target_arch = "wasm32", target_feature = "simd128")
    )))]
    {
        let q = &s[k..k + LANES];
        (
            F4::new([q[0].x, q[1].x, q[2].x, q[3].x]),
            F4::new([q[0].y, q[1].y, q[2].y, q[3].y]),
        )
    }
}

/// Sum of the lanes, in a fixed order on every target:
/// (l0 + l1) + (l2 + l3), by a shuffle and two adds (going through memory
/// cost a store-to-load stall per sum).
#[inline(always)]
pub fn hsum(v: F4) -> f32 {
    #[cfg(target_arch = "x86_64")]
    {
        use core::arch::x86_64::*;
        // SAFETY: SSE is part of x86-64; `F4` is a 16-byte `__m128`.
        unsafe {
            let v = core::mem::transmute::<F4, __m128>(v);
            // [l0 + l1, l1 + l0, l2 + l3, l3 + l2]
            let s = _mm_add_ps(v, _mm_shuffle_ps::<0b10_11_00_01>(v, v));
            _mm_cvtss_f32(_mm_add_ss(s, _mm_movehl_ps(s, s)))
        }
    }
    #[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
    {
        use core::arch::wasm32::*;
        // SAFETY: `F4` is a 16-byte `v128` here.
        let v = unsafe { core::mem::transmute::<F4, v128>(v) };
        let s = f32x4_add(v, i32x4_shuffle::<1, 0, 3, 2>(v, v));
        f32x4_extract_lane::<0>(s) + f32x4_extract_lane::<2>(s)
    }
    #[cfg(not(any(
        target_arch = "x86_64",
        all(target_arch = "wasm32", target_feature = "simd128")
    )))]
    {
        let a = v.to_array();
        (a[0] + a[1]) + (a[2] + a[3])
    }
}

/// Lanes `< n` set (all ones), the rest clear: the valid entries of a
/// group of four of which `n` are real.
#[inline(always)]
pub fn first_lanes(n: usize) -> F4 {
    const ON: f32 = f32::from_bits(u32::MAX);
    match n {
        0 => F4::splat(0.0),
        1 => F4::new([ON, 0.0, 0.0, 0.0]),
        2 => F4::new([ON, ON, 0.0, 0.0]),
        3 => F4::new([ON, ON, ON, 0.0]),
        _ => F4::new([ON, ON, ON, ON]),
    }
}

/// The offsets xᵢ − xⱼ a pass computes from positions, four pairs at a
/// time: as they are ([`Open`]) or taken to the nearest periodic image
/// ([`MinImage`]). Passes are generic over it, so a scene without periodic
/// axes runs the same instructions (and gets the same bits) as before
/// periodic boundaries existed.
pub trait Offsets: Copy + Send + Sync {
    /// The offset (dx, dy) taken to its nearest image.
    fn wrap4(&self, dx: F4, dy: F4) -> (F4, F4);
    /// The same for one offset.
    fn wrap(&self, d: crate::math::Vec2) -> crate::math::Vec2;
}

/// No periodic axis: offsets as computed.
#[derive(Clone, Copy, Debug, Default)]
pub struct Open;

impl Offsets for Open {
    #[inline(always)]
    fn wrap4(&self, dx: F4, dy: F4) -> (F4, F4) {
        (dx, dy)
    }
    #[inline(always)]
    fn wrap(&self, d: crate::math::Vec2) -> crate::math::Vec2 {
        d
    }
}

/// Periodic axes of lengths `len` (zero on an open axis): an offset d more
/// than half a period from zero moves one period towards it. The lists
/// hold only pairs closer than a quarter period (`grid::Periodic`), and
/// the candidates' cells lie within about one period and a half, so one
/// period either way always suffices. A comparison and a select, not a
/// rounding: the same bits on every target.
#[derive(Clone, Copy, Debug)]
pub struct MinImage {
    len: [F4; 2],
    half: [F4; 2],
    len1: crate::math::Vec2,
    half1: crate::math::Vec2,
}

impl MinImage {
    /// Periods `len` (m; zero: that axis is open).
    pub fn new(len: crate::math::Vec2) -> MinImage {
        let half = |l: f32| if l > 0.0 { 0.5 * l } else { f32::INFINITY };
        let half1 = crate::math::Vec2::new(half(len.x), half(len.y));
        MinImage {
            len: [F4::splat(len.x), F4::splat(len.y)],
            half: [F4::splat(half1.x), F4::splat(half1.y)],
            len1: len,
            half1,
        }
    }
}

impl Offsets for MinImage {
    #[inline(always)]
    fn wrap4(&self, dx: F4, dy: F4) -> (F4, F4) {
        let one = |d: F4, a: usize| {
            let (l, h) = (self.len[a], self.half[a]);
            d - (d.simd_gt(h) & l) + (d.simd_lt(-h) & l)
        };
        (one(dx, 0), one(dy, 1))
    }
    #[inline(always)]
    fn wrap(&self, d: crate::math::Vec2) -> crate::math::Vec2 {
        let one = |d: f32, l: f32, h: f32| {
            if d > h {
                d - l
            } else if d < -h {
                d + l
            } else {
                d
            }
        };
        crate::math::Vec2::new(
            one(d.x, self.len1.x, self.half1.x),
            one(d.y, self.len1.y, self.half1.y),
        )
    }
}
