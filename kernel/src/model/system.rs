//! The grasping system every analysis works on: G (n_nu x l), J (l x n_q) and
//! each contact's model and friction data, built from geometry
//! ([`crate::grasp::Grasp::system_into`]) or given as explicit matrices
//! ([`System::from_matrices`]), so both flow through the same analysis.

use heapless::Vec;

use crate::contact::{ContactModel, check_friction};
use crate::error::{Error, Item, Place};
use crate::frame::Space;
use crate::linalg::real::Real;
use crate::mat::Mat;

/// A characteristic length in [2^-4, 2^4) is used as the length unit as it
/// is; one outside is brought to [1/2, 1) by a power of 2
/// ([`System::length_factor`]). Binary exponents: magnitudes in
/// [2^(lo - 1), 2^hi).
pub const UNITS_BAND: (i32, i32) = (-3, 4);

/// A grasping system given by its matrices instead of its geometry (where the
/// chapter prints G and J, or a kinematics library supplies J), in the
/// scalar `R` (`f64` unless chosen).
#[derive(Debug, Clone, Copy)]
pub struct Matrices<'a, R: Real = f64> {
    /// Spatial or planar.
    pub space: Space,
    /// G, n_nu rows of l entries.
    pub g: &'a [&'a [R]],
    /// J, l rows of n_q entries; empty for no hand (n_q = 0).
    pub j: &'a [&'a [R]],
    /// Each contact's (model, mu, torsion), in column order of G.
    pub contacts: &'a [(ContactModel, R, R)],
}

/// One contact's block of columns of G (rows of J).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactBlock<R: Real = f64> {
    /// Contact model.
    pub model: ContactModel,
    /// Coulomb friction coefficient mu_i.
    pub mu: R,
    /// Torsional coefficient upsilon_i.
    pub torsion: R,
    /// First column of this contact in G; its normal-force column.
    pub offset: usize,
    /// l_i.
    pub len: usize,
    /// The contact frame's tangent was defaulted (geometry input only).
    pub tangent_defaulted: bool,
}

/// G, J and the contact blocks; at most `C` contacts, matrices of at most `N`
/// entries, in the scalar `R` (`f64` unless chosen).
#[derive(Debug, Clone, PartialEq)]
pub struct System<const C: usize, const N: usize, R: Real = f64> {
    /// Spatial or planar.
    pub space: Space,
    /// The grasp matrix G = (H G~^T)^T, n_nu x l (28.18).
    pub g: Mat<N, R>,
    /// The hand Jacobian J = H J~, l x n_q (28.18).
    pub j: Mat<N, R>,
    blocks: Vec<ContactBlock<R>, C>,
    /// The grasp's characteristic length (see [`System::characteristic_length`]);
    /// 0 (an empty system, all-zero bytes so it can land in `.bss`) reads as 1.
    length: R,
    /// Per column of J: the joint is prismatic (its rate is a length per time).
    prismatic: Vec<bool, N>,
}

impl<const C: usize, const N: usize, R: Real> Default for System<C, N, R> {
    fn default() -> Self {
        Self::new()
    }
}

impl<const C: usize, const N: usize, R: Real> System<C, N, R> {
    /// An empty system; `const`, so it can live in a `static`.
    pub const fn new() -> Self {
        Self {
            space: Space::Spatial,
            g: Mat::new(),
            j: Mat::new(),
            blocks: Vec::new(),
            length: R::ZERO,
            prismatic: Vec::new(),
        }
    }

    /// Empties the system (no contacts): nothing is loaded.
    pub(crate) fn begin_empty(&mut self) {
        self.blocks.clear();
        self.prismatic.clear();
        self.length = R::ONE;
    }

    /// Starts a system of `l` contact components and `n_q` joints.
    pub(crate) fn begin(&mut self, space: Space, l: usize, n_q: usize) -> Result<(), Error> {
        self.space = space;
        self.blocks.clear();
        self.length = R::ONE;
        self.prismatic.clear();
        self.g.reshape(space.n_nu(), l)?;
        self.j.reshape(l, n_q)?;
        Ok(())
    }

