//! Nguyen's graphical test for planar form closure (Fig. 28.9), implemented
//! from the geometry alone (points and normals, no linear program), as an
//! independent check of LP1 and LP2 in the plane.
//!
//! # Four frictionless contacts
//!
//! Partition the four contact normals into two pairs. For a pair (a, b) whose
//! normals are not parallel, the lines of action `c_a + s n_a` and
//! `c_b + t n_b` meet at the *vertex* V of the cone C = cone(n_a, n_b) placed
//! at V. The grasp has form closure iff, for a pairing, C1 and C2 "see each
//! other" (the open segment V1 V2 lies in the interior of both cones:
//! `V2 - V1` in int C1 and `V1 - V2` in int C2) or -C1 and -C2 do.
//!
//! Why (and why one pairing decides): positive intensities of the pair (a, b)
//! add up to a force through V1 in int C1; those of (c, d) to a force through
//! V2 in int C2; the two balance (a zero object wrench, (28.34)) iff they are
//! opposite and both on the line V1 V2. So a pairing that sees gives a
//! lambda > 0 in N(G_n); and when the four lines are neither concurrent nor
//! all parallel, rank(G_n) = 3 (a rank-2 wrench plane is either all lines
//! through one point or all forces parallel), so that lambda means form
//! closure. Conversely a lambda > 0 in N(G_n) makes *every* pairing with
//! non-parallel pairs see. Concurrent lines give V1 = V2 (rank 2: not closed).
//! Pairings with a parallel pair have no finite vertex and are skipped; if
//! the grasp is form closed some pairing has no parallel pair (four
//! directions positively spanning the plane contain at most two parallel
//! pairs, and then the crossed pairing has none).
//!
//! # Two friction cones
//!
//! With two hard-finger contacts the four normals are replaced by the four
//! edges of the two (exact, planar) friction cones, `n_i +- mu_i t_i`
//! (28.47), t_i the normal turned +90 degrees; the same test then decides
//! frictional form closure (end of section 28.5.2). The pairing of a cone's
//! own two edges has its vertex at the contact point, which is the classical
//! two-finger test: the segment c_1 c_2 lies inside both cones (or both
//! negated cones).
//!
//! # Margin
//!
//! For a pairing and orientation, write the unit direction `u = (V2 - V1) /
//! |V2 - V1|` as `alpha n_a + beta n_b` and `-u = gamma n_c + delta n_d`; the
//! margin of that pairing is `min(alpha, beta, gamma, delta)` (with `u`
//! replaced by `-u` for the negated cones). The verdict's margin is the
//! largest over pairings and orientations: closed iff it exceeds
//! [`NguyenSettings::interior_tol`]. It is a dimensionless, crude distance
//! from the boundary, not LP1's d*.

use crate::config::Settings;
use crate::error::{Error, Field, Place};
use crate::frame::check_unit;
use crate::linalg::real::Real;

/// Geometric tolerances of Nguyen's test, given in `f64` whatever the
/// scalar of the points and normals and rounded to it where they are used.
///
/// [`NguyenSettings::DEFAULT`] is for `f64`; in `f32` start from
/// [`NguyenSettings::F32`] ([`NguyenSettings::for_scalar`]), whose
/// tolerances are the `f64` ones scaled by `eps_f32 / eps_f64` = 2^29 (the
/// table of [`crate::linalg::real`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NguyenSettings {
    /// Two unit normals count as parallel when `|n_a x n_b| <=` this
    /// (default 1e-12): their lines have no finite vertex.
    pub parallel_tol: f64,
    /// Two vertices coincide (all four lines concurrent) when
    /// `|V2 - V1| <= coincide_tol * (1 + |V1| + |V2|)` (default 1e-12).
    pub coincide_tol: f64,
    /// A direction is in the interior of a cone when both its coefficients
    /// exceed this (default 0).
    pub interior_tol: f64,
}

