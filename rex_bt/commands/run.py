"""`rex run [WORLD]`: one excavation; the explanation listing, the outcome and the statistics."""

from __future__ import annotations

import argparse
import json
import math
import os
import shlex
import sys
from collections.abc import Callable
from dataclasses import asdict, dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any, TextIO

from rex_bt.commands import replay
from rex_bt.commands.arg_types import SEED, rules_help
from rex_bt.commands.ground_options import add_ground_arguments, ground_session
from rex_bt.commands.safety_options import add_safety_arguments, apply_safety_arguments
from rex_bt.commands.viz_options import ResultHolder, add_viz_arguments, viz_session
from rex_bt.run.config import DEFAULT_STRATEGY, check_strategy

if TYPE_CHECKING:  # the report and the log load YAML and more: `rex --help` needs neither
    from rex_bt.record.results import RunResult

DEFAULT_RULEBOOK = "paper1985"


@dataclass(frozen=True)
class WorldChoice:
    """The world file to run and the name to show for it (as the user gave it)."""

    path: Path
    shown: str
    is_paper_example: bool


def resolve_world(arg: str | None) -> WorldChoice:
    """Return the user's world file, or the repository's paper example when none is given."""
    from rex_bt.run.runner import PAPER_EXAMPLE

    if arg is None:  # shown as the path it is from here: relative inside the checkout, else whole
        path = Path(PAPER_EXAMPLE)
        relative = os.path.relpath(path)
        shown = str(path) if relative.startswith("..") else relative
    else:
        from rex_bt.world.shipped import world_file

        path, shown = Path(world_file(arg)), arg
    return WorldChoice(path, shown, path.resolve() == Path(PAPER_EXAMPLE).resolve())


def add_run_options(parser: argparse.ArgumentParser) -> None:
    """Add the options `run` and `compare` share: the world, the rulebook, the seed, --json."""
    parser.add_argument("world", nargs="?", default=None,
                        help="world file or shipped world name (default: the paper's example, "
                             "worlds/paper_example.yaml)")
    parser.add_argument("--rules", metavar="FILE", default=None, help=rules_help())
    parser.add_argument("--seed", type=SEED, default=0, help="sensor noise seed (default 0)")
    parser.add_argument("--json", action="store_true", help="print one JSON document instead")
    parser.add_argument("--quiet", action="store_true",
                        help="no output while it runs (no steps as they are decided, no status "
                             "or progress lines); the report at the end is the same")


def register(subparsers: Any) -> None:
    """Add `rex run` (and `rex report`, which the CLI's module list does not name)."""
    parser = subparsers.add_parser("run", help="run one excavation and explain it",
                                   description=__doc__)
    add_run_options(parser)
    add_safety_arguments(parser)
    add_viz_arguments(parser)
    parser.add_argument("--strategy", default=None,
                        help=f"element | sequence | volume (default {DEFAULT_STRATEGY}; "
                             "on --resume, the saved run's)")
    parser.add_argument("--log", metavar="FILE", default=None,
                        help="write a JSON-lines log, one line per tick, to FILE (a new file, "
                             "unless --force)")
    parser.add_argument("--force", action="store_true",
                        help="let --log overwrite an existing file")
    parser.add_argument("--mcap", metavar="FILE", default=None,
                        help="write the run as MCAP to FILE (Foxglove opens it; `rex report` "
                             "reads it)")
    add_ground_arguments(parser)
    parser.add_argument("--trace", action="store_true",
                        help="print the tree with its status whenever the running leaf changes")
    parser.set_defaults(func=run, seed=None)  # None: not given (on --resume, the saved run's)
    replay.register(subparsers)


def make_tracer(stream: TextIO) -> Callable[[str], None]:
    """Make a `trace` callback printing each rendering of the tree, numbered."""
    count = 0

    def trace(tree: str) -> None:
        nonlocal count
        count += 1
        print(f"--- tree #{count} ---\n{tree}", file=stream, flush=True)

    return trace


def _finite_or_none(value: float | None) -> float | None:
    return value if value is not None and math.isfinite(value) else None


def shown_result(result: RunResult, world: str) -> RunResult:
    """Return the result as printed and logged: world as given, numbers rounded as in JSON."""
    from rex_bt.report import result_from_json

    stats = replace(result.stats,
                    min_clearance_m=_finite_or_none(result.stats.min_clearance_m),
                    model_disagreement_m=_finite_or_none(result.stats.model_disagreement_m))
    return result_from_json(replace(result, world=world, stats=stats).as_json())


