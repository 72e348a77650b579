//! Euler angles: the 12 axis sequences, each extrinsic or intrinsic (24 conventions), both ways.
//!
//! Conventions (scipy's): `"xyz"` lowercase is extrinsic (rotations about the fixed axes, applied
//! in the order written), `"XYZ"` uppercase is intrinsic (about the moving axes). Angles are in
//! radians, in the order of the sequence. Extrinsic `"xyz"` with `[a, b, c]` is
//! `R_z(c) R_y(b) R_x(a)`; intrinsic `"XYZ"` with `[a, b, c]` is `R_X(a) R_Y(b) R_Z(c)`.

use core::fmt;
use core::str::FromStr;

use crate::{Quat, Real};

/// A coordinate axis of the right-handed frame.
///
/// ```
/// use quat_core::{Axis, EulerSeq, Frame};
/// assert_eq!(EulerSeq::INTRINSIC_ZYX.axes(), [Axis::Z, Axis::Y, Axis::X]);
/// assert_eq!(EulerSeq::INTRINSIC_ZYX.frame(), Frame::Intrinsic);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Axis {
    /// The x axis, `i`.
    X,
    /// The y axis, `j`.
    Y,
    /// The z axis, `k`.
    Z,
}

/// Whether the three rotations of an Euler sequence are about fixed or moving axes.
///
/// ```
/// use quat_core::{EulerSeq, Frame};
/// assert_eq!("xyz".parse::<EulerSeq>().unwrap().frame(), Frame::Extrinsic);
/// assert_eq!("XYZ".parse::<EulerSeq>().unwrap().frame(), Frame::Intrinsic);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Frame {
    /// Fixed ("static", "global") axes: `[a, b, c]` about axes `(i, j, k)` is
    /// `R_k(c) R_j(b) R_i(a)`. scipy writes these sequences in lowercase.
    Extrinsic,
    /// Moving ("rotating", "body") axes: `[a, b, c]` about axes `(I, J, K)` is
    /// `R_I(a) R_J(b) R_K(c)`. scipy writes these sequences in uppercase.
    Intrinsic,
}

/// An Euler-angle convention: three axes, consecutive ones different, and a [`Frame`].
///
/// The 12 sequences are the Tait-Bryan ones (all axes different: `xyz xzy yxz yzx zxy zyx`) and
/// the proper Euler ones (first axis repeated: `xyx xzx yxy yzy zxz zyz`), each extrinsic or
/// intrinsic: 24 conventions, all listed in [`EulerSeq::ALL`] and as associated constants.
/// An intrinsic sequence equals the reversed extrinsic one with the angles reversed:
/// `"XYZ"` with `[a, b, c]` is `"zyx"` with `[c, b, a]`.
///
/// Strings are parsed as scipy writes them (`"xyz"` extrinsic, `"XYZ"` intrinsic) or as
/// transforms3d does: `"s"` (static, extrinsic) or `"r"` (rotating, intrinsic) and three lowercase
/// axes in the order the rotations are applied, with the angles in that same order. So
/// transforms3d `"sxyz"` is scipy `"xyz"`, and `"rzyx"` is scipy `"ZYX"` (checked against
/// transforms3d `euler.py`: `"rzyx"` shares `"sxyz"`'s `_AXES2TUPLE` entry with the frame bit set,
/// which swaps the first and third angles: `R_z(a) R_y(b) R_x(c)`).
///
/// ```
/// use quat_core::{Axis, EulerSeq, Frame};
/// let s: EulerSeq = "rzyx".parse().unwrap();
/// assert_eq!(s, EulerSeq::INTRINSIC_ZYX);
/// assert_eq!(s, EulerSeq::new([Axis::Z, Axis::Y, Axis::X], Frame::Intrinsic).unwrap());
/// assert_eq!(s.to_string(), "ZYX");
/// assert!(EulerSeq::parse("xxy").is_err());
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct EulerSeq {
    axes: [Axis; 3],
    frame: Frame,
}

