"""ROS bags: ROS 1 ``.bag``, ROS 2 bag folders (``.db3`` or ``.mcap``) and plain ``.mcap`` files.

Reading decodes the orientation types in Rust, in one pass over the raw records, with no ROS
install and no per-message Python code: geometry_msgs PoseStamped, PoseWithCovarianceStamped,
TransformStamped, QuaternionStamped, nav_msgs Odometry, sensor_msgs Imu (its orientation; NaN
where ``orientation_covariance[0] == -1``, "no estimate") and tf2_msgs TFMessage through the tf
tree. Another type is read through ``rosbags`` (the optional ``quatkit[ros]``), message by
message, from the first ``orientation``/``rotation``/``quaternion`` field it has.

Writing (``write_rosbag``) stores PoseStamped messages: a ROS 1 bag when the path ends in
``.bag``, else a ROS 2 bag folder in MCAP (the default) or sqlite3. The messages are serialised
in bulk with numpy (their layout is fixed) and handed to rosbags' writers; the bag is written
beside its destination and renamed into place, so a failure leaves nothing half-written.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from typing import List, Optional

import numpy as np

from .. import _quatkit as _rs
from .._files import is_device
from .log import Log, LogFormatError

STORAGES = ("mcap", "sqlite3")
_NEED_ROS = "this needs rosbags: pip install 'quatkit[ros]'"


def _rosbags():
    try:
        import rosbags.highlevel  # noqa: F401
        import rosbags.typesys  # noqa: F401
    except ImportError:
        raise ImportError(_NEED_ROS) from None
    import rosbags

    return rosbags


def topics(path) -> List[dict]:
    """The topics of a bag: ``[{topic, type, count, first, last, decoded}]`` (bag time, ns)."""
    return _rs.io_bag_topics(os.fspath(path))


def _fallback(path, topic, stamp) -> Log:
    """One topic of a type quat-io does not decode, through rosbags' deserialiser."""
    _rosbags()
    from pathlib import Path

    from rosbags.highlevel import AnyReader
    from rosbags.typesys import Stores, get_typestore

    t, q = [], []
    with AnyReader([Path(path)], default_typestore=get_typestore(Stores.ROS2_HUMBLE)) as r:
        conns = [c for c in r.connections if c.topic == topic]
        for c, bag_t, raw in r.messages(connections=conns):
            m = r.deserialize(raw, c.msgtype)
            o = _find_quat(m)
            if o is None:
                raise LogFormatError(f"{path}: {topic} ({c.msgtype}) has no quaternion field")
            head = getattr(m, "header", None)
            if stamp == "bag" or head is None:
                t.append(bag_t)
            else:
                t.append(head.stamp.sec * 1_000_000_000 + head.stamp.nanosec)
            q.append((o.w, o.x, o.y, o.z))
    return Log(t=np.array(t, np.int64), q=np.array(q, np.float64).reshape(-1, 4), p=None)


def _find_quat(m, depth=0):
    """The first field with x, y, z, w (breadth first, a few levels deep)."""
    if all(hasattr(m, k) for k in "xyzw"):
        return m
    if depth > 3:
        return None
    for name in ("orientation", "rotation", "quaternion", "pose", "transform"):
        sub = getattr(m, name, None)
        if sub is not None:
            found = _find_quat(sub, depth + 1)
            if found is not None:
                return found
    return None


def read_rosbag(path, topic: Optional[str] = None, tf: Optional[str] = None, stamp="header") -> Log:
    """One topic of a bag, or with ``tf="PARENT:CHILD"`` one transform of its tf tree.

    Returns ``Log(t=int64 ns, q=(n, 4) w x y z, p=(n, 3) or None)``, the same arrays as the
    other readers. ``stamp``: ``"header"`` (``header.stamp``, default) or ``"bag"`` (the receive
    time). ``topic`` may be left out when the bag has one topic of a decoded type.
    """
    path = os.fspath(path)
    try:
        d = _rs.io_bag_read(path, topic, tf, stamp)
    except LogFormatError as e:
        if topic is None or tf is not None or "is not decoded here" not in str(e):
            raise
        return _fallback(path, topic, stamp)
    return Log(t=d["t"], q=d["q"], p=d.get("p"))


