"""The tool registry: each tool the arm can carry, named once (issue 23).

A `ToolSpec` row says what the tool is (destructive or not, its working element), how the arm
carries it (its links in the URDF, its local planner), how the rest of REX shows it (label,
colour) and what a world file gets when it does not say (`ExcavatorDefaults`). Every list of
tools in `robot/` and `rex_bt/` derives from `TOOLS`; a new tool is one row here, its local
planner module and its parts in `urdf/generate_rex_arm.py`.

Activities are not tools: the supervisor's scan, primary and secondary activities each have a
default tool (`DEFAULT_TOOL_OF`), and a rule may put another non-destructive tool in the
secondary activity's place.

This module imports nothing heavy (no pinocchio, no coal): the world loader and the supervisor's
vocabulary read it at start-up. `robot.tools.planners` imports a tool's planner when it is used.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Final, Literal

from robot.errors import UnknownTool

ToolName = Literal["scanner", "primary", "secondary", "vacuum"]  # TOOLS' keys, for type checks
IN_M: Final = 0.0254  # one inch [m]


@dataclass(frozen=True)
class ExcavatorDefaults:
    """What a world file's `tools: <name>:` section gets for each key it leaves out (SI)."""

    kind: str  # the world file's `kind:`, e.g. "auger", "air_knife"
    reach_m: tuple[float, float, float]  # the gross element x, y, depth [m] (paper 2.4.1)
    rate_m3_s: float  # soil removal rate while cutting [m^3/s]
    tolerance_m: float  # closest the tool may be commanded to a known object [m]


@dataclass(frozen=True)
class ToolSpec:
    """One tool: what it is, how the arm carries it, how REX shows it."""

    name: ToolName  # the key in a world's `tools:`, in commands, events and the soil grid
    label: str  # how the listing, plot, viewer and campaign tables name it
    colour: str  # "#rrggbb", in the plot and the viewer's legend
    element: str  # the working element, in words
    destructive: bool  # it damages what it touches: strikes count, tolerance zones hold
    shank_links: tuple[str, ...]  # URDF links that must stay in free space
    cutter_links: tuple[str, ...]  # URDF links of the cutting zone (may cut soil)
    planner: str  # the module of its local planner (`plan_passes`), imported when used
    excavator: ExcavatorDefaults | None = None  # None: it removes no soil (the scanner)
    fitted: bool = True  # on every truck; False: only where a world's `tools:` names it

    @property
    def fault_kind(self) -> str:
        """The fault kind (world file, `--fault`) that fails this tool."""
        return f"{self.name}_fault"


TOOLS: Final[dict[str, ToolSpec]] = {spec.name: spec for spec in (
    ToolSpec("scanner", "scanner", "#3070d0", "sensor array (magnetometer, radar, sonar)",
             False, ("scanner", "scanner_head"), (), "robot.tools.scanner"),
    # the paper's primary excavator: an auger (fast, coarse, destructive)
    ToolSpec("primary", "auger", "#d04020", "auger flights", True, ("primary",),
             ("primary_cutter",), "robot.tools.primary",
             ExcavatorDefaults("auger", (12 * IN_M, 12 * IN_M, 6 * IN_M), 0.003, 6 * IN_M)),
    # the paper's secondary excavator: the air knife (slow, fine, touches pipes harmlessly)
    ToolSpec("secondary", "air knife", "#20a060", "supersonic air jet", False, ("secondary",),
             ("secondary_cutter",), "robot.tools.secondary",
             ExcavatorDefaults("air_knife", (4 * IN_M, 4 * IN_M, 4 * IN_M), 0.0005, 0.0)),
    # A vacuum excavator (issue 23), on a truck whose world names it (`tools: {vacuum: {}}`): an
    # air lance loosens the soil inside a suction nozzle that carries it off; non-destructive.
    # Rate: an air-vacuum unit digs a 12 x 12 in pothole 5 ft deep (0.142 m^3) in 3 to 7 min,
    # 0.00034 to 0.00079 m^3/s (Envirocore, "Soil Vacuuming / Vacuum Excavation Services", the
    # VACMASTERS 1000 air knife with vacuum); 0.00075 m^3/s, the fast end, 1.5 x the air knife.
    # Head: the 8 in suction tube of hydro-excavation (Cross & Sons, "Hydro Excavation"); a pass
    # works 6 in below the nozzle (the lance "only works for several inches below it", ibid.).
    ToolSpec("vacuum", "vacuum excavator", "#e0a020", "air lance in a suction nozzle", False,
             ("vacuum",), ("vacuum_cutter",), "robot.tools.vacuum",
             ExcavatorDefaults("vacuum", (8 * IN_M, 8 * IN_M, 6 * IN_M), 0.00075, 0.0),
             fitted=False),
)}
DEFAULT_TOOL_OF: Final[dict[str, ToolName]] = {  # activity -> the tool it plans for
    "scan": "scanner", "primary": "primary", "secondary": "secondary"}
EXCAVATORS: Final = tuple(n for n, s in TOOLS.items() if s.excavator is not None)
DESTRUCTIVE: Final = frozenset(n for n, s in TOOLS.items() if s.destructive)
NON_DESTRUCTIVE_EXCAVATORS: Final = tuple(n for n in EXCAVATORS if n not in DESTRUCTIVE)
# the soil grid's removed-by code of each excavating tool (0: not removed), in registry order
REMOVED_BY_CODE: Final = {name: code for code, name in enumerate(EXCAVATORS, start=1)}
LINKS: Final = {n: (s.shank_links, s.cutter_links) for n, s in TOOLS.items()}
LABELS: Final = {n: s.label for n, s in TOOLS.items()}
COLOURS: Final = {n: s.colour for n, s in TOOLS.items()}
FAULT_OF_TOOL: Final = {n: s.fault_kind for n, s in TOOLS.items()}


def tool_spec(name: str) -> ToolSpec:
    """The registry's row for `name`.

    Args:
        name: a tool name (a key of `TOOLS`).

    Returns:
        Its `ToolSpec`.

    Raises:
        UnknownTool: `name` is not registered (the message lists the tools).
    """
    spec = TOOLS.get(name)
    if spec is None:
        raise UnknownTool(name, TOOLS)
    return spec


def label_of(name: str) -> str:
    """How REX names a tool to a person: its label, or the name itself if it is unknown.

    Args:
        name: a tool name ("" for no tool).

    Returns:
        The registry's label, else `name` unchanged (old logs may hold names since removed).
    """
    spec = TOOLS.get(name)
    return spec.label if spec is not None else name
