//! G~, J~, G and J against the chapter's printed matrices (entry by entry,
//! 1e-12), and property tests of the kinematics they encode.
//!
//! Expected matrices are written here from the chapter's symbolic forms
//! ((28.50), (28.59)–(28.62), Example 1's 12 x 5 J~, Example 3's printed
//! G~^T and J~), evaluated at the example's numbers, not taken from the code.
// Tests may index, unwrap and panic: a failure is the point.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::indexing_slicing,
    clippy::panic,
    clippy::needless_range_loop
)]

mod common;

use common::*;
use grasp_kernel::{Contact, ContactModel, Joint, Mat, Settings, Space, System};
use nalgebra::{Matrix3, Rotation3, Vector3};
use proptest::prelude::*;

type Sys = System<16, 3072>;
const S: Settings = Settings::DEFAULT;

fn assert_mat<const N: usize>(m: &Mat<N>, expected: &[Vec<f64>], what: &str) {
    assert_eq!(m.rows(), expected.len(), "{what}: rows");
    for (i, row) in expected.iter().enumerate() {
        assert_eq!(m.cols(), row.len(), "{what}: cols");
        for (j, &e) in row.iter().enumerate() {
            let got = m.get(i, j);
            assert!(
                (got - e).abs() <= 1e-12,
                "{what}[{}, {}] = {got}, expected {e}",
                i + 1,
                j + 1
            );
        }
    }
}

fn transpose<const N: usize>(m: &Mat<N>) -> Mat<N> {
    let mut t = Mat::new();
    m.transpose_into(&mut t).unwrap();
    t
}

// ---- Example 1 ----------------------------------------------------------

/// (28.50) for contact i, r = 1: G~_i^T.
fn partial_gt(i: usize) -> Vec<Vec<f64>> {
    let (c, s) = TH[i];
    let r = 1.0;
    vec![
        vec![-c, -s, 0.0, 0.0, 0.0, 0.0],
        vec![s, -c, 0.0, 0.0, 0.0, -r],
        vec![0.0, 0.0, 1.0, r * s, -r * c, 0.0],
        vec![0.0, 0.0, 0.0, -c, -s, 0.0],
        vec![0.0, 0.0, 0.0, s, -c, 0.0],
        vec![0.0, 0.0, 0.0, 0.0, 0.0, 1.0],
    ]
}

/// Example 1's complete 12 x 5 J~ (chapter-examples.md, from (28.51)–(28.58)).
fn example_1_j_tilde() -> Vec<Vec<f64>> {
    let r = 0.5f64.sqrt();
    vec![
        vec![-L1, -L3, 0.0, 0.0, 0.0],
        vec![L2, L7, 0.0, 0.0, 0.0],
        vec![0.0; 5],
        vec![0.0; 5],
        vec![0.0; 5],
        vec![1.0, 1.0, 0.0, 0.0, 0.0],
        vec![0.0; 5],
        vec![0.0, 0.0, 0.0, 0.0, L6],
        vec![0.0, 0.0, L4, (L4 + L5) * r, 0.0],
        vec![0.0, 0.0, 0.0, -r, 0.0],
        vec![0.0, 0.0, -1.0, -r, 0.0],
        vec![0.0, 0.0, 0.0, 0.0, 1.0],
    ]
}

fn select(rows: &[Vec<f64>], models: [ContactModel; 2], block: usize) -> Vec<Vec<f64>> {
    let mut out = Vec::new();
    for (i, m) in models.into_iter().enumerate() {
        for &k in m.selected(Space::Spatial) {
            out.push(rows[block * i + k].clone());
        }
    }
    out
}

#[test]
fn example_1_complete_grasp_matrix_28_50() {
    let g = example_1([ContactModel::HF; 2]);
    let mut gt = Mat::<3072>::new();
    g.complete_grasp_matrix_t(&S, &mut gt).unwrap();
    let mut expected = partial_gt(0);
    expected.extend(partial_gt(1));
    assert_mat(&gt, &expected, "G~^T");
}

