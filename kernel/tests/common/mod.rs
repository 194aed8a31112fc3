//! Chapter example grasps shared by the integration tests.
// Tests may index, unwrap and panic: a failure is the point.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::indexing_slicing,
    clippy::panic,
    clippy::needless_range_loop
)]
#![allow(dead_code)]

pub mod hand;
pub mod lp;
pub mod splitmix;

use grasp_kernel::{Contact, ContactModel, Grasp, Joint, Space};

/// The shipped capacities.
pub type G16 = Grasp<16, 32>;

pub const L1: f64 = 1.0;
pub const L2: f64 = 0.5;
pub const L3: f64 = 1.5;
pub const L4: f64 = 1.0;
pub const L5: f64 = 0.5;
pub const L6: f64 = 0.8;
pub const L7: f64 = 0.0;

/// (cos, sin) of theta_1, theta_2 (chapter-examples.md: both sines are -0.6).
pub const TH: [(f64, f64); 2] = [(-0.8, -0.6), (0.8, -0.6)];

/// Contact-frame vector (a, b, c) of contact i expressed in {N}: a n + b t + c o.
pub fn in_n(i: usize, v: [f64; 3]) -> [f64; 3] {
    let (c, s) = TH[i];
    let n = [-c, -s, 0.0];
    let t = [s, -c, 0.0];
    let o = [0.0, 0.0, 1.0];
    [0, 1, 2].map(|k| v[0] * n[k] + v[1] * t[k] + v[2] * o[k])
}

pub fn example_1(models: [ContactModel; 2]) -> G16 {
    let mut g = G16::new(Space::Spatial);
    for (i, m) in models.into_iter().enumerate() {
        let (c, s) = TH[i];
        let mut contact = Contact::new([c, s, 0.0], [-c, -s, 0.0], m);
        contact.tangent = Some([s, -c, 0.0]);
        contact.mu = 1.0;
        contact.torsion = 0.5;
        g.push_contact(contact).unwrap();
    }
    let point = |i: usize| [TH[i].0, TH[i].1, 0.0];
    let origin = |i: usize, off: [f64; 3]| {
        let o = in_n(i, off);
        let c = point(i);
        [c[0] - o[0], c[1] - o[1], c[2] - o[2]]
    };
    let r = 0.5f64.sqrt();
    let joints = [
        (0, [L2, L1, 0.0], [0.0, 0.0, 1.0]),
        (0, [L7, L3, 0.0], [0.0, 0.0, 1.0]),
        (1, [L4, -L5, 0.0], [0.0, -1.0, 0.0]),
        (1, [L4, -L5, 0.0], [-r, -r, 0.0]),
        (1, [L6, 0.0, 0.0], [0.0, 0.0, 1.0]),
    ];
    for (i, off, axis) in joints {
        g.push_joint(Joint::revolute(origin(i, off), in_n(i, axis), 1 << i))
            .unwrap();
    }
    g
}