    /// Appends a contact block after the last one and returns its offset.
    pub(crate) fn push_contact(
        &mut self,
        model: ContactModel,
        mu: R,
        torsion: R,
        tangent_defaulted: bool,
    ) -> Result<usize, Error> {
        let offset = self.blocks.last().map_or(0, |b| b.offset + b.len);
        let len = model.len(self.space);
        self.blocks
            .push(ContactBlock {
                model,
                mu,
                torsion,
                offset,
                len,
                tangent_defaulted,
            })
            .map_err(|_| Error::Capacity {
                item: Item::Contacts,
                needed: C + 1,
                capacity: C,
            })?;
        Ok(offset)
    }

    /// Builds a system from explicit matrices ([`Matrices`]): G (n_nu x l,
    /// row slices), J (l x n_q) and each contact's (model, mu, torsion). The
    /// contacts' l_i must add up to l. `j` may be empty (no hand: n_q = 0).
    /// Entries must be finite ([`Error::NonFinite`]) and within
    /// `settings.max_magnitude` ([`Error::TooLarge`]).
    pub fn from_matrices(
        &mut self,
        m: &Matrices<'_, R>,
        settings: &crate::Settings,
    ) -> Result<(), Error> {
        let Matrices {
            space,
            g,
            j,
            contacts,
        } = *m;
        let limit = settings.max_magnitude;
        let limit_r = R::from_f64(limit);
        if contacts.is_empty() {
            return Err(Error::EmptyGrasp);
        }
        if contacts.len() > C {
            return Err(Error::Capacity {
                item: Item::Contacts,
                needed: contacts.len(),
                capacity: C,
            });
        }
        let n_nu = space.n_nu();
        if g.len() != n_nu {
            return Err(Error::Dimension {
                name: 'G',
                expected: n_nu,
                found: g.len(),
            });
        }
        let l: usize = contacts.iter().map(|c| c.0.len(space)).sum();
        let n_q = j.first().map_or(0, |r| r.len());
        if !j.is_empty() && j.len() != l {
            return Err(Error::Dimension {
                name: 'J',
                expected: l,
                found: j.len(),
            });
        }
        for (i, &(model, mu, torsion)) in contacts.iter().enumerate() {
            check_friction(i, model, mu, torsion, space)?;
        }
        self.begin(space, l, n_q)?;
        for &(model, mu, torsion) in contacts {
            self.push_contact(model, mu, torsion, false)?;
        }
        for (name, rows, m, cols) in [('G', g, &mut self.g, l), ('J', j, &mut self.j, n_q)] {
            for (r, row) in rows.iter().enumerate() {
                if row.len() != cols {
                    return Err(Error::Dimension {
                        name,
                        expected: cols,
                        found: row.len(),
                    });
                }
                if let Some(c) = row.iter().position(|x| !x.is_finite()) {
                    return Err(Error::NonFinite {
                        place: Place::Matrix {
                            name,
                            row: r,
                            col: c,
                        },
                        field: crate::error::Field::Entry,
                    });
                }
                if let Some(c) = row.iter().position(|x| x.abs() > limit_r) {
                    return Err(Error::TooLarge {
                        place: Place::Matrix {
                            name,
                            row: r,
                            col: c,
                        },
                        field: crate::error::Field::Entry,
                        limit,
                    });
                }
                crate::mat::copy_into(m.row_mut(r), row);
            }
        }
        Ok(())
    }

    /// [`Error::EmptyGrasp`] when the system has no contacts (nothing to
    /// analyse or solve for).
    pub fn require_contacts(&self) -> Result<(), Error> {
        if self.blocks.is_empty() {
            return Err(Error::EmptyGrasp);
        }
        Ok(())
    }

