"""quatkit CLI: exact round trips, conventions, policies, bad input -- checked against scipy."""

import os
import subprocess
import sys

import numpy as np
import pytest
from scipy.spatial.transform import Rotation as Rot
from scipy.spatial.transform import Slerp
from ulog_samples import ULOGS

import quatkit as qk
import quatkit.io as qio
from quatkit.cli import main

if not all(hasattr(qk, f) for f in ("from_matrix", "as_matrix", "unflip", "resample", "as_rotvec")):
    pytest.skip(
        "needs the conversion functions of branch py2 (from_matrix, unflip, resample, ...)",
        allow_module_level=True,
    )

EPS = np.finfo(np.float64).eps
SAMPLE = qio.sample_path()


def run(*argv):
    return main([str(a) for a in argv])


def convert(src, src_format, to, out, *options):
    """`quatkit convert SRC --from SRC_FORMAT --to TO -o OUT OPTIONS...`: the exit status."""
    return run("convert", src, "--from", src_format, "--to", to, "-o", out, *options)


def xyzw(q):
    return np.roll(q, -1, axis=-1)


def synth_tum(path, n=500, seed=0, step=10_000_000):
    rng = np.random.default_rng(seed)
    t = 1305031102_175304000 + np.arange(n, dtype=np.int64) * step + rng.integers(0, 1000, n)
    q = np.roll(Rot.random(n, rng=rng).as_quat(), 1, axis=1)
    p = rng.normal(size=(n, 3))
    qio.write(str(path), "tum", qio.Log(t=t, q=q, p=p))
    return t, q, p


def test_help_has_examples(capsys):
    for argv in ([], ["convert"], ["info"], ["plot"]):
        with pytest.raises(SystemExit):
            main(argv + ["--help"])
        assert "examples:" in capsys.readouterr().out


def test_python_dash_m():
    r = subprocess.run([sys.executable, "-m", "quatkit", "--help"], capture_output=True, text=True)
    assert r.returncode == 0 and "convert" in r.stdout


def test_tum_euroc_tum_exact(tmp_path):
    t, q, p = synth_tum(tmp_path / "a.tum")
    assert convert(tmp_path / "a.tum", "tum", "euroc", tmp_path / "b.csv") == 0
    assert convert(tmp_path / "b.csv", "euroc", "tum", tmp_path / "c.tum") == 0
    assert (tmp_path / "a.tum").read_text() == (tmp_path / "c.tum").read_text()
    c = qio.read(str(tmp_path / "c.tum"), "tum")
    np.testing.assert_array_equal(c.t, t)
    np.testing.assert_array_equal(c.q, q)


def _rot_err(R1, R2):
    """Angle of R1^T R2 per row (accurate for small angles)."""
    D = np.einsum("nji,njk->nik", R1, R2)
    s = np.stack(
        [D[:, 2, 1] - D[:, 1, 2], D[:, 0, 2] - D[:, 2, 0], D[:, 1, 0] - D[:, 0, 1]], axis=1
    )
    return np.linalg.norm(s, axis=1) / 2


def test_kitti_times_tum_kitti(tmp_path):
    rng = np.random.default_rng(5)
    n = 400
    R = Rot.random(n, rng=rng).as_matrix()
    # exact rotations in the hard places too: identity, 180 degrees
    R[0] = np.eye(3)
    R[1] = np.diag([1.0, -1.0, -1.0])
    R[2] = np.diag([-1.0, -1.0, 1.0])
    p = rng.normal(size=(n, 3))
    t = np.arange(n, dtype=np.int64) * 103_622_400
    qio.write(
        str(tmp_path / "k.txt"),
        "kitti",
        qio.Log(t=t, R=R.reshape(-1, 9), p=p),
        times=str(tmp_path / "times.txt"),
    )
    assert (
        convert(
            tmp_path / "k.txt",
            "kitti",
            "tum",
            tmp_path / "k.tum",
            "--times",
            tmp_path / "times.txt",
        )
        == 0
    )
    assert (
        convert(
            tmp_path / "k.tum",
            "tum",
            "kitti",
            tmp_path / "k2.txt",
            "--times-out",
            tmp_path / "t2.txt",
        )
        == 0
    )
    assert (tmp_path / "times.txt").read_text() == (tmp_path / "t2.txt").read_text()
    back = qio.read(str(tmp_path / "k2.txt"), "kitti", times=str(tmp_path / "t2.txt"))
    np.testing.assert_array_equal(back.t, t)
    np.testing.assert_array_equal(back.p, p)
    err = _rot_err(R, back.R.reshape(-1, 3, 3))
    # Two conversions (matrix -> quaternion -> matrix), each within 2 eps; the f64 metric and
    # the input's own orthogonality error add to that.
    assert err.max() <= 4 * EPS, err.max() / EPS
    # the intermediate TUM agrees with scipy
    tum = qio.read(str(tmp_path / "k.tum"), "tum")
    ref = Rot.from_matrix(R)
    assert (ref.inv() * Rot.from_quat(xyzw(tum.q))).magnitude().max() < 1e-15


