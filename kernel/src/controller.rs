//! The per-cycle contact-force solve of a hand controller: given an external
//! wrench g on the object, the wrench intensities lambda with G lambda = -g
//! that stay deepest inside the linearised friction cones, and the joint
//! loads tau = J^T lambda.
//!
//! This is (28.26), lambda = -G^+ g + N(G) gamma, with the internal force
//! gamma chosen by the LP2 program with right-hand side -g and a budget on
//! the normal forces:
//!
//! ```text
//! maximise d  s.t.  G lambda = -g,  F lambda - 1 d >= 0,  e lambda <= budget,  d free
//! ```
//!
//! d* >= 0 means every face of every cone holds with margin d*: the grasp
//! resists g with these forces. d* < 0, or no lambda with G lambda = -g at
//! all, is [`Resist::CannotResist`]: a status, not an error.
//!
//! [`ContactForceSolver`] owns its buffers and is `const`-constructible.
//! Configure it once, [`load`](ContactForceSolver::load) the grasp when the
//! geometry changes (G, J and every friction face are built there), then
//! call [`resist`](ContactForceSolver::resist) every cycle:
//!
//! ```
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
//! let f = solver.resist(&gravity, 2.0)?; // every cycle
//! assert_eq!(f.status, Resist::Resisted);
//! assert_eq!((f.lambda().len(), f.tau().len()), (7, 2));
//! # Ok::<(), grasp_kernel::Error>(())
//! ```

use crate::caps::{self, Capacity};
use crate::config::{Config, ConfigSlot, Settings};
use crate::error::{Error, Field, Place};
use crate::force::{self, ForceWorkspace, Lp2Program, LpOutcome};
use crate::grasp::Grasp;
use crate::simplex::Status;
use crate::system::{Matrices, System};

/// Whether the grasp can resist the wrench.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Resist {
    /// lambda is inside every cone (margin d* >= -closed_tol).
    Resisted,
    /// No lambda within the cones and the budget balances g.
    CannotResist,
    /// The simplex stopped at its pivot limit.
    Solver(Status),
    /// The simplex reported an optimum whose point fails the independent
    /// check of [`crate::force::LpOutcome::violation`]: no verdict.
    Inaccurate,
}

/// One cycle's answer of [`ContactForceSolver::resist`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactForces<'a> {
    /// Resisted or not.
    pub status: Resist,
    /// d*, the smallest face slack (`None` when the LP had no verified optimum).
    pub margin: Option<f64>,
    /// The LP's outcome.
    pub lp: LpOutcome,
    lambda: &'a [f64],
    tau: &'a [f64],
}

impl ContactForces<'_> {
    /// Wrench intensities lambda (l entries, each contact's (n, t, o[, m_n])
    /// in its frame); when the status is not [`Resist::Resisted`], the LP's
    /// last point (or zeros).
    pub fn lambda(&self) -> &[f64] {
        self.lambda
    }

    /// Joint loads tau = J^T lambda (n_q entries).
    pub fn tau(&self) -> &[f64] {
        self.tau
    }
}

/// The buffers of one [`ContactForceSolver`]: the system, the force
/// workspace (tableau and face rows) and lambda, tau. Sized by
/// [`capacity!`](crate::capacity); the sizes are checked at compile time.
#[derive(Debug, Clone)]
pub struct SolverWorkspace<
    const C: usize,
    const Q: usize,
    const N: usize,
    const T: usize,
    const L: usize,
    const F: usize,
    const LAMBDA: usize,
> {
    system: System<C, N>,
    force: ForceWorkspace<T, L, F>,
    lambda: [f64; LAMBDA],
    tau: [f64; Q],
}

impl<
    const C: usize,
    const Q: usize,
    const N: usize,
    const T: usize,
    const L: usize,
    const F: usize,
    const LAMBDA: usize,
> SolverWorkspace<C, Q, N, T, L, F, LAMBDA>
{
    /// Empty buffers. A size too small for `C` contacts and `Q` joints fails
    /// to compile.
    pub const fn new() -> Self {
        const {
            assert!(N >= caps::system_entries(C, Q), "system buffer too small");
            assert!(T >= caps::force_entries(C, Q, 3) && L >= caps::force_lines(C, Q, 3));
            assert!(F >= caps::face_entries(C, 3), "face buffer too small");
            assert!(LAMBDA >= caps::components(C), "lambda buffer too small");
        }
        Self {
            system: System::new(),
            force: ForceWorkspace::new(),
            lambda: [0.0; LAMBDA],
            tau: [0.0; Q],
        }
    }
}

