//! The C API called as C calls it: Example 1 of the chapter (ranks and
//! classes of Part 5, frictional form closure of Part 6), and every kind of
//! bad argument refused with its code.
#![allow(
    clippy::unwrap_used,
    clippy::indexing_slicing,
    clippy::needless_range_loop
)]

extern crate std;

use core::ffi::c_void;
use core::ptr::{null, null_mut};
use std::vec;
use std::vec::Vec;

use crate::analysis::*;
use crate::config::gk_analyzer_set_exact;
use crate::grasp::*;
use crate::object::gk_preset::*;
use crate::solver::*;
use crate::status::gk_status::*;
use crate::status::*;

/// The accuracy the tests ask of the library's scalar: 1e-12 in `f64`, 1e-5
/// in `f32` (about 100 times its epsilon, for these small, well-conditioned
/// grasps).
pub(crate) const TOL: f64 = if core::mem::size_of::<crate::Scalar>() == 4 {
    1e-5
} else {
    1e-12
};

/// 8-aligned heap memory of `bytes` bytes.
pub(crate) fn memory(bytes: usize) -> Vec<u64> {
    vec![0u64; bytes.div_ceil(8)]
}

/// Example 1's joints (chapter-examples.md): origin, axis, moved contacts
/// (bit 0 = contact 1).
pub(crate) fn example_1_joints() -> [([f64; 3], [f64; 3], u64); 5] {
    let z = [0.0, 0.0, 1.0];
    let r = std::f64::consts::FRAC_1_SQRT_2;
    [
        ([-0.6, -1.7, 0.0], z, 1),
        ([0.1, -1.8, 0.0], z, 1),
        ([1.3, -1.6, 0.0], [0.6, 0.8, 0.0], 2),
        (
            [1.3, -1.6, 0.0],
            [0.6 * r + 0.8 * r, 0.8 * r - 0.6 * r, 0.0],
            2,
        ),
        ([1.44, -1.08, 0.0], z, 2),
    ]
}

pub(crate) fn example_1(mem: &mut [u64], preset: u32) -> *mut gk_grasp {
    let mut g = null_mut();
    let size = mem.len() * 8;
    let s = gk_grasp_init(mem.as_mut_ptr().cast(), size, preset, 1, &mut g, null_mut());
    assert_eq!(s, GK_OK);
    let contact = |c: f64, s: f64, model| gk_contact {
        point: [c, s, 0.0],
        normal: [-c, -s, 0.0],
        tangent: [s, -c, 0.0],
        has_tangent: 1,
        model,
        mu: 1.0,
        torsion: 0.5,
    };
    for c in [contact(-0.8, -0.6, 3), contact(0.8, -0.6, 2)] {
        assert_eq!(gk_grasp_add_contact(g, &c, null_mut()), GK_OK);
    }
    let joints = example_1_joints();
    for (origin, axis, contacts) in joints {
        let j = gk_joint {
            kind: 1,
            locked: 0,
            origin,
            axis,
            contacts,
        };
        assert_eq!(gk_grasp_add_joint(g, &j, null_mut()), GK_OK);
    }
    g
}

/// An object placed in `mem` by its `gk_*_init` (which must succeed).
type Init<H> =
    extern "C" fn(*mut c_void, usize, u32, *mut *mut H, *mut gk_error_detail) -> gk_status;

fn placed<H>(init: Init<H>, mem: &mut [u64], preset: u32) -> *mut H {
    let mut h = null_mut();
    let s = init(
        mem.as_mut_ptr().cast(),
        mem.len() * 8,
        preset,
        &mut h,
        null_mut(),
    );
    assert_eq!(s, GK_OK);
    h
}

pub(crate) fn analyzer(mem: &mut [u64], preset: u32) -> *mut gk_analyzer {
    placed(gk_analyzer_init, mem, preset)
}

pub(crate) fn solver(mem: &mut [u64], preset: u32) -> *mut gk_solver {
    placed(gk_solver_init, mem, preset)
}

