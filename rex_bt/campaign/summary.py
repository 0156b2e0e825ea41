"""Per strategy and rulebook: runs, outcomes, mean and 95% t-interval of each statistic, strikes.

The t-interval is clipped to what the statistic can be (`stat_range`): a share lies in 0..100 %,
and every other statistic (a count, a time, a distance) is never below 0, so a small or skewed
sample never shows an interval such as [-76.8, 210.1] %. The summary says so.
"""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path

from rex_bt.campaign.calibration import Calibration, calibrate, calibration_markdown
from rex_bt.campaign.execute import ERROR_OUTCOME, STAT_FIELDS, TOOL_SHARES, Row
from robot.tools.registry import TOOLS, label_of

OUTCOMES = ("exposed", "not_found", "unreachable", "ambiguous", "struck", "halted", ERROR_OUTCOME)
CONFIDENCE = 0.95


def _betacf(a: float, b: float, x: float) -> float:
    """Continued fraction of the incomplete beta function (modified Lentz)."""
    tiny = 1e-300
    c, d = 1.0, 1.0 - (a + b) * x / (a + 1.0)
    d = 1.0 / (d if abs(d) > tiny else tiny)
    h = d
    for m in range(1, 300):
        for num in (m * (b - m) * x / ((a + 2 * m - 1) * (a + 2 * m)),
                    -(a + m) * (a + b + m) * x / ((a + 2 * m) * (a + 2 * m + 1))):
            d = 1.0 + num * d
            d = 1.0 / (d if abs(d) > tiny else tiny)
            c = 1.0 + num / c
            c = c if abs(c) > tiny else tiny
            h *= d * c
        if abs(d * c - 1.0) < 1e-15:
            break
    return h


def _betainc(a: float, b: float, x: float) -> float:
    """Evaluate the regularized incomplete beta function I_x(a, b)."""
    if x <= 0.0:
        return 0.0
    if x >= 1.0:
        return 1.0
    log_front = (math.lgamma(a + b) - math.lgamma(a) - math.lgamma(b)
                 + a * math.log(x) + b * math.log1p(-x))
    if x < (a + 1.0) / (a + b + 2.0):
        return math.exp(log_front) * _betacf(a, b, x) / a
    return 1.0 - math.exp(log_front) * _betacf(b, a, 1.0 - x) / b


def t_cdf(t: float, df: float) -> float:
    """Student's t cumulative distribution function."""
    tail = 0.5 * _betainc(df / 2.0, 0.5, df / (df + t * t))
    return 1.0 - tail if t >= 0 else tail


def t_critical(df: int, confidence: float = CONFIDENCE) -> float:
    """Find the two-sided critical value t_{(1+confidence)/2, df} by bisection on the CDF."""
    if df < 1:
        raise ValueError(f"t_critical: expected df >= 1, got {df=}")
    goal = 0.5 * (1.0 + confidence)
    lo, hi = 0.0, 1e4
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if t_cdf(mid, df) < goal else (lo, mid)
    return 0.5 * (lo + hi)


@dataclass(frozen=True)
class Estimate:
    """Mean of one statistic over n runs with its 95% Student-t interval (None when n < 2)."""

    n: int
    mean: float | None
    lo: float | None
    hi: float | None


def stat_range(name: str) -> tuple[float, float]:
    """The values a run statistic can take: 0..100 for a share (`*_pct`), else 0 or more."""
    return (0.0, 100.0) if name.endswith("_pct") else (0.0, math.inf)


def estimate(values: list[float], bounds: tuple[float, float] = (-math.inf, math.inf)
             ) -> Estimate:
    """Mean and t-interval: mean ± t_{0.975, n-1} · s / √n, clipped to `bounds`."""
    n = len(values)
    if n == 0:
        return Estimate(0, None, None, None)
    mean = math.fsum(values) / n
    if n == 1:
        return Estimate(1, mean, None, None)
    s = math.sqrt(math.fsum((v - mean) ** 2 for v in values) / (n - 1))
    half = t_critical(n - 1) * s / math.sqrt(n)
    lo, hi = bounds
    return Estimate(n, mean, max(lo, mean - half), min(hi, mean + half))


