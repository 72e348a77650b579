//! Fixed-layout decoders of the orientation message types, straight from the serialised bytes.
//!
//! Two wire formats:
//! - ROS 1: little-endian, packed (no padding); a string is a `u32` length and the bytes; the
//!   header is `seq u32, stamp.sec u32, stamp.nsec u32, frame_id`.
//! - ROS 2 (CDR, XCDR1): a 4-byte encapsulation header (`00 01` little-endian, `00 00`
//!   big-endian), then every primitive aligned to its size counted from the end of that header;
//!   a string is a `u32` length that includes the NUL; the header is `stamp.sec i32,
//!   stamp.nanosec u32, frame_id` (no seq).
//!
//! Only the fields up to the orientation (and the pose's position) are read; the rest of the
//! message (covariances, twist, ...) is not needed. Quaternions are returned `[w, x, y, z]` from
//! the stored `x, y, z, w`, bit for bit.

/// The serialisation of a connection's messages.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Wire {
    /// ROS 1 serialisation.
    Ros1,
    /// ROS 2 CDR.
    Cdr,
}

/// The message types decoded here.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// geometry_msgs/PoseStamped.
    PoseStamped,
    /// geometry_msgs/PoseWithCovarianceStamped.
    PoseWithCovarianceStamped,
    /// geometry_msgs/TransformStamped.
    TransformStamped,
    /// geometry_msgs/QuaternionStamped.
    QuaternionStamped,
    /// nav_msgs/Odometry.
    Odometry,
    /// sensor_msgs/Imu (its orientation; NaN when `orientation_covariance[0] == -1`).
    Imu,
    /// tf2_msgs/TFMessage (many transforms per message).
    TfMessage,
}

/// The type names decoded here, as ROS 1 spells them (ROS 2 inserts `/msg/`).
pub const SUPPORTED: [(&str, Kind); 7] = [
    ("geometry_msgs/PoseStamped", Kind::PoseStamped),
    (
        "geometry_msgs/PoseWithCovarianceStamped",
        Kind::PoseWithCovarianceStamped,
    ),
    ("geometry_msgs/TransformStamped", Kind::TransformStamped),
    ("geometry_msgs/QuaternionStamped", Kind::QuaternionStamped),
    ("nav_msgs/Odometry", Kind::Odometry),
    ("sensor_msgs/Imu", Kind::Imu),
    ("tf2_msgs/TFMessage", Kind::TfMessage),
];

/// `pkg/msg/Type` or `pkg/Type` -> `pkg/Type`.
pub fn normalise_type(name: &str) -> String {
    name.replacen("/msg/", "/", 1)
}

impl Kind {
    /// The kind of a (normalised) type name, if decoded here.
    pub fn of(type_name: &str) -> Option<Kind> {
        SUPPORTED
            .iter()
            .find(|(n, _)| *n == type_name)
            .map(|(_, k)| *k)
    }
}

/// One decoded orientation: header stamp (ns), `[w, x, y, z]`, position when the type has one.
#[derive(Clone, Debug, PartialEq)]
pub struct Sample {
    /// `header.stamp` in int64 ns.
    pub stamp: i64,
    /// The rotation, `[w, x, y, z]`.
    pub q: [f64; 4],
    /// The position or translation.
    pub p: Option<[f64; 3]>,
}

/// One transform of a TFMessage (or a TransformStamped).
#[derive(Clone, Debug, PartialEq)]
pub struct Transform {
    /// `header.frame_id`.
    pub parent: String,
    /// `child_frame_id`.
    pub child: String,
    /// The stamp, rotation and translation.
    pub sample: Sample,
}

/// A read cursor over one message.
struct Cur<'a> {
    b: &'a [u8],
    pos: usize,
    /// Where CDR alignment counts from (after the encapsulation header).
    base: usize,
    wire: Wire,
    big: bool,
}

/// Why a message could not be decoded (the caller adds the file, topic and message number).
pub type DecodeError = String;

