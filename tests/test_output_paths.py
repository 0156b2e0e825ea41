"""Outputs are checked before the run: writable, regular, never an input; --resume never drifts."""

from __future__ import annotations

import shutil
import time
from pathlib import Path

import pytest

from rex_bt.cli import main
from rex_bt.run.output_paths import OutputPathError, check_output_dir, check_outputs
from tests.safety_fixtures import WORLD

QUICK_S = 20.0  # refused before any digging (a run of the paper's example to 1000 s is longer)


def refused(argv: list[str], capsys: pytest.CaptureFixture[str]) -> str:
    """Run `rex ARGV` in-process; assert exit 2 with one line on stderr, soon; that line."""
    start = time.monotonic()
    assert main(argv) == 2
    assert time.monotonic() - start < QUICK_S
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("rex: "), err
    return err


@pytest.mark.parametrize("state", ["/nonexistent/S.state", "/tmp", "/dev/full"])
def test_an_unwritable_state_path_is_refused_at_once(state: str,
                                                     capsys: pytest.CaptureFixture[str]) -> None:
    """`--state` in a missing folder, a directory or a device: one line, exit 2, before the run."""
    assert "--state" in refused(["run", "--fault", "stop@1000s", "--state", state], capsys)


@pytest.mark.parametrize("mcap", ["/nonexistent/run.mcap", "/tmp", "/dev/full"])
def test_an_unwritable_mcap_path_is_refused_at_once(mcap: str,
                                                    capsys: pytest.CaptureFixture[str]) -> None:
    """`--mcap` in a missing folder, onto a directory or a device: one line, exit 2, no run."""
    assert "--mcap" in refused(["run", "--mcap", mcap], capsys)


@pytest.mark.parametrize("option", ["--log", "--html", "--state", "--mcap"])
def test_an_output_that_is_the_world_file_is_refused(option: str, tmp_path: Path,
                                                     capsys: pytest.CaptureFixture[str]) -> None:
    """`rex run W --log W` (or --html, --state, --mcap; by another spelling) never overwrites W."""
    world = tmp_path / "w.yaml"
    shutil.copy(WORLD, world)
    before = world.read_bytes()
    line = refused(["run", str(world), option, str(tmp_path / "." / "w.yaml")], capsys)
    assert "input" in line and world.read_bytes() == before


def test_a_hard_link_to_an_input_is_the_same_file(tmp_path: Path) -> None:
    """Same inode, other name: still the input."""
    world = tmp_path / "w.yaml"
    shutil.copy(WORLD, world)
    (tmp_path / "link.yaml").hardlink_to(world)
    with pytest.raises(OutputPathError, match="input"):
        check_outputs({"--log": tmp_path / "link.yaml"}, {"WORLD": world})


def test_two_outputs_may_not_be_one_file(tmp_path: Path) -> None:
    """--log and --state on one path would clobber each other."""
    with pytest.raises(OutputPathError, match="same file"):
        check_outputs({"--log": tmp_path / "a", "--state": tmp_path / "a"}, {})


def test_a_campaign_folder_must_be_writable(tmp_path: Path) -> None:
    """`--out` that is a file, or under a file, is refused before any run."""
    (tmp_path / "f").write_text("x")
    for bad in (tmp_path / "f", tmp_path / "f" / "sub"):
        with pytest.raises(OutputPathError):
            check_output_dir("--out", bad)
    check_output_dir("--out", tmp_path / "new" / "deeper")  # made later, with its parents


@pytest.fixture(scope="module")
def saved_state(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A paper run halted at 300 s and saved."""
    state = tmp_path_factory.mktemp("state") / "S.state"
    assert main(["run", "--fault", "stop@300s", "--state", str(state), "--json"]) == 1
    return state


@pytest.mark.parametrize("extra", [
    ["worlds/too_deep.yaml"], ["--strategy", "element"], ["--seed", "3"],
    ["--rules", "improved"],
])
def test_resume_refuses_options_that_conflict_with_the_saved_run(
        extra: list[str], saved_state: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A WORLD, --strategy, --seed or --rules other than the saved run's: exit 2, one line."""
    root = Path(__file__).resolve().parent.parent
    argv = ["run", *[str(root / a) if a.endswith(".yaml") else a for a in extra],
            "--resume", str(saved_state)]
    assert "--resume" in refused(argv, capsys)


def test_resume_refuses_to_log_over_its_own_state(saved_state: Path,
                                                  capsys: pytest.CaptureFixture[str]) -> None:
    """`--resume S --log S` would destroy the saved run."""
    before = saved_state.read_bytes()
    assert "input" in refused(["run", "--resume", str(saved_state), "--log", str(saved_state)],
                              capsys)
    assert saved_state.read_bytes() == before


def test_log_refuses_to_overwrite_without_force(tmp_path: Path,
                                                capsys: pytest.CaptureFixture[str]) -> None:
    """`--log F` onto an existing F is one line naming --force, and F is untouched."""
    log = tmp_path / "run.jsonl"
    log.write_text("an earlier run's log\n")
    assert "--force" in refused(["run", "--log", str(log)], capsys)
    assert log.read_text() == "an earlier run's log\n"


def test_log_with_force_overwrites(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """`--log F --force` replaces F with the new run's log."""
    log = tmp_path / "run.jsonl"
    log.write_text("an earlier run's log\n")
    assert main(["run", "--fault", "stop@10s", "--log", str(log), "--force", "--json"]) == 1
    assert log.read_text().startswith('{"format":"rex-log"')
