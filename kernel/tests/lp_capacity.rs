//! The LP capacity checks of LP1, LP2 and LP3 (row 7 of the robustness
//! table, on small grasps so the form and force mutation slices can run it):
//! a workspace exactly big enough solves; one too small gives
//! `Error::Capacity` naming the item, the LP's *whole* size (the early check,
//! before anything is written; the simplex itself would stop at the first
//! row that does not fit) and what fits. An LP of n variables and m rows
//! needs `n + m` lines and `n m` entries of a `SimplexWorkspace<T, L>` for
//! its tableau, with fewer the capacity reported is `min(L - n, T / n)`
//! rows; and its stored rows after the tableau (per row 1 entry and 2 per
//! non-zero when its non-zeros are fewer than n / 2, else 1 + n), checked
//! row by row as the rows are written: the first row that does not fit is
//! reported, the rows before it as what fits.
//!
//! And the rank of G_n at lengths far from 1, where the moment rows are
//! measured in units of the characteristic length.
#![allow(clippy::unwrap_used, clippy::indexing_slicing)]

mod common;

use grasp_kernel::closure::{ClosureWorkspace, Lp1Variant, form_closure, normal_rank};
use grasp_kernel::cone::ConeSettings;
use grasp_kernel::error::Item;
use grasp_kernel::force::{self, ForceWorkspace};
use grasp_kernel::svd::SvdWorkspace;
use grasp_kernel::{Contact, ContactModel, Error, Grasp, Settings, SimplexSettings, Space, System};

type Sys = System<4, 64>;
const LP: SimplexSettings = SimplexSettings::DEFAULT;

fn cap(item: Item, needed: usize, capacity: usize) -> Error {
    Error::Capacity {
        item,
        needed,
        capacity,
    }
}

fn near(x: Option<f64>, want: f64) -> bool {
    x.is_some_and(|x| (x - want).abs() <= 1e-9)
}

// ------------------------------------------------------------------- LP1

/// Four frictionless planar contacts, points scaled by `s`: left (-s, 0)
/// and right (s, s) pushing along x, bottom (0, -s) and top (s, s) along
/// y. Wrenches (fx, fy, mz): (1, 0, 0), (-1, 0, s), (0, 1, 0), (0, -1, -s):
/// rank 3 for every s > 0; G_n lambda = 0 gives lambda = (a, a, a, a), so
/// LP1's d* = 1 (1^T lambda = 4 a <= 4).
fn square(s: f64) -> Sys {
    let mut g = Grasp::<4, 1>::new(Space::Planar);
    for (p, n) in [
        ([-s, 0.0], [1.0, 0.0]),
        ([s, s], [-1.0, 0.0]),
        ([0.0, -s], [0.0, 1.0]),
        ([s, s], [0.0, -1.0]),
    ] {
        let c = Contact::new([p[0], p[1], 0.0], [n[0], n[1], 0.0], ContactModel::PwoF);
        g.push_contact(c).unwrap();
    }
    let mut sys = Sys::new();
    g.system_into(&Settings::DEFAULT, &mut sys).unwrap();
    sys
}

fn lp1<const T: usize, const L: usize, const S: usize>(
    rows: Option<&[usize]>,
    variant: Lp1Variant,
) -> Result<(bool, Option<f64>), Error> {
    let sys = square(1.0);
    let mut ws = Box::new(ClosureWorkspace::<T, L, S>::new());
    let r = form_closure(&sys, rows, variant, &Settings::DEFAULT, &LP, &mut ws)?;
    Ok((r.closed, r.d))
}

#[test]
fn lp1_standard_needs_n_c_plus_1_variables_and_k_plus_1_rows() {
    let std = Lp1Variant::Standard;
    // n_c = 4, k = 3: 5 variables, 4 rows: 9 lines, 20 tableau entries;
    // stored, the rows of G_n (two non-zeros each, the sum 0: 1 + 4
    // entries) and the budget row (five: 1 + 5): 41 entries.
    let (closed, d) = lp1::<41, 9, 12>(None, std).unwrap();
    assert!(closed && near(d, 1.0), "{d:?}");
    // 40: the budget row's copy does not fit, the three before it do.
    assert_eq!(lp1::<40, 9, 12>(None, std), Err(cap(Item::LpRows, 4, 3)));
    // 6 lines: 6 - 5 = 1 row fits.
    assert_eq!(lp1::<1000, 6, 12>(None, std), Err(cap(Item::LpRows, 4, 1)));
    // 12 entries: 12 / 5 = 2 rows fit.
    assert_eq!(lp1::<12, 1000, 12>(None, std), Err(cap(Item::LpRows, 4, 2)));
    // 4 lines: the 5 variables do not fit.
    assert_eq!(
        lp1::<1000, 4, 12>(None, std),
        Err(cap(Item::LpColumns, 5, 4))
    );
    // The signed variant has the same shape.
    let signed = Lp1Variant::Signed { big: 10.0 };
    let (closed, d) = lp1::<41, 9, 12>(None, signed).unwrap();
    assert!(closed && near(d, 1.0), "{d:?}");
    assert_eq!(
        lp1::<1000, 6, 12>(None, signed),
        Err(cap(Item::LpRows, 4, 1))
    );
    // Partial form closure on (fx, fy): k = 2, 3 rows: 8 lines, 15 + 5 +
    // 5 + 6 = 31 entries.
    let (closed, d) = lp1::<31, 8, 12>(Some(&[0, 1]), std).unwrap();
    assert!(closed && near(d, 1.0), "{d:?}");
    assert_eq!(
        lp1::<30, 8, 12>(Some(&[0, 1]), std),
        Err(cap(Item::LpRows, 3, 2))
    );
    assert_eq!(
        lp1::<1000, 7, 12>(Some(&[0, 1]), std),
        Err(cap(Item::LpRows, 3, 2))
    );
}

