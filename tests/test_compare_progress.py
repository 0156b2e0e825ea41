"""`rex compare` reports progress on stderr, terminal or not; `--quiet` keeps stderr empty."""

from __future__ import annotations

import pytest

from rex_bt.cli import main


@pytest.mark.slow
def test_compare_says_each_strategy_on_stderr_and_quiet_does_not(
        capsys: pytest.CaptureFixture[str]) -> None:
    """Off a terminal each strategy has a `running` and a `done` line; --quiet prints none."""
    assert main(["compare", "worlds/too_deep.yaml"]) == 1
    out, err = capsys.readouterr()
    for k, name in enumerate(("element", "sequence", "volume"), start=1):
        assert f"rex compare: {name} ({k}/3): running\n" in err
        assert f"rex compare: {name} ({k}/3): done: " in err
    assert main(["compare", "worlds/too_deep.yaml", "--quiet"]) == 1
    quiet_out, quiet_err = capsys.readouterr()
    assert (quiet_out, quiet_err) == (out, "")
