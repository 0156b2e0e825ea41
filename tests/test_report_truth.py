"""Issue 28 in the reports: the listing's evidence, the truth's verdict, `rex compare`'s column."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import pytest

from rex_bt.cli import main
from rex_bt.record.results import Outcome, RunResult, RunStats
from rex_bt.report import format_compare, format_stats
from rex_bt.report.listing import format_outcome
from rex_bt.run.config import RunConfig
from rex_bt.run.runner import run_world

WORLDS = Path(__file__).resolve().parent.parent / "worlds"
TRULY_PCT = 95.0


def _result(strategy: str, outcome: Outcome, pct: float) -> RunResult:
    stats = RunStats(clips=10, passed=10, extensions=0, excavated_pct=20.0, primary_pct=50.0,
                     strikes=0, min_clearance_m=0.15, target_exposed_pct=pct,
                     sim_time_s=600.0, tool_changes=1, ticks=100, model_disagreement_m=0.0,
                     true_exposed=pct >= TRULY_PCT)
    return RunResult("worlds/w.yaml", strategy, "keyhole", 0, outcome, "why", (), stats)


def _table(text: str) -> dict[str, dict[str, str]]:
    """The Figure 3-1 rows by strategy, cells by header (headers are split on 2+ spaces)."""
    lines = text.splitlines()
    head = next(k for k, line in enumerate(lines) if line.startswith("strategy"))
    names = [h for h in lines[head].split("  ") if h.strip()]
    names = [h.strip() for h in names]
    rows: dict[str, dict[str, str]] = {}
    for line in lines[head + 1:]:
        if not line.strip():
            break
        cells = [c.strip() for c in line.split("  ") if c.strip()]
        rows[cells[0]] = dict(zip(names, cells, strict=True))
    return rows


def test_compare_shows_claimed_and_true_side_by_side() -> None:
    """`rex compare`'s table: `outcome` and `truly exposed` columns, yes only at >= 95 %."""
    results = [_result("element", "exposed", 100.0), _result("sequence", "exposed", 40.0),
               _result("volume", "ambiguous", 100.0)]
    rows = _table(format_compare(results, paper_rows=False))
    assert {s: (r["outcome"], r["truly exposed"]) for s, r in rows.items()} == {
        "element": ("exposed", "yes"), "sequence": ("exposed", "no"),
        "volume": ("ambiguous", "yes")}


def test_rex_compare_truly_exposed_agrees_with_the_exposed_share(
        capsys: pytest.CaptureFixture[str]) -> None:
    """`rex compare` on twin lines: each strategy's truly-exposed cell is its exposed % >= 95."""
    status = main(["compare", str(WORLDS / "twin_lines.yaml"), "--rules", "keyhole"])
    rows = _table(capsys.readouterr().out)
    assert status in (0, 1)
    assert set(rows) == {"element", "sequence", "volume"}
    for strategy, row in rows.items():
        truly = float(row["exposed %"]) >= TRULY_PCT
        assert row["truly exposed"] == ("yes" if truly else "no"), strategy


def test_the_listing_gives_the_evidence_of_an_exposure() -> None:
    """The paper's world: the evidence line; the water line uncovered is ruled out by its axis."""
    result = run_world(WORLDS / "paper_example.yaml", RunConfig())
    assert result.outcome == "exposed"
    text = format_outcome(result)
    assert ("evidence: seen 4.0 in steel along x over 60 in; matches gas_main (4 in steel), "
            "confidence 1.00") in text
    evidence = result.exposure_evidence
    assert evidence is not None and evidence["matches"]
    assert [r["why"] for r in evidence["ruled_out"]] == ["runs along y, the target along x"]
    assert "  truly exposed       yes" in format_stats(result)


def test_the_stats_say_not_truly_exposed_below_95() -> None:
    """A run whose target is 94 % bare: the statistics say `truly exposed  no`."""
    result = _result("volume", "exposed", 94.0)
    assert "  truly exposed       no" in format_stats(result)
    assert "  truly exposed       yes" in format_stats(replace(
        result, stats=replace(result.stats, target_exposed_pct=95.0, true_exposed=True)))
