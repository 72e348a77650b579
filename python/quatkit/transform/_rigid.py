"""``RigidTransform``: scipy's ``scipy.spatial.transform.RigidTransform`` on the quatkit kernels.

One object holds one proper rigid transform (``single``, shape ``()``) or an array of them (any
shape), stored as 4x4 matrices ``[[R, t], [0, 1]]`` of shape ``shape + (4, 4)``, in float64, or
float32 when every input was float32. ``T x = R x + t``, and ``(T1 * T2) x = T1 (T2 x)``: ``T2``
applies first. The rotation blocks are made orthonormal through the quatkit kernels (matrix ->
quaternion -> matrix); the SE(3) maths (exponential coordinates, dual quaternions) is ``_se3``.
"""

from __future__ import annotations

from types import GenericAlias
from typing import Any, Callable, Iterator, Optional, Tuple

import numpy as np

from . import _quat as qu
from . import _se3 as se3
from ._reduce import axes_of, mean_quat
from ._rotation import Rotation

_LAST_ROW = np.array([0.0, 0.0, 0.0, 1.0])


def _trailing(x: Any, n: int, name: str) -> np.ndarray:
    """``x`` as a float array of shape (..., n); scipy's ``ValueError`` otherwise."""
    a = qu.floats(x)
    if a.ndim == 0 or a.shape[-1] != n:
        raise ValueError(f"Expected `{name}` to have shape (..., {n}), got {a.shape}.")
    return a


def _check_last_row(m: np.ndarray) -> None:
    """Every bottom row must be exactly ``[0, 0, 0, 1]``."""
    bad = np.atleast_1d(np.any(m[..., 3, :] != _LAST_ROW, axis=-1))
    if bad.any():
        first = tuple(int(i) for i in np.argwhere(bad)[0])
        where = first[0] if len(first) == 1 else first
        raise ValueError(
            f"Expected last row of transformation matrix {where} to be exactly [0, 0, 0, 1], "
            f"got {m.reshape(bad.shape + (4, 4))[first][3]}."
        )


def _orthonormalized(m: np.ndarray) -> np.ndarray:
    """A copy of ``m`` whose rotation blocks are exact rotations: a rotation within the kernel's
    tolerance is converted exactly, another one replaced by its nearest rotation; a
    non-positive determinant is ``Rotation.from_matrix``'s ``ValueError``."""
    out = m.copy()
    out[..., :3, :3] = qu.to_matrix(Rotation.from_matrix(m[..., :3, :3])._quat)
    return out


def _lead(num: Optional[int], shape: Any) -> tuple:
    """The leading shape of ``identity(num, shape=shape)``."""
    if num is not None and shape is not None:
        raise ValueError("Only one of `num` and `shape` can be specified.")
    if shape is None:
        return () if num is None else (int(num),)
    if isinstance(shape, (int, np.integer)):
        return (int(shape),)
    if not isinstance(shape, tuple) or not all(isinstance(s, (int, np.integer)) for s in shape):
        raise ValueError("`shape` must be an int or a tuple of ints or None.")
    return tuple(int(s) for s in shape)


def _leading(indexer: Any) -> Any:
    """``indexer`` as an index of the leading axes, the 4x4 blocks whole (scipy's ``[i, ...]``:
    a tuple is one index of the first axis, as for ``Rotation``)."""
    return indexer if indexer is Ellipsis else (indexer, Ellipsis)


def _broadcast_error(a: tuple, b: tuple) -> ValueError:
    return ValueError(
        f"Cannot broadcast {a} transforms in first to {b} transforms in second object."
    )


