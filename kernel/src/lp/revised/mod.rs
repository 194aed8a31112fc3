//! A bounded, allocation-free **revised** primal simplex for linear
//! programs with many more rows than variables: LP2 (28.46–28.47), LP3 and
//! the contact-force programs of section 28.5, whose face rows have at most
//! five non-zeros each.
//!
//! # The problem
//!
//! The same as [`crate::simplex`]'s: **maximise** `c^T x` subject to rows
//! `a_i^T x (<= | >= | =) b_i` (or ranged rows) and bounds
//! `lo_j <= x_j <= hi_j` (infinite bounds allowed), with the same
//! [`Status`], [`SimplexResult`] and [`SimplexSettings`], and as far as
//! possible the same building API ([`RevisedWorkspace::begin`],
//! [`set_bounds`](RevisedWorkspace::set_bounds),
//! [`set_objective_coef`](RevisedWorkspace::set_objective_coef),
//! [`add_row_with`](RevisedWorkspace::add_row_with),
//! [`add_sparse_row`](RevisedWorkspace::add_sparse_row),
//! [`solve`](RevisedWorkspace::solve), [`value`](RevisedWorkspace::value),
//! [`solution`](RevisedWorkspace::solution)).
//!
//! ```
//! use grasp_kernel::lp::revised::RevisedWorkspace;
//! use grasp_kernel::simplex::{Relation, SimplexSettings, Status};
//! // maximise x + y  s.t.  x + 2y <= 4,  3x + y <= 6,  x, y >= 0
//! let mut ws = RevisedWorkspace::<16, 8>::new();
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
//! # The method: an active-set view of the bounded simplex
//!
//! Every row i has a *logical* `s_i = a_i^T x` carrying the row's bounds,
//! as in the dense simplex. A basis of the bounded simplex has m basic and
//! n non-basic lines (variables and logicals), and the non-basic lines sit
//! at a bound. Here the basis is held by its **n non-basic lines** instead:
//! they are n *active constraints*, each a row of the n x n matrix `M`
//! (`e_j^T` for a non-basic structural x_j, `a_i^T` for a non-basic
//! logical), and the point is `x = M^-1 b` with `b` the active lines'
//! values. `M^-1` is kept as an explicit dense inverse (n x n, n = l + 1
//! <= 65 in LP2: 34 KB at the shipped capacity, against the dense tableau's
//! m x n plus its copy). Everything a pivot needs comes from it:
//!
//! - the *direction* of releasing active line p (its value moving by one) is
//!   column p of `M^-1`; a basic structural moves by its entry, a basic
//!   logical by the sparse row dot `a_i . (M^-1 e_p)` (at most 5 products on
//!   a face row);
//! - the *reduced cost* of line p is `y_p = c^T M^-1 e_p` (Phase II; LP2's
//!   objective is the single variable d, so this is one row of `M^-1`), or
//!   the Phase I gradient `g^T M^-1 e_p`;
//! - a pivot replaces one row of `M` (the released line's by the blocking
//!   line's): a rank-1 (product-form) update of `M^-1`, `n^2`
//!   multiply-adds; a bound flip changes `b` only.
//!
//! The *working basis* `A[R, S]` (R: rows whose logical is active, S: basic
//! structurals, k = |R| = |S| <= n) is what gets factored: `M^-1` is rebuilt
//! from a fresh inverse of that k x k block (Gauss-Jordan elimination with
//! partial pivoting, the singularity rule of the kernel's LU, `linalg::lu`) every
//! [`REFACTOR_EVERY`] updates, and before an outcome is claimed. Why the n x n inverse rather than a k x k one with
//! bordered updates: a pivot is then always one row replacement (the four
//! cases "k grows, shrinks, swaps a row or a column" are one formula), and
//! the blocks the k x k form saves are identity or zero for the unit rows.
//!
//! The phases are those of the dense simplex (see [`crate::simplex`]):
//! equality rows made active first (each on the release direction of
//! largest rate, partial pivoting); the composite Phase I while a basic line
//! is out of its bounds; Phase II; Dantzig's rule, Harris' two-pass ratio
//! test, bound flips, a one-time perturbation of the basics' bounds at a
//! degenerate stall and Bland's rule after [`SimplexSettings::bland_after`]
//! consecutive degenerate pivots (the textbook ratio test then, smallest
//! line index entering and leaving: it cannot cycle, Beale's example is in
//! the tests).
//!
//! *Scaling.* As the dense simplex: columns with extreme entries (outside
//! about 1e-12..1e12), then rows, then columns whose largest entry lies
//! outside [2^-10, 2^16) are scaled by powers of 2 (exact), so every
//! tolerance applies to a program whose units do not matter.
//!
//! *Certification.* No outcome is claimed from updated numbers. When
//! pricing finds no improving line, or an improving line no blocking one,
//! `M^-1` is rebuilt from the stored (scaled) rows (a fresh inverse), the
//! point is recomputed from the active lines' values (`x = M^-1 b`, then one
//! step of iterative refinement `x += M^-1 (b - M x)`), every basic
//! logical is recomputed as its row's activity, the bounds of every basic
//! line are re-checked with the feasibility tolerance and the reduced costs
//! recomputed; only if pricing on that fresh state still finds nothing
//! (or, for [`Status::Unbounded`], the ray is still unblocked and no row
//! with an entry between `1e-3 pivot_tol` and `pivot_tol` has a finite bound
//! ahead) is the outcome returned. After [`MAX_REBUILDS`] fresh rebuilds
//! without a settled outcome, or a working basis singular to working
//! precision, the outcome is [`Status::Numerical`], never a wrong answer.
//!
//! # Bounds on the work
//!
//! A pivot costs one sparse pass over the rows (the ratio test), `n^2` for
//! the update and `n x nnz(row)` for the new row's image; pricing costs
//! `n x` (non-zero costs). The Phase I/II loop does at most
//! `pivot_limit_factor * (m + n)` pivots and bound flips, and fewer than
//! `n + 3` passes without one after each pivot or rebuild; reaching that is
//! [`Status::IterationLimit`]. A rebuild is one `k x k` Gauss-Jordan
//! inversion (`k <= n`, `k^3` multiply-adds) and `n x nnz(R)` more.
//!
//! # Errors and outcomes
//!
//! As [`crate::simplex`]: `Err` only for malformed input (a non-finite
//! coefficient or right-hand side, a NaN bound, a wrong length, an index
//! outside the problem, over capacity) or bad settings.

