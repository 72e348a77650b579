"""Stubs of the compiled core ``quatkit._quatkit`` (private: use the functions of ``quatkit``).

Every array argument must be a C-contiguous numpy array of one float dtype (float32 or float64;
``out`` and the inputs alike); quaternion arrays have shape ``(..., 4)`` in ``order``, vectors
``(..., 3)``, matrices ``(..., 3, 3)``; ``out`` is written in place and must not overlap an input.
Arguments come in one order: input arrays, output arrays, ``order``, then the other options. The
GIL is released while the kernel runs; calls of ``get_min_parallel_rows()`` rows and more run on
``get_num_threads()`` threads. The ``one_*`` functions take one rotation (all arguments float64, or
all float32) and return a new array of that dtype, or None when an argument is not one
C-contiguous rotation of that dtype of exactly the shape (4,), (3,) or (3, 3) (the caller then
takes the general path).
"""

from typing import Any, Callable, Dict, Iterator, List, Literal, Optional, Tuple, Union

import numpy as np
from numpy.typing import NDArray
from typing_extensions import final

_F = NDArray[np.floating]
_B = NDArray[np.bool_]
_I = NDArray[np.int64]
# The vocabularies of the compiled core, one Literal per key of ``vocabularies()`` (a test checks
# each against it).
_Order = Literal["wxyz", "xyzw"]
_Method = Literal["slerp", "nlerp", "nearest"]
_MatrixMode = Literal["checked", "nearest"]
_LogFormat = Literal[
    "tum", "euroc", "kitti", "px4", "ulog", "csv", "rosbag", "parquet", "mcap", "rerun"
]
_TextFormat = Literal["tum", "euroc", "kitti", "px4", "csv"]
_TimeUnit = Literal["s", "ms", "us", "ns"]
_Convention = Literal["hamilton", "jpl"]
_Direction = Literal["body->world", "world->body"]
_Invalid = Literal["error", "drop", "nan"]
_Duplicates = Literal["keep", "error", "first", "last", "mean"]
_Unsorted = Literal["keep", "error", "drop"]
_Signs = Literal["keep", "unflip", "canonical"]
_GapPolicy = Literal["split", "nan"]
_OnError = Literal["error", "skip"]
_Stamp = Literal["header", "bag"]
# The comparison's choices, the values of its options dict's "sync", "align" and "delta_unit".
_Sync = Literal["nearest", "index", "interpolate"]
_Align = Literal["none", "origin", "se3", "sim3", "yaw"]
_DeltaUnit = Literal["f", "m", "deg", "rad", "s"]
_State = Optional[Tuple[float, float, float, float]]
# A comparison trajectory: any object with ``t`` (int64 ns), ``p`` ((n, 3)) and ``q`` ((n, 4),
# w x y z) arrays, as ``quatkit.compare.Trajectory`` has.
_Traj = Any

#: The package version (the Cargo workspace's).
__version__: str

