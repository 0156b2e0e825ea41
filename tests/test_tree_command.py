"""`rex tree`: its "wrote" lines on stderr, `-` for stdout, and no tree text before a failure."""

from __future__ import annotations

from pathlib import Path

import pytest

from rex_bt.cli import main


def _rex(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    status = main(list(argv))
    out, err = capsys.readouterr()
    return status, out, err


def test_wrote_line_goes_to_stderr(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    """`rex tree --xml F` leaves stdout the tree text alone; "wrote F" is on stderr."""
    xml = tmp_path / "t.xml"
    status, out, err = _rex(capsys, "tree", "--xml", str(xml))
    assert status == 0 and xml.is_file()
    assert "wrote" not in out and err == f"wrote {xml}\n"


@pytest.mark.parametrize(("option", "start"), [("--xml", "<?xml"), ("--dot", "digraph")])
def test_dash_writes_the_export_to_stdout_alone(capsys: pytest.CaptureFixture[str],
                                                tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                                option: str, start: str) -> None:
    """`--xml -` (or `--dot -`) prints only that export and makes no file named `-`."""
    monkeypatch.chdir(tmp_path)
    status, out, err = _rex(capsys, "tree", option, "-")
    assert (status, err) == (0, "")
    assert out.startswith(start) and "Blackboard" not in out
    assert not (tmp_path / "-").exists()


def test_dot_image_without_graphviz_prints_no_tree(capsys: pytest.CaptureFixture[str],
                                                   tmp_path: Path,
                                                   monkeypatch: pytest.MonkeyPatch) -> None:
    """A .png without Graphviz's `dot` fails with one line before any tree text is printed."""
    monkeypatch.setenv("PATH", str(tmp_path))
    status, out, err = _rex(capsys, "tree", "--dot", str(tmp_path / "t.png"))
    assert (status, out) == (2, "")
    assert err.count("\n") == 1 and "needs Graphviz's `dot` program" in err
