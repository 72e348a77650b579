"""Conversions, interpolation, series and statistics against scipy, both orders, float32 and
float64, with the bad-input rules (errors="raise", NaN rows, shapes) and the single-rotation fast
path."""

import warnings

import numpy as np
import pytest
from conftest import from_xyzw, random_quats, rot, rot_angle_err, same_up_to_sign, to_xyzw, tol
from scipy.spatial.transform import Rotation, Slerp

import quatkit as qk

AXES = ["xyz", "xzy", "yxz", "yzx", "zxy", "zyx", "xyx", "xzx", "yxy", "yzy", "zxz", "zyz"]
SEQS = AXES + [s.upper() for s in AXES]


def near_pi_quats(n, seed, order, dtype):
    """Rotations within 1e-9..1e-1 of pi, exactly pi, and axis-aligned pi."""
    rng = np.random.default_rng(seed)
    axis = rng.normal(size=(n, 3))
    axis /= np.linalg.norm(axis, axis=-1, keepdims=True)
    ang = np.pi - 10.0 ** rng.uniform(-9, -1, n)
    ang[: n // 4] = np.pi
    rv = axis * ang[:, None]
    rv[:3] = np.eye(3) * np.pi
    return from_xyzw(Rotation.from_rotvec(rv).as_quat(), order).astype(dtype)


def band_quats(band, seed, order, dtype):
    """3000 rotations of a band: uniform (from ``seed``), or near 180 degrees (``seed + 1``)."""
    if band == "uniform":
        return random_quats(3000, seed, order, dtype)
    return near_pi_quats(3000, seed + 1, order, dtype)


# ---------------------------------------------------------------------------------------------
# Matrices


@pytest.mark.parametrize("band", ["uniform", "near_pi"])
def test_as_matrix_vs_scipy(order, dtype, band):
    q = band_quats(band, 1, order, dtype)
    m = qk.as_matrix(q, order=order)
    assert m.shape == (3000, 3, 3) and m.dtype == dtype
    np.testing.assert_allclose(m, rot(q, order).as_matrix(), atol=4 * tol(dtype))


@pytest.mark.parametrize("band", ["uniform", "near_pi"])
def test_from_matrix_vs_scipy(order, dtype, band):
    q = band_quats(band, 3, order, dtype)
    m = rot(q, order).as_matrix().astype(dtype)
    got = qk.from_matrix(m, order=order)
    assert got.shape == (3000, 4) and got.dtype == dtype
    want = from_xyzw(Rotation.from_matrix(m.astype(np.float64)).as_quat(), order)
    np.testing.assert_allclose(same_up_to_sign(want, got), want, atol=8 * tol(dtype))
    # Validated: nothing raised for rounded rotations.
    qk.from_matrix(m, order=order, errors="raise")


def test_from_matrix_exactly_pi():
    for m in [np.diag([1.0, -1.0, -1.0]), np.diag([-1.0, 1.0, -1.0]), np.diag([-1.0, -1.0, 1.0])]:
        for order in ("wxyz", "xyzw"):
            got = qk.from_matrix(m, order=order)
            want = from_xyzw(Rotation.from_matrix(m).as_quat(), order)
            np.testing.assert_allclose(same_up_to_sign(want, got), want, atol=1e-15)
            np.testing.assert_allclose(qk.as_matrix(got, order=order), m, atol=1e-15)


def test_from_matrix_noisy_is_orthogonalised_like_scipy():
    rng = np.random.default_rng(5)
    q = random_quats(500, 6)
    m = rot(q, "wxyz").as_matrix() + rng.normal(scale=1e-4, size=(500, 3, 3))
    got = qk.from_matrix(m)
    want = from_xyzw(Rotation.from_matrix(m).as_quat(), "wxyz")
    assert rot_angle_err(got, want, "wxyz").max() < 1e-12
    np.testing.assert_allclose(qk.from_matrix(m, nearest=True), got, atol=1e-14)
    with pytest.raises(ValueError, match=r"500 invalid row\(s\).*first at row 0"):
        qk.from_matrix(m, errors="raise")
    # A looser tolerance accepts them.
    qk.from_matrix(m, errors="raise", tol=1e-2)


def test_from_matrix_bad_rows():
    m = np.tile(np.eye(3), (10, 1, 1))
    m[3] = np.diag([1.0, 1.0, -1.0])  # reflection
    m[7, 0, 0] = np.nan
    got = qk.from_matrix(m)
    assert np.isnan(got[[3, 7]]).all() and not np.isnan(np.delete(got, [3, 7], 0)).any()
    with pytest.raises(ValueError, match=r"2 invalid row\(s\).*first at row 3"):
        qk.from_matrix(m, errors="raise")
    with pytest.raises(ValueError, match=r"index \(0, 3\)"):
        qk.from_matrix(m.reshape(2, 5, 3, 3), errors="raise")
    with pytest.raises(ValueError, match=r"\(\.\.\., 3, 3\).*\(4, 3\)"):
        qk.from_matrix(np.zeros((4, 3)))


def test_matrix_round_trip_float32_kept():
    q = random_quats(100, 7, "xyzw", np.float32)
    m = qk.as_matrix(q, order="xyzw")
    assert m.dtype == np.float32
    back = qk.from_matrix(m, order="xyzw", errors="raise")
    assert back.dtype == np.float32
    assert rot_angle_err(back, q, "xyzw").max() < 1e-6


# ---------------------------------------------------------------------------------------------
# Euler


@pytest.mark.parametrize("seq", SEQS)
def test_from_euler_vs_scipy(seq, order, dtype):
    rng = np.random.default_rng(SEQS.index(seq))
    a = rng.uniform(-np.pi, np.pi, (1000, 3)).astype(dtype)
    got = qk.from_euler(a, seq, order=order)
    assert got.shape == (1000, 4) and got.dtype == dtype
    want = from_xyzw(Rotation.from_euler(seq, a.astype(np.float64)).as_quat(), order)
    np.testing.assert_allclose(same_up_to_sign(want, got), want, atol=4 * tol(dtype))
    deg = qk.from_euler(np.degrees(a.astype(np.float64)), seq, degrees=True, order=order)
    np.testing.assert_allclose(
        same_up_to_sign(want, deg), want, atol=4 * tol(np.float64) + 4 * tol(dtype)
    )


def test_from_euler_bad():
    a = np.zeros((5, 3))
    a[2, 1] = np.inf
    assert np.isnan(qk.from_euler(a, "xyz")[2]).all()
    with pytest.raises(ValueError, match=r"1 invalid row\(s\).*first at row 2"):
        qk.from_euler(a, "xyz", errors="raise")
    with pytest.raises(ValueError, match="Euler"):
        qk.from_euler(a, "xyq")
    with pytest.raises(ValueError, match=r"\(\.\.\., 3\)"):
        qk.from_euler(np.zeros((5, 2)), "xyz")


# ---------------------------------------------------------------------------------------------
# Rotation vectors, MRPs, axis-angle


@pytest.mark.parametrize("band", ["uniform", "near_pi", "small"])
def test_rotvec_vs_scipy(order, dtype, band):
    if band == "uniform":
        q = random_quats(2000, 8, order, dtype)
    elif band == "near_pi":
        q = near_pi_quats(2000, 9, order, dtype)
    else:
        rng = np.random.default_rng(10)
        rv = rng.normal(size=(2000, 3)) * 10.0 ** rng.uniform(-10, -1, (2000, 1))
        q = from_xyzw(Rotation.from_rotvec(rv).as_quat(), order).astype(dtype)
    v = qk.as_rotvec(q, order=order)
    assert v.shape == (2000, 3) and v.dtype == dtype
    want = rot(q, order).as_rotvec()
    if band == "near_pi":  # v and -v are the same rotation at pi
        s = np.where(np.sum(v * want, axis=-1, keepdims=True) < 0, -1, 1)
        want = want * s
    scale = np.maximum(np.linalg.norm(want, axis=-1, keepdims=True), 1e-300)
    assert (np.abs(v - want) / scale).max() < 8 * tol(dtype) * (1 if band != "near_pi" else 1e3)
    np.testing.assert_allclose(qk.as_rotvec(q, degrees=True, order=order), np.degrees(v), rtol=1e-6)
    back = qk.from_rotvec(v, order=order)
    assert back.dtype == dtype
    want_q = from_xyzw(Rotation.from_rotvec(v.astype(np.float64)).as_quat(), order)
    np.testing.assert_allclose(same_up_to_sign(want_q, back), want_q, atol=4 * tol(dtype))
    deg = qk.from_rotvec(np.degrees(v.astype(np.float64)), degrees=True, order=order)
    np.testing.assert_allclose(same_up_to_sign(want_q, deg), want_q, atol=4 * tol(dtype))


def test_mrp_vs_scipy(order, dtype):
    q = random_quats(2000, 11, order, dtype)
    p = qk.as_mrp(q, order=order)
    assert p.shape == (2000, 3) and p.dtype == dtype
    np.testing.assert_allclose(p, rot(q, order).as_mrp(), atol=4 * tol(dtype))
    rng = np.random.default_rng(12)
    pp = (rng.normal(size=(2000, 3)) * 2).astype(dtype)  # shadow sets included
    got = qk.from_mrp(pp, order=order)
    want = from_xyzw(Rotation.from_mrp(pp.astype(np.float64)).as_quat(), order)
    np.testing.assert_allclose(same_up_to_sign(want, got), want, atol=4 * tol(dtype))


def test_axis_angle_vs_scipy(order, dtype):
    rng = np.random.default_rng(13)
    axis = rng.normal(size=(1000, 3)).astype(dtype)
    ang = rng.uniform(-4, 4, 1000).astype(dtype)
    q = qk.from_axis_angle(axis, ang, order=order)
    assert q.shape == (1000, 4) and q.dtype == dtype
    unit = axis.astype(np.float64) / np.linalg.norm(axis.astype(np.float64), axis=-1, keepdims=True)
    want = from_xyzw(Rotation.from_rotvec(unit * ang[:, None].astype(np.float64)).as_quat(), order)
    np.testing.assert_allclose(same_up_to_sign(want, q), want, atol=8 * tol(dtype))
    ax, an = qk.as_axis_angle(q, order=order)
    assert ax.shape == (1000, 3) and an.shape == (1000,) and an.dtype == dtype
    np.testing.assert_allclose(ax * an[:, None], rot(q, order).as_rotvec(), atol=16 * tol(dtype))
    _, deg = qk.as_axis_angle(q, degrees=True, order=order)
    np.testing.assert_allclose(deg, np.degrees(an), rtol=1e-6)
    # Broadcasting: one axis, many angles.
    many = qk.from_axis_angle([0.0, 0.0, 1.0], np.linspace(0, 1, 5), order=order)
    assert many.shape == (5, 4)
    with pytest.raises(ValueError, match=r"1 invalid row\(s\)"):
        qk.from_axis_angle([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]], [1.0, 1.0], errors="raise")


