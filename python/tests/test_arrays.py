"""Array rules: dtypes, shapes, strides, empty arrays, out=, bad input, errors="raise"."""

import numpy as np
import pytest
from conftest import random_quats

import quatkit as qk

UNARY = [qk.inverse, qk.normalize, qk.canonical, qk.conjugate]


def euler(q, **k):
    return qk.as_euler(q, "zyx", **k)


def out_shape(f, q):
    return q.shape[:-1] if f is qk.angle else q.shape[:-1] + (3,) if f is euler else q.shape


FUNCS = UNARY + [qk.angle, euler]


# ---------------------------------------------------------------------------- dtypes


@pytest.mark.parametrize("f", FUNCS)
@pytest.mark.parametrize("dt", [np.float32, np.float64])
def test_dtype_kept(f, dt):
    q = random_quats(10, 0, dtype=dt)
    assert f(q).dtype == dt


@pytest.mark.parametrize("f", FUNCS)
@pytest.mark.parametrize("dt", [np.int8, np.int32, np.int64, np.uint16])
def test_integers_become_float64(f, dt):
    q = np.array([[1, 0, 0, 0], [0, 1, 0, 0]], dtype=dt)
    r = f(q)
    assert r.dtype == np.float64
    np.testing.assert_array_equal(r, f(q.astype(np.float64)))


def test_lists_and_python_ints():
    assert qk.normalize([[2, 0, 0, 0]]).dtype == np.float64
    np.testing.assert_array_equal(qk.normalize([2, 0, 0, 0]), [1, 0, 0, 0])


@pytest.mark.parametrize("f", FUNCS)
@pytest.mark.parametrize("dt", [np.float16, np.complex128, bool, object, "U3"])
def test_other_dtypes_type_error(f, dt):
    q = np.ones((3, 4)).astype(dt)
    with pytest.raises(TypeError, match="dtype"):
        f(q)


def test_mixed_dtypes():
    p32 = random_quats(5, 1, dtype=np.float32)
    p64 = random_quats(5, 2)
    assert qk.multiply(p32, p32).dtype == np.float32
    assert qk.multiply(p32, p64).dtype == np.float64
    assert qk.multiply(p32, np.array([1, 0, 0, 0])).dtype == np.float64
    assert qk.rotate(p32, np.ones((5, 3), np.float32)).dtype == np.float32
    assert qk.rotate(p32, np.ones((5, 3))).dtype == np.float64
    with pytest.raises(TypeError):
        qk.rotate(p32, np.ones((5, 3), dtype=complex))


# ---------------------------------------------------------------------------- shapes


@pytest.mark.parametrize("f", FUNCS)
@pytest.mark.parametrize("shape", [(4,), (1, 4), (7, 4), (2, 3, 4), (2, 1, 5, 4)])
def test_leading_shapes(f, shape):
    n = int(np.prod(shape[:-1]))
    q = random_quats(n, 3).reshape(shape)
    r = f(q)
    assert np.shape(r) == out_shape(f, q)
    flat = f(q.reshape(-1, 4))
    np.testing.assert_allclose(np.reshape(r, flat.shape), flat, rtol=0, atol=1e-15)


@pytest.mark.parametrize("f", FUNCS)
@pytest.mark.parametrize("shape", [(0, 4), (3, 0, 4), (0, 0, 4)])
def test_empty(f, shape):
    q = np.zeros(shape)
    r = f(q)
    assert r.shape == out_shape(f, q) and r.dtype == np.float64
    assert f(q.astype(np.float32)).dtype == np.float32


def test_empty_binary():
    assert qk.multiply(np.zeros((0, 4)), np.zeros((0, 4))).shape == (0, 4)
    assert qk.multiply(np.ones(4), np.zeros((0, 4))).shape == (0, 4)
    assert qk.rotate(np.ones(4), np.zeros((0, 3))).shape == (0, 3)
    assert qk.rotate(np.zeros((0, 4)), np.zeros((0, 3))).shape == (0, 3)
    assert qk.angle_between(np.zeros((0, 4)), np.zeros((0, 4))).shape == (0,)
    r, g = qk.as_euler(np.zeros((0, 4)), "xyz", return_gimbal=True)
    assert r.shape == (0, 3) and g.shape == (0,)


@pytest.mark.parametrize("f", FUNCS)
@pytest.mark.parametrize("shape", [(3,), (5, 3), (2, 5), (), (4, 4, 1)])
def test_wrong_trailing_shape(f, shape):
    q = np.ones(shape)
    with pytest.raises(ValueError) as e:
        f(q)
    assert r"(..., 4)" in str(e.value) and str(shape) in str(e.value)


