"""mkdocs hook: fills the command-line page with the `--help` of `quatkit` and of each command.

The text comes from running `python -m quatkit` with the python that runs mkdocs, so the page
always shows the installed CLI; a CLI that fails to start fails the build. Commands are read off
the top-level help (argparse's or clap's listing: an indented lower-case name, two spaces, a
description) and each is checked by running its own `--help`.
"""

import os
import re
import subprocess
import sys

MARKER = "<!-- quatkit --help -->"
COMMAND_LINE = re.compile(r"^ {2,8}([a-z][a-z0-9_-]*) {2,}\S", re.MULTILINE)


def _help(*args: str) -> str:
    env = dict(os.environ, COLUMNS="100", NO_COLOR="1")
    run = subprocess.run([sys.executable, "-m", "quatkit", *args, "--help"],
                         capture_output=True, text=True, env=env, check=False)
    if run.returncode != 0:
        raise RuntimeError(f"`python -m quatkit {' '.join(args)} --help` failed:\n{run.stderr}")
    return run.stdout.rstrip()


def _block(title: str, text: str) -> str:
    return f"## `{title}`\n\n```text\n{text}\n```\n"


def on_page_markdown(markdown, page, config, files):
    if MARKER not in markdown:
        return markdown
    top = _help()
    commands = [c for c in dict.fromkeys(COMMAND_LINE.findall(top)) if c != "help"]
    if not commands:
        raise RuntimeError("no command found in `quatkit --help`")
    parts = [_block("quatkit --help", top)]
    parts += [_block(f"quatkit {c} --help", _help(c)) for c in commands]
    return markdown.replace(MARKER, "\n".join(parts))
