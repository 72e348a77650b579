"""Faults on input and output: a one-line error, a non-zero exit, no partial output, and the
previous output intact. Real components: tmpfs mounts for a full or read-only filesystem, a
FIFO fed by a thread for an input that is still being written, real signals."""

import os
import signal
import stat
import subprocess
import sys
import threading
import time

import numpy as np
import pytest
from cli_process import start_quatkit

import quatkit.io as qio

ROW = "1305031102.{:06d} 0.1 -0.2 0.3 0 0 0.6 0.8\n"


def quatkit(*argv, **kw):
    return subprocess.run(
        [sys.executable, "-m", "quatkit", *map(str, argv), "-q"],
        capture_output=True,
        text=True,
        **kw,
    )


def one_line_error(r, *fragments):
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("quatkit: "), r.stderr
    assert "Traceback" not in r.stderr
    for f in fragments:
        assert f in lines[0], r.stderr


def feed_fifo(path, parts):
    """A thread writing ``parts`` (bytes) into the FIFO ``path`` until the reader stops."""

    def run():
        try:
            with open(path, "wb") as f:
                for p in parts:
                    f.write(p)
                    f.flush()
        except BrokenPipeError:  # the reader stopped
            pass

    t = threading.Thread(target=run)
    t.start()
    return t


def write_tum(path, n):
    t = 1305031102_000_000_000 + np.arange(n, dtype=np.int64) * 1_000_000
    q = np.tile([0.8, 0.0, 0.0, 0.6], (n, 1))
    qio.write(str(path), "tum", qio.Log(t=t, q=q, p=np.ones((n, 3))))


@pytest.fixture
def mount(tmp_path):
    """mount(size, readonly=False) -> a fresh tmpfs folder; unmounted afterwards."""
    points = []

    def make(size, readonly=False):
        d = tmp_path / f"fs{len(points)}"
        d.mkdir()
        opts = f"size={size}" + (",ro" if readonly else "")
        r = subprocess.run(
            ["mount", "-t", "tmpfs", "-o", opts, "tmpfs", str(d)], capture_output=True
        )
        if r.returncode != 0:
            pytest.skip(f"cannot mount a tmpfs here (needs root): {r.stderr.decode().strip()}")
        points.append(d)
        return d

    yield make
    for d in points:
        subprocess.run(["umount", str(d)])


def test_disk_full_keeps_the_previous_output(tmp_path, mount):
    src = tmp_path / "in.tum"
    write_tum(src, 20_000)
    fs = mount("256k")
    out = fs / "out.csv"
    out.write_text("previous\n")
    r = quatkit("convert", src, "--from", "tum", "--to", "csv", "--repr", "matrix", "-o", out)
    assert r.returncode == 2
    one_line_error(r, str(out), "No space left on device")
    assert os.listdir(fs) == ["out.csv"] and out.read_text() == "previous\n"


def test_read_only_destination(tmp_path, mount):
    src = tmp_path / "in.tum"
    write_tum(src, 10)
    fs = mount("64k", readonly=True)
    r = quatkit("convert", src, "--from", "tum", "--to", "euroc", "-o", fs / "out.csv")
    assert r.returncode == 2
    one_line_error(r, "Read-only file system")
    assert os.listdir(fs) == []


def test_a_device_or_fifo_destination_is_written_in_place(tmp_path):
    # `-o /dev/null` and any device or FIFO are written into, never renamed over: a rename would
    # replace the device by a regular file (run as root, /dev/null itself).
    n = 500
    a = np.arange(n) * 0.05
    log = qio.Log(
        t=1305031102_000_000_000 + np.arange(n, dtype=np.int64) * 10_000_000,
        q=np.column_stack([np.cos(a / 2), np.zeros(n), np.zeros(n), np.sin(a / 2)]),
        p=np.column_stack([np.cos(a), np.sin(a), 0.1 * a]),
    )
    src = tmp_path / "in.tum"
    qio.write(str(src), "tum", log)
    fifo = tmp_path / "out.fifo"
    os.mkfifo(fifo)
    for argv, first in (
        (["convert", src, "--from", "tum", "--to", "euroc", "-o", fifo], b"#timestamp"),
        (["compare", src, src, "--json", fifo], b"{"),
        (["compare", src, src, "--errors", fifo], b"estimate,t_ns"),
    ):
        got = []
        reader = threading.Thread(target=lambda got=got: got.append(fifo.read_bytes()))
        reader.start()
        r = quatkit(*argv)
        reader.join(timeout=60)
        assert r.returncode == 0, r.stderr
        assert stat.S_ISFIFO(os.stat(fifo).st_mode), argv
        assert got and got[0].startswith(first), argv
    assert sorted(os.listdir(tmp_path)) == ["in.tum", "out.fifo"]
    r = quatkit("convert", src, "--from", "tum", "--to", "euroc", "-o", os.devnull)
    assert r.returncode == 0, r.stderr
    assert stat.S_ISCHR(os.stat(os.devnull).st_mode)


