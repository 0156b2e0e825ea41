"""Drive the knowledge against the simulated ground with instant tools (no arm, no tree)."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from rex_bt.interface import ScanCommand, WorkCommand, WorkPass
from rex_bt.knowledge.decisions import Decision
from rex_bt.knowledge.evaluation import Knowledge, Transition
from rex_bt.knowledge.planning import Planner, ToolSizes
from rex_bt.knowledge.rulebook import Rulebook, load_rulebook
from rex_bt.record.tally import Tally
from rex_bt.sim.site import SimulatedSite
from rex_bt.world.scenario import load_scenario
from rex_bt.world.scenario_types import Scenario
from rex_bt.world_model.model import WorldModel
from rex_bt.world_model.objects import Domain
from rex_bt.world_model.preplan import from_preplan

WORLDS = Path(__file__).resolve().parent.parent / "worlds"
# The paper's section 3.3, steps 3 to 12: (activity, operating domain)
PAPER_STEPS = [
    ("scan", "top surface"),
    ("primary", "top slice"),
    ("scan", "top slice floor"),
    ("primary", "origin corner"),
    ("primary", "far corner along x"),
    ("primary", "middle"),
    ("secondary", "origin corner / SELP box 1"),
    ("secondary", "far corner along x / SELP box 1"),
    ("secondary", "middle / SELP box 1"),
    ("secondary", "middle / SELP box 2"),
]


def sizes_of(scenario: Scenario) -> ToolSizes:
    """The tools' gross elements, as the runner builds them."""
    t = scenario.tools
    return ToolSizes(
        (t.primary.reach_x_m, t.primary.reach_y_m, t.primary.reach_z_m),
        (t.secondary.reach_x_m, t.secondary.reach_y_m, t.secondary.reach_z_m),
        t.primary.tolerance_m,
    )


def dry_run(
    world: str,
    rules: Rulebook | None = None,
    seed: int = 0,
    on_decision: Callable[[Decision, WorldModel], None] | None = None,
    on_transition: Callable[[Transition], None] | None = None,
) -> tuple[list[tuple[str, str]], str | None, WorldModel, SimulatedSite]:
    """Every (activity, region) the knowledge chooses, each domain worked in one instant pass.

    `on_decision` sees each excavation decision with the world model it was planned from;
    `on_transition` sees each evaluation's enabled path, the last one the stop.
    """
    scenario = load_scenario(WORLDS / world)
    site = SimulatedSite(scenario, seed)
    model = from_preplan(scenario.spec)
    knowledge = Knowledge(Planner(rules or load_rulebook(), sizes_of(scenario), Tally()))
    steps: list[tuple[str, str]] = []
    transition = knowledge.after_preplan()
    for _ in range(100):
        if on_transition is not None:
            on_transition(transition)
        if transition.path == "stop":
            return steps, transition.outcome, model, site
        if transition.path == "scan":
            d = knowledge.planner.plan_scan(model, 0.1)
            assert d.domain is not None
            site.send(ScanCommand(d.domain, ("magnetometer", "radar", "sonar"),
                                  d.domain.hi[2] + 0.1, 1.0))
            site.advance(1.0)
            report = site.poll()
            assert report is not None
            model.integrate(report.detections)  # type: ignore[union-attr]
            model.activate(Domain(d.region, "scan", d.domain, "down", "active", d.rule))
            model.complete_operating()
            steps.append(("scan", d.region))
            transition = knowledge.after_scan(model)
            continue
        decision = knowledge.plan(transition.path)
        assert decision is not None and decision.domain is not None
        if on_decision is not None:
            on_decision(decision, model)
        tool = "primary" if transition.path == "primary" else "secondary"
        site.send(WorkCommand(tool, decision.heading, decision.domain,  # type: ignore[arg-type]
                              (WorkPass(decision.domain, 1.0),)))
        site.advance(1.0)
        report = site.poll()
        assert report is not None
        model.integrate(report.exposed, exposed=True)  # type: ignore[union-attr]
        model.activate(Domain(decision.region, tool, decision.domain, decision.heading,
                              "active", decision.rule))
        model.complete_operating()
        steps.append((transition.path, decision.region))
        transition = (knowledge.after_primary(model, decision.region) if tool == "primary"
                      else knowledge.after_secondary(model))
    raise AssertionError("the knowledge did not stop within 100 activities")
