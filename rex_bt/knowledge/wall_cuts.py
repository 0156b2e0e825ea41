"""Lines the scans missed that run along the trench (issue 29): cut across before the auger.

The keyhole's slit along the trench's middle uncovers every line that crosses the trench; a
line running parallel to it, beside the middle, is never met there, and the auger's trench
wall runs through it. Every such line (the risk prior's lines run the site, along x or y)
passes through the trench's cross-section, so where the trench would take the predicted strike
risk over the rulebook's budget the air knife first cuts a *cross slit*: a slice across the
whole trench, as wide as the auger will open it and as deep as it will dig, at its start.

What an air-knife cut uncovers is only the stub inside it. A line seen up close to run along x
or y (the camera tells a pipe from a block) is believed to run on through the site, as the
prior has it (`run_on`): the auger then keeps its zone from all of it, not just the stub.
"""

from __future__ import annotations

from collections.abc import Sequence

from rex_bt.knowledge.decisions import SLIT_RULE, Decision
from rex_bt.knowledge.keyhole_trench import depths, inches
from rex_bt.knowledge.planning import ToolSizes
from rex_bt.knowledge.risk import StrikeRisk, chance
from rex_bt.knowledge.rulebook import Rulebook
from rex_bt.knowledge.site_frame import TargetFrame
from rex_bt.knowledge.trench import AugerBlock
from rex_bt.world.geometry import Cuboid
from rex_bt.world_model.model import WorldModel

CROSS_REGION = "cross slit"
MIN_RUN_ON_M = 0.01  # an object this close to both site faces along its axis runs the site [m]


def trench_across(model: WorldModel, frame: TargetFrame, margin_m: float) -> tuple[float, float]:
    """The keyhole auger trench's across range: the target's section, `margin_m`, half its doubt.

    Half the uncertainty more: the trench the air knife cuts later centres on the truth.
    """
    target = model.target
    assert target is not None
    lo, hi = frame.across_range(target.bounds)
    half = (hi - lo) / 2 + margin_m + target.uncertainty_m / 2
    centre = (lo + hi) / 2
    site = frame.across_range(model.site)
    return max(centre - half, site[0]), min(centre + half, site[1])


def blocks_box(frame: TargetFrame, blocks: Sequence[AugerBlock],
               wide: tuple[float, float] | None = None) -> Cuboid | None:
    """The box holding the auger's planned blocks and the probe's `wide` span across (None: none).

    The auger's blocks are as wide as the auger, so they may reach past the trench's narrow
    range, and its probe's stretch opens as wide as the target's envelope: the cross slit
    spans what the auger would work, not just the narrow range.
    """
    if not blocks:
        return None
    spans = [b.across for b in blocks] + ([wide] if wide is not None else [])
    along = (min(b.along[0] for b in blocks), max(b.along[1] for b in blocks))
    across = (min(a for a, _ in spans), max(b for _, b in spans))
    z = (min(b.z[0] for b in blocks), max(b.z[1] for b in blocks))
    return frame.box(along, across, z)


def trench_rate(model: WorldModel, risk: StrikeRisk, trench: Cuboid,
                also_dug: tuple[Cuboid, ...] = ()) -> float:
    """The expected unreported lines the auger would meet in `trench`, `also_dug` dug first."""
    known = [o.bounds for o in model.objects.values()]
    dug = [*model.working_regions(), *risk.charged, *also_dug]
    return risk.command_rate(trench, known, dug, list(model.looks))


def cut_decision(model: WorldModel, frame: TargetFrame, trench: Cuboid | None,
                 risk: StrikeRisk | None, rules: Rulebook, tools: ToolSizes,
                 slit: Decision | None = None) -> Decision | None:
    """The non-destructive tool's cut across `trench` at its start, when the budget needs it.

    Args:
        model: what the supervisor believes (its objects, what is dug, the scans' looks).
        frame: the target's axes.
        trench: the box the auger will work: its length, width and depth (None: no auger).
        risk: the run's strike-risk ledger (None: no risk model, no cut).
        rules: the rulebook (`risk.max_strike_probability`, the budget; 1: none, no cut).
        tools: the tools' sizes (the cut is as long as the tool's element) and its label.
        slit: the slit along the middle, counted as dug (it is cut first).

    Returns:
        The cut, or None when the trench, the slit dug, keeps the run within the budget.
    """
    budget = rules.risk.max_strike_probability
    if trench is None or risk is None or budget >= 1.0:
        return None
    dug = (slit.domain,) if slit is not None and slit.domain is not None else ()
    rate = trench_rate(model, risk, trench, dug)
    predicted = chance(risk.rate + rate)
    if predicted <= budget:
        return None
    lo, hi = frame.along_range(trench)
    along = (lo, min(lo + tools.secondary[frame.along], hi))
    across = frame.across_range(trench)
    z = (trench.lo[2], trench.hi[2])
    why = (f"{tools.secondary_label} a slit across the trench, "
           f"{inches(across[1] - across[0])} wide and "
           f"{inches(along[1] - along[0])} along {frame.along_name} from {inches(along[0])}, "
           f"{depths(z, model.floor_z_m())}, before the auger: the trench would take the "
           f"predicted strike risk to {100 * predicted:.1f} %, over the budget of "
           f"{100 * budget:g} % (risk.max_strike_probability); a line the scans missed that "
           "runs along the trench is uncovered here, not struck")
    return Decision("secondary", CROSS_REGION, SLIT_RULE, why, frame.box(along, across, z),
                    "down")


def run_on(model: WorldModel) -> list[str]:
    """Uncovered lines seen to run along x or y are believed to run on through the site.

    An air-knife cut shows only the stub inside it; the prior's lines run the site. The target
    keeps its own belief (the work order and the exposure say where it runs).

    Returns:
        The names of the objects extended, in order.
    """
    site = model.site
    out = []
    for name, obj in sorted(model.objects.items()):
        axis = obj.seen.axis if obj.seen is not None else None
        if name == model.target_name or obj.status != "exposed" or axis not in (0, 1):
            continue
        assert axis is not None
        if (obj.bounds.lo[axis] <= site.lo[axis] + MIN_RUN_ON_M
                and obj.bounds.hi[axis] >= site.hi[axis] - MIN_RUN_ON_M):
            continue
        grown = obj.bounds.with_face(axis, 0, min(site.lo[axis], obj.bounds.lo[axis]))
        grown = grown.with_face(axis, 1, max(site.hi[axis], obj.bounds.hi[axis]))
        model.extend(name, grown)
        out.append(name)
    return out
