"""``quatkit convert IN... --out-dir DIR`` on local workers: plan, manifest, failures, resume."""

import hashlib
import os

from fleet_logs import CONVERT, make_logs, manifest, single

from quatkit.cli import fleet, main


def run(*argv):
    return main(["convert", *[str(a) for a in argv]])


def test_folder_two_processes_equal_single_file_conversions(tmp_path):
    paths = make_logs(tmp_path / "in", 6)
    assert run(tmp_path / "in", *CONVERT, "--out-dir", tmp_path / "out", "--jobs", 2) == 0
    recs = {r["input"]: r for r in manifest(tmp_path / "out")}
    assert len(recs) == 6
    for p in paths:
        r = recs[p]
        out = tmp_path / "out" / (os.path.basename(p)[:-4] + ".csv")
        assert r["output"] == str(out) and r["status"] == "ok" and r["error"] is None
        data = out.read_bytes()
        assert data == single(p, tmp_path / "ref.csv")
        assert r["checksum"] == hashlib.sha256(data).hexdigest()
        assert (r["read"], r["written"], r["skipped"]) == (200, 200, 0)
        assert r["seconds"] >= 0
    assert sorted(os.listdir(tmp_path / "out")) == sorted(
        [os.path.basename(p)[:-4] + ".csv" for p in paths] + ["quatkit-manifest.jsonl"]
    )


def test_glob_recursive_and_name_pattern(tmp_path):
    make_logs(tmp_path / "in" / "a", 2)
    make_logs(tmp_path / "in" / "b", 2)  # the same names in another folder
    out = tmp_path / "out"
    # the clash is refused before anything is written ...
    assert run(tmp_path / "in", *CONVERT, "--out-dir", tmp_path / "o2", "-r", "-j", 1) == 2
    assert not (tmp_path / "o2").exists()
    # ... and {rel} keeps the folders apart
    pattern = "{rel}/{stem}_att.{ext}"
    assert run(tmp_path / "in", *CONVERT, "--out-dir", out, "-r", "--name-pattern", pattern) == 0
    assert sorted(os.listdir(out / "a")) == ["log000_att.csv", "log001_att.csv"]
    assert sorted(os.listdir(out / "b")) == ["log000_att.csv", "log001_att.csv"]
    # a quoted glob is expanded by quatkit
    g = tmp_path / "g"
    assert run(str(tmp_path / "in" / "a" / "*.tum"), *CONVERT, "--out-dir", g, "-j", 1) == 0
    assert sorted(r["output"] for r in manifest(g)) == [
        str(g / "log000.csv"),
        str(g / "log001.csv"),
    ]


def test_bad_pattern_and_options_are_errors_before_any_work(tmp_path, capsys):
    make_logs(tmp_path / "in", 2)
    for extra in (
        ["--name-pattern", "{nope}.csv"],
        ["--name-pattern", "../{stem}.csv"],
        ["-o", tmp_path / "x.csv"],
        ["--jobs", "0"],
    ):
        assert run(tmp_path / "in", *CONVERT, "--out-dir", tmp_path / "out", *extra) == 2
    assert not (tmp_path / "out").exists()
    assert run(tmp_path / "missing", *CONVERT, "--out-dir", tmp_path / "out") == 2
    assert "no such file" in capsys.readouterr().err


def test_malformed_file_fails_alone(tmp_path, capsys):
    paths = make_logs(tmp_path / "in", 4)
    with open(paths[2], "a") as f:
        f.write("1.5 not a number\n")
    out = tmp_path / "out"
    assert run(tmp_path / "in", *CONVERT, "--out-dir", out, "-j", 2) == 1
    recs = {os.path.basename(r["input"]): r for r in manifest(out)}
    bad = recs.pop("log002.tum")
    assert bad["status"] == "error" and "log002.tum" in bad["error"] and bad["checksum"] is None
    assert not (out / "log002.csv").exists()
    assert all(r["status"] == "ok" for r in recs.values()) and len(recs) == 3
    e = capsys.readouterr().err
    assert "failed: " in e and "log002.tum" in e and "1 of 4 files failed" in e


def test_resume_after_an_interrupted_run(tmp_path, monkeypatch):
    paths = make_logs(tmp_path / "in", 10)
    out = tmp_path / "out"
    real = fleet.run_job
    calls = []

    def interrupted(job):  # Ctrl-C (or SIGTERM) arrives during the seventh file
        calls.append(job.input)
        if len(calls) == 7:
            raise KeyboardInterrupt
        return real(job)

    monkeypatch.setattr(fleet, "run_job", interrupted)
    assert run(tmp_path / "in", *CONVERT, "--out-dir", out, "-j", 1) == 130
    monkeypatch.setattr(fleet, "run_job", real)
    done = manifest(out)
    assert [r["input"] for r in done] == paths[:6]
    stamps = {r["output"]: os.stat(r["output"]).st_mtime_ns for r in done}
    assert not (out / "log006.csv").exists()

    assert run(tmp_path / "in", *CONVERT, "--out-dir", out, "--resume", "-j", 2) == 0
    recs = manifest(out)
    assert sorted(r["input"] for r in recs[6:]) == paths[6:]  # only the rest was converted
    for o, ns in stamps.items():
        assert os.stat(o).st_mtime_ns == ns
    for p in paths:
        o = out / (os.path.basename(p)[:-4] + ".csv")
        assert o.read_bytes() == single(p, tmp_path / "ref.csv")

    # changed options make the earlier outputs stale: all are done again
    opts = [a for a in CONVERT if a != "--unflip"]
    assert run(tmp_path / "in", *opts, "--out-dir", out, "--resume", "-j", 1) == 0
    assert len(manifest(out)) == 20


def test_resume_redoes_an_output_changed_since(tmp_path):
    make_logs(tmp_path / "in", 3)
    out = tmp_path / "out"
    assert run(tmp_path / "in", *CONVERT, "--out-dir", out, "-j", 1) == 0
    (out / "log001.csv").write_text("edited\n")
    assert run(tmp_path / "in", *CONVERT, "--out-dir", out, "--resume", "-j", 1) == 0
    recs = manifest(out)
    assert len(recs) == 4 and recs[-1]["input"].endswith("log001.tum")
    assert (out / "log001.csv").read_text() != "edited\n"


def test_scheduler_without_distributed_names_the_extra(tmp_path, monkeypatch, capsys):
    import sys

    make_logs(tmp_path / "in", 2)
    monkeypatch.setitem(sys.modules, "distributed", None)
    argv = [tmp_path / "in", *CONVERT, "--out-dir", tmp_path / "out"]
    assert run(*argv, "--scheduler", "tcp://127.0.0.1:1") == 2
    assert "quatkit[dask]" in capsys.readouterr().err
