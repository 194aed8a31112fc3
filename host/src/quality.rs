//! The Ferrari–Canny measures (Ferrari and Canny, "Planning optimal grasps",
//! ICRA 1992; Roa and Suárez, "Grasp quality measures: review and
//! performance", Auton. Robots 38, 2015, section 4.1.3): the radius of the
//! largest ball about the origin inside the set of wrenches the grasp can
//! apply with bounded contact forces.
//!
//! # Primitive wrenches
//!
//! Contact i's primitive wrenches are w_ik = G_i s_ik, with G_i its columns
//! of G and s_ik the generators of its linearised friction cone
//! ([`grasp_kernel::cone::generators`]; normal component 1):
//! PwoF the normal alone, HF the n_g generators (28.43), SF the n_g
//! tangential generators and the two torsion generators (28.44), planar HF
//! (1, +-mu). Every moment component is divided by the characteristic length
//! b (`[cone] characteristic_length`), so forces and moments are comparable.
//!
//! # The two wrench spaces
//!
//! - L1 (the sum of the normal forces at most 1): the convex hull of the
//!   union of all w_ik. `gws_volume` is its volume (0 when it is not
//!   full-dimensional).
//! - L-infinity (each contact's normal force at most 1): the convex hull of
//!   the Minkowski sum over contacts of {0} ∪ {w_ik}, whose
//!   prod_i (n_i + 1) points are all formed (nearly all of them are vertices
//!   of the sum, so pruning gains little).
//!
//! Qhull's time grows fast with the number of points in six dimensions
//! (about 1 s for the 729 points of three HF contacts with n_g = 8, 13 s for
//! the 6561 of four), so a hull of more than [`MAX_HULL_POINTS`] points is
//! not computed: the sum stops at the first contact that takes it over the
//! limit, and the value is null with the contact and the count in its
//! reason (likewise for an L1 union over the limit).
//!
//! epsilon is the distance from the origin to the hull's boundary, the
//! smallest distance to a facet hyperplane, when the origin is interior (all
//! facet distances above [`INTERIOR_TOL`] times the largest wrench norm), and
//! 0 otherwise. A set of wrenches that does not span the wrench space
//! (coplanar wrenches, a single contact) has no interior: epsilon and the
//! volume are 0, and the reason says so. The hulls are Qhull's (default
//! options, which merge facets to handle round-off).

use grasp_kernel::cone::{self, ConeSettings};
use grasp_kernel::svd::SvdWorkspace;
use grasp_kernel::{Error, Mat, Settings, caps};
use qhull::Qh;

/// Largest number of points a hull is computed for (module documentation).
pub const MAX_HULL_POINTS: usize = 1_000;

/// The origin is interior when its distance to every facet exceeds this
/// times the largest norm of a point of the hull (Qhull's facet offsets are
/// accurate to a few units of round-off of that scale).
pub const INTERIOR_TOL: f64 = 1e-12;

/// A convex hull's answer to the Ferrari–Canny questions.
#[derive(Debug, Clone, PartialEq)]
pub enum Hull {
    /// Full-dimensional: epsilon (0 when the origin is not interior), the
    /// volume and the vertices.
    Full {
        /// Distance from the origin to the boundary, or 0.
        epsilon: f64,
        /// Volume.
        volume: f64,
        /// The hull's vertices.
        vertices: Vec<Vec<f64>>,
    },
    /// The points do not span the space (no interior): epsilon = volume = 0.
    Flat(String),
    /// Qhull failed for another reason (its message).
    Failed(String),
}

/// The Ferrari–Canny measures of one grasp.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FerrariCanny {
    /// epsilon in the L1 wrench space.
    pub epsilon_l1: Option<f64>,
    /// epsilon in the L-infinity wrench space (None when the sum stopped).
    pub epsilon_linf: Option<f64>,
    /// Volume of the L1 hull.
    pub gws_volume: Option<f64>,
    /// Why a value is 0 or not computed: (key, reason).
    pub reasons: Vec<(&'static str, String)>,
}

