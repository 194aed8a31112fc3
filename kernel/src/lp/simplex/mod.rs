//! A bounded, dense, allocation-free primal simplex for the small linear
//! programs of section 28.5: LP1 (28.36–28.40), LP2 and LP3, and the
//! "contact forces for a given wrench" LP.
//!
//! # The problem
//!
//! **Maximise** `c^T x` subject to rows `a_i^T x (<= | >= | =) b_i` and bounds
//! `lo_j <= x_j <= hi_j`, where `lo_j` may be `-inf` and `hi_j` may be `+inf`
//! (a free variable has both infinite). New variables default to
//! `0 <= x_j < +inf` and objective coefficient 0.
//!
//! The caller writes the problem straight into a caller-owned
//! [`SimplexWorkspace`] (no allocation, no intermediate matrix):
//!
//! ```
//! use grasp_kernel::simplex::{Relation, SimplexSettings, SimplexWorkspace, Status};
//! // maximise x + y  s.t.  x + 2y <= 4,  3x + y <= 6,  x, y >= 0
//! let mut ws = SimplexWorkspace::<64, 16>::new();
//! ws.begin(2).unwrap();
//! ws.set_objective(&[1.0, 1.0]).unwrap();
//! ws.add_row(&[1.0, 2.0], Relation::Le, 4.0).unwrap();
//! ws.add_row(&[3.0, 1.0], Relation::Le, 6.0).unwrap();
//! let r = ws.solve(&SimplexSettings::DEFAULT).unwrap();
//! assert_eq!(r.status, Status::Optimal);
//! assert!((r.objective - 2.8).abs() < 1e-12);          // x = 1.6, y = 1.2
//! assert!((ws.solution()[0] - 1.6).abs() < 1e-12);
//! ```
//!
//! # The method
//!
//! Every row i gets a *logical* variable `s_i = a_i^T x` whose bounds carry the
//! relation: `<=` gives `(-inf, b_i]`, `>=` gives `[b_i, +inf)`, `=` gives
//! `[b_i, b_i]`. The start basis is all logicals; every structural variable
//! starts non-basic at a finite bound (its lower one if finite, else its upper
//! one, else 0 when free). The tableau is kept in *condensed* (Tucker) form: one
//! row per basic variable and one column per **non-basic** variable only,
//! `x_B = x_B0 + T (x_N - x_N0)`, so it has `m x n` entries (rows x
//! structural variables) and never grows.
//!
//! 1. *Equality elimination.* Each logical of an `=` row is pivoted out of the
//!    basis at once, on its row's largest entry (partial pivoting), moving the
//!    point onto the equality. A non-basic fixed variable can never re-enter,
//!    so its column is deleted: after this step the tableau has
//!    `m x (n - m_eq)` entries, which is how equality rows (G lambda = 0 in
//!    LP1–LP3) are eliminated cheaply. Fixed structural variables
//!    (`lo == hi`) are deleted the same way before the start.
//! 2. *Phase I* (only if a basic variable is now out of its bounds):
//!    maximise minus the sum of the bound violations, the composite Phase I.
//!    A step stops at the first feasible basic that reaches a bound it is
//!    moving towards; an infeasible basic that gets feasible along the way
//!    is passed while the sum of violations is still falling (the
//!    piecewise-linear, "long step" ratio test: each one passed lowers the
//!    rate by its entry), and the step stops at the one where the rate
//!    reaches zero, or at one that would leave its bounds on the other side
//!    before the step ends. The Phase I objective never decreases, and one
//!    step does what the textbook test (stop at the first basic that gets
//!    feasible) does in as many pivots as the basics it passes: the grip
//!    program of Example 1 needs one Phase I pivot instead of twelve. Under
//!    Bland's rule the textbook test is used. If the objective stops
//!    improving while a violation remains, the problem is
//!    [`Status::Infeasible`].
//! 3. *Phase II*: maximise `c^T x` from the feasible basis. No blocking row
//!    and an entering variable without an opposite bound is
//!    [`Status::Unbounded`].
//!
//! *Scaling.* Before the start, columns with extreme entries (beyond about
//! 1e12 or below 1e-12), then rows, then columns whose largest entry
//! lies outside [2^-10, 2^16) are multiplied by a power of 2 that brings it
//! to the band's nearest edge (a factor that would overflow a bound, a
//! right-hand side or a cost is skipped). Powers of 2 are exact, so the
//! scaled program has the same optimum and the solution is unscaled exactly.
//! Every tolerance below then applies to the scaled program: the pivot
//! tolerance and the feasibility tolerances are relative to the size of the
//! rows and columns, not to the units the caller wrote them in (a grasp in
//! micrometres or in kilometres is the same LP). The optimality tolerance
//! is the one exception: a line the scaling brought down (a variable whose
//! column had entries beyond the band) has its cost and reduced costs
//! brought down with it, so it is eligible to enter when its reduced cost
//! passes either the scaled program's tolerance or the same tolerance in
//! the program's own units (see [`SimplexSettings::optimality_abs`]);
//! otherwise, beside a column the scaling brought up, it could never enter
//! (max x + y with 1e20 x <= 3e20 and 1e-20 y <= 2e-20 stopped at 2, not 5).
//!
//! *Certification.* The scaled rows are kept (after the tableau in the
//! same buffer, each row as its non-zeros when they are fewer than half
//! its entries: at most `m (n + 1)` entries more, the size of the tableau
//! again, and about a fifth of that for LP2's face rows at the shipped
//! capacity), and no outcome is claimed from the tableau's incrementally
//! updated numbers alone. When pricing finds no improving
//! column, or an improving column finds no blocking row, the tableau is
//! first checked against the original rows (a checksum of its columns) and
//! the reduced costs are recomputed from it; pricing then runs again. Before
//! [`Status::Optimal`] or [`Status::Infeasible`] is returned, the basic
//! values are recomputed from the non-basic ones and the original rows (a
//! dense LU with partial pivoting of the basic structural columns, one step
//! of iterative refinement) and the bounds are re-checked on that point. A
//! drifted tableau, a point that the recomputation shows infeasible (or
//! feasible, for a claimed infeasibility), or an improving column that was
//! rejected for its pivots leads to a rebuild of the tableau from the
//! original rows (at most four per solve) and more pivots. If that does not
//! settle it, the outcome is [`Status::Numerical`], never a wrong answer.
//! [`Status::Unbounded`] additionally needs every row the ratio test skipped
//! (an entry between `1e-3 pivot_tol` and `pivot_tol`) to have no finite
//! bound ahead, and every basic variable to be within its bounds when
//! re-checked. Phase II's ratio test keeps the basis feasible, so the
//! Phase I check of every basic runs only after a rebuild, restored bounds or
//! a step that moved a row whose entry was too small to block; every step
//! lands its variable on its bound exactly.
//!
//! *Perturbation.* When Phase II stalls at a degenerate vertex
//! ([`SimplexSettings::bland_after`] degenerate pivots), the bounds of every
//! basic variable that is not fixed are widened once, by a pseudo-random
//! quarter to half of its feasibility tolerance, so the ratios are no longer
//! all 0; the true bounds are restored (and non-basics outside them moved
//! back onto them) before any outcome is certified, and on entering Phase I.
//! Only then, if pivots stay degenerate, does Bland's rule take over.
//!
//! Pricing is Dantzig's largest reduced cost; after
//! [`SimplexSettings::bland_after`] consecutive degenerate pivots it switches
//! to **Bland's rule** (entering: the eligible variable of smallest index;
//! leaving: among the rows the ratio test admits, the one whose basic variable
//! has the smallest index) until a pivot makes progress again. A cycle is made
//! of degenerate pivots only, so it would run under Bland's rule, which cannot
//! cycle: the method terminates (Beale's example is in the tests). A pivot
//! counts as degenerate when its objective gain is below `1e-3` of the
//! feasibility tolerance, and under Bland's rule the ratio test is the
//! textbook one (the smallest exact ratio). Otherwise the ratio
//! test is Harris' two-pass test (bounds relaxed by the feasibility tolerance
//! in the first pass, the largest pivot among the admitted rows in the
//! second, exact ties going to the row of smaller 1-norm), which keeps
//! pivots away from tiny elements. An entering variable
//! with two finite bounds whose span is shorter than every ratio just moves to
//! its other bound (a *bound flip*, no pivot).
//!
//! # Bounds on the work
//!
//! Every loop is bounded by the dimensions: a pivot touches at most
//! `m x n` entries; the equality elimination does at most `m_eq` pivots; the
//! Phase I/II loop does at most `pivot_limit_factor * (m + n)` pivots and
//! bound flips ([`SimplexSettings::pivot_limit_factor`], default 20), and
//! fewer than `n + 3` passes without one after each pivot or rebuild; a
//! rebuild is at most `n` pivots, the refinement an `n x n` LU. The simplex method
//! has no polynomial worst-case bound, so this is a practical cap (the LPs of
//! the chapter need about `m` pivots): reaching it is
//! [`Status::IterationLimit`], never a hang and never a wrong answer.
//!
//! # Errors and outcomes
//!
//! `Err` only for malformed input, checked when the input is given (a
//! non-finite coefficient, right-hand side or objective entry, a NaN bound, a
//! wrong length, an index outside the problem, over capacity) or at the start
//! of [`SimplexWorkspace::solve`] (bad settings). Infeasible, unbounded and
//! iteration-limited problems are a [`Status`]. A variable with `lo > hi`, or
//! with `lo = +inf` or `hi = -inf`, makes the problem infeasible (an empty
//! set, not malformed input).