/// Why a string is not an Euler sequence ([`EulerSeq::parse`]).
///
/// ```
/// use quat_core::{EulerSeq, EulerSeqError};
/// assert_eq!(EulerSeq::parse("xYz"), Err(EulerSeqError::MixedCase));
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum EulerSeqError {
    /// Neither 3 characters (scipy) nor 4 (transforms3d).
    Length,
    /// A character other than `x`, `y`, `z` (or `X`, `Y`, `Z`).
    InvalidAxis,
    /// Upper- and lowercase axes mixed in one sequence.
    MixedCase,
    /// Two consecutive axes are the same.
    RepeatedAxis,
    /// A 4-character string whose first character is not `s` (static) or `r` (rotating), or whose
    /// axes are not lowercase.
    InvalidPrefix,
}

impl fmt::Display for EulerSeqError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::Length => "an Euler sequence has 3 characters (\"xyz\", \"XYZ\") or 4 (\"sxyz\")",
            Self::InvalidAxis => "Euler axes must be x, y or z",
            Self::MixedCase => {
                "Euler axes cannot mix lowercase (extrinsic) and uppercase (intrinsic)"
            }
            Self::RepeatedAxis => "consecutive Euler axes must differ",
            Self::InvalidPrefix => {
                "a 4-character Euler sequence is 's' or 'r' followed by three lowercase axes"
            }
        })
    }
}

#[cfg(feature = "std")]
impl std::error::Error for EulerSeqError {}

/// One parsed character: the axis and whether it was uppercase.
const fn axis_char(c: u8) -> Option<(Axis, bool)> {
    match c {
        b'x' => Some((Axis::X, false)),
        b'y' => Some((Axis::Y, false)),
        b'z' => Some((Axis::Z, false)),
        b'X' => Some((Axis::X, true)),
        b'Y' => Some((Axis::Y, true)),
        b'Z' => Some((Axis::Z, true)),
        _ => None,
    }
}

const fn same(a: Axis, b: Axis) -> bool {
    matches!(
        (a, b),
        (Axis::X, Axis::X) | (Axis::Y, Axis::Y) | (Axis::Z, Axis::Z)
    )
}

/// Parses three axis characters; `Ok((axes, uppercase))`.
const fn parse_axes(a: u8, b: u8, c: u8) -> Result<([Axis; 3], bool), EulerSeqError> {
    let (Some((a, ua)), Some((b, ub)), Some((c, uc))) = (axis_char(a), axis_char(b), axis_char(c))
    else {
        return Err(EulerSeqError::InvalidAxis);
    };
    if ua != ub || ub != uc {
        return Err(EulerSeqError::MixedCase);
    }
    if same(a, b) || same(b, c) {
        return Err(EulerSeqError::RepeatedAxis);
    }
    Ok(([a, b, c], ua))
}

macro_rules! seq_consts {
    ($($name:ident = $a:ident $b:ident $c:ident $frame:ident, $s:literal;)*) => {
        impl EulerSeq {
            $(
                #[doc = concat!("`\"", $s, "\"`: ", stringify!($frame), " rotations about ",
                    stringify!($a), ", then ", stringify!($b), ", then ", stringify!($c), ".")]
                pub const $name: Self = Self {
                    axes: [Axis::$a, Axis::$b, Axis::$c],
                    frame: Frame::$frame,
                };
            )*
            /// All 24 conventions: the 12 extrinsic ones (`xyz xzy yxz yzx zxy zyx xyx xzx yxy yzy
            /// zxz zyz`), then the same 12 intrinsic.
            ///
            /// ```
            /// use quat_core::EulerSeq;
            /// assert_eq!(EulerSeq::ALL.len(), 24);
            /// assert_eq!(EulerSeq::ALL.iter().filter(|s| s.is_proper()).count(), 12);
            /// ```
            pub const ALL: [Self; 24] = [$(Self::$name),*];
        }
    };
}

