"""The world model at the preplan: the utility map's records only, before any scan."""

from __future__ import annotations

from rex_bt.world.scenario_types import FERROUS_MATERIALS, SiteSpec
from rex_bt.world_model.identity import TargetRecord
from rex_bt.world_model.model import WorldModel
from rex_bt.world_model.objects import KnownObject


def from_preplan(spec: SiteSpec, map_search_m: float = 0.0,
             min_confidence: float = 0.9, search_reach_m: float = 0.0) -> WorldModel:
    """The preplan: the utility map's records only, suspected, with the map's uncertainty."""
    model = WorldModel(spec.site.bounds, spec.target_name, map_search_m)
    model.min_confidence = min_confidence
    model.search_reach_m = search_reach_m
    model.mapped = frozenset(rec.name for rec in spec.utility_map.records)
    model.records = {rec.name: TargetRecord.of(rec) for rec in spec.utility_map.records}
    model.drawn_at = {rec.name: (rec.bounds, rec.uncertainty_m)
                      for rec in spec.utility_map.records}
    for rec in spec.utility_map.records:
        model.objects[rec.name] = KnownObject(
            rec.name, rec.role, rec.bounds, rec.uncertainty_m, "suspected", "map",
            rec.material in FERROUS_MATERIALS,
        )
        if rec.name == spec.target_name:
            model.record = TargetRecord.of(rec)
            model.drawn = model.objects[rec.name]
    return model
