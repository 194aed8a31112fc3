//! Links every public kernel entry point, at the shipped capacities, into a
//! `no_std`, `no_main` binary whose panic handler calls a function that is
//! defined nowhere. If any panic path survives optimisation the link fails
//! (undefined symbol `grasp_kernel_reachable_panic`); any allocation fails
//! (no global allocator); any std fails (duplicate `panic_impl`).
//!
//! Running it also measures memory: it prints `size_of` of every workspace
//! and grasp type at the shipped capacities, and the peak stack of each
//! analysis stage and of the whole analysis, measured by painting the stack
//! below the current frame with a pattern, running the stage, and counting
//! the words that were overwritten. The workspaces live in `static`s, as a
//! controller would keep them, so the stack figures are the kernel's own
//! frames.
#![no_std]
#![no_main]

mod single;
mod zero;

use core::cell::UnsafeCell;
use core::fmt::Write;
use core::hint::black_box;
use core::panic::PanicInfo;

use grasp_kernel::caps::{Capacity, Shipped, Small};
use grasp_kernel::closure::{self, Lp1Variant, Lp1Workspace};
use grasp_kernel::cone::{self, ConeSettings};
use grasp_kernel::force::{self, CapsForceWorkspace};
use grasp_kernel::nguyen::{self, NguyenSettings};
use grasp_kernel::simplex::{Relation, SimplexSettings, SimplexWorkspace};
use grasp_kernel::subspace::{self, CapsWorkspace};
use grasp_kernel::svd::SvdWorkspace;
use grasp_kernel::{
    Analyzer, Config, Contact, ContactForceSolver, ContactModel, Grasp, Joint, Mat, Settings,
    Space, caps,
};

unsafe extern "C" {
    fn grasp_kernel_reachable_panic() -> !;
    fn write(fd: i32, buf: *const u8, n: usize) -> isize;
}

#[panic_handler]
fn panic(_info: &PanicInfo) -> ! {
    unsafe { grasp_kernel_reachable_panic() }
}

/// A `static` the single-threaded `main` hands out once, mutably.
struct Global<T>(UnsafeCell<T>);
// SAFETY: the binary is single-threaded; each global is borrowed by one
// stage at a time, never re-entrantly.
unsafe impl<T> Sync for Global<T> {}
impl<T> Global<T> {
    const fn new(v: T) -> Self {
        Self(UnsafeCell::new(v))
    }
    #[allow(clippy::mut_from_ref)]
    fn get(&self) -> &mut T {
        // SAFETY: see the `Sync` impl: no two live borrows of one global.
        unsafe { &mut *self.0.get() }
    }
}

type BigMat = Mat<{ caps::MAT }>;
/// The subspace buffers of `Analyzer<Shipped>`.
const AS: subspace::Sizes = caps::analysis_subspace(caps::CONTACTS, caps::JOINTS);
type AnalyzerBases = subspace::SubspaceBases<{ AS.bases_l }, { AS.bases_q }>;
type AnalyzerScratch =
    subspace::SubspaceScratch<{ AS.scratch }, { AS.svd_u }, { AS.svd_v }, { AS.small }>;
type AnalyzerSvd = SvdWorkspace<{ AS.svd_u }, { AS.svd_v }, { AS.small }>;
/// The composite F at the shipped capacity: 256 face rows x 64 columns.
type FaceMat = Mat<{ force::CAPS_FACES * caps::L }>;

static SYS: Global<caps::System> = Global::new(caps::System::new());
static GRASP: Global<caps::Grasp> = Global::new(caps::Grasp::new(Space::Spatial));
static SUB: Global<CapsWorkspace> = Global::new(CapsWorkspace::new());
static CLOSURE: Global<Lp1Workspace> = Global::new(Lp1Workspace::new());
static FORCE: Global<CapsForceWorkspace> = Global::new(CapsForceWorkspace::new());
static SVD: Global<SvdWorkspace<{ subspace::CAPS_ENTRIES }>> = Global::new(SvdWorkspace::new());
static MAT_A: Global<BigMat> = Global::new(Mat::new());
static MAT_B: Global<BigMat> = Global::new(Mat::new());
static FACES: Global<FaceMat> = Global::new(Mat::new());
static SCRATCH: Global<Mat<{ 2 * subspace::CAPS_ENTRIES }>> = Global::new(Mat::new());
static LP: Global<SimplexWorkspace<256, 32>> = Global::new(SimplexWorkspace::new());
static ANALYZER: Global<Analyzer<Shipped>> = Global::new(Analyzer::new());
static SOLVER: Global<ContactForceSolver<Shipped>> = Global::new(ContactForceSolver::new());
static SMALL_ANALYZER: Global<Analyzer<Small>> = Global::new(Analyzer::new());
static SMALL_SOLVER: Global<ContactForceSolver<Small>> = Global::new(ContactForceSolver::new());
static SMALL_GRASP: Global<<Small as Capacity>::Grasp<f64>> =
    Global::new(Grasp::new(Space::Spatial));

