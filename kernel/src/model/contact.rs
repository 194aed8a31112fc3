//! Contacts and contact models: PwoF, HF, SF and their selection matrices H_i
//! (28.15, Table 28.2; planar: PwoF keeps n, HF keeps n and t).

use crate::error::{Error, Field, Place};
use crate::frame::Space;
use crate::linalg::real::Real;

/// The three contact models of section 28.3.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ContactModel {
    /// Point contact without friction: transmits the normal force only (l_i = 1).
    PwoF,
    /// Hard finger: transmits the three force components (planar: two), l_i = 3 (2).
    HF,
    /// Soft finger: the three force components and the moment about the normal, l_i = 4.
    SF,
}

impl ContactModel {
    /// The rows of the full contact twist (n, t, o, rot n, rot t, rot o) that
    /// H_i selects (Table 28.2); planar blocks are (n, t, rot z).
    pub fn selected(self, space: Space) -> &'static [usize] {
        match (self, space) {
            (ContactModel::PwoF, _) => &[0],
            (ContactModel::HF, Space::Spatial) => &[0, 1, 2],
            (ContactModel::HF, Space::Planar) => &[0, 1],
            (ContactModel::SF, Space::Spatial) => &[0, 1, 2, 3],
            // Rejected by validation; kept total so no caller can panic.
            (ContactModel::SF, Space::Planar) => &[0, 1],
        }
    }

    /// l_i, the number of transmitted components.
    pub fn len(self, space: Space) -> usize {
        self.selected(space).len()
    }

    /// Name as in the chapter and the fixtures.
    pub fn name(self) -> &'static str {
        match self {
            ContactModel::PwoF => "PwoF",
            ContactModel::HF => "HF",
            ContactModel::SF => "SF",
        }
    }
}

/// One contact between hand and object, all vectors in {N}, in the scalar
/// `R` of the analysis (`f64` unless chosen).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact<R: Real = f64> {
    /// Contact point c_i (planar: z = 0).
    pub point: [R; 3],
    /// Unit normal n_i, pointing into the object.
    pub normal: [R; 3],
    /// Optional unit tangent t_i, orthogonal to n_i; see [`crate::frame::default_tangent`].
    pub tangent: Option<[R; 3]>,
    /// Contact model.
    pub model: ContactModel,
    /// Coulomb friction coefficient mu_i (ignored for PwoF).
    pub mu: R,
    /// Torsional friction coefficient upsilon_i (SF only).
    pub torsion: R,
}

impl<R: Real> Contact<R> {
    /// A contact with the given point, normal and model, mu = torsion = 0.
    pub const fn new(point: [R; 3], normal: [R; 3], model: ContactModel) -> Self {
        Self {
            point,
            normal,
            tangent: None,
            model,
            mu: R::ZERO,
            torsion: R::ZERO,
        }
    }
}

/// Checks contact `index`'s coefficients mu and upsilon: finite and non-negative.
pub fn check_coefficients<R: Real>(index: usize, mu: R, torsion: R) -> Result<(), Error> {
    let place = Place::Contact(index);
    for (v, field) in [(mu, Field::Mu), (torsion, Field::Torsion)] {
        if !v.is_finite() {
            return Err(Error::NonFinite { place, field });
        }
        if v < R::ZERO {
            return Err(Error::Negative { place, field });
        }
    }
    Ok(())
}

/// Checks a contact's friction data: finite, non-negative coefficients
/// ([`check_coefficients`]) and a model that exists in `space`.
pub fn check_friction<R: Real>(
    index: usize,
    model: ContactModel,
    mu: R,
    torsion: R,
    space: Space,
) -> Result<(), Error> {
    check_coefficients(index, mu, torsion)?;
    if space == Space::Planar && model == ContactModel::SF {
        return Err(Error::ModelNotPlanar { contact: index });
    }
    Ok(())
}
