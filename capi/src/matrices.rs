//! A grasp given by its matrices G and J (row-major C arrays) instead of
//! its geometry, converted to the kernel's [`grasp_kernel::Matrices`]
//! without allocation.

use grasp_kernel::caps;
use grasp_kernel::error::Item;
use grasp_kernel::{ContactModel, Error, Matrices, Real};

use crate::Scalar;

use crate::grasp;
use crate::object;
use crate::status::{from_error, gk_error_detail};

/// One contact's data when G and J are given directly.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct gk_contact_block {
    /// Contact model, a `gk_model` value (fixes l_i, the columns of G).
    pub model: u32,
    /// Friction coefficient mu_i >= 0.
    pub mu: f64,
    /// Torsional friction coefficient >= 0.
    pub torsion: f64,
}

/// G and J given directly. G is n_nu x l (n_nu = 6 spatial, 3 planar), J
/// is l x n_q, both row-major; l must equal the contacts' l_i summed, in
/// column order of G.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct gk_matrices {
    /// A `gk_space` value.
    pub space: u32,
    /// Number of contacts (entries of `contacts`).
    pub n_c: usize,
    /// The contacts' model, mu and torsion.
    pub contacts: *const gk_contact_block,
    /// Columns of G (rows of J).
    pub l: usize,
    /// n_nu * l doubles, row-major.
    pub g: *const f64,
    /// Columns of J (0: no hand; `j` may then be NULL).
    pub n_q: usize,
    /// l * n_q doubles, row-major.
    pub j: *const f64,
}

const ROWS: usize = caps::L;

/// Entries of the buffers G and J are rounded into in an `f32` build (none
/// in `f64`, where the kernel reads the caller's arrays): 9,728 bytes of
/// stack for the two, at the shipped capacity whatever the preset.
#[cfg(feature = "f32")]
const COPY: (usize, usize) = (6 * ROWS, ROWS * caps::JOINTS);
#[cfg(not(feature = "f32"))]
const COPY: (usize, usize) = (0, 0);

/// `src` in the kernel's scalar: `src` itself in `f64`; rounded into `buf`
/// in `f32` (`buf` holds at least `src.len()` entries: see [`COPY`]).
#[cfg(not(feature = "f32"))]
fn scalars<'a>(src: &'a [f64], _buf: &'a mut [Scalar]) -> &'a [Scalar] {
    src
}

/// `src` in the kernel's scalar, rounded into `buf` (see the `f64` build).
#[cfg(feature = "f32")]
fn scalars<'a>(src: &'a [f64], buf: &'a mut [Scalar]) -> &'a [Scalar] {
    buf.iter_mut()
        .zip(src)
        .for_each(|(d, &s)| *d = Scalar::from_f64(s));
    buf.get(..src.len()).unwrap_or(&[])
}

/// Calls `f` with the kernel view of `m`.
pub(crate) fn with_matrices(
    m: *const gk_matrices,
    f: &mut dyn FnMut(&Matrices<'_, Scalar>) -> Result<(), gk_error_detail>,
) -> Result<(), gk_error_detail> {
    let m = object::read(m)?;
    let space = grasp::space(m.space)?;
    let cap = |item, needed, capacity| {
        from_error(&Error::Capacity {
            item,
            needed,
            capacity,
        })
    };
    if m.n_c > caps::CONTACTS {
        return Err(cap(Item::Contacts, m.n_c, caps::CONTACTS));
    }
    if m.l > ROWS {
        return Err(cap(Item::MatrixEntries, m.l, ROWS));
    }
    if m.n_q > caps::JOINTS {
        return Err(cap(Item::Joints, m.n_q, caps::JOINTS));
    }
    let n_nu = space.n_nu();
    let mut blocks = [(ContactModel::PwoF, Scalar::ZERO, Scalar::ZERO); caps::CONTACTS];
    for (i, b) in blocks.iter_mut().take(m.n_c).enumerate() {
        let c = object::read(m.contacts.wrapping_add(i))?;
        let r = Scalar::from_f64;
        *b = (grasp::model(c.model, i)?, r(c.mu), r(c.torsion));
    }
    let (mut g_buf, mut j_buf) = ([Scalar::ZERO; COPY.0], [Scalar::ZERO; COPY.1]);
    let g = scalars(object::doubles(m.g, n_nu * m.l)?, &mut g_buf);
    let j = scalars(object::doubles(m.j, m.l * m.n_q)?, &mut j_buf);
    let mut g_rows: [&[Scalar]; 6] = [&[]; 6];
    for (r, row) in g_rows.iter_mut().zip(g.chunks_exact(m.l.max(1))) {
        *r = row;
    }
    let mut j_rows: [&[Scalar]; ROWS] = [&[]; ROWS];
    if m.n_q > 0 {
        for (r, row) in j_rows.iter_mut().zip(j.chunks_exact(m.n_q)) {
            *r = row;
        }
    }
    let view = Matrices {
        space,
        g: g_rows.get(..n_nu).unwrap_or(&[]),
        j: if m.n_q > 0 {
            j_rows.get(..m.l).unwrap_or(&[])
        } else {
            &[]
        },
        contacts: blocks.get(..m.n_c).unwrap_or(&[]),
    };
    f(&view)
}