/// stdout through libc's `write`, for the measurements.
struct Out;
impl Write for Out {
    fn write_str(&mut self, s: &str) -> core::fmt::Result {
        // SAFETY: a valid buffer of `s.len()` bytes.
        let n = unsafe { write(1, s.as_ptr(), s.len()) };
        if n < 0 { Err(core::fmt::Error) } else { Ok(()) }
    }
}

/// Folds a float into the checksum.
fn fold(acc: u64, x: f64) -> u64 {
    acc.rotate_left(5) ^ x.to_bits()
}

/// Hashes an error's (or any value's) Display text into the checksum.
fn fold_display(acc: u64, e: &dyn core::fmt::Display) -> u64 {
    struct Sink(u64);
    impl Write for Sink {
        fn write_str(&mut self, s: &str) -> core::fmt::Result {
            for b in s.bytes() {
                self.0 = self.0.rotate_left(7) ^ u64::from(b);
            }
            Ok(())
        }
    }
    let mut sink = Sink(acc);
    let _ = write!(sink, "{e}");
    sink.0
}

/// Example 1 in the scalar `R` (the f64 values rounded to it).
pub(crate) fn example_1<const C: usize, const Q: usize, R: grasp_kernel::Real>(
    g: &mut Grasp<C, Q, R>,
    models: [ContactModel; 2],
) {
    let v = |a: [f64; 3]| black_box(a.map(R::from_f64));
    *g = Grasp::new(black_box(Space::Spatial));
    let th = black_box([(-0.8, -0.6), (0.8, -0.6)]);
    for (i, (c, s)) in th.into_iter().enumerate() {
        let model = models.get(i).copied().unwrap_or(ContactModel::PwoF);
        let mut k = Contact::new(v([c, s, 0.0]), v([-c, -s, 0.0]), model);
        k.tangent = black_box(Some(v([s, -c, 0.0])));
        k.mu = black_box(R::from_f64(1.0));
        k.torsion = black_box(R::from_f64(0.5));
        let _ = g.push_contact(k);
    }
    let z = v([0.0, 0.0, 1.0]);
    let _ = g.push_joint(Joint::revolute(v([-0.6, -1.7, 0.0]), z, 1));
    let _ = g.push_joint(Joint::revolute(v([0.1, -1.8, 0.0]), z, 1));
    let _ = g.push_joint(Joint::revolute(v([1.3, -1.6, 0.0]), v([0.6, 0.8, 0.0]), 2));
    let _ = g.push_joint(Joint::prismatic(v([0.6, 0.8, 0.0]), 2));
    let _ = g.push_joint(Joint::revolute(v([1.44, -1.08, 0.0]), z, 2));
}

/// Exact unit vectors (Pythagorean quadruples), so no square root is needed.
const DIRS: [[f64; 3]; 16] = [
    [1.0 / 3.0, 2.0 / 3.0, 2.0 / 3.0],
    [-2.0 / 3.0, 1.0 / 3.0, 2.0 / 3.0],
    [2.0 / 3.0, -2.0 / 3.0, 1.0 / 3.0],
    [-1.0 / 3.0, -2.0 / 3.0, 2.0 / 3.0],
    [0.6, 0.8, 0.0],
    [-0.8, 0.6, 0.0],
    [0.0, -0.6, 0.8],
    [0.8, 0.0, -0.6],
    [2.0 / 3.0, 1.0 / 3.0, -2.0 / 3.0],
    [-2.0 / 3.0, -2.0 / 3.0, -1.0 / 3.0],
    [1.0 / 3.0, -2.0 / 3.0, -2.0 / 3.0],
    [-1.0 / 3.0, 2.0 / 3.0, -2.0 / 3.0],
    [0.0, 0.0, 1.0],
    [0.0, 0.0, -1.0],
    [1.0, 0.0, 0.0],
    [-0.6, -0.8, 0.0],
];

