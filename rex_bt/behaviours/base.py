"""The base of every REX leaf: a light `__init__`, the run context bound in `setup()`."""

from __future__ import annotations

from typing import Any

import py_trees

from rex_bt.behaviours.context import RunContext


class RexBehaviour(py_trees.behaviour.Behaviour):
    """A leaf that reads and writes the run context (bound at `setup`, so trees render offline)."""

    def __init__(self, name: str) -> None:
        super().__init__(name)
        self._ctx: RunContext | None = None

    def setup(self, **kwargs: Any) -> None:
        """Bind the run's context (`tree.setup(context=...)`)."""
        context = kwargs.get("context")
        if not isinstance(context, RunContext):
            raise TypeError(f"{self.name}: setup needs context=RunContext, got {type(context)}")
        self._ctx = context

    @property
    def ctx(self) -> RunContext:
        """The run context; only valid after `setup`."""
        if self._ctx is None:
            raise RuntimeError(f"{self.name}: ticked before setup()")
        return self._ctx
