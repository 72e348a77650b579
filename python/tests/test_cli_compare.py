"""quatkit compare: the table, the outputs, per-side inputs and the bad inputs (one line, exit 2,
nothing written); KITTI segments against the devkit's calcSequenceErrors; the offset estimate."""

from __future__ import annotations

import csv
import json
import os

import evo_data
import kitti_devkit
import numpy as np
import pytest
from scipy.spatial.transform import Rotation as Rot

import quatkit as qk
import quatkit.io as qio
from quatkit import compare as qc
from quatkit.cli import main

T0 = 1_305_031_102_175_304_000


def run(*argv):
    return main([str(a) for a in argv])


def walk(n=600, step=10_000_000, seed=0):
    """A smooth 3D trajectory: stamps (ns), positions, w x y z quaternions."""
    s = np.arange(n) * step / 1e9
    t = T0 + np.arange(n, dtype=np.int64) * step
    p = np.stack([3 * np.sin(s / 2), 2 * np.cos(s / 3), 0.4 * np.sin(s)], axis=1)
    q = qk.from_rotvec(np.stack([0.2 * np.sin(s), 0.1 * np.cos(s / 2), s / 3], axis=1))
    return t, p, q


def moved(t, p, q, rot, trans, scale=1.0, noise=0.0, seed=1):
    """The same poses in another world frame: x_est = (R^T (x - trans)) / scale (so that
    aligning the estimate onto the reference finds rot, trans and scale), with noise."""
    rng = np.random.default_rng(seed)
    r = Rot.from_rotvec(rot)
    pe = r.inv().apply(p - trans) / scale + rng.normal(scale=noise, size=p.shape)
    qi = np.roll(r.inv().as_quat(), 1)
    qe = qk.multiply(np.broadcast_to(qi, q.shape).copy(), q)
    return t, pe, qe


def write(path, t, p, q):
    qio.write(str(path), "tum", qio.Log(t=t, q=q, p=p))
    return str(path)


@pytest.fixture
def pair(tmp_path):
    t, p, q = walk()
    ref = write(tmp_path / "ref.tum", t, p, q)
    est = write(
        tmp_path / "est.tum", *moved(t, p, q, [0.1, -0.2, 0.7], [1.0, 2.0, -0.5], noise=0.01)
    )
    return ref, est


def one_line_error(capsys, *argv):
    assert run(*argv) == 2
    e = capsys.readouterr().err.strip()
    assert len(e.splitlines()) == 1 and e.startswith("quatkit: "), e
    return e


def test_help_has_examples(capsys):
    with pytest.raises(SystemExit):
        main(["compare", "--help"])
    out = capsys.readouterr().out
    assert "examples:" in out and "--align" in out and "--delta-unit" in out


def kabsch(ref_p, est_p):
    """scipy's least-squares rotation of the centred estimate onto the centred reference, and
    the translation that goes with it: the se3 alignment's definition."""
    mr, me = ref_p.mean(axis=0), est_p.mean(axis=0)
    r, _ = Rot.align_vectors(ref_p - mr, est_p - me)
    return r, mr - r.apply(me)


def test_table_and_json_give_the_least_squares_alignment(pair, tmp_path, capsys):
    ref, est = pair
    js = tmp_path / "r.json"
    assert run("compare", ref, est, "--sync", "nearest", "--json", js, "-q") == 0
    out = capsys.readouterr().out
    for label in ("pairs", "largest |dt|", "alignment", "APE trans (m)", "RPE rot (deg)"):
        assert label in out
    d = json.loads(js.read_text())
    assert d["pairs"] == 600 and d["options"]["sync"] == "nearest"
    assert d["reference"] == ref and d["estimate"] == est
    a = d["alignment"]
    r, t = kabsch(qio.read(ref, "tum").p, qio.read(est, "tum").p)
    got = Rot.from_quat(np.roll(a["rotation_wxyz"], -1))
    assert (got.inv() * r).magnitude() < 1e-12
    np.testing.assert_allclose(a["translation"], t, rtol=0, atol=1e-12)
    # and near the transform the estimate was made with (noise 0.01 m per axis)
    assert (got.inv() * Rot.from_rotvec([0.1, -0.2, 0.7])).magnitude() < 5e-3
    # the APE rmse of that noise is about sqrt(3) * 0.01
    assert 0.012 < d["ape"]["translation_m"]["rmse"] < 0.022