def test_wrong_trailing_shape_binary():
    with pytest.raises(ValueError, match=r"`v` must have shape \(\.\.\., 3\), got \(5, 4\)"):
        qk.rotate(random_quats(5, 0), np.ones((5, 4)))
    with pytest.raises(ValueError, match=r"`q` must have shape \(\.\.\., 4\), got \(5, 3\)"):
        qk.multiply(random_quats(5, 0), np.ones((5, 3)))
    with pytest.raises(ValueError, match="broadcast"):
        qk.rotate(random_quats(5, 0), np.ones((4, 3)))


# ---------------------------------------------------------------------------- strides


def layouts(q):
    """The same values in other memory layouts."""
    big = np.zeros((q.shape[0] * 2, 8))
    big[::2, 1:8:2] = q
    ro = q.copy()
    ro.flags.writeable = False
    return {
        "strided": big[::2, 1:8:2],
        "fortran": np.asfortranarray(q),
        "negative": np.flip(np.flip(q, 0).copy(), 0),
        "negative_cols": np.flip(np.flip(q, 1).copy(), 1),
        "readonly": ro,
        "transposed": q.T.copy().T,
        "broadcast": np.broadcast_to(q[:1], q.shape),
    }


@pytest.mark.parametrize("f", FUNCS)
@pytest.mark.parametrize(
    "layout",
    ["strided", "fortran", "negative", "negative_cols", "readonly", "transposed", "broadcast"],
)
def test_layouts(f, layout):
    q = random_quats(9, 4)
    if layout == "broadcast":
        q = np.broadcast_to(q[:1], q.shape).copy()
    x = layouts(q)[layout]
    np.testing.assert_array_equal(x, q)
    if layout not in ("readonly", "broadcast"):
        assert not x.flags.c_contiguous or layout == "transposed"
    np.testing.assert_array_equal(f(x), f(q))


def test_layouts_binary():
    p, q = random_quats(9, 5), random_quats(9, 6)
    v = np.random.default_rng(0).normal(size=(9, 3))
    for name, x in layouts(p).items():
        if name == "broadcast":
            continue
        np.testing.assert_array_equal(qk.multiply(x, q), qk.multiply(p, q))
        np.testing.assert_array_equal(qk.multiply(q, x), qk.multiply(q, p))
        np.testing.assert_array_equal(qk.rotate(x, v), qk.rotate(p, v))
    vf = np.asfortranarray(v)
    np.testing.assert_array_equal(qk.rotate(p, vf), qk.rotate(p, v))
    np.testing.assert_array_equal(qk.rotate(p, v[::-1]), qk.rotate(p, v[::-1].copy()))
    np.testing.assert_array_equal(qk.rotate(p[3], vf), qk.rotate(p[3], v))


def test_no_copy_for_contiguous_input():
    """A C-contiguous float input reaches the kernel as it is: `out=` is the only buffer."""
    q = random_quats(1000, 7)
    out = np.empty_like(q)
    r = qk.normalize(q, out=out)
    assert r is out


# ---------------------------------------------------------------------------- out=


@pytest.mark.parametrize("f", FUNCS)
def test_out(f):
    q = random_quats(6, 8)
    want = f(q)
    out = np.full(out_shape(f, q), 7.0)
    r = f(q, out=out)
    assert r is out
    np.testing.assert_array_equal(out, want)


@pytest.mark.parametrize("f", FUNCS)
def test_out_non_contiguous(f):
    q = random_quats(6, 9)
    want = f(q)
    shape = out_shape(f, q)
    big = np.zeros(shape + (2,))
    out = big[..., 0]
    assert not out.flags.c_contiguous
    assert f(q, out=out) is out
    np.testing.assert_array_equal(out, want)
    np.testing.assert_array_equal(big[..., 1], 0)


@pytest.mark.parametrize("f", UNARY)
def test_out_in_place(f):
    q = random_quats(6, 10) * 2
    want = f(q)
    assert f(q, out=q) is q
    np.testing.assert_array_equal(q, want)


def test_out_aliasing_binary():
    p, q = random_quats(6, 11), random_quats(6, 12)
    want = qk.multiply(p, q)
    qk.multiply(p, q, out=p)
    np.testing.assert_array_equal(p, want)
    v = np.random.default_rng(1).normal(size=(6, 3))
    want = qk.rotate(q, v)
    qk.rotate(q, v, out=v)
    np.testing.assert_array_equal(v, want)


@pytest.mark.parametrize("f", FUNCS)
def test_out_bad(f):
    q = random_quats(6, 13)
    shape = out_shape(f, q)
    with pytest.raises(TypeError, match="dtype"):
        f(q, out=np.empty(shape, np.float32))
    with pytest.raises(ValueError, match="shape"):
        f(q, out=np.empty((7,) + shape[1:]))
    ro = np.empty(shape)
    ro.flags.writeable = False
    with pytest.raises(ValueError, match="read-only"):
        f(q, out=ro)
    with pytest.raises(TypeError):
        f(q, out=[0.0] * 24)


