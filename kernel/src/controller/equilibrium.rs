//! The equilibrium `G lambda = -g` (28.26) of the contact-force program,
//! solved for every g at once when a grasp is loaded: every solution is
//! `lambda = lambda_p + N y`, lambda_p the least-norm one and N an
//! orthonormal basis of N(G) (l x k, k = l - n_nu), so a cold cycle can
//! solve its program in the k coordinates y with no equality rows
//! ([`super::reduced`]).
//!
//! At load, the Householder QR (Golub and Van Loan, "Matrix
//! Computations", section 5.2) of A = (D G)^T, D scaling the moment rows
//! by the system's length factor ([`System::length_factor`], a power of 2,
//! so N(D G) = N(G) exactly): `H_{n-1} .. H_0 A = [R; 0]`, Q = `H_0 ..
//! H_{n-1}`. Then N is the last k columns of Q and, for b = -D g,
//! `lambda_p = Q [R^-T b; 0]` (D G lambda = R^T (Q^T lambda)_1..n).
//!
//! The factor is used only when G has full row rank and is well
//! conditioned: `|R|_F |R^-1|_F`, an upper bound on the 2-norm condition
//! number of D G, at most `1 / sqrt(rank_tol)` (3.2e4 at the default
//! 1e-9). Then rank(G) = n_nu by the kernel's rank rule too, N(G) has
//! dimension l - n_nu exactly, and N and lambda_p are accurate to about
//! `eps kappa` (Higham, "Accuracy and Stability of Numerical Algorithms",
//! section 19.3). Otherwise, or when k > 6 (the basis keeps at most six
//! vectors, the reflectors' room), cycles solve the printed program.

use crate::linalg::householder::{reflect_from, reflector};
use crate::linalg::real::Real;
use crate::mat::{at, put};
use crate::system::System;

/// Entries of R and of its inverse: n_nu x n_nu at most.
const SQUARE: usize = 36;
/// Rows of each of the factor's two buffers: n_nu reflectors, k <= 6
/// basis vectors.
const ROWS: usize = 6;

/// The factor of one loaded system's G (see the module documentation), in
/// rows of `LAMBDA` entries (l used).
#[derive(Debug, Clone)]
pub(crate) struct Equilibrium<const LAMBDA: usize, R: Real> {
    /// Row j: the unit Householder vector v_j (zero before entry j).
    reflectors: [[R; LAMBDA]; ROWS],
    /// Row c: column c of N, an orthonormal basis of N(G).
    basis_t: [[R; LAMBDA]; ROWS],
    /// R^-1, n_nu x n_nu row-major (upper triangular).
    rinv: [R; SQUARE],
    /// The moment rows' factor D.
    unit: R,
    /// n_nu, l and k of the factor; k = 0 when it is not usable.
    n: usize,
    l: usize,
    k: usize,
}

impl<const LAMBDA: usize, R: Real> Equilibrium<LAMBDA, R> {
    /// No factor (all zero).
    pub(crate) const fn new() -> Self {
        Self {
            reflectors: [[R::ZERO; LAMBDA]; ROWS],
            basis_t: [[R::ZERO; LAMBDA]; ROWS],
            rinv: [R::ZERO; SQUARE],
            unit: R::ZERO,
            n: 0,
            l: 0,
            k: 0,
        }
    }

    /// Forgets the factor.
    pub(crate) fn clear(&mut self) {
        self.k = 0;
    }

    /// k = dim N(G) when the factor is usable (else 0).
    pub(crate) fn k(&self) -> usize {
        self.k
    }

    /// Entry t of basis vector c (N's entry (t, c)); 0 outside the factor.
    #[inline]
    pub(crate) fn basis(&self, c: usize, t: usize) -> R {
        self.basis_t.get(c).map_or(R::ZERO, |v| at(v, t))
    }

