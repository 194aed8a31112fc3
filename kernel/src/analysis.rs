//! The full analysis of a grasp in one call: G and J (28.18), the subspaces,
//! grasp classes and desirable properties (section 28.4, Tables 28.4 and
//! 28.5), the Form Closure Test (28.32–28.40) and the Approximate Force
//! Closure Test (LP2, LP3, Definitions 9 and 10) with its verdict for the
//! exact friction cones ([`crate::exact`]) — what `grasp analyze` reports.
//!
//! [`Analyzer`] owns every buffer, sized by one [`Capacity`] type, and is
//! `const`-constructible, so it can sit in a `static`. It holds a
//! [`ContactForceSolver`] ([`Analyzer::solver`]) whose system and force
//! workspace the analysis borrows, so a controller that analyses a grasp
//! and then runs the force cycles needs one `static`, not two:
//!
//! ```
//! use grasp_kernel::{Analyzer, Contact, ContactModel, Joint, Space, caps};
//!
//! // Example 1 of the chapter, Part 5: contact 1 soft finger, contact 2 hard
//! // finger, joints 1-2 on finger 1, joints 3-5 on finger 2.
//! let mut grasp = caps::GraspOf::<caps::Small>::new(Space::Spatial);
//! for (c, s, model) in [(-0.8, -0.6, ContactModel::SF), (0.8, -0.6, ContactModel::HF)] {
//!     let mut k = Contact::new([c, s, 0.0], [-c, -s, 0.0], model);
//!     k.tangent = Some([s, -c, 0.0]);
//!     k.mu = 1.0;
//!     k.torsion = 0.5;
//!     grasp.push_contact(k)?;
//! }
//! let z = [0.0, 0.0, 1.0];
//! grasp.push_joint(Joint::revolute([-0.6, -1.7, 0.0], z, 0b01))?;
//! grasp.push_joint(Joint::revolute([0.1, -1.8, 0.0], z, 0b01))?;
//! grasp.push_joint(Joint::revolute([1.3, -1.6, 0.0], [0.6, 0.8, 0.0], 0b10))?;
//! grasp.push_joint(Joint::revolute([1.3, -1.6, 0.0], [0.98994949, 0.14142136, 0.0], 0b10))?;
//! grasp.push_joint(Joint::revolute([1.44, -1.08, 0.0], z, 0b10))?;
//!
//! let mut analyzer = Box::new(Analyzer::<caps::Small>::new()); // or a `static`
//! let a = analyzer.analyze(&grasp)?;
//! // The chapter's ranks, and force closure (Part 6, mu = 1).
//! assert_eq!((a.subspaces.rank.g, a.subspaces.rank.j, a.subspaces.rank.gj), (6, 4, 4));
//! assert!(!a.form_closure.closed); // rank(G_n) = 2 < 6
//! assert!(a.force_closure.frictional_form_closure && a.force_closure.closed);
//!
//! // Then the controller's cycles, on the solver the analyzer holds.
//! let solver = analyzer.solver();
//! solver.load(&grasp)?;
//! let f = solver.resist(&[0.0, -0.5, 0.0, 0.0, 0.0, 0.0], 2.0)?;
//! assert_eq!(f.status, grasp_kernel::Resist::Resisted);
//! # Ok::<(), grasp_kernel::Error>(())
//! ```

use crate::caps::{self, Capacity};
use crate::closure::{self, FormClosure, Lp1Variant, NullBases};
use crate::config::{Config, ConfigSlot, Settings};
use crate::controller::{ContactForceSolver, ForceBuffers, SolverWorkspace};
use crate::error::Error;
use crate::exact::{self, ExactClosure};
use crate::force::{self, ForceClosure};
use crate::frame::Space;
use crate::grasp::Grasp;
use crate::linalg::real::Real;
use crate::subspace::{self, SubspaceBases, SubspaceScratch, Subspaces};
use crate::system::Matrices;

/// The dimensions of the analysed system.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Dims {
    /// n_nu: 6 spatial, 3 planar.
    pub n_nu: usize,
    /// n_c, contacts.
    pub n_c: usize,
    /// l, transmitted contact components.
    pub l: usize,
    /// n_q, unlocked joints.
    pub n_q: usize,
}

