#!/usr/bin/env python3
"""Checks the built docs site for docstring markup that the site's markdown did not render;
exits non-zero naming each page and what it found.

Usage: python3 scripts/check_site.py SITE_DIR      (mkdocs.yml's site_dir: target/site)

On every page of the site (rustdoc/ aside, which is rustdoc's own):
- no Sphinx role shown literally (``:func:``, ``:class:``, ``:meth:``, ``:mod:``, ``:attr:``,
  ``:exc:``, ``:data:``, ``:obj:``, followed by a name) in the text a reader sees;
- every ``>>>`` prompt is inside a code block (``<pre>``), never in running text or a quote;
- the Python API page has at least one such code block, and it is highlighted as a session.
"""

import re
import sys
from html.parser import HTMLParser
from pathlib import Path

ROLE = re.compile(r":(?:py:)?(?:func|class|meth|mod|attr|exc|data|obj|const):\s*`?[A-Za-z_~]")


class Page(HTMLParser):
    """Splits a page's text into what is inside <pre> and what is not."""

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.pre = 0
        self.outside: list[str] = []
        self.inside: list[str] = []

    def handle_starttag(self, tag, attrs):
        if tag == "pre":
            self.pre += 1
            self.inside.append("\0")

    def handle_endtag(self, tag):
        if tag == "pre" and self.pre:
            self.pre -= 1

    def handle_data(self, data):
        (self.inside if self.pre else self.outside).append(data)


def check(site: Path) -> list:
    failures = []
    pages = [p for p in sorted(site.rglob("*.html")) if "rustdoc" not in p.relative_to(site).parts]
    if not pages:
        return [f"no pages under {site}"]
    for path in pages:
        page = Page()
        page.feed(path.read_text(encoding="utf-8"))
        text = "".join(page.outside)
        name = path.relative_to(site)
        for m in ROLE.finditer(text):
            failures.append(f"{name}: literal role {text[m.start() : m.start() + 40]!r}")
        for m in re.finditer(">>>", text):
            around = text[max(0, m.start() - 30) : m.start() + 40]
            failures.append(f"{name}: '>>>' outside a code block: {around!r}")
    api = site / "python" / "index.html"
    if api.is_file():
        page = Page()
        html = api.read_text(encoding="utf-8")
        page.feed(html)
        sessions = [b for b in "".join(page.inside).split("\0") if b.lstrip().startswith(">>>")]
        if not sessions:
            failures.append("python/index.html: no '>>>' example in a code block")
        if '<span class="gp">&gt;&gt;&gt; </span>' not in html:
            failures.append("python/index.html: the '>>>' examples are not highlighted as sessions")
    else:
        failures.append("python/index.html: the Python API page is missing")
    return failures


def main() -> int:
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    site = Path(sys.argv[1])
    failures = check(site)
    if failures:
        print(f"check_site: {len(failures)} problems", *failures, sep="\n  ", file=sys.stderr)
        return 1
    print(f"check_site: {site}: no literal roles, every '>>>' in a code block")
    return 0


if __name__ == "__main__":
    sys.exit(main())
