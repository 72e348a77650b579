"""griffe extension: the docstrings' reStructuredText markup in the markdown the site renders.

The docstrings are written for `help()` and doctest, in the numpy style with reST markup; the
site (mkdocstrings) renders their text as markdown, where two pieces of that markup break:

- Sphinx roles (``:func:`canonical` ``) would show literally. Each becomes inline code, linked to
  the object's page entry where the name resolves from the docstring's scope (an optional
  cross-reference: a name that is not on the site stays plain code, and never fails the build).
  ``~a.b.c`` shows ``c``, as in Sphinx.
- Doctest blocks outside an ``Examples`` section (``>>>`` lines) would read as nested markdown
  quotes with their lines run together. Every doctest block becomes a fenced ``pycon`` block.

Only griffe's copy of each docstring changes; the source, `help()` and doctest see the original.
Loaded by mkdocs.yml (mkdocstrings' python handler, `extensions`).
"""

from __future__ import annotations

import html
import re
from typing import Any

import griffe

ROLE = re.compile(r":(?:py:)?(func|class|meth|mod|attr|exc|data|obj|const):`([^`]+)`")
FENCE = re.compile(r"^\s*(```|~~~)")


def _target(obj: griffe.Object, name: str) -> str:
    """The full path `name` stands for in `obj`'s scope, or `name` itself."""
    try:
        return obj.resolve(name)
    except Exception:  # noqa: BLE001 (griffe raises several kinds; unresolved is not an error here)
        return name


def _role(obj: griffe.Object, m: re.Match) -> str:
    text = m.group(2).strip()
    name = text.lstrip("~").strip()
    shown = name.rsplit(".", 1)[-1] if text.startswith("~") else name
    if not re.fullmatch(r"[A-Za-z_][\w.]*", name):
        return f"<code>{html.escape(shown)}</code>"
    ident = html.escape(_target(obj, name), quote=True)
    return f'<code><autoref identifier="{ident}" optional>{html.escape(shown)}</autoref></code>'


def _fence_doctests(text: str) -> str:
    """Wraps each run of lines from a `>>>` line to the next blank line in a pycon fence."""
    out: list[str] = []
    lines = text.split("\n")
    i, fenced = 0, False
    while i < len(lines):
        line = lines[i]
        if FENCE.match(line):
            fenced = not fenced
        if fenced or not line.lstrip().startswith(">>>"):
            out.append(line)
            i += 1
            continue
        indent = line[: len(line) - len(line.lstrip())]
        j = i
        while j < len(lines) and lines[j].strip():
            j += 1
        out.append(f"{indent}```pycon")
        out.extend(lines[i:j])
        out.append(f"{indent}```")
        i = j
    return "\n".join(out)


def _objects(obj: griffe.Object):
    """`obj` and every object defined inside it (aliases are skipped: their targets are walked
    where they are defined)."""
    yield obj
    for member in obj.members.values():
        if not member.is_alias:
            yield from _objects(member)


class RstMarkup(griffe.Extension):
    # After the whole package is loaded, so that names resolve through its imports.
    def on_package(self, *, pkg: griffe.Module, **kwargs: Any) -> None:
        for obj in _objects(pkg):
            if obj.docstring is not None:
                text = ROLE.sub(lambda m, o=obj: _role(o, m), obj.docstring.value)
                obj.docstring.value = _fence_doctests(text)
