//! Contact frames {C}_i = (n_i, t_i, o_i) and the validation of the vectors
//! that define them (section 28.3, Fig. 28.2).

use nalgebra::{Matrix3, Vector3};

use crate::config::Settings;
use crate::error::{Error, Field, Place};
use crate::linalg::real::Real;

/// Which space a grasp lives in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Space {
    /// n_nu = 6: twists and wrenches (fx, fy, fz, mx, my, mz).
    Spatial,
    /// n_nu = 3: twists and wrenches (fx, fy, mz); all vectors have z = 0.
    Planar,
}

impl Space {
    /// Number of object degrees of freedom n_nu.
    pub const fn n_nu(self) -> usize {
        match self {
            Space::Spatial => 6,
            Space::Planar => 3,
        }
    }
}

/// A contact frame: the orthonormal matrix R_i = [n_i t_i o_i] of (28.4),
/// columns expressed in {N}, with o_i = n_i x t_i.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame<R: Real = f64> {
    /// R_i, columns n, t, o.
    pub r: Matrix3<R>,
    /// True when t_i was not given and the default of [`default_tangent`] was used.
    pub tangent_defaulted: bool,
}

impl<R: Real> Frame<R> {
    /// The normal n_i.
    pub fn normal(&self) -> Vector3<R> {
        self.r.column(0).into_owned()
    }
    /// The tangent t_i.
    pub fn tangent(&self) -> Vector3<R> {
        self.r.column(1).into_owned()
    }
    /// The second tangent o_i = n_i x t_i.
    pub fn other(&self) -> Vector3<R> {
        self.r.column(2).into_owned()
    }
}

/// Checks every component is finite.
pub fn check_finite<R: Real>(v: &[R; 3], place: Place, field: Field) -> Result<(), Error> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(Error::NonFinite { place, field })
    }
}

/// Checks a direction is finite, non-zero and unit to within `settings.unit_tol`.
pub fn check_unit<R: Real>(
    v: &[R; 3],
    place: Place,
    field: Field,
    settings: &Settings,
) -> Result<Vector3<R>, Error> {
    check_finite(v, place, field)?;
    let u = Vector3::new(v[0], v[1], v[2]);
    let norm = norm(&u);
    if norm == R::ZERO {
        return Err(Error::ZeroVector { place, field });
    }
    if (norm - R::ONE).abs() > R::from_f64(settings.unit_tol) {
        let norm = norm.to_f64();
        return Err(Error::NotUnit { place, field, norm });
    }
    Ok(u)
}

/// The default tangent for a spatial contact given only its normal n:
/// t = (e_k x n) / |e_k x n|, where e_k is the coordinate axis along which n
/// has its smallest absolute component (the first such axis on ties).
///
/// For normals in the xy-plane this is e_z x n, the convention of Example 1
/// (28.48): n = (-cos, -sin, 0) gives t = (sin, -cos, 0).
pub fn default_tangent<R: Real>(n: &Vector3<R>) -> Vector3<R> {
    let a = [n.x.abs(), n.y.abs(), n.z.abs()];
    let e = if a[0] <= a[1] && a[0] <= a[2] {
        Vector3::x()
    } else if a[1] <= a[2] {
        Vector3::y()
    } else {
        Vector3::z()
    };
    let t = e.cross(n);
    let norm = norm(&t);
    // |e_k x n| >= sqrt(2/3) for a unit n, since |n_k| <= 1/sqrt(3).
    if norm > R::ZERO {
        t / norm
    } else {
        Vector3::y()
    }
}

/// |v|: the square root of v . v, as nalgebra's `norm` computes it for real
/// scalars (the same sum in the same order, so the `f64` value is its).
pub fn norm<R: Real>(v: &Vector3<R>) -> R {
    v.dot(v).sqrt()
}

