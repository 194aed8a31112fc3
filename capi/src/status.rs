//! Status codes and error details: every error kind of the kernel
//! ([`grasp_kernel::Error`]) plus the C-side ones (null pointer, misaligned
//! or too-small buffer, enum value out of range). LP outcomes are not
//! errors: they are fields of the results ([`crate::analysis::gk_lp`]).

use core::ffi::c_char;

use grasp_kernel::Error;
use grasp_kernel::error::{Field, Item, Place};

/// What a call returned: `GK_OK` or why it refused its input. A refused
/// call changes no output except the `gk_error_detail`.
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum gk_status {
    /// Success.
    GK_OK = 0,
    /// A required pointer argument was NULL.
    GK_ERR_NULL_POINTER = 1,
    /// A pointer was not aligned for its type (`gk_*_align()`, or 8 for doubles).
    GK_ERR_MISALIGNED = 2,
    /// Caller memory or an output array is smaller than needed
    /// (`expected` and `found` in the detail).
    GK_ERR_BUFFER_TOO_SMALL = 3,
    /// An enum argument or field (preset, space, model, joint kind, basis)
    /// holds a value the header does not define.
    GK_ERR_BAD_ENUM = 4,
    /// The object was not initialised by its `gk_*_init` function.
    GK_ERR_NOT_INITIALIZED = 5,
    /// Two objects of different capacity presets were combined.
    GK_ERR_PRESET_MISMATCH = 6,
    /// `gk_analyzer_basis` before any successful analysis.
    GK_ERR_NO_ANALYSIS = 7,
    /// A NaN or infinite value (kernel `Error::NonFinite`).
    GK_ERR_NON_FINITE = 10,
    /// A normal, tangent or axis of zero length.
    GK_ERR_ZERO_VECTOR = 11,
    /// A normal, tangent or axis not of unit length (`value`: its length).
    GK_ERR_NOT_UNIT = 12,
    /// A value beyond the magnitude limit (`value`: the limit).
    GK_ERR_TOO_LARGE = 13,
    /// A tangent not orthogonal to its normal (`value`: |n . t|).
    GK_ERR_NOT_ORTHOGONAL = 14,
    /// A negative friction or torsion coefficient.
    GK_ERR_NEGATIVE = 15,
    /// A soft-finger contact in a planar grasp.
    GK_ERR_MODEL_NOT_PLANAR = 16,
    /// A planar vector with z != 0, or a planar revolute axis other than +-z.
    GK_ERR_NOT_IN_PLANE = 17,
    /// A joint moves a contact the grasp does not have.
    GK_ERR_MISSING_CONTACT = 18,
    /// A capacity was exceeded (`item`, `expected` = capacity, `found` = needed).
    GK_ERR_CAPACITY = 19,
    /// Two sizes that must agree do not (`matrix`, `expected`, `found`).
    GK_ERR_DIMENSION = 20,
    /// A grasp with no contacts.
    GK_ERR_EMPTY_GRASP = 21,
    /// A setting out of its documented range.
    GK_ERR_BAD_SETTING = 22,
    /// An argument out of its documented range (a force budget).
    GK_ERR_BAD_ARGUMENT = 23,
    /// `gk_solver_resist` or `gk_solver_forces` before a grasp was loaded.
    GK_ERR_NOT_LOADED = 24,
    /// A wrench row out of range or repeated (`row`).
    GK_ERR_BAD_ROW = 25,
    /// A safety factor, force limit or torque limit out of range
    /// (`gk_solver_forces`): `contact` or `joint` names the entry, `setting`
    /// the list ("safety", "f_min", "f_max", "tau_max").
    GK_ERR_BAD_LIMIT = 26,
    /// A kernel error this version of the header does not name.
    GK_ERR_UNKNOWN = 99,
}

/// Which value of a contact, joint or matrix an error is about (`field`
/// of `gk_error_detail`).
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum gk_field {
    /// No field.
    GK_FIELD_NONE = 0,
    /// Contact point.
    GK_FIELD_POINT = 1,
    /// Contact normal.
    GK_FIELD_NORMAL = 2,
    /// Contact tangent.
    GK_FIELD_TANGENT = 3,
    /// Friction coefficient mu.
    GK_FIELD_MU = 4,
    /// Torsional friction coefficient.
    GK_FIELD_TORSION = 5,
    /// Joint origin.
    GK_FIELD_ORIGIN = 6,
    /// Joint axis.
    GK_FIELD_AXIS = 7,
    /// Object origin.
    GK_FIELD_OBJECT_ORIGIN = 8,
    /// An entry of an explicit matrix or wrench (`matrix`, `row`, `col`).
    GK_FIELD_ENTRY = 9,
    /// A setting or argument.
    GK_FIELD_SETTING = 10,
}

