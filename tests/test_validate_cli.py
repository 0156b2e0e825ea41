"""Tests of `rex validate`: valid worlds summarise in ft/in; malformed ones give one line."""

import random
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from rex_bt.cli import main
from rex_bt.errors import WorldFileError
from rex_bt.world.scenario import load_scenario_text
from rex_bt.world.shipped import shipped_world_names

WORLDS = Path(__file__).resolve().parent.parent / "worlds"
PAPER = (WORLDS / "paper_example.yaml").read_text()


def _run(capsys: pytest.CaptureFixture[str], path: Path) -> tuple[int, str, str]:
    """Run `rex validate path` in-process and return (status, stdout, stderr)."""
    status = main(["validate", str(path)])
    out, err = capsys.readouterr()
    return status, out, err


def _edit(old: str, new: str) -> str:
    """Return the paper example with one exact edit."""
    assert old in PAPER, old
    return PAPER.replace(old, new, 1)


def test_validate_paper_example_prints_feet_and_inches(capsys: pytest.CaptureFixture[str]) -> None:
    """`rex validate worlds/paper_example.yaml` exits 0 and lists site and objects in ft/in."""
    status, out, err = _run(capsys, WORLDS / "paper_example.yaml")
    assert status == 0 and err == ""
    assert "site: 5 ft (x) x 5 ft (y) x 5 ft deep, soil grid 1 in" in out
    assert "primary: auger, element 1 ft x 1 ft x 6 in, tolerance 6 in" in out
    assert "truck: x -2 ft 11.4 in, y 2 ft 6 in, yaw 0 deg" in out
    assert (
        "gas_main: target, steel, carries gas, 4 in x 4 in, along x at y 3 ft, depth 4 ft "
        "(top 3 ft 10 in), preplanned ± 3 in"
    ) in out
    assert (
        "water_line: obstruction, cast_iron, 4 in x 4 in, along y at x 2 ft 6 in, "
        "depth 2 ft 6 in (top 2 ft 4 in), not preplanned"
    ) in out


