//! The full analysis of a grasp (what `grasp analyze` reports) into a plain
//! C struct: dims, ranks and nullities, classes and properties (section
//! 28.4), the Form Closure Test (28.32-28.40) and the Approximate Force
//! Closure Test (LP2, LP3, Definitions 9 and 10); null-space bases into
//! caller buffers.

use core::ffi::c_void;

use grasp_kernel::caps::{Capacity, Shipped, Small};
use grasp_kernel::exact::ExactVerdict;
use grasp_kernel::force::LpOutcome;
use grasp_kernel::simplex::{SimplexResult, Status};
use grasp_kernel::subspace::SubspaceBases;
use grasp_kernel::{Analysis, Analyzer, Mat, Real};

use crate::Scalar;

use crate::grasp::{GraspRef, gk_grasp, grasp_ref};
use crate::matrices::{gk_matrices, with_matrices};
use crate::object::{self, Kind, gk_preset};
use crate::status::{from_error, gk_error_detail, gk_status};

/// An analyzer in caller memory (opaque; see `gk_analyzer_init`).
pub struct gk_analyzer {
    _opaque: [u8; 0],
}

/// How a linear program ended. An outcome, not an error.
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum gk_lp {
    /// The program was not solved (an earlier step decided).
    GK_LP_NOT_SOLVED = 0,
    /// Optimal, and the point passed the independent check.
    GK_LP_OPTIMAL = 1,
    /// No feasible point.
    GK_LP_INFEASIBLE = 2,
    /// Unbounded objective.
    GK_LP_UNBOUNDED = 3,
    /// The pivot limit was reached.
    GK_LP_ITERATION_LIMIT = 4,
    /// The simplex could not certify its answer.
    GK_LP_NUMERICAL = 5,
    /// Optimal by the simplex, but the point fails the independent check:
    /// no verdict.
    GK_LP_INACCURATE = 6,
}

/// Everything `gk_analyze` computes. A d* that was not computed is NaN
/// with its `has_*` flag false.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct gk_analysis {
    /// n_nu: 6 spatial, 3 planar.
    pub n_nu: usize,
    /// n_c, contacts.
    pub n_c: usize,
    /// l, transmitted contact components.
    pub l: usize,
    /// n_q, unlocked joints.
    pub n_q: usize,
    /// rank(G).
    pub rank_g: usize,
    /// rank(J).
    pub rank_j: usize,
    /// rank(GJ).
    pub rank_gj: usize,
    /// dim N(J).
    pub nullity_j: usize,
    /// dim N(G^T).
    pub nullity_gt: usize,
    /// dim N(G).
    pub nullity_g: usize,
    /// dim N(J^T).
    pub nullity_jt: usize,
    /// dim N(G) ∩ N(J^T).
    pub nullity_g_jt: usize,
    /// Redundant: N(J) != 0 (Table 28.4).
    pub redundant: bool,
    /// Indeterminate: N(G^T) != 0.
    pub indeterminate: bool,
    /// Graspable: N(G) != 0.
    pub graspable: bool,
    /// Defective: N(J^T) != 0.
    pub defective: bool,
    /// Hyperstatic: N(G) ∩ N(J^T) != 0.
    pub hyperstatic: bool,
    /// Every object wrench can be resisted: rank(G) = n_nu (Table 28.5).
    pub all_wrenches_possible: bool,
    /// Every object wrench can be controlled: rank(GJ) = n_nu.
    pub control_all_wrenches: bool,
    /// Internal forces controllable: N(G) ∩ N(J^T) = 0.
    pub control_internal_forces: bool,
    /// The SVDs converged (false: ranks are not trustworthy).
    pub svd_converged: bool,
    /// Jacobi sweeps of the SVDs.
    pub svd_sweeps: usize,
    /// Form closed (Form Closure Test, 28.32-28.40).
    pub form_closure: bool,
    /// `form_d` was computed.
    pub has_form_d: bool,
    /// LP1's d*; NaN when not computed.
    pub form_d: f64,
    /// rank(G_n) on the rows tested.
    pub rank_gn: usize,
    /// LP1's outcome (a `gk_lp` value).
    pub form_lp: gk_lp,
    /// Frictional form closure: rank(G) = n_nu and LP2's d* > 0 (Definition 9).
    pub frictional_form_closure: bool,
    /// `d_lp2` was computed.
    pub has_d_lp2: bool,
    /// LP2's d*; NaN when not computed.
    pub d_lp2: f64,
    /// LP2's outcome.
    pub lp2: gk_lp,
    /// `d_lp3` was computed.
    pub has_d_lp3: bool,
    /// LP3's d*; NaN when not computed.
    pub d_lp3: f64,
    /// LP3's outcome (`GK_LP_NOT_SOLVED` when skipped).
    pub lp3: gk_lp,
    /// LP3 was not solved because N(G) ∩ N(J^T) = 0 implies its d* = 0
    /// (`d_lp3` is then 0, what the LP returns).
    pub lp3_skipped: bool,
    /// Force closed (Definition 10).
    pub force_closure: bool,
    /// Frictional form closure for Coulomb's exact cones (a `gk_exact`
    /// value; `GK_EXACT_NOT_COMPUTED` unless `gk_analyzer_set_exact` is on).
    pub exact_frictional_form_closure: gk_exact,
    /// Force closure for the exact cones (a `gk_exact` value).
    pub exact_force_closure: gk_exact,
    /// n_g of the bracket that decided (0: none solved).
    pub exact_generators: usize,
    /// `exact_d_inscribed` and `exact_d_circumscribed` were computed.
    pub has_exact_d: bool,
    /// LP2's d* with the inscribed cone at `exact_generators`; NaN when
    /// not computed.
    pub exact_d_inscribed: f64,
    /// LP2's d* with the circumscribed cone at `exact_generators`; NaN
    /// when not computed.
    pub exact_d_circumscribed: f64,
}