mod certify;
mod perturb;
mod problem;
mod ratio;
mod ratio_rows;
mod resolve;
mod rows;
mod scaling;
mod solve;
mod tableau;
mod warm;

pub use rows::{dense_entries, program_entries, stored_len};
pub use warm::Basis;

use crate::error::Error;
use crate::linalg::real::Real;

/// The relation of a row `a^T x (rel) b`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Relation {
    /// `a^T x <= b`.
    Le,
    /// `a^T x >= b`.
    Ge,
    /// `a^T x = b`.
    Eq,
}

/// The outcome of a solve (an outcome, not an error).
///
/// [`Status::IterationLimit`] (the status of a workspace before its first
/// solve) is discriminant 0, so an empty workspace is all-zero bytes and a
/// `static` one lands in `.bss`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// An optimal solution was found.
    Optimal = 1,
    /// No point satisfies every row and bound (to within the feasibility tolerance).
    Infeasible = 2,
    /// The objective grows without limit on the feasible set.
    Unbounded = 3,
    /// The pivot limit was reached before the method finished.
    IterationLimit = 0,
    /// The method could not certify its answer: after rebuilding the tableau
    /// from the original rows as often as allowed, the point still failed the
    /// residual check, or an improving column had only pivots too small to
    /// take. Reported instead of an answer that may be wrong.
    Numerical = 4,
}