# (case id, file text or bytes, field the error must name, exact message after "rex: FILE")
MALFORMED: list[tuple[str, str | bytes, str, str | None]] = [
    (
        "yaml_syntax",
        "site: {length_x: 5\nobjects: [\n",
        "(yaml)",
        ":2: (yaml): expected valid YAML, found expected ',' or '}', but got ':'",
    ),
    (
        "empty",
        "",
        "(top)",
        ": (top): expected a mapping with keys site, objects, found an empty file",
    ),
    (
        "binary_junk",
        b"\xff\xfe\x00\x01junk\x80",
        "(file)",
        ":1: (file): expected UTF-8 text, found undecodable byte 0xff at offset 0",
    ),
    ("control_chars", "site: \x01\x02\n", "(file)", None),
    ("top_is_list", "- 1\n- 2\n", "(top)", None),
    (
        "unknown_key",
        _edit("section: [4 in, 4 in]}   # axis", "sectoin: [4 in, 4 in]}   # axis"),
        "objects[0].two_point.sectoin",
        ":18: objects[0].two_point.sectoin: expected one of from, to, section "
        "(did you mean 'section'?), found unknown key 'sectoin'",
    ),
    ("unknown_top_key", _edit("soil_resolution:", "soil_resolutoin:"), "soil_resolutoin", None),
    (
        "missing_key",
        _edit("    role: target\n", ""),
        "objects[0].role",
        ":14: objects[0].role: expected the required key 'role' in objects[0], found no such key",
    ),
    ("missing_site", _edit("site: {length_x: 5, width_y: 5, depth: 5}\n", ""), "site", None),
    (
        "wrong_type_bool",
        _edit("carries_gas: true", "carries_gas: 3"),
        "objects[0].carries_gas",
        ":17: objects[0].carries_gas: expected true or false, found the int 3",
    ),
    (
        "wrong_type_section",
        _edit("section: [4 in, 4 in]}   # axis", "section: 4 in}   # axis"),
        "objects[0].two_point.section",
        ":18: objects[0].two_point.section: expected a list of 2 lengths, found the string '4 in'",
    ),
    (
        "objects_not_list",
        "units: ft\nsite: {length_x: 5, width_y: 5, depth: 5}\nobjects: 3\n",
        "objects",
        ":3: objects: expected a list, found the int 3",
    ),
    (
        "bad_unit",
        _edit("section: [4 in, 4 in]}   # axis", "section: [4 furlong, 4 in]}   # axis"),
        "objects[0].two_point.section[0]",
        ":18: objects[0].two_point.section[0]: expected a length with a unit (m, cm, mm, in, ft), "
        "e.g. '5 ft', found '4 furlong' (unknown length unit 'furlong')",
    ),
    (
        "missing_unit",
        _edit("units: ft\n", ""),
        "site.length_x",
        ":5: site.length_x: expected a length with a unit (m, cm, mm, in, ft), e.g. '5 ft' "
        "(or set a file-wide 'units:'), found the bare number 5 with no unit",
    ),
    ("bad_file_unit", _edit("units: ft", "units: feet"), "units", None),
    ("duration_unit", _edit("tool_change: 90 s", "tool_change: 90 ft"), "tools.tool_change", None),
    (
        "negative_size",
        _edit("section: [4 in, 4 in]}   # axis", "section: [-4 in, 4 in]}   # axis"),
        "objects[0].two_point.section[0]",
        ":18: objects[0].two_point.section[0]: expected a positive size, found -4 in",
    ),
    (
        "zero_site",
        _edit("depth: 5}", "depth: 0}"),
        "site.depth",
        ":6: site.depth: expected a positive size, found 0 in",
    ),
    ("diagonal_pipe", _edit("to: [5, 3, 4]", "to: [5, 4, 4]"), "objects[0].two_point.to", None),
    (
        "no_target",
        _edit("role: target", "role: obstruction"),
        "objects",
        ":13: objects: expected exactly one object with role: target, found 0 (none)",
    ),
    (
        "two_targets",
        _edit("role: obstruction", "role: target"),
        "objects[1].role",
        ":21: objects[1].role: expected exactly one object with role: target, "
        "found 2 (objects[0] 'gas_main', objects[1] 'water_line')",
    ),
    (
        "outside_site",
        _edit("from: [2.5, 0, 2.5], to: [2.5, 5, 2.5]", "from: [7, 0, 2.5], to: [7, 5, 2.5]"),
        "objects[1]",
        ":20: objects[1]: expected an object at least partly inside the site, "
        "found 'water_line' wholly outside it",
    ),
    (
        "overlap",
        _edit("from: [2.5, 0, 2.5], to: [2.5, 5, 2.5]", "from: [2.5, 0, 4], to: [2.5, 5, 4]"),
        "objects[1]",
        ":20: objects[1]: expected objects that do not overlap, "
        "found 'water_line' overlapping objects[0] 'gas_main' by 0.00105 m3",
    ),
    (
        "duplicate_name",
        _edit("name: water_line", "name: gas_main"),
        "objects[1].name",
        ":20: objects[1].name: expected a unique object name, "
        "found 'gas_main', already used by objects[0]",
    ),
    (
        "truck_inside",
        _edit("x: -0.9 m", "x: 1 m"),
        "truck",
        ":12: truck: expected the truck parked outside the site footprint (x <= 0 or x >= 1.524 m, "
        "or y <= 0 or y >= 1.524 m), found x = 1 m, y = 0.762 m, inside the site",
    ),
    (
        "duplicate_key",
        _edit("  tool_change: 90 s\n", "  tool_change: 90 s\n  tool_change: 80 s\n"),
        "tools.tool_change",
        ":12: tools.tool_change: expected each key once, found a duplicate key 'tool_change'",
    ),
    ("bad_material", _edit("material: steel", "material: steal"), "objects[0].material", None),
    (
        "both_geometries",
        _edit("    map: {uncertainty: 3 in}", "    faces: {min_x: 0}\n    map: {}"),
        "objects[0]",
        None,
    ),
    ("bad_fault", PAPER + "faults: [stop@300]\n", "faults[0]", None),
    ("fault_kind", PAPER + "faults: [meteor@3 s]\n", "faults[0]", None),
    (
        "faces_inverted",
        _edit(
            "    two_point: {from: [2.5, 0, 2.5], to: [2.5, 5, 2.5], section: [4 in, 4 in]}",
            "    faces: {min_x: 1, max_x: 1, min_y: 0, max_y: 1, min_depth: 1, max_depth: 2}",
        ),
        "objects[1].faces.max_x",
        None,
    ),
    ("huge_number", _edit("depth: 5}", "depth: 1" + "0" * 400 + "}"), "site.depth", None),
    ("alias_bomb", "a: &a [*a]\n", "a", None),
]