#[test]
fn lp1_binary_needs_n_c_variables_and_k_rows() {
    let bin = Lp1Variant::Binary;
    // 4 variables (lambda), 3 rows (G_n lambda = 0): 7 lines, 12 tableau
    // entries; the rows stored dense (two non-zeros are not fewer than 4 /
    // 2): 3 x (1 + 4), 27 entries.
    let (closed, d) = lp1::<27, 7, 12>(None, bin).unwrap();
    assert!(closed && d.is_none());
    assert_eq!(lp1::<26, 7, 12>(None, bin), Err(cap(Item::LpRows, 3, 2)));
    // 5 lines: 1 row fits; 8 entries: 2 rows fit.
    assert_eq!(lp1::<1000, 5, 12>(None, bin), Err(cap(Item::LpRows, 3, 1)));
    assert_eq!(lp1::<8, 1000, 12>(None, bin), Err(cap(Item::LpRows, 3, 2)));
    assert_eq!(
        lp1::<1000, 3, 12>(None, bin),
        Err(cap(Item::LpColumns, 4, 3))
    );
}

#[test]
fn lp1_the_rank_test_needs_n_c_times_k_entries() {
    // The SVD of G_n^T, 4 x 3: 12 entries.
    assert_eq!(
        lp1::<41, 9, 11>(None, Lp1Variant::Standard),
        Err(cap(Item::MatrixEntries, 12, 11))
    );
}

/// Two frictionless planar contacts facing each other on the x axis:
/// n_c = 2 < k = 3, so the SVD of G_n^T (2 x 3) needs more entries for V
/// (3 x 3 = 9) than for U (2 x 3 = 6): with 5 or 8 entries V's need is
/// reported; with 9 the test runs (G_n has rank 1: not closed).
#[test]
fn lp1_the_rank_test_needs_k_squared_entries_for_v() {
    let mut g = Grasp::<4, 1>::new(Space::Planar);
    for (p, n) in [([-1.0, 0.0], [1.0, 0.0]), ([1.0, 0.0], [-1.0, 0.0])] {
        let c = Contact::new([p[0], p[1], 0.0], [n[0], n[1], 0.0], ContactModel::PwoF);
        g.push_contact(c).unwrap();
    }
    let mut sys = Sys::new();
    g.system_into(&Settings::DEFAULT, &mut sys).unwrap();
    let std = Lp1Variant::Standard;
    // With 5 entries neither fits: the larger need, V's, is reported.
    let mut ws = Box::new(ClosureWorkspace::<1000, 100, 5>::new());
    assert_eq!(
        form_closure(&sys, None, std, &Settings::DEFAULT, &LP, &mut ws),
        Err(cap(Item::MatrixEntries, 9, 5))
    );
    let mut ws = Box::new(ClosureWorkspace::<1000, 100, 8>::new());
    assert_eq!(
        form_closure(&sys, None, std, &Settings::DEFAULT, &LP, &mut ws),
        Err(cap(Item::MatrixEntries, 9, 8))
    );
    let mut ws = Box::new(ClosureWorkspace::<1000, 100, 9>::new());
    let r = form_closure(&sys, None, std, &Settings::DEFAULT, &LP, &mut ws).unwrap();
    assert!(!r.closed && r.rank_gn == 1, "{r:?}");
}

// ------------------------------------------------------------- LP2, LP3

/// The squeeze of `kernel/tests/force_check.rs`: two planar HF contacts at
/// mu = 4/3, l = 4, 2 face rows each; LP2's d* = 0.2.
fn lp2<const T: usize, const L: usize>() -> Result<Option<f64>, Error> {
    let sys = common::diagonal_squeeze(4.0 / 3.0, 4.0 / 3.0);
    let mut ws = Box::new(ForceWorkspace::<T, L, 64>::new());
    force::lp2(&sys, &ConeSettings::DEFAULT, &LP, &mut ws).map(|r| r.d)
}

