//! High-precision 3x3 matrices for the matrix tests: the exact rotation of a quaternion, the
//! polar factor (Newton) and the quaternion of a matrix, all in `Hp`.
#![allow(dead_code)]

use super::*;

pub type HM = [[Hp; 3]; 3];

pub fn zero3() -> HM {
    std::array::from_fn(|_| std::array::from_fn(|_| hp(0.0)))
}

pub fn h_poly(q: &HQ) -> HM {
    let [w, x, y, z] = q;
    let two = hp(2.0);
    let (ww, xx, yy, zz) = (w * w, x * x, y * y, z * z);
    [
        [
            &(&ww + &xx) - &(&yy + &zz),
            &two * &(&(x * y) - &(w * z)),
            &two * &(&(x * z) + &(w * y)),
        ],
        [
            &two * &(&(x * y) + &(w * z)),
            &(&ww - &xx) + &(&yy - &zz),
            &two * &(&(y * z) - &(w * x)),
        ],
        [
            &two * &(&(x * z) - &(w * y)),
            &two * &(&(y * z) + &(w * x)),
            &(&ww - &xx) - &(&yy - &zz),
        ],
    ]
}

pub fn h_det(m: &HM) -> Hp {
    let c0 = &(&m[1][1] * &m[2][2]) - &(&m[1][2] * &m[2][1]);
    let c1 = &(&m[1][0] * &m[2][2]) - &(&m[1][2] * &m[2][0]);
    let c2 = &(&m[1][0] * &m[2][1]) - &(&m[1][1] * &m[2][0]);
    &(&(&m[0][0] * &c0) - &(&m[0][1] * &c1)) + &(&m[0][2] * &c2)
}

pub fn h_inv_t(m: &HM) -> HM {
    let d = h_det(m);
    let mut r = zero3();
    for (i, row) in r.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            let (i1, i2) = ((i + 1) % 3, (i + 2) % 3);
            let (j1, j2) = ((j + 1) % 3, (j + 2) % 3);
            let c = &(&m[i1][j1] * &m[i2][j2]) - &(&m[i1][j2] * &m[i2][j1]);
            *v = &c / &d;
        }
    }
    r
}

/// The polar factor by Newton's iteration `X <- (X + X^-T)/2`.
pub fn h_polar(m: &HM) -> HM {
    let mut x = m.clone();
    for _ in 0..100 {
        let y = h_inv_t(&x);
        let mut change = 0.0f64;
        let mut nx = zero3();
        for i in 0..3 {
            for j in 0..3 {
                nx[i][j] = &(&x[i][j] + &y[i][j]) * &hp(0.5);
                change = change.max((&nx[i][j] - &x[i][j]).abs().to_f64());
            }
        }
        x = nx;
        if change < 1e-45 {
            return x;
        }
    }
    panic!("Hp Newton polar iteration did not converge");
}

/// The quaternion of an exact rotation (Markley's column of the largest diagonal candidate).
pub fn h_quat_of(m: &HM) -> HQ {
    let one = hp(1.0);
    let tr = &(&m[0][0] + &m[1][1]) + &m[2][2];
    let a12 = &m[2][1] - &m[1][2];
    let a02 = &m[0][2] - &m[2][0];
    let a01 = &m[1][0] - &m[0][1];
    let s01 = &m[1][0] + &m[0][1];
    let s02 = &m[0][2] + &m[2][0];
    let s12 = &m[2][1] + &m[1][2];
    let d = [
        tr.to_f64(),
        m[0][0].to_f64(),
        m[1][1].to_f64(),
        m[2][2].to_f64(),
    ];
    let k = (0..4).fold(0, |k, i| if d[i] > d[k] { i } else { k });
    let col: HQ = match k {
        0 => [&one + &tr, a12, a02, a01],
        1 => [a12, &(&one + &m[0][0]) - &(&m[1][1] + &m[2][2]), s01, s02],
        2 => [a02, s01, &(&one + &m[1][1]) - &(&m[0][0] + &m[2][2]), s12],
        _ => [a01, s02, s12, &(&one + &m[2][2]) - &(&m[0][0] + &m[1][1])],
    };
    h_unit(&col)
}

pub fn h_unit(q: &HQ) -> HQ {
    let n = hnorm(q);
    std::array::from_fn(|i| &q[i] / &n)
}
