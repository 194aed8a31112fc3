//! Grasp quality and stiffness end to end: SynGrasp 2.2's own numbers for
//! its 3-fingered hand, the Ferrari–Canny measures against polytopes whose
//! answer is known in closed form and against a brute-force facet
//! enumeration written here, their invariance under rigid motion, contact
//! order and units, degenerate input, the L-infinity limit, and the
//! `[stiffness]` table against a dense nalgebra reference.

mod common;

use common::{analyze, grasp, rejects_text};
use grasp_host::quality::{Hull, MAX_HULL_POINTS, ferrari_canny, hull, primitive_wrenches};
use grasp_kernel::cone::ConeSettings;
use grasp_kernel::{Contact, ContactModel, Settings, Space, caps};
use nalgebra::DMatrix;
use serde_json::Value;
use std::path::Path;

fn data(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/syngrasp")
        .join(name)
        .to_str()
        .unwrap()
        .to_string()
}

fn json_of(args: &[&str]) -> Value {
    let out = grasp(args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// The Must-show of issue 18: SynGrasp's five indices and its
/// SGgraspStiffness (K_c = K_q = K_z = I, S = I) to 1e-9 relative, from the
/// grasp exported from SynGrasp itself (tests/data/syngrasp, a copy of
/// shared/syngrasp).
#[test]
fn syngrasp_indices_and_stiffness() {
    let v = json_of(&["analyze", &data("sg-3fingered-ftips-hf.toml"), "--json"]);
    let text = std::fs::read_to_string(data("sg-3fingered-ftips-hf.expected.json")).unwrap();
    let e: Value = serde_json::from_str(&text).unwrap();
    for (k, want) in e["quality"].as_object().unwrap() {
        let got = v["quality"][k].as_f64().unwrap();
        let want = want.as_f64().unwrap();
        assert!(rel(got, want) <= 1e-9, "{k}: {got} vs SynGrasp {want}");
    }
    let (k, ke) = (&v["stiffness"]["K"], &e["stiffness"]["K"]);
    for a in 0..6 {
        for b in 0..6 {
            let (got, want) = (k[a][b].as_f64().unwrap(), ke[a][b].as_f64().unwrap());
            assert!(
                rel(got, want) <= 1e-9,
                "K[{a}][{b}]: {got} vs SynGrasp {want}"
            );
        }
    }
}

/// Explicit-matrix fixture with PwoF contacts whose G columns are `cols`.
fn pwof_fixture(space: &str, cols: &[Vec<f64>], b: f64) -> String {
    let n_nu = cols[0].len();
    let rows: Vec<String> = (0..n_nu)
        .map(|a| {
            let r: Vec<String> = cols.iter().map(|c| format!("{:?}", c[a])).collect();
            format!("  [{}],", r.join(", "))
        })
        .collect();
    let contacts = "[[contact]]\nmodel = \"PwoF\"\n".repeat(cols.len());
    format!(
        "name = \"cross\"\nspace = \"{space}\"\n[cone]\ncharacteristic_length = {b:?}\n{contacts}[matrices]\nG = [\n{}\n]\n",
        rows.join("\n")
    )
}

/// G = [I, -I]: the primitive wrenches are +-e_k, so the L1 hull is the
/// cross-polytope (volume 2^n / n!, epsilon 1 / sqrt(n)) and the
/// L-infinity hull the cube [-1, 1]^n (epsilon 1; in six dimensions its
/// 2^12 points are over the limit). With b = 2 the moment
/// axes are halved: the planar L1 hull has volume 2/3 and epsilon
/// 1 / sqrt(1 + 1 + 4) (the facet x + y + 2 m = 1), the L-infinity epsilon
/// is 1/2.
#[test]
fn cross_polytope_in_closed_form() {
    let cases = [
        ("planar", 3, 1.0, 4.0 / 3.0, 1.0 / 3f64.sqrt(), Some(1.0)),
        ("planar", 3, 2.0, 2.0 / 3.0, 1.0 / 6f64.sqrt(), Some(0.5)),
        // 2^12 points: the L-infinity sum stops (512 x 2 at contact 10).
        ("spatial", 6, 1.0, 64.0 / 720.0, 1.0 / 6f64.sqrt(), None),
    ];
    for (space, n, b, vol, eps1, epsinf) in cases {
        let cols: Vec<Vec<f64>> = (0..2 * n)
            .map(|k| {
                let mut c = vec![0.0; n];
                c[k % n] = if k < n { 1.0 } else { -1.0 };
                c
            })
            .collect();
        let (code, out, err, _) = analyze("cross", &pwof_fixture(space, &cols, b), &[]);
        assert_eq!(code, Some(0), "{err}");
        let v: Value = serde_json::from_str(&out).unwrap();
        let q = &v["quality"];
        let what = format!("{space}, b = {b}");
        assert!(
            rel(q["gws_volume"].as_f64().unwrap(), vol) <= 1e-12,
            "{what}: {q}"
        );
        assert!(
            rel(q["epsilon_l1"].as_f64().unwrap(), eps1) <= 1e-12,
            "{what}: {q}"
        );
        match epsinf {
            Some(e) => assert!(
                rel(q["epsilon_linf"].as_f64().unwrap(), e) <= 1e-12,
                "{what}: {q}"
            ),
            None => assert!(
                q["reasons"]["epsilon_linf"]
                    .as_str()
                    .unwrap()
                    .contains("stopped at contact 10: 1024 points"),
                "{what}: {q}"
            ),
        }
    }
}

/// Independent oracle: every hyperplane through `dim` affinely independent
/// points with all points on one side is a supporting hyperplane; epsilon
/// is the smallest distance of the origin to one of them (0 if the origin
/// is outside or on one).
fn brute_force_epsilon(points: &[Vec<f64>], dim: usize) -> f64 {
    let n = points.len();
    if n < dim {
        return 0.0;
    }
    let scale = points
        .iter()
        .map(|p| p.iter().map(|x| x * x).sum::<f64>().sqrt())
        .fold(0.0, f64::max);
    let mut best = f64::INFINITY;
    let mut idx: Vec<usize> = (0..dim).collect();
    loop {
        // Normal: the null vector of the differences p_i - p_0 (a zero row
        // pads the matrix to square, so V is complete).
        let d = DMatrix::from_fn(dim, dim, |r, c| {
            if r + 1 < dim {
                points[idx[r + 1]][c] - points[idx[0]][c]
            } else {
                0.0
            }
        });
        let svd = d.svd(false, true);
        let sv = svd.singular_values.as_slice().to_vec();
        let mut order: Vec<usize> = (0..dim).collect();
        order.sort_by(|&a, &b| sv[a].total_cmp(&sv[b]));
        let top = sv[order[dim - 1]];
        if sv[order[1]] > 1e-9 * top {
            let normal = svd.v_t.unwrap().row(order[0]).transpose();
            let at = |p: &Vec<f64>| normal.dot(&nalgebra::DVector::from_column_slice(p));
            let offset = at(&points[idx[0]]);
            let side: Vec<f64> = points.iter().map(|p| at(p) - offset).collect();
            let tol = 1e-10 * scale;
            if side.iter().all(|&s| s <= tol) {
                best = best.min(offset);
            } else if side.iter().all(|&s| s >= -tol) {
                best = best.min(-offset);
            }
        }
        if !next_combination(&mut idx, n) {
            return best.max(0.0);
        }
    }
}

/// Advances `idx` (increasing indices below n) to the next combination.
fn next_combination(idx: &mut [usize], n: usize) -> bool {
    let k = idx.len();
    for i in (0..k).rev() {
        if idx[i] < n - k + i {
            idx[i] += 1;
            for m in i + 1..k {
                idx[m] = idx[m - 1] + 1;
            }
            return true;
        }
    }
    false
}

fn system_of(path: &Path) -> (Box<caps::System>, ConeSettings) {
    let fx = grasp_host::fixture::Fixture::load(path).unwrap();
    (fx.system(&Settings::DEFAULT).unwrap(), fx.cone)
}

/// epsilon_l1 of Example 1 (spatial, 16-20 wrenches) and epsilon_l1 and
/// epsilon_linf of the planar four-contact grasps against the brute-force
/// oracle.
#[test]
fn epsilon_against_brute_force() {
    let dir = common::fixtures_dir();
    for (name, linf) in [
        ("example-1-sf-sf.toml", false),
        ("example-1-part-6-mu-076-076.toml", false),
        ("planar-four-contact-closed.toml", true),
        ("example-2-hf.toml", true),
    ] {
        let (sys, cone) = system_of(&dir.join(name));
        let per = primitive_wrenches(&sys, &cone).unwrap();
        let union: Vec<Vec<f64>> = per.iter().flatten().cloned().collect();
        let fc = ferrari_canny(&sys, &cone).unwrap();
        let want = brute_force_epsilon(&union, sys.n_nu());
        let got = fc.epsilon_l1.unwrap();
        assert!(
            (got - want).abs() <= 1e-9 * want.max(1e-3),
            "{name}: L1 {got} vs {want}"
        );
        assert!(got > 0.0, "{name}: the test needs an interior origin");
        if linf {
            let mut sum = vec![vec![0.0; sys.n_nu()]];
            for w in &per {
                let mut next = Vec::new();
                for p in &sum {
                    next.push(p.clone());
                    for wk in w {
                        next.push(p.iter().zip(wk).map(|(a, b)| a + b).collect());
                    }
                }
                sum = next;
            }
            let want = brute_force_epsilon(&sum, sys.n_nu());
            let got = fc.epsilon_linf.unwrap();
            assert!(
                (got - want).abs() <= 1e-9 * want,
                "{name}: Linf {got} vs {want}"
            );
        }
    }
}

/// Three HF contacts on a sphere of radius `r` about `center`, rotated by
/// the rotation about z by `angle` and listed in `order`.
fn sphere_grasp(r: f64, center: [f64; 3], angle: f64, order: [usize; 3]) -> Box<caps::System> {
    let (c, s) = (angle.cos(), angle.sin());
    let rot = |v: [f64; 3]| [c * v[0] - s * v[1], s * v[0] + c * v[1], v[2]];
    let dirs = [
        [1.0, 0.0, 0.0],
        [-0.5, 0.8, 0.33166247903554],
        [-0.5, -0.6, 0.6244997998398398],
    ];
    let mut g = Box::new(caps::Grasp::new(Space::Spatial));
    g.object_origin = center;
    for &i in &order {
        let d = rot(dirs[i]);
        let n = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        let d = d.map(|x| x / n);
        let p = [0, 1, 2].map(|k| center[k] + r * d[k]);
        let mut k = Contact::new(p, d.map(|x| -x), ContactModel::HF);
        // The tangent: any unit vector orthogonal to the normal, rotated with it.
        let t = [-d[1], d[0], 0.0];
        let tn = (t[0] * t[0] + t[1] * t[1]).sqrt();
        k.tangent = Some(t.map(|x| x / tn));
        k.mu = 0.5;
        g.push_contact(k).unwrap();
    }
    let mut sys = Box::new(caps::System::new());
    g.system_into(&Settings::DEFAULT, &mut sys).unwrap();
    sys
}

/// Rigid motion rotates every primitive wrench by diag(R, R) and contact
/// order only permutes them: epsilon and volume are unchanged. Lengths in a
/// unit 1/s as large with b scaled alike leave every w_ik / b unchanged.
#[test]
fn ferrari_canny_invariances() {
    let cone = |b: f64| ConeSettings {
        characteristic_length: b,
        ..ConeSettings::DEFAULT
    };
    let base = ferrari_canny(&sphere_grasp(1.0, [0.0; 3], 0.0, [0, 1, 2]), &cone(1.0)).unwrap();
    let e0 = base.epsilon_l1.unwrap();
    assert!(e0 > 0.0);
    for (what, sys, b) in [
        (
            "moved",
            sphere_grasp(1.0, [0.3, -2.0, 1.1], 0.7, [0, 1, 2]),
            1.0,
        ),
        (
            "reordered",
            sphere_grasp(1.0, [0.0; 3], 0.0, [2, 0, 1]),
            1.0,
        ),
        (
            "millimetres",
            sphere_grasp(1000.0, [0.0; 3], 0.0, [0, 1, 2]),
            1000.0,
        ),
    ] {
        let fc = ferrari_canny(&sys, &cone(b)).unwrap();
        for (x, y) in [
            (fc.epsilon_l1, base.epsilon_l1),
            (fc.epsilon_linf, base.epsilon_linf),
            (fc.gws_volume, base.gws_volume),
        ] {
            let (x, y) = (x.unwrap(), y.unwrap());
            assert!(rel(x, y) <= 1e-9, "{what}: {x} vs {y}");
        }
    }
}

/// Coplanar wrenches and a single contact: 0 with a reason, never a crash.
#[test]
fn degenerate_wrench_sets() {
    let dir = common::fixtures_dir();
    for (name, needle) in [
        ("cube-one-face.toml", "span 2 of 6 dimensions"),
        ("example-4-disc-1.toml", "span 0 of 3 dimensions"),
        ("sphere-frictionless.toml", "of 6 dimensions"),
    ] {
        let v = json_of(&["analyze", dir.join(name).to_str().unwrap(), "--json"]);
        let q = &v["quality"];
        assert_eq!(q["epsilon_l1"], 0.0, "{name}");
        assert_eq!(q["gws_volume"], 0.0, "{name}");
        assert_eq!(q["epsilon_linf"], 0.0, "{name}");
        let r = q["reasons"]["epsilon_l1"].as_str().unwrap();
        assert!(r.contains(needle), "{name}: {r}");
    }
    // A hull of points on a hyperplane, straight into the hull function.
    let flat: Vec<Vec<f64>> = (0..10)
        .map(|k| vec![k as f64, (k * k) as f64, 1.0])
        .collect();
    assert!(matches!(hull(&flat, 3), Hull::Flat(_)));
    assert!(matches!(hull(&[], 3), Hull::Flat(_)));
}

/// Example 1 has rank(GJ) = 4 < 6: the H_O indices are 0, 0 and infinity,
/// written 0, 0 and null (JSON has no infinity) with the reason.
#[test]
fn infinite_uniformity_is_null_with_reason() {
    let dir = common::fixtures_dir();
    let v = json_of(&[
        "analyze",
        dir.join("example-1-sf-hf.toml").to_str().unwrap(),
        "--json",
    ]);
    let q = &v["quality"];
    assert_eq!(q["ellipsoid_volume"], 0.0);
    assert_eq!(q["sigma_min_HO"], 0.0);
    assert!(q["uniformity_HO"].is_null());
    assert!(
        q["reasons"]["uniformity_HO"]
            .as_str()
            .unwrap()
            .contains("infinite")
    );
}

/// Four HF contacts with n_g = 8: 9^4 = 6561 points; the sum stops at
/// contact 4 (729 x 9) and says so; L1 (32 wrenches) is still computed.
#[test]
fn linf_sum_stops_at_the_limit() {
    let mut text = String::from("name = \"many\"\nspace = \"spatial\"\n");
    for k in 0..4 {
        let a = k as f64 * 1.8;
        let z: f64 = if k % 2 == 0 { 0.3 } else { -0.3 };
        let r = (1.0 + z * z).sqrt();
        let (c, s) = (a.cos(), a.sin());
        text.push_str(&format!(
            "[[contact]]\npoint = [{c:?}, {s:?}, {z:?}]\nnormal = [{:?}, {:?}, {:?}]\nmodel = \"HF\"\nmu = 0.5\n",
            -c / r,
            -s / r,
            -z / r
        ));
    }
    let (code, out, err, _) = analyze("many", &text, &[]);
    assert_eq!(code, Some(0), "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    let q = &v["quality"];
    assert!(q["epsilon_linf"].is_null());
    let r = q["reasons"]["epsilon_linf"].as_str().unwrap();
    assert!(r.contains("stopped at contact 4: 6561 points"), "{r}");
    assert!(r.contains(&MAX_HULL_POINTS.to_string()), "{r}");
    assert!(q["epsilon_l1"].as_f64().unwrap() > 0.0);
}

fn stiffness_fixture(table: &str) -> String {
    let base = std::fs::read_to_string(data("sg-3fingered-ftips-hf.toml")).unwrap();
    let cut = base.find("\n[expect]").unwrap();
    format!("{}{table}\n", &base[..cut])
}

fn dense(v: &Value) -> DMatrix<f64> {
    let rows = v.as_array().unwrap();
    let cols = rows[0].as_array().unwrap().len();
    DMatrix::from_fn(rows.len(), cols, |i, j| rows[i][j].as_f64().unwrap())
}

/// `[stiffness]` with per-contact, per-joint and synergy stiffnesses against
/// K = G (K_c^-1 + J K_q^-1 J^T + J S K_z^-1 S^T J^T)^-1 G^T by dense
/// inverses of the reported G and J.
#[test]
fn stiffness_table_against_dense_reference() {
    let table = "[stiffness]\ncontact = [2.0, 3.0, 0.5]\njoint = [1, 2, 3, 4, 5, 6, 7, 8, 9]\nsynergies = [[1, 0], [0.5, 0.1], [0.2, 0.3], [0, 1], [0.5, 0.2], [0.1, 0.1], [1, 1], [0.3, 0.4], [0.2, 0.6]]\nsynergy = [0.5, 4]\n";
    let (code, out, err, _) = analyze("stiff", &stiffness_fixture(table), &[]);
    assert_eq!(code, Some(0), "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    let (g, j) = (dense(&v["G"]), dense(&v["J"]));
    let kc = DMatrix::from_diagonal(&nalgebra::DVector::from_iterator(
        9,
        (0..9).map(|i| 1.0 / [2.0, 3.0, 0.5][i / 3]),
    ));
    let kq = DMatrix::from_diagonal(&nalgebra::DVector::from_iterator(
        9,
        (1..=9).map(|q| 1.0 / q as f64),
    ));
    let kz = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![2.0, 0.25]));
    let s = DMatrix::from_row_slice(
        9,
        2,
        &[
            1.0, 0.0, 0.5, 0.1, 0.2, 0.3, 0.0, 1.0, 0.5, 0.2, 0.1, 0.1, 1.0, 1.0, 0.3, 0.4, 0.2,
            0.6,
        ],
    );
    let c = kc + &j * kq * j.transpose() + &j * &s * kz * s.transpose() * j.transpose();
    let want = &g * c.try_inverse().unwrap() * g.transpose();
    let got = dense(&v["stiffness"]["K"]);
    for a in 0..6 {
        for b in 0..6 {
            let scale = (want[(a, a)] * want[(b, b)]).sqrt();
            assert!(
                (got[(a, b)] - want[(a, b)]).abs() <= 1e-9 * scale,
                "K[{a}][{b}]: {} vs {}",
                got[(a, b)],
                want[(a, b)]
            );
        }
    }
    let js = dense(&v["stiffness"]["J_S"]);
    assert!((js - &j * &s).abs().max() <= 1e-12 * j.abs().max());
    assert_eq!(v["stiffness"]["rank"]["J_S"], 2);
}

#[test]
fn bad_stiffness_table_is_named() {
    for (table, needles) in [
        (
            "[stiffness]\njoint = [1, 1, -2, 1, 1, 1, 1, 1, 1]\n",
            &["stiffness.joint", "joint 3"][..],
        ),
        (
            "[stiffness]\ncontact = [1, 0, 1]\n",
            &["stiffness.contact", "contact 2"],
        ),
        ("[stiffness]\njoint = [1, 1]\n", &["stiffness.joint"]),
        (
            "[stiffness]\nsynergies = [[1], [1]]\n",
            &["stiffness.synergies"],
        ),
        ("[stiffness]\nsynergy = 2\n", &["stiffness.synergy"]),
        ("[stiffness]\nspring = 2\n", &["stiffness", "spring"]),
    ] {
        rejects_text("bad-stiffness", &stiffness_fixture(table), &[], needles);
    }
}

/// The README's table is the output of `grasp quality` (regenerate it with
/// that command when a measure changes).
#[test]
fn readme_table_is_current() {
    let readme =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../README.md"))
            .unwrap();
    let start = readme.find("<!-- quality:start -->\n").unwrap() + 23;
    let end = readme.find("<!-- quality:end -->").unwrap();
    let out = grasp(&["quality"]);
    assert!(out.status.success());
    assert_eq!(&readme[start..end], String::from_utf8_lossy(&out.stdout));
}

/// `sweep --measure` appends the measure columns; each equals what
/// `analyze` reports for the fixture at that value.
#[test]
fn sweep_plots_any_measure() {
    let dir = common::fixtures_dir();
    let fx = dir.join("example-1-sf-sf.toml");
    let svg = common::tmp("sweep-measures.svg", "");
    let sweep = |extra: &[&str]| {
        let mut args = vec!["sweep", fx.to_str().unwrap(), "--set", "contact.1.mu"];
        args.extend_from_slice(&["--from", "1", "--to", "1", "--steps", "1"]);
        args.extend_from_slice(extra);
        grasp(&args)
    };
    let out = sweep(&[
        "--measure",
        "epsilon_l1",
        "--measure",
        "isotropy_G",
        "--svg",
        svg.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout).into_owned();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "value,lp1_d,lp2_d,form_closure,frictional_form_closure,force_closure,\
         exact,exact_generators,d_inscribed,d_circumscribed,epsilon_l1,isotropy_G"
    );
    let row: Vec<&str> = lines.next().unwrap().split(',').collect();
    let v = json_of(&["analyze", fx.to_str().unwrap(), "--json"]);
    assert_eq!(
        row[10].parse::<f64>().unwrap(),
        v["quality"]["epsilon_l1"].as_f64().unwrap()
    );
    assert_eq!(
        row[11].parse::<f64>().unwrap(),
        v["quality"]["isotropy_G"].as_f64().unwrap()
    );
    let plot = std::fs::read_to_string(&svg).unwrap();
    assert!(plot.contains("epsilon_l1") && plot.contains("isotropy_G"));
    let bad = sweep(&["--measure", "beauty"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("unknown measure `beauty`"));
}
