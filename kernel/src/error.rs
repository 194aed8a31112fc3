//! The kernel's error type: malformed input, named by what and where.
//!
//! Infeasible, unbounded and iteration-limited LPs are *outcomes*
//! ([`crate::simplex::Status`]), not errors. `Err` is reserved for input the
//! kernel refuses to work on, and is returned before any work is done.

use core::fmt;

/// Which vector of a contact or joint a value belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Field {
    /// Contact point c_i.
    Point,
    /// Contact normal n_i.
    Normal,
    /// Contact tangent t_i.
    Tangent,
    /// Friction coefficient mu_i.
    Mu,
    /// Torsional friction coefficient upsilon_i.
    Torsion,
    /// Joint origin zeta_j.
    Origin,
    /// Joint axis z_j.
    Axis,
    /// Object origin p.
    ObjectOrigin,
    /// An entry of an explicit matrix or of a right-hand side.
    Entry,
    /// A setting (tolerance, cone parameter).
    Setting,
}

impl fmt::Display for Field {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Field::Point => "point",
            Field::Normal => "normal",
            Field::Tangent => "tangent",
            Field::Mu => "mu",
            Field::Torsion => "torsion",
            Field::Origin => "origin",
            Field::Axis => "axis",
            Field::ObjectOrigin => "object origin",
            Field::Entry => "matrix entry",
            Field::Setting => "setting",
        })
    }
}

/// What a capacity or dimension error is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Item {
    /// Contacts in a grasp.
    Contacts,
    /// Joints in a hand.
    Joints,
    /// Entries of a fixed-capacity matrix buffer.
    MatrixEntries,
    /// Rows of an LP.
    LpRows,
    /// Columns (variables) of an LP.
    LpColumns,
    /// Generators of a linearised friction cone.
    ConeGenerators,
    /// Face rows of all linearised friction cones at once (28.46): the
    /// capacity's n_g on every contact, soft fingers.
    ConeFaces,
    /// Rows selected for partial closure.
    SelectedRows,
}

impl fmt::Display for Item {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Item::Contacts => "contacts",
            Item::Joints => "joints",
            Item::MatrixEntries => "matrix entries",
            Item::LpRows => "LP rows",
            Item::LpColumns => "LP columns",
            Item::ConeGenerators => "cone generators",
            Item::ConeFaces => "cone faces",
            Item::SelectedRows => "selected rows",
        })
    }
}

/// Where a bad value sits.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Place {
    /// Contact i (0-based in the kernel; messages print it 1-based, as the chapter).
    Contact(usize),
    /// Joint j (0-based; printed 1-based).
    Joint(usize),
    /// The object (its origin p).
    Object,
    /// Entry (row, column) of an explicit matrix, 0-based (printed 1-based).
    Matrix {
        /// `'G'`, `'J'`, `'A'`, `'b'`, `'c'`, `'g'`.
        name: char,
        /// Row.
        row: usize,
        /// Column.
        col: usize,
    },
    /// A setting.
    Setting,
}

impl fmt::Display for Place {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Place::Contact(i) => write!(f, "contact {}", i + 1),
            Place::Joint(j) => write!(f, "joint {}", j + 1),
            Place::Object => f.write_str("object"),
            Place::Matrix { name, row, col } => write!(f, "{name}[{}, {}]", row + 1, col + 1),
            Place::Setting => f.write_str("settings"),
        }
    }
}

