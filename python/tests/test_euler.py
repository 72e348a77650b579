"""as_euler against scipy for all 24 conventions, both orders, float32 and float64, gimbal lock."""

import warnings

import numpy as np
import pytest
from conftest import from_xyzw, random_quats, rot, tol
from scipy.spatial.transform import Rotation

import quatkit as qk

AXES = ["xyz", "xzy", "yxz", "yzx", "zxy", "zyx", "xyx", "xzx", "yxy", "yzy", "zxz", "zyz"]
SEQS = AXES + [s.upper() for s in AXES]
assert len(SEQS) == 24


def is_proper(seq):
    return seq[0].lower() == seq[2].lower()


def scipy_euler(q, order, seq, degrees=False):
    return rot(q, order).as_euler(seq, degrees=degrees, suppress_warnings=True)


def rotation_err(angles, seq, q, order, degrees=False):
    """Angle between the rotation of our Euler angles (built by scipy) and the quaternion."""
    r = Rotation.from_euler(
        seq, np.asarray(angles, dtype=np.float64).reshape(-1, 3), degrees=degrees
    )
    return (r.inv() * rot(q, order)).magnitude()


def wrapped(d, period=2 * np.pi):
    return (d + period / 2) % period - period / 2


def near_gimbal(mid, seq, margin):
    if is_proper(seq):
        return (np.abs(mid) < margin) | (np.abs(mid - np.pi) < margin)
    return np.abs(np.abs(mid) - np.pi / 2) < margin


@pytest.mark.parametrize("seq", SEQS)
def test_as_euler_vs_scipy(seq, order, dtype):
    q = random_quats(2000, SEQS.index(seq), order, dtype)
    got = qk.as_euler(q, seq, order=order)
    assert got.shape == (2000, 3) and got.dtype == dtype
    want = scipy_euler(q, order, seq)
    t = tol(dtype)
    # Middle angle: well conditioned everywhere.
    np.testing.assert_allclose(got[:, 1], want[:, 1], atol=8 * t)
    # First and third: compare where not near gimbal lock (ill-conditioned there).
    ok = ~near_gimbal(want[:, 1], seq, 1e-4 if dtype == np.float64 else 1e-2)
    assert ok.mean() > 0.98
    np.testing.assert_allclose(wrapped(got[ok] - want[ok]), 0, atol=64 * t)
    # Every row: the angles describe the same rotation.
    assert rotation_err(got, seq, q, order).max() < 16 * t
    # Ranges.
    assert np.all(np.abs(got[:, [0, 2]]) <= np.pi + t)
    if is_proper(seq):
        assert np.all((got[:, 1] >= 0) & (got[:, 1] <= np.pi))
    else:
        assert np.all(np.abs(got[:, 1]) <= np.pi / 2)


@pytest.mark.parametrize("seq", SEQS)
def test_as_euler_gimbal(seq, order):
    """Exact and near gimbal lock: scipy's rule (third angle 0), same rotation, the mask."""
    rng = np.random.default_rng(1)
    first = rng.uniform(-np.pi, np.pi, 50)
    mids = [0.0, np.pi] if is_proper(seq) else [np.pi / 2, -np.pi / 2]
    rows = []
    for m in mids:
        for d in [0.0, 1e-12, -1e-9, 1e-6]:
            ang = np.stack(
                [first, np.full_like(first, m + d), rng.uniform(-np.pi, np.pi, 50)], axis=-1
            )
            rows.append(Rotation.from_euler(seq, ang).as_quat())
    q = from_xyzw(np.concatenate(rows), order)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", qk.GimbalLockWarning)
        got = qk.as_euler(q, seq, order=order)
    assert rotation_err(got, seq, q, order).max() < 1e-12
    # Exactly locked quaternions: the mask says so, and the third angle is 0.
    mid = "xyz"["xyz".index(seq[1].lower())]
    e_mid = np.zeros(4)
    e_mid[1 + "xyz".index(mid)] = 1.0
    if is_proper(seq):
        # identity (middle 0) and 180 degrees about an axis perpendicular to the first (middle pi)
        locked_wxyz = np.array([[1.0, 0, 0, 0], e_mid])
    else:
        # 90 degrees about the middle axis, either way (unnormalised: exact)
        locked_wxyz = np.array([[1.0, 0, 0, 0] + e_mid, [1.0, 0, 0, 0] - e_mid])
    locked = locked_wxyz if order == "wxyz" else np.roll(locked_wxyz, -1, axis=-1)
    angles, mask = qk.as_euler(locked, seq, order=order, return_gimbal=True)
    assert mask.dtype == bool and mask.all()
    np.testing.assert_array_equal(angles[:, 2], 0)
    assert rotation_err(angles, seq, locked, order).max() < 1e-15
    np.testing.assert_allclose(angles, scipy_euler(locked, order, seq), atol=1e-15)
    # Random rotations are not locked.
    _, mask = qk.as_euler(random_quats(100, 2, order), seq, order=order, return_gimbal=True)
    assert not mask.any()


