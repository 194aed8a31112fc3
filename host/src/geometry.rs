//! The geometry tables of a fixture, `[[contact]]` and `[[joint]]`
//! (docs/fixtures.md), turned into a kernel grasp.
//!
//! Every vector must have exactly as many components as the space has
//! (3 spatial, 2 planar; a revolute joint's `axis` is always 3, because a
//! rotation axis is a 3-vector, +z or -z in the plane); HF and SF contacts must
//! say their `mu`. Nothing is padded, dropped or defaulted silently.

use grasp_kernel::{Contact, ContactModel, Joint, JointKind, Space, caps};
use serde::Deserialize;

use crate::fixture::{FixtureError, err, header_line};

/// `model = "PwoF" | "HF" | "SF"`.
#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq)]
pub(crate) enum ModelName {
    PwoF,
    HF,
    SF,
}

impl ModelName {
    /// The kernel's contact model.
    pub(crate) fn model(self) -> ContactModel {
        match self {
            ModelName::PwoF => ContactModel::PwoF,
            ModelName::HF => ContactModel::HF,
            ModelName::SF => ContactModel::SF,
        }
    }
}

/// `kind = "revolute" | "prismatic"`.
#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub(crate) enum KindName {
    Revolute,
    Prismatic,
}

/// One `[[contact]]` table.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ContactSpec {
    pub(crate) point: Option<Vec<f64>>,
    pub(crate) normal: Option<Vec<f64>>,
    pub(crate) tangent: Option<Vec<f64>>,
    pub(crate) model: ModelName,
    pub(crate) mu: Option<f64>,
    pub(crate) torsion: Option<f64>,
}

impl ContactSpec {
    /// Whether the table gives any geometry (point, normal or tangent).
    pub(crate) fn has_geometry(&self) -> bool {
        self.point.is_some() || self.normal.is_some() || self.tangent.is_some()
    }
}

/// One `[[joint]]` table.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct JointSpec {
    pub(crate) kind: KindName,
    pub(crate) origin: Option<Vec<f64>>,
    pub(crate) axis: Option<Vec<f64>>,
    pub(crate) contacts: Vec<usize>,
    pub(crate) locked: Option<bool>,
}

/// The fixture text and file name, for error messages.
#[derive(Clone, Copy)]
pub(crate) struct Src<'a> {
    pub(crate) file: &'a str,
    pub(crate) text: &'a str,
}

/// A vector of exactly `n` components (2 or 3), as a 3-vector (planar: z = 0).
pub(crate) fn vector(
    src: Src<'_>,
    key: &str,
    line: Option<usize>,
    v: &[f64],
    n: usize,
) -> Result<[f64; 3], FixtureError> {
    match (n, v) {
        (3, &[x, y, z]) => Ok([x, y, z]),
        (2, &[x, y]) => Ok([x, y, 0.0]),
        _ => Err(err(
            src.file,
            key,
            line,
            format!("expected {n} numbers, found {}", v.len()),
        )),
    }
}

/// Components of a point or direction in `space`.
pub(crate) fn components(space: Space) -> usize {
    match space {
        Space::Spatial => 3,
        Space::Planar => 2,
    }
}

/// `mu`, required for HF and SF (PwoF is the frictionless model; mu = 0 must
/// be written), and `torsion` (default 0).
pub(crate) fn friction(
    src: Src<'_>,
    i: usize,
    c: &ContactSpec,
) -> Result<(ContactModel, f64, f64), FixtureError> {
    let model = c.model.model();
    let mu = match (c.mu, model) {
        (Some(mu), _) => mu,
        (None, ContactModel::PwoF) => 0.0,
        (None, _) => {
            return Err(err(
                src.file,
                format!("contact.{}.mu", i + 1),
                header_line(src.text, "contact", i),
                format!(
                    "contact {}: a {} contact needs `mu` (write mu = 0.0 for no friction, \
                     or use the frictionless model PwoF)",
                    i + 1,
                    model.name()
                ),
            ));
        }
    };
    Ok((model, mu, c.torsion.unwrap_or(0.0)))
}

