//! Test support shared by quat-core's test suite and the benchmarks' accuracy probe: the
//! high-precision reference number `Hp` (192-bit binary floats from astro-float, about 57 decimal
//! digits), reference quaternions, the rotation error between a result and its reference, and a
//! deterministic input generator, and the case grid of the batch tests (paths, orders, lengths).
#![allow(missing_docs)]

mod cases;
pub use cases::*;

use std::cell::RefCell;
use std::ops::{Add, Div, Mul, Neg, Sub};

use astro_float::{BigFloat, Consts, RoundingMode};
use quat_core::{Quat, Real};

const P: usize = 192;
const RM: RoundingMode = RoundingMode::ToEven;

thread_local! {
    static CC: RefCell<Consts> = RefCell::new(Consts::new().expect("astro-float constants"));
}

/// A 192-bit float: the reference arithmetic, about 57 decimal digits.
#[derive(Clone, Debug)]
pub struct Hp(BigFloat);

/// `Hp` from an `f64` (exact).
pub fn hp(x: f64) -> Hp {
    if x != 0.0 && x.abs() < f64::MIN_POSITIVE {
        // astro-float 0.9 reads subnormal f64 wrongly (1e-310 became 5e-311): scale by an exact
        // power of two into the normal range and back.
        let k = 2f64.powi(64);
        return Hp(BigFloat::from_f64(x * k, P).div(&BigFloat::from_f64(k, P), P, RM));
    }
    Hp(BigFloat::from_f64(x, P))
}

impl Hp {
    pub fn sqrt(&self) -> Hp {
        Hp(self.0.sqrt(P, RM))
    }
    pub fn sin(&self) -> Hp {
        CC.with(|c| Hp(self.0.sin(P, RM, &mut c.borrow_mut())))
    }
    pub fn cos(&self) -> Hp {
        CC.with(|c| Hp(self.0.cos(P, RM, &mut c.borrow_mut())))
    }
    pub fn atan(&self) -> Hp {
        CC.with(|c| Hp(self.0.atan(P, RM, &mut c.borrow_mut())))
    }
    pub fn pi() -> Hp {
        CC.with(|c| Hp(c.borrow_mut().pi(P, RM)))
    }
    /// Four-quadrant `atan2(self, x)` in (-pi, pi].
    pub fn atan2(&self, x: &Hp) -> Hp {
        let y = self;
        if x.is_zero() {
            if y.is_zero() {
                return hp(0.0);
            }
            let h = &Hp::pi() * &hp(0.5);
            return if y.is_neg() { -h } else { h };
        }
        let a = (y / x).atan();
        if !x.is_neg() {
            a
        } else if y.is_neg() {
            &a - &Hp::pi()
        } else {
            &a + &Hp::pi()
        }
    }
    pub fn hypot(&self, y: &Hp) -> Hp {
        (&(self * self) + &(y * y)).sqrt()
    }
    pub fn abs(&self) -> Hp {
        if self.is_neg() {
            -self
        } else {
            self.clone()
        }
    }
    pub fn is_neg(&self) -> bool {
        self.0.is_negative() && !self.0.is_zero()
    }
    pub fn is_zero(&self) -> bool {
        self.0.is_zero()
    }
    /// Rounded to the nearest `f64` (through the shortest decimal string; exact enough for metrics).
    pub fn to_f64(&self) -> f64 {
        if self.0.is_zero() {
            return 0.0;
        }
        let s = format!("{}", self.0);
        s.parse::<f64>()
            .unwrap_or_else(|_| panic!("cannot parse {s}"))
    }
}

macro_rules! binop {
    ($tr:ident, $f:ident, $m:ident) => {
        impl $tr<&Hp> for &Hp {
            type Output = Hp;
            fn $f(self, o: &Hp) -> Hp {
                Hp(self.0.$m(&o.0, P, RM))
            }
        }
        impl $tr<Hp> for Hp {
            type Output = Hp;
            fn $f(self, o: Hp) -> Hp {
                Hp(self.0.$m(&o.0, P, RM))
            }
        }
    };
}
binop!(Add, add, add);
binop!(Sub, sub, sub);
binop!(Mul, mul, mul);
binop!(Div, div, div);

impl Neg for &Hp {
    type Output = Hp;
    fn neg(self) -> Hp {
        Hp(BigFloat::neg(&self.0))
    }
}
impl Neg for Hp {
    type Output = Hp;
    fn neg(self) -> Hp {
        Hp(self.0.neg())
    }
}

/// A reference quaternion `[w, x, y, z]`.
pub type HQ = [Hp; 4];