/// Everything [`Analyzer::analyze`] computes; the matrices and null-space
/// bases stay in the analyzer ([`Analyzer::system`], [`Analyzer::bases`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Analysis {
    /// Spatial or planar.
    pub space: Space,
    /// n_nu, n_c, l, n_q.
    pub dims: Dims,
    /// Ranks, nullities, classes, properties (section 28.4).
    pub subspaces: Subspaces,
    /// The Form Closure Test (section 28.5.1), on the rows set with
    /// [`Analyzer::set_form_rows`] (all by default).
    pub form_closure: FormClosure,
    /// The Approximate Force Closure Test (section 28.5.2).
    pub force_closure: ForceClosure,
    /// Frictional form and force closure for the exact friction cones
    /// ([`crate::exact`]); `None` unless switched on with
    /// [`Analyzer::set_exact`].
    pub exact: Option<ExactClosure>,
}

impl Analysis {
    /// Some decision of the analysis lies within the verdict band of its
    /// threshold ([`Real::in_band`]): a rank ([`Subspaces::marginal`]), the
    /// Form Closure Test ([`FormClosure::marginal`]) or LP2 / LP3
    /// ([`ForceClosure::marginal`]). Such a verdict is reported as computed
    /// but is not resolved at the precision of the analysis; never in `f64`.
    pub fn marginal(&self) -> bool {
        self.subspaces.marginal || self.form_closure.marginal || self.force_closure.marginal
    }
}

/// The buffers of one [`Analyzer`] besides its solver's: the null-space
/// bases and the working buffers of the subspace analysis (whose SVD also
/// decomposes G_n for the Form Closure Test, which runs after it). The
/// system and the force-closure workspace (whose simplex also solves LP1,
/// before LP2 and LP3 need it) are those of the analyzer's
/// [`ContactForceSolver`] ([`Analyzer::solver`]), so the const parameters
/// after `K` are the solver's ([`SolverWorkspace`]). Sized by
/// [`capacity!`](crate::capacity) (the subspace buffers by
/// [`caps::analysis_subspace`]); the sizes are checked at compile time.
#[derive(Debug, Clone)]
pub struct AnalysisWorkspace<
    const C: usize,
    const Q: usize,
    const N: usize,
    const B: usize,
    const BQ: usize,
    const X: usize,
    const U: usize,
    const V: usize,
    const K: usize,
    const T: usize,
    const L: usize,
    const F: usize,
    const LAMBDA: usize,
    R: Real = f64,
> {
    bases: SubspaceBases<B, BQ, R>,
    work: SubspaceScratch<X, U, V, K, R>,
}

impl<
    const C: usize,
    const Q: usize,
    const N: usize,
    const B: usize,
    const BQ: usize,
    const X: usize,
    const U: usize,
    const V: usize,
    const K: usize,
    const T: usize,
    const L: usize,
    const F: usize,
    const LAMBDA: usize,
    R: Real,
> AnalysisWorkspace<C, Q, N, B, BQ, X, U, V, K, T, L, F, LAMBDA, R>
{
    /// Empty buffers. A size too small for `C` contacts and `Q` joints fails
    /// to compile.
    pub const fn new() -> Self {
        const {
            assert!(N >= caps::system_entries(C, Q), "system buffer too small");
            let s = caps::analysis_subspace(C, Q);
            assert!(B >= s.bases_l && BQ >= s.bases_q, "basis buffer too small");
            assert!(X >= s.scratch && K >= s.small, "subspace buffer too small");
            assert!(U >= s.svd_u && V >= s.svd_v, "SVD buffer too small");
            assert!(T >= caps::force_entries(C, Q, 3) && L >= caps::force_lines(C, Q, 3));
            // LP1 is solved in the force programs' simplex (it runs first).
            assert!(T >= caps::lp1_entries(C) && L >= caps::lp1_lines(C));
            assert!(F >= caps::face_entries(C, 3), "face buffer too small");
        }
        Self {
            bases: SubspaceBases::new(),
            work: SubspaceScratch::new(),
        }
    }
}

impl<
    const C: usize,
    const Q: usize,
    const N: usize,
    const B: usize,
    const BQ: usize,
    const X: usize,
    const U: usize,
    const V: usize,
    const K: usize,
    const T: usize,
    const L: usize,
    const F: usize,
    const LAMBDA: usize,
    R: Real,
