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
from typing import Any, Dict, Optional, Sequence, Tuple

import numpy as np

from . import _quatkit as _rs
from ._names import check_order

SYNCS = ("nearest", "index", "interpolate")
MODELS = ("none", "origin", "se3", "sim3", "yaw")
#: ``delta_unit`` spellings: frames, metres, degrees, radians, seconds (evo's ``f m d r``).
DELTA_UNITS = {"f": "f", "m": "m", "deg": "deg", "d": "deg", "rad": "rad", "r": "rad", "s": "s"}
KITTI_LENGTHS = (100.0, 200.0, 300.0, 400.0, 500.0, 600.0, 700.0, 800.0)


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
    """The pairs: the reference (interpolated or picked) and the estimate at the same times.

    ``est_t`` are the estimate's own stamps, ``ref_t`` the reference stamps used (for
    ``interpolate``, ``est_t + offset``); ``ref_index`` the reference rows picked (``-1`` when
    interpolated); ``max_abs_dt`` the largest ``|ref_t - (est_t + offset)|`` in ns.
    """

    ref: Trajectory
    est: Trajectory
    ref_t: np.ndarray
    est_t: np.ndarray
    ref_index: np.ndarray
    est_index: np.ndarray
    sync: str
    offset_ns: int
    max_abs_dt: int
    in_gap: int
    outside: int

    @property
    def pairs(self) -> int:
        return len(self.est_t)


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
            _f64(traj.p, 3), _f64(traj.q, 4), self._rotation_wxyz(), self._t(), self.scale
        )
        return Trajectory(traj.t, d["p"], d["q"])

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
    translation: float
    rotation: float
    count: int


@dataclass(frozen=True)
class Offset:
    """The estimated clock offset (add to the estimate's stamps) and its confidence (0 .. 1: the
    normalised correlation of angular speed at the peak)."""

    offset_ns: int
    confidence: float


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
            "outside": self.association.outside,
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


def _choice(value: str, choices: Sequence[str], name: str) -> str:
    if value not in choices:
        raise ValueError(f"{name} must be one of {', '.join(choices)}; got {value!r}")
    return value


def _unit(unit: str) -> str:
    if unit not in DELTA_UNITS:
        raise ValueError(f"delta_unit must be one of {', '.join(DELTA_UNITS)}; got {unit!r}")
    return DELTA_UNITS[unit]


def _stats(d: Dict[str, Any]) -> Statistics:
    return Statistics(**{k: d[k] for k in Statistics.__dataclass_fields__})


def _window(align_first, align_window) -> Optional[Tuple[int, int]]:
    if align_first is not None and align_window is not None:
        raise ValueError("give align_first or align_window, not both")
    if align_first is not None:
        if align_first < 1:
            raise ValueError(f"align_first must be at least 1, got {align_first}")
        return (0, int(align_first))
    if align_window is not None:
        a, b = (int(v) for v in align_window)
        if not 0 <= a < b:
            raise ValueError(f"align_window must be START:END with 0 <= START < END, got {a}:{b}")
        return (a, b)
    return None


# ---- the functions ---------------------------------------------------------------------------


