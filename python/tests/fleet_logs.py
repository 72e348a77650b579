"""Generated logs for the many-file tests, and the single-file conversions they must equal."""

import json
import os

import numpy as np

import quatkit.io as qio
from quatkit.cli import main

CONVERT = ["--from", "tum", "--to", "euroc", "--unflip", "-q"]


def tum_text(n, seed):
    rng = np.random.default_rng(seed)
    t = (
        1_700_000_000_000_000_000
        + np.arange(n, dtype=np.int64) * 5_000_000
        + rng.integers(0, 999, n)
    )
    q = rng.normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    p = rng.normal(size=(n, 3))
    return t, q, p


def make_logs(folder, count, n=200):
    """``count`` TUM logs of ``n`` rows (different for each), in ``folder``; their paths."""
    os.makedirs(folder, exist_ok=True)
    paths = []
    for i in range(count):
        t, q, p = tum_text(n, i)
        path = os.path.join(folder, f"log{i:03d}.tum")
        qio.write(path, "tum", qio.Log(t=t, q=q, p=p))
        paths.append(path)
    return paths


def single(path, out):
    """The single-file conversion of ``path`` (the bytes the many-file mode must give)."""
    assert main(["convert", str(path), *CONVERT, "-o", str(out)]) == 0
    with open(out, "rb") as f:
        return f.read()


def manifest(out_dir):
    with open(os.path.join(out_dir, "quatkit-manifest.jsonl")) as f:
        return [json.loads(line) for line in f]