/// The grasp of the geometry tables, and a warning for every normal that
/// points away from the object origin.
pub(crate) fn grasp(
    src: Src<'_>,
    space: Space,
    object_origin: Option<&[f64]>,
    contacts: &[ContactSpec],
    joints: &[JointSpec],
) -> Result<(Box<caps::Grasp>, Vec<String>), FixtureError> {
    let n = components(space);
    let mut grasp = Box::new(caps::Grasp::new(space));
    if let Some(p) = object_origin {
        grasp.object_origin = vector(src, "object_origin", None, p, n)?;
    }
    let mut warnings = Vec::new();
    for (i, c) in contacts.iter().enumerate() {
        let line = header_line(src.text, "contact", i);
        let key = |k: &str| format!("contact.{}.{k}", i + 1);
        let need = |v: &Option<Vec<f64>>, k: &str| match v {
            Some(v) => vector(src, &key(k), line, v, n),
            None => Err(err(src.file, key(k), line, "missing")),
        };
        let (model, mu, torsion) = friction(src, i, c)?;
        let mut contact = Contact::new(need(&c.point, "point")?, need(&c.normal, "normal")?, model);
        if let Some(t) = &c.tangent {
            contact.tangent = Some(vector(src, &key("tangent"), line, t, n)?);
        }
        contact.mu = mu;
        contact.torsion = torsion;
        if let Some(w) = outward(i, &contact, &grasp.object_origin) {
            warnings.push(w);
        }
        warnings.extend(torsionless(i, c));
        // The kernel checks the contact when it is pushed: a bad value is
        // named by its key, a full grasp by its table.
        grasp.push_contact(contact).map_err(|e| match e {
            grasp_kernel::Error::Capacity { .. } => err(src.file, "contact", line, e.to_string()),
            _ => crate::fixture::kernel_error_at(src, &e),
        })?;
    }
    for (j, s) in joints.iter().enumerate() {
        grasp
            .push_joint(joint(src, space, j, s, contacts.len())?)
            .map_err(|e| {
                err(
                    src.file,
                    "joint",
                    header_line(src.text, "joint", j),
                    e.to_string(),
                )
            })?;
    }
    Ok((grasp, warnings))
}

/// A warning when contact `i` is a soft finger with torsion 0 (written, or
/// the default): its cone is degenerate (`grasp_kernel::cone`), with the
/// two torsion rows m_n >= d and -m_n >= d in LP2, which sum to 0 >= 2 d,
/// so LP2's d* is at most 0 and neither frictional form closure nor force
/// closure can hold, whatever the rest of the grasp. Legal (the program is solved as written), but almost
/// always a `torsion` left out.
pub(crate) fn torsionless(i: usize, c: &ContactSpec) -> Option<String> {
    let zero = c.torsion.unwrap_or(0.0) == 0.0;
    (c.model.model() == ContactModel::SF && zero).then(|| {
        format!(
            "contact {}: an SF contact with torsion = 0{}: its torsional moment \
             is held at 0, so LP2's d* is at most 0 and neither frictional form \
             closure nor force closure can hold; give `torsion`, or use \
             model = \"HF\"",
            i + 1,
            if c.torsion.is_none() {
                " (the default)"
            } else {
                ""
            }
        )
    })
}

/// A warning when contact `i`'s normal points away from the object origin,
/// n · (origin − c) < 0 (beyond 1e-9 of |origin − c|): legal for a non-convex
/// object, but usually a normal written outward.
fn outward(i: usize, c: &Contact, origin: &[f64; 3]) -> Option<String> {
    let d: Vec<f64> = (0..3).map(|k| origin[k] - c.point[k]).collect();
    let dot: f64 = (0..3).map(|k| c.normal[k] * d[k]).sum();
    let len = d.iter().map(|x| x * x).sum::<f64>().sqrt();
    (dot < -1e-9 * len).then(|| {
        format!(
            "contact {}: the normal points away from the object origin \
             (n · (origin − c) = {dot:.6}); normals point into the object, \
             so check it unless the object is not convex there",
            i + 1
        )
    })
}

/// One `[[joint]]` table; `n_c` contacts exist.
fn joint(
    src: Src<'_>,
    space: Space,
    j: usize,
    s: &JointSpec,
    n_c: usize,
) -> Result<Joint, FixtureError> {
    let line = header_line(src.text, "joint", j);
    let key = |k: &str| format!("joint.{}.{k}", j + 1);
    let n = components(space);
    let kind = match s.kind {
        KindName::Revolute => JointKind::Revolute,
        KindName::Prismatic => JointKind::Prismatic,
    };
    let origin = match &s.origin {
        Some(o) => vector(src, &key("origin"), line, o, n)?,
        None if kind == JointKind::Prismatic => [0.0; 3],
        None => return Err(err(src.file, key("origin"), line, "missing")),
    };
    // A rotation axis is a 3-vector in either space (planar: +z or -z).
    let axis_n = if kind == JointKind::Revolute { 3 } else { n };
    let axis = match (&s.axis, space, kind) {
        (Some(a), _, _) => vector(src, &key("axis"), line, a, axis_n)?,
        (None, Space::Planar, JointKind::Revolute) => [0.0, 0.0, 1.0],
        (None, _, _) => return Err(err(src.file, key("axis"), line, "missing")),
    };
    let mut mask = 0u64;
    for &c in &s.contacts {
        if c == 0 || c > n_c {
            return Err(err(
                src.file,
                key("contacts"),
                line,
                format!(
                    "joint {} moves contact {c}, which the grasp does not have",
                    j + 1
                ),
            ));
        }
        mask |= 1 << (c - 1);
    }
    Ok(Joint {
        kind,
        origin,
        axis,
        contacts: mask,
        locked: s.locked.unwrap_or(false),
    })
}
