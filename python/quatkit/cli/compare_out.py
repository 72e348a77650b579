"""What ``quatkit compare`` prints and writes: the table, ``--json``, ``--errors``, ``--plot``.

Every output goes to a temporary file beside its destination, renamed into place when complete;
all of them are made before the first rename, so a failure writes nothing.
"""

from __future__ import annotations

import json
import os
import tempfile
from contextlib import ExitStack
from typing import List

import numpy as np

from .. import _quatkit
from .. import compare as qc
from .._files import put_in_place
from ._common import CliError

_STATS = ("rmse", "mean", "median", "std", "min", "max", "count")


def _g(v: float) -> str:
    return f"{v:.6g}"


def _rotation_text(a: qc.Alignment) -> str:
    rv = a.transform.rotation.as_rotvec(degrees=True)
    angle = float(np.linalg.norm(rv))
    axis = rv / angle if angle > 0 else np.array([0.0, 0.0, 1.0])
    return f"{angle:.6g} deg about [{', '.join(_g(v) for v in axis)}]"


def _one(args, r: qc.Comparison) -> str:
    s = r.association
    a = r.alignment
    lines = [
        f"pairs          {s.pairs} ({s.sync}"
        + (f", max diff {args.max_diff} s" if s.sync == "nearest" else "")
        + (f"; {s.in_gap} estimate stamps in reference gaps" if s.in_gap else "")
        + (f"; {s.unmatched} estimate stamps unmatched" if s.unmatched else "")
        + ")",
        f"largest |dt|   {_g(s.max_abs_dt / 1e9)} s",
        f"offset         {_g(s.offset_ns / 1e9)} s"
        + (
            f" (estimated, confidence {r.offset_estimate.confidence:.3f})"
            if r.offset_estimate is not None
            else ""
        ),
        f"alignment      {a.model} on {a.pairs} pairs: rotation {_rotation_text(a)}, "
        f"translation [{', '.join(_g(v) for v in a.transform.translation)}] m, scale {_g(a.scale)}",
        "",
        f"{'':16}" + "".join(f"{k:>12}" for k in _STATS),
    ]
    rows = [("APE trans (m)", r.ape.translation), ("APE rot (deg)", r.ape.rotation)]
    if r.rpe is not None:
        rows += [("RPE trans (m)", r.rpe.translation), ("RPE rot (deg)", r.rpe.rotation)]
    for name, st in rows:
        lines.append(f"{name:<16}" + "".join(f"{_g(getattr(st, k)):>12}" for k in _STATS))
    if r.rpe is not None:
        lines.append(
            f"(RPE over {r.rpe.delta:g} {r.rpe.delta_unit}, "
            + ("all pairs)" if r.rpe.all_pairs else "consecutive pairs)")
        )
    if r.segments is not None:
        g = r.segments
        lines.append(
            f"KITTI segments {g.count}: translation {g.translation:.6g} %, "
            f"rotation {g.rotation:.6g} deg/100 m"
        )
    return "\n".join(lines)


def table(args, results: List[qc.Comparison]) -> str:
    """One block for one estimate; one row per estimate for several (as evo_res)."""
    if len(results) == 1:
        return f"reference      {args.ref}\nestimate       {args.est[0]}\n" + _one(args, results[0])
    cols = ["pairs", "max|dt| s", "scale", "APE t rmse", "APE r rmse"]
    if results[0].rpe is not None:
        cols += ["RPE t rmse", "RPE r rmse"]
    if results[0].segments is not None:
        cols += ["KITTI t %", "KITTI r/100m"]
    w = max(len(p) for p in args.est + ["estimate"])
    out = [f"reference {args.ref}; APE in m and deg after {args.align} alignment", ""]
    out.append(f"{'estimate':<{w}}" + "".join(f"{c:>13}" for c in cols))
    for path, r in zip(args.est, results):
        v = [
            str(r.association.pairs),
            _g(r.association.max_abs_dt / 1e9),
            _g(r.alignment.scale),
            _g(r.ape.translation.rmse),
            _g(r.ape.rotation.rmse),
        ]
        if r.rpe is not None:
            v += [_g(r.rpe.translation.rmse), _g(r.rpe.rotation.rmse)]
        if r.segments is not None:
            v += [_g(r.segments.translation), _g(r.segments.rotation)]
        out.append(f"{path:<{w}}" + "".join(f"{x:>13}" for x in v))
    return "\n".join(out)


