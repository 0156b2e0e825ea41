"""py_trees' leaf `tick` and `stop` without the debug strings nobody reads (issue 27).

py_trees formats a debug message on every leaf's tick and stop (the stop's names two status
enums), and only then asks its logger whether debug is on; that was about 6 % of a run's CPU.
With py_trees' logging level at INFO or above (its default) these do exactly what py_trees'
`Behaviour.tick` and `Behaviour.stop` do, in the same order, less the message; below INFO they
are py_trees' own, messages included. `tick_quietly` and `stop_quietly` are the same without
the generator and the level check, for a caller that checked the level once for a whole tick
(`rex_bt.run.tree_tick`).
"""

from __future__ import annotations

from collections.abc import Iterator

import py_trees
from py_trees.common import Status

_STATUSES = tuple(Status)  # py_trees tests `new_status not in list(common.Status)` each tick
_RUNNING = Status.RUNNING


def debugging() -> bool:
    """True when py_trees' logging is below INFO: its debug messages must then be written."""
    return bool(py_trees.logging.level < py_trees.logging.Level.INFO)


class QuietLeaf(py_trees.behaviour.Behaviour):
    """A leaf whose tick and stop skip py_trees' debug strings unless debug logging is on."""

    @property
    def iterator(self) -> Iterator[py_trees.behaviour.Behaviour]:
        """py_trees' tick iterator (`tick_once` runs it): a fresh one after every stop.

        Made when first read after the stop that renewed it, not at the stop: a run stops
        leaves some ten thousand times and never reads it (`rex_bt.run.tree_tick`).
        """
        it = self.__dict__.get("_iterator")
        if it is None:
            it = self.__dict__["_iterator"] = self.tick()
        return it

    @iterator.setter
    def iterator(self, value: Iterator[py_trees.behaviour.Behaviour]) -> None:
        self.__dict__["_iterator"] = value

    def tick(self) -> Iterator[py_trees.behaviour.Behaviour]:
        """py_trees' `Behaviour.tick`: initialise unless running, update, stop when done."""
        if debugging():
            yield from super().tick()
            return
        self.tick_quietly()
        yield self

    def stop(self, new_status: Status) -> None:
        """py_trees' `Behaviour.stop`: terminate, take the status, renew the tick iterator."""
        if debugging():
            super().stop(new_status)
            return
        self.stop_quietly(new_status)

    def tick_quietly(self) -> None:
        """The tick's work, with no message and no generator (debug logging is off)."""
        if self.status is not _RUNNING:
            self.initialise()
        new_status = self.update()
        if new_status not in _STATUSES:
            self.logger.error(f"A behaviour returned an invalid status, setting to INVALID "
                              f"[{new_status}][{self.name}]")
            new_status = Status.INVALID
        if new_status is not _RUNNING:
            if type(self).stop is QuietLeaf.stop:
                self.stop_quietly(new_status)
            else:  # a subclass's own stop
                self.stop(new_status)
        self.status = new_status

    def stop_quietly(self, new_status: Status) -> None:
        """The stop's work, with no message (debug logging is off)."""
        self.terminate(new_status)
        self.status = new_status
        self.__dict__["_iterator"] = None  # renewed: a new tick iterator when next read