def test_rounded_quaternions_give_rotation_matrices(tmp_path):
    # Logs store rounded quaternions (|q| off by up to 1e-4): KITTI output must still hold the
    # rotation matrices of q/|q|, as scipy's from_quat gives them.
    rng = np.random.default_rng(8)
    n = 300
    t = np.arange(n, dtype=np.int64) * 10_000_000
    q = np.round(np.roll(Rot.random(n, rng=rng).as_quat(), 1, axis=1), 4)
    qio.write(str(tmp_path / "r.tum"), "tum", qio.Log(t=t, q=q, p=np.zeros((n, 3))))
    assert (
        convert(
            tmp_path / "r.tum",
            "tum",
            "kitti",
            tmp_path / "r.txt",
            "--times-out",
            tmp_path / "rt.txt",
        )
        == 0
    )
    back = qio.read(str(tmp_path / "r.txt"), "kitti", times=str(tmp_path / "rt.txt"))
    ref = Rot.from_quat(xyzw(q)).as_matrix().reshape(-1, 9)
    assert np.abs(back.R - ref).max() <= 8 * EPS


def test_euler_matrix_rotvec_against_scipy(tmp_path):
    t, q, p = synth_tum(tmp_path / "a.tum")
    r = Rot.from_quat(xyzw(q))
    for rep, ref in (
        ("euler:ZYX:deg", r.as_euler("ZYX", degrees=True)),
        ("euler:xyz", r.as_euler("xyz")),
        ("matrix", r.as_matrix().reshape(-1, 9)),
        ("rotvec", r.as_rotvec()),
    ):
        out = tmp_path / "o.csv"
        assert convert(tmp_path / "a.tum", "tum", "csv", out, "--repr", rep) == 0
        header = out.read_text().split("\n", 1)[0].split(",")
        data = np.loadtxt(out, delimiter=",", skiprows=1, dtype=str)
        assert len(header) == data.shape[1]
        assert [qio.parse_time_scalar(s, 9) for s in data[:, 0]] == t.tolist()
        np.testing.assert_allclose(data[:, 1:].astype(float), ref, atol=1e-12, err_msg=rep)


def test_euler_unwrap(tmp_path):
    n = 1000
    t = np.arange(n, dtype=np.int64) * 10_000_000
    yaw = np.linspace(0, 6 * np.pi, n)
    q = np.roll(Rot.from_euler("Z", yaw[:, None]).as_quat(), 1, axis=1)
    qio.write(str(tmp_path / "y.tum"), "tum", qio.Log(t=t, q=q))
    out = tmp_path / "e.csv"
    # small blocks: many chunks, the unwrap state is carried
    assert (
        convert(
            tmp_path / "y.tum",
            "tum",
            "csv",
            out,
            "--repr",
            "euler:ZYX:unwrap",
            "--block-bytes",
            2000,
        )
        == 0
    )
    a = np.loadtxt(out, delimiter=",", skiprows=1)
    np.testing.assert_allclose(a[:, 1], yaw, atol=1e-12)


def test_frames_px4_ned_frd_to_enu_flu(tmp_path):
    # body yawed 90 degrees in NED (nose east): body forward maps to east
    q_ned = np.roll(Rot.from_euler("ZYX", [90, 10, 0], degrees=True).as_quat(), 1).tolist()
    f = tmp_path / "va.csv"
    f.write_text(
        "timestamp,q[0],q[1],q[2],q[3],quat_reset_counter\n"
        f"1000,{q_ned[0]!r},{q_ned[1]!r},{q_ned[2]!r},{q_ned[3]!r},0\n"
    )
    out = tmp_path / "enu.tum"
    assert convert(f, "px4", "tum", out, "--frame-out", "ENU/FLU") == 0
    q = qio.read(str(out), "tum").q[0]
    r = Rot.from_quat(xyzw(q))
    np.testing.assert_allclose(
        r.apply([1, 0, 0]), [np.cos(np.radians(10)), 0, np.sin(np.radians(10))], atol=1e-12
    )
    # nose up 10 degrees (NED pitch +10 = nose up): ENU z positive; FLU left -> ENU north
    np.testing.assert_allclose(r.apply([0, 1, 0]), [0, 1, 0], atol=1e-12)
    # the same through --frame-in on a format without a default, and the error without it
    assert convert(out, "tum", "tum", tmp_path / "x.tum", "--frame-out", "NED/FRD") == 2
    assert (
        convert(
            out,
            "tum",
            "px4",
            tmp_path / "back.csv",
            "--frame-in",
            "ENU/FLU",
            "--frame-out",
            "NED/FRD",
        )
        == 0
    )
    back = qio.read(str(tmp_path / "back.csv"), "px4").q[0]
    assert abs(abs(np.dot(back, q_ned)) - 1) < 1e-15


