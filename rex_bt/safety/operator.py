"""The operator's Stop and Resume, safe to press from another thread (the console's)."""

from __future__ import annotations

import threading


class Operator:
    """Stop and Resume requests; the guard reads them each tick, the runner waits on Resume."""

    def __init__(self) -> None:
        self._stop = threading.Event()
        self._resume = threading.Event()
        self._quit = threading.Event()
        self.reason = ""

    def stop(self, reason: str = "the operator pressed Stop") -> None:
        """Ask for a halt at the next tick."""
        self.reason = reason
        self._resume.clear()
        self._stop.set()

    def resume(self) -> None:
        """Let a run halted by Stop go on."""
        self._stop.clear()
        self._resume.set()

    def quit(self) -> None:
        """End any wait for Resume: the halted run ends `halted`."""
        self._quit.set()
        self._resume.set()

    @property
    def stop_requested(self) -> bool:
        """True between Stop and Resume."""
        return self._stop.is_set()

    def wait_for_resume(self, poll_s: float = 0.1) -> bool:
        """Block until Resume (True) or quit (False)."""
        while not self._resume.wait(poll_s):
            pass
        return not self._quit.is_set()
