"""Putting a finished output in place: the one rule every writer of the package follows."""

from __future__ import annotations

import os
import shutil
import stat


def is_device(path) -> bool:
    """Whether ``path`` exists and is neither a regular file nor a folder (links followed):
    ``/dev/null``, a FIFO, a terminal."""
    try:
        mode = os.stat(path).st_mode
    except OSError:
        return False
    return not (stat.S_ISREG(mode) or stat.S_ISDIR(mode))


def put_in_place(tmp, dest) -> None:
    """Moves the finished temporary file ``tmp`` onto ``dest`` by a rename, so that a reader
    sees the old file or the whole new one. A device or FIFO ``dest`` (``/dev/null``) gets the
    bytes written into it instead: a rename would replace the device by a regular file."""
    if is_device(dest):
        with open(tmp, "rb") as src, open(dest, "wb") as out:
            shutil.copyfileobj(src, out, 1 << 20)
        os.remove(tmp)
    else:
        os.replace(tmp, dest)
