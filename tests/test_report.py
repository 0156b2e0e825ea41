"""The listing, statistics and Figure 3-1 formatting, on hand-built results like the paper's."""

from __future__ import annotations

from dataclasses import replace

import pytest

from rex_bt.record.results import RunResult, RunStats, Step
from rex_bt.report import (
    PAPER_FIGURE_3_1,
    check_claims,
    compare_as_json,
    field_goal_line,
    format_compare,
    format_duration,
    format_length,
    format_listing,
    format_report,
    format_stats,
    result_from_json,
)
from rex_bt.world.scenario_types import Site
from rex_bt.world.units import FT_M

# The paper's section 3.3 listing, as the runner would report it.
PAPER_STEPS = (
    ("start", "", "Initialize the control structure, and welcome the user.", "start"),
    ("preplan", "target", "Obtain the target object as it was preplanned.", "preplan.target"),
    ("scan", "site surface", "Scan the top surface; the obstruction is detected.", "scan.first"),
    ("primary", "top slice", "Cut the top slice: the closest object is deeper than 18 in.",
     "primary.top_slice"),
    ("scan", "site surface", "Scan again for more accurate object locations.", "scan.after_slice"),
    ("primary", "origin corner", "Excavate along the target to below it.", "primary.corner"),
    ("primary", "far corner x", "The origin corner stops at the obstruction; dig the other corner.",
     "primary.corner"),
    ("primary", "middle x", "Excavate between the corners to just above the obstruction.",
     "primary.middle"),
    ("secondary", "origin corner", "Advance the face beyond the back face of the target.",
     "secondary.advance"),
    ("secondary", "far corner x", "Excavate around the target from the far corner.",
     "secondary.advance"),
    ("secondary", "middle x", "Excavate around and beneath the obstruction.", "secondary.selp"),
    ("secondary", "under obstruction", "Excavate under the obstruction toward the target.",
     "secondary.selp"),
    ("stop", "", "The excavations extend along the length of the target: complete.",
     "stop.exposed"),
)


def paper_steps() -> tuple[Step, ...]:
    """Build the paper's 13 steps, 2 minutes apart."""
    return tuple(Step(n, a, r, why, rule, 120.0 * (n - 1))
                 for n, (a, r, why, rule) in enumerate(PAPER_STEPS, start=1))


def paper_result(strategy: str = "volume", **stats: float | int | None) -> RunResult:
    """Build a result like the paper's example run under `strategy`."""
    row = PAPER_FIGURE_3_1[strategy]
    base = RunStats(clips=row.clips, passed=row.passed, extensions=row.extensions,
                    excavated_pct=79.04, primary_pct=72.31, strikes=0,
                    min_clearance_m=0.1524, target_exposed_pct=100.0, sim_time_s=1470.0,
                    tool_changes=2, ticks=812, model_disagreement_m=0.0127)
    return RunResult("worlds/paper_example.yaml", strategy, "paper1985", 0, "exposed",
                     "the excavations run the target's length and it is exposed", paper_steps(),
                     replace(base, **stats))  # type: ignore[arg-type]


def test_listing_numbers_the_paper_steps() -> None:
    """The listing shows all 13 steps, numbered, with the paper's activity titles and the rules."""
    text = format_listing(paper_result())
    assert text.splitlines()[0] == ("REX run: worlds/paper_example.yaml  strategy volume  "
                                    "rulebook paper1985  seed 0")
    assert " 1. Start  [t 0:00:00, rule start]" in text
    assert " 4. Primary Excavation - top slice  [t 0:06:00, rule primary.top_slice]" in text
    assert "13. Stop  [t 0:24:00, rule stop.exposed]" in text
    assert "    Cut the top slice: the closest object is deeper than 18 in." in text
    assert text.count("Secondary Excavation") == 4


