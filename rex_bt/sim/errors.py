"""The simulated ground's exception family."""

from __future__ import annotations

from rex_bt.errors import RexError


class SimulationError(RexError):
    """The simulated site was asked something impossible (bad command, wrong order)."""
