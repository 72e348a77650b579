//! Component arrays ("structure of arrays") of a group of rows: the layout in which the lane loops
//! of the batch kernels are plain vector operations, with one transposition on the way in and one
//! on the way out instead of shuffles at every step.

use super::groups::GROUP;
use super::Order;
use crate::Real;

/// Component arrays of a group of `N` rows (by default the slerp kernels' `GROUP`): `s[k][l]` is
/// component `k` (`w, x, y, z`) of row `l`, so that the lane loops over them are plain vector
/// operations.
pub(crate) type Soa<T, const N: usize = GROUP> = [[T; N]; 4];

/// The rows `r` of a full group of `N` rows, stored in `order`, into the component arrays `s`.
/// The caller keeps `s` across groups: a fresh array per group costs a memset of up to 1 KB.
#[inline(always)]
pub(crate) fn to_soa<T: Real, const N: usize>(r: &[[T; 4]], order: Order, s: &mut Soa<T, N>) {
    // The order's permutation is a constant of each copy of the loop, so the loop vectorises.
    #[inline(always)]
    fn load<
        T: Real,
        const N: usize,
        const W: usize,
        const X: usize,
        const Y: usize,
        const Z: usize,
    >(
        r: &[[T; 4]],
        s: &mut Soa<T, N>,
    ) {
        for (l, r) in r.iter().enumerate().take(N) {
            (s[0][l], s[1][l], s[2][l], s[3][l]) = (r[W], r[X], r[Y], r[Z]);
        }
    }
    match order {
        Order::Wxyz => load::<T, N, 0, 1, 2, 3>(r, s),
        Order::Xyzw => load::<T, N, 3, 0, 1, 2>(r, s),
    }
}

/// Row `l` of the component arrays `s`, as `[w, x, y, z]`.
#[inline(always)]
pub(crate) fn row<T: Real, const N: usize>(s: &Soa<T, N>, l: usize) -> [T; 4] {
    [s[0][l], s[1][l], s[2][l], s[3][l]]
}

/// Component arrays `s` of a full group into the rows `out`, stored in `order`.
#[inline(always)]
pub(crate) fn from_soa<T: Real>(s: &Soa<T>, out: &mut [[T; 4]], order: Order) {
    #[inline(always)]
    fn store<T: Real, const W: usize, const X: usize, const Y: usize, const Z: usize>(
        s: &Soa<T>,
        out: &mut [[T; 4]],
    ) {
        for (l, o) in out.iter_mut().enumerate().take(GROUP) {
            (o[W], o[X], o[Y], o[Z]) = (s[0][l], s[1][l], s[2][l], s[3][l]);
        }
    }
    match order {
        Order::Wxyz => store::<T, 0, 1, 2, 3>(s, out),
        Order::Xyzw => store::<T, 3, 0, 1, 2>(s, out),
    }
}
