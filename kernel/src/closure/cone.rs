//! Linearised friction cones (section 28.5.2): generator matrices S_i
//! (28.43, 28.44), face normals F_i with F_i lambda_i >= 0 (28.45), the exact
//! planar cone (28.47), the composite F (28.46) and e, E.
//!
//! Conventions, for lambda_i in the contact frame
//! (f_n, f_t, f_o[, m_n]):
//! - HF generators s_k = (1, mu cos(2 pi k / n_g), mu sin(2 pi k / n_g)),
//!   k = 1..n_g; circumscribed cones use mu / cos(pi / n_g).
//! - HF face k is s_k x s_(k+1), oriented so that F_i (1, 0, 0) > 0, unit length.
//! - SF: the HF generators with m_n = 0 plus (1, 0, 0, +b upsilon) and
//!   (1, 0, 0, -b upsilon). Its 2 n_g faces pass through (s_k, s_(k+1), apex+)
//!   and (s_k, s_(k+1), apex-); each row is the inward normal scaled so that
//!   its force part has unit length (the HF face k), so a pure force has the
//!   same slack as in the HF cone. With upsilon = 0 (or mu = 0) the bipyramid
//!   collapses and the cone has no interior in R^4: its faces are the n_g HF
//!   faces (with m_n coefficient 0) and two rows bounding the torsion,
//!   (1, 0, 0, -+1 / (b upsilon)), or +-(0, 0, 0, 1) when upsilon = 0.
//! - mu = 0: the HF faces are (0, -cos(theta_k), -sin(theta_k)), forcing
//!   f_t = f_o = 0 (the limit of the faces as mu -> 0).
//! - PwoF: F_i = \[1\]. Planar HF: the exact cone (28.47),
//!   F_i = (1 / sqrt(1 + mu^2)) [[mu, 1], [mu, -1]], generators (1, +-mu).

use core::f64::consts::PI;

use crate::contact::{ContactModel, check_coefficients};
use crate::error::{Error, Item};
use crate::frame::Space;
use crate::linalg::real::Real;
use crate::mat::Mat;
use crate::system::{ContactBlock, System};

/// Largest n_g accepted.
pub const MAX_GENERATORS: usize = 64;

/// How the Coulomb cone is linearised.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Approximation {
    /// Generators on the Coulomb cone: the polyhedral cone lies inside it (28.43).
    #[default]
    Inscribed,
    /// Generators scaled by 1 / cos(pi / n_g): the faces touch the Coulomb cone.
    Circumscribed,
}

/// Friction-cone linearisation settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConeSettings {
    /// n_g, generators per HF cone (3..=MAX_GENERATORS; default 8).
    pub generators: usize,
    /// Inscribed (default) or circumscribed.
    pub approximation: Approximation,
    /// b, the characteristic length of the SF torsion terms (default 1.0).
    pub characteristic_length: f64,
}

