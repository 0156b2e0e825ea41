"""Rebuild a `RunResult` from its JSON document, from a log, or (partly) from the events alone."""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any, cast, get_args

from rex_bt.errors import RexError
from rex_bt.record.event_kinds import (
    CommandEvent,
    OutcomeEvent,
    ReportEvent,
    StepEvent,
    TickEvent,
    ToolChangeEvent,
    WorldModelEvent,
)
from rex_bt.record.events import Event
from rex_bt.record.log import LogError, RunLog, read_log
from rex_bt.record.pauses import pauses_of
from rex_bt.record.results import (
    STRIKE_CAUSE_KEYS,
    TRULY_EXPOSED_PCT,
    Outcome,
    Pause,
    RunResult,
    RunStats,
    Step,
    Strike,
)
from rex_bt.world.scenario_types import Site

_OUTCOMES = get_args(Outcome)


def _float_or_none(value: Any) -> float | None:
    return None if value is None else float(value)


def result_from_json(doc: Mapping[str, Any]) -> RunResult:
    """Invert `RunResult.as_json()` (up to its rounding)."""
    try:
        outcome = str(doc["outcome"])
        if outcome not in _OUTCOMES:
            raise ValueError(f"outcome: expected one of {', '.join(_OUTCOMES)}, found {outcome!r}")
        steps = tuple(
            Step(int(s["n"]), str(s["activity"]), str(s["region"]), str(s["reason"]),
                 str(s.get("rule", "")), float(s.get("t_s", 0.0)))
            for s in doc["steps"]
        )
        st = doc["stats"]
        stats = RunStats(
            clips=int(st["clips"]), passed=int(st["passed"]), extensions=int(st["extensions"]),
            excavated_pct=_float_or_nan(st["excavated_pct"]),
            primary_pct=_float_or_nan(st["primary_pct"]),
            strikes=int(st["strikes"]), min_clearance_m=_float_or_none(st.get("min_clearance_m")),
            target_exposed_pct=_float_or_none(st["target_exposed_pct"]),
            sim_time_s=float(st["sim_time_s"]),
            tool_changes=int(st["tool_changes"]), ticks=int(st["ticks"]),
            model_disagreement_m=_float_or_none(st.get("model_disagreement_m")),
            floor_pct=_float_or_none(st.get("floor_pct")),
            time_floor_s=_float_or_none(st.get("time_floor_s")),
            halt_overhead_s=_float_or_none(st.get("halt_overhead_s")),
            strikes_undetected=int(st.get(STRIKE_CAUSE_KEYS[0], 0)),
            strikes_misplaced=int(st.get(STRIKE_CAUSE_KEYS[1], 0)),
            strikes_planner=int(st.get(STRIKE_CAUSE_KEYS[2], 0)),
            # a log from before issue 28 has no verdict: the truth's share decides, as it did
            true_exposed=_true_exposed(st),
            predicted_strike_risk=float(st.get("predicted_strike_risk", 0.0)),
            removed_pct_by_tool=({str(t): float(v) for t, v in st["removed_pct_by_tool"].items()}
                                 if isinstance(st.get("removed_pct_by_tool"), dict) else None),
            benches=int(st.get("benches", 0)),
            tool_floor_pct=_float_or_none(st.get("tool_floor_pct")),
        )
        strike = doc.get("strike")
        pauses = tuple(Pause(str(p["guard"]), str(p["detail"]), float(p["start_s"]),
                             _float_or_none(p["end_s"])) for p in doc.get("pauses", ()))
        return RunResult(
            world=str(doc["world"]), strategy=str(doc["strategy"]), rulebook=str(doc["rulebook"]),
            seed=int(doc["seed"]), outcome=cast(Outcome, outcome), reason=str(doc["reason"]),
            steps=steps, stats=stats, exposure_evidence=doc.get("exposure_evidence"),
            strike_risk=doc.get("strike_risk"),
            strike=Strike(**strike) if isinstance(strike, dict) else None,
            pauses=pauses, unknown=tuple(str(k) for k in doc.get("unknown", ())),
        )
    except (KeyError, TypeError, ValueError) as err:
        raise RexError(f"not a REX result document: {err}") from err


def _true_exposed(stats: Mapping[str, Any]) -> bool | None:
    """The verdict on the truth: null when no oracle told it (a replayed or a real ground)."""
    if "true_exposed" in stats:
        verdict = stats["true_exposed"]
        return None if verdict is None else bool(verdict)
    share = stats["target_exposed_pct"]
    return None if share is None else float(share) >= TRULY_EXPOSED_PCT


def _float_or_nan(value: object) -> float:
    """A statistic from a result document; null (unknown) reads as NaN, as the run had it."""
    return math.nan if value is None else float(value)  # type: ignore[arg-type]