# ---------------------------------------------------------------------------------------------
# slerp, resample


def test_slerp_vs_scipy_two_keys(order, dtype):
    rng = np.random.default_rng(14)
    for _ in range(20):
        k = random_quats(2, int(rng.integers(1 << 30)), order, dtype)
        t = np.sort(rng.uniform(0, 1, 50))
        got = qk.slerp(k[0], k[1], t.astype(dtype), order=order)
        assert got.shape == (50, 4) and got.dtype == dtype
        want = Slerp([0.0, 1.0], rot(k, order))(t)
        assert rot_angle_err(got, from_xyzw(want.as_quat(), order), order).max() < 16 * tol(dtype)
    # Scalar t, pairwise arrays and broadcasting.
    a, b = random_quats(30, 15, order, dtype), random_quats(30, 16, order, dtype)
    got = qk.slerp(a, b, 0.3, order=order)
    assert got.shape == (30, 4) and got.dtype == dtype
    for i in range(0, 30, 7):
        w = Slerp([0.0, 1.0], rot(np.stack([a[i], b[i]]), order))([0.3])
        assert rot_angle_err(got[i], from_xyzw(w.as_quat(), order), order).max() < 16 * tol(dtype)
    np.testing.assert_array_equal(qk.slerp(a, b, np.full(30, 0.3, dtype), order=order), got)
    assert qk.slerp(a[:, None], b[None, :3], 0.5, order=order).shape == (30, 3, 4)
    assert np.array_equal(qk.slerp(a, b, 0.0, order=order), a)


