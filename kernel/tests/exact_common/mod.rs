//! Shared by the exact-cone tests and the `exact_rate` example: seeded
//! random sphere grasps, the kernel's exact verdict, and its comparison
//! with Clarabel's (`socp/mod.rs`).
// Tests may index, unwrap and panic: a failure is the point.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::indexing_slicing,
    clippy::panic
)]
#![allow(dead_code)]

use crate::oracle::{SphereContact, Sys, sphere_grasp};
use crate::socp;
use grasp_kernel::Settings;
use grasp_kernel::cone::ConeSettings;
use grasp_kernel::exact::{self, ExactClosure, ExactVerdict};
use grasp_kernel::force::CapsForceWorkspace;
use grasp_kernel::simplex::SimplexSettings;
use grasp_kernel::subspace::{self, CapsWorkspace};

#[allow(dead_code)]
#[path = "../common/splitmix.rs"]
mod splitmix;

/// SplitMix64, so the grasps are the same on every run.
pub struct Rng(pub u64);

impl Rng {
    pub fn unit(&mut self) -> f64 {
        (splitmix::splitmix64(&mut self.0) >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.unit()
    }
}

/// A random grasp of the unit sphere: 3 to 5 contacts, HF or SF (upsilon in
/// [0.05, 0.5]), normals tilted up to 0.5 rad, mu uniform in [0.02, 1.5].
pub fn random_contacts(rng: &mut Rng) -> Vec<SphereContact> {
    let n = 3 + (rng.unit() * 3.0) as usize;
    (0..n)
        .map(|_| {
            (
                rng.range(0.0, core::f64::consts::TAU),
                rng.range(-1.2, 1.2),
                rng.range(-0.5, 0.5),
                rng.range(0.02, 1.5),
                rng.range(0.05, 0.5),
                rng.unit() < 0.5,
            )
        })
        .collect()
}

pub fn scaled(contacts: &[SphereContact], s: f64) -> Box<Sys> {
    let c: Vec<SphereContact> = contacts
        .iter()
        .map(|&(a, b, t, mu, tor, sf)| (a, b, t, mu * s, tor, sf))
        .collect();
    sphere_grasp(&c)
}

/// The kernel's exact verdict (b = 1).
pub fn kernel(sys: &Sys) -> ExactClosure {
    let mut sub_ws = Box::new(CapsWorkspace::new());
    let mut ws = Box::new(CapsForceWorkspace::new());
    let s = Settings::DEFAULT;
    let sub = subspace::analyze(sys, &s, &mut sub_ws).unwrap();
    exact::exact_closure(
        sys,
        &sub,
        &s,
        &ConeSettings::DEFAULT,
        &SimplexSettings::DEFAULT,
        &mut ws,
    )
    .unwrap()
}

/// Agreement statistics.
#[derive(Default, Debug)]
pub struct Tally {
    pub closed: usize,
    pub not_closed: usize,
    pub undecided: usize,
    /// Undecided with n_g = 64 beyond the workspace's face capacity.
    pub capped: usize,
    pub by_generators: [usize; 4],
}

/// Checks one grasp: a decided kernel verdict must be Clarabel's.
pub fn check(sys: &Sys, tally: &mut Tally, what: &str) {
    let k = kernel(sys);
    let c = socp::exact_margin(sys, 1.0);
    let clarabel = if c.closed() {
        ExactVerdict::Closed
    } else {
        ExactVerdict::NotClosed
    };
    match k.frictional_form_closure {
        ExactVerdict::Undecided => {
            tally.undecided += 1;
            if k.generators < Some(64) {
                tally.capped += 1;
            }
        }
        v => {
            assert_eq!(
                v, clarabel,
                "{what}: kernel {k:?}, Clarabel t* = {:e} ({:?})",
                c.t, c.status
            );
            if v == ExactVerdict::Closed {
                tally.closed += 1;
            } else {
                tally.not_closed += 1;
            }
            if let Some(n) = k.generators {
                let i = exact::REFINEMENT.iter().position(|&g| n <= g).unwrap();
                tally.by_generators[i] += 1;
            }
        }
    }
}