def test_stats_show_every_figure() -> None:
    """The statistics list the paper's five figures and ours, clearance in inches and meters."""
    text = format_stats(paper_result())
    for expected in ("clips               23", "passed              21", "extensions          1",
                     "excavated           79.0 % of the site",
                     "primary             72.3 % of the excavated soil", "strikes             0",
                     "min clearance       6.0 in (0.152 m)", "target exposed      100.0 %",
                     "simulated time      0:24:30", "tool changes        2",
                     "ticks               812",
                     "model disagreement  0.5 in (0.013 m)"):
        assert expected in text
    assert "field goal" not in text


def test_stats_unknown_clearance() -> None:
    """A run where the primary never worked shows its clearance as n/a, with the reason."""
    text = format_stats(paper_result(min_clearance_m=None, model_disagreement_m=None))
    assert "min clearance       n/a (the primary never worked)" in text


def test_field_goal_line_on_a_3x4_ft_site() -> None:
    """A 3 x 4 ft site gets the field-goal line: 24.5 min is 82% of the paper's 30 min."""
    site = Site(3 * FT_M, 4 * FT_M, 4 * FT_M)
    line = field_goal_line(paper_result(), site)
    assert line == "field goal: 30 min for 3x4x4 ft; this run: 24.5 min (82% of the goal)"
    assert line in format_stats(paper_result(), site)
    assert field_goal_line(paper_result(), Site(4 * FT_M, 3 * FT_M, 4 * FT_M)) == line
    assert field_goal_line(paper_result(), Site(5 * FT_M, 5 * FT_M, 5 * FT_M)) is None
    halted = replace(paper_result(), outcome="halted")
    assert field_goal_line(halted, site) == line + ", but the run ended halted"


def test_report_joins_listing_outcome_stats() -> None:
    """The full report is the listing, the outcome line and the statistics, in that order."""
    text = format_report(paper_result())
    outcome = "outcome: exposed - the excavations run the target's length and it is exposed"
    assert text.index("13. Stop") < text.index(outcome) < text.index("statistics")


@pytest.mark.parametrize(("seconds", "text"), [(0, "0:00:00"), (59.6, "0:01:00"),
                                               (3725, "1:02:05"), (float("inf"), "n/a")])
def test_format_duration(seconds: float, text: str) -> None:
    """Durations print as h:mm:ss rounded to the second."""
    assert format_duration(seconds) == text


def test_format_length() -> None:
    """Lengths print in inches with meters beside them."""
    assert format_length(0.1524) == "6.0 in (0.152 m)"
    assert format_length(None) == "n/a"


def test_json_round_trip() -> None:
    """`result_from_json` inverts `as_json` exactly for values already rounded."""
    result = paper_result()
    assert result_from_json(result.as_json()) == result


def test_compare_shows_paper_rows_and_claims() -> None:
    """Figure 3-1 lists the strategies in the paper's order with its figures in parentheses."""
    results = [paper_result(name) for name in ("volume", "element", "sequence")]
    text = format_compare(results)
    lines = text.splitlines()
    assert "the paper's example data run" in lines[0]
    rows = [line for line in lines if line.split(" ")[0] in PAPER_FIGURE_3_1]
    assert [row.split()[0] for row in rows] == ["element", "sequence", "volume"]
    assert rows[0].split()[1:11] == ["535", "(535)", "396", "(396)", "3", "(3)", "79.0", "(79)",
                                     "72.3", "(72)"]
    order = "element > sequence > volume"
    assert f"claim: clips strictly decrease {order}: yes (535 > 165 > 23)" in text
    assert f"claim: passed strictly decrease {order}: yes (396 > 156 > 21)" in text
    assert "claim: excavated_pct agree within 0.5 points: yes" in text


def test_compare_without_paper_rows() -> None:
    """Off the paper's world the table shows no paper figures."""
    text = format_compare([paper_result(n) for n in PAPER_FIGURE_3_1], paper_rows=False)
    assert "(535)" not in text and "paper's" not in text


