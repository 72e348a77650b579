"""multiply, conjugate, inverse, normalize, canonical, rotate, angle, angle_between vs scipy."""

import numpy as np
import pytest
from conftest import from_xyzw, random_quats, rot, same_up_to_sign, to_xyzw, tol
from scipy.spatial.transform import Rotation

import quatkit as qk

N = 1000


def hamilton_ref(p, q):
    """Plain numpy Hamilton product in wxyz (float64), the sign-exact reference."""
    p = np.asarray(p, dtype=np.float64)
    q = np.asarray(q, dtype=np.float64)
    pw, px, py, pz = np.moveaxis(p, -1, 0)
    qw, qx, qy, qz = np.moveaxis(q, -1, 0)
    return np.stack(
        [
            pw * qw - px * qx - py * qy - pz * qz,
            pw * qx + px * qw + py * qz - pz * qy,
            pw * qy - px * qz + py * qw + pz * qx,
            pw * qz + px * qy - py * qx + pz * qw,
        ],
        axis=-1,
    )


def test_multiply_vs_scipy(order, dtype):
    p = random_quats(N, 1, order, dtype)
    q = random_quats(N, 2, order, dtype)
    got = qk.multiply(p, q, order=order)
    assert got.dtype == dtype and got.shape == (N, 4)
    want = from_xyzw((rot(p, order) * rot(q, order)).as_quat(), order)
    np.testing.assert_allclose(same_up_to_sign(want, got), want, atol=4 * tol(dtype))
    # Sign-exact against the plain product.
    ref = hamilton_ref(to_wxyz(p, order), to_wxyz(q, order))
    np.testing.assert_allclose(to_wxyz(got, order), ref, atol=4 * tol(dtype))


def to_wxyz(q, order):
    return q if order == "wxyz" else np.roll(q, 1, axis=-1)


def test_multiply_units():
    i, j, k = np.eye(4)[1], np.eye(4)[2], np.eye(4)[3]
    np.testing.assert_array_equal(qk.multiply(i, j), k)
    np.testing.assert_array_equal(qk.multiply(j, i), -k)
    np.testing.assert_array_equal(qk.multiply(k, k), [-1, 0, 0, 0])
    # xyzw storage: i = (1, 0, 0, 0)
    ix, jx = np.array([1.0, 0, 0, 0]), np.array([0.0, 1, 0, 0])
    np.testing.assert_array_equal(qk.multiply(ix, jx, order="xyzw"), [0, 0, 1, 0])


def test_multiply_is_q_then_p():
    """multiply(p, q) applies q first: rotate(multiply(p, q), v) == rotate(p, rotate(q, v))."""
    p, q = random_quats(50, 3), random_quats(50, 4)
    v = np.random.default_rng(5).normal(size=(50, 3))
    np.testing.assert_allclose(
        qk.rotate(qk.multiply(p, q), v), qk.rotate(p, qk.rotate(q, v)), atol=1e-13
    )


@pytest.mark.parametrize("one_side", ["p", "q"])
def test_multiply_one_against_many(order, dtype, one_side):
    many = random_quats(37, 6, order, dtype).reshape(37, 1, 4)
    one = random_quats(1, 7, order, dtype)[0]
    p, q = (one, many) if one_side == "p" else (many, one)
    got = qk.multiply(p, q, order=order)
    assert got.shape == (37, 1, 4) and got.dtype == dtype
    want = qk.multiply(
        np.broadcast_to(p, (37, 1, 4)).copy(), np.broadcast_to(q, (37, 1, 4)).copy(), order=order
    )
    np.testing.assert_allclose(got, want, atol=4 * tol(dtype))


def test_multiply_broadcast():
    p = random_quats(3, 1).reshape(3, 1, 4)
    q = random_quats(5, 2).reshape(1, 5, 4)
    got = qk.multiply(p, q)
    assert got.shape == (3, 5, 4)
    np.testing.assert_allclose(got, hamilton_ref(p, q), atol=1e-15)
    with pytest.raises(ValueError, match="broadcast"):
        qk.multiply(random_quats(3, 1), random_quats(4, 2))


