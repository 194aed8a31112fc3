//! The per-cycle contact-force solve of a hand controller: given an external
//! wrench g on the object, the wrench intensities lambda with G lambda = -g
//! (28.26) that hold it, and the joint loads tau = J^T lambda (28.23).
//!
//! Two objectives ([`Objective`]), on the same rows:
//!
//! - **grip** (the controller's): the least sum of normal forces that holds
//!   the object, with every cone's friction coefficient divided by a safety
//!   factor s >= 1, optional bounds f_min, f_max on each normal force and
//!   optional joint-torque limits |(J^T lambda)_j| <= tau_max_j;
//! - **margin**: the forces deepest inside the cones for a budget on the
//!   normal forces, the LP2 program with right-hand side -g:
//!
//! ```text
//! maximise d  s.t.  G lambda = -g,  F lambda - 1 d >= 0,  e lambda <= budget,  d free
//! ```
//!
//! (the program of [`ContactForceSolver::resist`], unchanged). The rows are
//! in [`program`]'s documentation. The status is kept apart from errors:
//! [`Resist::Resisted`], [`Resist::CannotResist`] (with the family of limits
//! that blocks: [`Blocking`]), or the simplex's own outcomes. Every optimum
//! is checked against the printed program before it is reported
//! ([`Resist::Inaccurate`] otherwise).
//!
//! [`ContactForceSolver`] owns its buffers and is `const`-constructible.
//! Configure it once, [`load`](ContactForceSolver::load) the grasp when the
//! geometry changes (G, J and every friction face are built there), then
//! call [`forces`](ContactForceSolver::forces) every cycle. Consecutive
//! cycles start the simplex from the last optimal basis
//! ([`crate::simplex::Basis`]), and consecutive loads keep each contact's
//! frame continuous ([`frames`]):
//!
//! ```
//! use grasp_kernel::controller::{ForceRequest, Objective};
//! use grasp_kernel::{Contact, ContactForceSolver, ContactModel, Joint, Resist, Space, caps};
//!
//! let mut grasp = caps::GraspOf::<caps::Small>::new(Space::Spatial);
//! for (c, s, model) in [(-0.8, -0.6, ContactModel::SF), (0.8, -0.6, ContactModel::HF)] {
//!     let mut k = Contact::new([c, s, 0.0], [-c, -s, 0.0], model);
//!     k.mu = 1.0;
//!     k.torsion = 0.5;
//!     grasp.push_contact(k)?;
//! }
//! grasp.push_joint(Joint::revolute([-0.6, -1.7, 0.0], [0.0, 0.0, 1.0], 0b01))?;
//! grasp.push_joint(Joint::revolute([1.44, -1.08, 0.0], [0.0, 0.0, 1.0], 0b10))?;
//!
//! let mut solver = Box::new(ContactForceSolver::<caps::Small>::new()); // or a `static`
//! solver.load(&grasp)?; // when the geometry changes
//! let gravity = [0.0, -0.5, 0.0, 0.0, 0.0, 0.0];
//! let request = ForceRequest { safety: 1.5, ..ForceRequest::GRIP };
//! let f = solver.forces(&gravity, &request)?; // every cycle
//! assert_eq!(f.status, Resist::Resisted);
//! assert_eq!((f.lambda().len(), f.tau().len()), (7, 2));
//! assert!(f.grip.is_some_and(|grip| grip > 0.0));
//! let f = solver.resist(&gravity, 2.0)?; // the margin objective, budget 2
//! assert_eq!(f.status, Resist::Resisted);
//! # Ok::<(), grasp_kernel::Error>(())
//! ```

mod buffers;
mod equilibrium;
pub mod frames;
mod kept;
mod marks;
mod outcome;
pub mod program;
mod reduced;
mod request;

pub use buffers::{ForceBuffers, SolverWorkspace};
pub use outcome::{Blocking, ContactForces, ContactLimits, Resist, TorqueBound};
pub use request::{ForceRequest, Objective};

use crate::caps::Capacity;
use crate::config::{Config, ConfigSlot};
use crate::error::Error;
use crate::linalg::real::Real;
use crate::system::{Matrices, System};

/// The per-cycle contact-force solve with every buffer owned (see the module
/// docs). `K` is the capacity ([`crate::caps::Shipped`], [`crate::caps::Small`], or one
/// made with [`capacity!`](crate::capacity)); `R` the scalar (`f64` unless
/// chosen: `ContactForceSolver<K, f32>` computes in single precision, with
/// the `f32` defaults of [`Real::CONFIG`]).
pub struct ContactForceSolver<K: Capacity, R: Real = f64> {
    buffers: K::Forces<R>,
    config: ConfigSlot,
    /// Warm start switched off (false, all-zero, is the default: on).
    cold: bool,
}

