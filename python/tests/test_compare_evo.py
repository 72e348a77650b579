"""quatkit.compare against evo's own Python API on evo's own test data.

Each pair is read by evo's readers and by quatkit's, associated the same way (nearest stamp
within the same max diff; by index for KITTI), aligned the same way (se3, or sim3 for the
monocular keyframes) and measured: every statistic of the APE and RPE (translation in m, angle
in deg) must equal evo's to 1e-9 relative. The pairs are evo's but at one stamp of fr2/desk
that lies exactly halfway between two reference stamps: evo's rule takes the earlier one, which
quatkit does on exact int64 ns, while evo's float seconds round one side shorter and take the
later one; the statistics are then compared on quatkit's pairs of evo's own poses. KITTI's
matrices are compared as quatkit's rotations (see the last test for evo's reading of them).
"""

from __future__ import annotations

import numpy as np
import pytest

evo = pytest.importorskip("evo", reason="evo (a test dependency) needs Python 3.11+")

import evo_data  # noqa: E402
from evo.core import metrics, sync  # noqa: E402
from evo.core.trajectory import PosePath3D  # noqa: E402
from evo.tools import file_interface  # noqa: E402

import quatkit.io as qio  # noqa: E402
from quatkit import compare as qc  # noqa: E402

STATS = ("rmse", "mean", "median", "std", "min", "max", "sse")
REL = 1e-9
MAX_DIFF = 0.01  # evo's default, seconds

#: name: (reference, estimate, format of the reference, alignment)
PAIRS = {
    "fr1_xyz_rgbdslam": (
        "freiburg1_xyz-groundtruth.txt",
        "freiburg1_xyz-rgbdslam.txt",
        "tum",
        "se3",
    ),
    "fr1_xyz_rgbdslam_drift": (
        "freiburg1_xyz-groundtruth.txt",
        "freiburg1_xyz-rgbdslam_drift.txt",
        "tum",
        "se3",
    ),
    "fr1_xyz_orb_kf_mono": (
        "freiburg1_xyz-groundtruth.txt",
        "freiburg1_xyz-ORB_kf_mono.txt",
        "tum",
        "sim3",
    ),
    "fr2_desk_orb": ("fr2_desk_groundtruth.txt", "fr2_desk_ORB.txt", "tum", "se3"),
    "fr2_desk_orb_kf_mono": (
        "fr2_desk_groundtruth.txt",
        "fr2_desk_ORB_kf_mono.txt",
        "tum",
        "sim3",
    ),
    "euroc_v102": ("V102_groundtruth.csv", "V102.txt", "euroc", "se3"),
    "kitti00_orb": ("KITTI_00_gt.txt", "KITTI_00_ORB.txt", "kitti", "se3"),
    "kitti00_sptam": ("KITTI_00_gt.txt", "KITTI_00_SPTAM.txt", "kitti", "se3"),
}


def _evo_read(path, fmt):
    if fmt == "tum":
        return file_interface.read_tum_trajectory_file(path)
    if fmt == "euroc":
        return file_interface.read_euroc_csv_trajectory(path)
    return file_interface.read_kitti_poses_file(path)


def _evo_full(ref_name, est_name, fmt):
    """evo's two trajectories as its readers give them."""
    ref = _evo_read(evo_data.path(ref_name), fmt)
    return ref, _evo_read(evo_data.path(est_name), "kitti" if fmt == "kitti" else "tum")


def _evo_pair(ref_name, est_name, fmt):
    """evo's two trajectories, associated as ``evo_ape`` does."""
    ref, est = _evo_full(ref_name, est_name, fmt)
    if fmt != "kitti":
        ref, est = sync.associate_trajectories(ref, est, max_diff=MAX_DIFF)
    return ref, est


def _ref_rows(association, ref_t):
    """The reference row of each nearest pair (its stamps are unique in these files)."""
    k = np.searchsorted(ref_t, association.ref.t)
    assert np.array_equal(ref_t[k], association.ref.t)
    return k


def _evo_same_pairs(ref_name, est_name, fmt, association):
    """evo's own poses (its readers') reduced to quatkit's pairs."""
    ref, est = _evo_full(ref_name, est_name, fmt)
    ref_t = _quatkit_read(ref_name, fmt).t
    ref.reduce_to_ids(_ref_rows(association, ref_t) if fmt != "kitti" else association.est_index)
    est.reduce_to_ids(association.est_index)
    return ref, est


