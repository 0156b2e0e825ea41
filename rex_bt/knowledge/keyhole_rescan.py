"""The keyhole's rescan from the auger trench's floor: where it fits, and whether it pays.

Once the auger is done, the scanner may look again from the trench floor, closer to the target:
only where its head fits between the walls with the housing's margin, and only when the closer
view would tighten the target by at least the rulebook's `rescan_gain`.
"""

from __future__ import annotations

from rex_bt.knowledge.decisions import Decision
from rex_bt.knowledge.keyhole_trench import inches
from rex_bt.knowledge.planning import ToolSizes
from rex_bt.world_model.model import WorldModel

SCAN_TRENCH_WALL_MARGIN_M = 0.15  # the scanner housing's clearance from the trench walls [m]


def floor_rescan(model: WorldModel, tools: ToolSizes, gain_m: float) -> tuple[Decision | None, str]:
    """The scan of the deepest auger floor, or why there is none.

    Args:
        model: the world model, with the auger's trench layers worked.
        tools: the tool sizes (the scanner's head, stand-off and accuracy).
        gain_m: how much tighter the closer view must know the target [m].

    Returns:
        The rescan decision and "", or None and the note saying why not ("" when there is no
        target or no trench floor yet).
    """
    target = model.target
    floors = [d.region for d in model.completed("primary") if d.name.startswith("trench")]
    if target is None or not floors:
        return None, ""
    floor = min(floors, key=lambda r: (r.lo[2], -r.volume))
    head_x, head_y = tools.scanner_head_m
    fits = (floor.size[0] >= head_x + 2 * SCAN_TRENCH_WALL_MARGIN_M
            and floor.size[1] >= head_y + 2 * SCAN_TRENCH_WALL_MARGIN_M)
    range_m = floor.lo[2] + tools.scanner_standoff_m - target.bounds.hi[2]
    expected = 3.0 * tools.sensor_accuracy_per_m * max(range_m, 0.05)
    if not fits:
        return None, (f"no rescan: the scanner head ({inches(head_x)} x {inches(head_y)}) does "
                      f"not fit the {inches(min(floor.size[0], floor.size[1]))} trench")
    if target.uncertainty_m - expected < gain_m:
        return None, (f"no rescan: from the trench floor the target would be known to "
                      f"{inches(expected)}, not {inches(gain_m)} better")
    domain = floor.inflated(-SCAN_TRENCH_WALL_MARGIN_M).with_face(2, 0, floor.lo[2] - 0.001)
    domain = domain.with_face(2, 1, floor.lo[2])
    return Decision(
        "scan", "trench floor", "keyhole::rescan",
        f"scan the trench floor {inches(-floor.lo[2])} down: closer, the target is known to "
        f"{inches(expected)} instead of {inches(target.uncertainty_m)}", domain, "down"), ""
