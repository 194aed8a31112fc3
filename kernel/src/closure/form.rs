//! First-order form closure (section 28.5.1): the chapter's two-step Form
//! Closure Test, rank(G_n) then LP1 (28.36–28.40), and its variations.
//!
//! # The test
//!
//! 1. Compute rank(G_n), G_n = [`System::normal_grasp_matrix`] (28.33), every
//!    contact taken as PwoF whatever its model. If rank(G_n) < n_nu there is
//!    no form closure; LP1 is not solved and d* is `None`
//!    ([`NotComputed::RankDeficient`]).
//! 2. Solve LP1 exactly as printed:
//!
//!    ```text
//!    maximise   d                    (28.36)
//!    subject to G_n lambda = 0       (28.37)
//!               I lambda - 1 d >= 0  (28.38)
//!               d >= 0               (28.39)
//!               1^T lambda <= n_c    (28.40)
//!    ```
//!
//!    Closed when d* > [`Settings::closed_tol`] (default 1e-9); d* = 0 means
//!    not closed. LP1 is always feasible (lambda = 0, d = 0) and bounded
//!    (n_c d <= 1^T lambda <= n_c gives d <= 1), so 0 <= d* <= 1.
//!
//! LP1 is solved in an equivalent form: with
//! `mu = lambda - 1 d`, (28.38) becomes the bound `mu >= 0` and the program is
//! `max d` s.t. `G_n mu + (G_n 1) d = 0`, `1^T mu + n_c d <= n_c`, `mu >= 0`,
//! `d >= 0`. The map `(lambda, d) -> (lambda - 1 d, d)` is a bijection of the
//! feasible sets that keeps d, so d* is the optimum of the printed program.
//! The LP has n_c + 1 variables and n_nu + 1 rows (instead of n_c + 1 and
//! n_c + n_nu + 1), and after the equality elimination of the simplex its
//! tableau has (n_nu + 1) x (n_c + 1 - n_nu) live entries.
//!
//! # Variations (end of section 28.5.1)
//!
//! - [`Lp1Variant::Binary`]: "drop the last constraint (28.40) and apply only
//!   Phase I". Without (28.40) LP1 is unbounded exactly when form closure
//!   holds, and its feasible set always contains lambda = 0, so a Phase I of
//!   LP1 itself decides nothing. What is solved instead is the Phase I
//!   feasibility problem of (28.34) made closed by scaling: find lambda with
//!   `G_n lambda = 0`, `lambda >= 1` (objective 0, so only Phase I runs). It
//!   is feasible iff some lambda > 0 lies in N(G_n) (scale any such lambda by
//!   1 / min_i lambda_i), i.e. iff (given full rank) the grasp is form closed.
//!   d* is not computed ([`NotComputed::BinaryTest`]).
//! - Partial form closure: `rows` keeps only the chosen wrench rows of G_n
//!   (0-based indices, e.g. `[0, 1]` keeps fx, fy of a planar grasp, Example
//!   4). The rank test then asks rank = number of rows kept.
//! - [`Lp1Variant::Signed`]: "constrain d to be greater than some large
//!   negative value": d >= -big replaces (28.39). With (28.40) as printed the
//!   point lambda = 0, d = 0 stays feasible and d* could never be negative, so
//!   this variant also makes (28.40) an equality, `1^T lambda = n_c`, the
//!   normalisation the optimum of LP1 meets anyway whenever d* > 0 (scaling
//!   lambda and d up until (28.40) binds improves d). Hence when the grasp is
//!   form closed d* equals LP1's d*, and otherwise d* <= 0 and -d* is how far
//!   the best normalised null-space vector is from being positive. When
//!   N(G_n) holds no vector with 1^T lambda != 0 (for instance N(G_n) = 0) the
//!   program is infeasible and d* is `None`
//!   ([`NotComputed::NoNormalisedNullVector`]).
//!
//! # Units and invariance
//!
//! (28.37) is homogeneous, so scaling rows of G_n changes nothing: LP1's d*
//! is invariant under a change of the length unit (the moment rows scale),
//! under any rigid motion of the whole grasp (G_n is multiplied on the left by
//! an invertible wrench transformation), and under reordering the contacts (a
//! permutation of lambda). The chapter's footnote 10 on units applies to
//! metrics whose constraints are not homogeneous in G.

use core::fmt;

use crate::config::Settings;
use crate::error::{Error, Item};
use crate::linalg::real::Real;
use crate::simplex::{Relation, SimplexResult, SimplexSettings, SimplexWorkspace, Status};
use crate::svd::SvdWorkspace;
use crate::system::System;

