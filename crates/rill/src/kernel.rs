//! Smoothing kernels, normalised for 2D (∫ W dA = 1).
//!
//! Each kernel is described by its *support radius* `R` (W = 0 for r ≥ R).
//! The neighbour pass is generic over [`SmoothingKernel`] so the kernel is
//! chosen once per pass, not once per pair.

use crate::math::{Real, Vec2};
use crate::simd::F4;
use core::f32::consts::PI;

/// Kernel choice, selected by name in scene files.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Deserialize, serde::Serialize))]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum KernelKind {
    /// Monaghan & Lattanzio (1985) M4 cubic B-spline; support R = 2h.
    #[default]
    CubicSpline,
    /// Wendland (1995) C2, as recommended for SPH by Dehnen & Aly (2012).
    WendlandC2,
}

impl KernelKind {
    pub fn name(self) -> &'static str {
        match self {
            KernelKind::CubicSpline => "cubic_spline",
            KernelKind::WendlandC2 => "wendland_c2",
        }
    }
}

/// A radial kernel: value and gradient factor as functions of distance.
pub trait SmoothingKernel: Copy + Send + Sync {
    /// Support radius R in metres.
    fn support(&self) -> Real;
    /// W(r) in 1/m².
    fn w(&self, r: Real) -> Real;
    /// (dW/dr)/r in 1/m⁴, finite at r = 0, so that ∇W(x) = factor · x.
    fn grad_factor(&self, r: Real) -> Real;
    /// ∇_x W(|x|).
    #[inline(always)]
    fn grad(&self, x: Vec2, r: Real) -> Vec2 {
        x * self.grad_factor(r)
    }
    /// [`SmoothingKernel::w`] and [`SmoothingKernel::grad_factor`] of four
    /// distances at once, for r < R (the neighbour build's pairs), with the
    /// same formulas and so the same values as the scalar ones.
    fn w_grad4(&self, r: F4) -> (F4, F4);
}

/// M4 cubic spline in 2D: σ = 10/(7π h²), q = r/h, h = R/2.
#[derive(Clone, Copy, Debug)]
pub struct CubicSpline {
    support: Real,
    inv_h: Real,
    sigma: Real,
}

impl CubicSpline {
    pub fn new(support: Real) -> Self {
        let h = 0.5 * support;
        CubicSpline {
            support,
            inv_h: 1.0 / h,
            sigma: 10.0 / (7.0 * PI * h * h),
        }
    }
}

impl SmoothingKernel for CubicSpline {
    #[inline(always)]
    fn support(&self) -> Real {
        self.support
    }
    #[inline(always)]
    fn w(&self, r: Real) -> Real {
        let q = r * self.inv_h;
        if q < 1.0 {
            self.sigma * (1.0 - 1.5 * q * q + 0.75 * q * q * q)
        } else if q < 2.0 {
            let t = 2.0 - q;
            self.sigma * 0.25 * t * t * t
        } else {
            0.0
        }
    }
    #[inline(always)]
    fn grad_factor(&self, r: Real) -> Real {
        // dW/dr = σ/h · g(q); divided by r = q·h gives σ/h² · g(q)/q.
        let q = r * self.inv_h;
        let s = self.sigma * self.inv_h * self.inv_h;
        if q < 1.0 {
            s * (-3.0 + 2.25 * q)
        } else if q < 2.0 {
            let t = 2.0 - q;
            s * (-0.75 * t * t / q)
        } else {
            0.0
        }
    }
    #[inline(always)]
    fn w_grad4(&self, r: F4) -> (F4, F4) {
        let q = r * F4::splat(self.inv_h);
        let sigma = F4::splat(self.sigma);
        let s = F4::splat(self.sigma * self.inv_h * self.inv_h);
        let near = q.simd_lt(F4::splat(1.0));
        let t = F4::splat(2.0) - q;
        let w_near =
            sigma * (F4::splat(1.0) - F4::splat(1.5) * q * q + F4::splat(0.75) * q * q * q);
        let w_far = sigma * F4::splat(0.25) * t * t * t;
        let g_near = s * (F4::splat(-3.0) + F4::splat(2.25) * q);
        // q > 0 in the far branch; a near lane's 0/0 is discarded by the select.
        let g_far = s * (F4::splat(-0.75) * t * t / q);
        (near.bitselect(w_near, w_far), near.bitselect(g_near, g_far))
    }
}

/// Wendland C2 in 2D: σ = 7/(π R²), q = r/R, W = σ (1−q)⁴ (1+4q).
#[derive(Clone, Copy, Debug)]
pub struct WendlandC2 {
    support: Real,
    inv_r: Real,
    sigma: Real,
}

impl WendlandC2 {
    pub fn new(support: Real) -> Self {
        WendlandC2 {
            support,
            inv_r: 1.0 / support,
            sigma: 7.0 / (PI * support * support),
        }
    }
}

impl SmoothingKernel for WendlandC2 {
    #[inline(always)]
    fn support(&self) -> Real {
        self.support
    }
    #[inline(always)]
    fn w(&self, r: Real) -> Real {
        let q = r * self.inv_r;
        if q < 1.0 {
            let t = 1.0 - q;
            let t2 = t * t;
            self.sigma * t2 * t2 * (1.0 + 4.0 * q)
        } else {
            0.0
        }
    }
    #[inline(always)]
    fn grad_factor(&self, r: Real) -> Real {
        // dW/dr = σ/R · (−20 q (1−q)³); divided by r = q·R.
        let q = r * self.inv_r;
        if q < 1.0 {
            let t = 1.0 - q;
            self.sigma * self.inv_r * self.inv_r * (-20.0 * t * t * t)
        } else {
            0.0
        }
    }
    #[inline(always)]
    fn w_grad4(&self, r: F4) -> (F4, F4) {
        let q = r * F4::splat(self.inv_r);
        let t = F4::splat(1.0) - q;
        let t2 = t * t;
        let w = F4::splat(self.sigma) * t2 * t2 * (F4::splat(1.0) + F4::splat(4.0) * q);
        let g = F4::splat(self.sigma * self.inv_r * self.inv_r) * (F4::splat(-20.0) * t * t * t);
        (w, g)
    }
}