/// The shipped capacity filled: 16 soft-finger contacts (l = 64) on a
/// sphere-like object with inward normals, 32 joints (n_q = 32).
fn full_capacity(g: &mut caps::Grasp) {
    *g = caps::Grasp::new(black_box(Space::Spatial));
    for (k, d) in black_box(DIRS).into_iter().enumerate() {
        let r = 1.0 + 0.01 * k as f64;
        let mut c = Contact::new(d.map(|x| x * r), d.map(|x| -x), ContactModel::SF);
        c.mu = black_box(0.5);
        c.torsion = black_box(0.1);
        let _ = g.push_contact(c);
    }
    for q in 0..caps::JOINTS {
        let axis = DIRS.get(q % 16).copied().unwrap_or([0.0, 0.0, 1.0]);
        let origin = DIRS
            .get((q * 7) % 16)
            .copied()
            .unwrap_or([0.0; 3])
            .map(|x| 2.0 * x);
        let mask = (0xF00Fu64.rotate_left(q as u32)) & 0xFFFF;
        let j = if q % 5 == 4 {
            Joint::prismatic(axis, mask)
        } else {
            Joint::revolute(origin, axis, mask)
        };
        let _ = g.push_joint(black_box(j));
    }
}

/// Paints the stack below this frame with a pattern and returns the address
/// of this frame (the top of the painted region). Called from `main`, so its
/// frame is where the next stage's frame will begin.
const PAINT: usize = 512 * 1024;
const MAGIC: u64 = 0x5AA5_C33C_0FF0_9669;
const SKIP: usize = 512;

#[inline(never)]
fn paint() -> usize {
    let marker = 0u64;
    let top = core::ptr::addr_of!(marker) as usize & !7;
    let mut p = top - SKIP;
    // Downwards, page after page, so the kernel grows the main stack in order.
    while p > top - PAINT {
        p -= 8;
        // SAFETY: inside the main thread's stack (8 MiB rlimit), below every
        // live frame; nothing else uses this memory until the next call.
        unsafe { (p as *mut u64).write_volatile(MAGIC) };
    }
    black_box(top)
}

/// Bytes of stack below `top` that were written since [`paint`].
#[inline(never)]
fn used(top: usize) -> usize {
    let mut p = top - PAINT;
    // SAFETY: the region `paint` wrote; reading it back.
    while p < top - SKIP && unsafe { (p as *const u64).read_volatile() } == MAGIC {
        p += 8;
    }
    top - p
}

/// Stage 1: geometry into G, J (both examples, the complete matrices).
#[inline(never)]
fn stage_geometry(settings: &Settings, acc: &mut u64) -> u32 {
    let mut failures = 0;
    let (g, sys, m) = (GRASP.get(), SYS.get(), MAT_A.get());
    for models in [
        [ContactModel::SF, ContactModel::HF],
        [ContactModel::PwoF, ContactModel::SF],
    ] {
        example_1(g, black_box(models));
        if g.complete_grasp_matrix_t(settings, m).is_ok() {
            *acc = fold(*acc, m.get(3, 5));
        }
        if g.complete_hand_jacobian(settings, m).is_ok() {
            *acc = fold(*acc, m.get(8, 3));
        }
        match g.system_into(settings, sys) {
            Ok(()) => *acc = fold(*acc, sys.g.get(5, 1) + sys.j.get(1, 0)),
            Err(e) => {
                *acc = fold_display(*acc, &e);
                failures += 1;
            }
        }
        if sys.normal_grasp_matrix(m).is_ok() {
            *acc = fold(*acc, m.get(0, 1));
        }
    }
    // Explicit matrices (Example 2, planar), transpose and product.
    let rows: [&[f64]; 3] = black_box([
        &[-0.8, -0.6, 1.0, 0.0],
        &[0.6, -0.8, 0.0, 1.0],
        &[1.0, -1.3, 0.0, -1.5],
    ]);
    let hf = (ContactModel::HF, black_box(1.0), 0.0);
    if sys
        .from_matrices(
            &grasp_kernel::Matrices {
                space: Space::Planar,
                g: &rows,
                j: &[],
                contacts: &[hf, hf],
            },
            &grasp_kernel::Settings::DEFAULT,
        )
        .is_ok()
    {
        *acc = fold(*acc, sys.g.get(2, 1));
    } else {
        failures += 1;
    }
    let t = MAT_B.get();
    if sys.g.transpose_into(t).is_ok() && sys.g.mul_into(t, m).is_ok() {
        *acc = fold(*acc, m.get(0, 0));
    }
    if let Ok(a) = Mat::<16>::from_rows(&[&[1.0, 2.0], &[3.0, 4.0]]) {
        let mut y = [0.0; 2];
        if a.mul_vec(&[1.0, 1.0], &mut y).is_ok() {
            *acc = fold(*acc, y[0] + a.max_abs());
        }
    }
    // Bad input: every error path and its Display.
    example_1(g, [ContactModel::HF, ContactModel::HF]);
    if let Some(c) = g.contacts_mut().first_mut() {
        c.normal = black_box([2.0, 0.0, 0.0]);
    }
    match g.system_into(settings, sys) {
        Ok(()) => failures += 1,
        Err(e) => *acc = fold_display(*acc, &e),
    }
    if let Some(c) = g.contacts_mut().first_mut() {
        c.normal = [1.0, 0.0, 0.0];
        c.point = black_box([1e300, 0.0, 0.0]);
    }
    match g.system_into(settings, sys) {
        Ok(()) => failures += 1,
        Err(e) => *acc = fold_display(*acc, &e),
    }
    *acc = fold_display(*acc, &grasp_kernel::error::Num(black_box(-1.25e-7)));
    // The full-capacity grasp, left in SYS for the next stages.
    full_capacity(g);
    if g.system_into(settings, sys).is_err() || sys.l() != caps::L || sys.n_q() != caps::JOINTS {
        failures += 1;
    }
    failures
}

