"""`rex run`, `rex report`, `rex tree`, `rex compare`, in-process through `rex_bt.cli.main`.

The first group stands a scripted runner in for `rex_bt.run.runner` to check the wiring (exit codes,
JSON, logs) quickly; the second runs the real runner on the paper's example.
"""

from __future__ import annotations

import importlib.util
import json
import sys
import types
from collections.abc import Callable, Iterator, Sequence
from dataclasses import replace
from pathlib import Path
from typing import Any

import pytest
from test_log import emit_paper_run
from test_report import paper_result

from rex_bt.cli import main
from rex_bt.errors import RulebookError
from rex_bt.record.events import EventBus, Listener
from rex_bt.record.results import RunResult
from rex_bt.run.config import RunConfig

REPO = Path(__file__).resolve().parents[1]
PAPER_WORLD = REPO / "worlds" / "paper_example.yaml"
HAVE_RUNNER = importlib.util.find_spec("rex_bt.run.runner") is not None
HAVE_TREES = importlib.util.find_spec("rex_bt.run.trees") is not None
Run = Callable[..., tuple[int, str, str]]


@pytest.fixture
def rex(capsys: pytest.CaptureFixture[str]) -> Run:
    """Call `rex` in-process; return (exit status, stdout, stderr)."""

    def call(*argv: str) -> tuple[int, str, str]:
        status = main(list(argv))
        out, err = capsys.readouterr()
        return status, out, err

    return call


def scripted_run(scenario: Any, config: RunConfig, *, listeners: Sequence[Listener] = (),
                 trace: Callable[[str], None] | None = None) -> RunResult:
    """Stand-in for `run_scenario`: the paper's run, its events, two tree renderings."""
    if config.rules is not None and not Path(config.rules).is_file():
        raise RulebookError(f"{config.rules}: no such rulebook")
    result = paper_result(config.strategy)
    if scenario.name == "lost":
        result = replace(result, outcome="not_found", reason="no target after two scans")
    bus = EventBus()
    for listener in listeners:
        bus.subscribe(listener)
    emit_paper_run(bus, result)
    if trace is not None:
        trace("{-} REX [*]\n    --> scan [*]")
        trace("{-} REX [*]\n    --> primary [*]")
    return replace(result, world="/some/absolute/path.yaml", seed=config.seed)


@pytest.fixture
def scripted_runner(monkeypatch: pytest.MonkeyPatch) -> Iterator[None]:
    """Install the scripted runner as `rex_bt.run.runner`."""
    module = types.ModuleType("rex_bt.run.runner")
    module.PAPER_EXAMPLE = PAPER_WORLD  # type: ignore[attr-defined]
    module.run_scenario = scripted_run  # type: ignore[attr-defined]
    monkeypatch.setitem(sys.modules, "rex_bt.run.runner", module)
    yield


def lost_world(tmp_path: Path) -> Path:
    """Write a copy of the paper's world whose scripted run does not find the target."""
    text = PAPER_WORLD.read_text()
    path = tmp_path / "lost.yaml"
    lines = [("name: lost" if line.startswith("name:") else line) for line in text.splitlines()]
    path.write_text("\n".join(lines) + "\n")
    return path


# --- wiring, with the scripted runner -------------------------------------------------------


@pytest.mark.usefixtures("scripted_runner")
def test_run_prints_listing_outcome_and_stats(rex: Run) -> None:
    """With no world, `rex run` runs the paper's example and prints its report; exposed is 0."""
    status, out, _ = rex("run")
    assert status == 0
    assert out.startswith("REX run: worlds/paper_example.yaml  strategy volume  rulebook paper1985")
    assert "13. Stop" in out and "outcome: exposed" in out and "clips               23" in out


