//! The README's stage table: which criterion group, function and case each
//! row reads, its `grasp-bench icount` stage, and the peer beside it.

/// Where a peer's time comes from.
#[derive(Debug, Clone, Copy)]
pub enum Peer {
    /// No peer for this stage.
    None,
    /// A criterion bench in the same group: (label, function).
    Criterion(&'static str, &'static str),
    /// The numpy/scipy pipeline of `benches/peers/pipeline.py`: its stage name.
    Python(&'static str),
}

/// One row of the README's stage table.
#[derive(Debug, Clone, Copy)]
pub struct Row {
    /// What is timed.
    pub label: &'static str,
    /// Criterion group.
    pub group: &'static str,
    /// Criterion function of the kernel.
    pub function: &'static str,
    /// Case (criterion parameter).
    pub case: &'static str,
    /// `grasp-bench icount` stage of the kernel.
    pub icount: &'static str,
    /// The peer beside it.
    pub peer: Peer,
    /// `grasp-bench icount` stage of the peer, if it is Rust.
    pub peer_icount: Option<&'static str>,
}

const fn row(
    label: &'static str,
    group: &'static str,
    function: &'static str,
    case: &'static str,
    icount: &'static str,
    peer: Peer,
    peer_icount: Option<&'static str>,
) -> Row {
    Row {
        label,
        group,
        function,
        case,
        icount,
        peer,
        peer_icount,
    }
}
pub(crate) const EX1: &str = "example-1-sf-hf";
pub(crate) const EX3: &str = "example-3-hyperstatic";
pub(crate) const BOX7: &str = "box7-pwof";
pub(crate) const CAPS: &str = "caps-16sf-32q";
pub(crate) const CAPS_PWOF: &str = "caps-16pwof";

/// The README's stage table, in order.
pub const ROWS: &[Row] = &[
    row(
        "frames R_i (28.4)",
        "frames",
        "kernel",
        EX1,
        "frames",
        Peer::None,
        None,
    ),
    row(
        "G~^T assembly (28.14)",
        "assembly",
        "gt",
        EX1,
        "gt",
        Peer::None,
        None,
    ),
    row(
        "J~ assembly (28.14)",
        "assembly",
        "jt",
        EX1,
        "jt",
        Peer::None,
        None,
    ),
    row(
        "selection: G, J from geometry (28.18)",
        "selection",
        "kernel",
        EX1,
        "selection",
        Peer::None,
        None,
    ),
    row(
        "SVD of [G; J^T] (13 x 7)",
        "svd",
        "kernel",
        EX1,
        "svd",
        Peer::Criterion("nalgebra SVD", "nalgebra"),
        Some("nalgebra-svd"),
    ),
    row(
        "subspaces + classes",
        "subspaces",
        "kernel",
        EX1,
        "subspaces",
        Peer::Criterion("nalgebra SVD", "nalgebra"),
        Some("nalgebra-subspaces"),
    ),
    row(
        "subspaces + classes",
        "subspaces",
        "kernel",
        EX1,
        "subspaces",
        Peer::Python("subspaces"),
        None,
    ),
    row(
        "LP1, seven contacts",
        "lp1",
        "kernel",
        BOX7,
        "lp1",
        Peer::Criterion("microlp", "microlp"),
        Some("microlp-lp1"),
    ),
    row(
        "LP1, seven contacts",
        "lp1",
        "kernel",
        BOX7,
        "lp1",
        Peer::Python("lp1"),
        None,
    ),
    row(
        "form closure test (rank G_n + LP1)",
        "lp1",
        "form_closure",
        BOX7,
        "form_closure",
        Peer::None,
        None,
    ),
    row(
        "LP2, three HF, n_g = 8",
        "lp2",
        "kernel",
        EX3,
        "lp2",
        Peer::Criterion("microlp", "microlp"),
        Some("microlp-lp2"),
    ),
    row(
        "LP2, three HF, n_g = 8",
        "lp2",
        "kernel",
        EX3,
        "lp2",
        Peer::Criterion("Clarabel", "clarabel"),
        Some("clarabel-lp2"),
    ),
    row(
        "LP2, three HF, n_g = 8",
        "lp2",
        "kernel",
        EX3,
        "lp2",
        Peer::Python("lp2"),
        None,
    ),
    row(
        "LP2, SF + HF",
        "lp2",
        "kernel",
        EX1,
        "lp2",
        Peer::Criterion("microlp", "microlp"),
        Some("microlp-lp2"),
    ),
    row(
        "LP2, SF + HF",
        "lp2",
        "kernel",
        EX1,
        "lp2",
        Peer::Criterion("Clarabel", "clarabel"),
        Some("clarabel-lp2"),
    ),
    row(
        "LP3",
        "lp3",
        "kernel",
        EX1,
        "lp3",
        Peer::Python("lp3"),
        None,
    ),
    row(
        "contact forces for a weight",
        "contact_forces",
        "kernel",
        EX1,
        "contact_forces",
        Peer::None,
        None,
    ),
    row(
        "least grip for a weight, cold",
        "contact_forces",
        "grip_cold",
        EX1,
        "grip_cold",
        Peer::None,
        None,
    ),
    row(
        "least grip, warm cycle (weight turned 1 degree)",
        "contact_forces",
        "grip_warm",
        EX1,
        "grip_warm",
        Peer::None,
        None,
    ),
    row(
        "full analysis (G, J, subspaces, classes, LP1, LP2, LP3)",
        "full",
        "kernel",
        EX1,
        "full",
        Peer::Python("full"),
        None,
    ),
    row(
        "full analysis",
        "full",
        "kernel",
        EX3,
        "full",
        Peer::Python("full"),
        None,
    ),
    row(
        "full analysis",
        "full",
        "kernel",
        BOX7,
        "full",
        Peer::Python("full"),
        None,
    ),
    row(
        "subspaces, capacity (16 SF, 32 joints)",
        "subspaces",
        "kernel",
        CAPS,
        "subspaces",
        Peer::Criterion("nalgebra SVD", "nalgebra"),
        Some("nalgebra-subspaces"),
    ),
    row(
        "LP1, capacity (16 contacts)",
        "lp1",
        "kernel",
        CAPS_PWOF,
        "lp1",
        Peer::Criterion("microlp", "microlp"),
        Some("microlp-lp1"),
    ),
    row(
        "LP2, capacity (16 SF, 256 faces)",
        "lp2",
        "kernel",
        CAPS,
        "lp2",
        Peer::Criterion("microlp", "microlp"),
        Some("microlp-lp2"),
    ),
    row(
        "LP2, capacity (16 SF, 256 faces)",
        "lp2",
        "kernel",
        CAPS,
        "lp2",
        Peer::Criterion("Clarabel", "clarabel"),
        Some("clarabel-lp2"),
    ),
    row(
        "full analysis, capacity (16 SF, 32 joints)",
        "full",
        "kernel",
        CAPS,
        "full",
        Peer::Python("full"),
        None,
    ),
];
/// The (stage, case) pairs `scripts/icount.sh` counts: every row's kernel
/// stage and Rust peer, once each.
pub fn icount_stages() -> Vec<(&'static str, &'static str)> {
    let mut out: Vec<(&str, &str)> = Vec::new();
    for r in ROWS {
        for s in [Some(r.icount), r.peer_icount].into_iter().flatten() {
            if !out.contains(&(s, r.case)) {
                out.push((s, r.case));
            }
        }
    }
    out
}
