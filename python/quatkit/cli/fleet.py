"""``quatkit convert IN... --out-dir DIR``: many logs, one single-file conversion each.

The plan (inputs -> outputs) is made up front, so that name clashes and bad patterns are errors
before anything is written. Each file goes through :func:`quatkit.cli.convert.convert_file`, the
call the single-file command makes, so an output is byte-identical to converting that file alone.
Files run in local worker processes (``--jobs``) or as tasks on a Dask cluster (``--scheduler``,
:mod:`quatkit.cli.fleet_dask`). The main process alone appends to the run manifest, one JSON line
per finished file, so a file is recorded once however often a lost worker made Dask retry it.
"""

from __future__ import annotations

import argparse
import copy
import glob
import hashlib
import json
import multiprocessing
import os
import signal
import time
from dataclasses import dataclass
from typing import Dict, Iterable, List, Optional

from .._names import LOG_FORMATS
from ..threads import set_num_threads
from ._common import CliError, Progress, err, guess_format, note
from .convert import _repr, convert_file, prepare
from .fleet_dask import run_dask

MANIFEST = "quatkit-manifest.jsonl"
# The options that do not change an output's bytes, left out of the run's fingerprint.
NOT_CONVERSION = {
    "input",
    "output",
    "out_dir",
    "recursive",
    "jobs",
    "scheduler",
    "resume",
    "quiet",
    "cmd",
    "block_bytes",
}


def is_fleet(args) -> bool:
    return len(args.input) > 1 or args.out_dir is not None


@dataclass
class Job:
    """One file of the run: everything a worker needs, picklable."""

    input: str
    output: str
    args: argparse.Namespace


def _log_files(folder: str, recursive: bool) -> Iterable[str]:
    if recursive:
        for root, dirs, files in os.walk(folder):
            dirs[:] = sorted(d for d in dirs if not d.startswith("."))
            for f in sorted(files):
                if not f.startswith("."):
                    yield os.path.join(root, f)
    else:
        for f in sorted(os.listdir(folder)):
            p = os.path.join(folder, f)
            if not f.startswith(".") and os.path.isfile(p):
                yield p


def expand_inputs(patterns: List[str], recursive: bool) -> List[tuple]:
    """(path, folder it was found under or None), files in the given order, folders sorted."""
    found = []
    for pat in patterns:
        if os.path.isdir(pat):
            found += [(p, pat) for p in _log_files(pat, recursive)]
        elif os.path.exists(pat):
            found.append((pat, None))
        elif glob.has_magic(pat):
            hits = sorted(glob.glob(pat, recursive=recursive))
            if not hits:
                raise CliError(f"{pat}: no file matches")
            found += [(p, None) for p in hits if os.path.isfile(p)]
        else:
            raise CliError(f"{pat}: no such file or folder")
    seen, out = set(), []
    for p, base in found:
        key = os.path.realpath(p)
        if key not in seen:
            seen.add(key)
            out.append((p, base))
    if not out:
        raise CliError("no input files")
    return out


def output_name(pattern: str, path: str, base: Optional[str], ext: str) -> str:
    """The output's name in DIR for the input ``path`` (found under the folder ``base``)."""
    name = os.path.basename(path)
    rel = os.path.relpath(os.path.dirname(path), base) if base else "."
    try:
        out = pattern.format(
            stem=os.path.splitext(name)[0],
            name=name,
            ext=ext,
            parent=os.path.basename(os.path.dirname(os.path.abspath(path))),
            rel=rel,
        )
    except (KeyError, IndexError, ValueError) as e:
        raise CliError(
            f"--name-pattern {pattern!r}: {e}; fields {{stem}} {{name}} {{ext}} {{parent}} {{rel}}"
        ) from None
    out = os.path.normpath(out)
    if os.path.isabs(out) or out.split(os.sep)[0] == "..":
        raise CliError(f"--name-pattern {pattern!r} gives {out!r}, outside --out-dir")
    return out