/// The primitive wrenches w_ik of every contact (module documentation),
/// moments divided by b.
pub fn primitive_wrenches(
    sys: &caps::System,
    cone: &ConeSettings,
) -> Result<Vec<Vec<Vec<f64>>>, Error> {
    let b = cone.characteristic_length;
    let n_nu = sys.n_nu();
    let mut s: Mat<{ 4 * (cone::MAX_GENERATORS + 2) }> = Mat::new();
    let mut out = Vec::with_capacity(sys.n_c());
    for (i, blk) in sys.blocks().iter().enumerate() {
        cone::generators(i, blk.model, sys.space, blk.mu, blk.torsion, cone, &mut s)?;
        let wrenches = (0..s.cols())
            .map(|k| {
                (0..n_nu)
                    .map(|a| {
                        let w: f64 = (0..blk.len)
                            .map(|r| sys.g.get(a, blk.offset + r) * s.get(r, k))
                            .sum();
                        if sys.is_moment_row(a) { w / b } else { w }
                    })
                    .collect()
            })
            .collect();
        out.push(wrenches);
    }
    Ok(out)
}

/// The dimension of the affine hull of `points` (each of `dim`
/// coordinates): the rank of the centred points, from their triangular
/// factor R (Givens rotations, one point at a time, so any number of points
/// fits) and the kernel's SVD of R. A singular value counts when it exceeds
/// [`Settings::rank_tol`] times the largest (scale-free: wrenches have no
/// natural unit).
pub fn affine_dimension(points: &[Vec<f64>], dim: usize) -> usize {
    let n = points.len().max(1) as f64;
    let mean: Vec<f64> = (0..dim)
        .map(|a| {
            points
                .iter()
                .map(|p| p.get(a).copied().unwrap_or(0.0))
                .sum::<f64>()
                / n
        })
        .collect();
    let mut r = vec![vec![0.0_f64; dim]; dim];
    for p in points {
        let mut x: Vec<f64> = p.iter().zip(&mean).map(|(a, m)| a - m).collect();
        for k in 0..dim {
            if x[k] == 0.0 {
                continue;
            }
            let h = r[k][k].hypot(x[k]);
            let (c, s) = (r[k][k] / h, x[k] / h);
            for j in k..dim {
                let (a, b) = (r[k][j], x[j]);
                r[k][j] = c * a + s * b;
                x[j] = c * b - s * a;
            }
        }
    }
    let rows: Vec<&[f64]> = r.iter().map(Vec::as_slice).collect();
    let settings = Settings::DEFAULT;
    let mut svd: SvdWorkspace<36> = SvdWorkspace::new();
    let decomposed = Mat::<36>::from_rows(&rows).and_then(|m| svd.compute(&m, &settings));
    if decomposed.is_err() {
        return 0;
    }
    let sigma = svd.sigma();
    let top = sigma.first().copied().unwrap_or(0.0);
    sigma
        .iter()
        .filter(|&&x| top > 0.0 && x > settings.rank_tol * top)
        .count()
}