/// Every way the kernel refuses input.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Error {
    /// A NaN or infinite value.
    NonFinite {
        /// Where it is.
        place: Place,
        /// Which value.
        field: Field,
    },
    /// A normal, tangent or axis of zero length.
    ZeroVector {
        /// Where it is.
        place: Place,
        /// Which vector.
        field: Field,
    },
    /// A normal, tangent or axis whose length differs from 1 by more than the
    /// unit tolerance ([`crate::Settings::unit_tol`]).
    NotUnit {
        /// Where it is.
        place: Place,
        /// Which vector.
        field: Field,
        /// Its Euclidean length.
        norm: f64,
    },
    /// A finite value whose magnitude exceeds
    /// [`crate::Settings::max_magnitude`].
    TooLarge {
        /// Where it is.
        place: Place,
        /// Which value.
        field: Field,
        /// The limit it exceeds.
        limit: f64,
    },
    /// A tangent whose dot product with the normal exceeds
    /// [`crate::Settings::orthogonality_tol`].
    NotOrthogonal {
        /// The contact.
        contact: usize,
        /// |n . t|.
        dot: f64,
    },
    /// A friction or torsion coefficient below zero.
    Negative {
        /// Where it is.
        place: Place,
        /// Which coefficient.
        field: Field,
    },
    /// A contact model that does not exist in this space (SF in the plane).
    ModelNotPlanar {
        /// The contact.
        contact: usize,
    },
    /// A planar vector with a non-zero z component, or a planar revolute axis
    /// other than +z / -z.
    NotInPlane {
        /// Where it is.
        place: Place,
        /// Which vector.
        field: Field,
    },
    /// A joint says it moves a contact the grasp does not have.
    MissingContact {
        /// The joint.
        joint: usize,
        /// The contact index it names.
        contact: usize,
    },
    /// A fixed capacity was exceeded.
    Capacity {
        /// What overflowed.
        item: Item,
        /// How many were needed.
        needed: usize,
        /// The compile-time capacity.
        capacity: usize,
    },
    /// Two sizes that must agree do not.
    Dimension {
        /// Which matrix or vector (`'G'`, `'J'`, `'A'`, `'b'`, `'c'`, `'g'`, ...).
        name: char,
        /// The size it must have.
        expected: usize,
        /// The size it has.
        found: usize,
    },
    /// A grasp with no contacts.
    EmptyGrasp,
    /// A setting out of its documented range.
    BadSetting {
        /// Its name.
        name: &'static str,
    },
    /// An argument of a call out of its documented range (a force budget).
    BadArgument {
        /// Its name.
        name: &'static str,
    },
    /// A per-cycle call before any grasp was loaded
    /// ([`crate::ContactForceSolver::load`]).
    NotLoaded,
    /// A wrench row index outside 0..n_nu, or repeated.
    BadRow {
        /// The row index (0-based; printed 1-based).
        row: usize,
    },
    /// A force or torque limit, or a safety factor, of the contact-force
    /// program ([`crate::controller::ForceRequest`]) that is out of range.
    BadLimit {
        /// The contact or joint it belongs to ([`Place::Setting`]: the
        /// safety factor or the budget).
        place: Place,
        /// `"f_min"`, `"f_max"`, `"tau_max"`, `"safety"` or `"budget"`.
        name: &'static str,
    },
    /// A stiffness that is not positive and finite
    /// ([`crate::quality::stiffness`]).
    NotPositive {
        /// What it belongs to: `"contact"`, `"joint"` or `"synergy"`.
        item: &'static str,
        /// Its index (0-based; printed 1-based).
        index: usize,
    },
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Error::NonFinite { place, field } => write!(f, "{place}: {field} is not finite"),
            Error::ZeroVector { place, field } => write!(f, "{place}: {field} has zero length"),
            Error::NotUnit { place, field, norm } => {
                write!(f, "{place}: {field} is not unit (length {})", Num(norm))
            }
            Error::TooLarge {
                place,
                field,
                limit,
            } => write!(
                f,
                "{place}: {field} exceeds the magnitude limit {}",
                Num(limit)
            ),
            Error::NotOrthogonal { contact, dot } => write!(
                f,
                "contact {}: tangent is not orthogonal to the normal (|n.t| = {})",
                contact + 1,
                Num(dot)
            ),
            Error::Negative { place, field } => write!(f, "{place}: {field} is negative"),
            Error::ModelNotPlanar { contact } => write!(
                f,
                "contact {}: the soft-finger model does not exist in a planar grasp",
                contact + 1
            ),
            Error::NotInPlane { place, field } => {
                write!(
                    f,
                    "{place}: {field} does not lie in the plane of a planar grasp"
                )
            }
            Error::MissingContact { joint, contact } => write!(
                f,
                "joint {}: moves contact {}, which the grasp does not have",
                joint + 1,
                contact + 1
            ),
            Error::Capacity {
                item,
                needed,
                capacity,
            } => write!(f, "too many {item}: {needed} needed, capacity {capacity}"),
            Error::Dimension {
                name,
                expected,
                found,
            } => write!(f, "{name}: size {found}, expected {expected}"),
            Error::EmptyGrasp => f.write_str("the grasp has no contacts"),
            Error::BadSetting { name } => write!(f, "setting {name} is out of range"),
            Error::BadArgument { name } => write!(f, "argument {name} is out of range"),
            Error::NotLoaded => f.write_str("no grasp is loaded: call load first"),
            Error::BadRow { row } => {
                write!(f, "wrench row {} is out of range or repeated", row + 1)
            }
            Error::BadLimit { place, name } => write!(f, "{place}: {name} is out of range"),
            Error::NotPositive { item, index } => write!(
                f,
                "{item} {}: stiffness must be positive and finite",
                index + 1
            ),
        }
    }
}