def plan(args) -> List[Job]:
    """The jobs of the run, checked: one output per input, no two the same, none an input."""
    if args.output not in (None,):
        raise CliError("-o/--output is for one file: give --out-dir DIR for several")
    if args.out_dir is None:
        raise CliError("several inputs: give --out-dir DIR")
    if args.times is not None:
        raise CliError("--times names the stamps of one KITTI file: convert those one by one")
    if args.times_out is not None:
        raise CliError("--times-out is for one file; each KITTI output gets OUT_times.txt")
    inputs = expand_inputs(args.input, args.recursive)
    jobs, by_output = [], {}
    real_inputs = {os.path.realpath(p) for p, _ in inputs}
    for path, base in inputs:
        if args.src is None and guess_format(path) is None:
            raise CliError(f"the format of {path} is ambiguous: give --from")
        ext = LOG_FORMATS[args.dst]["extension"]
        out = os.path.join(args.out_dir, output_name(args.name_pattern, path, base, ext))
        if out in by_output:
            raise CliError(
                f"{path} and {by_output[out]} would both be written to {out}: "
                "give a --name-pattern with {rel} or {parent}"
            )
        if os.path.realpath(out) in real_inputs:
            raise CliError(f"{out} is an input: choose another --out-dir or --name-pattern")
        by_output[out] = path
        a = copy.copy(args)
        a.input, a.output, a.quiet = path, out, True
        jobs.append(Job(path, out, a))
    return jobs


def fingerprint(args, ignore=NOT_CONVERSION) -> str:
    """A digest of the options that decide an output's bytes, all but ``ignore`` (a resumed run
    must match it)."""
    opts = {k: v for k, v in sorted(vars(args).items()) if k not in ignore}
    return hashlib.sha256(json.dumps(opts, sort_keys=True, default=str).encode()).hexdigest()[:16]


def sha256_file(path: str) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def run_job(job: Job) -> Dict:
    """Converts one file (in a worker); the manifest record. Errors are recorded, not raised."""
    a = job.args
    t0 = time.perf_counter()
    rec = dict(input=job.input, output=job.output, read=0, written=0, skipped=0)
    try:
        p = prepare(a)
        os.makedirs(os.path.dirname(a.output) or ".", exist_ok=True)
        s = convert_file(a, p)
        rec.update(read=s["read"], written=s["written"], skipped=s["skipped"])
        rec.update(status="ok", error=None, checksum=sha256_file(a.output))
    except Exception as e:  # one failing file must not stop the run: it is recorded instead
        rec.update(status="error", error=f"{type(e).__name__}: {e}", checksum=None)
    rec["seconds"] = round(time.perf_counter() - t0, 6)
    return rec


class Manifest:
    """DIR's run manifest: JSON lines, appended and flushed one finished file at a time."""

    def __init__(self, out_dir: str, resume: bool, config: str):
        self.path = os.path.join(out_dir, MANIFEST)
        self.config = config
        self.done = self._complete() if resume else {}
        self.f = open(self.path, "a" if resume else "w", encoding="utf-8")

    def _complete(self) -> Dict[str, Dict]:
        """input -> its last record, for the records of complete outputs (still as written)."""
        last: Dict[str, Dict] = {}
        if os.path.exists(self.path):
            with open(self.path, encoding="utf-8") as f:
                for line in f:
                    try:
                        r = json.loads(line)
                    except ValueError:
                        continue  # a line cut short by a killed run
                    last[os.path.abspath(r["input"])] = r
        return {
            k: r
            for k, r in last.items()
            if r.get("status") == "ok"
            and r.get("config") == self.config
            and os.path.isfile(r["output"])
            and sha256_file(r["output"]) == r["checksum"]
        }

    def is_done(self, job: Job) -> bool:
        r = self.done.get(os.path.abspath(job.input))
        return r is not None and os.path.abspath(r["output"]) == os.path.abspath(job.output)

    def record(self, rec: Dict) -> None:
        self.f.write(json.dumps(dict(rec, config=self.config)) + "\n")
        self.f.flush()

    def close(self) -> None:
        self.f.close()


class FleetProgress(Progress):
    """Files done of all, rows and failures, on one line of a terminal (nothing when piped)."""

    def __init__(self, total: int, enabled: bool):
        super().__init__(enabled)
        self.total, self.files, self.rows, self.failed = total, 0, 0, 0

    def __call__(self, rec: Dict) -> None:
        self.files += 1
        self.rows += rec["read"]
        self.failed += rec["status"] != "ok"
        self.show(f"{self.files}/{self.total} files  {self.rows:,} rows  {self.failed} failed")


