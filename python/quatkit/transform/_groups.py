"""The rotation point groups of ``Rotation.create_group``, as unit quaternions (scalar-last, one
of each ``+-q`` pair).

* ``Cn``: the ``n`` rotations by ``2 pi k / n`` about the axis.
* ``Dn``: ``Cn`` and the ``n`` half-turns about the axes perpendicular to it at ``pi k / n``
  (the first along the next basis axis).
* ``T`` (12), ``O`` (24), ``I`` (60): the rotations of the tetrahedron with vertices ``(1, 1,
  1), (1, -1, -1), ...``, the octahedron ``(+-1, 0, 0), ...`` and the icosahedron ``(0, +-1,
  +-phi)`` with its cyclic shifts: each group is closed from two of its rotations by repeated
  products (quat-core's Hamilton product), which needs no table of elements.
"""

from __future__ import annotations

from functools import lru_cache
from typing import Any

import numpy as np

from . import _quat as qu

_AXES = ["x", "y", "z", "X", "Y", "Z"]


def _cyclic(n: int, axis: int) -> np.ndarray:
    return qu.about(np.eye(3)[axis], 2 * np.pi * np.arange(n) / n)


def _dihedral(n: int, axis: int) -> np.ndarray:
    theta = np.pi * np.arange(n) / n
    u, v = np.eye(3)[(axis + 1) % 3], np.eye(3)[(axis + 2) % 3]
    perp = np.cos(theta)[:, None] * u + np.sin(theta)[:, None] * v
    return np.concatenate([_cyclic(n, axis), qu.about(perp, np.full(n, np.pi))])


@lru_cache(maxsize=None)
def _closure(name: str) -> np.ndarray:
    phi = (1 + np.sqrt(5)) / 2
    gens = {
        "T": [qu.about([1, 1, 1], 2 * np.pi / 3), qu.about([1, 0, 0], np.pi)],
        "O": [qu.about([1, 1, 1], 2 * np.pi / 3), qu.about([1, 0, 0], np.pi / 2)],
        "I": [qu.about([1, 1, 1], 2 * np.pi / 3), qu.about([0, 1, phi], 2 * np.pi / 5)],
    }[name]
    found = [qu.identity(())]
    seen = {_key(found[0])}
    frontier = list(found)
    while frontier:
        nxt = []
        for g in frontier:
            for h in gens:
                p = qu.compose(h, g)
                k = _key(p)
                if k not in seen:
                    seen.add(k)
                    found.append(p)
                    nxt.append(p)
        frontier = nxt
    out = np.array(found)
    out.setflags(write=False)
    return out


def _key(q: np.ndarray) -> tuple:
    """The same key for ``q`` and ``-q``: rounded (the products carry rounding errors), with
    the sign that makes the first clearly non-zero component (in ``w, x, y, z``) positive."""
    r = np.round(q, 9) + 0.0
    first = next(c for c in r[[3, 0, 1, 2]] if abs(c) > 1e-6)
    return tuple(r if first > 0 else -r + 0.0)


def create_group(group: Any, axis: Any) -> np.ndarray:
    if not isinstance(group, str):
        raise ValueError("`group` argument must be a string")
    if not isinstance(axis, str) or axis not in _AXES:
        raise ValueError("`axis` must be one of " + ", ".join(_AXES))
    if group in ("I", "O", "T"):
        return _closure(group).copy()
    if len(group) < 2 or group[0] not in "CD" or not group[1:].isdigit():
        raise ValueError("`group` must be one of 'I', 'O', 'T', 'Dn', 'Cn'")
    n = int(group[1:])
    if n < 1:
        raise ValueError("Group order must be positive")
    ax = "xyz".index(axis.lower())
    return _cyclic(n, ax) if group[0] == "C" else _dihedral(n, ax)
