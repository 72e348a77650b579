"""Foxglove MCAP: PoseInFrame and FrameTransform written, read back by the mcap reader with the
schema's own decoder, and by quatkit; the CLI's --to mcap / --from mcap."""

import numpy as np
import pytest

pytest.importorskip("mcap")
pytest.importorskip("foxglove_schemas_protobuf")
from mcap.reader import make_reader  # noqa: E402
from mcap_protobuf.decoder import DecoderFactory  # noqa: E402

import quatkit.io as qio  # noqa: E402
from quatkit.cli import main  # noqa: E402


def _log(n=40, seed=2):
    rng = np.random.default_rng(seed)
    t = 1_700_000_000_000_000_001 + np.cumsum(rng.integers(1, 10**8, n))
    q = rng.normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    return qio.Log(t=t.astype(np.int64), q=q, p=rng.normal(size=(n, 3)) * 100)


def _decoded(path):
    """(schema name, encodings, rows) as the mcap reader and the protobuf decoder give them."""
    with open(path, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        rows, kinds = [], set()
        for schema, channel, message, m in reader.iter_decoded_messages():
            kinds.add((schema.name, schema.encoding, channel.message_encoding, channel.topic))
            pose = (m.translation, m.rotation) if hasattr(m, "translation") else None
            pos, rot = pose or (m.pose.position, m.pose.orientation)
            stamp = m.timestamp.seconds * 10**9 + m.timestamp.nanos
            assert message.log_time == stamp
            rows.append((stamp, rot.w, rot.x, rot.y, rot.z, pos.x, pos.y, pos.z, m))
    return kinds, rows


@pytest.mark.parametrize("as_tf", [False, True])
def test_written_poses_decode_with_the_schema(tmp_path, as_tf):
    log = _log()
    path = tmp_path / "p.mcap"
    assert qio.write_foxglove(path, log, as_tf=as_tf, frame_id="map", child_frame_id="imu") == 40
    kinds, rows = _decoded(path)
    name = "foxglove.FrameTransform" if as_tf else "foxglove.PoseInFrame"
    assert kinds == {(name, "protobuf", "protobuf", "/pose")}
    t = np.array([r[0] for r in rows], np.int64)
    v = np.array([r[1:8] for r in rows])
    assert np.array_equal(t, log.t)
    assert np.array_equal(v[:, :4], log.q) and np.array_equal(v[:, 4:], log.p)
    m = rows[0][-1]
    if as_tf:
        assert (m.parent_frame_id, m.child_frame_id) == ("map", "imu")
    else:
        assert m.frame_id == "map"
    back = qio.read_foxglove(path)
    assert np.array_equal(back.t, log.t) and np.array_equal(back.q, log.q)
    assert np.array_equal(back.p, log.p) and back.meta["frame_id"] == "map"


def test_cli_round_trip(tmp_path):
    log = _log()
    src, mc, again = tmp_path / "a.csv", tmp_path / "a.mcap", tmp_path / "b.csv"
    qio.write(str(src), "euroc", log)
    assert main(["convert", str(src), "--from", "euroc", "--to", "mcap", "-o", str(mc), "-q"]) == 0
    _, rows = _decoded(mc)
    assert np.array_equal(np.array([r[1:5] for r in rows]), log.q)
    argv = ["convert", str(mc), "--from", "mcap", "--to", "euroc", "-o", str(again), "-q"]
    assert main(argv) == 0
    assert again.read_text() == src.read_text()
    tf = tmp_path / "tf.mcap"
    argv = ["convert", str(src), "--from", "euroc", "--to", "mcap", "--as-tf"]
    assert main(argv + ["--frame-ids", "odom:base_link", "-o", str(tf), "-q"]) == 0
    kinds, rows = _decoded(tf)
    assert {k[0] for k in kinds} == {"foxglove.FrameTransform"}
    assert rows[0][-1].child_frame_id == "base_link"


def test_errors_are_one_line(tmp_path, capsys):
    log = _log()
    with pytest.raises(ValueError, match="negative stamp"):
        qio.write_foxglove(tmp_path / "n.mcap", qio.Log(t=-log.t, q=log.q))
    assert not list(tmp_path.iterdir())  # nothing left behind
    path = tmp_path / "two.mcap"
    qio.write_foxglove(path, log)
    with pytest.raises(qio.LogFormatError, match="no topic '/other'"):
        qio.read_foxglove(path, "/other")
    junk = tmp_path / "junk.mcap"
    junk.write_bytes(b"not an mcap file at all")
    with pytest.raises(qio.LogFormatError, match="junk.mcap: not a readable MCAP file"):
        qio.read_foxglove(junk)
    src = tmp_path / "a.csv"
    qio.write(str(src), "euroc", log)
    argv = ["convert", str(src), "--from", "euroc", "--to", "mcap", "--frame-ids", "x"]
    assert main(argv + ["-o", str(tmp_path / "o.mcap")]) == 2
    assert "--frame-ids takes PARENT:CHILD" in capsys.readouterr().err


def test_fleet_writes_one_mcap_per_input(tmp_path):
    logs = [_log(seed=s) for s in (5, 6)]
    for k, log in enumerate(logs):
        qio.write(str(tmp_path / f"{k}.csv"), "euroc", log)
    ins = [str(tmp_path / f"{k}.csv") for k in range(2)]
    out = tmp_path / "out"
    argv = ["convert", *ins, "--from", "euroc", "--to", "mcap", "--out-dir", str(out), "-q"]
    assert main(argv) == 0
    for k, log in enumerate(logs):
        assert np.array_equal(qio.read_foxglove(out / f"{k}.mcap").q, log.q)
