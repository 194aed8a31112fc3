//! Capacities: one type chosen once sizes every buffer of the front-door
//! types ([`crate::Analyzer`], [`crate::ContactForceSolver`]).
//!
//! A capacity is a zero-sized type implementing [`Capacity`], made by the
//! [`capacity!`](crate::capacity) macro from three numbers: contacts, joints
//! and cone generators (n_g at which every contact, all soft fingers, fits the
//! LPs at once). Every buffer size is computed from them by the `const fn`s
//! below, so a user never works one out by hand. Two presets ship:
//!
//! | preset | contacts | joints | n_g |
//! |---|---:|---:|---:|
//! | [`Shipped`] (the CLI's) | 16 | 32 | 8 |
//! | [`Small`] (a three-finger hand) | 4 | 12 | 8 |
//!
//! ```
//! grasp_kernel::capacity!(
//!     /// Five contacts, fifteen joints.
//!     pub MyHand { contacts: 5, joints: 15, generators: 8 }
//! );
//! static ANALYZER: grasp_kernel::Analyzer<MyHand> = grasp_kernel::Analyzer::new();
//! ```
//!
//! A grasp beyond the capacity (more contacts or joints, or more cone faces
//! than n_g on every contact gives) is an [`crate::Error::Capacity`], found
//! before any work.

/// Contacts per grasp at the shipped capacity.
pub const CONTACTS: usize = 16;
/// Joints per hand at the shipped capacity.
pub const JOINTS: usize = 32;
/// Largest l at the shipped capacity: every contact soft-finger.
pub const L: usize = 4 * CONTACTS;
/// Entries of a complete G~^T (6 n_c x 6) or J~ (6 n_c x n_q) buffer at the
/// shipped capacity: 6 n_c n_q.
pub const MAT: usize = 6 * CONTACTS * JOINTS;
/// The shipped grasp type.
pub type Grasp = crate::Grasp<CONTACTS, JOINTS>;
/// A system buffer at the shipped capacity (as large as [`MAT`], so it also
/// holds explicit matrices of any shape up to it).
pub type System = crate::System<CONTACTS, MAT>;

const fn max(a: usize, b: usize) -> usize {
    if a > b { a } else { b }
}

/// Largest l for `contacts` contacts: every contact soft-finger (l_i = 4).
pub const fn components(contacts: usize) -> usize {
    4 * contacts
}

/// Entries of a [`crate::System`] buffer: G (6 x l) and J (l x n_q) at most.
pub const fn system_entries(contacts: usize, joints: usize) -> usize {
    let l = components(contacts);
    max(6 * l, max(l * joints, joints))
}

/// Entries of each subspace buffer of [`crate::Analyzer`]: the bases, and
/// the working buffers it shares with the Form Closure Test, so
/// [`crate::subspace::Sizes::analysis`] of the largest system (n_nu = 6,
/// every contact soft-finger) joined with the SVD of G_n^T for rank(G_n)
/// (U: 6 x n_c, V: 6 x 6, 6 singular values; see [`lp1_svd_entries`]).
pub const fn analysis_subspace(contacts: usize, joints: usize) -> crate::subspace::Sizes {
    let gn = crate::subspace::Sizes {
        bases_l: 0,
        bases_q: 0,
        scratch: 0,
        svd_u: 6 * contacts,
        svd_v: 36,
        small: 6,
    };
    crate::subspace::Sizes::analysis(6, components(contacts), joints).join(gn)
}

/// Simplex entries of LP1 (28.36–28.40): (n_nu + 1) dense rows of
/// (n_c + 1) variables, the tableau and the stored rows
/// ([`crate::simplex::dense_entries`]).
pub const fn lp1_entries(contacts: usize) -> usize {
    crate::simplex::dense_entries(7, contacts + 1)
}

/// Lines (variables + rows) of LP1.
pub const fn lp1_lines(contacts: usize) -> usize {
    contacts + 1 + 7
}

/// Entries of the SVD of G_n for rank(G_n): n_nu x n_c, and its n_nu x n_nu
/// factor (so never below 36).
pub const fn lp1_svd_entries(contacts: usize) -> usize {
    max(6 * contacts, 36)
}

/// Face rows of every cone at once: 2 n_g per soft-finger contact (28.46).
pub const fn faces(contacts: usize, generators: usize) -> usize {
    2 * generators * contacts
}

/// Rows of the largest force program: LP2 and the contact-force LP
/// (n_nu + faces + 1) or LP3 (n_nu + n_q + n_c + 1).
pub const fn force_rows(contacts: usize, joints: usize, generators: usize) -> usize {
    max(
        6 + faces(contacts, generators) + 1,
        6 + joints + contacts + 1,
    )
}

/// Non-zeros of a face row: a contact's components (at most 4) and d.
const FACE_NONZEROS: usize = 5;

/// Simplex entries of LP2's shape with `extra` dense rows more (the
/// torque limits): the tableau and the stored rows
/// ([`crate::simplex::program_entries`]) of n_nu + `extra` dense rows of
/// l + 1 variables, the face rows of [`FACE_NONZEROS`] and the budget row
/// of one entry per contact.
const fn lp2_entries(contacts: usize, generators: usize, extra: usize) -> usize {
    lp2_program(
        components(contacts) + 1,
        6 + extra,
        faces(contacts, generators),
        contacts,
    )
}

/// Simplex entries of an LP2-shaped program of `vars` variables: `dense`
/// dense rows, `faces` face rows and the budget row over `contacts`.
pub(crate) const fn lp2_program(vars: usize, dense: usize, faces: usize, contacts: usize) -> usize {
    crate::simplex::program_entries(
        vars,
        &[(dense, vars), (faces, FACE_NONZEROS), (1, contacts)],
    )
}

