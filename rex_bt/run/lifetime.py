"""Child processes die with their parent: Linux's PR_SET_PDEATHSIG, set from inside the child.

Used by the meshcat server, the campaign's forkserver and its workers, so that neither SIGTERM
nor SIGKILL of `rex console`, `rex run --viz` or `rex campaign` leaves a process behind.
Elsewhere (not Linux) it does nothing and the parents' own clean-up is all there is.
"""

from __future__ import annotations

import ctypes
import os
import signal
import sys

PR_SET_PDEATHSIG = 1
PARENT_ENV = "REX_PARENT_PID"  # the pid a child must find as its parent, else it exits


def die_with_parent(expected_parent: int | None = None) -> bool:
    """Ask the kernel for SIGKILL when our parent exits; exit now if it already has.

    True when the kernel took the request. Note: "parent" is the thread that forked us, so
    children must be started from a thread that lives as long as the parent process.

    Args:
        expected_parent: the parent's pid; None: whoever it is now.

    Returns:
        True when the kernel will kill this process with its parent.
    """
    if not sys.platform.startswith("linux"):
        return False
    try:  # the process's own symbols include libc's prctl (no library search after a fork)
        ok = ctypes.CDLL(None, use_errno=True).prctl(PR_SET_PDEATHSIG, int(signal.SIGKILL),
                                                      0, 0, 0) == 0
    except (OSError, AttributeError):
        return False
    if expected_parent is not None and os.getppid() != expected_parent:
        os._exit(0)  # the parent died before the request took effect
    return ok
