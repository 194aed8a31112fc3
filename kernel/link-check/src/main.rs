//! Links every public kernel entry point, at the shipped capacities, into a
//! `no_std`, `no_main` binary whose panic handler calls a function that is
//! defined nowhere. If any panic path survives optimisation the link fails
//! (undefined symbol `grasp_kernel_reachable_panic`); any allocation fails
//! (no global allocator); any std fails (duplicate `panic_impl`).
#![no_std]
#![no_main]

use core::hint::black_box;
use core::panic::PanicInfo;

use grasp_kernel::{Contact, ContactModel, Joint, Settings, Space, caps};

unsafe extern "C" {
    fn grasp_kernel_reachable_panic() -> !;
}

#[panic_handler]
fn panic(_info: &PanicInfo) -> ! {
    unsafe { grasp_kernel_reachable_panic() }
}

/// Folds a float into the checksum.
fn fold(acc: u64, x: f64) -> u64 {
    acc.rotate_left(5) ^ x.to_bits()
}

fn example_1(models: [ContactModel; 2]) -> caps::Grasp {
    let mut g = caps::Grasp::new(black_box(Space::Spatial));
    let th = black_box([(-0.8, -0.6), (0.8, -0.6)]);
    for (i, (c, s)) in th.into_iter().enumerate() {
        let mut k = Contact::new([c, s, 0.0], [-c, -s, 0.0], models.get(i).copied().unwrap_or(ContactModel::PwoF));
        k.tangent = black_box(Some([s, -c, 0.0]));
        k.mu = black_box(1.0);
        k.torsion = black_box(0.5);
        let _ = g.push_contact(k);
    }
    let z = black_box([0.0, 0.0, 1.0]);
    let _ = g.push_joint(Joint::revolute(black_box([-0.6, -1.7, 0.0]), z, 1));
    let _ = g.push_joint(Joint::revolute(black_box([0.1, -1.8, 0.0]), z, 1));
    let _ = g.push_joint(Joint::revolute(black_box([1.3, -1.6, 0.0]), black_box([0.6, 0.8, 0.0]), 2));
    let _ = g.push_joint(Joint::prismatic(black_box([0.6, 0.8, 0.0]), 2));
    let _ = g.push_joint(Joint::revolute(black_box([1.44, -1.08, 0.0]), z, 2));
    g
}

#[unsafe(no_mangle)]
pub extern "C" fn main(_argc: i32, _argv: *const *const u8) -> i32 {
    let settings = black_box(Settings::DEFAULT);
    let mut acc = 0u64;
    let mut failures = 0u32;
    let mut sys = caps::System::new();
    let mut m = grasp_kernel::Mat::<{ caps::MAT }>::new();
    for models in [
        [ContactModel::SF, ContactModel::HF],
        [ContactModel::PwoF, ContactModel::SF],
    ] {
        let g = black_box(example_1(black_box(models)));
        if let Ok(()) = g.complete_grasp_matrix_t(&settings, &mut m) {
            acc = fold(acc, m.get(3, 5));
        }
        if let Ok(()) = g.complete_hand_jacobian(&settings, &mut m) {
            acc = fold(acc, m.get(8, 3));
        }
        match g.system_into(&settings, &mut sys) {
            Ok(()) => acc = fold(acc, sys.g.get(5, 1) + sys.j.get(1, 0)),
            Err(e) => {
                acc = fold_error(acc, &e);
                failures += 1;
            }
        }
        if let Ok(()) = sys.normal_grasp_matrix(&mut m) {
            acc = fold(acc, m.get(0, 1));
        }
    }
    // Explicit matrices (Example 2, planar).
    let g: [&[f64]; 3] = black_box([
        &[-0.8, -0.6, 1.0, 0.0],
        &[0.6, -0.8, 0.0, 1.0],
        &[1.0, -1.3, 0.0, -1.5],
    ]);
    let hf = (ContactModel::HF, black_box(1.0), 0.0);
    if sys.from_matrices(Space::Planar, &g, &[], &[hf, hf]).is_ok() {
        acc = fold(acc, sys.g.get(2, 1));
    }
    let mut t = grasp_kernel::Mat::<{ caps::MAT }>::new();
    if sys.g.transpose_into(&mut t).is_ok() && sys.g.mul_into(&t, &mut m).is_ok() {
        acc = fold(acc, m.get(0, 0));
    }
    // A bad error path, to link Display and the validation code.
    let mut bad = example_1([ContactModel::HF, ContactModel::HF]);
    if let Some(c) = bad.contacts_mut().first_mut() {
        c.normal = black_box([2.0, 0.0, 0.0]);
    }
    match bad.system_into(&settings, &mut sys) {
        Ok(()) => failures += 1,
        Err(e) => acc = fold_error(acc, &e),
    }
    black_box(acc);
    // Exit 0 when every call that must succeed did, and the bad input failed.
    i32::from(failures != 0)
}

/// Hashes an error's Display text into the checksum.
fn fold_error(acc: u64, e: &grasp_kernel::Error) -> u64 {
    struct Sink(u64);
    impl core::fmt::Write for Sink {
        fn write_str(&mut self, s: &str) -> core::fmt::Result {
            for b in s.bytes() {
                self.0 = self.0.rotate_left(7) ^ u64::from(b);
            }
            Ok(())
        }
    }
    let mut sink = Sink(acc);
    let _ = core::fmt::write(&mut sink, format_args!("{e}"));
    sink.0
}