def test_slerp_bad():
    a = qk.identity(3)
    b = qk.random(3, rng=1)
    t = np.array([0.1, np.nan, 0.3])
    r = qk.slerp(a, b, t)
    assert np.isnan(r[1]).all() and not np.isnan(r[[0, 2]]).any()
    with pytest.raises(ValueError, match=r"first at row 1"):
        qk.slerp(a, b, t, errors="raise")
    with pytest.raises(ValueError, match="broadcast"):
        qk.slerp(a, b, np.zeros(4))


def test_resample_vs_scipy(order, dtype):
    rng = np.random.default_rng(17)
    n = 500
    times = np.cumsum(rng.uniform(0.01, 1.0, n))
    keys = random_quats(n, 18, order, dtype)
    new = np.sort(rng.uniform(times[0], times[-1], 5000))
    got = qk.resample(times, keys, new, order=order)
    assert got.shape == (5000, 4) and got.dtype == dtype
    # Float times are interpolated in float64: scipy's Slerp on the same times, to rounding.
    want = from_xyzw(Slerp(times, rot(keys, order))(new).as_quat(), order)
    assert rot_angle_err(got, want, order).max() < (1e-10 if dtype == np.float64 else 1e-5)
    np.testing.assert_array_equal(qk.resample(times, keys, times, order=order), keys)  # at keys
    # Integer nanoseconds and datetime64 are exact: scipy on the same nanoseconds.
    ns = np.rint((times - times[0]) * 1e9).astype(np.int64)
    nn = np.rint((new - times[0]) * 1e9).astype(np.int64)
    by_ns = qk.resample(ns, keys, nn, order=order)
    want_ns = from_xyzw(Slerp(ns / 1e9, rot(keys, order))(nn / 1e9).as_quat(), order)
    assert rot_angle_err(by_ns, want_ns, order).max() < (1e-10 if dtype == np.float64 else 1e-5)
    base = np.datetime64("2024-01-01T00:00:00", "ns")
    np.testing.assert_array_equal(qk.resample(base + ns, keys, base + nn, order=order), by_ns)
    for method in ("nlerp", "nearest"):
        r = qk.resample(times, keys, new, order=order, method=method)
        assert rot_angle_err(r, want, order).max() < 0.5 * np.pi