def test_jpl_and_direction(tmp_path):
    t, q, p = synth_tum(tmp_path / "a.tum", n=20)
    for flags in (["--out-convention", "jpl"], ["--out-direction", "world->body"]):
        out = tmp_path / "o.csv"
        assert (
            run("convert", tmp_path / "a.tum", "--from", "tum", "--to", "euroc", "-o", out, *flags)
            == 0
        )
        np.testing.assert_array_equal(qio.read(str(out), "euroc").q, q * [1, -1, -1, -1])
    assert (
        convert(
            tmp_path / "a.tum",
            "tum",
            "euroc",
            tmp_path / "o2.csv",
            "--out-convention",
            "jpl",
            "--out-direction",
            "world->body",
        )
        == 0
    )
    np.testing.assert_array_equal(qio.read(str(tmp_path / "o2.csv"), "euroc").q, q)


def test_malformed_line_error_and_atomic(tmp_path, capsys):
    synth_tum(tmp_path / "a.tum", n=50)
    lines = (tmp_path / "a.tum").read_text().splitlines()
    lines[30] = lines[30].replace(" ", " x", 1)
    (tmp_path / "bad.tum").write_text("\n".join(lines) + "\n")
    out = tmp_path / "out.csv"
    assert convert(tmp_path / "bad.tum", "tum", "euroc", out) == 2
    assert "bad.tum:31:" in capsys.readouterr().err
    assert not out.exists() and sorted(os.listdir(tmp_path)) == ["a.tum", "bad.tum"]
    assert convert(tmp_path / "bad.tum", "tum", "euroc", out, "--on-error", "skip") == 0
    err = capsys.readouterr().err
    assert "skipped (malformed) 1" in err and "written 49" in err


def test_sample_policies(tmp_path, capsys):
    out = tmp_path / "o.csv"
    # A plain conversion keeps every row, counts the quirks and says how to resolve them.
    assert convert(SAMPLE, "tum", "euroc", out) == 0
    err = capsys.readouterr().err
    assert "rows read 2000" in err and "written 2000" in err
    assert "duplicate stamps 1 kept: --duplicates first|last|mean" in err
    assert "stamps going backwards 1 kept: --unsorted drop" in err
    assert qio.read(str(out), "euroc").t.tolist() == qio.read(SAMPLE, "tum").t.tolist()
    # Resampling needs increasing time: the error names the policy and the line.
    assert convert(SAMPLE, "tum", "euroc", out, "--resample", "50") == 2
    err = capsys.readouterr().err
    assert "sample.tum:" in err and "--unsorted drop" in err
    assert convert(SAMPLE, "tum", "euroc", out, "--resample", "50", "--unsorted", "drop") == 2
    assert "--duplicates first|last|mean" in capsys.readouterr().err
    assert (
        convert(
            SAMPLE,
            "tum",
            "euroc",
            out,
            "--unsorted",
            "drop",
            "--duplicates",
            "mean",
            "--renormalize",
            "1e-4",
            "--unflip",
        )
        == 0
    )
    err = capsys.readouterr().err
    assert "rows read 2000" in err and "written 1998" in err and "duplicate stamps 1 (mean)" in err
    log = qio.read(str(out), "euroc")
    assert (np.diff(log.t) > 0).all()
    assert (np.sum(log.q[1:] * log.q[:-1], axis=1) >= 0).all()
    np.testing.assert_allclose(np.linalg.norm(log.q, axis=1), 1, atol=2 * EPS)
    # "flipped" counts the sign jumps repaired, not the rows negated.
    raw = qio.read(SAMPLE, "tum").q
    jumps = int((np.sum(raw[1:] * raw[:-1], axis=1) < 0).sum())
    assert f"sign flips repaired {jumps}\n" in err and jumps < 50