/// Example 3 (l = 1): one finger, three HF contacts (Fig. 28.15).
pub fn example_3() -> G16 {
    let l = 1.0;
    let mut g = G16::new(Space::Spatial);
    for (c, n, t) in [
        ([-l, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
        ([0.0, l, 0.0], [0.0, -1.0, 0.0], [1.0, 0.0, 0.0]),
        ([l, 0.0, 0.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]),
    ] {
        let mut contact = Contact::new(c, n, ContactModel::HF);
        contact.tangent = Some(t);
        g.push_contact(contact).unwrap();
    }
    let z = [0.0, 0.0, 1.0];
    g.push_joint(Joint::revolute([-l, -l, 0.0], z, 0b111))
        .unwrap();
    g.push_joint(Joint::revolute([-l, l, 0.0], z, 0b110))
        .unwrap();
    g.push_joint(Joint::revolute([l, l, 0.0], z, 0b100))
        .unwrap();
    g
}

/// What one [`grasp_kernel::ContactForceSolver::resist`] cycle returned, with
/// lambda and tau copied out.
#[derive(Debug, Clone, PartialEq)]
pub struct Resisted {
    pub status: grasp_kernel::Resist,
    pub margin: Option<f64>,
    pub lp: grasp_kernel::force::LpOutcome,
    pub lambda: Vec<f64>,
    pub tau: Vec<f64>,
}

/// Loads `sys` into a fresh shipped-capacity solver configured with `config`
/// and resists `g` within `budget` (the controller's per-cycle solve).
pub fn resist<const C: usize, const N: usize>(
    sys: &grasp_kernel::System<C, N>,
    g: &[f64],
    budget: f64,
    config: &grasp_kernel::Config,
) -> Result<Resisted, grasp_kernel::Error> {
    let mut solver: Box<grasp_kernel::ContactForceSolver<grasp_kernel::caps::Shipped>> =
        Box::default();
    solver.set_config(*config)?;
    solver.load_system(sys)?;
    let f = solver.resist(g, budget)?;
    Ok(Resisted {
        status: f.status,
        margin: f.margin,
        lp: f.lp,
        lambda: f.lambda().to_vec(),
        tau: f.tau().to_vec(),
    })
}

/// The configuration of (tolerances, cone, simplex) settings.
pub fn config(
    tolerances: &grasp_kernel::Settings,
    cone: &grasp_kernel::cone::ConeSettings,
    lp: &grasp_kernel::SimplexSettings,
) -> grasp_kernel::Config {
    grasp_kernel::Config {
        tolerances: *tolerances,
        cone: *cone,
        lp: *lp,
    }
}

/// A small deterministic generator (xorshift64*), so random cases are the
/// same on every run.
pub struct Rng(pub u64);

impl Rng {
    /// Uniform in [0, 1).
    pub fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [a, b).
    pub fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.next()
    }
}

/// A planar system given by its matrices (G: 3 rows of l entries, J: l rows
/// of n_q entries or empty), at the capacity of 4 contacts.
pub fn planar_matrices(
    g: &[&[f64]],
    j: &[&[f64]],
    contacts: &[(ContactModel, f64, f64)],
) -> grasp_kernel::System<4, 64> {
    let mut sys = grasp_kernel::System::new();
    sys.from_matrices(
        &grasp_kernel::Matrices {
            space: Space::Planar,
            g,
            j,
            contacts,
        },
        &grasp_kernel::Settings::DEFAULT,
    )
    .unwrap();
    sys
}

/// The diagonal squeeze of `force_check.rs`: two planar HF contacts at
/// (1, 1) and (-1, -1), normals -x and +x, tangents -y and +y, friction
/// mu1 and mu2; columns (n1, t1, n2, t2), N(G) = span (1, 1, 1, 1).
pub fn diagonal_squeeze(mu1: f64, mu2: f64) -> grasp_kernel::System<4, 64> {
    let hf = ContactModel::HF;
    planar_matrices(
        &[
            &[-1.0, 0.0, 1.0, 0.0],
            &[0.0, -1.0, 0.0, 1.0],
            &[1.0, -1.0, 1.0, -1.0],
        ],
        &[],
        &[(hf, mu1, 0.0), (hf, mu2, 0.0)],
    )
}

/// Two planar frictionless contacts pushing against each other along x
/// (G's rows (-1, 1), (0, 0), (0, 0)) and one joint whose column of J is
/// `j` (l = 2 rows, n_q = 1), or no joint.
pub fn pwof_squeeze(j: Option<[f64; 2]>) -> grasp_kernel::System<4, 64> {
    let p = (ContactModel::PwoF, 0.0, 0.0);
    let g: [&[f64]; 3] = [&[-1.0, 1.0], &[0.0, 0.0], &[0.0, 0.0]];
    match j {
        Some([a, b]) => planar_matrices(&g, &[&[a], &[b]], &[p, p]),
        None => planar_matrices(&g, &[], &[p, p]),
    }
}