@pytest.mark.parametrize(("span", "step"), [(2e-4, 1e-7), (5e4, 1e-3)], ids=["us", "hours"])
def test_resample_float_times_keep_their_precision(span, step):
    # Keys over 200 us with queries 0.1 us apart, and keys over 14 hours with queries 1 ms apart
    # near the end, times in seconds: rounding them to 1 ns moves the rotations by 4e-3 rad (us)
    # and 2e-11 rad (hours); in float64 they are scipy's to 1e-12 rad, in any unit.
    rng = np.random.default_rng(31)
    n = 200
    times = span * np.cumsum(rng.uniform(0.5, 1.0, n)) / n
    keys = random_quats(n, 32, "wxyz", np.float64)
    keys[1:] = qk.multiply(keys[:-1], qk.from_rotvec(rng.normal(scale=0.5, size=(n - 1, 3))))
    new = times[-2] + step * np.arange(1, 400) * ((times[-1] - times[-2]) / (400 * step))
    new = np.concatenate([np.sort(rng.uniform(times[0], times[-1], 2000)), new])
    new.sort()
    got = qk.resample(times, keys, new)
    want = from_xyzw(Slerp(times, rot(keys, "wxyz"))(new).as_quat(), "wxyz")
    assert rot_angle_err(got, want, "wxyz").max() < 1e-12
    # The same times in microseconds or hours: the same rotations to float64 rounding.
    for scale in (1e6, 1 / 3600):
        r = qk.resample(times * scale, keys, new * scale)
        assert rot_angle_err(r, want, "wxyz").max() < 1e-12


