//! Example 1 of the chapter (a sphere held by two fingers, Figs. 28.11–28.12)
//! on a bare-metal Cortex-M4F or Cortex-M7, as a controller would run it:
//! the [`Analyzer`] in a `static`, the full analysis of every model pair of
//! Table 28.8 and of Part 6, then 100 controller cycles of
//! [`grasp_kernel::ContactForceSolver::resist`] on the analyzer's own solver
//! ([`Analyzer::solver`]: the two share their largest buffers, as they
//! never run at once). Every answer is
//! checked (ranks, nullities, classes, properties, verdicts, LP2's d*,
//! equilibrium of every cycle); the result, the peak stack and the
//! instruction counts go out through semihosting, and qemu exits non-zero
//! on any mismatch.
//!
//! The panic handler calls a function defined nowhere: if any panic path
//! survives optimisation the link fails (`grasp_kernel_reachable_panic`).
//!
//! The scalar of the kernel is chosen once, as [`R`]: `f64` by default,
//! `f32` with `--features f32` (for the Cortex-M4F, whose FPU has single
//! precision only). The chapter's inputs are written in `f64` and rounded to
//! `R`; the answers the kernel reports (d*, margins) are `f64` either way.
//!
//! `scripts/firmware.sh` builds it for both CPUs, at opt-levels 3, s and z
//! and both capacity presets (`--features small`), in `f64` and (on the
//! M4F) in `f32`, and runs it under qemu.
#![no_std]
#![no_main]

mod checks;
mod expected;
mod rt;

use core::cell::UnsafeCell;
use core::fmt::Write;
use core::hint::black_box;
use core::panic::PanicInfo;

use grasp_kernel::{Analyzer, Contact, ContactModel, Joint, Real, Space, caps};

use rt::Out;

#[cfg(feature = "small")]
type K = caps::Small;
#[cfg(not(feature = "small"))]
type K = caps::Shipped;
const PRESET: &str = if cfg!(feature = "small") {
    "Small"
} else {
    "Shipped"
};
/// The kernel's scalar: every analyzer, solver and grasp of the program is
/// in it.
#[cfg(feature = "f32")]
pub type R = f32;
/// The kernel's scalar: every analyzer, solver and grasp of the program is
/// in it.
#[cfg(not(feature = "f32"))]
pub type R = f64;

unsafe extern "C" {
    fn grasp_kernel_reachable_panic() -> !;
}

#[panic_handler]
fn panic(_info: &PanicInfo) -> ! {
    // SAFETY: never defined: a reachable call fails the link.
    unsafe { grasp_kernel_reachable_panic() }
}

/// A `static` the single-threaded program hands out mutably.
pub struct Global<T>(UnsafeCell<T>);
// SAFETY: one thread, no interrupts; each global is borrowed once at a time.
unsafe impl<T> Sync for Global<T> {}
impl<T> Global<T> {
    const fn new(v: T) -> Self {
        Self(UnsafeCell::new(v))
    }
    #[allow(clippy::mut_from_ref)]
    fn get(&self) -> &mut T {
        // SAFETY: see the `Sync` impl.
        unsafe { &mut *self.0.get() }
    }
}

static ANALYZER: Global<Analyzer<K, R>> = Global::new(Analyzer::new());
static GRASP: Global<caps::GraspOf<K, R>> = Global::new(caps::GraspOf::<K, R>::new(Space::Spatial));

