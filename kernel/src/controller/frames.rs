//! Continuity of the contact frames between loads.
//!
//! A contact given without a tangent gets the default tangent of
//! [`crate::frame::default_tangent`], which depends on the normal's smallest
//! component and so jumps between nearly equal normals ((0, -1, 0) gets a
//! vertical tangent, (6e-17, -1, 0) a horizontal one): the t and o
//! components of lambda would jump with it between cycles. A
//! [`crate::ContactForceSolver`] keeps each contact's tangent from the last
//! load and, for a contact still given without one, transports it onto the
//! new normal (project, then normalise): a slowly moving contact gets a
//! slowly moving frame. The first load (and any load after the contact
//! count changed, or after explicit matrices) uses the default tangent, so
//! one-off analyses keep the chapter's convention.

use nalgebra::Vector3;

use crate::frame::{Space, default_tangent};
use crate::grasp::Grasp;
use crate::linalg::real::Real;

/// A transported tangent shorter than this (before normalising: the normal
/// turned by more than 60 degrees since the last load) is not used; the
/// contact gets the default tangent.
const MIN_PROJECTION: f64 = 0.5;

/// The tangents of the last load, per contact.
#[derive(Debug, Clone)]
pub(crate) struct KeptFrames<const C: usize, R: Real = f64> {
    tangents: [[R; 3]; C],
    /// Contacts recorded (0: none).
    count: usize,
}

impl<const C: usize, R: Real> KeptFrames<C, R> {
    pub(crate) const fn new() -> Self {
        Self {
            tangents: [[R::ZERO; 3]; C],
            count: 0,
        }
    }

    /// Forgets the frames: the next load uses default tangents.
    pub(crate) fn clear(&mut self) {
        self.count = 0;
    }

    /// Gives each contact of `grasp` without a tangent the last load's
    /// tangent projected onto the plane of its new normal and normalised
    /// (spatial grasps with the same number of contacts only).
    pub(crate) fn transport<const Q: usize>(&self, grasp: &mut Grasp<C, Q, R>) {
        if grasp.space != Space::Spatial || self.count != grasp.contacts().len() {
            return;
        }
        for (c, prev) in grasp.contacts_mut().iter_mut().zip(&self.tangents) {
            if c.tangent.is_some() {
                continue;
            }
            let n = Vector3::from(c.normal);
            let p = Vector3::from(*prev);
            // n . n: nalgebra's norm_squared, the same sum.
            let nn = n.dot(&n);
            if !(nn > R::ZERO && nn.is_finite()) {
                continue;
            }
            let t = p - n * (p.dot(&n) / nn);
            let norm = crate::frame::norm(&t);
            if norm > R::from_f64(MIN_PROJECTION) {
                c.tangent = Some((t / norm).into());
            }
        }
    }

    /// Records the tangent each contact of `grasp` was loaded with.
    pub(crate) fn record<const Q: usize>(&mut self, grasp: &Grasp<C, Q, R>) {
        self.count = 0;
        if grasp.space != Space::Spatial {
            return;
        }
        for (dst, c) in self.tangents.iter_mut().zip(grasp.contacts()) {
            *dst = c
                .tangent
                .unwrap_or_else(|| default_tangent(&Vector3::from(c.normal)).into());
        }
        self.count = grasp.contacts().len().min(C);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Contact, ContactModel};

    /// One HF contact at the origin with normal `n` and no tangent.
    fn one_contact(n: [f64; 3]) -> Grasp<1, 1> {
        let mut g = Grasp::new(Space::Spatial);
        g.push_contact(Contact::new([0.0; 3], [0.0, 0.0, 1.0], ContactModel::HF))
            .unwrap();
        g.contacts_mut()[0].normal = n;
        g
    }

    #[test]
    fn a_tangent_is_transported_onto_a_normal_of_any_length() {
        let mut kept = KeptFrames::<1>::new();
        let mut first = one_contact([0.0, 0.0, 1.0]);
        first.contacts_mut()[0].tangent = Some([0.0, 1.0, 0.0]);
        kept.record(&first);
        // (0, 1, 0) projected onto the plane of (0, 2, 2): (0, 1/2, -1/2),
        // normalised (the normal's length does not matter).
        let mut next = one_contact([0.0, 2.0, 2.0]);
        kept.transport(&mut next);
        let t = next.contacts()[0].tangent.unwrap();
        let h = 0.5f64.sqrt();
        assert!(t[0].abs() < 1e-15 && (t[1] - h).abs() < 1e-15 && (t[2] + h).abs() < 1e-15);
        // A normal turned by more than 60 degrees from the plane the
        // tangent lay in, a normal whose square overflows, a zero normal:
        // nothing transported (the default tangent at load).
        for n in [[0.0, 1.0, 0.5], [1e200, 0.0, 0.0], [0.0; 3]] {
            let mut g = one_contact(n);
            kept.transport(&mut g);
            assert_eq!(g.contacts()[0].tangent, None, "{n:?}");
        }
    }
}
