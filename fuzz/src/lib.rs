//! The fuzz targets' bodies, as a library so a regression can be replayed
//! from a normal test (`cargo test --manifest-path fuzz/Cargo.toml`).
//!
//! `analysis`: bytes decode into a grasp (space, up to 17 contacts, up to 33
//! joints, settings), which runs through every kernel stage: G~, J~, G, J,
//! the subspaces and least-norm solves, LP1 in its three variants, LP2, LP3,
//! force closure, the contact forces, the cones and Nguyen's tests. Besides
//! "no panic, no hang", every `Ok` answer is checked for what must hold
//! whatever the input: finite values, rank + nullity = columns, closed
//! implies d* > closed_tol, and resisted forces inside their cones.
//!
//! `fixture`: bytes as text through the TOML fixture parser and, when it
//! parses, through the whole report (JSON and text).

use grasp_kernel::caps::Shipped;
use grasp_kernel::closure::{self, Lp1Variant, Lp1Workspace};
use grasp_kernel::cone::{self, Approximation, ConeSettings};
use grasp_kernel::force::{self, CapsForceWorkspace};
use grasp_kernel::nguyen::{self, NguyenSettings};
use grasp_kernel::simplex::{SimplexSettings, Status};
use grasp_kernel::subspace::{self, CapsWorkspace};
use grasp_kernel::{
    Analyzer, Config, Contact, ContactForceSolver, ContactModel, Joint, JointKind, Mat, Resist,
    Settings, Space, caps,
};

/// Reads values from the fuzzer's bytes; zeros once they run out.
pub struct Bytes<'a> {
    data: &'a [u8],
    pos: usize,
}

const SPECIAL: [f64; 16] = [
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    0.0,
    -0.0,
    1e300,
    -1e300,
    1e-300,
    5e-324,
    f64::MAX,
    f64::MIN_POSITIVE,
    1e-9,
    1e9,
    1e50,
    1.0 + 1e-7,
    1.0 - 2e-6,
];

