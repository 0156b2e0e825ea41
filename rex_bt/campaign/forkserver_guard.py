"""Preloaded by the campaign's forkserver: the server and every worker die with the campaign.

The forkserver imports its preload modules at start. This one asks the kernel to kill the
server when the campaign process that started it exits (`REX_PARENT_PID` names that process),
and, through an at-fork hook, to kill each worker the server forks when the server exits: the
hook runs in the worker right after the fork, before it imports anything, so no window is left
in which a worker could outlive a dead server.
"""

from __future__ import annotations

import os

from rex_bt.run.lifetime import PARENT_ENV, die_with_parent


def _worker_dies_with_server(server_pid: int) -> None:
    die_with_parent(server_pid)


if PARENT_ENV in os.environ:  # only in a forkserver a campaign started
    die_with_parent(int(os.environ[PARENT_ENV]))
    _server = os.getpid()
    os.register_at_fork(after_in_child=lambda: _worker_dies_with_server(_server))
