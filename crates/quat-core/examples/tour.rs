//! A tour of quat-core: one rotation through every representation, and the hard cases.
//!
//! `cargo run -p quat-core --example tour`

use core::f64::consts::{FRAC_PI_2, PI};
use quat_core::{batch, EulerSeq, Quat, Rigid};

fn main() {
    let seq = EulerSeq::INTRINSIC_ZYX;
    let q = Quat::from_euler(seq, [0.3, -1.2, 2.5]);
    println!("quaternion (w, x, y, z): {:?}", q.to_wxyz());
    println!("matrix (row-major):      {:?}", q.to_matrix());
    let (axis, angle) = q.to_axis_angle();
    println!("axis, angle:             {axis:?}, {angle}");
    println!("rotation vector:         {:?}", q.to_rotvec());
    println!("MRP:                     {:?}", q.to_mrp());
    println!(
        "spherical (angle, azimuth, elevation): {:?}",
        q.to_spherical()
    );
    let (angles, locked) = q.to_euler(seq);
    println!("Euler {seq}: {angles:?} (gimbal lock: {locked})");

    // The hard bands: exactly 180 degrees, gimbal lock, tiny slerp angles.
    let half_turn = Quat::from_axis_angle([1.0, 1.0, 0.0], PI);
    let back = Quat::from_matrix(&half_turn.to_matrix());
    println!(
        "180 deg through a matrix: error {:e} rad",
        back.angle_between(half_turn)
    );
    let locked_q = Quat::from_euler(seq, [0.4, FRAC_PI_2, 0.1]);
    let (a, flag) = locked_q.to_euler(seq);
    let rebuilt = Quat::from_euler(seq, a);
    println!(
        "pitch 90 deg: {a:?} locked={flag}, round trip error {:e} rad",
        rebuilt.angle_between(locked_q)
    );
    let tiny = Quat::from_rotvec([1e-9, 0.0, 0.0]);
    let mid = Quat::identity().slerp(tiny, 0.5);
    println!(
        "slerp halfway over 1e-9 rad: rotation vector {:?}",
        mid.to_rotvec()
    );

    // Rigid displacements and the homogeneous matrix.
    let t = Rigid::new(q, [1.0, 2.0, 3.0]);
    println!(
        "rigid point [1, 0, 0] -> {:?}",
        t.transform_point([1.0, 0.0, 0.0])
    );
    println!("homogeneous: {:?}", t.to_homogeneous());

    // Batch kernels over slices, on the best instruction set of this CPU.
    let rows = [q.to_wxyz(), half_turn.to_wxyz(), locked_q.to_wxyz()];
    let mut out = [[0.0; 3]; 3];
    let mut gimbal = [false; 3];
    let n = batch::quat_to_euler(&rows, batch::Order::Wxyz, seq, &mut out, Some(&mut gimbal))
        .expect("lengths match");
    println!(
        "batch Euler on the {} path: {out:?}, {n} locked {gimbal:?}",
        batch::active_path()
    );
}