/// Stage 2: the subspaces and the least-norm solves (28.24)–(28.27), the
/// SVD itself, and the subspace comparison.
#[inline(never)]
fn stage_subspaces(settings: &Settings, acc: &mut u64) -> u32 {
    let mut failures = 0;
    let (sys, ws) = (SYS.get(), SUB.get());
    match subspace::analyze(sys, settings, ws) {
        Ok(s) => {
            *acc = fold(
                *acc,
                (s.rank.g + s.rank.j + s.nullity.g_jt + s.sweeps) as f64,
            );
            if !s.converged {
                failures += 1;
            }
        }
        Err(_) => failures += 1,
    }
    let mut lambda = [0.0; caps::L];
    let mut small = [0.0; caps::JOINTS];
    let mut nu = [0.0; 6];
    let rhs = black_box([0.25; caps::L]);
    let wrench = black_box([0.0, 0.0, -1.0, 0.1, 0.0, 0.0]);
    let tau = black_box([0.5; caps::JOINTS]);
    let r = [
        subspace::joint_velocity(sys, settings, &rhs, &mut small, ws),
        subspace::object_twist(sys, settings, &rhs, &mut nu, ws),
        subspace::contact_force_for_wrench(sys, settings, &wrench, &mut lambda, ws),
        subspace::contact_force_for_torque(sys, settings, &tau, &mut lambda, ws),
    ];
    for x in r {
        match x {
            Ok(l) => *acc = fold(*acc, l.residual),
            Err(_) => failures += 1,
        }
    }
    *acc = fold(*acc, lambda[0] + small[0] + nu[0]);
    // The SVD directly: G, G^T, a solve, its factors.
    let svd = SVD.get();
    let (a, b) = (MAT_A.get(), MAT_B.get());
    match svd.compute(&sys.g, settings) {
        Ok(s) => *acc = fold(*acc, s.sigma_max),
        Err(_) => failures += 1,
    }
    let mut x = [0.0; caps::L];
    if svd.solve(&wrench, &mut x).is_ok() {
        *acc = fold(*acc, x[1]);
    }
    if svd.null_space_into(a).is_ok() && svd.u_into(b).is_ok() && svd.v_into(b).is_ok() {
        *acc = fold(
            *acc,
            a.get(0, 0) + svd.u_col(0).len() as f64 + svd.v_col(1).len() as f64,
        );
    }
    svd.set_max_sweeps(black_box(60));
    match svd.compute_transpose(&sys.g, settings) {
        Ok(s) => {
            *acc = fold(
                *acc,
                svd.sigma().first().copied().unwrap_or(0.0) + s.rank as f64,
            )
        }
        Err(_) => failures += 1,
    }
    *acc = fold(
        *acc,
        svd.info().sigma_max + svd.ut().get(0, 0) + svd.vt().get(0, 0),
    );
    // N(G) against itself: distance 0.
    if svd.compute(&sys.g, settings).is_ok() && svd.null_space_into(a).is_ok() {
        let scratch = SCRATCH.get();
        match subspace::subspace_distance(a, ws.null_g(), settings, scratch) {
            Ok(d) => *acc = fold(*acc, d),
            Err(_) => failures += 1,
        }
        match subspace::same_subspace(a, ws.null_g(), 1e-9, settings, scratch) {
            Ok(true) => {}
            _ => failures += 1,
        }
    }
    *acc = fold(
        *acc,
        ws.null_j().get(0, 0)
            + ws.null_gt().get(0, 0)
            + ws.null_jt().get(0, 0)
            + ws.null_g_jt().get(0, 0)
            + ws.svd().info().sigma_max,
    );
    failures
}

