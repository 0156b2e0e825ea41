"""The run matrix: which worlds, strategies, rulebooks and seeds a campaign covers."""

from __future__ import annotations

import re
from dataclasses import dataclass, replace
from pathlib import Path

from rex_bt.errors import RexError
from rex_bt.run.config import STRATEGY_NAMES
from rex_bt.world.depth_ranges import DepthRange

BUILTIN_RULEBOOK = "paper1985"
_KNOWLEDGE_DIR = Path(__file__).resolve().parent.parent / "knowledge"

Key = tuple[str, str, str, int]


@dataclass(frozen=True)
class RulebookChoice:
    """A rulebook as a campaign names it: a label for the rows and what the runner is given."""

    label: str  # "paper1985" or the file's stem
    rules: str | None  # None for the built-in paper1985, else a file path
    text: str | None = None  # a file's text, sent with each task (shipped ones: None)


@dataclass(frozen=True)
class Task:
    """One run of a campaign: a plain, picklable record sent to a worker."""

    world_path: str  # absolute path of the world file, where the campaign runs
    strategy: str
    rulebook: str  # label
    rules: str | None  # what `run_scenario(rules=...)` gets
    seed: int
    world_text: str | None = None  # the file's text, so that workers need no shared disk
    rules_text: str | None = None  # the rulebook file's text, likewise (None: by name or built in)

    @property
    def world(self) -> str:
        """The world file's name, the first part of the key."""
        return Path(self.world_path).name

    @property
    def key(self) -> Key:
        """What identifies the run across resumes: world file name, strategy, rulebook, seed."""
        return (self.world, self.strategy, self.rulebook, self.seed)


def parse_strategies(text: str) -> tuple[str, ...]:
    """`"element,volume"` -> ("element", "volume"), checked against the known strategies."""
    names = tuple(dict.fromkeys(s.strip() for s in text.split(",") if s.strip()))
    unknown = [n for n in names if n not in STRATEGY_NAMES]
    if unknown or not names:
        raise RexError(
            f"--strategies: expected a comma-separated subset of {', '.join(STRATEGY_NAMES)}, "
            f"found {text!r}"
        )
    return names


def resolve_rulebooks(values: list[str] | None) -> tuple[RulebookChoice, ...]:
    """Rulebook files (or shipped names) -> labelled rulebooks, each loaded once to check it.

    The built-in paper1985 when none are given. A malformed file raises RulebookError here, once,
    rather than failing every run.
    """
    from rex_bt.knowledge.rulebook import load_rulebook, shipped_names

    if not values:
        return (RulebookChoice(BUILTIN_RULEBOOK, None),)
    books: list[RulebookChoice] = []
    for value in values:
        path = Path(value)
        if path.is_file():
            books.append(RulebookChoice(path.stem, str(path.resolve())))
        elif value == BUILTIN_RULEBOOK:
            books.append(RulebookChoice(BUILTIN_RULEBOOK, None))
        elif (_KNOWLEDGE_DIR / f"{value}.yaml").is_file():
            books.append(RulebookChoice(value, value))  # shipped: the runner loads it by name
        else:
            raise RexError(
                f"--rules: expected a rulebook file or a shipped name "
                f"({', '.join(shipped_names())}), found {value!r}"
            )
    for book in books:
        load_rulebook(book.rules)  # checked, so its text below reads as UTF-8
    books = [replace(b, text=Path(b.rules).read_text(encoding="utf-8"))  # files: absolute paths
             if b.rules is not None and Path(b.rules).is_absolute() else b for b in books]
    labels = [b.label for b in books]
    clashes = sorted({label for label in labels if labels.count(label) > 1})
    if clashes:
        raise RexError(f"--rules: two rulebooks share the name {clashes[0]!r}; rename one")
    return tuple(books)


def discover_worlds(folder: str | Path) -> tuple[Path, ...]:
    """List the *.yaml files of a folder, sorted by name."""
    root = Path(folder)
    if not root.is_dir():
        raise RexError(f"--worlds: expected a folder of *.yaml world files, found {str(root)!r}")
    worlds = tuple(sorted(p.resolve() for p in root.glob("*.yaml") if p.is_file()))
    if not worlds:
        raise RexError(f"--worlds: no *.yaml world files in {str(root)!r}")
    return worlds


def world_file_name(seed: int) -> str:
    """Name the file of the random world generated from `seed`."""
    return f"world_{seed:05d}.yaml"


# the first line `rex new-world` writes (rex_bt.world.worldgen): it names the generator's seed
_GENERATED = re.compile(r"# Random world, seed (\d+):")


def world_seed_of(text: str | None) -> int | None:
    """The generator seed a random world's first line records; None for any other world."""
    found = _GENERATED.match(text or "")
    return int(found.group(1)) if found else None


def generate_worlds(folder: Path, count: int, seed: int, obstructions: int,
                    ground: str = "ideal",
                    depths: tuple[DepthRange | None, DepthRange | None] = (None, None),
                    movable_truck: bool = False) -> tuple[Path, ...]:
    """Write `count` random worlds, from generator seeds seed, seed+1, ..., into `folder`.

    An existing file must hold the same text (a resumed campaign regenerates its worlds).
    `depths` are the site's and the target's depth ranges (issue 24; None: the generator's own);
    `movable_truck` lets every world's truck re-park.
    """
    from rex_bt.world.worldgen import generate_world_text  # heavy import, only when needed

    if count < 1:
        raise RexError(f"--random: expected a number of worlds >= 1, found {count}")
    folder.mkdir(parents=True, exist_ok=True)
    paths: list[Path] = []
    for world_seed in range(seed, seed + count):
        path = folder / world_file_name(world_seed)
        text = generate_world_text(world_seed, obstructions=obstructions, ground=ground,
                                   site_depth=depths[0], target_depth=depths[1],
                                   movable_truck=movable_truck)
        if path.exists():
            if path.read_text(encoding="utf-8") != text:
                raise RexError(
                    f"{path}: holds a different world than seed {world_seed} now generates; "
                    "use a new --out"
                )
        else:
            path.write_text(text, encoding="utf-8")
        paths.append(path.resolve())
    return tuple(paths)


def _read_text(path: Path) -> str | None:
    """Read a world file as text; None when it cannot be (its run then fails with the reason)."""
    try:
        return path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError):
        return None


def build_plan(
    worlds: tuple[Path, ...],
    strategies: tuple[str, ...],
    rulebooks: tuple[RulebookChoice, ...],
    seed: int,
) -> tuple[Task, ...]:
    """Every world x strategy x rulebook at `seed`, sorted by key."""
    texts = {world: _read_text(world) for world in worlds}
    tasks = [
        Task(str(world), strategy, book.label, book.rules, seed, texts[world], book.text)
        for world in worlds
        for strategy in strategies
        for book in rulebooks
    ]
    return tuple(sorted(tasks, key=lambda t: t.key))
