"""Rulebooks: every threshold and choice of the knowledge, loaded from YAML (`--rules FILE`).

The rules are declared in `rule_sections` (one field each); this module reads, checks and
writes back a rulebook from those declarations alone, and `load_rulebook` is its one loader.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field, fields
from functools import cache, lru_cache
from importlib import resources
from pathlib import Path
from typing import Any, TypeVar, get_type_hints

from rex_bt.errors import RulebookError, WorldFileError
from rex_bt.knowledge.rule_fields import (
    CORNERS,
    check_value,
    error,
    is_required,
    spec_of,
    written_value,
)
from rex_bt.knowledge.rule_sections import (
    HEALTH_ACTIONS,
    CornerRules,
    HealthRules,
    IdentityRules,
    KeyholeRules,
    MapRules,
    MiddleRules,
    MotionRules,
    OpeningsRules,
    RiskRules,
    ScanRules,
    SecondaryRules,
    ToleranceZoneRules,
    TopSliceRules,
)
from rex_bt.world.input_files import MAX_RULEBOOK_BYTES, InputFileError, read_input_bytes
from rex_bt.world.schema_check import Doc, Section, describe_value
from rex_bt.world.units import LENGTH_UNITS_M

__all__ = ["CORNERS", "HEALTH_ACTIONS", "PLANNERS", "SHIPPED", "Rulebook", "load_rulebook",
           "parse_rulebook", "rulebook_document", "shipped_names"]

T = TypeVar("T")

SHIPPED = ("paper1985", "modern_18in", "improved", "keyhole")  # shipped rulebooks, by name
PLANNERS = ("paper1985", "keyhole")  # which planning knowledge a rulebook's `planner:` picks
_SECTION_KEY = "rex_section"
_SECTION = {_SECTION_KEY: True}  # marks a Rulebook field as a YAML section of the same name


@dataclass(frozen=True)
class Rulebook:
    """The knowledge's parameters, one section per YAML section; lengths in metres.

    A section without defaults (scan .. tolerance_zone) is required in every rulebook; the
    others may be left out. Each consumer is handed its section (`rules.keyhole`,
    `rules.health`), not the whole book.
    """

    name: str
    description: str
    scan: ScanRules = field(metadata=_SECTION)
    top_slice: TopSliceRules = field(metadata=_SECTION)
    corners: CornerRules = field(metadata=_SECTION)
    middle: MiddleRules = field(metadata=_SECTION)
    secondary: SecondaryRules = field(metadata=_SECTION)
    tolerance_zone: ToleranceZoneRules = field(metadata=_SECTION)
    source: str = "paper1985"
    planner: str = "paper1985"  # the paper's corners and middles, or the keyhole trench
    health: HealthRules = field(default_factory=HealthRules, metadata=_SECTION)
    motion: MotionRules = field(default_factory=MotionRules, metadata=_SECTION)
    keyhole: KeyholeRules = field(default_factory=KeyholeRules, metadata=_SECTION)
    map: MapRules = field(default_factory=MapRules, metadata=_SECTION)
    identity: IdentityRules = field(default_factory=IdentityRules, metadata=_SECTION)
    risk: RiskRules = field(default_factory=RiskRules, metadata=_SECTION)
    openings: OpeningsRules = field(default_factory=OpeningsRules, metadata=_SECTION)


def _section_fields() -> tuple[Any, ...]:
    """The Rulebook's section fields, required ones first (the order a file is checked in)."""
    sections = [f for f in fields(Rulebook) if f.metadata.get(_SECTION_KEY)]
    return tuple(sorted(sections, key=lambda f: not is_required(f)))


@cache
def _section_class(name: str) -> type:
    """The dataclass of the Rulebook's section `name` (its annotation, resolved)."""
    section: type = get_type_hints(Rulebook)[name]
    return section


def shipped_names() -> tuple[str, ...]:
    """The rulebooks shipped in the knowledge folder, by name (paper1985 first, then sorted)."""
    folder = resources.files("rex_bt.knowledge")
    names = sorted(p.name.removesuffix(".yaml") for p in folder.iterdir()
                   if p.name.endswith(".yaml"))
    return tuple(sorted(names, key=lambda n: (n != "paper1985", n)))


RulesSource = Rulebook | str | Path | None  # what a command or a RunConfig names a rulebook by


def load_rulebook(path: RulesSource = None, *, text: str | None = None) -> Rulebook:
    """The one loader of every command: a rulebook by name, file, text or as already parsed.

    Args:
        path: None for the built-in `paper1985`; a shipped rulebook's name; a file; or a parsed
            `Rulebook`, returned as it is.
        text: the file's text, sent along where the file need not exist (a campaign's worker);
            parsed under the name `path`.

    Returns:
        The checked rulebook.

    Raises:
        RulebookError: no such file or name, or a malformed rulebook (one line).
    """
    if isinstance(path, Rulebook):
        return path
    if text is not None:
        return parse_rulebook(text, "rulebook" if path is None else str(path))
    shipped = resources.files("rex_bt.knowledge")
    if path is None:
        return parse_rulebook(shipped.joinpath("paper1985.yaml").read_text(), "paper1985")
    if isinstance(path, str) and path in shipped_names() and not Path(path).exists():
        return parse_rulebook(shipped.joinpath(f"{path}.yaml").read_text(), path)
    return parse_rulebook(_file_text(path), str(path))