/// Simplex entries of LP3: n_nu + n_q dense rows (G, J^T), the n_c rows
/// `lambda_n - d >= 0` of two entries and the budget row.
const fn lp3_entries(contacts: usize, joints: usize) -> usize {
    let vars = components(contacts) + 1;
    crate::simplex::program_entries(vars, &[(6 + joints, vars), (contacts, 2), (1, contacts)])
}

/// Simplex entries of the force programs (LP2, LP3 and the contact-force
/// LP): the tableau, rows x (l + 1) variables, and the stored rows.
pub const fn force_entries(contacts: usize, joints: usize, generators: usize) -> usize {
    max(
        lp2_entries(contacts, generators, 0),
        lp3_entries(contacts, joints),
    )
}

/// Lines (variables + rows) of the force programs.
pub const fn force_lines(contacts: usize, joints: usize, generators: usize) -> usize {
    components(contacts) + 1 + force_rows(contacts, joints, generators)
}

/// Rows of the largest program of [`crate::ContactForceSolver`]: the
/// contact-force LP with its budget row and a torque-limit row per joint
/// (n_nu + faces + 1 + n_q; LP3's rows are fewer, faces >= n_c).
pub const fn solver_rows(contacts: usize, joints: usize, generators: usize) -> usize {
    max(
        6 + faces(contacts, generators) + 1 + joints,
        force_rows(contacts, joints, generators),
    )
}

/// Simplex entries of [`crate::ContactForceSolver`]'s programs: the
/// tableau, rows x (l + 1) variables, and the stored rows (a torque-limit
/// row per joint, dense, beside LP2's).
pub const fn solver_entries(contacts: usize, joints: usize, generators: usize) -> usize {
    max(
        lp2_entries(contacts, generators, joints),
        force_entries(contacts, joints, generators),
    )
}

/// Lines (variables + rows) of [`crate::ContactForceSolver`]'s programs.
pub const fn solver_lines(contacts: usize, joints: usize, generators: usize) -> usize {
    components(contacts) + 1 + solver_rows(contacts, joints, generators)
}

/// Entries of the cached face rows: at most 4 entries per face row.
pub const fn face_entries(contacts: usize, generators: usize) -> usize {
    4 * faces(contacts, generators)
}

/// A capacity: how many contacts, joints and cone generators the buffers of
/// the front-door types hold. Implement it with [`capacity!`](crate::capacity),
/// which sizes the buffer types from the three numbers.
pub trait Capacity: 'static {
    /// Contacts per grasp.
    const CONTACTS: usize;
    /// Joints per hand.
    const JOINTS: usize;
    /// Cone generators n_g at which every contact, all soft fingers, fits.
    const GENERATORS: usize;
    /// The grasp type of this capacity in the scalar `R`.
    type Grasp<R: crate::Real>;
    /// The buffers of [`crate::Analyzer`] in the scalar `R`.
    type Analysis<R: crate::Real>: crate::analysis::AnalysisBuffers<
            Scalar = R,
            Grasp = Self::Grasp<R>,
            Forces = Self::Forces<R>,
        >;
    /// The buffers of [`crate::ContactForceSolver`] in the scalar `R`.
    type Forces<R: crate::Real>: crate::controller::ForceBuffers<Scalar = R, Grasp = Self::Grasp<R>>;
}

/// The grasp type of capacity `K` in the scalar `R` (`f64` unless chosen):
/// `caps::GraspOf::<caps::Small>::new(space)`.
pub type GraspOf<K, R = f64> = <K as Capacity>::Grasp<R>;

/// Defines a capacity type (see [`Capacity`]):
/// `capacity!(pub Name { contacts: C, joints: Q, generators: G });`.
#[macro_export]
macro_rules! capacity {
    ($(#[$meta:meta])* $vis:vis $name:ident {
        contacts: $c:expr, joints: $q:expr, generators: $g:expr $(,)?
    }) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        $vis struct $name;

        impl $crate::caps::Capacity for $name {
            const CONTACTS: usize = $c;
            const JOINTS: usize = $q;
            const GENERATORS: usize = $g;
            type Grasp<R: $crate::Real> = $crate::Grasp<{ $c }, { $q }, R>;
            type Analysis<R: $crate::Real> = $crate::analysis::AnalysisWorkspace<
                { $c },
                { $q },
                { $crate::caps::system_entries($c, $q) },
                { $crate::caps::analysis_subspace($c, $q).bases_l },
                { $crate::caps::analysis_subspace($c, $q).bases_q },
                { $crate::caps::analysis_subspace($c, $q).scratch },
                { $crate::caps::analysis_subspace($c, $q).svd_u },
                { $crate::caps::analysis_subspace($c, $q).svd_v },
                { $crate::caps::analysis_subspace($c, $q).small },
                { $crate::caps::solver_entries($c, $q, $g) },
                { $crate::caps::solver_lines($c, $q, $g) },
                { $crate::caps::face_entries($c, $g) },
                { $crate::caps::components($c) },
                R,
            >;
            type Forces<R: $crate::Real> = $crate::controller::SolverWorkspace<
                { $c },
                { $q },
                { $crate::caps::system_entries($c, $q) },
                { $crate::caps::solver_entries($c, $q, $g) },
                { $crate::caps::solver_lines($c, $q, $g) },
                { $crate::caps::face_entries($c, $g) },
                { $crate::caps::components($c) },
                R,
            >;
        }
    };
}

capacity!(
    /// The shipped capacity (the CLI's): 16 contacts, 32 joints, n_g = 8.
    pub Shipped { contacts: CONTACTS, joints: JOINTS, generators: 8 }
);

capacity!(
    /// A three-finger hand: 4 contacts, 12 joints, n_g = 8.
    pub Small { contacts: 4, joints: 12, generators: 8 }
);