impl<
    const C: usize,
    const Q: usize,
    const N: usize,
    const T: usize,
    const L: usize,
    const F: usize,
    const LAMBDA: usize,
> Default for SolverWorkspace<C, Q, N, T, L, F, LAMBDA>
{
    fn default() -> Self {
        Self::new()
    }
}

/// What [`ContactForceSolver`] needs of its buffers; implemented by
/// [`SolverWorkspace`] for every size. Use it through [`ContactForceSolver`].
pub trait ForceBuffers {
    /// The grasp type that fits.
    type Grasp;
    /// The system type held.
    type System;
    /// Selects G and J of `grasp` (28.18) and builds its faces.
    fn load_grasp(&mut self, grasp: &Self::Grasp, config: &Config) -> Result<(), Error>;
    /// Copies explicit matrices and builds the faces.
    fn load_matrices(&mut self, m: &Matrices<'_>, config: &Config) -> Result<(), Error>;
    /// Copies a system of any capacity and builds the faces.
    fn load_system<const C2: usize, const N2: usize>(
        &mut self,
        sys: &System<C2, N2>,
        config: &Config,
    ) -> Result<(), Error>;
    /// Rebuilds the faces of the loaded system for a new configuration.
    fn reload_faces(&mut self, config: &Config) -> Result<(), Error>;
    /// One cycle: lambda and tau resisting `g` within `budget`.
    fn resist(
        &mut self,
        g: &[f64],
        budget: f64,
        config: &Config,
    ) -> Result<ContactForces<'_>, Error>;
    /// The loaded system.
    fn system(&self) -> &Self::System;
}

impl<
    const C: usize,
    const Q: usize,
    const N: usize,
    const T: usize,
    const L: usize,
    const F: usize,
    const LAMBDA: usize,
> ForceBuffers for SolverWorkspace<C, Q, N, T, L, F, LAMBDA>
{
    type Grasp = Grasp<C, Q>;
    type System = System<C, N>;

    fn load_grasp(&mut self, grasp: &Grasp<C, Q>, config: &Config) -> Result<(), Error> {
        self.system.begin_empty();
        grasp.system_into(&config.tolerances, &mut self.system)?;
        self.reload_faces(config)
    }

    fn load_matrices(&mut self, m: &Matrices<'_>, config: &Config) -> Result<(), Error> {
        self.system.begin_empty();
        self.system.from_matrices(m, &config.tolerances)?;
        self.reload_faces(config)
    }

    fn load_system<const C2: usize, const N2: usize>(
        &mut self,
        sys: &System<C2, N2>,
        config: &Config,
    ) -> Result<(), Error> {
        self.system.begin_empty();
        self.system.copy_from(sys)?;
        self.reload_faces(config)
    }

    fn reload_faces(&mut self, config: &Config) -> Result<(), Error> {
        if self.system.n_c() == 0 {
            return Ok(());
        }
        let r = self.force.load_faces(&self.system, &config.cone);
        if r.is_err() {
            self.system.begin_empty();
        }
        r
    }

    fn resist(
        &mut self,
        g: &[f64],
        budget: f64,
        config: &Config,
    ) -> Result<ContactForces<'_>, Error> {
        let sys = &self.system;
        if sys.n_c() == 0 {
            return Err(Error::NotLoaded);
        }
        let settings = &config.tolerances;
        let (n_nu, l, n_q) = (sys.n_nu(), sys.l(), sys.n_q());
        let mut minus_g = [0.0; 6];
        check_wrench(g, n_nu, settings, &mut minus_g)?;
        if !(budget.is_finite() && budget > 0.0 && budget <= settings.max_magnitude) {
            return Err(Error::BadArgument { name: "budget" });
        }
        let program = Lp2Program {
            rhs: minus_g.get(..n_nu).unwrap_or(&[]),
            budget,
            d_lower: f64::NEG_INFINITY,
        };
        let r = force::solve_lp2(sys, &program, &config.cone, &config.lp, &mut self.force)?;
        let (lambda, tau) = (
            self.lambda.get_mut(..l).unwrap_or(&mut []),
            self.tau.get_mut(..n_q).unwrap_or(&mut []),
        );
        for (k, x) in lambda.iter_mut().enumerate() {
            *x = self.force.lp.value(k);
        }
        for (q, t) in tau.iter_mut().enumerate() {
            *t = lambda
                .iter()
                .enumerate()
                .map(|(k, x)| sys.j.get(k, q) * x)
                .sum();
        }
        let status = match (r.result.status, r.d) {
            _ if r.inaccurate() => Resist::Inaccurate,
            (Status::Optimal, Some(d)) if d >= -settings.closed_tol => Resist::Resisted,
            (Status::Optimal, _) | (Status::Infeasible, _) => Resist::CannotResist,
            (s, _) => Resist::Solver(s),
        };
        Ok(ContactForces {
            status,
            margin: r.d,
            lp: r,
            lambda,
            tau,
        })
    }