def test_out_binary():
    p, q = random_quats(6, 14), random_quats(6, 15)
    out = np.empty((6, 4))
    assert qk.multiply(p, q, out=out) is out
    assert qk.multiply(p[0], q, out=out) is out
    with pytest.raises(ValueError, match=r"shape \(6, 4\), got \(5, 4\)"):
        qk.multiply(p, q, out=np.empty((5, 4)))
    out3 = np.empty((6, 3))
    assert qk.rotate(p, np.ones(3), out=out3) is out3
    ang = np.empty(6)
    assert qk.angle_between(p, q, out=ang) is ang
    g_out = np.empty((6, 3))
    r, g = qk.as_euler(p, "xyz", out=g_out, return_gimbal=True)
    assert r is g_out and g.shape == (6,)


# ---------------------------------------------------------------------------- bad values


def test_nan_rows_propagate():
    q = random_quats(17, 16)
    q[9] = [np.nan, 0, 0, 1]
    q[3] = [np.inf, 0, 0, 0]
    for f in (qk.normalize, qk.inverse, qk.angle, euler):
        r = np.asarray(f(q))
        assert np.isnan(r[9]).all(), f
        ok = np.setdiff1d(np.arange(17), [3, 9])
        assert np.isfinite(r[ok]).all()
    v = np.ones((17, 3))
    r = qk.rotate(q, v)
    assert np.isnan(r[9]).any() and np.isfinite(r[[0, 1, 2, 4]]).all()


@pytest.mark.parametrize("f", [qk.inverse, qk.normalize, qk.canonical, qk.angle, euler])
def test_errors_raise(f):
    q = random_quats(12, 17).reshape(3, 4, 4)
    assert np.shape(f(q, errors="raise")) == out_shape(f, q)
    q[1, 2] = 0.0
    q[2, 0, 1] = np.nan
    out = np.full(out_shape(f, q), 5.0)
    with pytest.raises(ValueError, match=r"2 invalid row\(s\).*first at row 6 \(index \(1, 2\)\)"):
        f(q, errors="raise", out=out)
    np.testing.assert_array_equal(out, 5.0)  # nothing written
    with pytest.raises(ValueError, match="the only row"):
        f(np.zeros(4), errors="raise")
    with pytest.raises(ValueError, match="errors must be"):
        f(q, errors="ignore")


def test_errors_raise_binary():
    p, q = random_quats(5, 18), random_quats(5, 19)
    q[4] = np.inf
    with pytest.raises(ValueError, match=r"1 invalid row\(s\).*first at row 4"):
        qk.multiply(p, q, errors="raise")
    with pytest.raises(ValueError, match=r"5 invalid row\(s\).*first at row 0"):
        qk.multiply(np.zeros(4), p, errors="raise")
    with pytest.raises(ValueError, match=r"invalid row.*first at row 4"):
        qk.angle_between(p, q, errors="raise")
    v = np.ones((5, 3))
    v[2, 1] = np.nan
    with pytest.raises(ValueError, match=r"1 invalid row\(s\).*first at row 2"):
        qk.rotate(p, v, errors="raise")


def test_bad_order():
    q = random_quats(3, 0)
    for f in FUNCS:
        with pytest.raises(ValueError, match="order must be"):
            f(q, order="xwyz")
    with pytest.raises(ValueError, match="order"):
        qk.multiply(q, q, order="WXYZ")
    with pytest.raises(ValueError, match="order"):
        qk.identity(order="zyxw")


def test_private_core_checks():
    """Direct calls of the compiled module are checked too (exceptions, never a crash)."""
    rs = qk._quatkit
    q = random_quats(4, 0)
    with pytest.raises(ValueError, match="C-contiguous"):
        rs.normalize(np.asfortranarray(q), np.empty((4, 4)), "wxyz")
    with pytest.raises(TypeError):
        rs.normalize(q.astype(np.float32), np.empty((4, 4)), "wxyz")
    with pytest.raises(ValueError, match="rows"):
        rs.normalize(q, np.empty((3, 4)), "wxyz")
    with pytest.raises(ValueError, match=r"\(\.\.\., 4\), got \(4, 3\)"):
        rs.normalize(q, np.empty((4, 3)), "wxyz")
    with pytest.raises(ValueError, match="overlap"):
        rs.normalize(q, q, "wxyz")
    with pytest.raises(ValueError, match="shape"):
        rs.compose_one(np.ones(8), q, np.empty((4, 4)), "wxyz", False)
    with pytest.raises(ValueError, match="rows"):
        rs.compose(q, q[:3].copy(), np.empty((4, 4)), "wxyz")
    with pytest.raises(ValueError, match="rows"):
        rs.quat_to_euler(q, np.empty((4, 3)), "wxyz", "xyz", np.empty(3, bool))
    with pytest.raises(TypeError):
        rs.quat_to_euler(q, np.empty((4, 3)), "wxyz", "xyz", np.empty(4, np.int8))
