"""Faults on bag input through the command line: a corrupt length that claims a terabyte is a
one-line error in bounded time and memory; a bag that grows while it is converted reads as it
was when opened. The bags are built byte by byte (ROS 1 format 2.0, MCAP)."""

import os
import struct
import subprocess
import sys
import time

import numpy as np

import quatkit.io as qio
from quatkit.io.bags import read_rosbag

T0 = 1_700_000_000
TERA = 10**12
MCAP_MAGIC = b"\x89MCAP0\r\n"


def quatkit(*argv):
    return subprocess.run(
        [sys.executable, "-m", "quatkit", *map(str, argv), "-q"], capture_output=True, text=True
    )


def one_line_error(r, *fragments):
    lines = r.stderr.strip().splitlines()
    assert r.returncode == 2, r.stderr
    assert len(lines) == 1 and lines[0].startswith("quatkit: "), r.stderr
    for f in fragments:
        assert f in lines[0], r.stderr


def fields(**kv):
    """ROS 1 ``len u32, name=value`` fields."""
    out = b""
    for k, v in kv.items():
        f = k.encode() + b"=" + v
        out += struct.pack("<I", len(f)) + f
    return out


def record(header, data):
    return struct.pack("<I", len(header)) + header + struct.pack("<I", len(data)) + data


def ros1_chunk(first, n):
    """A plain chunk: connection 0 (``/pose``, PoseStamped) and messages ``first..first+n``,
    each stamped ``T0 + k`` s with the rotation ``[w x y z] = [1, 0, 0, 0]``."""
    conn = struct.pack("<I", 0)
    b = record(
        fields(op=b"\x07", conn=conn, topic=b"/pose"),
        fields(topic=b"/pose", type=b"geometry_msgs/PoseStamped"),
    )
    for k in range(first, first + n):
        time_ = struct.pack("<II", T0 + k, 0)
        msg = struct.pack("<III", 0, T0 + k, 0) + struct.pack("<I", 3) + b"map"
        msg += struct.pack("<7d", k, 0, 0, 0, 0, 0, 1)
        b += record(fields(op=b"\x02", conn=conn, time=time_), msg)
    return record(fields(op=b"\x05", compression=b"none", size=struct.pack("<I", len(b))), b)


def mcap_record(op, body):
    return bytes([op]) + struct.pack("<Q", len(body)) + body


def mcap_string(s):
    return struct.pack("<I", len(s)) + s.encode()


def test_a_length_claiming_a_terabyte_is_one_line_fast(tmp_path):
    # ROS 1: a chunk record whose data length claims 4 GiB (its field is a u32) past the end.
    chunk = bytearray(ros1_chunk(0, 3))
    hlen = struct.unpack_from("<I", chunk)[0]
    struct.pack_into("<I", chunk, 4 + hlen, 2**32 - 1)
    bag = tmp_path / "a.bag"
    bag.write_bytes(b"#ROSBAG V2.0\n" + chunk)
    # MCAP: a message record claiming 1e12 bytes after the header.
    mcap = tmp_path / "a.mcap"
    header = mcap_record(0x01, mcap_string("") + mcap_string("t"))
    huge = bytes([0x05]) + struct.pack("<Q", TERA) + bytes(64)
    mcap.write_bytes(MCAP_MAGIC + header + huge)
    for path, fragment in [
        (bag, "truncated record (the bag ends inside it) at byte 13"),
        (mcap, f"corrupt MCAP: record with opcode 05 length exceeds limit: `{TERA}`"),
    ]:
        out = tmp_path / "out.tum"
        start = time.monotonic()
        r = quatkit("convert", path, "--topic", "/pose", "--to", "tum", "-o", out)
        assert time.monotonic() - start < 10
        one_line_error(r, str(path), fragment)
        assert not out.exists()


def test_a_bag_growing_while_converted_reads_as_opened(tmp_path):
    per_chunk = 2000
    bag = tmp_path / "grow.bag"
    bag.write_bytes(
        b"#ROSBAG V2.0\n" + b"".join(ros1_chunk(k * per_chunk, per_chunk) for k in range(100))
    )
    out = tmp_path / "out.tum"
    conv = subprocess.Popen(
        [sys.executable, "-m", "quatkit", "convert", str(bag), "--topic", "/pose"]
        + ["--to", "tum", "-o", str(out), "-q"],
        stderr=subprocess.PIPE,
        text=True,
    )
    # Another process appends whole chunks, one write each, until the conversion has ended.
    appender = subprocess.Popen(
        [sys.executable, "-c", APPEND, str(bag), str(per_chunk)], stdin=subprocess.PIPE
    )
    _, err = conv.communicate(timeout=120)
    appender.communicate(b"stop", timeout=60)
    grown = read_rosbag(bag, "/pose")
    assert len(grown.t) > 100 * per_chunk  # the file did grow
    if conv.returncode != 0:
        # Opened while a chunk was half written: the cut record is named; nothing written.
        assert conv.returncode == 2 and "truncated record" in err and err.count("\n") == 1, err
        assert not out.exists()
        return
    got = qio.read(str(out), "tum")
    n = len(got.t)
    # What was there at open: whole chunks, the rows exactly those of the file's start.
    assert n % per_chunk == 0 and 100 * per_chunk <= n < len(grown.t)
    np.testing.assert_array_equal(got.t, grown.t[:n])
    np.testing.assert_array_equal(got.p[:, 0], np.arange(n, dtype=float))


APPEND = f"""
import os, struct, sys, threading
sys.path.insert(0, {os.path.dirname(__file__)!r})
from test_bag_faults import ros1_chunk
path, per = sys.argv[1], int(sys.argv[2])
stop = threading.Event()
threading.Thread(target=lambda: (sys.stdin.read(), stop.set()), daemon=True).start()
k = 100
with open(path, "ab", buffering=0) as f:
    while not stop.wait(0.01):
        f.write(ros1_chunk(k * per, per))
        k += 1
"""
