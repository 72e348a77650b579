"""scipy's test_rotation_spline.py, run against quatkit.transform (see scipy_suite.py)."""

import scipy_suite

globals().update(scipy_suite.load("test_rotation_spline.py"))
