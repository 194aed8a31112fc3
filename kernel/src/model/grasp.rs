//! A grasping system from geometry: contacts and joints, the partial and
//! complete grasp matrices G~_i, G~ (28.6, 28.14), the partial and complete
//! hand Jacobians J~_i, J~ (28.11, 28.14), and, after selection, G and J
//! (28.18) in a [`System`].

use heapless::Vec;
use nalgebra::{Matrix3, Vector3};

use crate::config::Settings;
use crate::contact::{Contact, check_friction};
use crate::error::{Error, Field, Item, Place};
use crate::frame::{Frame, Space, check_finite, check_unit, contact_frame};
use crate::hand::{Joint, JointKind};
use crate::linalg::real::Real;
use crate::mat::Mat;
use crate::system::System;

/// A grasp of at most `C` contacts (C <= 64) by a hand of at most `Q` joints,
/// in the scalar `R` (`f64` unless chosen).
#[derive(Debug, PartialEq)]
pub struct Grasp<const C: usize, const Q: usize, R: Real = f64> {
    /// Spatial or planar.
    pub space: Space,
    /// Origin p of the object frame {B}, in {N}.
    pub object_origin: [R; 3],
    contacts: Vec<Contact<R>, C>,
    joints: Vec<Joint<R>, Q>,
}

impl<const C: usize, const Q: usize, R: Real> Clone for Grasp<C, Q, R> {
    fn clone(&self) -> Self {
        let mut g = Self::new(self.space);
        g.clone_from(self);
        g
    }

    /// In place, element by element: the derived form would build the whole
    /// grasp as a stack temporary first (a controller's `load` copies the
    /// grasp it is given into the solver's workspace this way).
    fn clone_from(&mut self, source: &Self) {
        self.space = source.space;
        self.object_origin = source.object_origin;
        self.contacts.clear();
        self.joints.clear();
        // Same capacities: no push can fail.
        for c in &source.contacts {
            let _ = self.contacts.push(*c);
        }
        for j in &source.joints {
            let _ = self.joints.push(*j);
        }
    }
}

impl<const C: usize, const Q: usize, R: Real> Grasp<C, Q, R> {
    /// An empty grasp with the object origin at the origin of {N}.
    pub const fn new(space: Space) -> Self {
        const { assert!(C <= 64, "joint contact masks hold 64 contacts") };
        Self {
            space,
            object_origin: [R::ZERO; 3],
            contacts: Vec::new(),
            joints: Vec::new(),
        }
    }

    /// Adds a contact; over capacity is [`Error::Capacity`].
    ///
    /// The contact is checked first, with the default tolerances of the
    /// scalar ([`Real::CONFIG`]: [`Settings::DEFAULT`] for `f64`; finite
    /// point, unit normal and tangent, tangent orthogonal to the normal, in
    /// the plane for a planar grasp, friction coefficients of its model): a bad contact is refused here, naming it,
    /// not later by [`Grasp::system_into`] (which checks again with the
    /// configured tolerances).
    pub fn push_contact(&mut self, c: Contact<R>) -> Result<(), Error> {
        let (i, d) = (self.contacts.len(), &R::CONFIG.tolerances);
        self.check_point(i, &c, d)?;
        contact_frame(i, self.space, &c.normal, c.tangent.as_ref(), d)?;
        check_friction(i, c.model, c.mu, c.torsion, self.space)?;
        self.contacts.push(c).map_err(|_| Error::Capacity {
            item: Item::Contacts,
            needed: C + 1,
            capacity: C,
        })
    }

    /// Adds a joint; over capacity is [`Error::Capacity`].
    pub fn push_joint(&mut self, j: Joint<R>) -> Result<(), Error> {
        self.joints.push(j).map_err(|_| Error::Capacity {
            item: Item::Joints,
            needed: Q + 1,
            capacity: Q,
        })
    }