def _association(d: Dict[str, Any], sync: str) -> Association:
    return Association(
        ref=Trajectory(d["ref_t"], d["ref_p"], d["ref_q"]),
        est=Trajectory(d["est_t"], d["est_p"], d["est_q"]),
        ref_t=d["ref_t"],
        est_t=d["est_t"],
        ref_index=d["ref_index"],
        est_index=d["est_index"],
        sync=sync,
        offset_ns=d["offset"],
        max_abs_dt=d["max_abs_dt"],
        in_gap=d["in_gap"],
        outside=d["outside"],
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
    stamps). A pair count of zero, or no overlap in time, is a ``ValueError`` that says why."""
    r, e = trajectory(ref, order), trajectory(est, order)
    opts = dict(
        sync=_choice(sync, SYNCS, "sync"),
        max_diff=_ns(max_diff),
        max_gap=_ns(max_gap),
        offset=_ns(offset) or 0,
    )
    d = _rs.compare_associate(r.t, r.p, r.q, e.t, e.p, e.q, opts)
    return _association(d, sync)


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


def align(
    ref,
    est,
    *,
    model: str = "se3",
    align_first: Optional[int] = None,
    align_window: Optional[Tuple[int, int]] = None,
    order: str = "wxyz",
) -> Alignment:
    """The alignment of the associated ``est`` onto ``ref`` (same rows), fitted on all pairs,
    the first ``align_first`` or the rows ``align_window = (start, end)``. Fewer than 3 pairs,
    collinear positions (se3, sim3) or no extent (sim3) are a ``ValueError``."""
    r, e = trajectory(ref, order), trajectory(est, order)
    d = _rs.compare_align(
        r.p, r.q, e.p, e.q, _choice(model, MODELS, "model"), _window(align_first, align_window)
    )
    return _alignment(d, model)


def _ape(d: Dict[str, Any], t) -> APE:
    return APE(
        t=t,
        translation_errors=d["translation"],
        rotation_errors=d["rotation"],
        translation=_stats(d["translation_stats"]),
        rotation=_stats(d["rotation_stats"]),
    )


def ape(ref, est, *, order: str = "wxyz") -> APE:
    """The absolute errors of an associated (and aligned) pair of trajectories."""
    r, e = trajectory(ref, order), trajectory(est, order)
    return _ape(_rs.compare_ape(r.p, r.q, e.p, e.q), e.t)


def _rpe(d: Dict[str, Any], delta: float, unit: str, all_pairs: bool) -> RPE:
    return RPE(
        i=d["i"],
        j=d["j"],
        translation_errors=d["translation"],
        rotation_errors=d["rotation"],
        translation=_stats(d["translation_stats"]),
        rotation=_stats(d["rotation_stats"]),
        delta=delta,
        delta_unit=unit,
        all_pairs=all_pairs,
    )


def _delta(delta: float, unit: str) -> float:
    if not delta > 0:
        raise ValueError(f"delta must be positive, got {delta}")
    if unit == "f" and float(delta) != int(delta):
        raise ValueError(f"delta in frames must be a whole number, got {delta}")
    return float(delta)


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
    """The relative errors over ``delta`` (``delta_unit``: ``f`` frames, ``m`` metres of path,
    ``deg``/``rad`` of rotation, ``s`` seconds), pairs chosen on the estimate as evo does:
    consecutive, or every pose with ``all_pairs`` (within ``delta_tol`` of ``delta``, relative)."""
    r, e = trajectory(ref, order), trajectory(est, order)
    unit = _unit(delta_unit)
    d = _rs.compare_rpe(
        e.t, r.p, r.q, e.p, e.q, _delta(delta, unit), unit, bool(all_pairs), float(delta_tol)
    )
    return _rpe(d, float(delta), unit, bool(all_pairs))


def _segments(d: Dict[str, Any]) -> Segments:
    return Segments(
        lengths=d["lengths"],
        translation_by_length=d["translation_by_length"],
        rotation_by_length=d["rotation_by_length"],
        count_by_length=d["count_by_length"],
        translation=float(d["translation"]),
        rotation=float(d["rotation"]),
        count=int(d["count"]),
    )


def segments(
    ref,
    est,
    *,
    lengths: Sequence[float] = KITTI_LENGTHS,
    step: int = 10,
    order: str = "wxyz",
) -> Segments:
    """The KITTI odometry segment metric of an associated pair (see the module's docstring)."""
    r, e = trajectory(ref, order), trajectory(est, order)
    lens = np.ascontiguousarray(lengths, dtype=np.float64)
    return _segments(_rs.compare_segments(r.p, r.q, e.p, e.q, lens, int(step)))


def estimate_offset(ref, est, *, order: str = "wxyz") -> Offset:
    """The clock offset to add to the estimate's stamps, from the correlation of the angular
    speeds of the two logs, refined below one sample."""
    r, e = trajectory(ref, order), trajectory(est, order)
    d = _rs.compare_estimate_offset(r.t, r.q, e.t, e.q)
    return Offset(int(d["offset"]), float(d["confidence"]))


def compare(
    ref,
    est,
    *,
    sync: str = "interpolate",
    max_diff: float = 0.01,
    max_gap: Optional[float] = None,
    offset: float = 0.0,
    estimate_offset: bool = False,
    align: str = "se3",
    align_first: Optional[int] = None,
    align_window: Optional[Tuple[int, int]] = None,
    delta: Optional[float] = 1,
    delta_unit: str = "f",
    all_pairs: bool = False,
    delta_tol: float = 0.1,
    segments: bool = False,
    order: str = "wxyz",
    progress=None,
) -> Comparison:
    """Associates, aligns and measures in one call (one pass in Rust): the APE, the RPE over
    ``delta`` (``delta=None``: none) and, with ``segments=True``, the KITTI segments. With
    ``estimate_offset=True`` the offset found replaces ``offset``."""
    r, e = trajectory(ref, order), trajectory(est, order)
    unit = _unit(delta_unit)
    options = dict(
        sync=_choice(sync, SYNCS, "sync"),
        max_diff=max_diff,
        max_gap=max_gap,
        offset=offset,
        estimate_offset=bool(estimate_offset),
        align=_choice(align, MODELS, "align"),
        align_first=align_first,
        align_window=list(align_window) if align_window is not None else None,
        delta=None if delta is None else _delta(delta, unit),
        delta_unit=unit,
        all_pairs=bool(all_pairs),
        delta_tol=float(delta_tol),
        segments=bool(segments),
    )
    opts = dict(
        options,
        max_diff=_ns(max_diff),
        max_gap=_ns(max_gap),
        offset=_ns(offset) or 0,
        window=_window(align_first, align_window),
    )
    d = _rs.compare_run(r.t, r.p, r.q, e.t, e.p, e.q, opts, progress)
    return Comparison(
        association=_association(d["association"], sync),
        alignment=_alignment(d["alignment"], align),
        ape=_ape(d["ape"], d["association"]["est_t"]),
        rpe=None if d.get("rpe") is None else _rpe(d["rpe"], float(delta), unit, bool(all_pairs)),
        segments=None if d.get("segments") is None else _segments(d["segments"]),
        offset_estimate=(
            None
            if d.get("offset_estimate") is None
            else Offset(
                int(d["offset_estimate"]["offset"]), float(d["offset_estimate"]["confidence"])
            )
        ),
        options=options,
    )
