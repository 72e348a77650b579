"""Writes the expected outputs of cases.json with the Python text engine of quatkit 0.1.0.

Run once, in an environment where quatkit 0.1.0 (the release before the formats moved to Rust,
git commit 27d0f54) is installed: ``QUATKIT_IO_ENGINE=numpy python generate.py``. The Rust
engine must reproduce these bytes (python/tests/test_engine_identity.py).
"""

import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def command(case, out_dir, sample):
    args = [a.format(data=HERE, sample=sample) for a in case["args"]]
    out = os.path.join(out_dir, case["name"] + ".out")
    args += ["-o", out, "--quiet"]
    if case.get("times"):
        args += ["--times-out", os.path.join(out_dir, case["name"] + ".times")]
    return [sys.executable, "-m", "quatkit", "convert", *args]


if __name__ == "__main__":
    import quatkit.io

    out_dir = os.path.join(HERE, "expected")
    os.makedirs(out_dir, exist_ok=True)
    for case in json.load(open(os.path.join(HERE, "cases.json"))):
        subprocess.run(command(case, out_dir, quatkit.io.sample_path()), check=True)