/// A verdict for Coulomb's exact friction cones, bracketed by LP2 on the
/// inscribed and circumscribed linearised cones (n_g = 8, 16, 32, 64 as
/// far as the faces fit).
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum gk_exact {
    /// Not computed (`gk_analyzer_set_exact` is off, the default).
    GK_EXACT_NOT_COMPUTED = 0,
    /// Proved closed.
    GK_EXACT_CLOSED = 1,
    /// Proved not closed.
    GK_EXACT_NOT_CLOSED = 2,
    /// Neither bracket decided at the largest n_g that fits.
    GK_EXACT_UNDECIDED = 3,
}

fn exact_c(v: Option<ExactVerdict>) -> gk_exact {
    match v {
        None => gk_exact::GK_EXACT_NOT_COMPUTED,
        Some(ExactVerdict::Closed) => gk_exact::GK_EXACT_CLOSED,
        Some(ExactVerdict::NotClosed) => gk_exact::GK_EXACT_NOT_CLOSED,
        Some(ExactVerdict::Undecided) => gk_exact::GK_EXACT_UNDECIDED,
    }
}

/// Which null-space basis `gk_analyzer_basis` copies.
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum gk_basis {
    /// N(J), n_q x dim: internal hand velocities (28.24).
    GK_BASIS_J = 1,
    /// N(G^T), n_nu x dim: internal object twists (28.25).
    GK_BASIS_GT = 2,
    /// N(G), l x dim: internal object forces (28.26).
    GK_BASIS_G = 3,
    /// N(J^T), l x dim: internal hand forces (28.27).
    GK_BASIS_JT = 4,
    /// N(G) ∩ N(J^T), l x dim: hyperstatic forces (Definition 5).
    GK_BASIS_G_JT = 5,
}

