//! Re-solving the last program with new row ranges: the cycle of a
//! controller whose program keeps its rows, costs and variable bounds and
//! changes only right-hand sides (`G lambda = -g` for a new wrench g).
//!
//! After an optimal solve the workspace still holds the scaled rows, the
//! scaling, the final basis and the point. [`SimplexWorkspace::resolve_ranges`]
//! gives some rows new ranges, puts each non-basic logical of those rows
//! on its new bound (the side it sat on), and recomputes the basic values
//! from the original rows ([`refine`](SimplexWorkspace::refine): the LU of
//! the basic structural columns). The reduced costs of a basis depend on
//! the rows, the costs and the basis only, none of which changed, so the
//! last solve's certified reduced costs still hold: if the recomputed
//! basics are within their bounds, the basis is optimal for the new ranges
//! and no pivot is needed. Otherwise the tableau of that basis is rebuilt
//! from the original rows (the re-inversion) and Phase I/II run from there,
//! certified as every solve is. A warm start
//! ([`solve_from`](SimplexWorkspace::solve_from)) rewrites every row and
//! re-inverts each cycle; this path writes one range per changed row.

use super::solve::empty_range;
use super::warm::{bound_for, on_upper};
use super::{SimplexResult, SimplexSettings, SimplexWorkspace, Status};
use crate::error::{Error, Field, Place};
use crate::linalg::real::Real;
use crate::mat::{at, put};

impl<const T: usize, const L: usize, R: Real> SimplexWorkspace<T, L, R> {
    /// Whether the last solve ended optimal, so that
    /// [`resolve_ranges`](Self::resolve_ranges) can start from its basis.
    pub fn can_resolve(&self) -> bool {
        self.solved && self.result.status == Status::Optimal
    }

    /// Re-solves the last problem with rows `first..first + ranges.len()`
    /// given the ranges `lo <= a^T x <= hi` in `ranges` (`lo` may be `-inf`,
    /// `hi` `+inf`; an equality has `lo == hi`), everything else as it
    /// was, starting from the last optimal basis (see the module docs).
    /// `Ok(None)` when that is not possible: the last solve did not end
    /// [`Status::Optimal`], or a new bound does not fit the row's scaling
    /// (the workspace is left as it was: write the program afresh). A row
    /// out of range is [`Error::Dimension`], a NaN bound
    /// [`Error::NonFinite`]; neither changes the workspace.
    pub fn resolve_ranges(
        &mut self,
        first: usize,
        ranges: &[(R, R)],
        s: &SimplexSettings,
    ) -> Result<Option<SimplexResult>, Error> {
        s.validate()?;
        self.resolve_checked(first, ranges, s)
    }

    /// [`resolve_ranges`](Self::resolve_ranges) with settings known to be
    /// valid: a front door's, checked when its configuration was set.
    pub(crate) fn resolve_checked(
        &mut self,
        first: usize,
        ranges: &[(R, R)],
        s: &SimplexSettings,
    ) -> Result<Option<SimplexResult>, Error> {
        let (n, m) = (self.prog.n, self.prog.m);
        if first + ranges.len() > m {
            return Err(Error::Dimension {
                name: 'b',
                expected: m,
                found: first + ranges.len(),
            });
        }
        if let Some(k) = ranges.iter().position(|r| r.0.is_nan() || r.1.is_nan()) {
            return Err(Error::NonFinite {
                place: Place::Matrix {
                    name: 'b',
                    row: first + k,
                    col: 0,
                },
                field: Field::Entry,
            });
        }
        let fits = ranges
            .iter()
            .enumerate()
            .all(|(k, &(lo, hi))| self.scaled_range(n + first + k, lo, hi).is_some());
        if !self.can_resolve() || !fits {
            return Ok(None);
        }
        // Back to the scaled units the bounds and rows are kept in.
        if !self.scale.unit {
            for (x, &f) in self.prog.x.iter_mut().zip(&self.scale.unscale).take(n + m) {
                *x /= f;
            }
        }
        let mut empty = false;
        for (k, &(lo, hi)) in ranges.iter().enumerate() {
            empty |= self.set_scaled_range(n + first + k, lo, hi);
        }
        self.solved = false;
        // The other lines' bounds are those of the last solve, an optimum:
        // none of them is empty.
        if empty {
            return Ok(Some(self.finish(Status::Infeasible, 0)));
        }
        if self.refine(s) && self.basics_feasible(s) {
            return Ok(Some(self.finish(Status::Optimal, 0)));
        }
        // The basis is not feasible for the new ranges (or its system is
        // singular to working precision): rebuild its tableau and pivot.
        self.reinvert(s);
        Ok(Some(self.phases(0, s)))
    }

    /// `lo..=hi` in line `v`'s scaled units; `None` when a scaled bound
    /// overflows or underflows to 0 from a non-zero one.
    fn scaled_range(&self, v: usize, lo: R, hi: R) -> Option<(R, R)> {
        if self.scale.unit {
            // Every unscale is 1: the bounds are their own scaled values.
            return Some((lo, hi));
        }
        let f = at(&self.scale.unscale, v);
        let (slo, shi) = (lo / f, hi / f);
        let lost = |a: R, b: R| a.is_finite() != b.is_finite() || (a != R::ZERO && b == R::ZERO);
        (!(lost(lo, slo) || lost(hi, shi))).then_some((slo, shi))
    }

    /// Gives line `v` (a row's logical) the scaled bounds of `lo..=hi`
    /// (checked by [`scaled_range`](Self::scaled_range) first); a non-basic
    /// `v` moves onto the new bound on the side it sat on. Which lines are
    /// basic is read from the marks of [`mark_basics`](Self::mark_basics):
    /// every optimum ends with a refinement, which marked its basis. True
    /// when the new bounds are empty.
    fn set_scaled_range(&mut self, v: usize, lo: R, hi: R) -> bool {
        let Some((slo, shi)) = self.scaled_range(v, lo, hi) else {
            return false;
        };
        let basic = self.cert.mark.get(v).copied().unwrap_or(true);
        if !basic {
            let (x, olo, ohi) = (
                at(&self.prog.x, v),
                at(&self.prog.lo, v),
                at(&self.prog.hi, v),
            );
            let nx = bound_for(on_upper(x, olo, ohi), slo, shi, x);
            put(&mut self.prog.x, v, nx);
        }
        put(&mut self.prog.lo, v, slo);
        put(&mut self.prog.hi, v, shi);
        empty_range(slo, shi)
    }
}
