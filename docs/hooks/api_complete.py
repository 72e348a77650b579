"""mkdocs hook: fails the build when a public name of `quatkit`, `quatkit.io` or
`quatkit.transform` (its `__all__`) is missing from the Python API page, whichever module defines
it (re-exported names count).

`__all__` is read from the installed package, the one whose `--help` the CLI page shows.
"""

import importlib
import re

from mkdocs.exceptions import PluginError

PAGE = "python.md"
MODULES = ["quatkit", "quatkit.io", "quatkit.transform"]


def on_post_page(output, page, config):
    if page.file.src_uri != PAGE:
        return output
    anchors = set(re.findall(r'id="([A-Za-z0-9_.]+)"', output))
    missing = [f"{m}.{name}" for m in MODULES for name in importlib.import_module(m).__all__
               if f"{m}.{name}" not in anchors]
    if missing:
        raise PluginError(f"{PAGE} lacks public names: {', '.join(missing)}")
    return output
