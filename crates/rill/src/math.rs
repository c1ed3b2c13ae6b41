//! Scalar type and a minimal 2D vector.
//!
//! `Vec2` is `#[repr(C)]` so a `[Vec2]` is laid out as interleaved `f32`
//! pairs: the WebAssembly layer hands positions to WebGL as one typed array.

use core::ops::{Add, AddAssign, Div, Mul, MulAssign, Neg, Sub, SubAssign};

/// The floating-point type of all simulation state.
pub type Real = f32;

/// A 2D vector in metres (positions), m/s (velocities) or m/s² (accelerations).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(C)]
pub struct Vec2 {
    /// The x component.
    pub x: Real,
    /// The y component (up, against gravity in most scenes).
    pub y: Real,
}

impl Vec2 {
    /// (0, 0).
    pub const ZERO: Vec2 = Vec2 { x: 0.0, y: 0.0 };
    /// (1, 1).
    pub const ONE: Vec2 = Vec2 { x: 1.0, y: 1.0 };

    /// (x, y).
    #[inline(always)]
    pub const fn new(x: Real, y: Real) -> Self {
        Vec2 { x, y }
    }
    /// Scalar product.
    #[inline(always)]
    pub fn dot(self, o: Vec2) -> Real {
        self.x * o.x + self.y * o.y
    }
    /// z-component of the 3D cross product (signed parallelogram area).
    #[inline(always)]
    pub fn cross(self, o: Vec2) -> Real {
        self.x * o.y - self.y * o.x
    }
    /// |v|².
    #[inline(always)]
    pub fn length_squared(self) -> Real {
        self.dot(self)
    }
    /// |v|.
    #[inline(always)]
    pub fn length(self) -> Real {
        self.length_squared().sqrt()
    }
    /// Counter-clockwise perpendicular.
    #[inline(always)]
    pub fn perp(self) -> Vec2 {
        Vec2::new(-self.y, self.x)
    }
    /// Unit vector, or zero for a zero-length vector.
    #[inline]
    pub fn normalized_or_zero(self) -> Vec2 {
        let l = self.length();
        if l > 0.0 {
            self / l
        } else {
            Vec2::ZERO
        }
    }
    /// Both components finite (no NaN, no infinity)?
    pub fn is_finite(self) -> bool {
        self.x.is_finite() && self.y.is_finite()
    }
    /// Component-wise minimum.
    pub fn min(self, o: Vec2) -> Vec2 {
        Vec2::new(self.x.min(o.x), self.y.min(o.y))
    }
    /// Component-wise maximum.
    pub fn max(self, o: Vec2) -> Vec2 {
        Vec2::new(self.x.max(o.x), self.y.max(o.y))
    }
}

/// Transcendental functions from one portable implementation, the `libm`
/// crate (a port of musl's libm), instead of each platform's own math
/// library: glibc, macOS and the WebAssembly runtime may round `sin`, `cos`
/// or `exp` differently in the last bit, and one bit is enough to make two
/// lockstep runs drift apart. `crates/rill/clippy.toml` refuses the `std`
/// methods in this crate. Square roots need no such care: IEEE 754 rounds
/// them correctly everywhere.
pub trait Portable: Copy {
    /// Sine, radians.
    fn sin_p(self) -> Self;
    /// Cosine, radians.
    fn cos_p(self) -> Self;
    /// e^x.
    fn exp_p(self) -> Self;
    /// √(x² + y²) without undue overflow.
    fn hypot_p(self, y: Self) -> Self;
}

impl Portable for f32 {
    fn sin_p(self) -> f32 {
        libm::sinf(self)
    }
    fn cos_p(self) -> f32 {
        libm::cosf(self)
    }
    fn exp_p(self) -> f32 {
        libm::expf(self)
    }
    fn hypot_p(self, y: f32) -> f32 {
        libm::hypotf(self, y)
    }
}

impl Portable for f64 {
    fn sin_p(self) -> f64 {
        libm::sin(self)
    }
    fn cos_p(self) -> f64 {
        libm::cos(self)
    }
    fn exp_p(self) -> f64 {
        libm::exp(self)
    }
    fn hypot_p(self, y: f64) -> f64 {
        libm::hypot(self, y)
    }
}

/// Largest length in `v` (0 for none).
pub fn max_length(v: &[Vec2]) -> Real {
    v.iter()
        .fold(0.0, |m: Real, x| m.max(x.length_squared()))
        .sqrt()
}

impl Add for Vec2 {
    type Output = Vec2;
    #[inline(always)]
    fn add(self, o: Vec2) -> Vec2 {
        Vec2::new(self.x + o.x, self.y + o.y)
    }
}
impl Sub for Vec2 {
    type Output = Vec2;
    #[inline(always)]
    fn sub(self, o: Vec2) -> Vec2 {
        Vec2::new(self.x - o.x, self.y - o.y)
    }
}
impl Mul<Real> for Vec2 {
    type Output = Vec2;
    #[inline(always)]
    fn mul(self, s: Real) -> Vec2 {
        Vec2::new(self.x * s, self.y * s)
    }
}
impl Mul<Vec2> for Real {
    type Output = Vec2;
    #[inline(always)]
    fn mul(self, v: Vec2) -> Vec2 {
        Vec2::new(self * v.x, self * v.y)
    }
}
impl Div<Real> for Vec2 {
    type Output = Vec2;
    #[inline(always)]
    fn div(self, s: Real) -> Vec2 {
        Vec2::new(self.x / s, self.y / s)
    }
}
impl Neg for Vec2 {
    type Output = Vec2;
    #[inline(always)]
    fn neg(self) -> Vec2 {
        Vec2::new(-self.x, -self.y)
    }
}
impl AddAssign for Vec2 {
    #[inline(always)]
    fn add_assign(&mut self, o: Vec2) {
        self.x += o.x;
        self.y += o.y;
    }
}
impl SubAssign for Vec2 {
    #[inline(always)]
    fn sub_assign(&mut self, o: Vec2) {
        self.x -= o.x;
        self.y -= o.y;
    }
}
impl MulAssign<Real> for Vec2 {
    #[inline(always)]
    fn mul_assign(&mut self, s: Real) {
        self.x *= s;
        self.y *= s;
    }
}