__all__ = [
    "__version__",
    "Chunks",
    "DEFAULT_MIN_PARALLEL_ROWS",
    "GIMBAL_BAND_DEG",
    "LogFormatError",
    "REPR_GRAMMAR",
    "Writer",
    "_panic_for_test",
    "angle",
    "angle_between",
    "axis_angle_to_quat",
    "canonical",
    "compare_align",
    "compare_apply_alignment",
    "compare_ape",
    "compare_associate",
    "compare_estimate_offset",
    "compare_read",
    "compare_read_pair",
    "compare_rpe",
    "compare_run",
    "compare_segments",
    "compare_write_errors",
    "compose",
    "compose_one",
    "conjugate",
    "default_num_threads",
    "euler_to_quat",
    "format_time",
    "get_min_parallel_rows",
    "get_num_threads",
    "gimbal_mask",
    "guess_format",
    "inverse",
    "io_bag_read",
    "io_bag_topics",
    "io_chunks",
    "io_convert",
    "io_convert_arrays",
    "io_convert_bag",
    "io_info",
    "io_info_arrays",
    "io_writer",
    "keep_freed_memory",
    "log_formats",
    "matrix_to_quat",
    "matrix_validity",
    "mean",
    "mrp_to_quat",
    "normalize",
    "one_as_euler",
    "one_as_matrix",
    "one_as_mrp",
    "one_as_rotvec",
    "one_euler",
    "one_from_matrix",
    "one_from_mrp",
    "one_from_rotvec",
    "one_multiply",
    "one_normalize",
    "one_rotate",
    "one_slerp",
    "parse_choice",
    "parse_columns",
    "parse_euler_seq",
    "parse_order",
    "parse_repr",
    "parse_time",
    "quat_to_axis_angle",
    "quat_to_euler",
    "quat_to_matrix",
    "quat_to_mrp",
    "quat_to_rotvec",
    "repr_columns",
    "resample",
    "rotate",
    "rotate_by_one",
    "rotvec_to_quat",
    "set_min_parallel_rows",
    "set_num_threads",
    "simd_path",
    "slerp",
    "unflip",
    "validity",
    "vocabularies",
]

DEFAULT_MIN_PARALLEL_ROWS: int

# algebra
def compose(p: _F, q: _F, out: _F, order: _Order) -> None:
    """``out = p * q`` row by row (Hamilton product); shapes (..., 4), equal."""

def compose_one(p: _F, q: _F, out: _F, order: _Order, p_first: bool) -> None:
    """``out = p * q[i]`` (``p_first=False``) or ``q[i] * p``; ``p`` shape (4,)."""

def rotate(q: _F, v: _F, out: _F, order: _Order) -> None:
    """``out[i] = q[i] v[i] q[i]*``; ``q`` (..., 4), ``v`` and ``out`` (..., 3), same rows."""

def rotate_by_one(q: _F, v: _F, out: _F, order: _Order) -> None:
    """``out[i] = R(q) v[i]`` for one ``q`` of shape (4,)."""

def one_multiply(p: _F, q: _F, order: _Order) -> Optional[_F]: ...
def one_rotate(q: _F, v: _F, order: _Order) -> Optional[_F]: ...

# the one-in/one-out table
def conjugate(q: _F, out: _F, order: _Order) -> None:
    """``out = q*`` row by row (exact)."""

def inverse(q: _F, out: _F, order: _Order) -> None:
    """``out = q* / |q|^2`` row by row."""

def normalize(q: _F, out: _F, order: _Order) -> None:
    """``out = q / |q|`` row by row."""

def canonical(q: _F, out: _F, order: _Order) -> None:
    """``out`` = the canonical sign of each row (``w > 0``)."""

def angle(q: _F, out: _F, order: _Order) -> None:
    """``out[i]`` = the angle of ``q[i]`` in [0, pi]; ``out`` has ``q.shape[:-1]``."""

def quat_to_matrix(q: _F, out: _F, order: _Order) -> None:
    """Rotation matrices into ``out`` (..., 3, 3), row-major."""

def quat_to_rotvec(q: _F, out: _F, order: _Order) -> None: ...
def rotvec_to_quat(v: _F, out: _F, order: _Order) -> None: ...
def quat_to_mrp(q: _F, out: _F, order: _Order) -> None: ...
def mrp_to_quat(p: _F, out: _F, order: _Order) -> None: ...
def one_normalize(q: _F, order: _Order) -> Optional[_F]: ...
def one_as_matrix(q: _F, order: _Order) -> Optional[_F]: ...
def one_as_rotvec(q: _F, order: _Order) -> Optional[_F]: ...
def one_from_rotvec(v: _F, order: _Order) -> Optional[_F]: ...
def one_as_mrp(q: _F, order: _Order) -> Optional[_F]: ...
def one_from_mrp(p: _F, order: _Order) -> Optional[_F]: ...

