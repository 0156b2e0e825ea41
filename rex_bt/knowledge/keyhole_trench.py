"""The keyhole's auger trench in words and stretches: where the probe goes, how a layer reads."""

from __future__ import annotations

from rex_bt.knowledge.decisions import Decision
from rex_bt.knowledge.site_frame import TargetFrame
from rex_bt.knowledge.trench import AugerBlock, Span
from rex_bt.world.units import m_to_in
from rex_bt.world_model.model import WorldModel


def inches(length_m: float) -> str:
    """`12 in` for a length in metres, as the listing words it."""
    return f"{m_to_in(length_m):.0f} in"


def depths(z: Span, top_z: float) -> str:
    """`from 0 in to 20 in deep` for a z span (bottom, top) below the surface at `top_z`."""
    return f"from {inches(top_z - z[1])} to {inches(top_z - z[0])} deep"


def probe_stretch(blocks: list[AugerBlock], target: str, along: Span, length_m: float
                  ) -> Span | None:
    """The stretch nearest the trench's start where the auger reaches the target's zone.

    It takes the block's whole length when the rest would be shorter than the auger.
    """
    deep = sorted((b for b in blocks if target in b.stops_above
                   and b.along[1] - b.along[0] >= length_m - 1e-6), key=lambda b: b.along)
    if not deep:
        return None
    lo, hi = max(deep[0].along[0], along[0]), deep[0].along[1]
    return (lo, hi) if hi - lo < 2 * length_m else (lo, lo + length_m)

def probe_opened(blocks: list[AugerBlock], target: str, probe: Span) -> Span | None:
    """The across range the auger opens over the probe's whole stretch to the target's zone.

    The air knife works down from what the auger opened; a probe under soil cannot start.
    """
    return next((b.across for b in blocks if target in b.stops_above
                 and b.along[0] <= probe[0] + 1e-6 and probe[1] <= b.along[1] + 1e-6), None)


def auger_decision(model: WorldModel, frame: TargetFrame, b: AugerBlock, k: int,
                   probe: Span | None) -> Decision:
    """Auger layer `b`, the `k`th block, worded with where it lies and what it stops above."""
    top = model.floor_z_m()
    ends = f", down to the top of {', '.join(b.stops_above)}'s tolerance zone" if (
        b.stops_above) else ""
    beside = set(b.clear_of) - set(b.stops_above)
    clear = f"; clear of {', '.join(sorted(beside))}" if beside else ""
    in_probe = probe is not None and b.along[0] >= probe[0] - 1e-6 and (
        b.along[1] <= probe[1] + 1e-6)
    what = "the probe's stretch, as wide as the target's envelope allows" if in_probe else (
        f"{inches(b.across[1] - b.across[0])} wide over the target")
    why = (f"auger layer {b.layer}: {what}, {inches(b.along[0])} to {inches(b.along[1])} along "
           f"{frame.along_name}, {depths(b.z, top)}{ends}{clear}")
    return Decision("primary", f"trench layer {b.layer} / {k}", "keyhole::trench_layer", why,
                    frame.box(b.along, b.across, b.z), "down")
