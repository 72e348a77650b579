"""The PX4 ULog files the ULog tests read.

``data/ulog/sample_log_small.ulg`` (1298 ``vehicle_attitude`` rows, with ``quat_reset_counter``)
is vendored from pyulog's test data under its BSD-3-Clause licence (``data/ulog/LICENSE``), so
every ULog test runs in a clone. The larger samples from the same project join it where the
project's shared data folder sits beside the checkout; they add coverage, never a skip.
"""

import glob
import os

HERE = os.path.dirname(os.path.abspath(__file__))
VENDORED = [os.path.join(HERE, "data", "ulog", "sample_log_small.ulg")]
_BESIDE = os.path.join(HERE, "..", "..", "..", "shared", "data", "ulog")
EXTRA = sorted(
    p
    for p in glob.glob(os.path.join(_BESIDE, "*.ulg"))
    if os.path.basename(p) not in {os.path.basename(v) for v in VENDORED}
)
ULOGS = VENDORED + EXTRA
