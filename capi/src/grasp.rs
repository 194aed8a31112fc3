//! Building a grasp from its geometry (section 28.2): the space, contacts
//! (point, normal, optional tangent, model, mu, torsion), joints (kind,
//! origin, axis, moved contacts) and the object origin. Values are checked
//! when the grasp is analysed or loaded, with the contact or joint named.

use core::ffi::c_void;

use grasp_kernel::caps::{GraspOf, Shipped, Small};
use grasp_kernel::{Contact, ContactModel, Grasp, Joint, JointKind, Real, Space};

use crate::Scalar;
use crate::object::{self, Kind, gk_preset};
use crate::status::{gk_error_detail, gk_status};

/// A grasp in caller memory (opaque; see `gk_grasp_init`).
pub struct gk_grasp {
    _opaque: [u8; 0],
}

/// Spatial (n_nu = 6) or planar (n_nu = 3) grasp.
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum gk_space {
    /// Wrenches (fx, fy, fz, mx, my, mz).
    GK_SPACE_SPATIAL = 1,
    /// Wrenches (fx, fy, mz); every vector has z = 0.
    GK_SPACE_PLANAR = 2,
}

/// Contact models of section 28.3 (Table 28.2).
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum gk_model {
    /// Point contact without friction (l_i = 1).
    GK_MODEL_PWOF = 1,
    /// Hard finger (l_i = 3, planar 2).
    GK_MODEL_HF = 2,
    /// Soft finger (l_i = 4; spatial only).
    GK_MODEL_SF = 3,
}

/// Joint kinds of (28.8).
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum gk_joint_kind {
    /// Rotation about the axis through the origin.
    GK_JOINT_REVOLUTE = 1,
    /// Translation along the axis (the origin is ignored).
    GK_JOINT_PRISMATIC = 2,
}

/// One contact, all vectors in the palm frame {N}.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct gk_contact {
    /// Contact point c_i (planar: z = 0).
    pub point: [f64; 3],
    /// Unit normal n_i, pointing into the object.
    pub normal: [f64; 3],
    /// Unit tangent t_i orthogonal to n_i, used when `has_tangent` != 0.
    pub tangent: [f64; 3],
    /// Non-zero: `tangent` is given; 0: the kernel's default tangent.
    pub has_tangent: u32,
    /// Contact model, a `gk_model` value.
    pub model: u32,
    /// Coulomb friction coefficient mu_i >= 0 (ignored for PwoF).
    pub mu: f64,
    /// Torsional friction coefficient >= 0 (SF only).
    pub torsion: f64,
}

/// One joint of the hand, vectors in {N}.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct gk_joint {
    /// Joint kind, a `gk_joint_kind` value.
    pub kind: u32,
    /// Non-zero: the joint is locked (its column leaves J).
    pub locked: u32,
    /// Origin zeta_j (revolute joints).
    pub origin: [f64; 3],
    /// Unit axis z_j (planar revolute joints: +z or -z).
    pub axis: [f64; 3],
    /// The contacts this joint moves, as a bit mask: bit 0 (value 1) is
    /// contact 1, bit k is contact k + 1. A joint naming a contact the
    /// grasp does not have is `GK_ERR_MISSING_CONTACT` at analysis.
    pub contacts: u64,
}

/// The kernel space of a C value.
pub(crate) fn space(s: u32) -> Result<Space, gk_error_detail> {
    match s {
        1 => Ok(Space::Spatial),
        2 => Ok(Space::Planar),
        _ => Err(gk_error_detail::of(gk_status::GK_ERR_BAD_ENUM)),
    }
}

/// The kernel contact model of a C value.
pub(crate) fn model(m: u32, contact: usize) -> Result<ContactModel, gk_error_detail> {
    match m {
        1 => Ok(ContactModel::PwoF),
        2 => Ok(ContactModel::HF),
        3 => Ok(ContactModel::SF),
        _ => {
            let mut d = gk_error_detail::of(gk_status::GK_ERR_BAD_ENUM);
            d.contact = u32::try_from(contact)
                .unwrap_or(u32::MAX - 1)
                .saturating_add(1);
            Err(d)
        }
    }
}

