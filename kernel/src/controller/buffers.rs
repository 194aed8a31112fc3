//! The buffers of a [`crate::ContactForceSolver`] and one cycle's solve on
//! them: write the program, solve it (warm-started when asked and the last
//! basis fits), check the point, read lambda, tau and the limits back.

use crate::caps;
use crate::config::Config;
use crate::error::Error;
use crate::force::ForceWorkspace;
use crate::grasp::Grasp;
use crate::linalg::real::Real;
use crate::lp::verify::LpOutcome;
use crate::simplex::{Basis, SimplexSettings, SimplexWorkspace, Status};
use crate::system::{Matrices, System};

use super::equilibrium::Equilibrium;
use super::frames::KeptFrames;
use super::kept::KeptRequest;
use super::outcome::{ContactForces, ContactLimits, Resist, TorqueBound};
use super::program::{Marks, Program};
use super::request::{ForceRequest, Objective, check_wrench};

/// The buffers of one [`crate::ContactForceSolver`]: the system, the force
/// workspace (tableau and face rows), the factor of G's equilibrium
/// (see [`crate::controller::program`], "Cold cycles"), the last optimal
/// basis, the contact
/// frames of the last load (and the grasp copy they are applied to), and
/// the answer's arrays. Sized by [`capacity!`](crate::capacity); the sizes
/// are checked at compile time.
#[derive(Debug, Clone)]
pub struct SolverWorkspace<
    const C: usize,
    const Q: usize,
    const N: usize,
    const T: usize,
    const L: usize,
    const F: usize,
    const LAMBDA: usize,
    R: Real = f64,
> {
    system: System<C, N, R>,
    force: ForceWorkspace<T, L, F, R>,
    /// lambda = lambda_p + N y for the cold cycles ([`super::reduced`]).
    equilibrium: Equilibrium<LAMBDA, R>,
    basis: Basis<L>,
    /// `basis` is the one the simplex ended the last cycle in: every warm
    /// cycle records it but one re-solved in place with no pivot, which
    /// ends where it started; a cold cycle leaves it behind.
    basis_current: bool,
    /// The request of the program the simplex holds (see [`KeptRequest`]).
    kept: KeptRequest<C, Q>,
    grasp: Grasp<C, Q, R>,
    frames: KeptFrames<C, R>,
    lambda: [R; LAMBDA],
    tau: [R; Q],
    friction_use: [Option<R>; C],
    contact_limits: [ContactLimits; C],
    joint_limits: [Option<TorqueBound>; Q],
    /// The system and the force workspace hold the last analysis of the
    /// [`crate::Analyzer`] this solver lives in (see
    /// [`crate::Analyzer::solver`]), not a load: nothing is loaded.
    analyzed: bool,
}

impl<
    const C: usize,
    const Q: usize,
    const N: usize,
    const T: usize,
    const L: usize,
    const F: usize,
    const LAMBDA: usize,
    R: Real,
