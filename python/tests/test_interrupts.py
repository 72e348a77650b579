"""SIGINT and SIGTERM one second into each long job: an upsampling, a bag conversion, a fleet
and a comparison. Each exits at once with 130 or 143 and a one-line message, and leaves no
partial output and no temporary file (a fleet keeps the files it finished, in its manifest).
Real processes, real signals, real bags (rosbags' writer)."""

import json
import os
import signal
import time

import numpy as np
import pytest
from cli_process import start_quatkit

import quatkit.io as qio

SIGNALS = pytest.mark.parametrize(
    "sig,code,word", [(signal.SIGINT, 130, "interrupted"), (signal.SIGTERM, 143, "terminated")]
)
# The target is half a second; the bound leaves room for a loaded CI machine, and
# RELIABILITY.md records the times measured.
BOUND_S = 1.0


def interrupt(p, sig, started=lambda: True, group=False):
    """Waits until ``started()`` (the job is under way: process start alone can take a second on
    a loaded machine), then one second more, then sends ``sig`` (to the process group if
    ``group``); returns stderr and the seconds from the signal to the exit."""
    deadline = time.monotonic() + 60
    while not started():
        assert p.poll() is None and time.monotonic() < deadline, p.stderr.read()
        time.sleep(0.01)
    time.sleep(1.0)
    assert p.poll() is None, f"finished before the signal: {p.stderr.read()}"
    t0 = time.perf_counter()
    if group:
        os.killpg(p.pid, sig)
    else:
        p.send_signal(sig)
    err = p.communicate(timeout=30)[1]
    return err, time.perf_counter() - t0


def temp_beside(folder, name):
    return lambda: any(f.startswith(f".{name}.") for f in os.listdir(folder))


def write_walk(path, n, gap_after=None):
    """A 100 Hz log of small rotation steps; a one-day gap after row ``gap_after`` if given."""
    t = 1305031102_000_000_000 + np.arange(n, dtype=np.int64) * 10_000_000
    if gap_after is not None:
        t[gap_after:] += 86_400_000_000_000
    a = np.arange(n) * 0.01
    q = np.column_stack([np.cos(a / 2), np.sin(a / 2), np.zeros(n), np.zeros(n)])
    qio.write(str(path), "tum", qio.Log(t=t, q=q, p=np.ones((n, 3))))


@SIGNALS
@pytest.mark.parametrize("rows", ["written", "in a gap"])
def test_a_long_upsampling(tmp_path, sig, code, word, rows):
    # One input block that makes tens of millions of rows: the signal is acted on between two
    # pieces of output, not at the end of the block. "in a gap": every query falls in a gap and
    # is dropped, so the conversion runs for minutes writing nothing.
    src = tmp_path / "in.tum"
    if rows == "written":
        write_walk(src, 20_000)
        extra = []
    else:
        write_walk(src, 10, gap_after=5)
        extra = ["--max-gap", "1"]
    out = tmp_path / "o.csv"
    p = start_quatkit(
        "convert", src, "--from", "tum", "--to", "euroc", "--resample", "100000", *extra, "-o", out
    )
    err, took = interrupt(p, sig, temp_beside(tmp_path, "o.csv"))
    assert p.returncode == code, err
    assert err.strip() == f"quatkit: {word}; no output written"
    assert took < BOUND_S, f"exited {took:.2f} s after the signal"
    assert os.listdir(tmp_path) == ["in.tum"]


@pytest.fixture(scope="module")
def long_bag(tmp_path_factory):
    """A ROS 1 bag of 1e6 PoseStamped messages in bz2 chunks (rosbags' writer): about four
    seconds of conversion on one core of this project's machine, most of it bz2's
    decompression."""
    n = 1_000_000
    t = 1_700_000_000_000_000_000 + np.arange(n, dtype=np.int64) * 10_000_000
    a = np.arange(n) * 1e-3
    q = np.column_stack([np.cos(a / 2), np.sin(a / 2), np.zeros(n), np.zeros(n)])
    path = tmp_path_factory.mktemp("bag") / "poses.bag"
    qio.write_rosbag(path, qio.Log(t=t, q=q, p=np.ones((n, 3))), compression="bz2")
    return path