def test_gimbal_warning_once_per_call():
    q = np.array([[1.0, 0, 1, 0], [1.0, 0, 1, 0], [1.0, 0, 0, 0]])
    with pytest.warns(qk.GimbalLockWarning, match="2 of 3") as rec:
        qk.as_euler(q, "xyz")
    assert len(rec) == 1
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        qk.as_euler(q, "xyz", return_gimbal=True)
        qk.as_euler(q[2:], "xyz")  # no lock, no warning
    _, g = qk.as_euler(q[0], "xyz", return_gimbal=True)
    assert isinstance(g, np.bool_) and g


def test_as_euler_degrees(order):
    q = random_quats(100, 3, order)
    np.testing.assert_allclose(
        qk.as_euler(q, "ZYX", degrees=True, order=order),
        scipy_euler(q, order, "ZYX", degrees=True),
        atol=1e-10,
    )


def test_as_euler_aliases():
    q = random_quats(50, 4)
    np.testing.assert_array_equal(qk.as_euler(q, "sxyz"), qk.as_euler(q, "xyz"))
    np.testing.assert_array_equal(qk.as_euler(q, "rzyx"), qk.as_euler(q, "ZYX"))


@pytest.mark.parametrize("bad", ["xy", "xyw", "xYz", "xxy", "qxyz", "rXYZ", "", "xyzx"])
def test_as_euler_bad_seq(bad):
    with pytest.raises(ValueError, match="Euler"):
        qk.as_euler(random_quats(3, 0), bad)
    with pytest.raises(ValueError):
        qk.as_euler(np.zeros((0, 4)), bad)


def test_as_euler_nan_rows():
    q = random_quats(20, 5)
    q[7] = np.nan
    got = qk.as_euler(q, "zyx")
    assert np.isnan(got[7]).all()
    good = np.delete(np.arange(20), 7)
    # (the NaN row's lane group takes the scalar path: same values within an ulp or two)
    np.testing.assert_allclose(got[good], qk.as_euler(q[good], "zyx"), rtol=0, atol=1e-15)
    with pytest.raises(ValueError, match=r"1 invalid row.*first at row 7"):
        qk.as_euler(q, "zyx", errors="raise")


def test_as_euler_single_and_nd(order):
    q = random_quats(24, 6, order).reshape(2, 3, 4, 4)
    got = qk.as_euler(q, "zxz", order=order)
    assert got.shape == (2, 3, 4, 3)
    np.testing.assert_array_equal(
        got.reshape(-1, 3), qk.as_euler(q.reshape(-1, 4), "zxz", order=order)
    )
    one = qk.as_euler(q[0, 0, 0], "zxz", order=order)
    assert one.shape == (3,)
    np.testing.assert_allclose(one, got[0, 0, 0], rtol=0, atol=1e-15)
