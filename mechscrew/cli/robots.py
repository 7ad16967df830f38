"""``mechscrew robots``: example-robot-data's robots with their loop counts."""

from __future__ import annotations

import argparse
import json
import sys

__all__ = ["add", "main"]


def add(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    """The ``robots`` subcommand's parser."""
    lister = sub.add_parser("robots", help="list example-robot-data's robots with their loop counts")
    lister.add_argument("--format", choices=("text", "json"), default="text",
                        help="a table for a person (text) or a JSON list (default: text)")


def main(args: argparse.Namespace) -> int:
    """``mechscrew robots``: the exit code."""
    import urdf_ext
    from mechscrew import kinematics
    from mechscrew.io import names
    from mechscrew.io.registry import installed_robots
    from mechscrew.io.text import escape_controls

    fmt = args.format
    robots = installed_robots()
    if not robots:
        print("mechscrew: error: example-robot-data is not installed; pip install example-robot-data",
              file=sys.stderr)
        return 2
    rows: list[dict[str, object]] = []
    if fmt == "text":
        print(f"{'robot':<28} {'base':<9} {'joints':>6} {'F':>4} {'loops':>5} {'couplings':>9}  file")
    for name, (robot, file) in robots.items():
        shown = str(file.relative_to(file.parents[2]))
        try:
            model = urdf_ext.load(file, floating=robot.floating)
        except urdf_ext.UrdfExtError as err:
            rows.append({"robot": name, "file": shown, "error": names.scrub(str(err))})
            if fmt == "text":
                print(f"{name:<28} error: {escape_controls(str(err))}")
            continue
        row: dict[str, object] = {
            "robot": name, "base": "floating" if robot.floating else "fixed", "joints": len(model.tree_joints),
            "gross_freedom": kinematics.sizes(model)[1] + sum(lp.local_freedoms.shape[1] for lp in model.loops),
            "loops": len(model.loops), "couplings": len(model.couplings), "file": shown,
        }
        rows.append(row)
        if fmt == "text":
            print(escape_controls(f"{name:<28} {row['base']:<9} {row['joints']:>6} {row['gross_freedom']:>4} "
                                  f"{row['loops']:>5} {row['couplings']:>9}  {shown}"))
    if fmt == "json":
        print(json.dumps(rows, indent=2))
    return 0