impl<'a> Cur<'a> {
    fn new(b: &'a [u8], wire: Wire) -> Result<Self, DecodeError> {
        let mut c = Cur {
            b,
            pos: 0,
            base: 0,
            wire,
            big: false,
        };
        if wire == Wire::Cdr {
            match b.get(..4) {
                Some([0, 1, _, _]) => {}
                Some([0, 0, _, _]) => c.big = true,
                Some(h) => {
                    return Err(format!(
                        "CDR encapsulation {:02x}{:02x} is not plain CDR (00 00 or 00 01)",
                        h[0], h[1]
                    ))
                }
                None => return Err(format!("{} bytes: shorter than a CDR header", b.len())),
            }
            c.pos = 4;
            c.base = 4;
        }
        Ok(c)
    }

    fn take<const N: usize>(&mut self) -> Result<[u8; N], DecodeError> {
        if self.wire == Wire::Cdr {
            let off = self.pos - self.base;
            self.pos = self.base + off.div_ceil(N) * N;
        }
        let end = self.pos + N;
        let s = self.b.get(self.pos..end).ok_or_else(|| {
            format!(
                "truncated: {} bytes, a field needs bytes up to {end}",
                self.b.len()
            )
        })?;
        self.pos = end;
        let mut a: [u8; N] = s.try_into().expect("slice of N bytes");
        if self.big {
            a.reverse();
        }
        Ok(a)
    }

    fn u32(&mut self) -> Result<u32, DecodeError> {
        Ok(u32::from_le_bytes(self.take::<4>()?))
    }

    fn f64(&mut self) -> Result<f64, DecodeError> {
        Ok(f64::from_le_bytes(self.take::<8>()?))
    }

    fn string(&mut self) -> Result<String, DecodeError> {
        let n = self.u32()? as usize;
        let end = self
            .pos
            .checked_add(n)
            .filter(|&e| e <= self.b.len())
            .ok_or_else(|| {
                format!(
                    "truncated: a string of {n} bytes at byte {} of {}",
                    self.pos,
                    self.b.len()
                )
            })?;
        let mut s = &self.b[self.pos..end];
        self.pos = end;
        if self.wire == Wire::Cdr {
            s = s.strip_suffix(&[0]).unwrap_or(s);
        }
        Ok(String::from_utf8_lossy(s).into_owned())
    }

    fn skip_string(&mut self) -> Result<(), DecodeError> {
        self.string().map(|_| ())
    }

    /// `header`: the stamp in ns and the frame id.
    fn header(&mut self) -> Result<(i64, String), DecodeError> {
        let sec = match self.wire {
            Wire::Ros1 => {
                self.u32()?; // seq
                i64::from(self.u32()?)
            }
            Wire::Cdr => i64::from(self.u32()? as i32),
        };
        let nsec = i64::from(self.u32()?);
        let frame = self.string()?;
        Ok((sec * 1_000_000_000 + nsec, frame))
    }

    fn vec3(&mut self) -> Result<[f64; 3], DecodeError> {
        Ok([self.f64()?, self.f64()?, self.f64()?])
    }

    /// A `geometry_msgs/Quaternion` (x, y, z, w) as `[w, x, y, z]`.
    fn quat(&mut self) -> Result<[f64; 4], DecodeError> {
        let [x, y, z] = self.vec3()?;
        Ok([self.f64()?, x, y, z])
    }

    fn transform_stamped(&mut self) -> Result<Transform, DecodeError> {
        let (stamp, parent) = self.header()?;
        let child = self.string()?;
        let p = self.vec3()?;
        let q = self.quat()?;
        Ok(Transform {
            parent,
            child,
            sample: Sample {
                stamp,
                q,
                p: Some(p),
            },
        })
    }
}