mod factor;
mod price;
mod problem;
mod scaling;
mod solve;
mod warm;

pub use warm::Basis;

use crate::linalg::real::Real;
use crate::simplex::{SimplexResult, SimplexSettings, Status};

/// Rank-1 updates of `M^-1` after which it is rebuilt from a fresh inverse
/// of the working basis (and the point recomputed from it).
pub const REFACTOR_EVERY: usize = 48;

/// Fresh rebuilds (for certification, a rejected pivot or a failed update)
/// allowed per solve before the outcome is [`Status::Numerical`].
pub const MAX_REBUILDS: usize = 6;

/// The caller-owned buffers of one LP: a pool of `T` entries holding the
/// explicit inverse `M^-1` (`n^2`), the working basis' inverse during a rebuild (`n^2`) and the
/// rows' non-zeros (value and 16-bit column each), and `L` lines
/// (variables + rows): `10 T + 133 L` bytes and a few words. A program of
/// n variables fits when `2 n^2 + nnz <= T` and `n + m <= L`.
/// `const fn new()` is all zero bytes, so a `static` lands in `.bss`.
///
/// Life cycle: [`begin`](Self::begin), then bounds, objective and rows in
/// any order, then [`solve`](Self::solve); `begin` again for another
/// problem.
///
/// The scalar is `R` (`f64` unless chosen: `RevisedWorkspace<T, L, f32>`);
/// the tolerances of [`SimplexSettings`] are converted to it, and the
/// objective of [`SimplexResult`] is reported as `f64` (exact).
#[derive(Debug, Clone)]
pub struct RevisedWorkspace<const T: usize, const L: usize, R: Real = f64> {
    /// Variables n and rows m.
    n: usize,
    m: usize,
    /// Per line (variables, then logicals): bounds, value, and
    /// original = scaled * `unscale`.
    lo: [R; L],
    hi: [R; L],
    x: [R; L],
    unscale: [R; L],
    /// Per variable: the objective as given, and scaled.
    c: [R; L],
    cs: [R; L],
    /// Row i's non-zeros are `col/pool[end[i-1]..end[i]]` (row 0 from
    /// `base`).
    end: [u32; L],
    /// `M^-1` (row-major n x n: row j a structural, column p a position) in
    /// `[0, n^2)`, the working basis' inverse during a rebuild in `[n^2, 2 n^2)`,
    /// then the rows' values from `base = 2 n^2`.
    pool: [R; T],
    /// Per stored entry (from `base`): its column.
    col: [u16; T],
    base: usize,
    /// Per line: 0 when basic, p + 1 when active at position p.
    pos: [u32; L],
    /// Per position p < n: the active line.
    line_at: [u32; L],
    piv: [usize; L],
    /// Per structural: its index in S (`usize::MAX` when non-basic).
    map: [usize; L],
    /// Direction (n), rates per line, duals per position, a scratch row
    /// (n), the Phase I gradient (n), exact ratios per line.
    dx: [R; L],
    rate: [R; L],
    y: [R; L],
    z: [R; L],
    g: [R; L],
    ratio: [R; L],
    /// Per position: rejected for its pivots until the next move.
    rejected: [bool; L],
    /// Per line: how far its bounds are widened (perturbation).
    shift: [R; L],
    /// Updates since the last rebuild of `M^-1`.
    updates: usize,
    solved: bool,
    result: SimplexResult,
}