seq_consts! {
    EXTRINSIC_XYZ = X Y Z Extrinsic, "xyz";
    EXTRINSIC_XZY = X Z Y Extrinsic, "xzy";
    EXTRINSIC_YXZ = Y X Z Extrinsic, "yxz";
    EXTRINSIC_YZX = Y Z X Extrinsic, "yzx";
    EXTRINSIC_ZXY = Z X Y Extrinsic, "zxy";
    EXTRINSIC_ZYX = Z Y X Extrinsic, "zyx";
    EXTRINSIC_XYX = X Y X Extrinsic, "xyx";
    EXTRINSIC_XZX = X Z X Extrinsic, "xzx";
    EXTRINSIC_YXY = Y X Y Extrinsic, "yxy";
    EXTRINSIC_YZY = Y Z Y Extrinsic, "yzy";
    EXTRINSIC_ZXZ = Z X Z Extrinsic, "zxz";
    EXTRINSIC_ZYZ = Z Y Z Extrinsic, "zyz";
    INTRINSIC_XYZ = X Y Z Intrinsic, "XYZ";
    INTRINSIC_XZY = X Z Y Intrinsic, "XZY";
    INTRINSIC_YXZ = Y X Z Intrinsic, "YXZ";
    INTRINSIC_YZX = Y Z X Intrinsic, "YZX";
    INTRINSIC_ZXY = Z X Y Intrinsic, "ZXY";
    INTRINSIC_ZYX = Z Y X Intrinsic, "ZYX";
    INTRINSIC_XYX = X Y X Intrinsic, "XYX";
    INTRINSIC_XZX = X Z X Intrinsic, "XZX";
    INTRINSIC_YXY = Y X Y Intrinsic, "YXY";
    INTRINSIC_YZY = Y Z Y Intrinsic, "YZY";
    INTRINSIC_ZXZ = Z X Z Intrinsic, "ZXZ";
    INTRINSIC_ZYZ = Z Y Z Intrinsic, "ZYZ";
}

impl EulerSeq {
    /// The convention with these axes, or `None` when two consecutive axes are equal.
    ///
    /// ```
    /// use quat_core::{Axis::*, EulerSeq, Frame};
    /// assert_eq!(EulerSeq::new([Z, X, Z], Frame::Extrinsic), Some(EulerSeq::EXTRINSIC_ZXZ));
    /// assert_eq!(EulerSeq::new([Z, Z, X], Frame::Extrinsic), None);
    /// ```
    pub const fn new(axes: [Axis; 3], frame: Frame) -> Option<Self> {
        if same(axes[0], axes[1]) || same(axes[1], axes[2]) {
            None
        } else {
            Some(Self { axes, frame })
        }
    }

    /// Extrinsic (fixed-axes) rotations about `axes`, in that order; `None` for a repeated axis.
    pub const fn extrinsic(axes: [Axis; 3]) -> Option<Self> {
        Self::new(axes, Frame::Extrinsic)
    }

    /// Intrinsic (moving-axes) rotations about `axes`, in that order; `None` for a repeated axis.
    pub const fn intrinsic(axes: [Axis; 3]) -> Option<Self> {
        Self::new(axes, Frame::Intrinsic)
    }

    /// Parses scipy's strings (`"xyz"` lowercase extrinsic, `"XYZ"` uppercase intrinsic, all 12
    /// sequences each way) and transforms3d's (`"sxyz"` static = extrinsic, `"rxyz"` rotating =
    /// intrinsic, the axes lowercase and in the order the rotations are applied, so `"rzyx"` is
    /// `"ZYX"`). Anything else is an [`EulerSeqError`], never a panic. Usable in `const`.
    ///
    /// ```
    /// use quat_core::{EulerSeq, EulerSeqError};
    /// assert_eq!(EulerSeq::parse("zxz"), Ok(EulerSeq::EXTRINSIC_ZXZ));
    /// assert_eq!(EulerSeq::parse("sxyz"), Ok(EulerSeq::EXTRINSIC_XYZ));
    /// assert_eq!(EulerSeq::parse("ryxz"), Ok(EulerSeq::INTRINSIC_YXZ));
    /// assert_eq!(EulerSeq::parse("xy"), Err(EulerSeqError::Length));
    /// assert_eq!(EulerSeq::parse("xyw"), Err(EulerSeqError::InvalidAxis));
    /// ```
    pub const fn parse(s: &str) -> Result<Self, EulerSeqError> {
        match s.as_bytes() {
            [a, b, c] => match parse_axes(*a, *b, *c) {
                Ok((axes, upper)) => Ok(Self {
                    axes,
                    frame: if upper {
                        Frame::Intrinsic
                    } else {
                        Frame::Extrinsic
                    },
                }),
                Err(e) => Err(e),
            },
            [p, a, b, c] => {
                let frame = match *p {
                    b's' => Frame::Extrinsic,
                    b'r' => Frame::Intrinsic,
                    _ => return Err(EulerSeqError::InvalidPrefix),
                };
                match parse_axes(*a, *b, *c) {
                    Ok((axes, false)) => Ok(Self { axes, frame }),
                    Ok((_, true)) => Err(EulerSeqError::InvalidPrefix),
                    Err(e) => Err(e),
                }
            }
            _ => Err(EulerSeqError::Length),
        }
    }

