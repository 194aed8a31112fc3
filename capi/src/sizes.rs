//! Object sizes and alignments as literal constants, so cbindgen writes
//! them into the header and firmware can declare static storage:
//!
//! ```c
//! static _Alignas(GK_SOLVER_ALIGN) unsigned char mem[GK_SOLVER_SMALL_SIZE];
//! ```
//!
//! A library built with the cargo feature `f32` (the kernel in `f32`) has
//! smaller objects: its constants are the header's `#if defined(GK_F32)`
//! branch, so a C program built against it defines `GK_F32` first
//! (`gk_scalar_bits()` tells which library it links).
//!
//! The test below checks them against `size_of` / `align_of`; when the
//! kernel's types change it fails and prints the new values. The `*_init`
//! functions check the real size at run time, so a stale constant gives
//! `GK_ERR_BUFFER_TOO_SMALL`, never a write out of bounds.

/// Bytes of a grasp at `GK_PRESET_SMALL` (f64 build).
#[cfg(not(feature = "f32"))]
pub const GK_GRASP_SMALL_SIZE: usize = 1240;
/// Bytes of a grasp at `GK_PRESET_SHIPPED` (f64 build).
#[cfg(not(feature = "f32"))]
pub const GK_GRASP_SHIPPED_SIZE: usize = 3768;
/// Bytes of an analyzer at `GK_PRESET_SMALL` (f64 build).
#[cfg(not(feature = "f32"))]
pub const GK_ANALYZER_SMALL_SIZE: usize = 54592;
/// Bytes of an analyzer at `GK_PRESET_SHIPPED` (f64 build).
#[cfg(not(feature = "f32"))]
pub const GK_ANALYZER_SHIPPED_SIZE: usize = 458736;
/// Bytes of a contact-force solver at `GK_PRESET_SMALL` (f64 build).
#[cfg(not(feature = "f32"))]
pub const GK_SOLVER_SMALL_SIZE: usize = 40848;
/// Bytes of a contact-force solver at `GK_PRESET_SHIPPED` (f64 build).
#[cfg(not(feature = "f32"))]
pub const GK_SOLVER_SHIPPED_SIZE: usize = 292096;
/// Bytes of a grasp at `GK_PRESET_SMALL` (f32 build: GK_F32).
#[cfg(feature = "f32")]
pub const GK_GRASP_SMALL_SIZE: usize = 728;
/// Bytes of a grasp at `GK_PRESET_SHIPPED` (f32 build: GK_F32).
#[cfg(feature = "f32")]
pub const GK_GRASP_SHIPPED_SIZE: usize = 2152;
/// Bytes of an analyzer at `GK_PRESET_SMALL` (f32 build: GK_F32).
#[cfg(feature = "f32")]
pub const GK_ANALYZER_SMALL_SIZE: usize = 30432;
/// Bytes of an analyzer at `GK_PRESET_SHIPPED` (f32 build: GK_F32).
#[cfg(feature = "f32")]
pub const GK_ANALYZER_SHIPPED_SIZE: usize = 239528;
/// Bytes of a contact-force solver at `GK_PRESET_SMALL` (f32 build: GK_F32).
#[cfg(feature = "f32")]
pub const GK_SOLVER_SMALL_SIZE: usize = 23128;
/// Bytes of a contact-force solver at `GK_PRESET_SHIPPED` (f32 build: GK_F32).
#[cfg(feature = "f32")]
pub const GK_SOLVER_SHIPPED_SIZE: usize = 155776;
/// Alignment of a grasp (both presets).
pub const GK_GRASP_ALIGN: usize = 8;
/// Alignment of an analyzer (both presets).
pub const GK_ANALYZER_ALIGN: usize = 8;
/// Alignment of a contact-force solver (both presets).
pub const GK_SOLVER_ALIGN: usize = 8;

#[cfg(test)]
mod tests {
    extern crate std;
    use super::*;
    use crate::object::layout;
    use grasp_kernel::caps::{GraspOf, Shipped, Small};
    use grasp_kernel::{Analyzer, ContactForceSolver};

    #[test]
    fn constants_are_the_layouts() {
        let actual = [
            (
                "GK_GRASP_SMALL_SIZE",
                GK_GRASP_SMALL_SIZE,
                layout::<GraspOf<Small, crate::Scalar>>().0,
            ),
            (
                "GK_GRASP_SHIPPED_SIZE",
                GK_GRASP_SHIPPED_SIZE,
                layout::<GraspOf<Shipped, crate::Scalar>>().0,
            ),
            (
                "GK_ANALYZER_SMALL_SIZE",
                GK_ANALYZER_SMALL_SIZE,
                layout::<Analyzer<Small, crate::Scalar>>().0,
            ),
            (
                "GK_ANALYZER_SHIPPED_SIZE",
                GK_ANALYZER_SHIPPED_SIZE,
                layout::<Analyzer<Shipped, crate::Scalar>>().0,
            ),
            (
                "GK_SOLVER_SMALL_SIZE",
                GK_SOLVER_SMALL_SIZE,
                layout::<ContactForceSolver<Small, crate::Scalar>>().0,
            ),
            (
                "GK_SOLVER_SHIPPED_SIZE",
                GK_SOLVER_SHIPPED_SIZE,
                layout::<ContactForceSolver<Shipped, crate::Scalar>>().0,
            ),
            (
                "GK_GRASP_ALIGN",
                GK_GRASP_ALIGN,
                layout::<GraspOf<Small, crate::Scalar>>()
                    .1
                    .max(layout::<GraspOf<Shipped, crate::Scalar>>().1),
            ),
            (
                "GK_ANALYZER_ALIGN",
                GK_ANALYZER_ALIGN,
                layout::<Analyzer<Small, crate::Scalar>>()
                    .1
                    .max(layout::<Analyzer<Shipped, crate::Scalar>>().1),
            ),
            (
                "GK_SOLVER_ALIGN",
                GK_SOLVER_ALIGN,
                layout::<ContactForceSolver<Small, crate::Scalar>>()
                    .1
                    .max(layout::<ContactForceSolver<Shipped, crate::Scalar>>().1),
            ),
        ];
        let wrong: std::vec::Vec<_> = actual.iter().filter(|(_, c, a)| c != a).collect();
        for (name, _, a) in &wrong {
            std::println!("pub const {name}: usize = {a};");
        }
        assert!(
            wrong.is_empty(),
            "capi/src/sizes.rs is stale: use the values printed above"
        );
    }
}