def _serialised(t, q, p, frame: str, cdr: bool) -> np.ndarray:
    """PoseStamped messages, (n, size) bytes: ROS 1 packed or CDR (little-endian), built in
    bulk (the layout is fixed once the frame id is)."""
    n = len(t)
    name = frame.encode()
    sec, nsec = np.divmod(np.asarray(t, np.int64), 1_000_000_000)
    if cdr:
        nlen = len(name) + 1  # CDR strings count their NUL
        head = 4 + 4 + 4 + 4 + nlen
        f0 = 4 + ((head - 4 + 7) // 8) * 8  # the first f64, aligned from the end of the header
        fields = [("enc", "<u4", 0), ("sec", "<i4", 4), ("nsec", "<u4", 8), ("len", "<u4", 12)]
        name_at = 16
    else:
        nlen = len(name)
        f0 = 16 + nlen
        fields = [("seq", "<u4", 0), ("sec", "<u4", 4), ("nsec", "<u4", 8), ("len", "<u4", 12)]
        name_at = 16
    dt = np.dtype(
        {
            "names": [f[0] for f in fields] + ["name", "pose"],
            "formats": [f[1] for f in fields] + [f"S{nlen}" if nlen else "V0", ("<f8", 7)],
            "offsets": [f[2] for f in fields] + [name_at, f0],
            "itemsize": f0 + 56,
        }
    )
    a = np.zeros(n, dt)
    if cdr:
        a["enc"] = 0x0100  # bytes 00 01 00 00: CDR little-endian
    else:
        a["seq"] = np.arange(n, dtype=np.uint32)
    lo, hi = (-(2**31), 2**31) if cdr else (0, 2**32)
    if n and (sec.min() < lo or sec.max() >= hi):
        raise ValueError("a stamp does not fit the message's seconds field")
    a["sec"] = sec
    a["nsec"] = nsec
    a["len"] = nlen
    if nlen:
        a["name"] = name
    pose = np.zeros((n, 7))
    if p is not None:
        pose[:, :3] = p
    pose[:, 3:6] = q[:, 1:4]
    pose[:, 6] = q[:, 0]
    a["pose"] = pose
    return a.view(np.uint8).reshape(n, dt.itemsize)


def write_rosbag(
    path,
    log: Log,
    topic="/pose",
    frame_id="map",
    storage: Optional[str] = None,
    compression: Optional[str] = None,
) -> int:
    """Writes ``log`` (t ns, q w x y z, p) as geometry_msgs/PoseStamped on ``topic``: a ROS 1
    bag when ``path`` ends in ``.bag`` (its chunks compressed if ``compression`` is ``"bz2"`` or
    ``"lz4"``), else a ROS 2 bag folder in ``storage`` (``"mcap"``, the default, or
    ``"sqlite3"``). Header stamps and bag times are ``log.t``, exact. Returns the messages
    written."""
    _rosbags()
    from rosbags.typesys import Stores, get_typestore

    path = os.fspath(path)
    ros1 = path.lower().endswith(".bag")
    if storage not in (None,) + STORAGES:
        raise ValueError(f"storage must be one of {', '.join(STORAGES)}, not {storage!r}")
    if ros1 and storage is not None:
        raise ValueError("a .bag path is a ROS 1 bag: give another path for a ROS 2 bag")
    if compression not in (None, "bz2", "lz4"):
        raise ValueError(f"compression must be bz2 or lz4, not {compression!r}")
    if compression and not ros1:
        raise ValueError("compression is for ROS 1 bags (a path ending in .bag)")
    if is_device(path):
        raise ValueError(f"{path} is a device or FIFO: a bag is written to a file or folder")
    t = np.ascontiguousarray(log.t, np.int64)
    q = np.ascontiguousarray(log.q, np.float64).reshape(-1, 4)
    raw = _serialised(t, q, log.p, frame_id, cdr=not ros1)
    tmp_dir = tempfile.mkdtemp(prefix=".quatkit-", dir=os.path.dirname(os.path.abspath(path)))
    tmp = os.path.join(tmp_dir, "bag.bag" if ros1 else "bag")
    try:
        if ros1:
            from rosbags.rosbag1 import Writer

            ts = get_typestore(Stores.ROS1_NOETIC)
            w = Writer(tmp)
            if compression:
                w.set_compression(Writer.CompressionFormat[compression.upper()])
        else:
            from rosbags.rosbag2 import StoragePlugin, Writer

            ts = get_typestore(Stores.ROS2_HUMBLE)
            plugin = StoragePlugin.SQLITE3 if storage == "sqlite3" else StoragePlugin.MCAP
            w = Writer(tmp, version=9, storage_plugin=plugin)
        with w:
            msgtype = "geometry_msgs/msg/PoseStamped"
            conn = w.add_connection(topic, msgtype, typestore=ts)
            for k, ti in enumerate(t.tolist()):
                w.write(conn, ti, raw[k].data)
        if os.path.isdir(path):
            shutil.rmtree(path)
        os.replace(tmp, path)
    finally:
        shutil.rmtree(tmp_dir, ignore_errors=True)
    return len(t)