impl Default for ConeSettings {
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl ConeSettings {
    /// n_g = 8, inscribed, b = 1.
    pub const DEFAULT: ConeSettings = ConeSettings {
        generators: 8,
        approximation: Approximation::Inscribed,
        characteristic_length: 1.0,
    };

    /// Checks n_g and b.
    pub fn validate(&self) -> Result<(), Error> {
        if self.generators < 3 {
            return Err(Error::BadSetting {
                name: "cone.generators",
            });
        }
        if self.generators > MAX_GENERATORS {
            return Err(Error::Capacity {
                item: Item::ConeGenerators,
                needed: self.generators,
                capacity: MAX_GENERATORS,
            });
        }
        let b = self.characteristic_length;
        if !(b.is_finite() && b > 0.0) {
            return Err(Error::BadSetting {
                name: "cone.characteristic_length",
            });
        }
        Ok(())
    }

    /// The tangential radius used for the generators: mu, or mu / cos(pi / n_g),
    /// with cos(pi / n_g) taken from `angles` when they are for this n_g
    /// (the same value, computed once per program). Positive exactly when
    /// mu is (cos(pi / n_g) > 0 for n_g >= 3).
    fn radius<R: Real>(&self, mu: R, angles: Option<&FaceAngles<R>>) -> R {
        match self.approximation {
            Approximation::Inscribed => mu,
            // Clamped: mu near R::MAX would overflow to an infinite radius.
            Approximation::Circumscribed => {
                let cos_half = match angles {
                    Some(a) if a.n_g == self.generators => a.cos_half,
                    _ => R::sin_cos(PI / self.generators as f64).1,
                };
                (mu / cos_half).min(R::MAX)
            }
        }
    }

    /// b in the scalar `R`.
    fn b<R: Real>(&self) -> R {
        R::from_f64(self.characteristic_length)
    }
}

/// Number of generators of contact i's linearised cone.
pub fn generator_count(model: ContactModel, space: Space, cone: &ConeSettings) -> usize {
    match (model, space) {
        (ContactModel::PwoF, _) => 1,
        (_, Space::Planar) => 2,
        (ContactModel::HF, Space::Spatial) => cone.generators,
        (ContactModel::SF, Space::Spatial) => cone.generators + 2,
    }
}

/// Number of face rows of contact i's F_i: 1 (PwoF), 2 (planar), n_g (HF),
/// 2 n_g (SF with mu > 0 and upsilon > 0), n_g + 2 (SF otherwise).
pub fn face_count<R: Real>(
    model: ContactModel,
    space: Space,
    mu: R,
    torsion: R,
    cone: &ConeSettings,
) -> usize {
    match (model, space) {
        (ContactModel::PwoF, _) => 1,
        (_, Space::Planar) => 2,
        (ContactModel::HF, Space::Spatial) => cone.generators,
        (ContactModel::SF, Space::Spatial) if bipyramid(mu, torsion_width(cone, torsion)) => {
            2 * cone.generators
        }
        (ContactModel::SF, Space::Spatial) => cone.generators + 2,
    }
}

/// b upsilon, the half-width of an SF cone's torsion interval at unit normal
/// force, or 0 when its reciprocal overflows (a denormal torsion, which is
/// zero for every purpose of the cone and would make the facet rows
/// infinite).
fn torsion_width<R: Real>(cone: &ConeSettings, torsion: R) -> R {
    let bt = cone.b::<R>() * torsion;
    if (R::ONE / bt).is_finite() {
        bt
    } else {
        R::ZERO
    }
}

/// The SF cone is the 2 n_g-facet bipyramid when both the friction polygon
/// (radius r, positive exactly when mu is) and the torsion interval
/// (half-width bt) have width. The one predicate [`face_count`] and the face
/// writer share, so the rows counted are the rows written.
fn bipyramid<R: Real>(mu: R, bt: R) -> bool {
    mu > R::ZERO && bt > R::ZERO
}

/// HF generator k (0-based, angle 2 pi (k + 1) / n_g) with tangential radius `r`.
fn hf_generator<R: Real>(k: usize, r: R, n_g: usize) -> [R; 3] {
    let a = 2.0 * PI * (k.checked_rem(n_g).unwrap_or(0) + 1) as f64 / n_g as f64;
    let (sin, cos) = R::sin_cos(a);
    [R::ONE, r * cos, r * sin]
}

/// The directions of the HF faces of an n_g-generator cone, shared by every
/// contact with that n_g: cos(pi / n_g) and, per face k, the cosine and sine
/// of its mid angle theta_k = 2 pi (k + 1) / n_g + pi / n_g. Computing them
/// once per program instead of once per face row keeps the trigonometry out
/// of the LP set-up (LP2 writes every face twice: as a row and to verify).
#[derive(Debug, Clone, Copy)]
pub struct FaceAngles<R: Real = f64> {
    n_g: usize,
    cos_half: R,
    dirs: [[R; 2]; MAX_GENERATORS],
}

impl<R: Real> FaceAngles<R> {
    /// No angles yet (n_g = 0); [`FaceAngles::new`] fills them.
    pub const EMPTY: FaceAngles<R> = FaceAngles {
        n_g: 0,
        // Set with n_g by `set` (n_g >= 3 once a cone is valid); zero here so
        // an empty workspace is all-zero bytes.
        cos_half: R::ZERO,
        dirs: [[R::ZERO; 2]; MAX_GENERATORS],
    };

    /// The angles of n_g faces (n_g above [`MAX_GENERATORS`] is clamped;
    /// [`ConeSettings::validate`] rejects it first).
    pub fn new(n_g: usize) -> Self {
        let mut a = Self::EMPTY;
        a.set(n_g);
        a
    }

    /// Recomputes the angles for `n_g` unless they are already for it.
    pub fn set(&mut self, n_g: usize) {
        let n_g = n_g.min(MAX_GENERATORS);
        if self.n_g == n_g {
            return;
        }
        let half = PI / n_g as f64;
        self.n_g = n_g;
        self.cos_half = R::sin_cos(half).1;
        for (k, d) in self.dirs.iter_mut().take(n_g).enumerate() {
            let (sin, cos) = R::sin_cos(2.0 * half * (k + 1) as f64 + half);
            *d = [cos, sin];
        }
    }