def _file_text(path: str | Path) -> str:
    """A rulebook file's text (RulebookError: missing, too big or not UTF-8)."""
    name = str(path)
    try:
        raw = read_input_bytes(path, "a rulebook file", MAX_RULEBOOK_BYTES)
    except InputFileError as err:
        if err.found == "no such file":
            raise RulebookError(
                f"{name}: expected a rulebook file or a shipped name "
                f"({', '.join(shipped_names())}), found no such file"
            ) from None
        raise RulebookError(str(err)) from None
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as err:
        raise RulebookError(f"{name}: expected UTF-8 text, found undecodable byte "
                            f"0x{raw[err.start]:02x} at offset {err.start}") from None


def _parse_doc(text: str, source: str) -> Doc:
    """Read the rulebook's YAML with the world files' reader; its errors become RulebookError.

    That reader gives the node/depth limits, duplicate keys and the line of every field.
    """
    try:
        return Doc(text, source)
    except WorldFileError as err:
        if err.field == "(yaml)":
            at = f" (line {err.line})" if err.line is not None else ""
            raise RulebookError(f"{source}: not valid YAML{at}: {err.found}") from None
        raise RulebookError(str(err)) from None


@lru_cache(maxsize=32)  # a campaign's worker parses one rulebook per run otherwise (~13 ms)
def parse_rulebook(text: str, source: str) -> Rulebook:
    """Validate a rulebook's YAML text; errors name the file, the line and the field.

    Every section and rule is read from its declaration (`rule_sections`), none named here.
    The same text and name give the same (frozen) rulebook, parsed once per process.
    """
    doc = _parse_doc(text, source)
    top = doc.data
    if not isinstance(top, dict):
        raise RulebookError(f"{source}: expected a mapping of rule sections, "
                            f"found {describe_value(top)}")
    sections = _section_fields()
    required = tuple(f.name for f in sections if is_required(f))
    optional = ("name", "description", "units", "planner",
                *(f.name for f in sections if not is_required(f)))
    checked = _checked(lambda: Section.of(doc, "", top, required, optional))
    unit = "in"
    if checked.has("units"):
        unit = _checked(lambda: checked.string("units", tuple(LENGTH_UNITS_M)))
    for key in ("name", "description"):
        if checked.has(key) and not isinstance(top[key], str | int | float):
            raise error(doc, key, "a string", describe_value(top[key]))
    bodies = {f.name: _read_section(doc, checked, f.name, unit) for f in sections}
    planner = top.get("planner", "paper1985")
    if planner not in PLANNERS:
        raise error(doc, "planner", f"one of {', '.join(PLANNERS)}", describe_value(planner))
    return Rulebook(name=str(top.get("name", Path(source).stem)),
                    description=str(top.get("description", "")),
                    source=source, planner=planner, **bodies)


def _read_section(doc: Doc, top: Section, key: str, unit: str) -> Any:
    """One section, every rule it holds checked against its declaration."""
    cls = _section_class(key)
    rules = fields(cls)
    required = tuple(spec_of(f).key for f in rules if is_required(f))
    optional = tuple(spec_of(f).key for f in rules if not is_required(f))
    body = _checked(lambda: top.section(key, required, optional))
    values = {f.name: check_value(doc, f"{key}.{spec_of(f).key}", body.raw(spec_of(f).key),
                                  spec_of(f), unit)
              for f in rules if spec_of(f).key in body.data}
    return cls(**values)


def rulebook_document(rules: Rulebook) -> dict[str, Any]:
    """`rules` as the YAML document `parse_rulebook` reads (lengths in metres), to check it again.

    A saved run's rulebook is data from a file: written back as a rulebook and parsed, it meets
    every check and range a rulebook file does (`rex_bt.run.state_values`).
    """
    doc: dict[str, Any] = {"name": rules.name, "description": rules.description,
                           "units": "m", "planner": rules.planner}
    for section in _section_fields():
        body = getattr(rules, section.name)
        doc[section.name] = {spec_of(f).key: written_value(getattr(body, f.name), spec_of(f))
                             for f in fields(body)}
    return doc


def _checked(build: Callable[[], T]) -> T:
    """Run one schema_check step, its WorldFileError becoming a RulebookError."""
    try:
        return build()
    except WorldFileError as err:
        raise RulebookError(str(err)) from None