/// What a capacity error is about (`item` of `gk_error_detail`).
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum gk_item {
    /// No item.
    GK_ITEM_NONE = 0,
    /// Contacts in a grasp.
    GK_ITEM_CONTACTS = 1,
    /// Joints in a hand.
    GK_ITEM_JOINTS = 2,
    /// Entries of a matrix buffer.
    GK_ITEM_MATRIX_ENTRIES = 3,
    /// Rows of an LP.
    GK_ITEM_LP_ROWS = 4,
    /// Columns of an LP.
    GK_ITEM_LP_COLUMNS = 5,
    /// Generators of a linearised friction cone.
    GK_ITEM_CONE_GENERATORS = 6,
    /// Face rows of all friction cones.
    GK_ITEM_CONE_FACES = 7,
    /// Rows selected for partial closure.
    GK_ITEM_SELECTED_ROWS = 8,
}

/// Where and why a call failed. Indices are 1-based as in the fixtures
/// (contact 1, joint 1, G[1, 1]); 0 means "none".
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct gk_error_detail {
    /// The status the call returned.
    pub status: gk_status,
    /// The contact at fault, 1-based; 0 = none.
    pub contact: u32,
    /// The joint at fault, 1-based; 0 = none.
    pub joint: u32,
    /// The value at fault (a `gk_field` value).
    pub field: u32,
    /// The matrix or vector of an entry error or dimension error, as an
    /// ASCII letter: 'G', 'J', 'g' (the wrench), ...; 0 = none.
    pub matrix: u32,
    /// The entry's row, 1-based; 0 = none.
    pub row: u32,
    /// The entry's column, 1-based; 0 = none.
    pub col: u32,
    /// What overflowed (a `gk_item` value) for `GK_ERR_CAPACITY`.
    pub item: u32,
    /// The size or capacity required; 0 = none.
    pub expected: usize,
    /// The size found or needed; 0 = none.
    pub found: usize,
    /// A number the error reports (a length, |n . t|, a limit); NaN = none.
    pub value: f64,
    /// The setting or argument at fault, as the kernel names it (e.g.
    /// "rank_tol", "cone.generators", "budget"), NUL-terminated; empty = none.
    pub setting: [c_char; 32],
}

impl gk_error_detail {
    /// A detail with nothing but the status.
    pub const fn of(status: gk_status) -> Self {
        Self {
            status,
            contact: 0,
            joint: 0,
            field: 0,
            matrix: 0,
            row: 0,
            col: 0,
            item: 0,
            expected: 0,
            found: 0,
            value: f64::NAN,
            setting: [0; 32],
        }
    }

    /// This detail with `setting` set to `name` (cut to 31 bytes).
    pub fn named(mut self, name: &str) -> Self {
        let room = self.setting.len() - 1;
        for (d, &b) in self.setting.iter_mut().take(room).zip(name.as_bytes()) {
            *d = b as c_char;
        }
        self
    }

    /// A size error: `expected` needed, `found` given.
    pub const fn sizes(status: gk_status, expected: usize, found: usize) -> Self {
        let mut d = Self::of(status);
        d.expected = expected;
        d.found = found;
        d
    }
}

/// 1-based index as `u32` (saturating: no index of a capacity comes near it).
fn one_based(i: usize) -> u32 {
    u32::try_from(i).unwrap_or(u32::MAX - 1).saturating_add(1)
}

fn field(f: Field) -> gk_field {
    match f {
        Field::Point => gk_field::GK_FIELD_POINT,
        Field::Normal => gk_field::GK_FIELD_NORMAL,
        Field::Tangent => gk_field::GK_FIELD_TANGENT,
        Field::Mu => gk_field::GK_FIELD_MU,
        Field::Torsion => gk_field::GK_FIELD_TORSION,
        Field::Origin => gk_field::GK_FIELD_ORIGIN,
        Field::Axis => gk_field::GK_FIELD_AXIS,
        Field::ObjectOrigin => gk_field::GK_FIELD_OBJECT_ORIGIN,
        Field::Entry => gk_field::GK_FIELD_ENTRY,
        Field::Setting => gk_field::GK_FIELD_SETTING,
    }
}

fn item(i: Item) -> gk_item {
    match i {
        Item::Contacts => gk_item::GK_ITEM_CONTACTS,
        Item::Joints => gk_item::GK_ITEM_JOINTS,
        Item::MatrixEntries => gk_item::GK_ITEM_MATRIX_ENTRIES,
        Item::LpRows => gk_item::GK_ITEM_LP_ROWS,
        Item::LpColumns => gk_item::GK_ITEM_LP_COLUMNS,
        Item::ConeGenerators => gk_item::GK_ITEM_CONE_GENERATORS,
        Item::ConeFaces => gk_item::GK_ITEM_CONE_FACES,
        Item::SelectedRows => gk_item::GK_ITEM_SELECTED_ROWS,
    }
}

fn place(d: &mut gk_error_detail, p: Place) {
    match p {
        Place::Contact(i) => d.contact = one_based(i),
        Place::Joint(j) => d.joint = one_based(j),
        Place::Matrix { name, row, col } => {
            d.matrix = u32::from(name);
            d.row = one_based(row);
            d.col = one_based(col);
        }
        Place::Object => d.field = gk_field::GK_FIELD_OBJECT_ORIGIN as u32,
        Place::Setting => d.field = gk_field::GK_FIELD_SETTING as u32,
    }
}