impl<'a> Bytes<'a> {
    /// A reader over `data`.
    pub fn new(data: &'a [u8]) -> Self {
        Self { data, pos: 0 }
    }
    fn byte(&mut self) -> u8 {
        let b = self.data.get(self.pos).copied().unwrap_or(0);
        self.pos += 1;
        b
    }
    fn u16(&mut self) -> u16 {
        u16::from(self.byte()) | (u16::from(self.byte()) << 8)
    }
    fn u64(&mut self) -> u64 {
        (0..8).fold(0u64, |a, k| a | (u64::from(self.byte()) << (8 * k)))
    }
    /// Mostly moderate values in [-4, 4), sometimes special or raw bits.
    fn real(&mut self) -> f64 {
        match self.byte() % 16 {
            0 => f64::from_bits(self.u64()),
            1 => SPECIAL[usize::from(self.byte()) % SPECIAL.len()],
            _ => f64::from(self.u16() as i16) / 8192.0,
        }
    }
    fn vec3(&mut self) -> [f64; 3] {
        [self.real(), self.real(), self.real()]
    }
    /// Mostly unit vectors (planar: in the plane), sometimes anything.
    fn dir(&mut self, planar: bool) -> [f64; 3] {
        let tag = self.byte() % 8;
        let mut v = self.vec3();
        if planar {
            v[2] = 0.0;
        }
        match tag {
            0 => v,
            1 => {
                let k = usize::from(self.byte()) % if planar { 2 } else { 3 };
                let mut e = [0.0; 3];
                e[k] = if self.byte() & 1 == 0 { 1.0 } else { -1.0 };
                e
            }
            _ => {
                let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
                if n.is_finite() && n > 1e-3 {
                    v.map(|x| x / n)
                } else {
                    [1.0, 0.0, 0.0]
                }
            }
        }
    }
    fn nonneg(&mut self) -> f64 {
        let x = self.real();
        if self.byte() % 8 == 0 { x } else { x.abs() }
    }
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Decodes a grasp and the analysis parameters from bytes.
pub fn decode(data: &[u8]) -> (Box<caps::Grasp>, ConeSettings, Vec<f64>, Option<Vec<usize>>) {
    let mut b = Bytes::new(data);
    let head = b.byte();
    let space = if head & 1 == 0 {
        Space::Spatial
    } else {
        Space::Planar
    };
    let planar = space == Space::Planar;
    let n_c = usize::from(b.byte()) % (caps::CONTACTS + 2);
    let n_q = usize::from(b.byte()) % (caps::JOINTS + 2);
    let scale = [1.0, 1e-3, 1e3, 1.0][usize::from(b.byte() % 4)];
    let mut g = Box::new(caps::Grasp::new(space));
    if head & 2 != 0 {
        g.object_origin = b.vec3();
        if planar {
            g.object_origin[2] = 0.0;
        }
    }
    for _ in 0..n_c {
        let mut p = b.vec3().map(|x| x * scale);
        if planar {
            p[2] = 0.0;
        }
        let n = b.dir(planar);
        let model = match b.byte() % 3 {
            0 => ContactModel::PwoF,
            1 => ContactModel::HF,
            _ if planar && b.byte() % 4 != 0 => ContactModel::HF,
            _ => ContactModel::SF,
        };
        let mut c = Contact::new(p, n, model);
        c.tangent = match b.byte() % 4 {
            0 if !planar => {
                let t = cross(n, b.dir(false));
                let m = (t[0] * t[0] + t[1] * t[1] + t[2] * t[2]).sqrt();
                Some(if m > 1e-3 { t.map(|x| x / m) } else { t })
            }
            1 => Some(b.dir(planar)),
            _ => None,
        };
        c.mu = b.nonneg();
        c.torsion = b.nonneg();
        // Over capacity is an error the kernel must report: keep going.
        let _ = g.push_contact(c);
    }
    for _ in 0..n_q {
        let kind = b.byte();
        let axis = if planar && kind & 1 == 0 {
            [0.0, 0.0, if kind & 2 == 0 { 1.0 } else { -1.0 }]
        } else {
            b.dir(planar && kind & 1 == 1)
        };
        let mut origin = b.vec3().map(|x| x * scale);
        if planar {
            origin[2] = 0.0;
        }
        let mask = match b.byte() % 8 {
            0 => b.u64(),
            _ => u64::from(b.u16()) & ((1u64 << n_c.min(16)) - 1).max(1),
        };
        let mut j = Joint::revolute(origin, axis, mask);
        if kind & 1 == 1 {
            j.kind = JointKind::Prismatic;
        }
        j.locked = kind & 0x10 != 0;
        let _ = g.push_joint(j);
    }
    let cone = ConeSettings {
        generators: match b.byte() % 8 {
            0 => usize::from(b.byte()),
            k => 2 + usize::from(k),
        },
        approximation: if b.byte() & 1 == 0 {
            Approximation::Inscribed
        } else {
            Approximation::Circumscribed
        },
        characteristic_length: match b.byte() % 4 {
            0 => b.real(),
            _ => 1.0,
        },
    };
    let wrench: Vec<f64> = (0..space.n_nu() + usize::from(b.byte() % 8 == 0))
        .map(|_| b.real())
        .collect();
    let rows = match b.byte() % 4 {
        0 => Some(
            (0..usize::from(b.byte() % 5))
                .map(|_| usize::from(b.byte() % 7))
                .collect(),
        ),
        _ => None,
    };
    (g, cone, wrench, rows)
}

fn finite(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// The `analysis` target's body.
pub fn analysis(data: &[u8]) {
    let (g, cone, wrench, rows) = decode(data);
    let s = Settings::DEFAULT;
    let lp = SimplexSettings::DEFAULT;
    let mut m = Box::new(Mat::<{ caps::MAT }>::new());
    let _ = g.complete_grasp_matrix_t(&s, &mut m);
    let _ = g.complete_hand_jacobian(&s, &mut m);
    let mut sys = Box::new(caps::System::new());
    if let Err(e) = g.system_into(&s, &mut sys) {
        let _ = e.to_string();
        return;
    }
    assert!(
        sys.g.is_finite() && sys.j.is_finite(),
        "validated input gave a non-finite G or J"
    );
    let sub = check_subspaces(&sys, &s, &wrench);
    check_form_closure(&sys, rows.as_deref(), &s, &lp);
    let stage_fc = check_force_closure(&sys, &sub, &s, &cone, &lp);
    // The front door runs the same pipeline: its analysis must be the one
    // the stages gave above, and its contact forces must stay in the cones.
    let config = Config {
        tolerances: s,
        cone,
        lp,
    };
    let mut analyzer: Box<Analyzer<Shipped>> = Box::default();
    if analyzer.set_config(config).is_ok() && analyzer.set_form_rows(rows.as_deref()).is_ok() {
        if let Ok(a) = analyzer.analyze(&g) {
            assert_eq!(
                a.subspaces, sub,
                "Analyzer's subspaces differ from the stage's"
            );
            if let Ok(fc) = stage_fc {
                assert_eq!(a.force_closure, fc, "Analyzer's force closure differs");
            }
        }
    }
    check_contact_forces(&sys, &config, &wrench);
    check_cones_and_nguyen(&g, &sys, &s, &cone);
}

/// The subspaces: rank + nullity = columns, finite bases, and finite
/// least-norm solves within the magnitude limit.
fn check_subspaces(sys: &caps::System, s: &Settings, wrench: &[f64]) -> subspace::Subspaces {
    let (n_nu, l, n_q) = (sys.n_nu(), sys.l(), sys.n_q());
    let mut sws = Box::new(CapsWorkspace::new());
    let sub = subspace::analyze(sys, s, &mut sws).expect("valid system");
    assert_eq!(sub.rank.g + sub.nullity.g, l);
    assert_eq!(sub.rank.g + sub.nullity.gt, n_nu);
    assert_eq!(sub.rank.j + sub.nullity.j, n_q);
    assert_eq!(sub.rank.j + sub.nullity.jt, l);
    assert!(sub.nullity.g_jt <= sub.nullity.g.min(sub.nullity.jt));
    assert!(finite(sws.null_g().as_slice()) && finite(sws.null_g_jt().as_slice()));

    // The least-norm solves are checked within the documented magnitude
    // limit (Settings::max_magnitude); beyond it their residual overflows
    // (a finding in subspace.rs, see kernel/tests/robustness.rs).
    let in_range = |v: &[f64]| v.iter().all(|x| x.abs() <= s.max_magnitude);
    let rhs: Vec<f64> = (0..l)
        .map(|k| wrench.get(k % wrench.len().max(1)).copied().unwrap_or(0.0))
        .collect();
    let mut q_dot = vec![0.0; n_q];
    if let Ok(r) = subspace::joint_velocity(sys, s, &rhs, &mut q_dot, &mut sws) {
        assert!(
            !in_range(&rhs) || finite(&q_dot) && r.residual.is_finite(),
            "{r:?}"
        );
    }
    let mut lambda = vec![0.0; l];
    if let Ok(r) = subspace::contact_force_for_wrench(sys, s, wrench, &mut lambda, &mut sws) {
        assert!(
            !in_range(wrench) || finite(&lambda) && r.residual.is_finite(),
            "{r:?}"
        );
    }
    sub
}

/// LP1 in its three variants: finite d*, in [0, 1] for the standard one,
/// and closed only with d* > closed_tol and full rank(G_n).
fn check_form_closure(
    sys: &caps::System,
    rows: Option<&[usize]>,
    s: &Settings,
    lp: &SimplexSettings,
) {
    let mut cws = Box::new(Lp1Workspace::new());
    for v in [
        Lp1Variant::Standard,
        Lp1Variant::Binary,
        Lp1Variant::Signed { big: 1e3 },
    ] {
        if let Ok(f) = closure::form_closure(sys, rows, v, s, lp, &mut cws) {
            if let Some(d) = f.d {
                assert!(d.is_finite(), "{v:?}: d* = {d}");
                if v == Lp1Variant::Standard {
                    assert!(d >= -1e-9 && d <= 1.0 + 1e-9, "LP1 d* = {d}");
                }
            }
            if f.closed && v != Lp1Variant::Binary {
                assert!(f.d.is_some_and(|d| d > s.closed_tol), "{f:?}");
            }
            if f.closed {
                assert_eq!(f.rank_gn, f.rows);
            }
        }
    }
}

/// LP2, LP3 and the force-closure verdict: finite d* >= 0 where verified,
/// and closed only with every condition of Definition 10.
fn check_force_closure(
    sys: &caps::System,
    sub: &subspace::Subspaces,
    s: &Settings,
    cone: &ConeSettings,
    lp: &SimplexSettings,
) -> Result<force::ForceClosure, grasp_kernel::Error> {
    let n_nu = sys.n_nu();
    let mut fws = Box::new(CapsForceWorkspace::new());
    if let Ok(o) = force::lp2(sys, cone, lp, &mut fws) {
        // An optimum whose point fails the independent check has no d
        // (`LpOutcome::inaccurate`): reported, never a verdict.
        if o.result.status == Status::Optimal && !o.inaccurate() {
            let d = o.d.expect("verified optimum has d");
            assert!(d.is_finite() && d >= -1e-9, "LP2 d* = {d}");
        }
    }
    if let Ok(o) = force::lp3(sys, lp, &mut fws) {
        if let Some(d) = o.d {
            assert!(d.is_finite() && d >= -1e-9, "LP3 d* = {d}");
        }
    }
    let stage_fc = force::force_closure(sys, sub, s, cone, lp, &mut fws);
    if let Ok(fc) = stage_fc {
        if fc.closed {
            assert!(fc.frictional_form_closure && sub.nullity.g_jt == 0 && sub.rank.g == n_nu);
            assert!(fc.lp2.and_then(|o| o.d).is_some_and(|d| d > s.closed_tol));
        }
    }
    stage_fc
}

/// The contact forces of the front door: a resisted wrench's forces are
/// finite and inside every cone face.
fn check_contact_forces(sys: &caps::System, config: &Config, wrench: &[f64]) {
    let (l, n_q) = (sys.l(), sys.n_q());
    let cone = config.cone;
    let budget = 1.0 + sys.n_c() as f64;
    let mut solver: Box<ContactForceSolver<Shipped>> = Box::default();
    let loaded = solver.set_config(*config).is_ok() && solver.load_system(sys).is_ok();
    if let (true, Ok(c)) = (loaded, solver.resist(wrench, budget)) {
        let (lam, tau) = (c.lambda(), c.tau());
        assert_eq!((lam.len(), tau.len()), (l, n_q));
        if c.status == Resist::Resisted {
            assert!(finite(lam) && finite(tau) && c.margin.is_some_and(f64::is_finite));
            let mut f = Box::new(Mat::<{ 64 * 2 * 64 * 4 }>::new());
            if cone::friction_constraints(sys, &cone, &mut f).is_ok() {
                let scale = lam.iter().fold(1.0f64, |a, x| a.max(x.abs()));
                for r in 0..f.rows() {
                    let v: f64 = f.row(r).iter().zip(lam).map(|(a, b)| a * b).sum();
                    assert!(
                        v >= -1e-6 * scale,
                        "resisted lambda outside cone face {r}: {v}"
                    );
                }
            }
        }
    }
}

/// Every contact's faces finite, its generators computed, and Nguyen's
/// tests on the first contacts never NaN.
fn check_cones_and_nguyen(
    g: &grasp_kernel::caps::Grasp,
    sys: &caps::System,
    s: &Settings,
    cone: &ConeSettings,
) {
    let mut fm = Box::new(Mat::<{ 4 * 66 }>::new());
    for (i, b) in sys.blocks().iter().enumerate() {
        if cone::faces(i, b.model, sys.space, b.mu, b.torsion, cone, &mut fm).is_ok() {
            assert!(
                fm.is_finite(),
                "contact {i}: non-finite face for mu {} torsion {}",
                b.mu,
                b.torsion
            );
        }
        let _ = cone::generators(i, b.model, sys.space, b.mu, b.torsion, cone, &mut fm);
    }
    if g.contacts().len() >= 4 {
        let c = g.contacts();
        let p = [0, 1, 2, 3].map(|k| [c[k].point[0], c[k].point[1]]);
        let n = [0, 1, 2, 3].map(|k| [c[k].normal[0], c[k].normal[1]]);
        if let Ok(r) = nguyen::nguyen_four(&p, &n, s, &NguyenSettings::DEFAULT) {
            assert!(!r.margin.is_nan());
        }
        let mu = [c[0].mu, c[1].mu];
        let _ = nguyen::nguyen_two_cones(
            &[p[0], p[1]],
            &[n[0], n[1]],
            &mu,
            s,
            &NguyenSettings::DEFAULT,
        );
    }
}

/// The `fixture` target's body.
pub fn fixture(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(fx) = grasp_host::fixture::Fixture::parse("fuzz.toml", text) else {
        return;
    };
    let s = Settings::DEFAULT;
    if let Ok(mut r) = grasp_host::pipeline::analyze(&fx, &s) {
        let _ = r.to_json(true).to_string();
        let _ = r.to_text(true);
        let g = vec![0.5; fx.space.n_nu()];
        if grasp_host::pipeline::resist(&mut r, &fx, &g, None, &s).is_ok() {
            let _ = r.to_json(false).to_string();
        }
    }
}
