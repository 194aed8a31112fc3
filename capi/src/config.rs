//! The configuration of an analyzer or a solver (the kernel's `Config`:
//! numeric tolerances, friction-cone linearisation, simplex settings;
//! defaults `Config::DEFAULT`) and the rows of a partial form-closure test.
//!
//! Start from `gk_config_default`, change the fields you need, then
//! `gk_analyzer_set_config` / `gk_solver_set_config`: the whole
//! configuration is checked there, once, and a refused one leaves the
//! object's configuration unchanged (`detail.setting` names the field).

use grasp_kernel::cone::{Approximation, ConeSettings};
use grasp_kernel::{Config, Settings, SimplexSettings};

use crate::analysis::{gk_analyzer, with_analyzer};
use crate::object;
use crate::solver::{gk_solver, with_solver};
use crate::status::{from_error, gk_error_detail, gk_status};

/// How the Coulomb cone is linearised (`cone_approximation` of `gk_config`).
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum gk_cone_approximation {
    /// Generators on the Coulomb cone: the polyhedral cone lies inside it (28.43).
    GK_CONE_INSCRIBED = 1,
    /// Generators scaled by 1 / cos(pi / n_g): the faces touch the Coulomb cone.
    GK_CONE_CIRCUMSCRIBED = 2,
}

/// Every setting of the kernel, with its default as `gk_config_default`
/// writes it (the kernel's `Config::DEFAULT`: `Settings` in
/// kernel/src/config.rs, `ConeSettings` in kernel/src/closure/cone.rs,
/// `SimplexSettings` in kernel/src/lp/simplex/mod.rs, where each
/// tolerance's use is documented).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct gk_config {
    /// Unit-length tolerance of normals, tangents and axes (default 1e-6).
    pub unit_tol: f64,
    /// Tangent-normal orthogonality tolerance (default 1e-6).
    pub orthogonality_tol: f64,
    /// Rank tolerance, relative to the largest singular value (default 1e-9).
    pub rank_tol: f64,
    /// d* above which a closure LP says "closed" (default 1e-9).
    pub closed_tol: f64,
    /// Largest magnitude accepted in any input (default 1e50).
    pub max_magnitude: f64,
    /// n_g, generators per HF cone (3..=64; default 8).
    pub cone_generators: u32,
    /// A `gk_cone_approximation` value (default `GK_CONE_INSCRIBED`).
    pub cone_approximation: u32,
    /// b, the characteristic length of the SF torsion terms (default 1).
    pub characteristic_length: f64,
    /// Simplex: absolute feasibility tolerance (default 1e-9).
    pub feasibility_abs: f64,
    /// Simplex: relative feasibility tolerance (default 1e-9).
    pub feasibility_rel: f64,
    /// Simplex: absolute optimality tolerance (default 1e-9).
    pub optimality_abs: f64,
    /// Simplex: relative optimality tolerance (default 1e-9).
    pub optimality_rel: f64,
    /// Simplex: smallest pivot accepted (default 1e-9).
    pub pivot_tol: f64,
    /// Simplex: degenerate pivots before Bland's rule (default 64; 0: always
    /// Bland).
    pub bland_after: u32,
    /// Simplex: iterations allowed per (rows + variables), >= 1 (default 20).
    pub pivot_limit_factor: u32,
}

fn saturate(n: usize) -> u32 {
    u32::try_from(n).unwrap_or(u32::MAX)
}

impl gk_config {
    /// The C form of a kernel configuration.
    pub fn from_config(c: &Config) -> Self {
        let (t, k, lp) = (&c.tolerances, &c.cone, &c.lp);
        Self {
            unit_tol: t.unit_tol,
            orthogonality_tol: t.orthogonality_tol,
            rank_tol: t.rank_tol,
            closed_tol: t.closed_tol,
            max_magnitude: t.max_magnitude,
            cone_generators: saturate(k.generators),
            cone_approximation: match k.approximation {
                Approximation::Inscribed => gk_cone_approximation::GK_CONE_INSCRIBED,
                Approximation::Circumscribed => gk_cone_approximation::GK_CONE_CIRCUMSCRIBED,
            } as u32,
            characteristic_length: k.characteristic_length,
            feasibility_abs: lp.feasibility_abs,
            feasibility_rel: lp.feasibility_rel,
            optimality_abs: lp.optimality_abs,
            optimality_rel: lp.optimality_rel,
            pivot_tol: lp.pivot_tol,
            bland_after: saturate(lp.bland_after),
            pivot_limit_factor: saturate(lp.pivot_limit_factor),
        }
    }

    /// The kernel configuration (not yet validated: `set_config` does that);
    /// an unknown approximation is `GK_ERR_BAD_ENUM`.
    pub fn to_config(&self) -> Result<Config, gk_error_detail> {
        let approximation = match self.cone_approximation {
            1 => Approximation::Inscribed,
            2 => Approximation::Circumscribed,
            _ => {
                return Err(
                    gk_error_detail::of(gk_status::GK_ERR_BAD_ENUM).named("cone_approximation")
                );
            }
        };
        let usize_of = |x: u32| usize::try_from(x).unwrap_or(usize::MAX);
        Ok(Config {
            tolerances: Settings {
                unit_tol: self.unit_tol,
                orthogonality_tol: self.orthogonality_tol,
                rank_tol: self.rank_tol,
                closed_tol: self.closed_tol,
                max_magnitude: self.max_magnitude,
            },
            cone: ConeSettings {
                generators: usize_of(self.cone_generators),
                approximation,
                characteristic_length: self.characteristic_length,
            },
            lp: SimplexSettings {
                feasibility_abs: self.feasibility_abs,
                feasibility_rel: self.feasibility_rel,
                optimality_abs: self.optimality_abs,
                optimality_rel: self.optimality_rel,
                pivot_tol: self.pivot_tol,
                bland_after: usize_of(self.bland_after),
                pivot_limit_factor: usize_of(self.pivot_limit_factor),
            },
        })
    }
}