def exit_status(result: RunResult) -> int:
    """Return 0 when the target was exposed, 1 for any other outcome."""
    return 0 if result.outcome == "exposed" else 1


def check_run_outputs(args: argparse.Namespace, world: WorldChoice | None) -> None:
    """Every output (--log, --mcap, --html, --state) writable and none an input, before the run."""
    from rex_bt.run.output_paths import OutputPathError, check_outputs

    rules = args.rules if args.rules is not None and Path(args.rules).is_file() else None
    check_outputs(
        {"--log": getattr(args, "log", None), "--html": getattr(args, "html", None),
         "--state": args.state, "--mcap": getattr(args, "mcap", None),
         "--transcript": getattr(args, "transcript", None)},
        {"WORLD": world.path if world is not None else None, "--rules": rules,
         "--resume": args.resume, "--replay": getattr(args, "replay", None)},
    )
    # a log is a run's record: replacing one takes a deliberate --force
    log = getattr(args, "log", None)
    if log and Path(log).is_file() and not getattr(args, "force", False):
        raise OutputPathError(f"--log {log}: the file exists; add --force to overwrite it")


def open_records(args: argparse.Namespace, header: dict[str, Any]) -> list[Any]:
    """The run's records asked for: the JSON-lines log (--log) and the MCAP (--mcap)."""
    from rex_bt.record.log import LogWriter

    records: list[Any] = [LogWriter(args.log, header)] if args.log else []
    if getattr(args, "mcap", None):
        from rex_bt.viz.mcap_sink import open_mcap_sink

        try:
            records.append(open_mcap_sink(args.mcap, header))
        except BaseException:
            for record in records:
                record.close(None)
            raise
    return records


def run(args: argparse.Namespace) -> int:
    """Run one world with one strategy and print (or log) what happened."""
    from rex_bt.commands.run_output import live_output
    from rex_bt.record.log import make_header
    from rex_bt.run.runner import run_scenario
    from rex_bt.world.scenario import load_scenario

    if args.strategy is not None:
        check_strategy(args.strategy)
    world = None if args.resume and args.world is None else resolve_world(args.world)
    check_run_outputs(args, world)
    state_before = _stamp(args.state)
    scenario, config = apply_safety_arguments(
        args, None if world is None else load_scenario(world.path))
    strategy, seed = config.strategy, config.seed
    shown = scenario.source if args.resume else world.shown if world is not None else "?"
    ground = ground_session(args, config, shown)
    config = ground.config
    header = make_header(shown, strategy, DEFAULT_RULEBOOK if args.rules is None
                         else str(args.rules), seed, rules=args.rules, site=asdict(scenario.site))
    records = open_records(args, header)
    trace = make_tracer(sys.stderr if args.json else sys.stdout) if args.trace else None
    live = live_output(args, shown, config)
    try:
        holder = ResultHolder()
        with viz_session(args, holder) as viz:
            listeners = tuple(records) + tuple(viz) + live.listeners
            try:
                raw = run_scenario(scenario, config, listeners=listeners, trace=trace)
            finally:
                live.finish()
                ground.finish()  # the transcript, however the run ended
            result = holder.result = shown_result(raw, shown)
    except BaseException:
        for record in records:
            record.close(None)
        raise
    for record in records:
        record.close(result)
    if args.json:
        print(json.dumps(result.as_json(), indent=2, sort_keys=True))
    else:
        live.print_report(result, scenario.site)
    hint = resume_hint(result, args.state, state_before)
    if hint is not None:  # beside the JSON, never inside it
        print(hint, file=sys.stderr if args.json else sys.stdout)
    return exit_status(result)


def _stamp(path: str | None) -> tuple[int, int] | None:
    """A file's (mtime_ns, size), or None when there is none (did the run write it)."""
    try:
        info = os.stat(path) if path else None
    except OSError:
        return None
    return None if info is None else (info.st_mtime_ns, info.st_size)


def resume_hint(result: RunResult, state: str | None,
                before: tuple[int, int] | None) -> str | None:
    """For a halted run: the command that resumes it, or how to make it resumable next time."""
    if result.outcome != "halted":
        return None
    if state and _stamp(state) not in (None, before):
        return f"resume with: rex run --resume {shlex.quote(state)}"
    if state:
        return "this halt saved no state (it cannot be resumed)"
    return "not resumable: no --state FILE was given (add it to save the run at a halt)"
