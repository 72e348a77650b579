"""The files of a many-file conversion as tasks on a Dask distributed cluster.

One task per file, each running :func:`quatkit.cli.fleet.run_job` on a worker (which must see the
same paths: a shared file system). A worker lost mid-file is the scheduler's to handle: it runs the
task again elsewhere (up to ``distributed.scheduler.allowed-failures`` times). The lost attempt
never renamed its temporary file over the output, and only the result of the attempt that finished
reaches the manifest, so every output is written once, whole.
"""

from __future__ import annotations

import hashlib
from typing import List

from ._common import CliError
from .fleet import Job, run_job


def _client(address: str):
    try:
        from distributed import Client
    except ImportError:
        raise CliError("--scheduler needs dask.distributed: pip install 'quatkit[dask]'") from None
    return Client(address, set_as_default=False)


def _key(job: Job) -> str:
    return "quatkit-convert-" + hashlib.sha256(job.output.encode()).hexdigest()[:20]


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


def run_dask(jobs: List[Job], address: str, on_done) -> None:
    """Runs the jobs on the cluster at ``address``; ``on_done(record)`` as each one finishes."""
    client = _client(address)
    from distributed import as_completed

    futures = []
    try:
        # pure=False: the key is the output's, not a hash of the arguments.
        futures = [client.submit(run_job, j, key=_key(j), pure=False) for j in jobs]
        job_of = {f.key: j for f, j in zip(futures, jobs)}
        for fut in as_completed(futures):
            try:
                rec = fut.result()
            except Exception as e:  # KilledWorker, a cancelled task: that file failed, not the run
                rec = _lost(job_of[fut.key], e)
            on_done(rec)
    finally:
        if futures:
            client.cancel(futures)
        client.close()