#[test]
fn example_1_at_both_presets() {
    for preset in [GK_PRESET_SMALL as u32, GK_PRESET_SHIPPED as u32] {
        let mut gm = memory(gk_grasp_size(preset));
        let mut am = memory(gk_analyzer_size(preset));
        let (g, a) = (example_1(&mut gm, preset), analyzer(&mut am, preset));
        let mut out = core::mem::MaybeUninit::<gk_analysis>::uninit();
        assert_eq!(gk_analyze(a, g, out.as_mut_ptr(), null_mut()), GK_OK);
        // SAFETY: gk_analyze returned GK_OK, so it wrote `out`.
        let r = unsafe { out.assume_init() };
        // Part 5 of Example 1 (chapter-examples.md): dims, ranks, classes.
        assert_eq!((r.n_nu, r.n_c, r.l, r.n_q), (6, 2, 7, 5));
        assert_eq!((r.rank_g, r.rank_j, r.rank_gj), (6, 4, 4));
        assert_eq!(
            (r.nullity_j, r.nullity_gt, r.nullity_g, r.nullity_jt),
            (1, 0, 1, 3)
        );
        assert!(r.redundant && r.graspable && r.defective && !r.indeterminate && !r.hyperstatic);
        // Form closure needs rank(G_n) = 6 but two contacts give 2: no LP1.
        assert!(!r.form_closure && !r.has_form_d && r.form_d.is_nan());
        assert_eq!((r.rank_gn, r.form_lp), (2, gk_lp::GK_LP_NOT_SOLVED));
        // Part 6: mu = 1 > 0.75, frictional form closure and force closure.
        assert!(r.frictional_form_closure && r.has_d_lp2 && r.d_lp2 > 0.0 && r.force_closure);
        // N(G) is one vector with G n = 0 (28.67): check against G of (28.65).
        let mut basis = [f64::NAN; 7];
        let mut shape = gk_basis_shape { rows: 0, cols: 0 };
        let s = gk_analyzer_basis(a, 3, basis.as_mut_ptr(), 7, &mut shape, null_mut());
        assert_eq!((s, shape), (GK_OK, gk_basis_shape { rows: 7, cols: 1 }));
        let gt: [[f64; 6]; 7] = [
            [0.8, 0.6, 0.0, 0.0, 0.0, 0.0],
            [-0.6, 0.8, 0.0, 0.0, 0.0, -1.0],
            [0.0, 0.0, 1.0, -0.6, 0.8, 0.0],
            [0.0, 0.0, 0.0, 0.8, 0.6, 0.0],
            [-0.8, 0.6, 0.0, 0.0, 0.0, 0.0],
            [-0.6, -0.8, 0.0, 0.0, 0.0, -1.0],
            [0.0, 0.0, 1.0, -0.6, -0.8, 0.0],
        ];
        for row in 0..6 {
            let gx: f64 = (0..7).map(|k| gt[k][row] * basis[k]).sum();
            assert!(gx.abs() < TOL, "G N(G) != 0 in row {row}: {gx}");
        }
        let norm: f64 = basis.iter().map(|x| x * x).sum();
        assert!((norm - 1.0).abs() < TOL);
    }
}

