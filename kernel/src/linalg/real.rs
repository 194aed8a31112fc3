//! The kernel's scalar: [`Real`], implemented for `f64` (the default of every
//! generic type) and `f32` (for controllers whose FPU has single precision
//! only, such as the Cortex-M4F).
//!
//! It implements no equation of the chapter: it is the scalar every one of
//! them is computed in. It carries exactly the operations the kernel uses:
//! the arithmetic of `core::ops`, comparison, the few functions of `libm`
//! the kernel calls (each in the precision of the scalar: `libm::sqrt` for
//! `f64`, `libm::sqrtf` for `f32`, and so on), the constants that tolerances
//! are stated against ([`Real::EPSILON`]) and the conversions to and from
//! `f64`.
//!
//! The `f64` implementation calls exactly the functions the kernel called
//! before it was generic, so every `f64` answer is bit-for-bit what it was.
//!
//! The trait is sealed: the kernel's tolerances and bounds are stated for
//! binary IEEE 754 formats with round-to-nearest, and `f32` and `f64` are
//! the two it has been checked in.
//!
//! # The tolerances of the generic code, per scalar
//!
//! Each is stated against `R::EPSILON` (or its square root) and the scale
//! of the data, with a constant chosen so that the `f64` value is exactly
//! the one the kernel used before it was generic (epsilon and its square
//! root are powers of two in `f64`, so the constants divide out exactly).
//!
//! | tolerance | where | stated as | `f64` | `f32` |
//! |---|---|---|---:|---:|
//! | pivot floor (singular to working precision) | `linalg::lu` (the dense simplex's certification) | `45.04 eps max\|a\|` | `1e-14 max\|a\|` | `5.37e-6 max\|a\|` |
//! | Jacobi orthogonality of a column pair | [`crate::svd`] | `m eps \|a_i\| \|a_j\|` | `m 2.22e-16` | `m 1.19e-7` |
//! | negligible column | [`crate::svd`] | `eps \|A\|_F` | `2.22e-16 \|A\|_F` | `1.19e-7 \|A\|_F` |
//! | overflow guard of the Jacobi angle | [`crate::svd`] | [`Real::SQUARE_SAFE`] | `1e150` | `1e18` |
//! | residual needing no refinement | the dense simplex's certification | `450.4 eps` relative | `1e-13` | `5.37e-5` |
//!
//! # The caller's tolerances in `f32`
//!
//! The configuration ([`crate::Config`]: [`crate::Settings`],
//! [`crate::simplex::SimplexSettings`]) is given in `f64` whatever the
//! scalar and rounded to it where it is used. Its `f64` defaults (1e-9) lie
//! below the rounding noise of `f32` (an `f32` SVD's noise singular values
//! reach about `sweeps n eps_f32 sigma_max`, 2e-5 at n = 15), so a
//! front-door type over `f32` starts from [`crate::Config::F32`]
//! ([`Real::CONFIG`]), every tolerance a power of 2 times `eps_f32` =
//! 2^-23 = 1.19e-7 and relative to the data's scale as in `f64`:
//!
//! | tolerance | `f64` | `f32` | stated as | why the `f32` value is safe |
//! |---|---:|---:|---|---|
//! | `unit_tol`, `orthogonality_tol` | 1e-6 | 7.63e-6 | `2^6 eps`, absolute on a unit vector | a unit vector rounded to `f32` and its norm (or dot product) formed in `f32` are off by at most about 4 eps = 4.8e-7, so `f32` accepts every vector the `f64` tolerance accepts, with that rounding on top |
//! | `rank_tol` | 1e-9 | 1.22e-4 | `2^10 eps` times `max(1, sigma_max)` | above the noise singular values of the `f32` Jacobi SVD (about `sweeps n eps`: 3e-5 for the 32 columns of J at the shipped capacity, 8 sweeps) by a factor of 4 or more; a true singular value below about `tol / 16` cannot be told from that noise in `f32` (the verdict band, below) |
//! | `closed_tol` (d* of LP1, LP2, LP3) | 1e-9 | 1.22e-4 | `2^10 eps`, d* being normalised (normal forces summing to at most n_c) | ten times the largest f32 - f64 difference of d* measured over the chapter fixtures and 3,000 random grasps (1.3e-5, `host/tests/f32_accuracy.rs`), and above the simplex's feasibility tolerance below |
//! | `max_magnitude` | 1e50 | 1e6 | about `MAX^(1/6)` | the deepest products the analysis forms (G J, the tableau's pivots) stay finite: 1e36 < `f32::MAX` = 3.4e38, as 1e300 < `f64::MAX` |
//! | simplex `feasibility_*`, `optimality_*`, `pivot_tol` | 1e-9 | 1.53e-5 | `2^7 eps`, absolute plus relative | above the rounding a tableau entry gathers over the pivots of these programs (about `pivots eps` on the equilibrated rows: 1.2e-5 after 100 pivots); a point still has to pass the certification below |
//! | certification of an optimum (`lp::verify::tolerance`) | 2e-8 | 3.05e-4 | `10 (feasibility_abs + feasibility_rel)`, relative per row | the point is rebuilt against the printed program in `f32`; an optimum that fails is `Inaccurate`, never a verdict, exactly as in `f64` |
//!
//! Nguyen's test ([`crate::nguyen`]) takes its own settings, likewise in
//! `f64` with an `f32` set ([`crate::nguyen::NguyenSettings::F32`], chosen
//! by [`crate::nguyen::NguyenSettings::for_scalar`]); its tolerances are the
//! same multiple of epsilon in both scalars, so the `f64` value is the one
//! it always was:
//!
//! | tolerance | `f64` | `f32` | stated as | why the `f32` value is safe |
//! |---|---:|---:|---|---|
//! | `parallel_tol`, `coincide_tol` | 1e-12 | 5.37e-4 | `4503.6 eps` (1e-12 eps / eps_f64; absolute on the cross product of unit normals, relative to `1 + \|V1\| + \|V2\|` for the vertices) | a unit normal rounded to `f32` and a cross product formed in it are off by about `4 eps` = 4.8e-7, so 1e-12 would take rounding for non-parallel normals and give a vertex some 1e6 grasp sizes away; 5.37e-4 (0.03 degrees) is 1,000 times that rounding |
//!
//! The quality indices and the grasp stiffness ([`crate::quality`]), the
//! least-norm solves and [`crate::subspace::subspace_distance`] have no
//! tolerance of their own: they use `rank_tol` and `max_magnitude` above,
//! and test for exact zeros.
//!
//! The SVD's and the simplex's internal thresholds (the first table) follow
//! `R::EPSILON` by themselves.
//!
//! # The verdict band
//!
//! A decision is *marginal* when the value deciding it lies within
//! [`Real::VERDICT_BAND`] of its threshold ([`Real::in_band`]): a singular
//! value within a factor 16 of `rank_tol * max(1, sigma_max)`, a d* within
//! a factor 16 of `closed_tol`. The `f32` kernel reports such a decision as
//! computed *and* flags it ([`crate::subspace::Subspaces::marginal`],
//! [`crate::FormClosure::marginal`],
//! [`crate::force::ForceClosure::marginal`], [`crate::Analysis::marginal`]):
//! a status, not a guess. The `f64` band is empty (factor 1), so no `f64`
//! answer changes. The `f32` and `f64` kernels may decide differently only
//! where the `f64` value lies in (1e-9, 16 x 1.22e-4]: in the random study
//! of `host/tests/f32_accuracy.rs` that happened for 116 of 3,000 grasps
//! (12 decided differently), never outside it.

