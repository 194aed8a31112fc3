//! The ranks, null spaces, classes and properties of a grasping system
//! (section 28.4, Definitions 1–5, Tables 28.4 and 28.5).

use super::units::{at_or_1, equilibrate, equilibrate_rows_then_cols, unscale_basis};
use super::{
    Classes, Nullities, Properties, Ranks, SubspaceWorkspace, Subspaces, check_system, fill_col,
    fill_row, required_entries,
};
use crate::error::{Error, Item};
use crate::mat::{Mat, dot};
use crate::settings::Settings;
use crate::svd::{Factors, Svd, SvdWorkspace};
use crate::system::System;

/// Writes, from a decomposition of `A` (m x n) held in `svd`, orthonormal
/// bases of N(A) (n x (n - rank), the trailing columns of V) into `null_a`
/// and of N(A^T) (m x (m - rank), the complement of the left singular
/// vectors) into `null_at`, using `scratch` for the rows of the latter.
fn both_null_spaces<const W: usize>(
    svd: &SvdWorkspace<W>,
    null_a: &mut Mat<W>,
    null_at: &mut Mat<W>,
    scratch: &mut Mat<W>,
) -> Result<(), Error> {
    svd.null_space_into(null_a)?;
    svd.left_null_rows_into(scratch)?;
    scratch.transpose_into(null_at)
}