def test_conjugate_inverse(order, dtype):
    q = random_quats(N, 8, order, dtype)
    c = qk.conjugate(q, order=order)
    assert c.dtype == dtype
    vec = slice(1, 4) if order == "wxyz" else slice(0, 3)
    sc = slice(0, 1) if order == "wxyz" else slice(3, 4)
    np.testing.assert_array_equal(c[:, vec], -q[:, vec])
    np.testing.assert_array_equal(c[:, sc], q[:, sc])
    inv = qk.inverse(q, order=order)
    assert inv.dtype == dtype
    want = from_xyzw(rot(q, order).inv().as_quat(), order)
    np.testing.assert_allclose(same_up_to_sign(want, inv), want, atol=4 * tol(dtype))
    # Non-unit quaternions: q * q^-1 = 1.
    q2 = (q * 3).astype(dtype)
    one = qk.multiply(q2, qk.inverse(q2, order=order), order=order)
    np.testing.assert_allclose(one, qk.identity(N, dtype=dtype, order=order), atol=8 * tol(dtype))


def test_inverse_zero_gives_nan():
    out = qk.inverse([[0.0, 0, 0, 0], [1.0, 0, 0, 0]])
    assert np.isnan(out[0]).all()
    np.testing.assert_array_equal(out[1], [1, 0, 0, 0])


def test_normalize(order, dtype):
    q = random_quats(N, 9, order, dtype) * np.linspace(1e-3, 1e3, N, dtype=dtype)[:, None]
    n = qk.normalize(q, order=order)
    assert n.dtype == dtype
    np.testing.assert_allclose(
        np.linalg.norm(n.astype(np.float64), axis=-1), 1, atol=4 * tol(dtype)
    )
    np.testing.assert_allclose(
        n, q / np.linalg.norm(q, axis=-1, keepdims=True), atol=4 * tol(dtype)
    )
    # overflow-safe
    big = np.array([[1e300, 1e300, 0.0, 0.0]])
    np.testing.assert_allclose(qk.normalize(big), [[2**-0.5, 2**-0.5, 0, 0]], rtol=1e-15)
    assert np.isnan(qk.normalize([[0.0, 0, 0, 0]])).all()


def test_canonical_vs_scipy(order, dtype):
    q = random_quats(N, 10, order, dtype)
    q[::2] *= -1
    got = qk.canonical(q, order=order)
    assert got.dtype == dtype
    want = from_xyzw(rot(q, order).as_quat(canonical=True), order)
    np.testing.assert_allclose(got, want, atol=4 * tol(dtype))
    # w == 0: the first non-zero of x, y, z is positive (exact sign flips).
    edge = np.array(
        [[0.0, -1.0, 0, 0], [0.0, 0.0, -1.0, 0.0], [0.0, 0.0, 0.0, -1.0], [0.0, 0.0, 1.0, -1.0]]
    )
    want = [[0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1], [0, 0, 1, -1]]
    np.testing.assert_array_equal(qk.canonical(edge), want)


def test_rotate_vs_scipy(order, dtype):
    q = random_quats(N, 11, order, dtype)
    v = np.random.default_rng(12).normal(size=(N, 3)).astype(dtype)
    got = qk.rotate(q, v, order=order)
    assert got.dtype == dtype and got.shape == (N, 3)
    want = rot(q, order).apply(v.astype(np.float64))
    np.testing.assert_allclose(got, want, atol=8 * tol(dtype) * np.abs(v).max())


def test_rotate_one_quat_many_vectors(order, dtype):
    q = random_quats(1, 13, order, dtype)[0]
    v = np.random.default_rng(14).normal(size=(4, 25, 3)).astype(dtype)
    got = qk.rotate(q, v, order=order)
    assert got.shape == (4, 25, 3) and got.dtype == dtype
    want = rot(q, order).apply(v.reshape(-1, 3).astype(np.float64)).reshape(4, 25, 3)
    np.testing.assert_allclose(got, want, atol=8 * tol(dtype) * np.abs(v).max())


def test_rotate_many_quats_one_vector(order):
    q = random_quats(30, 15, order)
    v = np.array([1.0, -2.0, 0.5])
    got = qk.rotate(q, v, order=order)
    assert got.shape == (30, 3)
    np.testing.assert_allclose(got, rot(q, order).apply(v), atol=1e-14)