use core::fmt::Debug;
use core::iter::Sum;
use core::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

mod sealed {
    /// Only `f32` and `f64` implement [`Real`](super::Real).
    pub trait Sealed {}
    impl Sealed for f32 {}
    impl Sealed for f64 {}
}

/// A binary IEEE 754 floating-point scalar: `f64` or `f32`.
///
/// Tolerances of the kernel are written as multiples of [`Real::EPSILON`]
/// (times the scale of the data), so they follow the precision.
pub trait Real:
    sealed::Sealed
    + Copy
    + Default
    + Debug
    + PartialEq
    + PartialOrd
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign
    + DivAssign
    + Sum
    + num_traits::Zero
    + num_traits::One
    + 'static
{
    /// 0.
    const ZERO: Self;
    /// 1.
    const ONE: Self;
    /// Machine epsilon: the distance from 1 to the next larger number
    /// (2^-52 for `f64`, 2^-23 for `f32`).
    const EPSILON: Self;
    /// The largest finite value.
    const MAX: Self;
    /// The smallest positive normal value.
    const MIN_POSITIVE: Self;
    /// A magnitude whose square plus one is still finite, with a wide
    /// margin: a guard against overflow when a value is squared (1e150 for
    /// `f64`, whose square root of `MAX` is 1.3e154; 1e18 for `f32`, whose
    /// square root of `MAX` is 1.8e19).
    const SQUARE_SAFE: Self;
    /// Bits in the significand, the implicit one included (53, 24).
    const MANTISSA_DIGITS: u32;
    /// +infinity.
    const INFINITY: Self;
    /// -infinity.
    const NEG_INFINITY: Self;
    /// One more than the smallest normal binary exponent: the smallest
    /// normal value is 2^(MIN_EXP - 1) (-1021, -125), as `f64::MIN_EXP`.
    const MIN_EXP: i32;
    /// One more than the largest binary exponent: `MAX` is below 2^MAX_EXP
    /// (1024, 128), as `f64::MAX_EXP`.
    const MAX_EXP: i32;
    /// The default configuration of a front-door type computing in this
    /// scalar: [`crate::Config::DEFAULT`] for `f64`, [`crate::Config::F32`]
    /// for `f32` (the table in the module documentation).
    const CONFIG: crate::Config;
    /// The verdict band: a singular value deciding a rank, or a d* deciding
    /// a closure verdict, that lies within this factor of its threshold
    /// (`tol / VERDICT_BAND < x <= tol * VERDICT_BAND`) is reported as
    /// *marginal*: the decision is not resolved at this precision. 1 for
    /// `f64` (no band: the reference precision, whose answers are what they
    /// always were), 16 for `f32` (see the module documentation).
    const VERDICT_BAND: f64;
    /// The scalar's name: "f64" or "f32".
    const NAME: &'static str;

    /// Whether `x` lies within [`Real::VERDICT_BAND`] of the threshold
    /// `tol` (never for `f64`, whose band is empty).
    #[inline]
    fn in_band(x: Self, tol: Self) -> bool {
        let band = Self::from_f64(Self::VERDICT_BAND);
        band > Self::ONE && x > tol / band && x <= tol * band
    }

    /// |x|.
    fn abs(self) -> Self;
    /// The correctly rounded square root (NaN below 0).
    fn sqrt(self) -> Self;
    /// sqrt(x^2 + y^2) without undue overflow or underflow.
    fn hypot(self, y: Self) -> Self;
    /// (sin, cos) of an `f64` angle with |angle| < 2^20 pi / 2 (NaN
    /// beyond), in this scalar: libm's `f64` values bit for bit, or for
    /// `f32` single-precision kernels (`linalg::trig`). The angles are the
    /// friction cones' (28.43, 28.44), computed in `f64` for both scalars.
    fn sin_cos(angle: f64) -> (Self, Self);
    /// The largest integer value not above x.
    fn floor(self) -> Self;
    /// (m, e) with x = m 2^e and |m| in [0.5, 1) (m = x for 0, inf, NaN).
    fn frexp(self) -> (Self, i32);
    /// x 2^e, exact unless it under- or overflows.
    fn ldexp(self, e: i32) -> Self;
    /// 2^e built from its bits, e clamped to the normal exponents
    /// `MIN_EXP - 1 ..= MAX_EXP - 1` (no call, unlike `ldexp`).
    fn pow2(e: i32) -> Self;
    /// The larger of the two; the other one when one is NaN.
    fn max(self, other: Self) -> Self;
    /// The smaller of the two; the other one when one is NaN.
    fn min(self, other: Self) -> Self;
    /// Neither infinite nor NaN.
    fn is_finite(self) -> bool;
    /// NaN.
    fn is_nan(self) -> bool;
    /// The nearest value to `x` (exact for `f64`; rounded to nearest for
    /// `f32`, infinite beyond its range).
    fn from_f64(x: f64) -> Self;
    /// The value as `f64`: exact for both.
    fn to_f64(self) -> f64;
    /// `i` as a value's bit pattern (for the small numbers used, a
    /// subnormal; never computed with): how the simplex stores a column
    /// index among its entries, with no conversion (a Cortex-M4F converts
    /// `f64` to integers in software, and `f32` through `f64`).
    fn from_index(i: usize) -> Self;
    /// The index that [`from_index`](Real::from_index) stored (its bit
    /// pattern; a pattern beyond `usize` saturates).
    fn to_index(self) -> usize;
}