fn simplex_lp(r: &SimplexResult) -> gk_lp {
    match r.status {
        Status::Optimal => gk_lp::GK_LP_OPTIMAL,
        Status::Infeasible => gk_lp::GK_LP_INFEASIBLE,
        Status::Unbounded => gk_lp::GK_LP_UNBOUNDED,
        Status::IterationLimit => gk_lp::GK_LP_ITERATION_LIMIT,
        Status::Numerical => gk_lp::GK_LP_NUMERICAL,
    }
}

/// The C outcome of a verified LP.
pub(crate) fn outcome_lp(o: Option<&LpOutcome>) -> gk_lp {
    match o {
        None => gk_lp::GK_LP_NOT_SOLVED,
        Some(o) if o.inaccurate() => gk_lp::GK_LP_INACCURATE,
        Some(o) => simplex_lp(&o.result),
    }
}

/// `(d.is_some(), d or NaN)`: a C value and its `has_*` flag.
pub(crate) fn nan_or(d: Option<f64>) -> (bool, f64) {
    (d.is_some(), d.unwrap_or(f64::NAN))
}

fn to_c(a: &Analysis) -> gk_analysis {
    let s = &a.subspaces;
    let (fc, f) = (&a.form_closure, &a.force_closure);
    let (has_form_d, form_d) = nan_or(fc.d);
    let (has_d_lp2, d_lp2) = nan_or(f.d_lp2);
    let (has_d_lp3, d_lp3) = nan_or(f.d_lp3);
    let exact_d = match a.exact.map(|e| (e.d_inscribed, e.d_circumscribed)) {
        Some((Some(i), Some(c))) => (true, i, c),
        _ => (false, f64::NAN, f64::NAN),
    };
    let form_lp = match (&fc.lp, fc.reason) {
        (None, _) => gk_lp::GK_LP_NOT_SOLVED,
        (Some(_), Some(grasp_kernel::closure::NotComputed::Inaccurate { .. })) => {
            gk_lp::GK_LP_INACCURATE
        }
        (Some(r), _) => simplex_lp(r),
    };
    gk_analysis {
        n_nu: a.dims.n_nu,
        n_c: a.dims.n_c,
        l: a.dims.l,
        n_q: a.dims.n_q,
        rank_g: s.rank.g,
        rank_j: s.rank.j,
        rank_gj: s.rank.gj,
        nullity_j: s.nullity.j,
        nullity_gt: s.nullity.gt,
        nullity_g: s.nullity.g,
        nullity_jt: s.nullity.jt,
        nullity_g_jt: s.nullity.g_jt,
        redundant: s.classes.redundant,
        indeterminate: s.classes.indeterminate,
        graspable: s.classes.graspable,
        defective: s.classes.defective,
        hyperstatic: s.classes.hyperstatic,
        all_wrenches_possible: s.properties.all_wrenches_possible,
        control_all_wrenches: s.properties.control_all_wrenches,
        control_internal_forces: s.properties.control_internal_forces,
        svd_converged: s.converged,
        svd_sweeps: s.sweeps,
        form_closure: fc.closed,
        has_form_d,
        form_d,
        rank_gn: fc.rank_gn,
        form_lp,
        frictional_form_closure: f.frictional_form_closure,
        has_d_lp2,
        d_lp2,
        lp2: outcome_lp(f.lp2.as_ref()),
        has_d_lp3,
        d_lp3,
        lp3: outcome_lp(f.lp3.as_ref()),
        lp3_skipped: f.lp3_skipped,
        force_closure: f.closed,
        exact_frictional_form_closure: exact_c(a.exact.map(|e| e.frictional_form_closure)),
        exact_force_closure: exact_c(a.exact.map(|e| e.force_closure)),
        exact_generators: a.exact.and_then(|e| e.generators).unwrap_or(0),
        has_exact_d: exact_d.0,
        exact_d_inscribed: exact_d.1,
        exact_d_circumscribed: exact_d.2,
    }
}

