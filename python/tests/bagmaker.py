"""Bags for the tests, written with rosbags' own writers (ROS 1, ROS 2 sqlite3, ROS 2 MCAP), and
rosbags' own deserialisation of them (the reference the readers are compared with)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from rosbags.highlevel import AnyReader
from rosbags.rosbag1 import Writer as Writer1
from rosbags.rosbag2 import StoragePlugin
from rosbags.rosbag2 import Writer as Writer2
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

STORAGES = ("ros1", "sqlite3", "mcap")
TYPES = (
    "geometry_msgs/msg/PoseStamped",
    "geometry_msgs/msg/PoseWithCovarianceStamped",
    "geometry_msgs/msg/TransformStamped",
    "geometry_msgs/msg/QuaternionStamped",
    "nav_msgs/msg/Odometry",
    "sensor_msgs/msg/Imu",
)
T0 = 1_700_000_000


def typestore(storage):
    ts = get_typestore(Stores.ROS1_NOETIC if storage == "ros1" else Stores.ROS2_HUMBLE)
    if "tf2_msgs/msg/TFMessage" not in ts.types:
        text = "geometry_msgs/TransformStamped[] transforms"
        ts.register(get_types_from_msg(text, "tf2_msgs/msg/TFMessage"))
    return ts


class Msgs:
    """Builds messages of one typestore."""

    def __init__(self, ts):
        self.ts = ts
        self.T = ts.types

    def header(self, t_ns, frame):
        H = self.T["std_msgs/msg/Header"]
        stamp = self.T["builtin_interfaces/msg/Time"](
            sec=int(t_ns // 1_000_000_000), nanosec=int(t_ns % 1_000_000_000)
        )
        if "seq" in H.__dataclass_fields__:
            return H(seq=0, stamp=stamp, frame_id=frame)
        return H(stamp=stamp, frame_id=frame)

    def vec(self, name, v):
        return self.T[name](x=float(v[0]), y=float(v[1]), z=float(v[2]))

    def quat(self, q):  # q as w x y z
        return self.T["geometry_msgs/msg/Quaternion"](
            x=float(q[1]), y=float(q[2]), z=float(q[3]), w=float(q[0])
        )

    def pose(self, q, p):
        return self.T["geometry_msgs/msg/Pose"](
            position=self.vec("geometry_msgs/msg/Point", p), orientation=self.quat(q)
        )

    def pose_cov(self, q, p):
        return self.T["geometry_msgs/msg/PoseWithCovariance"](
            pose=self.pose(q, p), covariance=np.arange(36, dtype=np.float64)
        )

    def transform(self, t, parent, child, q, p):
        Tr = self.T["geometry_msgs/msg/Transform"]
        return self.T["geometry_msgs/msg/TransformStamped"](
            header=self.header(t, parent),
            child_frame_id=child,
            transform=Tr(
                translation=self.vec("geometry_msgs/msg/Vector3", p), rotation=self.quat(q)
            ),
        )

    def make(self, typ, t, q, p, frame="map", imu_cov0=0.01):
        T = self.T
        h = self.header(t, frame)
        if typ.endswith("/PoseStamped"):
            return T[typ](header=h, pose=self.pose(q, p))
        if typ.endswith("/PoseWithCovarianceStamped"):
            return T[typ](header=h, pose=self.pose_cov(q, p))
        if typ.endswith("/TransformStamped"):
            return self.transform(t, frame, "base_link", q, p)
        if typ.endswith("/QuaternionStamped"):
            return T[typ](header=h, quaternion=self.quat(q))
        if typ.endswith("/Odometry"):
            V = "geometry_msgs/msg/Vector3"
            tw = T["geometry_msgs/msg/Twist"](linear=self.vec(V, p), angular=self.vec(V, p))
            twc = T["geometry_msgs/msg/TwistWithCovariance"](twist=tw, covariance=np.zeros(36))
            return T[typ](header=h, child_frame_id="base_link", pose=self.pose_cov(q, p), twist=twc)
        if typ.endswith("/Imu"):
            V = "geometry_msgs/msg/Vector3"
            cov = np.full(9, 0.5)
            cov[0] = imu_cov0
            return T[typ](
                header=h,
                orientation=self.quat(q),
                orientation_covariance=cov,
                angular_velocity=self.vec(V, p),
                angular_velocity_covariance=np.zeros(9),
                linear_acceleration=self.vec(V, p),
                linear_acceleration_covariance=np.zeros(9),
            )
        raise ValueError(typ)


def random_log(n, seed):
    rng = np.random.default_rng(seed)
    t = (T0 + np.arange(n)) * 1_000_000_000 + rng.integers(0, 1_000_000_000, n)
    q = rng.normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    p = rng.normal(size=(n, 3)) * 10
    return t.astype(np.int64), q, p


def bag_path(tmp, storage, name="bag"):
    return Path(tmp) / (f"{name}.bag" if storage == "ros1" else name)


def write_bag(path, storage, topics, compression=None):
    """``topics``: ``[(topic, msgtype, [(bag_time_ns, msg), ...])]``; ``compression`` (ROS 1):
    None, ``"BZ2"`` or ``"LZ4"``."""
    ts = typestore(storage)
    if storage == "ros1":
        w = Writer1(path)
        if compression:
            w.set_compression(Writer1.CompressionFormat[compression])
        ser = ts.serialize_ros1
    else:
        plugin = StoragePlugin.MCAP if storage == "mcap" else StoragePlugin.SQLITE3
        w = Writer2(path, version=9, storage_plugin=plugin)
        ser = ts.serialize_cdr
    with w:
        conns = [
            (w.add_connection(topic, typ, typestore=ts), typ, msgs) for topic, typ, msgs in topics
        ]
        rows = sorted(
            ((bt, k, i) for k, (_, _, msgs) in enumerate(conns) for i, (bt, _) in enumerate(msgs)),
        )
        for bt, k, i in rows:
            conn, typ, msgs = conns[k]
            w.write(conn, bt, ser(msgs[i][1], typ))
    return path


def reference(path, topic):
    """rosbags' own reading of ``topic``: (header stamps, bag times, messages)."""
    stamps, times, msgs = [], [], []
    with AnyReader([Path(path)], default_typestore=get_typestore(Stores.ROS2_HUMBLE)) as r:
        conns = [c for c in r.connections if c.topic == topic]
        for c, bt, raw in r.messages(connections=conns):
            m = r.deserialize(raw, c.msgtype)
            msgs.append(m)
            times.append(bt)
            h = m.header
            stamps.append(h.stamp.sec * 1_000_000_000 + h.stamp.nanosec)
    return np.array(stamps, np.int64), np.array(times, np.int64), msgs


def orientation(m):
    """The orientation of a deserialised message, w x y z."""
    for path in (
        ("pose", "pose", "orientation"),
        ("pose", "orientation"),
        ("transform", "rotation"),
        ("quaternion",),
        ("orientation",),
    ):
        o = m
        try:
            for name in path:
                o = getattr(o, name)
        except AttributeError:
            continue
        if hasattr(o, "w"):
            return (o.w, o.x, o.y, o.z)
    raise ValueError(type(m))
