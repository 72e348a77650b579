"""``Rotation``: scipy's ``scipy.spatial.transform.Rotation`` on the quatkit kernels.

One object holds one rotation (``single``, shape ``()``) or an array of them (any shape). It
stores unit quaternions scalar-last, shape ``shape + (4,)``, in float64, or float32 when every
input was float32 (scipy makes everything float64). The conversions are quat-core's batch kernels
(each within its stated error bound; see ACCURACY.md), so the results agree with scipy's to a few
ulps, and are more accurate where scipy loses digits (relative angles of nearby rotations, Euler
angles near gimbal lock).
"""

from __future__ import annotations

import warnings
from types import GenericAlias
from typing import Any, Iterator, Optional, Tuple

import numpy as np

from .. import _quatkit as _rs
from . import _quat as qu
from ._align import align_vectors
from ._davenport import as_davenport, from_davenport
from ._groups import create_group
from ._reduce import mean_quat, reduce_quat

# The orthogonality tolerances (float64, float32) below which a matrix converts exactly.
_TOLS = (1e-12, 1e-5)
_NO_TOLS = (np.inf, np.inf)

_GIMBAL = (
    "Gimbal lock detected. Setting third angle to zero since it is not possible to uniquely "
    "determine all angles."
)


def _shape_arg(num: Optional[int], shape: Any) -> tuple:
    """The leading shape from scipy's ``num`` / ``shape`` pair (``()`` for one rotation)."""
    if num is not None and shape is not None:
        raise ValueError("Only one of `num` or `shape` can be specified.")
    if shape is None:
        return () if num is None else (int(num),)
    if isinstance(shape, (int, np.integer)):
        return (int(shape),)
    if isinstance(shape, tuple) and all(isinstance(s, (int, np.integer)) for s in shape):
        return tuple(int(s) for s in shape)
    raise ValueError("`shape` must be an int or a tuple of ints.")