def test_duplicates_mean_changes_only_the_groups(tmp_path):
    rows = [
        "1 0 0 0 0 0 0.6 0.8",
        "2 1 1 1 0 0 0.6 0.8",
        "2 3 3 3 0 0.6 0 0.8",
        "3 0 0 0 0.01 0 0.6 0.8",
    ]
    (tmp_path / "d.tum").write_text("\n".join(rows) + "\n")
    out = tmp_path / "m.tum"
    assert convert(tmp_path / "d.tum", "tum", "tum", out, "--duplicates", "mean") == 0
    lines = out.read_text().splitlines()[1:]
    assert lines[0] == "1 0.0 0.0 0.0 0.0 0.0 0.6 0.8"  # untouched, not renormalised
    assert lines[2] == "3 0.0 0.0 0.0 0.01 0.0 0.6 0.8"
    t, *v = lines[1].split()
    assert t == "2" and [float(x) for x in v[:3]] == [2.0, 2.0, 2.0]
    ref = Rot.from_quat([[0, 0, 0.6, 0.8], [0, 0.6, 0, 0.8]]).mean()
    got = Rot.from_quat([float(x) for x in v[3:]])
    assert (ref.inv() * got).magnitude() < 1e-15


def test_empty_input_says_so(tmp_path, capsys):
    (tmp_path / "e.tum").write_text("# nothing here\n")
    assert convert(tmp_path / "e.tum", "tum", "euroc", tmp_path / "o.csv") == 0
    assert "e.tum: no data rows" in capsys.readouterr().err


def test_unflip_across_chunks_equals_whole(tmp_path):
    n = 3000
    rng = np.random.default_rng(1)
    t = np.arange(n, dtype=np.int64) * 5_000_000
    q = np.roll(
        Rot.from_rotvec(np.cumsum(rng.normal(0, 0.05, (n, 3)), axis=0)).as_quat(), 1, axis=1
    )
    q *= np.where(rng.random(n) < 0.3, -1.0, 1.0)[:, None]
    qio.write(str(tmp_path / "a.tum"), "tum", qio.Log(t=t, q=q))
    assert len(list(qio.iter_chunks(str(tmp_path / "a.tum"), "tum", block_bytes=4000))) > 20
    out = tmp_path / "u.csv"
    assert convert(tmp_path / "a.tum", "tum", "euroc", out, "--unflip", "--block-bytes", 4000) == 0
    np.testing.assert_array_equal(qio.read(str(out), "euroc").q, qk.unflip(q))


def test_resample_against_scipy_and_gaps(tmp_path, capsys):
    n = 400
    rng = np.random.default_rng(2)
    t = np.arange(n, dtype=np.int64) * 10_000_000
    t[200:] += 2_000_000_000  # a 2 s gap
    r = Rot.from_rotvec(np.cumsum(rng.normal(0, 0.05, (n, 3)), axis=0))
    q = np.roll(r.as_quat(), 1, axis=1)
    qio.write(str(tmp_path / "a.tum"), "tum", qio.Log(t=t, q=q))
    out = tmp_path / "r.tum"
    assert (
        convert(tmp_path / "a.tum", "tum", "tum", out, "--resample", "33", "--max-gap", "0.5") == 0
    )
    res = qio.read(str(out), "tum")
    assert not ((res.t > t[199]) & (res.t < t[200])).any()  # nothing inside the gap
    assert ((res.t[1:] - res.t[:-1]) > 0).all()
    ref = Slerp(t.astype(float), r)(res.t.astype(float))
    assert (ref.inv() * Rot.from_quat(xyzw(res.q))).magnitude().max() < 1e-12
    assert (
        convert(
            tmp_path / "a.tum",
            "tum",
            "tum",
            out,
            "--resample",
            "33",
            "--max-gap",
            "0.5",
            "--gap-policy",
            "nan",
        )
        == 0
    )
    res2 = qio.read(str(out), "tum")
    inside = (res2.t > t[199]) & (res2.t < t[200])
    assert inside.sum() > 50 and np.isnan(res2.q[inside]).all()
    # --at another file's stamps, nearest
    assert (
        convert(
            tmp_path / "a.tum", "tum", "tum", tmp_path / "n.tum", "--at", out, "--method", "nearest"
        )
        == 0
    )


