//! The limits at their bounds and the families of limits violated at a
//! cycle's point, read off the rows of the printed program
//! ([`super::program::Program::rows_at`]).

use crate::linalg::real::Real;

use super::outcome::{Blocking, ContactLimits, TorqueBound};
use super::program::{Family, RowCheck, RowValue};

/// The limits at their bounds and the families violated at a point.
pub(crate) struct Marks<'a> {
    pub(crate) contacts: &'a mut [ContactLimits],
    pub(crate) joints: &'a mut [Option<TorqueBound>],
    pub(crate) blocking: Blocking,
}

impl Marks<'_> {
    pub(crate) fn clear(&mut self) {
        self.contacts
            .iter_mut()
            .for_each(|c| *c = ContactLimits::NONE);
        self.joints.iter_mut().for_each(|j| *j = None);
        self.blocking = Blocking::default();
    }

    /// Records row `r`: at its bound, violated (relative tolerance `tol`).
    /// A family blocks when one of its rows is violated or at its bound at
    /// the last point (the equilibrium rows: violated).
    pub(crate) fn mark<R: Real>(&mut self, r: &RowValue<R>, c: &RowCheck<R>) {
        let (at, bad) = (c.at, c.bad);
        // Every mark is an or with at or bad: a row strictly inside its
        // bounds marks nothing.
        if !(at || bad) {
            return;
        }
        let b = &mut self.blocking;
        match r.family {
            Family::Equilibrium => b.equilibrium |= bad,
            Family::Friction(i) => {
                b.friction |= bad || at;
                if let Some(c) = self.contacts.get_mut(i) {
                    c.friction |= at;
                }
            }
            Family::ForceMin(i) | Family::ForceMax(i) => {
                b.force_limits |= bad || at;
                if let Some(c) = self.contacts.get_mut(i) {
                    if matches!(r.family, Family::ForceMin(_)) {
                        c.f_min |= at;
                    } else {
                        c.f_max |= at;
                    }
                }
            }
            Family::Torque(q, upper) => {
                b.torque_limits |= bad || at;
                if let (true, Some(j)) = (at, self.joints.get_mut(q)) {
                    *j = Some(if upper {
                        TorqueBound::Upper
                    } else {
                        TorqueBound::Lower
                    });
                }
            }
            Family::Budget => b.budget |= at || bad,
        }
    }
}