def test_resample_non_finite_times():
    keys = qk.random(3, rng=5)
    with pytest.raises(ValueError, match="`new_times` is not finite at element 1"):
        qk.resample([0.0, 1.0, 2.0], keys, [0.5, np.nan])
    with pytest.raises(ValueError, match="`times` is not finite at element 2"):
        qk.resample([0.0, 1.0, np.inf], keys, [0.5])


def test_resample_bad():
    keys = qk.random(4, rng=2)
    t = np.array([0.0, 1.0, 2.0, 3.0])
    r = qk.resample(t, keys, [-1.0, 0.5, 4.0])
    assert np.isnan(r[[0, 2]]).all() and not np.isnan(r[1]).any()
    with pytest.raises(ValueError, match=r"2 invalid row\(s\).*first at row 0"):
        qk.resample(t, keys, [-1.0, 0.5, 4.0], errors="raise")
    with pytest.raises(ValueError, match="not sorted.*element 2"):
        qk.resample([0.0, 2.0, 1.0, 3.0], keys, [0.5])
    with pytest.raises(ValueError, match="new_times.*not sorted"):
        qk.resample(t, keys, [0.5, 0.2])
    with pytest.raises(ValueError, match="4 rows"):
        qk.resample(t[:3], keys, [0.5])
    with pytest.raises(ValueError, match="method"):
        qk.resample(t, keys, [0.5], method="cubic")
    with pytest.raises(TypeError):
        qk.resample(t, keys, np.array(["a"]))


# ---------------------------------------------------------------------------------------------
# unflip, mean, angle_between, is_valid


def test_unflip_chunked_equals_whole(order, dtype):
    rng = np.random.default_rng(19)
    rv = np.cumsum(rng.normal(scale=0.05, size=(1000, 3)), axis=0)
    q = from_xyzw(Rotation.from_rotvec(rv).as_quat(), order).astype(dtype)
    q *= np.where(rng.uniform(size=(1000, 1)) < 0.3, -1, 1).astype(dtype)
    q[500] = np.nan
    whole = qk.unflip(q, order=order)
    assert whole.dtype == dtype
    assert np.isnan(whole[500]).all()
    ok = ~np.isnan(whole).any(axis=-1)
    d = np.sum(whole[:-1] * whole[1:], axis=-1)
    assert (d[ok[:-1] & ok[1:]] >= 0).all()
    np.testing.assert_array_equal(np.abs(whole[ok]), np.abs(q[ok]))
    st = None
    parts = []
    for lo, hi in [(0, 1), (1, 9), (9, 500), (500, 501), (501, 777), (777, 1000)]:
        p, st = qk.unflip(q[lo:hi], order=order, state=st, return_state=True)
        parts.append(p)
    np.testing.assert_array_equal(np.concatenate(parts), whole)
    # Several series along axis -2.
    many = qk.unflip(np.stack([q, -q]), order=order)
    np.testing.assert_array_equal(many[0], whole)


