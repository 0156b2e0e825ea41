"""Campaign summary statistics against hand computations."""

from __future__ import annotations

import math

import pytest

from rex_bt.campaign.execute import ROW_FIELDS, STAT_FIELDS
from rex_bt.campaign.summary import (
    Estimate,
    estimate,
    summarize,
    summary_csv,
    summary_markdown,
    t_critical,
)


def _row(strategy: str, outcome: str = "exposed", **stats: float | None) -> dict[str, object]:
    row: dict[str, object] = dict.fromkeys(ROW_FIELDS)
    row.update(world="w.yaml", strategy=strategy, rulebook="paper1985", seed=0, outcome=outcome)
    if outcome != "error":
        row.update(dict.fromkeys(STAT_FIELDS, 0))
        row.update(stats)
    return row


@pytest.mark.parametrize(("df", "table"), [(1, 12.706), (2, 4.303), (4, 2.776), (10, 2.228),
                                           (30, 2.042), (120, 1.980)])
def test_t_critical_matches_the_printed_table(df: int, table: float) -> None:
    """The two-sided 95% Student-t critical values agree with a printed t-table to 3 decimals."""
    assert t_critical(df) == pytest.approx(table, abs=6e-4)


def test_estimate_is_mean_plus_minus_t_s_over_root_n() -> None:
    """For 1, 2, 3, 4 the interval is 2.5 ± 3.1824·√(5/3)/2, computed by hand."""
    e = estimate([1.0, 2.0, 3.0, 4.0])
    half = 3.182446 * math.sqrt(5.0 / 3.0) / 2.0  # = 2.05426
    assert (e.n, e.mean) == (4, 2.5)
    assert e.lo == pytest.approx(2.5 - half, abs=1e-5)
    assert e.hi == pytest.approx(2.5 + half, abs=1e-5)


def test_estimate_of_one_value_has_no_interval_and_of_none_no_mean() -> None:
    """One value gives a mean without an interval; no values give neither."""
    assert estimate([7.0]) == Estimate(1, 7.0, None, None)
    assert estimate([]).mean is None


def test_summary_groups_counts_outcomes_and_skips_failed_and_missing_values() -> None:
    """Per strategy: runs and outcomes count every row, statistics skip errors and Nones."""
    rows = [
        _row("volume", excavated_pct=70.0, strikes=1, min_clearance_m=0.2),
        _row("volume", excavated_pct=80.0, strikes=2, min_clearance_m=None),
        _row("volume", outcome="not_found", excavated_pct=90.0, strikes=0, min_clearance_m=0.4),
        _row("volume", outcome="error"),
        _row("element", excavated_pct=50.0),
    ]
    element, volume = summarize(rows)
    assert (element.strategy, element.runs, volume.strategy, volume.runs) == (
        "element", 1, "volume", 4)
    assert volume.outcomes == {"exposed": 2, "not_found": 1, "unreachable": 0, "halted": 0,
                               "ambiguous": 0, "struck": 0, "error": 1}
    assert volume.strikes_total == 3
    exc = volume.stats["excavated_pct"]
    half = 4.302653 * 10.0 / math.sqrt(3.0)  # s of 70, 80, 90 is 10
    assert (exc.n, exc.mean) == (3, 80.0)
    assert (exc.lo, exc.hi) == (pytest.approx(80.0 - half, abs=1e-4), 100.0)  # clipped at 100 %
    clearance = volume.stats["min_clearance_m"]
    assert (clearance.n, clearance.mean) == (2, pytest.approx(0.3))
    assert element.stats["excavated_pct"].lo is None


def test_summary_files_carry_the_same_numbers() -> None:
    """The CSV has a line per group with n/mean/lo95/hi95 columns; the table shows mean [lo, hi]."""
    rows = [_row("volume", excavated_pct=v) for v in (70.0, 80.0, 90.0)]
    lines = summary_csv(summarize(rows)).splitlines()
    header, line = lines[0].split(","), lines[1].split(",")
    assert len(lines) == 2
    got = dict(zip(header, line, strict=True))
    assert (got["strategy"], got["runs"], got["exposed"]) == ("volume", "3", "3")
    assert got["excavated_pct_mean"] == "80"
    assert float(got["excavated_pct_lo95"]) == pytest.approx(80 - 24.8414, abs=1e-3)
    table = summary_markdown(summarize(rows))
    assert "| excavated_pct | 80 [55.16, 100] |" in table  # clipped to 0..100 %
    assert "Student-t" in table


def test_the_tables_show_each_reported_tools_share_by_label() -> None:
    """Rows with tools' shares give a `<label> % of removed soil` line and CSV columns."""
    rows = [_row("volume"), _row("volume"), _row("element")]
    rows[0]["removed_pct_by_tool"] = {"primary": 30.0, "secondary": 70.0}
    rows[1]["removed_pct_by_tool"] = {"primary": 50.0, "secondary": 50.0}
    groups = summarize(rows)
    md = summary_markdown(groups)
    line = next(x for x in md.splitlines() if x.startswith("| air knife % of removed soil"))
    assert line.split(" | ")[1] == "–" and line.split(" | ")[2].startswith("60 [")
    header = summary_csv(groups).splitlines()[0]
    assert header.endswith("secondary_removed_pct_n,secondary_removed_pct_mean,"
                           "secondary_removed_pct_lo95,secondary_removed_pct_hi95")
    assert "of removed soil" not in summary_markdown(summarize([_row("volume")]))
