//! Seeded random grasps, the same on every platform: the inputs of the
//! benchmarks (`grasp-bench`), of the worst-case run (`worst_case`) and of
//! the worst-case test (`host/tests/worst_case.rs`).

use grasp_kernel::{Contact, ContactModel, Joint, Space, caps};

/// SplitMix64: a tiny, seedable, portable generator (the same stream on
/// every platform), so the benches and tests need no `rand` dependency.
#[derive(Debug, Clone)]
pub struct Rng(u64);

impl Rng {
    /// A generator with the given seed.
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }
    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Uniform in [a, b).
    pub fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.unit()
    }
    /// A uniformly distributed unit 3-vector.
    pub fn direction(&mut self) -> [f64; 3] {
        let z = self.range(-1.0, 1.0);
        let a = self.range(0.0, core::f64::consts::TAU);
        let r = (1.0 - z * z).sqrt();
        unit([r * a.cos(), r * a.sin(), z])
    }
}

/// `v / |v|`.
pub fn unit(v: [f64; 3]) -> [f64; 3] {
    let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    [v[0] / n, v[1] / n, v[2] / n]
}

/// How far [`random_grasp`] tilts a normal from the radial direction: the
/// normal is `unit(-p + TILT * r)`, r a random unit vector (up to about 27
/// degrees), so the object is not a sphere and frictionless contacts can
/// resist moments (with radial normals rank(G_n) would be 3 for any n_c).
pub const TILT: f64 = 0.5;

/// A random grasp: `n_c` contacts of `model` (mu in [0.4, 1.0), torsion in
/// [0.1, 0.5)) at uniformly random points of the unit sphere, normals
/// pointing inwards tilted by [`TILT`] (the default tangent), and a hand of `n_q`
/// revolute joints dealt round-robin to `n_c` one-contact fingers: joint q
/// sits on finger `q mod n_c`, 1 to 2 units out from its contact, about a
/// random axis, and moves that finger's contact (28.8). Seeded: the same
/// `(n_c, n_q, model, seed)` is the same grasp everywhere.
pub fn random_grasp(n_c: usize, n_q: usize, model: ContactModel, seed: u64) -> Box<caps::Grasp> {
    let mut rng = Rng::new(seed);
    let mut g = Box::new(caps::Grasp::new(Space::Spatial));
    let mut points = Vec::with_capacity(n_c);
    for _ in 0..n_c {
        let p = rng.direction();
        let t = rng.direction();
        let n = unit([
            -p[0] + TILT * t[0],
            -p[1] + TILT * t[1],
            -p[2] + TILT * t[2],
        ]);
        let mut c = Contact::new(p, n, model);
        c.mu = rng.range(0.4, 1.0);
        c.torsion = rng.range(0.1, 0.5);
        g.push_contact(c).expect("within capacity");
        points.push(p);
    }
    for q in 0..n_q {
        let f = q % n_c.max(1);
        let p = points[f];
        let out = rng.range(1.0, 2.0);
        let jitter = rng.direction();
        let origin = [
            p[0] * (1.0 + out) + 0.3 * jitter[0],
            p[1] * (1.0 + out) + 0.3 * jitter[1],
            p[2] * (1.0 + out) + 0.3 * jitter[2],
        ];
        g.push_joint(Joint::revolute(origin, rng.direction(), 1u64 << f))
            .expect("within capacity");
    }
    g
}
