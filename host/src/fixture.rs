//! TOML fixtures (docs/fixtures.md): one file is one grasping system, with
//! the chapter's published values in an optional `[expect]` table.
//!
//! Parsing never panics and never returns half a fixture: any problem is a
//! [`FixtureError`] that names the file, the key and, where known, the line.

use std::fmt;

use grasp_kernel::cone::{Approximation, ConeSettings};
use grasp_kernel::error::{Field, Place};
use grasp_kernel::{ContactModel, Error, Settings, Space, caps};
use serde::Deserialize;

pub use crate::expect::{Basis, Dims, Expect};
use crate::geometry::{ContactSpec, JointSpec, Src};
use crate::source::{MatricesSpec, Tables, source};

/// A fixture that could not be read, parsed or built.
#[derive(Debug, Clone, PartialEq)]
pub struct FixtureError {
    /// File name as given.
    pub file: String,
    /// Dotted key path, 1-based indices (`contact.2.normal`); empty when unknown.
    pub key: String,
    /// 1-based line, where known.
    pub line: Option<usize>,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for FixtureError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file)?;
        if let Some(l) = self.line {
            write!(f, ":{l}")?;
        }
        if !self.key.is_empty() {
            write!(f, ": key `{}`", self.key)?;
        }
        write!(f, ": {}", self.message)
    }
}

impl std::error::Error for FixtureError {}

/// `space = "spatial" | "planar"`.
#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
enum SpaceName {
    Spatial,
    Planar,
}

/// `approximation = "inscribed" | "circumscribed"` (see
/// [`grasp_kernel::cone::Approximation`]).
#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
enum ApproximationName {
    Inscribed,
    Circumscribed,
}

#[derive(Debug, Clone, Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct ConeSpec {
    generators: Option<usize>,
    approximation: Option<ApproximationName>,
    characteristic_length: Option<f64>,
}

#[derive(Debug, Clone, Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct AnalysisSpec {
    rows: Option<Vec<usize>>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct FixtureFile {
    name: String,
    description: Option<String>,
    space: SpaceName,
    object_origin: Option<Vec<f64>>,
    cone: Option<ConeSpec>,
    analysis: Option<AnalysisSpec>,
    #[serde(default, rename = "contact")]
    contacts: Vec<ContactSpec>,
    #[serde(default, rename = "joint")]
    joints: Vec<JointSpec>,
    matrices: Option<MatricesSpec>,
    stiffness: Option<crate::stiffness::StiffnessSpec>,
    expect: Option<Expect>,
}

/// Where the grasp comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum Source {
    /// Geometry: contacts and joints.
    Geometry(Box<caps::Grasp>),
    /// Explicit matrices; contacts give (model, mu, torsion).
    Matrices {
        /// G rows.
        g: Vec<Vec<f64>>,
        /// J rows (may be empty).
        j: Vec<Vec<f64>>,
        /// Per contact (model, mu, torsion).
        contacts: Vec<(ContactModel, f64, f64)>,
    },
}

/// A parsed, validated fixture.
#[derive(Debug, Clone, PartialEq)]
pub struct Fixture {
    /// File it came from.
    pub file: String,
    /// Name.
    pub name: String,
    /// Description.
    pub description: String,
    /// Spatial or planar.
    pub space: Space,
    /// The grasp.
    pub source: Source,
    /// Cone settings.
    pub cone: ConeSettings,
    /// Partial-closure rows (0-based), if any.
    pub rows: Option<Vec<usize>>,
    /// Published values.
    pub expect: Option<Expect>,
    /// The `[stiffness]` table ([`crate::stiffness`]).
    pub stiffness: Option<crate::stiffness::StiffnessSpec>,
    /// Warnings about legal but suspicious input (an outward normal), each
    /// naming the contact; printed on stderr and in the JSON `warnings`.
    pub warnings: Vec<String>,
    /// The contact and joint geometry of a mixed fixture (`[matrices]` G or J
    /// alone beside the geometry tables), for drawing; `None` otherwise.
    pub mixed_geometry: Option<Box<caps::Grasp>>,
    /// Text, for line look-ups in later errors.
    text: String,
}

pub(crate) fn err(
    file: &str,
    key: impl Into<String>,
    line: Option<usize>,
    message: impl Into<String>,
) -> FixtureError {
    FixtureError {
        file: file.to_string(),
        key: key.into(),
        line,
        message: message.into(),
    }
}

/// The keys every fixture needs, for the empty-file and missing-key messages.
const REQUIRED: &str = "a fixture needs `name`, `space` (\"spatial\" or \"planar\") and one \
     [[contact]] table per contact with `model` (and `point`, `normal`, or a [matrices] table); \
     see docs/fixtures.md";