    fn system(&self) -> &System<C, N> {
        &self.system
    }
}

/// Checks the wrench g (n_nu entries, finite, within the magnitude limit)
/// and writes -g into `minus_g`.
fn check_wrench(
    g: &[f64],
    n_nu: usize,
    settings: &Settings,
    minus_g: &mut [f64; 6],
) -> Result<(), Error> {
    if g.len() != n_nu {
        return Err(Error::Dimension {
            name: 'g',
            expected: n_nu,
            found: g.len(),
        });
    }
    for (row, (m, &x)) in minus_g.iter_mut().zip(g).enumerate() {
        let place = Place::Matrix {
            name: 'g',
            row,
            col: 0,
        };
        if !x.is_finite() {
            return Err(Error::NonFinite {
                place,
                field: Field::Entry,
            });
        }
        if libm::fabs(x) > settings.max_magnitude {
            return Err(Error::TooLarge {
                place,
                field: Field::Entry,
                limit: settings.max_magnitude,
            });
        }
        *m = -x;
    }
    Ok(())
}

/// The per-cycle contact-force solve with every buffer owned (see the module
/// docs). `K` is the capacity ([`caps::Shipped`], [`caps::Small`], or one
/// made with [`capacity!`](crate::capacity)).
pub struct ContactForceSolver<K: Capacity> {
    buffers: K::Forces,
    config: ConfigSlot,
}

impl<K: Capacity> Default for ContactForceSolver<K> {
    fn default() -> Self {
        Self::new()
    }
}

impl<K: Capacity> ContactForceSolver<K> {
    /// A solver with [`Config::DEFAULT`], nothing loaded; `const`, so it can
    /// initialise a `static`.
    pub const fn new() -> Self {
        Self {
            buffers: K::FORCES,
            config: ConfigSlot::UNSET,
        }
    }

    /// Sets the configuration after validating it (the only validation: no
    /// cycle re-checks it); a loaded grasp's faces are rebuilt for it.
    pub fn set_config(&mut self, config: Config) -> Result<(), Error> {
        config.validate()?;
        self.config.set(config);
        self.buffers.reload_faces(self.config.get())
    }

    /// The configuration in use.
    pub fn config(&self) -> &Config {
        self.config.get()
    }

    /// Loads a grasp given by its geometry: G, J (28.18) and every contact's
    /// friction faces (28.45). On error nothing stays loaded.
    pub fn load(&mut self, grasp: &K::Grasp) -> Result<(), Error> {
        self.buffers.load_grasp(grasp, self.config.get())
    }

    /// Loads a grasp given by its matrices G and J.
    pub fn load_matrices(&mut self, m: &Matrices<'_>) -> Result<(), Error> {
        self.buffers.load_matrices(m, self.config.get())
    }

    /// Loads a system built elsewhere (any capacity that fits this one).
    pub fn load_system<const C2: usize, const N2: usize>(
        &mut self,
        sys: &System<C2, N2>,
    ) -> Result<(), Error> {
        self.buffers.load_system(sys, self.config.get())
    }

    /// One controller cycle: the contact forces resisting the external
    /// wrench `g` (n_nu entries, order (f, m), finite and within
    /// [`Settings::max_magnitude`]) with the sum of the normal forces at most
    /// `budget` (in (0, max_magnitude]; the margin scales with it).
    /// [`Error::NotLoaded`] before a grasp is loaded.
    pub fn resist(&mut self, g: &[f64], budget: f64) -> Result<ContactForces<'_>, Error> {
        self.buffers.resist(g, budget, self.config.get())
    }

    /// The loaded system (G, J, contact blocks).
    pub fn system(&self) -> &<K::Forces as ForceBuffers>::System {
        self.buffers.system()
    }
}