def test_missing_output_folder_and_folder_input(tmp_path):
    src = tmp_path / "in.tum"
    write_tum(src, 10)
    r = quatkit("convert", src, "--from", "tum", "--to", "euroc", "-o", tmp_path / "no" / "out.csv")
    assert r.returncode == 2
    one_line_error(r, "No such file or directory")
    r = quatkit("convert", tmp_path, "--from", "tum", "--to", "euroc", "-o", tmp_path / "o.csv")
    assert r.returncode == 2
    one_line_error(r, "is a folder")
    r = quatkit(
        "convert", tmp_path / "nope.tum", "--from", "tum", "--to", "euroc", "-o", tmp_path / "o.csv"
    )
    one_line_error(r, "nope.tum: No such file or directory")


@pytest.mark.parametrize(
    "sig,code,word", [(signal.SIGINT, 130, "interrupted"), (signal.SIGTERM, 143, "terminated")]
)
def test_signal_mid_write_leaves_no_partial_output(tmp_path, sig, code, word):
    fifo = tmp_path / "in.tum"
    os.mkfifo(fifo)
    out = tmp_path / "out.csv"
    out.write_text("previous\n")
    p = start_quatkit(
        "convert", fifo, "--from", "tum", "--to", "euroc", "--block-bytes", "1024", "-o", out
    )
    stop = threading.Event()

    def rows():  # an input still being written: a block every few milliseconds
        i = 0
        while not stop.is_set():
            yield (ROW.format(i % 1_000_000) * 20).encode()
            i += 1
            time.sleep(0.002)

    feeder = feed_fifo(fifo, rows())
    try:
        time.sleep(1.0)
        assert p.poll() is None, p.stderr.read()
        p.send_signal(sig)
        err = p.communicate(timeout=20)[1]
    finally:
        stop.set()
        feeder.join()
    assert p.returncode == code, err
    assert err.strip() == f"quatkit: {word}; no output written"
    assert sorted(os.listdir(tmp_path)) == ["in.tum", "out.csv"] and out.read_text() == "previous\n"


def test_input_truncated_mid_line_names_the_line(tmp_path):
    src = tmp_path / "in.tum"
    src.write_text("".join(ROW.format(i) for i in range(100)) + "1305031102.5 0.1 -0.2")
    r = quatkit("convert", src, "--from", "tum", "--to", "euroc", "-o", tmp_path / "o.csv")
    assert r.returncode == 2
    one_line_error(r, "in.tum:101:", "expected 8 fields, found 3")
    assert not (tmp_path / "o.csv").exists()


def test_input_unlinked_while_open_is_still_read(tmp_path):
    # POSIX keeps an open file readable after its name is removed: the conversion completes.
    src = tmp_path / "in.tum"
    write_tum(src, 1000)
    it = qio.iter_chunks(str(src), "tum", block_bytes=4096)
    first = next(it)
    os.unlink(src)
    assert len(first) + sum(len(c) for c in it) == 1000


def test_a_one_gigabyte_line_is_refused_in_bounded_memory(tmp_path):
    fifo = tmp_path / "huge.tum"
    os.mkfifo(fifo)

    # 1 GB of digits with no line end, streamed: nothing this big is ever on disk
    feeder = feed_fifo(fifo, (b"9" * (1 << 20) for _ in range(1024)))
    t0 = time.perf_counter()
    # The child's own peak (VmHWM): ru_maxrss survives exec, so it would report the size of the
    # forking pytest process, which grows over the suite.
    cmd = [
        sys.executable,
        "-c",
        "import sys\nfrom quatkit.cli import main\nrc = main(sys.argv[1:])\n"
        "hwm = next(x for x in open('/proc/self/status') if x.startswith('VmHWM:')).split()[1]\n"
        "print(hwm, file=sys.stderr)\nsys.exit(rc)",
        "convert",
        str(fifo),
        "--from",
        "tum",
        "--to",
        "euroc",
        "-q",
        "-o",
        str(tmp_path / "o.csv"),
    ]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=60)
    feeder.join()
    err, rss_kb = r.stderr.strip().rsplit("\n", 1)
    assert r.returncode == 2
    assert err == f"quatkit: {fifo}:1: the line is longer than 8388608 bytes (the block size): " + (
        "is this a text log?"
    )
    assert int(rss_kb) < 200_000 and time.perf_counter() - t0 < 30
    assert not (tmp_path / "o.csv").exists()