/// Example 1's grasp (chapter-examples.md; the fixtures' lengths l1 = 1,
/// l2 = 0.5, l3 = 1.5, l4 = 1, l5 = 0.5, l6 = 0.8, l7 = 0): contacts at
/// theta with cos = -0.8 / 0.8, sin = -0.6 on the unit sphere, n_i =
/// (-cos, -sin, 0), t_i = (sin, -cos, 0) (28.48–28.49); joints 1–2 move
/// contact 1, joints 3–5 contact 2, converted to {N} (28.51–28.58). The
/// values are written in `f64` and rounded to [`R`] (exact for `f64`).
fn example_1(g: &mut caps::GraspOf<K, R>, models: [ContactModel; 2], mu: [f64; 2]) -> bool {
    let r = |v: [f64; 3]| v.map(R::from_f64);
    *g = caps::GraspOf::<K, R>::new(Space::Spatial);
    let mut ok = true;
    for (i, (c, s)) in black_box([(-0.8, -0.6), (0.8, -0.6)])
        .into_iter()
        .enumerate()
    {
        let mut k = Contact::new(r([c, s, 0.0]), r([-c, -s, 0.0]), models[i % 2]);
        k.tangent = Some(r([s, -c, 0.0]));
        k.mu = R::from_f64(mu[i % 2]);
        k.torsion = R::from_f64(0.5);
        ok &= g.push_contact(k).is_ok();
    }
    let z = r([0.0, 0.0, 1.0]);
    let s2 = black_box(core::f64::consts::FRAC_1_SQRT_2);
    let joints = [
        Joint::revolute(r([-0.6, -1.7, 0.0]), z, 0b01),
        Joint::revolute(r([0.1, -1.8, 0.0]), z, 0b01),
        Joint::revolute(r([1.3, -1.6, 0.0]), r([0.6, 0.8, 0.0]), 0b10),
        // z_4 = -(n_2 + t_2) / sqrt 2.
        Joint::revolute(r([1.3, -1.6, 0.0]), r([1.4 * s2, 0.2 * s2, 0.0]), 0b10),
        Joint::revolute(r([1.44, -1.08, 0.0]), z, 0b10),
    ];
    for j in black_box(joints) {
        ok &= g.push_joint(j).is_ok();
    }
    ok
}

#[unsafe(no_mangle)]
extern "C" fn fw_main() -> ! {
    rt::paint_stack();
    let mut out = Out::new();
    let _ = writeln!(
        out,
        "firmware: Example 1, preset {PRESET}, scalar {}",
        R::NAME
    );
    let (a, g) = (ANALYZER.get(), GRASP.get());
    let mut failures = 0u32;
    let mut analysis_ticks = 0u32;
    for case in expected::TABLE_28_8.iter().chain(expected::PART_6.iter()) {
        if !example_1(g, case.models, case.mu) {
            failures += 1;
            let _ = writeln!(out, "FAIL {}: grasp rejected", case.name);
            continue;
        }
        let t0 = rt::ticks();
        let r = a.analyze(black_box(g));
        let t = rt::ticks().wrapping_sub(t0);
        if case.timed {
            analysis_ticks = t;
        }
        failures += match r {
            Ok(r) => checks::analysis(&mut out, case, r),
            Err(e) => {
                let _ = writeln!(out, "FAIL {}: {e}", case.name);
                1
            }
        };
    }
    let ok = example_1(g, [ContactModel::SF, ContactModel::HF], [1.0, 1.0]);
    let s = a.solver();
    let (cycles, cycle_ticks) = if ok && s.load(g).is_ok() {
        checks::cycles(&mut out, s)
    } else {
        let _ = writeln!(out, "FAIL: the solver did not load Example 1");
        (1, 0)
    };
    failures += cycles;
    let peak = rt::peak_stack();
    // u32 throughout: core's u64 formatting keeps a bounds check at
    // opt-level "s" on these 32-bit targets.
    let insns = |t: u32| t.saturating_mul(rt::INSNS_PER_TICK);
    let _ = writeln!(
        out,
        "firmware: peak_stack={peak} bss={} analysis_insns={} cycle_insns={} failures={failures}",
        rt::bss_bytes(),
        insns(analysis_ticks),
        insns(cycle_ticks) / checks::CYCLES as u32,
    );
    let _ = writeln!(
        out,
        "firmware: {}",
        if failures == 0 { "PASS" } else { "FAIL" }
    );
    drop(out);
    rt::exit(failures == 0)
}
