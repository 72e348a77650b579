"""The names quatkit accepts: one parser per option, and the representation grammar."""

import pytest

import quatkit as qk
from quatkit import _names


def test_order_has_one_parser():
    assert _names.check_order("xyzw") == "xyzw"
    for bad in ("WXYZ", "", None, 3):
        with pytest.raises(ValueError, match="order must be 'wxyz' or 'xyzw'"):
            _names.check_order(bad)
    # The compiled functions and the pure-Python ones say the same.
    with pytest.raises(ValueError, match="order must be 'wxyz' or 'xyzw', got \"zyxw\""):
        qk.conjugate([1.0, 0.0, 0.0, 0.0], order="zyxw")
    with pytest.raises(ValueError, match="order must be 'wxyz' or 'xyzw', got \"zyxw\""):
        qk.normalize([1.0, 0.0, 0.0, 0.0], order="zyxw")


def test_errors_values():
    assert _names.check_errors("raise") and not _names.check_errors("propagate")
    with pytest.raises(ValueError, match="errors must be"):
        qk.normalize([1.0, 0.0, 0.0, 0.0], errors="ignore")


def test_options_parsed_in_the_core():
    with pytest.raises(ValueError, match="method must be 'slerp', 'nlerp' or 'nearest'"):
        qk.resample([0, 1], qk.identity(2), [0], method="cubic")
    with pytest.raises(ValueError, match="invalid Euler sequence"):
        qk.as_euler(qk.identity(3), "xyw")
    assert _names.euler_seq("rzyx") == "ZYX"


@pytest.mark.parametrize(
    "s, want",
    [
        ("quat", ("quat", "wxyz", False)),
        ("quat:xyzw", ("quat", "xyzw", False)),
        ("matrix", ("matrix", None, False)),
        ("mrp", ("mrp", None, False)),
        ("rotvec:deg", ("rotvec", None, True)),
        ("axis_angle", ("axis_angle", None, False)),
        ("euler:ZYX:deg", ("euler", "ZYX", True)),
        ("euler:sxyz", ("euler", "sxyz", False)),
        ("rotvec:rad", ("rotvec", None, False)),
    ],
)
def test_api_grammar(s, want):
    r = _names.parse_representation(s, "src")
    assert (r.kind, r.detail, r.degrees) == want and not r.unwrap


@pytest.mark.parametrize(
    "s",
    [
        "quat:",
        "quat:wxyz:deg",
        "matrix:deg",
        "mrp:x",
        "rotvec:unwrap",
        "euler",
        "euler:ZYX:deg:deg",
        "euler:ZYX:unwrap",
        "euler:xyw",
        "spin",
    ],
)
def test_api_grammar_rejects(s):
    with pytest.raises(ValueError, match="unknown representation"):
        _names.parse_representation(s, "dst")


def test_series_allow_unwrap_and_the_cli_shares_the_grammar():
    r = _names.parse_representation("euler:ZYX:deg:unwrap", "--repr", series=True)
    assert (r.kind, r.detail, r.degrees, r.unwrap) == ("euler", "ZYX", True, True)
    with pytest.raises(ValueError, match="unknown representation.*for `--repr`"):
        _names.parse_representation("matrix:unwrap", "--repr", series=True)
    with pytest.raises(TypeError):
        _names.parse_representation(3, "src")
