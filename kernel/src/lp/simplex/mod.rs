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
//!    A step stops at the first basic variable that reaches a bound it is
//!    moving towards, or that becomes feasible, so the Phase I objective never
//!    decreases. If it stops improving while a violation remains, the problem
//!    is [`Status::Infeasible`].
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
//! micrometres or in kilometres is the same LP).
//!
//! *Certification.* The scaled rows are kept (`m x n` more entries, the
//! size of the tableau again), and no outcome is claimed from the tableau's
//! incrementally updated numbers alone. When pricing finds no improving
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
//! second), which keeps pivots away from tiny elements. An entering variable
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

use crate::error::{Error, Field, Item, Place};
use crate::mat::{band_edges, dot, pow2_into};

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
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// An optimal solution was found.
    Optimal,
    /// No point satisfies every row and bound (to within the feasibility tolerance).
    Infeasible,
    /// The objective grows without limit on the feasible set.
    Unbounded,
    /// The pivot limit was reached before the method finished.
    IterationLimit,
    /// The method could not certify its answer: after rebuilding the tableau
    /// from the original rows as often as allowed, the point still failed the
    /// residual check, or an improving column had only pivots too small to
    /// take. Reported instead of an answer that may be wrong.
    Numerical,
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
    /// uses `optimality_abs`, its costs being sums of +-1 rows). Default 1e-9.
    pub optimality_abs: f64,
    /// Relative part of the optimality tolerance (default 1e-9).
    pub optimality_rel: f64,
    /// Smallest tableau entry accepted as a pivot (default 1e-9).
    pub pivot_tol: f64,
    /// Consecutive degenerate pivots after which pricing switches from
    /// Dantzig's rule to Bland's rule (0: Bland's rule throughout). Default 8.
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
        bland_after: 8,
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
    fn ftol(&self, bound: f64) -> f64 {
        self.feasibility_abs + self.feasibility_rel * libm::fabs(bound)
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

/// The caller-owned buffers of one LP: a flat tableau of `T` entries (rows x
/// variables must fit), a copy of the scaled rows of `T` entries more (for
/// the certification), and per-variable and per-row data for `L` lines
/// (variables + rows must fit): `16 T + 122 L` bytes and a few words. `const fn new`, so it can be a `static`; a
/// solve touches only the used part, never the whole capacity.
///
/// Life cycle: [`begin`](Self::begin), then bounds, objective and rows in any
/// order, then [`solve`](Self::solve). The solve transforms the tableau in
/// place: to solve another problem, call `begin` again. Reading the solution
/// ([`solution`](Self::solution), [`value`](Self::value),
/// [`activities`](Self::activities)) is valid after a solve.
#[derive(Debug, Clone)]
pub struct SimplexWorkspace<const T: usize, const L: usize> {
    tab: [f64; T],
    n: usize,
    m: usize,
    ncols: usize,
    lo: [f64; L],
    hi: [f64; L],
    x: [f64; L],
    c: [f64; L],
    dj: [f64; L],
    cost1: [f64; L],
    scratch: [f64; L],
    row_var: [usize; L],
    col_var: [usize; L],
    rejected: [bool; L],
    /// The rows as given, scaled (see "Scaling"): `m x n` entries, kept to
    /// re-check and rebuild the tableau from the original data.
    orig: [f64; T],
    /// Per line: original value = scaled value * `unscale` (a power of 2).
    unscale: [f64; L],
    /// Per line: basic in the basis being rebuilt.
    mark: [bool; L],
    /// Per structural: its column in the refinement system (`usize::MAX`: none).
    pos: [usize; L],
    /// Row interchanges of the refinement LU.
    piv: [usize; L],
    /// Per line: how far its bounds are widened (see "Perturbation").
    shift: [f64; L],
    /// Per row: its exact ratio in the current ratio test (+inf: no block).
    ratio: [f64; L],
    /// Per variable: the largest |entry| of its column in the rows added.
    colmax: [f64; L],
    /// Every row added so far has its largest entry in [`SCALE_BAND`].
    rows_in_band: bool,
    solved: bool,
    result: SimplexResult,
}

impl<const T: usize, const L: usize> Default for SimplexWorkspace<T, L> {
    fn default() -> Self {
        Self::new()
    }
}

#[inline]
fn at(s: &[f64], i: usize) -> f64 {
    s.get(i).copied().unwrap_or(0.0)
}

#[inline]
fn put(s: &mut [f64], i: usize, v: f64) {
    if let Some(x) = s.get_mut(i) {
        *x = v;
    }
}

#[inline]
fn idx(s: &[usize], i: usize) -> usize {
    s.get(i).copied().unwrap_or(0)
}

const EDIT_AFTER_SOLVE: Error = Error::BadSetting {
    name: "SimplexWorkspace: call begin() before editing a solved problem",
};

impl<const T: usize, const L: usize> SimplexWorkspace<T, L> {
    /// An empty workspace; `const`, so it can initialise a `static`.
    pub const fn new() -> Self {
        Self {
            tab: [0.0; T],
            n: 0,
            m: 0,
            ncols: 0,
            lo: [0.0; L],
            hi: [0.0; L],
            x: [0.0; L],
            c: [0.0; L],
            dj: [0.0; L],
            cost1: [0.0; L],
            scratch: [0.0; L],
            row_var: [0; L],
            col_var: [0; L],
            rejected: [false; L],
            orig: [0.0; T],
            unscale: [1.0; L],
            mark: [false; L],
            pos: [0; L],
            piv: [0; L],
            shift: [0.0; L],
            ratio: [0.0; L],
            colmax: [0.0; L],
            rows_in_band: true,
            solved: false,
            result: SimplexResult::EMPTY,
        }
    }

    /// Tableau capacity in entries.
    pub const TABLEAU_CAPACITY: usize = T;
    /// Capacity in lines (variables + rows).
    pub const LINE_CAPACITY: usize = L;

    /// Starts a problem of `n_vars` variables, each `0 <= x_j < +inf` with
    /// objective coefficient 0, and no rows. `n_vars > L` is
    /// [`Error::Capacity`] ([`Item::LpColumns`]).
    pub fn begin(&mut self, n_vars: usize) -> Result<(), Error> {
        if n_vars > L || n_vars > T {
            return Err(Error::Capacity {
                item: Item::LpColumns,
                needed: n_vars,
                capacity: L.min(T),
            });
        }
        self.n = n_vars;
        self.m = 0;
        self.ncols = 0;
        self.solved = false;
        self.result = SimplexResult::EMPTY;
        for v in self.lo.iter_mut().take(n_vars) {
            *v = 0.0;
        }
        for v in self.hi.iter_mut().take(n_vars) {
            *v = f64::INFINITY;
        }
        for v in self.c.iter_mut().take(n_vars) {
            *v = 0.0;
        }
        for v in self.colmax.iter_mut().take(n_vars) {
            *v = 0.0;
        }
        self.rows_in_band = true;
        Ok(())
    }

    /// Number of variables n.
    pub fn n_vars(&self) -> usize {
        self.n
    }

    /// Number of rows m.
    pub fn n_rows(&self) -> usize {
        self.m
    }

    fn check_var(&self, var: usize) -> Result<(), Error> {
        if self.solved {
            return Err(EDIT_AFTER_SOLVE);
        }
        if var >= self.n {
            return Err(Error::Dimension {
                name: 'x',
                expected: self.n,
                found: var,
            });
        }
        Ok(())
    }

    /// Sets `lo <= x_var <= hi`; `lo` may be `-inf`, `hi` may be `+inf`.
    /// NaN is [`Error::NonFinite`]; `lo > hi` is allowed and makes the problem
    /// infeasible.
    pub fn set_bounds(&mut self, var: usize, lo: f64, hi: f64) -> Result<(), Error> {
        self.check_var(var)?;
        if lo.is_nan() || hi.is_nan() {
            return Err(Error::NonFinite {
                place: Place::Matrix {
                    name: 'x',
                    row: var,
                    col: 0,
                },
                field: Field::Entry,
            });
        }
        put(&mut self.lo, var, lo);
        put(&mut self.hi, var, hi);
        Ok(())
    }

    /// Sets the objective coefficient of one variable (maximised).
    pub fn set_objective_coef(&mut self, var: usize, c: f64) -> Result<(), Error> {
        self.check_var(var)?;
        if !c.is_finite() {
            return Err(Error::NonFinite {
                place: Place::Matrix {
                    name: 'c',
                    row: 0,
                    col: var,
                },
                field: Field::Entry,
            });
        }
        put(&mut self.c, var, c);
        Ok(())
    }

    /// Sets the whole objective `c` (length n_vars); `c^T x` is maximised.
    pub fn set_objective(&mut self, c: &[f64]) -> Result<(), Error> {
        if self.solved {
            return Err(EDIT_AFTER_SOLVE);
        }
        if c.len() != self.n {
            return Err(Error::Dimension {
                name: 'c',
                expected: self.n,
                found: c.len(),
            });
        }
        if let Some(j) = c.iter().position(|v| !v.is_finite()) {
            return Err(Error::NonFinite {
                place: Place::Matrix {
                    name: 'c',
                    row: 0,
                    col: j,
                },
                field: Field::Entry,
            });
        }
        if let Some(dst) = self.c.get_mut(..self.n) {
            dst.copy_from_slice(c);
        }
        Ok(())
    }

    /// Adds the row `coeffs^T x (rel) rhs` (dense, length n_vars) and returns
    /// its index.
    pub fn add_row(&mut self, coeffs: &[f64], rel: Relation, rhs: f64) -> Result<usize, Error> {
        if coeffs.len() != self.n {
            return Err(Error::Dimension {
                name: 'A',
                expected: self.n,
                found: coeffs.len(),
            });
        }
        self.add_row_with(rel, rhs, |row| row.copy_from_slice(coeffs))
    }

    /// Adds a sparse row `sum_k coef_k x_{var_k} (rel) rhs` from
    /// `(var, coef)` terms (a repeated variable adds up) and returns its index.
    pub fn add_sparse_row(
        &mut self,
        terms: &[(usize, f64)],
        rel: Relation,
        rhs: f64,
    ) -> Result<usize, Error> {
        if let Some(&(v, _)) = terms.iter().find(|t| t.0 >= self.n) {
            return Err(Error::Dimension {
                name: 'x',
                expected: self.n,
                found: v,
            });
        }
        self.add_row_with(rel, rhs, |row| {
            for &(v, a) in terms {
                if let Some(x) = row.get_mut(v) {
                    *x += a;
                }
            }
        })
    }

    /// Adds a row written in place: `fill` receives the zeroed coefficient
    /// slice (length n_vars) and writes `a`; the row is `a^T x (rel) rhs`.
    /// Lets a caller write G, F or J^T rows straight into the tableau with no
    /// buffer of its own. Returns the row's index. A non-finite coefficient is
    /// [`Error::NonFinite`] and the row is not added.
    pub fn add_row_with<F: FnOnce(&mut [f64])>(
        &mut self,
        rel: Relation,
        rhs: f64,
        fill: F,
    ) -> Result<usize, Error> {
        if self.solved {
            return Err(EDIT_AFTER_SOLVE);
        }
        let n = self.n;
        let i = self.m;
        // Row i fits when its line and its n tableau entries do (no integer
        // division on this path: it runs once per row of every LP).
        let fits = n.saturating_add(i) < L && (i + 1).saturating_mul(n) <= T;
        let cap = || {
            L.saturating_sub(n)
                .min(T.checked_div(n).unwrap_or(usize::MAX))
        };
        if !fits {
            return Err(Error::Capacity {
                item: Item::LpRows,
                needed: i + 1,
                capacity: cap(),
            });
        }
        if !rhs.is_finite() {
            return Err(Error::NonFinite {
                place: Place::Matrix {
                    name: 'b',
                    row: i,
                    col: 0,
                },
                field: Field::Entry,
            });
        }
        let start = i * n;
        let Some(row) = self.tab.get_mut(start..start + n) else {
            return Err(Error::Capacity {
                item: Item::LpRows,
                needed: i + 1,
                capacity: cap(),
            });
        };
        for v in row.iter_mut() {
            *v = 0.0;
        }
        fill(row);
        // One pass: finiteness, and the row and column maxima the solve's
        // scaling starts from (see `in_band`). NaN fails `a < inf` too.
        let mut rmax = 0.0f64;
        let mut finite = true;
        let Some(cm) = self.colmax.get_mut(..n) else {
            return Err(Error::Capacity {
                item: Item::LpColumns,
                needed: n,
                capacity: L,
            });
        };
        for (c, &v) in cm.iter_mut().zip(row.iter()) {
            let a = libm::fabs(v);
            finite &= a < f64::INFINITY;
            if a > *c {
                *c = a;
            }
            if a > rmax {
                rmax = a;
            }
        }
        if !finite {
            let j = row.iter().position(|v| !v.is_finite()).unwrap_or(0);
            // The maxima may hold this row's entries: the scaling then
            // recomputes them from the tableau.
            self.rows_in_band = false;
            return Err(Error::NonFinite {
                place: Place::Matrix {
                    name: 'A',
                    row: i,
                    col: j,
                },
                field: Field::Entry,
            });
        }
        self.rows_in_band &= !out_of_band(rmax);
        let (lo, hi) = match rel {
            Relation::Le => (f64::NEG_INFINITY, rhs),
            Relation::Ge => (rhs, f64::INFINITY),
            Relation::Eq => (rhs, rhs),
        };
        put(&mut self.lo, n + i, lo);
        put(&mut self.hi, n + i, hi);
        put(&mut self.c, n + i, 0.0);
        self.m = i + 1;
        Ok(i)
    }

    /// The values of the n variables after a solve (at the optimum when the
    /// status is [`Status::Optimal`]; the last point otherwise).
    pub fn solution(&self) -> &[f64] {
        self.x.get(..self.n).unwrap_or(&[])
    }

    /// The value of variable `var` after a solve (0 outside the problem).
    pub fn value(&self, var: usize) -> f64 {
        if var < self.n { at(&self.x, var) } else { 0.0 }
    }

    /// The row activities `a_i^T x` after a solve, one per row (after an
    /// optimal or infeasible outcome, recomputed from the original rows).
    pub fn activities(&self) -> &[f64] {
        self.x.get(self.n..self.n + self.m).unwrap_or(&[])
    }

    /// The result of the last solve.
    pub fn result(&self) -> SimplexResult {
        self.result
    }

    /// Deletes live column `k` (its variable is non-basic and fixed): the last
    /// live column moves into its place.
    fn delete_col(&mut self, k: usize) {
        let Some(last) = self.ncols.checked_sub(1) else {
            return;
        };
        let n = self.n;
        if n > 0 {
            for row in self.tab.chunks_exact_mut(n).take(self.m) {
                let v = at(row, last);
                put(row, k, v);
            }
        }
        let v = at(&self.dj, last);
        put(&mut self.dj, k, v);
        let cv = idx(&self.col_var, last);
        if let Some(x) = self.col_var.get_mut(k) {
            *x = cv;
        }
        self.ncols = last;
    }

    /// Exchange pivot on (row p, live column q): the basic variable of row p
    /// and the non-basic variable of column q trade places.
    fn pivot(&mut self, p: usize, q: usize) {
        let n = self.n;
        let nc = self.ncols;
        if n == 0 {
            return;
        }
        let start = p * n;
        let Some(prow) = self.tab.get_mut(start..start + nc) else {
            return;
        };
        let piv = at(prow, q);
        let inv = 1.0 / piv;
        let Some(scr) = self.scratch.get_mut(..nc) else {
            return;
        };
        for (s, t) in scr.iter_mut().zip(prow.iter_mut()) {
            let r = -*t * inv;
            *s = r;
            *t = r;
        }
        put(scr, q, inv);
        put(prow, q, inv);
        let scr = &*scr;
        for (i, row) in self.tab.chunks_exact_mut(n).take(self.m).enumerate() {
            if i == p {
                continue;
            }
            if let Some(row) = row.get_mut(..nc) {
                let f = at(row, q);
                if f != 0.0 {
                    for (t, &s) in row.iter_mut().zip(scr) {
                        *t += f * s;
                    }
                    put(row, q, f * inv);
                }
            }
        }
        if let Some(dj) = self.dj.get_mut(..nc) {
            let f = at(dj, q);
            if f != 0.0 {
                for (t, &s) in dj.iter_mut().zip(scr) {
                    *t += f * s;
                }
                put(dj, q, f * inv);
            }
        }
        let bv = idx(&self.row_var, p);
        let nv = idx(&self.col_var, q);
        if let Some(x) = self.row_var.get_mut(p) {
            *x = nv;
        }
        if let Some(x) = self.col_var.get_mut(q) {
            *x = bv;
        }
    }

    /// Moves the non-basic variable of column q by `delta`, updating every basic value.
    fn step(&mut self, q: usize, delta: f64) {
        let n = self.n;
        if n == 0 || delta == 0.0 {
            return;
        }
        for (i, row) in self.tab.chunks_exact(n).take(self.m).enumerate() {
            let v = idx(&self.row_var, i);
            if let Some(x) = self.x.get_mut(v) {
                *x += at(row, q) * delta;
            }
        }
        let v = idx(&self.col_var, q);
        if let Some(x) = self.x.get_mut(v) {
            *x += delta;
        }
    }

    /// Column q's entry in row i.
    #[inline]
    fn t(&self, i: usize, q: usize) -> f64 {
        at(&self.tab, i * self.n + q)
    }

    /// -1, 0, +1: basic variable of row i below its lower bound (+1: wants to
    /// increase), feasible (0), above its upper bound (-1).
    #[inline]
    fn infeasibility(&self, i: usize, s: &SimplexSettings) -> f64 {
        let v = idx(&self.row_var, i);
        let (x, lo, hi) = (at(&self.x, v), at(&self.lo, v), at(&self.hi, v));
        if x < lo - s.ftol(lo) {
            1.0
        } else if x > hi + s.ftol(hi) {
            -1.0
        } else {
            0.0
        }
    }

    fn finish(&mut self, status: Status, pivots: usize) -> SimplexResult {
        // Back to the units of the problem as given (powers of 2: exact).
        let lines = self.n + self.m;
        for (x, &f) in self.x.iter_mut().zip(&self.unscale).take(lines) {
            *x *= f;
        }
        let objective = match status {
            Status::Infeasible => f64::NEG_INFINITY,
            Status::Unbounded => f64::INFINITY,
            Status::Optimal | Status::IterationLimit | Status::Numerical => {
                let n = self.n;
                dot(
                    self.c.get(..n).unwrap_or(&[]),
                    self.x.get(..n).unwrap_or(&[]),
                )
            }
        };
        self.solved = true;
        self.result = SimplexResult {
            status,
            objective,
            pivots,
        };
        self.result
    }

    /// The objective coefficient of line `v` in the scaled problem.
    #[inline]
    fn cost(&self, v: usize) -> f64 {
        if v < self.n {
            at(&self.c, v) * at(&self.unscale, v)
        } else {
            0.0
        }
    }

    /// Equilibrates the problem by powers of 2 (exact, so the optimum of the
    /// program as given is unchanged): columns with extreme entries (see
    /// [`EXTREME_BAND`]) first, then each row whose largest entry is outside
    /// [2^-10, 2^16) is scaled to bring it to the nearest edge, then each
    /// column likewise (rows and columns already in the band keep
    /// their scale, and the pivoting order its meaning). A factor that would
    /// make a bound, right-hand side or cost overflow is left at 1. Copies
    /// the scaled rows to `orig`.
    fn equilibrate(&mut self) {
        let (n, m) = (self.n, self.m);
        for f in self.unscale.iter_mut().take(n + m) {
            *f = 1.0;
        }
        if n > 0 && !self.in_band() {
            let mut changed = self.col_maxima_scale(EXTREME_BAND, false);
            let finite_after = |v: f64, f: f64| !v.is_finite() || (v * f).is_finite();
            for (i, row) in self.tab.chunks_exact_mut(n).take(m).enumerate() {
                let amax = row.iter().fold(0.0f64, |a, &x| a.max(libm::fabs(x)));
                let Some(r) = pow2_into(amax, SCALE_BAND) else {
                    continue;
                };
                let v = n + i;
                let (lo, hi) = (at(&self.lo, v), at(&self.hi, v));
                if !(finite_after(lo, r) && finite_after(hi, r)) {
                    continue;
                }
                for a in row.iter_mut() {
                    *a *= r;
                }
                put(&mut self.lo, v, lo * r);
                put(&mut self.hi, v, hi * r);
                put(&mut self.unscale, v, 1.0 / r);
                changed = true;
            }
            self.col_maxima_scale(SCALE_BAND, !changed);
        }
        let mn = (m * n).min(T);
        if let (Some(dst), Some(src)) = (self.orig.get_mut(..mn), self.tab.get(..mn)) {
            dst.copy_from_slice(src);
        }
    }

    /// Whether every row's and every column's largest entry lies in
    /// [`SCALE_BAND`] already (the common case: nothing to scale), from the
    /// maxima [`add_row_with`](Self::add_row_with) kept.
    fn in_band(&self) -> bool {
        self.rows_in_band
            && !self
                .colmax
                .get(..self.n)
                .unwrap_or(&[])
                .iter()
                .any(|&c| out_of_band(c))
    }

    /// Scales each column whose largest entry lies outside `band` (binary
    /// exponents) to the band's nearest edge; the column maxima are computed
    /// in one pass into `scratch[..n]` (or reused from the last call when
    /// `reuse`). Returns whether a column was scaled.
    fn col_maxima_scale(&mut self, band: (i32, i32), reuse: bool) -> bool {
        let (n, m) = (self.n, self.m);
        if n == 0 {
            return false;
        }
        if !reuse {
            if let Some(cm) = self.scratch.get_mut(..n) {
                for v in cm.iter_mut() {
                    *v = 0.0;
                }
                for row in self.tab.chunks_exact(n).take(m) {
                    for (c, &a) in cm.iter_mut().zip(row) {
                        *c = c.max(libm::fabs(a));
                    }
                }
            }
        }
        let finite_after = |v: f64, f: f64| !v.is_finite() || (v * f).is_finite();
        let mut any = false;
        for j in 0..n {
            let Some(f) = pow2_into(at(&self.scratch, j), band) else {
                continue;
            };
            // Column j times f: x_j = f x'_j, so x'_j's bounds are lo / f
            // and its cost c f.
            let (lo, hi) = (at(&self.lo, j), at(&self.hi, j));
            let u = at(&self.unscale, j) * f;
            let g = 1.0 / f;
            if !(finite_after(lo, g) && finite_after(hi, g) && (at(&self.c, j) * u).is_finite()) {
                continue;
            }
            for row in self.tab.chunks_exact_mut(n).take(m) {
                if let Some(a) = row.get_mut(j) {
                    *a *= f;
                }
            }
            put(&mut self.lo, j, lo * g);
            put(&mut self.hi, j, hi * g);
            put(&mut self.unscale, j, u);
            any = true;
        }
        any
    }

    /// Deletes the live columns of fixed non-basic variables.
    fn delete_fixed_cols(&mut self) {
        let mut k = 0;
        for _ in 0..self.n {
            if k >= self.ncols {
                break;
            }
            let v = idx(&self.col_var, k);
            if at(&self.lo, v) == at(&self.hi, v) {
                self.delete_col(k);
            } else {
                k += 1;
            }
        }
    }

    /// The reduced costs of the live columns from the tableau:
    /// `d_k = c_{N_k} + sum_i c_{B_i} T_ik`.
    fn recompute_dj(&mut self) {
        let (n, nc) = (self.n, self.ncols);
        for k in 0..nc {
            let c = self.cost(idx(&self.col_var, k));
            put(&mut self.dj, k, c);
        }
        for i in 0..self.m {
            let cb = self.cost(idx(&self.row_var, i));
            if cb == 0.0 {
                continue;
            }
            let row = self.tab.get(i * n..i * n + nc).unwrap_or(&[]);
            if let Some(dj) = self.dj.get_mut(..nc) {
                for (d, &a) in dj.iter_mut().zip(row) {
                    *d += cb * a;
                }
            }
        }
    }

    /// Checks the tableau against the original rows: its live columns,
    /// summed (a checksum), must be a direction along which `A x - s` stays
    /// 0, to a tolerance relative to the terms. A tableau that drifted fails.
    fn consistent(&mut self, s: &SimplexSettings) -> bool {
        let (n, m, nc) = (self.n, self.m, self.ncols);
        let ttol = (s.feasibility_abs + s.feasibility_rel).max(1e-12);
        let rows = self.orig.get(..m * n).unwrap_or(&[]);
        // Tableau checksum: every live non-basic moves by 1, the basics by
        // the row sums of the tableau.
        let lines = n + m;
        if let Some(dx) = self.scratch.get_mut(..lines) {
            for v in dx.iter_mut() {
                *v = 0.0;
            }
        }
        for k in 0..nc {
            let v = idx(&self.col_var, k);
            put(&mut self.scratch, v, 1.0);
        }
        for i in 0..m {
            let u: f64 = self.tab.get(i * n..i * n + nc).unwrap_or(&[]).iter().sum();
            let v = idx(&self.row_var, i);
            put(&mut self.scratch, v, u);
        }
        let dx = self.scratch.get(..n).unwrap_or(&[]);
        if n > 0 {
            for (i, row) in rows.chunks_exact(n).enumerate() {
                let (sum, abs) = dot_abs(row, dx);
                let ds = at(&self.scratch, n + i);
                let r = libm::fabs(sum - ds);
                // A NaN fails too.
                if r.is_nan() || r > ttol * (1.0 + abs + libm::fabs(ds)) {
                    return false;
                }
            }
        }
        true
    }

    /// Rebuilds the tableau of the current basis from the original rows
    /// (Gauss-Jordan from the all-logical basis, each basic structural
    /// pivoted in on its column's largest eligible entry), then recomputes
    /// the basic values from the non-basic ones and the reduced costs. A
    /// structural whose column has no usable pivot left stays non-basic at
    /// its current value (its logical stays basic).
    fn reinvert(&mut self, s: &SimplexSettings) {
        let (n, m) = (self.n, self.m);
        let lines = n + m;
        for b in self.mark.iter_mut().take(lines) {
            *b = false;
        }
        for i in 0..m {
            let v = idx(&self.row_var, i);
            put_bool(&mut self.mark, v, true);
        }
        let mn = (m * n).min(T);
        if let (Some(dst), Some(src)) = (self.tab.get_mut(..mn), self.orig.get(..mn)) {
            dst.copy_from_slice(src);
        }
        self.ncols = n;
        for (k, cv) in self.col_var.iter_mut().enumerate().take(n) {
            *cv = k;
        }
        for (i, rv) in self.row_var.iter_mut().enumerate().take(m) {
            *rv = n + i;
        }
        let floor = 1e-3 * s.pivot_tol;
        for j in 0..n {
            if !self.mark.get(j).copied().unwrap_or(false) {
                continue;
            }
            let mut best: Option<(usize, f64)> = None;
            for i in 0..m {
                let v = idx(&self.row_var, i);
                if v < n || self.mark.get(v).copied().unwrap_or(true) {
                    continue;
                }
                let a = libm::fabs(self.t(i, j));
                if a > floor && best.is_none_or(|(_, b)| a > b) {
                    best = Some((i, a));
                }
            }
            if let Some((p, _)) = best {
                self.pivot(p, j);
            }
        }
        // x_B = T x_N: the relation s = A x is homogeneous and so is every
        // exchange of it.
        for i in 0..m {
            let row = self.tab.get(i * n..i * n + n).unwrap_or(&[]);
            let mut sum = 0.0;
            for (k, &a) in row.iter().enumerate() {
                sum += a * at(&self.x, idx(&self.col_var, k));
            }
            let v = idx(&self.row_var, i);
            put(&mut self.x, v, sum);
        }
        self.delete_fixed_cols();
        self.recompute_dj();
        self.clear_rejected();
    }

    /// Recomputes the basic values from the non-basic ones and the original
    /// rows: the basic structurals solve the square system of the rows whose
    /// logical is non-basic (dense LU with partial pivoting, one step of
    /// iterative refinement), then each basic logical is its row's activity.
    /// Overwrites the tableau (its storage holds the LU): afterwards either
    /// finish or [`reinvert`](Self::reinvert). False when the system is
    /// singular to working precision (the point is left as it was).
    fn refine(&mut self) -> bool {
        let (n, m) = (self.n, self.m);
        for b in self.mark.iter_mut().take(n + m) {
            *b = false;
        }
        for p in self.pos.iter_mut().take(n) {
            *p = usize::MAX;
        }
        let mut k = 0usize;
        for i in 0..m {
            let v = idx(&self.row_var, i);
            put_bool(&mut self.mark, v, true);
            if v < n {
                if let Some(p) = self.pos.get_mut(v) {
                    *p = k;
                }
                k += 1;
            }
        }
        // The residuals of the rows with a non-basic logical first: when
        // they are at rounding level the point is already the solution of
        // the system (to working precision) and the LU is skipped.
        let mut exact = true;
        for i in 0..m {
            if self.mark.get(n + i).copied().unwrap_or(true) {
                continue;
            }
            let row = self.orig.get(i * n..i * n + n).unwrap_or(&[]);
            let (sum, abs) = dot_abs(row, self.x.get(..n).unwrap_or(&[]));
            let sv = at(&self.x, n + i);
            let r = libm::fabs(sv - sum);
            if r.is_nan() || r > REFINE_TOL * (1.0 + abs + libm::fabs(sv)) {
                exact = false;
                break;
            }
        }
        if k > 0 && !exact {
            if k * k > T || 2 * k > L {
                return false;
            }
            if !self.factor_and_solve(k) {
                return false;
            }
        }
        // Basic logicals: their rows' activities.
        for i in 0..m {
            let v = n + i;
            if self.mark.get(v).copied().unwrap_or(false) {
                let row = self.orig.get(i * n..i * n + n).unwrap_or(&[]);
                let a = dot(row, self.x.get(..n).unwrap_or(&[]));
                put(&mut self.x, v, a);
            }
        }
        self.x.iter().take(n + m).all(|x| !x.is_nan())
    }

    /// Residual `s_i - a_i^T x` of each row with a non-basic logical, in
    /// order, into `scratch[..k]`, over the non-basic structurals only when
    /// `nonbasic_only` (the right-hand side of the refinement system), else
    /// over all of x; writes the system's matrix into `tab[..k*k]` when
    /// `matrix`.
    fn refine_rhs(&mut self, k: usize, nonbasic_only: bool, matrix: bool) {
        let (n, m) = (self.n, self.m);
        let mut r = 0usize;
        for i in 0..m {
            if self.mark.get(n + i).copied().unwrap_or(true) {
                continue;
            }
            let row = self.orig.get(i * n..i * n + n).unwrap_or(&[]);
            let mut sum = at(&self.x, n + i);
            for (j, &a) in row.iter().enumerate() {
                let c = idx(&self.pos, j);
                if c < k {
                    if matrix {
                        put(&mut self.tab, r * k + c, a);
                    }
                    if nonbasic_only {
                        continue;
                    }
                }
                sum -= a * at(&self.x, j);
            }
            put(&mut self.scratch, r, sum);
            r += 1;
        }
    }

    /// LU with partial pivoting of the refinement system (see
    /// [`refine`](Self::refine)), its solution into the basic structurals,
    /// then one step of iterative refinement.
    fn factor_and_solve(&mut self, k: usize) -> bool {
        if k == 0 {
            return true;
        }
        self.refine_rhs(k, true, true);
        // Factor in place: tab[r * k + c]; row interchanges in piv.
        let Some(lu) = self.tab.get_mut(..k * k) else {
            return false;
        };
        let amax = lu.iter().fold(0.0f64, |a, &v| a.max(libm::fabs(v)));
        if !amax.is_finite() {
            return false;
        }
        let tiny = amax * 1e-14;
        for c in 0..k {
            let mut p = c;
            let mut best = 0.0f64;
            for (r, row) in lu.chunks_exact(k).enumerate().skip(c) {
                let a = libm::fabs(at(row, c));
                if a > best {
                    best = a;
                    p = r;
                }
            }
            if best <= tiny {
                return false;
            }
            if let Some(x) = self.piv.get_mut(c) {
                *x = p;
            }
            let Some((upper, lower)) = lu.split_at_mut_checked((c + 1) * k) else {
                return false;
            };
            let Some(prow) = upper.get_mut(c * k..) else {
                return false;
            };
            if p != c {
                let start = p.saturating_sub(c + 1) * k;
                if let Some(other) = lower.get_mut(start..start + k) {
                    for (x, y) in prow.iter_mut().zip(other.iter_mut()) {
                        core::mem::swap(x, y);
                    }
                }
            }
            let d = at(prow, c);
            let prest = prow.get(c + 1..).unwrap_or(&[]);
            for row in lower.chunks_exact_mut(k) {
                let f = at(row, c) / d;
                put(row, c, f);
                if f != 0.0 {
                    if let Some(rest) = row.get_mut(c + 1..) {
                        for (x, &u) in rest.iter_mut().zip(prest) {
                            *x -= f * u;
                        }
                    }
                }
            }
        }
        // Solve, set the basics, then correct once with the residual.
        for pass in 0..2 {
            if pass == 1 {
                self.refine_rhs(k, false, false);
            }
            self.lu_solve(k);
            for i in 0..self.m {
                let v = idx(&self.row_var, i);
                let c = idx(&self.pos, v.min(self.n.saturating_sub(1)));
                if v < self.n && c < k {
                    let dx = at(&self.scratch, c);
                    let x = if pass == 0 { dx } else { at(&self.x, v) + dx };
                    put(&mut self.x, v, x);
                }
            }
        }
        true
    }

    /// Solves the factored system in place on `scratch[..k]`.
    fn lu_solve(&mut self, k: usize) {
        if k == 0 {
            return;
        }
        let (Some(lu), Some(b)) = (self.tab.get(..k * k), self.scratch.get_mut(..k)) else {
            return;
        };
        // The interchanges first (the factors hold them in final positions).
        for c in 0..k {
            let p = idx(&self.piv, c);
            if p != c && p < k {
                swap_at(b, c, p);
            }
        }
        for (c, row) in lu.chunks_exact(k).enumerate() {
            // Row c of L (below the diagonal) times the solved part.
            let lower = row.get(..c).unwrap_or(&[]);
            let sum: f64 = lower.iter().zip(b.iter()).map(|(l, y)| l * y).sum();
            let v = at(b, c) - sum;
            put(b, c, v);
        }
        for (c, row) in lu.chunks_exact(k).enumerate().rev() {
            let upper = row.get(c + 1..).unwrap_or(&[]);
            let done = b.get(c + 1..).unwrap_or(&[]);
            let sum: f64 = upper.iter().zip(done).map(|(u, x)| u * x).sum();
            let v = (at(b, c) - sum) / at(row, c);
            put(b, c, v);
        }
    }

    /// Whether every basic variable is within its bounds (to the feasibility
    /// tolerance).
    fn basics_feasible(&self, s: &SimplexSettings) -> bool {
        (0..self.m).all(|i| {
            let v = idx(&self.row_var, i);
            self.infeasibility(i, s) == 0.0 && !at(&self.x, v).is_nan()
        })
    }

    /// Widens the bounds of every basic variable that is not fixed by a
    /// pseudo-random amount between a quarter and a half of its feasibility
    /// tolerance, so that the ratios of a degenerate vertex are no longer
    /// all 0 and Dantzig's rule progresses.
    fn perturb(&mut self, s: &SimplexSettings) {
        for v in self.shift.iter_mut().take(self.n + self.m) {
            *v = 0.0;
        }
        for i in 0..self.m {
            let v = idx(&self.row_var, i);
            let (lo, hi) = (at(&self.lo, v), at(&self.hi, v));
            if lo == hi {
                continue;
            }
            // Weyl sequence: spread in [0.25, 0.5).
            let frac = libm::fmod(0.618_033_988_749_895 * (v as f64 + 1.0), 1.0);
            let w = 0.25 + 0.25 * frac;
            let d = w * s.ftol(if lo.is_finite() { lo } else { hi });
            put(&mut self.shift, v, d);
            put(&mut self.lo, v, lo - d);
            put(&mut self.hi, v, hi + d);
        }
    }

    /// Restores the bounds [`perturb`](Self::perturb) widened; a non-basic
    /// variable left outside its restored bound moves onto it (the basics
    /// with it).
    fn unperturb(&mut self) {
        for v in 0..self.n + self.m {
            let d = at(&self.shift, v);
            if d != 0.0 {
                let (lo, hi) = (at(&self.lo, v), at(&self.hi, v));
                put(&mut self.lo, v, lo + d);
                put(&mut self.hi, v, hi - d);
                put(&mut self.shift, v, 0.0);
            }
        }
        for k in 0..self.ncols {
            let v = idx(&self.col_var, k);
            let (x, lo, hi) = (at(&self.x, v), at(&self.lo, v), at(&self.hi, v));
            let target = if x < lo {
                lo
            } else if x > hi {
                hi
            } else {
                continue;
            };
            self.step(k, target - x);
            put(&mut self.x, v, target);
        }
    }

    /// Whether a row the ratio test skipped (its entry at most `pivot_tol`
    /// but above `1e-3 pivot_tol`, more than rounding noise) has a finite
    /// bound ahead of column q moving in `dir`: then "no blocking row" is not
    /// a proof of unboundedness.
    fn weakly_blocked(&self, q: usize, dir: f64, s: &SimplexSettings) -> bool {
        let noise = 1e-3 * s.pivot_tol;
        (0..self.m).any(|i| {
            let a = self.t(i, q) * dir;
            let a = if libm::fabs(a) > noise { a } else { 0.0 };
            let v = idx(&self.row_var, i);
            (a > 0.0 && at(&self.hi, v).is_finite()) || (a < 0.0 && at(&self.lo, v).is_finite())
        })
    }

    /// Solves the problem (maximises `c^T x`). Bad settings are
    /// [`Error::BadSetting`], checked first; every other outcome is a
    /// [`Status`]. A second call without `begin` returns the first result.
    pub fn solve(&mut self, s: &SimplexSettings) -> Result<SimplexResult, Error> {
        s.validate()?;
        if self.solved {
            return Ok(self.result);
        }
        let n = self.n;
        let m = self.m;
        let nv = n + m;
        for f in self.unscale.iter_mut().take(nv) {
            *f = 1.0;
        }
        // Empty bounds: the feasible set is empty.
        for v in 0..nv {
            let (lo, hi) = (at(&self.lo, v), at(&self.hi, v));
            if lo > hi || lo == f64::INFINITY || hi == f64::NEG_INFINITY {
                return Ok(self.finish(Status::Infeasible, 0));
            }
        }
        self.equilibrate();
        // Start: structurals non-basic at a finite bound (0 when free),
        // logicals basic at s_i = a_i^T x.
        for j in 0..n {
            let (lo, hi) = (at(&self.lo, j), at(&self.hi, j));
            let v = if lo.is_finite() {
                lo
            } else if hi.is_finite() {
                hi
            } else {
                0.0
            };
            put(&mut self.x, j, v);
            if let Some(cv) = self.col_var.get_mut(j) {
                *cv = j;
            }
            let c = self.cost(j);
            put(&mut self.dj, j, c);
        }
        self.ncols = n;
        for i in 0..m {
            let a = if n == 0 {
                0.0
            } else {
                dot(
                    self.tab.get(i * n..i * n + n).unwrap_or(&[]),
                    self.x.get(..n).unwrap_or(&[]),
                )
            };
            put(&mut self.x, n + i, a);
            if let Some(rv) = self.row_var.get_mut(i) {
                *rv = n + i;
            }
        }
        // Fixed structurals never move: delete their columns.
        self.delete_fixed_cols();
        let mut pivots = 0usize;
        // 1. Equality elimination: pivot each fixed logical out on its row's
        // largest entry, moving the point onto the equality.
        for i in 0..m {
            let v = idx(&self.row_var, i);
            let target = at(&self.lo, v);
            if v < n || target != at(&self.hi, v) {
                continue;
            }
            let row = self
                .tab
                .get(i * n..i * n + self.ncols)
                .unwrap_or(&[])
                .iter();
            let mut best: Option<(usize, f64)> = None;
            for (k, &a) in row.enumerate() {
                let mag = libm::fabs(a);
                if mag > s.pivot_tol && best.is_none_or(|(_, b)| mag > b) {
                    best = Some((k, mag));
                }
            }
            let Some((q, _)) = best else {
                continue;
            };
            let delta = (target - at(&self.x, v)) / self.t(i, q);
            self.step(q, delta);
            self.pivot(i, q);
            // Land exactly on the equality, moving the basics consistently.
            let rest = target - at(&self.x, v);
            self.step(q, rest);
            put(&mut self.x, v, target);
            self.delete_col(q);
            pivots += 1;
        }
        let cmax = (0..n).fold(0.0f64, |a, j| a.max(libm::fabs(self.cost(j))));
        let otol2 = s.optimality_abs + s.optimality_rel * cmax;
        let limit = s.pivot_limit_factor.saturating_mul(nv.max(1));
        let mut degenerate = 0usize;
        // The current basis passed `consistent` and its reduced costs were
        // recomputed since the last pivot.
        let mut certified = false;
        let mut rebuilds = 0usize;
        self.clear_rejected();
        // The loop also prices without pivoting (a certification, rejected
        // columns, a rebuild): fewer than n + 3 such passes follow each
        // pivot or rebuild. `limit` counts pivots and bound flips.
        let passes = limit.saturating_add(1 + MAX_REBUILDS).saturating_mul(n + 3);
        let mut done = 0usize;
        let mut perturbed = false;
        let mut perturb_used = false;
        // Every basic is within its bounds (see Phase I below).
        let mut feasible = false;
        for _ in 0..passes {
            let bland = degenerate >= s.bland_after;
            // Phase I costs: sum of the rows of the infeasible basics, signed.
            // Skipped while a feasible basis is known: Phase II's ratio test
            // keeps every basic within its bound plus tolerance, so only a
            // rebuild or restored bounds can make it infeasible again (and
            // the certification re-checks every bound before an outcome).
            let nc = self.ncols;
            let mut phase1 = false;
            if !feasible {
                if let Some(c1) = self.cost1.get_mut(..nc) {
                    for v in c1.iter_mut() {
                        *v = 0.0;
                    }
                }
            }
            for i in (0..m).take(if feasible { 0 } else { m }) {
                let w = self.infeasibility(i, s);
                if w != 0.0 {
                    phase1 = true;
                    let row = self.tab.get(i * n..i * n + nc).unwrap_or(&[]);
                    if let Some(c1) = self.cost1.get_mut(..nc) {
                        for (c, &a) in c1.iter_mut().zip(row) {
                            *c += w * a;
                        }
                    }
                }
            }
            feasible = !phase1;
            if phase1 && perturbed {
                // The widened bounds are for Phase II's degenerate vertices.
                self.unperturb();
                feasible = false;
                perturbed = false;
                certified = false;
                continue;
            }
            if !phase1 && degenerate >= s.bland_after && !perturb_used && s.bland_after > 0 {
                // A degenerate stall in Phase II: widen the basics' bounds a
                // little (once per solve) before Bland's rule takes over.
                self.perturb(s);
                perturbed = true;
                perturb_used = true;
                degenerate = 0;
                continue;
            }
            let (costs, otol) = if phase1 {
                (&self.cost1, s.optimality_abs)
            } else {
                (&self.dj, otol2)
            };
            // Pricing.
            let mut enter: Option<(usize, f64, f64, usize)> = None; // (col, dir, |r|, var)
            let mut skipped = false;
            for k in 0..nc {
                let v = idx(&self.col_var, k);
                let r = at(costs, k);
                let xv = at(&self.x, v);
                let dir = if r > otol && xv < at(&self.hi, v) {
                    1.0
                } else if r < -otol && xv > at(&self.lo, v) {
                    -1.0
                } else {
                    continue;
                };
                if self.rejected.get(k).copied().unwrap_or(true) {
                    skipped = true;
                    continue;
                }
                let mag = libm::fabs(r);
                if preferred(bland, mag, v, enter.map(|(_, _, bm, bv)| (bm, bv))) {
                    enter = Some((k, dir, mag, v));
                }
            }
            let Some((q, dir, rmag, qv)) = enter else {
                // No improving column: certify before claiming an outcome.
                if !certified && !skipped && self.consistent(s) {
                    self.recompute_dj();
                    certified = true;
                    continue;
                }
                if certified && !skipped && perturbed {
                    // Back to the true bounds, then price again from there.
                    self.unperturb();
                    feasible = false;
                    perturbed = false;
                    certified = false;
                    continue;
                }
                if certified && !skipped {
                    // Recompute the point from the original rows; claim the
                    // outcome only if it still holds there.
                    if self.refine() && self.basics_feasible(s) != phase1 {
                        let status = if phase1 {
                            Status::Infeasible
                        } else {
                            Status::Optimal
                        };
                        return Ok(self.finish(status, pivots));
                    }
                    // The tableau's storage now holds the LU: rebuild it.
                    if rebuilds < MAX_REBUILDS {
                        rebuilds += 1;
                        self.reinvert(s);
                        feasible = false;
                        certified = false;
                        degenerate = 0;
                        continue;
                    }
                    return Ok(self.finish(Status::Numerical, pivots));
                }
                // Drift, or an improving column rejected for its pivots.
                if rebuilds < MAX_REBUILDS {
                    rebuilds += 1;
                    self.reinvert(s);
                    feasible = false;
                    certified = false;
                    degenerate = 0;
                    continue;
                }
                return Ok(self.finish(Status::Numerical, pivots));
            };
            // Ratio test, pass 1 (Harris): the largest step with every bound
            // relaxed by its feasibility tolerance.
            // How far the entering variable can move before its own bound
            // ahead (+inf when it has none). A non-basic sits on a bound
            // exactly (the steps below land it there), except a free one or
            // one a rebuild left between its bounds: measured from x, not
            // as hi - lo, so it never steps past that bound.
            let xq = at(&self.x, qv);
            let span = if dir > 0.0 {
                at(&self.hi, qv) - xq
            } else {
                xq - at(&self.lo, qv)
            }
            .max(0.0);
            let mut theta_max = span; // +inf unless both bounds are finite
            let mut theta_min = span; // the textbook (exact) ratio
            // A row whose entry is too small to pivot on does not block, but
            // its basic still moves: then feasibility must be re-checked.
            let mut unblocked_move = false;
            for i in 0..m {
                let a = self.t(i, q);
                unblocked_move |= a != 0.0 && libm::fabs(a) <= s.pivot_tol;
                let exact = match self.row_ratio(i, a, dir, phase1, s) {
                    Some((exact, relaxed)) => {
                        theta_max = theta_max.min(relaxed);
                        theta_min = theta_min.min(exact);
                        exact
                    }
                    None => f64::INFINITY,
                };
                // Kept for pass 2 (+inf: the row does not block).
                put(&mut self.ratio, i, exact);
            }
            if bland {
                // Bland's rule terminates with the textbook ratio test only:
                // the rows of the smallest exact ratio.
                theta_max = theta_min;
            }
            if theta_max == f64::INFINITY {
                if phase1 {
                    // Cannot happen in exact arithmetic (an infeasible row
                    // moving towards feasibility blocks); skip this column.
                    put_bool(&mut self.rejected, q, true);
                    continue;
                }
                if !certified {
                    // Unboundedness only from a tableau checked against the rows.
                    if self.consistent(s) {
                        self.recompute_dj();
                        certified = true;
                    } else if rebuilds < MAX_REBUILDS {
                        rebuilds += 1;
                        self.reinvert(s);
                        feasible = false;
                        degenerate = 0;
                    } else {
                        return Ok(self.finish(Status::Numerical, pivots));
                    }
                    continue;
                }
                if self.weakly_blocked(q, dir, s) {
                    put_bool(&mut self.rejected, q, true);
                    continue;
                }
                if !self.basics_feasible(s) {
                    // A ray from an infeasible point proves nothing: Phase I.
                    feasible = false;
                    continue;
                }
                return Ok(self.finish(Status::Unbounded, pivots));
            }
            if done >= limit {
                return Ok(self.finish(Status::IterationLimit, pivots));
            }
            done += 1;
            pivots += 1;
            certified = false;
            if unblocked_move {
                feasible = false;
            }
            if span <= theta_max {
                // Bound flip: the entering variable crosses to its other bound.
                let b = if dir > 0.0 {
                    at(&self.hi, qv)
                } else {
                    at(&self.lo, qv)
                };
                let delta = b - at(&self.x, qv);
                self.step(q, delta);
                // x + (b - x) may round off b: land on it exactly.
                put(&mut self.x, qv, b);
                degenerate = 0;
                self.clear_rejected();
                continue;
            }
            // Pass 2: among rows whose exact ratio is within theta_max, the
            // largest pivot (Bland: the smallest basic index).
            let mut leave: Option<(usize, f64, f64, usize)> = None; // (row, theta, |rate|, var)
            // theta_max is finite here, so a non-blocking row (+inf) is never
            // admitted.
            for i in 0..m {
                let exact = at(&self.ratio, i);
                if exact <= theta_max {
                    let mag = libm::fabs(self.t(i, q));
                    let v = idx(&self.row_var, i);
                    if preferred(bland, mag, v, leave.map(|(_, _, bm, bv)| (bm, bv))) {
                        leave = Some((i, exact, mag, v));
                    }
                }
            }
            let Some((p, theta, _, pv)) = leave else {
                put_bool(&mut self.rejected, q, true);
                continue;
            };
            // The leaving variable lands on the bound it moves towards (or,
            // infeasible, on the bound it violated).
            let rate = self.t(p, q) * dir;
            let target = self.leaving_target(p, rate, s);
            self.step(q, dir * theta);
            self.pivot(p, q);
            if let Some(b) = target {
                // Now non-basic in column q: move it onto the bound exactly,
                // the basics with it, so the point stays on s = A x.
                let rest = b - at(&self.x, pv);
                self.step(q, rest);
                put(&mut self.x, pv, b);
            }
            if at(&self.lo, pv) == at(&self.hi, pv) {
                self.delete_col(q);
            }
            // Progress: the (Phase I or II) objective gained more than
            // rounding; a rounding-sized step counts as degenerate, or
            // Dantzig's rule could cycle on it without Bland taking over.
            if theta * rmag > DEGENERATE_GAIN * (s.feasibility_abs + s.feasibility_rel) {
                degenerate = 0;
            } else {
                degenerate = degenerate.saturating_add(1);
            }
            self.clear_rejected();
        }
        Ok(self.finish(Status::IterationLimit, pivots))
    }

    fn clear_rejected(&mut self) {
        for r in self.rejected.iter_mut().take(self.n) {
            *r = false;
        }
    }

    /// The bound row p's basic variable lands on when column q moves it at
    /// `rate` per unit step: the bound it moves towards if it is feasible, the
    /// bound it violates (and now meets) if it is infeasible.
    fn leaving_target(&self, p: usize, rate: f64, s: &SimplexSettings) -> Option<f64> {
        let v = idx(&self.row_var, p);
        let w = self.infeasibility(p, s);
        let (lo, hi) = (at(&self.lo, v), at(&self.hi, v));
        // Below lo (w > 0): lo. Above hi: hi. Feasible: the bound ahead.
        let to_lo = w > 0.0 || (w == 0.0 && rate <= 0.0);
        let b = if to_lo { lo } else { hi };
        b.is_finite().then_some(b)
    }

    /// Ratio of row i, whose entry in the entering column is `a`, for that
    /// column moving in direction `dir`:
    /// `(exact, relaxed)` steps at which its basic variable blocks, or `None`
    /// when it does not block (too small an entry, or no bound ahead).
    #[inline]
    fn row_ratio(
        &self,
        i: usize,
        a: f64,
        dir: f64,
        phase1: bool,
        s: &SimplexSettings,
    ) -> Option<(f64, f64)> {
        if libm::fabs(a) <= s.pivot_tol {
            return None;
        }
        let rate = a * dir;
        let v = idx(&self.row_var, i);
        let (x, lo, hi) = (at(&self.x, v), at(&self.lo, v), at(&self.hi, v));
        let w = if phase1 {
            self.infeasibility(i, s)
        } else {
            0.0
        };
        if w > 0.0 {
            // Below lo: blocks when it becomes feasible.
            return (rate > 0.0).then(|| {
                let t = (lo - x) / rate;
                (t, t)
            });
        }
        if w < 0.0 {
            return (rate < 0.0).then(|| {
                let t = (x - hi) / -rate;
                (t, t)
            });
        }
        // One division per blocking row: both ratios share 1 / |rate|.
        if rate > 0.0 {
            hi.is_finite().then(|| {
                let inv = 1.0 / rate;
                let t = ((hi - x) * inv).max(0.0);
                let r = ((hi + s.ftol(hi) - x) * inv).max(0.0);
                (t, r)
            })
        } else {
            lo.is_finite().then(|| {
                let inv = -1.0 / rate;
                let t = ((x - lo) * inv).max(0.0);
                let r = ((x - lo + s.ftol(lo)) * inv).max(0.0);
                (t, r)
            })
        }
    }
}

/// The choice rule of pricing and of the ratio test's second pass: a
/// candidate (its magnitude, its variable's index) beats the best so far
/// when there is none, or, under Bland's rule, when its variable's index is
/// smaller, otherwise when its magnitude is larger.
#[inline]
fn preferred(bland: bool, mag: f64, var: usize, best: Option<(f64, usize)>) -> bool {
    match best {
        None => true,
        Some((bm, bv)) => {
            if bland {
                var < bv
            } else {
                mag > bm
            }
        }
    }
}

/// A row or column whose largest |entry| is `amax` needs scaling: outside
/// [`SCALE_BAND`] (a zero row or column is left alone, as [`pow2_into`]
/// leaves it). The band test of `pow2_into` without its other cases: this
/// runs once per added row.
#[inline]
fn out_of_band(amax: f64) -> bool {
    let (lo_edge, hi_edge) = band_edges(SCALE_BAND);
    amax >= hi_edge || (amax > 0.0 && amax < lo_edge)
}

/// Row and column maxima with a binary exponent in this band (magnitudes in
/// [2^-10, 2^16)) are left as given; others are scaled to its nearest edge.
const SCALE_BAND: (i32, i32) = (-9, 16);

/// A pivot whose objective gain is at most this fraction of the feasibility
/// tolerance counts as degenerate (for the switch to Bland's rule).
const DEGENERATE_GAIN: f64 = 1e-3;

/// Columns with a largest entry outside this band (magnitudes in [2^-41,
/// 2^40), about 1e-12 to 1e12) are scaled before the rows: a variable with
/// huge coefficients (a torsion over a tiny patch) is rescaled itself, rather
/// than the rows it appears in, which would drown every other entry.
const EXTREME_BAND: (i32, i32) = (-40, 40);

/// A row residual below this (relative to the row's terms) needs no
/// re-solve of the basic values.
const REFINE_TOL: f64 = 1e-13;

/// Rebuilds of the tableau from the original rows allowed per solve.
const MAX_REBUILDS: usize = 4;

/// `(sum, sum of |terms|)` of `a . x`.
#[inline]
fn dot_abs(a: &[f64], x: &[f64]) -> (f64, f64) {
    a.iter().zip(x).fold((0.0, 0.0), |(s, t), (&a, &x)| {
        let p = a * x;
        (s + p, t + libm::fabs(p))
    })
}

/// Swaps entries i and j (nothing when either is outside the slice).
#[inline]
fn swap_at(s: &mut [f64], i: usize, j: usize) {
    let (a, b) = (at(s, i), at(s, j));
    if i < s.len() && j < s.len() {
        put(s, i, b);
        put(s, j, a);
    }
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
