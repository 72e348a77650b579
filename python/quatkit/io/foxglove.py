"""Orientation logs as MCAP files of Foxglove's schemas, which Foxglove shows in its 3D panel
with no set-up (``quatkit[foxglove]``: the ``mcap`` writer and reader, and Foxglove's published
protobuf schemas, ``foxglove-schemas-protobuf``).

One message per row, protobuf-encoded, its schema the ``FileDescriptorSet`` of Foxglove's
package (so any MCAP reader decodes it): ``foxglove.PoseInFrame`` (``timestamp``, ``frame_id``,
``pose.position``, ``pose.orientation`` x y z w), or with ``as_tf`` ``foxglove.FrameTransform``
(``parent_frame_id``, ``child_frame_id``, ``translation``, ``rotation``): the pose of the body
in the parent frame, Hamilton, body->world as quatkit's logs are. The message's log and publish
times are the row's int64 ns stamp (MCAP's times are unsigned: a negative stamp is an error).

Why Python here: the messages are protobuf, and Foxglove's schema package and the ``mcap``
writer are what Foxglove itself publishes for Python; a log of 1e6 rows takes about 10 s.

>>> import os, tempfile, quatkit.io as qio
>>> log = qio.read(qio.sample_path(), "tum")
>>> path = os.path.join(tempfile.mkdtemp(), "poses.mcap")
>>> qio.write_foxglove(path, log)
2000
>>> back = qio.read_foxglove(path)
>>> bool((back.t == log.t).all() and (back.q == log.q).all())
True
"""

from __future__ import annotations

import os
from typing import Optional

import numpy as np

from .._files import put_in_place
from .log import Log, LogFormatError

POSE = "foxglove.PoseInFrame"
TF = "foxglove.FrameTransform"


def _need():
    try:
        import foxglove_schemas_protobuf  # noqa: F401
        import mcap  # noqa: F401
        import mcap_protobuf  # noqa: F401
    except ImportError:
        raise ImportError(
            "Foxglove MCAP needs mcap and Foxglove's schemas: pip install 'quatkit[foxglove]'"
        ) from None


def _rotation(log: Log) -> np.ndarray:
    if log.q is not None:
        return np.asarray(log.q, np.float64).reshape(-1, 4)
    if log.R is not None:
        import quatkit as qk

        return qk.from_matrix(np.asarray(log.R, np.float64).reshape(-1, 3, 3))
    raise ValueError("the log has no rotation (neither q nor R)")


def write_foxglove(
    path,
    log: Log,
    *,
    topic: str = "/pose",
    frame_id: str = "world",
    child_frame_id: str = "body",
    as_tf: bool = False,
) -> int:
    """Writes ``log`` as an MCAP file of ``foxglove.PoseInFrame`` messages on ``topic`` (or of
    ``foxglove.FrameTransform`` ``frame_id`` <- ``child_frame_id`` with ``as_tf``), atomically;
    returns the messages written. Rows without positions get the origin."""
    _need()
    from foxglove_schemas_protobuf.FrameTransform_pb2 import FrameTransform
    from foxglove_schemas_protobuf.PoseInFrame_pb2 import PoseInFrame
    from google.protobuf.timestamp_pb2 import Timestamp
    from mcap_protobuf.writer import Writer

    t = np.ascontiguousarray(log.t, np.int64)
    if len(t) and t.min() < 0:
        raise ValueError(f"MCAP times are unsigned; the log has a negative stamp ({t.min()} ns)")
    q = _rotation(log)
    p = np.zeros((len(t), 3)) if log.p is None else np.asarray(log.p, np.float64).reshape(-1, 3)
    path = os.fspath(path)
    tmp = f"{path}.quatkit-tmp"
    try:
        with open(tmp, "wb") as f:
            w = Writer(f)
            for ns, (qw, qx, qy, qz), (px, py, pz) in zip(t.tolist(), q.tolist(), p.tolist()):
                stamp = Timestamp(seconds=ns // 10**9, nanos=ns % 10**9)
                if as_tf:
                    msg = FrameTransform(timestamp=stamp, parent_frame_id=frame_id)
                    msg.child_frame_id = child_frame_id
                    pos, rot = msg.translation, msg.rotation
                else:
                    msg = PoseInFrame(timestamp=stamp, frame_id=frame_id)
                    pos, rot = msg.pose.position, msg.pose.orientation
                pos.x, pos.y, pos.z = px, py, pz
                rot.x, rot.y, rot.z, rot.w = qx, qy, qz, qw
                w.write_message(topic, msg, log_time=ns, publish_time=ns)
            w.finish()
        put_in_place(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)
    return len(t)


def read_foxglove(path, topic: Optional[str] = None) -> Log:
    """The ``foxglove.PoseInFrame`` or ``foxglove.FrameTransform`` messages of an MCAP file as a
    Log (t int64 ns from each message's timestamp, q w x y z, p), ``meta`` naming the first
    message's ``frame_id`` (and ``child_frame_id``). ``topic``: the one to read, needed when
    the file has several of these schemas."""
    _need()
    from mcap.exceptions import McapError
    from mcap.reader import make_reader
    from mcap_protobuf.decoder import DecoderFactory

    path = os.fspath(path)
    if not os.path.isfile(path):
        raise FileNotFoundError(f"{path}: no such file")
    rows, ids = [], None
    try:
        with open(path, "rb") as f:
            reader = make_reader(f, decoder_factories=[DecoderFactory()])
            summary = reader.get_summary()
            channels = summary.channels.values() if summary else []
            schemas = summary.schemas if summary else {}
            ours = {
                c.topic: schemas[c.schema_id].name
                for c in channels
                if c.schema_id in schemas and schemas[c.schema_id].name in (POSE, TF)
            }
            if topic is None:
                if len(ours) != 1:
                    names = ", ".join(sorted(ours)) or "none"
                    raise LogFormatError(
                        f"{path}: give the topic (--topic): topics of {POSE} or {TF}: {names}"
                    )
                topic = next(iter(ours))
            elif topic not in ours:
                raise LogFormatError(f"{path}: no topic {topic!r} of {POSE} or {TF}")
            tf = ours[topic] == TF
            for _, _, _, m in reader.iter_decoded_messages(topics=[topic], log_time_order=False):
                ts = m.timestamp.seconds * 10**9 + m.timestamp.nanos
                if tf:
                    pos, rot = m.translation, m.rotation
                    ids = ids or {"frame_id": m.parent_frame_id, "child_frame_id": m.child_frame_id}
                else:
                    pos, rot = m.pose.position, m.pose.orientation
                    ids = ids or {"frame_id": m.frame_id}
                rows.append((ts, rot.w, rot.x, rot.y, rot.z, pos.x, pos.y, pos.z))
    except McapError as e:
        raise LogFormatError(f"{path}: not a readable MCAP file ({e})") from None
    a = np.array(rows, dtype=object).reshape(-1, 8)
    t = np.array(a[:, 0].tolist(), np.int64)
    v = np.array(a[:, 1:].tolist(), np.float64).reshape(-1, 7)
    meta = dict(
        {"convention": "hamilton", "direction": "body->world", "frames": None}, **(ids or {})
    )
    return Log(t=t, q=np.ascontiguousarray(v[:, :4]), p=np.ascontiguousarray(v[:, 4:]), meta=meta)