impl Status {
    /// Lower-case name ("optimal", "infeasible", "unbounded", "iteration
    /// limit", "numerical trouble").
    pub fn name(self) -> &'static str {
        match self {
            Status::Optimal => "optimal",
            Status::Infeasible => "infeasible",
            Status::Unbounded => "unbounded",
            Status::IterationLimit => "iteration limit",
            Status::Numerical => "numerical trouble",
        }
    }
}

impl core::fmt::Display for Status {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.name())
    }
}

/// Every tolerance of [`SimplexSettings::F32`]: 2^7 `f32::EPSILON`.
const F32_TOL: f64 = 128.0 * f32::EPSILON as f64;

/// Tolerances and limits of the simplex, each with a documented default.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimplexSettings {
    /// Absolute part of the feasibility tolerance: a value `x` is within a
    /// bound `b` when it violates it by at most
    /// `feasibility_abs + feasibility_rel * |b|` (default 1e-9).
    pub feasibility_abs: f64,
    /// Relative part of the feasibility tolerance (default 1e-9).
    pub feasibility_rel: f64,
    /// Absolute part of the optimality tolerance: a reduced cost `r` makes a
    /// variable eligible to enter when
    /// `|r| > optimality_abs + optimality_rel * max_j |c_j|` (Phase II; Phase I
    /// uses `optimality_abs`, its costs being sums of +-1 rows), `r` and `c`
    /// those of the scaled program; a variable the scaling brought down is
    /// also eligible when its reduced cost in the program's own units passes
    /// the same test with the costs as given (see "Scaling"). Default 1e-9.
    pub optimality_abs: f64,
    /// Relative part of the optimality tolerance (default 1e-9).
    pub optimality_rel: f64,
    /// Smallest tableau entry accepted as a pivot (default 1e-9).
    pub pivot_tol: f64,
    /// Consecutive degenerate pivots after which pricing switches from
    /// Dantzig's rule to Bland's rule (0: Bland's rule throughout). Default
    /// 64: Bland's rule terminates but can take thousands of degenerate
    /// pivots on LP2's face rows (all active at lambda = 0); with 8, 6 of
    /// 10,000 random grasps at the shipped capacity ran LP2 into the pivot
    /// limit, with 24 or more none did (the README's "Worst case").
    pub bland_after: usize,
    /// The Phase I/II loop does at most `pivot_limit_factor * (rows +
    /// variables)` iterations (pivots or bound flips); must be >= 1, default 20.
    pub pivot_limit_factor: usize,
}

