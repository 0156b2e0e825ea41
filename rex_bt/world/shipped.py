"""The shipped worlds: a world argument may name one (`paper_example`) instead of a file."""

from __future__ import annotations

from pathlib import Path

from rex_bt.errors import WorldFileError

_PACKAGE = Path(__file__).resolve().parent.parent  # the rex_bt package
# the repository's worlds/ (a checkout or an editable install), else the copy a wheel carries
WORLDS_DIR = next((d for d in (_PACKAGE.parent / "worlds", _PACKAGE / "worlds")
                   if (d / "paper_example.yaml").is_file()), _PACKAGE.parent / "worlds")


def shipped_world_names() -> tuple[str, ...]:
    """The shipped worlds by name (the file's stem), sorted."""
    return tuple(sorted(p.stem for p in WORLDS_DIR.glob("*.yaml")))


def world_file(arg: str | Path) -> str:
    """The world file `arg` names: an existing path (as given), else a shipped world's name.

    A file wins over a shipped name of the same spelling (as `--rules` does). Anything else is
    a WorldFileError that lists the shipped names.
    """
    path = Path(arg)
    text = str(arg)
    if text == "":
        raise WorldFileError("''", "(file)", "a world file", "an empty path")
    if path.exists():
        return text
    name = text.removesuffix(".yaml")
    if "/" not in text and name in shipped_world_names():
        return str(WORLDS_DIR / f"{name}.yaml")
    raise WorldFileError(text, "(file)", "an existing world file or a shipped world "
                         f"({', '.join(shipped_world_names())})", "no such file")