# the option parsers
def parse_order(order: str) -> _Order:
    """``order`` if it is ``"wxyz"`` or ``"xyzw"``; ``ValueError`` otherwise."""

def vocabularies() -> Dict[str, List[str]]:
    """``{key: spellings}`` of every vocabulary the core accepts, in the order listed to users."""

def parse_choice(key: str, text: str) -> str:
    """``text`` parsed and named again by the vocabulary ``key`` (ValueError listing the
    choices; KeyError for an unknown key)."""

def log_formats() -> Dict[str, Dict[str, Any]]:
    """``{format: facts}``: ``text``, ``writable``, ``extension``, ``order``, ``convention``,
    ``direction``, ``frames``, ``time``."""

def guess_format(path: str) -> Optional[_LogFormat]:
    """The format a path's name makes certain, or None."""

def parse_euler_seq(seq: str) -> str:
    """The scipy spelling of an Euler sequence; ``ValueError`` if it is not one."""

# conversions

def quat_to_euler(q: _F, out: _F, order: _Order, seq: str, gimbal: Optional[_B] = None) -> int:
    """Euler angles (radians) into ``out`` (..., 3); the gimbal mask into ``gimbal`` (...) if
    given. Returns the number of rows at gimbal lock."""

def euler_to_quat(angles: _F, out: _F, order: _Order, seq: str) -> None:
    """Quaternions of Euler angles (radians, (..., 3))."""

def one_euler(angles: _F, order: _Order, seq: str) -> Optional[_F]: ...
def one_as_euler(q: _F, order: _Order, seq: str) -> Optional[_F]: ...
def matrix_to_quat(m: _F, out: _F, order: _Order, mode: _MatrixMode, tol: float) -> Tuple[int, int]:
    """Matrices (..., 3, 3) to quaternions; ``"checked"``: rotations within ``tol`` by Shepperd,
    the others the nearest rotation (NaN for non-finite or det <= 0). Returns (invalid rows,
    first invalid row or -1)."""

def one_from_matrix(m: _F, order: _Order, tols: Tuple[float, float]) -> Optional[_F]:
    """``tols``: the tolerance for a float64 matrix, then for a float32 one."""

def matrix_validity(m: _F, tol: float) -> Tuple[int, int]:
    """(rows that are not rotations within ``tol``, the first of them or -1); nothing written."""

def validity(q: _F, out: _B, order: _Order, tol: float) -> int:
    """Mask of finite unit quaternions within ``tol`` into ``out``; returns the invalid count."""

def quat_to_axis_angle(q: _F, axis_out: _F, angle_out: _F, order: _Order) -> None: ...
def axis_angle_to_quat(axis: _F, angle: _F, out: _F, order: _Order) -> None: ...

# interpolation, series, statistics
def slerp(a: _F, b: _F, t: Union[float, _F], out: _F, order: _Order) -> None:
    """Pairwise slerp; ``t`` one value per row or one float for all."""

def one_slerp(a: _F, b: _F, t: float, order: _Order) -> Optional[_F]: ...
def resample(
    times: Union[_I, NDArray[np.float64]],
    q: _F,
    new_times: Union[_I, NDArray[np.float64]],
    out: _F,
    order: _Order,
    method: _Method,
) -> int:
    """Keyframe resampling; times sorted, both int64 (exact) or both float64 (any unit, fractions
    in float64). Returns the rows outside the key range (NaN)."""

def unflip(q: _F, out: _F, order: _Order, state: _State = None) -> Tuple[int, _State]:
    """Sign continuity; ``state``: the last reference row (wxyz) or None. Returns (flips, state)."""

def mean(q: _F, out: _F, order: _Order, weights: Optional[_F] = None) -> bool:
    """Weighted Markley means of the rows of ``q`` in groups, one per row of ``out`` (..., 4)
    (all rows for ``out`` of shape (4,)); False (NaN rows) when one is undefined."""