def test_several_estimates_give_one_row_each(pair, tmp_path, capsys):
    ref, est = pair
    t, p, q = walk()
    worse = write(tmp_path / "worse.tum", *moved(t, p, q, [0, 0, 0.3], [0, 0, 0], noise=0.05))
    assert run("compare", ref, est, worse, "--sync", "nearest", "-q") == 0
    rows = [ln for ln in capsys.readouterr().out.splitlines() if ln.startswith(str(tmp_path))]
    assert len(rows) == 2
    ape = [float(r.split()[4]) for r in rows]
    assert ape[0] < ape[1]  # the noisier estimate ranks lower


def test_errors_csv_has_exact_stamps(pair, tmp_path, capsys):
    ref, est = pair
    e = tmp_path / "e.csv"
    assert run("compare", ref, est, "--sync", "nearest", "--errors", e, "-q") == 0
    with open(e) as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 600
    t = np.array([int(r["t_ns"]) for r in rows], dtype=np.int64)
    np.testing.assert_array_equal(t, walk()[0])
    js = qc.compare(qio.read(ref, "tum"), qio.read(est, "tum"), sync="nearest")
    np.testing.assert_array_equal(
        [float(r["ape_translation_m"]) for r in rows], js.ape.translation_errors
    )


def test_errors_parquet(pair, tmp_path):
    pq = pytest.importorskip("pyarrow.parquet")
    ref, est = pair
    e = tmp_path / "e.parquet"
    assert run("compare", ref, est, "--errors", e, "-q") == 0
    table = pq.read_table(e)
    assert table.column("t_ns").type == "int64" and table.num_rows > 500


def test_plot_is_a_png(pair, tmp_path):
    pytest.importorskip("matplotlib")
    ref, est = pair
    png = tmp_path / "r.png"
    assert run("compare", ref, est, "--plot", png, "-q") == 0
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_per_side_formats(pair, tmp_path, capsys):
    ref, est = pair
    log = qio.read(ref, "tum")
    euroc = tmp_path / "ref.csv"
    qio.write(str(euroc), "euroc", log)
    assert run("compare", euroc, est, "--ref-from", "euroc", "--est-from", "tum", "-q") == 0
    assert "pairs" in capsys.readouterr().out


def outputs(tmp_path):
    return [
        "--json",
        tmp_path / "o.json",
        "--errors",
        tmp_path / "o.csv",
        "--plot",
        tmp_path / "o.png",
    ]


def nothing_written(tmp_path):
    return not any(n.startswith(("o.", ".o.")) for n in os.listdir(tmp_path))


def test_no_overlap_names_both_ranges(tmp_path, capsys):
    t, p, q = walk()
    ref = write(tmp_path / "ref.tum", t, p, q)
    est = write(tmp_path / "est.tum", t + 3600 * 10**9, p, q)
    e = one_line_error(capsys, "compare", ref, est, *outputs(tmp_path))
    assert "1305031102.175304" in e and "1305034702.175304" in e, e
    assert nothing_written(tmp_path)


def test_no_pairs_within_max_diff_gives_the_smallest_dt(tmp_path, capsys):
    t, p, q = walk()
    ref = write(tmp_path / "ref.tum", t, p, q)
    est = write(tmp_path / "est.tum", t[::10] + 4_000_000, p[::10], q[::10])
    e = one_line_error(
        capsys, "compare", ref, est, "--sync", "nearest", "--max-diff", "0.001", *outputs(tmp_path)
    )
    assert "0.004" in e and "--offset" in e and "--estimate-offset" in e, e
    assert nothing_written(tmp_path)


def test_too_few_pairs(tmp_path, capsys):
    t, p, q = walk()
    ref = write(tmp_path / "ref.tum", t, p, q)
    est = write(tmp_path / "est.tum", t[:2], p[:2], q[:2])
    e = one_line_error(capsys, "compare", ref, est, "--sync", "nearest", *outputs(tmp_path))
    assert "2" in e and "pairs" in e, e
    assert nothing_written(tmp_path)


def test_collinear_positions_are_degenerate_for_se3(tmp_path, capsys):
    t, _, q = walk()
    p = np.stack([np.linspace(0, 5, len(t)), np.zeros(len(t)), np.zeros(len(t))], axis=1)
    ref = write(tmp_path / "ref.tum", t, p, q)
    est = write(tmp_path / "est.tum", t, p + 1.0, q)
    e = one_line_error(capsys, "compare", ref, est, "--align", "se3", *outputs(tmp_path))
    assert "collinear" in e, e
    assert nothing_written(tmp_path)
    # the same pair is fine without a rotation to fit
    assert run("compare", ref, est, "--align", "origin", "-q") == 0


def test_align_first_and_window_are_exclusive(pair, capsys):
    ref, est = pair
    one_line_error(capsys, "compare", ref, est, "--align-first", "10", "--align-window", "0:10")