> Default for AnalysisWorkspace<C, Q, N, B, BQ, X, U, V, K, T, L, F, LAMBDA, R>
{
    fn default() -> Self {
        Self::new()
    }
}

/// What [`Analyzer`] needs of its buffers; implemented by
/// [`AnalysisWorkspace`] for every size and scalar. Use it through
/// [`Analyzer`]. The system and the force-closure workspace are the
/// buffers of the analyzer's [`ContactForceSolver`] (`Forces`), lent for
/// the analysis ([`Analyzer::solver`]).
pub trait AnalysisBuffers: Sized {
    /// The scalar the buffers compute in.
    type Scalar: Real;
    /// Empty buffers (all zero), for `const` construction.
    const EMPTY: Self;
    /// The grasp type that fits.
    type Grasp;
    /// The null-space bases type held.
    type Subspace;
    /// The solver buffers whose system and force workspace the analysis uses.
    type Forces;
    /// Selects G and J of `grasp` into the system (28.18).
    fn load_grasp(
        &mut self,
        forces: &mut Self::Forces,
        grasp: &Self::Grasp,
        settings: &Settings,
    ) -> Result<(), Error>;
    /// Copies explicit matrices into the system.
    fn load_matrices(
        &mut self,
        forces: &mut Self::Forces,
        m: &Matrices<'_, Self::Scalar>,
        settings: &Settings,
    ) -> Result<(), Error>;
    /// Analyses the loaded system with a validated configuration and the
    /// wrench rows of the Form Closure Test (`None`: all); `exact` is `None`.
    fn run(
        &mut self,
        forces: &mut Self::Forces,
        config: &Config,
        rows: Option<&[usize]>,
    ) -> Result<Analysis, Error>;
    /// The exact-cone verdict of the analysis `run` just made of the loaded
    /// system, reusing its LP2 outcome.
    fn exact(
        &mut self,
        forces: &mut Self::Forces,
        config: &Config,
        analysis: &Analysis,
    ) -> Result<ExactClosure, Error>;
    /// The null-space bases of the last analysis.
    fn subspace(&self) -> &Self::Subspace;
}

impl<
    const C: usize,
    const Q: usize,
    const N: usize,
    const B: usize,
    const BQ: usize,
    const X: usize,
    const U: usize,
    const V: usize,
    const K: usize,
    const T: usize,
    const L: usize,
    const F: usize,
    const LAMBDA: usize,
    R: Real,
> AnalysisBuffers for AnalysisWorkspace<C, Q, N, B, BQ, X, U, V, K, T, L, F, LAMBDA, R>
{
    type Scalar = R;
    const EMPTY: Self = Self::new();
    type Grasp = Grasp<C, Q, R>;
    type Subspace = SubspaceBases<B, BQ, R>;
    type Forces = SolverWorkspace<C, Q, N, T, L, F, LAMBDA, R>;

    fn load_grasp(
        &mut self,
        forces: &mut Self::Forces,
        grasp: &Grasp<C, Q, R>,
        settings: &Settings,
    ) -> Result<(), Error> {
        let (system, _) = forces.lend();
        grasp.system_into(settings, system)
    }

    fn load_matrices(
        &mut self,
        forces: &mut Self::Forces,
        m: &Matrices<'_, R>,
        settings: &Settings,
    ) -> Result<(), Error> {
        let (system, _) = forces.lend();
        system.from_matrices(m, settings)
    }

    fn run(
        &mut self,
        forces: &mut Self::Forces,
        config: &Config,
        rows: Option<&[usize]>,
    ) -> Result<Analysis, Error> {
        let (sys, force) = forces.lend();
        let sys = &*sys;
        let subspaces =
            subspace::analyze_into(sys, &config.tolerances, &mut self.bases, &mut self.work)?;
        let form_closure = closure::form_closure_checked(
            sys,
            rows,
            Lp1Variant::Standard,
            config,
            &mut force.lp,
            &mut self.work.svd,
        )?;
        let mut bases = NullBases {
            null_g: self.bases.null_g(),
            null_g_jt: self.bases.null_g_jt(),
            lambda: self.work.spare(sys.l()),
        };
        let force_closure =
            force::force_closure_checked(sys, &subspaces, config, force, Some(&mut bases))?;
        Ok(Analysis {
            space: sys.space,
            dims: Dims {
                n_nu: sys.n_nu(),
                n_c: sys.n_c(),
                l: sys.l(),
                n_q: sys.n_q(),
            },
            subspaces,
            form_closure,
            force_closure,
            exact: None,
        })
    }

    fn exact(
        &mut self,
        forces: &mut Self::Forces,
        config: &Config,
        analysis: &Analysis,
    ) -> Result<ExactClosure, Error> {
        let (sys, force) = forces.lend();
        exact::exact_closure_checked(
            sys,
            &analysis.subspaces,
            config,
            Some(&analysis.force_closure),
            force,
        )
    }

    fn subspace(&self) -> &SubspaceBases<B, BQ, R> {
        &self.bases
    }
}