def _exact_ties(association, ref_t):
    """The pairs whose estimate stamp lies exactly halfway between two reference stamps."""
    k = _ref_rows(association, ref_t)
    d = association.est_t - ref_t[k]
    after = np.minimum(k + 1, len(ref_t) - 1)
    return (d > 0) & (ref_t[after] - association.est_t == d)


def _evo_metrics(ref, est, model, delta=1, unit=metrics.Unit.frames):
    """evo's APE and RPE statistics (translation m, angle deg) after aligning a copy of est."""
    import copy

    est = copy.deepcopy(est)
    est.align(ref, correct_scale=model == "sim3")
    out = {}
    for name, rel in (
        ("translation", metrics.PoseRelation.translation_part),
        ("rotation", metrics.PoseRelation.rotation_angle_deg),
    ):
        ape = metrics.APE(rel)
        ape.process_data((ref, est))
        out[f"ape_{name}"] = ape.get_all_statistics()
        rpe = metrics.RPE(rel, delta=delta, delta_unit=unit, all_pairs=False)
        rpe.process_data((ref, est))
        out[f"rpe_{name}"] = rpe.get_all_statistics()
    return out


def _same_poses(traj) -> PosePath3D:
    """evo's path with quatkit's poses (positions and unit quaternions, w x y z)."""
    return PosePath3D(positions_xyz=traj.p, orientations_quat_wxyz=traj.q)


def _quatkit_read(name, fmt):
    """quatkit's reading; KITTI poses take the ground truth's times file (the same rows)."""
    times = evo_data.path("KITTI_00_gt_times.txt") if fmt == "kitti" else None
    return qio.read(evo_data.path(name), fmt, times=times)


def _ours(result):
    return {
        "ape_translation": result.ape.translation,
        "ape_rotation": result.ape.rotation,
        "rpe_translation": result.rpe.translation,
        "rpe_rotation": result.rpe.rotation,
    }


def _check(ours, theirs, where):
    for metric, stats in theirs.items():
        mine = ours[metric]
        for s in STATS:
            a, b = getattr(mine, s), float(stats[s])
            assert a == pytest.approx(b, rel=REL, abs=1e-300), f"{where}: {metric} {s}"


@pytest.mark.parametrize("name", sorted(PAIRS))
def test_statistics_equal_evo(name):
    ref_name, est_name, fmt, model = PAIRS[name]
    ref = _quatkit_read(ref_name, fmt)
    est = _quatkit_read(est_name, "kitti" if fmt == "kitti" else "tum")
    sync_method = "index" if fmt == "kitti" else "nearest"
    r = qc.compare(ref, est, sync=sync_method, max_diff=MAX_DIFF, align=model, delta=1)
    a = r.association

    evo_ref, evo_est = _evo_pair(ref_name, est_name, fmt)
    assert a.pairs == evo_ref.num_poses
    if fmt != "kitti":
        # The same pairs, but where the estimate's stamp is exactly halfway between two
        # reference stamps: there evo's rule takes the earlier one, which quatkit does on the
        # exact stamps, while evo's float seconds round one side shorter. fr2/desk has one.
        np.testing.assert_allclose(a.est_t / 1e9, evo_est.timestamps, rtol=0, atol=1e-6)
        other = np.abs(a.ref_t / 1e9 - evo_ref.timestamps) > 1e-6
        ties = _exact_ties(a, ref.t)
        assert np.array_equal(other, other & ties), f"{name}: pairs other than ties differ"
        assert other.sum() == (1 if name.startswith("fr2_desk") else 0)
        evo_ref, evo_est = _evo_same_pairs(ref_name, est_name, fmt, a)
    else:
        # evo keeps KITTI's matrices as they are written (rounded, not quite orthonormal); its
        # rotation errors are then those of the matrices. Given quatkit's poses it must agree.
        evo_ref, evo_est = _same_poses(a.ref), _same_poses(a.est)
    _check(_ours(r), _evo_metrics(evo_ref, evo_est, model), name)


@pytest.mark.parametrize("name", ["fr2_desk_orb", "euroc_v102"])
@pytest.mark.parametrize("delta, unit", [(10, "f"), (0.5, "m"), (5.0, "deg")])
def test_rpe_deltas_equal_evo(name, delta, unit):
    ref_name, est_name, fmt, model = PAIRS[name]
    ref, est = _quatkit_read(ref_name, fmt), _quatkit_read(est_name, "tum")
    r = qc.compare(
        ref, est, sync="nearest", max_diff=MAX_DIFF, align=model, delta=delta, delta_unit=unit
    )
    evo_unit = {"f": metrics.Unit.frames, "m": metrics.Unit.meters, "deg": metrics.Unit.degrees}
    evo_ref, evo_est = _evo_same_pairs(ref_name, est_name, fmt, r.association)
    theirs = _evo_metrics(evo_ref, evo_est, model, delta, evo_unit[unit])
    _check(_ours(r), {k: v for k, v in theirs.items() if k.startswith("rpe")}, name)


