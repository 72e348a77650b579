"""The files of a many-file conversion as tasks on a Dask distributed cluster.

One task per file, each running :func:`quatkit.cli.fleet.run_job` on a worker (which must see the
same paths: a shared file system). A worker lost mid-file is the scheduler's to handle: it runs the
task again elsewhere (up to ``distributed.scheduler.allowed-failures`` times); the lost attempt
never renamed its temporary file over the output. A worker lost after a file was done, before its
result reached the client, makes Dask run that task again too: the task's record, kept in a
hidden folder of DIR for the length of the run, tells the second run it is done, so no output is
written twice. Only the client appends to the manifest, once per file.
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import uuid
from typing import Any, Callable, Dict, List

from ._common import CliError

#: A many-file run's job (``fleet.Job``: ``input``, ``output`` and the arguments), and the
#: function that converts one into its manifest record.
Job = Any
RunJob = Callable[[Job], Dict]


def _client(address: str):
    try:
        from distributed import Client
    except ImportError:
        raise CliError("--scheduler needs dask.distributed: pip install 'quatkit[dask]'") from None
    return Client(address, set_as_default=False)


def _key(job: Job) -> str:
    return "quatkit-convert-" + hashlib.sha256(job.output.encode()).hexdigest()[:20]


def _run_once(run_job: RunJob, job: Job, record_path: str) -> dict:
    """``run_job(job)``, unless an earlier attempt of this run finished it (then its record)."""
    try:
        with open(record_path, encoding="utf-8") as f:
            return json.load(f)
    except FileNotFoundError:
        pass
    rec = run_job(job)
    tmp = f"{record_path}.{uuid.uuid4().hex}.tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        json.dump(rec, f)
    os.replace(tmp, record_path)
    return rec


def _lost(job: Job, e: BaseException) -> dict:
    """The record of a file whose task itself failed (every worker it ran on was lost)."""
    return dict(
        input=job.input,
        output=job.output,
        read=0,
        written=0,
        skipped=0,
        status="error",
        error=f"{type(e).__name__}: {e}",
        checksum=None,
        seconds=None,
    )


def run_dask(jobs: List[Job], address: str, out_dir: str, on_done, run_job: RunJob) -> None:
    """Runs ``run_job`` on each job on the cluster at ``address``; ``on_done(record)`` as each
    one finishes."""
    client = _client(address)
    from distributed import as_completed

    records = os.path.join(out_dir, f".quatkit-run-{uuid.uuid4().hex}")
    os.makedirs(records)
    pending = {}
    try:
        # pure=False: the key is the output's, not a hash of the arguments.
        for j in jobs:
            key = _key(j)
            rec = os.path.join(records, key + ".json")
            f = client.submit(_run_once, run_job, j, rec, key=key, pure=False)
            pending[f.key] = (f, j)
        for fut in as_completed([f for f, _ in pending.values()], loop=client.loop):
            try:
                rec = fut.result()
            except Exception as e:  # KilledWorker, a cancelled task: that file failed, not the run
                rec = _lost(pending[fut.key][1], e)
            on_done(rec)
            # Released once recorded: a worker lost later must not make Dask convert it again.
            pending.pop(fut.key)
            fut.release()
    finally:
        if pending:
            client.cancel([f for f, _ in pending.values()])
        client.close()
        shutil.rmtree(records, ignore_errors=True)
