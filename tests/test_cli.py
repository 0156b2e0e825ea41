"""The `rex` entry point itself: `rex --version`."""

from __future__ import annotations

from importlib.metadata import version

import pytest

from rex_bt.cli import main


def test_version_prints_the_installed_version(capsys: pytest.CaptureFixture[str]) -> None:
    """`rex --version` prints `rex <version of the rex-bt distribution>` and exits 0."""
    with pytest.raises(SystemExit) as stop:
        main(["--version"])
    assert stop.value.code == 0
    assert capsys.readouterr().out == f"rex {version('rex-bt')}\n"


def test_a_run_does_not_look_up_the_version() -> None:
    """Only `--version` reads the installed metadata: a command's start-up does not import it."""
    import subprocess
    import sys

    code = ("import sys; from rex_bt.cli import build_parser; build_parser(); "
            "print('importlib.metadata' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"