impl Real for f64 {
    const ZERO: Self = 0.0;
    const ONE: Self = 1.0;
    const EPSILON: Self = f64::EPSILON;
    const MAX: Self = f64::MAX;
    const MIN_POSITIVE: Self = f64::MIN_POSITIVE;
    const SQUARE_SAFE: Self = 1e150;
    const MANTISSA_DIGITS: u32 = f64::MANTISSA_DIGITS;
    const INFINITY: Self = f64::INFINITY;
    const NEG_INFINITY: Self = f64::NEG_INFINITY;
    const MIN_EXP: i32 = f64::MIN_EXP;
    const MAX_EXP: i32 = f64::MAX_EXP;
    const CONFIG: crate::Config = crate::Config::DEFAULT;
    const VERDICT_BAND: f64 = 1.0;
    const NAME: &'static str = "f64";

    #[inline]
    fn abs(self) -> Self {
        libm::fabs(self)
    }
    #[inline]
    fn sqrt(self) -> Self {
        libm::sqrt(self)
    }
    #[inline]
    fn hypot(self, y: Self) -> Self {
        libm::hypot(self, y)
    }
    #[inline]
    fn sin_cos(angle: f64) -> (Self, Self) {
        crate::linalg::trig::sin_cos(angle)
    }
    #[inline]
    fn floor(self) -> Self {
        libm::floor(self)
    }
    #[inline]
    fn frexp(self) -> (Self, i32) {
        libm::frexp(self)
    }
    #[inline]
    fn ldexp(self, e: i32) -> Self {
        libm::ldexp(self, e)
    }
    #[inline]
    fn pow2(e: i32) -> Self {
        f64::from_bits(((e + 1023).clamp(1, 2046) as u64) << 52)
    }
    #[inline]
    fn max(self, other: Self) -> Self {
        f64::max(self, other)
    }
    #[inline]
    fn min(self, other: Self) -> Self {
        f64::min(self, other)
    }
    #[inline]
    fn is_finite(self) -> bool {
        f64::is_finite(self)
    }
    #[inline]
    fn is_nan(self) -> bool {
        f64::is_nan(self)
    }
    #[inline]
    fn from_f64(x: f64) -> Self {
        x
    }
    #[inline]
    fn to_f64(self) -> f64 {
        self
    }
    #[inline]
    fn from_index(i: usize) -> Self {
        f64::from_bits(i as u64)
    }
    #[inline]
    fn to_index(self) -> usize {
        usize::try_from(self.to_bits()).unwrap_or(usize::MAX)
    }
}