class RigidTransform:
    """Rigid transforms (a rotation, then a translation) in 3 dimensions, as scipy's
    ``RigidTransform``: ``T x = R x + t``, stored as 4x4 matrices ``[[R, t], [0, 1]]``. Build one
    with the ``from_*`` constructors, read it with the ``as_*`` methods and the ``rotation`` and
    ``translation`` properties, compose with ``*`` (the right operand applies first), apply with
    ``apply``.

    ``RigidTransform(matrix, normalize=True, copy=True)``: from matrices of shape (..., 4, 4),
    whose last rows must be exactly ``[0, 0, 0, 1]``. ``normalize`` replaces each rotation block
    by the nearest rotation (a non-positive determinant is a ``ValueError``); without it and
    without ``copy`` the object shares ``matrix``'s memory.

    >>> import numpy as np
    >>> from quatkit.transform import RigidTransform, Rotation
    >>> quarter_turn = Rotation.from_euler("z", 90, degrees=True)
    >>> tf = RigidTransform.from_components([1.0, 2.0, 3.0], quarter_turn)
    >>> np.round(tf.apply([1.0, 0.0, 0.0]), 12) + 0.0
    array([1., 3., 3.])
    >>> np.round((tf * tf.inv()).as_matrix(), 12) + 0.0
    array([[1., 0., 0., 0.],
           [0., 1., 0., 0.],
           [0., 0., 1., 0.],
           [0., 0., 0., 1.]])
    """

    __slots__ = ("_matrix",)
    # `RigidTransform[...]` in annotations, as in scipy 1.18 (no type parameter is checked).
    __class_getitem__ = classmethod(GenericAlias)

    def __init__(self, matrix: Any, normalize: bool = True, copy: bool = True):
        m = qu.floats(matrix)
        if m.ndim < 2 or m.shape[-2:] != (4, 4):
            raise ValueError(f"Expected `matrix` to have shape (..., 4, 4), got {m.shape}.")
        _check_last_row(m)
        if normalize:
            m = _orthonormalized(m)
        elif copy:
            m = m.copy()
        self._matrix = m

    @classmethod
    def _raw(cls, m: np.ndarray) -> "RigidTransform":
        """Wrap SE(3) matrices the caller owns (no copy, no checks)."""
        tf = object.__new__(cls)
        tf._matrix = m
        return tf

    # ---- construction -------------------------------------------------------------------------

    @staticmethod
    def from_matrix(matrix: Any) -> "RigidTransform":
        """From matrices (..., 4, 4) with last rows ``[0, 0, 0, 1]``; the rotation blocks are
        made orthonormal (the nearest rotation; a non-positive determinant is a ``ValueError``)."""
        return RigidTransform(matrix, normalize=True, copy=True)

    @staticmethod
    def from_rotation(rotation: Rotation) -> "RigidTransform":
        """Pure rotations ``[[R, 0], [0, 1]]``, of the rotation's shape."""
        if not isinstance(rotation, Rotation):
            raise TypeError(
                f"Expected `rotation` to be a `Rotation` instance, got {type(rotation)}."
            )
        r = rotation.as_matrix()
        return RigidTransform._raw(se3.assemble(r, np.zeros(r.shape[:-1], r.dtype)))

    @staticmethod
    def from_translation(translation: Any) -> "RigidTransform":
        """Pure translations ``[[I, t], [0, 1]]`` of translations (..., 3)."""
        t = _trailing(translation, 3, "translation")
        return RigidTransform._raw(se3.assemble(np.eye(3, dtype=t.dtype), t))

    @staticmethod
    def from_components(translation: Any, rotation: Rotation) -> "RigidTransform":
        """``[[R, t], [0, 1]]``: rotate by ``rotation``, then translate by ``translation``; the
        shapes broadcast."""
        r = RigidTransform.from_rotation(rotation)._matrix
        t = _trailing(translation, 3, "translation")
        try:
            return RigidTransform._raw(se3.assemble(r[..., :3, :3], t))
        except ValueError:
            raise _broadcast_error(t.shape[:-1], r.shape[:-2]) from None

    @staticmethod
    def from_exp_coords(exp_coords: Any) -> "RigidTransform":
        """From exponential coordinates (..., 6) ``(r, u)``, the rotation vector first:
        ``R = exp([r]x)``, ``t = V u``, ``V = I + k1 [r]x + k2 [r]x^2`` with
        ``k1 = (1 - cos th) / th^2`` and ``k2 = (th - sin th) / th^3``, ``th = |r|``."""
        return RigidTransform._raw(se3.exp(_trailing(exp_coords, 6, "exp_coords")))

    @staticmethod
    def from_dual_quat(dual_quat: Any, *, scalar_first: bool = False) -> "RigidTransform":
        """From dual quaternions (..., 8), real part ``p`` then dual part ``d``, each scalar-last
        unless ``scalar_first``. They are normalised first (``|p| = 1``, ``d`` made orthogonal to
        ``p``, a zero ``p`` the identity); then ``R = R(p)``, ``t = 2 vec(d p*)``."""
        dq = _trailing(dual_quat, 8, "dual_quat")
        if scalar_first:
            dq = np.concatenate([np.roll(dq[..., :4], -1, -1), np.roll(dq[..., 4:], -1, -1)], -1)
        return RigidTransform._raw(se3.from_dual_quat(dq))

    @staticmethod
    def identity(num: Optional[int] = None, *, shape: Any = None) -> "RigidTransform":
        """The identity: one (``num=None``), ``num`` of them, or an array of ``shape``."""
        return RigidTransform._raw(np.tile(np.eye(4), _lead(num, shape) + (1, 1)))

    @staticmethod
    def concatenate(transforms: Any) -> "RigidTransform":
        """One object holding all the given transforms, along the first axis (a single
        transform counts as one)."""
        if isinstance(transforms, RigidTransform):
            return RigidTransform._raw(transforms.as_matrix())
        transforms = list(transforms)
        if not all(isinstance(x, RigidTransform) for x in transforms):
            raise TypeError("input must contain RigidTransform objects only")
        return RigidTransform._raw(
            np.concatenate([x._matrix[None] if x.single else x._matrix for x in transforms])
        )

    # ---- representations ----------------------------------------------------------------------

    def as_matrix(self) -> np.ndarray:
        """The matrices ``[[R, t], [0, 1]]``, shape (..., 4, 4) (a copy)."""
        return self._matrix.copy()

    def as_components(self) -> Tuple[np.ndarray, Rotation]:
        """``(translation, rotation)``: ``T x = rotation.apply(x) + translation``."""
        return self.translation, self.rotation

    def as_exp_coords(self) -> np.ndarray:
        """Exponential coordinates (..., 6): the rotation vector ``r`` (angle in ``[0, pi]``),
        then ``u = V^-1 t``, ``V^-1 = I - [r]x / 2 + k [r]x^2`` with
        ``k = (1 - (th / 2) cot(th / 2)) / th^2``, ``th = |r|``."""
        return se3.log(self._matrix)

    def as_dual_quat(self, *, scalar_first: bool = False) -> np.ndarray:
        """Unit dual quaternions (..., 8): the rotation's quaternion ``p``, then
        ``d = (t, 0) p / 2``, each scalar-last unless ``scalar_first``."""
        dq = se3.to_dual_quat(self._matrix)
        if scalar_first:
            dq = np.concatenate([np.roll(dq[..., :4], 1, -1), np.roll(dq[..., 4:], 1, -1)], -1)
        return dq

    @property
    def rotation(self) -> Rotation:
        """The rotation parts ``R``, as a ``Rotation`` of this object's shape."""
        return Rotation.from_matrix(self._matrix[..., :3, :3])

    @property
    def translation(self) -> np.ndarray:
        """The translation parts ``t``, shape (..., 3) (a copy)."""
        return self._matrix[..., :3, 3].copy()

    # ---- algebra ------------------------------------------------------------------------------

    def __mul__(self, other: Any) -> "RigidTransform":
        """``self * other``: ``other`` applies first; ``R = R1 R2``, ``t = R1 t2 + t1``. The
        shapes broadcast; the rotation blocks are made orthonormal again. A ``Rotation`` is
        promoted to a transform of zero translation (as in scipy 1.18)."""
        if isinstance(other, Rotation):
            other = RigidTransform.from_rotation(other)
        elif not isinstance(other, RigidTransform):
            return NotImplemented
        a, b = self._matrix, other._matrix
        try:
            np.broadcast_shapes(a.shape, b.shape)
        except ValueError:
            raise _broadcast_error(a.shape[:-2], b.shape[:-2]) from None
        return RigidTransform._raw(_orthonormalized(np.matmul(a, b)))

    def __rmul__(self, other: Any) -> "RigidTransform":
        """``rotation * self``: the rotation, promoted to a transform of zero translation,
        applies second (``Rotation.__mul__`` declines a transform, so Python lands here)."""
        if isinstance(other, Rotation):
            return RigidTransform.from_rotation(other) * self
        return NotImplemented

    def __pow__(self, n: Any) -> "RigidTransform":
        """``T^n = exp(n log T)`` for any real ``n`` (one formula for integers and fractions);
        ``n = -1`` is ``inv()`` and ``n = 0`` the identity."""
        arr = np.asarray(n)
        if arr.dtype.kind not in "biuf":
            return NotImplemented
        if arr.ndim > 1 or (arr.ndim == 1 and arr.shape != (1,)):
            raise ValueError("Array exponent must be a scalar")
        n = float(arr.reshape(()))
        m = self._matrix
        if n == 0:
            return RigidTransform._raw(np.tile(np.eye(4, dtype=m.dtype), m.shape[:-2] + (1, 1)))
        if n == -1:
            return self.inv()
        if n == 1:
            return RigidTransform._raw(m.copy())
        return RigidTransform._raw(se3.exp(n * se3.log(m)))

    def inv(self) -> "RigidTransform":
        """The inverse transforms ``[[R^T, -R^T t], [0, 1]]``."""
        rt = np.swapaxes(self._matrix[..., :3, :3], -1, -2)
        t = np.einsum("...ij,...j->...i", rt, self._matrix[..., :3, 3])
        return RigidTransform._raw(se3.assemble(rt, -t))

    def apply(self, vector: Any, inverse: bool = False) -> np.ndarray:
        """``R v + t`` (or ``R^T (v - t)`` with ``inverse``) for vectors (..., 3), broadcast
        against the transforms' shape."""
        v = qu.floats(vector)
        if v.ndim == 0 or v.shape[-1] != 3:
            raise ValueError(f"Expected vector to have shape (..., 3), got {v.shape}.")
        m = self._matrix
        try:
            np.broadcast_shapes(m.shape[:-2], v.shape[:-1])
        except ValueError:
            raise ValueError("operands could not be broadcast together") from None
        r, t = m[..., :3, :3], m[..., :3, 3]
        if inverse:
            return np.einsum("...ji,...j->...i", r, v - t)
        return np.einsum("...ij,...j->...i", r, v) + t

    def mean(self, weights: Any = None, axis: Any = None) -> "RigidTransform":
        """The mean over ``axis`` (all axes by default): the chordal L2 mean of the rotations
        (``Rotation.mean``) and the (weighted) arithmetic mean of the translations."""
        m = self._matrix[None] if self.single else self._matrix
        lead = m.shape[:-2]
        if lead[0] == 0:
            raise ValueError("Mean of an empty transform set is undefined.")
        axes = axes_of(axis, lead, "transform")
        t = m[..., :3, 3]
        if weights is None:
            w = None
            t_mean = np.mean(t, axis=axes)
        else:
            w = np.asarray(weights, dtype=qu.F64)
            if np.any(w < 0):
                raise ValueError("`weights` must be non-negative.")
            if w.shape != lead:
                raise ValueError(
                    f"Expected `weights` to match transform shape, got shape {w.shape} for "
                    f"{self.shape} transformations."
                )
            t_mean = np.sum(t * w[..., None], axis=axes) / np.sum(w, axis=axes)[..., None]
        q_mean = mean_quat(se3.quats(m), w, axes)
        return RigidTransform._raw(se3.assemble(qu.to_matrix(q_mean), t_mean.astype(m.dtype)))

    # ---- container ----------------------------------------------------------------------------

    @property
    def single(self) -> bool:
        """Whether this object holds one transform (shape ``()``)."""
        return self._matrix.ndim == 2

    @property
    def shape(self) -> Tuple[int, ...]:
        """The leading shape of the transforms."""
        return self._matrix.shape[:-2]

    def __len__(self) -> int:
        if self.single:
            raise TypeError("Single transform has no len")
        return self._matrix.shape[0]

    def __iter__(self) -> Iterator["RigidTransform"]:
        if self.single:
            raise TypeError("Single transform is not iterable.")
        for i in range(self._matrix.shape[0]):
            yield RigidTransform._raw(self._matrix[i].copy())

    def __getitem__(self, indexer: Any) -> "RigidTransform":
        if self.single:
            raise TypeError("Single transform is not subscriptable.")
        m = self._matrix
        if isinstance(indexer, np.ndarray) and indexer.dtype.kind in "iu":
            if m.shape[0] == 0:
                raise IndexError("cannot take from an empty array")
            return RigidTransform._raw(np.take(m, indexer, axis=0))
        if isinstance(indexer, np.ndarray) and indexer.dtype == bool:
            return RigidTransform._raw(m[indexer])
        # The constructor's shape check refuses an index that reaches into the 4x4 blocks.
        return RigidTransform(np.array(m[_leading(indexer)]), normalize=False, copy=False)

    def __setitem__(self, indexer: Any, value: "RigidTransform") -> None:
        if self.single:
            raise TypeError("Single transform is not subscriptable.")
        if not isinstance(value, RigidTransform):
            raise TypeError("value must be a RigidTransform object")
        m = self._matrix.copy()
        m[_leading(indexer)] = value._matrix
        self._matrix = m

    def __reduce__(self) -> Tuple[Callable, tuple]:
        # The stored matrices as they are: already checked, so not normalised again.
        return (RigidTransform, (self._matrix, False))

    def __repr__(self) -> str:
        lines = repr(self._matrix).splitlines()
        lines[1:] = [" " * 27 + line for line in lines[1:]]
        return "RigidTransform.from_matrix(" + "\n".join(lines) + ")"