class Rotation:
    """Rotations in 3 dimensions, as scipy's ``Rotation``: build one with the ``from_*``
    constructors, read it with the ``as_*`` methods, compose with ``*``, apply with ``apply``.

    >>> import numpy as np
    >>> from quatkit.transform import Rotation as R
    >>> r = R.from_euler("z", 90, degrees=True)
    >>> np.round(r.apply([1.0, 0.0, 0.0]), 12) + 0.0
    array([0., 1., 0.])
    """

    __slots__ = ("_quat",)
    # `Rotation[...]` in annotations, as in scipy 1.18 (no type parameter is checked).
    __class_getitem__ = classmethod(GenericAlias)

    def __init__(
        self, quat: Any, normalize: bool = True, copy: bool = True, scalar_first: bool = False
    ):
        q = qu.floats(quat)
        if q.ndim == 0 or q.shape[-1] != 4:
            raise ValueError(f"Expected `quat` to have shape (..., 4), got {q.shape}.")
        if scalar_first:
            q = np.roll(q, -1, axis=-1)
        if normalize:
            q = qu.normalized(q)
        elif copy and q is quat:
            q = q.copy()
        self._quat = q

    @classmethod
    def _raw(cls, q: np.ndarray) -> "Rotation":
        """Wrap unit quaternions the caller owns (no copy, no checks)."""
        r = object.__new__(cls)
        r._quat = q
        return r

    # ---- construction -------------------------------------------------------------------------

    @staticmethod
    def from_quat(quat: Any, *, scalar_first: bool = False) -> "Rotation":
        """From quaternions, shape (..., 4), scalar-last unless ``scalar_first``; normalised."""
        return Rotation(quat, normalize=True, scalar_first=scalar_first)

    @staticmethod
    def from_matrix(matrix: Any, *, assume_valid: bool = False) -> "Rotation":
        """From rotation matrices, shape (..., 3, 3). A matrix that is not orthonormal gets the
        nearest rotation (the SVD's ``U V^T``, in Frobenius norm); a non-positive determinant is
        a ``ValueError``. Exact for rotation matrices (within 3 eps)."""
        m = qu.floats(matrix)
        if m.ndim < 2 or m.shape[-2:] != (3, 3):
            raise ValueError(f"Expected `matrix` to have shape (..., 3, 3), got {m.shape}")
        # Rotations within the tolerance convert exactly, the others through the nearest one;
        # a non-finite matrix or det <= 0 gives a NaN row, which scipy reports as an error.
        tols = _NO_TOLS if assume_valid else _TOLS
        out = _rs.one_from_matrix(m, qu.ORDER, tols)
        if out is not None:
            if out[3] == out[3]:
                return Rotation._raw(out)
            bad = 1
        else:
            m = qu.c_of(m, m.dtype)
            out = np.empty(m.shape[:-2] + (4,), m.dtype)
            tol = tols[0] if m.dtype == qu.F64 else tols[1]
            bad, _ = _rs.matrix_to_quat(m, out, qu.ORDER, "checked", tol)
        if bad:
            flat_m = m.reshape(-1, 3, 3)
            refused = np.isnan(out.reshape(-1, 4)[:, 3]) & np.isfinite(flat_m).all(axis=(1, 2))
            if refused.any():
                first = int(np.argmax(refused))
                raise ValueError(
                    "Non-positive determinant (left-handed or null coordinate frame) in "
                    f"rotation matrix {first}: {flat_m[first]}."
                )
        return Rotation._raw(out)

    @staticmethod
    def from_rotvec(rotvec: Any, degrees: bool = False) -> "Rotation":
        """From rotation vectors (axis times angle), shape (..., 3)."""
        v = qu.floats(rotvec)
        if v.ndim == 0 or v.shape[-1] != 3:
            raise ValueError(f"Expected `rot_vec` to have shape (..., 3), got {v.shape}")
        if degrees:
            v = np.deg2rad(v)
        return Rotation._raw(qu.from_rotvec(v))

    @staticmethod
    def from_mrp(mrp: Any) -> "Rotation":
        """From modified Rodrigues parameters ``axis * tan(angle / 4)``, shape (..., 3)."""
        p = qu.floats(mrp)
        if p.ndim == 0 or p.shape[-1] != 3:
            raise ValueError(f"Expected `mrp` to have shape (..., 3), got {p.shape}")
        return Rotation._raw(qu.from_mrp(p))

    @staticmethod
    def from_euler(seq: str, angles: Any, degrees: bool = False) -> "Rotation":
        """From Euler angles: ``seq`` of 1 to 3 axes, lowercase extrinsic, uppercase
        intrinsic; ``angles`` of shape (..., len(seq)) (or a scalar for one axis)."""
        if seq in _SEQ3 and not degrees:
            # The compiled single-row call takes only a float ndarray of shape (3,) (None for
            # anything else), so it goes first: no conversion to pay on one rotation.
            one = _rs.one_euler(angles, qu.ORDER, seq)
            if one is not None:
                return Rotation._raw(one)
        a = qu.floats(angles)
        seq = _euler_seq(seq, max_len=3)
        n = len(seq)
        a = np.atleast_1d(a)
        if degrees:
            a = np.deg2rad(a)
        if a.shape[-1] != n:
            raise ValueError(
                "Expected last dimension of `angles` to match number of sequence axes "
                f"specified, got {a.shape[-1]}."
            )
        if n < 3:
            # A shorter sequence is a 3-axis one with zero angles on the added axes.
            seq = _padded(seq)
            a = np.concatenate([a, np.zeros(a.shape[:-1] + (3 - n,), a.dtype)], axis=-1)
        a = qu.c_of(a, a.dtype)
        out = np.empty(a.shape[:-1] + (4,), a.dtype)
        _rs.euler_to_quat(a, out, qu.ORDER, seq)
        return Rotation._raw(out)

    @staticmethod
    def from_davenport(axes: Any, order: str, angles: Any, degrees: bool = False) -> "Rotation":
        """From Davenport angles about up to three axes, each orthogonal to the next."""
        return Rotation._raw(from_davenport(axes, order, angles, degrees))

    @staticmethod
    def identity(num: Optional[int] = None, *, shape: Any = None) -> "Rotation":
        """The identity: one (``num=None``), ``num`` of them, or an array of ``shape``."""
        return Rotation._raw(qu.identity(_shape_arg(num, shape)))

    @staticmethod
    def random(
        num: Optional[int] = None, rng: Any = None, *, shape: Any = None, random_state: Any = None
    ) -> "Rotation":
        """Uniformly distributed rotations (normalised Gaussian quaternions)."""
        lead = _shape_arg(num, shape)
        gen = random_state if rng is None and random_state is not None else rng
        if not isinstance(gen, (np.random.Generator, np.random.RandomState)):
            gen = np.random.default_rng(gen)
        sample = gen.normal(size=lead + (4,))
        return Rotation(sample, normalize=True, copy=False)

    @staticmethod
    def concatenate(rotations: Any) -> "Rotation":
        """One object holding all the given rotations, along the first axis."""
        if isinstance(rotations, Rotation):
            return Rotation(rotations.as_quat(), normalize=False)
        rotations = list(rotations)
        if not all(isinstance(r, Rotation) for r in rotations):
            raise TypeError("input must contain Rotation objects only")
        quats = [np.atleast_2d(r._quat) for r in rotations]
        return Rotation._raw(np.concatenate(quats, axis=0))

    @staticmethod
    def align_vectors(
        a: Any, b: Any, weights: Any = None, return_sensitivity: bool = False
    ) -> Tuple[Any, ...]:
        """The rotation that best maps the vectors ``b`` onto ``a`` (Wahba's problem), the root
        sum of squared distances, and with ``return_sensitivity`` its sensitivity matrix."""
        q, rssd, sens = align_vectors(a, b, weights, return_sensitivity)
        if return_sensitivity:
            return Rotation._raw(q), rssd, sens
        return Rotation._raw(q), rssd

    @classmethod
    def create_group(cls, group: str, axis: str = "Z") -> "Rotation":
        """The rotations of a point group: ``"I"``, ``"O"``, ``"T"``, ``"Dn"`` or ``"Cn"``."""
        return cls._raw(create_group(group, axis))

    # ---- representations ----------------------------------------------------------------------

    def as_quat(self, canonical: bool = False, *, scalar_first: bool = False) -> np.ndarray:
        """The unit quaternions, shape (..., 4), scalar-last unless ``scalar_first``;
        ``canonical`` picks the one with ``w >= 0``."""
        q = qu.canonical(self._quat) if canonical else self._quat.copy()
        return np.roll(q, 1, axis=-1) if scalar_first else q

    def as_matrix(self) -> np.ndarray:
        """Rotation matrices, shape (..., 3, 3) (3 eps per entry)."""
        return qu.to_matrix(self._quat)

    def as_rotvec(self, degrees: bool = False) -> np.ndarray:
        """Rotation vectors, shape (..., 3), angle in ``[0, pi]``."""
        v = qu.to_rotvec(self._quat)
        return np.rad2deg(v) if degrees else v

    def as_mrp(self) -> np.ndarray:
        """Modified Rodrigues parameters of the shorter rotation (norm at most 1)."""
        return qu.to_mrp(self._quat)

    def as_euler(self, seq: str, degrees: bool = False, *, suppress_warnings: bool = False):
        """Euler angles for a 3-axis ``seq``; at gimbal lock the third angle is 0 (a
        ``UserWarning`` unless ``suppress_warnings``). Middle angle within 2 eps."""
        if seq not in _SEQ3:
            seq = _euler_seq(seq, max_len=3, exact=True)
        q = self._quat
        # One rotation away from gimbal lock, or None: the general path, which reports a lock.
        out = _rs.one_as_euler(q, qu.ORDER, seq)
        if out is None:
            q = qu.c_of(q, q.dtype)
            out = np.empty(q.shape[:-1] + (3,), q.dtype)
            locked = _rs.quat_to_euler(q, out, qu.ORDER, seq, None)
            if locked and not suppress_warnings:
                warnings.warn(_GIMBAL, UserWarning, stacklevel=2)
        return np.rad2deg(out) if degrees else out

    def as_davenport(
        self, axes: Any, order: str, degrees: bool = False, *, suppress_warnings: bool = False
    ) -> np.ndarray:
        """Davenport angles about three axes, each orthogonal to the next."""
        angles, locked = as_davenport(self._quat, axes, order, degrees)
        if locked and not suppress_warnings:
            warnings.warn(_GIMBAL, UserWarning, stacklevel=2)
        return angles

    # ---- algebra ------------------------------------------------------------------------------

    def __mul__(self, other: Any) -> "Rotation":
        if not isinstance(other, Rotation):
            return NotImplemented
        p, q = self._quat, other._quat
        if p.ndim > 1 and q.ndim > 1:
            try:
                np.broadcast_shapes(p.shape, q.shape)
            except ValueError:
                raise ValueError(
                    f"Cannot broadcast {p.shape[:-1]} rotations in first to {q.shape[:-1]} "
                    "rotations in second object."
                ) from None
        # Renormalised, as scipy does, so that long chains of products do not drift.
        return Rotation._raw(qu.unit(qu.compose(p, q)))

    def __pow__(self, n: Any, modulus: Any = None) -> "Rotation":
        if modulus is not None:
            raise NotImplementedError("modulus not supported")
        if not isinstance(n, (int, float)):
            arr = np.asarray(n)
            if arr.ndim > 1 or (arr.ndim == 1 and arr.shape != (1,)):
                raise ValueError("Array exponent must be a scalar")
            n = float(arr.reshape(()))
        q = self._quat
        if n == 0:
            return Rotation._raw(qu.identity(q.shape[:-1], q.dtype))
        if n == -1:
            return self.inv()
        if n == 1:
            return Rotation._raw(q.copy())
        return Rotation._raw(qu.from_rotvec(n * qu.to_rotvec(q)))

    def inv(self) -> "Rotation":
        """The inverse rotations."""
        return Rotation._raw(qu.inverse(self._quat))

    def magnitude(self) -> Any:
        """Rotation angles in ``[0, pi]`` radians (2 eps relative, even near 0)."""
        return qu.magnitude(self._quat)

    def apply(self, vectors: Any, inverse: bool = False) -> np.ndarray:
        """Rotate vectors, shape (..., 3), broadcast against the rotations' shape."""
        v = qu.floats(vectors)
        q = qu.inverse(self._quat) if inverse else self._quat
        one = _rs.one_rotate(q, v, qu.ORDER)
        if one is not None:
            return one
        if v.ndim == 0 or v.shape[-1] != 3:
            raise ValueError(f"Expected input of shape (..., 3), got {v.shape}.")
        try:
            lead = np.broadcast_shapes(q.shape[:-1], v.shape[:-1])
        except ValueError:
            raise ValueError(
                f"Cannot broadcast {q.shape[:-1]} rotations to {v.shape[:-1]} vectors."
            ) from None
        return qu.rotate(q, v, lead)

    def approx_equal(
        self, other: "Rotation", atol: Optional[float] = None, degrees: bool = False
    ) -> Any:
        """Whether each rotation is within ``atol`` (radians, 1e-8 by default) of ``other``'s."""
        if atol is None:
            if degrees:
                warnings.warn(
                    "atol must be set to use the degrees flag, defaulting to 1e-8 radians.",
                    stacklevel=2,
                )
            atol = 1e-8
        elif degrees:
            atol = np.deg2rad(atol)
        p, q = self._quat, other._quat
        try:
            if p.shape != q.shape:
                np.broadcast_shapes(p.shape[:-1], q.shape[:-1])
        except ValueError:
            raise ValueError(
                f"Expected broadcastable shapes in both rotations, got {p.shape[:-1]} "
                f"rotations in first and {q.shape[:-1]} rotations in second object."
            ) from None
        return qu.angle_between(p, q) < atol

    def mean(self, weights: Any = None, axis: Any = None) -> "Rotation":
        """The chordal L2 mean (Markley's: the principal eigenvector of ``sum w q q^T``),
        over ``axis`` (all axes by default)."""
        return Rotation._raw(mean_quat(self._quat, weights, axis))

    def reduce(
        self,
        left: Optional["Rotation"] = None,
        right: Optional["Rotation"] = None,
        return_indices: bool = False,
    ) -> Any:
        """The smallest rotations ``l * self * r`` over the elements of two groups."""
        q, li, ri = reduce_quat(
            self._quat,
            None if left is None else left._quat,
            None if right is None else right._quat,
        )
        r = Rotation._raw(q)
        return (r, li, ri) if return_indices else r

    # ---- container ----------------------------------------------------------------------------

    @property
    def single(self) -> bool:
        """Whether this object holds one rotation (shape ``()``)."""
        return self._quat.ndim == 1

    @property
    def shape(self) -> Tuple[int, ...]:
        """The leading shape of the rotations."""
        return self._quat.shape[:-1]

    def __len__(self) -> int:
        if self._quat.ndim == 1:
            raise TypeError("Single rotation has no len().")
        return self._quat.shape[0]

    def __bool__(self) -> bool:
        return True

    def __iter__(self) -> Iterator["Rotation"]:
        if self._quat.ndim == 1:
            raise TypeError("Single rotation is not iterable.")
        for i in range(self._quat.shape[0]):
            yield Rotation._raw(self._quat[i].copy())

    def __getitem__(self, indexer: Any) -> "Rotation":
        if self._quat.ndim == 1:
            raise TypeError("Single rotation is not subscriptable.")
        if isinstance(indexer, np.ndarray) and indexer.dtype.kind in "iu":
            if self._quat.shape[0] == 0:
                raise IndexError("cannot do a non-empty take from an empty axes.")
            return Rotation._raw(np.take(self._quat, indexer, axis=0))
        if isinstance(indexer, np.ndarray) and indexer.dtype == bool:
            return Rotation._raw(self._quat[indexer].copy())
        return Rotation._raw(np.array(self._quat[indexer, ...]))

    def __setitem__(self, indexer: Any, value: "Rotation") -> None:
        if self._quat.ndim == 1:
            raise TypeError("Single rotation is not subscriptable.")
        if not isinstance(value, Rotation):
            raise TypeError("value must be a Rotation object")
        q = self._quat.copy()
        q[indexer, ...] = value._quat
        self._quat = q

    def __getstate__(self) -> Tuple[np.ndarray, bool]:
        return (self._quat, self.single)

    def __setstate__(self, state: Tuple[np.ndarray, bool]) -> None:
        quat, single = state
        self._quat = np.array(quat[0] if single and quat.ndim == 2 else quat)

    def __repr__(self) -> str:
        lines = repr(self.as_matrix()).splitlines()
        lines[1:] = [" " * 21 + line for line in lines[1:]]
        return "Rotation.from_matrix(" + "\n".join(lines) + ")"


