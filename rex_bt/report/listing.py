"""The explanation listing (like the paper's 13 steps, section 3.3), outcome and statistics."""

from __future__ import annotations

import math
import textwrap

from rex_bt.record.results import Pause, RunResult, Step
from rex_bt.report.text import format_duration, format_length, format_pct
from rex_bt.world.scenario_types import Site
from rex_bt.world.units import FT_M

ACTIVITY_TITLES = {
    "start": "Start",
    "preplan": "Preplan",
    "scan": "Scan",
    "primary": "Primary Excavation",
    "secondary": "Secondary Excavation",
    "stop": "Stop",
    "fault": "Tool Fault",  # a health rule swapped the tool (the listing says which, and why)
    "evaluate": "Evaluation",  # a close view contradicted a belief (issue 28)
    "strike": "Strike",  # the destructive tool hit an object: the dig ends (issue 28)
}
WIDTH = 96

# The REX field goal (paper, section 1): a 3 ft x 4 ft x 4 ft excavation in 30 minutes.
FIELD_GOAL_PLAN_FT = (3.0, 4.0)
FIELD_GOAL_DEPTH_FT = 4.0
FIELD_GOAL_S = 30 * 60.0
_PLAN_TOLERANCE_M = 0.0254  # a site within an inch of 3 x 4 ft counts as the field site


def step_lines(step: Step, number_width: int) -> list[str]:
    """One step's lines: `n. Title - region  [t h:mm:ss, rule r]`, then its reason, wrapped."""
    title = ACTIVITY_TITLES.get(step.activity, step.activity.capitalize())
    head = f"{step.n:>{number_width}}. {title}"
    if step.region:
        head += f" - {step.region}"
    head += f"  [t {format_duration(step.t_s)}, rule {step.rule or 'n/a'}]"
    indent = " " * (number_width + 2)
    body = textwrap.wrap(step.reason, WIDTH - len(indent)) or ["(no reason given)"]
    return [head, *(indent + line for line in body)]


def listing_head(world: str, strategy: str, rulebook: str, seed: int) -> str:
    """The listing's first line: the world, strategy, rulebook and seed."""
    return f"REX run: {world}  strategy {strategy}  rulebook {rulebook}  seed {seed}"


def pause_line(pause: Pause, number_width: int) -> str:
    """`    paused 0:02:00-0:03:00 by Danger zone clear: a person is inside the danger zone`."""
    until = format_duration(pause.end_s) if pause.end_s is not None else "the end"
    return (f"{' ' * (number_width + 2)}paused {format_duration(pause.start_s)}-{until} by "
            f"{pause.guard}: {pause.detail or 'no detail'}")


def format_listing(result: RunResult) -> str:
    """Format the numbered steps: activity, region, simulated time, rule, and the reason.

    A pause (a person in the danger zone) is an unnumbered line under the step it interrupted.
    """
    width = len(str(max((s.n for s in result.steps), default=1)))
    lines = [listing_head(result.world, result.strategy, result.rulebook, result.seed), ""]
    pauses = list(result.pauses)
    while pauses and (not result.steps or pauses[0].start_s < result.steps[0].t_s):
        lines.append(pause_line(pauses.pop(0), width))
    for k, step in enumerate(result.steps):
        lines += step_lines(step, width)
        following = result.steps[k + 1].t_s if k + 1 < len(result.steps) else math.inf
        while pauses and pauses[0].start_s < following:
            lines.append(pause_line(pauses.pop(0), width))
    if not result.steps:
        lines.append("(no steps)")
    return "\n".join(lines)


def format_outcome(result: RunResult) -> str:
    """Format the outcome and why; then the exposure's evidence, or the strike (issue 28)."""
    text = [f"outcome: {result.outcome} - {result.reason}"]
    evidence = result.exposure_evidence
    if evidence is not None and evidence.get("seen"):
        text.append(f"evidence: seen {evidence['seen']}; "
                    f"{'matches' if evidence['matches'] else 'does not match'} "
                    f"{evidence['target']} ({evidence['record']}), "
                    f"confidence {evidence['confidence']:.2f}")
    strike = result.strike
    if strike is not None:
        where = (f"believed there: {strike.believed}" if strike.believed_bounds is not None
                 else "nothing was believed there")
        truth = f"; in truth {strike.true_object}" if strike.true_object else ""
        text.append(f"struck: by the {strike.command} at {format_duration(strike.at_s)}; "
                    f"{where}{truth}")
    # the evidence and strike lines stay whole: a reader (and a filter) finds them by their label
    return "\n".join([*textwrap.wrap(text[0], WIDTH, subsequent_indent="  "), *text[1:]])


def _is_field_site(site: Site) -> bool:
    plan = sorted((site.length_x_m, site.width_y_m))
    goal = sorted(d * FT_M for d in FIELD_GOAL_PLAN_FT)
    return all(abs(a - b) <= _PLAN_TOLERANCE_M for a, b in zip(plan, goal, strict=True))


def field_goal_line(result: RunResult, site: Site | None) -> str | None:
    """Put the simulated time beside the paper's field goal, when the site is 3 x 4 ft."""
    if site is None or not _is_field_site(site):
        return None
    minutes = result.stats.sim_time_s / 60.0
    share = 100.0 * result.stats.sim_time_s / FIELD_GOAL_S
    line = (f"field goal: {FIELD_GOAL_S / 60:.0f} min for 3x4x{FIELD_GOAL_DEPTH_FT:.0f} ft; "
            f"this run: {minutes:.1f} min ({share:.0f}% of the goal)")
    if abs(site.depth_m - FIELD_GOAL_DEPTH_FT * FT_M) > _PLAN_TOLERANCE_M:
        line += f" on a site {site.depth_m / FT_M:.1f} ft deep"
    if result.outcome != "exposed":
        line += f", but the run ended {result.outcome}"
    return line


