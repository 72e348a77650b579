"""The names quatkit accepts, in one place: quaternion orders, ``errors=`` values and the
representation grammar of :func:`quatkit.convert` (``"quat:xyzw"``, ``"euler:ZYX:deg"``, ...).

The compiled core parses the options it receives itself (``order``, the Euler sequence, the
resample method), in its signatures; :func:`check_order` and :func:`euler_seq` ask the same parsers
for the functions that never reach the core with that option (``conjugate``, ``identity``,
``random``, the representation grammar). Only ``errors=`` is Python's alone.
"""

from __future__ import annotations

from typing import FrozenSet, NamedTuple, Optional

from . import _quatkit as _rs

ORDERS = ("wxyz", "xyzw")  # the spellings, for the representation grammar
ERRORS = ("propagate", "raise")


def check_order(order: str) -> str:
    """``order`` if it is ``"wxyz"`` or ``"xyzw"``, else a ``ValueError`` (quat-py's parser, the
    one every compiled function uses)."""
    return _rs.parse_order(order)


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


#: Kinds whose value is an angle (they take the unit flags) and the kinds with a detail part.
ANGLE_KINDS = ("euler", "rotvec", "axis_angle")
API_FLAGS = frozenset({"deg"})


class Representation(NamedTuple):
    """A parsed representation string: its kind, the order or Euler sequence, whether angles are
    in degrees, and the other flags the caller allowed (the CLI's ``unwrap``, for one)."""

    kind: str
    detail: Optional[str]
    degrees: bool
    flags: FrozenSet[str] = frozenset()


def parse_representation(
    s: str, name: str, flags: FrozenSet[str] = API_FLAGS, valid: str = REPR_HELP
) -> Representation:
    """The :class:`Representation` of ``KIND[:DETAIL][:FLAG]...``: ``quat[:wxyz|:xyzw]``,
    ``matrix``, ``mrp``, ``rotvec``, ``axis_angle``, ``euler:SEQ`` (SEQ checked by quat-core),
    the angle kinds followed by any of ``flags`` (``deg``, or ``rad`` for the default). A
    ``TypeError`` for a non-string, a ``ValueError`` naming ``name`` and ``valid`` else."""
    if not isinstance(s, str):
        raise TypeError(f"`{name}` must be a string, got {type(s).__name__}")
    kind, *rest = s.split(":")
    bad = ValueError(f"unknown representation {s!r} for `{name}`; valid: {valid}")
    detail = None
    if kind == "quat":
        detail = rest.pop(0) if rest else "wxyz"
        if detail not in ORDERS:
            raise bad
    elif kind == "euler":
        if not rest:
            raise bad
        detail = rest.pop(0)
        try:
            euler_seq(detail)
        except ValueError as e:
            raise ValueError(f"{bad} ({e})") from None
    elif kind not in ("matrix", "mrp", "rotvec", "axis_angle"):
        raise bad
    given = frozenset(rest)
    if len(given) != len(rest) or (rest and kind not in ANGLE_KINDS) or not given <= flags:
        raise bad
    return Representation(kind, detail, "deg" in given, given - {"deg", "rad"})