/// Which program the form closure test solves after the rank test.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Lp1Variant {
    /// LP1 (28.36–28.40) as printed; d* in [0, 1].
    Standard,
    /// Phase I only: feasibility of `G_n lambda = 0, lambda >= 1`; no d*.
    Binary,
    /// `d >= -big` instead of (28.39) and `1^T lambda = n_c` instead of
    /// (28.40); d* in [-big, 1], negative when not form closed. `big` must be
    /// finite and positive.
    Signed {
        /// The "large negative value" is `-big`.
        big: f64,
    },
}

/// Why d* was not computed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum NotComputed {
    /// Step 1 failed: rank(G_n) < number of wrench rows tested (n_nu, or the
    /// rows kept for partial form closure).
    RankDeficient {
        /// rank(G_n).
        rank: usize,
        /// The number of wrench rows tested.
        n_nu: usize,
    },
    /// [`Lp1Variant::Binary`] decides closure without a metric.
    BinaryTest,
    /// [`Lp1Variant::Signed`] is infeasible: no lambda in N(G_n) has
    /// `1^T lambda = n_c`.
    NoNormalisedNullVector,
    /// The simplex ended without an optimum (an iteration limit, or a
    /// numerically infeasible or unbounded LP1, which exact arithmetic rules out).
    Solver(Status),
    /// The simplex reported an optimum whose lambda fails the independent
    /// check against the printed LP1 (relative violation above
    /// [`crate::lp::verify::VERIFY_FACTOR`] times the feasibility tolerances).
    Inaccurate {
        /// The largest relative violation.
        violation: f64,
    },
}

impl fmt::Display for NotComputed {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            NotComputed::RankDeficient { rank, n_nu } => {
                write!(f, "rank(G_n) = {rank} < n_nu = {n_nu}")
            }
            NotComputed::BinaryTest => f.write_str("binary (Phase I) test computes no metric"),
            NotComputed::NoNormalisedNullVector => {
                f.write_str("no lambda in N(G_n) with 1^T lambda = n_c")
            }
            NotComputed::Solver(s) => write!(f, "LP solver stopped: {s}"),
            NotComputed::Inaccurate { violation } => write!(
                f,
                "LP1's optimal point fails the independent check (relative violation {})",
                crate::error::Num(violation)
            ),
        }
    }
}

/// The verdict of the Form Closure Test.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FormClosure {
    /// Form closed (or partially, on the rows tested): rank(G_n) = rows
    /// tested and d* > `closed_tol` (Binary: the Phase I problem is feasible).
    pub closed: bool,
    /// d*, the optimum of the LP solved; `None` when not computed.
    pub d: Option<f64>,
    /// Why `d` is `None`.
    pub reason: Option<NotComputed>,
    /// rank(G_n) on the rows tested.
    pub rank_gn: usize,
    /// The number of wrench rows tested (n_nu unless partial).
    pub rows: usize,
    /// The simplex's result, when an LP was solved.
    pub lp: Option<SimplexResult>,
    /// rank(G_n) or d* lies within the verdict band of its threshold
    /// ([`crate::Real::in_band`]): the verdict is not resolved at the
    /// precision of the analysis (never in `f64`).
    pub marginal: bool,
}

/// Buffers of the Form Closure Test: the LP tableau and the SVD of G_n.
/// `const fn new`, so it can be a `static`.
#[derive(Debug, Clone)]
pub struct ClosureWorkspace<const T: usize, const L: usize, const S: usize, R: Real = f64> {
    /// The simplex workspace; after a test it holds LP1's solution
    /// (see [`lp1_lambda`]).
    pub lp: SimplexWorkspace<T, L, R>,
    /// The SVD workspace used for rank(G_n).
    pub svd: SvdWorkspace<S, S, S, R>,
}

impl<const T: usize, const L: usize, const S: usize, R: Real> Default
    for ClosureWorkspace<T, L, S, R>
{
    fn default() -> Self {
        Self::new()
    }
}

impl<const T: usize, const L: usize, const S: usize, R: Real> ClosureWorkspace<T, L, S, R> {
    /// Empty buffers.
    pub const fn new() -> Self {
        Self {
            lp: SimplexWorkspace::new(),
            svd: SvdWorkspace::new(),
        }
    }
}

