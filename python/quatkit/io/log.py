"""A log in memory: :class:`Chunk` (consecutive rows, as every reader yields them), :class:`Log`
(a whole log), :func:`collect`, and :class:`LogFormatError` (quat-io's error for a bad input).

Times are int64 nanoseconds; the rotation is ``q`` (w, x, y, z) or ``R`` (row-major 3x3
flattened to 9); positions and PX4's ``quat_reset_counter`` when the format has them.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import List, Optional

import numpy as np

from .. import _quatkit as _rs

LogFormatError = _rs.LogFormatError


@dataclass
class Chunk:
    """Consecutive rows of a log."""

    t: np.ndarray  # int64 ns, shape (n,)
    q: Optional[np.ndarray] = None  # (n, 4) float64, w x y z
    R: Optional[np.ndarray] = None  # (n, 9) float64, row-major
    p: Optional[np.ndarray] = None  # (n, 3) float64 positions
    reset: Optional[np.ndarray] = None  # (n,) int64 PX4 quat_reset_counter
    first_line: int = 0
    skipped: int = 0

    def __len__(self):
        return len(self.t)


@dataclass
class Log:
    """A whole log in memory (the concatenation of the chunks)."""

    t: np.ndarray
    q: Optional[np.ndarray] = None
    R: Optional[np.ndarray] = None
    p: Optional[np.ndarray] = None
    reset: Optional[np.ndarray] = None
    skipped: int = 0
    # The conventions (``convention``, ``direction``, ``frames``, ...), as a Parquet file's
    # metadata holds them; None: quatkit's own (Hamilton, body->world).
    meta: Optional[dict] = None

    def __len__(self):
        return len(self.t)

    def to_arrow(self, *, flat: bool = False, **conventions):
        """A ``pyarrow.Table`` over this Log's buffers (:func:`quatkit.io.frames.to_arrow`)."""
        from .frames import to_arrow

        return to_arrow(self, flat=flat, **conventions)

    def to_polars(self, *, flat: bool = False, **conventions):
        """A ``polars.DataFrame`` over this Log's buffers (:func:`quatkit.io.frames.to_polars`)."""
        from .frames import to_polars

        return to_polars(self, flat=flat, **conventions)

    def to_pandas(self, **conventions):
        """A ``pandas.DataFrame`` of flat columns (:func:`quatkit.io.frames.to_pandas`)."""
        from .frames import to_pandas

        return to_pandas(self, **conventions)


def _cat(chunks: List[Chunk], name):
    vals = [getattr(c, name) for c in chunks]
    if not vals or any(v is None for v in vals):
        return None
    return vals[0] if len(vals) == 1 else np.concatenate(vals)


def collect(chunks) -> Log:
    """Concatenates chunks into a :class:`Log`."""
    chunks = list(chunks)
    t = _cat(chunks, "t")
    return Log(
        t=t if t is not None else np.empty(0, np.int64),
        q=_cat(chunks, "q"),
        R=_cat(chunks, "R"),
        p=_cat(chunks, "p"),
        reset=_cat(chunks, "reset"),
        skipped=sum(c.skipped for c in chunks),
    )