    /// This grasp in the scalar `S`: every coordinate, direction and
    /// coefficient rounded to nearest (exact for the same scalar or `f32`
    /// into `f64`), checked again as [`Grasp::push_contact`] checks.
    pub fn convert<S: Real>(&self) -> Result<Grasp<C, Q, S>, Error> {
        let v = |a: [R; 3]| a.map(|x| S::from_f64(x.to_f64()));
        let mut out = Grasp::<C, Q, S>::new(self.space);
        out.object_origin = v(self.object_origin);
        for c in &self.contacts {
            let mut k = Contact::new(v(c.point), v(c.normal), c.model);
            k.tangent = c.tangent.map(v);
            k.mu = S::from_f64(c.mu.to_f64());
            k.torsion = S::from_f64(c.torsion.to_f64());
            out.push_contact(k)?;
        }
        for j in &self.joints {
            out.push_joint(Joint {
                kind: j.kind,
                origin: v(j.origin),
                axis: v(j.axis),
                contacts: j.contacts,
                locked: j.locked,
            })?;
        }
        Ok(out)
    }

    /// The contacts, in order.
    pub fn contacts(&self) -> &[Contact<R>] {
        &self.contacts
    }

    /// The contacts, mutable (for sweeps); re-validated on every use.
    pub fn contacts_mut(&mut self) -> &mut [Contact<R>] {
        &mut self.contacts
    }

    /// The joints, in order.
    pub fn joints(&self) -> &[Joint<R>] {
        &self.joints
    }

    /// The joints, mutable.
    pub fn joints_mut(&mut self) -> &mut [Joint<R>] {
        &mut self.joints
    }

    /// Number of unlocked joints n_q (the columns of J).
    pub fn n_q(&self) -> usize {
        self.joints.iter().filter(|j| !j.locked).count()
    }

    /// l = sum of l_i over the contacts (28.16).
    pub fn l(&self) -> usize {
        self.contacts.iter().map(|c| c.model.len(self.space)).sum()
    }

    /// Checks contact `i`'s point: finite, within the magnitude limit, in the
    /// plane for a planar grasp (its frame and friction are checked by
    /// `contact_frame` and `check_friction`).
    fn check_point(&self, i: usize, c: &Contact<R>, settings: &Settings) -> Result<(), Error> {
        let place = Place::Contact(i);
        check_coordinates(&c.point, place, Field::Point, settings)?;
        if self.space == Space::Planar && c.point[2] != R::ZERO {
            return Err(Error::NotInPlane {
                place,
                field: Field::Point,
            });
        }
        Ok(())
    }

    /// Validates every input and returns the contact frames R_i.
    pub fn frames(&self, settings: &Settings) -> Result<Vec<Frame<R>, C>, Error> {
        settings.validate()?;
        if self.contacts.is_empty() {
            return Err(Error::EmptyGrasp);
        }
        check_coordinates(
            &self.object_origin,
            Place::Object,
            Field::ObjectOrigin,
            settings,
        )?;
        if self.space == Space::Planar && self.object_origin[2] != R::ZERO {
            return Err(Error::NotInPlane {
                place: Place::Object,
                field: Field::ObjectOrigin,
            });
        }
        let mut frames = Vec::new();
        for (i, c) in self.contacts.iter().enumerate() {
            self.check_point(i, c, settings)?;
            let f = contact_frame(i, self.space, &c.normal, c.tangent.as_ref(), settings)?;
            check_friction(i, c.model, c.mu, c.torsion, self.space)?;
            // Cannot fail: frames has capacity C and there are at most C contacts.
            let _ = frames.push(f);
        }
        let n_c = self.contacts.len();
        for (j, joint) in self.joints.iter().enumerate() {
            let place = Place::Joint(j);
            check_coordinates(&joint.origin, place, Field::Origin, settings)?;
            let z = check_unit(&joint.axis, place, Field::Axis, settings)?;
            // A locked joint contributes no column, so its axis need not be planar
            // (Example 1, Part 3 locks the two out-of-plane joints 3 and 4).
            if self.space == Space::Planar && !joint.locked {
                let in_plane = match joint.kind {
                    JointKind::Revolute => {
                        z.x == R::ZERO && z.y == R::ZERO && joint.origin[2] == R::ZERO
                    }
                    JointKind::Prismatic => z.z == R::ZERO,
                };
                if !in_plane {
                    return Err(Error::NotInPlane {
                        place,
                        field: Field::Axis,
                    });
                }
            }
            if n_c < 64 && joint.contacts >> n_c != 0 {
                let contact = (joint.contacts >> n_c).trailing_zeros() as usize + n_c;
                return Err(Error::MissingContact { joint: j, contact });
            }
        }
        Ok(frames)
    }