/// The closure workspace at the shipped capacity (sizes from
/// [`crate::caps::lp1_entries`], [`crate::caps::lp1_lines`],
/// [`crate::caps::lp1_svd_entries`]).
pub type Lp1Workspace = ClosureWorkspace<
    { crate::caps::lp1_entries(crate::caps::CONTACTS) },
    { crate::caps::lp1_lines(crate::caps::CONTACTS) },
    { crate::caps::lp1_svd_entries(crate::caps::CONTACTS) },
>;

/// The wrench rows to test: at most 6, validated.
#[derive(Debug, Clone, Copy)]
pub(super) struct RowSet {
    idx: [usize; 6],
    len: usize,
}

impl RowSet {
    pub(super) fn new(n_nu: usize, rows: Option<&[usize]>) -> Result<Self, Error> {
        let mut s = RowSet {
            idx: [0; 6],
            len: 0,
        };
        match rows {
            None => {
                for (k, x) in s.idx.iter_mut().enumerate().take(n_nu) {
                    *x = k;
                }
                s.len = n_nu.min(6);
            }
            Some(rows) => {
                if rows.is_empty() {
                    return Err(Error::Capacity {
                        item: Item::SelectedRows,
                        needed: 0,
                        capacity: n_nu,
                    });
                }
                for (k, &r) in rows.iter().enumerate() {
                    let repeated = rows.get(..k).is_some_and(|p| p.contains(&r));
                    if r >= n_nu || repeated {
                        return Err(Error::BadRow { row: r });
                    }
                    // At most n_nu <= 6 distinct rows in range reach here.
                    if let Some(x) = s.idx.get_mut(k) {
                        *x = r;
                    }
                    s.len = k + 1;
                }
            }
        }
        Ok(s)
    }

    pub(super) fn as_slice(&self) -> &[usize] {
        self.idx.get(..self.len).unwrap_or(&[])
    }
}

/// G_n entry (wrench row a, contact i): G's normal-force column of contact i.
#[inline]
pub(super) fn gn<const C: usize, const N: usize, R: Real>(
    sys: &System<C, N, R>,
    a: usize,
    i: usize,
) -> R {
    sys.blocks()
        .get(i)
        .map_or(R::ZERO, |b| sys.g.get(a, b.offset))
}

/// rank(G_n) restricted to `rows` (`None`: all n_nu rows), with the kernel's
/// rank rule: singular values above `rank_tol * max(1, sigma_max)` count
/// (SVD of [`crate::svd`]). Needs `U >= rows * n_c`, `V >= rows^2` and
/// `K >= rows`.
pub fn normal_rank<
    const C: usize,
    const N: usize,
    const U: usize,
    const V: usize,
    const K: usize,
    R: Real,
>(
    sys: &System<C, N, R>,
    rows: Option<&[usize]>,
    settings: &Settings,
    svd: &mut SvdWorkspace<U, V, K, R>,
) -> Result<usize, Error> {
    sys.require_contacts()?;
    let set = RowSet::new(sys.n_nu(), rows)?;
    Ok(rank_of(sys, &set, settings, svd)?.rank)
}

fn rank_of<
    const C: usize,
    const N: usize,
    const U: usize,
    const V: usize,
    const K: usize,
    R: Real,
>(
    sys: &System<C, N, R>,
    set: &RowSet,
    settings: &Settings,
    svd: &mut SvdWorkspace<U, V, K, R>,
) -> Result<crate::svd::Svd<R>, Error> {
    let r = set.as_slice();
    // Moment rows in units of the grasp's characteristic length, as in the
    // subspace analysis (an exact power of 2; 1 for most grasps).
    let f = sys.length_factor();
    // The SVD of G_n^T (n_c x k): its column k is wrench row r[k] of G_n.
    let info = svd.compute_columns(sys.n_c(), set.len, 'G', settings, |k, col| {
        let a = r.get(k).copied().unwrap_or(usize::MAX);
        let w = if sys.is_moment_row(a) { f } else { R::ONE };
        for (i, x) in col.iter_mut().enumerate() {
            *x = gn(sys, a, i) * w;
        }
    })?;
    Ok(info)
}

pub(super) fn check_variant(v: Lp1Variant) -> Result<(), Error> {
    if let Lp1Variant::Signed { big } = v
        && !(big.is_finite() && big > 0.0)
    {
        return Err(Error::BadSetting { name: "big" });
    }
    Ok(())
}

