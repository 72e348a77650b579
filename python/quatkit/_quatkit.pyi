"""Stubs of the compiled core ``quatkit._quatkit`` (private: use the functions of ``quatkit``).

Every array argument must be a C-contiguous numpy array of one float dtype (float32 or float64;
``out`` and the inputs alike); quaternion arrays have shape ``(..., 4)`` in ``order``, vectors
``(..., 3)``; ``out`` is written in place and must not overlap an input. The GIL is released while
the kernel runs; calls of ``get_min_parallel_rows()`` rows and more run on ``get_num_threads()``
threads.
"""

from typing import Literal, Optional

import numpy as np
from numpy.typing import NDArray

_F = NDArray[np.floating]
_Order = Literal["wxyz", "xyzw"]

DEFAULT_MIN_PARALLEL_ROWS: int

def compose(p: _F, q: _F, out: _F, order: _Order) -> None:
    """``out = p * q`` row by row (Hamilton product); shapes (..., 4), equal."""

def compose_one(p: _F, p_first: bool, q: _F, out: _F, order: _Order) -> None:
    """``out = p * q[i]`` (``p_first=False``) or ``q[i] * p`` (``p_first=True``); ``p`` shape (4,)."""

def rotate(q: _F, v: _F, out: _F, order: _Order) -> None:
    """``out[i] = q[i] v[i] q[i]*``; ``q`` (..., 4), ``v`` and ``out`` (..., 3), same rows."""

def rotate_by_one(q: _F, v: _F, out: _F, order: _Order) -> None:
    """``out[i] = R(q) v[i]`` for one ``q`` of shape (4,)."""

def inverse(q: _F, out: _F, order: _Order) -> None:
    """``out = q* / |q|^2`` row by row."""

def normalize(q: _F, out: _F, order: _Order) -> None:
    """``out = q / |q|`` row by row."""

def canonical(q: _F, out: _F, order: _Order) -> None:
    """``out`` = the canonical sign of each row (``w > 0``)."""

def angle(q: _F, out: _F, order: _Order) -> None:
    """``out[i]`` = the angle of ``q[i]`` in [0, pi]; ``out`` has ``q.shape[:-1]``."""

def parse_euler_seq(seq: str) -> str:
    """The scipy spelling of an Euler sequence; ``ValueError`` if it is not one."""

def quat_to_euler(
    q: _F, seq: str, out: _F, order: _Order, gimbal: Optional[NDArray[np.bool_]] = None
) -> int:
    """Euler angles (radians) into ``out`` (..., 3); the gimbal mask into ``gimbal`` (...) if
    given. Returns the number of rows at gimbal lock."""

def set_num_threads(n: int) -> None:
    """Threads for large calls (0: all cores)."""

def get_num_threads() -> int: ...
def default_num_threads() -> int: ...
def set_min_parallel_rows(n: int) -> None:
    """Rows from which a call runs on several threads."""

def get_min_parallel_rows() -> int: ...
def simd_path() -> str:
    """The kernels' instruction set: ``baseline``, ``avx2+fma``, ``avx512`` or ``neon``."""

def _panic_for_test(in_worker: bool) -> None:
    """Test hook: a Rust panic in a kernel run (raises ``RuntimeError``)."""
