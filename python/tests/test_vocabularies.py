"""Each spelling in one place: the vocabularies the compiled module exports are the ones that the
command line, the type stubs and the library's messages use."""

from __future__ import annotations

import argparse
import ast
import pathlib
import re

import pytest

from quatkit import _quatkit as _rs
from quatkit._names import LOG_FORMATS, VOCABULARIES
from quatkit.cli._args import build_parser
from quatkit.cli._common import FIELD_FLAGS, flags_in
from quatkit.io import FORMAT_DEFAULTS

ROOT = pathlib.Path(__file__).resolve().parents[2]
QUAT_IO = ROOT / "crates" / "quat-io" / "src"

#: The vocabulary behind each flag with choices (``--to``: the writable formats). Every flag
#: with choices must be here or in PYTHON_OWNED, so none can be spelled by hand.
FLAG_VOCABULARY = {
    "--from": "format",
    "--at-from": "format",
    "--stamp": "stamp",
    "--time-unit": "time_unit",
    "--out-time-unit": "time_unit",
    "--on-error": "on_error",
    "--in-order": "order",
    "--out-order": "order",
    "--in-convention": "convention",
    "--out-convention": "convention",
    "--in-direction": "direction",
    "--out-direction": "direction",
    "--invalid": "invalid",
    "--duplicates": "duplicates",
    "--unsorted": "unsorted",
    "--method": "method",
    "--gap-policy": "gap_policy",
    "--sync": "sync",
    "--align": "align",
    "--delta-unit": "delta_unit",
}
#: Choices that belong to Python (the rosbag writer is rosbags').
PYTHON_OWNED = {"--bag-storage"}

#: The ``.pyi`` Literal of each vocabulary.
STUB_LITERALS = {
    "order": "_Order",
    "method": "_Method",
    "mode": "_MatrixMode",
    "format": "_LogFormat",
    "text_format": "_TextFormat",
    "time_unit": "_TimeUnit",
    "convention": "_Convention",
    "direction": "_Direction",
    "invalid": "_Invalid",
    "duplicates": "_Duplicates",
    "unsorted": "_Unsorted",
    "signs": "_Signs",
    "gap_policy": "_GapPolicy",
    "on_error": "_OnError",
    "stamp": "_Stamp",
    "sync": "_Sync",
    "align": "_Align",
    "delta_unit": "_DeltaUnit",
}


@pytest.mark.parametrize("key", sorted(VOCABULARIES))
def test_every_spelling_round_trips_and_others_list_the_choices(key):
    names = VOCABULARIES[key]
    assert names and len(set(names)) == len(names)
    for name in names:
        assert _rs.parse_choice(key, name) == name
    with pytest.raises(ValueError) as e:
        _rs.parse_choice(key, "no-such-choice")
    for name in names:
        assert name in str(e.value)
    with pytest.raises(KeyError):
        _rs.parse_choice("no-such-vocabulary", names[0])


def _actions_with_choices():
    ap = build_parser()
    subs = [a for a in ap._actions if isinstance(a, argparse._SubParsersAction)]
    for sub in subs:
        for cmd, p in sub.choices.items():
            for a in p._actions:
                if a.choices is not None and a.option_strings:
                    yield cmd, a


def test_argparse_choices_are_the_vocabularies():
    seen = set()
    for cmd, a in _actions_with_choices():
        # compare's per-side inputs (--ref-from, --est-time-unit) are the shared flags' choices.
        flag = re.sub(r"^--(ref|est)-", "--", a.option_strings[-1])
        if flag in PYTHON_OWNED:
            continue
        seen.add(flag)
        if flag == "--to":
            want = [f for f, facts in LOG_FORMATS.items() if facts["writable"]]
        else:
            assert flag in FLAG_VOCABULARY, f"{cmd} {flag}: choices spelled outside the table"
            want = list(VOCABULARIES[FLAG_VOCABULARY[flag]])
        assert list(a.choices) == want, (cmd, flag)
    assert seen >= set(FLAG_VOCABULARY) | {"--to"}


def test_stub_literals_are_the_vocabularies():
    tree = ast.parse((ROOT / "python" / "quatkit" / "_quatkit.pyi").read_text())
    literals = {}
    for node in tree.body:
        if isinstance(node, ast.Assign) and isinstance(node.value, ast.Subscript):
            if getattr(node.value.value, "id", None) == "Literal":
                elts = node.value.slice.elts if hasattr(node.value.slice, "elts") else []
                literals[node.targets[0].id] = [e.value for e in elts]
    assert set(STUB_LITERALS) == set(VOCABULARIES)
    for key, name in STUB_LITERALS.items():
        assert literals[name] == list(VOCABULARIES[key]), key


def test_format_facts_come_from_the_table():
    assert tuple(FORMAT_DEFAULTS) == VOCABULARIES["format"]
    assert FORMAT_DEFAULTS["px4"]["frame"] == "NED/FRD" == LOG_FORMATS["ulog"]["frames"]
    assert _rs.guess_format("x/run.MCAP") == "rosbag" and _rs.guess_format("a.csv") is None


def _rust_sources():
    files = sorted(QUAT_IO.rglob("*.rs"))
    assert files, f"no quat-io sources under {QUAT_IO}"
    return files


def _code(line: str) -> str:
    """The line without its comment (doc comments may name flags: they speak to CLI readers)."""
    return "" if line.lstrip().startswith("//") else line


def test_no_cli_flag_inside_quat_io():
    bad = []
    for f in _rust_sources():
        for k, line in enumerate(f.read_text().splitlines(), 1):
            if re.search(r"--[a-z]", _code(line)):
                bad.append(f"{f.relative_to(ROOT)}:{k}: {line.strip()}")
    assert not bad, "quat-io speaks in fields, not flags:\n" + "\n".join(bad)


def test_every_field_quat_io_names_has_a_flag():
    named = set()
    for f in _rust_sources():
        for line in f.read_text().splitlines():
            named.update(re.findall(r"`([a-z_]+(?:\.[a-z_]+)*)`", _code(line)))
    missing = sorted(n for n in named if n not in FIELD_FLAGS)
    assert not missing, f"fields named in messages without a flag: {missing}"
    assert flags_in("give `duplicates` first and `resample.max_gap`") == (
        "give --duplicates first and --max-gap"
    )