impl Default for SimplexSettings {
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl SimplexSettings {
    /// The documented defaults.
    pub const DEFAULT: SimplexSettings = SimplexSettings {
        feasibility_abs: 1e-9,
        feasibility_rel: 1e-9,
        optimality_abs: 1e-9,
        optimality_rel: 1e-9,
        pivot_tol: 1e-9,
        bland_after: 64,
        pivot_limit_factor: 20,
    };

    /// The defaults for an `f32` simplex: every tolerance 2^7
    /// `f32::EPSILON` = 1.53e-5 (see the table of [`crate::linalg::real`]),
    /// the limits as in [`SimplexSettings::DEFAULT`].
    pub const F32: SimplexSettings = SimplexSettings {
        feasibility_abs: F32_TOL,
        feasibility_rel: F32_TOL,
        optimality_abs: F32_TOL,
        optimality_rel: F32_TOL,
        pivot_tol: F32_TOL,
        bland_after: 64,
        pivot_limit_factor: 20,
    };

    /// Checks every tolerance is finite and in [0, 1), `pivot_tol > 0` and
    /// `pivot_limit_factor >= 1`.
    pub fn validate(&self) -> Result<(), Error> {
        let ok = |x: f64| x.is_finite() && (0.0..1.0).contains(&x);
        let checks = [
            (self.feasibility_abs, "feasibility_abs"),
            (self.feasibility_rel, "feasibility_rel"),
            (self.optimality_abs, "optimality_abs"),
            (self.optimality_rel, "optimality_rel"),
            (self.pivot_tol, "pivot_tol"),
        ];
        for (v, name) in checks {
            if !ok(v) {
                return Err(Error::BadSetting { name });
            }
        }
        if self.pivot_tol <= 0.0 {
            return Err(Error::BadSetting { name: "pivot_tol" });
        }
        if self.pivot_limit_factor == 0 {
            return Err(Error::BadSetting {
                name: "pivot_limit_factor",
            });
        }
        Ok(())
    }

    #[inline]
    fn ftol<R: Real>(&self, bound: R) -> R {
        R::from_f64(self.feasibility_abs) + R::from_f64(self.feasibility_rel) * bound.abs()
    }
}

/// What a solve reports; the primal solution is in the workspace
/// ([`SimplexWorkspace::solution`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimplexResult {
    /// The outcome.
    pub status: Status,
    /// `c^T x`, recomputed from the solution: the optimum when
    /// [`Status::Optimal`]; `+inf` when [`Status::Unbounded`]; `-inf` (the
    /// supremum over an empty set) when [`Status::Infeasible`]; at
    /// [`Status::IterationLimit`] the value at the last point, which may be
    /// infeasible.
    pub objective: f64,
    /// Pivots and bound flips done, the equality elimination included.
    pub pivots: usize,
}

impl SimplexResult {
    const EMPTY: SimplexResult = SimplexResult {
        status: Status::IterationLimit,
        objective: 0.0,
        pivots: 0,
    };
}