_SEQ3 = frozenset(
    a + b + c for a in "xyz" for b in "xyz" for c in "xyz" if a != b != c
) | frozenset(a + b + c for a in "XYZ" for b in "XYZ" for c in "XYZ" if a != b != c)


def _padded(seq: str) -> str:
    """``seq`` (one or two axes) extended to three, each axis differing from the one before."""
    letters = "xyz" if seq.islower() else "XYZ"
    while len(seq) < 3:
        seq += next(c for c in letters if c != seq[-1] and c not in seq[-2:-1])
    return seq


def _euler_seq(seq: Any, max_len: int, exact: bool = False) -> str:
    """scipy's Euler-sequence checks and messages."""
    if not isinstance(seq, str):
        raise TypeError(f"Expected `seq` to be a string, got {type(seq)}")
    num_axes = len(seq)
    if num_axes < 1 or num_axes > max_len or (exact and num_axes != max_len):
        raise ValueError(
            f"Expected axis specification to be a non-empty string of upto 3 characters, got {seq}"
            if not exact
            else f"Expected 3 axes, got {seq}."
        )
    intrinsic = seq.isupper() and set(seq) <= set("XYZ")
    extrinsic = seq.islower() and set(seq) <= set("xyz")
    if not (intrinsic or extrinsic):
        raise ValueError(
            f"Expected axes from `seq` to be from ['x', 'y', 'z'] or ['X', 'Y', 'Z'], got {seq}"
        )
    if any(a == b for a, b in zip(seq, seq[1:])):
        raise ValueError(f"Expected consecutive axes to be different, got {seq}")
    return seq