@pytest.mark.parametrize("name", ["fr1_xyz_rgbdslam", "fr2_desk_orb_kf_mono"])
def test_alignment_equals_evo(name):
    ref_name, est_name, fmt, model = PAIRS[name]
    ref, est = _quatkit_read(ref_name, fmt), _quatkit_read(est_name, "tum")
    c = qc.compare(ref, est, sync="nearest", max_diff=MAX_DIFF, align=model)
    a = c.alignment
    evo_ref, evo_est = _evo_same_pairs(ref_name, est_name, fmt, c.association)
    r, t, s = evo_est.align(evo_ref, correct_scale=model == "sim3")
    m = a.transform.as_matrix()
    np.testing.assert_allclose(m[:3, :3], r, rtol=0, atol=1e-9)
    np.testing.assert_allclose(m[:3, 3], t, rtol=1e-9, atol=1e-9)
    assert a.scale == pytest.approx(s, rel=REL)


def test_align_first_n_equals_evo_n_to_align():
    ref_name, est_name, fmt, model = PAIRS["fr2_desk_orb"]
    ref, est = _quatkit_read(ref_name, fmt), _quatkit_read(est_name, "tum")
    r = qc.compare(ref, est, sync="nearest", max_diff=MAX_DIFF, align="se3", align_first=200)
    evo_ref, evo_est = _evo_same_pairs(ref_name, est_name, fmt, r.association)
    rot, t, _ = evo_est.align(evo_ref, n=200)
    m = r.alignment.transform.as_matrix()
    np.testing.assert_allclose(m[:3, :3], rot, rtol=0, atol=1e-9)
    ape = metrics.APE(metrics.PoseRelation.translation_part)
    ape.process_data((evo_ref, evo_est))
    assert r.ape.translation.rmse == pytest.approx(
        ape.get_statistic(metrics.StatisticsType.rmse), rel=REL
    )


def test_origin_alignment_equals_evo():
    ref_name, est_name, fmt, _ = PAIRS["fr1_xyz_rgbdslam"]
    ref, est = _quatkit_read(ref_name, fmt), _quatkit_read(est_name, "tum")
    r = qc.compare(ref, est, sync="nearest", max_diff=MAX_DIFF, align="origin")
    evo_ref, evo_est = _evo_same_pairs(ref_name, est_name, fmt, r.association)
    m = evo_est.align_origin(evo_ref)
    np.testing.assert_allclose(r.alignment.transform.as_matrix(), m, rtol=0, atol=1e-9)
    ape = metrics.APE(metrics.PoseRelation.translation_part)
    ape.process_data((evo_ref, evo_est))
    assert r.ape.translation.rmse == pytest.approx(
        ape.get_statistic(metrics.StatisticsType.rmse), rel=REL
    )


def test_kitti_as_evo_reads_it_differs_only_by_the_matrices_rounding():
    """evo on KITTI's files as written: its poses are the rounded matrices, not quite
    orthonormal (|R^T R - I| up to about 1e-7), and its RPE inverts them by transposing, so its
    RPE translation differs from quatkit's (on rotations) by that much; the rest agrees."""
    ref_name, est_name, fmt, model = PAIRS["kitti00_orb"]
    ref, est = _quatkit_read(ref_name, fmt), _quatkit_read(est_name, fmt)
    r = qc.compare(ref, est, sync="index", align=model)
    theirs = _evo_metrics(*_evo_pair(ref_name, est_name, fmt), model)
    ours = _ours(r)
    for metric in ("ape_translation", "ape_rotation", "rpe_rotation"):
        assert ours[metric].rmse == pytest.approx(theirs[metric]["rmse"], rel=REL), metric
    assert ours["rpe_translation"].rmse == pytest.approx(
        theirs["rpe_translation"]["rmse"], rel=1e-6
    )
    m = np.array([p[:3, :3] for p in _evo_full(ref_name, est_name, fmt)[1].poses_se3])
    off = np.abs(np.einsum("nji,njk->nik", m, m) - np.eye(3)).max()
    assert 1e-8 < off < 1e-6