impl<const T: usize, const L: usize, R: Real> Default for RevisedWorkspace<T, L, R> {
    fn default() -> Self {
        Self::new()
    }
}

impl<const T: usize, const L: usize, R: Real> RevisedWorkspace<T, L, R> {
    /// An empty workspace (all zero bytes); `const`, so it can be a `static`.
    pub const fn new() -> Self {
        Self {
            n: 0,
            m: 0,
            lo: [R::ZERO; L],
            hi: [R::ZERO; L],
            x: [R::ZERO; L],
            unscale: [R::ZERO; L],
            c: [R::ZERO; L],
            cs: [R::ZERO; L],
            end: [0; L],
            pool: [R::ZERO; T],
            col: [0; T],
            base: 0,
            pos: [0; L],
            line_at: [0; L],
            piv: [0; L],
            map: [0; L],
            dx: [R::ZERO; L],
            rate: [R::ZERO; L],
            y: [R::ZERO; L],
            z: [R::ZERO; L],
            g: [R::ZERO; L],
            ratio: [R::ZERO; L],
            rejected: [false; L],
            shift: [R::ZERO; L],
            updates: 0,
            solved: false,
            result: EMPTY,
        }
    }

    /// Capacity in entries: `2 n^2` for the inverse and the working basis' inverse, plus the
    /// rows' non-zeros.
    pub const ENTRY_CAPACITY: usize = T;
    /// Capacity in lines (variables + rows).
    pub const LINE_CAPACITY: usize = L;
}

const EMPTY: SimplexResult = SimplexResult {
    status: Status::IterationLimit,
    objective: 0.0,
    pivots: 0,
};

/// The feasibility tolerance at bound `b` (see
/// [`SimplexSettings::feasibility_abs`]).
#[inline]
fn ftol<R: Real>(s: &SimplexSettings, b: R) -> R {
    R::from_f64(s.feasibility_abs) + R::from_f64(s.feasibility_rel) * b.abs()
}

/// Entry i of a `u16` column array as `usize` (0 outside it).
#[inline]
fn cu(s: &[u16], i: usize) -> usize {
    usize::from(s.get(i).copied().unwrap_or(0))
}

/// Entry i of a `u32` index array as `usize` (0 outside it).
#[inline]
fn ui(s: &[u32], i: usize) -> usize {
    s.get(i).copied().unwrap_or(0) as usize
}

/// Sets entry i of a `u32` index array (nothing outside it).
#[inline]
fn put_u(s: &mut [u32], i: usize, v: usize) {
    if let Some(x) = s.get_mut(i) {
        *x = u32::try_from(v).unwrap_or(u32::MAX);
    }
}