def angle_between(p: _F, q: _F, out: _F, order: _Order) -> None: ...

# threads
def set_num_threads(n: int) -> None:
    """Threads for large calls (0: all cores)."""

def get_num_threads() -> int: ...
def default_num_threads() -> int: ...
def keep_freed_memory() -> None:
    """Keeps freed memory in this process for reuse (the ``quatkit`` command; glibc only)."""

def set_min_parallel_rows(n: int) -> None:
    """Rows from which a call runs on several threads."""

def get_min_parallel_rows() -> int: ...
def simd_path() -> str:
    """The kernels' instruction set: ``baseline``, ``avx2+fma``, ``avx512`` or ``neon``."""

def _panic_for_test(in_worker: bool) -> None:
    """Test hook: a Rust panic in a kernel run (raises ``RuntimeError``)."""

# logs (quat-io): options are dicts of the command line's names; see quatkit.io and quatkit.cli
_Opts = Dict[str, Any]
REPR_GRAMMAR: str
GIMBAL_BAND_DEG: float
_Progress = Optional[Callable[[int], object]]

class LogFormatError(ValueError):
    """A malformed input line (the message names file:line) or an inconsistent input."""

@final
class Chunks(Iterator[Dict[str, Any]]):
    """The blocks of a log file: dicts of ``t``, ``q`` or ``R``, ``p``, ``reset``, ``first_line``,
    ``skipped``."""

    def __iter__(self) -> "Chunks": ...
    def __next__(self) -> Dict[str, Any]: ...

@final
class Writer:
    """A log being written in a format's layout, atomically."""

    @property
    def rows(self) -> int: ...
    def write(
        self,
        t: _I,
        q: Optional[_F] = None,
        r: Optional[_F] = None,
        p: Optional[_F] = None,
        reset: Optional[_I] = None,
        values: Optional[_F] = None,
    ) -> None: ...
    def commit(self) -> None: ...
    def abort(self) -> None: ...

def io_convert(path: str, fmt: str, opts: _Opts, progress: _Progress = None) -> Dict[str, int]:
    """Converts a log file as the options say; returns the summary counts."""

def io_convert_arrays(
    name: str,
    t: _I,
    q: _F,
    frames: Optional[str],
    opts: _Opts,
    p: Optional[_F] = None,
    reset: Optional[_I] = None,
    progress: _Progress = None,
) -> Dict[str, int]:
    """Converts an in-memory log (a ULog topic, a bag topic, a Parquet file)."""

def io_info(
    path: str, fmt: str, opts: _Opts, gimbal_deg: float = ..., gap_ns: Optional[int] = None
) -> Dict[str, Any]:
    """``quatkit info``'s statistics of a log file (times in ns)."""

def io_info_arrays(
    t: _I,
    q: _F,
    reset: Optional[_I],
    opts: _Opts,
    gimbal_deg: float = ...,
    gap_ns: Optional[int] = None,
) -> Dict[str, Any]:
    """``quatkit info``'s statistics of an in-memory log."""

def io_chunks(path: str, fmt: str, opts: _Opts) -> Chunks: ...
def io_writer(
    path: Optional[str],
    fmt: _TextFormat,
    times: Optional[str] = None,
    columns: Optional[List[str]] = None,
    time_unit: _TimeUnit = ...,
) -> Writer: ...
def parse_time(text: str, unit: _TimeUnit) -> int:
    """A decimal time in ``unit`` -> exact int64 nanoseconds."""

def format_time(ns: int, unit: _TimeUnit) -> str:
    """int64 nanoseconds -> the shortest exact decimal in ``unit``."""

def parse_columns(spec: str) -> List[Tuple[str, str]]:
    """The csv column map ``t=COL,w=COL,...`` as (key, column) pairs."""

def repr_columns(s: str) -> List[str]:
    """The column names of a representation string (checks the grammar)."""

