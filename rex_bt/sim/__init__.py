"""The simulated ground: truth, soil, sensors (never imported by the tree, rules or planners)."""

from rex_bt.sim.errors import SimulationError
from rex_bt.sim.metrics import GroundMetrics
from rex_bt.sim.site import SimulatedSite
from rex_bt.sim.soil import SoilGrid

__all__ = ["GroundMetrics", "SimulatedSite", "SimulationError", "SoilGrid"]