def test_ulog_has_no_positions(pair, capsys):
    ref, _ = pair
    e = one_line_error(capsys, "compare", ref, "x.ulg")
    assert "positions" in e


# ---- KITTI segments against the devkit -------------------------------------------------------


def test_kitti_segments_equal_the_devkit():
    times = evo_data.path("KITTI_00_gt_times.txt")
    gt = qio.read(evo_data.path("KITTI_00_gt.txt"), "kitti", times=times)
    orb = qio.read(evo_data.path("KITTI_00_ORB.txt"), "kitti", times=times)
    ours = qc.compare(gt, orb, sync="index", align="none", segments=True).segments
    ref_poses = kitti_devkit.poses(gt.p, qk.as_matrix(qc.trajectory(gt).q))
    est_poses = kitti_devkit.poses(orb.p, qk.as_matrix(qc.trajectory(orb).q))
    err = kitti_devkit.calc_sequence_errors(ref_poses, est_poses, np.float32)
    # The devkit's float distances matter: in double some segments end one frame elsewhere.
    err64 = kitti_devkit.calc_sequence_errors(ref_poses, est_poses, np.float64)
    assert [e[:2] for e in err] != [e[:2] for e in err64]
    np.testing.assert_array_equal(ours.first, [e[0] for e in err])
    np.testing.assert_array_equal(ours.last, [e[1] for e in err])
    t_pct, r_deg = kitti_devkit.sequence_score(err)
    assert ours.count == len(err)
    assert ours.translation == pytest.approx(t_pct, rel=1e-9)
    assert ours.rotation == pytest.approx(r_deg, rel=1e-9)
    for k, length in enumerate(kitti_devkit.LENGTHS):
        sel = [e for e in err if e[4] == length]
        assert ours.count_by_length[k] == len(sel)
        assert ours.translation_by_length[k] == pytest.approx(
            100 * np.mean([e[3] for e in sel]), rel=1e-9
        )
        assert ours.rotation_by_length[k] == pytest.approx(
            100 * np.degrees(np.mean([e[2] for e in sel])), rel=1e-9
        )


def test_kitti_cli_segments(capsys):
    gt, orb = evo_data.path("KITTI_00_gt.txt"), evo_data.path("KITTI_00_ORB.txt")
    times = evo_data.path("KITTI_00_gt_times.txt")
    argv = ["--from", "kitti", "--times", times, "--sync", "index", "--segments", "-q"]
    assert run("compare", gt, orb, *argv) == 0
    assert "KITTI segments" in capsys.readouterr().out


# ---- the clock offset ------------------------------------------------------------------------


def test_offset_estimate_recovers_a_known_shift_of_a_real_log():
    """evo's EuRoC V1_02 ground truth (Vicon), resampled at 100 Hz; the estimate is the same
    motion on a clock 123.4567 ms late (a fraction of a sample)."""
    log = qio.read(evo_data.path("V102_groundtruth.csv"), "euroc")
    step = 10_000_000
    t = np.arange(log.t[0] + 10**9, log.t[-1] - 10**9, step, dtype=np.int64)
    shift = 123_456_700
    q_ref = qk.resample(log.t, log.q, t)
    q_est = qk.resample(log.t, log.q, t + shift)
    p_ref = np.stack([np.interp(t, log.t, log.p[:, k]) for k in range(3)], axis=1)
    p_est = np.stack([np.interp(t + shift, log.t, log.p[:, k]) for k in range(3)], axis=1)
    o = qc.estimate_offset((t, p_ref, q_ref), (t, p_est, q_est))
    # the estimate's stamp t shows the motion of reference time t + shift
    assert abs(o.offset_ns - shift) < 1_000_000, o
    assert o.confidence > 0.9


def test_read_pair_equals_two_reads_and_names_the_failing_side(pair, tmp_path):
    ref, est = pair
    r, e = qc.read_pair((ref, "tum", {}), (est, "tum", {}))
    for got, want in ((r, qc.read(ref, "tum")), (e, qc.read(est, "tum"))):
        for k in ("t", "p", "q"):
            np.testing.assert_array_equal(getattr(got, k), getattr(want, k))
    bad = tmp_path / "bad.tum"
    bad.write_text("1.0 0 0 0 0 0 0 1\n2.0 0 0\n")
    for sides in (
        ((ref, "tum", {}), (str(bad), "tum", {})),
        ((str(bad), "tum", {}), (est, "tum", {})),
    ):
        with pytest.raises(qio.LogFormatError, match="bad.tum:2"):
            qc.read_pair(*sides)


def test_read_pair_stops_both_when_progress_raises(pair):
    ref, est = pair

    def progress(rows):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        qc.read_pair((ref, "tum", {}), (est, "tum", {}), progress=progress)