def _site_volume_m3(header: Mapping[str, Any]) -> float | None:
    site = site_from_header(header)
    return None if site is None else site.length_x_m * site.width_y_m * site.depth_m


def site_from_header(header: Mapping[str, Any]) -> Site | None:
    """The site a log's header records, or None when it records none (or a malformed one)."""
    site = header.get("site")
    try:
        sizes = [float(site[k]) for k in ("length_x_m", "width_y_m", "depth_m")]  # type: ignore[index]
    except (KeyError, TypeError, ValueError, OverflowError):
        return None
    if not all(math.isfinite(v) and v > 0 for v in sizes):
        return None
    return Site(*sizes)


# the statistics only the ground's truth or the finished run can give: not in the events
UNKNOWN_IN_EVENTS = ("min_clearance_m", "target_exposed_pct", "true_exposed",
                     "strikes_undetected", "predicted_strike_risk", "model_disagreement_m")


def result_from_events(events: Iterable[Event], header: Mapping[str, Any]) -> RunResult:
    """Rebuild what the events alone tell of a run that left no result (killed, interrupted).

    Steps, clips (the last tick's count), passed, extensions, tool changes, excavated/primary %,
    strikes, pauses, simulated time and ticks come from the events; min clearance, target
    exposure, the truth's verdict, strikes by cause, the strike risk and model disagreement are
    not in the event stream: the result names them in `unknown` (and the listing says so). The
    soil removed is each work report's
    `removed_m3`, charged to the tool of the command it answers (one command is under way at a
    time, so the last `command` event names it).
    """
    events = tuple(events)  # read twice: the statistics, then the pauses
    steps: list[Step] = []
    passed = extensions = tool_changes = strikes = 0
    clips: int | None = None
    removed: dict[str, float] = {}  # per tool [m^3]
    tool = "?"
    outcome: str | None = None
    reason = ""
    last_t, last_tick = 0.0, -1
    for e in events:
        match e.payload:
            case StepEvent() as step:
                steps.append(Step(step.n, step.activity, step.region, step.reason, step.rule,
                                  e.t_s))
            case CommandEvent(tool=tool):
                passed += 1
            case ReportEvent() as report:
                passed, strikes = passed + 1, strikes + (report.strikes or 0)
                if report.removed_m3:
                    removed[tool] = removed.get(tool, 0.0) + report.removed_m3
            case WorldModelEvent(change="object_extended"):
                extensions += 1
            case ToolChangeEvent(from_tool=str()):
                tool_changes += 1  # mounting the first tool is no change
            case OutcomeEvent(outcome=str() as said, reason=why):
                outcome, reason = said, why
            case TickEvent(clips=count):
                clips = count
        last_t, last_tick = max(last_t, e.t_s), max(last_tick, e.tick)
    total = sum(removed.values())
    volume = _site_volume_m3(header)
    excavated = 100.0 * total / volume if volume else math.nan
    primary = 100.0 * removed.get("primary", 0.0) / total if total > 0 else 0.0
    if outcome not in _OUTCOMES:
        outcome = "halted"
        end = max(last_tick, 0)
        reason = f"the log ends at tick {end} without a result (the run did not finish)"
    stats = RunStats(
        clips=clips or 0, passed=passed, extensions=extensions, excavated_pct=excavated,
        primary_pct=primary, strikes=strikes, min_clearance_m=None,
        target_exposed_pct=math.nan, sim_time_s=last_t, tool_changes=tool_changes,
        ticks=last_tick + 1, model_disagreement_m=None,
    )
    unknown = (*(("clips",) if clips is None else ()),
               *(("excavated_pct", "primary_pct") if volume is None else ()), *UNKNOWN_IN_EVENTS)
    return RunResult(
        world=str(header.get("world", "?")), strategy=str(header.get("strategy", "?")),
        rulebook=str(header.get("rulebook", "?")), seed=int(header.get("seed", 0)),
        outcome=cast(Outcome, outcome), reason=reason, steps=tuple(steps), stats=stats,
        pauses=pauses_of(events), unknown=unknown,
    )


def _result_of(log: RunLog, path: str | Path) -> RunResult:
    if log.result is None:
        return result_from_events(log.events, log.header)
    try:
        return result_from_json(log.result)
    except RexError as err:
        raise LogError(f"{path}: the result line is malformed: {err}") from err


def result_from_log(path: str | Path) -> RunResult:
    """Read the run's result from its log: the footer if the run finished, else the events."""
    return _result_of(read_log(path), path)


def site_of_log(log: RunLog) -> Site | None:
    """Return the site recorded in the log's header, for the field-goal line."""
    return site_from_header(log.header)