/// The exact value of a rounded quaternion.
pub fn hq<T: Real>(q: Quat<T>) -> HQ {
    [
        hp(q.w.to_f64()),
        hp(q.x.to_f64()),
        hp(q.y.to_f64()),
        hp(q.z.to_f64()),
    ]
}

/// Exact value of a rounded vector.
pub fn hv<T: Real>(v: [T; 3]) -> [Hp; 3] {
    [hp(v[0].to_f64()), hp(v[1].to_f64()), hp(v[2].to_f64())]
}

/// Hamilton product in high precision.
pub fn hmul(p: &HQ, q: &HQ) -> HQ {
    let [pw, px, py, pz] = p;
    let [qw, qx, qy, qz] = q;
    [
        &(&(&(pw * qw) - &(px * qx)) - &(py * qy)) - &(pz * qz),
        &(&(&(pw * qx) + &(px * qw)) + &(py * qz)) - &(pz * qy),
        &(&(&(pw * qy) - &(px * qz)) + &(py * qw)) + &(pz * qx),
        &(&(&(pw * qz) + &(px * qy)) - &(py * qx)) + &(pz * qw),
    ]
}

pub fn hconj(q: &HQ) -> HQ {
    [q[0].clone(), -&q[1], -&q[2], -&q[3]]
}

pub fn hnorm(q: &HQ) -> Hp {
    (&(&(&(&q[0] * &q[0]) + &(&q[1] * &q[1])) + &(&q[2] * &q[2])) + &(&q[3] * &q[3])).sqrt()
}

/// Hp from a quaternion row `[x, y, z, w]` (exact): `[w, x, y, z]`.
pub fn hrow<T: Real>(r: &[T; 4]) -> HQ {
    [
        hp(r[3].to_f64()),
        hp(r[0].to_f64()),
        hp(r[1].to_f64()),
        hp(r[2].to_f64()),
    ]
}

/// The angle (radians) of the rotation between the row `got` (`[x, y, z, w]`) and the reference
/// `[w, x, y, z]`: `2 atan2(|vec(g* r)|, |w(g* r)|)` on the exact values; independent of the signs
/// and the norms. NaN if `got` has a NaN.
pub fn rot_angle_row<T: Real>(got: &[T; 4], reference: &HQ) -> f64 {
    if got.iter().any(|x| !x.is_finite()) {
        return f64::NAN;
    }
    let d = hmul(&hconj(&hrow(got)), reference);
    let v = (&(&(&d[1] * &d[1]) + &(&d[2] * &d[2])) + &(&d[3] * &d[3])).sqrt();
    2.0 * v.to_f64().atan2(d[0].abs().to_f64())
}

/// A small deterministic generator (SplitMix64): the same inputs on every run.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Rng(seed)
    }
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }
    /// Log-uniform in [lo, hi], lo > 0.
    pub fn log_uniform(&mut self, lo: f64, hi: f64) -> f64 {
        (lo.ln() + (hi.ln() - lo.ln()) * self.uniform()).exp()
    }
    pub fn sign(&mut self) -> f64 {
        if self.next_u64() & 1 == 0 {
            1.0
        } else {
            -1.0
        }
    }
    /// A uniformly distributed unit vector.
    pub fn unit_vec3(&mut self) -> [f64; 3] {
        let z = self.range(-1.0, 1.0);
        let phi = self.range(0.0, std::f64::consts::TAU);
        let r = (1.0 - z * z).sqrt();
        [r * phi.cos(), r * phi.sin(), z]
    }
    /// A uniformly distributed rotation (Shoemake 1992), `[w, x, y, z]`.
    pub fn uniform_quat(&mut self) -> [f64; 4] {
        let (u1, u2, u3) = (self.uniform(), self.uniform(), self.uniform());
        let (a, b) = ((1.0 - u1).sqrt(), u1.sqrt());
        let t = std::f64::consts::TAU;
        [
            b * (t * u3).cos(),
            a * (t * u2).sin(),
            a * (t * u2).cos(),
            b * (t * u3).sin(),
        ]
    }
    /// A rotation by `angle` about a random axis, `[w, x, y, z]`, computed in f64.
    pub fn quat_with_angle(&mut self, angle: f64) -> [f64; 4] {
        let a = self.unit_vec3();
        let (s, c) = (angle / 2.0).sin_cos();
        [c, a[0] * s, a[1] * s, a[2] * s]
    }
    /// [`Rng::uniform_quat`] as an f64 `Quat`.
    pub fn uniform_rotation(&mut self) -> Quat<f64> {
        Quat::from_wxyz(self.uniform_quat())
    }
    /// [`Rng::quat_with_angle`] as an f64 `Quat`.
    pub fn rotation_with_angle(&mut self, angle: f64) -> Quat<f64> {
        Quat::from_wxyz(self.quat_with_angle(angle))
    }
}
