"""State files are data: JSON of REX's own classes, checked before anything is built; never code."""

from __future__ import annotations

import json
import os
import pickle
import re
import subprocess
import sys
import time
import tracemalloc
from functools import lru_cache
from pathlib import Path
from typing import Any

import pytest

from rex_bt.run.config import RunConfig
from rex_bt.run.state import (
    MAX_STATE_NODES,
    STATE_FORMAT,
    STATE_VERSION,
    StateError,
    load_state,
)
from tests.safety_fixtures import run_with

ROOT = Path(__file__).resolve().parent.parent


class _Exploit:
    """Unpickling this runs a shell command (what `pickle.load` of a crafted file did)."""

    def __init__(self, marker: Path) -> None:
        self.marker = marker

    def __reduce__(self) -> tuple[Any, tuple[str]]:
        return os.system, (f"touch {self.marker}",)


def _rex(*argv: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "rex_bt.cli", *argv], capture_output=True,
                          text=True, cwd=ROOT, check=False, timeout=120,
                          env={**os.environ, "PYTHONPATH": str(ROOT)})


@pytest.mark.parametrize("command", ["run", "console"])
def test_a_crafted_pickle_runs_nothing(command: str, tmp_path: Path) -> None:
    """`rex run/console --resume` of a pickle calling os.system: exit 2, no marker file."""
    marker = tmp_path / "pwned"
    evil = tmp_path / "evil.state"
    evil.write_bytes(pickle.dumps(_Exploit(marker)))
    done = _rex(command, "--resume", str(evil), "--port", "0") if command == "console" else (
        _rex(command, "--resume", str(evil)))
    assert done.returncode == 2, done.stderr
    assert done.stderr.count("\n") == 1 and "not a REX state file" in done.stderr
    assert not marker.exists(), "the file's code ran"


@lru_cache(maxsize=1)
def _saved_document(folder: str) -> dict[str, Any]:
    """A real saved run (the paper's example halted at 700 s), as JSON."""
    state = Path(folder) / "real.state"
    halted, _ = run_with(["stop@700s"], RunConfig(state_path=state))
    assert halted.outcome == "halted"
    doc: dict[str, Any] = json.loads(state.read_text())
    return doc


@pytest.fixture(scope="module")
def saved(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    """The saved document, made once for the module."""
    return _saved_document(str(tmp_path_factory.mktemp("saved")))


def test_the_file_is_versioned_json_of_plain_data(saved: dict[str, Any]) -> None:
    """Header format/version/strategy/seed; the body names only rex_bt and robot classes."""
    assert (saved["format"], saved["version"]) == (STATE_FORMAT, STATE_VERSION)
    assert (saved["strategy"], saved["seed"]) == ("volume", 0)
    classes = set(re.findall(r'"\$obj":"([^"]+)"', json.dumps(saved, separators=(",", ":"))))
    assert "rex_bt.behaviours.context.RunContext" in classes
    assert all(c.startswith(("rex_bt.", "robot.")) for c in classes), classes


def _write(tmp_path: Path, doc: Any) -> Path:
    path = tmp_path / "x.state"
    path.write_text(json.dumps(doc))
    return path


def _tamper(saved: dict[str, Any], old: str, new: str) -> dict[str, Any]:
    text = json.dumps(saved, separators=(",", ":"))
    assert old in text
    doc: dict[str, Any] = json.loads(text.replace(old, new, 1))
    return doc


@pytest.mark.parametrize(("old", "new", "says"), [
    ('"format":"rex-state"', '"format":"other"', "not a REX state file"),
    (f'"version":{STATE_VERSION}', '"version":99', "version 99"),
    ('"$obj":"rex_bt.record.tally.Tally"', '"$obj":"os.system"', "a REX state class"),
    ('"$obj":"rex_bt.record.tally.Tally"', '"$obj":"subprocess.Popen"', "a REX state class"),
    ('"$nd":"<f8"', '"$nd":"|O"', "numpy dtype"),
    ('"$nd":"<f8","shape":[', '"$nd":"<f8","shape":[7777,', "bytes of"),
    ('"$ref":', '"$ref":-5,"x":', "reference"),
    ('"strategy":{', '"strategy":{"$obj":"rex_bt.world.geometry.Cuboid","id":-9,"attrs":{}},"z":{',
     "field"),
])
def test_a_tampered_file_is_refused_in_one_line(saved: dict[str, Any], tmp_path: Path, old: str,
                                                new: str, says: str) -> None:
    """Wrong format, version, class, dtype, byte count, reference or field: StateError, named."""
    with pytest.raises(StateError, match=says) as err:
        load_state(_write(tmp_path, _tamper(saved, old, new)))
    assert "\n" not in str(err.value)


def test_a_field_of_the_wrong_type_is_refused(saved: dict[str, Any], tmp_path: Path) -> None:
    """The built objects are checked against their annotations (a str where ticks is an int)."""
    doc = json.loads(json.dumps(saved))
    doc["run"]["attrs"]["ticks"] = "many"
    with pytest.raises(StateError, match="ticks"):
        load_state(_write(tmp_path, doc))


@pytest.mark.parametrize("content", [b"", b"\x80\x04garbage", b"[" * 100_000, b'{"format": NaN}',
                                     b"\xff\xfe"])
def test_garbage_is_refused_in_one_line(content: bytes, tmp_path: Path) -> None:
    """Empty, binary, deeply nested or non-JSON files: StateError, never a traceback."""
    path = tmp_path / "g.state"
    path.write_bytes(content)
    with pytest.raises(StateError) as err:
        load_state(path)
    assert "\n" not in str(err.value)


def test_directories_and_devices_are_refused(tmp_path: Path) -> None:
    """Only a regular file is read (no /dev/zero, no FIFO hang)."""
    for path in (tmp_path, Path("/dev/zero")):
        with pytest.raises(StateError, match="regular"):
            load_state(path)


def test_no_unsafe_deserialiser_is_left_in_the_package() -> None:
    """No pickle, marshal, eval/exec or unsafe yaml.load anywhere in rex_bt/ or robot/."""
    unsafe = re.compile(r"\bimport pickle\b|\bpickle\.loads?\(|\bmarshal\.|(?<![.\w])eval\(|"
                        r"(?<![.\w])exec\(|yaml\.load\(|yaml\.unsafe_load|yaml\.full_load|"
                        r"Loader=yaml\.(Unsafe|Full)?Loader")
    hits = [f"{p}:{n}" for folder in ("rex_bt", "robot") for p in (ROOT / folder).rglob("*.py")
            for n, line in enumerate(p.read_text().splitlines(), 1) if unsafe.search(line)]
    assert not hits, hits


def test_a_file_of_millions_of_nodes_is_refused_before_it_is_decoded(tmp_path: Path) -> None:
    """A state of MAX_STATE_NODES zeros (12 MB) is refused quickly, in a few MB, not decoded."""
    path = tmp_path / "zeros.state"
    head = b'{"format":"rex-state","version":%d,"run":[' % STATE_VERSION
    path.write_bytes(head + b"0," * MAX_STATE_NODES + b"0]}")
    tracemalloc.start()
    started = time.perf_counter()
    try:
        with pytest.raises(StateError, match=f"at most {MAX_STATE_NODES} JSON nodes") as err:
            load_state(path)
        elapsed_s = time.perf_counter() - started
        peak_bytes = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert "\n" not in str(err.value)
    assert peak_bytes < 24 * 2**20 and elapsed_s < 5.0, (peak_bytes, elapsed_s)
