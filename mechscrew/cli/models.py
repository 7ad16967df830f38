"""``mechscrew models``: the bundled models (and the dialect examples), each with its one line and loop count.

The one-line descriptions are ``models/index.toml``'s; the loop counts are read from the files
(a file that cannot be read gives its error instead). The JSON rows are ``mechscrew.models/1``.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

__all__ = ["add", "main", "rows"]

#: The descriptions of the bundled models, relative to the models folder.
INDEX = "index.toml"
#: The folder of examples in other dialects (SDFormat, MJCF), listed by file.
DIALECTS = "dialects"


def add(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    """The ``models`` subcommand's parser."""
    lister = sub.add_parser("models", help="list the bundled mechanism models with a line and the loop count each")
    lister.add_argument("--format", choices=("text", "json"), default="text",
                        help="a table for a person (text) or a JSON list (default: text)")


def _descriptions(folder: Path) -> dict[str, str]:
    import tomllib  # only when the models are listed: not on every command's start

    try:
        table = tomllib.loads((folder / INDEX).read_text(encoding="utf-8"))
    except (OSError, tomllib.TOMLDecodeError):
        return {}
    return {str(k): str(v) for k, v in table.items()}


def rows() -> list[dict[str, object]]:
    """One row per bundled model: ``model`` (the name to give, or the file for a dialect example),
    ``file``, ``description`` and ``loops`` (or ``error`` when the file cannot be read)."""
    import urdf_ext
    from mechscrew.io import names
    from mechscrew.io.registry import bundled_models, models_dir

    folder = models_dir()
    described = _descriptions(folder)
    files = [(name, path) for name, path in bundled_models().items()]
    dialects = folder / DIALECTS
    if dialects.is_dir():
        files += [(path.relative_to(folder).as_posix(), path) for path in sorted(dialects.iterdir())
                  if path.is_file() and path.suffix in (".urdf", ".sdf", ".xml", ".xacro")]
    out: list[dict[str, object]] = []
    for name, path in files:
        file = path.relative_to(folder).as_posix()
        row: dict[str, object] = {"model": name, "file": file, "description": described.get(file, "")}
        try:
            row["loops"] = len(urdf_ext.load(path).loops)
        except urdf_ext.UrdfExtError as err:
            row["error"] = names.scrub(str(err))
        out.append(row)
    return out


def main(args: argparse.Namespace) -> int:
    """``mechscrew models``: the exit code."""
    from mechscrew.io.text import escape_controls

    listed = rows()
    if args.format == "json":
        print(json.dumps(listed, indent=2))
        return 0
    width = max((len(str(r["model"])) for r in listed), default=5)
    print(f"{'model':<{width}} {'loops':>5}  description")
    for row in listed:
        loops = row.get("loops", "?")
        text = row["description"] if "loops" in row else f"error: {row['error']}"
        print(escape_controls(f"{row['model']!s:<{width}} {loops!s:>5}  {text}"))
    return 0