def test_mean_vs_scipy(order, dtype):
    rng = np.random.default_rng(20)
    q = random_quats(1000, 21, order, dtype)
    w = rng.uniform(0, 2, 1000).astype(dtype)
    for weights in (None, w):
        got = qk.mean(q, weights, order=order)
        assert got.shape == (4,) and got.dtype == dtype
        want = from_xyzw(rot(q, order).mean(weights=weights).as_quat(), order)
        assert rot_angle_err(got, want, order).max() < (1e-12 if dtype == np.float64 else 2e-6)
    # Signs do not matter; leading shapes are all averaged.
    np.testing.assert_allclose(qk.mean(-q, order=order), qk.mean(q, order=order), atol=0)
    np.testing.assert_allclose(
        qk.mean(q.reshape(10, 100, 4), order=order), qk.mean(q, order=order), atol=1e-15
    )


def test_mean_bad():
    q = qk.random(5, rng=3)
    q[2] = np.nan
    assert np.isnan(qk.mean(q)).all()
    with pytest.raises(ValueError, match="first at row 2"):
        qk.mean(q, errors="raise")
    with pytest.raises(ValueError, match="weights"):
        qk.mean(qk.random(5, rng=3), np.ones(4))
    assert np.isnan(qk.mean(np.zeros((0, 4)))).all()
    with pytest.raises(ValueError, match="no rotations"):
        qk.mean(np.zeros((0, 4)), errors="raise")


def test_angle_between_vs_scipy(order, dtype):
    p, q = random_quats(1000, 22, order, dtype), random_quats(1000, 23, order, dtype)
    got = qk.angle_between(p, -q, order=order)
    assert got.shape == (1000,) and got.dtype == dtype
    want = (rot(p, order).inv() * rot(q, order)).magnitude()
    np.testing.assert_allclose(got, want, atol=8 * tol(dtype))
    # Small angles: no acos loss.
    d = qk.from_rotvec(np.array([[1e-9, 0.0, 0.0]]), order=order)
    a = qk.angle_between(qk.identity(order=order), d, order=order)
    np.testing.assert_allclose(a, 1e-9, rtol=1e-7)


def test_is_valid():
    q = np.array(
        [[1.0, 0, 0, 0], [0, 0, 0, 0], [np.nan, 0, 0, 1], [1 + 1e-7, 0, 0, 0], [1.1, 0, 0, 0]]
    )
    np.testing.assert_array_equal(qk.is_valid(q), [True, False, False, True, False])
    np.testing.assert_array_equal(qk.is_valid(q, tol=1e-9), [True, False, False, False, False])
    assert qk.is_valid(q[0]) == np.True_
    assert qk.is_valid(q.astype(np.float32)).shape == (5,)


# ---------------------------------------------------------------------------------------------
# convert


def test_convert_vs_scipy():
    rng = np.random.default_rng(24)
    q = random_quats(200, 25)
    r = rot(q, "wxyz")
    np.testing.assert_allclose(qk.convert(q, "quat", "quat:xyzw"), to_xyzw(q, "wxyz"))
    np.testing.assert_allclose(qk.convert(to_xyzw(q, "wxyz"), "quat:xyzw", "quat:wxyz"), q)
    np.testing.assert_allclose(qk.convert(q, "quat", "matrix"), r.as_matrix(), atol=1e-14)
    np.testing.assert_allclose(
        qk.convert(q, "quat", "rotvec:deg"), r.as_rotvec(degrees=True), atol=1e-11
    )
    np.testing.assert_allclose(qk.convert(q, "quat", "mrp"), r.as_mrp(), atol=1e-14)
    e = qk.convert(r.as_matrix(), "matrix", "euler:ZYX:deg")
    np.testing.assert_allclose(e, r.as_euler("ZYX", degrees=True), atol=1e-9)
    back = qk.convert(e, "euler:ZYX:deg", "quat:xyzw")
    assert rot_angle_err(back, to_xyzw(q, "wxyz"), "xyzw").max() < 1e-12
    ax, an = qk.convert(q, "quat", "axis_angle")
    np.testing.assert_allclose(ax * an[:, None], r.as_rotvec(), atol=1e-14)
    q2 = qk.convert((ax, np.degrees(an)), "axis_angle:deg", "quat")
    assert rot_angle_err(q2, q, "wxyz").max() < 1e-12
    v = rng.normal(size=(5, 3))
    e = qk.convert(v, "rotvec", "euler:xyz")
    np.testing.assert_allclose(e, Rotation.from_rotvec(v).as_euler("xyz"), atol=1e-12)