@SIGNALS
def test_a_long_bag_conversion(tmp_path, long_bag, sig, code, word):
    out = tmp_path / "o.tum"
    p = start_quatkit(
        "convert", long_bag, "--topic", "/pose", "--to", "tum", "-o", out, one_core=True
    )
    err, took = interrupt(p, sig, temp_beside(tmp_path, "o.tum"))
    assert p.returncode == code, err
    assert err.strip() == f"quatkit: {word}; no output written"
    assert took < BOUND_S, f"exited {took:.2f} s after the signal"
    assert os.listdir(tmp_path) == []


@SIGNALS
@pytest.mark.parametrize("to", ["the main process", "the process group"])
def test_a_long_fleet(tmp_path, sig, code, word, to):
    # Two short files, then four that run for minutes (every upsampled stamp in a gap), on two
    # worker processes: the signal comes with both workers mid-file. SIGTERM to the main process
    # alone is what a service manager sends; a terminal's Ctrl-C goes to the whole group.
    src = tmp_path / "in"
    src.mkdir()
    for i in range(2):
        write_walk(src / f"a{i}.tum", 1000)
    for i in range(4):
        write_walk(src / f"b{i}.tum", 10, gap_after=5)
    out = tmp_path / "out"
    group = to == "the process group"
    p = start_quatkit(
        "convert", src, "--from", "tum", "--to", "euroc", "--resample", "100000",
        "--max-gap", "1", "--out-dir", out, "--jobs", "2", own_group=group,
    )  # fmt: skip
    manifest = out / "quatkit-manifest.jsonl"

    def two_done():
        return manifest.exists() and manifest.read_text().count("\n") == 2

    err, took = interrupt(p, sig, two_done, group)
    assert p.returncode == code, err
    assert err.strip() == (
        f"quatkit: {word}; 2 of 6 files converted and recorded in {manifest}; "
        "--resume does the rest"
    )
    assert took < BOUND_S, f"exited {took:.2f} s after the signal"
    recs = [json.loads(line) for line in manifest.read_text().splitlines()]
    assert sorted(os.path.basename(r["output"]) for r in recs) == ["a0.csv", "a1.csv"]
    assert sorted(os.listdir(out)) == ["a0.csv", "a1.csv", "quatkit-manifest.jsonl"]


@pytest.fixture(scope="module")
def long_pair(tmp_path_factory):
    """A reference and an estimate of 3e6 poses (100 Hz, a circle at 1 m/s): about five
    seconds of reading and comparing on one core of this project's machine."""
    d = tmp_path_factory.mktemp("pair")
    n = 3_000_000
    t = 1_700_000_000_000_000_000 + np.arange(n, dtype=np.int64) * 10_000_000
    a = np.arange(n) * 0.01
    p = np.round(np.column_stack([np.cos(a), np.sin(a), 0.01 * np.sin(a / 7)]), 3)
    q = np.tile([1.0, 0.0, 0.0, 0.0], (n, 1))
    qio.write(str(d / "ref.tum"), "tum", qio.Log(t=t, q=q, p=p))
    qio.write(str(d / "est.tum"), "tum", qio.Log(t=t + 3_000_000, q=q, p=p + 0.01))
    return d / "ref.tum", d / "est.tum"


@SIGNALS
def test_a_long_comparison(tmp_path, long_pair, sig, code, word):
    ref, est = long_pair
    outs = ["--json", tmp_path / "r.json", "--errors", tmp_path / "e.csv"]
    p = start_quatkit("compare", ref, est, *outs, one_core=True)
    err, took = interrupt(p, sig)
    assert p.returncode == code, err
    assert err.strip() == f"quatkit: {word}; no output written"
    assert took < BOUND_S, f"exited {took:.2f} s after the signal"
    assert os.listdir(tmp_path) == []
