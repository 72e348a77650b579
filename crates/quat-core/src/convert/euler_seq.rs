//! Euler-angle conventions: the axes, the frame (extrinsic or intrinsic), the 24 sequences and
//! their string forms (scipy's and transforms3d's). The conversions are in `euler`.

use crate::Real;
use core::fmt;
use core::str::FromStr;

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

pub(crate) const fn same(a: Axis, b: Axis) -> bool {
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

    /// How far a middle angle (radians, in this sequence's range) is from gimbal lock:
    /// `pi/2 - |b|` for Tait-Bryan, `min(|b|, pi - |b|)` for proper sequences; 0 at the lock.
    /// "Near gimbal lock" everywhere in quatkit means this distance within a band (the log
    /// tools' default is half a degree). Exact for angles from the conversion's range (the
    /// differences of floats within a factor 2 of each other are exact).
    ///
    /// ```
    /// use quat_core::EulerSeq;
    /// let d = EulerSeq::INTRINSIC_ZYX.lock_distance(89.9f64.to_radians());
    /// assert!((d.to_degrees() - 0.1).abs() < 1e-12);
    /// let d = EulerSeq::INTRINSIC_ZXZ.lock_distance(179.0f64.to_radians());
    /// assert!((d.to_degrees() - 1.0).abs() < 1e-12);
    /// ```
    pub fn lock_distance<T: Real>(self, middle: T) -> T {
        let b = middle.abs();
        if self.is_proper() {
            b.min(T::PI - b)
        } else {
            T::FRAC_PI_2 - b
        }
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