def test_px4_reset_counter_not_interpolated(tmp_path):
    f = tmp_path / "va.csv"
    rows = ["timestamp,q[0],q[1],q[2],q[3],quat_reset_counter"]
    for k in range(10):
        yaw = 0.0 if k < 5 else 1.0
        qq = np.roll(Rot.from_euler("Z", yaw).as_quat(), 1).tolist()
        rows.append(f"{k * 10000},{qq[0]!r},{qq[1]!r},{qq[2]!r},{qq[3]!r},{0 if k < 5 else 1}")
    f.write_text("\n".join(rows) + "\n")
    out = tmp_path / "r.csv"
    assert convert(f, "px4", "px4", out, "--resample", "200") == 0
    res = qio.read(str(out), "px4")
    assert not ((res.t > 40_000_000) & (res.t < 50_000_000)).any()
    assert (
        len(res) == 18
    )  # 19 grid points at 200 Hz over 90 ms, less the one between the reset rows


def test_invalid_rows(tmp_path, capsys):
    (tmp_path / "n.tum").write_text(
        "1 0 0 0 0 0 0 1\n2 0 0 0 nan 0 0 1\n3 0 0 0 0 0 0 0\n4 0 0 0 0 0 0 1\n"
    )
    out = tmp_path / "o.csv"
    assert convert(tmp_path / "n.tum", "tum", "euroc", out) == 2
    assert "--invalid" in capsys.readouterr().err and not out.exists()
    assert convert(tmp_path / "n.tum", "tum", "euroc", out, "--invalid", "drop") == 0
    assert len(qio.read(str(out), "euroc")) == 2
    assert convert(tmp_path / "n.tum", "tum", "euroc", out, "--invalid", "nan") == 0
    assert np.isnan(qio.read(str(out), "euroc").q[1:3]).all()


def test_ambiguous_inputs_name_the_option(tmp_path, capsys):
    (tmp_path / "x.txt").write_text("1 0 0 0 0 0 0 1\n")
    assert run("convert", tmp_path / "x.txt", "--to", "euroc") == 2
    assert "--from" in capsys.readouterr().err
    (tmp_path / "c.csv").write_text("a,b,c,d,e\n1,1,0,0,0\n")
    assert convert(tmp_path / "c.csv", "csv", "euroc", tmp_path / "o.csv") == 2
    assert "--columns" in capsys.readouterr().err
    assert (
        convert(
            tmp_path / "c.csv",
            "csv",
            "euroc",
            tmp_path / "o.csv",
            "--columns",
            "t=a,w=b,x=c,y=d,z=e",
        )
        == 2
    )
    assert "--time-unit" in capsys.readouterr().err


def test_info_on_sample(capsys):
    assert run("info", SAMPLE, "--from", "tum") == 0
    out = capsys.readouterr().out
    for key in (
        "rows             2000",
        "gaps             1",
        "duplicates       1",
        "unsorted         1",
    ):
        assert key in out
    assert "sign_flips" in out and "gimbal_rows" in out and "norm_error_max" in out


def test_plot(tmp_path):
    pytest.importorskip("matplotlib")
    out = tmp_path / "s.png"
    old = os.umask(0o022)
    try:
        assert run("plot", SAMPLE, "--from", "tum", "-o", out) == 0
    finally:
        os.umask(old)
    assert out.stat().st_size > 10_000
    assert out.stat().st_mode & 0o777 == 0o644  # the usual permissions, not mkstemp's 0600


@pytest.mark.parametrize("path", ULOGS, ids=os.path.basename)
def test_ulog_to_euler_against_scipy(path, tmp_path):
    pyulog = pytest.importorskip("pyulog")
    u = pyulog.ULog(path, ["vehicle_attitude"])
    ds = [d for d in u.data_list if d.name == "vehicle_attitude" and d.multi_id == 0]
    if not ds:
        pytest.skip("no vehicle_attitude")
    d = ds[0].data
    q = np.stack([d[f"q[{k}]"].astype(np.float64) for k in range(4)], axis=1)
    out = tmp_path / "e.csv"
    assert (
        convert(
            path,
            "ulog",
            "csv",
            out,
            "--repr",
            "euler:ZYX",
            "--renormalize",
            "1e-5",
            "--duplicates",
            "last",
        )
        == 0
    )
    a = np.loadtxt(out, delimiter=",", skiprows=1)
    t = d["timestamp"].astype(np.int64) * 1000
    keep = np.concatenate([t[1:] != t[:-1], [True]])
    ref = Rot.from_quat(xyzw(q[keep])).as_euler("ZYX")
    assert not np.isnan(a).any()  # no NaN near 90 degrees pitch, unlike pyulog's add_roll_pitch_yaw
    diff = np.abs((a[:, 1:] - ref + np.pi) % (2 * np.pi) - np.pi)
    assert diff.max() < 1e-6