    /// Copies `other` (a system of any capacity and any scalar: every value
    /// rounded to nearest in `R`, exact when the scalars are the same or
    /// `f32` goes into `f64`) into this one; more contacts, joints or
    /// entries than this one holds is [`Error::Capacity`].
    pub fn copy_from<const C2: usize, const N2: usize, S: Real>(
        &mut self,
        other: &System<C2, N2, S>,
    ) -> Result<(), Error> {
        let r = |x: S| R::from_f64(x.to_f64());
        self.begin(other.space, other.l(), other.n_q())?;
        for b in other.blocks() {
            self.push_contact(b.model, r(b.mu), r(b.torsion), b.tangent_defaulted)?;
        }
        self.g.convert_from(&other.g)?;
        self.j.convert_from(&other.j)?;
        self.set_units(
            r(other.characteristic_length()),
            other.prismatic.iter().copied(),
        )
    }

    /// Records the units of the geometry: the characteristic length (a
    /// positive finite length; anything else is taken as 1) and, per
    /// column of J, whether the joint is prismatic.
    pub(crate) fn set_units(
        &mut self,
        length: R,
        prismatic: impl Iterator<Item = bool>,
    ) -> Result<(), Error> {
        self.length = if length.is_finite() && length > R::ZERO {
            length
        } else {
            R::ONE
        };
        self.prismatic.clear();
        for p in prismatic {
            self.prismatic.push(p).map_err(|_| Error::Capacity {
                item: Item::MatrixEntries,
                needed: N + 1,
                capacity: N,
            })?;
        }
        Ok(())
    }

    /// The grasp's characteristic length: for a system built from geometry,
    /// the largest distance of a contact point or a revolute joint's origin
    /// from the object origin (1 when that is 0); for explicit matrices, 1
    /// (they are analysed in the units they are written in). The subspace
    /// analysis measures lengths in this unit before it decides ranks
    /// ([`crate::subspace::analyze`], "Units").
    pub fn characteristic_length(&self) -> R {
        if self.length > R::ZERO {
            self.length
        } else {
            R::ONE
        }
    }

    /// The factor that measures lengths in units of the characteristic
    /// length L for the rank decisions: 1 when L lies in [2^-4, 2^4)
    /// ([`UNITS_BAND`]: the lengths are used as given), else the power of 2
    /// f with L f in [1/2, 1) (exact, so scaling by it loses nothing).
    pub fn length_factor(&self) -> R {
        let length = self.characteristic_length();
        match crate::mat::pow2_into(length, UNITS_BAND) {
            Some(_) => crate::mat::pow2_into(length, (0, 0)).unwrap_or(R::ONE),
            None => R::ONE,
        }
    }

    /// Whether wrench row `a` of G is a moment row (rows 3..6 spatial, row 2
    /// planar): its entries are lengths.
    pub fn is_moment_row(&self, a: usize) -> bool {
        match self.space {
            Space::Spatial => (3..6).contains(&a),
            Space::Planar => a == 2,
        }
    }

    /// Whether column q of J is a prismatic joint (false for explicit
    /// matrices and out of range).
    pub fn joint_is_prismatic(&self, q: usize) -> bool {
        self.prismatic.get(q).copied().unwrap_or(false)
    }

    /// n_nu.
    pub fn n_nu(&self) -> usize {
        self.space.n_nu()
    }
    /// n_c.
    pub fn n_c(&self) -> usize {
        self.blocks.len()
    }
    /// l.
    pub fn l(&self) -> usize {
        self.g.cols()
    }
    /// n_q.
    pub fn n_q(&self) -> usize {
        self.j.cols()
    }
    /// The contact blocks, in order.
    pub fn blocks(&self) -> &[ContactBlock<R>] {
        &self.blocks
    }
    /// The contact blocks, mutable: sweeps may change mu and torsion in place
    /// (values are re-checked by the analyses that use them).
    pub fn blocks_mut(&mut self) -> &mut [ContactBlock<R>] {
        &mut self.blocks
    }

    /// G_n (28.33): the normal-force column of every contact, as if every
    /// contact were PwoF (n_nu x n_c).
    pub fn normal_grasp_matrix<const M: usize>(&self, out: &mut Mat<M, R>) -> Result<(), Error> {
        out.reshape(self.n_nu(), self.n_c())?;
        for (i, b) in self.blocks.iter().enumerate() {
            for a in 0..self.n_nu() {
                out.set(a, i, self.g.get(a, b.offset));
            }
        }
        Ok(())
    }
}
