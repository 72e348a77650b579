"""The thread settings of the compiled core, and ``QUATKIT_NUM_THREADS`` read at import."""

from __future__ import annotations

import os
import warnings
from typing import Optional

from . import _quatkit as _rs


def set_num_threads(n: Optional[int] = None) -> None:
    """Threads used for large arrays (65536 rows and more): ``n >= 1``, or ``None`` / 0 for all
    cores (the default). Also set by the ``QUATKIT_NUM_THREADS`` environment variable at import.
    Results are identical for every thread count.
    """
    if n is None:
        n = 0
    n = int(n)
    if n < 0:
        raise ValueError(f"the number of threads must be >= 0, got {n}")
    _rs.set_num_threads(n)


def get_num_threads() -> int:
    """The number of threads used for large arrays."""
    return int(_rs.get_num_threads())


def _init_threads() -> None:
    env = os.environ.get("QUATKIT_NUM_THREADS", "").strip()
    if not env:
        return
    try:
        n = int(env)
        if n < 0:
            raise ValueError
    except ValueError:
        warnings.warn(
            f"QUATKIT_NUM_THREADS={env!r} is not a non-negative integer; using all cores",
            RuntimeWarning,
            stacklevel=2,
        )
        return
    _rs.set_num_threads(n)


_init_threads()
