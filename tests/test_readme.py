"""The README's sample outputs are what the tool prints: every ```text block that opens with ``$ mechscrew ...``
is run and its output (stdout, then stderr) compared line by line.

Only what must be is normalised: absolute paths of the checkout and of the scratch folder, durations
(``1.2 s``). A line ``...`` in the README stands for any number of lines (none included). Files written by a
command (``--plot``, ``-o``, ``--write``) go to a scratch folder. A command that needs what this machine may
lack (example-robot-data's robots, the shared corpus) is skipped without it. The README's ``urdf/`` folder is
a user's project: the bundled four-bar and a five-bar whose ``<mechscrew:expect>`` asks for no redundant
constraint (``urdf/gripper.urdf``), made in the scratch folder the commands run in.
"""

from __future__ import annotations

import contextlib
import io
import os
import re
import shlex
import shutil
from dataclasses import dataclass
from pathlib import Path

import pytest

from mechscrew import installed_robots
from mechscrew.cli.main import main

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
#: Options whose value is a file the command writes.
_WRITTEN = ("--plot", "-o", "--output", "--write", "--html")
#: Bundled robots of example-robot-data the README uses (resolved by the loader, not a file).
_ROBOTS = ("cassie", "solo12")
_DURATION = re.compile(r"\b\d+(?:\.\d+)?(?:e-?\d+)? ?(?:s|ms|min)\b")


@dataclass(frozen=True)
class Sample:
    """One README block: its line in the README, the command's arguments and the output shown."""

    line: int
    argv: tuple[str, ...]
    shown: tuple[str, ...]

    @property
    def name(self) -> str:
        return f"README.md:{self.line}: mechscrew {' '.join(self.argv)}"[:100]


def samples(text: str) -> list[Sample]:
    """The ```text blocks of ``text`` that open with ``$ mechscrew``."""
    found, lines, k = [], text.splitlines(), 0
    while k < len(lines):
        if lines[k].strip() == "```text" and k + 1 < len(lines) and lines[k + 1].startswith("$ mechscrew "):
            end = next(i for i in range(k + 1, len(lines)) if lines[i].strip() == "```")
            argv = tuple(shlex.split(lines[k + 1][len("$ mechscrew "):]))
            found.append(Sample(k + 2, argv, tuple(lines[k + 2:end])))
            k = end
        k += 1
    return found


def matches(shown: tuple[str, ...], printed: list[str]) -> bool:
    """Whether ``printed`` is ``shown`` with each ``...`` line standing for any run of lines."""
    if not shown:
        return not printed
    head, rest = shown[0], shown[1:]
    if head.strip() == "...":
        return any(matches(rest, printed[i:]) for i in range(len(printed) + 1))
    return bool(printed) and printed[0] == head and matches(rest, printed[1:])


def _normalised(text: str, scratch: Path) -> list[str]:
    text = text.replace(f"{scratch}{os.sep}", "").replace(str(scratch), ".")
    text = text.replace(f"{ROOT}{os.sep}", "").replace(str(ROOT), ".")
    return [_DURATION.sub("T s", line.rstrip()) for line in text.rstrip("\n").splitlines()]


def _project(scratch: Path) -> None:
    """The README's user project: urdf/four_bar.urdf and urdf/gripper.urdf (a five-bar expected to have C_N 0)."""
    (scratch / "urdf").mkdir()
    shutil.copy(ROOT / "models" / "four_bar.urdf", scratch / "urdf" / "four_bar.urdf")
    five_bar = (ROOT / "models" / "five_bar.urdf").read_text()
    gripper = re.sub(r'redundant_constraints="\d+"', 'redundant_constraints="0"', five_bar, count=1)
    assert gripper != five_bar, "the bundled five-bar states its redundant constraints"
    (scratch / "urdf" / "gripper.urdf").write_text(gripper)


def _argv(sample: Sample, scratch: Path) -> list[str]:
    """The command's arguments: files in the checkout made absolute, written files sent to the scratch folder."""
    argv = list(sample.argv)
    for i, arg in enumerate(argv):
        if i and argv[i - 1] in _WRITTEN:
            argv[i] = str(scratch / "written" / Path(arg).name)
        elif (ROOT / arg).exists() and not (scratch / arg).exists():
            argv[i] = str(ROOT / arg)
    return argv


def _missing(sample: Sample) -> str | None:
    """What the command needs that is not here, or ``None``."""
    for i, arg in enumerate(sample.argv):
        if i and sample.argv[i - 1] in _WRITTEN:
            continue
        if (arg in _ROBOTS or (i == 0 and arg == "robots")) and not installed_robots():
            return "example-robot-data is not installed"
        if arg.startswith("../") and not (ROOT / arg).exists():
            return f"{arg} is not here"
    return None


SAMPLES = samples(README.read_text(encoding="utf-8"))


def test_the_readme_has_samples() -> None:
    """The parser finds the README's sample blocks (a README without any would pass every other test)."""
    assert len(SAMPLES) >= 10
    assert all(s.argv for s in SAMPLES)


def test_matching_stands_dots_for_any_lines() -> None:
    assert matches(("a", "...", "d"), ["a", "b", "c", "d"]) and matches(("a", "...", "b"), ["a", "b"])
    assert not matches(("a", "...", "d"), ["a", "b", "c"]) and not matches(("a",), ["a", "b"])


@pytest.mark.parametrize("sample", SAMPLES, ids=lambda s: s.name)
def test_readme_sample_is_what_the_tool_prints(sample: Sample, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    why = _missing(sample)
    if why:
        pytest.skip(why)
    _project(tmp_path)
    (tmp_path / "written").mkdir()
    monkeypatch.chdir(tmp_path)
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err), contextlib.suppress(SystemExit):
        main(_argv(sample, tmp_path))
    printed = _normalised(out.getvalue(), tmp_path) + _normalised(err.getvalue(), tmp_path)
    shown = tuple(_DURATION.sub("T s", line.rstrip()) for line in sample.shown)
    assert matches(shown, printed), "\n".join(["README shows:", *shown, "", "the tool prints:", *printed])