@pytest.mark.parametrize(
    ("case", "content", "field", "message"), MALFORMED, ids=[m[0] for m in MALFORMED]
)
def test_malformed_world_is_one_error_line(
    case: str,
    content: str | bytes,
    field: str,
    message: str | None,
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
) -> None:
    """Each malformed file exits 2 with one stderr line naming the file and the field."""
    path = tmp_path / f"{case}.yaml"
    if isinstance(content, bytes):
        path.write_bytes(content)
    else:
        path.write_text(content)
    status, out, err = _run(capsys, path)
    assert status == 2 and out == ""
    assert err.count("\n") == 1 and "Traceback" not in err
    assert err.startswith(f"rex: {path}")
    assert f" {field}: expected " in err
    if message is not None:
        assert err == f"rex: {path}{message}\n"


def test_missing_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A path that does not exist is one line, exit 2."""
    path = tmp_path / "nope.yaml"
    assert _run(capsys, path) == (
        2,
        "",
        f"rex: {path}: (file): expected an existing world file or a shipped world "
        f"({', '.join(shipped_world_names())}), found no such file\n",
    )


def test_directory(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A directory given as the world is one line, exit 2."""
    assert _run(capsys, tmp_path) == (
        2,
        "",
        f"rex: {tmp_path}: (file): expected a world file, found a directory\n",
    )


def test_real_entry_point_subprocess(tmp_path: Path) -> None:
    """`python -m rex_bt.cli validate` exits 0 on the paper world, 2 and one line on a bad one."""
    ok = subprocess.run(
        [sys.executable, "-m", "rex_bt.cli", "validate", str(WORLDS / "paper_example.yaml")],
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert ok.returncode == 0 and "gas_main: target" in ok.stdout
    bad = tmp_path / "bad.yaml"
    bad.write_text(_edit("role: target", "role: obstruction"))
    run = subprocess.run(
        [sys.executable, "-m", "rex_bt.cli", "validate", str(bad)],
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert run.returncode == 2 and run.stdout == ""
    assert (
        run.stderr
        == f"rex: {bad}:13: objects: expected exactly one object with role: target, "
        "found 0 (none)\n"
    )


_JUNK: list[object] = [
    None,
    0,
    -1,
    1e400,
    10**400,
    "x",
    "5 ft",
    [],
    {},
    [1, 2],
    True,
    ".nan",
    {"a": 1},
    "-3 in",
]


def _mutate(data: object, rng: random.Random) -> object:
    """Delete or replace one random node of a parsed world (in place), return the root."""
    slots: list[tuple[dict | list, object]] = []  # type: ignore[type-arg]

    def walk(node: object) -> None:
        if isinstance(node, dict):
            for k, v in node.items():
                slots.append((node, k))
                walk(v)
        elif isinstance(node, list):
            for i, v in enumerate(node):
                slots.append((node, i))
                walk(v)

    walk(data)
    parent, key = rng.choice(slots)
    if rng.random() < 0.35:
        del parent[key]  # type: ignore[arg-type]
    else:
        parent[key] = rng.choice(_JUNK)  # type: ignore[index]
    return data


def test_fuzzed_worlds_load_or_raise_world_file_error() -> None:
    """Mutated shipped worlds (deleted keys, wrong types, truncation, random bytes) never crash."""
    rng = random.Random(1985)
    texts = [p.read_text() for p in sorted(WORLDS.glob("*.yaml"))]
    outcomes = {"loaded": 0, "rejected": 0}
    for _ in range(1500):
        text = rng.choice(texts)
        mode = rng.random()
        if mode < 0.5:
            data = yaml.safe_load(text)
            for _ in range(rng.randint(1, 3)):
                data = _mutate(data, rng)
            mutated = yaml.safe_dump(data)
        elif mode < 0.7:
            mutated = text[: rng.randrange(len(text))]
        elif mode < 0.85:
            raw = bytearray(text.encode())
            for _ in range(rng.randint(1, 6)):
                raw[rng.randrange(len(raw))] = rng.randrange(256)
            mutated = raw.decode("latin-1")
        else:
            i = rng.randrange(len(text))
            mutated = (
                text[:i]
                + rng.choice(["{", "[", ":", "- ", "\t", "&a ", "*a", "? ", "'", "|"])
                + text[i:]
            )
        try:
            load_scenario_text(mutated, "fuzz.yaml")
            outcomes["loaded"] += 1
        except WorldFileError as err:
            assert "\n" not in str(err)
            outcomes["rejected"] += 1
    assert outcomes["rejected"] > 100 and outcomes["loaded"] > 10