> SolverWorkspace<C, Q, N, T, L, F, LAMBDA, R>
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
            equilibrium: Equilibrium::new(),
            basis: Basis::new(),
            basis_current: false,
            kept: KeptRequest::new(),
            grasp: Grasp::new(crate::frame::Space::Spatial),
            frames: KeptFrames::new(),
            lambda: [R::ZERO; LAMBDA],
            tau: [R::ZERO; Q],
            friction_use: [None; C],
            contact_limits: [ContactLimits::NONE; C],
            joint_limits: [None; Q],
            analyzed: false,
        }
    }

    /// The system and the force workspace, for the full analysis of the
    /// [`crate::Analyzer`] this solver lives in: unloads the solver (its
    /// next cycle is [`Error::NotLoaded`] until a grasp is loaded again)
    /// and keeps its contact frames and last basis.
    pub(crate) fn lend(&mut self) -> (&mut System<C, N, R>, &mut ForceWorkspace<T, L, F, R>) {
        self.analyzed = true;
        self.kept.clear();
        self.equilibrium.clear();
        (&mut self.system, &mut self.force)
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
    R: Real,
> Default for SolverWorkspace<C, Q, N, T, L, F, LAMBDA, R>
{
    fn default() -> Self {
        Self::new()
    }
}

/// What [`crate::ContactForceSolver`] needs of its buffers; implemented by
/// [`SolverWorkspace`] for every size. Use it through
/// [`crate::ContactForceSolver`].
pub trait ForceBuffers: Sized {
    /// The scalar the buffers compute in.
    type Scalar: Real;
    /// Empty buffers (all zero), for `const` construction.
    const EMPTY: Self;
    /// The grasp type that fits.
    type Grasp;
    /// The system type held.
    type System;
    /// Selects G and J of `grasp` (28.18), with each contact given no
    /// tangent on the last load's tangent transported onto its normal, and
    /// builds its faces.
    fn load_grasp(&mut self, grasp: &Self::Grasp, config: &Config) -> Result<(), Error>;
    /// Copies explicit matrices and builds the faces.
    fn load_matrices(
        &mut self,
        m: &Matrices<'_, Self::Scalar>,
        config: &Config,
    ) -> Result<(), Error>;
    /// Copies a system of any capacity and builds the faces.
    fn load_system<const C2: usize, const N2: usize>(
        &mut self,
        sys: &System<C2, N2, Self::Scalar>,
        config: &Config,
    ) -> Result<(), Error>;
    /// Rebuilds the faces of the loaded system for a new configuration.
    fn reload_faces(&mut self, config: &Config) -> Result<(), Error>;
    /// One cycle: lambda and tau resisting `g` as `request` asks, starting
    /// from the last optimal basis when `warm` and it fits.
    fn forces(
        &mut self,
        g: &[Self::Scalar],
        request: &ForceRequest<'_>,
        config: &Config,
        warm: bool,
    ) -> Result<ContactForces<'_, Self::Scalar>, Error>;
    /// Forgets the last basis and the kept contact frames.
    fn forget(&mut self);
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
    R: Real,
> ForceBuffers for SolverWorkspace<C, Q, N, T, L, F, LAMBDA, R>
{
    type Scalar = R;
    const EMPTY: Self = Self::new();
    type Grasp = Grasp<C, Q, R>;
    type System = System<C, N, R>;

    fn load_grasp(&mut self, grasp: &Grasp<C, Q, R>, config: &Config) -> Result<(), Error> {
        self.analyzed = false;
        self.grasp.clone_from(grasp);
        self.frames.transport(&mut self.grasp);
        self.system.begin_empty();
        if let Err(e) = self.grasp.system_into(&config.tolerances, &mut self.system) {
            self.system.begin_empty();
            self.frames.clear();
            return Err(e);
        }
        self.frames.record(&self.grasp);
        self.reload_faces(config)
    }

    fn load_matrices(&mut self, m: &Matrices<'_, R>, config: &Config) -> Result<(), Error> {
        self.analyzed = false;
        self.frames.clear();
        self.system.begin_empty();
        self.system.from_matrices(m, &config.tolerances)?;
        self.reload_faces(config)
    }

    fn load_system<const C2: usize, const N2: usize>(
        &mut self,
        sys: &System<C2, N2, R>,
        config: &Config,
    ) -> Result<(), Error> {
        self.analyzed = false;
        self.frames.clear();
        self.system.begin_empty();
        self.system.copy_from(sys)?;
        self.reload_faces(config)
    }

    fn reload_faces(&mut self, config: &Config) -> Result<(), Error> {
        self.kept.clear();
        self.equilibrium.clear();
        if self.system.n_c() == 0 || self.analyzed {
            return Ok(());
        }
        let r = self.force.load_faces(&self.system, &config.cone);
        if r.is_err() {
            self.system.begin_empty();
        } else {
            self.equilibrium
                .factor(&self.system, config.tolerances.rank_tol);
        }
        r
    }

    fn forces(
        &mut self,
        g: &[R],
        request: &ForceRequest<'_>,
        config: &Config,
        warm: bool,
    ) -> Result<ContactForces<'_, R>, Error> {
        let sys = &self.system;
        if sys.n_c() == 0 || self.analyzed {
            return Err(Error::NotLoaded);
        }
        let settings = &config.tolerances;
        let (n_nu, n_c, n_q) = (sys.n_nu(), sys.n_c(), sys.n_q());
        let mut minus_g = [R::ZERO; 6];
        check_wrench(g, n_nu, settings, &mut minus_g)?;
        // The kept request passed this check at the cycle that kept it, on
        // this system and configuration (a load or a new configuration
        // forgets it).
        let same = warm && self.kept.same(request);
        if !same {
            request.validate(n_c, n_q, settings)?;
        }
        let (lp, faces) = self.force.split();
        let program = Program {
            sys,
            faces,
            cone: &config.cone,
            req: request,
            rhs: minus_g.get(..n_nu).unwrap_or(&[]),
        };
        let mut marks = Marks {
            contacts: self.contact_limits.get_mut(..n_c).unwrap_or(&mut []),
            joints: self.joint_limits.get_mut(..n_q).unwrap_or(&mut []),
            blocking: Default::default(),
        };
        let lambda = self.lambda.get_mut(..sys.l()).unwrap_or(&mut []);
        // A cold cycle: on the factor of the equilibrium when it applies.
        // Anything but a verified optimum there, an error included (a
        // value out of range in the shifted rows), is the printed
        // program's to answer.
        let (reduced, tried) = if warm {
            (None, 0)
        } else {
            program
                .solve_reduced(&self.equilibrium, lp, &config.lp, lambda, &mut marks)
                .unwrap_or((None, 0))
        };
        let null_space = reduced.is_some();
        let mut warmed = false;
        let out = match reduced {
            Some(out) => {
                // The simplex holds another program than the printed one.
                self.kept.clear();
                self.basis_current = false;
                out
            }
            None => {
                let start = WarmStart {
                    kept: &mut self.kept,
                    basis: &mut self.basis,
                    current: &mut self.basis_current,
                    warm,
                    same,
                };
                let (mut out, w) =
                    solve_printed(&program, lp, start, &config.lp, &mut marks, lambda)?;
                warmed = w;
                // The cycle's pivots: the null-space attempt's too.
                out.result.pivots = out.result.pivots.saturating_add(tried);
                out
            }
        };
        let blocking = marks.blocking;
        let tau = self.tau.get_mut(..n_q).unwrap_or(&mut []);
        for (q, t) in tau.iter_mut().enumerate() {
            *t = lambda
                .iter()
                .enumerate()
                .map(|(k, x)| sys.j.get(k, q) * *x)
                .sum();
        }
        let friction_use = self.friction_use.get_mut(..n_c).unwrap_or(&mut []);
        for (u, b) in friction_use.iter_mut().zip(sys.blocks()) {
            let part = lambda.get(b.offset..b.offset + b.len).unwrap_or(&[]);
            *u = friction_use_of(part, b.mu, b.model, sys.space);
        }
        let margin_objective = matches!(request.objective, Objective::Margin { .. });
        let status = Resist::of(&out, margin_objective, settings.closed_tol);
        let grip = out.d.map(|_| {
            sys.blocks()
                .iter()
                .map(|b| lambda.get(b.offset).copied().unwrap_or(R::ZERO))
                .sum::<R>()
                .to_f64()
        });
        Ok(ContactForces {
            status,
            objective: request.objective,
            margin: if margin_objective { out.d } else { None },
            grip,
            reason: (status == Resist::CannotResist).then_some(blocking),
            lp: out,
            warm: warmed,
            null_space,
            lambda,
            tau,
            friction_use,
            contact_limits: self.contact_limits.get(..n_c).unwrap_or(&[]),
            joint_limits: self.joint_limits.get(..n_q).unwrap_or(&[]),
        })
    }

    fn forget(&mut self) {
        self.basis.clear();
        self.kept.clear();
        self.frames.clear();
    }

    fn system(&self) -> &System<C, N, R> {
        &self.system
    }
}

/// What a warm start keeps between cycles, lent to one printed solve.
struct WarmStart<'a, const C: usize, const Q: usize, const L: usize> {
    kept: &'a mut KeptRequest<C, Q>,
    basis: &'a mut Basis<L>,
    /// `basis` is the one the simplex ended the last cycle in.
    current: &'a mut bool,
    /// The warm start is on; `same`: only g changed since the kept cycle.
    warm: bool,
    same: bool,
}