/// The caller-owned buffers of one LP: a flat buffer of `T` entries that
/// holds the tableau (rows x variables) and, after it, the scaled rows the
/// certification keeps (each row one entry and its non-zeros twice, or its
/// n entries when that is fewer: [`stored_len`]), and per-variable and
/// per-row data for `L` lines (variables + rows must fit): `8 T + 97 L`
/// bytes in `f64` and a few words. A program of m rows of n variables fits
/// when `T >=` [`program_entries`] of its rows, any program of that shape
/// when `T >=` [`dense_entries`]`(m, n)`; a row that does not fit is an
/// error when it is added. `const fn new`, so it can be a `static`; a solve
/// touches only the used part, never the whole capacity.
///
/// Life cycle: [`begin`](Self::begin), then bounds, objective and rows in any
/// order, then [`solve`](Self::solve). The solve transforms the tableau in
/// place: to solve another problem, call `begin` again. Reading the solution
/// ([`solution`](Self::solution), [`value`](Self::value),
/// [`activities`](Self::activities)) is valid after a solve.
///
/// The scalar is `R` (`f64` unless chosen: `SimplexWorkspace<T, L, f32>`);
/// the tolerances of [`SimplexSettings`] are converted to it, and the
/// objective of [`SimplexResult`] is reported as `f64` (exact).
#[derive(Debug, Clone)]
pub struct SimplexWorkspace<const T: usize, const L: usize, R: Real = f64> {
    prog: Program<L, R>,
    tab: Tableau<T, L, R>,
    scale: Scaling<L, R>,
    cert: Certify<L>,
    price: Pricing<L>,
    /// One entry per line for whichever of three stages is running, as
    /// they never overlap: while the program is written, per variable the
    /// largest |entry| of its column in the rows added (read once, by the
    /// solve's scaling); in Phase I, per live column its Phase I reduced
    /// cost (recomputed every iteration); while Phase II is perturbed, per
    /// line how far its bounds are widened (see "Perturbation"; `perturb`
    /// zeroes it first, and Phase I costs are not computed until the
    /// bounds are restored).
    shared: [R; L],
    solved: bool,
    result: SimplexResult,
}

/// The program as given (scaled during a solve): sizes, bounds, costs and
/// the current point, one entry per line (the n variables, then the m
/// logicals of the rows).
#[derive(Debug, Clone)]
struct Program<const L: usize, R: Real> {
    n: usize,
    m: usize,
    lo: [R; L],
    hi: [R; L],
    c: [R; L],
    x: [R; L],
}

/// The condensed tableau `x_B = x_B0 + T (x_N - x_N0)`: `m` rows of `n`
/// entries of which the first `ncols` are live, which variable is basic in
/// each row and non-basic in each column, and the reduced costs.
#[derive(Debug, Clone)]
struct Tableau<const T: usize, const L: usize, R: Real> {
    cells: [R; T],
    ncols: usize,
    row_var: [usize; L],
    col_var: [usize; L],
    /// Per live column (the first n entries): its reduced cost. From entry
    /// n on, per row: its exact ratio in the current ratio test (+inf: no
    /// block); n + m lines always fit.
    dj: [R; L],
    /// A pivot row, a checksum direction or a right-hand side.
    scratch: [R; L],
}

/// The power-of-2 scaling (see "Scaling").
#[derive(Debug, Clone)]
struct Scaling<const L: usize, R: Real> {
    /// Per line: original value = scaled value * `unscale` (a power of 2).
    unscale: [R; L],
    /// Every row added so far has its largest entry in the scaling band.
    rows_in_band: bool,
    /// Some line's `unscale` is below 1 (set by the equilibration).
    scaled_down: bool,
    /// Every line's `unscale` is 1 (set by the equilibration): scaling and
    /// unscaling the point are skipped.
    unit: bool,
}