def test_claims_fail_when_strategies_disagree() -> None:
    """Equal clips or excavations more than 0.5 points apart break the paper's claims."""
    results = [paper_result("element"), paper_result("sequence", clips=23),
               paper_result("volume", excavated_pct=80.0)]
    holds = {c.text.split()[0]: c.holds for c in check_claims(results)}
    assert holds == {"clips": False, "passed": True, "excavated_pct": False, "primary_pct": True}
    text = format_compare(results)
    assert "claim: clips strictly decrease element > sequence > volume: NO" in text


def test_compare_json_orders_runs() -> None:
    """The comparison's JSON has the runs in strategy order and every claim."""
    doc = compare_as_json([paper_result(n) for n in ("volume", "sequence", "element")])
    assert [r["strategy"] for r in doc["runs"]] == ["element", "sequence", "volume"]
    assert all(c["holds"] for c in doc["claims"]) and len(doc["claims"]) == 4


def test_an_unknown_statistic_is_null_in_the_json_and_reads_back_unknown() -> None:
    """A NaN (a log whose header names no valid site) is written null, never NaN (issue 22)."""
    import json
    import math

    from rex_bt.report.replay import result_from_json

    doc = paper_result(excavated_pct=math.nan).as_json()
    text = json.dumps(doc, allow_nan=False)  # raises on NaN or Infinity
    assert json.loads(text)["stats"]["excavated_pct"] is None
    assert math.isnan(result_from_json(doc).stats.excavated_pct)


def test_no_infinity_anywhere_in_the_json() -> None:
    """An infinite value anywhere in a result (a fuzzed log's evidence) is written null."""
    import json
    import math
    from dataclasses import replace

    result = replace(paper_result(model_disagreement_m=math.inf),
                     exposure_evidence={"confidence": math.inf, "bare_m": [[0.0, math.inf]]})
    doc = json.loads(json.dumps(result.as_json(), allow_nan=False))
    assert doc["stats"]["model_disagreement_m"] is None
    assert doc["exposure_evidence"] == {"confidence": None, "bare_m": [[0.0, None]]}


SHARES = {"primary": 40.0, "secondary": 60.0}


def test_each_tools_share_is_listed_by_its_label_only_when_reported() -> None:
    """A world with a tool beyond the paper's lists each tool's share by label; others do not."""
    assert "by tool" not in format_stats(paper_result())
    text = format_stats(paper_result(removed_pct_by_tool=SHARES))
    assert "by tool             auger 40.0 %, air knife 60.0 %" in text


def test_the_json_leaves_the_shares_out_unless_reported() -> None:
    """The paper's tools alone: no shares in the JSON (its bytes unchanged); else rounded."""
    assert "removed_pct_by_tool" not in paper_result().as_json()["stats"]
    shares = paper_result(removed_pct_by_tool={"vacuum": 1 / 3}).as_json()["stats"]
    assert shares["removed_pct_by_tool"] == {"vacuum": 0.3333}
    back = result_from_json(paper_result(removed_pct_by_tool=SHARES).as_json())
    assert back.stats.removed_pct_by_tool == SHARES


def test_compare_has_a_column_per_reported_tool() -> None:
    """Figure 3-1 gains a column per tool by label when a run reports the tools' shares."""
    plain = format_compare([paper_result(s) for s in ("element", "sequence", "volume")])
    assert "air knife %" not in plain
    text = format_compare([paper_result(s, removed_pct_by_tool=SHARES)
                           for s in ("element", "sequence", "volume")])
    header = next(line for line in text.splitlines() if line.startswith("strategy"))
    assert header.endswith("risk %  auger %  air knife %")
def test_tool_floor_is_listed_and_compared_beside_the_floor(
        capsys: pytest.CaptureFixture[str]) -> None:
    """Issue 24: the listing and `rex compare` show the tool floor next to the floor."""
    from rex_bt.cli import main

    assert main(["run", "worlds/paper_example.yaml"]) == 0
    listing = capsys.readouterr().out
    assert "  tool floor          14.6 % of the site (excavated 4.9x)" in listing
    assert listing.index("  floor   ") < listing.index("  tool floor")
    assert main(["compare", "worlds/paper_example.yaml"]) == 0
    table = capsys.readouterr().out
    assert "floor %  tool floor %" in table