def io_bag_topics(path: str) -> List[Dict[str, Any]]:
    """The topics of a bag: topic, type, count, first and last stamp (ns), decoded in Rust."""

def io_convert_bag(
    path: str,
    opts: _Opts,
    topic: Optional[str] = None,
    stamp: _Stamp = ...,
    frames: Optional[str] = None,
    progress: _Progress = None,
) -> Dict[str, int]:
    """Converts one topic of a bag as it is decoded, in blocks of bounded memory."""

def io_bag_read(
    path: str, topic: Optional[str] = None, tf: Optional[str] = None, stamp: _Stamp = ...
) -> Dict[str, Any]:
    """One topic (or the ``PARENT:CHILD`` transform of /tf) as arrays, as ``io_chunks`` gives."""

def gimbal_mask(middle: NDArray[np.float64], seq: str, band_deg: float) -> _B:
    """Whether each middle angle (radians) of ``seq`` is within ``band_deg`` of gimbal lock."""

def parse_repr(s: str) -> Tuple[str, Optional[str], bool, bool]:
    """``(kind, order or Euler sequence, degrees, unwrap)`` of a representation string."""

# ---- trajectory comparison (quat-io's compare): t int64 ns (n,), p (n, 3), q (n, 4) w x y z,
# float64, C-contiguous; option dicts with times in ns. Each returns a dict of arrays and numbers.

def compare_read(path: str, fmt: str, opts: _Opts, progress: _Progress = None) -> Dict[str, Any]:
    """A log file as a comparison trajectory (``t``, ``p``, ``q``: Hamilton body -> world)."""

def compare_read_pair(
    reference: Tuple[str, str, _Opts], estimate: Tuple[str, str, _Opts], progress: _Progress = None
) -> Tuple[Dict[str, Any], Dict[str, Any]]:
    """Two logs read at once (the estimate on a second thread), as ``compare_read`` reads one."""

def compare_write_errors(
    path: str,
    dest: str,
    header: List[str],
    runs: List[Tuple[str, NDArray[np.int64], List[NDArray[np.float64]]]],
) -> None:
    """The per-pose errors CSV at ``path`` (``dest`` in messages): a line per pose, the
    estimate's name, its stamp (ns) and each error column in shortest round-trip digits."""

def compare_run(
    reference: _Traj,
    estimate: _Traj,
    opts: _Opts,
    ref_name: str = "reference",
    est_name: str = "estimate",
) -> Dict[str, Any]:
    """The whole comparison: association, alignment, APE, RPE, segments, offset estimate."""

def compare_associate(reference: _Traj, estimate: _Traj, opts: _Opts) -> Dict[str, Any]:
    """The paired trajectories and what the association left out."""

def compare_align(reference: _Traj, estimate: _Traj, opts: _Opts) -> Dict[str, Any]:
    """The alignment of paired trajectories: rotation (w x y z), translation, scale, pairs."""

def compare_apply_alignment(
    trajectory: _Traj,
    rotation: Tuple[float, float, float, float],
    translation: Tuple[float, float, float],
    scale: float,
) -> Dict[str, Any]:
    """The poses moved by a similarity: ``t``, ``p``, ``q``."""

def compare_ape(reference: _Traj, estimate: _Traj) -> Dict[str, Any]:
    """The absolute errors of paired trajectories and their statistics."""

def compare_rpe(reference: _Traj, estimate: _Traj, opts: _Opts) -> Dict[str, Any]:
    """The relative errors of paired trajectories and their statistics."""

def compare_segments(reference: _Traj, estimate: _Traj) -> Dict[str, Any]:
    """The KITTI segment metric of paired trajectories."""

def compare_estimate_offset(
    reference: _Traj, estimate: _Traj, offset: int = 0, max_offset: Optional[int] = None
) -> Dict[str, Any]:
    """The clock offset (ns) from the angular speeds, its confidence and grid step."""
