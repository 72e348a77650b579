"""Rerun recordings: written, read back with rerun's own dataframe API (stamps exact, poses to
float32), the static path and axes, error scalars; the CLI's --to rerun and quatkit view."""

import numpy as np
import pytest

rr = pytest.importorskip("rerun")
pytest.importorskip("datafusion")  # rerun's dataframe API (rerun-sdk[catalog])

import quatkit.io as qio  # noqa: E402
from quatkit.cli import main  # noqa: E402


def _log(n=300, seed=3):
    rng = np.random.default_rng(seed)
    t = 1_700_000_000_000_000_007 + np.cumsum(rng.integers(1, 10**7, n))
    q = rng.normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    return qio.Log(t=t.astype(np.int64), q=q, p=np.cumsum(rng.normal(size=(n, 3)), axis=0))


def _table(path, entity):
    with rr.server.Server(datasets={"d": [str(path)]}) as server:
        ds = server.client().get_dataset("d")
        return ds.filter_contents([entity]).reader(index="time").to_arrow_table()


def _f32(a):
    return np.asarray(a, np.float32).astype(np.float64)


def test_recording_reads_back_with_rerun(tmp_path):
    log = _log()
    err = np.linspace(0, 1e-3, len(log))
    path = tmp_path / "a.rrd"
    assert qio.write_rerun(path, log, stride=30, scalars={"angle": err}) == len(log)
    body = _table(path, "/world/body").sort_by("time")
    assert np.array_equal(body.column("time").cast("int64").to_numpy(), log.t)
    quat = body.column("/world/body:Transform3D:quaternion").combine_chunks()
    xyzw = quat.flatten().flatten().to_numpy().reshape(-1, 4)
    assert np.array_equal(xyzw, _f32(log.q[:, [1, 2, 3, 0]]))
    errors = _table(path, "/errors/angle").sort_by("time")
    values = errors.column("/errors/angle:Scalars:scalars").combine_chunks().flatten()
    assert np.allclose(values.to_numpy(), err)
    back = qio.read_rerun(path)
    assert np.array_equal(back.t, log.t) and np.array_equal(back.q, _f32(log.q))
    assert np.array_equal(back.p, _f32(log.p))


def test_static_path_and_axes(tmp_path):
    log = _log()
    path = tmp_path / "a.rrd"
    qio.write_rerun(path, log, stride=30, axis_length=0.5)
    with rr.server.Server(datasets={"d": [str(path)]}) as server:
        ds = server.client().get_dataset("d")
        schema = str(ds.schema())
        axes = ds.filter_contents(["/world/axes"]).reader(index=None).to_arrow_table()
    assert "/world/path" in schema and "/world/axes" in schema
    vectors = axes.column("/world/axes:Arrows3D:vectors").combine_chunks().flatten()
    v = vectors.flatten().to_numpy().reshape(-1, 3)
    assert len(v) == 3 * 10  # x, y, z of every 30th of 300 rows
    assert np.allclose(np.linalg.norm(v, axis=1), 0.5, atol=1e-6)


def test_cli_to_rerun_and_back(tmp_path):
    log = _log()
    src, out, again = tmp_path / "a.csv", tmp_path / "a.rrd", tmp_path / "b.csv"
    qio.write(str(src), "euroc", log)
    assert main(["convert", str(src), "--from", "euroc", "--to", "rerun", "-o", str(out)]) == 0
    assert main(["convert", str(out), "--from", "rerun", "--to", "euroc", "-o", str(again)]) == 0
    back = qio.read(str(again), "euroc")
    assert np.array_equal(back.t, log.t) and np.array_equal(back.q, _f32(log.q))


def test_view_without_a_display_writes_the_recording(tmp_path, monkeypatch, capsys):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    log = _log()
    src = tmp_path / "a.tum"
    qio.write(str(src), "tum", log)
    monkeypatch.chdir(tmp_path)
    assert main(["view", str(src), "--from", "tum"]) == 0
    assert "open it where there is one with `rerun a.rrd`" in capsys.readouterr().err
    assert np.array_equal(qio.read_rerun(tmp_path / "a.rrd").t, log.t)


def test_bad_input_is_one_line(tmp_path):
    junk = tmp_path / "junk.rrd"
    junk.write_bytes(b"not a recording")
    with pytest.raises(qio.LogFormatError, match="junk.rrd"):
        qio.read_rerun(junk)
    with pytest.raises(ValueError, match="stride must be at least 1"):
        qio.write_rerun(tmp_path / "s.rrd", _log(), stride=-1)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["junk.rrd"]