/// Stage 3: form closure, all three variants, partial rows, the pieces.
#[inline(never)]
fn stage_form_closure(settings: &Settings, lp: &SimplexSettings, acc: &mut u64) -> u32 {
    let mut failures = 0;
    let (sys, ws) = (SYS.get(), CLOSURE.get());
    for v in [
        Lp1Variant::Standard,
        Lp1Variant::Binary,
        Lp1Variant::Signed {
            big: black_box(1e3),
        },
    ] {
        for rows in [None, Some(black_box(&[0usize, 1, 2][..]))] {
            match closure::form_closure(sys, rows, v, settings, lp, ws) {
                Ok(f) => {
                    *acc = fold(*acc, f.d.unwrap_or(-1.0) + f.rank_gn as f64);
                    if let Some(r) = f.reason {
                        *acc = fold_display(*acc, &r);
                    }
                }
                Err(_) => failures += 1,
            }
        }
    }
    match closure::normal_rank(sys, None, settings, &mut ws.svd) {
        Ok(r) => *acc = fold(*acc, r as f64),
        Err(_) => failures += 1,
    }
    match closure::lp1(sys, None, Lp1Variant::Standard, lp, &mut ws.lp) {
        Ok(r) => *acc = fold_display(fold(*acc, r.objective), &r.status),
        Err(_) => failures += 1,
    }
    let mut lambda = [0.0; caps::CONTACTS];
    if closure::lp1_lambda(&ws.lp, Lp1Variant::Standard, &mut lambda).is_err() {
        failures += 1;
    }
    *acc = fold(*acc, lambda[3]);
    // Nguyen's planar tests.
    let pts = black_box([[-1.0, 0.1], [1.0, -0.1], [0.1, 1.0], [-0.1, -1.0]]);
    let nrm = black_box([[1.0, 0.0], [-1.0, 0.0], [0.0, -1.0], [0.0, 1.0]]);
    match nguyen::nguyen_four(&pts, &nrm, settings, &NguyenSettings::DEFAULT) {
        Ok(n) => *acc = fold(*acc, n.margin),
        Err(_) => failures += 1,
    }
    let p2 = black_box([[-1.0, 0.0], [1.0, 0.0]]);
    let n2 = black_box([[1.0, 0.0], [-1.0, 0.0]]);
    match nguyen::nguyen_two_cones(&p2, &n2, &[0.5, 0.5], settings, &NguyenSettings::DEFAULT) {
        Ok(n) => *acc = fold(*acc, n.margin),
        Err(_) => failures += 1,
    }
    // The simplex directly.
    let w = LP.get();
    let ok = w.begin(2).is_ok()
        && w.set_objective(&[1.0, 1.0]).is_ok()
        && w.set_objective_coef(0, 1.0).is_ok()
        && w.set_bounds(1, 0.0, 10.0).is_ok()
        && w.add_row(&[1.0, 2.0], Relation::Le, 4.0).is_ok()
        && w.add_sparse_row(&[(0, 3.0), (1, 1.0)], Relation::Le, 6.0)
            .is_ok()
        && w.add_row_with(Relation::Ge, 0.0, |r| r.fill(1.0)).is_ok();
    match (ok, w.solve(lp)) {
        (true, Ok(r)) => {
            let x1 = w.solution().get(1).copied().unwrap_or(0.0);
            let a0 = w.activities().first().copied().unwrap_or(0.0);
            *acc = fold(*acc, r.objective + w.value(0) + x1 + a0);
            *acc = fold(*acc, (w.n_vars() + w.n_rows() + w.result().pivots) as f64);
        }
        _ => failures += 1,
    }
    failures
}

