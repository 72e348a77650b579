"""The examples in the docstrings run and give what they show; every public name is documented."""

import doctest
import sys

import quatkit as qk
import quatkit.transform as qkt

PUBLIC = [(qk, name) for name in qk.__all__] + [(qkt, name) for name in qkt.__all__]


def test_docstring_examples():
    # The package docstring and every module that defines a public name.
    names = {getattr(getattr(m, name), "__module__", "") for m, name in PUBLIC}
    modules = {qk} | {sys.modules[n] for n in names if n.startswith("quatkit.")}
    assert len(modules) > 5
    attempted = 0
    for m in sorted(modules, key=lambda m: m.__name__):
        res = doctest.testmod(m, optionflags=doctest.NORMALIZE_WHITESPACE)
        assert res.failed == 0, m.__name__
        attempted += res.attempted
    assert attempted > 10


def test_public_names_documented():
    for m, name in PUBLIC:
        obj = getattr(m, name)
        assert obj.__doc__ and len(obj.__doc__) > 20, name
