"""A seeded generator of hostile inputs and a harness that runs each through `rex` in-process.

Cases mutate the shipped worlds and rulebooks (drop or replace fields with random scalars, NaN,
inf, huge numbers, wrong types, deep nesting, long lists), corrupt logs and state files, and give
random fault strings and option values. The claim checked per case: no traceback (exit status in
{0, 1, 2}, one stderr line for 2), no hang (SIGALRM after CASE_TIMEOUT_S), no NaN or Infinity
in any JSON printed, written or served, and no warning leaked on stderr.

What an accepted input starts is run to completion under the campaign's per-run limits
(`fuzz_runs.capped`, FUZZ_LIMITS): `rex run`, `rex compare`, a resumed run. A run over a limit is
one line and exit 2, counted as `capped`. Still stubbed (reaching them means the input was
accepted): the console of `rex console` (its own family, `console`, serves real requests), the
meshcat viewer, a reach table and a campaign's pool (each bounded and tested on its own).
The long run (`long=True`) adds generated realistic grounds, real halted runs' state files
(mutated, resumed) and console request sequences (fuzz_runs).
"""

from __future__ import annotations

import contextlib
import io
import json
import random
import resource
import signal
import tempfile
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from functools import cache
from pathlib import Path
from typing import Any

import yaml
from fuzz_runs import (
    FUZZ_LIMITS,
    capped,
    console_case,
    ground_case,
    resume_case,
    run_console_case,
    strict_json,
)

REPO = Path(__file__).resolve().parents[1]
WORLDS = sorted((REPO / "worlds").glob("*.yaml"))
RULEBOOKS = sorted((REPO / "rex_bt" / "knowledge").glob("*.yaml"))
CASE_TIMEOUT_S = FUZZ_LIMITS.wall_s + 15.0  # past a run's own wall limit: a hang
MAX_CASE_BYTES = 40 * 1024 * 1024
MEMORY_CAP_MB = 1024.0  # the whole fuzzing process's peak resident set size

_SCALARS: list[Any] = [
    float("nan"), float("inf"), -float("inf"), 0, -1, 1, 1e308, -1e308, 10**30, 2**63, 0.5,
    "", " ", "nan m", "inf ft", "5 furlong", "1 mm", "1e9 m", "-3 in", "0 s", "-90 s",
    "0 m3/s", "90 deg", "abc", "\u00e9\u00e8", "x" * 500, True, False, None, [], {}, [1, 2],
    {"a": 1}, "stop@10s:foo", "@", "1e999 m", "0x10", ".5 in",
]
_FAULTS = ["stop", "person", "gas", "primary_fault", "secondary_fault", "scanner_fault", "boom",
           ""]
_TIMES = ["0s", "10s", "-5s", "1e9s", "nan s", "inf s", "5 min", "10", "", "1e999s", "10 ms"]
_DETAILS = ["", ":magnetometer", ":radar", ":lidar", ":", ":99999", ":0", ":-1", ":nan",
            ":1e9", ":500 ppm", ":foo", "::", ":" + "x" * 200]


class Accepted(BaseException):
    """Raised by the stubs where a valid input would start real work."""


class CaseTimeout(BaseException):
    """Raised by SIGALRM when one case runs past CASE_TIMEOUT_S."""


@dataclass(frozen=True)
class Case:
    """One command line, with the files it needs written first."""

    family: str
    argv: tuple[str, ...]
    files: dict[str, bytes] = field(default_factory=dict)


@dataclass
class Tally:
    """What a fuzzing session found."""

    cases: int = 0
    by_status: dict[str, int] = field(default_factory=dict)
    failures: list[str] = field(default_factory=list)
    slowest_s: float = 0.0
    slowest_case: str = ""
    biggest_rss_jump_mb: float = 0.0
    biggest_rss_jump_case: str = ""
    wall_s: float = 0.0
    max_rss_mb: float = 0.0