def _times(value: float, floor: float) -> str:
    """`value` as a multiple of its floor, `6.5x` (n/a when the floor is 0)."""
    return f"{value / floor:.1f}x" if floor > 0 else "n/a"


def floor_rows(result: RunResult) -> list[tuple[str, str]]:
    """The floor's line (the least soil any plan needs), when the run has one."""
    s = result.stats
    if s.floor_pct is None:
        return []
    rows = [("floor", f"{format_pct(s.floor_pct)} of the site "
             f"(excavated {_times(s.excavated_pct, s.floor_pct)})")]
    if s.tool_floor_pct is not None:  # issue 24: the narrowest trench these tools can cut
        rows.append(("tool floor", f"{format_pct(s.tool_floor_pct)} of the site "
                     f"(excavated {_times(s.excavated_pct, s.tool_floor_pct)})"))
    return rows


def time_floor_rows(result: RunResult) -> list[tuple[str, str]]:
    """The time floor's line (the least time any plan needs), when the run has one."""
    s = result.stats
    if s.time_floor_s is None:
        return []
    return [("time floor", f"{format_duration(s.time_floor_s)} "
             f"(simulated {_times(s.sim_time_s, s.time_floor_s)})")]


def _risk(result: RunResult) -> str:
    """`0.8 % predicted (largest: primary command 3 (trench layer 2) 0.5 %, ...)` (issue 29)."""
    text = f"{format_pct(100.0 * result.stats.predicted_strike_risk)} predicted"
    risk = result.strike_risk
    if risk and risk.get("largest"):
        parts = [f"{c['command']} {format_pct(-100.0 * math.expm1(-max(c['rate'], 0.0)))}"
                 for c in risk["largest"]]
        text += f" (largest: {'; '.join(parts)})"
    return text


def halt_rows(result: RunResult) -> list[tuple[str, str]]:
    """The halt overhead's line (the time halts cost), for a run that was halted."""
    overhead = result.stats.halt_overhead_s
    if overhead is None:
        return []
    return [("halt overhead", f"{format_duration(overhead)} of the simulated time "
             "(stow, return, redone work)")]


UNKNOWN = "unknown (the log has no result line)"
# the statistic each listing line shows, for marking what a log without its result cannot tell
_STAT_OF_LABEL = {
    "clips": "clips", "excavated": "excavated_pct", "primary": "primary_pct",
    "strikes by cause": "strikes_undetected", "min clearance": "min_clearance_m",
    "target exposed": "target_exposed_pct", "truly exposed": "true_exposed",
    "strike risk": "predicted_strike_risk", "model disagreement": "model_disagreement_m",
}


NO_TRUTH = "unknown (the ground tells no truth)"


def format_stats(result: RunResult, site: Site | None = None) -> str:
    """Format the statistics: Figure 3-1's columns, then ours; the field goal if it applies."""
    s = result.stats
    # a ground with no oracle (a replay, a real site): what only the truth tells is unknown
    no_truth = s.target_exposed_pct is None and s.true_exposed is None
    rows = [
        ("clips", str(s.clips)),
        ("passed", str(s.passed)),
        ("extensions", str(s.extensions)),
        ("excavated", format_pct(s.excavated_pct) + " of the site"),
        *floor_rows(result),
        ("primary", format_pct(s.primary_pct) + " of the excavated soil"),
        *([("by tool", ", ".join(f"{label} {format_pct(pct)}" for label, pct in s.tool_shares()))]
          if s.removed_pct_by_tool is not None else []),
        ("strikes", str(s.strikes)),
        ("strikes by cause", f"{s.strikes_undetected} undetected, {s.strikes_misplaced} "
         f"misplaced, {s.strikes_planner} planner"),
        ("min clearance", NO_TRUTH if no_truth else format_length(s.min_clearance_m)
         + ("" if s.min_clearance_m is not None else " (the primary never worked)")),
        ("target exposed", format_pct(s.target_exposed_pct) if s.target_exposed_pct is not None
         else NO_TRUTH),
        ("truly exposed", "unknown" if no_truth else "yes" if s.true_exposed else "no"),
        ("strike risk", _risk(result)),
        ("simulated time", format_duration(s.sim_time_s)),
        *halt_rows(result),
        *time_floor_rows(result),
        ("tool changes", str(s.tool_changes)),
        ("ticks", str(s.ticks)),
        ("model disagreement", "unknown" if no_truth else format_length(s.model_disagreement_m)),
    ]
    rows = [(label, UNKNOWN if _STAT_OF_LABEL.get(label) in result.unknown else value)
            for label, value in rows]
    label_width = max(len(label) for label, _ in rows)
    lines = ["statistics (the paper's Figure 3-1, then ours):"]
    lines += [f"  {label:<{label_width}}  {value}" for label, value in rows]
    goal = field_goal_line(result, site)
    if goal is not None:
        lines.append(goal)
    return "\n".join(lines)


def format_report(result: RunResult, site: Site | None = None) -> str:
    """Format listing, outcome and statistics: what `rex run` and `rex report` print."""
    return "\n\n".join([format_listing(result), format_outcome(result), format_stats(result, site)])
