//! The eigenvector of the largest eigenvalue of a symmetric 4x4 matrix, by cyclic Jacobi rotations
//! with a fixed cap on the number of sweeps (Golub & Van Loan, Matrix Computations, 4th ed., 8.5).
//!
//! Shared by [`crate::Quat::from_matrix_nearest`] (Bar-Itzhack's K matrix) and
//! [`crate::stats::mean`] (Markley's sum of outer products). Jacobi is used rather than power
//! steps because its convergence does not hang on the eigenvalue gap (it is quadratic once the
//! off-diagonal part is small), and the cap keeps the cost bounded for any input.

use crate::Real;

/// Sweeps of the six (p, q) pairs; cyclic Jacobi converges quadratically, so 4x4 matrices are
/// diagonal to working precision well before this.
const MAX_SWEEPS: usize = 10;

/// The unit eigenvector of the largest eigenvalue of the symmetric matrix `a` (only its upper
/// triangle is read). The sign is as the rotations leave it. NaN in every component when any
/// entry is not finite. When the largest eigenvalue is repeated, some unit vector of its
/// eigenspace.
pub(crate) fn max_eigenvector<T: Real>(a: [[T; 4]; 4]) -> [T; 4] {
    let mut a = a;
    for (i, j) in [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)] {
        a[j][i] = a[i][j];
    }
    if !a.iter().flatten().all(|v| v.is_finite()) {
        return [T::NAN; 4];
    }
    let mut v = [[T::ZERO; 4]; 4];
    for (i, row) in v.iter_mut().enumerate() {
        row[i] = T::ONE;
    }
    for _ in 0..MAX_SWEEPS {
        let mut rotated = false;
        for p in 0..3 {
            for q in (p + 1)..4 {
                rotated |= rotate(&mut a, &mut v, p, q);
            }
        }
        if !rotated {
            break;
        }
    }
    let mut k = 0;
    for i in 1..4 {
        if a[i][i] > a[k][k] {
            k = i;
        }
    }
    let e = [v[0][k], v[1][k], v[2][k], v[3][k]];
    let n = (e[0] * e[0] + e[1] * e[1] + e[2] * e[2] + e[3] * e[3]).sqrt();
    [e[0] / n, e[1] / n, e[2] / n, e[3] / n]
}

/// One Jacobi rotation zeroing `a[p][q]`, accumulated into the columns of `v`. Returns false when
/// `a[p][q]` is already negligible: below eps^2 of the diagonal pair it moves no eigenvector by
/// more than eps^2 / gap, so leaving it ends the iteration early.
fn rotate<T: Real>(a: &mut [[T; 4]; 4], v: &mut [[T; 4]; 4], p: usize, q: usize) -> bool {
    let apq = a[p][q];
    let tiny = T::EPSILON * T::EPSILON * (a[p][p].abs() + a[q][q].abs());
    if apq.abs() <= tiny {
        return false;
    }
    // t = tan of the rotation angle, the smaller root of t^2 + 2 theta t - 1 = 0.
    let theta = (a[q][q] - a[p][p]) / (T::TWO * apq);
    let t = if theta.abs() > T::ONE / T::EPSILON {
        T::HALF / theta
    } else {
        T::ONE.copysign(theta) / (theta.abs() + (theta * theta + T::ONE).sqrt())
    };
    let c = T::ONE / (t * t + T::ONE).sqrt();
    let s = t * c;
    let tau = s / (T::ONE + c);
    a[p][p] -= t * apq;
    a[q][q] += t * apq;
    a[p][q] = T::ZERO;
    a[q][p] = T::ZERO;
    for r in 0..4 {
        if r != p && r != q {
            let (arp, arq) = (a[r][p], a[r][q]);
            let np = arp - s * (arq + tau * arp);
            let nq = arq + s * (arp - tau * arq);
            a[r][p] = np;
            a[p][r] = np;
            a[r][q] = nq;
            a[q][r] = nq;
        }
        let (vrp, vrq) = (v[r][p], v[r][q]);
        v[r][p] = vrp - s * (vrq + tau * vrp);
        v[r][q] = vrq + s * (vrp - tau * vrq);
    }
    true
}

#[cfg(test)]
mod tests {
    use super::max_eigenvector;

    #[test]
    fn diagonal_and_rotated_matrices() {
        let d = [
            [1.0, 0.0, 0.0, 0.0],
            [0.0, 3.0, 0.0, 0.0],
            [0.0, 0.0, -5.0, 0.0],
            [0.0, 0.0, 0.0, 2.0],
        ];
        assert_eq!(max_eigenvector(d), [0.0, 1.0, 0.0, 0.0]);
        // u u^T with u = (1, 2, 3, 4)/sqrt(30): eigenvalue 1 along u, 0 elsewhere.
        let u = [1.0f64, 2.0, 3.0, 4.0].map(|x| x / 30f64.sqrt());
        let mut m = [[0.0; 4]; 4];
        for i in 0..4 {
            for j in 0..4 {
                m[i][j] = u[i] * u[j];
            }
        }
        let e = max_eigenvector(m);
        let d: f64 = (0..4).map(|i| e[i] * u[i]).sum();
        assert!((d.abs() - 1.0).abs() < 1e-15);
    }

    #[test]
    fn non_finite_gives_nan() {
        let mut m = [[0.0f32; 4]; 4];
        m[1][2] = f32::INFINITY;
        assert!(max_eigenvector(m).iter().all(|x| x.is_nan()));
    }
}