/// Ranks, null spaces, classes and properties of `sys` (section 28.4).
///
/// Four one-sided Jacobi decompositions, each of whichever orientation has
/// fewer columns (a sweep costs about cols^2 rows), all with the one rank
/// rule of [`crate::svd`], `sigma > settings.rank_tol * max(1, sigma_max)`:
///
/// 1. G or G^T (fewer columns; G^T when n_nu <= l): rank(G), with
///    sigma_max = sigma_max(G). N(G) and N(G^T) both come from this one
///    decomposition: one is the trailing columns of V, the other the
///    orthogonal complement of the left singular vectors with
///    `sigma > tol` (they span R(G) or R(G^T)), completed by Gram–Schmidt
///    ([`SvdWorkspace`]'s `left_null_rows_into`).
/// 2. J or J^T likewise (J when n_q <= l): rank(J) with sigma_max(J), N(J)
///    and N(J^T).
/// 3. GJ or (GJ)^T, singular values only (no V): rank(GJ) with
///    sigma_max(GJ).
/// 4. N(G) ∩ N(J^T) = N_G null(J^T N_G), N_G the orthonormal basis of N(G)
///    from step 1 (k = dim N(G) columns): the n_q x k matrix J^T N_G (or its
///    transpose, fewer columns) is decomposed, and its singular values count
///    with **sigma_max = sigma_max(J)**, the scale of J^T of which it is the
///    restriction to N(G) (sigma_max(J^T N_G) <= sigma_max(J) because N_G
///    has orthonormal columns). The stacked [G; J^T] has the same null
///    space; its sigma_max lies between max(sigma_max(G), sigma_max(J)) and
///    their root sum of squares.
///
/// # Units
///
/// The rank rule compares singular values, and G and J mix lengths with
/// pure numbers (moment rows, revolute against prismatic joints), so the
/// same grasp written in micrometres or in megametres would have its ranks
/// decided on differently conditioned matrices. The decompositions above are
/// therefore of the system with its lengths measured in units of its
/// characteristic length L ([`System::characteristic_length`], as the
/// chapter takes non-dimensional values with "l4 the unit length"): with the
/// exact power of 2 f of [`System::length_factor`], the moment rows of G are
/// multiplied by f, the torsion components of SF contacts by 1 / f, the
/// prismatic joints by 1 / f and J by f. This is a change of units, so the
/// ranks, the null spaces and the classes of the exact system are unchanged;
/// the bases are mapped back to the system's units and orthonormalised
/// again. When L lies in [2^-4, 2^4) (every chapter example), f = 1 and
/// nothing is scaled. A system from explicit matrices has L = 1.
///
/// Nullities follow from the ranks (n_q - rank(J), n_nu - rank(G),
/// l - rank(G), l - rank(J), k - rank(J^T N_G)), so rank + nullity always
/// adds up and every basis has exactly that many columns. Errors: a bad
/// setting, a G or J of the wrong shape or not finite, or `W` too small
/// ([`Error::Capacity`] with `needed` = [`required_entries`]).
pub fn analyze<const C: usize, const N: usize, const W: usize>(
    sys: &System<C, N>,
    settings: &Settings,
    ws: &mut SubspaceWorkspace<W>,
) -> Result<Subspaces, Error> {
    settings.validate()?;
    check_system(sys)?;
    let (n_nu, l, n_q) = (sys.n_nu(), sys.l(), sys.n_q());
    let needed = required_entries(n_nu, l, n_q);
    if needed > W {
        return Err(Error::Capacity {
            item: Item::MatrixEntries,
            needed,
            capacity: W,
        });
    }
    let (g, j) = (&sys.g, &sys.j);
    let f = equilibrate(sys, &mut ws.scale)?;
    let scaled = f != 1.0;
    let sc = ws.scale.row(0);
    // The factors of the equilibrated G' = R G D and J' = D J Q (1 when
    // nothing is scaled: then every product below is exact).
    let rg = |a: usize| at_or_1(sc, a);
    let dl = |k: usize| at_or_1(sc, n_nu + k);
    let dq = |q: usize| at_or_1(sc, n_nu + l + q);
    // J' = f D J Q: the factor f (a power of 2) makes its translational
    // entries dimensionless too, so that the rank rule's max(1, sigma_max)
    // sees J' at its true size.
    let dj = |k: usize| f * at_or_1(sc, n_nu + k);
    let mut sweeps = 0;
    let mut converged = true;
    let mut note = |s: &Svd| {
        sweeps = sweeps.max(s.sweeps);
        converged &= s.converged;
    };

    // 1. G: rank(G), N(G) (Definition 3) and N(G^T) (Definition 2).
    let sg = if n_nu <= l {
        // G^T (l x n_nu): V gives N(G^T), U's complement N(G).
        let s = ws.svd.compute_columns(l, n_nu, 'G', settings, |a, c| {
            for (k, x) in c.iter_mut().enumerate() {
                *x = rg(a) * g.get(a, k) * dl(k);
            }
        })?;
        both_null_spaces(&ws.svd, &mut ws.null_gt, &mut ws.null_g, &mut ws.scratch)?;
        s
    } else {
        let s = ws.svd.compute_columns(n_nu, l, 'G', settings, |k, c| {
            for (a, x) in c.iter_mut().enumerate() {
                *x = rg(a) * g.get(a, k) * dl(k);
            }
        })?;
        both_null_spaces(&ws.svd, &mut ws.null_g, &mut ws.null_gt, &mut ws.scratch)?;
        s
    };
    note(&sg);
    let rank_g = sg.rank;

    // 2. J: rank(J), N(J) (Definition 1) and N(J^T) (Definition 4).
    let sj = if n_q <= l {
        let s = ws.svd.compute_columns(l, n_q, 'J', settings, |q, c| {
            for (i, x) in c.iter_mut().enumerate() {
                *x = dj(i) * j.get(i, q) * dq(q);
            }
        })?;
        both_null_spaces(&ws.svd, &mut ws.null_j, &mut ws.null_jt, &mut ws.scratch)?;
        s
    } else {
        // J^T (n_q x l): V gives N(J^T), U's complement N(J).
        let s = ws.svd.compute_columns(n_q, l, 'J', settings, |i, c| {
            for (q, x) in c.iter_mut().enumerate() {
                *x = dj(i) * j.get(i, q) * dq(q);
            }
        })?;
        both_null_spaces(&ws.svd, &mut ws.null_jt, &mut ws.null_j, &mut ws.scratch)?;
        s
    };
    note(&sj);
    let rank_j = sj.rank;

    // 3. GJ: rank(GJ) (Table 28.5), singular values only. The product is
    // formed once in the scratch buffer (row-major, contiguous updates).
    // With SF contacts GJ is not a change of units of anything (its moment
    // rows mix torsion terms of order 1 with terms of order L^2), so when
    // lengths are rescaled its rows and then its columns are equilibrated
    // by powers of 2 instead (rank-preserving, and finite for any L).
    g.mul_into(j, &mut ws.scratch)?;
    if scaled {
        equilibrate_rows_then_cols(&mut ws.scratch);
    }
    let gj = &ws.scratch;
    let sgj = if n_q <= n_nu {
        ws.svd
            .decompose(n_nu, n_q, 'G', settings, Factors::WITHOUT_V, |k, c| {
                fill_col(gj, k, c)
            })?
    } else {
        ws.svd
            .decompose(n_q, n_nu, 'G', settings, Factors::WITHOUT_V, |a, c| {
                fill_row(gj, a, c)
            })?
    };
    note(&sgj);
    let rank_gj = sgj.rank;

    // 4. N(G') ∩ N(J'^T) (Definition 5) = N_G' null(J'^T N_G'), in the
    // equilibrated contact components.
    let k = ws.null_g.cols();
    let by_j = Factors {
        v: true,
        sigma_floor: sj.sigma_max,
    };
    let null_g = &ws.null_g;
    let g_jt = if k <= n_q {
        // J'^T N_G' (n_q x k): the trailing columns of V (k x k) give its
        // null space y, and N_G' y the intersection.
        // Column c of J'^T N_G' is sum_i N_G'[i, c] (row i of J').
        let s = ws.svd.decompose(n_q, k, 'J', settings, by_j, |c, col| {
            for i in 0..l {
                let w = null_g.get(i, c) * dj(i);
                for (q, (x, &v)) in col.iter_mut().zip(j.row(i)).enumerate() {
                    *x += w * v * dq(q);
                }
            }
        })?;
        note(&s);
        let kk = s.nullity();
        ws.null_g_jt.reshape(l, kk)?;
        let first = k - kk;
        for i in 0..l {
            let row = null_g.row(i);
            for (c, x) in ws.null_g_jt.row_mut(i).iter_mut().enumerate() {
                *x = dot(row, ws.svd.v_col(first + c));
            }
        }
        kk
    } else {
        // (J'^T N_G')^T = N_G'^T J' (k x n_q, fewer columns): the complement
        // of its left singular vectors in R^k is the null space of J'^T N_G'.
        let s = ws.svd.decompose(
            k,
            n_q,
            'J',
            settings,
            Factors { v: false, ..by_j },
            // Column q of N_G'^T J' is sum_i J'[i, q] (row i of N_G').
            |q, col| {
                for i in 0..l {
                    let w = dj(i) * j.get(i, q) * dq(q);
                    for (x, &v) in col.iter_mut().zip(null_g.row(i)) {
                        *x += w * v;
                    }
                }
            },
        )?;
        note(&s);
        let kk = ws.svd.left_null_rows_into(&mut ws.scratch)?;
        ws.null_g_jt.reshape(l, kk)?;
        for i in 0..l {
            let row = null_g.row(i);
            for (c, x) in ws.null_g_jt.row_mut(i).iter_mut().enumerate() {
                *x = dot(row, ws.scratch.row(c));
            }
        }
        kk
    };

    // Back to the system's coordinates: N(G) = D N(G'), N(G^T) = R N(G'^T),
    // N(J) = Q N(J'), N(J^T) = D N(J'^T), and the intersection is D times
    // the equilibrated one.
    if scaled {
        unscale_basis(&mut ws.null_g, dl, &mut ws.scratch)?;
        unscale_basis(&mut ws.null_jt, dl, &mut ws.scratch)?;
        unscale_basis(&mut ws.null_g_jt, dl, &mut ws.scratch)?;
        unscale_basis(&mut ws.null_gt, rg, &mut ws.scratch)?;
        unscale_basis(&mut ws.null_j, dq, &mut ws.scratch)?;
    }

    let nullity = Nullities {
        j: n_q.saturating_sub(rank_j),
        gt: n_nu.saturating_sub(rank_g),
        g: l.saturating_sub(rank_g),
        jt: l.saturating_sub(rank_j),
        g_jt,
    };
    Ok(Subspaces {
        n_nu,
        l,
        n_q,
        rank: Ranks {
            g: rank_g,
            j: rank_j,
            gj: rank_gj,
        },
        nullity,
        classes: Classes {
            redundant: nullity.j > 0,
            indeterminate: nullity.gt > 0,
            graspable: nullity.g > 0,
            defective: nullity.jt > 0,
            hyperstatic: nullity.g_jt > 0,
        },
        properties: Properties {
            all_wrenches_possible: rank_g == n_nu,
            control_all_wrenches: rank_g == n_nu && rank_gj == n_nu,
            control_internal_forces: nullity.g_jt == 0,
        },
        sweeps,
        converged,
    })
}
