//! Thresholds by bisection on a verdict: the value of a swept key (`--set`,
//! [`crate::sweep::Key`]) at which a grasp's verdict flips, such as the
//! friction coefficient at which Example 2's contact 1 stops sliding or
//! Fig. 28.13's mu_1 where d* leaves zero, for the exact cones
//! ([`grasp_kernel::exact`]) or the linearised ones.

use grasp_kernel::Settings;
use grasp_kernel::exact::ExactVerdict;

use crate::fixture::{Fixture, FixtureError};
use crate::report::Report;
use crate::sweep::{Key, Row, analyze_at};

/// Bisection steps at most: 2^-60 of the starting interval is below the
/// resolution of f64 for any interval a sweep uses.
const STEPS: usize = 60;

/// A verdict read off a report: `Some(closed)`, or `None` when undecided.
pub type Verdict = fn(&Report) -> Option<bool>;

/// Frictional form closure for the exact cones (`None`: undecided).
pub fn exact_ffc(r: &Report) -> Option<bool> {
    verdict(r.exact.map(|e| e.frictional_form_closure))
}

/// Frictional form closure with the fixture's linearised cone (LP2, Definition 9).
pub fn linear_ffc(r: &Report) -> Option<bool> {
    Some(r.force.frictional_form_closure)
}

fn verdict(v: Option<ExactVerdict>) -> Option<bool> {
    match v {
        Some(ExactVerdict::Closed) => Some(true),
        Some(ExactVerdict::NotClosed) => Some(false),
        _ => None,
    }
}

/// Where `closed` flips in [`lo`, `hi`]: the interval between the last
/// value with the verdict at `lo` and the first with the other one, each
/// end found by bisection to `STEPS` halvings or the resolution of f64.
/// Values with no verdict (undecided) lie inside it, so its width is the
/// uncertainty left (for the exact cones, the bracket's at n_g = 64).
/// `None` when the verdict does not differ at the two ends (or is
/// undecided there).
pub fn bisect(
    fx: &Fixture,
    keys: &[Key],
    (lo, hi): (f64, f64),
    settings: &Settings,
    closed: Verdict,
) -> Result<Option<(f64, f64)>, FixtureError> {
    let at = |v: f64| analyze_at(fx, keys, v, settings).map(|r| closed(&r));
    let (Some(a), Some(b)) = (at(lo)?, at(hi)?) else {
        return Ok(None);
    };
    if a == b {
        return Ok(None);
    }
    // Undecided counts as the other side (`lo`'s end) or as `lo`'s verdict
    // (`hi`'s end).
    let edge = |undecided_is_a: bool| -> Result<(f64, f64), FixtureError> {
        let (mut l, mut h) = (lo, hi);
        for _ in 0..STEPS {
            let mid = 0.5 * (l + h);
            if mid <= l || mid >= h {
                break;
            }
            if at(mid)?.map_or(undecided_is_a, |m| m == a) {
                l = mid;
            } else {
                h = mid;
            }
        }
        Ok((l, h))
    };
    let (last_a, _) = edge(false)?;
    let (_, first_b) = edge(true)?;
    Ok(Some((last_a, first_b)))
}

/// The exact-cone thresholds inside a sweep: between each two rows whose
/// exact frictional form closure verdicts are decided and differ, with only
/// undecided rows between them, the flip found by [`bisect`] (midpoint of
/// its final interval).
pub fn sweep_thresholds(
    fx: &Fixture,
    keys: &[Key],
    rows: &[Row],
    settings: &Settings,
) -> Result<Vec<f64>, FixtureError> {
    let decided: Vec<(f64, bool)> = rows
        .iter()
        .filter_map(|r| verdict(r.exact).map(|v| (r.value, v)))
        .collect();
    let mut out = Vec::new();
    for w in decided.windows(2) {
        let [(a, x), (b, y)] = w else { continue };
        if x != y
            && let Some((lo, hi)) = bisect(fx, keys, (*a, *b), settings, exact_ffc)?
        {
            out.push(0.5 * (lo + hi));
        }
    }
    Ok(out)
}