/// Builds the frame R_i of contact `index` from its normal and optional tangent.
///
/// Spatial: o = n x t. Planar: n and t must lie in the xy-plane, the default
/// tangent is n rotated by +90 degrees about z, and o = n x t is +z or -z.
pub fn contact_frame<R: Real>(
    index: usize,
    space: Space,
    normal: &[R; 3],
    tangent: Option<&[R; 3]>,
    settings: &Settings,
) -> Result<Frame<R>, Error> {
    let place = Place::Contact(index);
    let n = check_unit(normal, place, Field::Normal, settings)?;
    if space == Space::Planar && n.z != R::ZERO {
        return Err(Error::NotInPlane {
            place,
            field: Field::Normal,
        });
    }
    let (t, defaulted) = match tangent {
        Some(t) => {
            let t = check_unit(t, place, Field::Tangent, settings)?;
            if space == Space::Planar && t.z != R::ZERO {
                return Err(Error::NotInPlane {
                    place,
                    field: Field::Tangent,
                });
            }
            let dot = n.dot(&t).abs();
            if dot > R::from_f64(settings.orthogonality_tol) {
                return Err(Error::NotOrthogonal {
                    contact: index,
                    dot: dot.to_f64(),
                });
            }
            (t, false)
        }
        None => match space {
            Space::Spatial => (default_tangent(&n), true),
            Space::Planar => (Vector3::new(-n.y, n.x, R::ZERO), true),
        },
    };
    let o = n.cross(&t);
    Ok(Frame {
        r: Matrix3::from_columns(&[n, t, o]),
        tangent_defaulted: defaulted,
    })
}

/// The cross-product matrix S(r), with S(r) x = r x x (28.3).
pub fn skew<R: Real>(r: &Vector3<R>) -> Matrix3<R> {
    let z = R::ZERO;
    Matrix3::new(z, -r.z, r.y, r.z, z, -r.x, -r.y, r.x, z)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn example_1_default_tangent() {
        // n_1 = (0.8, 0.6, 0) (cos = -0.8, sin = -0.6): t_1 = (sin, -cos, 0) = (-0.6, 0.8, 0).
        let f = contact_frame(
            0,
            Space::Spatial,
            &[0.8, 0.6, 0.0],
            None,
            &Settings::DEFAULT,
        )
        .unwrap();
        assert!((f.tangent() - Vector3::new(-0.6, 0.8, 0.0)).norm() < 1e-15);
        assert!((f.other() - Vector3::z()).norm() < 1e-15);
        assert!(f.tangent_defaulted);
    }

    #[test]
    fn default_tangent_is_orthonormal_for_axis_normals() {
        for n in [
            Vector3::x(),
            Vector3::y(),
            Vector3::z(),
            -Vector3::x(),
            -Vector3::z(),
        ] {
            let t = default_tangent::<f64>(&n);
            assert!(n.dot(&t).abs() < 1e-15);
            assert!((t.norm() - 1.0).abs() < 1e-15);
        }
    }

    #[test]
    fn planar_default_is_plus_90() {
        let f = contact_frame(
            0,
            Space::Planar,
            &[-0.8, 0.6, 0.0],
            None,
            &Settings::DEFAULT,
        )
        .unwrap();
        assert!((f.tangent() - Vector3::new(-0.6, -0.8, 0.0)).norm() < 1e-15);
    }

    #[test]
    fn rejects_bad_vectors() {
        let s = Settings::DEFAULT;
        assert!(matches!(
            contact_frame(2, Space::Spatial, &[0.0, 0.0, 0.0], None, &s),
            Err(Error::ZeroVector {
                place: Place::Contact(2),
                field: Field::Normal
            })
        ));
        assert!(matches!(
            contact_frame(0, Space::Spatial, &[1.1, 0.0, 0.0], None, &s),
            Err(Error::NotUnit { .. })
        ));
        assert!(matches!(
            contact_frame(0, Space::Spatial, &[f64::NAN, 0.0, 0.0], None, &s),
            Err(Error::NonFinite { .. })
        ));
        assert!(matches!(
            contact_frame(
                1,
                Space::Spatial,
                &[1.0, 0.0, 0.0],
                Some(&[0.6, 0.8, 0.0]),
                &s
            ),
            Err(Error::NotOrthogonal { contact: 1, .. })
        ));
        assert!(matches!(
            contact_frame(0, Space::Planar, &[0.0, 0.0, 1.0], None, &s),
            Err(Error::NotInPlane { .. })
        ));
    }
}