impl Real for f32 {
    const ZERO: Self = 0.0;
    const ONE: Self = 1.0;
    const EPSILON: Self = f32::EPSILON;
    const MAX: Self = f32::MAX;
    const MIN_POSITIVE: Self = f32::MIN_POSITIVE;
    const SQUARE_SAFE: Self = 1e18;
    const MANTISSA_DIGITS: u32 = f32::MANTISSA_DIGITS;
    const INFINITY: Self = f32::INFINITY;
    const NEG_INFINITY: Self = f32::NEG_INFINITY;
    const MIN_EXP: i32 = f32::MIN_EXP;
    const MAX_EXP: i32 = f32::MAX_EXP;
    const CONFIG: crate::Config = crate::Config::F32;
    const VERDICT_BAND: f64 = 16.0;
    const NAME: &'static str = "f32";

    #[inline]
    fn abs(self) -> Self {
        libm::fabsf(self)
    }
    #[inline]
    fn sqrt(self) -> Self {
        libm::sqrtf(self)
    }
    #[inline]
    fn hypot(self, y: Self) -> Self {
        libm::hypotf(self, y)
    }
    #[inline]
    fn sin_cos(angle: f64) -> (Self, Self) {
        crate::linalg::trig::sin_cos_single(angle)
    }
    #[inline]
    fn floor(self) -> Self {
        libm::floorf(self)
    }
    #[inline]
    fn frexp(self) -> (Self, i32) {
        libm::frexpf(self)
    }
    #[inline]
    fn ldexp(self, e: i32) -> Self {
        libm::ldexpf(self, e)
    }
    #[inline]
    fn pow2(e: i32) -> Self {
        f32::from_bits(((e + 127).clamp(1, 254) as u32) << 23)
    }
    #[inline]
    fn max(self, other: Self) -> Self {
        f32::max(self, other)
    }
    #[inline]
    fn min(self, other: Self) -> Self {
        f32::min(self, other)
    }
    #[inline]
    fn is_finite(self) -> bool {
        f32::is_finite(self)
    }
    #[inline]
    fn is_nan(self) -> bool {
        f32::is_nan(self)
    }
    #[inline]
    fn from_f64(x: f64) -> Self {
        x as f32
    }
    #[inline]
    fn to_f64(self) -> f64 {
        f64::from(self)
    }
    #[inline]
    fn from_index(i: usize) -> Self {
        f32::from_bits(u32::try_from(i).unwrap_or(u32::MAX))
    }
    #[inline]
    fn to_index(self) -> usize {
        usize::try_from(self.to_bits()).unwrap_or(usize::MAX)
    }
}