def random_scalar(rng: random.Random) -> Any:
    """A hostile scalar, list or mapping."""
    pick = rng.random()
    if pick < 0.7:
        return rng.choice(_SCALARS)
    if pick < 0.8:
        return rng.uniform(-1e6, 1e6)
    if pick < 0.9:  # deep nesting
        value: Any = 1
        for _ in range(rng.choice((10, 60, 200))):
            value = [value] if rng.random() < 0.5 else {"k": value}
        return value
    return [rng.choice(_SCALARS)] * rng.choice((3, 100, 5000))  # a long list


def _paths(node: Any, prefix: tuple[Any, ...] = ()) -> Iterator[tuple[Any, ...]]:
    yield prefix
    if len(prefix) > 20:  # inside a nesting bomb: its depth is the point, not its leaves
        return
    if isinstance(node, dict):
        for key, value in node.items():
            yield from _paths(value, (*prefix, key))
    elif isinstance(node, list) and len(node) <= 50:  # a long list is edited whole, never
        for i, value in enumerate(node):  # item by item (which would multiply it)
            yield from _paths(value, (*prefix, i))


def mutate_tree(data: Any, rng: random.Random, edits: int) -> Any:
    """Return a deep copy of `data` with `edits` random drops, replacements or additions."""
    data = json.loads(json.dumps(data, default=str))
    for _ in range(edits):
        paths = [p for p in _paths(data) if p]
        if not paths:
            return random_scalar(rng)
        path = rng.choice(paths)
        parent = data
        for step in path[:-1]:
            parent = parent[step]
        action = rng.random()
        if action < 0.25 and isinstance(parent, dict):
            del parent[path[-1]]
        elif action < 0.35 and isinstance(parent, dict):
            parent[rng.choice(("extra", "sitee", "units", "health", "faults"))] = random_scalar(rng)
        else:
            parent[path[-1]] = random_scalar(rng)
    return data


def mutate_text(text: str, rng: random.Random) -> bytes:
    """Corrupt text: cut it, insert junk bytes or control characters, repeat a line."""
    raw = text.encode()
    action = rng.random()
    at = rng.randrange(len(raw) + 1)
    if action < 0.3:
        return raw[:at]
    if action < 0.6:
        return raw[:at] + bytes(rng.randrange(256) for _ in range(rng.randrange(1, 8))) + raw[at:]
    if action < 0.8:
        lines = text.splitlines(keepends=True)
        k = rng.randrange(len(lines))
        times = rng.choice((2, 50)) if len(lines[k]) < 100_000 else 2  # keep files under ~10 MB
        return "".join(lines[:k] + [lines[k]] * times + lines[k:]).encode()
    return raw[:at] + rng.choice((b"\x00", b"\t\x01", b"{{{{", b"&a *a", b"!!python/object:os.s",
                                  b"- - - -", b"'unterminated")) + raw[at:]


@cache
def _source(path: Path) -> tuple[str, Any]:
    """A shipped file's text and its data, read once."""
    text = path.read_text()
    return text, yaml.load(text, Loader=yaml.CSafeLoader)


def _yaml(data: Any) -> bytes:
    try:
        return yaml.dump(data, Dumper=yaml.CSafeDumper, sort_keys=False).encode()
    except (yaml.YAMLError, RecursionError, ValueError):
        return b"site: [" * 40


def world_case(rng: random.Random) -> Case:
    """A mutated shipped world, validated (or run, which is stubbed)."""
    text, data = _source(rng.choice(WORLDS))
    if rng.random() < 0.7:
        body = _yaml(mutate_tree(data, rng, rng.choice((1, 1, 2, 4))))
    else:
        body = mutate_text(text, rng)
    command = rng.choice(("validate", "validate", "validate", "run", "reach", "compare"))
    json_flag = ("--json",) if command in ("run", "compare") and rng.random() < 0.5 else ()
    return Case("world", (command, "{dir}/w.yaml", *json_flag), {"w.yaml": body})


def rulebook_case(rng: random.Random) -> Case:
    """A mutated shipped rulebook given to `rex run --rules` (the run is stubbed)."""
    text, data = _source(rng.choice(RULEBOOKS))
    if rng.random() < 0.7:
        body = _yaml(mutate_tree(data, rng, rng.choice((1, 2, 3))))
    else:
        body = mutate_text(text, rng)
    command = rng.choice(("run", "console", "compare"))
    return Case("rulebook", (command, "--rules", "{dir}/r.yaml"), {"r.yaml": body})