    /// Rows of the transposed partial grasp matrix G~_i^T = R̄_i^T P_i^T
    /// (28.5–28.6) for contact `i` with frame `f`: the contact-frame twist of
    /// the object point at c_i is `rows * nu`. Spatial: 6 x 6, rows
    /// (n, t, o, rot n, rot t, rot o). Planar: 3 x 3 in the top-left corner,
    /// rows (n, t, rot z), columns (vx, vy, wz).
    pub fn partial_grasp_matrix_t(&self, c: &Contact<R>, f: &Frame<R>) -> [[R; 6]; 6] {
        let (z, one) = (R::ZERO, R::ONE);
        let r = Vector3::new(
            c.point[0] - self.object_origin[0],
            c.point[1] - self.object_origin[1],
            c.point[2] - self.object_origin[2],
        );
        let mut out = [[z; 6]; 6];
        match self.space {
            Space::Spatial => {
                for (k, (top, bottom)) in frame_rows(&f.r).enumerate() {
                    let rk = r.cross(&top);
                    if let Some(row) = out.get_mut(k) {
                        *row = [top.x, top.y, top.z, rk.x, rk.y, rk.z];
                    }
                    if let Some(row) = out.get_mut(k + 3) {
                        *row = [z, z, z, bottom.x, bottom.y, bottom.z];
                    }
                }
            }
            Space::Planar => {
                let mut axes = frame_rows(&f.r);
                for row in out.iter_mut().take(2) {
                    if let Some((a, _)) = axes.next() {
                        let rk = r.cross(&a);
                        *row = [a.x, a.y, rk.z, z, z, z];
                    }
                }
                out[2] = [z, z, one, z, z, z];
            }
        }
        out
    }

    /// Column of the partial hand Jacobian J~_i = R̄_i^T Z_i (28.11) for joint
    /// `joint` at contact `i`: zero when the joint does not move the contact.
    /// Spatial: 6 rows (n, t, o, rot n, rot t, rot o); planar: 3 rows (n, t, rot z).
    pub fn partial_hand_jacobian_col(
        &self,
        i: usize,
        c: &Contact<R>,
        f: &Frame<R>,
        joint: &Joint<R>,
    ) -> [R; 6] {
        let mut out = [R::ZERO; 6];
        if !joint.moves(i) {
            return out;
        }
        let p = Vector3::new(c.point[0], c.point[1], c.point[2]);
        let (d, l) = joint.twist_at(&p);
        match self.space {
            Space::Spatial => {
                for (k, (axis, _)) in frame_rows(&f.r).enumerate() {
                    if let Some(x) = out.get_mut(k) {
                        *x = axis.dot(&d);
                    }
                    if let Some(x) = out.get_mut(k + 3) {
                        *x = axis.dot(&l);
                    }
                }
            }
            Space::Planar => {
                let mut axes = frame_rows(&f.r);
                for x in out.iter_mut().take(2) {
                    if let Some((a, _)) = axes.next() {
                        *x = a.dot(&d);
                    }
                }
                out[2] = l.z;
            }
        }
        out
    }

    /// Block size of the complete matrices: 6 spatial, 3 planar.
    fn block(&self) -> usize {
        self.space.n_nu()
    }

    /// The complete transposed grasp matrix G~^T (6 n_c x 6, or 3 n_c x 3), (28.14).
    pub fn complete_grasp_matrix_t<const N: usize>(
        &self,
        settings: &Settings,
        out: &mut Mat<N, R>,
    ) -> Result<(), Error> {
        let frames = self.frames(settings)?;
        let b = self.block();
        out.reshape(b * self.contacts.len(), b)?;
        for (i, (c, f)) in self.contacts.iter().zip(frames.iter()).enumerate() {
            let g = self.partial_grasp_matrix_t(c, f);
            for (k, row) in g.iter().take(b).enumerate() {
                if let Some(dst) = out.row_mut(b * i + k).get_mut(..b)
                    && let Some(src) = row.get(..b)
                {
                    crate::mat::copy_into(dst, src);
                }
            }
        }
        Ok(())
    }

    /// The complete hand Jacobian J~ (6 n_c x n_q, or 3 n_c x n_q), (28.14);
    /// locked joints drop their column.
    pub fn complete_hand_jacobian<const N: usize>(
        &self,
        settings: &Settings,
        out: &mut Mat<N, R>,
    ) -> Result<(), Error> {
        let frames = self.frames(settings)?;
        let b = self.block();
        out.reshape(b * self.contacts.len(), self.n_q())?;
        for (q, joint) in self.joints.iter().filter(|j| !j.locked).enumerate() {
            for (i, (c, f)) in self.contacts.iter().zip(frames.iter()).enumerate() {
                let col = self.partial_hand_jacobian_col(i, c, f, joint);
                for (k, &v) in col.iter().take(b).enumerate() {
                    out.set(b * i + k, q, v);
                }
            }
        }
        Ok(())
    }