    /// n_g.
    pub fn generators(&self) -> usize {
        self.n_g
    }
}

/// The HF faces of radius `r`: face k is the plane through s_k and
/// s_(k+1), oriented inward, unit length: (r cos(pi / n_g), -cos(theta_k),
/// -sin(theta_k)) normalised, theta_k the mid angle of the two generators.
/// This is s_k x s_(k+1) scaled (both generators satisfy it:
/// r cos(pi / n_g) - r cos(theta_k - angle of s_k) = 0), and stays right at
/// r = 0 (mu = 0), where the cross product vanishes: the rows
/// (0, -cos, -sin) then force the tangential force to zero. All faces have
/// the same norm, computed once.
fn hf_faces<R: Real>(r: R, angles: &FaceAngles<R>) -> impl Iterator<Item = [R; 3]> + '_ {
    let c0 = r * angles.cos_half;
    // hypot, not sqrt(c0^2 + 1): c0^2 overflows for mu above ~1e154, which
    // would turn every face into zeros (and the cone into a lie).
    let n = c0.hypot(R::ONE);
    angles
        .dirs
        .iter()
        .take(angles.n_g)
        .map(move |&[c, s]| [c0 / n, -c / n, -s / n])
}

/// The generator matrix S_i (l_i x n_gen, one generator per column) of a
/// contact (28.43, 28.44; PwoF: \[1\]; planar HF: (1, +-mu)).
pub fn generators<const N: usize, R: Real>(
    index: usize,
    model: ContactModel,
    space: Space,
    mu: R,
    torsion: R,
    cone: &ConeSettings,
    out: &mut Mat<N, R>,
) -> Result<(), Error> {
    cone.validate()?;
    check_coefficients(index, mu, torsion)?;
    let l = model.len(space);
    let n = generator_count(model, space, cone);
    out.reshape(l, n)?;
    match (model, space) {
        (ContactModel::PwoF, _) => out.set(0, 0, R::ONE),
        (_, Space::Planar) => {
            for (k, s) in [R::ONE, -R::ONE].into_iter().enumerate() {
                out.set(0, k, R::ONE);
                out.set(1, k, s * mu);
            }
        }
        (_, Space::Spatial) => {
            let r = cone.radius(mu, None);
            for k in 0..cone.generators {
                for (a, &v) in hf_generator(k, r, cone.generators).iter().enumerate() {
                    out.set(a, k, v);
                }
            }
            if model == ContactModel::SF {
                let bt = cone.b::<R>() * torsion;
                for (k, s) in [R::ONE, -R::ONE].into_iter().enumerate() {
                    out.set(0, cone.generators + k, R::ONE);
                    out.set(3, cone.generators + k, s * bt);
                }
            }
        }
    }
    Ok(())
}

/// What one contact's linearised cone depends on.
#[derive(Debug, Clone, Copy)]
struct ContactCone<R: Real> {
    model: ContactModel,
    space: Space,
    mu: R,
    torsion: R,
}

/// Writes the face rows F_i of one contact into `out` at (`row0`, `col0`);
/// returns the number of rows written. `out` must already have the shape.
fn write_faces<const N: usize, R: Real>(
    c: &ContactCone<R>,
    cone: &ConeSettings,
    angles: &FaceAngles<R>,
    out: &mut Mat<N, R>,
    (row0, col0): (usize, usize),
) -> usize {
    let ContactCone {
        model,
        space,
        mu,
        torsion,
    } = *c;
    match (model, space) {
        (ContactModel::PwoF, _) => {
            out.set(row0, col0, R::ONE);
            1
        }
        (_, Space::Planar) => {
            // hypot: 1 + mu^2 overflows for mu above ~1e154.
            let s = R::ONE / R::ONE.hypot(mu);
            for (k, sign) in [R::ONE, -R::ONE].into_iter().enumerate() {
                out.set(row0 + k, col0, s * mu);
                out.set(row0 + k, col0 + 1, sign * s);
            }
            2
        }
        (_, Space::Spatial) => {
            let n_g = cone.generators;
            let r = cone.radius(mu, Some(angles));
            let bt = torsion_width(cone, torsion);
            let sf = model == ContactModel::SF;
            // The bipyramid's 2 n_g facets exist when both the friction
            // polygon and the torsion interval have width.
            let bipyramid = sf && bipyramid(mu, bt);
            let sets = if bipyramid { 2 } else { 1 };
            for set in 0..sets {
                for (k, h) in hf_faces(r, angles).enumerate() {
                    let row = row0 + set * n_g + k;
                    for (a, &v) in h.iter().enumerate() {
                        out.set(row, col0 + a, v);
                    }
                    if bipyramid {
                        // Through apex+ = (1, 0, 0, +bt): h_1 + w_4 bt = 0, and
                        // through apex- the opposite sign.
                        let w4 = if set == 0 { -h[0] / bt } else { h[0] / bt };
                        out.set(row, col0 + 3, w4);
                    }
                }
            }
            if !sf || bipyramid {
                return sets * n_g;
            }
            // Degenerate SF cones: the n_g rows above bound the tangential
            // force; two more rows bound the torsion, |m_n| <= bt f_n
            // (bt = 0: m_n = 0).
            for (k, sign) in [R::ONE, -R::ONE].into_iter().enumerate() {
                if bt > R::ZERO {
                    out.set(row0 + n_g + k, col0, R::ONE);
                    out.set(row0 + n_g + k, col0 + 3, -sign / bt);
                } else {
                    out.set(row0 + n_g + k, col0 + 3, sign);
                }
            }
            n_g + 2
        }
    }
}