    /// The three axes, in the order the rotations are applied.
    pub const fn axes(self) -> [Axis; 3] {
        self.axes
    }

    /// Extrinsic or intrinsic.
    pub const fn frame(self) -> Frame {
        self.frame
    }

    /// True for a proper Euler sequence (first axis repeated, e.g. `zxz`), whose middle angle is
    /// in `[0, pi]` and locks at 0 and pi; false for Tait-Bryan (`xyz`), middle angle in
    /// `[-pi/2, pi/2]`, locking at `+-pi/2`.
    pub const fn is_proper(self) -> bool {
        same(self.axes[0], self.axes[2])
    }

    /// The same rotations written the other way: intrinsic `(I, J, K)` with `[a, b, c]` is
    /// extrinsic `(K, J, I)` with `[c, b, a]`, and back.
    ///
    /// ```
    /// use quat_core::EulerSeq;
    /// assert_eq!(EulerSeq::INTRINSIC_XYZ.reversed(), EulerSeq::EXTRINSIC_ZYX);
    /// ```
    pub const fn reversed(self) -> Self {
        let [a, b, c] = self.axes;
        Self {
            axes: [c, b, a],
            frame: match self.frame {
                Frame::Extrinsic => Frame::Intrinsic,
                Frame::Intrinsic => Frame::Extrinsic,
            },
        }
    }
}

impl FromStr for EulerSeq {
    type Err = EulerSeqError;
    /// As [`EulerSeq::parse`].
    fn from_str(s: &str) -> Result<Self, EulerSeqError> {
        Self::parse(s)
    }
}

impl fmt::Display for EulerSeq {
    /// scipy's string: lowercase for extrinsic, uppercase for intrinsic.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for a in self.axes {
            let c = match (a, self.frame) {
                (Axis::X, Frame::Extrinsic) => "x",
                (Axis::Y, Frame::Extrinsic) => "y",
                (Axis::Z, Frame::Extrinsic) => "z",
                (Axis::X, Frame::Intrinsic) => "X",
                (Axis::Y, Frame::Intrinsic) => "Y",
                (Axis::Z, Frame::Intrinsic) => "Z",
            };
            f.write_str(c)?;
        }
        Ok(())
    }
}

/// The vector-part component of `q` along `axis`.
#[inline]
fn comp<T: Real>(q: Quat<T>, axis: Axis) -> T {
    match axis {
        Axis::X => q.x,
        Axis::Y => q.y,
        Axis::Z => q.z,
    }
}

/// The axis that is neither `i` nor `j` (`i != j`).
#[inline]
pub(crate) fn third_axis(i: Axis, j: Axis) -> Axis {
    match (i, j) {
        (Axis::X, Axis::Y) | (Axis::Y, Axis::X) => Axis::Z,
        (Axis::X, Axis::Z) | (Axis::Z, Axis::X) => Axis::Y,
        _ => Axis::X,
    }
}

/// True when `(i, j, k)` is a cyclic permutation of `(x, y, z)` (parity `e = +1`).
#[inline]
pub(crate) const fn cyclic(i: Axis, j: Axis) -> bool {
    matches!(
        (i, j),
        (Axis::X, Axis::Y) | (Axis::Y, Axis::Z) | (Axis::Z, Axis::X)
    )
}