fn size_align(preset: u32) -> (usize, usize) {
    match object::preset(preset) {
        Ok(gk_preset::GK_PRESET_SMALL) => object::layout::<GraspOf<Small, crate::Scalar>>(),
        Ok(gk_preset::GK_PRESET_SHIPPED) => object::layout::<GraspOf<Shipped, crate::Scalar>>(),
        Err(_) => (0, 0),
    }
}

/// Bytes a grasp of `preset` (a `gk_preset` value) needs; 0 for an
/// unknown preset. Equal to `GK_GRASP_SMALL_SIZE` / `GK_GRASP_SHIPPED_SIZE`.
#[unsafe(no_mangle)]
pub extern "C" fn gk_grasp_size(preset: u32) -> usize {
    size_align(preset).0
}

/// Alignment a grasp's memory needs; 0 for an unknown preset.
#[unsafe(no_mangle)]
pub extern "C" fn gk_grasp_align(preset: u32) -> usize {
    size_align(preset).1
}

/// Places an empty grasp of `preset` in `space` (a `gk_space` value), with
/// object origin (0, 0, 0), into the caller's `mem` of `size` bytes
/// (aligned to `gk_grasp_align`). On success `*out` is the handle (the same
/// address as `mem`). Calling it again on the same memory empties the grasp.
/// On error `*detail` (when non-NULL) says why: for a too-small or
/// misaligned `mem`, `expected` is the size or alignment needed.
#[unsafe(no_mangle)]
pub extern "C" fn gk_grasp_init(
    mem: *mut c_void,
    size: usize,
    preset: u32,
    space: u32,
    out: *mut *mut gk_grasp,
    detail: *mut gk_error_detail,
) -> gk_status {
    let r = (|| {
        let p = object::preset(preset)?;
        let s = self::space(space)?;
        object::check_ptr(out)?;
        match p {
            gk_preset::GK_PRESET_SMALL => object::place(mem, size, Kind::Grasp, p, || {
                GraspOf::<Small, crate::Scalar>::new(s)
            })?,
            gk_preset::GK_PRESET_SHIPPED => object::place(mem, size, Kind::Grasp, p, || {
                GraspOf::<Shipped, crate::Scalar>::new(s)
            })?,
        }
        object::write(out, mem.cast::<gk_grasp>())
    })();
    object::finish(r, detail)
}