def test_rotate_single():
    q = [np.cos(np.pi / 4), 0.0, 0.0, np.sin(np.pi / 4)]
    np.testing.assert_allclose(qk.rotate(q, [1.0, 0, 0]), [0, 1, 0], atol=4e-16)


def test_angle_vs_scipy(order, dtype):
    q = random_quats(N, 16, order, dtype)
    got = qk.angle(q, order=order)
    assert got.shape == (N,) and got.dtype == dtype
    np.testing.assert_allclose(got, rot(q, order).magnitude(), atol=4 * tol(dtype))
    # Sign-independent; a single quaternion gives a scalar.
    np.testing.assert_array_equal(qk.angle(-q, order=order), got)
    a = qk.angle(q[0], order=order)
    assert np.ndim(a) == 0 and isinstance(a, np.floating)


def test_angle_small_relative():
    """Relative accuracy at tiny angles (no cut-off)."""
    t = np.array([1e-8, 1e-5, 1e-3])
    q = np.stack([np.cos(t / 2), np.sin(t / 2), 0 * t, 0 * t], axis=-1)
    np.testing.assert_allclose(qk.angle(q), t, rtol=1e-15)


def test_angle_between(order, dtype):
    p = random_quats(N, 17, order, dtype)
    q = random_quats(N, 18, order, dtype)
    got = qk.angle_between(p, q, order=order)
    assert got.shape == (N,) and got.dtype == dtype
    want = (rot(p, order).inv() * rot(q, order)).magnitude()
    np.testing.assert_allclose(got, want, atol=8 * tol(dtype))
    np.testing.assert_allclose(qk.angle_between(p, -q, order=order), got, atol=8 * tol(dtype))
    # One against many broadcasts; scalar for two single quaternions.
    one = qk.angle_between(p[0], q, order=order)
    assert one.shape == (N,)
    assert np.ndim(qk.angle_between(p[0], q[0], order=order)) == 0


def test_identity_random(order):
    i = qk.identity((2, 3), order=order)
    assert i.shape == (2, 3, 4)
    np.testing.assert_array_equal(to_wxyz(i, order)[..., 0], 1)
    assert qk.identity().shape == (4,)
    assert qk.identity(5, dtype=np.float32).dtype == np.float32
    r = qk.random((10, 2), rng=1, order=order)
    assert r.shape == (10, 2, 4)
    np.testing.assert_allclose(np.linalg.norm(r, axis=-1), 1, atol=1e-15)
    np.testing.assert_array_equal(qk.random(7, rng=np.random.default_rng(3)), qk.random(7, rng=3))
    assert qk.random().shape == (4,)
    assert qk.random(3, rng=0, dtype=np.float32).dtype == np.float32
    with pytest.raises(TypeError):
        qk.identity(2, dtype=np.int32)


def test_random_is_uniform():
    """Shoemake sampling: the rotation angle has density (1 - cos t) / pi on [0, pi]."""
    r = qk.random(200_000, rng=42)
    t = qk.angle(r)
    hist, edges = np.histogram(t, bins=10, range=(0, np.pi))
    cdf = (edges - np.sin(edges)) / np.pi
    expected = np.diff(cdf) * len(t)
    assert np.all(np.abs(hist - expected) < 5 * np.sqrt(expected) + 5)
    # And the mean rotation matrix of a uniform sample is ~0.
    assert np.abs(Rotation.from_quat(to_xyzw(r, "wxyz")).as_matrix().mean(axis=0)).max() < 0.01


def test_is_valid(dtype):
    q = np.array(
        [
            [1, 0, 0, 0],
            [0, 0, 0, 0],
            [np.nan, 0, 0, 1],
            [np.inf, 0, 0, 0],
            [0.6, 0.8, 0, 0],
            [2, 0, 0, 0],
        ],
        dtype=dtype,
    )
    np.testing.assert_array_equal(qk.is_valid(q), [True, False, False, False, True, False])
    assert qk.is_valid([1.0, 0, 0, 0]) == True  # noqa: E712
    assert qk.is_valid([1.001, 0, 0, 0], tol=1e-2)
    assert qk.is_valid(qk.random((3, 4), rng=0, dtype=dtype)).all()