/// 1-based line of byte offset `at` in `text`.
fn line_of(text: &str, at: usize) -> usize {
    text.get(..at).map_or(0, |s| s.matches('\n').count()) + 1
}

/// Line of the `k`-th (0-based) `[[name]]` header, if present.
pub(crate) fn header_line(text: &str, name: &str, k: usize) -> Option<usize> {
    let header = format!("[[{name}]]");
    text.lines()
        .enumerate()
        .filter(|(_, l)| l.trim_start().starts_with(&header))
        .nth(k)
        .map(|(n, _)| n + 1)
}

/// Converts serde_path_to_error's path (`contact[1].normal`) into the
/// fixture's 1-based dotted form (`contact.2.normal`).
fn dotted(path: &str) -> String {
    let mut out = String::new();
    let mut num = String::new();
    let mut in_idx = false;
    for ch in path.chars() {
        match ch {
            '[' => in_idx = true,
            ']' => {
                in_idx = false;
                let k: usize = num.parse().unwrap_or(0);
                out.push('.');
                out.push_str(&(k + 1).to_string());
                num.clear();
            }
            c if in_idx => num.push(c),
            c => out.push(c),
        }
    }
    if out == "." { String::new() } else { out }
}

impl Fixture {
    /// Reads and parses a fixture file.
    pub fn load(path: &std::path::Path) -> Result<Fixture, FixtureError> {
        let file = path.display().to_string();
        let text =
            std::fs::read_to_string(path).map_err(|e| err(&file, "", None, e.to_string()))?;
        Fixture::parse(&file, &text)
    }

    /// Parses fixture text; `file` names it in errors.
    pub fn parse(file: &str, text: &str) -> Result<Fixture, FixtureError> {
        let blank = |l: &str| l.trim().is_empty() || l.trim_start().starts_with('#');
        if text.lines().all(blank) {
            return Err(err(
                file,
                "",
                None,
                format!("the file is empty (or only comments); {REQUIRED}"),
            ));
        }
        let de = toml::de::Deserializer::parse(text).map_err(|e| {
            let line = e.span().map(|s| line_of(text, s.start));
            err(file, "", line, e.message().to_string())
        })?;
        let raw: FixtureFile = serde_path_to_error::deserialize(de).map_err(|e| {
            let key = dotted(&e.path().to_string());
            let inner = e.into_inner();
            let line = inner.span().map(|s| line_of(text, s.start));
            let mut message = inner.message().to_string();
            if key.is_empty() && message.starts_with("missing field") {
                message = format!("{message}; {REQUIRED}");
            }
            err(file, key, line, message)
        })?;
        Fixture::build(file, text, raw)
    }

    fn build(file: &str, text: &str, raw: FixtureFile) -> Result<Fixture, FixtureError> {
        let space = match raw.space {
            SpaceName::Spatial => Space::Spatial,
            SpaceName::Planar => Space::Planar,
        };
        let cone_spec = raw.cone.unwrap_or_default();
        let d = ConeSettings::DEFAULT;
        let cone = ConeSettings {
            generators: cone_spec.generators.unwrap_or(d.generators),
            approximation: match cone_spec.approximation {
                None => d.approximation,
                Some(ApproximationName::Inscribed) => Approximation::Inscribed,
                Some(ApproximationName::Circumscribed) => Approximation::Circumscribed,
            },
            characteristic_length: cone_spec
                .characteristic_length
                .unwrap_or(d.characteristic_length),
        };
        // The kernel's own check, reported against the fixture's key.
        if let Err(e) = cone.validate() {
            let key = match e {
                Error::BadSetting {
                    name: "cone.characteristic_length",
                } => "cone.characteristic_length",
                _ => "cone.generators",
            };
            return Err(err(file, key, None, e.to_string()));
        }
        let n_nu = space.n_nu();
        let rows = match raw.analysis.and_then(|a| a.rows) {
            None => None,
            Some(r) => {
                let mut out = Vec::new();
                for &k in &r {
                    if k == 0 || k > n_nu || out.contains(&(k - 1)) {
                        return Err(err(
                            file,
                            "analysis.rows",
                            None,
                            format!("row {k} is out of 1..={n_nu} or repeated"),
                        ));
                    }
                    out.push(k - 1);
                }
                Some(out)
            }
        };
        if raw.contacts.is_empty() {
            return Err(err(file, "contact", None, "the grasp has no contacts"));
        }
        if raw.contacts.len() > caps::CONTACTS {
            return Err(err(
                file,
                "contact",
                header_line(text, "contact", caps::CONTACTS),
                format!(
                    "{} contacts, capacity {}",
                    raw.contacts.len(),
                    caps::CONTACTS
                ),
            ));
        }
        if raw.joints.len() > caps::JOINTS {
            return Err(err(
                file,
                "joint",
                header_line(text, "joint", caps::JOINTS),
                format!("{} joints, capacity {}", raw.joints.len(), caps::JOINTS),
            ));
        }
        let src = Src { file, text };
        let (source, mixed_geometry, warnings) = source(
            src,
            &Tables {
                space,
                object_origin: raw.object_origin.as_deref(),
                contacts: &raw.contacts,
                joints: &raw.joints,
                matrices: raw.matrices.as_ref(),
            },
        )?;
        let fx = Fixture {
            file: file.to_string(),
            name: raw.name,
            description: raw.description.unwrap_or_default(),
            space,
            source,
            cone,
            rows,
            expect: raw.expect,
            stiffness: raw.stiffness,
            warnings,
            mixed_geometry,
            text: text.to_string(),
        };
        // Build once so every kernel-level error surfaces at load time.
        let sys = fx.system(&Settings::DEFAULT)?;
        crate::stiffness::check(file, text, fx.stiffness.as_ref(), &sys)?;
        Ok(fx)
    }

