"""Bags written by rosbags (ROS 1, ROS 2 sqlite3, ROS 2 MCAP, plain MCAP) read by quatkit.io and
the CLI, compared with rosbags' own deserialisation."""

import os

import numpy as np
import pytest

pytest.importorskip("rosbags")

from bagmaker import (  # noqa: E402
    STORAGES,
    TYPES,
    Msgs,
    bag_path,
    orientation,
    random_log,
    reference,
    typestore,
    write_bag,
)

import quatkit.io as qio  # noqa: E402
from quatkit.cli import main  # noqa: E402

EPS = np.finfo(float).eps
N = 40


def _angle(a, b):
    """Rotation angle between rows of w x y z quaternions (q and -q the same)."""
    d = np.abs(np.sum(a * b, axis=1)) / (np.linalg.norm(a, axis=1) * np.linalg.norm(b, axis=1))
    return 2 * np.arccos(np.minimum(d, 1.0))


def _typed_bag(tmp_path, storage, typ, imu_cov0=0.01):
    t, q, p = random_log(N, hash(typ) % 1000)
    ms = Msgs(typestore(storage))
    bag_t = t + 12345  # receive time, after the stamp
    msgs = [
        (int(b), ms.make(typ, int(ti), qi, pi, imu_cov0=imu_cov0))
        for b, ti, qi, pi in zip(bag_t, t, q, p)
    ]
    other = [
        (int(b) + 1, ms.make("geometry_msgs/msg/QuaternionStamped", int(b), qi, pi))
        for b, qi, pi in zip(bag_t[:3], q, p)
    ]
    path = bag_path(tmp_path, storage)
    write_bag(
        path,
        storage,
        [("/data", typ, msgs), ("/other", "geometry_msgs/msg/QuaternionStamped", other)],
    )
    return path


@pytest.mark.parametrize("storage", STORAGES)
@pytest.mark.parametrize("typ", TYPES)
def test_every_type_matches_rosbags(tmp_path, storage, typ):
    path = _typed_bag(tmp_path, storage, typ)
    stamps, times, msgs = reference(path, "/data")
    want = np.array([orientation(m) for m in msgs])
    log = qio.read_rosbag(path, topic="/data")
    assert len(log) == len(msgs) == N
    assert np.array_equal(log.t, stamps)
    assert (_angle(log.q, want) <= 2 * EPS).all()
    assert np.array_equal(log.q, want)  # decoded bit for bit
    if "Quaternion" in typ or "Imu" in typ:
        assert log.p is None
    else:
        assert log.p.shape == (N, 3)
    bag = qio.read_rosbag(path, topic="/data", stamp="bag")
    assert np.array_equal(bag.t, times)
    if storage == "mcap":  # the plain .mcap file inside the ROS 2 bag folder
        (mcap,) = [f for f in os.listdir(path) if f.endswith(".mcap")]
        assert np.array_equal(qio.read_rosbag(path / mcap, topic="/data").q, want)


@pytest.mark.parametrize("compression", ["BZ2", "LZ4"])
def test_compressed_ros1_chunks(tmp_path, compression):
    t, q, p = random_log(N, 11)
    ms = Msgs(typestore("ros1"))
    typ = "geometry_msgs/msg/PoseStamped"
    msgs = [(int(ti), ms.make(typ, int(ti), qi, pi)) for ti, qi, pi in zip(t, q, p)]
    path = write_bag(bag_path(tmp_path, "ros1"), "ros1", [("/p", typ, msgs)], compression)
    log = qio.read_rosbag(path)
    assert np.array_equal(log.t, t) and np.array_equal(log.q, q) and np.array_equal(log.p, p)


def test_imu_without_orientation_is_invalid(tmp_path):
    path = _typed_bag(tmp_path, "ros1", "sensor_msgs/msg/Imu", imu_cov0=-1.0)
    assert np.isnan(qio.read_rosbag(path, topic="/data").q).all()
    out = tmp_path / "imu.tum"
    assert (
        main(["convert", str(path), "--topic", "/data", "--to", "tum", "-o", str(out), "-q"]) == 2
    )
    assert not out.exists()


def test_topics_listing_and_info(tmp_path, capsys):
    path = _typed_bag(tmp_path, "sqlite3", "nav_msgs/msg/Odometry")
    tops = {r["topic"]: r for r in qio.topics(path)}
    assert tops["/data"]["type"] == "nav_msgs/Odometry" and tops["/data"]["count"] == N
    assert tops["/other"]["count"] == 3
    assert main(["info", str(path), "--topic", "/data"]) == 0
    out = capsys.readouterr().out
    assert "/other" in out and "nav_msgs/Odometry" in out and f"rows{' ' * 1}" in out
    assert f"{N}" in out


def test_unknown_topic_lists_the_topics(tmp_path):
    path = _typed_bag(tmp_path, "mcap", "geometry_msgs/msg/PoseStamped")
    with pytest.raises(qio.LogFormatError) as e:
        qio.read_rosbag(path, topic="/nope")
    msg = str(e.value)
    assert str(path) in msg and "/nope" in msg
    assert "/data (geometry_msgs/PoseStamped)" in msg and "/other" in msg