    /// Factors G of `sys`; usable afterwards (k > 0) when G has full row
    /// rank, l > n_nu, k <= 6, l fits and the condition bound holds (see
    /// the module documentation).
    pub(crate) fn factor<const C: usize, const N: usize>(
        &mut self,
        sys: &System<C, N, R>,
        rank_tol: f64,
    ) {
        self.k = 0;
        let (n, l) = (sys.n_nu(), sys.l());
        let Some(k) = l.checked_sub(n).filter(|&k| k > 0 && k <= ROWS) else {
            return;
        };
        if n > ROWS || l > LAMBDA {
            return;
        }
        let unit = sys.length_factor();
        for (a, v) in self.reflectors.iter_mut().enumerate().take(n) {
            let f = if sys.is_moment_row(a) { unit } else { R::ONE };
            for (x, &g) in v.iter_mut().zip(sys.g.row(a)) {
                *x = g * f;
            }
        }
        let mut r = [R::ZERO; SQUARE];
        for j in 0..n {
            let Some((head, tail)) = self.reflectors.split_at_mut_checked(j + 1) else {
                return;
            };
            let Some(row) = head.last_mut() else {
                return;
            };
            let row = row.get_mut(..l).unwrap_or(&mut []);
            // Row j holds column j of A with H_0 .. H_{j-1} applied: its
            // entries before j are R's column j above the diagonal.
            for i in 0..j {
                put(&mut r, i * n + j, at(row, i));
            }
            put(&mut r, j * n + j, reflector(row, j));
            for a in tail.iter_mut().take(n - j - 1) {
                reflect_from(a.get_mut(..l).unwrap_or(&mut []), row, j);
            }
        }
        if !invert_upper(&r, n, &mut self.rinv) {
            return;
        }
        let kappa = frobenius(&r) * frobenius(&self.rinv);
        // (A NaN bound fails too.)
        let bound = kappa * R::from_f64(rank_tol.sqrt());
        if bound > R::ONE || bound.is_nan() {
            return;
        }
        // Column n + c of Q: H_0 (H_1 (.. H_{n-1} e_{n+c})).
        for (c, y) in self.basis_t.iter_mut().enumerate().take(k) {
            let y = y.get_mut(..l).unwrap_or(&mut []);
            for (t, x) in y.iter_mut().enumerate() {
                *x = if t == n + c { R::ONE } else { R::ZERO };
            }
            for v in self.reflectors.iter().take(n).enumerate().rev() {
                reflect_from(y, v.1.get(..l).unwrap_or(&[]), v.0);
            }
        }
        (self.unit, self.n, self.l, self.k) = (unit, n, l, k);
    }

    /// lambda_p, the least-norm solution of `G lambda = minus_g`, into the
    /// first l entries of `out`.
    pub(crate) fn particular<const C: usize, const N: usize>(
        &self,
        sys: &System<C, N, R>,
        minus_g: &[R],
        out: &mut [R],
    ) {
        let (n, l) = (self.n, self.l);
        let out = out.get_mut(..l).unwrap_or(&mut []);
        for x in out.iter_mut() {
            *x = R::ZERO;
        }
        let mut db = [R::ZERO; ROWS];
        for (t, x) in db.iter_mut().enumerate().take(n) {
            let f = if sys.is_moment_row(t) {
                self.unit
            } else {
                R::ONE
            };
            *x = at(minus_g, t) * f;
        }
        // z = R^-T (D b): z_i = sum_{t <= i} (R^-1)_{t i} (D b)_t.
        for (i, z) in out.iter_mut().take(n).enumerate() {
            *z = (0..=i).fold(R::ZERO, |s, t| s + at(&self.rinv, t * n + i) * at(&db, t));
        }
        for (j, v) in self.reflectors.iter().take(n).enumerate().rev() {
            reflect_from(out, v.get(..l).unwrap_or(&[]), j);
        }
    }
}

/// The inverse of the upper triangular n x n `r` (row-major) into `out`,
/// by back substitution; false when a diagonal entry is 0 or an entry of
/// the inverse is not finite.
fn invert_upper<R: Real>(r: &[R], n: usize, out: &mut [R]) -> bool {
    for x in out.iter_mut() {
        *x = R::ZERO;
    }
    for c in 0..n {
        for i in (0..=c).rev() {
            let s = (i + 1..=c).fold(R::ZERO, |s, t| s + at(r, i * n + t) * at(out, t * n + c));
            let rhs = if i == c { R::ONE } else { R::ZERO };
            let d = at(r, i * n + i);
            let x = (rhs - s) / d;
            if !x.is_finite() {
                return false;
            }
            put(out, i * n + c, x);
        }
    }
    true
}

/// The Frobenius norm of the entries of `a`.
fn frobenius<R: Real>(a: &[R]) -> R {
    a.iter().fold(R::ZERO, |s, &x| s + x * x).sqrt()
}

#[cfg(test)]
mod tests {
    extern crate std;
    use super::Equilibrium;
    use crate::system::{Matrices, System};
    use crate::{ContactModel, Settings, Space};
    use std::boxed::Box;
    use std::vec::Vec;

    /// A planar system of two HF contacts on opposite sides of a disc
    /// (G 3 x 4, full row rank) or of two contacts at the same point
    /// (rank 2).
    fn planar(same_point: bool) -> Box<System<4, 64>> {
        let g1 = [
            [1.0, 0.0, -1.0, 0.0],
            [0.0, 1.0, 0.0, -1.0],
            [0.0, 1.0, 0.0, 1.0],
        ];
        let g2 = [
            [1.0, 0.0, -1.0, 0.0],
            [0.0, 1.0, 0.0, -1.0],
            [0.0, 1.0, 0.0, -1.0],
        ];
        let g = if same_point { g2 } else { g1 };
        let rows: [&[f64]; 3] = [&g[0], &g[1], &g[2]];
        system(Space::Planar, &rows, 2)
    }