fn size_align(preset: u32) -> (usize, usize) {
    match object::preset(preset) {
        Ok(gk_preset::GK_PRESET_SMALL) => object::layout::<Analyzer<Small, crate::Scalar>>(),
        Ok(gk_preset::GK_PRESET_SHIPPED) => object::layout::<Analyzer<Shipped, crate::Scalar>>(),
        Err(_) => (0, 0),
    }
}

/// Bytes an analyzer of `preset` needs; 0 for an unknown preset. Equal to
/// `GK_ANALYZER_SMALL_SIZE` / `GK_ANALYZER_SHIPPED_SIZE`.
#[unsafe(no_mangle)]
pub extern "C" fn gk_analyzer_size(preset: u32) -> usize {
    size_align(preset).0
}

/// Alignment an analyzer's memory needs; 0 for an unknown preset.
#[unsafe(no_mangle)]
pub extern "C" fn gk_analyzer_align(preset: u32) -> usize {
    size_align(preset).1
}

/// Places an analyzer of `preset` with the default configuration (that of
/// `gk_config_default`) into the caller's `mem` of `size` bytes; `*out` is
/// the handle (the address of `mem`).
/// On error `*detail` (when non-NULL) says why: for a too-small or
/// misaligned `mem`, `expected` is the size or alignment needed.
#[unsafe(no_mangle)]
pub extern "C" fn gk_analyzer_init(
    mem: *mut c_void,
    size: usize,
    preset: u32,
    out: *mut *mut gk_analyzer,
    detail: *mut gk_error_detail,
) -> gk_status {
    let r = object::init_zeroed::<
        Analyzer<Small, crate::Scalar>,
        Analyzer<Shipped, crate::Scalar>,
        _,
    >(mem, size, preset, Kind::Analyzer, out);
    object::finish(r, detail)
}

/// Runs `f` on the analyzer behind `h` at its preset.
pub(crate) fn with_analyzer<R>(
    h: *mut gk_analyzer,
    small: impl FnOnce(&mut Analyzer<Small, crate::Scalar>) -> Result<R, gk_error_detail>,
    shipped: impl FnOnce(&mut Analyzer<Shipped, crate::Scalar>) -> Result<R, gk_error_detail>,
) -> Result<R, gk_error_detail> {
    match object::tag(h.cast(), Kind::Analyzer)? {
        // SAFETY: `tag` checked an analyzer of this preset is there; the
        // call holds the only reference for its duration.
        gk_preset::GK_PRESET_SMALL => small(unsafe { object::value_mut(h.cast()) }),
        // SAFETY: as above.
        gk_preset::GK_PRESET_SHIPPED => shipped(unsafe { object::value_mut(h.cast()) }),
    }
}

fn mismatch() -> gk_error_detail {
    gk_error_detail::of(gk_status::GK_ERR_PRESET_MISMATCH)
}

/// Analyses a grasp given by its geometry (same preset as the analyzer)
/// and writes the result to `*out`. On error `*out` is left unchanged and
/// `*detail` (when non-NULL) says where the input is wrong.
#[unsafe(no_mangle)]
pub extern "C" fn gk_analyze(
    analyzer: *mut gk_analyzer,
    grasp: *const gk_grasp,
    out: *mut gk_analysis,
    detail: *mut gk_error_detail,
) -> gk_status {
    let r = object::check_ptr(out).and_then(|()| {
        let g = grasp_ref(grasp)?;
        let v = with_analyzer(
            analyzer,
            |a| match g {
                GraspRef::Small(g) => convert(a.analyze(g)),
                GraspRef::Shipped(_) => Err(mismatch()),
            },
            |a| match g {
                GraspRef::Shipped(g) => convert(a.analyze(g)),
                GraspRef::Small(_) => Err(mismatch()),
            },
        )?;
        object::write(out, v)
    });
    object::finish(r, detail)
}

fn convert(r: Result<&Analysis, grasp_kernel::Error>) -> Result<gk_analysis, gk_error_detail> {
    r.map(to_c).map_err(|e| from_error(&e))
}