/// How Bernardes & Viollet's method reads a quaternion for one convention: the extrinsic axes
/// `(i, j, k)` (intrinsic sequences are the reversed extrinsic ones), with `k` the third axis
/// for proper sequences, and the parity of `(i, j, k)`. Shared by the scalar and batch paths.
#[derive(Clone, Copy, Debug)]
pub(crate) struct EulerPlan {
    pub(crate) i: Axis,
    pub(crate) j: Axis,
    pub(crate) k: Axis,
    pub(crate) intrinsic: bool,
    pub(crate) proper: bool,
    pub(crate) positive: bool,
}

impl EulerPlan {
    pub(crate) fn new(seq: EulerSeq) -> Self {
        let (i, j, k, intrinsic) = match seq.frame {
            Frame::Extrinsic => (seq.axes[0], seq.axes[1], seq.axes[2], false),
            Frame::Intrinsic => (seq.axes[2], seq.axes[1], seq.axes[0], true),
        };
        let proper = same(i, k);
        let k = if proper { third_axis(i, j) } else { k };
        Self {
            i,
            j,
            k,
            intrinsic,
            proper,
            positive: cyclic(i, j),
        }
    }
}

/// `p (c + s e_axis)`: right multiplication by the rotation about a coordinate axis with half
/// angle cosine `c` and sine `s` (8 multiplies; where `p` has zeros, the zero terms are exact).
#[inline]
fn mul_axis<T: Real>(p: Quat<T>, axis: Axis, c: T, s: T) -> Quat<T> {
    match axis {
        Axis::X => Quat::new(
            c * p.w - s * p.x,
            c * p.x + s * p.w,
            c * p.y + s * p.z,
            c * p.z - s * p.y,
        ),
        Axis::Y => Quat::new(
            c * p.w - s * p.y,
            c * p.x - s * p.z,
            c * p.y + s * p.w,
            c * p.z + s * p.x,
        ),
        Axis::Z => Quat::new(
            c * p.w - s * p.z,
            c * p.x + s * p.y,
            c * p.y - s * p.x,
            c * p.z + s * p.w,
        ),
    }
}

/// `(x + pi) mod 2 pi - pi` for `x` in `[-pi, pi]`: only `-pi` moves, to `pi`. Branch-free
/// once inlined (a select), so the batch kernels share it.
#[inline(always)]
pub(crate) fn wrap<T: Real>(x: T) -> T {
    if x <= -T::PI {
        x + T::TAU
    } else {
        x
    }
}

/// The product of the three axis quaternions of `seq` (see [`Quat::from_euler`]).
#[inline]
fn euler_product<T: Real>(seq: EulerSeq, angles: [T; 3]) -> Quat<T> {
    // Extrinsic (i, j, k) with [a, b, c] is intrinsic (k, j, i) with [c, b, a].
    let (axes, angles) = match seq.frame {
        Frame::Intrinsic => (seq.axes, angles),
        Frame::Extrinsic => {
            let [i, j, k] = seq.axes;
            let [a, b, c] = angles;
            ([k, j, i], [c, b, a])
        }
    };
    let (s1, c1) = (angles[0] * T::HALF).sin_cos();
    let (s2, c2) = (angles[1] * T::HALF).sin_cos();
    let (s3, c3) = (angles[2] * T::HALF).sin_cos();
    let q = mul_axis(Quat::IDENTITY, axes[0], c1, s1);
    let q = mul_axis(q, axes[1], c2, s2);
    mul_axis(q, axes[2], c3, s3)
}