impl Default for NguyenSettings {
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl NguyenSettings {
    /// The documented defaults (for `f64`): `parallel_tol` and
    /// `coincide_tol` 1e-12 = 4503.6 eps_f64.
    pub const DEFAULT: NguyenSettings = NguyenSettings {
        parallel_tol: 1e-12,
        coincide_tol: 1e-12,
        interior_tol: 0.0,
    };

    /// The defaults for `f32`: the same multiples of the scalar's epsilon
    /// as [`NguyenSettings::DEFAULT`], 4503.6 eps_f32 = 5.37e-4 (1e-12
    /// times eps_f32 / eps_f64 = 2^29, exactly). A unit normal rounded to
    /// `f32` and a cross product formed in it are off by a few eps_f32
    /// (about 5e-7), which 1e-12 would not absorb: parallel normals would
    /// get a vertex at about 1e6 times the grasp's scale, and concurrent
    /// lines two vertices apart by rounding.
    pub const F32: NguyenSettings = NguyenSettings {
        parallel_tol: 1e-12 * EPS_RATIO,
        coincide_tol: 1e-12 * EPS_RATIO,
        interior_tol: 0.0,
    };

    /// The defaults for the scalar `R`: [`NguyenSettings::DEFAULT`] for
    /// `f64`, [`NguyenSettings::F32`] for `f32`.
    pub const fn for_scalar<R: Real>() -> NguyenSettings {
        if R::MANTISSA_DIGITS == f32::MANTISSA_DIGITS {
            Self::F32
        } else {
            Self::DEFAULT
        }
    }

    fn validate(&self) -> Result<(), Error> {
        let ok = |x: f64| x.is_finite() && (0.0..1.0).contains(&x);
        if !ok(self.parallel_tol) {
            return Err(Error::BadSetting {
                name: "parallel_tol",
            });
        }
        if !ok(self.coincide_tol) {
            return Err(Error::BadSetting {
                name: "coincide_tol",
            });
        }
        if !ok(self.interior_tol) {
            return Err(Error::BadSetting {
                name: "interior_tol",
            });
        }
        Ok(())
    }
}

/// The verdict of Nguyen's test.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Nguyen {
    /// Form closed (two cones: frictional form closed).
    pub closed: bool,
    /// The largest pairing margin (see the module documentation), computed
    /// in the scalar of the input and reported in `f64` (exactly); `-inf`
    /// when no pairing has a finite, distinct pair of vertices, the
    /// scalar's lowest finite value (`-R::MAX`) when the only finite
    /// vertices coincide (concurrent lines).
    pub margin: f64,
    /// The pairing that gave the margin, as `[a, b, c, d]` (pairs (a, b) and
    /// (c, d), 0-based); `None` with a margin of `-inf`.
    pub pairing: Option<[usize; 4]>,
}

/// eps_f32 / eps_f64 = 2^-23 / 2^-52 = 2^29, exactly.
const EPS_RATIO: f64 = (f32::EPSILON as f64) / f64::EPSILON;

type V2<R> = [R; 2];

#[inline]
fn cross<R: Real>(a: V2<R>, b: V2<R>) -> R {
    a[0] * b[1] - a[1] * b[0]
}

#[inline]
fn sub<R: Real>(a: V2<R>, b: V2<R>) -> V2<R> {
    [a[0] - b[0], a[1] - b[1]]
}

#[inline]
fn norm<R: Real>(a: V2<R>) -> R {
    a[0].hypot(a[1])
}

/// [`NguyenSettings`] in the scalar `R`.
#[derive(Clone, Copy)]
struct Tols<R> {
    parallel: R,
    coincide: R,
    interior: R,
}

impl<R: Real> Tols<R> {
    fn new(ns: &NguyenSettings) -> Self {
        Tols {
            parallel: R::from_f64(ns.parallel_tol),
            coincide: R::from_f64(ns.coincide_tol),
            interior: R::from_f64(ns.interior_tol),
        }
    }
}

/// The vertex of the pair: where `p_a + s n_a` meets `p_b + t n_b`.
fn vertex<R: Real>(pa: V2<R>, na: V2<R>, pb: V2<R>, nb: V2<R>, s: &Tols<R>) -> Option<V2<R>> {
    let den = cross(na, nb);
    if den.abs() <= s.parallel {
        return None;
    }
    // p_a + s n_a = p_b + t n_b  =>  s = ((p_b - p_a) x n_b) / (n_a x n_b).
    let k = cross(sub(pb, pa), nb) / den;
    Some([pa[0] + k * na[0], pa[1] + k * na[1]])
}

/// Coefficients (alpha, beta) with `u = alpha a + beta b` (a, b not parallel).
fn coefficients<R: Real>(u: V2<R>, a: V2<R>, b: V2<R>) -> (R, R) {
    let den = cross(a, b);
    (cross(u, b) / den, cross(a, u) / den)
}

/// Nguyen's test for four frictionless contacts in the plane: points `c_i`
/// and unit inward normals `n_i` (Fig. 28.9). Errors: a non-finite point,
/// a normal not unit to within `settings.unit_tol`, bad settings.
pub fn nguyen_four<R: Real>(
    points: &[[R; 2]; 4],
    normals: &[[R; 2]; 4],
    settings: &Settings,
    ns: &NguyenSettings,
) -> Result<Nguyen, Error> {
    settings.validate()?;
    ns.validate()?;
    for (i, (p, n)) in points.iter().zip(normals).enumerate() {
        if !(p[0].is_finite() && p[1].is_finite()) {
            return Err(Error::NonFinite {
                place: Place::Contact(i),
                field: Field::Point,
            });
        }
        check_unit(
            &[n[0], n[1], R::ZERO],
            Place::Contact(i),
            Field::Normal,
            settings,
        )?;
    }
    Ok(four(points, normals, &Tols::new(ns)))
}

/// The best pairing of four contacts: its margin and pairing, in `R`.
struct Best<R> {
    margin: R,
    pairing: Option<[usize; 4]>,
}

