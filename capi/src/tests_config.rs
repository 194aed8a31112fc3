//! The configuration and partial-closure calls of the C API: a setting
//! reaches the kernel (the C result equals the kernel's under the same
//! `Config`), a bad one is refused by name and changes nothing, and the
//! init functions say what memory they need.
#![allow(clippy::unwrap_used, clippy::indexing_slicing)]

extern crate std;

use core::mem::MaybeUninit;
use core::ptr::null_mut;

use grasp_kernel::cone::Approximation;
use grasp_kernel::{Analyzer, Config, caps::Small};

use crate::Scalar;
use crate::analysis::*;
use crate::config::*;
use crate::object::gk_preset::*;
use crate::status::gk_status::*;
use crate::status::*;
use crate::tests::{analyzer, example_1, memory};

fn analyse(a: *mut gk_analyzer, g: *const crate::grasp::gk_grasp) -> gk_analysis {
    let mut out = MaybeUninit::<gk_analysis>::uninit();
    assert_eq!(gk_analyze(a, g, out.as_mut_ptr(), null_mut()), GK_OK);
    // SAFETY: GK_OK: `out` was written.
    unsafe { out.assume_init() }
}

/// The detail's `setting`, as a string.
pub(crate) fn setting(d: &gk_error_detail) -> std::string::String {
    let bytes: std::vec::Vec<u8> = d
        .setting
        .iter()
        .take_while(|&&c| c != 0)
        .map(|&c| c as u8)
        .collect();
    std::string::String::from_utf8(bytes).unwrap()
}

/// The kernel's d_lp2 of Example 1 under `config`, through the Rust API.
fn kernel_d_lp2(config: Config) -> f64 {
    let g = example_grasp();
    let mut a = std::boxed::Box::new(Analyzer::<Small, Scalar>::new());
    a.set_config(config).unwrap();
    let r = a.analyze(&g).unwrap();
    r.force_closure.lp2.unwrap().d.unwrap()
}

/// Example 1 as `tests::example_1` builds it through the C API.
fn example_grasp() -> grasp_kernel::caps::GraspOf<Small, Scalar> {
    use grasp_kernel::{Contact, ContactModel, Joint, Real, Space};
    let mut g = grasp_kernel::caps::GraspOf::<Small, Scalar>::new(Space::Spatial);
    let r = |v: [f64; 3]| v.map(Scalar::from_f64);
    for (c, s, model) in [
        (-0.8, -0.6, ContactModel::SF),
        (0.8, -0.6, ContactModel::HF),
    ] {
        let mut k = Contact::new(r([c, s, 0.0]), r([-c, -s, 0.0]), model);
        k.tangent = Some(r([s, -c, 0.0]));
        (k.mu, k.torsion) = (Scalar::from_f64(1.0), Scalar::from_f64(0.5));
        g.push_contact(k).unwrap();
    }
    let joints = crate::tests::example_1_joints();
    for (origin, axis, contacts) in joints {
        g.push_joint(Joint::revolute(r(origin), r(axis), contacts))
            .unwrap();
    }
    g
}

#[test]
fn a_setting_reaches_the_kernel() {
    let small = GK_PRESET_SMALL as u32;
    let (mut gm, mut am) = (
        memory(crate::grasp::gk_grasp_size(small)),
        memory(gk_analyzer_size(small)),
    );
    let (g, a) = (example_1(&mut gm, small), analyzer(&mut am, small));
    let mut c = MaybeUninit::<gk_config>::uninit();
    assert_eq!(gk_config_default(c.as_mut_ptr()), GK_OK);
    // SAFETY: GK_OK: written.
    let mut c = unsafe { c.assume_init() };
    assert_eq!(c.to_config().unwrap(), Config::default_for::<Scalar>());
    let d_inscribed = analyse(a, g).d_lp2;
    // The circumscribed cone contains the inscribed one: a larger margin,
    // equal to the kernel's own under the same configuration.
    c.cone_approximation = gk_cone_approximation::GK_CONE_CIRCUMSCRIBED as u32;
    c.cone_generators = 16;
    assert_eq!(gk_analyzer_set_config(a, &c, null_mut()), GK_OK);
    let d_circ = analyse(a, g).d_lp2;
    let mut want = Config::default_for::<Scalar>();
    want.cone.approximation = Approximation::Circumscribed;
    want.cone.generators = 16;
    assert!(d_circ > d_inscribed);
    assert_eq!(d_circ, kernel_d_lp2(want));
}

#[test]
fn a_bad_setting_is_refused_by_name_and_changes_nothing() {
    let small = GK_PRESET_SMALL as u32;
    let (mut gm, mut am) = (
        memory(crate::grasp::gk_grasp_size(small)),
        memory(gk_analyzer_size(small)),
    );
    let (g, a) = (example_1(&mut gm, small), analyzer(&mut am, small));
    let before = analyse(a, g);
    let mut c = gk_config::from_config(&Config::default_for::<Scalar>());
    let mut d = gk_error_detail::of(GK_OK);
    c.closed_tol = -1.0;
    assert_eq!(gk_analyzer_set_config(a, &c, &mut d), GK_ERR_BAD_SETTING);
    assert_eq!(setting(&d), "closed_tol");
    c.closed_tol = 1e-9;
    c.cone_approximation = 7;
    assert_eq!(gk_analyzer_set_config(a, &c, &mut d), GK_ERR_BAD_ENUM);
    assert_eq!(setting(&d), "cone_approximation");
    assert_eq!(analyse(a, g).d_lp2, before.d_lp2);
    assert_eq!(
        gk_analyzer_set_config(a, core::ptr::null(), &mut d),
        GK_ERR_NULL_POINTER
    );
}

