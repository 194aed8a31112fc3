//! The report half of the suite: the stage table of the README, criterion's
//! medians read back from `target/criterion`, the scaling CSV, plot and fit,
//! the cases exported to the Python peer, and the README section itself.
//!
//! Nothing here measures anything: criterion measures times
//! (`benches/kernel.rs`), callgrind counts instructions
//! (`scripts/icount.sh` -> `docs/bench/icount.csv`), and the Python peer
//! times its own pipeline (`scripts/bench-peer.sh` -> `docs/bench/peer.csv`).

use std::collections::HashMap;

use grasp_kernel::closure;
use grasp_kernel::cone::Approximation;
use grasp_kernel::{ContactModel, JointKind, Space};
use serde_json::{Value, json};

use crate::{Workspaces, case, full_analysis, lp1};

mod readme;
mod rows;
mod scaling;
mod targets;

pub use readme::readme;
use rows::{BOX7, CAPS, CAPS_PWOF, EX1, EX3};
pub use rows::{Peer, ROWS, Row, icount_stages};
pub use scaling::{Fit, exponent, scaling};

/// The cases the Python peer runs (see [`export_cases`]).
pub const PEER_CASES: &[&str] = &[EX1, EX3, BOX7, CAPS_PWOF, CAPS];

/// The grasps of [`PEER_CASES`] as JSON for `benches/peers/pipeline.py`:
/// geometry with every frame resolved (tangents as the kernel chose them),
/// cone settings, and the kernel's answers (ranks, d* of LP1, LP2, LP3) so
/// the peer can check it computes the same thing.
pub fn export_cases() -> Result<String, String> {
    let mut cases = Vec::new();
    for name in PEER_CASES {
        let k = case(name);
        let g = &k.grasp;
        let frames = g.frames(&crate::S).map_err(|e| e.to_string())?;
        let contacts: Vec<Value> = g
            .contacts()
            .iter()
            .zip(frames.iter())
            .map(|(c, f)| {
                let t = f.tangent();
                json!({
                    "point": c.point, "normal": c.normal, "tangent": [t.x, t.y, t.z],
                    "model": c.model.name(), "mu": c.mu, "torsion": c.torsion,
                })
            })
            .collect();
        let joints: Vec<Value> = g
            .joints()
            .iter()
            .map(|j| {
                let moved: Vec<usize> = (0..64).filter(|&i| j.moves(i)).collect();
                json!({
                    "kind": match j.kind { JointKind::Revolute => "revolute", JointKind::Prismatic => "prismatic" },
                    "origin": j.origin, "axis": j.axis, "contacts": moved, "locked": j.locked,
                })
            })
            .collect();
        let mut ws = Workspaces::new();
        let a = full_analysis(&k, &mut ws);
        // The analyzer keeps its system in its own solver: the stage
        // functions below get theirs from the geometry.
        g.system_into(&crate::S, &mut ws.sys)
            .map_err(|e| e.to_string())?;
        let d_lp1 = lp1(&ws.sys, &mut ws.lp1);
        let d_lp2 = crate::lp2(&ws.sys, &k.cone, &mut ws.force);
        let d_lp3 = crate::lp3(&ws.sys, &mut ws.force);
        let rank_gn = closure::normal_rank(&ws.sys, None, &crate::S, &mut ws.lp1.svd)
            .map_err(|e| e.to_string())?;
        let has_sf = g.contacts().iter().any(|c| c.model == ContactModel::SF);
        cases.push(json!({
            "name": name,
            "space": match g.space { Space::Spatial => "spatial", Space::Planar => "planar" },
            "object_origin": g.object_origin,
            "cone": {
                "generators": k.cone.generators,
                "circumscribed": k.cone.approximation == Approximation::Circumscribed,
                "characteristic_length": k.cone.characteristic_length,
            },
            "has_sf": has_sf,
            "rows": k.rows,
            "contacts": contacts,
            "joints": joints,
            "kernel": {
                "rank": { "G": a.subspaces.rank.g, "J": a.subspaces.rank.j, "GJ": a.subspaces.rank.gj, "Gn": rank_gn },
                "nullity_G_JT": a.subspaces.nullity.g_jt,
                "form_d": a.form.d,
                "d_lp1": d_lp1, "d_lp2": d_lp2, "d_lp3": d_lp3,
                "lp2_in_full": a.force.lp2.is_some(), "lp3_in_full": a.force.lp3.is_some(),
            },
        }));
    }
    serde_json::to_string_pretty(&json!({ "cases": cases })).map_err(|e| e.to_string())
}

