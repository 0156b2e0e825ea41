"""Which knowledge a rulebook asks for (`planner:`): the paper's, or the keyhole trench's."""

from __future__ import annotations

from rex_bt.knowledge.evaluation import Knowledge, Transition
from rex_bt.knowledge.keyhole import KeyholePlanner
from rex_bt.knowledge.planning import Planner, ToolSizes
from rex_bt.knowledge.risk import StrikeRisk
from rex_bt.knowledge.rulebook import Rulebook
from rex_bt.record.tally import Tally
from rex_bt.world_model.model import WorldModel


class KeyholeKnowledge(Knowledge):
    """The paper's evaluation, plus the keyhole rescan once the auger's trench is dug."""

    planner: KeyholePlanner

    def after_scan(self, model: WorldModel) -> Transition:
        """Count the scan against the map records it did not see, then the paper's rule 2."""
        self.planner.count_looks(model)
        return super().after_scan(model)

    def after_primary(self, model: WorldModel, region: str) -> Transition:
        """Rescan from the trench floor only where the closer view tightens the target."""
        if region != "top slice":
            rescan = self.planner.rescan_decision(model)
            if rescan is not None:
                return Transition("scan", rescan.rule, rescan.reason)
        return super().after_primary(model, region)


def make_knowledge(rules: Rulebook, tools: ToolSizes, tally: Tally,
                   risk: StrikeRisk | None = None) -> Knowledge:
    """The run's knowledge for this rulebook; the keyhole planner reads the run's `risk`."""
    if rules.planner == "keyhole":
        planner = KeyholePlanner(rules, tools, tally)
        planner.risk = risk  # where the trench needs a cross slit (issue 29)
        return KeyholeKnowledge(planner)
    return Knowledge(Planner(rules, tools, tally))