/// Calls `$body` with `$k` bound to the concrete kernel for `$kind`, so the
/// body is compiled once per kernel with no per-pair dispatch.
#[macro_export]
#[doc(hidden)]
macro_rules! with_kernel {
    ($kind:expr, $support:expr, |$k:ident| $body:expr) => {
        match $kind {
            $crate::kernel::KernelKind::CubicSpline => {
                let $k = $crate::kernel::CubicSpline::new($support);
                $body
            }
            $crate::kernel::KernelKind::WendlandC2 => {
                let $k = $crate::kernel::WendlandC2::new($support);
                $body
            }
        }
    };
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lattice_sum<K: SmoothingKernel>(k: &K, dx: Real) -> (Real, Vec2) {
        let n = (k.support() / dx).ceil() as i32 + 1;
        let mut s = 0.0;
        let mut g = Vec2::ZERO;
        for i in -n..=n {
            for j in -n..=n {
                let x = Vec2::new(i as Real * dx, j as Real * dx);
                let r = x.length();
                s += k.w(r) * dx * dx;
                g += k.grad(x, r) * dx * dx;
            }
        }
        (s, g)
    }

    fn check_kernel<K: SmoothingKernel>(k: K, ratio: Real, tol: Real) {
        let dx = k.support() / ratio;
        let (s, g) = lattice_sum(&k, dx);
        assert!((s - 1.0).abs() < tol, "Σ W V = {s} (ratio {ratio})");
        // On a symmetric lattice the gradient sum vanishes by symmetry up to
        // rounding; compare against the magnitude of one term, |∇W| V ~ 1/R.
        assert!(g.length() * k.support() < 1e-5, "Σ ∇W V = {g:?}");
        // Non-negative, compact support.
        for i in 0..=200 {
            let r = k.support() * i as Real / 100.0;
            assert!(k.w(r) >= 0.0);
            if r >= k.support() {
                assert_eq!(k.w(r), 0.0);
                assert_eq!(k.grad_factor(r), 0.0);
            }
        }
    }

    #[test]
    fn cubic_spline_partition_of_unity() {
        // Support 2.4 spacings: the lattice sum is 0.99976 (exact quadrature
        // error of this kernel on a square lattice); 0.5 % leaves room for f32.
        check_kernel(CubicSpline::new(1.0), 2.4, 5e-3);
        check_kernel(CubicSpline::new(1.0), 3.0, 5e-3);
        check_kernel(CubicSpline::new(1.0), 4.0, 5e-3);
    }

    #[test]
    fn wendland_partition_of_unity() {
        // Wendland C2 needs more neighbours: 1.8 % off at 2.4 spacings,
        // 0.5 % at 3, 0.12 % at 4.
        check_kernel(WendlandC2::new(1.0), 2.4, 2.5e-2);
        check_kernel(WendlandC2::new(1.0), 3.0, 7e-3);
        check_kernel(WendlandC2::new(1.0), 4.0, 2e-3);
    }

    /// ∫ W dA = 1 by radial quadrature (independent of any lattice).
    fn radial_integral<K: SmoothingKernel>(k: &K) -> f64 {
        let n = 100_000;
        let dr = k.support() as f64 / n as f64;
        (0..n)
            .map(|i| {
                let r = (i as f64 + 0.5) * dr;
                2.0 * core::f64::consts::PI * r * k.w(r as Real) as f64 * dr
            })
            .sum()
    }

    #[test]
    fn kernels_are_normalised() {
        assert!((radial_integral(&CubicSpline::new(0.7)) - 1.0).abs() < 1e-4);
        assert!((radial_integral(&WendlandC2::new(0.7)) - 1.0).abs() < 1e-4);
    }

    fn check_gradient<K: SmoothingKernel>(k: K) {
        let eps = 1e-3 * k.support();
        for i in 1..50 {
            for dir in [
                Vec2::new(1.0, 0.0),
                Vec2::new(0.6, 0.8),
                Vec2::new(-0.28, 0.96),
            ] {
                let x = dir * (k.support() * i as Real / 50.0);
                let r = x.length();
                let g = k.grad(x, r);
                let fd = |d: Vec2| {
                    let (a, b) = (x + d * eps, x - d * eps);
                    (k.w(a.length()) as f64 - k.w(b.length()) as f64) / (2.0 * eps as f64)
                };
                let fdx = fd(Vec2::new(1.0, 0.0));
                let fdy = fd(Vec2::new(0.0, 1.0));
                let scale = k.grad_factor(0.0).abs() as f64 * k.support() as f64;
                assert!(
                    (g.x as f64 - fdx).abs() < 1e-2 * scale
                        && (g.y as f64 - fdy).abs() < 1e-2 * scale,
                    "r={r}: analytic {g:?}, finite difference ({fdx}, {fdy})"
                );
            }
        }
    }

    #[test]
    fn gradients_match_finite_differences() {
        check_gradient(CubicSpline::new(1.0));
        check_gradient(WendlandC2::new(1.0));
        check_gradient(CubicSpline::new(0.05));
    }
}