/// Wrench rows of a partial Form Closure Test: at most n_nu <= 6, 0-based.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct FormRows {
    rows: [usize; 6],
    len: usize,
    partial: bool,
}

impl FormRows {
    const ALL: FormRows = FormRows {
        rows: [0; 6],
        len: 0,
        partial: false,
    };

    fn as_option(&self) -> Option<&[usize]> {
        if self.partial {
            Some(self.rows.get(..self.len).unwrap_or(&[]))
        } else {
            None
        }
    }
}

/// The last successful analysis, if any. `Option<Analysis>` would mark
/// "none" with a niche value (non-zero); this tag is 0 for none, so an
/// analyzer before its first analysis is all-zero bytes and a `static` one
/// lands in `.bss`.
#[derive(Debug, Clone, Copy)]
#[repr(u8)]
// The size of `Option<Analysis>` plus the tag; boxing is not an option
// without an allocator.
#[allow(clippy::large_enum_variant)]
enum Last {
    None = 0,
    Some(Analysis) = 1,
}

impl Last {
    fn get(&self) -> Option<&Analysis> {
        match self {
            Last::Some(a) => Some(a),
            Last::None => None,
        }
    }
}

/// The exact-cone step of an [`Analyzer`] ([`AnalysisBuffers::exact`]).
type ExactStep<B> = fn(
    &mut B,
    &mut <B as AnalysisBuffers>::Forces,
    &Config,
    &Analysis,
) -> Result<ExactClosure, Error>;

/// The full analysis of a grasp, with every buffer owned (see the module
/// docs). `K` is the capacity ([`caps::Shipped`], [`caps::Small`], or one
/// made with [`capacity!`](crate::capacity)); `R` the scalar (`f64` unless
/// chosen: `Analyzer<K, f32>` computes in single precision, with the `f32`
/// defaults of [`Real::CONFIG`]).
pub struct Analyzer<K: Capacity, R: Real = f64> {
    buffers: K::Analysis<R>,
    /// The contact-force solver whose system and force workspace the
    /// analysis borrows ([`Analyzer::solver`]).
    solver: ContactForceSolver<K, R>,
    config: ConfigSlot,
    rows: FormRows,
    /// The exact-cone step when switched on. A function pointer taken only
    /// by [`Analyzer::set_exact`], so a program that never switches it on
    /// does not link the bracket's code (flash on a microcontroller); `None`
    /// is all-zero bytes.
    exact: Option<ExactStep<K::Analysis<R>>>,
    last: Last,
}

impl<K: Capacity, R: Real> Default for Analyzer<K, R> {
    fn default() -> Self {
        Self::new()
    }
}

impl<K: Capacity, R: Real> Analyzer<K, R> {
    /// An analyzer with the defaults of its scalar ([`Real::CONFIG`]:
    /// [`Config::DEFAULT`] for `f64`) and empty buffers; `const`, so it
    /// can initialise a `static`.
    pub const fn new() -> Self {
        Self {
            buffers: <K::Analysis<R> as AnalysisBuffers>::EMPTY,
            solver: ContactForceSolver::new(),
            config: ConfigSlot::UNSET,
            rows: FormRows::ALL,
            exact: None,
            last: Last::None,
        }
    }