impl core::error::Error for Error {}

/// Displays an `f64` in scientific notation with six significant digits
/// using integer arithmetic only: core's float formatting keeps panicking
/// asserts, and the kernel's link check allows none.
#[derive(Debug, Clone, Copy)]
pub struct Num(pub f64);

/// 10^(2^i), i = 0..9.
const POW10: [f64; 9] = [1e1, 1e2, 1e4, 1e8, 1e16, 1e32, 1e64, 1e128, 1e256];

/// (m, e) with a = m 10^e and m in [1, 10) up to a few roundings (a finite
/// and positive): a divided by, or multiplied by, the powers 10^(2^i) that
/// keep it at least 1 or below 10, largest first. libm's `log10` and `pow`
/// would do it in one step each but cost about 2.1 KB of Cortex-M4F code
/// (opt-level "s"); the
/// roundings here (at most 9 divisions or multiplications, about 1e-15
/// relative) move a sixth digit only on a rounding tie.
fn decimal(a: f64) -> (f64, i32) {
    let (mut m, mut e) = (a, 0);
    for (i, p) in POW10.iter().enumerate().rev() {
        if m >= *p {
            m /= p;
            e += 1 << i;
        }
    }
    for (i, p) in POW10.iter().enumerate().rev() {
        if m * p < 10.0 {
            m *= p;
            e -= 1 << i;
        }
    }
    (m, e)
}

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.0;
        if x.is_nan() {
            return f.write_str("NaN");
        }
        if x.is_sign_negative() && x != 0.0 {
            f.write_str("-")?;
        }
        let a = libm::fabs(x);
        if a.is_infinite() {
            return f.write_str("inf");
        }
        if a == 0.0 {
            return f.write_str("0");
        }
        let (m, mut e) = decimal(a);
        // 100000 <= digits < 1000000 after the carry fix-up below. u32, not
        // u64: core's u64 formatting keeps a bounds check at opt-level "s"
        // on 32-bit targets (Cortex-M).
        // floor(x + 0.5) is libm's round here: x >= 1e5 - 1, where adding
        // 0.5 is exact.
        let mut digits = (m * 1e5 + 0.5) as u32;
        if digits >= 1_000_000 {
            digits /= 10;
            e += 1;
        } else if digits < 100_000 {
            digits *= 10;
            e -= 1;
        }
        write!(f, "{}.{:05}e{}", digits / 100_000, digits % 100_000, e)
    }
}

#[cfg(test)]
mod tests {
    extern crate std;
    use super::Num;
    use crate::splitmix::splitmix64;
    use std::format;

    #[test]
    fn num_formats_like_scientific_notation() {
        assert_eq!(format!("{}", Num(1.1)), "1.10000e0");
        assert_eq!(format!("{}", Num(-0.000123456789)), "-1.23457e-4");
        assert_eq!(format!("{}", Num(9.999999999)), "1.00000e1");
        assert_eq!(format!("{}", Num(1e300)), "1.00000e300");
        assert_eq!(format!("{}", Num(0.0)), "0");
        assert_eq!(format!("{}", Num(f64::NAN)), "NaN");
        assert_eq!(format!("{}", Num(f64::NEG_INFINITY)), "-inf");
        assert_eq!(format!("{}", Num(5e-324)), "4.94066e-324");
        assert_eq!(format!("{}", Num(f64::MAX)), "1.79769e308");
    }

    /// Against core's exactly rounded `{:.5e}` over the whole range: the
    /// same text unless the value lies within about 1e-11 (relative) of a
    /// rounding tie of its sixth digit.
    #[test]
    fn num_is_cores_exact_rounding_away_from_ties() {
        let mut state = 0x2545_f491_4f6c_dd1d_u64;
        let mut compared = 0;
        for _ in 0..100_000 {
            let bits = splitmix64(&mut state);
            let x = f64::from_bits(bits >> 1);
            if !x.is_finite() || x == 0.0 {
                continue;
            }
            let exact = format!("{x:.5e}");
            let mantissa: f64 = exact
                .split('e')
                .next()
                .and_then(|m| m.parse().ok())
                .unwrap();
            let scaled: f64 = format!("{x:.12e}")
                .split('e')
                .next()
                .and_then(|m| m.parse().ok())
                .unwrap();
            if ((scaled - mantissa).abs() * 1e5 - 0.5).abs() < 1e-6 {
                continue;
            }
            assert_eq!(format!("{}", Num(x)), exact, "{x:e}");
            compared += 1;
        }
        assert!(compared > 99_000, "{compared}");
    }
}