@dataclass(frozen=True)
class GroupSummary:
    """One strategy under one rulebook."""

    strategy: str
    rulebook: str
    runs: int
    outcomes: dict[str, int]
    strikes_total: int
    stats: dict[str, Estimate]
    truly_exposed: int = 0  # runs whose target_exposed_pct >= 95 (the truth's verdict)
    claimed_false: int = 0  # runs claimed `exposed` that were not truly exposed (issue 28)
    calibration: Calibration | None = None  # predicted strikes against measured (issue 29)
    # issue 23: tool name -> its share of the removed soil [%], over the runs that report shares
    tool_shares: dict[str, Estimate] = field(default_factory=dict)


def _tool_shares(done: list[Row]) -> dict[str, Estimate]:
    """Each tool's share of the removed soil, over the rows whose world carries extra tools."""
    reported = [r[TOOL_SHARES] for r in done if isinstance(r.get(TOOL_SHARES), dict)]
    tools = [t for t in TOOLS if any(t in shares for shares in reported)]
    return {t: estimate([float(s[t]) for s in reported if t in s], (0.0, 100.0)) for t in tools}


def _share_tools(summaries: list[GroupSummary]) -> list[str]:
    """The tools any group reports a share for, in registry order."""
    return [t for t in TOOLS if any(t in g.tool_shares for g in summaries)]


def summarize(rows: Iterable[Row]) -> list[GroupSummary]:
    """One summary per (strategy, rulebook), sorted; statistics over the runs that did not fail."""
    groups: dict[tuple[str, str], list[Row]] = {}
    for row in rows:
        groups.setdefault((row["strategy"], row["rulebook"]), []).append(row)
    summaries = []
    for (strategy, rulebook), members in sorted(groups.items()):
        done = [r for r in members if r["outcome"] != ERROR_OUTCOME]
        outcomes = {o: sum(r["outcome"] == o for r in members) for o in OUTCOMES}
        for r in members:  # an outcome the runner added later still gets counted
            outcomes.setdefault(r["outcome"], sum(m["outcome"] == r["outcome"] for m in members))
        stats = {
            name: estimate([float(r[name]) for r in done if r.get(name) is not None],
                           stat_range(name))
            for name in STAT_FIELDS
        }
        strikes = sum(int(r["strikes"]) for r in done if r.get("strikes") is not None)
        truly = [bool(r.get("true_exposed")) and r.get("true_exposed") != "False" for r in done]
        false_claims = sum(r["outcome"] == "exposed" and not t for r, t in zip(done, truly,
                                                                                strict=True))
        summaries.append(GroupSummary(strategy, rulebook, len(members), outcomes, strikes, stats,
                                      sum(truly), false_claims, calibrate(members),
                                      _tool_shares(done)))
    return summaries


def _num(value: float | None, digits: int) -> str:
    """`value` with at most `digits` decimals, trailing zeros dropped; "" for None."""
    if value is None:
        return ""
    text = f"{value:.{digits}f}"
    return text.rstrip("0").rstrip(".") if "." in text else text