/// Analyses a grasp given by its matrices G and J (see `gk_matrices`).
#[unsafe(no_mangle)]
pub extern "C" fn gk_analyze_matrices(
    analyzer: *mut gk_analyzer,
    matrices: *const gk_matrices,
    out: *mut gk_analysis,
    detail: *mut gk_error_detail,
) -> gk_status {
    let r = object::check_ptr(out).and_then(|()| {
        let mut res = None;
        with_matrices(matrices, &mut |m| {
            res = Some(with_analyzer(
                analyzer,
                |a| convert(a.analyze_matrices(m)),
                |a| convert(a.analyze_matrices(m)),
            )?);
            Ok(())
        })?;
        res.map_or(Ok(()), |v| object::write(out, v))
    });
    object::finish(r, detail)
}

/// Shape of a basis copied by `gk_analyzer_basis`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct gk_basis_shape {
    /// Rows (the space's dimension: n_q, n_nu or l).
    pub rows: usize,
    /// Columns: the basis vectors (the nullity; 0 for a trivial null space).
    pub cols: usize,
}

/// Copies basis `m` row-major into `len` doubles at `buf`.
fn copy_basis<const W: usize>(
    m: &Mat<W, Scalar>,
    buf: *mut f64,
    len: usize,
) -> Result<gk_basis_shape, gk_error_detail> {
    let (rows, cols) = (m.rows(), m.cols());
    let need = rows * cols;
    if len < need {
        return Err(gk_error_detail::sizes(
            gk_status::GK_ERR_BUFFER_TOO_SMALL,
            need,
            len,
        ));
    }
    let out = object::doubles_mut(buf, need)?;
    for (i, row) in out.chunks_exact_mut(cols.max(1)).enumerate() {
        for (j, x) in row.iter_mut().enumerate() {
            *x = m.get(i, j).to_f64();
        }
    }
    Ok(gk_basis_shape { rows, cols })
}

fn basis<K: Capacity, const L2: usize, const Q2: usize>(
    a: &Analyzer<K, Scalar>,
    s: &SubspaceBases<L2, Q2, Scalar>,
    (which, buf, len): (u32, *mut f64, usize),
) -> Result<gk_basis_shape, gk_error_detail> {
    if a.analysis().is_none() {
        return Err(gk_error_detail::of(gk_status::GK_ERR_NO_ANALYSIS));
    }
    match which {
        1 => copy_basis(s.null_j(), buf, len),
        2 => copy_basis(s.null_gt(), buf, len),
        3 => copy_basis(s.null_g(), buf, len),
        4 => copy_basis(s.null_jt(), buf, len),
        5 => copy_basis(s.null_g_jt(), buf, len),
        _ => Err(gk_error_detail::of(gk_status::GK_ERR_BAD_ENUM)),
    }
}

/// Copies an orthonormal null-space basis of the last successful analysis
/// (`which`, a `gk_basis` value) into `buf` (`len` doubles), row-major,
/// one column per basis vector, and its shape into `*shape`.
/// `GK_ERR_BUFFER_TOO_SMALL` (detail `expected` = rows * cols) when `len`
/// is short. Bases are unique up to an orthogonal change of basis: compare
/// subspaces, not vectors.
#[unsafe(no_mangle)]
pub extern "C" fn gk_analyzer_basis(
    analyzer: *mut gk_analyzer,
    which: u32,
    buf: *mut f64,
    len: usize,
    shape: *mut gk_basis_shape,
    detail: *mut gk_error_detail,
) -> gk_status {
    let r = object::check_ptr(shape).and_then(|()| {
        let args = (which, buf, len);
        let v = with_analyzer(
            analyzer,
            |a| basis(a, a.bases(), args),
            |a| basis(a, a.bases(), args),
        )?;
        object::write(shape, v)
    });
    object::finish(r, detail)
}
