"""Threads: identical results for every thread count, settings, the GIL released, panics."""

import os
import subprocess
import sys
import threading
import time

import numpy as np
import pytest
from conftest import random_quats

import quatkit as qk

rs = qk._quatkit


@pytest.fixture
def small_threshold():
    """Go parallel from 1000 rows, restore the settings afterwards."""
    old_rows, old_threads = rs.get_min_parallel_rows(), rs.get_num_threads()
    rs.set_min_parallel_rows(1000)
    yield
    rs.set_min_parallel_rows(old_rows)
    qk.set_num_threads(old_threads)


def calls(q, p, v):
    m = qk.as_matrix(q)
    m[len(m) // 4] *= 2  # not a rotation: the nearest-rotation path for one row
    t = np.linspace(-0.5, 1.5, len(q)).astype(q.dtype)
    return {
        "multiply": lambda: qk.multiply(p, q),
        "multiply_one": lambda: qk.multiply(p[0], q),
        "rotate": lambda: qk.rotate(q, v),
        "rotate_one": lambda: qk.rotate(q[0], v),
        "inverse": lambda: qk.inverse(q),
        "normalize": lambda: qk.normalize(q * 3),
        "canonical": lambda: qk.canonical(q),
        "angle": lambda: qk.angle(q),
        "angle_between": lambda: qk.angle_between(p, q),
        "as_euler": lambda: qk.as_euler(q, "ZYZ", return_gimbal=True),
        "from_euler": lambda: qk.from_euler(v, "ZYX"),
        "as_matrix": lambda: qk.as_matrix(q),
        "from_matrix": lambda: qk.from_matrix(m),
        "as_rotvec": lambda: qk.as_rotvec(q),
        "from_rotvec": lambda: qk.from_rotvec(v),
        "as_mrp": lambda: qk.as_mrp(q),
        "from_mrp": lambda: qk.from_mrp(v),
        "as_axis_angle": lambda: qk.as_axis_angle(q)[0],
        "from_axis_angle": lambda: qk.from_axis_angle(v, t),
        "slerp": lambda: qk.slerp(p, q, t),
        "slerp_scalar_t": lambda: qk.slerp(p, q, 0.3),
        "is_valid": lambda: qk.is_valid(q),
    }


@pytest.mark.parametrize("n", [999, 1000, 4097, 70_001, 300_003])
@pytest.mark.parametrize("dt", [np.float64, np.float32])
def test_threads_identical(small_threshold, n, dt):
    q = random_quats(n, 1, dtype=dt)
    p = random_quats(n, 2, dtype=dt)
    q[n // 3] = np.nan  # a lane group on the scalar path
    q[n // 2] = [1, 0, 0, 0]  # a gimbal row for ZYZ
    v = np.random.default_rng(3).normal(size=(n, 3)).astype(dt)
    qk.set_num_threads(1)
    want = {k: f() for k, f in calls(q, p, v).items()}
    for t in (2, 3, 8):
        qk.set_num_threads(t)
        assert qk.get_num_threads() == t
        for k, f in calls(q, p, v).items():
            got = f()
            if k == "as_euler":
                np.testing.assert_array_equal(got[0], want[k][0], err_msg=f"{k} threads={t}")
                np.testing.assert_array_equal(got[1], want[k][1], err_msg=f"{k} threads={t}")
                assert got[1].sum() >= 1
            else:
                np.testing.assert_array_equal(got, want[k], err_msg=f"{k} threads={t}")


def test_default_threads_all_cores():
    code = "import quatkit as qk, os; print(qk.get_num_threads(), os.cpu_count())"
    env = {k: v for k, v in os.environ.items() if k != "QUATKIT_NUM_THREADS"}
    out = subprocess.run(
        [sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True
    )
    got, cores = map(int, out.stdout.split())
    assert got == rs.default_num_threads() >= 1
    assert got == len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else got == cores
    assert rs.DEFAULT_MIN_PARALLEL_ROWS == 65536


def test_env_var():
    code = "import quatkit as qk; print(qk.get_num_threads())"
    env = dict(os.environ, QUATKIT_NUM_THREADS="3")
    out = subprocess.run(
        [sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True
    )
    assert out.stdout.strip() == "3"
    env["QUATKIT_NUM_THREADS"] = "many"
    out = subprocess.run(
        [sys.executable, "-W", "always", "-c", code],
        env=env,
        capture_output=True,
        text=True,
        check=True,
    )
    assert out.stdout.strip() == str(rs.default_num_threads())
    assert "QUATKIT_NUM_THREADS" in out.stderr


def test_set_num_threads():
    old = qk.get_num_threads()
    try:
        qk.set_num_threads(5)
        assert qk.get_num_threads() == 5
        qk.set_num_threads(None)
        assert qk.get_num_threads() == rs.default_num_threads()
        with pytest.raises(ValueError):
            qk.set_num_threads(-1)
    finally:
        qk.set_num_threads(old)


def test_python_threads_concurrently(small_threshold):
    """Several Python threads in the kernels at once (the GIL is released): correct results."""
    qk.set_num_threads(2)
    q = random_quats(200_000, 4)
    want = qk.as_euler(q, "xyz")
    results, errors = [], []

    def work():
        try:
            for _ in range(3):
                results.append(qk.as_euler(q, "xyz"))
        except Exception as e:  # pragma: no cover
            errors.append(e)

    ts = [threading.Thread(target=work) for _ in range(4)]
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    assert not errors and len(results) == 12
    for r in results:
        np.testing.assert_array_equal(r, want)


def test_gil_released_during_kernel():
    """While one thread is inside a long kernel call, another Python thread runs bytecode."""
    q = random_quats(2_000_000, 5)
    out = np.empty((len(q), 3))
    old = qk.get_num_threads()
    qk.set_num_threads(1)
    stamps = []
    done = threading.Event()

    def ticker():
        while not done.is_set():
            stamps.append(time.perf_counter())

    t = threading.Thread(target=ticker)
    t.start()
    try:
        windows = []
        for _ in range(3):
            t0 = time.perf_counter()
            qk.as_euler(q, "zyx", out=out)
            t1 = time.perf_counter()
            windows.append((t0 + 0.2 * (t1 - t0), t1 - 0.2 * (t1 - t0)))
    finally:
        done.set()
        t.join()
        qk.set_num_threads(old)
    s = np.array(stamps)
    inside = [np.count_nonzero((s > a) & (s < b)) for a, b in windows]
    assert max(inside) > 0, inside


@pytest.mark.parametrize("in_worker", [False, True])
def test_panic_is_an_exception_not_an_abort(in_worker):
    code = (
        "import quatkit as qk\n"
        "qk.set_num_threads(2)\n"
        "try:\n"
        f"    qk._quatkit._panic_for_test({in_worker})\n"
        "except RuntimeError as e:\n"
        "    print('caught:', e)\n"
        "print(qk.normalize([2.0, 0, 0, 0]))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    assert "caught: quatkit internal error (Rust panic): test panic" in out.stdout
    assert "[1. 0. 0. 0.]" in out.stdout
    # and in this process too
    with pytest.raises(RuntimeError, match="Rust panic"):
        rs._panic_for_test(in_worker)
    assert qk.normalize([2.0, 0, 0, 0])[0] == 1.0
