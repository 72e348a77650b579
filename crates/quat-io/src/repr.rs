//! The representation grammar, one owner for the API and the command line:
//! `quat[:wxyz|:xyzw]`, `matrix`, `mrp`, `rotvec[:deg]`, `axis_angle[:deg]`,
//! `euler:SEQ[:deg][:unwrap]` (SEQ as scipy: `ZYX` intrinsic, `zyx` extrinsic, or transforms3d's
//! `sxyz`/`rzyx`). `:rad` and `:wrap` name the defaults; `unwrap` is for time series.
//!
//! ```
//! use quat_io::Repr;
//! let r = Repr::parse("euler:ZYX:deg:unwrap").unwrap();
//! assert_eq!(r.columns(), ["1_Z [deg]", "2_Y [deg]", "3_X [deg]"]);
//! assert!(Repr::parse("euler").is_err());
//! ```

use quat_core::batch::Order;
use quat_core::EulerSeq;

/// A rotation representation named by a string.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Repr {
    /// Quaternion components in `order`.
    Quat(Order),
    /// Row-major 3x3 matrix, 9 numbers.
    Matrix,
    /// Modified Rodrigues parameters, 3 numbers.
    Mrp,
    /// Axis times angle, 3 numbers.
    Rotvec {
        /// Degrees instead of radians.
        deg: bool,
    },
    /// Unit axis and angle, 4 numbers.
    AxisAngle {
        /// Degrees instead of radians.
        deg: bool,
    },
    /// Three Euler angles.
    Euler {
        /// The sequence.
        seq: EulerSeq,
        /// Degrees instead of radians.
        deg: bool,
        /// Unwrapped over time (no jumps of a full turn between rows).
        unwrap: bool,
    },
}

/// The grammar, for error messages and help texts.
pub const GRAMMAR: &str =
    "quat[:wxyz|:xyzw], matrix, mrp, rotvec[:deg], axis_angle[:deg], euler:SEQ[:deg][:unwrap]";

impl Repr {
    /// Parses a representation string; the error is one line naming the grammar.
    pub fn parse(s: &str) -> Result<Self, String> {
        let bad = |why: &str| format!("unknown representation {s:?}{why}; valid: {GRAMMAR}");
        let mut parts = s.split(':');
        let kind = parts.next().unwrap_or_default();
        let rest: Vec<&str> = parts.collect();
        let mut deg = None;
        let mut unwrap = None;
        let mut flags = |allowed_unwrap: bool, list: &[&str]| -> Result<(), String> {
            for &f in list {
                match f {
                    "deg" | "rad" if deg.is_none() => deg = Some(f == "deg"),
                    "unwrap" | "wrap" if allowed_unwrap && unwrap.is_none() => {
                        unwrap = Some(f == "unwrap")
                    }
                    _ => return Err(bad(&format!(" (flag {f:?})"))),
                }
            }
            Ok(())
        };
        match kind {
            "quat" => match rest.as_slice() {
                [] | ["wxyz"] => Ok(Repr::Quat(Order::Wxyz)),
                ["xyzw"] => Ok(Repr::Quat(Order::Xyzw)),
                _ => Err(bad(" (a quaternion order is wxyz or xyzw)")),
            },
            "matrix" | "mrp" if rest.is_empty() => Ok(if kind == "matrix" {
                Repr::Matrix
            } else {
                Repr::Mrp
            }),
            "rotvec" | "axis_angle" => {
                flags(false, &rest)?;
                let deg = deg.unwrap_or(false);
                Ok(if kind == "rotvec" {
                    Repr::Rotvec { deg }
                } else {
                    Repr::AxisAngle { deg }
                })
            }
            "euler" => {
                let (seq, flag_list) = rest
                    .split_first()
                    .ok_or_else(|| bad(" (give the sequence, e.g. euler:ZYX)"))?;
                let seq = EulerSeq::parse(seq).map_err(|e| bad(&format!(" ({e})")))?;
                flags(true, flag_list)?;
                Ok(Repr::Euler {
                    seq,
                    deg: deg.unwrap_or(false),
                    unwrap: unwrap.unwrap_or(false),
                })
            }
            _ => Err(bad("")),
        }
    }

    /// Numbers per row.
    pub fn width(self) -> usize {
        match self {
            Repr::Quat(_) | Repr::AxisAngle { .. } => 4,
            Repr::Matrix => 9,
            Repr::Mrp | Repr::Rotvec { .. } | Repr::Euler { .. } => 3,
        }
    }

    /// Column names for a table.
    pub fn columns(self) -> Vec<String> {
        let unit = |deg: bool| if deg { "deg" } else { "rad" };
        match self {
            Repr::Quat(o) => match o {
                Order::Wxyz => ["qw", "qx", "qy", "qz"],
                Order::Xyzw => ["qx", "qy", "qz", "qw"],
            }
            .map(String::from)
            .into(),
            Repr::Matrix => (1..=3)
                .flat_map(|i| (1..=3).map(move |j| format!("r{i}{j}")))
                .collect(),
            Repr::Mrp => ["mrp_x", "mrp_y", "mrp_z"].map(String::from).into(),
            Repr::Rotvec { .. } => ["rx", "ry", "rz"].map(String::from).into(),
            Repr::AxisAngle { deg } => vec![
                "axis_x".into(),
                "axis_y".into(),
                "axis_z".into(),
                format!("angle [{}]", unit(deg)),
            ],
            Repr::Euler { seq, deg, .. } => {
                let s = seq.to_string();
                s.chars()
                    .enumerate()
                    .map(|(k, a)| format!("{}_{a} [{}]", k + 1, unit(deg)))
                    .collect()
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grammar() {
        assert_eq!(Repr::parse("quat:xyzw"), Ok(Repr::Quat(Order::Xyzw)));
        assert_eq!(Repr::parse("rotvec:deg"), Ok(Repr::Rotvec { deg: true }));
        assert!(matches!(
            Repr::parse("euler:zyx:rad:unwrap"),
            Ok(Repr::Euler {
                deg: false,
                unwrap: true,
                ..
            })
        ));
        for bad in [
            "",
            "quat:wxy",
            "matrix:deg",
            "rotvec:unwrap",
            "euler:xxy",
            "euler:ZYX:deg:deg",
            "eul",
        ] {
            let e = Repr::parse(bad).unwrap_err();
            assert!(e.contains("valid: quat"), "{e}");
        }
        assert_eq!(Repr::parse("matrix").unwrap().columns().len(), 9);
        assert_eq!(
            Repr::parse("axis_angle:deg").unwrap().columns()[3],
            "angle [deg]"
        );
    }
}
