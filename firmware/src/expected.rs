//! What the chapter publishes for Example 1 (chapter-examples.md), and
//! LP2's d* for the cases that close, computed independently of the kernel
//! (microlp and Clarabel on the same LP built from the geometry:
//! `kernel/tests/firmware_expected.rs` checks these numbers against them).

use grasp_kernel::ContactModel::{self, HF, SF};

/// One analysis and its expected answer.
pub struct Case {
    /// The case as the report names it.
    pub name: &'static str,
    /// Models of contacts 1 and 2.
    pub models: [ContactModel; 2],
    /// Friction coefficients of contacts 1 and 2.
    pub mu: [f64; 2],
    /// Nullities of J, G^T, G, J^T (Table 28.8).
    pub nullity: [usize; 4],
    /// Redundant, indeterminate, graspable, defective (Table 28.8).
    pub classes: [bool; 4],
    /// All wrenches possible, control of all wrenches, of internal forces
    /// (Part 5), where the chapter gives them.
    pub properties: Option<[bool; 3]>,
    /// Frictional form closure and force closure (Part 6), where the
    /// chapter gives them.
    pub closure: Option<[bool; 2]>,
    /// LP2's d* (28.44 with the default cone), where it is positive.
    pub d_lp2: Option<f64>,
    /// This analysis is the one whose instructions are reported.
    pub timed: bool,
}

/// LP2's d* of Example 1 with mu_1 = mu_2 = 1 (SF at 1; either model at 2).
pub const D_LP2_MU_1: f64 = 0.169_649_586_136_461_8;
/// LP2's d* of Example 1 (SF, HF) with mu_1 = mu_2 = 0.76.
pub const D_LP2_MU_076: f64 = 0.007_561_076_515_224_419;

/// Table 28.8, every model pair, mu = 1 (Part 6 for SF, HF).
pub const TABLE_28_8: [Case; 4] = [
    Case {
        name: "HF, HF",
        models: [HF, HF],
        mu: [1.0, 1.0],
        nullity: [1, 1, 1, 2],
        classes: [true, true, true, true],
        properties: None,
        // rank(G) = 5 < 6: no force closure.
        closure: Some([false, false]),
        d_lp2: None,
        timed: false,
    },
    Case {
        name: "SF, HF",
        models: [SF, HF],
        mu: [1.0, 1.0],
        nullity: [1, 0, 1, 3],
        classes: [true, false, true, true],
        properties: Some([true, false, true]),
        closure: Some([true, true]),
        d_lp2: Some(D_LP2_MU_1),
        timed: true,
    },
    Case {
        name: "HF, SF",
        models: [HF, SF],
        mu: [1.0, 1.0],
        nullity: [0, 0, 1, 2],
        classes: [false, false, true, true],
        properties: None,
        closure: None,
        d_lp2: Some(D_LP2_MU_1),
        timed: false,
    },
    Case {
        name: "SF, SF",
        models: [SF, SF],
        mu: [1.0, 1.0],
        nullity: [0, 0, 2, 3],
        classes: [false, false, true, true],
        properties: None,
        closure: None,
        d_lp2: Some(D_LP2_MU_1),
        timed: false,
    },
];

/// Part 6 (SF at 1, HF at 2): frictional form closure and force closure
/// iff both friction coefficients exceed 0.75.
pub const PART_6: [Case; 3] = [
    part_6("Part 6, mu = (0.74, 0.76)", [0.74, 0.76], false, None),
    part_6("Part 6, mu = (0.76, 0.74)", [0.76, 0.74], false, None),
    part_6(
        "Part 6, mu = (0.76, 0.76)",
        [0.76, 0.76],
        true,
        Some(D_LP2_MU_076),
    ),
];

const fn part_6(name: &'static str, mu: [f64; 2], closed: bool, d: Option<f64>) -> Case {
    Case {
        name,
        models: [SF, HF],
        mu,
        nullity: [1, 0, 1, 3],
        classes: [true, false, true, true],
        properties: Some([true, false, true]),
        closure: Some([closed, closed]),
        d_lp2: d,
        timed: false,
    }
}