    /// Maps a kernel error to the fixture key (and line) it came from.
    pub fn kernel_error(&self, e: &Error) -> FixtureError {
        kernel_error_at(
            Src {
                file: &self.file,
                text: &self.text,
            },
            e,
        )
    }

    /// The contact and joint geometry, when the fixture gives it (geometry
    /// and mixed fixtures).
    pub fn geometry(&self) -> Option<&caps::Grasp> {
        match &self.source {
            Source::Geometry(g) => Some(g),
            Source::Matrices { .. } => self.mixed_geometry.as_deref(),
        }
    }

    /// Builds G, J and the contact blocks.
    pub fn system(&self, settings: &Settings) -> Result<Box<caps::System>, FixtureError> {
        let mut sys = Box::new(caps::System::new());
        self.system_into(settings, &mut sys)?;
        Ok(sys)
    }

    /// Builds G, J and the contact blocks into `sys`.
    pub fn system_into(
        &self,
        settings: &Settings,
        sys: &mut caps::System,
    ) -> Result<(), FixtureError> {
        match &self.source {
            Source::Geometry(g) => g.system_into(settings, sys),
            Source::Matrices { g, j, contacts } => {
                let gr: Vec<&[f64]> = g.iter().map(|r| r.as_slice()).collect();
                let jr: Vec<&[f64]> = j.iter().map(|r| r.as_slice()).collect();
                let m = grasp_kernel::Matrices {
                    space: self.space,
                    g: &gr,
                    j: &jr,
                    contacts,
                };
                sys.from_matrices(&m, settings)
            }
        }
        .map_err(|e| self.kernel_error(&e))
    }
}

/// Maps a kernel error to the fixture key (and line) it came from.
pub(crate) fn kernel_error_at(src: Src<'_>, e: &Error) -> FixtureError {
    let place = match *e {
        Error::NonFinite { place, field }
        | Error::ZeroVector { place, field }
        | Error::NotUnit { place, field, .. }
        | Error::Negative { place, field }
        | Error::NotInPlane { place, field }
        | Error::TooLarge { place, field, .. } => Some((place, Some(field))),
        Error::NotOrthogonal { contact, .. } => {
            Some((Place::Contact(contact), Some(Field::Tangent)))
        }
        Error::ModelNotPlanar { contact } => Some((Place::Contact(contact), None)),
        Error::MissingContact { joint, .. } => Some((Place::Joint(joint), None)),
        _ => None,
    };
    let (key, line) = match place {
        Some((Place::Contact(i), f)) => (
            format!(
                "contact.{}.{}",
                i + 1,
                f.map_or("model".to_string(), field_key)
            ),
            header_line(src.text, "contact", i),
        ),
        Some((Place::Joint(j), f)) => (
            format!(
                "joint.{}.{}",
                j + 1,
                f.map_or("contacts".to_string(), field_key)
            ),
            header_line(src.text, "joint", j),
        ),
        Some((Place::Object, _)) => ("object_origin".to_string(), None),
        Some((Place::Matrix { name, row, col }, _)) => {
            (format!("matrices.{name}.{}.{}", row + 1, col + 1), None)
        }
        _ => match e {
            Error::Dimension { name, .. } => (format!("matrices.{name}"), None),
            Error::Capacity { .. } => ("contact".to_string(), None),
            _ => (String::new(), None),
        },
    };
    err(src.file, key, line, e.to_string())
}

fn field_key(f: Field) -> String {
    match f {
        Field::Point => "point",
        Field::Normal => "normal",
        Field::Tangent => "tangent",
        Field::Mu => "mu",
        Field::Torsion => "torsion",
        Field::Origin => "origin",
        Field::Axis => "axis",
        Field::ObjectOrigin => "object_origin",
        Field::Entry => "entry",
        Field::Setting => "setting",
    }
    .to_string()
}
