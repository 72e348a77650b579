"""Every public array function on arbitrary shapes, dtypes, strides and values: a result or a
documented exception (ValueError, TypeError; the GimbalLockWarning is a warning), never a crash,
a hang, or another exception (a Rust panic would surface as a RuntimeError)."""

import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import quatkit as qk

DTYPES = [np.float64, np.float32, np.float16, np.int64, np.int8, np.uint16, np.bool_, np.complex128]
VALUES = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True, width=64),
    st.sampled_from([0.0, -0.0, 1.0, -1.0, 1e-300, 1e300, 5e-324, np.pi]),
)


@st.composite
def arrays(draw, trailing):
    """An array whose last dimension is usually `trailing` (sometimes not), any leading shape, any
    dtype, and often not C-contiguous."""
    last = draw(st.sampled_from([trailing] * 4 + [0, 1, 2, 3, 5, 9]))
    lead = draw(hnp.array_shapes(min_dims=0, max_dims=3, min_side=0, max_side=4))
    shape = lead + ((last,) if last is not None else ())
    dtype = draw(st.sampled_from(DTYPES))
    with np.errstate(all="ignore"):  # NaN or 1e300 cast to an integer: whatever numpy makes
        a = draw(hnp.arrays(np.float64, shape, elements=VALUES)).astype(dtype)
    kind = draw(st.sampled_from(["c", "f", "strided", "list"]))
    if kind == "f":
        a = np.asfortranarray(a)
    elif kind == "strided" and a.ndim:
        a = np.repeat(a, 2, axis=0)[::2]
    elif kind == "list":
        return a.tolist()
    return a


OK = (ValueError, TypeError)
ORDER = st.sampled_from(["wxyz", "xyzw"])
ERRORS = st.sampled_from(["propagate", "raise"])


def call(f, *args, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            r = f(*args, **kw)
        except OK:
            return None
    for x in r if isinstance(r, tuple) else (r,):
        assert isinstance(x, (np.ndarray, np.generic, bool, qk.UnflipState)), type(x)
    return r


FUZZ = settings(max_examples=60, deadline=None, suppress_health_check=list(HealthCheck))

ONE_QUAT = {
    "angle": lambda q, o, e: call(qk.angle, q, order=o, errors=e),
    "as_axis_angle": lambda q, o, e: call(qk.as_axis_angle, q, order=o, errors=e),
    "as_euler": lambda q, o, e: call(qk.as_euler, q, "ZYX", order=o, errors=e, return_gimbal=True),
    "as_matrix": lambda q, o, e: call(qk.as_matrix, q, order=o, errors=e),
    "as_mrp": lambda q, o, e: call(qk.as_mrp, q, order=o, errors=e),
    "as_rotvec": lambda q, o, e: call(qk.as_rotvec, q, True, order=o, errors=e),
    "canonical": lambda q, o, e: call(qk.canonical, q, order=o, errors=e),
    "conjugate": lambda q, o, e: call(qk.conjugate, q, order=o),
    "inverse": lambda q, o, e: call(qk.inverse, q, order=o, errors=e),
    "is_valid": lambda q, o, e: call(qk.is_valid, q, order=o),
    "mean": lambda q, o, e: call(qk.mean, q, order=o, errors=e),
    "normalize": lambda q, o, e: call(qk.normalize, q, order=o, errors=e),
    "unflip": lambda q, o, e: call(qk.unflip, q, order=o, return_state=True),
    "convert": lambda q, o, e: call(qk.convert, q, f"quat:{o}", "euler:zyx:deg"),
}


@pytest.mark.parametrize("name", sorted(ONE_QUAT))
def test_one_quaternion_functions(name):
    @FUZZ
    @given(arrays(4), ORDER, ERRORS)
    def run(q, order, errors):
        ONE_QUAT[name](q, order, errors)

    run()


TWO = {
    "angle_between": lambda a, b, c, o: call(qk.angle_between, a, b, order=o),
    "multiply": lambda a, b, c, o: call(qk.multiply, a, b, order=o),
    "slerp": lambda a, b, c, o: call(qk.slerp, a, b, c, order=o),
    "rotate": lambda a, b, c, o: call(qk.rotate, a, c, order=o),
    "from_axis_angle": lambda a, b, c, o: call(qk.from_axis_angle, c, b, order=o),
}


@pytest.mark.parametrize("name", sorted(TWO))
def test_two_argument_functions(name):
    @FUZZ
    @given(arrays(4), arrays(4), arrays(3), ORDER)
    def run(a, b, c, order):
        TWO[name](a, b, c, order)

    run()


VECTORS = {
    "from_rotvec": (3, lambda v: call(qk.from_rotvec, v, True)),
    "from_mrp": (3, lambda v: call(qk.from_mrp, v)),
    "from_euler": (3, lambda v: call(qk.from_euler, v, "xyz", True)),
    "from_matrix": (3, lambda v: call(qk.from_matrix, v)),
    "from_matrix_nearest": (3, lambda v: call(qk.from_matrix, v, nearest=True, errors="raise")),
}


@pytest.mark.parametrize("name", sorted(VECTORS))
def test_vector_inputs(name):
    trailing, f = VECTORS[name]

    @FUZZ
    @given(arrays(trailing))
    def run(v):
        if name.startswith("from_matrix") and isinstance(v, np.ndarray) and v.ndim:
            v = v[..., None] * np.ones(3)  # (..., 3, 3) whatever v's dtype
        f(v)

    run()


@FUZZ
@given(
    st.lists(st.integers(-(2**62), 2**62), max_size=12),
    arrays(4),
    st.lists(st.integers(-(2**62), 2**62), max_size=12),
    st.sampled_from(["slerp", "nlerp", "nearest", "bogus"]),
)
def test_resample(times, q, new_times, method):
    call(
        qk.resample,
        np.array(times, dtype=np.int64),
        q,
        np.array(new_times, dtype=np.int64),
        method=method,
    )
    call(qk.resample, np.array(times, dtype=np.float64) * 1e-9, q, np.sort(new_times) * 1e-9)
