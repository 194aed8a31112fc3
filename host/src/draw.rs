//! `grasp draw`: a picture of the grasp as SVG — the object origin, the
//! contact points, normals (into the object), friction cones (the exact cone
//! as a shaded cone or planar wedge, with the edges of the inscribed
//! polyhedral cone of `[cone] generators` (28.43)), and the joint axes.
//! Spatial grasps get three orthographic views (top x-y, front x-z, side
//! y-z), planar grasps one (x-y). Labels are 1-based, as in the fixture:
//! contacts `1, 2, ...`, joints `q1, q2, ...`.
//!
//! Every contact marker is a `<circle class="contact" data-contact="k">` at
//! the projected contact point, so tests and scripts can find it.

use std::f64::consts::PI;
use std::fmt::Write as _;

use grasp_kernel::{ContactModel, JointKind, Settings, Space, caps};

use crate::fixture::{Fixture, FixtureError};

/// Side of one view, in pixels.
const SIZE: f64 = 360.0;
/// Margin inside a view, in pixels.
const MARGIN: f64 = 36.0;
/// Points on the drawn circle of a spatial cone's base.
const RIM: usize = 48;

/// One orthographic view: the two world axes shown (right, up) and a title.
#[derive(Debug, Clone, Copy)]
pub struct View {
    /// World axis drawn to the right (0 = x, 1 = y, 2 = z).
    pub right: usize,
    /// World axis drawn upwards.
    pub up: usize,
    /// Title above the view.
    pub title: &'static str,
}

/// The views of a grasp in `space`.
pub fn views(space: Space) -> &'static [View] {
    const SPATIAL: [View; 3] = [
        View {
            right: 0,
            up: 1,
            title: "top (x right, y up)",
        },
        View {
            right: 0,
            up: 2,
            title: "front (x right, z up)",
        },
        View {
            right: 1,
            up: 2,
            title: "side (y right, z up)",
        },
    ];
    const PLANAR: [View; 1] = [View {
        right: 0,
        up: 1,
        title: "plane (x right, y up)",
    }];
    match space {
        Space::Spatial => &SPATIAL,
        Space::Planar => &PLANAR,
    }
}

/// World-to-pixel map of one view: the same scale on both axes.
#[derive(Debug, Clone, Copy)]
pub struct Map {
    view: View,
    /// Left edge of the view in the picture, pixels.
    x0: f64,
    /// World coordinates of the view's centre.
    centre: [f64; 3],
    /// Pixels per world unit.
    scale: f64,
}

impl Map {
    /// Pixel coordinates (x right, y down) of world point `p`.
    pub fn project(&self, p: &[f64; 3]) -> (f64, f64) {
        let (r, u) = (self.view.right, self.view.up);
        (
            self.x0 + SIZE / 2.0 + (p[r] - self.centre[r]) * self.scale,
            SIZE / 2.0 + 24.0 - (p[u] - self.centre[u]) * self.scale,
        )
    }
}

/// The world-to-pixel maps of the grasp's views, laid out left to right,
/// and the length of the drawn normals and cones (world units).
pub fn maps(g: &caps::Grasp) -> (Vec<Map>, f64) {
    let mut pts: Vec<[f64; 3]> = g.contacts().iter().map(|c| c.point).collect();
    pts.push(g.object_origin);
    pts.extend(
        g.joints()
            .iter()
            .filter(|j| j.kind == JointKind::Revolute)
            .map(|j| j.origin),
    );
    let lo = |k: usize| pts.iter().map(|p| p[k]).fold(f64::INFINITY, f64::min);
    let hi = |k: usize| pts.iter().map(|p| p[k]).fold(f64::NEG_INFINITY, f64::max);
    let extent = (0..3).map(|k| hi(k) - lo(k)).fold(0.0, f64::max);
    let extent = if extent > 0.0 { extent } else { 1.0 };
    let arrow = 0.22 * extent;
    let centre = [0, 1, 2].map(|k| (lo(k) + hi(k)) / 2.0);
    // Room for the arrows on every side.
    let scale = (SIZE - 2.0 * MARGIN) / (extent + 2.0 * arrow);
    let maps = views(g.space)
        .iter()
        .enumerate()
        .map(|(k, &view)| Map {
            view,
            x0: k as f64 * SIZE,
            centre,
            scale,
        })
        .collect();
    (maps, arrow)
}

