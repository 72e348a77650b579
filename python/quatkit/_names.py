"""The names quatkit accepts, in one place: quaternion orders, ``errors=`` values and the
representation grammar of :func:`quatkit.convert` (``"quat:xyzw"``, ``"euler:ZYX:deg"``, ...).

The compiled core parses the options it receives itself (``order``, the Euler sequence, the
resample method); the checks here serve the functions that never reach it with that option
(``conjugate``, ``identity``, ``random``) and the ``errors=`` flag, which only Python reads.
Euler sequences have one owner, quat-core: :func:`euler_seq` asks it.
"""

from __future__ import annotations

from typing import NamedTuple, Optional

from . import _quatkit as _rs

ORDERS = ("wxyz", "xyzw")
ERRORS = ("propagate", "raise")


def check_order(order: str) -> str:
    """``order`` if it is ``"wxyz"`` or ``"xyzw"``, else a ``ValueError``."""
    if order not in ORDERS:
        raise ValueError(f"order must be 'wxyz' or 'xyzw', got {order!r}")
    return order


def check_errors(errors: str) -> bool:
    """True when invalid rows must raise (``errors="raise"``); a ``ValueError`` for other values."""
    if errors not in ERRORS:
        raise ValueError(f"errors must be 'propagate' or 'raise', got {errors!r}")
    return errors == "raise"


def euler_seq(seq: str) -> str:
    """The scipy spelling of an Euler sequence (``"xyz"``, ``"ZYX"``, ``"sxyz"``, ``"rzyx"``);
    a ``ValueError`` if it is not one."""
    return _rs.parse_euler_seq(seq)


REPR_HELP = (
    '"quat" (= "quat:wxyz"), "quat:xyzw", "matrix", "rotvec", "rotvec:deg", "mrp", '
    '"euler:<SEQ>", "euler:<SEQ>:deg" (SEQ as in as_euler, e.g. "euler:ZYX:deg"), '
    '"axis_angle", "axis_angle:deg" (a tuple (axis, angle))'
)


class Representation(NamedTuple):
    """A parsed representation string: its kind, the order or Euler sequence, and degrees."""

    kind: str
    detail: Optional[str]
    degrees: bool


def parse_representation(s: str, name: str) -> Representation:
    """The :class:`Representation` of a string of the grammar :data:`REPR_HELP` lists; a
    ``TypeError`` for a non-string, a ``ValueError`` naming ``name`` and the valid forms else."""
    if not isinstance(s, str):
        raise TypeError(f"`{name}` must be a string, got {type(s).__name__}")
    kind, *rest = s.split(":")
    bad = ValueError(f"unknown representation {s!r} for `{name}`; valid: {REPR_HELP}")
    if kind == "quat" and len(rest) <= 1:
        order = rest[0] if rest else "wxyz"
        if order in ORDERS:
            return Representation("quat", order, False)
    elif kind in ("matrix", "mrp") and not rest:
        return Representation(kind, None, False)
    elif kind in ("rotvec", "axis_angle") and rest in ([], ["deg"]):
        return Representation(kind, None, bool(rest))
    elif kind == "euler" and len(rest) in (1, 2) and rest[1:] in ([], ["deg"]):
        try:
            euler_seq(rest[0])
        except ValueError as e:
            raise ValueError(f"{bad} ({e})") from None
        return Representation("euler", rest[0], len(rest) == 2)
    raise bad