#[test]
fn partial_form_closure_rows_are_one_based() {
    let small = GK_PRESET_SMALL as u32;
    let (mut gm, mut am) = (
        memory(crate::grasp::gk_grasp_size(small)),
        memory(gk_analyzer_size(small)),
    );
    let (g, a) = (example_1(&mut gm, small), analyzer(&mut am, small));
    let mut d = gk_error_detail::of(GK_OK);
    // Rows 3..6 (f_z, m_x, m_y, m_z): both normals lie in the x-y plane, so
    // the torque row m_z is the only one their normal forces reach among
    // these (each normal passes through the origin: m = p x n = 0 for
    // these contacts, and f_z = 0): rank(G_n) on rows 3..6 is 0.
    assert_eq!(
        gk_analyzer_set_form_rows(a, [3u32, 4, 5, 6].as_ptr(), 4, &mut d),
        GK_OK
    );
    let r = analyse(a, g);
    assert_eq!((r.rank_gn, r.form_closure), (0, false));
    // Rows 1, 2 (f_x, f_y): the two normals (0.8, 0.6) and (-0.8, 0.6) span them.
    assert_eq!(
        gk_analyzer_set_form_rows(a, [1u32, 2].as_ptr(), 2, &mut d),
        GK_OK
    );
    assert_eq!(analyse(a, g).rank_gn, 2);
    // A 0 row is refused at once, with its position; row 7 when analysed.
    assert_eq!(
        gk_analyzer_set_form_rows(a, [1u32, 0].as_ptr(), 2, &mut d),
        GK_ERR_BAD_ROW
    );
    assert_eq!(d.found, 2);
    assert_eq!(
        gk_analyzer_set_form_rows(a, [7u32].as_ptr(), 1, &mut d),
        GK_OK
    );
    let mut out = MaybeUninit::<gk_analysis>::uninit();
    assert_eq!(gk_analyze(a, g, out.as_mut_ptr(), &mut d), GK_ERR_BAD_ROW);
    assert_eq!(d.row, 7);
    let seven = [1u32, 2, 3, 4, 5, 6, 1];
    assert_eq!(
        gk_analyzer_set_form_rows(a, seven.as_ptr(), 7, &mut d),
        GK_ERR_CAPACITY
    );
    // n = 0: all rows again (rank(G_n) = 2 of Example 1).
    assert_eq!(
        gk_analyzer_set_form_rows(a, core::ptr::null(), 0, &mut d),
        GK_OK
    );
    assert_eq!(analyse(a, g).rank_gn, 2);
}

#[test]
fn init_says_what_memory_it_needs() {
    let small = GK_PRESET_SMALL as u32;
    let mut am = memory(gk_analyzer_size(small));
    let (mut h, mut d) = (null_mut(), gk_error_detail::of(GK_OK));
    let s = gk_analyzer_init(am.as_mut_ptr().cast(), 64, small, &mut h, &mut d);
    assert_eq!(
        (s, d.expected, d.found),
        (GK_ERR_BUFFER_TOO_SMALL, gk_analyzer_size(small), 64)
    );
    let odd = am.as_mut_ptr().cast::<u8>().wrapping_add(4).cast();
    let s = gk_analyzer_init(odd, 1 << 20, small, &mut h, &mut d);
    assert_eq!(
        (s, d.expected),
        (GK_ERR_MISALIGNED, gk_analyzer_align(small))
    );
}

/// `object::ZeroNew`'s promise: the analyzer's and the solver's `new()` at
/// both presets is all-zero bytes, so `gk_*_init` may zero memory in place.
/// Read from statics, as `const fn new()` built them (a value moved through
/// the stack may carry stack bytes in its padding; the kernel's link check
/// reads its statics the same way).
#[test]
fn new_is_all_zero_bytes() {
    use grasp_kernel::ContactForceSolver;
    use grasp_kernel::caps::Shipped;
    struct Static<T>(T);
    // SAFETY: only read, by this test.
    unsafe impl<T> Sync for Static<T> {}
    static A1: Static<Analyzer<Small>> = Static(Analyzer::new());
    static A2: Static<Analyzer<Shipped>> = Static(Analyzer::new());
    static S1: Static<ContactForceSolver<Small>> = Static(ContactForceSolver::new());
    static S2: Static<ContactForceSolver<Shipped>> = Static(ContactForceSolver::new());
    fn first_non_zero<T>(v: &Static<T>) -> Option<usize> {
        let n = core::mem::size_of::<T>();
        let p = core::ptr::from_ref(&v.0).cast::<u8>();
        // SAFETY: n bytes of a static, never written.
        (0..n).find(|&k| unsafe { p.add(k).read_volatile() } != 0)
    }
    assert_eq!(first_non_zero(&A1), None, "Analyzer<Small>");
    assert_eq!(first_non_zero(&A2), None, "Analyzer<Shipped>");
    assert_eq!(first_non_zero(&S1), None, "ContactForceSolver<Small>");
    assert_eq!(first_non_zero(&S2), None, "ContactForceSolver<Shipped>");
}