/// The printed program solved: re-solved in place when only g changed,
/// else written and solved from the last basis (warm) or cold; lambda into
/// `lambda`, the limits at their bounds into `marks`. The outcome and
/// whether it started from the last cycle's basis.
fn solve_printed<
    const C: usize,
    const Q: usize,
    const N: usize,
    const F: usize,
    const T: usize,
    const L: usize,
    R: Real,
>(
    program: &Program<'_, C, N, F, R>,
    lp: &mut SimplexWorkspace<T, L, R>,
    start: WarmStart<'_, C, Q, L>,
    lp_settings: &SimplexSettings,
    marks: &mut Marks<'_>,
    lambda: &mut [R],
) -> Result<(LpOutcome, bool), Error> {
    // Only g changed since the last optimal cycle: re-solve in place.
    let mut resolved = None;
    if start.same {
        let mut ranges = [(R::ZERO, R::ZERO); 6];
        for (r, &b) in ranges.iter_mut().zip(program.rhs) {
            *r = (b, b);
        }
        let ranges = ranges.get(..program.rhs.len()).unwrap_or(&[]);
        // (The configuration's settings were checked when it was set.)
        resolved = lp.resolve_checked(0, ranges, lp_settings)?;
    }
    // A re-solve in place that needed no pivot and no bound flip ends in
    // the basis it started from, each non-basic line on its side.
    let kept_basis = resolved.is_some_and(|r| r.status == Status::Optimal && r.pivots == 0);
    let (r, mut warmed) = match resolved {
        Some(r) => (r, true),
        None => {
            start.kept.clear();
            program.write(lp)?;
            start.kept.keep(program.req);
            if start.warm {
                lp.solve_from(start.basis, lp_settings)?
            } else {
                (lp.solve(lp_settings)?, false)
            }
        }
    };
    if warmed && r.status != Status::Optimal {
        // Every outcome but an optimum is the cold solve's own (kept in
        // `lp.result()`, which the check below reads).
        program.write(lp)?;
        lp.solve(lp_settings)?;
        warmed = false;
    }
    if start.warm && !(kept_basis && *start.current) {
        lp.record_basis(start.basis);
    }
    *start.current = start.warm;
    let out = program.verify(lp, lp_settings, marks);
    for (x, &v) in lambda.iter_mut().zip(lp.solution()) {
        *x = v;
    }
    Ok((out, warmed))
}