@pytest.mark.usefixtures("scripted_runner")
def test_run_json_is_stable_and_shows_the_world_as_given(rex: Run) -> None:
    """`--json` prints one document, identical across runs, naming the world as the user did."""
    world = str(PAPER_WORLD.relative_to(REPO)) if Path.cwd() == REPO else str(PAPER_WORLD)
    first = rex("run", world, "--json", "--seed", "3")
    assert first == rex("run", world, "--json", "--seed", "3")
    doc = json.loads(first[1])
    assert (doc["world"], doc["seed"], doc["strategy"]) == (world, 3, "volume")
    assert len(doc["steps"]) == 13 and doc["stats"]["clips"] == 23


@pytest.mark.usefixtures("scripted_runner")
def test_exit_status_1_when_not_exposed(rex: Run, tmp_path: Path) -> None:
    """A run that worked but did not expose the target exits 1."""
    status, out, _ = rex("run", str(lost_world(tmp_path)))
    assert status == 1 and "outcome: not_found - no target after two scans" in out


@pytest.mark.usefixtures("scripted_runner")
@pytest.mark.parametrize(("argv", "message"), [
    (("run", "nowhere.yaml"), "rex: nowhere.yaml: (file): expected an existing world file"),
    (("run", "--strategy", "shovel"), "rex: unknown strategy 'shovel': expected one of element"),
    (("run", "--rules", "nowhere-rules.yaml"), "rex: nowhere-rules.yaml: no such rulebook"),
])
def test_bad_input_exits_2_with_one_line(rex: Run, argv: tuple[str, ...], message: str) -> None:
    """A missing world, an unknown strategy or a bad rulebook is one stderr line and status 2."""
    status, out, err = rex(*argv)
    assert status == 2 and out == "" and err.startswith(message) and err.count("\n") == 1


@pytest.mark.usefixtures("scripted_runner")
def test_bad_world_file_exits_2(rex: Run, tmp_path: Path) -> None:
    """A malformed world file is reported by the loader as one line, status 2."""
    bad = tmp_path / "bad.yaml"
    bad.write_text("site: [1, 2\n")
    status, _, err = rex("run", str(bad))
    assert status == 2 and err.startswith(f"rex: {bad}")


@pytest.mark.usefixtures("scripted_runner")
def test_log_then_report_reproduces_the_output(rex: Run, tmp_path: Path) -> None:
    """`rex report LOG` prints exactly what `rex run --log LOG` printed, from the log alone."""
    log = tmp_path / "run.jsonl"
    status, out, _ = rex("run", "--log", str(log))
    assert status == 0 and log.is_file()
    assert rex("report", str(log)) == (0, out, "")
    assert rex("report", str(log), "--json")[1] == rex("run", "--json")[1]


@pytest.mark.usefixtures("scripted_runner")
def test_report_of_a_killed_run(rex: Run, tmp_path: Path) -> None:
    """A log cut mid-line still replays its steps, with a note that the run did not finish."""
    log = tmp_path / "run.jsonl"
    rex("run", "--log", str(log))
    whole = log.read_bytes()
    log.write_bytes(whole[: whole.rindex(b'{"result"') - 40])
    status, out, err = rex("report", str(log))
    assert status == 1  # the cut removed the outcome event too
    assert "12. Secondary Excavation - under obstruction" in out and "13. Stop" not in out
    assert "has no result line" in err and "incomplete last line was ignored" in err


@pytest.mark.usefixtures("scripted_runner")
def test_trace_prints_each_rendering(rex: Run) -> None:
    """`--trace` prints the tree each time the runner calls back, numbered."""
    _, out, _ = rex("run", "--trace")
    assert "--- tree #1 ---\n{-} REX [*]\n    --> scan [*]" in out
    assert "--- tree #2 ---" in out and out.index("--- tree #2") < out.index("REX run:")


@pytest.mark.usefixtures("scripted_runner")
def test_compare_prints_figure_3_1(rex: Run) -> None:
    """`rex compare` on the paper's world shows all three strategies beside the paper's rows."""
    status, out, _ = rex("compare")
    assert status == 0
    for row in ("element   535 (535)", "sequence  165 (165)", "volume      23 (23)"):
        assert row in out
    assert out.count(": yes") == 4


