"""The CLI as a separate process, for the tests that send it real signals."""

import os
import signal
import subprocess
import sys


def start_quatkit(*argv, own_group=False, one_core=False):
    """The CLI started in the background (stderr piped), ready for a real signal; in a process
    group of its own if asked, so that a signal can go to it and its workers as a terminal's
    Ctrl-C goes; on one core if asked (Linux), so that a job's length does not shrink with the
    machine's core count."""
    # A shell starts a background job with SIGINT ignored and children inherit that, so in a
    # suite run as one (`pytest &`) the CLI would rightly ignore the signal. While a handler is
    # set here the child starts with the default disposition (exec resets handlers, not an
    # ignore).
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        p = subprocess.Popen(
            [sys.executable, "-m", "quatkit", *map(str, argv), "-q"],
            stderr=subprocess.PIPE,
            text=True,
            start_new_session=own_group,
        )
    finally:
        signal.signal(signal.SIGINT, previous)
    # Set while Python starts (before quatkit's threads exist, which inherit it), and read by
    # the thread pools, which size themselves to the cores allowed.
    if one_core and hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(p.pid, {min(os.sched_getaffinity(0))})
    return p
