//! Where a fixture's G and J come from: the geometry tables, an explicit
//! `[matrices]` table, or both mixed — `[matrices] J` alone beside the
//! `[[contact]]` geometry (G from the contacts, J from the user's own
//! kinematics), or `[matrices] G` alone beside `[[joint]]` (J from the joints).

use grasp_kernel::{Settings, Space, caps};
use serde::Deserialize;

use crate::fixture::{FixtureError, Source, err, header_line, kernel_error_at};
use crate::geometry::{self, ContactSpec, JointSpec, Src};
use crate::report::rows;

/// The `[matrices]` table: G (n_nu x l), J (l x n_q), either or both.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(non_snake_case)]
pub(crate) struct MatricesSpec {
    pub(crate) G: Option<Vec<Vec<f64>>>,
    pub(crate) J: Option<Vec<Vec<f64>>>,
}

/// What the fixture's tables give.
pub(crate) struct Tables<'a> {
    pub(crate) space: Space,
    pub(crate) object_origin: Option<&'a [f64]>,
    pub(crate) contacts: &'a [ContactSpec],
    pub(crate) joints: &'a [JointSpec],
    pub(crate) matrices: Option<&'a MatricesSpec>,
}

/// The grasp source, the contact geometry when the source is mixed (for
/// drawing), and the geometry's warnings.
pub(crate) type Built = (Source, Option<Box<caps::Grasp>>, Vec<String>);

/// Chooses the source and checks that every table given is used.
pub(crate) fn source(src: Src<'_>, t: &Tables<'_>) -> Result<Built, FixtureError> {
    let Some(m) = t.matrices else {
        let (g, w) = geometry::grasp(src, t.space, t.object_origin, t.contacts, t.joints)?;
        return Ok((Source::Geometry(g), None, w));
    };
    let line = matrices_line(src.text);
    if m.G.is_none() && m.J.is_none() {
        return Err(err(
            src.file,
            "matrices",
            line,
            "[matrices] needs G, J or both",
        ));
    }
    if m.J.is_some() && !t.joints.is_empty() {
        return Err(err(
            src.file,
            "joint",
            header_line(src.text, "joint", 0),
            "J is given twice: [matrices] J and [[joint]] (give [matrices] G alone to take J from the joints)",
        ));
    }
    let friction = t
        .contacts
        .iter()
        .enumerate()
        .map(|(i, c)| geometry::friction(src, i, c))
        .collect::<Result<Vec<_>, _>>()?;
    if m.G.is_some() && t.joints.is_empty() {
        unused_geometry(src, t)?;
        return Ok((
            Source::Matrices {
                g: m.G.clone().unwrap_or_default(),
                j: m.J.clone().unwrap_or_default(),
                contacts: friction,
            },
            None,
            t.contacts
                .iter()
                .enumerate()
                .filter_map(|(i, c)| geometry::torsionless(i, c))
                .collect(),
        ));
    }
    let (grasp, warnings) = geometry::grasp(src, t.space, t.object_origin, t.contacts, t.joints)?;
    let mut sys = Box::new(caps::System::new());
    grasp
        .system_into(&Settings::DEFAULT, &mut sys)
        .map_err(|e| kernel_error_at(src, &e))?;
    let l = sys.l();
    let (g, j) = match (&m.G, &m.J) {
        (Some(g), _) => {
            check_g(src, line, g, t.space.n_nu(), l)?;
            (g.clone(), rows(&sys.j))
        }
        (None, Some(j)) => {
            check_j(src, line, j, l)?;
            (rows(&sys.g), j.clone())
        }
        (None, None) => (rows(&sys.g), rows(&sys.j)),
    };
    let source = Source::Matrices {
        g,
        j,
        contacts: friction,
    };
    Ok((source, Some(grasp), warnings))
}

/// `[matrices]` G and J together take no geometry: a point, normal, tangent
/// or object origin there would be silently unused.
fn unused_geometry(src: Src<'_>, t: &Tables<'_>) -> Result<(), FixtureError> {
    let why = "[matrices] gives G and there are no [[joint]] tables, so the contact \
               geometry would be unused (a contact takes only model, mu and torsion)";
    if let Some(i) = t.contacts.iter().position(ContactSpec::has_geometry) {
        let c = &t.contacts[i];
        let field = if c.point.is_some() {
            "point"
        } else if c.normal.is_some() {
            "normal"
        } else {
            "tangent"
        };
        return Err(err(
            src.file,
            format!("contact.{}.{field}", i + 1),
            header_line(src.text, "contact", i),
            why,
        ));
    }
    if t.object_origin.is_some() {
        return Err(err(src.file, "object_origin", None, why));
    }
    Ok(())
}

/// An explicit G beside the joints' J: n_nu rows of l columns.
fn check_g(
    src: Src<'_>,
    line: Option<usize>,
    g: &[Vec<f64>],
    n_nu: usize,
    l: usize,
) -> Result<(), FixtureError> {
    if g.len() != n_nu {
        return Err(err(
            src.file,
            "matrices.G",
            line,
            format!(
                "G has {} rows; the grasp has n_nu = {n_nu} wrench components",
                g.len()
            ),
        ));
    }
    if let Some(k) = g.iter().position(|r| r.len() != l) {
        return Err(err(
            src.file,
            "matrices.G",
            line,
            format!(
                "G row {} has {} columns; the contact models give l = {l} (the rows of J from the [[joint]] tables)",
                k + 1,
                g[k].len()
            ),
        ));
    }
    Ok(())
}

/// An explicit J beside the contacts' G: l rows, all of one length.
fn check_j(
    src: Src<'_>,
    line: Option<usize>,
    j: &[Vec<f64>],
    l: usize,
) -> Result<(), FixtureError> {
    if j.len() != l {
        return Err(err(
            src.file,
            "matrices.J",
            line,
            format!(
                "J has {} rows; the contact models give l = {l} (the columns of G from the [[contact]] tables)",
                j.len()
            ),
        ));
    }
    let n_q = j.first().map_or(0, Vec::len);
    if let Some(k) = j.iter().position(|r| r.len() != n_q) {
        return Err(err(
            src.file,
            "matrices.J",
            line,
            format!(
                "J row {} has {} columns, row 1 has {n_q}",
                k + 1,
                j[k].len()
            ),
        ));
    }
    Ok(())
}

/// Line of the `[matrices]` header, if present.
fn matrices_line(text: &str) -> Option<usize> {
    text.lines()
        .position(|l| l.trim_start().starts_with("[matrices]"))
        .map(|n| n + 1)
}
