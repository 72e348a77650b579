"""``quatkit compare REF EST... --out-dir DIR``: each estimate against its own reference, on
local processes and on a real Dask LocalCluster, with the manifest, --resume and bad input."""

from __future__ import annotations

import json
import os

import pytest
from test_cli_compare import moved, walk, write

from quatkit.cli import main
from quatkit.cli.fleet import MANIFEST

NEAREST = ["--sync", "nearest", "--max-diff", "0.01"]


def runs(root, names=("a", "b", "c"), short=()):
    """A folder per run, each with its ground truth and an estimate in another world frame
    (``short``: the runs whose estimate has too few poses to align)."""
    ests = []
    for k, name in enumerate(names):
        d = root / "runs" / name
        d.mkdir(parents=True)
        t, p, q = walk(seed=k)
        write(d / "gt.tum", t, p, q)
        te, pe, qe = moved(t, p, q, [0.1, -0.2, 0.3 * k], [1.0, 2.0, -0.5], noise=0.01, seed=k)
        n = 2 if name in short else len(te)
        ests.append(write(d / "est.tum", te[:n], pe[:n], qe[:n]))
    return ests


def fleet(tmp_path, ests, *extra):
    out = tmp_path / "out"
    argv = ["compare", "{dir}/gt.tum", *ests, "--out-dir", out, "--name-pattern", "{parent}.json"]
    return main([str(a) for a in [*argv, *NEAREST, *extra]]), out


def manifest(out):
    with open(out / MANIFEST) as f:
        return {os.path.basename(os.path.dirname(r["input"])): r for r in map(json.loads, f)}


def single(tmp_path, est):
    """The one-estimate command's --json document for ``est``."""
    gt = os.path.join(os.path.dirname(est), "gt.tum")
    path = tmp_path / "single.json"
    argv = ["compare", gt, est, *NEAREST, "--json", path, "-q"]
    assert main([str(a) for a in argv]) == 0
    return json.loads(path.read_text())


def check_results(tmp_path, ests, out):
    m = manifest(out)
    for est in ests:
        name = os.path.basename(os.path.dirname(est))
        doc = json.loads((out / f"{name}.json").read_text())
        assert doc == single(tmp_path, est), name
        rec = m[name]
        assert rec["status"] == "ok" and rec["reference"].endswith(f"{name}/gt.tum")
        assert rec["written"] == doc["pairs"]
        assert rec["ape_translation_rmse_m"] == doc["ape"]["translation_m"]["rmse"]
        assert rec["rpe_rotation_rmse_deg"] == doc["rpe"]["rotation_deg"]["rmse"]


def test_each_run_against_its_own_ground_truth_on_two_processes(tmp_path, capsys):
    ests = runs(tmp_path)
    code, out = fleet(tmp_path, ests, "--jobs", "2")
    assert code == 0
    table = capsys.readouterr().out.splitlines()
    assert table[0].split()[:2] == ["estimate", "pairs"] and len(table) == 4
    assert [row.split()[0] for row in table[1:]] == sorted(ests)
    check_results(tmp_path, ests, out)


def test_a_missing_reference_is_an_error_before_anything_runs(tmp_path, capsys):
    ests = runs(tmp_path)
    os.remove(os.path.join(os.path.dirname(ests[1]), "gt.tum"))
    code, out = fleet(tmp_path, ests)
    assert code == 2
    e = capsys.readouterr().err.strip()
    assert e.count("\n") == 0 and ests[1] in e and "gt.tum does not exist" in e, e
    assert not out.exists()


def test_outputs_of_one_run_are_refused(tmp_path, capsys):
    code, out = fleet(tmp_path, runs(tmp_path), "--plot", tmp_path / "p.png")
    assert code == 2 and "--plot is for one run" in capsys.readouterr().err
    assert not out.exists()


def test_a_failing_estimate_is_recorded_and_resume_skips_the_done(tmp_path, capsys):
    ests = runs(tmp_path, short=("b",))
    code, out = fleet(tmp_path, ests, "--jobs", "1")
    assert code == 1
    m = manifest(out)
    assert m["a"]["status"] == "ok" and m["c"]["status"] == "ok"
    assert m["b"]["status"] == "error" and "pairs" in m["b"]["error"]
    assert not (out / "b.json").exists()
    err = capsys.readouterr().err
    assert "1 of 3 files failed" in err
    code, _ = fleet(tmp_path, ests, "--jobs", "1", "--resume")
    assert code == 1
    captured = capsys.readouterr()
    assert "resuming: 2 of 3 files already done" in captured.err
    assert len(captured.out.splitlines()) == 2  # the header and the one estimate run again


@pytest.fixture(scope="module")
def cluster():
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as c:
        yield c


def test_on_a_dask_cluster(tmp_path, cluster):
    ests = runs(tmp_path)
    code, out = fleet(tmp_path, ests, "--scheduler", cluster.scheduler_address)
    assert code == 0
    check_results(tmp_path, ests, out)