def base_log() -> str:
    """A well-formed log of the paper's run (events and result as a real run writes them)."""
    from test_log import emit_paper_run
    from test_report import paper_result

    from rex_bt.record.events import EventBus
    from rex_bt.record.log import LogWriter, make_header

    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "base.jsonl"
        result = paper_result()
        writer = LogWriter(path, make_header("worlds/paper_example.yaml", "volume", "paper1985",
                                             0, site={"length_x_m": 1.524, "width_y_m": 1.524,
                                                      "depth_m": 1.524}))
        bus = EventBus()
        bus.subscribe(writer)
        emit_paper_run(bus, result)
        writer.close(result)
        return path.read_text()


def log_case(rng: random.Random, log_text: str) -> Case:
    """A corrupted log given to `rex report` (with or without --json)."""
    lines = log_text.splitlines()
    k = rng.randrange(len(lines))
    action = rng.random()
    if action < 0.5:
        try:
            doc = json.loads(lines[k])
            lines[k] = json.dumps(mutate_tree(doc, rng, rng.choice((1, 2, 3))))
        except (ValueError, RecursionError):
            lines[k] = "{"
    elif action < 0.7:
        del lines[k]
    elif action < 0.8:
        lines[k] = rng.choice(("{", "[]", "null", "[" * 5000, '{"type": "tick"}', "\x00"))
    elif action < 0.81:  # a long log, just under or just over the 16 MB cap
        target = rng.choice((15, 17)) * 1024 * 1024
        tick = lines[len(lines) // 2]
        lines = [lines[0], *[tick] * (target // (len(tick) + 1)), lines[-1]]
    body = ("\n".join(lines) + ("\n" if rng.random() < 0.8 else "")).encode()
    if action >= 0.9:
        body = mutate_text(body.decode(), rng)
    return Case("log", ("report", "{dir}/l.jsonl", *(("--json",) if rng.random() < 0.5 else ())),
                {"l.jsonl": body})


def state_case(rng: random.Random) -> Case:
    """Random bytes or a JSON document given to `rex run --resume` (never a crafted pickle)."""
    if rng.random() < 0.5:
        body = bytes(rng.randrange(256) for _ in range(rng.randrange(0, 300)))
    else:
        body = json.dumps(mutate_tree({"format": "rex-state", "version": 1, "world": "w",
                                       "strategy": "volume", "seed": 0, "tick": 3}, rng, 2),
                          default=str).encode()
    return Case("state", ("run", "--resume", "{dir}/s.state"), {"s.state": body})


def fault_case(rng: random.Random) -> Case:
    """A random fault string for `rex run --fault` (the run is stubbed)."""
    text = rng.choice(_FAULTS) + "@" + rng.choice(_TIMES)
    if rng.random() < 0.4:
        text += "-" + rng.choice(_TIMES)
    text += rng.choice(_DETAILS)
    if rng.random() < 0.1:
        text = text.replace("@", rng.choice(("", "@@", " @ ")))
    return Case("fault", ("run", "--fault", text))


_OPTION_VALUES = ["-1", "0", "1", "nan", "inf", "-inf", "1e999", "99999", "65536", "0.001",
                  "abc", "", "3.5", "2", "10", "4294967296", "1e-300", "-0"]


def option_case(rng: random.Random) -> Case:
    """A command with one option given a random value."""
    value = rng.choice(_OPTION_VALUES)
    paper = str(REPO / "worlds" / "paper_example.yaml")
    choices: list[tuple[str, ...]] = [
        ("new-world", "--seed", value), ("new-world", "--seed", "1", "--obstructions", value),
        ("new-world", "--seed", "1", "--site-ft", value, "5", "5"),
        ("run", "--seed", value), ("run", "--strategy", value), ("compare", "--seed", value),
        ("console", "--port", value), ("console", "--speed", value), ("console", "--seed", value),
        ("reach", paper, "--resolution", value),
        ("campaign", "--random", value, "--out", "{dir}/c"),
        ("campaign", "--random", "1", "--seed", value, "--out", "{dir}/c"),
        ("campaign", "--random", "1", "--workers", value, "--out", "{dir}/c"),
        ("campaign", "--random", "1", "--obstructions", value, "--out", "{dir}/c"),
        ("campaign", "--random", "1", "--strategies", rng.choice(("foo", ",", "volume,foo",
                                                                  value)), "--out", "{dir}/c"),
        ("run", "--log", rng.choice(("/dev/full", "{dir}", "{dir}/no/such/x.jsonl", ""))),
        ("validate", rng.choice(("", "/dev/zero", "{dir}", "/nonexistent", "/proc/self/mem"))),
        ("report", rng.choice(("", "/dev/zero", "{dir}", "/nonexistent"))),
    ]
    return Case("option", rng.choice(choices))


def make_cases(seed: int, count: int, long: bool = False) -> Iterator[Case]:
    """`count` cases from `seed`, the families interleaved; `long` adds the long run's three."""
    rng = random.Random(seed)
    log_text = base_log()
    makers: list[Callable[[random.Random], Case]] = [
        world_case, world_case, world_case, rulebook_case, rulebook_case, fault_case,
        option_case, state_case, lambda r: log_case(r, log_text), lambda r: log_case(r, log_text),
        lambda r: ground_case(r, mutate_tree, Case),
    ]
    if long:
        makers += [lambda r: ground_case(r, mutate_tree, Case),
                   lambda r: resume_case(r, mutate_tree, mutate_text, Case),
                   lambda r: resume_case(r, mutate_tree, mutate_text, Case),
                   lambda r: console_case(r, Case)]
    for _ in range(count):
        case = rng.choice(makers)(rng)
        # a safety net for the generator: keep each file under 40 MB (past every cap)
        # (the caps are 4 MB for a world or rulebook, 16 MB for a log)
        yield Case(case.family, case.argv, {n: b[:MAX_CASE_BYTES] for n, b in case.files.items()})


REAL: dict[str, Any] = {}  # what stubbed_work replaced, for the console family


@contextlib.contextmanager
def stubbed_work() -> Iterator[None]:
    """Cap the runs; stub the console, meshcat, a reach table and a campaign's pool."""
    import rex_bt.campaign.run as campaign_run
    import rex_bt.cli as cli
    import rex_bt.commands.reach_table as reach_table
    import rex_bt.console.app as console_app
    import rex_bt.run.runner as runner
    import rex_bt.viz.live as live

    def accept(*_args: Any, **_kwargs: Any) -> Any:
        raise Accepted

    class Stub:
        load = staticmethod(accept)

        def __init__(self, *_args: Any, **_kwargs: Any) -> None:
            raise Accepted

    saved = [(console_app, "ConsoleRun"), (live, "LiveServer"),
             (reach_table, "RexArm"), (campaign_run, "run_tasks"),
             (campaign_run, "generate_worlds"), (cli, "build_parser"), (runner, "run_scenario")]
    before = [getattr(module, name) for module, name in saved]
    REAL.update({name: value for (_, name), value in zip(saved, before, strict=True)})
    parser = cli.build_parser()  # built once: argparse's set-up is most of a refused case's time
    try:
        for module, name in saved[:-1]:
            setattr(module, name, Stub if name[0].isupper() else accept)
        cli.build_parser = lambda *_: parser  # type: ignore[assignment]
        runner.run_scenario = capped(REAL["run_scenario"])  # type: ignore[assignment]
        yield
    finally:
        for (module, name), value in zip(saved, before, strict=True):
            setattr(module, name, value)


def _on_alarm(_signum: int, _frame: Any) -> None:
    raise CaseTimeout


def _json_failure(case: Case, argv: list[str], out: str, folder: Path) -> str | None:
    """NaN or Infinity in what the case printed as JSON or wrote as a state file."""
    texts = [("stdout", out)] if "--json" in argv and out.strip() else []
    texts += [(p.name, p.read_text(errors="replace")) for p in folder.glob("again.json")]
    for where, text in texts:
        try:
            strict_json(text)
        except ValueError as err:
            return f"{case.family} {argv}: {where}: {err}"[:400]
    return None


def run_case(case: Case, folder: Path) -> tuple[str, str | None]:
    """Run one case in-process; return (status label, failure description or None)."""
    from rex_bt.cli import main

    for stale in folder.glob("again.json"):
        stale.unlink()
    for name, body in case.files.items():
        (folder / name).write_bytes(body)
    argv = [a.replace("{dir}", str(folder)) for a in case.argv]
    out, err = io.StringIO(), io.StringIO()
    signal.setitimer(signal.ITIMER_REAL, CASE_TIMEOUT_S)
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            if case.family == "console":
                failure = run_console_case(REAL["ConsoleRun"],
                                           json.loads(case.files["requests.json"]))
                return ("served", None) if failure is None else ("failed", f"console {failure}")
            try:
                status: int | str = main(argv)
            except SystemExit as stop:
                status = stop.code if isinstance(stop.code, int) else 2
    except Accepted:
        return "accepted", None
    except CaseTimeout:
        return "hang", f"{case.family} {argv}: no answer in {CASE_TIMEOUT_S:g} s"
    except BaseException as exc:
        return "traceback", f"{case.family} {argv}: {type(exc).__name__}: {exc}"[:400]
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
    if status not in (0, 1, 2):
        return str(status), f"{case.family} {argv}: exit status {status}"
    lines = err.getvalue().splitlines()
    if status == 2 and len(lines) != 1:
        return "2", f"{case.family} {argv}: exit 2 with {len(lines)} stderr lines: {lines[:3]}"
    leaked = [line for line in lines if "Warning:" in line]
    if leaked:
        return str(status), f"{case.family} {argv}: a warning on stderr: {leaked[0][:200]}"
    failure = _json_failure(case, argv, out.getvalue(), folder)
    if failure is not None:
        return str(status), failure
    if status == 2 and "over the run limit of" in lines[0]:
        return "capped", None  # a run past FUZZ_LIMITS: stopped by them, as a campaign would be
    return str(status), None


def fuzz(seed: int, count: int, progress: Callable[[Tally], None] | None = None,
         keep: Path | None = None, long: bool = False, budget_s: float | None = None) -> Tally:
    """Run `count` cases from `seed`; return what was found (failing inputs copied to `keep`).

    `long` adds the long run's families; `budget_s` stops after that much wall time.
    """
    tally = Tally()
    start = time.monotonic()
    previous = signal.signal(signal.SIGALRM, _on_alarm)
    try:
        with tempfile.TemporaryDirectory() as tmp, stubbed_work():
            for k, case in enumerate(make_cases(seed, count, long)):
                if budget_s is not None and time.monotonic() - start > budget_s:
                    break
                folder = Path(tmp) / str(k % 50)
                folder.mkdir(exist_ok=True)
                t0 = time.monotonic()
                rss0 = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
                label, failure = run_case(case, folder)
                jump = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0 - rss0
                if jump > tally.biggest_rss_jump_mb:
                    sizes = {n: len(b) for n, b in case.files.items()}
                    tally.biggest_rss_jump_mb = jump
                    tally.biggest_rss_jump_case = f"{case.family} {case.argv} {sizes}"
                took_s = time.monotonic() - t0
                if took_s > tally.slowest_s:
                    tally.slowest_s, tally.slowest_case = took_s, f"{case.family} {case.argv}"
                tally.cases += 1
                key = f"{case.family}:{label}"
                tally.by_status[key] = tally.by_status.get(key, 0) + 1
                if failure is not None:
                    tally.failures.append(failure)
                    if keep is not None:  # the failing inputs, to reproduce by hand
                        kept = keep / str(k)
                        kept.mkdir(parents=True, exist_ok=True)
                        for name, body in case.files.items():
                            (kept / name).write_bytes(body)
                        (kept / "argv.json").write_text(json.dumps(case.argv))
                        (kept / "failure.txt").write_text(failure)
                if progress is not None and k % 100 == 99:
                    tally.max_rss_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
                    progress(tally)
    finally:
        signal.signal(signal.SIGALRM, previous)
    tally.wall_s = time.monotonic() - start
    tally.max_rss_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    return tally