/// The convex hull of `points` (each of `dim` coordinates) and its epsilon
/// and volume (module documentation).
pub fn hull(points: &[Vec<f64>], dim: usize) -> Hull {
    let spans = affine_dimension(points, dim);
    if spans < dim {
        return Hull::Flat(format!(
            "the primitive wrenches ({}) span {spans} of {dim} dimensions: no interior",
            points.len()
        ));
    }
    let coords: Vec<f64> = points.iter().flatten().copied().collect();
    let built = Qh::builder()
        .capture_stdout(true)
        .qhull_args(["FA"])
        .map_err(|e| e.to_string())
        .and_then(|b| b.build_managed(dim, coords).map_err(|e| e.to_string()));
    let qh = match built {
        Ok(qh) => qh,
        Err(m) => {
            let line = m
                .lines()
                .find(|l| l.contains("QH"))
                .unwrap_or("qhull failed");
            return Hull::Failed(line.trim().to_string());
        }
    };
    let scale = points
        .iter()
        .map(|p| p.iter().map(|x| x * x).sum::<f64>().sqrt())
        .fold(0.0, f64::max);
    // Facet planes n . x + offset = 0 with unit outward n: the origin's
    // distance inside the facet is -offset.
    let mut epsilon = f64::INFINITY;
    for f in qh.facets() {
        epsilon = epsilon.min(-f.offset());
    }
    // Not interior (or NaN from a degenerate facet): 0.
    if epsilon.partial_cmp(&(INTERIOR_TOL * scale)) != Some(std::cmp::Ordering::Greater) {
        epsilon = 0.0;
    }
    let vertices = qh
        .vertices()
        .filter_map(|v| v.point().map(<[f64]>::to_vec))
        .collect();
    Hull::Full {
        epsilon,
        volume: qh.totvol(),
        vertices,
    }
}

/// (epsilon, volume) of a hull outcome; the reason when it is not a full
/// hull.
fn outcome(h: Hull) -> (Option<f64>, Option<f64>, Option<String>) {
    match h {
        Hull::Full {
            epsilon, volume, ..
        } => {
            let why =
                (epsilon == 0.0).then(|| "the origin is not interior to the hull".to_string());
            (Some(epsilon), Some(volume), why)
        }
        Hull::Flat(r) => (Some(0.0), Some(0.0), Some(r)),
        Hull::Failed(r) => (None, None, Some(format!("qhull: {r}"))),
    }
}

/// The L-infinity hull: the Minkowski sum over contacts of {0} ∪ {w_ik},
/// or the reason it stopped.
fn linf_hull(per_contact: &[Vec<Vec<f64>>], dim: usize) -> Result<Hull, String> {
    let mut sum: Vec<Vec<f64>> = vec![vec![0.0; dim]];
    for (i, w) in per_contact.iter().enumerate() {
        let next_len = sum.len().saturating_mul(w.len() + 1);
        if next_len > MAX_HULL_POINTS {
            return Err(format!(
                "the L-infinity sum stopped at contact {}: {next_len} points, above the limit {MAX_HULL_POINTS}",
                i + 1
            ));
        }
        let mut next = Vec::with_capacity(next_len);
        for p in &sum {
            next.push(p.clone());
            for wk in w {
                next.push(p.iter().zip(wk).map(|(a, b)| a + b).collect());
            }
        }
        sum = next;
    }
    Ok(hull(&sum, dim))
}

/// epsilon_l1, epsilon_linf and gws_volume of `sys` with the fixture's
/// cone settings.
pub fn ferrari_canny(sys: &caps::System, cone: &ConeSettings) -> Result<FerrariCanny, Error> {
    let per_contact = primitive_wrenches(sys, cone)?;
    let dim = sys.n_nu();
    let union: Vec<Vec<f64>> = per_contact.iter().flatten().cloned().collect();
    let mut fc = FerrariCanny::default();
    if union.len() > MAX_HULL_POINTS {
        let r = format!(
            "{} primitive wrenches, above the limit {MAX_HULL_POINTS}",
            union.len()
        );
        fc.reasons.push(("epsilon_l1", r.clone()));
        fc.reasons.push(("gws_volume", r));
    } else {
        let (e1, vol, r1) = outcome(hull(&union, dim));
        fc.epsilon_l1 = e1;
        fc.gws_volume = vol;
        if let Some(r) = r1 {
            fc.reasons.push(("epsilon_l1", r));
        }
    }
    match linf_hull(&per_contact, dim) {
        Ok(h) => {
            let (e, _, r) = outcome(h);
            fc.epsilon_linf = e;
            if let Some(r) = r {
                fc.reasons.push(("epsilon_linf", r));
            }
        }
        Err(r) => fc.reasons.push(("epsilon_linf", r)),
    }
    Ok(fc)
}
