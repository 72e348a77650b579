"""Where quatkit.transform is more accurate than scipy's Rotation, measured against 40-digit
references (mpmath): Euler round trips near gimbal lock, and relative angles of rotations a tiny
angle apart."""

import warnings

import mpmath as mp
import numpy as np
import pytest
from scipy.spatial.transform import Rotation as SciRotation

from quatkit.transform import Rotation

mp.mp.dps = 40
EPS = np.finfo(np.float64).eps


def _mp(q):
    return [mp.mpf(float(x)) for x in q]


def _relative_angle(p, q):
    """The exact angle between the rotations of the float quaternions ``p`` and ``q``:
    ``2 atan2(|p ^ q|, |p . q|)``, independent of their norms."""
    p, q = _mp(p), _mp(q)
    dot = sum(a * b for a, b in zip(p, q))
    wedge = [p[i] * q[j] - p[j] * q[i] for i in range(4) for j in range(i + 1, 4)]
    return 2 * mp.atan2(mp.sqrt(sum(x * x for x in wedge)), abs(dot))


def _exact_euler_quat(seq, angles):
    """The quaternion (scalar-last) of Euler angles, composed in mpmath."""
    q = [mp.mpf(0), mp.mpf(0), mp.mpf(0), mp.mpf(1)]
    for axis, angle in zip(seq, angles):
        half = mp.mpf(float(angle)) / 2
        e = [mp.mpf(0)] * 3 + [mp.cos(half)]
        e["xyz".index(axis.lower())] = mp.sin(half)
        a, b = (q, e) if seq.isupper() else (e, q)
        ax, ay, az, aw = a
        bx, by, bz, bw = b
        q = [
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
            aw * bw - ax * bx - ay * by - az * bz,
        ]
    return q


def _round_trip_error(cls, seq, angles):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        back = cls.from_euler(seq, angles).as_euler(seq)
    q = cls.from_euler(seq, back).as_quat()
    return float(_relative_angle(q, _exact_euler_quat(seq, angles)))


@pytest.mark.parametrize("seq", ["ZYX", "xyz", "ZXZ"])
@pytest.mark.parametrize("delta", [1e-7, 1e-8, 1e-9])
def test_euler_round_trip_near_gimbal_lock(seq, delta):
    # Middle angle delta away from the lock (pi/2 for Tait-Bryan, 0 for proper sequences):
    # scipy sets the third angle to 0 within 1e-7 of the lock and loses about delta; quat-core's
    # threshold is a few eps, so the round trip stays within a few eps.
    rng = np.random.default_rng(7)
    lock = 0.0 if seq[0].lower() == seq[2].lower() else np.pi / 2
    ours, scipys = 0.0, 0.0
    for _ in range(10):
        angles = np.array(
            [rng.uniform(-3, 3), lock - delta * rng.uniform(0.5, 1), rng.uniform(-3, 3)]
        )
        ours = max(ours, _round_trip_error(Rotation, seq, angles))
        scipys = max(scipys, _round_trip_error(SciRotation, seq, angles))
    assert ours <= 8 * EPS
    assert scipys > 0.1 * delta  # the difference this test shows: scipy's loss


def test_approx_equal_decides_at_tiny_angles():
    # Two rotations theta = 1e-9 ... 1e-13 apart, and atol 1e-6 (relative) either side of the exact
    # angle between the stored quaternions: quat-core's relative angle (no product, no
    # cancellation) decides every case; scipy's (p^-1 q).magnitude() has an absolute error of an
    # ulp, a relative one of up to 1e-3 at 1e-13, and decides many wrongly.
    rng = np.random.default_rng(1)
    wrong = {Rotation: 0, SciRotation: 0}
    for theta in (1e-9, 1e-11, 1e-13):
        for _ in range(20):
            p = SciRotation.random(rng=rng).as_quat()
            axis = rng.normal(size=3)
            q = (
                SciRotation.from_quat(p)
                * SciRotation.from_rotvec(theta * axis / np.linalg.norm(axis))
            ).as_quat()
            for cls in wrong:
                a, b = cls.from_quat(p), cls.from_quat(q)
                exact = _relative_angle(a.as_quat(), b.as_quat())
                below = bool(a.approx_equal(b, atol=float(exact * (1 - 1e-6))))
                above = bool(a.approx_equal(b, atol=float(exact * (1 + 1e-6))))
                wrong[cls] += below + (not above)
    assert wrong[Rotation] == 0
    assert wrong[SciRotation] > 10
