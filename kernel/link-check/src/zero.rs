//! Every `const fn new()` of the kernel builds all-zero bytes, so a
//! firmware's workspaces land in `.bss`: the statics of the link check are
//! read as the program image holds them, before any stage writes them.

use core::fmt::Write;

use crate::{
    ANALYZER, CLOSURE, FORCE, GRASP, Global, KWS, LP, MAT_A, Out, QWS, SMALL_ANALYZER, SMALL_GRASP,
    SMALL_SOLVER, SOLVER, SUB, SVD, SYS, single,
};

/// 1 (and a line on `out`) when the bytes of `g` are not all zero. Run
/// before any stage touches the statics, it checks that every `const fn
/// new()` of the kernel builds all-zero bytes, so a firmware's workspaces
/// land in `.bss` (no copy in flash, nothing copied at start-up). The bytes
/// are read as the program image holds them, padding included.
fn not_zero<T>(name: &str, g: &Global<T>, out: &mut Out) -> u32 {
    let p = g.0.get() as *const u8;
    let n = size_of::<T>();
    // SAFETY: `n` bytes of a static, read before anything writes it.
    match (0..n).find(|&k| unsafe { p.add(k).read_volatile() } != 0) {
        None => 0,
        Some(k) => {
            let _ = writeln!(
                out,
                "not all-zero at construction: {name} (byte {k} of {n})"
            );
            1
        }
    }
}

/// Every static above, as `const fn new()` made it.
pub fn at_construction(out: &mut Out) -> u32 {
    not_zero("caps::System", &SYS, out)
        + not_zero("caps::Grasp", &GRASP, out)
        + not_zero("subspace::CapsWorkspace", &SUB, out)
        + not_zero("closure::Lp1Workspace", &CLOSURE, out)
        + not_zero("force::CapsForceWorkspace", &FORCE, out)
        + not_zero("SvdWorkspace", &SVD, out)
        + not_zero("Mat", &MAT_A, out)
        + not_zero("SimplexWorkspace", &LP, out)
        + not_zero("Analyzer<Shipped>", &ANALYZER, out)
        + not_zero("ContactForceSolver<Shipped>", &SOLVER, out)
        + not_zero("Analyzer<Small>", &SMALL_ANALYZER, out)
        + not_zero("ContactForceSolver<Small>", &SMALL_SOLVER, out)
        + not_zero("Grasp<Small>", &SMALL_GRASP, out)
        + not_zero("quality::CapsQualityWorkspace", &QWS, out)
        + not_zero("quality::CapsStiffnessWorkspace", &KWS, out)
        + not_zero("SvdWorkspace<f32>", &single::SVD32, out)
        + not_zero("Mat<f32>", &single::MAT32, out)
        + not_zero("SimplexWorkspace<f32>", &single::DENSE32, out)
}