impl<T: Real> Quat<T> {
    /// The rotation given by Euler angles `[a, b, c]` (radians, in the order of `seq`): extrinsic
    /// `(i, j, k)` is `q_k(c) q_j(b) q_i(a)`, intrinsic `(I, J, K)` is `q_I(a) q_J(b) q_K(c)`, with
    /// `q_x(t) = (cos(t/2), sin(t/2), 0, 0)` and so on, as scipy's `from_euler`. Closed form from
    /// the half angles: the first axis quaternion times the other two, written out (8 multiplies
    /// each, exact zeros kept), in f64 also for f32 input. Error (rotation angle), for any
    /// angles: f32 within 1 eps; f64 within 2 eps in the test bands, with a rare tail to 2.5 eps
    /// (three sin/cos roundings and two product stages, without a wider type to absorb them).
    /// NaN or infinite angles give NaN.
    ///
    /// ```
    /// use quat_core::{EulerSeq, Quat};
    /// // transforms3d: euler2quat(1, 2, 3, 'ryxz') = [0.435953, 0.310622, -0.718287, 0.444435]
    /// let q = Quat::from_euler(EulerSeq::INTRINSIC_YXZ, [1.0f64, 2.0, 3.0]);
    /// assert!((q.w - 0.435953).abs() < 1e-6 && (q.x - 0.310622).abs() < 1e-6);
    /// assert!((q.y + 0.718287).abs() < 1e-6 && (q.z - 0.444435).abs() < 1e-6);
    /// ```
    #[inline]
    pub fn from_euler(seq: EulerSeq, angles: [T; 3]) -> Self {
        // In f32 the three sin/cos roundings and two product stages add up to just over 2 eps;
        // in f64 (exact products of f32 inputs, sin/cos to 1/2 ulp of f64) one final rounding
        // remains. For f64 the conversions are the identity.
        let q = euler_product(
            seq,
            [angles[0].to_f64(), angles[1].to_f64(), angles[2].to_f64()],
        );
        Self::new(
            T::from_f64(q.w),
            T::from_f64(q.x),
            T::from_f64(q.y),
            T::from_f64(q.z),
        )
    }

    /// Euler angles `[a, b, c]` of the rotation in convention `seq` (the inverse of
    /// [`Quat::from_euler`]), and a gimbal-lock flag. Bernardes & Viollet 2022 (PLOS ONE 17(11),
    /// e0276302), as in scipy's `as_euler`: the quaternion is permuted (and for Tait-Bryan
    /// sequences turned by 45 degrees) into `(a, b, c, d)`, the middle angle is
    /// `2 atan2(hypot(c, d), hypot(a, b))` (minus `pi/2` for Tait-Bryan, evaluated as
    /// `2 atan2(hypot(c, d) - hypot(a, b), hypot(c, d) + hypot(a, b))`), and the outer angles are
    /// `atan2(b, a) -+ atan2(d, c)`, each evaluated as one `atan2` of the complex product
    /// `(a + ib)(c -+ id)`, so no wrapping of a sum is needed. Intrinsic sequences are the reversed
    /// extrinsic ones.
    ///
    /// Ranges: first and third angles in `(-pi, pi]`; the middle angle in `[0, pi]` for proper
    /// Euler sequences and `[-pi/2, pi/2]` for Tait-Bryan. The result matches scipy's `as_euler`
    /// away from gimbal lock.
    ///
    /// Gimbal lock (middle angle within 1 eps of 0 or pi for proper sequences, of `+-pi/2` for
    /// Tait-Bryan): only the sum or difference of the outer angles is defined there, so, as
    /// scipy does, the third angle is set to 0, the first takes the whole rotation, and the flag
    /// is `true`. The threshold is 1 eps (scipy's is 1e-7 rad): setting the third angle to 0 moves
    /// the rotation by at most twice the distance to the lock, so the result still rebuilds the
    /// input rotation within the bound below. At a distance of a few eps from the lock the input's
    /// own rounding decides the outer angles, which are then not meaningful on their own, but the
    /// rotation is.
    ///
    /// Accuracy: the middle angle within 2 eps (absolute); `from_euler(seq, angles)` within 5 eps
    /// (rotation angle) of the input everywhere, exact gimbal lock included. The input need not be
    /// unit length (the formulas are scale-invariant). NaN, infinite or zero input gives NaN
    /// angles and `false`; see [`Quat::try_to_euler`].
    ///
    /// ```
    /// use quat_core::{EulerSeq, Quat};
    /// use core::f64::consts::FRAC_PI_2;
    /// // scipy: R.from_rotvec([0, 0, pi/2]).as_euler('zxy') == [pi/2, 0, 0]
    /// let q = Quat::from_rotvec([0.0, 0.0, FRAC_PI_2]);
    /// let (a, locked) = q.to_euler(EulerSeq::EXTRINSIC_ZXY);
    /// assert!((a[0] - FRAC_PI_2).abs() < 1e-15 && a[1].abs() < 1e-15 && a[2].abs() < 1e-15);
    /// assert!(!locked);
    /// // Pitch exactly 90 degrees: locked, the third angle is 0, the rotation is kept.
    /// let q = Quat::from_euler(EulerSeq::INTRINSIC_ZYX, [0.3, FRAC_PI_2, 0.2]);
    /// let (a, locked) = q.to_euler(EulerSeq::INTRINSIC_ZYX);
    /// assert!(locked && a[2] == 0.0 && (a[0] - 0.1).abs() < 1e-15);
    /// ```
    #[inline]
    pub fn to_euler(self, seq: EulerSeq) -> ([T; 3], bool) {
        self.try_to_euler(seq).unwrap_or(([T::NAN; 3], false))
    }

