"""Tests of what the re-park fallback works again (knowledge.repark): the episode's own plans."""

from __future__ import annotations

from rex_bt.knowledge.decisions import Decision
from rex_bt.knowledge.fallbacks import Attempt
from rex_bt.knowledge.repark import repark_origin, repark_plans, repark_reason
from rex_bt.world.geometry import Cuboid

DOMAIN = Cuboid((0.0, 0.0, -1.0), (1.0, 0.5, 0.0))
UNDONE = (Cuboid((0.5, 0.0, -1.0), (1.0, 0.5, -0.5)),)
FIRST = Decision("secondary", "zone 1", "keyhole::zone", "clear the zone", DOMAIN, "+y")
LEVEL = Decision("secondary", "zone 1", "fallback::secondary_heading", "level", DOMAIN, "down")


def _chain() -> list[Attempt]:
    return [Attempt("secondary", FIRST.rule, "secondary cannot work the zone 1 (clearance): x",
                    FIRST, UNDONE),
            Attempt("secondary", LEVEL.rule, "secondary cannot work the zone 1 (clearance)",
                    LEVEL, UNDONE),
            Attempt("secondary", LEVEL.rule, "again", LEVEL, UNDONE)]


def test_the_plans_to_work_again_are_the_episodes_own_over_what_was_left_undone() -> None:
    """The first plan, then each alternative once, every one cut to the undone rest."""
    plans = repark_plans(_chain(), "secondary")
    assert [(p.rule, p.heading) for p in plans] == [("keyhole::zone", "+y"),
                                                   ("fallback::secondary_heading", "down")]
    assert all(p.domain == UNDONE[0] for p in plans)


def test_only_a_plan_that_would_end_unreachable_is_moved_for() -> None:
    """Another activity's episode, or one ending not_found, has no plan to work elsewhere."""
    assert repark_origin(_chain(), "primary") is None
    lost = [Attempt("secondary", FIRST.rule, "x", FIRST, UNDONE, outcome="not_found")]
    assert repark_origin(lost, "secondary") is None and repark_plans(lost, "secondary") == []


def test_the_reason_says_why_where_to_and_what_it_costs() -> None:
    """The first clause of the failure, the place in ft/in, its heading, the drive and time."""
    text = repark_reason("air knife", "secondary cannot work the zone 1 (clearance): "
                         "soil", (-1.2192, 0.9144), 45.0, 1.5, 600.0)
    assert text == ("secondary cannot work the zone 1 (clearance), from where the truck is; the "
                    "reach map and a plan show the air knife works it from x -4 ft, y 3 ft "
                    "facing 45 deg (1.5 m away): stow the arm, move the truck (10 min), "
                    "re-register the site from there and go on")


def test_an_episode_begun_by_a_verdict_moves_for_its_first_plan_with_a_domain() -> None:
    """A length no rule can clear (no plan), then a trench that failed: the trench is worked."""
    verdict = Attempt("secondary", "secondary_eval::uncleared", "no rule can clear the target")
    trench = Attempt("secondary", LEVEL.rule, "secondary cannot work the trench (clearance)",
                     LEVEL, UNDONE)
    assert repark_origin([verdict, trench], "secondary") is trench
