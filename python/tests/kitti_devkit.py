"""A line-by-line transcription of the KITTI odometry devkit's ``calcSequenceErrors``
(``evaluate_odometry.cpp``), the oracle of the segment metric.

The devkit keeps poses as double 4x4 matrices, the distances along the path as ``float`` and
the errors as ``float``. Here the errors are double (so that they can be compared to 1e-9; the
devkit's are these rounded to float, 6e-8 relative), and ``dist_dtype`` chooses the distances'
type (``np.float32`` as the devkit, ``np.float64`` as quatkit), so a test can check that both
pick the same segments on the data it uses.
"""

from __future__ import annotations

import numpy as np

LENGTHS = (100.0, 200.0, 300.0, 400.0, 500.0, 600.0, 700.0, 800.0)
STEP_SIZE = 10  # every second at 10 Hz


def trajectory_distances(poses, dist_dtype=np.float32):
    dist = [dist_dtype(0.0)]
    for i in range(1, len(poses)):
        d = poses[i - 1][:3, 3] - poses[i][:3, 3]
        dist.append(dist_dtype(float(dist[i - 1]) + np.sqrt(d @ d)))
    return dist


def last_frame_from_segment_length(dist, first_frame, length):
    for i in range(first_frame, len(dist)):
        if dist[i] > dist[first_frame] + type(dist[0])(length):
            return i
    return -1


def rotation_error(e):
    d = 0.5 * (e[0, 0] + e[1, 1] + e[2, 2] - 1.0)
    return float(np.arccos(max(min(d, 1.0), -1.0)))


def translation_error(e):
    return float(np.sqrt(e[0, 3] ** 2 + e[1, 3] ** 2 + e[2, 3] ** 2))


def calc_sequence_errors(poses_gt, poses_result, dist_dtype=np.float32):
    """Per segment: (first_frame, last_frame, r_err / len (rad/m), t_err / len (m/m), len)."""
    err = []
    dist = trajectory_distances(poses_gt, dist_dtype)
    for first_frame in range(0, len(poses_gt), STEP_SIZE):
        for length in LENGTHS:
            last_frame = last_frame_from_segment_length(dist, first_frame, length)
            if last_frame == -1:
                continue
            delta_gt = np.linalg.inv(poses_gt[first_frame]) @ poses_gt[last_frame]
            delta_result = np.linalg.inv(poses_result[first_frame]) @ poses_result[last_frame]
            pose_error = np.linalg.inv(delta_result) @ delta_gt
            r_err = rotation_error(pose_error)
            t_err = translation_error(pose_error)
            err.append((first_frame, last_frame, r_err / length, t_err / length, length))
    return err


def sequence_score(err):
    """The leaderboard's two numbers: mean translational error (%) and rotational (deg/100 m)."""
    t = np.mean([e[3] for e in err])
    r = np.mean([e[2] for e in err])
    return 100.0 * t, 100.0 * np.degrees(r)


def poses(p, R):
    """4x4 matrices from positions (n, 3) and rotation matrices (n, 3, 3)."""
    m = np.zeros((len(p), 4, 4))
    m[:, :3, :3] = R
    m[:, :3, 3] = p
    m[:, 3, 3] = 1.0
    return m