def _worker_init(threads: int) -> None:
    # The main process handles Ctrl-C (a terminal sends it to the whole group): it ends the
    # workers itself, so that none prints a traceback or finishes its file first.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    set_num_threads(threads)


def run_local(jobs: List[Job], n: int, on_done, job=run_job) -> None:
    """``job`` (a module-level function: it is pickled) on each of the jobs on ``n`` processes
    (in this one when ``n`` is 1), each on its share of the cores. An interrupt terminates the
    workers at once, mid-file: their temporary outputs are removed by the caller."""
    if n == 1:
        for j in jobs:
            on_done(job(j))
        return
    threads = max(1, (os.cpu_count() or 1) // n)
    ctx = multiprocessing.get_context("spawn")  # no fork of a process that may hold Rust threads
    pool = ctx.Pool(n, initializer=_worker_init, initargs=(threads,))
    try:
        for rec in pool.imap_unordered(job, jobs):
            on_done(rec)
        pool.close()
    except BaseException:
        pool.terminate()
        raise
    finally:
        pool.join()


def _remove_stale_temps(jobs: List[Job]) -> None:
    """The temporary files of workers killed mid-file (their outputs were never renamed):
    ``.NAME.*.tmp``, with the output's extension after it for the outputs of ``compare``."""
    for j in jobs:
        d, name = os.path.split(j.output)
        for t in glob.glob(os.path.join(glob.escape(d or "."), f".{glob.escape(name)}.*.tmp*")):
            try:
                os.remove(t)
            except OSError:
                pass


def check_workers(args) -> None:
    """``--jobs`` and ``--scheduler``, before any plan is made."""
    if args.jobs is not None and args.jobs < 1:
        raise CliError(f"--jobs must be >= 1, not {args.jobs}")
    if args.scheduler and args.jobs is not None:
        raise CliError("--jobs is for local workers; a --scheduler cluster has its own")


def run(args) -> int:
    """The many-file conversion: plan, run, manifest, summary; 1 if any file failed."""
    check_workers(args)
    _repr(args, args.dst)  # a bad --repr is an error before any worker starts
    code, _ = execute(args, plan(args), run_job, fingerprint(args), "converted")
    return code


def execute(args, jobs: List[Job], job, config: str, done: str):
    """Runs ``job`` on each of ``jobs`` not already done (``--resume``) on local processes or
    the ``--scheduler`` cluster, records each in DIR's manifest (``config``: the options'
    fingerprint) and reports: ``(exit code, the records of this run)``, the code 1 if any file
    failed; ``done`` is what the summary says of the files (``converted``)."""
    os.makedirs(args.out_dir, exist_ok=True)
    manifest = Manifest(args.out_dir, args.resume, config)
    todo = [j for j in jobs if not manifest.is_done(j)]
    if len(todo) < len(jobs):
        note(args, f"quatkit: resuming: {len(jobs) - len(todo)} of {len(jobs)} files already done")
    progress = FleetProgress(len(todo), not args.quiet)
    records = []

    def on_done(rec):
        manifest.record(rec)
        progress(rec)
        records.append(rec)

    t0 = time.perf_counter()
    try:
        if args.scheduler:
            run_dask(todo, args.scheduler, args.out_dir, on_done, job)
        else:
            run_local(todo, args.jobs or os.cpu_count() or 1, on_done, job)
    except KeyboardInterrupt as e:  # Ctrl-C or SIGTERM: the finished files stay, with --resume
        e.args = (
            f"{len(records)} of {len(todo)} files {done} and recorded in {manifest.path}; "
            "--resume does the rest",
        )
        raise
    finally:
        progress.done()
        manifest.close()
        _remove_stale_temps(todo)
    secs = time.perf_counter() - t0
    failures = [r for r in records if r["status"] != "ok"]
    note(
        args,
        f"quatkit: {len(todo) - len(failures)} of {len(todo)} files {done} "
        f"({progress.rows:,} rows) in {secs:.2f} s; manifest {manifest.path}",
    )
    for r in failures:
        err(f"failed: {r['input']}: {r['error']}")
    if failures:
        err(f"{len(failures)} of {len(todo)} files failed")
    return (1 if failures else 0), records
