"""Bad command-line input is one line and exit status 2, checked before any work or any file."""

from __future__ import annotations

import io
import json
import os
import socket
import subprocess
import sys
from pathlib import Path

import pytest

from rex_bt.campaign.run import CampaignConfig, run_campaign
from rex_bt.campaign.summary import summarize, summary_markdown
from rex_bt.cli import main
from rex_bt.errors import RexError
from rex_bt.record.log import LOG_VERSION, LogWriter, make_header

REPO = Path(__file__).resolve().parents[1]
PAPER = REPO / "worlds" / "paper_example.yaml"
PAPER_TEXT = PAPER.read_text()


def _rex(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    try:
        status = main(list(argv))
    except SystemExit as stop:  # argparse's usage errors
        status = int(stop.code or 0)
    out, err = capsys.readouterr()
    return status, out, err


def _refused(capsys: pytest.CaptureFixture[str], *argv: str) -> str:
    """Run `rex argv`; assert exit 2, one stderr line, no traceback, no stdout; return the line."""
    status, out, err = _rex(capsys, *argv)
    assert (status, out) == (2, ""), (status, out, err)
    assert err.count("\n") == 1 and "Traceback" not in err, err
    return err


@pytest.mark.parametrize(("argv", "message"), [
    (("new-world", "--seed", "-5"), "argument --seed: expected a seed, a whole number from 0"),
    (("new-world", "--seed", "1", "--site-ft", "nan", "5", "5"),
     "argument --site-ft: expected a finite number of at least 2 ft"),
    (("new-world", "--seed", "1", "--obstructions", "-1"), "argument --obstructions"),
    (("campaign", "--random", "1", "--strategies", "foo", "--out", "X"),
     "argument --strategies: expected a comma-separated subset of element, sequence, volume"),
    (("campaign", "--random", "1", "--seed", "-3", "--out", "X"), "argument --seed"),
    (("campaign", "--random", "0", "--out", "X"), "argument --random: expected a number of worlds"),
    (("console", "--port", "-1"), "argument --port: expected a TCP port from 0 to 65535"),
    (("console", "--port", "99999"), "found 99999"),
    (("console", "--speed", "0"), "argument --speed: expected a finite number of at least 0.001"),
    (("console", "--speed", "1e-300"), "argument --speed: expected a finite number of at least"),
    (("console", "--speed", "-1"), "argument --speed"),
    (("console", "--speed", "nan"), "argument --speed"),
    (("console", "--rules", "nope"), "nope: expected a rulebook file or a shipped name"),
    (("run", "--seed", "-1"), "argument --seed: expected a seed"),
    (("run", "--fault", "stop@10s:foo"), "rex: --fault 'stop@10s:foo': expected 'stop@T'"),
    (("reach", str(PAPER), "--resolution", "nan"), "argument --resolution: expected a finite"),
    (("reach", str(PAPER), "--resolution", "inf"), "argument --resolution"),
    (("reach", str(PAPER), "--resolution", "0.001"), "of at least 0.01 m"),
    (("reach", str(PAPER), "--resolution", "0.02"),
     "--resolution 0.02: the grid would have 4.4e5 points per tool and heading; the limit is "
     "3.0e4"),
    (("validate", ""), "rex: '': (file): expected a world file, found an empty path"),
    (("run", ""), "found an empty path"),
])
def test_bad_options_are_one_line(capsys: pytest.CaptureFixture[str], argv: tuple[str, ...],
                                  message: str) -> None:
    """Each of the audit's option tracebacks is now one line naming the option, exit 2."""
    err = _refused(capsys, *argv)
    assert message in err, err
    assert "REX console on" not in err  # nothing was served


def test_campaign_refusals_write_nothing(capsys: pytest.CaptureFixture[str],
                                         tmp_path: Path) -> None:
    """--out naming a file, or a refused campaign, leaves no file behind."""
    existing = tmp_path / "existing.txt"
    existing.write_text("keep")
    err = _refused(capsys, "campaign", "--random", "1", "--out", str(existing))
    assert "expected a folder" in err and existing.read_text() == "keep"
    out = tmp_path / "C0"
    with pytest.raises(RexError, match="--random: expected a number of worlds >= 1"):
        run_campaign(CampaignConfig(out=out, random=0))
    with pytest.raises(RexError, match="--rules"):
        run_campaign(CampaignConfig(out=out, random=1, rules=("nope",)))
    assert not out.exists()


def test_console_port_in_use_is_one_line(capsys: pytest.CaptureFixture[str]) -> None:
    """A port another program holds is refused before the run or meshcat starts."""
    with socket.socket() as holder:
        holder.bind(("127.0.0.1", 0))
        holder.listen()
        port = holder.getsockname()[1]
        err = _refused(capsys, "console", "--no-view", "--port", str(port))
    assert f"cannot listen on 127.0.0.1:{port} (in use)" in err


@pytest.mark.parametrize("target", ["/dev/full", "/proc/version"])
def test_unwritable_log_is_one_line(capsys: pytest.CaptureFixture[str], target: str) -> None:
    """A log that cannot be written (a full device, a /proc file) is one line naming it."""
    if not os.path.exists(target):
        pytest.skip(f"no {target} here")
    with pytest.raises(RexError, match=f"{target}: cannot write the log"):
        LogWriter(target, make_header("w", "volume", "paper1985", 0))


def test_a_closed_stdout_pipe_ends_quietly() -> None:
    """`rex validate WORLD | head -0`: the reader left first; exit 0 and no BrokenPipe traceback."""
    proc = subprocess.Popen([sys.executable, "-m", "rex_bt.cli", "validate", str(PAPER)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, cwd=REPO,
                            env={**os.environ, "PYTHONPATH": str(REPO)})
    assert proc.stdout is not None and proc.stderr is not None
    proc.stdout.close()  # before the child writes a byte
    err = proc.stderr.read().decode()
    assert proc.wait(timeout=60) == 0 and err == ""


def test_broken_pipe_in_process_is_status_0(monkeypatch: pytest.MonkeyPatch) -> None:
    """Any command whose stdout reader has gone ends with status 0 (handled once in cli.main)."""

    class Gone(io.StringIO):
        def write(self, _text: str) -> int:
            raise BrokenPipeError

        def fileno(self) -> int:
            raise ValueError("no descriptor")

    monkeypatch.setattr(sys, "stdout", Gone())
    assert main(["new-world", "--seed", "1"]) == 0


def _write_log(path: Path, lines: list[str]) -> None:
    header = make_header("w", "volume", "paper1985", 0)
    path.write_text("\n".join([json.dumps(header), *lines]) + "\n")


def test_report_skips_and_counts_malformed_lines(capsys: pytest.CaptureFixture[str],
                                                 tmp_path: Path) -> None:
    """A corrupt line 2 no longer drops the rest: it is skipped and counted on stderr."""
    step = {"t_s": 5.0, "kind": "step", "data": {"n": 1, "activity": "start", "region": "site",
                                                 "reason": "go", "rule": "start::init"}}
    ticks = [json.dumps({"type": "tick", "tick": k, "t_s": 5.0 * k, "events": [step]})
             for k in range(1, 4)]
    log = tmp_path / "run.jsonl"
    _write_log(log, ["{corrupt", ticks[0], '{"type": "tick"}', "[" * 100_000, *ticks[1:]])
    status, out, err = _rex(capsys, "report", str(log))
    assert status == 1 and "skipped 3 malformed lines" in err
    assert "halted at tick 0" not in out and "ends at tick 3" in out


def test_report_refuses_an_unknown_log_version(capsys: pytest.CaptureFixture[str],
                                               tmp_path: Path) -> None:
    """`"log_version": 99` is refused, naming what this reader knows."""
    log = tmp_path / "v99.jsonl"
    header = {**make_header("w", "volume", "paper1985", 0), "log_version": 99}
    log.write_text(json.dumps(header) + "\n")
    err = _refused(capsys, "report", str(log))
    assert f"log_version: expected {LOG_VERSION} (this reader's), found 99" in err


def test_report_refuses_a_version_1_log_in_one_line(capsys: pytest.CaptureFixture[str],
                                                    tmp_path: Path) -> None:
    """A log_version 1 log (fields of other types) is one line saying to run again."""
    log = tmp_path / "v1.jsonl"
    header = {**make_header("w", "volume", "paper1985", 0), "log_version": 1}
    log.write_text(json.dumps(header) + "\n")
    err = _refused(capsys, "report", str(log))
    assert "found 1 (an older rex's log" in err and "run again" in err


@pytest.mark.parametrize(("old", "new", "message"), [
    ("tool_change: 90 s", "tool_change: -90 s",
     "tools.tool_change: expected a duration of zero or more, found -90 s"),
    ("rate: 0.003 m3/s", "rate: 0 m3/s", "tools.primary.rate: expected a positive rate, found 0 "
     "m3/s"),
    ("yaw: 0 deg", "yaw: 5 m", "expected an angle with a unit"),
])
def test_errors_speak_the_quantity_s_own_unit(capsys: pytest.CaptureFixture[str], tmp_path: Path,
                                              old: str, new: str, message: str) -> None:
    """A duration is found in s, a rate in m3/s; an angle is 'an angle'."""
    assert old in PAPER_TEXT
    world = tmp_path / "w.yaml"
    world.write_text(PAPER_TEXT.replace(old, new, 1))
    assert message in _refused(capsys, "validate", str(world))


def test_intervals_stay_inside_what_a_statistic_can_be() -> None:
    """A skewed share (0, 0, 100 %) gets an interval inside 0..100, and the table says clipped."""
    rows = [{"strategy": "volume", "rulebook": "paper1985", "outcome": "exposed",
             "target_exposed_pct": v, "clips": c, "strikes": 0} for v, c in ((0, 0), (0, 0),
                                                                          (100, 9))]
    (group,) = summarize(rows)
    pct, clips = group.stats["target_exposed_pct"], group.stats["clips"]
    assert pct.lo == 0.0 and pct.hi == 100.0 and clips.lo == 0.0
    assert "clipped to the statistic's possible range" in summary_markdown([group])


@pytest.mark.parametrize("command", ["validate", "new-world", "reach"])
def test_commands_describe_themselves(capsys: pytest.CaptureFixture[str], command: str) -> None:
    """`rex validate|new-world|reach --help` has a description beyond the usage line."""
    with pytest.raises(SystemExit):
        main([command, "--help"])
    out = capsys.readouterr().out
    assert len(out.split("\n\n")[1]) > 60, out


def test_default_world_is_shown_as_the_path_loaded(monkeypatch: pytest.MonkeyPatch,
                                                   tmp_path: Path) -> None:
    """From another folder, the default world is named by a path that exists from there."""
    from rex_bt.commands.run import resolve_world

    monkeypatch.chdir(tmp_path)
    choice = resolve_world(None)
    assert Path(choice.shown).is_file() and choice.is_paper_example
    monkeypatch.chdir(REPO)
    assert resolve_world(None).shown == "worlds/paper_example.yaml"


def test_reach_shows_progress_and_the_world_s_units(capsys: pytest.CaptureFixture[str],
                                                    monkeypatch: pytest.MonkeyPatch) -> None:
    """A slow reach table reports progress on stderr; the table speaks feet and inches."""
    from rex_bt.commands import reach_grid

    monkeypatch.setattr(reach_grid, "PROGRESS_AFTER_S", -1.0)
    status, out, err = _rex(capsys, "reach", str(PAPER), "--resolution", "1.0")
    assert status == 0
    assert "rex reach: 10/11 done, now secondary -y" in err
    assert out.startswith("reach over paper_example: 5 ft x 5 ft x 5 ft deep, truck at "
                          "(-2 ft 11.4 in, 2 ft 6 in), grid 3 ft 3.4 in")


def test_reach_covers_the_tools_the_world_carries(capsys: pytest.CaptureFixture[str],
                                                   monkeypatch: pytest.MonkeyPatch) -> None:
    """A world with a vacuum gets its five headings too; the paper's world does not (above)."""
    from rex_bt.commands import reach_grid

    monkeypatch.setattr(reach_grid, "PROGRESS_AFTER_S", -1.0)
    world = PAPER.parent / "vacuum_keyhole.yaml"
    status, _, err = _rex(capsys, "reach", str(world), "--resolution", "1.0")
    assert status == 0 and "rex reach: 15/16 done, now vacuum -y" in err


@pytest.mark.parametrize("argv", [("run", "--seed", "\u0661"),
                                  ("new-world", "--seed", "1", "--site-ft", "\u0665", "5", "5")])
def test_option_numbers_take_only_ascii_digits(capsys: pytest.CaptureFixture[str],
                                               argv: tuple[str, ...]) -> None:
    """`--seed ١` is refused like any other non-number (int() and float() would read it)."""
    assert "expected" in _refused(capsys, *argv)


def test_a_name_s_control_and_bidi_characters_are_escaped_in_errors(
    capsys: pytest.CaptureFixture[str], tmp_path: Path,
) -> None:
    """A NUL and a U+202E in a duplicated object name are shown escaped, not raw."""
    text = PAPER.read_text().replace("name: gas_main", 'name: "g\\0as\\u202e"', 1).replace(
        "name: water_line", 'name: "g\\0as\\u202e"', 1)
    path = tmp_path / "w.yaml"
    path.write_text(text)
    assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err
    assert "\x00" not in err and "\u202e" not in err
    assert "'g\\x00as\\u202e', already used by objects[0]" in err


def test_a_path_s_control_characters_are_escaped_in_errors(
    capsys: pytest.CaptureFixture[str], tmp_path: Path,
) -> None:
    """A missing file whose name holds ESC and U+202E is named with both escaped."""
    assert main(["validate", str(tmp_path / "a\x1b[31m\u202eb.yaml")]) == 2
    err = capsys.readouterr().err
    assert "\x1b" not in err and "\u202e" not in err and "a\\x1b[31m\\u202eb.yaml" in err
