//! The `[expect]` table of a fixture: the chapter's published values, all
//! optional, compared by `grasp validate` (see docs/fixtures.md).

use std::collections::BTreeMap;

use serde::Deserialize;

/// Published dimensions.
#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq)]
#[serde(deny_unknown_fields)]
pub struct Dims {
    /// n_nu.
    pub n_nu: Option<usize>,
    /// n_c.
    pub n_c: Option<usize>,
    /// l.
    pub l: Option<usize>,
    /// n_q.
    pub n_q: Option<usize>,
}

/// A published subspace: the basis vectors the chapter prints, compared as a
/// subspace to within `tol` (the published rounding).
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Basis {
    /// Basis vectors (rows here; columns of the chapter's N(.)).
    pub vectors: Vec<Vec<f64>>,
    /// Tolerance on the published decimals (default 0.01).
    pub tol: Option<f64>,
}

/// The `[expect]` table: published values, all optional.
#[derive(Debug, Clone, Deserialize, Default, PartialEq)]
#[serde(deny_unknown_fields)]
#[allow(non_snake_case)]
pub struct Expect {
    /// Dimensions.
    pub dims: Option<Dims>,
    /// G, entry by entry.
    pub G: Option<Vec<Vec<f64>>>,
    /// G^T, entry by entry (the chapter prints G^T).
    pub GT: Option<Vec<Vec<f64>>>,
    /// J, entry by entry.
    pub J: Option<Vec<Vec<f64>>>,
    /// J^T, entry by entry.
    pub JT: Option<Vec<Vec<f64>>>,
    /// Complete G~^T (28.14), entry by entry.
    pub G_tilde_T: Option<Vec<Vec<f64>>>,
    /// Complete J~ (28.14), entry by entry.
    pub J_tilde: Option<Vec<Vec<f64>>>,
    /// Tolerance for entry-by-entry matrix checks (default 1e-9).
    pub matrix_tol: Option<f64>,
    /// Ranks: keys G, J, GJ.
    pub rank: Option<BTreeMap<String, usize>>,
    /// Nullities: keys J, GT, G, JT, G_JT.
    pub nullity: Option<BTreeMap<String, usize>>,
    /// Exactly the classes that hold (others must not).
    pub classes: Option<Vec<String>>,
    /// Desirable properties (Table 28.5).
    pub properties: Option<BTreeMap<String, bool>>,
    /// Published bases: keys J, GT, G, JT, G_JT.
    pub basis: Option<BTreeMap<String, Basis>>,
    /// Form closure verdict.
    pub form_closure: Option<bool>,
    /// LP1's optimum d* (28.36), checked to 1e-9.
    pub form_closure_d: Option<f64>,
    /// Frictional form closure verdict.
    pub frictional_form_closure: Option<bool>,
    /// Force closure verdict.
    pub force_closure: Option<bool>,
}