#[test]
fn lp2_needs_l_plus_1_variables_and_n_nu_plus_faces_plus_1_rows() {
    // l + 1 = 5 variables; n_nu + faces + 1 = 3 + 4 + 1 = 8 rows: 13 lines,
    // 40 tableau entries; stored: G's rows (-1, 0, 1, 0) and (0, -1, 0, 1)
    // as pairs (1 + 4 each), (1, -1, 1, -1) dense (1 + 5), the four face
    // rows (two components and d: dense, 1 + 5 each), the budget row (two
    // normals: 1 + 4): 45, so 85 entries.
    assert!(near(lp2::<85, 13>().unwrap(), 0.2));
    assert_eq!(lp2::<84, 13>(), Err(cap(Item::LpRows, 8, 7)));
    // 10 lines: 10 - 5 = 5 rows fit.
    assert_eq!(lp2::<1000, 10>(), Err(cap(Item::LpRows, 8, 5)));
    // 30 entries: 30 / 5 = 6 rows fit.
    assert_eq!(lp2::<30, 1000>(), Err(cap(Item::LpRows, 8, 6)));
    assert_eq!(lp2::<1000, 4>(), Err(cap(Item::LpColumns, 5, 4)));
    assert_eq!(lp2::<4, 1000>(), Err(cap(Item::LpColumns, 5, 4)));
}

/// Two planar frictionless contacts squeezing along x and one joint with
/// J = (1, -1)^T: the squeeze (1, 1) is uncontrollable, LP3's d* = 1.
fn lp3<const T: usize, const L: usize>() -> Result<Option<f64>, Error> {
    let sys = common::pwof_squeeze(Some([1.0, -1.0]));
    let mut ws = Box::new(ForceWorkspace::<T, L, 64>::new());
    force::lp3(&sys, &LP, &mut ws).map(|r| r.d)
}

#[test]
fn lp3_needs_l_plus_1_variables_and_n_nu_plus_n_q_plus_n_c_plus_1_rows() {
    // l + 1 = 3 variables; n_nu + n_q + n_c + 1 = 3 + 1 + 2 + 1 = 7 rows:
    // 10 lines, 21 tableau entries; stored: G's rows (-1, 1, 0), (0, 0,
    // 0), (0, 0, 0) as 1 + 3, 1, 1 entries, J's (1, -1, 0), the rows
    // lambda_n - d and the budget row (two non-zeros each: dense, 1 + 3):
    // 21 + 22 = 43 entries.
    assert!(near(lp3::<43, 10>().unwrap(), 1.0));
    assert_eq!(lp3::<42, 10>(), Err(cap(Item::LpRows, 7, 6)));
    // 7 lines: 4 rows fit; 15 entries: 5 rows fit.
    assert_eq!(lp3::<1000, 7>(), Err(cap(Item::LpRows, 7, 4)));
    assert_eq!(lp3::<15, 1000>(), Err(cap(Item::LpRows, 7, 5)));
    assert_eq!(lp3::<1000, 2>(), Err(cap(Item::LpColumns, 3, 2)));
}

// ------------------------------------------------------- rank and units

/// rank(G_n) is a property of the grasp, not of the length unit: scaling
/// the moment row by s != 0 keeps the rank (3 for the square), and LP1's
/// d* (1) with it. Here the points are scaled by s, so the characteristic
/// length is sqrt(2) s: outside [2^-4, 2^4) the moment row is measured in
/// units of it (times the power of 2 bringing it to [1/2, 1)). In the units
/// given, a moment row of size 1e-12 would fall below the rank threshold
/// 1e-9; divided instead of multiplied by the factor, one of 1e-8 would.
#[test]
fn rank_of_g_n_does_not_depend_on_the_length_unit() {
    for s in [1e-12, 1e-8, 1e-3, 1.0, 1e3, 1e8] {
        let sys = square(s);
        let mut svd = Box::new(SvdWorkspace::<64>::new());
        let rank = normal_rank(&sys, None, &Settings::DEFAULT, &mut svd).unwrap();
        assert_eq!(rank, 3, "scale {s:e}");
        let mut ws = Box::new(ClosureWorkspace::<64, 16, 64>::new());
        let r = form_closure(
            &sys,
            None,
            Lp1Variant::Standard,
            &Settings::DEFAULT,
            &LP,
            &mut ws,
        )
        .unwrap();
        assert_eq!(r.rank_gn, 3, "scale {s:e}");
        assert!(r.closed && near(r.d, 1.0), "scale {s:e}: {:?}", r.d);
    }
}
