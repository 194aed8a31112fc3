//! A hand controller's contact-force loop, as an embedded controller would
//! write it: the solver lives in a `static` (no heap, no `unsafe`), behind a
//! `critical_section` mutex shared with the code that loads new geometry.
//!
//! Example 1 of the chapter (a sphere held by two fingers, contact 1 soft,
//! contact 2 hard, five joints) resists its own weight while the gravity
//! direction swings slowly in the x-y plane, 30 degrees either side of -y
//! over 1,000 cycles, as if the hand tilted the object. Prints how many cycles were
//! resisted, the last cycle's contact forces and joint loads, and the median
//! and worst cycle time.
//!
//! `cargo run --release -p grasp-kernel --example controller`
#![forbid(unsafe_code)]

use core::cell::RefCell;
use std::time::Instant;

use critical_section::Mutex;
use grasp_kernel::caps::{GraspOf, Small};
use grasp_kernel::{Contact, ContactForceSolver, ContactModel, Error, Joint, Resist, Space};

/// The solver a controller keeps for the whole run: zero-initialised at
/// compile time, about 41 KB of `.bss`.
static SOLVER: Mutex<RefCell<ContactForceSolver<Small>>> =
    Mutex::new(RefCell::new(ContactForceSolver::new()));

/// Cycles of the loop.
const CYCLES: usize = 1000;
/// Mass of the sphere (kg) and gravity (m/s^2).
const MASS: f64 = 0.1;
const GRAVITY: f64 = 9.81;

/// Example 1's grasp: contacts at (-0.8, -0.6, 0) (SF) and (0.8, -0.6, 0)
/// (HF) on the unit sphere, normals into the object, mu = 1, upsilon = 0.5;
/// joints 1-2 move contact 1, joints 3-5 move contact 2.
fn example_1() -> Result<GraspOf<Small>, Error> {
    let mut g = GraspOf::<Small>::new(Space::Spatial);
    for (c, s, model) in [
        (-0.8, -0.6, ContactModel::SF),
        (0.8, -0.6, ContactModel::HF),
    ] {
        let mut k = Contact::new([c, s, 0.0], [-c, -s, 0.0], model);
        k.tangent = Some([s, -c, 0.0]);
        k.mu = 1.0;
        k.torsion = 0.5;
        g.push_contact(k)?;
    }
    let z = [0.0, 0.0, 1.0];
    g.push_joint(Joint::revolute([-0.6, -1.7, 0.0], z, 0b01))?;
    g.push_joint(Joint::revolute([0.1, -1.8, 0.0], z, 0b01))?;
    g.push_joint(Joint::revolute([1.3, -1.6, 0.0], [0.6, 0.8, 0.0], 0b10))?;
    g.push_joint(Joint::revolute(
        [1.3, -1.6, 0.0],
        [0.98994949, 0.14142136, 0.0],
        0b10,
    ))?;
    g.push_joint(Joint::revolute([1.44, -1.08, 0.0], z, 0b10))?;
    Ok(g)
}

/// One cycle: the weight turned by `angle` (radians) in the x-y plane.
fn cycle(angle: f64, lambda: &mut [f64; 7], tau: &mut [f64; 5]) -> Result<Resist, Error> {
    let w = MASS * GRAVITY;
    let g = [w * angle.sin(), -w * angle.cos(), 0.0, 0.0, 0.0, 0.0];
    critical_section::with(|cs| {
        let mut solver = SOLVER.borrow_ref_mut(cs);
        // Normal forces of at most 4 |g| in all: the grip a controller allows.
        let f = solver.resist(&g, 4.0 * w)?;
        lambda.iter_mut().zip(f.lambda()).for_each(|(d, s)| *d = *s);
        tau.iter_mut().zip(f.tau()).for_each(|(d, s)| *d = *s);
        Ok(f.status)
    })
}

fn main() -> Result<(), Error> {
    let grasp = example_1()?;
    // When the geometry changes (here once): G, J and the friction faces.
    critical_section::with(|cs| SOLVER.borrow_ref_mut(cs).load(&grasp))?;
    let (mut lambda, mut tau) = ([0.0; 7], [0.0; 5]);
    // One untimed cycle first: it touches the static's pages for the first time.
    cycle(0.0, &mut lambda, &mut tau)?;
    let mut times = Vec::with_capacity(CYCLES);
    let mut resisted = 0;
    for k in 0..CYCLES {
        let phase = 2.0 * core::f64::consts::PI * k as f64 / CYCLES as f64;
        let angle = 30f64.to_radians() * phase.sin();
        let t0 = Instant::now();
        let status = cycle(angle, &mut lambda, &mut tau)?;
        times.push(t0.elapsed());
        resisted += usize::from(status == Resist::Resisted);
    }
    times.sort();
    let median = times.get(CYCLES / 2).copied().unwrap_or_default();
    let worst = times.last().copied().unwrap_or_default();
    println!("Example 1, {CYCLES} cycles, gravity swinging +-30 degrees:");
    println!("  resisted {resisted} of {CYCLES}");
    println!("  last cycle: lambda = {lambda:.4?}");
    println!("              tau = J^T lambda = {tau:.4?}");
    println!(
        "  cycle time: median {:.2} us, worst {:.2} us",
        median.as_secs_f64() * 1e6,
        worst.as_secs_f64() * 1e6
    );
    Ok(())
}
