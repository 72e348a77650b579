"""quatkit.dask: the block-wise functions equal numpy's on the whole array; read_many."""

import numpy as np
import pytest
from fleet_logs import make_logs

import quatkit as qk
import quatkit.io as qio


@pytest.fixture(autouse=True)
def _dask():
    # Imported by the tests, not at collection: dask and pandas would swell every process the
    # suite starts (a child's peak memory counts its parent's at the fork).
    global da, qd
    da = pytest.importorskip("dask.array")
    qd = pytest.importorskip("quatkit.dask")


def _quats(shape, seed=0):
    q = np.random.default_rng(seed).normal(size=shape + (4,))
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def test_split_trailing_axes_are_rejoined():
    q = _quats((7, 5))
    dq = da.from_array(q, chunks=(3, 2, 1))  # the 4 components split in four
    m = qd.as_matrix(dq)
    assert m.chunks[-2:] == ((3,), (3,))
    np.testing.assert_array_equal(m.compute(), qk.as_matrix(q))
    dm = da.from_array(qk.as_matrix(q), chunks=(2, 5, 2, 1))
    np.testing.assert_array_equal(qd.from_matrix(dm).compute(), qk.from_matrix(qk.as_matrix(q)))


def test_functions_equal_numpy():
    p, q = _quats((20,), 1), _quats((20,), 2)
    v = np.random.default_rng(3).normal(size=(20, 3))
    dp, dq, dv = (da.from_array(a, chunks=(6, 2)) for a in (p, q, v))

    def same(a, b):  # a row's last bit may depend on where its block ends (SIMD or scalar tail)
        np.testing.assert_allclose(a, b, rtol=4e-16, atol=4e-16)

    same(qd.multiply(dp, dq).compute(), qk.multiply(p, q))
    same(qd.rotate(dq, dv).compute(), qk.rotate(q, v))
    same(qd.angle(dq).compute(), qk.angle(q))
    same(qd.as_euler(dq, "ZYX", degrees=True).compute(), qk.as_euler(q, "ZYX", degrees=True))
    same(qd.from_euler(dv, "xyz").compute(), qk.from_euler(v, "xyz"))
    same(qd.as_rotvec(dq, order="xyzw").compute(), qk.as_rotvec(q, order="xyzw"))
    axis, ang = qd.as_axis_angle(dq)
    axis0, ang0 = qk.as_axis_angle(q)
    same(axis.compute(), axis0)
    same(ang.compute(), ang0)
    t = np.linspace(0, 1, 20)
    same(qd.slerp(dp, dq, da.from_array(t, chunks=6)).compute(), qk.slerp(p, q, t))


def test_broadcast_and_dtype():
    p = _quats((4, 1)).astype(np.float32)
    q = _quats((1, 6), 5).astype(np.float32)
    r = qd.multiply(da.from_array(p, chunks=(2, 1, 4)), da.from_array(q, chunks=(1, 3, 4)))
    assert r.shape == (4, 6, 4) and r.dtype == np.float32
    np.testing.assert_array_equal(r.compute(), qk.multiply(p, q))
    with pytest.raises(TypeError):
        qd.normalize(da.from_array(p), out=p)


def test_read_many(tmp_path):
    paths = make_logs(tmp_path, 3, n=50)
    df = qd.read_many(paths, "tum")
    assert df.npartitions == 3 and df["t"].dtype == np.int64
    pdf = df.compute()
    logs = [qio.read(p, "tum") for p in paths]
    np.testing.assert_array_equal(pdf["t"].to_numpy(), np.concatenate([g.t for g in logs]))
    q = pdf[["qw", "qx", "qy", "qz"]].to_numpy()
    np.testing.assert_array_equal(q, np.concatenate([g.q for g in logs]))
    assert list(pdf.columns) == ["t", "qw", "qx", "qy", "qz", "px", "py", "pz"]
