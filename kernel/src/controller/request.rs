//! What one cycle of [`crate::ContactForceSolver::forces`] asks for: the
//! objective (least grip, or deepest inside the cones for a budget), the
//! safety factor on friction and the optional force and joint-torque limits,
//! and the checks of the external wrench.

use crate::config::Settings;
use crate::error::{Error, Field, Place};
use crate::linalg::real::Real;

/// Which contact forces among those that hold the object.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Objective {
    /// The least grip: minimise the sum of the normal components
    /// `sum_i lambda_i,n`.
    Grip,
    /// The deepest inside the cones: maximise the smallest face slack d with
    /// the sum of the normal components at most `budget` (the LP2 program
    /// with right-hand side -g, section 28.5.2).
    Margin {
        /// Bound on the sum of the normal components, in (0, max_magnitude].
        budget: f64,
    },
}

impl Objective {
    /// "grip" or "margin".
    pub fn name(self) -> &'static str {
        match self {
            Objective::Grip => "grip",
            Objective::Margin { .. } => "margin",
        }
    }
}

/// One cycle's request: the objective, the safety factor s and the limits.
/// Like [`crate::Config`], a request is given in `f64` whatever the scalar
/// of the solver; its values are rounded to that scalar where the program
/// is written.
/// Every limit slice is either empty (no limit) or has one entry per contact
/// (`f_min`, `f_max`) or per joint (`tau_max`, the columns of J); an entry
/// of `+inf` in `f_max` or `tau_max` is no limit for that contact or joint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceRequest<'a> {
    /// Grip (default) or margin.
    pub objective: Objective,
    /// s >= 1: every cone's mu_i (and, soft fingers, b upsilon_i) is divided
    /// by s, so the forces found would still hold with friction s times
    /// smaller. Default 1.
    pub safety: f64,
    /// Lower bounds on the normal components, finite, >= 0. Empty: 0 for
    /// [`Objective::Grip`], none for [`Objective::Margin`] (its program as
    /// printed, which lets d* go negative).
    pub f_min: &'a [f64],
    /// Upper bounds on the normal components (> 0, `+inf`: none). Empty: none.
    pub f_max: &'a [f64],
    /// Bounds on the joint loads, `|(J^T lambda)_j| <= tau_max_j` (> 0,
    /// `+inf`: none). Empty: none.
    pub tau_max: &'a [f64],
}

impl ForceRequest<'static> {
    /// The least grip with s = 1 and no limits.
    pub const GRIP: ForceRequest<'static> = ForceRequest {
        objective: Objective::Grip,
        safety: 1.0,
        f_min: &[],
        f_max: &[],
        tau_max: &[],
    };

    /// The margin objective with `budget`, s = 1 and no limits: the program
    /// of [`crate::ContactForceSolver::resist`].
    pub const fn margin(budget: f64) -> Self {
        ForceRequest {
            objective: Objective::Margin { budget },
            safety: 1.0,
            f_min: &[],
            f_max: &[],
            tau_max: &[],
        }
    }
}

impl ForceRequest<'_> {
    /// Checks the request for a system of `n_c` contacts and `n_q` joints.
    pub(crate) fn validate(
        &self,
        n_c: usize,
        n_q: usize,
        settings: &Settings,
    ) -> Result<(), Error> {
        let big = settings.max_magnitude;
        let setting = |name| Error::BadLimit {
            place: Place::Setting,
            name,
        };
        if !(self.safety.is_finite() && self.safety >= 1.0 && self.safety <= big) {
            return Err(setting("safety"));
        }
        if let Objective::Margin { budget } = self.objective
            && !(budget.is_finite() && budget > 0.0 && budget <= big)
        {
            return Err(Error::BadArgument { name: "budget" });
        }
        let lists: [(&[f64], usize, &'static str, char); 3] = [
            (self.f_min, n_c, "f_min", 'l'),
            (self.f_max, n_c, "f_max", 'u'),
            (self.tau_max, n_q, "tau_max", 't'),
        ];
        for (values, len, name, tag) in lists {
            if !values.is_empty() && values.len() != len {
                return Err(Error::Dimension {
                    name: tag,
                    expected: len,
                    found: values.len(),
                });
            }
            for (k, &v) in values.iter().enumerate() {
                let ok = if name == "f_min" {
                    v.is_finite() && v >= 0.0 && v <= big
                } else {
                    v > 0.0 && (v <= big || v == f64::INFINITY)
                };
                if !ok {
                    let place = if name == "tau_max" {
                        Place::Joint(k)
                    } else {
                        Place::Contact(k)
                    };
                    return Err(Error::BadLimit { place, name });
                }
            }
        }
        for (i, (&lo, &hi)) in self.f_min.iter().zip(self.f_max).enumerate() {
            if lo > hi {
                return Err(Error::BadLimit {
                    place: Place::Contact(i),
                    name: "f_min",
                });
            }
        }
        Ok(())
    }

    /// The bounds of contact i's normal component, in the scalar `R`.
    pub(crate) fn normal_bounds<R: Real>(&self, i: usize) -> (R, R) {
        let lo = match (self.f_min.get(i), self.objective) {
            (Some(&v), _) => v,
            (None, Objective::Grip) => 0.0,
            (None, Objective::Margin { .. }) => f64::NEG_INFINITY,
        };
        let hi = self.f_max.get(i).copied().unwrap_or(f64::INFINITY);
        (R::from_f64(lo), R::from_f64(hi))
    }

    /// Joint q's torque limit, when finite, in the scalar `R`.
    pub(crate) fn torque_limit<R: Real>(&self, q: usize) -> Option<R> {
        self.tau_max
            .get(q)
            .copied()
            .filter(|t| t.is_finite())
            .map(R::from_f64)
    }

    /// The safety factor s in the scalar `R`.
    pub(crate) fn safety<R: Real>(&self) -> R {
        R::from_f64(self.safety)
    }

    /// The budget of the margin objective in the scalar `R`.
    pub(crate) fn budget<R: Real>(&self) -> Option<R> {
        match self.objective {
            Objective::Margin { budget } => Some(R::from_f64(budget)),
            Objective::Grip => None,
        }
    }
}

