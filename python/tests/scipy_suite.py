"""scipy's own tests of ``scipy.spatial.transform``, run against ``quatkit.transform``.

``load(name)`` reads the test file ``name`` from the installed scipy's
``scipy/spatial/transform/tests/``, replaces its one import of the classes (``from
scipy.spatial.transform import ...`` becomes ``from quatkit.transform import ...``), executes
it and returns its namespace, which a ``test_scipy_*.py`` module adopts, so that pytest collects
scipy's tests as they are. Nothing else in them changes: their values, tolerances, expected
exception types and messages are scipy's.

Two things around them are this project's:

* scipy's array-API test machinery reads a table of scipy's own functions' capabilities;
  ``make_xp_test_case`` and ``make_xp_pytest_marks`` read it for scipy's functions of the same
  names. The ``xp`` fixture (``conftest.py``) is numpy, or, with ``SCIPY_ARRAY_API`` set,
  scipy's own fixture over the backends it names (``SCIPY_ARRAY_API='["array_api_strict",
  "torch"]'``), so the tests run on torch and array-api-strict arrays as scipy's own run does.
* ``EXCLUDED``: the tests that test scipy's private backends or helpers rather than the public
  classes are marked skipped, each with the reason.
"""

from __future__ import annotations

import os
from typing import Dict

import pytest
import scipy
from scipy._lib._array_api import (  # noqa: F401 (re-exported to the scipy test files)
    array_namespace,
    eager_warns,
    is_lazy_array,
    is_numpy,
    xp_assert_close,
    xp_assert_equal,
    xp_default_dtype,
    xp_device_type,
    xp_promote,
    xp_vector_norm,
)

TESTS = os.path.join(os.path.dirname(scipy.__file__), "spatial", "transform", "tests")

EXCLUDED: Dict[str, Dict[str, str]] = {
    "test_rotation.py": {
        "test_cython_backend_selection": "checks which of scipy's private backends "
        "(Cython or array API) an object uses",
    },
    "test_rigid_transform.py": {
        "test_normalize_dual_quaternion": "tests scipy's private helper "
        "scipy.spatial.transform._rigid_transform.normalize_dual_quaternion",
    },
    "test_rotation_spline.py": {
        "test_angular_rate_to_rotvec_conversions": "tests scipy's private helpers "
        "_angular_rate_to_rotvec_dot_matrix and _rotvec_dot_to_angular_rate_matrix",
        "test_angular_rate_nonlinear_term": "tests scipy's private helper "
        "_angular_acceleration_nonlinear_term",
        "test_create_block_3_diagonal_matrix": "tests scipy's private helper "
        "_create_block_3_diagonal_matrix",
    },
}
# With SCIPY_ARRAY_API, on the other backends: the tests that check the kind of the private
# attribute ``_quat``, where scipy keeps the caller's arrays; quatkit keeps numpy there and
# converts at the boundary (each public result is of the caller's kind, as the other tests check).
EXCLUDED_XP: Dict[str, Dict[str, str]] = {
    "test_rotation.py": {
        "test_from_mrp_single_nd_input": "checks the kind of the private attribute _quat",
        "test_pow": "checks the kind of the private attribute _quat",
    },
}


def _scipy_twins(funcs):
    """scipy's functions of the same names as quatkit's (``Rotation.from_quat`` ...)."""
    import scipy.spatial.transform as sst

    twins = []
    for f in funcs:
        owner, _, name = f.__qualname__.partition(".")
        twin = getattr(sst, owner, None)
        twin = getattr(twin, name, None) if name else twin
        if twin is not None:  # a private helper of scipy's has no entry in the table
            twins.append(twin)
    return twins


def make_xp_test_case(*funcs, **kwargs):
    """scipy's decorator over scipy's capability table: the marks scipy's own run gets for the
    same functions (none without SCIPY_ARRAY_API, where the xp fixture is numpy)."""
    if not os.environ.get("SCIPY_ARRAY_API"):
        return lambda f: f
    from scipy._lib._array_api import make_xp_test_case as scipys

    return scipys(*_scipy_twins(funcs), **kwargs)


def make_xp_pytest_marks(*funcs, **kwargs):
    if not os.environ.get("SCIPY_ARRAY_API"):
        return []
    from scipy._lib._array_api import make_xp_pytest_marks as scipys

    return scipys(*_scipy_twins(funcs), **kwargs)


def load(name: str) -> dict:
    path = os.path.join(TESTS, name)
    with open(path, encoding="utf-8") as f:
        source = f.read()
    source = source.replace("from scipy.spatial.transform import", "from quatkit.transform import")
    source = source.replace("from scipy._lib._array_api import", "from scipy_suite import")
    namespace = {"__name__": f"scipy_suite.{name[:-3]}", "__file__": path}
    exec(compile(source, path, "exec"), namespace)
    for test, reason in EXCLUDED.get(name, {}).items():
        namespace[test] = pytest.mark.skip(reason=f"excluded: {reason}")(namespace[test])
    if os.environ.get("SCIPY_ARRAY_API"):
        for test, reason in EXCLUDED_XP.get(name, {}).items():
            why = f"excluded on other kinds than numpy: {reason}"
            for backend in ("array_api_strict", "torch", "jax.numpy"):
                mark = pytest.mark.skip_xp_backends(backend, reason=why)
                namespace[test] = mark(namespace[test])
    return {k: v for k, v in namespace.items() if not k.startswith("__")}