/// The face-normal matrix F_i (n_faces x l_i) of one contact (28.45, 28.47).
pub fn faces<const N: usize, R: Real>(
    index: usize,
    model: ContactModel,
    space: Space,
    mu: R,
    torsion: R,
    cone: &ConeSettings,
    out: &mut Mat<N, R>,
) -> Result<(), Error> {
    cone.validate()?;
    check_coefficients(index, mu, torsion)?;
    let angles = FaceAngles::new(cone.generators);
    out.reshape(
        face_count(model, space, mu, torsion, cone),
        model.len(space),
    )?;
    let c = ContactCone {
        model,
        space,
        mu,
        torsion,
    };
    write_faces(&c, cone, &angles, out, (0, 0));
    Ok(())
}

/// Every contact's face rows F_i in order (28.45, 28.46), one row per face
/// with its first l_i entries used, `out` reshaped to (faces x 4); `cone`
/// must be valid and `angles` computed for its n_g. Read back with
/// [`table_rows`].
pub(crate) fn face_table<const C: usize, const N: usize, const M: usize, R: Real>(
    sys: &System<C, N, R>,
    cone: &ConeSettings,
    angles: &FaceAngles<R>,
    out: &mut Mat<M, R>,
) -> Result<(), Error> {
    for (i, b) in sys.blocks().iter().enumerate() {
        check_coefficients(i, b.mu, b.torsion)?;
    }
    let rows = friction_rows(sys, cone);
    if rows.saturating_mul(4) > M {
        return Err(Error::Capacity {
            item: Item::ConeFaces,
            needed: rows,
            capacity: M / 4,
        });
    }
    out.reshape(rows, TABLE_COLS)?;
    let mut row = 0;
    for b in sys.blocks() {
        let c = ContactCone {
            model: b.model,
            space: sys.space,
            mu: b.mu,
            torsion: b.torsion,
        };
        row += write_faces(&c, cone, angles, out, (row, 0));
    }
    Ok(())
}

/// Entries per row of a [`face_table`] (the largest l_i).
pub(crate) const TABLE_COLS: usize = 4;

/// The contacts of a [`face_table`] of the same `sys` and `cone`: each
/// contact's block and its face rows, [`TABLE_COLS`] entries each (the
/// first l_i used), in order.
pub(crate) fn table_blocks<'a, const C: usize, const N: usize, const M: usize, R: Real>(
    sys: &'a System<C, N, R>,
    cone: &'a ConeSettings,
    table: &'a Mat<M, R>,
) -> impl Iterator<Item = (&'a ContactBlock<R>, &'a [R])> + 'a {
    let mut first = 0;
    sys.blocks().iter().map(move |b| {
        let n = face_count(b.model, sys.space, b.mu, b.torsion, cone);
        let rows = table
            .as_slice()
            .get(first * TABLE_COLS..(first + n) * TABLE_COLS)
            .unwrap_or(&[]);
        first += n;
        (b, rows)
    })
}

