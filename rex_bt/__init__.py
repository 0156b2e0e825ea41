"""REX Monitor/Controller: a py_trees supervisor for a robotic excavator (Fenves et al., 1985).

The names a program needs, imported when first used (so `rex --help` stays light)::

    from rex_bt import RunConfig, run_world
    result = run_world("worlds/paper_example.yaml", RunConfig(strategy="volume"))
    print(result.outcome, result.stats.excavated_pct)
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

from rex_bt.version import __version__

if TYPE_CHECKING:
    from rex_bt.interface import Ground, MonitoredGround
    from rex_bt.oracle import TruthOracle
    from rex_bt.record.results import RunResult, RunStats, Step
    from rex_bt.run.build import GroundFactory
    from rex_bt.run.config import RunConfig
    from rex_bt.run.runner import run_scenario, run_world
    from rex_bt.world.scenario import load_scenario

_HOMES = {
    "run_world": "rex_bt.run.runner", "run_scenario": "rex_bt.run.runner",
    "RunConfig": "rex_bt.run.config", "GroundFactory": "rex_bt.run.build",
    "load_scenario": "rex_bt.world.scenario",
    "Ground": "rex_bt.interface", "MonitoredGround": "rex_bt.interface",
    "TruthOracle": "rex_bt.oracle",
    "RunResult": "rex_bt.record.results", "RunStats": "rex_bt.record.results",
    "Step": "rex_bt.record.results",
}
__all__ = [
    "Ground",
    "GroundFactory",
    "MonitoredGround",
    "RunConfig",
    "RunResult",
    "RunStats",
    "Step",
    "TruthOracle",
    "__version__",
    "load_scenario",
    "run_scenario",
    "run_world",
]


def __getattr__(name: str) -> Any:
    """The public names, each from its own module on first use (PEP 562)."""
    home = _HOMES.get(name)
    if home is None:
        raise AttributeError(f"module 'rex_bt' has no attribute {name!r}")
    return getattr(importlib.import_module(home), name)