/// The status and detail of a kernel error.
pub fn from_error(e: &Error) -> gk_error_detail {
    use gk_status as S;
    let at = |s: S, p: Place, f: Field| {
        let mut d = gk_error_detail::of(s);
        place(&mut d, p);
        d.field = field(f) as u32;
        d
    };
    match *e {
        Error::NonFinite { place, field } => at(S::GK_ERR_NON_FINITE, place, field),
        Error::ZeroVector { place, field } => at(S::GK_ERR_ZERO_VECTOR, place, field),
        Error::NotUnit { place, field, norm } => {
            let mut d = at(S::GK_ERR_NOT_UNIT, place, field);
            d.value = norm;
            d
        }
        Error::TooLarge {
            place,
            field,
            limit,
        } => {
            let mut d = at(S::GK_ERR_TOO_LARGE, place, field);
            d.value = limit;
            d
        }
        Error::NotOrthogonal { contact, dot } => {
            let mut d = at(
                S::GK_ERR_NOT_ORTHOGONAL,
                Place::Contact(contact),
                Field::Tangent,
            );
            d.value = dot;
            d
        }
        Error::Negative { place, field } => at(S::GK_ERR_NEGATIVE, place, field),
        Error::ModelNotPlanar { contact } => {
            let mut d = gk_error_detail::of(S::GK_ERR_MODEL_NOT_PLANAR);
            d.contact = one_based(contact);
            d
        }
        Error::NotInPlane { place, field } => at(S::GK_ERR_NOT_IN_PLANE, place, field),
        Error::MissingContact { joint, contact } => {
            let mut d = gk_error_detail::of(S::GK_ERR_MISSING_CONTACT);
            d.joint = one_based(joint);
            d.contact = one_based(contact);
            d
        }
        Error::Capacity {
            item: what,
            needed,
            capacity,
        } => {
            let mut d = gk_error_detail::sizes(S::GK_ERR_CAPACITY, capacity, needed);
            d.item = item(what) as u32;
            d
        }
        Error::Dimension {
            name,
            expected,
            found,
        } => {
            let mut d = gk_error_detail::sizes(S::GK_ERR_DIMENSION, expected, found);
            d.matrix = u32::from(name);
            d
        }
        Error::EmptyGrasp => gk_error_detail::of(S::GK_ERR_EMPTY_GRASP),
        Error::BadSetting { name } => {
            at(S::GK_ERR_BAD_SETTING, Place::Setting, Field::Setting).named(name)
        }
        Error::BadArgument { name } => {
            at(S::GK_ERR_BAD_ARGUMENT, Place::Setting, Field::Setting).named(name)
        }
        Error::NotLoaded => gk_error_detail::of(S::GK_ERR_NOT_LOADED),
        Error::BadRow { row } => {
            let mut d = gk_error_detail::of(S::GK_ERR_BAD_ROW);
            d.row = one_based(row);
            d
        }
        Error::BadLimit { place: p, name } => {
            let mut d = gk_error_detail::of(S::GK_ERR_BAD_LIMIT);
            place(&mut d, p);
            d.named(name)
        }
        _ => gk_error_detail::of(S::GK_ERR_UNKNOWN),
    }
}

/// A short static message for a status (NUL-terminated, never freed);
/// "unknown status" for a value that is not a `gk_status`.
#[unsafe(no_mangle)]
pub extern "C" fn gk_status_str(status: u32) -> *const c_char {
    let s = match status {
        0 => c"ok",
        1 => c"a required pointer is NULL",
        2 => c"a pointer is misaligned for its type",
        3 => c"a buffer is too small",
        4 => c"an enum value is out of range",
        5 => c"the object was not initialised by its gk_*_init function",
        6 => c"objects of different capacity presets were combined",
        7 => c"no successful analysis yet",
        10 => c"a value is not finite",
        11 => c"a vector has zero length",
        12 => c"a vector is not unit",
        13 => c"a value exceeds the magnitude limit",
        14 => c"a tangent is not orthogonal to its normal",
        15 => c"a friction coefficient is negative",
        16 => c"the soft-finger model does not exist in a planar grasp",
        17 => c"a vector does not lie in the plane of a planar grasp",
        18 => c"a joint moves a contact the grasp does not have",
        19 => c"a capacity is exceeded",
        20 => c"two sizes that must agree do not",
        21 => c"the grasp has no contacts",
        22 => c"a setting is out of range",
        23 => c"an argument is out of range",
        24 => c"no grasp is loaded",
        25 => c"a wrench row is out of range or repeated",
        26 => c"a safety factor, force limit or torque limit is out of range",
        99 => c"a kernel error this header does not name",
        _ => c"unknown status",
    };
    s.as_ptr()
}