/// Decodes one message of a single-orientation kind (not [`Kind::TfMessage`]).
pub fn sample(kind: Kind, wire: Wire, data: &[u8]) -> Result<Sample, DecodeError> {
    let mut c = Cur::new(data, wire)?;
    if kind == Kind::TransformStamped {
        return Ok(c.transform_stamped()?.sample);
    }
    let (stamp, _) = c.header()?;
    if matches!(kind, Kind::Odometry) {
        c.skip_string()?; // child_frame_id
    }
    let (q, p) = match kind {
        Kind::PoseStamped | Kind::PoseWithCovarianceStamped | Kind::Odometry => {
            let p = c.vec3()?;
            (c.quat()?, Some(p))
        }
        Kind::QuaternionStamped => (c.quat()?, None),
        Kind::Imu => {
            let q = c.quat()?;
            // REP 145: a covariance of -1 in its first element says "no orientation estimate".
            if c.f64()? == -1.0 {
                ([f64::NAN; 4], None)
            } else {
                (q, None)
            }
        }
        Kind::TransformStamped | Kind::TfMessage => unreachable!("handled above / by tf()"),
    };
    Ok(Sample { stamp, q, p })
}

/// Decodes one TFMessage (or one TransformStamped) into its transforms.
pub fn transforms(kind: Kind, wire: Wire, data: &[u8]) -> Result<Vec<Transform>, DecodeError> {
    let mut c = Cur::new(data, wire)?;
    if kind == Kind::TransformStamped {
        return Ok(vec![c.transform_stamped()?]);
    }
    let n = c.u32()? as usize;
    // Each transform takes at least 60 bytes: refuse a corrupt count before allocating.
    if n > data.len() / 60 + 1 {
        return Err(format!(
            "a TFMessage of {} bytes cannot hold {n} transforms",
            data.len()
        ));
    }
    (0..n).map(|_| c.transform_stamped()).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ros1_pose(sec: u32, nsec: u32, frame: &str, p: [f64; 3], xyzw: [f64; 4]) -> Vec<u8> {
        let mut b = Vec::new();
        b.extend(7u32.to_le_bytes());
        b.extend(sec.to_le_bytes());
        b.extend(nsec.to_le_bytes());
        b.extend((frame.len() as u32).to_le_bytes());
        b.extend(frame.as_bytes());
        for v in p.iter().chain(&xyzw) {
            b.extend(v.to_le_bytes());
        }
        b
    }

    #[test]
    fn ros1_pose_stamped() {
        let b = ros1_pose(5, 7, "map", [1.0, 2.0, 3.0], [0.1, 0.2, 0.3, 0.9]);
        let s = sample(Kind::PoseStamped, Wire::Ros1, &b).unwrap();
        assert_eq!(s.stamp, 5_000_000_007);
        assert_eq!(s.q, [0.9, 0.1, 0.2, 0.3]);
        assert_eq!(s.p, Some([1.0, 2.0, 3.0]));
        let err = sample(Kind::PoseStamped, Wire::Ros1, &b[..b.len() - 1]).unwrap_err();
        assert!(err.contains("truncated"), "{err}");
    }

    #[test]
    fn cdr_alignment_after_the_frame_id() {
        // header: sec, nanosec, "ab\0" (len 3) -> 4+4+4+3 = 15 bytes after the encapsulation,
        // padded to 16 before the first f64.
        let mut b = vec![0, 1, 0, 0];
        b.extend((-2i32).to_le_bytes());
        b.extend(9u32.to_le_bytes());
        b.extend(3u32.to_le_bytes());
        b.extend(b"ab\0");
        b.push(0xee); // padding
        for v in [1.0f64, 2.0, 3.0, 0.0, 0.0, 0.0, 1.0] {
            b.extend(v.to_le_bytes());
        }
        let s = sample(Kind::PoseStamped, Wire::Cdr, &b).unwrap();
        assert_eq!(s.stamp, -2_000_000_000 + 9);
        assert_eq!(s.q, [1.0, 0.0, 0.0, 0.0]);
        assert_eq!(s.p, Some([1.0, 2.0, 3.0]));
        b[1] = 7;
        assert!(sample(Kind::PoseStamped, Wire::Cdr, &b)
            .unwrap_err()
            .contains("encapsulation"));
    }

    #[test]
    fn type_names() {
        assert_eq!(
            Kind::of(&normalise_type("geometry_msgs/msg/PoseStamped")),
            Some(Kind::PoseStamped)
        );
        assert_eq!(Kind::of("std_msgs/String"), None);
    }
}