def summary_csv(summaries: list[GroupSummary]) -> str:
    """One line per group: runs, outcome counts, strikes total, then n/mean/lo/hi per statistic."""
    outcomes = _outcome_columns(summaries)
    header = ["strategy", "rulebook", "runs", *outcomes, "strikes_total", "truly_exposed",
              "claimed_exposed_not_true", "struck_runs", "predicted_struck_runs",
              "struck_runs_lo95", "struck_runs_hi95"]
    shared = _share_tools(summaries)
    for name in (*STAT_FIELDS, *(f"{t}_removed_pct" for t in shared)):
        header += [f"{name}_n", f"{name}_mean", f"{name}_lo95", f"{name}_hi95"]
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(header)
    for g in summaries:
        line: list[object] = [g.strategy, g.rulebook, g.runs,
                              *(g.outcomes.get(o, 0) for o in outcomes), g.strikes_total,
                              g.truly_exposed, g.claimed_false]
        cal = g.calibration
        line += ([cal.measured, _num(cal.predicted, 4), cal.lo, cal.hi] if cal is not None
                 else ["", "", "", ""])
        for e in (*(g.stats[n] for n in STAT_FIELDS),
                  *(g.tool_shares.get(t, Estimate(0, None, None, None)) for t in shared)):
            line += [e.n, *(_num(v, 6) for v in (e.mean, e.lo, e.hi))]
        writer.writerow(line)
    return buffer.getvalue()


def _outcome_columns(summaries: list[GroupSummary]) -> list[str]:
    extra = sorted({o for g in summaries for o in g.outcomes} - set(OUTCOMES))
    return [*OUTCOMES, *extra]


def _short(value: float) -> str:
    """Four significant figures, never in exponent form."""
    return f"{value:.0f}" if abs(value) >= 1000 else f"{value:.4g}"


def _cell(e: Estimate, runs: int) -> str:
    if e.mean is None:
        return "–"
    text = _short(e.mean)
    if e.lo is not None and e.hi is not None:
        text += f" [{_short(e.lo)}, {_short(e.hi)}]"
    if e.n != runs:
        text += f" (n={e.n})"
    return text


def summary_markdown(summaries: list[GroupSummary]) -> str:
    """Tabulate one column per group: counts, then `mean [lo, hi]` of each statistic."""
    heads = [f"{g.strategy} / {g.rulebook}" for g in summaries]
    lines = ["| | " + " | ".join(heads) + " |", "|---" * (len(heads) + 1) + "|"]

    def add(label: str, cells: list[str]) -> None:
        lines.append(f"| {label} | " + " | ".join(cells) + " |")

    add("runs", [str(g.runs) for g in summaries])
    for outcome in _outcome_columns(summaries):
        add(outcome, [str(g.outcomes.get(outcome, 0)) for g in summaries])
    add("strikes total", [str(g.strikes_total) for g in summaries])
    add("truly exposed (target exposed >= 95 %)", [str(g.truly_exposed) for g in summaries])
    add("claimed exposed, not truly", [str(g.claimed_false) for g in summaries])
    for name in STAT_FIELDS:
        add(name, [_cell(g.stats[name], g.runs - g.outcomes.get(ERROR_OUTCOME, 0))
                   for g in summaries])
    for tool in _share_tools(summaries):  # by the tool's label (issue 23)
        add(f"{label_of(tool)} % of removed soil",
            [_cell(g.tool_shares.get(tool, Estimate(0, None, None, None)),
                   g.runs - g.outcomes.get(ERROR_OUTCOME, 0)) for g in summaries])
    note = ("\nMean [95% Student-t interval: mean ± t(0.975, n−1)·s/√n, clipped to the statistic's "
            "possible range (0–100 for a %, 0 or more for the rest)] over the runs that did not "
            "fail; (n=…) where a statistic is missing from some runs.\n")
    cals = [calibration_markdown(f"{g.strategy} / {g.rulebook}", g.calibration)
            for g in summaries if g.calibration is not None]
    return "\n".join(lines) + "\n" + note + "".join("\n" + c for c in cals)


def write_summary(summaries: list[GroupSummary], out_dir: Path) -> tuple[Path, Path]:
    """Write `summary.csv` and `summary.md`; return their paths."""
    csv_path, md_path = out_dir / "summary.csv", out_dir / "summary.md"
    csv_path.write_text(summary_csv(summaries), encoding="utf-8")
    md_path.write_text(summary_markdown(summaries), encoding="utf-8")
    return csv_path, md_path