#[test]
fn bad_arguments_are_codes() {
    let small = GK_PRESET_SMALL as u32;
    let mut gm = memory(gk_grasp_size(small));
    let mut am = memory(gk_analyzer_size(small));
    let mut h = null_mut();
    let mem: *mut c_void = am.as_mut_ptr().cast();
    // Too small, misaligned, NULL, unknown preset.
    assert_eq!(
        gk_analyzer_init(mem, 64, small, &mut h, null_mut()),
        GK_ERR_BUFFER_TOO_SMALL
    );
    let odd = mem.cast::<u8>().wrapping_add(4).cast();
    assert_eq!(
        gk_analyzer_init(odd, am.len() * 8 - 4, small, &mut h, null_mut()),
        GK_ERR_MISALIGNED
    );
    assert_eq!(
        gk_analyzer_init(null_mut(), 1 << 20, small, &mut h, null_mut()),
        GK_ERR_NULL_POINTER
    );
    assert_eq!(
        gk_analyzer_init(mem, am.len() * 8, 7, &mut h, null_mut()),
        GK_ERR_BAD_ENUM
    );
    assert_eq!((gk_analyzer_size(7), gk_analyzer_align(0)), (0, 0));
    // An uninitialised object, and a grasp handed to the analyzer.
    let g = example_1(&mut gm, small);
    let mut out = core::mem::MaybeUninit::<gk_analysis>::uninit();
    let s = gk_analyze(mem.cast(), g, out.as_mut_ptr(), null_mut());
    assert_eq!(s, GK_ERR_NOT_INITIALIZED);
    assert_eq!(
        gk_analyze(g.cast(), g, out.as_mut_ptr(), null_mut()),
        GK_ERR_NOT_INITIALIZED
    );
    // A preset mismatch.
    let shipped = GK_PRESET_SHIPPED as u32;
    let mut big = memory(gk_analyzer_size(shipped));
    let a_big = analyzer(&mut big, shipped);
    assert_eq!(
        gk_analyze(a_big, g, out.as_mut_ptr(), null_mut()),
        GK_ERR_PRESET_MISMATCH
    );
    // No analysis yet: no basis.
    let a = analyzer(&mut am, small);
    let mut shape = gk_basis_shape { rows: 0, cols: 0 };
    let s = gk_analyzer_basis(a, 1, null_mut(), 0, &mut shape, null_mut());
    assert_eq!(s, GK_ERR_NO_ANALYSIS);
    // A NaN, named: contact 1's mu (a third contact, so the grasp changes).
    let mut d = gk_error_detail::of(GK_OK);
    let nan = gk_contact {
        point: [0.0, 1.0, 0.0],
        normal: [0.0, -1.0, 0.0],
        tangent: [0.0; 3],
        has_tangent: 0,
        model: 2,
        mu: f64::NAN,
        torsion: 0.0,
    };
    // Refused when added (the kernel checks a contact when it is pushed).
    assert_eq!(gk_grasp_add_contact(g, &nan, &mut d), GK_ERR_NON_FINITE);
    assert_eq!((d.status, d.contact, d.field), (GK_ERR_NON_FINITE, 3, 4));
    // A bad model enum, 1-based contact (still the third: the NaN one was refused).
    let bad = gk_contact { model: 9, ..nan };
    assert_eq!(gk_grasp_add_contact(g, &bad, &mut d), GK_ERR_BAD_ENUM);
    assert_eq!(d.contact, 3);
    // The solver before a load, with a short lambda buffer afterwards.
    let mut sm = memory(gk_solver_size(small));
    let solver = solver(&mut sm, small);
    let wrench = [0.0, -1.0, 0.0, 0.0, 0.0, 0.0];
    let (mut lambda, mut tau) = ([0.0; 7], [0.0; 5]);
    let mut req = gk_resist_request {
        wrench: wrench.as_ptr(),
        wrench_len: 6,
        budget: 4.0,
        lambda: lambda.as_mut_ptr(),
        lambda_len: 7,
        tau: tau.as_mut_ptr(),
        tau_len: 5,
    };
    let mut f = core::mem::MaybeUninit::<gk_forces>::uninit();
    assert_eq!(
        gk_solver_resist(solver, &req, f.as_mut_ptr(), &mut d),
        GK_ERR_NOT_LOADED
    );
    let mut gm2 = memory(gk_grasp_size(small));
    let g2 = example_1(&mut gm2, small);
    assert_eq!(gk_solver_load(solver, g2, &mut d), GK_OK);
    req.lambda_len = 6;
    let s = gk_solver_resist(solver, &req, f.as_mut_ptr(), &mut d);
    assert_eq!((s, d.expected, d.found), (GK_ERR_BUFFER_TOO_SMALL, 7, 6));
    req.lambda_len = 7;
    req.budget = f64::NAN;
    assert_eq!(
        gk_solver_resist(solver, &req, f.as_mut_ptr(), &mut d),
        GK_ERR_BAD_ARGUMENT
    );
    req.budget = 4.0;
    assert_eq!(
        gk_solver_resist(solver, &req, f.as_mut_ptr(), &mut d),
        GK_OK
    );
    // SAFETY: GK_OK: `f` was written.
    let f = unsafe { f.assume_init() };
    assert_eq!((f.resist, f.l, f.n_q), (gk_resist::GK_RESISTED, 7, 5));
    assert!(f.has_margin && f.margin >= 0.0);
    assert_eq!(
        gk_solver_resist(solver, null(), null_mut(), null_mut()),
        GK_ERR_NULL_POINTER
    );
    // Every status has a message.
    for s in [0u32, 1, 12, 25, 99, 12345] {
        // SAFETY: gk_status_str returns a static NUL-terminated string.
        let msg = unsafe { core::ffi::CStr::from_ptr(gk_status_str(s)) };
        assert!(!msg.to_bytes().is_empty());
    }
}