/// Stage 4: cones, LP2, LP3, force closure and contact forces.
#[inline(never)]
fn stage_force(settings: &Settings, lp: &SimplexSettings, acc: &mut u64) -> u32 {
    let mut failures = 0;
    let (sys, ws, sub_ws) = (SYS.get(), FORCE.get(), SUB.get());
    let cone = black_box(ConeSettings::DEFAULT);
    let (a, f) = (MAT_A.get(), FACES.get());
    if cone::generators(0, ContactModel::SF, Space::Spatial, 0.5, 0.1, &cone, a).is_err()
        || cone::faces(1, ContactModel::HF, Space::Planar, 0.5, 0.0, &cone, a).is_err()
        || cone::friction_constraints(sys, &cone, f).is_err()
    {
        failures += 1;
    }
    let mut e = [0.0; caps::L];
    if cone::normal_selector(sys, &mut e).is_err() {
        failures += 1;
    }
    *acc = fold(
        *acc,
        f.get(3, 0)
            + e[4]
            + cone::generator_count(ContactModel::SF, Space::Spatial, &cone) as f64
            + cone::face_count(ContactModel::SF, Space::Spatial, 0.5, 0.1, &cone) as f64
            + cone::friction_rows(sys, &cone) as f64,
    );
    let sub = match subspace::analyze(sys, settings, sub_ws) {
        Ok(s) => s,
        Err(_) => return failures + 1,
    };
    match force::force_closure(sys, &sub, settings, &cone, lp, ws) {
        Ok(fc) => {
            *acc = fold(*acc, fc.lp2.and_then(|l| l.d).unwrap_or(-1.0));
            if let Some(r) = fc.reason {
                *acc = fold_display(*acc, &r);
            }
        }
        Err(_) => failures += 1,
    }
    for r in [force::lp2(sys, &cone, lp, ws), force::lp3(sys, lp, ws)] {
        match r {
            Ok(o) => *acc = fold(*acc, o.d.unwrap_or(-1.0)),
            Err(_) => failures += 1,
        }
    }
    failures
}

/// The front door at both shipped presets: the full analysis of Example 1
/// (Small) and of the current system (Shipped, explicit matrices), and
/// contact-force cycles.
#[inline(never)]
fn stage_front_door(settings: &Settings, lp: &SimplexSettings, acc: &mut u64) -> u32 {
    let mut failures = 0;
    let config = Config {
        tolerances: *settings,
        cone: black_box(ConeSettings::DEFAULT),
        lp: *lp,
    };
    let g = black_box([0.0, 0.0, -9.81, 0.0, 0.1, 0.0]);
    let small = SMALL_GRASP.get();
    example_1(small, [ContactModel::SF, ContactModel::HF]);
    let (a, s) = (SMALL_ANALYZER.get(), SMALL_SOLVER.get());
    if a.set_config(config).is_err() || s.set_config(config).is_err() {
        failures += 1;
    }
    match a.analyze(small) {
        Ok(r) => *acc = fold(*acc, r.force_closure.d_lp2.unwrap_or(-1.0)),
        Err(_) => failures += 1,
    }
    if a.set_form_rows(Some(&[0, 1])).is_err() || a.analyze(small).is_err() {
        failures += 1;
    }
    let _ = a.set_form_rows(None);
    failures += resist_cycles(s.load(small), s, &g, small.n_q(), acc);
    let (big, sys) = (ANALYZER.get(), SYS.get());
    let rows: [&[f64]; 0] = [];
    let m = grasp_kernel::Matrices {
        space: Space::Planar,
        g: &rows,
        j: &[],
        contacts: &[],
    };
    // Explicit matrices without contacts: an error, never a panic.
    if big.set_config(config).is_err() || big.analyze_matrices(&m).is_ok() {
        failures += 1;
    }
    match big.analyze(GRASP.get()) {
        Ok(r) => *acc = fold(*acc, r.subspaces.rank.g as f64),
        Err(_) => failures += 1,
    }
    let solver = SOLVER.get();
    if solver.set_config(config).is_err() {
        failures += 1;
    }
    failures += resist_cycles(solver.load_system(sys), solver, &g, sys.n_q(), acc);
    failures
}