/// criterion's median (ns per iteration) of `group/function/param`, from
/// `TARGET/criterion/.../new/estimates.json`.
pub fn median(target: &str, group: &str, function: &str, param: &str) -> Option<f64> {
    let path = format!("{target}/criterion/{group}/{function}/{param}/new/estimates.json");
    let text = std::fs::read_to_string(path).ok()?;
    let v: Value = serde_json::from_str(&text).ok()?;
    v.get("median")?.get("point_estimate")?.as_f64()
}
/// A speed-up, readable: `150x`, `3.4x`, `0.28x`.
pub fn ratio_text(r: f64) -> String {
    if r >= 10.0 {
        format!("{r:.0}x")
    } else if r >= 1.0 {
        format!("{r:.1}x")
    } else {
        format!("{r:.2}x")
    }
}

/// A time in ns, readable. Each unit is chosen by the value as printed:
/// 999.996 µs rounds to 1000.00 µs, so it is printed as 1.00 ms.
pub fn time(ns: f64) -> String {
    if !ns.is_finite() {
        "n/a".into()
    } else if ns < 999.5 {
        format!("{ns:.0} ns")
    } else if ns < 999_995.0 {
        format!("{:.2} µs", ns / 1e3)
    } else {
        format!("{:.2} ms", ns / 1e6)
    }
}

/// An instruction count, readable, its unit chosen by the value as printed
/// (999,984 is 1.00 M, not 1000.0 k).
fn count(n: f64) -> String {
    if n >= 999_950.0 {
        format!("{:.2} M", n / 1e6)
    } else if n >= 9_999.5 {
        format!("{:.1} k", n / 1e3)
    } else {
        format!("{n:.0}")
    }
}

/// `stage,case,value` CSV (header skipped) as a map from (stage, case).
fn read_csv(path: &str) -> HashMap<(String, String), f64> {
    let text = std::fs::read_to_string(path).unwrap_or_default();
    text.lines()
        .skip(1)
        .filter_map(|l| {
            let mut it = l.split(',');
            let (s, c, v) = (it.next()?, it.next()?, it.next()?);
            Some(((s.to_string(), c.to_string()), v.trim().parse().ok()?))
        })
        .collect()
}

/// Machine and run facts for the header of the section.
fn machine() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|t| {
            t.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|s| s.trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    let cores = std::thread::available_parallelism().map_or(0, |n| n.get());
    format!("{cpu}, {cores} cores visible")
}

#[cfg(test)]
mod tests {
    use super::{count, time};

    #[test]
    fn units_follow_the_printed_value() {
        assert_eq!(count(9_999.0), "9999");
        assert_eq!(count(9_999.5), "10.0 k");
        assert_eq!(count(58_688.0), "58.7 k");
        assert_eq!(count(999_949.0), "999.9 k");
        assert_eq!(count(999_984.0), "1.00 M");
        assert_eq!(count(17_246_953.0), "17.25 M");
        assert_eq!(time(999.4), "999 ns");
        assert_eq!(time(999.6), "1.00 µs");
        assert_eq!(time(999_994.0), "999.99 µs");
        assert_eq!(time(999_996.0), "1.00 ms");
        assert_eq!(time(f64::NAN), "n/a");
    }
}