/// Builds and solves LP1 (or the chosen variant) on the rows `rows` of G_n
/// (`None`: all), without the rank test. For [`Lp1Variant::Standard`] and
/// [`Lp1Variant::Signed`] the result's `objective` is d*; for
/// [`Lp1Variant::Binary`] `Status::Optimal` means feasible (closed, given
/// full rank) and `Status::Infeasible` not. The variables in the workspace
/// are `(mu_1..mu_nc, d)` with `lambda = mu + 1 d` (Standard, Signed) or
/// `lambda` (Binary); [`lp1_lambda`] returns lambda.
pub fn lp1<const C: usize, const N: usize, const T: usize, const L: usize, R: Real>(
    sys: &System<C, N, R>,
    rows: Option<&[usize]>,
    variant: Lp1Variant,
    lp_settings: &SimplexSettings,
    ws: &mut SimplexWorkspace<T, L, R>,
) -> Result<SimplexResult, Error> {
    sys.require_contacts()?;
    check_variant(variant)?;
    lp_settings.validate()?;
    let set = RowSet::new(sys.n_nu(), rows)?;
    solve_lp1(sys, &set, variant, lp_settings, ws)
}

/// Variables and rows of LP1 as solved: n_c + 1 and k + 1 (the margin d
/// and the sum row), n_c and k for the binary variant.
fn lp1_shape(variant: Lp1Variant, n_c: usize, k: usize) -> (usize, usize) {
    match variant {
        Lp1Variant::Binary => (n_c, k),
        _ => (n_c + 1, k + 1),
    }
}

fn solve_lp1<const C: usize, const N: usize, const T: usize, const L: usize, R: Real>(
    sys: &System<C, N, R>,
    set: &RowSet,
    variant: Lp1Variant,
    lp_settings: &SimplexSettings,
    ws: &mut SimplexWorkspace<T, L, R>,
) -> Result<SimplexResult, Error> {
    let n_c = sys.n_c();
    let (vars, lp_rows) = lp1_shape(variant, n_c, set.len);
    crate::lp::check_lp_capacity::<T, L>(vars, lp_rows)?;
    ws.begin(vars)?;
    match variant {
        Lp1Variant::Binary => {
            for i in 0..n_c {
                ws.set_bounds(i, R::ONE, R::INFINITY)?;
            }
            for &a in set.as_slice() {
                ws.add_row_with(Relation::Eq, R::ZERO, |row| {
                    for (i, x) in row.iter_mut().enumerate() {
                        *x = gn(sys, a, i);
                    }
                })?;
            }
        }
        Lp1Variant::Standard | Lp1Variant::Signed { .. } => {
            let d = n_c;
            ws.set_objective_coef(d, R::ONE)?;
            if let Lp1Variant::Signed { big } = variant {
                ws.set_bounds(d, -R::from_f64(big), R::INFINITY)?;
            }
            // (28.37) in mu, d: G_n mu + (G_n 1) d = 0.
            for &a in set.as_slice() {
                ws.add_row_with(Relation::Eq, R::ZERO, |row| {
                    let mut sum = R::ZERO;
                    for (i, x) in row.iter_mut().take(n_c).enumerate() {
                        let g = gn(sys, a, i);
                        *x = g;
                        sum += g;
                    }
                    if let Some(x) = row.get_mut(d) {
                        *x = sum;
                    }
                })?;
            }
            // (28.40) in mu, d: 1^T mu + n_c d <= n_c (Signed: = n_c).
            let rel = match variant {
                Lp1Variant::Signed { .. } => Relation::Eq,
                _ => Relation::Le,
            };
            let nc = R::from_f64(n_c as f64);
            ws.add_row_with(rel, nc, |row| {
                for x in row.iter_mut().take(n_c) {
                    *x = R::ONE;
                }
                if let Some(x) = row.get_mut(d) {
                    *x = nc;
                }
            })?;
        }
    }
    ws.solve(lp_settings)
}

/// Writes LP1's contact intensities lambda (n_c entries) from a workspace in
/// which [`lp1`] or [`form_closure`] solved `variant`, and returns n_c.
/// `out` must hold n_c entries ([`Error::Dimension`] otherwise).
pub fn lp1_lambda<const T: usize, const L: usize, R: Real>(
    ws: &SimplexWorkspace<T, L, R>,
    variant: Lp1Variant,
    out: &mut [R],
) -> Result<usize, Error> {
    let (n_c, d) = super::lp1_check::point_in(ws, variant);
    let Some(out) = out.get_mut(..n_c) else {
        return Err(Error::Dimension {
            name: 'x',
            expected: n_c,
            found: out.len(),
        });
    };
    for (o, &mu) in out.iter_mut().zip(ws.solution()) {
        *o = mu + d;
    }
    Ok(n_c)
}

