//! sin and cos of the friction cones' angles (28.43, 28.44): the angles
//! 2 pi k / n_g, pi / n_g and the face mid angles, all below 3 pi.
//!
//! libm's `sin` and `cos` carry a reduction for arguments of any size
//! (Payne–Hanek, about 4 KB of code and a table on Cortex-M); the cones
//! need the Cody–Waite reduction only. [`sin_cos`] is libm 0.2.16's `sin`
//! and `cos` (FreeBSD msun's `k_sin.c`, `k_cos.c`, `e_rem_pio2.c`) for
//! |x| < 2^20 pi / 2, the same operations in the same order, so its values
//! are libm's bit for bit there (tested against libm on every angle the
//! cones use and on random arguments); beyond that range it gives NaN.
//! [`sin_cos_single`] is the `f32` kernel's: the same reduction, then
//! libm's single-precision kernels of `sinf` / `cosf` (`k_sinf.c`,
//! `k_cosf.c`, in f64 as there), fewer of a Cortex-M4F's software f64
//! operations (an f32 analysis of Example 1 there took 187,760
//! instructions with the f64 kernels, 165,600 with these;
//! `scripts/firmware.sh`, Small, "s").
//!
//! ```text
//! Copyright (C) 1993 by Sun Microsystems, Inc. All rights reserved.
//! Developed at SunSoft, a Sun Microsystems, Inc. business.
//! Permission to use, copy, modify, and distribute this
//! software is freely granted, provided that this notice
//! is preserved.
//! ```

// fdlibm's constants, by their bits (as its sources give them).
const S1: f64 = f64::from_bits(0xbfc5_5555_5555_5549);
const S2: f64 = f64::from_bits(0x3f81_1111_1110_f8a6);
const S3: f64 = f64::from_bits(0xbf2a_01a0_19c1_61d5);
const S4: f64 = f64::from_bits(0x3ec7_1de3_57b1_fe7d);
const S5: f64 = f64::from_bits(0xbe5a_e5e6_8a2b_9ceb);
const S6: f64 = f64::from_bits(0x3de5_d93a_5acf_d57c);

const C1: f64 = f64::from_bits(0x3fa5_5555_5555_554c);
const C2: f64 = f64::from_bits(0xbf56_c16c_16c1_5177);
const C3: f64 = f64::from_bits(0x3efa_01a0_19cb_1590);
const C4: f64 = f64::from_bits(0xbe92_7e4f_809c_52ad);
const C5: f64 = f64::from_bits(0x3e21_ee9e_bdb4_b1c4);
const C6: f64 = f64::from_bits(0xbda8_fae9_be88_38d4);

// libm's single-precision kernels (k_sinf.c, k_cosf.c), evaluated in f64:
// |sin(x) / x - s(x)| < 2^-37.5 and |cos(x) - c(x)| < 2^-34.1 on
// [-pi/4, pi/4].
const SF1: f64 = f64::from_bits(0xbfc5_5555_54cb_ac77);
const SF2: f64 = f64::from_bits(0x3f81_1110_896e_fbb2);
const SF3: f64 = f64::from_bits(0xbf2a_00f9_e2ca_e774);
const SF4: f64 = f64::from_bits(0x3ec6_cd87_8c3b_46a7);
const CF0: f64 = f64::from_bits(0xbfdf_ffff_fd0c_5e81);
const CF1: f64 = f64::from_bits(0x3fa5_5553_e105_3a42);
const CF2: f64 = f64::from_bits(0xbf56_c087_e80f_1e27);
const CF3: f64 = f64::from_bits(0x3ef9_9342_e0ee_5069);

/// 1.5 / f64::EPSILON: adding it rounds to an integer.
const TO_INT: f64 = 1.5 / f64::EPSILON;
const INV_PIO2: f64 = f64::from_bits(0x3fe4_5f30_6dc9_c883);
/// pi / 2 in three parts of 33 bits (`PIO2_n`) and their tails (`PIO2_nT`).
const PIO2_1: f64 = f64::from_bits(0x3ff9_21fb_5440_0000);
const PIO2_1T: f64 = f64::from_bits(0x3dd0_b461_1a62_6331);
const PIO2_2: f64 = f64::from_bits(0x3dd0_b461_1a60_0000);
const PIO2_2T: f64 = f64::from_bits(0x3ba3_198a_2e03_7073);
const PIO2_3: f64 = f64::from_bits(0x3ba3_198a_2e00_0000);
const PIO2_3T: f64 = f64::from_bits(0x397b_839a_2520_49c1);