impl<K: Capacity, R: Real> Default for ContactForceSolver<K, R> {
    fn default() -> Self {
        Self::new()
    }
}

impl<K: Capacity, R: Real> ContactForceSolver<K, R> {
    /// A solver with the defaults of its scalar ([`Real::CONFIG`]:
    /// [`Config::DEFAULT`] for `f64`), nothing loaded; `const`, so it can
    /// initialise a `static`.
    pub const fn new() -> Self {
        Self {
            buffers: <K::Forces<R> as ForceBuffers>::EMPTY,
            config: ConfigSlot::UNSET,
            cold: false,
        }
    }

    /// Sets the configuration after validating it (the only validation: no
    /// cycle re-checks it); a loaded grasp's faces are rebuilt for it.
    pub fn set_config(&mut self, config: Config) -> Result<(), Error> {
        config.validate()?;
        self.config.set(config);
        self.buffers.reload_faces(self.config.get::<R>())
    }

    /// The configuration in use.
    pub fn config(&self) -> &Config {
        self.config.get::<R>()
    }

    /// Loads a grasp given by its geometry: G, J (28.18) and every contact's
    /// friction faces (28.45). A contact given without a tangent gets the
    /// last load's tangent transported onto its normal ([`frames`]; the
    /// default tangent on the first load). On error nothing stays loaded.
    pub fn load(&mut self, grasp: &K::Grasp<R>) -> Result<(), Error> {
        self.buffers.load_grasp(grasp, self.config.get::<R>())
    }

    /// Loads a grasp given by its matrices G and J.
    pub fn load_matrices(&mut self, m: &Matrices<'_, R>) -> Result<(), Error> {
        self.buffers.load_matrices(m, self.config.get::<R>())
    }

    /// Loads a system built elsewhere (any capacity that fits this one).
    pub fn load_system<const C2: usize, const N2: usize>(
        &mut self,
        sys: &System<C2, N2, R>,
    ) -> Result<(), Error> {
        self.buffers.load_system(sys, self.config.get::<R>())
    }

    /// One controller cycle: the contact forces holding the object against
    /// the external wrench `g` (n_nu entries, order (f, m), finite and
    /// within [`crate::Settings::max_magnitude`]) as `request` asks (objective,
    /// safety factor, limits; see [`ForceRequest`]). Starts from the last
    /// cycle's optimal basis when the program has the same shape and the
    /// warm start is on ([`set_warm_start`](Self::set_warm_start)); the
    /// answer is certified as a cold solve's, and every outcome but an
    /// optimum is that of the printed program solved cold (a cycle with the
    /// warm start off may name other blocking limits for the same load:
    /// [`crate::controller::program`], "Cold cycles").
    /// [`Error::NotLoaded`] before a grasp is loaded.
    pub fn forces(
        &mut self,
        g: &[R],
        request: &ForceRequest<'_>,
    ) -> Result<ContactForces<'_, R>, Error> {
        self.buffers
            .forces(g, request, self.config.get::<R>(), !self.cold)
    }

    /// The margin objective with `budget` (in (0, max_magnitude]; the
    /// margin scales with it), s = 1 and no limits, solved cold: the
    /// program and answers this solver always gave.
    pub fn resist(&mut self, g: &[R], budget: f64) -> Result<ContactForces<'_, R>, Error> {
        self.buffers.forces(
            g,
            &ForceRequest::margin(budget),
            self.config.get::<R>(),
            false,
        )
    }

    /// Turns the warm start of [`forces`](Self::forces) on (the default) or
    /// off (every cycle cold).
    pub fn set_warm_start(&mut self, on: bool) {
        self.cold = !on;
    }

    /// Forgets the last optimal basis and the contact frames kept between
    /// loads: the next load uses default tangents, the next cycle starts
    /// cold.
    pub fn forget(&mut self) {
        self.buffers.forget();
    }

    /// The buffers, lent to the [`crate::Analyzer`] this solver lives in.
    pub(crate) fn buffers_mut(&mut self) -> &mut K::Forces<R> {
        &mut self.buffers
    }

    /// The loaded system (G, J, contact blocks); in an
    /// [`crate::Analyzer`]'s solver, the last analysis' until a load.
    pub fn system(&self) -> &<K::Forces<R> as ForceBuffers>::System {
        self.buffers.system()
    }
}
