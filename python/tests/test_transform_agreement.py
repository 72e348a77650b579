"""quatkit.transform gives scipy's values where scipy's own tests only check properties: the
rotation spline's curve and rates, Davenport angles about arbitrary axes, align_vectors with
weights and its sensitivity, and the mean over axes."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation as SciRotation
from scipy.spatial.transform import RotationSpline as SciSpline

from quatkit.transform import Rotation, RotationSpline


def same_rotations(a, b, tol):
    """Whether two arrays of unit quaternions are the same rotations within about ``tol``
    radians (the rotation angle between q and p is about 2 |q - p| for q . p > 0)."""
    d = np.minimum(np.linalg.norm(a - b, axis=-1), np.linalg.norm(a + b, axis=-1))
    return np.max(2 * d) <= tol


@pytest.mark.parametrize("n", [2, 3, 50, 1001])
def test_rotation_spline_matches_scipy(n):
    rng = np.random.default_rng(n)
    times = np.cumsum(rng.uniform(0.2, 2.0, n))
    keys = SciRotation.random(n, rng=rng).as_quat()
    ours = RotationSpline(times, Rotation.from_quat(keys))
    theirs = SciSpline(times, SciRotation.from_quat(keys))
    at = np.concatenate([rng.uniform(times[0] - 1, times[-1] + 1, 200), times])
    assert same_rotations(ours(at).as_quat(), theirs(at).as_quat(), 1e-12)
    for order in (1, 2):
        np.testing.assert_allclose(ours(at, order), theirs(at, order), rtol=1e-9, atol=1e-9)


@pytest.mark.parametrize("order", ["e", "i"])
def test_davenport_arbitrary_axes_match_scipy(order):
    rng = np.random.default_rng(3)
    for _ in range(20):
        n2 = rng.normal(size=3)
        n2 /= np.linalg.norm(n2)
        # n1 and n3 perpendicular to n2, at any angle to each other.
        n1, n3 = (np.cross(n2, rng.normal(size=3)) for _ in range(2))
        axes = np.stack([n1 / np.linalg.norm(n1), n2, n3 / np.linalg.norm(n3)])
        q = SciRotation.random(100, rng=rng).as_quat()
        ours = Rotation.from_quat(q).as_davenport(axes, order)
        theirs = SciRotation.from_quat(q).as_davenport(axes, order)
        np.testing.assert_allclose(ours, theirs, atol=1e-10)
        back = Rotation.from_davenport(axes, order, ours).as_quat()
        assert same_rotations(back, q, 1e-13)


def test_align_vectors_weighted_matches_scipy():
    rng = np.random.default_rng(5)
    b = rng.normal(size=(30, 3))
    a = SciRotation.random(rng=rng).apply(b) + 0.01 * rng.normal(size=(30, 3))
    w = rng.uniform(0.1, 2.0, 30)
    r, rssd, sens = Rotation.align_vectors(a, b, w, return_sensitivity=True)
    r0, rssd0, sens0 = SciRotation.align_vectors(a, b, w, return_sensitivity=True)
    assert same_rotations(r.as_quat(), r0.as_quat(), 1e-13)
    np.testing.assert_allclose(rssd, rssd0, rtol=1e-10)
    np.testing.assert_allclose(sens, sens0, rtol=1e-10)


def test_mean_over_axes_matches_scipy():
    rng = np.random.default_rng(6)
    q = SciRotation.random(24, rng=rng).as_quat().reshape(2, 3, 4, 4)
    w = rng.uniform(0.5, 1.5, (2, 3, 4))
    for axis in (None, 0, 1, 2, (0, 2), (1, 2)):
        ours = Rotation.from_quat(q).mean(weights=w, axis=axis).as_quat()
        theirs = SciRotation.from_quat(q).mean(weights=w, axis=axis).as_quat()
        assert same_rotations(ours, theirs, 1e-12)
