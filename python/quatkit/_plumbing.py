"""Array plumbing of the public functions, no maths: dtypes, trailing shapes, broadcasting,
C-contiguity, ``out=`` and ``errors="raise"``.

The single-rotation fast path: with ``out=None`` and ``errors="propagate"`` a function first
offers its arguments to the compiled single-row function (``_quatkit.one_*``), which takes them
only if they are one C-contiguous float64, or float32, rotation of the exact shape (all arguments
of one dtype; one test, in the compiled core), returns a new array of that dtype, and returns None
otherwise; the general path then runs.

The compiled core checks the buffers it borrows again (dtype, contiguity, whole rows, overlap):
that is its safety, not a second validation of the user's arguments, which happens here.
"""

from __future__ import annotations

from typing import Optional, Sequence, Tuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._names import check_errors

F32 = np.dtype(np.float32)
F64 = np.dtype(np.float64)

QUAT_BAD = "non-finite or zero quaternion in `q`"

# The annotations of the public functions' ``out=`` and results.
Out = Optional[np.ndarray]
Floats = NDArray[np.floating]


def as_float(x: ArrayLike, name: str) -> np.ndarray:
    """``x`` as a float32 or float64 array (integers become float64, other dtypes TypeError)."""
    a = np.asarray(x)
    dt = a.dtype
    if dt == np.float64 or dt == np.float32:
        return a
    if dt.kind in "iu":
        return a.astype(np.float64)
    raise TypeError(f"`{name}` must be an array of float32, float64 or integers, got dtype {dt}")


def as_floats(*named: Tuple[ArrayLike, str]) -> Tuple[np.dtype, list]:
    """Several inputs in one common float dtype: float32 only when all are float32."""
    arrs = [as_float(x, n) for x, n in named]
    if all(a.dtype == F32 for a in arrs):
        return F32, arrs
    return F64, [a if a.dtype == F64 else a.astype(F64) for a in arrs]


def trailing(a: np.ndarray, n: int, name: str) -> None:
    """A ``ValueError`` unless ``a`` has shape ``(..., n)``."""
    if a.ndim == 0 or a.shape[-1] != n:
        raise ValueError(f"`{name}` must have shape (..., {n}), got {a.shape}")


def quat_input(q: ArrayLike, name: str = "q") -> np.ndarray:
    """``q`` as a float array of shape ``(..., 4)``."""
    a = as_float(q, name)
    trailing(a, 4, name)
    return a


def contiguous(a: np.ndarray) -> np.ndarray:
    """C-contiguous, copying only when needed."""
    return a if a.flags.c_contiguous else np.ascontiguousarray(a)


def broadcast(a: np.ndarray, lead: tuple) -> np.ndarray:
    """``a`` (..., k) broadcast to leading shape ``lead``, C-contiguous."""
    if a.shape[:-1] != lead:
        a = np.broadcast_to(a, lead + a.shape[-1:])
    return contiguous(a)


def lead_shape(*arrs: np.ndarray, names: Sequence[str]) -> tuple:
    """The broadcast leading shape of arrays of rows, or a ``ValueError`` naming them."""
    first = arrs[0].shape[:-1]
    if all(a.shape[:-1] == first for a in arrs[1:]):
        return first
    try:
        return np.broadcast_shapes(*(a.shape[:-1] for a in arrs))
    except ValueError:
        shapes = ", ".join(f"`{n}` {a.shape}" for a, n in zip(arrs, names))
        raise ValueError(f"leading shapes do not broadcast: {shapes}") from None


def output(out: Optional[np.ndarray], shape: tuple, dtype: np.dtype, inputs: Sequence[np.ndarray]):
    """(array the kernel writes, array to copy it into afterwards or None) for ``out=``."""
    if out is None:
        return np.empty(shape, dtype), None
    if not isinstance(out, np.ndarray):
        raise TypeError(f"`out` must be a numpy array, got {type(out).__name__}")
    if out.dtype != dtype:
        raise TypeError(f"`out` must have dtype {dtype}, got {out.dtype}")
    if out.shape != shape:
        raise ValueError(f"`out` must have shape {shape}, got {out.shape}")
    if not out.flags.writeable:
        raise ValueError("`out` is read-only")
    if out.flags.c_contiguous and not any(np.may_share_memory(out, a) for a in inputs):
        return out, None
    return np.empty(shape, dtype), out


