"""scipy's test_rigid_transform.py, run against quatkit.transform (see scipy_suite.py)."""

import scipy_suite

globals().update(scipy_suite.load("test_rigid_transform.py"))