/// The analyzer's own solver (`gk_analyzer_solver`): the same cycle as a
/// solver object's, unloaded by an analysis, and refused for a handle that
/// is not an analyzer.
#[test]
fn the_analyzers_solver_at_both_presets() {
    for preset in [GK_PRESET_SMALL as u32, GK_PRESET_SHIPPED as u32] {
        let mut gm = memory(gk_grasp_size(preset));
        let mut am = memory(gk_analyzer_size(preset));
        let mut sm = memory(gk_solver_size(preset));
        let (g, a) = (example_1(&mut gm, preset), analyzer(&mut am, preset));
        let alone = solver(&mut sm, preset);
        let mut shared = null_mut();
        assert_eq!(gk_analyzer_solver(a, &mut shared, null_mut()), GK_OK);
        assert_eq!(shared.cast::<c_void>(), a.cast::<c_void>());
        let mut d = gk_error_detail::of(GK_OK);
        assert_eq!(
            gk_analyzer_solver(alone.cast(), &mut shared, &mut d),
            GK_ERR_NOT_INITIALIZED
        );
        assert_eq!(gk_analyzer_solver(a, &mut shared, null_mut()), GK_OK);

        let wrench = [0.0, -1.0, 0.0, 0.0, 0.0, 0.0];
        let cycle = |s: *mut gk_solver| {
            let (mut lambda, mut tau) = ([f64::NAN; 7], [f64::NAN; 5]);
            let req = gk_resist_request {
                wrench: wrench.as_ptr(),
                wrench_len: 6,
                budget: 4.0,
                lambda: lambda.as_mut_ptr(),
                lambda_len: 7,
                tau: tau.as_mut_ptr(),
                tau_len: 5,
            };
            let mut f = core::mem::MaybeUninit::<gk_forces>::uninit();
            let st = gk_solver_resist(s, &req, f.as_mut_ptr(), null_mut());
            // SAFETY: read only on GK_OK, when `f` was written.
            (
                st,
                (st == GK_OK).then(|| unsafe { f.assume_init() }.margin),
                lambda,
            )
        };
        assert_eq!(gk_solver_load(alone, g, null_mut()), GK_OK);
        let (st, margin, lambda) = cycle(alone);
        assert_eq!(st, GK_OK);
        assert_eq!(cycle(shared).0, GK_ERR_NOT_LOADED);
        assert_eq!(gk_solver_load(shared, g, null_mut()), GK_OK);
        let (st2, margin2, lambda2) = cycle(shared);
        assert_eq!((st2, margin2, lambda2), (st, margin, lambda));
        // An analysis unloads it.
        let mut out = core::mem::MaybeUninit::<gk_analysis>::uninit();
        assert_eq!(gk_analyze(a, g, out.as_mut_ptr(), null_mut()), GK_OK);
        assert_eq!(cycle(shared).0, GK_ERR_NOT_LOADED);
    }
}

/// `gk_analyzer_set_exact`: off by default (the `exact_*` fields say not
/// computed), on it gives the kernel analyzer's own exact verdicts and
/// bracket for the same grasp.
#[test]
fn the_exact_cones_when_switched_on() {
    use grasp_kernel::exact::ExactVerdict;
    let small = GK_PRESET_SMALL as u32;
    let mut gm = memory(gk_grasp_size(small));
    let mut am = memory(gk_analyzer_size(small));
    let (g, a) = (example_1(&mut gm, small), analyzer(&mut am, small));
    let run = || {
        let mut out = core::mem::MaybeUninit::<gk_analysis>::uninit();
        assert_eq!(gk_analyze(a, g, out.as_mut_ptr(), null_mut()), GK_OK);
        // SAFETY: GK_OK: `out` was written.
        unsafe { out.assume_init() }
    };
    let off = run();
    assert_eq!(
        off.exact_frictional_form_closure,
        gk_exact::GK_EXACT_NOT_COMPUTED
    );
    assert_eq!(off.exact_force_closure, gk_exact::GK_EXACT_NOT_COMPUTED);
    assert!(!off.has_exact_d && off.exact_d_inscribed.is_nan() && off.exact_generators == 0);
    assert_eq!(gk_analyzer_set_exact(a, true, null_mut()), GK_OK);
    let on = run();

    // The kernel's analyzer on the same grasp, with the exact cones on.
    let mut k = std::boxed::Box::new(grasp_kernel::Analyzer::<
        grasp_kernel::caps::Small,
        crate::Scalar,
    >::new());
    k.set_exact(true);
    let kg = match crate::grasp::grasp_ref(g).unwrap() {
        crate::grasp::GraspRef::Small(kg) => kg,
        crate::grasp::GraspRef::Shipped(_) => unreachable!(),
    };
    let e = k.analyze(kg).unwrap().exact.unwrap();
    let c = |v: ExactVerdict| match v {
        ExactVerdict::Closed => gk_exact::GK_EXACT_CLOSED,
        ExactVerdict::NotClosed => gk_exact::GK_EXACT_NOT_CLOSED,
        ExactVerdict::Undecided => gk_exact::GK_EXACT_UNDECIDED,
    };
    assert_eq!(
        on.exact_frictional_form_closure,
        c(e.frictional_form_closure)
    );
    assert_eq!(on.exact_force_closure, c(e.force_closure));
    assert_eq!(Some(on.exact_generators), e.generators);
    assert!(on.has_exact_d);
    assert_eq!(Some(on.exact_d_inscribed), e.d_inscribed);
    assert_eq!(Some(on.exact_d_circumscribed), e.d_circumscribed);
    // The inscribed cone lies inside the circumscribed one.
    assert!(on.exact_d_inscribed <= on.exact_d_circumscribed);
    // Example 1 at mu = 1 is frictionally form-closed (Part 6), and
    // switching the exact cones on leaves the linearised verdicts alone.
    assert_eq!(on.exact_frictional_form_closure, gk_exact::GK_EXACT_CLOSED);
    assert_eq!(
        (on.d_lp2, on.frictional_form_closure),
        (off.d_lp2, off.frictional_form_closure)
    );
    assert_eq!(
        gk_analyzer_set_exact(null_mut(), true, null_mut()),
        GK_ERR_NULL_POINTER
    );
}
