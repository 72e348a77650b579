"""The names quatkit accepts, in one place: quaternion orders, ``errors=`` values, the
representation grammar of :func:`quatkit.convert` (``"quat:xyzw"``, ``"euler:ZYX:deg"``, ...),
and the table of every vocabulary and log format that the compiled module exports.

The compiled core parses the options it receives itself (``order``, the Euler sequence, the
resample method, the conversion policies), each through the Rust enum that owns its spellings;
:data:`VOCABULARIES` and :data:`LOG_FORMATS` are those enums' table, from which the command line
takes its ``choices`` and its notes (a test checks the ``.pyi`` ``Literal`` types against it).
:func:`check_order` and :func:`euler_seq` ask the same parsers for the functions that never reach
the core with that option (``conjugate``, ``identity``, ``random``), and the representation
grammar is quat-io's, shared with the command line. Only ``errors=`` is Python's alone.
"""

from __future__ import annotations

from typing import Dict, NamedTuple, Optional, Tuple

from . import _quatkit as _rs

ERRORS = ("propagate", "raise")

#: ``{key: spellings}`` of every vocabulary of quat-core and quat-io (``"order"``,
#: ``"duplicates"``, ``"format"``, ...), in the order they are listed to users.
VOCABULARIES: Dict[str, Tuple[str, ...]] = {k: tuple(v) for k, v in _rs.vocabularies().items()}

#: ``{format: facts}`` of every log format: ``text`` (read and written by quat-io),
#: ``writable``, ``extension``, and what its numbers mean (``order``, ``convention``,
#: ``direction``, ``frames``, ``time``).
LOG_FORMATS: Dict[str, dict] = _rs.log_formats()


def choices(key: str) -> list:
    """The spellings of the vocabulary ``key``, as argparse's ``choices``."""
    return list(VOCABULARIES[key])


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


class Representation(NamedTuple):
    """A parsed representation string: its kind, the order or Euler sequence, whether angles are
    in degrees, and whether a time series is unwrapped (the command line's ``euler:SEQ:unwrap``)."""

    kind: str
    detail: Optional[str]
    degrees: bool
    unwrap: bool = False


def parse_representation(s: str, name: str, series: bool = False) -> Representation:
    """The :class:`Representation` of ``KIND[:DETAIL][:FLAG]...``, by the one grammar that the
    API and the command line share (quat-io's): ``quat[:wxyz|:xyzw]``, ``matrix``, ``mrp``,
    ``rotvec[:deg]``, ``axis_angle[:deg]``, ``euler:SEQ[:deg][:unwrap]`` (``:rad`` and ``:wrap``
    name the defaults). ``unwrap`` is for time series (``series=True``). A ``TypeError`` for a
    non-string, a ``ValueError`` naming ``name`` and the valid forms else."""
    if not isinstance(s, str):
        raise TypeError(f"`{name}` must be a string, got {type(s).__name__}")
    try:
        r = Representation(*_rs.parse_repr(s))
    except ValueError as e:
        raise ValueError(f"{e} (for `{name}`)") from None
    if r.unwrap and not series:
        raise ValueError(
            f"unknown representation {s!r} for `{name}`: unwrap applies to a time series "
            f"(quatkit convert --repr); valid: {_rs.REPR_GRAMMAR}"
        )
    return r