    /// Selects the transmitted rows (28.15–28.18) into `sys`: G = (H G~^T)^T
    /// and J = H J~, with each contact's model, mu and torsion.
    pub fn system_into<const SC: usize, const N: usize>(
        &self,
        settings: &Settings,
        sys: &mut System<SC, N, R>,
    ) -> Result<(), Error> {
        let frames = self.frames(settings)?;
        let n_nu = self.space.n_nu();
        let l = self.l();
        let n_q = self.n_q();
        sys.begin(self.space, l, n_q)?;
        for (i, (c, f)) in self.contacts.iter().zip(frames.iter()).enumerate() {
            let g = self.partial_grasp_matrix_t(c, f);
            let offset = sys.push_contact(c.model, c.mu, c.torsion, f.tangent_defaulted)?;
            for (k, &sel) in c.model.selected(self.space).iter().enumerate() {
                if let Some(row) = g.get(sel) {
                    for (a, &v) in row.iter().take(n_nu).enumerate() {
                        sys.g.set(a, offset + k, v);
                    }
                }
            }
            for (q, joint) in self.joints.iter().filter(|j| !j.locked).enumerate() {
                let col = self.partial_hand_jacobian_col(i, c, f, joint);
                for (k, &sel) in c.model.selected(self.space).iter().enumerate() {
                    sys.j
                        .set(offset + k, q, col.get(sel).copied().unwrap_or(R::ZERO));
                }
            }
        }
        sys.set_units(
            self.characteristic_length(),
            self.joints
                .iter()
                .filter(|j| !j.locked)
                .map(|j| j.kind == JointKind::Prismatic),
        )
    }

    /// The largest distance of a contact point or a revolute joint's origin
    /// from the object origin: the unit in which the subspace analysis
    /// measures lengths (see [`System::characteristic_length`]).
    pub fn characteristic_length(&self) -> R {
        let o = self.object_origin;
        // Scaled by the largest component, so lengths near 1e-200 or 1e200
        // do not underflow or overflow in the squares.
        let dist = |p: &[R; 3]| {
            let d = [p[0] - o[0], p[1] - o[1], p[2] - o[2]];
            let m = d.iter().fold(R::ZERO, |a, x| a.max(x.abs()));
            if m > R::ZERO && m.is_finite() {
                let [x, y, z] = d.map(|v| v / m);
                m * (x * x + y * y + z * z).sqrt()
            } else {
                m
            }
        };
        let contacts = self.contacts.iter().map(|c| dist(&c.point));
        let joints = self
            .joints
            .iter()
            .filter(|j| !j.locked && j.kind == JointKind::Revolute)
            .map(|j| dist(&j.origin));
        let l = contacts.chain(joints).fold(R::ZERO, R::max);
        if l > R::ZERO && l.is_finite() {
            l
        } else {
            R::ONE
        }
    }
}

/// Checks a position is finite and within `settings.max_magnitude`.
fn check_coordinates<R: Real>(
    v: &[R; 3],
    place: Place,
    field: Field,
    settings: &Settings,
) -> Result<(), Error> {
    check_finite(v, place, field)?;
    let limit = R::from_f64(settings.max_magnitude);
    if v.iter().any(|x| x.abs() > limit) {
        return Err(Error::TooLarge {
            place,
            field,
            limit: settings.max_magnitude,
        });
    }
    Ok(())
}

/// Iterates the three columns of R as (column, column) pairs (the second copy
/// is the rotational block of R̄ = blockdiag(R, R)).
/// Built entry by entry: nalgebra's column views keep slicing asserts that
/// survive optimisation in some builds (a C library, opt-level "s").
fn frame_rows<R: Real>(r: &Matrix3<R>) -> impl Iterator<Item = (Vector3<R>, Vector3<R>)> + '_ {
    // The storage is column-major: its three arrays are the columns.
    r.data.0.iter().map(|&[x, y, z]| {
        let c = Vector3::new(x, y, z);
        (c, c)
    })
}