/// High word of |x| at pi / 4: at or below it, no reduction.
const PIO4_HIGH: u32 = 0x3fe9_21fb;
/// High word of |x| at 2^20 pi / 2: from it on, NaN (libm's Payne-Hanek
/// range, which the cones never reach).
const LIMIT_HIGH: u32 = 0x4139_21fb;

/// High word of |x|, as fdlibm tests its ranges.
fn high_word(x: f64) -> u32 {
    (x.to_bits() >> 32) as u32 & 0x7fff_ffff
}

/// sin on [-pi/4, pi/4] of x + y (y the reduction's tail; `tail` false
/// when y = 0, which libm evaluates in another order).
fn k_sin(x: f64, y: f64, tail: bool) -> f64 {
    let z = x * x;
    let w = z * z;
    let r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
    let v = z * x;
    if tail {
        x - ((z * (0.5 * y - v * r) - y) - v * S1)
    } else {
        x + v * (S1 + z * r)
    }
}

/// cos on [-pi/4, pi/4] of x + y.
fn k_cos(x: f64, y: f64) -> f64 {
    let z = x * x;
    let w = z * z;
    let r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    w + (((1.0 - w) - hz) + (z * r - x * y))
}

/// sin on [-pi/4, pi/4] to single precision.
fn k_sinf(x: f64) -> f32 {
    let z = x * x;
    let w = z * z;
    let r = SF3 + z * SF4;
    let s = z * x;
    ((x + s * (SF1 + z * SF2)) + s * w * r) as f32
}

/// cos on [-pi/4, pi/4] to single precision.
fn k_cosf(x: f64) -> f32 {
    let z = x * x;
    let w = z * z;
    let r = CF2 + z * CF3;
    (((1.0 + z * CF0) + w * CF1) + (w * z) * r) as f32
}

/// (n, y0, y1) with x = n pi / 2 + y0 + y1, |y0 + y1| <= pi / 4: libm's
/// Cody–Waite reduction (`rem_pio2`'s medium case, taken for every
/// |x| > 9 pi / 4 and near multiples of pi / 2 below; for the other
/// arguments libm's shortcut for n = 1..4 does the first round of the same
/// arithmetic, which the tests check gives the same bits).
fn reduce(x: f64) -> (i32, f64, f64) {
    let ix = high_word(x);
    let f_n = (x * INV_PIO2 + TO_INT) - TO_INT;
    let n = f_n as i32;
    let mut r = x - f_n * PIO2_1;
    let mut w = f_n * PIO2_1T;
    let mut y0 = r - w;
    let ex = (ix >> 20) as i32;
    let exponent = |y: f64| (y.to_bits() >> 52) as i32 & 0x7ff;
    // A second round (good to 118 bits) when the first cancelled more
    // than 16 bits, a third (151 bits) when the second cancelled 49.
    for (part, tail, cancelled) in [(PIO2_2, PIO2_2T, 16), (PIO2_3, PIO2_3T, 49)] {
        if ex - exponent(y0) <= cancelled {
            break;
        }
        let t = r;
        w = f_n * part;
        r = t - w;
        w = f_n * tail - ((t - r) - w);
        y0 = r - w;
    }
    (n, y0, (r - y0) - w)
}

/// (sin x, cos x) for |x| < 2^20 pi / 2, libm's values; NaN for both
/// beyond that (and for infinite or NaN x).
pub(crate) fn sin_cos(x: f64) -> (f64, f64) {
    let ix = high_word(x);
    if ix <= PIO4_HIGH {
        // |x| <~ pi / 4: no reduction; libm's shortcuts for tiny x.
        let s = if ix < 0x3e50_0000 {
            x
        } else {
            k_sin(x, 0.0, false)
        };
        let c = if ix < 0x3e46_a09e { 1.0 } else { k_cos(x, 0.0) };
        return (s, c);
    }
    if ix >= LIMIT_HIGH {
        return (f64::NAN, f64::NAN);
    }
    let (n, y0, y1) = reduce(x);
    quadrant(n, (k_sin(y0, y1, true), k_cos(y0, y1)))
}