/// Multiplies every entry of `xs` by 2^e, each as `x.ldexp(e)` gives it:
/// by the power itself when 2^e is a normal number (one correctly rounded
/// product per entry, which is the value `ldexp` rounds to, and no call),
/// else entry by entry through `ldexp` (a power outside the format's
/// exponents, as when a matrix's largest entry is subnormal).
pub(crate) fn scale_by_pow2<R: Real>(xs: &mut [R], e: i32) {
    if (R::MIN_EXP - 1..R::MAX_EXP).contains(&e) {
        let f = R::pow2(e);
        for x in xs {
            *x *= f;
        }
    } else {
        for x in xs {
            *x = x.ldexp(e);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{Real, scale_by_pow2};

    #[test]
    fn constants_are_the_formats() {
        assert_eq!(<f64 as Real>::EPSILON, 2f64.powi(-52));
        assert_eq!(<f32 as Real>::EPSILON, 2f32.powi(-23));
        let big = <f32 as Real>::SQUARE_SAFE;
        assert!((big * big + 1.0).is_finite());
        let big = <f64 as Real>::SQUARE_SAFE;
        assert!((big * big + 1.0).is_finite());
    }

    /// `scale_by_pow2` multiplies by 2^e when that is a normal number: the
    /// product is correctly rounded, as libm's scaling is, so the two agree
    /// bit for bit, also where the result is subnormal (rounded), overflows, or
    /// the input is a zero, an infinity or NaN. Checked on values spread
    /// over every binade (an LCG's bits) against every exponent that can
    /// matter (all of them near the edges of the normal exponents).
    #[test]
    fn scale_by_pow2_is_libms_ldexp_bit_for_bit() {
        fn scaled<R: Real>(x: R, e: i32) -> R {
            let mut v = [x];
            scale_by_pow2(&mut v, e);
            v[0]
        }
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = || {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1);
            state
        };
        let special64 = [
            0.0,
            -0.0,
            1.0,
            -1.5,
            f64::MIN_POSITIVE,
            5e-324,
            f64::MAX,
            f64::INFINITY,
            f64::NAN,
        ];
        let special32 = [
            0.0f32,
            -0.0,
            1.0,
            -1.5,
            f32::MIN_POSITIVE,
            1e-45,
            f32::MAX,
            f32::INFINITY,
            f32::NAN,
        ];
        for k in 0..400 {
            let bits = next();
            let x64 = special64.get(k).copied().unwrap_or(f64::from_bits(bits));
            let x32 = special32
                .get(k)
                .copied()
                .unwrap_or(f32::from_bits((bits >> 32) as u32));
            // Every exponent around the edges of the normal range of either
            // format, where the fast path hands over to libm.
            let edges = (-1080..=-1010)
                .chain(1010..=1030)
                .chain(-160..=-120)
                .chain(120..=135);
            for e in (-1200..=1200).step_by(7).chain(-60..=60).chain(edges) {
                let (a, b) = (scaled(x64, e), libm::ldexp(x64, e));
                assert!(
                    a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()),
                    "{x64:e} 2^{e}: {a:e} vs {b:e}"
                );
                let (a, b) = (scaled(x32, e), libm::ldexpf(x32, e));
                assert!(
                    a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()),
                    "{x32:e} 2^{e}: {a:e} vs {b:e}"
                );
            }
        }
    }

    #[test]
    fn conversions_round_to_nearest() {
        // 1 + 2^-24 is halfway between two f32 values: ties to even gives 1.
        assert_eq!(<f32 as Real>::from_f64(1.0 + 2f64.powi(-24)), 1.0);
        assert_eq!(
            <f32 as Real>::from_f64(1.0 + 2f64.powi(-23)),
            1.0 + f32::EPSILON
        );
        assert_eq!(<f32 as Real>::to_f64(0.1f32), f64::from(0.1f32));
        assert_eq!(<f32 as Real>::frexp(12.0), (0.75, 4));
        assert_eq!(<f32 as Real>::ldexp(0.75, 4), 12.0);
        for e in [-200, -149, -126, -1, 0, 1, 127, 128, 300] {
            let c = e.clamp(f32::MIN_EXP - 1, f32::MAX_EXP - 1);
            assert_eq!(<f32 as Real>::pow2(e), libm::ldexpf(1.0, c), "{e}");
            let c = e.clamp(f64::MIN_EXP - 1, f64::MAX_EXP - 1);
            assert_eq!(<f64 as Real>::pow2(e), libm::ldexp(1.0, c), "{e}");
        }
    }
}