/// Checks the wrench g (n_nu entries, finite, within the magnitude limit)
/// and writes -g into `minus_g`.
pub(crate) fn check_wrench<R: Real>(
    g: &[R],
    n_nu: usize,
    settings: &Settings,
    minus_g: &mut [R; 6],
) -> Result<(), Error> {
    let limit = R::from_f64(settings.max_magnitude);
    if g.len() != n_nu {
        return Err(Error::Dimension {
            name: 'g',
            expected: n_nu,
            found: g.len(),
        });
    }
    for (row, (m, &x)) in minus_g.iter_mut().zip(g).enumerate() {
        let place = Place::Matrix {
            name: 'g',
            row,
            col: 0,
        };
        if !x.is_finite() {
            return Err(Error::NonFinite {
                place,
                field: Field::Entry,
            });
        }
        if x.abs() > limit {
            return Err(Error::TooLarge {
                place,
                field: Field::Entry,
                limit: settings.max_magnitude,
            });
        }
        *m = -x;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    const GRIP: ForceRequest<'static> = ForceRequest::GRIP;

    /// The request's error for 2 contacts and 1 joint.
    fn err(r: ForceRequest<'_>) -> Option<Error> {
        r.validate(2, 1, &Settings::DEFAULT).err()
    }

    fn bad_limit(e: Option<Error>) -> Option<(Place, &'static str)> {
        match e {
            Some(Error::BadLimit { place, name }) => Some((place, name)),
            _ => None,
        }
    }

    #[test]
    fn limits_are_checked_at_their_edges() {
        // f_min = f_max fixes a normal force; +inf in f_max or tau_max is
        // no limit.
        let ok = ForceRequest {
            f_min: &[0.0, 1.0],
            f_max: &[f64::INFINITY, 1.0],
            tau_max: &[f64::INFINITY],
            ..GRIP
        };
        assert!(err(ok).is_none());
        let cases: [(ForceRequest<'_>, Place, &str); 6] = [
            (
                ForceRequest {
                    f_min: &[-1.0, 0.0],
                    ..GRIP
                },
                Place::Contact(0),
                "f_min",
            ),
            (
                ForceRequest {
                    f_min: &[0.0, f64::INFINITY],
                    ..GRIP
                },
                Place::Contact(1),
                "f_min",
            ),
            (
                ForceRequest {
                    f_min: &[0.0, 1e300],
                    ..GRIP
                },
                Place::Contact(1),
                "f_min",
            ),
            (
                ForceRequest {
                    f_min: &[0.0, 2.0],
                    f_max: &[1.0, 1.5],
                    ..GRIP
                },
                Place::Contact(1),
                "f_min",
            ),
            (
                ForceRequest {
                    f_max: &[1.0, 0.0],
                    ..GRIP
                },
                Place::Contact(1),
                "f_max",
            ),
            (
                ForceRequest {
                    tau_max: &[-2.0],
                    ..GRIP
                },
                Place::Joint(0),
                "tau_max",
            ),
        ];
        for (r, place, name) in cases {
            assert_eq!(bad_limit(err(r)), Some((place, name)), "{r:?}");
        }
        assert!(matches!(
            err(ForceRequest {
                f_min: &[0.0],
                ..GRIP
            }),
            Some(Error::Dimension {
                name: 'l',
                expected: 2,
                found: 1
            })
        ));
    }

    #[test]
    fn objectives_have_their_json_names() {
        assert_eq!(Objective::Grip.name(), "grip");
        assert_eq!(Objective::Margin { budget: 1.0 }.name(), "margin");
    }
}
