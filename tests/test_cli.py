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
