"""``quatkit compare REF EST... --out-dir DIR``: many estimates, each against its reference.

REF may name each estimate's own reference by the fields of the estimate's path: ``{dir}`` (its
folder), ``{parent}`` (that folder's name), ``{stem}`` and ``{name}`` (its file name without and
with the extension); ``'{dir}/groundtruth.txt'`` takes the ground truth beside each estimate.
Every reference is found before anything runs. Each estimate is one job of the many-file
machinery of ``convert`` (:mod:`quatkit.cli.fleet`: local processes with ``--jobs``, a Dask
cluster with ``--scheduler``, the manifest, ``--resume``): the job runs the one-estimate
comparison and writes its ``--json`` document into DIR; the manifest records its statistics, and
the run ends with one table, a row per estimate.
"""

from __future__ import annotations

import copy
import os
import time
from typing import Dict, List

from ._common import CliError, guess_format
from .compare import run as compare_one
from .compare_out import write_all
from .fleet import (
    NOT_CONVERSION,
    Job,
    check_workers,
    execute,
    expand_inputs,
    fingerprint,
    output_name,
    sha256_file,
)

_REF_FIELDS = ("dir", "parent", "stem", "name")
# The options that do not change a result, left out of the run's fingerprint.
_NOT_COMPARISON = NOT_CONVERSION | {"est", "name_pattern"}
# The manifest's statistics of each result: (column title, record key, the result's numbers).
_COLUMNS = (
    ("APE trans rmse (m)", "ape_translation_rmse_m", lambda r: r.ape.translation.rmse),
    ("APE rot rmse (deg)", "ape_rotation_rmse_deg", lambda r: r.ape.rotation.rmse),
    ("RPE trans rmse (m)", "rpe_translation_rmse_m", lambda r: r.rpe and r.rpe.translation.rmse),
    ("RPE rot rmse (deg)", "rpe_rotation_rmse_deg", lambda r: r.rpe and r.rpe.rotation.rmse),
)


def reference_of(pattern: str, est: str) -> str:
    """The reference of the estimate ``est``: ``pattern`` with the fields of its path."""
    folder = os.path.dirname(est) or "."
    name = os.path.basename(est)
    try:
        return pattern.format(
            dir=folder,
            parent=os.path.basename(os.path.abspath(folder)),
            stem=os.path.splitext(name)[0],
            name=name,
        )
    except (KeyError, IndexError, ValueError) as e:
        fields = " ".join(f"{{{f}}}" for f in _REF_FIELDS)
        raise CliError(f"REF {pattern!r}: {e}; fields {fields}") from None


def plan(args) -> List[Job]:
    """One job per estimate, its reference found and its output named, all checked first."""
    for flag in ("json", "errors", "plot"):
        if getattr(args, flag) is not None:
            raise CliError(
                f"--{flag} is for one run: with --out-dir each estimate's result is written to DIR"
            )
    jobs, by_output = [], {}
    for est, base in expand_inputs(args.est, args.recursive):
        ref = reference_of(args.ref, est)
        if not os.path.isfile(ref) and not os.path.isdir(ref):
            raise CliError(f"{est}: its reference {ref} does not exist")
        if args.src is None and args.est_src is None and guess_format(est) is None:
            raise CliError(f"the format of {est} is ambiguous: give --from or --est-from")
        out = os.path.join(args.out_dir, output_name(args.name_pattern, est, base, "json"))
        if out in by_output:
            raise CliError(
                f"{est} and {by_output[out]} would both be written to {out}: "
                "give a --name-pattern with {rel} or {parent}"
            )
        by_output[out] = est
        a = copy.copy(args)
        a.ref, a.est, a.json, a.quiet = ref, [est], out, True
        jobs.append(Job(est, out, a))
    return jobs


def run_job(job: Job) -> Dict:
    """Compares one estimate (in a worker); the manifest record. Errors are recorded, not
    raised."""
    a = job.args
    t0 = time.perf_counter()
    rec = dict(input=job.input, reference=a.ref, output=job.output, read=0, written=0, skipped=0)
    try:
        os.makedirs(os.path.dirname(job.output) or ".", exist_ok=True)
        results, ref = compare_one(a)
        write_all(a, results, ref)
        r = results[0]
        rec.update(read=r.association.pairs + r.association.unmatched, written=r.association.pairs)
        rec.update({key: stat(r) for _, key, stat in _COLUMNS})
        rec.update(status="ok", error=None, checksum=sha256_file(job.output))
    except Exception as e:  # one failing estimate must not stop the run: it is recorded instead
        rec.update(status="error", error=f"{type(e).__name__}: {e}", checksum=None)
    rec["seconds"] = round(time.perf_counter() - t0, 6)
    return rec


def table(records: List[Dict]) -> str:
    """One row per estimate of this run, in the order of the inputs: pairs and rmse's."""
    head = ["estimate", "pairs"] + [title for title, _, _ in _COLUMNS]
    rows = []
    for r in sorted(records, key=lambda r: r["input"]):
        if r["status"] != "ok":
            rows.append([r["input"], "failed"] + [""] * len(_COLUMNS))
            continue
        stats = ["" if r[key] is None else f"{r[key]:.6g}" for _, key, _ in _COLUMNS]
        rows.append([r["input"], str(r["written"])] + stats)
    widths = [max(len(x[k]) for x in [head] + rows) for k in range(len(head))]
    return "\n".join(
        "  ".join(c.ljust(w) if k == 0 else c.rjust(w) for k, (c, w) in enumerate(zip(x, widths)))
        for x in [head] + rows
    )


def run(args) -> int:
    """The many-estimate comparison: plan, run, manifest, table; 1 if any estimate failed."""
    check_workers(args)
    code, records = execute(
        args, plan(args), run_job, fingerprint(args, _NOT_COMPARISON), "compared"
    )
    if records:
        print(table(records))
    return code
