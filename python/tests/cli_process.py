"""The CLI as a separate process, for the tests that send it real signals."""

import signal
import subprocess
import sys


def start_quatkit(*argv, own_group=False):
    """The CLI started in the background (stderr piped), ready for a real signal; in a process
    group of its own if asked, so that a signal can go to it and its workers as a terminal's
    Ctrl-C goes."""
    # A shell starts a background job with SIGINT ignored and children inherit that, so in a
    # suite run as one (`pytest &`) the CLI would rightly ignore the signal. While a handler is
    # set here the child starts with the default disposition (exec resets handlers, not an
    # ignore).
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        return subprocess.Popen(
            [sys.executable, "-m", "quatkit", *map(str, argv), "-q"],
            stderr=subprocess.PIPE,
            text=True,
            start_new_session=own_group,
        )
    finally:
        signal.signal(signal.SIGINT, previous)