/// What the certification keeps (see "Certification").
#[derive(Debug, Clone)]
struct Certify<const L: usize> {
    /// Where the rows as given, scaled (see "Scaling"), start in the
    /// tableau's buffer: right after the tableau's `m x n` entries, in the
    /// encoding of [`rows`], kept to re-check and rebuild the tableau from
    /// the original data.
    store_at: usize,
    /// How many rows the store holds (set by the solve's start).
    stored: usize,
    /// The store's entries for the rows added so far, checked against the
    /// buffer as rows are added: while `counted` is false an upper bound,
    /// n + 1 per row (so a plain copy fits too, see [`Certify::plain`]),
    /// then each row's [`stored_len`], counted once that bound no longer
    /// fits.
    reserve: usize,
    counted: bool,
    /// Per line: basic in the basis being rebuilt or refined.
    mark: [bool; L],
    /// Per structural: its column in the refinement system (`usize::MAX`: none).
    pos: [usize; L],
    /// Row interchanges of the refinement LU.
    piv: [usize; L],
    /// The order k of the LU the tableau's storage holds, 0 for none: the
    /// factors of the basic structural columns of the current basis, left
    /// by a refinement, so the next one (a re-solve with new row ranges,
    /// whose rows and basis are unchanged) solves with them instead of
    /// factoring again, and `mark` / `pos` still describe that basis. After
    /// a refinement the only ways on are to finish or to rebuild the
    /// tableau, so the two places that rewrite the storage clear it: a
    /// solve's start (`prepare`, after the rows were written) and the
    /// re-inversion. (A pivot never sees the storage holding an LU.)
    lu_k: usize,
}

/// Pricing and the ratio test.
#[derive(Debug, Clone)]
struct Pricing<const L: usize> {
    /// Per live column (the first n entries): rejected for its pivots
    /// until the next pivot. From entry n on, per row: an infeasible basic
    /// the current Phase I step makes feasible (see `long_step`).
    rejected: [bool; L],
}

impl<const L: usize> Certify<L> {
    /// The store is the rows' plain copy (m x n entries, no headers): the
    /// rows were admitted by the upper bound of `reserve`, never counted.
    /// Read after a solve's start, which stored the rows; rows cannot be
    /// added after it until `begin`.
    #[inline]
    fn plain(&self) -> bool {
        !self.counted
    }
}

impl<const T: usize, const L: usize, R: Real> Default for SimplexWorkspace<T, L, R> {
    fn default() -> Self {
        Self::new()
    }
}

impl<const T: usize, const L: usize, R: Real> SimplexWorkspace<T, L, R> {
    /// An empty workspace; `const`, so it can initialise a `static`.
    pub const fn new() -> Self {
        Self {
            prog: Program {
                n: 0,
                m: 0,
                lo: [R::ZERO; L],
                hi: [R::ZERO; L],
                c: [R::ZERO; L],
                x: [R::ZERO; L],
            },
            tab: Tableau {
                cells: [R::ZERO; T],
                ncols: 0,
                row_var: [0; L],
                col_var: [0; L],
                dj: [R::ZERO; L],
                scratch: [R::ZERO; L],
            },
            scale: Scaling {
                // Both set before use: `unscale` to 1 by every solve,
                // `rows_in_band` to true by `begin`; zero here, so an empty
                // workspace is all-zero bytes.
                unscale: [R::ZERO; L],
                rows_in_band: false,
                scaled_down: false,
                unit: false,
            },
            cert: Certify {
                store_at: 0,
                stored: 0,
                reserve: 0,
                counted: false,
                mark: [false; L],
                pos: [0; L],
                piv: [0; L],
                lu_k: 0,
            },
            price: Pricing {
                rejected: [false; L],
            },
            shared: [R::ZERO; L],
            solved: false,
            result: SimplexResult::EMPTY,
        }
    }

    /// Capacity in entries of the buffer that holds the tableau and the
    /// stored rows.
    pub const TABLEAU_CAPACITY: usize = T;
    /// Capacity in lines (variables + rows).
    pub const LINE_CAPACITY: usize = L;
}

#[inline]
fn put_bool(s: &mut [bool], i: usize, v: bool) {
    if let Some(x) = s.get_mut(i) {
        *x = v;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_max() {
        let mut ws = SimplexWorkspace::<64, 16>::new();
        ws.begin(2).unwrap();
        ws.set_objective(&[3.0, 2.0]).unwrap();
        ws.add_row(&[1.0, 1.0], Relation::Le, 4.0).unwrap();
        ws.add_row(&[1.0, 3.0], Relation::Le, 6.0).unwrap();
        let r = ws.solve(&SimplexSettings::DEFAULT).unwrap();
        assert_eq!(r.status, Status::Optimal);
        // x = 4, y = 0: 12.
        assert!((r.objective - 12.0).abs() < 1e-12);
    }
}
