//! How often the exact-cone verdict (`grasp_kernel::exact`) is decided, on
//! 10,000 seeded random sphere grasps (3 to 5 HF / SF contacts, mu uniform
//! in [0.02, 1.5]), each decided verdict checked against Clarabel's
//! second-order-cone program (it panics on a disagreement):
//!
//! ```text
//! cargo run --release -p grasp-kernel --example exact_rate [N]
//! ```
// An example may unwrap and panic: a failure is the point.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::indexing_slicing,
    clippy::panic
)]

#[path = "../tests/exact_common/mod.rs"]
mod exact_common;
#[path = "../tests/oracle/mod.rs"]
mod oracle;
#[path = "../tests/socp/mod.rs"]
mod socp;

use exact_common::{Rng, Tally, check, random_contacts, scaled};

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(10_000);
    let mut rng = Rng(10_000);
    let mut t = Tally::default();
    for i in 0..n {
        let contacts = random_contacts(&mut rng);
        check(&scaled(&contacts, 1.0), &mut t, &format!("grasp {i}"));
    }
    let decided = t.closed + t.not_closed;
    println!(
        "{n} grasps: {} closed, {} not closed, {} undecided ({} at the face capacity); \
         decided {:.2}%, all agreeing with Clarabel",
        t.closed,
        t.not_closed,
        t.undecided,
        t.capped,
        100.0 * decided as f64 / n as f64
    );
    for (g, c) in grasp_kernel::exact::REFINEMENT.iter().zip(t.by_generators) {
        println!("  decided at n_g <= {g}: {c}");
    }
}