/// Writes the default configuration (the kernel's `Config::DEFAULT`; each
/// field's default is listed at `gk_config`) to `*out`. In an `f32` build
/// (`GK_F32`) it is the kernel's `Config::F32`, the defaults of an `f32`
/// analyzer or solver: every tolerance a power of 2 times `FLT_EPSILON`.
#[unsafe(no_mangle)]
pub extern "C" fn gk_config_default(out: *mut gk_config) -> gk_status {
    object::finish(
        object::write(
            out,
            gk_config::from_config(&Config::default_for::<crate::Scalar>()),
        ),
        core::ptr::null_mut(),
    )
}

/// Reads and converts `*config`, then hands it to `set` (the kernel's
/// `set_config`, which validates it) through a `with_*` dispatch.
fn set_from(
    config: *const gk_config,
    detail: *mut gk_error_detail,
    apply: impl FnOnce(Config) -> Result<(), gk_error_detail>,
) -> gk_status {
    let r = object::read(config).and_then(|c| apply(c.to_config()?));
    object::finish(r, detail)
}

fn kernel(r: Result<(), grasp_kernel::Error>) -> Result<(), gk_error_detail> {
    r.map_err(|e| from_error(&e))
}

/// Checks `*config` and makes it the analyzer's configuration for the
/// following analyses. A refused configuration changes nothing.
#[unsafe(no_mangle)]
pub extern "C" fn gk_analyzer_set_config(
    analyzer: *mut gk_analyzer,
    config: *const gk_config,
    detail: *mut gk_error_detail,
) -> gk_status {
    set_from(config, detail, |c| {
        with_analyzer(
            analyzer,
            |a| kernel(a.set_config(c)),
            |a| kernel(a.set_config(c)),
        )
    })
}

/// Checks `*config` and makes it the solver's configuration; it takes
/// effect at the next `gk_solver_load` (the cone faces are built there). A
/// refused configuration changes nothing.
#[unsafe(no_mangle)]
pub extern "C" fn gk_solver_set_config(
    solver: *mut gk_solver,
    config: *const gk_config,
    detail: *mut gk_error_detail,
) -> gk_status {
    set_from(config, detail, |c| {
        with_solver(
            solver,
            |s| kernel(s.set_config(c)),
            |s| kernel(s.set_config(c)),
        )
    })
}

/// Tests partial form closure on the wrench rows `rows[0..n]` (1-based, at
/// most 6, each at most n_nu and none repeated; checked when a grasp is
/// analysed: `GK_ERR_BAD_ROW` with `detail.row`; a 0 entry is refused here,
/// `GK_ERR_BAD_ROW` with `detail.found` its position); `n` = 0 (rows may be NULL)
/// tests all rows again. Force closure always uses every row.
#[unsafe(no_mangle)]
pub extern "C" fn gk_analyzer_set_form_rows(
    analyzer: *mut gk_analyzer,
    rows: *const u32,
    n: usize,
    detail: *mut gk_error_detail,
) -> gk_status {
    let r = (|| {
        let mut zero_based = [0usize; 6];
        if n > zero_based.len() {
            let mut d = gk_error_detail::sizes(gk_status::GK_ERR_CAPACITY, 6, n);
            d.item = crate::status::gk_item::GK_ITEM_SELECTED_ROWS as u32;
            return Err(d);
        }
        let given = object::u32s(rows, n)?;
        for (k, (z, &row)) in zero_based.iter_mut().zip(given).enumerate() {
            if row == 0 {
                let mut d = gk_error_detail::of(gk_status::GK_ERR_BAD_ROW);
                d.found = k + 1;
                return Err(d);
            }
            *z = usize::try_from(row - 1).unwrap_or(usize::MAX);
        }
        let pick = if n == 0 { None } else { zero_based.get(..n) };
        with_analyzer(
            analyzer,
            |a| kernel(a.set_form_rows(pick)),
            |a| kernel(a.set_form_rows(pick)),
        )
    })();
    object::finish(r, detail)
}

/// Switches the exact friction cones' verdicts on or off (the kernel's
/// `Analyzer::set_exact`; off by default, on in `grasp analyze`): with it
/// on, every analysis also brackets Coulomb's cones between LP2 on the
/// inscribed and the circumscribed linearised cones, at n_g = 8, 16, 32, 64
/// as far as the faces fit, and fills the `exact_*` fields of
/// `gk_analysis`. It costs up to a few more LP2 solves per analysis.
#[unsafe(no_mangle)]
pub extern "C" fn gk_analyzer_set_exact(
    analyzer: *mut gk_analyzer,
    on: bool,
    detail: *mut gk_error_detail,
) -> gk_status {
    let r = with_analyzer(
        analyzer,
        |a| {
            a.set_exact(on);
            Ok(())
        },
        |a| {
            a.set_exact(on);
            Ok(())
        },
    );
    object::finish(r, detail)
}
