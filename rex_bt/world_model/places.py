"""Where a close view may belong: the map record it is likeliest of, the target far from belief."""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Protocol

from rex_bt.interface import Detection, Locate, Observation
from rex_bt.world.geometry import Cuboid
from rex_bt.world_model.identity import Place, TargetRecord, match
from rex_bt.world_model.matching import overlap_match
from rex_bt.world_model.objects import MIN_REACH_M, KnownObject


class ModelView(Protocol):
    """What these checks read of the world model (its class lives above them)."""

    target_name: str
    site: Cuboid
    objects: dict[str, KnownObject]
    records: dict[str, TargetRecord]
    drawn: KnownObject | None
    drawn_at: dict[str, tuple[Cuboid, float]]
    locate: Locate | None
    min_confidence: float
    search_reach_m: float

    def seen_as_target(self, seen: Observation | None) -> bool:
        """Whether a close view matches the target's record."""


def far_view_of_target(model: ModelView, det: Detection, name: str) -> bool:
    """Whether a close view may be the target's far from its belief.

    Within the search reach of the drawn line; anywhere with a locator (`_may_be` then holds
    it to the locator's reading).
    """
    if name != model.target_name or det.observed is None or model.drawn is None:
        return False
    target = model.objects.get(name)
    if target is not None and model.seen_as_target(target.seen):
        return False  # confirmed where it is: a like view elsewhere is another line
    reach = model.search_reach_m if model.locate is None else 2.0 * max(model.site.size)
    wide = replace(model.drawn, uncertainty_m=model.drawn.uncertainty_m + reach)
    return overlap_match(det, wide) is not None


def likeliest_record(model: ModelView, seen: Observation, box: Cuboid) -> str | None:
    """The map record a close view of a line in `box` is likeliest of, by kind and place.

    Each record whose kind the view matches is weighed by the view's likelihood ratio and
    how well `box` fits where that record is drawn (`identity.Place`): a clay tile drain
    drawn 8 in off explains a clay tile line better than a plastic main drawn 3 ft off.
    """
    best: tuple[float, str] | None = None
    for name, record in sorted(model.records.items()):
        kind = match(record, seen).confidence
        if kind < model.min_confidence or record.axis not in (0, 1) or name not in model.drawn_at:
            continue
        drawn, sigma = model.drawn_at[name]
        place = Place(drawn, sigma, record.axis, max(model.search_reach_m, MIN_REACH_M) + sigma,
                      model.site, model.locate if name == model.target_name else None)
        score = (math.log(kind / max(1.0 - kind, 1e-300))
                 + math.log(max(place.density(box), 1e-300)))
        if best is None or score > best[0]:
            best = (score, name)
    return best[1] if best is not None else model.target_name
