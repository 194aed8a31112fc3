//! A random hand for the quality tests: contacts near the unit sphere, a
//! finger of three revolute joints per contact and a wrist joint, under a
//! rigid motion and a change of length unit (moved here from
//! `tests/quality.rs`, unchanged, so `tests/f32_quality.rs` uses the same
//! hands).

use grasp_kernel::{Contact, ContactModel, Joint, Settings, Space, caps};

/// The contact models of the seeded hands of `quality.rs` and
/// `f32_quality.rs`: three HF; SF, HF, SF; HF, PwoF, HF, SF.
pub const MODELS: [&[ContactModel]; 3] = [
    &[ContactModel::HF, ContactModel::HF, ContactModel::HF],
    &[ContactModel::SF, ContactModel::HF, ContactModel::SF],
    &[
        ContactModel::HF,
        ContactModel::PwoF,
        ContactModel::HF,
        ContactModel::SF,
    ],
];

/// A small deterministic generator (xorshift64*), so failures reproduce.
pub struct HandRng(pub u64);
impl HandRng {
    pub fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let x = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D);
        (x >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
    pub fn unit(&mut self) -> [f64; 3] {
        loop {
            let v = [self.next(), self.next(), self.next()];
            let n = norm(v);
            if n > 0.2 {
                return v.map(|x| x / n);
            }
        }
    }
}

pub fn norm(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}
pub fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// A rigid motion x -> R x + t (R from a unit quaternion) and a length scale.
#[derive(Clone, Copy)]
pub struct Motion {
    pub r: [[f64; 3]; 3],
    pub t: [f64; 3],
    pub scale: f64,
}
impl Motion {
    pub const IDENTITY: Motion = Motion {
        r: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        t: [0.0; 3],
        scale: 1.0,
    };
    pub fn random(rng: &mut HandRng) -> Motion {
        let q = [rng.next(), rng.next(), rng.next(), rng.next()];
        let n = q.iter().map(|x| x * x).sum::<f64>().sqrt();
        let [w, x, y, z] = q.map(|v| v / n);
        Motion {
            r: [
                [
                    1.0 - 2.0 * (y * y + z * z),
                    2.0 * (x * y - z * w),
                    2.0 * (x * z + y * w),
                ],
                [
                    2.0 * (x * y + z * w),
                    1.0 - 2.0 * (x * x + z * z),
                    2.0 * (y * z - x * w),
                ],
                [
                    2.0 * (x * z - y * w),
                    2.0 * (y * z + x * w),
                    1.0 - 2.0 * (x * x + y * y),
                ],
            ],
            t: [rng.next() * 3.0, rng.next() * 3.0, rng.next() * 3.0],
            scale: 1.0,
        }
    }
    pub fn dir(&self, v: [f64; 3]) -> [f64; 3] {
        let r = &self.r;
        [0, 1, 2].map(|i| r[i][0] * v[0] + r[i][1] * v[1] + r[i][2] * v[2])
    }
    pub fn point(&self, v: [f64; 3]) -> [f64; 3] {
        let d = self.dir(v);
        [0, 1, 2].map(|i| self.scale * (d[i] + self.t[i]))
    }
}

/// A random hand: `n_c` contacts near the unit sphere (normals inward,
/// tangents given), one finger of three revolute joints per contact and a
/// wrist joint moving all of them. `order` permutes the contacts.
/// A contact's (point, normal, tangent, model).
pub type ContactGeometry = ([f64; 3], [f64; 3], [f64; 3], ContactModel);

pub struct Hand {
    contacts: Vec<ContactGeometry>,
    joints: Vec<([f64; 3], [f64; 3], Vec<usize>)>,
    origin: [f64; 3],
}

impl Hand {
    pub fn random(rng: &mut HandRng, models: &[ContactModel]) -> Hand {
        let mut contacts = Vec::new();
        let mut joints = vec![([0.1, -0.2, -1.5], rng.unit(), (0..models.len()).collect())];
        for (i, &m) in models.iter().enumerate() {
            let c = rng.unit();
            let n = c.map(|x| -x);
            let t = cross(n, rng.unit());
            let t = t.map(|x| x / norm(t));
            contacts.push((c, n, t, m));
            for k in 0..3 {
                let o = [0, 1, 2].map(|a| c[a] * (1.6 + 0.4 * k as f64) + 0.3 * rng.next());
                joints.push((o, rng.unit(), vec![i]));
            }
        }
        Hand {
            contacts,
            joints,
            origin: [0.05, -0.1, 0.02],
        }
    }

    pub fn system(&self, m: &Motion, order: &[usize]) -> Box<caps::System> {
        let mut g = Box::new(caps::Grasp::new(Space::Spatial));
        g.object_origin = m.point(self.origin);
        for &i in order {
            let (c, n, t, model) = self.contacts[i];
            let mut k = Contact::new(m.point(c), m.dir(n), model);
            k.tangent = Some(m.dir(t));
            k.mu = 0.7;
            k.torsion = 0.3;
            g.push_contact(k).unwrap();
        }
        for (o, a, moved) in &self.joints {
            let mask = moved
                .iter()
                .map(|&i| 1u64 << order.iter().position(|&p| p == i).unwrap())
                .fold(0, |x, y| x | y);
            g.push_joint(Joint::revolute(m.point(*o), m.dir(*a), mask as _))
                .unwrap();
        }
        let mut sys = Box::new(caps::System::new());
        g.system_into(&Settings::DEFAULT, &mut sys).unwrap();
        sys
    }
}
