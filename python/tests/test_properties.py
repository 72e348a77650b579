"""Hypothesis property tests: against scipy on arbitrary (non-unit, any-sign) quaternions."""

import numpy as np
from conftest import from_xyzw, rot, same_up_to_sign
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from scipy.spatial.transform import Rotation

import quatkit as qk

finite = st.floats(-1e3, 1e3, allow_nan=False, allow_infinity=False, width=64)
quats = arrays(np.float64, st.tuples(st.integers(1, 20), st.just(4)), elements=finite).filter(
    lambda q: (np.linalg.norm(q, axis=-1) > 1e-3).all()
)
orders = st.sampled_from(["wxyz", "xyzw"])
seqs = st.sampled_from(
    [a + b + c for a in "xyz" for b in "xyz" for c in "xyz" if a != b and b != c]
).flatmap(lambda s: st.sampled_from([s, s.upper()]))


@settings(max_examples=200, deadline=None)
@given(quats, seqs, orders)
def test_as_euler_round_trip(q, seq, order):
    e = qk.as_euler(q, seq, order=order, return_gimbal=True)[0]
    err = (Rotation.from_euler(seq, e).inv() * rot(q, order)).magnitude()
    assert err.max() < 1e-12


@settings(max_examples=200, deadline=None)
@given(quats, quats, orders)
def test_multiply_matches_scipy(p, q, order):
    n = min(len(p), len(q))
    p, q = p[:n], q[:n]
    got = qk.multiply(qk.normalize(p, order=order), qk.normalize(q, order=order), order=order)
    want = from_xyzw((rot(p, order) * rot(q, order)).as_quat(), order)
    np.testing.assert_allclose(same_up_to_sign(want, got), want, atol=1e-14)


@settings(max_examples=200, deadline=None)
@given(quats, orders)
def test_rotate_preserves_norm_and_matches_scipy(q, order):
    qn = qk.normalize(q, order=order)
    v = np.random.default_rng(len(q)).normal(size=(len(q), 3))
    got = qk.rotate(qn, v, order=order)
    np.testing.assert_allclose(np.linalg.norm(got, axis=-1), np.linalg.norm(v, axis=-1), rtol=1e-14)
    np.testing.assert_allclose(got, rot(q, order).apply(v), atol=1e-13)


@settings(max_examples=200, deadline=None)
@given(quats, orders)
def test_inverse_angle_canonical(q, order):
    qn = qk.normalize(q, order=order)
    np.testing.assert_allclose(qk.angle(qn, order=order), rot(q, order).magnitude(), atol=1e-13)
    np.testing.assert_allclose(
        qk.angle(qk.inverse(qn, order=order), order=order), qk.angle(qn, order=order), atol=1e-15
    )
    c = qk.canonical(qn, order=order)
    np.testing.assert_allclose(
        c, from_xyzw(rot(qn, order).as_quat(canonical=True), order), atol=1e-15
    )
    np.testing.assert_array_equal(qk.canonical(-c, order=order), c)