@pytest.mark.usefixtures("scripted_runner")
def test_compare_json(rex: Run) -> None:
    """`rex compare --json` is one document with the three runs and the four claims."""
    doc = json.loads(rex("compare", "--json")[1])
    assert [r["strategy"] for r in doc["runs"]] == ["element", "sequence", "volume"]
    assert len(doc["claims"]) == 4 and doc["world"] == "worlds/paper_example.yaml"


def test_report_of_a_non_log_exits_2(rex: Run, tmp_path: Path) -> None:
    """`rex report` on a file that is not a log is one line and status 2."""
    path = tmp_path / "x.jsonl"
    path.write_text("hello\n")
    status, _, err = rex("report", str(path))
    assert status == 2 and "not a REX log" in err


# --- the real runner on the paper's example -------------------------------------------------

real = pytest.mark.skipif(not HAVE_RUNNER, reason="rex_bt.run.runner has not landed")
trees = pytest.mark.skipif(not HAVE_TREES, reason="rex_bt.run.trees has not landed")


@real
def test_real_run_json_is_byte_identical(rex: Run) -> None:
    """The same world and seed give the same bytes; the exit status follows the outcome."""
    first = rex("run", "--json")
    assert first == rex("run", "--json")
    assert first[0] == (0 if json.loads(first[1])["outcome"] == "exposed" else 1)


@real
def test_real_log_then_report(rex: Run, tmp_path: Path) -> None:
    """A real run's log replays to the same listing and statistics."""
    log = tmp_path / "run.jsonl"
    status, out, _ = rex("run", "--log", str(log))
    assert rex("report", str(log)) == (status, out, "")
    kinds = {e["kind"] for line in log.read_text().splitlines()[1:-1]
             for e in json.loads(line)["events"]}
    assert {"step", "outcome"} <= kinds


@trees
def test_real_tree_dot_names_the_subtrees(rex: Run, tmp_path: Path) -> None:
    """`rex tree --dot f.dot` writes dot text naming the scan, primary and secondary subtrees."""
    dot = tmp_path / "tree.dot"
    status, out, _ = rex("tree", "--dot", str(dot))
    text = dot.read_text().lower()
    assert status == 0 and text.startswith("digraph")
    assert all(name in text for name in ("scan", "primary", "secondary"))
    assert "scan" in out.lower()


@trees
def test_real_tree_image_without_graphviz(rex: Run, tmp_path: Path,
                                          monkeypatch: pytest.MonkeyPatch) -> None:
    """Asking for a .png without Graphviz's `dot` is one clear line and status 2."""
    monkeypatch.setenv("PATH", str(tmp_path))
    status, _, err = rex("tree", "--dot", str(tmp_path / "tree.png"))
    assert status == 2 and "needs Graphviz's `dot` program" in err


@real
@pytest.mark.slow
def test_real_compare(rex: Run) -> None:
    """`rex compare` runs the three strategies on the paper's example and prints each."""
    _, out, _ = rex("compare")
    for name in ("element", "sequence", "volume"):
        assert any(line.startswith(name) for line in out.splitlines())
    assert out.count("claim:") == 4


@real
@pytest.mark.parametrize("argv", [("run", "--rules", "nowhere-rules.yaml"),
                                  ("run", "--strategy", "shovel"),
                                  ("compare", "nowhere.yaml")])
def test_real_bad_input_exits_2(rex: Run, argv: tuple[str, ...]) -> None:
    """With the real runner, a bad rulebook, strategy or world is one stderr line and status 2."""
    status, out, err = rex(*argv)
    assert status == 2 and out == "" and err.startswith("rex: ") and err.count("\n") == 1


@real
def test_real_field_world_shows_the_field_goal(rex: Run) -> None:
    """The 3 x 4 ft REX field world prints its time beside the paper's 30-minute goal."""
    _, out, _ = rex("run", str(REPO / "worlds" / "rex_field.yaml"))
    assert "field goal: 30 min for 3x4x4 ft; this run: " in out
