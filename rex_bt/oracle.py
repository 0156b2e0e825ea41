"""The truth a simulated ground can tell and a real one cannot: an optional view for the report.

The supervisor never reads it (`tests/test_layers.py`). The wiring asks a ground for its oracle
(`oracle_of`); the result's truth metrics, the viewer's ghost of the true objects and the soil
drawn in the browser come from it, and a ground without one (a replay of a log, a real site)
gives a result whose truth is unknown.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping
from typing import Protocol, runtime_checkable

import numpy as np
import numpy.typing as npt

from rex_bt.world.geometry import Cuboid


class SoilView(Protocol):
    """What a viewer reads of the soil: a grid of cells, who removed each, what fills it."""

    shape: tuple[int, ...]  # cells along x, y, z
    origin_m: tuple[float, float, float]  # the grid's lowest corner, site frame [m]
    resolution_m: float  # cell edge [m]

    @property
    def removed_by(self) -> npt.NDArray[np.uint8]:
        """Per cell: 0 where the soil (or object) is still in place, else the removing tool."""

    @property
    def object_id(self) -> npt.NDArray[np.int16]:
        """Per cell: 0 for soil, else the object's id."""

    @property
    def excavated_m3(self) -> float:
        """Soil removed so far [m^3]."""


class FloorFigures(Protocol):
    """The least soil and time any plan needs to expose the target (the floor)."""

    @property
    def pct(self) -> float:
        """The floor's soil, as a share of the site's volume [%]."""

    @property
    def time_s(self) -> float:
        """The floor's least time [s]."""

    @property
    def tool_pct(self) -> float | None:
        """The narrowest trench these tools can cut, as a share of the site's volume [%]."""


class StruckObject(Protocol):
    """The true object a run's first strike touched."""

    @property
    def name(self) -> str:
        """The object's name in the world file."""


class TruthMetrics(Protocol):
    """What really happened to the ground so far (the statistics the supervisor cannot know)."""

    @property
    def excavated_pct(self) -> float:
        """Soil removed, as a share of the site's volume [%]."""

    @property
    def primary_pct(self) -> float:
        """The destructive tool's share of the soil removed [%]."""

    @property
    def strikes(self) -> int:
        """Destructive passes that touched a true object."""

    @property
    def removed_m3_by_tool(self) -> Mapping[str, float]:
        """Soil removed by each excavating tool [m^3] (issue 23)."""

    @property
    def strikes_by_cause(self) -> Mapping[str, int]:
        """Strikes by cause: `planner`, `misplaced`, `undetected`."""

    @property
    def min_primary_clearance_m(self) -> float:
        """The closest a destructive pass came to any true object [m]; inf if none ran."""

    @property
    def target_exposed_pct(self) -> float:
        """The share of the target's exposure shell (top and long sides) cleared [%]."""

    @property
    def floor(self) -> FloorFigures | None:
        """The floor of this world, when it has one."""

    @property
    def first_strike(self) -> StruckObject | None:
        """The truth of the first strike, when there was one."""


@runtime_checkable
class TruthOracle(Protocol):
    """A ground that knows its own truth (the simulator): metrics, true objects, soil."""

    def metrics(self) -> TruthMetrics:
        """What really happened so far.

        Returns:
            The truth's statistics (`TruthMetrics`).
        """

    def true_object_bounds(self) -> dict[str, Cuboid]:
        """Every buried object's true box, by name.

        Returns:
            Object name -> its true box in the site frame [m].
        """

    @property
    def soil(self) -> SoilView:
        """The soil as it really is."""


BeliefZones = Callable[[], tuple[Cuboid, ...]]  # where the supervisor believes objects are


@runtime_checkable
class BeliefWatcher(Protocol):
    """A ground that tells a planner's strike from a sensing one by what the supervisor believed."""

    def watch_beliefs(self, zones: BeliefZones | None) -> None:
        """Read `zones()` at each strike: the believed objects, grown by the tool's tolerance.

        Args:
            zones: returns the believed zones when called; None stops the watching.
        """


def _chain(ground: object) -> Iterator[object]:
    """The ground, then the ground each wrapper passes on to (its `inner`); never a loop."""
    for _ in range(8):
        if ground is None:
            return
        yield ground
        ground = getattr(ground, "inner", None)


def oracle_of(ground: object) -> TruthOracle | None:
    """The ground's truth when it has one (the simulator); None for any other ground.

    A wrapper that passes everything on to an `inner` ground (a transcript recorder) tells its
    inner ground's truth.

    Args:
        ground: a `Ground` implementation.

    Returns:
        The ground (or the one it wraps), typed as its oracle, or None when it tells no truth.
    """
    return next((g for g in _chain(ground) if isinstance(g, TruthOracle)), None)


def belief_watcher_of(ground: object) -> BeliefWatcher | None:
    """The ground (or the one it wraps) that counts strikes by cause, if any.

    Args:
        ground: a `Ground` implementation.

    Returns:
        The watcher, or None when no ground in the chain counts causes.
    """
    return next((g for g in _chain(ground) if isinstance(g, BeliefWatcher)), None)
