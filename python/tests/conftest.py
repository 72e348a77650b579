"""Shared helpers: scipy as the oracle, quaternion comparisons up to sign."""

import os

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

ORDERS = ("wxyz", "xyzw")
DTYPES = (np.float64, np.float32)

# Tolerances against the float64 oracle on the same (rounded) inputs.
TOL = {np.dtype(np.float64): 1e-12, np.dtype(np.float32): 2e-6}


def tol(dtype):
    return TOL[np.dtype(dtype)]


def to_xyzw(q, order):
    q = np.asarray(q)
    return q if order == "xyzw" else np.roll(q, -1, axis=-1)


def from_xyzw(q, order):
    q = np.asarray(q)
    return q if order == "xyzw" else np.roll(q, 1, axis=-1)


def rot(q, order):
    """scipy Rotation(s) of quaternions in `order` (computed in float64)."""
    q = np.asarray(q, dtype=np.float64)
    return Rotation.from_quat(to_xyzw(q, order).reshape(-1, 4))


def rot_angle_err(a, b, order):
    """Angle of the relative rotation between quaternion arrays `a` and `b` (float64), per row."""
    a = np.asarray(a, dtype=np.float64).reshape(-1, 4)
    b = np.asarray(b, dtype=np.float64).reshape(-1, 4)
    ra, rb = rot(a, order), rot(b, order)
    return (ra.inv() * rb).magnitude()


def same_up_to_sign(a, b):
    """`b` with each row's sign chosen to match `a` (for comparing q with -q)."""
    a = np.asarray(a, dtype=np.float64)
    b = np.asarray(b, dtype=np.float64)
    s = np.where(np.sum(a * b, axis=-1, keepdims=True) < 0, -1.0, 1.0)
    return b * s


def random_quats(n, seed=0, order="wxyz", dtype=np.float64):
    """Random unit quaternions (float64 Shoemake, then rounded to dtype), shape (n, 4)."""
    r = Rotation.random(n, rng=np.random.default_rng(seed))
    return from_xyzw(r.as_quat(), order).astype(dtype)


@pytest.fixture(params=ORDERS)
def order(request):
    return request.param


@pytest.fixture(params=DTYPES, ids=["f64", "f32"])
def dtype(request):
    return np.dtype(request.param)


if os.environ.get("SCIPY_ARRAY_API"):
    # scipy's own fixture (its backends, chosen as scipy's suite chooses them, e.g.
    # SCIPY_ARRAY_API='["array_api_strict", "torch"]', its skip marks and its checks that a
    # result is of the test's kind), for scipy's tests run against quatkit (scipy_suite.py).
    from scipy.conftest import xp  # noqa: F401
else:

    @pytest.fixture
    def xp():
        """The array namespace of scipy's array-API tests (scipy_suite.py): numpy, unless
        SCIPY_ARRAY_API names others."""
        return np
