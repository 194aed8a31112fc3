//! The request whose program the simplex holds, kept so that a cycle asking
//! for the same program with only a new wrench can re-solve it in place
//! ([`crate::simplex::SimplexWorkspace::resolve_ranges`]: only the
//! right-hand sides of `G lambda = -g` change) instead of writing every row
//! again.

use super::request::{ForceRequest, Objective};

/// A copy of the last request's values (the limits up to `C` contacts and
/// `Q` joints). All-zero bytes when empty, so it lands in `.bss`.
#[derive(Debug, Clone)]
pub(crate) struct KeptRequest<const C: usize, const Q: usize> {
    valid: bool,
    /// The objective is the margin's.
    margin: bool,
    /// The margin objective's budget, 0 for the grip objective.
    budget: f64,
    safety: f64,
    f_min: Limits<C>,
    f_max: Limits<C>,
    tau_max: Limits<Q>,
}

/// One limit list: its length and entries.
#[derive(Debug, Clone)]
struct Limits<const K: usize> {
    len: usize,
    values: [f64; K],
}

impl<const K: usize> Limits<K> {
    const fn new() -> Self {
        Self {
            len: 0,
            values: [0.0; K],
        }
    }

    /// Whether it holds exactly `v` (bit for bit: a limit changed by any
    /// amount is a new program).
    fn holds(&self, v: &[f64]) -> bool {
        self.values.get(..self.len).is_some_and(|k| {
            k.len() == v.len() && k.iter().zip(v).all(|(a, b)| a.to_bits() == b.to_bits())
        })
    }

    /// Keeps `v`; false when it does not fit.
    fn keep(&mut self, v: &[f64]) -> bool {
        let Some(dst) = self.values.get_mut(..v.len()) else {
            return false;
        };
        crate::mat::copy_into(dst, v);
        self.len = v.len();
        true
    }
}

impl<const C: usize, const Q: usize> KeptRequest<C, Q> {
    /// No request kept.
    pub(crate) const fn new() -> Self {
        Self {
            valid: false,
            margin: false,
            budget: 0.0,
            safety: 0.0,
            f_min: Limits::new(),
            f_max: Limits::new(),
            tau_max: Limits::new(),
        }
    }

    /// Whether `req` asks for the program of the kept request.
    pub(crate) fn same(&self, req: &ForceRequest<'_>) -> bool {
        self.valid
            && self.margin == is_margin(req.objective)
            && self.budget.to_bits() == budget(req.objective).to_bits()
            && self.safety.to_bits() == req.safety.to_bits()
            && self.f_min.holds(req.f_min)
            && self.f_max.holds(req.f_max)
            && self.tau_max.holds(req.tau_max)
    }

    /// Keeps `req` as the request of the program now written.
    pub(crate) fn keep(&mut self, req: &ForceRequest<'_>) {
        self.margin = is_margin(req.objective);
        self.budget = budget(req.objective);
        self.safety = req.safety;
        self.valid = self.f_min.keep(req.f_min)
            && self.f_max.keep(req.f_max)
            && self.tau_max.keep(req.tau_max);
    }

    /// Forgets it (a new load or configuration: a new program).
    pub(crate) fn clear(&mut self) {
        self.valid = false;
    }
}

/// Whether `o` is the margin objective (its budget alone cannot tell: a
/// margin request with budget 0, refused by the request's check, is not the
/// grip program).
fn is_margin(o: Objective) -> bool {
    matches!(o, Objective::Margin { .. })
}

/// The margin objective's budget, 0 for the grip objective.
fn budget(o: Objective) -> f64 {
    match o {
        Objective::Grip => 0.0,
        Objective::Margin { budget } => budget,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_the_same_values_are_the_same_program() {
        let mut k = KeptRequest::<2, 3>::new();
        let r = ForceRequest {
            safety: 1.5,
            f_max: &[2.0, 3.0],
            ..ForceRequest::GRIP
        };
        assert!(!k.same(&r), "nothing kept");
        k.keep(&r);
        assert!(k.same(&r));
        let changed = [
            ForceRequest { safety: 1.25, ..r },
            ForceRequest {
                f_max: &[2.0, 3.5],
                ..r
            },
            ForceRequest { f_max: &[2.0], ..r },
            ForceRequest {
                f_min: &[0.0, 0.0],
                ..r
            },
            ForceRequest {
                tau_max: &[1.0, 1.0, 1.0],
                ..r
            },
            ForceRequest {
                objective: Objective::Margin { budget: 1.0 },
                ..r
            },
            ForceRequest {
                objective: Objective::Margin { budget: 0.0 },
                ..r
            },
        ];
        for c in &changed {
            assert!(!k.same(c), "{c:?}");
        }
        let m = ForceRequest::margin(2.0);
        k.keep(&m);
        assert!(k.same(&m));
        assert!(!k.same(&ForceRequest::margin(2.5)));
        assert!(!k.same(&r));
        k.clear();
        assert!(!k.same(&m));
    }

    #[test]
    fn limits_longer_than_the_capacity_are_not_kept() {
        let mut k = KeptRequest::<1, 1>::new();
        let r = ForceRequest {
            f_max: &[1.0, 2.0],
            ..ForceRequest::GRIP
        };
        k.keep(&r);
        assert!(!k.same(&r));
    }
}