@pytest.mark.parametrize("storage", STORAGES)
def test_truncated_bag_is_an_error_and_nothing_is_written(tmp_path, storage):
    path = _typed_bag(tmp_path, storage, "geometry_msgs/msg/PoseStamped")
    files = (
        [path]
        if storage == "ros1"
        else [path / f for f in os.listdir(path) if not f.endswith(".yaml")]
    )
    for f in files:
        data = f.read_bytes()
        f.write_bytes(data[: len(data) * 2 // 3])
    with pytest.raises(qio.LogFormatError) as e:
        qio.read_rosbag(path, topic="/data")
    assert str(files[0]) in str(e.value)
    out = tmp_path / "out.tum"
    assert (
        main(["convert", str(path), "--topic", "/data", "--to", "tum", "-o", str(out), "-q"]) == 2
    )
    assert not out.exists()


def test_corrupt_ros1_record(tmp_path):
    path = _typed_bag(tmp_path, "ros1", "geometry_msgs/msg/PoseStamped")
    data = bytearray(path.read_bytes())
    data[13:17] = (10**9).to_bytes(4, "little")  # the first record's header length
    path.write_bytes(bytes(data))
    with pytest.raises(qio.LogFormatError, match="truncated record header at byte 13"):
        qio.read_rosbag(path, topic="/data")


@pytest.mark.parametrize("storage", STORAGES)
def test_to_rosbag_round_trips(tmp_path, storage):
    t, q, p = random_log(N, 7)
    src = tmp_path / "in.csv"
    qio.write(str(src), "euroc", qio.Log(t=t, q=q, p=p))
    out = tmp_path / ("out.bag" if storage == "ros1" else "out")
    argv = ["convert", str(src), "--from", "euroc", "--to", "rosbag", "-o", str(out), "-q"]
    if storage != "ros1":
        argv += ["--bag-storage", storage]
    assert main(argv) == 0
    stamps, times, msgs = reference(out, "/pose")
    assert np.array_equal(stamps, t) and np.array_equal(times, t)
    assert np.array_equal(np.array([orientation(m) for m in msgs]), q)
    back = qio.read_rosbag(out)
    assert np.array_equal(back.t, t) and np.array_equal(back.q, q) and np.array_equal(back.p, p)
    again = tmp_path / "again.csv"
    assert main(["convert", str(out), "--to", "euroc", "-o", str(again), "-q"]) == 0
    assert again.read_bytes() == src.read_bytes()
    leftovers = [f for f in os.listdir(tmp_path) if f.startswith(".quatkit")]
    assert leftovers == []


@pytest.mark.parametrize("storage", STORAGES)
def test_to_rosbag_takes_the_topic_and_frame_id(tmp_path, storage):
    t, q, p = random_log(50, 8)
    src = tmp_path / "in.csv"
    qio.write(str(src), "euroc", qio.Log(t=t, q=q, p=p))
    out = tmp_path / ("out.bag" if storage == "ros1" else "out")
    argv = ["convert", str(src), "--from", "euroc", "--to", "rosbag", "-o", str(out), "-q"]
    argv += ["--out-topic", "/vicon/body", "--frame-id", "odom"]
    if storage != "ros1":
        argv += ["--bag-storage", storage]
    assert main(argv) == 0
    assert [x["topic"] for x in qio.topics(out)] == ["/vicon/body"]
    stamps, _, msgs = reference(out, "/vicon/body")
    assert np.array_equal(stamps, t) and {m.header.frame_id for m in msgs} == {"odom"}


@pytest.mark.parametrize("storage", STORAGES)
def test_a_topic_longer_than_a_block_streams_as_its_text_log_converts(tmp_path, storage):
    # More messages than one streamed block (64 Ki), with a repeated stamp across the first
    # block's end: the duplicate policy sees the rows as one stream, as for a text log.
    t, q, p = random_log(70_000, 9)
    t[65_536] = t[65_535]
    log = qio.Log(t=t, q=q, p=p)
    bag = bag_path(tmp_path, storage)
    qio.write_rosbag(bag, log, storage=None if storage == "ros1" else storage)
    tum = tmp_path / "in.tum"
    qio.write(str(tum), "tum", log)
    a, b = tmp_path / "a.tum", tmp_path / "b.tum"
    common = ["--to", "tum", "--duplicates", "mean", "-q"]
    assert main(["convert", str(bag), "--from", "rosbag", *common, "-o", str(a)]) == 0
    assert main(["convert", str(tum), "--from", "tum", *common, "-o", str(b)]) == 0
    assert a.read_bytes() == b.read_bytes()
    assert len(a.read_text().splitlines()) == 1 + 70_000 - 1  # the header; a duplicate merged


def test_other_types_through_rosbags(tmp_path):
    ms = Msgs(typestore("ros1"))
    T = ms.T
    t, q, _ = random_log(5, 3)
    msgs = [
        (int(ti), T["geometry_msgs/msg/Quaternion"](x=qi[1], y=qi[2], z=qi[3], w=qi[0]))
        for ti, qi in zip(t, q)
    ]
    path = bag_path(tmp_path, "ros1")
    write_bag(path, "ros1", [("/q", "geometry_msgs/msg/Quaternion", msgs)])
    log = qio.read_rosbag(path, topic="/q")
    assert np.array_equal(log.t, t) and np.array_equal(log.q, q)


def test_without_rosbags_the_error_names_the_extra(tmp_path, monkeypatch):
    import sys

    path = _typed_bag(tmp_path, "ros1", "geometry_msgs/msg/PoseStamped")
    for name in [m for m in sys.modules if m == "rosbags" or m.startswith("rosbags.")]:
        monkeypatch.setitem(sys.modules, name, None)
    monkeypatch.setitem(sys.modules, "rosbags", None)
    t, q, p = random_log(3, 1)
    with pytest.raises(ImportError, match=r"quatkit\[ros\]"):
        qio.write_rosbag(tmp_path / "x.bag", qio.Log(t=t, q=q, p=p))
    assert not (tmp_path / "x.bag").exists()
    assert len(qio.read_rosbag(path, topic="/data")) == N  # the decoded types need no rosbags
