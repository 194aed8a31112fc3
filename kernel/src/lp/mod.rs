//! Linear programming: the kernel's bounded, certified simplex, the
//! independent check of its answers ([`verify`]), and the capacity check of
//! an LP's size against a [`simplex::SimplexWorkspace`].

pub mod simplex;
pub mod verify;

use crate::error::{Error, Item};

/// Checks that an LP of `vars` variables and `rows` rows fits a
/// `SimplexWorkspace<T, L>` before any of it is written, with the error the
/// workspace itself would give: more variables than `L` lines or `T`
/// entries is [`Item::LpColumns`] (as [`begin`]), rows whose lines
/// (`vars + rows > L`) or entries (`vars * rows > T`) do not fit are
/// [`Item::LpRows`] (as [`add_row`]).
///
/// [`begin`]: simplex::SimplexWorkspace::begin
/// [`add_row`]: simplex::SimplexWorkspace::add_row
pub(crate) fn check_lp_capacity<const T: usize, const L: usize>(
    vars: usize,
    rows: usize,
) -> Result<(), Error> {
    check_lp_columns::<T, L>(vars)?;
    if lp_rows_fit::<T, L>(vars, rows) {
        Ok(())
    } else {
        Err(lp_rows_error::<T, L>(vars, rows))
    }
}

/// `vars` variables fit `L` lines and `T` entries, else [`Item::LpColumns`].
#[inline]
pub(crate) fn check_lp_columns<const T: usize, const L: usize>(vars: usize) -> Result<(), Error> {
    if vars > L || vars > T {
        return Err(Error::Capacity {
            item: Item::LpColumns,
            needed: vars,
            capacity: L.min(T),
        });
    }
    Ok(())
}

/// Whether `rows` rows of `vars` variables fit: their lines in `L` and their
/// entries in `T` (no integer division: this runs once per added row).
#[inline]
pub(crate) fn lp_rows_fit<const T: usize, const L: usize>(vars: usize, rows: usize) -> bool {
    vars.saturating_add(rows) <= L && rows.saturating_mul(vars) <= T
}

/// The [`Item::LpRows`] error for `rows` rows of `vars` variables that do
/// not fit; the capacity is the number of rows that do.
pub(crate) fn lp_rows_error<const T: usize, const L: usize>(vars: usize, rows: usize) -> Error {
    Error::Capacity {
        item: Item::LpRows,
        needed: rows,
        capacity: L
            .saturating_sub(vars)
            .min(T.checked_div(vars).unwrap_or(usize::MAX)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn capacity_labels() {
        // 10 lines, 12 entries.
        assert!(check_lp_capacity::<12, 10>(3, 4).is_ok());
        let cap = |e| match e {
            Err(Error::Capacity {
                item,
                needed,
                capacity,
            }) => (item, needed, capacity),
            _ => panic!("expected a capacity error"),
        };
        // 11 variables: more than the 10 lines.
        assert_eq!(
            cap(check_lp_capacity::<12, 10>(11, 0)),
            (Item::LpColumns, 11, 10)
        );
        // 3 x 5 = 15 entries > 12: 12 / 3 = 4 rows fit.
        assert_eq!(cap(check_lp_capacity::<12, 10>(3, 5)), (Item::LpRows, 5, 4));
        // 2 + 9 = 11 lines > 10: 8 rows fit.
        assert_eq!(
            cap(check_lp_capacity::<100, 10>(2, 9)),
            (Item::LpRows, 9, 8)
        );
        // No variables: rows still need their lines.
        assert_eq!(
            cap(check_lp_capacity::<12, 10>(0, 11)),
            (Item::LpRows, 11, 10)
        );
    }
}