/// The rows of a [`face_table`] of the same `sys` and `cone`: (the contact's
/// first column in lambda, the face row's l_i entries).
pub(crate) fn table_rows<'a, const C: usize, const N: usize, const M: usize, R: Real>(
    sys: &'a System<C, N, R>,
    cone: &'a ConeSettings,
    table: &'a Mat<M, R>,
) -> impl Iterator<Item = (usize, &'a [R])> + 'a {
    table_blocks(sys, cone, table).flat_map(|(b, rows)| {
        rows.chunks_exact(TABLE_COLS)
            .map(move |r| (b.offset, r.get(..b.len).unwrap_or(&[])))
    })
}

/// Rows of the composite F = Blockdiag(F_1, ..., F_nc) (28.46) for `sys`.
pub fn friction_rows<const C: usize, const N: usize, R: Real>(
    sys: &System<C, N, R>,
    cone: &ConeSettings,
) -> usize {
    sys.blocks()
        .iter()
        .map(|b| face_count(b.model, sys.space, b.mu, b.torsion, cone))
        .sum()
}

/// The composite F = Blockdiag(F_1, ..., F_nc) (28.46), m x l.
pub fn friction_constraints<const C: usize, const N: usize, const M: usize, R: Real>(
    sys: &System<C, N, R>,
    cone: &ConeSettings,
    out: &mut Mat<M, R>,
) -> Result<(), Error> {
    cone.validate()?;
    for (i, b) in sys.blocks().iter().enumerate() {
        check_coefficients(i, b.mu, b.torsion)?;
    }
    out.reshape(friction_rows(sys, cone), sys.l())?;
    let angles = FaceAngles::new(cone.generators);
    let mut row = 0;
    for b in sys.blocks() {
        let c = ContactCone {
            model: b.model,
            space: sys.space,
            mu: b.mu,
            torsion: b.torsion,
        };
        row += write_faces(&c, cone, &angles, out, (row, b.offset));
    }
    Ok(())
}

/// e = [e_1, ..., e_nc] in R^l: e_i is the first row of H_i, so e lambda is
/// the sum of the normal force components (LP2, LP3). Written into `out[..l]`.
pub fn normal_selector<const C: usize, const N: usize, R: Real>(
    sys: &System<C, N, R>,
    out: &mut [R],
) -> Result<(), Error> {
    if out.len() < sys.l() {
        return Err(Error::Dimension {
            name: 'e',
            expected: sys.l(),
            found: out.len(),
        });
    }
    out.iter_mut().for_each(|x| *x = R::ZERO);
    for b in sys.blocks() {
        if let Some(x) = out.get_mut(b.offset) {
            *x = R::ONE;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::{Field, Place};

    #[test]
    fn planar_cone_is_exact_28_47() {
        let mut f = Mat::<4>::new();
        faces(
            0,
            ContactModel::HF,
            Space::Planar,
            0.75,
            0.0,
            &ConeSettings::DEFAULT,
            &mut f,
        )
        .unwrap();
        // (1, +-mu) lie on the two faces; (1, 0) is strictly inside.
        for (fnn, ft) in [(1.0, 0.75), (1.0, -0.75)] {
            let r0 = f.get(0, 0) * fnn + f.get(0, 1) * ft;
            let r1 = f.get(1, 0) * fnn + f.get(1, 1) * ft;
            assert!(r0.min(r1).abs() < 1e-15 && r0.max(r1) > 0.0);
        }
        assert!((f.get(0, 0) - 0.6).abs() < 1e-15 && (f.get(0, 1) - 0.8).abs() < 1e-15);
    }

    #[test]
    fn bad_cone_settings() {
        let mut f = Mat::<64>::new();
        let mut c = ConeSettings::DEFAULT;
        c.generators = 2;
        assert!(faces(0, ContactModel::HF, Space::Spatial, 1.0, 0.0, &c, &mut f).is_err());
        c.generators = 8;
        assert!(matches!(
            faces(3, ContactModel::HF, Space::Spatial, -1.0, 0.0, &c, &mut f),
            Err(Error::Negative {
                place: Place::Contact(3),
                field: Field::Mu
            })
        ));
    }

    #[test]
    fn faces_are_normalised_generator_cross_products() {
        let mut f = Mat::<64>::new();
        let c = ConeSettings::DEFAULT;
        // The HF face through s_k and s_(k+1) is their cross product,
        // normalised (an independent formula for the same plane).
        faces(0, ContactModel::HF, Space::Spatial, 0.7, 0.0, &c, &mut f).unwrap();
        for k in 0..8 {
            let (s0, s1) = (hf_generator(k, 0.7, 8), hf_generator(k + 1, 0.7, 8));
            let x = [
                s0[1] * s1[2] - s0[2] * s1[1],
                s0[2] * s1[0] - s0[0] * s1[2],
                s0[0] * s1[1] - s0[1] * s1[0],
            ];
            let n = libm::sqrt(x.iter().map(|v| v * v).sum::<f64>());
            for (a, v) in x.iter().enumerate() {
                assert!((f.get(k, a) - v / n).abs() < 1e-14, "face {k} entry {a}");
            }
        }
    }
}