/// The quadrant's signs and swap: (sin, cos) of x = n pi / 2 + y from
/// (sin y, cos y).
fn quadrant<T: core::ops::Neg<Output = T>>(n: i32, (s, c): (T, T)) -> (T, T) {
    match n & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

/// (sin x, cos x) for |x| < 2^20 pi / 2 in single precision (NaN beyond):
/// libm's `sinf` / `cosf` kernels after [`reduce`]'s reduction of the f64
/// x (whose tail y1, below an f64 unit in the last place of y0, `f32`
/// cannot show), within an
/// `f32` rounding of the true values but for arguments within 2^-34 of a
/// rounding tie.
pub(crate) fn sin_cos_single(x: f64) -> (f32, f32) {
    let ix = high_word(x);
    if ix >= LIMIT_HIGH {
        return (f32::NAN, f32::NAN);
    }
    let (n, y) = if ix <= PIO4_HIGH {
        (0, x)
    } else {
        let (n, y0, _) = reduce(x);
        (n, y0)
    };
    quadrant(n, (k_sinf(y), k_cosf(y)))
}

#[cfg(test)]
mod tests {
    use super::{sin_cos, sin_cos_single};
    use crate::closure::cone::MAX_GENERATORS;
    use crate::splitmix::splitmix64;
    use core::f64::consts::PI;

    fn same(x: f64) {
        let (s, c) = sin_cos(x);
        assert_eq!(s.to_bits(), libm::sin(x).to_bits(), "sin {x:e}");
        assert_eq!(c.to_bits(), libm::cos(x).to_bits(), "cos {x:e}");
    }

    /// Every angle the cones compute, as they compute it (cone.rs), is
    /// libm's bit for bit.
    #[test]
    fn the_cones_angles_are_libms() {
        cone_angles(same);
    }

    /// Calls `f` on every angle the cones compute (cone.rs), as they
    /// compute it: pi / n_g, the generators' 2 pi (k + 1) / n_g and the
    /// faces' mid angles.
    fn cone_angles(mut f: impl FnMut(f64)) {
        for n in 1..=MAX_GENERATORS {
            let half = PI / n as f64;
            f(half);
            for k in 0..n {
                f(2.0 * PI * (k + 1) as f64 / n as f64);
                f(2.0 * half * (k + 1) as f64 + half);
            }
        }
    }

    /// Random arguments over the whole range, both signs, and near the
    /// multiples of pi / 2 where the reduction cancels.
    #[test]
    fn random_and_near_multiples_of_half_pi_are_libms() {
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        for i in 0..200_000 {
            let bits = splitmix64(&mut state);
            let u = (bits >> 11) as f64 / (1u64 << 53) as f64;
            let x = match i % 4 {
                0 => (u - 0.5) * 20.0,
                1 => (u - 0.5) * 3.0e6,
                2 => libm::ldexp(u, -(i % 60)),
                _ => f64::from_bits(
                    (PI / 2.0 * (i % 9 + 1) as f64)
                        .to_bits()
                        .wrapping_add(bits >> 58)
                        .wrapping_sub(32),
                ),
            };
            same(x);
        }
        for x in [0.0, -0.0, 1e-300, 5e-324, PI / 4.0, 3.0 * PI / 4.0, 1.647e6] {
            same(x);
        }
    }

    #[test]
    fn beyond_the_range_is_nan() {
        for x in [1.7e6, -1e300, f64::INFINITY, f64::NAN] {
            let (s, c) = sin_cos(x);
            assert!(s.is_nan() && c.is_nan(), "{x:e}");
            let (s, c) = sin_cos_single(x);
            assert!(s.is_nan() && c.is_nan(), "{x:e}");
        }
    }

    /// Distance in f32 units in the last place.
    fn ulps(a: f32, b: f32) -> u32 {
        let key = |v: f32| {
            let b = v.to_bits() as i32;
            if b < 0 { i32::MIN - b } else { b }
        };
        key(a).abs_diff(key(b))
    }

    /// The single-precision values are libm's f64 values rounded to f32,
    /// to within one unit in the last place, and equal to them on all but
    /// a few arguments (those near a rounding tie of f32).
    #[test]
    fn single_precision_is_the_double_rounded() {
        let mut state = 0x853c_49e6_748f_ea9b_u64;
        let (mut total, mut equal) = (0, 0);
        let mut check = |x: f64| {
            let (s, c) = sin_cos_single(x);
            for (got, want) in [(s, libm::sin(x) as f32), (c, libm::cos(x) as f32)] {
                assert!(ulps(got, want) <= 1, "{x:e}: {got:e} vs {want:e}");
                total += 1;
                equal += usize::from(got == want);
            }
        };
        cone_angles(&mut check);
        for _ in 0..100_000 {
            let bits = splitmix64(&mut state);
            check(((bits >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 40.0);
        }
        assert!(equal * 1000 >= total * 999, "{equal} of {total}");
    }
}
