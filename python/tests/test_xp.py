"""Arrays of other libraries through DLPack: the same kind out, float32 kept, no copies, devices
refused, scipy's rules for mixing kinds."""

import numpy as np
import pytest

import quatkit as qk
from quatkit import _xp
from quatkit.transform import RigidTransform, Rotation, Slerp

BACKENDS = ["array_api_strict", "torch", "jax.numpy"]


@pytest.fixture(params=BACKENDS)
def xp(request):
    mod = pytest.importorskip(request.param)
    if request.param == "jax.numpy":
        import jax

        jax.config.update("jax_enable_x64", True)
    return mod


def _address(a) -> int:
    """The buffer address of any DLPack array."""
    return np.from_dlpack(a).ctypes.data


def _quats(xp, n=5, dtype="float32"):
    q = np.random.default_rng(0).normal(size=(n, 4)).astype(dtype)
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    return q, xp.asarray(q)


def _is_kind(a, xp, dtype):
    assert type(a) is type(xp.asarray([1.0])), type(a)
    assert np.from_dlpack(a).dtype == np.dtype(dtype)


@pytest.mark.parametrize("dtype", ["float32", "float64"])
def test_functions_return_the_input_kind_and_dtype(xp, dtype):
    q, x = _quats(xp, dtype=dtype)
    m = qk.as_matrix(x)
    _is_kind(m, xp, dtype)
    assert np.array_equal(np.from_dlpack(m), qk.as_matrix(q))
    e = qk.as_euler(x, "ZYX")
    _is_kind(e, xp, dtype)
    _is_kind(qk.multiply(x, x), xp, dtype)
    one = qk.rotate(x[0, ...], xp.asarray(np.ones(3, dtype)))
    _is_kind(one, xp, dtype)
    assert np.array_equal(np.from_dlpack(one), qk.rotate(q[0], np.ones(3, dtype)))


def test_views_in_and_out(xp):
    """The caller's buffer is read in place, and a result written with out= is the caller's."""
    q, x = _quats(xp, dtype="float64")
    assert _xp.to_numpy(x).ctypes.data == _address(x)
    r = Rotation(x, normalize=False, copy=False)  # keeps what it is given
    assert r._quat.ctypes.data == _address(x)
    if xp.__name__.startswith("jax"):
        return  # JAX arrays are immutable: no out=
    out = xp.asarray(np.zeros((5, 4)))
    res = qk.normalize(xp.asarray(q * 2), out=out)
    assert _address(res) == _address(out)
    assert np.allclose(np.from_dlpack(out), qk.normalize(q * 2))


def test_rotation_objects_keep_their_kind(xp):
    q, x = _quats(xp)
    r = Rotation.from_quat(x)
    assert r._xp is not None and isinstance(r, Rotation)
    for a in (r.as_quat(), r.as_matrix(), r.as_rotvec(), r.as_euler("xyz"), r.magnitude()):
        _is_kind(a, xp, "float32")
    v = xp.asarray(np.eye(3, dtype="float32")[None].repeat(5, 0)[:, 0])
    _is_kind(r.apply(v), xp, "float32")
    prod = (r * r.inv())[1:3]
    assert prod._xp is r._xp
    _is_kind(prod.as_quat(), xp, "float32")
    assert all(e._xp is r._xp for e in r)
    ref = Rotation.from_quat(q)
    assert np.array_equal(np.from_dlpack(r.as_matrix()), ref.as_matrix())
    assert ref._xp is None and type(ref.as_quat()) is np.ndarray


def test_slerp_and_rigid_transforms_keep_the_kind(xp):
    q, x = _quats(xp, 3, "float64")
    s = Slerp(xp.asarray(np.array([0.0, 1.0, 2.0])), Rotation.from_quat(x))
    mid = s(xp.asarray(np.array([0.5, 1.5])))
    _is_kind(mid.as_quat(), xp, "float64")
    tf = RigidTransform.from_translation(xp.asarray(np.array([[1.0, 2.0, 3.0]])))
    _is_kind(tf.as_matrix(), xp, "float64")


def test_numpy_and_sequences_join_the_calls_kind(xp):
    """As scipy's Rotation takes them, through the kind's asarray."""
    q, x = _quats(xp, 2, "float64")
    _is_kind(qk.multiply(x, q), xp, "float64")
    _is_kind((Rotation.from_quat(x) * Rotation.from_quat(q)).as_quat(), xp, "float64")
    _is_kind(Rotation.from_quat(x).apply([1.0, 0.0, 0.0]), xp, "float64")


def test_two_other_libraries_in_one_call_are_refused():
    strict = pytest.importorskip("array_api_strict")
    torch = pytest.importorskip("torch")
    q = _quats(np, 2, "float64")[0]
    a, b = strict.asarray(q), torch.asarray(q)
    with pytest.raises(TypeError, match="Multiple namespaces for array inputs"):
        qk.multiply(a, b)
    with pytest.raises(TypeError, match="Multiple namespaces for array inputs"):
        Rotation.from_quat(a) * Rotation.from_quat(b)


class _OnDevice:
    """An array on a CUDA device as DLPack describes it (no CUDA here)."""

    def __dlpack_device__(self):
        return (2, 1)

    def __dlpack__(self, **kw):
        raise AssertionError("never read")


def test_accelerator_arrays_are_refused_naming_the_device():
    with pytest.raises(ValueError, match=r"on cuda:1 \(move it to the CPU first\)"):
        qk.as_matrix(_OnDevice())
    with pytest.raises(ValueError, match="cuda:1"):
        Rotation.from_quat(_OnDevice())


def test_numpy_calls_are_the_numpy_functions():
    q = np.array([0.0, 0.0, 0.0, 1.0])
    assert type(qk.as_matrix(q)) is np.ndarray
    r = Rotation.from_quat(q)
    assert type(r) is Rotation and type(r.as_quat()) is np.ndarray