def finish(work: np.ndarray, target: Optional[np.ndarray], out: Optional[np.ndarray]):
    """The result of a call: ``out`` filled, or the new array (a numpy scalar when 0-d)."""
    if target is not None:
        target[...] = work
        return target
    if out is None and work.ndim == 0:
        return work[()]
    return work


def bad_quat_rows(q: np.ndarray) -> np.ndarray:
    """Mask of rows that are not usable quaternions: a non-finite component or all zero."""
    return ~np.isfinite(q).all(axis=-1) | ~(q != 0).any(axis=-1)


def bad_vec_rows(v: np.ndarray) -> np.ndarray:
    """Mask of rows with a non-finite component."""
    return ~np.isfinite(v).all(axis=-1)


def raise_first(lead: tuple, what: str, count: int, first: int) -> None:
    """The ``errors="raise"`` ``ValueError``: ``count`` bad rows, the first at flat index
    ``first`` of the leading shape ``lead``."""
    where = f"row {first}"
    if len(lead) > 1:
        where += f" (index {tuple(int(i) for i in np.unravel_index(first, lead))})"
    elif len(lead) == 0:
        where = "the only row"
    raise ValueError(f"{count} invalid row(s) ({what}); first at {where}")


def raise_bad(lead: tuple, what: str, *masks: np.ndarray) -> None:
    """:func:`raise_first` if any mask (broadcast to ``lead``) has a True row."""
    bad = None
    for m in masks:
        m = np.broadcast_to(m, lead)
        bad = m if bad is None else (bad | m)
    if bad is None or not bad.any():
        return
    flat = np.flatnonzero(bad)
    raise_first(lead, what, flat.size, int(flat[0]))


def bad_rows(a: np.ndarray) -> np.ndarray:
    """:func:`bad_quat_rows` for rows of 4, :func:`bad_vec_rows` for others."""
    return bad_quat_rows(a) if a.shape[-1] == 4 else bad_vec_rows(a)


def two_inputs(
    a: ArrayLike, b: ArrayLike, widths: Tuple[int, int], names: Tuple[str, str], errors: str
):
    """``(dtype, a, b, lead)``: two row arrays in one float dtype, rows of ``widths`` (4:
    quaternions, 3: vectors), and their broadcast leading shape; with ``errors="raise"``, their
    bad rows raise."""
    strict = check_errors(errors)
    dt, (a, b) = as_floats((a, names[0]), (b, names[1]))
    trailing(a, widths[0], names[0])
    trailing(b, widths[1], names[1])
    lead = lead_shape(a, b, names=names)
    if strict:
        what = f"non-finite or zero quaternion in `{names[0]}`"
        what += f" or `{names[1]}`" if widths[1] == 4 else f", or non-finite vector in `{names[1]}`"
        raise_bad(lead, what, bad_rows(a), bad_rows(b))
    return dt, a, b, lead


def map_rows(kernel, x, name, n_in, tail_out, order, out, errors, what=QUAT_BAD):
    """``kernel(x, work, order)`` on ``x`` (..., n_in) into a result (...) + ``tail_out``; with
    ``errors="raise"``, the bad rows of ``x`` (:func:`bad_rows`, ``what`` says why) raise first."""
    strict = check_errors(errors)
    a = as_float(x, name)
    trailing(a, n_in, name)
    lead = a.shape[:-1]
    if strict:
        raise_bad(lead, what, bad_rows(a))
    a = contiguous(a)
    work, target = output(out, lead + tail_out, a.dtype, (a,))
    kernel(a, work, order)
    return finish(work, target, out)