    /// As [`Quat::to_euler`], but `None` when the quaternion is zero or not finite.
    ///
    /// ```
    /// use quat_core::{EulerSeq, Quat};
    /// assert!(Quat::<f32>::new(0.0, 0.0, 0.0, 0.0).try_to_euler(EulerSeq::EXTRINSIC_XYZ).is_none());
    /// ```
    #[inline]
    pub fn try_to_euler(self, seq: EulerSeq) -> Option<([T; 3], bool)> {
        if !self.is_finite() {
            return None;
        }
        let m = self
            .w
            .abs()
            .max(self.x.abs())
            .max(self.y.abs())
            .max(self.z.abs());
        if m == T::ZERO {
            return None;
        }
        // The outer angles use products of components: rescale (rarely) so that they neither
        // overflow nor lose precision to underflow. Division by m keeps every ratio.
        let mm = m * m;
        let q = if mm > T::MAX / T::from_f64(16.0) || mm < T::MIN_POSITIVE / T::EPSILON {
            self / m
        } else {
            self
        };
        let EulerPlan {
            i,
            j,
            k,
            intrinsic,
            proper,
            positive,
        } = EulerPlan::new(seq);
        let e = if positive { T::ONE } else { -T::ONE };
        let (qi, qj, qk) = (comp(q, i), comp(q, j), e * comp(q, k));
        let (a, b, c, d) = if proper {
            (q.w, qi, qj, qk)
        } else {
            (q.w - qj, qi + qk, qj + q.w, qk - qi)
        };
        let n_ab = a.hypot(b);
        let n_cd = c.hypot(d);
        // Tait-Bryan: 2 atan2(n_cd, n_ab) - pi/2 = 2 atan2(n_cd - n_ab, n_cd + n_ab) (the tangent
        // of x - pi/4), which avoids the rounded pi/2 and rounds a small angle near 0.
        let middle = if proper {
            T::TWO * n_cd.atan2(n_ab)
        } else {
            T::TWO * (n_cd - n_ab).atan2(n_cd + n_ab)
        };
        // Within 1 eps of 0 (or pi) the middle angle cannot resolve the outer ones.
        let tol = T::EPSILON * T::HALF;
        let lock_zero = n_cd <= tol * n_ab;
        let lock_pi = n_ab <= tol * n_cd;
        let locked = lock_zero || lock_pi;
        // (first, third) of the extrinsic sequence; Tait-Bryan sequences flip the third by e.
        let (first, third) = if locked {
            // Only one combination of the outer angles is defined: with the third angle 0 it
            // is the first. Near 0 it is 2 theta+ = arg((a + ib)^2); near pi, third - first =
            // 2 theta- = arg((c + id)^2).
            let whole = if lock_zero {
                (T::TWO * a * b).atan2((a - b) * (a + b))
            } else if intrinsic {
                (T::TWO * c * d).atan2((c - d) * (c + d))
            } else {
                -(T::TWO * c * d).atan2((c - d) * (c + d))
            };
            if !intrinsic {
                (whole, T::ZERO)
            } else if proper {
                (T::ZERO, whole)
            } else {
                (T::ZERO, e * whole)
            }
        } else {
            let first = (b * c - a * d).atan2(a * c + b * d);
            let third = (b * c + a * d).atan2(a * c - b * d);
            (first, if proper { third } else { e * third })
        };
        let (first, third) = (wrap(first), wrap(third));
        let angles = if intrinsic {
            [third, middle, first]
        } else {
            [first, middle, third]
        };
        Some((angles, locked))
    }
}
