"""The examples in the docstrings run and give what they show; every public name is documented."""

import doctest

import quatkit as qk


def test_docstring_examples():
    res = doctest.testmod(qk, optionflags=doctest.NORMALIZE_WHITESPACE)
    assert res.attempted > 10 and res.failed == 0


def test_public_names_documented():
    for name in qk.__all__:
        obj = getattr(qk, name)
        assert obj.__doc__ and len(obj.__doc__) > 20, name