/// `|lambda_t| / (mu lambda_n)` of one contact's components (n, t, o[, m_n])
/// on the exact Coulomb cone; `None` for PwoF or when `mu lambda_n <= 0`.
fn friction_use_of<R: Real>(
    part: &[R],
    mu: R,
    model: crate::ContactModel,
    space: crate::Space,
) -> Option<R> {
    if model == crate::ContactModel::PwoF {
        return None;
    }
    let n = part.first().copied().unwrap_or(R::ZERO);
    let t = part.get(1).copied().unwrap_or(R::ZERO);
    let o = match space {
        crate::Space::Spatial => part.get(2).copied().unwrap_or(R::ZERO),
        crate::Space::Planar => R::ZERO,
    };
    let cap = mu * n;
    (cap > R::ZERO).then(|| t.hypot(o) / cap)
}

#[cfg(test)]
mod tests {
    use super::friction_use_of;
    use crate::{ContactModel, Space};

    #[test]
    fn friction_use_is_on_the_exact_cone_and_none_without_a_normal_force() {
        // |(0.3, 0.4)| / (0.5 * 2) = 0.5; planar: o is not a component.
        let part = [2.0f64, 0.3, 0.4];
        let u = friction_use_of(&part, 0.5, ContactModel::HF, Space::Spatial);
        assert!((u.unwrap() - 0.5).abs() < 1e-15);
        let u = friction_use_of(&part, 0.5, ContactModel::HF, Space::Planar);
        assert!((u.unwrap() - 0.3).abs() < 1e-15);
        // No normal force, no friction coefficient, or no friction at all:
        // no ratio (not 0 / 0 or x / 0).
        for (part, mu, model) in [
            ([0.0f64, 0.0, 0.0], 0.5, ContactModel::HF),
            ([0.0, 0.1, 0.0], 0.5, ContactModel::SF),
            ([1.0, 0.0, 0.0], 0.0, ContactModel::HF),
            ([1.0, 0.1, 0.0], 0.5, ContactModel::PwoF),
        ] {
            assert_eq!(
                friction_use_of(&part, mu, model, Space::Spatial),
                None,
                "{part:?} {mu} {model:?}"
            );
        }
    }
}
