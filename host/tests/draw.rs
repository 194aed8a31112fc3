//! `grasp draw FILE --svg OUT`: the SVG parses, each view has one marker per
//! contact at the orthographic projection of the fixture's contact point
//! (checked against the points read from the TOML here, up to the view's
//! scale and offset), and it renders (resvg) with non-background pixels at
//! every projected contact point.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::indexing_slicing,
    clippy::panic
)]

mod common;

use common::{fixtures_dir, grasp, tmp};

/// (right, up) world axes of each view, as documented in `grasp_host::draw`:
/// spatial top (x, y), front (x, z), side (y, z); planar (x, y).
fn axes(spatial: bool) -> Vec<(usize, usize)> {
    if spatial {
        vec![(0, 1), (0, 2), (1, 2)]
    } else {
        vec![(0, 1)]
    }
}

/// Contact points of a fixture, read from its TOML (planar: z = 0).
fn points(text: &str) -> Vec<[f64; 3]> {
    let t: toml::Table = text.parse().unwrap();
    t["contact"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| {
            let p: Vec<f64> = c["point"]
                .as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_float().or(x.as_integer().map(|i| i as f64)).unwrap())
                .collect();
            [p[0], p[1], p.get(2).copied().unwrap_or(0.0)]
        })
        .collect()
}

/// Draws `fixture`, checks markers and rendering, returns the SVG.
fn check(fixture: &str) -> String {
    let path = fixtures_dir().join(fixture);
    let text = std::fs::read_to_string(&path).unwrap();
    let spatial = text.contains("space = \"spatial\"");
    let pts = points(&text);
    let out = tmp(&format!("draw/{fixture}.svg"), "");
    let run = grasp(&[
        "draw",
        path.to_str().unwrap(),
        "--svg",
        out.to_str().unwrap(),
    ]);
    assert_eq!(
        run.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let svg = std::fs::read_to_string(&out).unwrap();
    let doc = roxmltree::Document::parse(&svg).expect("the SVG parses as XML");
    let views: Vec<_> = doc
        .descendants()
        .filter(|n| n.attribute("class") == Some("view"))
        .collect();
    let axes = axes(spatial);
    assert_eq!(views.len(), axes.len(), "{fixture}: views");
    let mut markers = Vec::new();
    for (view, &(r, u)) in views.iter().zip(&axes) {
        let m: Vec<(usize, f64, f64)> = view
            .descendants()
            .filter(|n| n.attribute("class") == Some("contact"))
            .map(|n| {
                let f = |a: &str| n.attribute(a).unwrap().parse::<f64>().unwrap();
                let k: usize = n.attribute("data-contact").unwrap().parse().unwrap();
                (k, f("cx"), f("cy"))
            })
            .collect();
        let labels: Vec<usize> = m.iter().map(|x| x.0).collect();
        assert_eq!(
            labels,
            (1..=pts.len()).collect::<Vec<_>>(),
            "{fixture}: one marker per contact, 1-based"
        );
        // Orthographic: pixel = offset + s (p_right, -p_up), one s > 0.
        let (i, j) = (0..pts.len())
            .flat_map(|i| (0..pts.len()).map(move |j| (i, j)))
            .max_by(|a, b| {
                let d = |(i, j): (usize, usize)| {
                    (pts[i][r] - pts[j][r])
                        .abs()
                        .max((pts[i][u] - pts[j][u]).abs())
                };
                d(*a).total_cmp(&d(*b))
            })
            .unwrap();
        let (dr, du) = (pts[j][r] - pts[i][r], pts[j][u] - pts[i][u]);
        let s = if dr.abs() >= du.abs() && dr != 0.0 {
            (m[j].1 - m[i].1) / dr
        } else if du != 0.0 {
            -(m[j].2 - m[i].2) / du
        } else {
            1.0
        };
        assert!(s > 0.0, "{fixture}: scale {s}");
        for k in 0..pts.len() {
            let ex = m[i].1 + s * (pts[k][r] - pts[i][r]);
            let ey = m[i].2 - s * (pts[k][u] - pts[i][u]);
            assert!(
                (m[k].1 - ex).abs() < 0.02 && (m[k].2 - ey).abs() < 0.02,
                "{fixture}: contact {} at ({}, {}), expected ({ex}, {ey})",
                k + 1,
                m[k].1,
                m[k].2
            );
        }
        markers.extend(m);
    }
    // Renders, with the marker colour (not the white background) at every contact.
    let tree =
        resvg::usvg::Tree::from_str(&svg, &resvg::usvg::Options::default()).expect("usvg parses");
    let size = tree.size().to_int_size();
    let mut pixmap = resvg::tiny_skia::Pixmap::new(size.width(), size.height()).unwrap();
    resvg::render(
        &tree,
        resvg::tiny_skia::Transform::default(),
        &mut pixmap.as_mut(),
    );
    for &(k, x, y) in &markers {
        let px = pixmap.pixel(x.round() as u32, y.round() as u32).unwrap();
        let rgb = (px.red(), px.green(), px.blue());
        assert_ne!(
            rgb,
            (255, 255, 255),
            "{fixture}: contact {k} not drawn at ({x}, {y})"
        );
        assert!(
            px.red() > 150 && px.green() < 100,
            "{fixture}: contact {k} at ({x}, {y}) is {rgb:?}, not the marker's red"
        );
    }
    if let Some(dir) = std::env::var_os("GRASP_DRAW_PNG") {
        pixmap
            .save_png(std::path::Path::new(&dir).join(format!("{fixture}.png")))
            .unwrap();
    }
    svg
}

#[test]
fn example_1_three_views() {
    let svg = check("example-1-sf-hf.toml");
    // Five joints, each drawn in every view; two friction cones per view.
    assert_eq!(svg.matches("class=\"joint\"").count(), 15);
    assert_eq!(svg.matches("class=\"cone\"").count(), 6);
    // n_g = 8 inscribed edges per cone per view (Example 1's [cone] default).
    assert_eq!(svg.matches("class=\"cone-edge\"").count(), 2 * 3 * 8);
}

#[test]
fn example_3_three_views() {
    check("example-3-hyperstatic.toml");
}

#[test]
fn planar_disc_one_view_with_wedges() {
    let svg = check("newcomer-planar-disc.toml");
    assert_eq!(svg.matches("class=\"cone\"").count(), 2);
    // A planar cone is exact: its two edges n ± mu t.
    assert_eq!(svg.matches("class=\"cone-edge\"").count(), 4);
}

#[test]
fn frictionless_contacts_have_no_cone_and_every_fixture_draws() {
    let svg = check("sphere-frictionless.toml");
    assert_eq!(svg.matches("class=\"cone\"").count(), 0);
    for e in std::fs::read_dir(fixtures_dir()).unwrap() {
        let p = e.unwrap().path();
        let text = std::fs::read_to_string(&p).unwrap();
        if text.contains("[matrices]") {
            continue;
        }
        check(p.file_name().unwrap().to_str().unwrap());
    }
}

#[test]
fn matrices_fixtures_have_nothing_to_draw() {
    let p = fixtures_dir().join("example-2-hf.toml");
    let out = tmp("draw/none.svg", "");
    let run = grasp(&["draw", p.to_str().unwrap(), "--svg", out.to_str().unwrap()]);
    assert_eq!(run.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&run.stderr).contains("no contact geometry to draw"));
}