    /// Sets the configuration after validating it (the only validation:
    /// no call re-checks it).
    pub fn set_config(&mut self, config: Config) -> Result<(), Error> {
        config.validate()?;
        self.config.set(config);
        Ok(())
    }

    /// The configuration in use.
    pub fn config(&self) -> &Config {
        self.config.get::<R>()
    }

    /// Tests partial form closure on these wrench rows only (0-based, at most
    /// 6, each below n_nu and none repeated, checked when a grasp is
    /// analysed); `None` tests all n_nu rows (the default). Force closure
    /// always uses every row.
    pub fn set_form_rows(&mut self, rows: Option<&[usize]>) -> Result<(), Error> {
        self.rows = match rows {
            None => FormRows::ALL,
            Some(r) => {
                let mut f = FormRows {
                    rows: [0; 6],
                    len: r.len(),
                    partial: true,
                };
                if r.len() > f.rows.len() {
                    return Err(Error::BadRow { row: r.len() - 1 });
                }
                for (d, &x) in f.rows.iter_mut().zip(r) {
                    *d = x;
                }
                f
            }
        };
        Ok(())
    }

    /// Whether [`Analysis::exact`] is computed (the default: no; `grasp
    /// analyze` switches it on). Its bracket solves LP2 again: once more
    /// where n_g = 8 decides, up to seven times more when it refines to
    /// n_g = 64, so a controller that needs only the chapter's verdicts
    /// does not pay for it, and a program that never switches it on does
    /// not link its code.
    pub fn set_exact(&mut self, on: bool) {
        self.exact = if on {
            Some(<K::Analysis<R> as AnalysisBuffers>::exact)
        } else {
            None
        };
    }

    /// Whether [`Analysis::exact`] is computed ([`Analyzer::set_exact`]).
    pub fn exact(&self) -> bool {
        self.exact.is_some()
    }

    /// Analyses a grasp given by its geometry.
    pub fn analyze(&mut self, grasp: &K::Grasp<R>) -> Result<&Analysis, Error> {
        self.last = Last::None;
        let settings = &self.config.get::<R>().tolerances;
        self.buffers
            .load_grasp(self.solver.buffers_mut(), grasp, settings)?;
        self.finish()
    }

    /// Analyses a grasp given by its matrices G and J.
    pub fn analyze_matrices(&mut self, m: &Matrices<'_, R>) -> Result<&Analysis, Error> {
        self.last = Last::None;
        let settings = &self.config.get::<R>().tolerances;
        self.buffers
            .load_matrices(self.solver.buffers_mut(), m, settings)?;
        self.finish()
    }

    fn finish(&mut self) -> Result<&Analysis, Error> {
        let config = self.config.get::<R>();
        let forces = self.solver.buffers_mut();
        let mut a = self.buffers.run(forces, config, self.rows.as_option())?;
        if let Some(step) = self.exact {
            a.exact = Some(step(&mut self.buffers, forces, config, &a)?);
        }
        self.last = Last::Some(a);
        // Always Some: just stored.
        self.last.get().ok_or(Error::NotLoaded)
    }

    /// The last successful analysis.
    pub fn analysis(&self) -> Option<&Analysis> {
        self.last.get()
    }

    /// The system (G, J, contact blocks) of the last grasp loaded: by the
    /// last analysis, or by the [`solver`](Self::solver) since.
    pub fn system(&self) -> &<K::Forces<R> as ForceBuffers>::System {
        self.solver.system()
    }

    /// The contact-force solver that lives in this analyzer, for a
    /// controller that runs both: the analysis borrows the solver's system
    /// and force workspace (the largest buffers of either type), so one
    /// `static` serves both instead of two (see the README's Memory
    /// section for the sizes). The two never run at once; an analysis
    /// unloads the solver (its next cycle is [`Error::NotLoaded`] until
    /// [`ContactForceSolver::load`]), keeping its contact frames, its last
    /// basis and its own configuration (set apart from the analyzer's).
    pub fn solver(&mut self) -> &mut ContactForceSolver<K, R> {
        &mut self.solver
    }

    /// The null-space bases of the last analysis
    /// ([`SubspaceBases::null_j`] and the others).
    pub fn bases(&self) -> &<K::Analysis<R> as AnalysisBuffers>::Subspace {
        self.buffers.subspace()
    }
}
