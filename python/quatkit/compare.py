"""How far is a trajectory from ground truth: association, alignment, APE, RPE, KITTI segments.

The maths runs in Rust (quat-core's alignment, quat-io's association and metrics); this module
takes numpy arrays and returns dataclasses. A trajectory is anything with ``t`` (int64 ns, shape
``(n,)``), ``p`` (positions, ``(n, 3)``) and ``q`` (quaternions, ``(n, 4)``) attributes (a
:class:`quatkit.io.Log`, a :class:`Trajectory`), or a tuple ``(t, p, q)``; ``order`` says how
the quaternions are stored (``"wxyz"`` or ``"xyzw"``). A KITTI log read by ``quatkit.io`` has
rotation matrices ``R`` instead of ``q``: they are converted.

Definitions (``ref`` is the ground truth, ``est`` the estimate, both body -> world):

* association: pairs ``(ref_i, est_i)`` at the estimate's stamps (shifted by ``offset``):
  ``nearest`` (the reference stamp closest to each estimate stamp, within ``max_diff``, as evo),
  ``index`` (row ``i`` with row ``i``) or ``interpolate`` (the reference at the estimate's stamp,
  slerp and linear position, never across a gap wider than ``max_gap``).
* alignment: the transform ``S`` (``s R x + t``) applied to the estimate, fitted on the
  associated positions: ``se3`` (Horn), ``sim3`` (Umeyama's scale), ``yaw`` (rotation about z
  and a translation), ``origin`` (the first estimate pose onto the first reference pose) or
  ``none``.
* APE, per pair: ``|p_ref - p_est'|`` (m) and the angle of ``q_ref^-1 q_est'`` (deg), with
  ``est'`` the aligned estimate.
* RPE, per pose pair ``(i, j)`` ``delta`` apart: ``E = (Q_i^-1 Q_j)^-1 (P_i^-1 P_j)``; its
  translation norm (m) and its angle (deg). ``E`` is in the reference's body frame at ``i``.
* segments: the KITTI devkit's metric, translational error (%) and rotational error
  (deg / 100 m) over segments of 100 .. 800 m starting every 10th pose.

Example::

    >>> import quatkit.io as qio
    >>> from quatkit import compare as qc
    >>> ref = qio.read("groundtruth.txt", "tum")                     # doctest: +SKIP
    >>> est = qio.read("estimate.txt", "tum")                        # doctest: +SKIP
    >>> r = qc.compare(ref, est, sync="nearest", align="se3")        # doctest: +SKIP
    >>> r.ape.translation.rmse                                       # doctest: +SKIP
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from typing import Any, Dict, Optional, Tuple

import numpy as np

from . import _quatkit as _rs
from ._names import check_order


@dataclass(frozen=True)
class Trajectory:
    """Stamps (int64 ns), positions (n, 3) and quaternions (n, 4, w x y z), float64."""

    t: np.ndarray
    p: np.ndarray
    q: np.ndarray

    def __len__(self) -> int:
        return len(self.t)


@dataclass(frozen=True)
class Statistics:
    """Summary of per-pose errors; ``std`` is the population deviation (numpy's, evo's)."""

    rmse: float
    mean: float
    median: float
    std: float
    min: float
    max: float
    sse: float
    count: int


@dataclass(frozen=True)
class Association:
    """The pairs: ``ref`` and ``est`` have one row per pair, both stamped on the reference's
    clock (the estimate's stamp plus the offset); for ``nearest`` the reference rows keep their
    own stamps, for ``interpolate`` the reference is interpolated at the estimate's.

    ``est_index`` is the estimate row of each pair, ``est_t`` its own stamp (before the
    offset); ``max_abs_dt`` the largest ``|t_ref - (t_est + offset)|`` in ns (0 for index and
    interpolate); ``in_gap`` the estimate stamps left out inside reference gaps wider than
    ``max_gap``, ``unmatched`` those outside the reference or with no reference stamp within
    ``max_diff``.
    """

    ref: Trajectory
    est: Trajectory
    est_index: np.ndarray
    est_t: np.ndarray
    sync: str
    offset_ns: int
    max_abs_dt: int
    in_gap: int
    unmatched: int

    @property
    def pairs(self) -> int:
        return len(self.est_index)

    @property
    def ref_t(self) -> np.ndarray:
        """The reference stamp of each pair."""
        return self.ref.t


@dataclass(frozen=True)
class Alignment:
    """``x_ref ≈ scale * transform.rotation.apply(x_est) + transform.translation``."""

    model: str
    transform: Any  # quatkit.transform.RigidTransform
    scale: float
    pairs: int

    def apply(self, traj: Trajectory) -> Trajectory:
        """The trajectory moved by the alignment (positions scaled, rotated, translated;
        orientations rotated)."""
        d = _rs.compare_apply_alignment(
            trajectory(traj), self._rotation_wxyz(), self._t(), self.scale
        )
        return _traj(d)

    def _rotation_wxyz(self) -> np.ndarray:
        return np.roll(self.transform.rotation.as_quat(), 1)

    def _t(self) -> np.ndarray:
        return np.ascontiguousarray(self.transform.translation, dtype=np.float64)


@dataclass(frozen=True)
class APE:
    """Absolute errors per pair (translation m, rotation deg) and their statistics."""

    t: np.ndarray
    translation_errors: np.ndarray
    rotation_errors: np.ndarray
    translation: Statistics
    rotation: Statistics


@dataclass(frozen=True)
class RPE:
    """Relative errors per pose pair ``(i, j)`` (rows of the association)."""

    i: np.ndarray
    j: np.ndarray
    t: np.ndarray
    translation_errors: np.ndarray
    rotation_errors: np.ndarray
    translation: Statistics
    rotation: Statistics
    delta: float
    delta_unit: str
    all_pairs: bool


@dataclass(frozen=True)
class Segments:
    """The KITTI segment metric: per length (m), the mean translational error (%) and rotational
    error (deg / 100 m) and the segment count; ``translation``/``rotation`` average all
    segments (the leaderboard's numbers)."""

    lengths: np.ndarray
    translation_by_length: np.ndarray
    rotation_by_length: np.ndarray
    count_by_length: np.ndarray
    first: np.ndarray
    last: np.ndarray
    translation: float
    rotation: float
    count: int


@dataclass(frozen=True)
class Offset:
    """The estimated clock offset (add it to the estimate's stamps), its confidence (the
    normalised correlation of the angular speeds at the peak: near 1 for the same motion, near
    0 for none) and the step of the grid the speeds were compared on."""

    offset_ns: int
    confidence: float
    step_ns: int


@dataclass(frozen=True)
class Comparison:
    """The whole result of :func:`compare`, with the options it ran with."""

    association: Association
    alignment: Alignment
    ape: APE
    rpe: Optional[RPE]
    segments: Optional[Segments]
    offset_estimate: Optional[Offset]
    options: Dict[str, Any] = field(default_factory=dict)

    def summary(self) -> Dict[str, Any]:
        """The numbers of the result as plain Python values (the ``--json`` document)."""
        a = self.alignment
        out: Dict[str, Any] = {
            "options": self.options,
            "pairs": self.association.pairs,
            "max_abs_dt_s": self.association.max_abs_dt / 1e9,
            "offset_s": self.association.offset_ns / 1e9,
            "in_gap": self.association.in_gap,
            "unmatched": self.association.unmatched,
            "alignment": {
                "model": a.model,
                "rotation_wxyz": a._rotation_wxyz().tolist(),
                "translation": a._t().tolist(),
                "scale": a.scale,
                "pairs": a.pairs,
            },
            "ape": {
                "translation_m": asdict(self.ape.translation),
                "rotation_deg": asdict(self.ape.rotation),
            },
        }
        if self.rpe is not None:
            out["rpe"] = {
                "delta": self.rpe.delta,
                "delta_unit": self.rpe.delta_unit,
                "all_pairs": self.rpe.all_pairs,
                "translation_m": asdict(self.rpe.translation),
                "rotation_deg": asdict(self.rpe.rotation),
            }
        if self.segments is not None:
            s = self.segments
            out["segments"] = {
                "translation_pct": s.translation,
                "rotation_deg_per_100m": s.rotation,
                "count": s.count,
                "by_length": [
                    dict(
                        length_m=float(n),
                        translation_pct=float(t),
                        rotation_deg_per_100m=float(r),
                        count=int(c),
                    )
                    for n, t, r, c in zip(
                        s.lengths, s.translation_by_length, s.rotation_by_length, s.count_by_length
                    )
                ],
            }
        if self.offset_estimate is not None:
            out["offset_estimate"] = {
                "offset_s": self.offset_estimate.offset_ns / 1e9,
                "confidence": self.offset_estimate.confidence,
            }
        return out


# ---- argument plumbing ---------------------------------------------------------------------


def _f64(a, cols: int) -> np.ndarray:
    a = np.ascontiguousarray(a, dtype=np.float64)
    if a.ndim != 2 or a.shape[1] != cols:
        raise ValueError(f"expected an array of shape (n, {cols}), got {a.shape}")
    return a


def _times(t) -> np.ndarray:
    t = np.asarray(t)
    if t.dtype.kind == "M" or t.dtype.kind == "m":
        t = t.astype("datetime64[ns]" if t.dtype.kind == "M" else "timedelta64[ns]").view(np.int64)
    if t.dtype.kind not in "iu":
        raise TypeError(f"times must be int64 nanoseconds (or datetime64), got {t.dtype}")
    if t.ndim != 1:
        raise ValueError(f"times must have shape (n,), got {t.shape}")
    return np.ascontiguousarray(t, dtype=np.int64)


def trajectory(x, order: str = "wxyz") -> Trajectory:
    """``x`` (a Log, a Trajectory or a tuple ``(t, p, q)``) as a float64 w x y z Trajectory."""
    check_order(order)
    if isinstance(x, tuple):
        t, p, q = x
    else:
        t, p, q = x.t, getattr(x, "p", None), getattr(x, "q", None)
        if q is None and getattr(x, "R", None) is not None:
            from .conversions import from_matrix

            q = from_matrix(np.asarray(x.R, dtype=np.float64).reshape(-1, 3, 3))
            order = "wxyz"
    if p is None:
        raise ValueError("the trajectory has no positions: compare needs them")
    if q is None:
        raise ValueError("the trajectory has no orientations")
    t, p, q = _times(t), _f64(p, 3), _f64(q, 4)
    if order == "xyzw":
        q = np.ascontiguousarray(q[:, [3, 0, 1, 2]])
    if not len(t) == len(p) == len(q):
        raise ValueError(f"t, p and q must have the same rows: {len(t)}, {len(p)}, {len(q)}")
    return Trajectory(t, p, q)


def _ns(seconds: Optional[float]) -> Optional[int]:
    if seconds is None:
        return None
    return _rs.parse_time(repr(float(seconds)), "s")


def _choice(value: str, key: str) -> str:
    """``value`` checked against quat-io's vocabulary ``key`` (its error lists the choices)."""
    return _rs.parse_choice(key, value)


# ---- the functions ---------------------------------------------------------------------------


def _traj(d: Dict[str, Any]) -> Trajectory:
    return Trajectory(d["t"], d["p"], d["q"])


def _association(d: Dict[str, Any], sync: str, offset_ns: int) -> Association:
    est = _traj(d["estimate"])
    return Association(
        ref=_traj(d["reference"]),
        est=est,
        est_index=d["est_index"],
        est_t=est.t - offset_ns,
        sync=sync,
        offset_ns=offset_ns,
        max_abs_dt=int(d["max_abs_dt"]),
        in_gap=int(d["in_gap"]),
        unmatched=int(d["unmatched"]),
    )


def associate(
    ref,
    est,
    *,
    sync: str = "interpolate",
    max_diff: float = 0.01,
    max_gap: Optional[float] = None,
    offset: float = 0.0,
    order: str = "wxyz",
) -> Association:
    """Pairs the estimate's poses with the reference's (``sync``: nearest, index or interpolate;
    ``max_diff``, ``max_gap`` and ``offset`` in seconds; the offset is added to the estimate's
    stamps). No time overlap, or no pair within ``max_diff``, is a ``ValueError`` that says so
    (naming both time ranges, or the smallest ``|dt|`` found)."""
    r, e = trajectory(ref, order), trajectory(est, order)
    off = _ns(offset) or 0
    opts = dict(
        sync=_choice(sync, "sync"), max_diff=_ns(max_diff), max_gap=_ns(max_gap), offset=off
    )
    return _association(_rs.compare_associate(r, e, opts), sync, off)


def _alignment(d: Dict[str, Any], model: str) -> Alignment:
    from .transform import RigidTransform, Rotation

    w, x, y, z = d["rotation"]
    rot = Rotation.from_quat([x, y, z, w])
    return Alignment(
        model=model,
        transform=RigidTransform.from_components(np.asarray(d["translation"]), rot),
        scale=float(d["scale"]),
        pairs=int(d["pairs"]),
    )


def _align_opts(model: str, align_first, align_window) -> Dict[str, Any]:
    if align_first is not None and align_window is not None:
        raise ValueError("give align_first or align_window, not both")
    return dict(
        align=_choice(model, "align"),
        align_first=None if align_first is None else int(align_first),
        align_window=None if align_window is None else tuple(int(v) for v in align_window),
    )


def align(
    ref,
    est,
    *,
    model: str = "se3",
    align_first: Optional[int] = None,
    align_window: Optional[Tuple[int, int]] = None,
    order: str = "wxyz",
) -> Alignment:
    """The alignment of the paired ``est`` onto ``ref`` (row ``k`` with row ``k``), fitted on
    all pairs, the first ``align_first`` or the rows ``align_window = (start, end)``. Fewer
    than 3 pairs, collinear positions (se3, sim3), no extent (sim3) or no horizontal extent
    (yaw) are a ``ValueError``."""
    r, e = trajectory(ref, order), trajectory(est, order)
    opts = _align_opts(model, align_first, align_window)
    return _alignment(_rs.compare_align(r, e, opts), model)


def _stats(d: Dict[str, Any]) -> Statistics:
    return Statistics(**{k: d[k] for k in Statistics.__dataclass_fields__})


def _ape(d: Dict[str, Any]) -> APE:
    return APE(
        t=d["t"],
        translation_errors=d["translation"],
        rotation_errors=d["rotation"],
        translation=_stats(d["translation_stats"]),
        rotation=_stats(d["rotation_stats"]),
    )


def ape(ref, est, *, order: str = "wxyz") -> APE:
    """The absolute errors of paired (and aligned) trajectories, stamped as ``est``."""
    r, e = trajectory(ref, order), trajectory(est, order)
    return _ape(_rs.compare_ape(r, e))


def _rpe(d: Dict[str, Any], delta: float, unit: str, all_pairs: bool) -> RPE:
    return RPE(
        i=d["i"],
        j=d["j"],
        t=d["t"],
        translation_errors=d["translation"],
        rotation_errors=d["rotation"],
        translation=_stats(d["translation_stats"]),
        rotation=_stats(d["rotation_stats"]),
        delta=delta,
        delta_unit=unit,
        all_pairs=all_pairs,
    )


def _rpe_opts(delta, delta_unit: str, all_pairs: bool, delta_tol: float) -> Dict[str, Any]:
    unit = _choice(delta_unit, "delta_unit")
    if delta is not None:
        if not delta > 0:
            raise ValueError(f"delta must be positive, got {delta}")
        if unit == "f" and float(delta) != int(delta):
            raise ValueError(f"delta in frames must be a whole number, got {delta}")
        delta = float(delta)
    return dict(delta=delta, delta_unit=unit, all_pairs=bool(all_pairs), delta_tol=float(delta_tol))


def rpe(
    ref,
    est,
    *,
    delta: float = 1,
    delta_unit: str = "f",
    all_pairs: bool = False,
    delta_tol: float = 0.1,
    order: str = "wxyz",
) -> RPE:
    """The relative errors of paired (and aligned) trajectories over ``delta``
    (``delta_unit``: ``f`` frames, ``m`` metres of path, ``deg``/``rad`` of rotation, ``s``
    seconds; evo's ``d`` and ``r`` are ``deg`` and ``rad``), the pairs chosen on the estimate
    as evo 1.38 does:
    consecutive, or from every pose with ``all_pairs`` (within ``delta_tol`` of ``delta``,
    relative)."""
    r, e = trajectory(ref, order), trajectory(est, order)
    o = _rpe_opts(delta, delta_unit, all_pairs, delta_tol)
    d = _rs.compare_rpe(r, e, o)
    return _rpe(d, o["delta"], o["delta_unit"], o["all_pairs"])


def _segments(d: Dict[str, Any]) -> Segments:
    return Segments(
        lengths=d["lengths"],
        translation_by_length=d["translation_by_length"],
        rotation_by_length=d["rotation_by_length"],
        count_by_length=d["count_by_length"],
        first=d["first"],
        last=d["last"],
        translation=float(d["translation"]),
        rotation=float(d["rotation"]),
        count=int(d["count"]),
    )


def segments(ref, est, *, order: str = "wxyz") -> Segments:
    """The KITTI odometry segment metric of paired (and aligned) trajectories: from every 10th
    pose, segments of 100, 200, ..., 800 m of reference path."""
    r, e = trajectory(ref, order), trajectory(est, order)
    return _segments(_rs.compare_segments(r, e))


def _offset(d: Dict[str, Any]) -> Offset:
    return Offset(int(d["offset"]), float(d["confidence"]), int(d["step"]))


def estimate_offset(
    ref, est, *, offset: float = 0.0, max_offset: float = 5.0, order: str = "wxyz"
) -> Offset:
    """The clock offset to add to the estimate's stamps (beyond ``offset``), searched within
    ``max_offset`` seconds, from the correlation of the two logs' angular speeds, refined below
    one sample (the logs need not be aligned: a speed does not depend on the frame)."""
    r, e = trajectory(ref, order), trajectory(est, order)
    return _offset(_rs.compare_estimate_offset(r, e, _ns(offset) or 0, _ns(max_offset)))


def read(path: str, fmt: str, *, invalid: str = "error", progress=None, **opts) -> Trajectory:
    """A log file as a comparison trajectory, read by quat-io (any text format ``convert``
    reads, with its reader and meaning options: ``times``, ``columns``, ``in_order``,
    ``in_convention``, ``in_direction``, ``frame_in``, ...): Hamilton, body -> world, w x y z,
    sorted stamps; rows with a non-finite or zero value are an error or, with
    ``invalid="drop"``, left out."""
    o = dict(opts, invalid=invalid)
    return _traj(_rs.compare_read(path, fmt, read_options_of(o), progress))


def read_pair(
    ref: Tuple[str, str, Dict[str, Any]],
    est: Tuple[str, str, Dict[str, Any]],
    *,
    progress=None,
) -> Tuple[Trajectory, Trajectory]:
    """Two log files, each ``(path, fmt, options)`` with the options of :func:`read`, read at
    once (the estimate on a second thread): the trajectories :func:`read` gives, sooner.
    ``progress(rows)`` gets the rows of both."""

    def spec(side):
        path, fmt, opts = side
        o = dict(opts)
        o.setdefault("invalid", "error")
        return path, fmt, read_options_of(o)

    r, e = _rs.compare_read_pair(spec(ref), spec(est), progress)
    return _traj(r), _traj(e)


def read_options_of(o: Dict[str, Any]) -> Dict[str, Any]:
    from .io.formats import read_options

    names = ("times", "columns", "time_unit", "sep", "on_error", "block_bytes", "order")
    meaning = ("in_convention", "in_direction", "frame_in", "invalid")
    r = read_options(**{k: o[k] for k in names if o.get(k) is not None})
    r.update({k: o[k] for k in meaning if o.get(k) is not None})
    return r


def compare(
    ref,
    est,
    *,
    sync: str = "interpolate",
    max_diff: float = 0.01,
    max_gap: Optional[float] = None,
    offset: float = 0.0,
    estimate_offset: bool = False,
    max_offset: float = 5.0,
    align: str = "se3",
    align_first: Optional[int] = None,
    align_window: Optional[Tuple[int, int]] = None,
    delta: Optional[float] = 1,
    delta_unit: str = "f",
    all_pairs: bool = False,
    delta_tol: float = 0.1,
    segments: bool = False,
    order: str = "wxyz",
    names: Tuple[str, str] = ("reference", "estimate"),
) -> Comparison:
    """Associates, aligns and measures in one call into Rust: the APE, the RPE over ``delta``
    (``None``: no RPE) and, with ``segments=True``, the KITTI segments. With
    ``estimate_offset=True`` the offset found (within ``max_offset`` seconds) is added to
    ``offset``. ``names`` name the two trajectories in error messages."""
    r, e = trajectory(ref, order), trajectory(est, order)
    options: Dict[str, Any] = dict(
        sync=_choice(sync, "sync"),
        max_diff=max_diff,
        max_gap=max_gap,
        offset=offset,
        estimate_offset=bool(estimate_offset),
        max_offset=max_offset,
        **_align_opts(align, align_first, align_window),
        **_rpe_opts(delta, delta_unit, all_pairs, delta_tol),
        segments=bool(segments),
    )
    opts = dict(
        options,
        max_diff=_ns(max_diff),
        max_gap=_ns(max_gap),
        offset=_ns(offset) or 0,
        max_offset=_ns(max_offset),
    )
    d = _rs.compare_run(r, e, opts, names[0], names[1])
    rpe = d["rpe"]
    return Comparison(
        association=_association(d["association"], sync, int(d["offset"])),
        alignment=_alignment(d["alignment"], align),
        ape=_ape(d["ape"]),
        rpe=None if rpe is None else _rpe(rpe, options["delta"], options["delta_unit"], all_pairs),
        segments=None if d["segments"] is None else _segments(d["segments"]),
        offset_estimate=None if d["offset_estimate"] is None else _offset(d["offset_estimate"]),
        options=options,
    )
