//! What a log's quaternions mean: Hamilton or JPL, direction, and named world/body frames.
//!
//! The pipeline's internal form is a Hamilton quaternion `[w, x, y, z]`, body -> world (it turns a
//! vector given in body axes into world axes).
//!
//! - JPL: with the storage fixed, a JPL quaternion's numbers are the conjugate of the Hamilton
//!   quaternion of the same rotation (Sommer et al. 2018), so switching is a conjugation.
//! - world -> body: the inverse rotation, also a conjugation (JPL and world -> body cancel).
//! - Frames: world ENU, NED, NWU; body FLU, FRD, RDF (camera: x right, y down, z forward). A change
//!   of presets is a constant product on each side, exact to 2 eps:
//!   `q_out = q(W_out <- W_in) * q_in * q(B_in <- B_out)`, and positions `p_out = M(W_out <- W_in) p`.

use crate::{Error, Result};
use quat_core::{Mat3, Quat};

quat_core::vocab! {
    /// The multiplication convention of stored quaternions: `"hamilton"` or `"jpl"`.
    #[derive(Default)]
    pub enum Convention("convention", "quaternion convention") {
        /// `ij = k` (the default; ROS, PX4, Eigen, scipy).
        #[default]
        Hamilton = "hamilton",
        /// `ij = -k` (JPL/Shuster; Kalibr, MSCKF).
        Jpl = "jpl",
    }
}

quat_core::vocab! {
    /// Which way the stored rotation maps: `"body->world"` or `"world->body"`.
    #[derive(Default)]
    pub enum Direction("direction", "rotation direction") {
        /// Body axes to world axes (the default; ROS tf child -> parent, PX4, TUM, EuRoC).
        #[default]
        BodyToWorld = "body->world",
        /// World axes to body axes (COLMAP, camera extrinsics).
        WorldToBody = "world->body",
    }
}

/// Whether stored quaternions of `convention` and `direction` are the conjugates of the
/// internal form (an involution: the same test converts both ways).
pub fn conjugated(convention: Convention, direction: Direction) -> bool {
    (convention == Convention::Jpl) != (direction == Direction::WorldToBody)
}

/// Conjugates every row in place (`[w, x, y, z]`).
pub fn conjugate_rows(q: &mut [[f64; 4]]) {
    for r in q {
        *r = Quat::from_wxyz(*r).conjugate().to_wxyz();
    }
}

/// World presets: the frame's axes (columns) in ENU.
const WORLD: [(&str, Mat3<f64>); 3] = [
    ("ENU", [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]),
    ("NED", [[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]]),
    ("NWU", [[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]),
];

/// Body presets: the frame's axes (columns) in FLU.
const BODY: [(&str, Mat3<f64>); 3] = [
    ("FLU", [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]),
    ("FRD", [[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]]),
    ("RDF", [[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]]),
];

/// A world/body preset pair such as NED/FRD.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Frames {
    world: usize,
    body: usize,
}

impl Frames {
    /// `"WORLD/BODY"` (case-insensitive; `-` also separates): NED/FRD, ENU/FLU, ...
    pub fn parse(s: &str) -> Result<Self> {
        let up = s.to_ascii_uppercase().replace('-', "/");
        let bad = || {
            Error::Usage(format!(
                "frames: expected WORLD/BODY with WORLD in ENU, NED, NWU and BODY in FLU, FRD, RDF \
                 (e.g. NED/FRD or ENU/FLU), not {s:?}"
            ))
        };
        let (w, b) = up.split_once('/').ok_or_else(bad)?;
        let world = WORLD.iter().position(|(n, _)| *n == w).ok_or_else(bad)?;
        let body = BODY.iter().position(|(n, _)| *n == b).ok_or_else(bad)?;
        Ok(Frames { world, body })
    }

    /// `"NED/FRD"` and so on.
    pub fn name(self) -> String {
        format!("{}/{}", WORLD[self.world].0, BODY[self.body].0)
    }
}

fn mul(a: &Mat3<f64>, b: &Mat3<f64>) -> Mat3<f64> {
    let mut m = [[0.0; 3]; 3];
    for (i, row) in m.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = (0..3).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    m
}

fn transpose(a: &Mat3<f64>) -> Mat3<f64> {
    let mut m = [[0.0; 3]; 3];
    for (i, row) in m.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = a[j][i];
        }
    }
    m
}

/// The constant products that change frames from `src` to `dst`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrameChange {
    left: Quat<f64>,
    right: Quat<f64>,
    m: Mat3<f64>,
}

impl FrameChange {
    /// `None` when the frames are the same (nothing to do).
    pub fn new(src: Frames, dst: Frames) -> Option<Self> {
        if src == dst {
            return None;
        }
        let m = mul(&transpose(&WORLD[dst.world].1), &WORLD[src.world].1);
        let r = mul(&transpose(&BODY[src.body].1), &BODY[dst.body].1);
        Some(FrameChange {
            left: Quat::from_matrix(&m),
            right: Quat::from_matrix(&r),
            m,
        })
    }

    /// Applies the change to quaternion rows and positions in place.
    pub fn apply(&self, q: &mut [[f64; 4]], p: Option<&mut [[f64; 3]]>) {
        for r in q {
            *r = (self.left * Quat::from_wxyz(*r) * self.right).to_wxyz();
        }
        for v in p.into_iter().flatten() {
            let x = *v;
            *v = [0, 1, 2].map(|i| self.m[i][0] * x[0] + self.m[i][1] * x[1] + self.m[i][2] * x[2]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ned_frd_to_enu_flu() {
        let c = FrameChange::new(
            Frames::parse("ned/frd").unwrap(),
            Frames::parse("ENU-FLU").unwrap(),
        )
        .unwrap();
        // Identity in NED/FRD (nose north, belly down) is yaw +90 degrees in ENU/FLU.
        let mut q = [[1.0, 0.0, 0.0, 0.0]];
        let mut p = [[1.0, 2.0, 3.0]];
        c.apply(&mut q, Some(&mut p));
        let h = 0.5f64.sqrt();
        assert!((q[0][0].abs() - h).abs() < 1e-15 && (q[0][3].abs() - h).abs() < 1e-15);
        assert_eq!(p[0], [2.0, 1.0, -3.0]);
        assert!(Frames::parse("NED").is_err());
        assert!(FrameChange::new(
            Frames::parse("NED/FRD").unwrap(),
            Frames::parse("NED/FRD").unwrap()
        )
        .is_none());
        assert!(conjugated(Convention::Jpl, Direction::BodyToWorld));
        assert!(!conjugated(Convention::Jpl, Direction::WorldToBody));
    }
}
