"""A world argument takes a shipped world's name; a name that is neither lists the shipped ones."""

from __future__ import annotations

from pathlib import Path

import pytest

from rex_bt.cli import main
from rex_bt.world.shipped import WORLDS_DIR, shipped_world_names


def _rex(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    status = main(list(argv))
    out, err = capsys.readouterr()
    return status, out, err


def test_validate_takes_a_shipped_name(capsys: pytest.CaptureFixture[str],
                                       tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """`rex validate paper_example` from any folder validates the shipped paper example."""
    monkeypatch.chdir(tmp_path)
    status, out, _ = _rex(capsys, "validate", "paper_example")
    assert status == 0 and "valid world 'paper_example'" in out


def test_unknown_world_lists_the_shipped_names(capsys: pytest.CaptureFixture[str],
                                               tmp_path: Path,
                                               monkeypatch: pytest.MonkeyPatch) -> None:
    """A world that is neither a file nor a shipped name is one line listing every shipped name."""
    monkeypatch.chdir(tmp_path)
    for command in ("validate", "run", "reach"):
        status, out, err = _rex(capsys, command, "paper_exampel")
        assert (status, out) == (2, ""), (command, err)
        assert err.count("\n") == 1 and "Traceback" not in err
        assert all(name in err for name in shipped_world_names()), err


def test_a_file_wins_over_a_shipped_name(capsys: pytest.CaptureFixture[str], tmp_path: Path,
                                         monkeypatch: pytest.MonkeyPatch) -> None:
    """A file in the folder named like a shipped world is the file, as with --rules."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "too_deep").write_text("not: [a world")
    status, _, err = _rex(capsys, "validate", "too_deep")
    assert status == 2 and err.startswith("rex: too_deep:"), err


def test_every_shipped_world_is_in_the_folder() -> None:
    """The shipped names are the worlds folder's YAML files, the paper example among them."""
    assert "paper_example" in shipped_world_names()
    assert all((WORLDS_DIR / f"{n}.yaml").is_file() for n in shipped_world_names())