/// Ten `resist` cycles and ten warm-started `forces` cycles on a loaded
/// solver (any capacity).
fn resist_cycles<K: Capacity>(
    loaded: Result<(), grasp_kernel::Error>,
    s: &mut ContactForceSolver<K>,
    g: &[f64; 6],
    n_q: usize,
    acc: &mut u64,
) -> u32 {
    if loaded.is_err() {
        return 1;
    }
    let mut failures = 0;
    for k in 0..10 {
        match s.resist(g, black_box(16.0 + k as f64)) {
            Ok(c) => {
                let first = c.lambda().first().copied().unwrap_or(0.0);
                let t = c.tau().first().copied().unwrap_or(0.0);
                *acc = fold(*acc, c.margin.unwrap_or(-1.0) + first + t);
            }
            Err(_) => failures += 1,
        }
    }
    // The least grip, warm-started cycle to cycle, with a safety factor
    // and a torque limit on every joint.
    let tau_max = [black_box(50.0); 32];
    let n_q = n_q.min(tau_max.len());
    let request = grasp_kernel::controller::ForceRequest {
        safety: black_box(1.5),
        tau_max: tau_max.get(..n_q).unwrap_or(&[]),
        ..grasp_kernel::controller::ForceRequest::GRIP
    };
    for k in 0..10 {
        let mut gk = *g;
        gk[0] += black_box(0.01 * k as f64);
        match s.forces(&gk, &request) {
            Ok(c) => {
                *acc = fold(
                    *acc,
                    c.grip.unwrap_or(-1.0) + c.tau().first().copied().unwrap_or(0.0),
                )
            }
            Err(_) => failures += 1,
        }
    }
    failures
}

static QWS: Global<grasp_kernel::quality::CapsQualityWorkspace> =
    Global::new(grasp_kernel::quality::CapsQualityWorkspace::new());
static KWS: Global<grasp_kernel::quality::CapsStiffnessWorkspace> =
    Global::new(grasp_kernel::quality::CapsStiffnessWorkspace::new());
static SYN: Global<caps::System> = Global::new(caps::System::new());

#[inline(never)]
fn stage_quality(settings: &Settings, acc: &mut u64) -> u32 {
    use grasp_kernel::quality::*;
    let mut failures = 0;
    let (sys, ws) = (SYS.get(), SUB.get());
    let ranks = match subspace::analyze(sys, settings, ws) {
        Ok(s) => s.rank,
        Err(_) => return 1,
    };
    match quality(sys, &black_box(ranks), settings, QWS.get()) {
        Ok(q) => *acc = fold(*acc, q.sigma_min_g + q.ellipsoid_volume + q.uniformity_ho),
        Err(_) => failures += 1,
    }
    let kq = black_box([2.0; caps::JOINTS]);
    let s = black_box([0.5; caps::JOINTS * 4]);
    let kz = black_box([3.0; 4]);
    let input = StiffnessInput {
        contact: Diagonal::Scalar(black_box(1.0)),
        joint: Diagonal::Each(&kq),
        synergies: Some(Synergies {
            s: &s,
            n_z: 4,
            stiffness: Diagonal::Each(&kz),
        }),
    };
    let mut k: Mat<36> = Mat::new();
    match grasp_stiffness(sys, &input, settings, KWS.get(), &mut k) {
        Ok(_) => *acc = fold(*acc, k.get(2, 3)),
        Err(e) => {
            *acc = fold_display(*acc, &e);
            failures += 1
        }
    }
    let bad = StiffnessInput {
        contact: Diagonal::Scalar(black_box(-1.0)),
        ..input
    };
    match grasp_stiffness(sys, &bad, settings, KWS.get(), &mut k) {
        Ok(_) => failures += 1,
        Err(e) => *acc = fold_display(*acc, &e),
    }
    match synergy_system_into(sys, &s, 4, SYN.get()) {
        Ok(()) => *acc = fold(*acc, SYN.get().j.get(3, 1)),
        Err(_) => failures += 1,
    }
    let m = MAT_A.get();
    if synergy_jacobian_into(sys, &s, 4, m).is_err() {
        failures += 1;
    }
    failures
}

#[inline(never)]
fn all_stages(settings: &Settings, lp: &SimplexSettings, acc: &mut u64) -> u32 {
    stage_geometry(settings, acc)
        + stage_subspaces(settings, acc)
        + stage_form_closure(settings, lp, acc)
        + stage_force(settings, lp, acc)
        + stage_front_door(settings, lp, acc)
        + stage_quality(settings, acc)
}

