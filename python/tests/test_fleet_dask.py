"""``quatkit convert --scheduler``: 50 logs on a 2-worker LocalCluster, a bad file, a lost worker"""

import errno
import os
import signal
import subprocess
import sys
import time

import pytest
from fleet_logs import CONVERT, make_logs, manifest, single

from quatkit.cli import main
from quatkit.cli.fleet import Job
from quatkit.cli.fleet_dask import _key


@pytest.fixture(scope="module")
def cluster():
    # distributed imported here, not at collection (see test_quatkit_dask.py)
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as c:
        yield c


@pytest.fixture(scope="module")
def logs(tmp_path_factory):
    """50 logs and their single-file conversions."""
    d = tmp_path_factory.mktemp("fleet")
    paths = make_logs(d / "in", 50)
    return d, {os.path.basename(p): single(p, d / "ref.csv") for p in paths}


def run(*argv):
    return main(["convert", *[str(a) for a in argv]])


def outputs(out_dir):
    return {
        f: (out_dir / f).read_bytes() for f in os.listdir(out_dir) if f != "quatkit-manifest.jsonl"
    }


def expected(refs):
    return {k[:-4] + ".csv": v for k, v in refs.items()}


def test_fifty_logs_byte_identical(cluster, logs, tmp_path):
    d, refs = logs
    out = tmp_path / "out"
    assert run(d / "in", *CONVERT, "--out-dir", out, "--scheduler", cluster.scheduler_address) == 0
    assert outputs(out) == expected(refs)
    recs = manifest(out)
    assert len(recs) == 50 and all(r["status"] == "ok" and r["read"] == 200 for r in recs)


def test_malformed_file(cluster, logs, tmp_path, capsys):
    d, refs = logs
    bad = tmp_path / "bad.tum"
    bad.write_text("# a log\n1.0 0 0 0 0 0 0\n2.0 0 0 0 x 0 0 1\n")
    files = [d / "in" / n for n in sorted(refs)[:10]]
    out = tmp_path / "out"
    argv = [*files, bad, *CONVERT, "--out-dir", out, "--scheduler", cluster.scheduler_address]
    assert run(*argv) == 1
    recs = {os.path.basename(r["input"]): r for r in manifest(out)}
    assert recs.pop("bad.tum")["status"] == "error"
    assert len(recs) == 10 and all(r["status"] == "ok" for r in recs.values())
    assert outputs(out) == {k: v for k, v in expected(refs).items() if k[:-4] + ".tum" in recs}
    assert "bad.tum" in capsys.readouterr().err


def _open_pipe(path, seconds=30):
    """The writing end of a named pipe, once a reader has opened it (fails after ``seconds``)."""
    deadline = time.monotonic() + seconds
    while True:
        try:
            fd = os.open(path, os.O_WRONLY | os.O_NONBLOCK)
        except OSError as e:
            if e.errno != errno.ENXIO or time.monotonic() > deadline:
                raise
            time.sleep(0.02)
            continue
        os.set_blocking(fd, True)
        return os.fdopen(fd, "wb")


def _executing(dask_worker):
    return [ts.key for ts in dask_worker.state.executing]


def _worker_executing(client, key, seconds=30):
    """The address of the worker running the task ``key``, once one is."""
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        running = client.run(_executing, on_error="ignore")  # a dying worker does not answer
        busy = [a for a, keys in running.items() if key in keys]
        if busy:
            return busy[0]
        time.sleep(0.02)
    raise AssertionError(f"no worker runs {key}")


def _deregistered(client, worker, seconds=30):
    """Returns once the scheduler has dropped ``worker`` (a broadcast such as ``client.run``
    before that would wait for the dead worker's connect timeout, 30 s)."""
    deadline = time.monotonic() + seconds
    while worker in client.scheduler_info()["workers"]:
        if time.monotonic() > deadline:
            raise AssertionError(f"the scheduler still lists {worker}")
        time.sleep(0.02)


def test_worker_killed_mid_file(cluster, logs, tmp_path):
    """A worker dies while reading a file (a pipe the test feeds); Dask runs it again elsewhere."""
    d, refs = logs
    names = sorted(refs)[:20]
    src = d / "in" / names[7]
    slow = tmp_path / "in" / names[7]
    os.makedirs(slow.parent)
    os.mkfifo(slow)
    files = [d / "in" / n for n in names[:7]] + [slow] + [d / "in" / n for n in names[8:]]
    out = tmp_path / "out"
    key = _key(Job(str(slow), os.path.join(str(out), names[7][:-4] + ".csv"), None))
    argv = [*files, *CONVERT, "--out-dir", out, "--scheduler", cluster.scheduler_address]
    log = open(tmp_path / "cli.log", "w")
    cli = subprocess.Popen(
        [sys.executable, "-m", "quatkit", "convert", *map(str, argv)], stderr=log
    )
    from distributed import Client

    client = Client(cluster.scheduler_address)
    try:
        data = src.read_bytes()
        with _open_pipe(slow) as f:  # a worker has opened the pipe
            f.write(data[: len(data) // 2])
            f.flush()
            worker = _worker_executing(client, key)  # it waits for the second half
            os.kill(client.run(os.getpid, workers=[worker])[worker], signal.SIGKILL)
            _deregistered(client, worker)
        _worker_executing(client, key)  # the retry, on the other (or the restarted) worker
        with _open_pipe(slow) as f:
            f.write(data)
        assert cli.wait(60) == 0, (tmp_path / "cli.log").read_text()
    finally:
        cli.kill()
        client.close()
    assert outputs(out) == {k[:-4] + ".csv": expected(refs)[k[:-4] + ".csv"] for k in names}
    recs = manifest(out)
    assert sorted(os.path.basename(r["input"]) for r in recs) == names  # each file once
    assert all(r["status"] == "ok" for r in recs)