#[test]
fn example_1_complete_hand_jacobian() {
    let g = example_1([ContactModel::HF; 2]);
    let mut jt = Mat::<3072>::new();
    g.complete_hand_jacobian(&S, &mut jt).unwrap();
    assert_mat(&jt, &example_1_j_tilde(), "J~");
}

#[test]
fn example_1_selected_matrices_28_59_28_60_28_65() {
    use ContactModel::{HF, SF};
    let mut full_gt = partial_gt(0);
    full_gt.extend(partial_gt(1));
    // (28.59) SF-SF, (28.60) HF-HF, (28.65) SF-HF, and HF-SF.
    for models in [[SF, SF], [HF, HF], [SF, HF], [HF, SF]] {
        let mut sys = Sys::new();
        example_1(models).system_into(&S, &mut sys).unwrap();
        assert_mat(&transpose(&sys.g), &select(&full_gt, models, 6), "G^T");
        assert_mat(&sys.j, &select(&example_1_j_tilde(), models, 6), "J");
    }
}

#[test]
fn example_1_planar_reduction_28_61_28_62() {
    let mut g = G16::new(Space::Planar);
    for (c, s) in TH {
        let mut contact = Contact::new([c, s, 0.0], [-c, -s, 0.0], ContactModel::HF);
        contact.mu = 1.0;
        g.push_contact(contact).unwrap();
    }
    let spatial = example_1([ContactModel::HF; 2]);
    for (k, j) in spatial.joints().iter().enumerate() {
        let mut j = *j;
        j.locked = k == 2 || k == 3; // joints 3 and 4 locked
        g.push_joint(j).unwrap();
    }
    let mut sys = Sys::new();
    g.system_into(&S, &mut sys).unwrap();
    let r = 1.0;
    let mut expected_gt = Vec::new();
    for (c, s) in TH {
        expected_gt.push(vec![-c, -s, 0.0]);
        expected_gt.push(vec![s, -c, -r]);
    }
    assert_mat(&transpose(&sys.g), &expected_gt, "G^T (28.61)");
    let expected_j = vec![
        vec![-L1, -L3, 0.0],
        vec![L2, L7, 0.0],
        vec![0.0, 0.0, 0.0],
        vec![0.0, 0.0, L6],
    ];
    assert_mat(&sys.j, &expected_j, "J (28.62)");
}

// ---- Example 2 ----------------------------------------------------------

#[test]
fn example_2_explicit_matrices_28_69_28_70() {
    let (l1, l2, l3, l4, l5, l6, l7, l8) = (2.7, 1.0, 1.7, 1.0, 1.0, 1.0, 1.3, 1.5);
    let g: [&[f64]; 3] = [
        &[-0.8, -0.6, 1.0, 0.0],
        &[0.6, -0.8, 0.0, 1.0],
        &[l6, -l7, 0.0, -l8],
    ];
    let jt = [
        [0.8 * l1, 0.6 * l1, 0.0, 0.0],
        [-0.6 * l2, 0.8 * l2, 0.0, 0.0],
        [0.0, 0.0, -l1, 0.0],
        [0.0, 0.0, -l3, 0.0],
        [0.0, 0.0, -l3, l5],
        [0.0, 0.0, -l3 + l4, l5],
        [0.0, 0.0, -l3 + l4, 0.0],
    ];
    let j: Vec<Vec<f64>> = (0..4)
        .map(|r| jt.iter().map(|row| row[r]).collect())
        .collect();
    let jr: Vec<&[f64]> = j.iter().map(|r| r.as_slice()).collect();
    let mut sys = Sys::new();
    let hf = (ContactModel::HF, 1.0, 0.0);
    sys.from_matrices(
        &grasp_kernel::Matrices {
            space: Space::Planar,
            g: &g,
            j: &jr,
            contacts: &[hf, hf],
        },
        &grasp_kernel::Settings::DEFAULT,
    )
    .unwrap();
    assert_eq!((sys.n_nu(), sys.l(), sys.n_q()), (3, 4, 7));
    assert_mat(&transpose(&sys.j), &jt.map(|r| r.to_vec()), "J^T (28.70)");
    assert_mat(&sys.g, &g.map(|r| r.to_vec()), "G (28.69)");
    // G_n keeps the normal columns 1 and 3.
    let mut gn = Mat::<64>::new();
    sys.normal_grasp_matrix(&mut gn).unwrap();
    assert_mat(
        &gn,
        &[vec![-0.8, 1.0], vec![0.6, 0.0], vec![l6, 0.0]],
        "G_n",
    );
    // l_i must add up: a 3-row J for two HF contacts is refused.
    assert!(
        sys.from_matrices(
            &grasp_kernel::Matrices {
                space: Space::Planar,
                g: &g,
                j: &jr[..3],
                contacts: &[hf, hf]
            },
            &grasp_kernel::Settings::DEFAULT
        )
        .is_err()
    );
}

