"""Generate the bundled sample log ``sample.tum``, deterministically:
``python -m quatkit.data.make_sample``.

A 2000-row TUM trajectory at 100 Hz (stamps with 4 decimals, as in TUM RGB-D ground truth) whose
orientation yaws through +-180 degrees, rolls and pitches, and passes near pitch 90 degrees, with
the quirks real logs have:

* sign flips: a stretch canonicalised to w >= 0 (as EuRoC / evo write it, so it flips when w
  crosses 0) and a few isolated rows negated;
* a gap: 1.5 s of missing rows (a mocap dropout);
* a duplicate stamp (two rows with the same time, slightly different poses);
* an unsorted pair (two neighbouring rows swapped);
* quaternions rounded to 4 decimals (6 in the second half), so |q| - 1 is up to ~1e-4.
"""

from __future__ import annotations

import os
import sys

import numpy as np

N_ROWS = 2000


def _quat_zyx(yaw, pitch, roll):
    """w, x, y, z of the intrinsic Z-Y'-X'' rotation (Hamilton, body->world)."""
    cy, sy = np.cos(yaw / 2), np.sin(yaw / 2)
    cp, sp = np.cos(pitch / 2), np.sin(pitch / 2)
    cr, sr = np.cos(roll / 2), np.sin(roll / 2)
    return np.stack(
        [
            cr * cp * cy + sr * sp * sy,
            sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy,
        ],
        axis=-1,
    )


def make(n: int = N_ROWS, seed: int = 20240501):
    """-> (stamp strings, positions (n,3), quaternions (n,4) as x y z w), with the quirks."""
    rng = np.random.default_rng(seed)
    m = n + 150 + 1  # rows before cutting the gap
    k = np.arange(m)
    t_s = 1305031102.1753 + k * 0.01
    u = k / m
    yaw = 2.2 * np.pi * u - 1.1 * np.pi  # sweeps through +-180 degrees
    pitch = 0.45 * np.pi * np.sin(2 * np.pi * 1.5 * u)  # peaks at 81 degrees
    pitch[(u > 0.70) & (u < 0.74)] = np.pi / 2 - 1e-4  # a stretch at gimbal lock
    roll = 0.4 * np.sin(2 * np.pi * 4 * u)
    q = _quat_zyx(yaw, pitch, roll)
    pos = np.stack([np.cos(2 * np.pi * u), np.sin(2 * np.pi * u), 0.1 * u], axis=1) + rng.normal(
        0, 1e-3, (m, 3)
    )

    # sign quirks: first quarter canonicalised (w >= 0), a few rows negated
    first = k < m // 4
    q[first] *= np.where(q[first, :1] < 0, -1.0, 1.0)
    for i in rng.choice(np.arange(m // 4, m), 6, replace=False):
        q[i] = -q[i]

    # gap: drop 150 rows (1.5 s) in the middle
    keep = np.ones(m, bool)
    keep[900:1050] = False
    t_s, q, pos = t_s[keep], q[keep], pos[keep]
    stamps = [f"{x:.4f}" for x in t_s]

    # duplicate stamp: row 400 repeats row 399's time (then one row fewer to keep n)
    stamps[400] = stamps[399]
    # unsorted pair: rows 1500 and 1501 swapped
    for a in (stamps, q, pos):
        a[1500], a[1501] = (
            (a[1501].copy(), a[1500].copy()) if isinstance(a, np.ndarray) else (a[1501], a[1500])
        )
    stamps, q, pos = stamps[:n], q[:n], pos[:n]

    # rounding: 4 decimals in the first half, 6 in the second
    h = n // 2
    q[:h] = np.round(q[:h], 4)
    q[h:] = np.round(q[h:], 6)
    q += 0.0  # no "-0" in the file
    pos = np.round(pos, 4)
    return stamps, pos, q[:, [1, 2, 3, 0]]


def write(path: str, n: int = N_ROWS) -> None:
    stamps, pos, qxyzw = make(n)
    with open(path, "w", newline="\n") as f:
        f.write("# quatkit sample log (python -m quatkit.data.make_sample): TUM, camera->world\n")
        f.write("# timestamp tx ty tz qx qy qz qw\n")
        for s, p, q in zip(stamps, pos, qxyzw):
            vals = [repr(float(v)) for v in (*p, *q)]
            f.write(" ".join([s] + [v[:-2] if v.endswith(".0") else v for v in vals]) + "\n")


if __name__ == "__main__":
    out = (
        sys.argv[1]
        if len(sys.argv) > 1
        else os.path.join(os.path.dirname(os.path.abspath(__file__)), "sample.tum")
    )
    write(out)
    print(out)