/// The Form Closure Test (section 28.5.1): rank(G_n) on the rows tested,
/// then, at full rank, LP1 (28.36–28.40) or the chosen variant.
///
/// `rows`: `None` tests all n_nu rows; `Some(&[..])` tests partial form
/// closure on those wrench rows (0-based; [`Error::BadRow`] when out of
/// range or repeated; empty is [`Error::Capacity`] of [`Item::SelectedRows`]).
/// All input is validated before any work.
pub fn form_closure<
    const C: usize,
    const N: usize,
    const T: usize,
    const L: usize,
    const S: usize,
    R: Real,
>(
    sys: &System<C, N, R>,
    rows: Option<&[usize]>,
    variant: Lp1Variant,
    settings: &Settings,
    lp_settings: &SimplexSettings,
    ws: &mut ClosureWorkspace<T, L, S, R>,
) -> Result<FormClosure, Error> {
    settings.validate()?;
    lp_settings.validate()?;
    let config = crate::Config {
        tolerances: *settings,
        lp: *lp_settings,
        ..crate::Config::DEFAULT
    };
    form_closure_checked(sys, rows, variant, &config, &mut ws.lp, &mut ws.svd)
}

/// [`form_closure`] with a validated configuration (its cone is not used),
/// the simplex workspace `lp` and the SVD workspace `svd` for rank(G_n)
/// (the analyzer passes the subspace analysis's, free by then).
pub(crate) fn form_closure_checked<
    const C: usize,
    const N: usize,
    const T: usize,
    const L: usize,
    const U: usize,
    const V: usize,
    const K: usize,
    R: Real,
>(
    sys: &System<C, N, R>,
    rows: Option<&[usize]>,
    variant: Lp1Variant,
    config: &crate::Config,
    lp: &mut SimplexWorkspace<T, L, R>,
    svd: &mut SvdWorkspace<U, V, K, R>,
) -> Result<FormClosure, Error> {
    let (settings, lp_settings) = (&config.tolerances, &config.lp);
    sys.require_contacts()?;
    check_variant(variant)?;
    let set = RowSet::new(sys.n_nu(), rows)?;
    let n_c = sys.n_c();
    let k = set.len;
    let (vars, lp_rows) = lp1_shape(variant, n_c, k);
    crate::lp::check_lp_capacity::<T, L>(vars, lp_rows)?;
    // The SVD of G_n^T (n_c x k): U k x n_c, V k x k, k singular values;
    // the largest need that does not fit is reported.
    let over = [(n_c.saturating_mul(k), U), (k * k, V), (k, K)]
        .into_iter()
        .filter(|&(needed, capacity)| needed > capacity)
        .max_by_key(|&(needed, _)| needed);
    if let Some((needed, capacity)) = over {
        return Err(Error::Capacity {
            item: Item::MatrixEntries,
            needed,
            capacity,
        });
    }
    let info = rank_of(sys, &set, settings, svd)?;
    let rank = info.rank;
    let mut out = FormClosure {
        closed: false,
        d: None,
        reason: None,
        rank_gn: rank,
        rows: k,
        lp: None,
        marginal: info.marginal,
    };
    if rank < k {
        out.reason = Some(NotComputed::RankDeficient { rank, n_nu: k });
        return Ok(out);
    }
    let r = solve_lp1(sys, &set, variant, lp_settings, lp)?;
    out.lp = Some(r);
    if r.status == Status::Optimal {
        let violation = super::lp1_check::workspace_violation(sys, &set, variant, lp);
        if !crate::lp::verify::accepts(violation, lp_settings) {
            out.reason = Some(NotComputed::Inaccurate { violation });
            return Ok(out);
        }
    }
    match (variant, r.status) {
        (Lp1Variant::Binary, Status::Optimal) => {
            out.closed = true;
            out.reason = Some(NotComputed::BinaryTest);
        }
        (Lp1Variant::Binary, Status::Infeasible) => {
            out.reason = Some(NotComputed::BinaryTest);
        }
        (Lp1Variant::Signed { .. }, Status::Infeasible) => {
            out.reason = Some(NotComputed::NoNormalisedNullVector);
        }
        (_, Status::Optimal) => {
            out.d = Some(r.objective);
            out.closed = r.objective > settings.closed_tol;
            out.marginal |= R::in_band(R::from_f64(r.objective), R::from_f64(settings.closed_tol));
        }
        (_, status) => out.reason = Some(NotComputed::Solver(status)),
    }
    Ok(out)
}