/// Runs `f` on the grasp behind `h` at its preset.
pub(crate) fn with_grasp_mut(
    h: *mut gk_grasp,
    f: &mut dyn FnMut(GraspMut<'_>) -> Result<(), gk_error_detail>,
) -> Result<(), gk_error_detail> {
    let p = object::tag(h.cast(), Kind::Grasp)?;
    match p {
        // SAFETY: `tag` checked a grasp of this preset is there; the call
        // holds the only reference for its duration.
        gk_preset::GK_PRESET_SMALL => f(GraspMut::Small(unsafe { object::value_mut(h.cast()) })),
        // SAFETY: as above.
        gk_preset::GK_PRESET_SHIPPED => {
            f(GraspMut::Shipped(unsafe { object::value_mut(h.cast()) }))
        }
    }
}

/// A grasp of either preset, borrowed mutably.
pub(crate) enum GraspMut<'a> {
    Small(&'a mut GraspOf<Small, crate::Scalar>),
    Shipped(&'a mut GraspOf<Shipped, crate::Scalar>),
}

/// A grasp of either preset, borrowed.
pub(crate) enum GraspRef<'a> {
    Small(&'a GraspOf<Small, crate::Scalar>),
    Shipped(&'a GraspOf<Shipped, crate::Scalar>),
}

/// The grasp behind a handle, at its preset.
pub(crate) fn grasp_ref<'a>(h: *const gk_grasp) -> Result<GraspRef<'a>, gk_error_detail> {
    let p = object::tag(h.cast(), Kind::Grasp)?;
    Ok(match p {
        // SAFETY: `tag` checked a grasp of this preset is there; only
        // shared references are made during the call.
        gk_preset::GK_PRESET_SMALL => GraspRef::Small(unsafe { object::value_ref(h.cast()) }),
        // SAFETY: as above.
        gk_preset::GK_PRESET_SHIPPED => GraspRef::Shipped(unsafe { object::value_ref(h.cast()) }),
    })
}

fn push_contact<const C: usize, const Q: usize>(
    g: &mut Grasp<C, Q, Scalar>,
    c: &gk_contact,
) -> Result<(), gk_error_detail> {
    let v = |a: [f64; 3]| a.map(Scalar::from_f64);
    let mut k = Contact::new(v(c.point), v(c.normal), model(c.model, g.contacts().len())?);
    k.tangent = (c.has_tangent != 0).then_some(v(c.tangent));
    k.mu = Scalar::from_f64(c.mu);
    k.torsion = Scalar::from_f64(c.torsion);
    g.push_contact(k).map_err(|e| crate::status::from_error(&e))
}

fn push_joint<const C: usize, const Q: usize>(
    g: &mut Grasp<C, Q, Scalar>,
    j: &gk_joint,
) -> Result<(), gk_error_detail> {
    let kind = match j.kind {
        1 => JointKind::Revolute,
        2 => JointKind::Prismatic,
        _ => {
            let mut d = gk_error_detail::of(gk_status::GK_ERR_BAD_ENUM);
            d.joint = u32::try_from(g.joints().len())
                .unwrap_or(u32::MAX - 1)
                .saturating_add(1);
            return Err(d);
        }
    };
    let joint = Joint {
        kind,
        origin: j.origin.map(Scalar::from_f64),
        axis: j.axis.map(Scalar::from_f64),
        contacts: j.contacts,
        locked: j.locked != 0,
    };
    g.push_joint(joint)
        .map_err(|e| crate::status::from_error(&e))
}

/// Appends a contact (it becomes contact n_c + 1). `GK_ERR_CAPACITY` past
/// the preset's contacts; the contact's values are checked here with the
/// default tolerances (a bad one is refused, named in `detail`) and again at
/// analysis.
#[unsafe(no_mangle)]
pub extern "C" fn gk_grasp_add_contact(
    grasp: *mut gk_grasp,
    contact: *const gk_contact,
    detail: *mut gk_error_detail,
) -> gk_status {
    let r = object::read(contact).and_then(|c| {
        with_grasp_mut(grasp, &mut |g| match g {
            GraspMut::Small(g) => push_contact(g, &c),
            GraspMut::Shipped(g) => push_contact(g, &c),
        })
    });
    object::finish(r, detail)
}

/// Appends a joint (it becomes joint n_q + 1). `GK_ERR_CAPACITY` past the
/// preset's joints; values are checked at analysis.
#[unsafe(no_mangle)]
pub extern "C" fn gk_grasp_add_joint(
    grasp: *mut gk_grasp,
    joint: *const gk_joint,
    detail: *mut gk_error_detail,
) -> gk_status {
    let r = object::read(joint).and_then(|j| {
        with_grasp_mut(grasp, &mut |g| match g {
            GraspMut::Small(g) => push_joint(g, &j),
            GraspMut::Shipped(g) => push_joint(g, &j),
        })
    });
    object::finish(r, detail)
}

/// Sets the object origin p (3 doubles; planar: z = 0), the point about
/// which wrenches are taken (28.6). Checked at analysis.
#[unsafe(no_mangle)]
pub extern "C" fn gk_grasp_set_object_origin(
    grasp: *mut gk_grasp,
    origin: *const f64,
    detail: *mut gk_error_detail,
) -> gk_status {
    let r = object::doubles(origin, 3).and_then(|o| {
        let p = [o.first().copied(), o.get(1).copied(), o.get(2).copied()];
        let [Some(x), Some(y), Some(z)] = p else {
            return Err(gk_error_detail::of(gk_status::GK_ERR_NULL_POINTER));
        };
        let p = [x, y, z].map(Scalar::from_f64);
        with_grasp_mut(grasp, &mut |g| {
            match g {
                GraspMut::Small(g) => g.object_origin = p,
                GraspMut::Shipped(g) => g.object_origin = p,
            }
            Ok(())
        })
    });
    object::finish(r, detail)
}