@pytest.mark.parametrize(
    "bad",
    [
        "quaternion",
        "quat:zyxw",
        "euler",
        "euler:ABC",
        "euler:xyz:deg:unwrap",
        "rotvec:s",
        "matrix:4",
    ],
)
def test_convert_unknown(bad):
    with pytest.raises(ValueError, match=r"valid: quat\[:wxyz\|:xyzw\]"):
        qk.convert(qk.identity(), bad, "quat")
    with pytest.raises(ValueError, match="valid:"):
        qk.convert(qk.identity(), "quat", bad)


# ---------------------------------------------------------------------------------------------
# Single-rotation fast path: the same results as the general path, float32 in float32 out.


def test_fast_path_equals_batch(order, dtype):
    q = random_quats(1, 26, order, dtype)[0]
    v = np.array([0.3, -0.2, 0.1], dtype)
    m = qk.as_matrix(q[None], order=order)[0]
    cases = [
        (qk.as_matrix(q, order=order), qk.as_matrix(q[None], order=order)[0]),
        (qk.from_matrix(m, order=order), qk.from_matrix(m[None], order=order)[0]),
        (qk.from_euler(v, "ZYX", order=order), qk.from_euler(v[None], "ZYX", order=order)[0]),
        (qk.as_euler(q, "zxz", order=order), qk.as_euler(q[None], "zxz", order=order)[0]),
        (qk.from_rotvec(v, order=order), qk.from_rotvec(v[None], order=order)[0]),
        (qk.as_rotvec(q, order=order), qk.as_rotvec(q[None], order=order)[0]),
        (qk.from_mrp(v, order=order), qk.from_mrp(v[None], order=order)[0]),
        (qk.as_mrp(q, order=order), qk.as_mrp(q[None], order=order)[0]),
        (qk.multiply(q, q, order=order), qk.multiply(q[None], q[None], order=order)[0]),
        (qk.rotate(q, v, order=order), qk.rotate(q[None], v[None], order=order)[0]),
        (
            qk.slerp(q, q[::-1].copy(), 0.3, order=order),
            qk.slerp(q[None], q[::-1][None], 0.3, order=order)[0],
        ),
    ]
    for fast, slow in cases:
        assert fast.shape == slow.shape and fast.dtype == slow.dtype == dtype
        np.testing.assert_array_equal(fast, slow)
    # The compiled single-row functions take these rows (none fell back to the general path).
    rs = qk._quatkit
    assert rs.one_slerp(q, q, 0.3, order).dtype == dtype
    assert rs.one_from_matrix(m, order, (1e-12, 1e-5)).dtype == dtype
    assert rs.one_rotate(q, v, order).dtype == dtype
    # Mixed dtypes are not one call's dtype: the general path promotes to float64.
    other = np.float32 if dtype == np.float64 else np.float64
    assert rs.one_rotate(q, v.astype(other), order) is None
    assert qk.rotate(q, v.astype(other), order=order).dtype == np.float64
    # Non-contiguous, read-only single rotations take the general path.
    big = np.zeros(8, dtype)
    big[::2] = q
    np.testing.assert_array_equal(qk.as_matrix(big[::2], order=order), cases[0][1])
    ro = q.copy()
    ro.flags.writeable = False
    np.testing.assert_array_equal(qk.as_rotvec(ro, order=order), cases[5][1])
    with pytest.raises(ValueError, match="order"):
        qk.as_matrix(q, order="zyxw")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(qk.GimbalLockWarning):
            qk.as_euler(np.array([1.0, 0.0, 1.0, 0.0]) / np.sqrt(2), "xyz")