/// The SVG picture of `fx`.
pub fn svg(fx: &Fixture, settings: &Settings) -> Result<String, FixtureError> {
    let g = fx.geometry().ok_or_else(|| FixtureError {
        file: fx.file.clone(),
        key: "matrices".into(),
        line: None,
        message: "the fixture gives G and J as matrices, with no contact geometry to draw".into(),
    })?;
    let frames = g.frames(settings).map_err(|e| fx.kernel_error(&e))?;
    let (maps, arrow) = maps(g);
    let width = SIZE * maps.len() as f64;
    let mut out = String::new();
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{h}" viewBox="0 0 {width} {h}" font-family="sans-serif" font-size="12">"#,
        h = SIZE + 24.0
    );
    let _ = writeln!(
        out,
        r#"<rect width="{width}" height="{}" fill="white"/>"#,
        SIZE + 24.0
    );
    let _ = writeln!(out, "<title>{}</title>", escape(&fx.name));
    for (v, m) in maps.iter().enumerate() {
        let _ = writeln!(out, r#"<g class="view" data-view="{}">"#, v + 1);
        let _ = writeln!(
            out,
            r##"<rect x="{}" y="24" width="{SIZE}" height="{SIZE}" fill="none" stroke="#bbb"/><text x="{}" y="16">{}</text>"##,
            m.x0,
            m.x0 + 8.0,
            m.view.title
        );
        origin_marker(&mut out, m, &g.object_origin);
        for (j, joint) in g.joints().iter().enumerate() {
            joint_axis(&mut out, m, g, j, joint, arrow);
        }
        for (i, (c, f)) in g.contacts().iter().zip(frames.iter()).enumerate() {
            let n = f.normal();
            let t = f.tangent();
            let o = f.other();
            let frame = [[n[0], n[1], n[2]], [t[0], t[1], t[2]], [o[0], o[1], o[2]]];
            cone(&mut out, m, g.space, c, &frame, arrow, fx.cone.generators);
            let tip = add(&c.point, &frame[0], arrow);
            line(&mut out, m, &c.point, &tip, "#1f5fbf", 2.0, "normal");
            let (x, y) = m.project(&c.point);
            let _ = writeln!(
                out,
                r##"<circle class="contact" data-contact="{k}" cx="{x:.2}" cy="{y:.2}" r="5" fill="#d62728" stroke="black"/><text x="{:.2}" y="{:.2}" font-weight="bold">{k}</text>"##,
                x + 7.0,
                y - 7.0,
                k = i + 1
            );
        }
        out.push_str("</g>\n");
    }
    out.push_str("</svg>\n");
    Ok(out)
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

fn add(p: &[f64; 3], d: &[f64; 3], s: f64) -> [f64; 3] {
    [p[0] + s * d[0], p[1] + s * d[1], p[2] + s * d[2]]
}

fn line(out: &mut String, m: &Map, a: &[f64; 3], b: &[f64; 3], colour: &str, w: f64, class: &str) {
    let (x1, y1) = m.project(a);
    let (x2, y2) = m.project(b);
    let _ = writeln!(
        out,
        r#"<line class="{class}" x1="{x1:.2}" y1="{y1:.2}" x2="{x2:.2}" y2="{y2:.2}" stroke="{colour}" stroke-width="{w}"/>"#
    );
}

/// The object origin: a cross in a circle, labelled O.
fn origin_marker(out: &mut String, m: &Map, p: &[f64; 3]) {
    let (x, y) = m.project(p);
    let _ = writeln!(
        out,
        r#"<g class="origin"><circle cx="{x:.2}" cy="{y:.2}" r="6" fill="none" stroke="black"/><line x1="{:.2}" y1="{y:.2}" x2="{:.2}" y2="{y:.2}" stroke="black"/><line x1="{x:.2}" y1="{:.2}" x2="{x:.2}" y2="{:.2}" stroke="black"/><text x="{:.2}" y="{:.2}">O</text></g>"#,
        x - 9.0,
        x + 9.0,
        y - 9.0,
        y + 9.0,
        x + 8.0,
        y + 16.0
    );
}

/// Contact `c`'s friction cone, apex at the contact, opening along the
/// normal into the object: the exact cone shaded (the projection of its
/// circular base joined to the apex; planar: the wedge n ± mu t), and the
/// edges of the inscribed polyhedral cone drawn as thin lines.
fn cone(
    out: &mut String,
    m: &Map,
    space: Space,
    c: &grasp_kernel::Contact,
    frame: &[[f64; 3]; 3],
    arrow: f64,
    generators: usize,
) {
    if c.model == ContactModel::PwoF || c.mu <= 0.0 {
        return;
    }
    // Edges of length 0.9 of the normal's arrow.
    let h = 0.9 * arrow;
    let edge = |a: f64, b: f64| {
        let d = [0, 1, 2].map(|k| frame[0][k] + c.mu * (a * frame[1][k] + b * frame[2][k]));
        let len = d.iter().map(|x| x * x).sum::<f64>().sqrt();
        add(&c.point, &d, h / len)
    };
    let (rim, edges): (Vec<[f64; 3]>, Vec<[f64; 3]>) = match space {
        Space::Planar => (vec![edge(1.0, 0.0), edge(-1.0, 0.0)], vec![]),
        Space::Spatial => (
            (0..RIM)
                .map(|k| 2.0 * PI * k as f64 / RIM as f64)
                .map(|a| edge(a.cos(), a.sin()))
                .collect(),
            (1..=generators)
                .map(|k| 2.0 * PI * k as f64 / generators as f64)
                .map(|a| edge(a.cos(), a.sin()))
                .collect(),
        ),
    };
    let mut pts: Vec<(f64, f64)> = rim.iter().map(|p| m.project(p)).collect();
    pts.push(m.project(&c.point));
    let hull = hull(pts);
    let path: Vec<String> = hull.iter().map(|(x, y)| format!("{x:.2},{y:.2}")).collect();
    let _ = writeln!(
        out,
        r##"<polygon class="cone" points="{}" fill="#2ca02c" fill-opacity="0.18" stroke="#2ca02c" stroke-width="1"/>"##,
        path.join(" ")
    );
    for e in edges.iter().chain(if space == Space::Planar {
        rim.iter()
    } else {
        [].iter()
    }) {
        line(out, m, &c.point, e, "#2ca02c", 0.8, "cone-edge");
    }
}

/// Convex hull (counter-clockwise in pixel coordinates), Andrew's monotone chain.
fn hull(mut p: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    p.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    let cross = |o: (f64, f64), a: (f64, f64), b: (f64, f64)| {
        (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0)
    };
    let mut h: Vec<(f64, f64)> = Vec::with_capacity(2 * p.len());
    for pass in 0..2 {
        let start = h.len();
        for &q in &p {
            while h.len() >= start + 2 && cross(h[h.len() - 2], h[h.len() - 1], q) <= 0.0 {
                h.pop();
            }
            h.push(q);
        }
        h.pop();
        if pass == 0 {
            p.reverse();
        }
    }
    h
}

/// Joint `j`'s axis: a revolute joint as a dash-dotted line through its
/// origin along the axis (planar, or an axis seen end-on: a ring at the
/// origin); a prismatic joint as an arrow along its direction at the first
/// contact it moves. Locked joints are grey.
fn joint_axis(
    out: &mut String,
    m: &Map,
    g: &caps::Grasp,
    j: usize,
    joint: &grasp_kernel::Joint,
    arrow: f64,
) {
    let colour = if joint.locked { "#999" } else { "#7f3fbf" };
    let label = format!("q{}{}", j + 1, if joint.locked { " (locked)" } else { "" });
    let z = joint.axis;
    let (ar, au) = (z[m.view.right], z[m.view.up]);
    let end_on = ar.hypot(au) < 1e-9;
    let at = match joint.kind {
        JointKind::Revolute => joint.origin,
        JointKind::Prismatic => {
            let first = (0..64).find(|&i| joint.contacts >> i & 1 == 1).unwrap_or(0);
            g.contacts().get(first).map_or(g.object_origin, |c| c.point)
        }
    };
    let (x, y) = m.project(&at);
    let mut label_at = (x - 14.0, y + 16.0);
    if end_on {
        let _ = writeln!(
            out,
            r#"<circle class="joint" cx="{x:.2}" cy="{y:.2}" r="4" fill="none" stroke="{colour}" stroke-width="1.5"/><circle cx="{x:.2}" cy="{y:.2}" r="1.2" fill="{colour}"/>"#
        );
    } else {
        let (a, b, dash) = match joint.kind {
            JointKind::Revolute => (
                add(&at, &z, -0.6 * arrow),
                add(&at, &z, 0.6 * arrow),
                "6 3 1 3",
            ),
            JointKind::Prismatic => (
                add(&at, &z, -0.8 * arrow),
                add(&at, &z, -0.1 * arrow),
                "none",
            ),
        };
        let (x1, y1) = m.project(&a);
        let (x2, y2) = m.project(&b);
        let _ = writeln!(
            out,
            r#"<line class="joint" x1="{x1:.2}" y1="{y1:.2}" x2="{x2:.2}" y2="{y2:.2}" stroke="{colour}" stroke-width="1.5" stroke-dasharray="{dash}"/><circle cx="{x2:.2}" cy="{y2:.2}" r="2.5" fill="{colour}"/>"#
        );
        label_at = (x2 + 4.0, y2 - 4.0);
    }
    let _ = writeln!(
        out,
        r#"<text x="{:.2}" y="{:.2}" fill="{colour}">{label}</text>"#,
        label_at.0, label_at.1
    );
}