fn four<R: Real>(points: &[V2<R>; 4], normals: &[V2<R>; 4], ns: &Tols<R>) -> Nguyen {
    const PAIRINGS: [[usize; 4]; 3] = [[0, 1, 2, 3], [0, 2, 1, 3], [0, 3, 1, 2]];
    let mut best = Best {
        margin: R::NEG_INFINITY,
        pairing: None,
    };
    let get = |k: usize| -> (V2<R>, V2<R>) {
        (
            points.get(k).copied().unwrap_or([R::ZERO; 2]),
            normals.get(k).copied().unwrap_or([R::ZERO; 2]),
        )
    };
    for pairing in PAIRINGS {
        let [a, b, c, d] = pairing;
        let ((pa, na), (pb, nb), (pc, nc), (pd, nd)) = (get(a), get(b), get(c), get(d));
        let (Some(v1), Some(v2)) = (vertex(pa, na, pb, nb, ns), vertex(pc, nc, pd, nd, ns)) else {
            continue;
        };
        let w = sub(v2, v1);
        let len = norm(w);
        if len <= ns.coincide * (R::ONE + norm(v1) + norm(v2)) {
            // All four lines concurrent: rank(G_n) <= 2, never form closed.
            if best.margin == R::NEG_INFINITY {
                best.margin = -R::MAX;
                best.pairing = Some(pairing);
            }
            continue;
        }
        let u = [w[0] / len, w[1] / len];
        let mu = [-u[0], -u[1]];
        for (dir1, dir2) in [(u, mu), (mu, u)] {
            // dir1 in int C1 (at V1) and dir2 in int C2 (at V2).
            let (al, be) = coefficients(dir1, na, nb);
            let (ga, de) = coefficients(dir2, nc, nd);
            let margin = al.min(be).min(ga).min(de);
            if margin > best.margin {
                best.margin = margin;
                best.pairing = Some(pairing);
            }
        }
    }
    Nguyen {
        closed: best.margin > ns.interior,
        margin: best.margin.to_f64(),
        pairing: best.pairing,
    }
}

/// Nguyen's test for two hard-finger contacts in the plane (frictional form
/// closure): points `c_i`, unit inward normals `n_i`, friction coefficients
/// `mu_i >= 0`. The four "normals" are the cone edges `(n_i +- mu_i t_i) /
/// sqrt(1 + mu_i^2)`, `t_i` = `n_i` turned +90 degrees (28.47).
pub fn nguyen_two_cones<R: Real>(
    points: &[[R; 2]; 2],
    normals: &[[R; 2]; 2],
    mu: &[R; 2],
    settings: &Settings,
    ns: &NguyenSettings,
) -> Result<Nguyen, Error> {
    settings.validate()?;
    ns.validate()?;
    let mut pts = [[R::ZERO; 2]; 4];
    let mut edges = [[R::ZERO; 2]; 4];
    for (i, ((p, n), &m)) in points.iter().zip(normals).zip(mu).enumerate() {
        let place = Place::Contact(i);
        if !(p[0].is_finite() && p[1].is_finite()) {
            return Err(Error::NonFinite {
                place,
                field: Field::Point,
            });
        }
        check_unit(&[n[0], n[1], R::ZERO], place, Field::Normal, settings)?;
        if !m.is_finite() {
            return Err(Error::NonFinite {
                place,
                field: Field::Mu,
            });
        }
        if m < R::ZERO {
            return Err(Error::Negative {
                place,
                field: Field::Mu,
            });
        }
        let t = [-n[1], n[0]];
        let s = R::ONE / (R::ONE + m * m).sqrt();
        for (k, sign) in [(2 * i, R::ONE), (2 * i + 1, -R::ONE)] {
            if let Some(e) = edges.get_mut(k) {
                *e = [(n[0] + sign * m * t[0]) * s, (n[1] + sign * m * t[1]) * s];
            }
            if let Some(q) = pts.get_mut(k) {
                *q = *p;
            }
        }
    }
    Ok(four(&pts, &edges, &Tols::new(ns)))
}

#[cfg(test)]
mod tests {
    use super::coefficients;

    #[test]
    fn coefficients_recompose_the_direction() {
        // u = alpha a + beta b, checked by recomposing u, for a pair at
        // 90 degrees (|a x b| = 2) and one at about 26.6 degrees.
        for (u, a, b) in [
            ([1.0, 0.0], [1.0, 1.0], [1.0, -1.0]),
            ([0.3, -0.7], [1.0, 0.0], [2.0, 1.0]),
        ] {
            let (alpha, beta) = coefficients::<f64>(u, a, b);
            for k in 0..2 {
                let w = alpha * a[k] + beta * b[k];
                assert!(
                    (w - u[k]).abs() < 1e-15,
                    "{u:?} = {alpha} {a:?} + {beta} {b:?}"
                );
            }
        }
        // (1, 0) = 0.5 (1, 1) + 0.5 (1, -1).
        assert_eq!(
            coefficients::<f64>([1.0, 0.0], [1.0, 1.0], [1.0, -1.0]),
            (0.5, 0.5)
        );
    }
}