#[unsafe(no_mangle)]
pub extern "C" fn main(_argc: i32, _argv: *const *const u8) -> i32 {
    let settings = black_box(Settings::DEFAULT);
    let lp = black_box(SimplexSettings::DEFAULT);
    let mut acc = 0u64;
    let mut out = Out;
    let mut failures = zero::at_construction(&mut out);
    // The README's memory tables (scripts/readme-memory.sh copies them).
    let _ = writeln!(
        out,
        "| stage (workspaces in statics) | peak stack (bytes) |"
    );
    let _ = writeln!(out, "|---|---:|");
    let stages: [(&str, fn(&Settings, &SimplexSettings, &mut u64) -> u32); 7] = [
        (
            "geometry: G~, J~, G, J (16 SF contacts, 32 joints)",
            |s, _, a| stage_geometry(s, a),
        ),
        (
            "subspaces, least-norm solves, SVD, subspace distance",
            |s, _, a| stage_subspaces(s, a),
        ),
        (
            "form closure (3 variants, partial rows), Nguyen, simplex",
            stage_form_closure,
        ),
        ("cones, LP2, LP3, force closure", stage_force),
        (
            "`Analyzer::analyze`, `ContactForceSolver::load` / `resist` / `forces` (both presets)",
            stage_front_door,
        ),
        ("quality indices, grasp stiffness, synergies", |s, _, a| {
            stage_quality(s, a)
        }),
        ("all of the above, one call", all_stages),
    ];
    for (name, stage) in stages {
        let top = paint();
        failures += stage(&settings, &lp, &mut acc);
        let _ = writeln!(out, "| {name} | {} |", used(top));
    }
    let _ = writeln!(out);
    let _ = writeln!(out, "| type | size_of (bytes) |");
    let _ = writeln!(out, "|---|---:|");
    let sizes: [(&str, usize); 19] = [
        ("`Analyzer<caps::Shipped>`", size_of::<Analyzer<Shipped>>()),
        (
            "`ContactForceSolver<caps::Shipped>`",
            size_of::<ContactForceSolver<Shipped>>(),
        ),
        ("`Analyzer<caps::Small>`", size_of::<Analyzer<Small>>()),
        (
            "`ContactForceSolver<caps::Small>`",
            size_of::<ContactForceSolver<Small>>(),
        ),
        ("`caps::Grasp` (`Grasp<16, 32>`)", size_of::<caps::Grasp>()),
        (
            "`caps::System` (`System<16, 3072>`)",
            size_of::<caps::System>(),
        ),
        ("`Mat<{caps::MAT}>` (3072 entries)", size_of::<BigMat>()),
        ("`subspace::CapsWorkspace`", size_of::<CapsWorkspace>()),
        (
            "`subspace::SubspaceBases` of `Analyzer<Shipped>`",
            size_of::<AnalyzerBases>(),
        ),
        (
            "`subspace::SubspaceScratch` of `Analyzer<Shipped>` (also LP1's)",
            size_of::<AnalyzerScratch>(),
        ),
        (
            "`svd::SvdWorkspace` of `Analyzer<Shipped>` (in the above)",
            size_of::<AnalyzerSvd>(),
        ),
        (
            "`svd::SvdWorkspace<CAPS_ENTRIES>`",
            size_of::<SvdWorkspace<{ subspace::CAPS_ENTRIES }>>(),
        ),
        ("`closure::Lp1Workspace`", size_of::<Lp1Workspace>()),
        (
            "`force::CapsForceWorkspace`",
            size_of::<CapsForceWorkspace>(),
        ),
        ("`Contact`", size_of::<Contact>()),
        ("`Joint`", size_of::<Joint>()),
        ("`Config`", size_of::<Config>()),
        ("`subspace::Subspaces`", size_of::<subspace::Subspaces>()),
        ("`force::ForceClosure`", size_of::<force::ForceClosure>()),
    ];
    for (name, n) in sizes {
        let _ = writeln!(out, "| {name} | {n} |");
    }
    // The f32 paths, after the tables (which stay f64 only).
    failures += single::stage(&settings);
    let _ = writeln!(out);
    black_box(acc);
    let _ = writeln!(out, "link check: {failures} failures, checksum {acc:016x}");
    // Exit 0 when every call that must succeed did, and the bad input failed.
    i32::from(failures != 0)
}