# ---- files -----------------------------------------------------------------------------------


def _temp(stack: ExitStack, dest: str) -> str:
    """A temporary file beside ``dest`` with its extension, removed unless renamed."""
    dest = os.path.abspath(dest)
    where = os.path.dirname(dest)
    if not os.path.isdir(where):
        raise CliError(f"{dest}: No such file or directory (its folder)")
    # .NAME.XXXX.tmp.EXT: the extension last, for matplotlib; the name first, so that a many-file
    # run finds the temporary files of a killed worker.
    name = os.path.basename(dest)
    ext = os.path.splitext(dest)[1]
    fd, tmp = tempfile.mkstemp(prefix=f".{name}.", suffix=f".tmp{ext}", dir=where)
    os.close(fd)
    stack.callback(lambda: os.path.exists(tmp) and os.unlink(tmp))
    return tmp


def _json(args, results, path: str) -> None:
    docs = []
    for est, r in zip(args.est, results):
        d = r.summary()
        d["reference"], d["estimate"] = args.ref, est
        docs.append(d)
    with open(path, "w") as f:
        json.dump(docs[0] if len(docs) == 1 else docs, f, indent=2, allow_nan=True)
        f.write("\n")


def _error_names(results) -> List[str]:
    names = ["estimate", "t_ns", "ape_translation_m", "ape_rotation_deg"]
    if results[0].rpe is not None:
        names += ["rpe_translation_m", "rpe_rotation_deg"]
    return names


def _at_starts(r: qc.Comparison, rpe_errors: np.ndarray) -> np.ndarray:
    """An RPE error per pair at the pair's first pose, NaN where no RPE pair starts (with all
    pairs each start has one pair; else the starts differ)."""
    a = np.full(r.association.pairs, np.nan)
    a[r.rpe.i] = rpe_errors
    return a


def _error_values(r: qc.Comparison) -> List[np.ndarray]:
    """One estimate's error columns, in the order of ``_error_names`` after the stamp."""
    values = [r.ape.translation_errors, r.ape.rotation_errors]
    if r.rpe is not None:
        values += [_at_starts(r, r.rpe.translation_errors), _at_starts(r, r.rpe.rotation_errors)]
    return values


def error_columns(args, results) -> dict:
    """The per-pose errors of every estimate as columns: one row per pair, the RPE at the
    pair's first pose."""
    names = _error_names(results)
    cols = {k: [] for k in names}
    for est, r in zip(args.est, results):
        cols["estimate"].append(np.full(r.association.pairs, est, dtype=object))
        cols["t_ns"].append(r.association.est_t)
        for name, v in zip(names[2:], _error_values(r)):
            cols[name].append(v)
    return {k: np.concatenate(v) for k, v in cols.items()}


def _errors(args, results, path: str, dest: str) -> None:
    if dest.lower().endswith(".parquet"):
        try:
            import pyarrow as pa
            import pyarrow.parquet as pq
        except ImportError:
            raise CliError(
                "--errors FILE.parquet needs pyarrow: pip install 'quatkit[parquet]'"
            ) from None
        cols = error_columns(args, results)
        pq.write_table(
            pa.table(
                {k: pa.array(v.tolist() if v.dtype == object else v) for k, v in cols.items()}
            ),
            path,
        )
        return
    runs = [
        (
            est,
            np.ascontiguousarray(r.association.est_t, np.int64),
            [np.ascontiguousarray(v, np.float64) for v in _error_values(r)],
        )
        for est, r in zip(args.est, results)
    ]
    _quatkit.compare_write_errors(path, dest, _error_names(results), runs)


def write_all(args, results, ref) -> List[str]:
    """Makes every requested output, then renames them all into place; their paths."""
    jobs = []
    if args.json:
        jobs.append((args.json, lambda p: _json(args, results, p)))
    if args.errors:
        jobs.append((args.errors, lambda p: _errors(args, results, p, args.errors)))
    if args.plot:
        from .compare_plot import plot

        jobs.append((args.plot, lambda p: plot(args, results, ref, p)))
    with ExitStack() as stack:
        made = []
        for dest, make in jobs:
            tmp = _temp(stack, dest)
            make(tmp)
            made.append((tmp, dest))
        umask = os.umask(0)
        os.umask(umask)
        for tmp, dest in made:
            os.chmod(tmp, 0o666 & ~umask)
            put_in_place(tmp, dest)
    return [d for _, d in made]