// ---- Example 3 ----------------------------------------------------------

#[test]
fn example_3_printed_matrices() {
    let l = 1.0;
    let printed_gt: Vec<Vec<f64>> = [
        [1.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [0.0, 1.0, 0.0, 0.0, 0.0, -l],
        [0.0, 0.0, 1.0, 0.0, l, 0.0],
        [0.0, 0.0, 0.0, 1.0, 0.0, 0.0],
        [0.0, 0.0, 0.0, 0.0, 1.0, 0.0],
        [0.0, 0.0, 0.0, 0.0, 0.0, 1.0],
        [0.0, -1.0, 0.0, 0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0, 0.0, 0.0, -l],
        [0.0, 0.0, 1.0, l, 0.0, 0.0],
        [0.0, 0.0, 0.0, 0.0, -1.0, 0.0],
        [0.0, 0.0, 0.0, 1.0, 0.0, 0.0],
        [0.0, 0.0, 0.0, 0.0, 0.0, 1.0],
        [-1.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [0.0, -1.0, 0.0, 0.0, 0.0, -l],
        [0.0, 0.0, 1.0, 0.0, -l, 0.0],
        [0.0, 0.0, 0.0, -1.0, 0.0, 0.0],
        [0.0, 0.0, 0.0, 0.0, -1.0, 0.0],
        [0.0, 0.0, 0.0, 0.0, 0.0, 1.0],
    ]
    .iter()
    .map(|r| r.to_vec())
    .collect();
    let printed_j_tilde: Vec<Vec<f64>> = [
        [-l, 0.0, 0.0],
        [0.0, 0.0, 0.0],
        [0.0, 0.0, 0.0],
        [0.0, 0.0, 0.0],
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [-l, -l, 0.0],
        [-2.0 * l, 0.0, 0.0],
        [0.0, 0.0, 0.0],
        [0.0, 0.0, 0.0],
        [0.0, 0.0, 0.0],
        [1.0, 1.0, 0.0],
        [l, -l, -l],
        [-2.0 * l, -2.0 * l, 0.0],
        [0.0, 0.0, 0.0],
        [0.0, 0.0, 0.0],
        [0.0, 0.0, 0.0],
        [1.0, 1.0, 1.0],
    ]
    .iter()
    .map(|r| r.to_vec())
    .collect();
    let g = example_3();
    let mut m = Mat::<3072>::new();
    g.complete_grasp_matrix_t(&S, &mut m).unwrap();
    assert_mat(&m, &printed_gt, "G~^T");
    g.complete_hand_jacobian(&S, &mut m).unwrap();
    assert_mat(&m, &printed_j_tilde, "J~");
    let mut sys = Sys::new();
    g.system_into(&S, &mut sys).unwrap();
    let hf_rows = [0, 1, 2, 6, 7, 8, 12, 13, 14];
    let gt9: Vec<Vec<f64>> = hf_rows.iter().map(|&r| printed_gt[r].clone()).collect();
    let j9: Vec<Vec<f64>> = hf_rows
        .iter()
        .map(|&r| printed_j_tilde[r].clone())
        .collect();
    assert_mat(&transpose(&sys.g), &gt9, "G^T (9 x 6)");
    // J is the HF rows of J~; the printed 9 x 3 J differs in five signs
    // (chapter-examples.md), e.g. its first row is (l, 0, 0).
    assert_mat(&sys.j, &j9, "J (HF rows of J~)");
    assert_eq!(sys.j.get(0, 0), -l);
}

#[test]
fn locked_joints_drop_their_column() {
    let mut g = example_3();
    g.joints_mut()[1].locked = true;
    let mut sys = Sys::new();
    g.system_into(&S, &mut sys).unwrap();
    assert_eq!(sys.n_q(), 2);
    // Remaining columns are joints 1 and 3: contact 3's normal row is (l, -l).
    assert_eq!(sys.j.row(6), &[1.0, -1.0]);
}

// ---- Properties -----------------------------------------------------------

fn unit(v: Vector3<f64>) -> Vector3<f64> {
    v / v.norm()
}

prop_compose! {
    fn vec3(r: f64)(x in -r..r, y in -r..r, z in -r..r) -> Vector3<f64> { Vector3::new(x, y, z) }
}
prop_compose! {
    fn direction()(v in vec3(1.0).prop_filter("not tiny", |v| v.norm() > 0.1)) -> Vector3<f64> { unit(v) }
}
prop_compose! {
    fn frame()(n in direction(), a in direction()
        .prop_filter("", |_| true)) -> (Vector3<f64>, Vector3<f64>) {
        let t = n.cross(&a);
        let t = if t.norm() > 1e-3 { unit(t) } else { unit(n.cross(&Vector3::new(n.y, n.z, n.x + 1.0))) };
        (n, t)
    }
}
prop_compose! {
    fn rotation()(axis in direction(), angle in -3.1..3.1f64) -> Matrix3<f64> {
        *Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(axis), angle).matrix()
    }
}

fn arr(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

/// (point, (normal, tangent)).
type RandomContact = (Vector3<f64>, (Vector3<f64>, Vector3<f64>));

/// A random spatial grasp: `n` SF contacts (full rows) and `q` joints.
fn random_grasp(
    contacts: &[RandomContact],
    joints: &[(bool, Vector3<f64>, Vector3<f64>, u64)],
    p: Vector3<f64>,
) -> G16 {
    let mut g = G16::new(Space::Spatial);
    g.object_origin = arr(&p);
    for (c, (n, t)) in contacts {
        let mut k = Contact::new(arr(c), arr(n), ContactModel::SF);
        k.tangent = Some(arr(t));
        g.push_contact(k).unwrap();
    }
    let mask = (1u64 << contacts.len()) - 1;
    for &(rev, o, a, m) in joints {
        let j = if rev {
            Joint::revolute(arr(&o), arr(&a), m & mask)
        } else {
            Joint::prismatic(arr(&a), m & mask)
        };
        g.push_joint(j).unwrap();
    }
    g
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// G~_i^T nu = R̄_i^T (v + omega x (c_i - p), omega) for every contact.
    #[test]
    fn grasp_matrix_maps_object_twist_to_contact_twists(
        contacts in prop::collection::vec((vec3(2.0), frame()), 1..6),
        p in vec3(1.0), v in vec3(3.0), w in vec3(3.0),
    ) {
        let g = random_grasp(&contacts, &[], p);
        let mut gt = Mat::<3072>::new();
        g.complete_grasp_matrix_t(&S, &mut gt).unwrap();
        let nu = [v.x, v.y, v.z, w.x, w.y, w.z];
        let mut out = vec![0.0; gt.rows()];
        gt.mul_vec(&nu, &mut out).unwrap();
        for (i, (c, (n, t))) in contacts.iter().enumerate() {
            let o = n.cross(t);
            let vc = v + w.cross(&(c - p));
            let expected = [n.dot(&vc), t.dot(&vc), o.dot(&vc), n.dot(&w), t.dot(&w), o.dot(&w)];
            for k in 0..6 {
                prop_assert!((out[6 * i + k] - expected[k]).abs() < 1e-12);
            }
        }
    }

    /// J~ q' is the sum over joints of each joint's twist at the contact,
    /// computed directly: revolute (z x (c - zeta), z), prismatic (z, 0).
    #[test]
    fn hand_jacobian_sums_joint_twists(
        contacts in prop::collection::vec((vec3(2.0), frame()), 1..5),
        joints in prop::collection::vec((any::<bool>(), vec3(2.0), direction(), any::<u64>()), 0..8),
        qd in prop::collection::vec(-2.0..2.0f64, 8),
    ) {
        let g = random_grasp(&contacts, &joints, Vector3::zeros());
        let mut jt = Mat::<3072>::new();
        g.complete_hand_jacobian(&S, &mut jt).unwrap();
        let q = &qd[..joints.len()];
        let mut out = vec![0.0; jt.rows()];
        jt.mul_vec(q, &mut out).unwrap();
        for (i, (c, (n, t))) in contacts.iter().enumerate() {
            let (mut v, mut w) = (Vector3::zeros(), Vector3::zeros());
            for (k, &(rev, zeta, z, mask)) in joints.iter().enumerate() {
                if (mask >> i) & 1 == 0 { continue; }
                if rev { v += q[k] * z.cross(&(c - zeta)); w += q[k] * z; } else { v += q[k] * z; }
            }
            let o = n.cross(t);
            let expected = [n.dot(&v), t.dot(&v), o.dot(&v), n.dot(&w), t.dot(&w), o.dot(&w)];
            for k in 0..6 {
                prop_assert!((out[6 * i + k] - expected[k]).abs() < 1e-11);
            }
        }
    }

    /// A rigid motion x -> Q x + d of the whole grasp leaves J unchanged (its
    /// rows live in the contact frames) and rotates the wrenches of G:
    /// G' = blockdiag(Q, Q) G.
    #[test]
    fn rigid_motion_invariance(
        contacts in prop::collection::vec((vec3(2.0), frame()), 1..5),
        joints in prop::collection::vec((any::<bool>(), vec3(2.0), direction(), any::<u64>()), 0..6),
        p in vec3(1.0), q in rotation(), d in vec3(5.0),
    ) {
        let moved_c: Vec<_> = contacts.iter().map(|(c, (n, t))| (q * c + d, (q * n, q * t))).collect();
        let moved_j: Vec<_> = joints.iter().map(|&(r, o, a, m)| (r, q * o + d, q * a, m)).collect();
        let mut a = Sys::new();
        let mut b = Sys::new();
        random_grasp(&contacts, &joints, p).system_into(&S, &mut a).unwrap();
        random_grasp(&moved_c, &moved_j, q * p + d).system_into(&S, &mut b).unwrap();
        prop_assert_eq!(a.j.rows(), b.j.rows());
        for (x, y) in a.j.as_slice().iter().zip(b.j.as_slice()) {
            prop_assert!((x - y).abs() < 1e-11);
        }
        for col in 0..a.l() {
            let f = Vector3::new(a.g.get(0, col), a.g.get(1, col), a.g.get(2, col));
            let m = Vector3::new(a.g.get(3, col), a.g.get(4, col), a.g.get(5, col));
            let (f2, m2) = (q * f, q * m);
            for k in 0..3 {
                prop_assert!((b.g.get(k, col) - f2[k]).abs() < 1e-11);
                prop_assert!((b.g.get(k + 3, col) - m2[k]).abs() < 1e-11);
            }
        }
    }
}

/// `Grasp::clone_from` (in place, as the solver's `load` copies a grasp)
/// over a grasp holding more contacts and joints and another space gives
/// the source exactly; `clone` too.
#[test]
fn a_grasp_cloned_in_place_is_its_source() {
    let src = common::example_1([ContactModel::SF, ContactModel::HF]);
    let mut dst = common::example_1([ContactModel::PwoF, ContactModel::PwoF]);
    dst.object_origin = [1.0, 2.0, 3.0];
    let extra = *src.contacts().first().unwrap();
    dst.push_contact(extra).unwrap();
    dst.push_joint(*src.joints().first().unwrap()).unwrap();
    dst.space = Space::Planar;
    assert_ne!(dst, src);
    dst.clone_from(&src);
    assert_eq!(dst, src);
    assert_eq!((dst.contacts().len(), dst.joints().len()), (2, 5));
    assert_eq!(src.clone(), src);
}