    /// The system of G (`rows`) with `n_c` HF contacts and one joint.
    fn system(space: Space, rows: &[&[f64]], n_c: usize) -> Box<System<4, 64>> {
        let ones = [1.0];
        let l = rows.first().map_or(0, |r| r.len());
        let j: Vec<&[f64]> = (0..l).map(|_| &ones[..]).collect();
        let contacts = [(ContactModel::HF, 0.5, 0.0); 4];
        let m = Matrices {
            space,
            g: rows,
            j: &j,
            contacts: &contacts[..n_c],
        };
        let mut sys = Box::new(System::new());
        sys.from_matrices(&m, &Settings::DEFAULT).unwrap();
        sys
    }

    #[test]
    fn the_basis_spans_the_null_space_and_the_particular_solution_solves() {
        let sys = planar(false);
        let mut eq = Box::new(Equilibrium::<4, f64>::new());
        eq.factor(&sys, 1e-9);
        // N(G) of g1 is spanned by (1, 0, 1, 0) / sqrt 2: k = 1.
        assert_eq!(eq.k(), 1);
        let v: std::vec::Vec<f64> = (0..4).map(|t| eq.basis(0, t)).collect();
        let h = core::f64::consts::FRAC_1_SQRT_2;
        let sign = v[0].signum();
        for (x, e) in v.iter().zip([h, 0.0, h, 0.0]) {
            assert!((x * sign - e).abs() < 1e-15, "{v:?}");
        }
        // G lambda = (0.3, -0.4, 0.2): the least-norm solution is
        // G^T (G G^T)^-1 b = (0.15, -0.1, -0.15, 0.3), orthogonal to N.
        let b = [0.3, -0.4, 0.2];
        let mut lam = [9.0; 4];
        eq.particular(&sys, &b, &mut lam);
        for (x, e) in lam.iter().zip([0.15, -0.1, -0.15, 0.3]) {
            assert!((x - e).abs() < 1e-15, "{lam:?}");
        }
    }

    #[test]
    fn a_rank_deficient_g_gives_no_factor() {
        let sys = planar(true);
        let mut eq = Box::new(Equilibrium::<4, f64>::new());
        eq.factor(&sys, 1e-9);
        assert_eq!(eq.k(), 0);
        // Nor does a system whose l does not fit the rows.
        let mut small = Box::new(Equilibrium::<3, f64>::new());
        small.factor(&planar(false), 1e-9);
        assert_eq!(small.k(), 0);
        // A factor forgotten is not usable.
        eq.factor(&planar(false), 1e-9);
        assert_eq!(eq.k(), 1);
        eq.clear();
        assert_eq!(eq.k(), 0);
    }

    /// A random 6 x 9 G (three HF contacts' worth): N is orthonormal with
    /// G N = 0, and lambda_p solves G lambda = b and is orthogonal to N
    /// (the least-norm solution), each to 1e-14 (entries of order 1).
    #[test]
    fn a_random_g_has_an_orthonormal_null_basis_and_the_least_norm_solution() {
        let mut seed = 12345u64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let g: Vec<Vec<f64>> = (0..6).map(|_| (0..9).map(|_| rnd()).collect()).collect();
        let rows: Vec<&[f64]> = g.iter().map(|r| &r[..]).collect();
        let sys = system(Space::Spatial, &rows, 3);
        let mut eq = Box::new(Equilibrium::<16, f64>::new());
        eq.factor(&sys, 1e-9);
        assert_eq!(eq.k(), 3);
        let dot = |a: &dyn Fn(usize) -> f64, b: &dyn Fn(usize) -> f64| -> f64 {
            (0..9).map(|t| a(t) * b(t)).sum()
        };
        for a in 0..3 {
            for b in 0..3 {
                let d = dot(&|t| eq.basis(a, t), &|t| eq.basis(b, t));
                let want = if a == b { 1.0 } else { 0.0 };
                assert!((d - want).abs() < 1e-14, "N^T N ({a}, {b}) = {d}");
            }
            for (r, row) in g.iter().enumerate() {
                let d = dot(&|t| row[t], &|t| eq.basis(a, t));
                assert!(d.abs() < 1e-14, "(G N) ({r}, {a}) = {d}");
            }
        }
        let b = [0.1, 0.2, 0.3, -0.1, 0.05, 0.0];
        let mut lam = [0.0; 9];
        eq.particular(&sys, &b, &mut lam);
        for (r, row) in g.iter().enumerate() {
            let d = dot(&|t| row[t], &|t| lam[t]);
            assert!(
                (d - b[r]).abs() < 1e-14,
                "(G lambda_p - b)_{r} = {}",
                d - b[r]
            );
        }
        for a in 0..3 {
            let d = dot(&|t| lam[t], &|t| eq.basis(a, t));
            assert!(d.abs() < 1e-14, "lambda_p . N_{a} = {d}");
        }
    }
}
