"""Names from a description cannot forge output (issue 25): no line break of any kind in a
robot, link or joint name reaches a command's text output as a line break, and Markdown
shows names as text, never as cells, emphasis, links or images."""

from __future__ import annotations

from pathlib import Path

import pytest

from mechscrew.cli.main import main
from mechscrew.io.text import escape_controls, escape_markdown

from ._hostile import FOUR_BAR, write

#: Every line break XML can hold that a terminal, an editor or ``str.splitlines`` honours, each
#: followed by a forged line.
FORGED = "".join(f"{brk}mechscrew: error: forged {k}" for k, brk in enumerate(("\n", "\r", "\x85", "\u2028",
                                                                                "\u2029")))


def _entities(text: str) -> str:
    return "".join(c if c.isprintable() else f"&#x{ord(c):x};" for c in text)


def _hostile(tmp_path: Path) -> tuple[Path, str]:
    """The four-bar with its robot, a link, a tree joint and the loop joint named with :data:`FORGED`;
    returns the file (its name forged too) and the tree joint's name (to drive it)."""
    text = FOUR_BAR.replace('robot name="four_bar"', f'robot name="R{_entities(FORGED)}"')
    text = text.replace('name="O"', f'name="O{_entities(FORGED)}"')
    text = text.replace('"rocker"', f'"rocker{_entities(FORGED)}"')
    text = text.replace('<loop name="B"', f'<loop name="B{_entities(FORGED)}"')
    return write(tmp_path / f"hostile{FORGED.replace('/', '')}.urdf", text), "O" + FORGED


def _commands(path: Path, joint: str, tmp_path: Path) -> dict[str, list[str]]:
    model = str(path)
    return {
        "check": ["check", model],
        "check-markdown": ["check", model, "--format", "markdown"],
        "check-several": ["check", model, model],
        "check-several-markdown": ["check", model, model, "--format", "markdown"],
        "check-q": ["check", model, "--q", f"{joint}=0.01", "--actuated", joint, "--expect", "mobility=3"],
        "view": ["view", model, "-o", str(tmp_path / "page.html")],
        "sweep": ["sweep", model, "--drive", f"{joint}=0:0.2:3"],
        "sweep-csv": ["sweep", model, "--drive", f"{joint}=0:0.2:3", "--format", "csv"],
        "sample": ["sample", model, "--random", "3"],
        "map": ["map", model, "--grid", f"{joint}=0:0.2:3", "-o", str(tmp_path / "map.npz")],
        "suggest": ["suggest", model, "--limit", "2"],
        "export-urdfplus": ["export", model, "--to", "urdfplus"],
        "export-mjcf": ["export", model, "--to", "mjcf"],
        "export-pinocchio": ["export", model, "--to", "pinocchio"],
    }


_NAMES = ("check", "check-markdown", "check-several", "check-several-markdown", "check-q", "view", "sweep",
          "sweep-csv", "sample", "map", "suggest", "export-urdfplus", "export-mjcf", "export-pinocchio")


@pytest.mark.parametrize("command", _NAMES)
def test_no_name_forges_a_line(command: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path, joint = _hostile(tmp_path)
    code = main(_commands(path, joint, tmp_path)[command])
    out = capsys.readouterr()
    assert code in (0, 1), out.err
    for stream in (out.out, out.err):
        for line in stream.splitlines():  # every line break Python knows (\r, U+0085, U+2028, ...)
            assert "forged" not in line or not line.lstrip("*>-|` ").startswith("mechscrew: error: forged"), line
    assert "forged" in out.out  # the names are shown, escaped
    shown = {"export-urdfplus": "&#x2028;", "export-mjcf": "&#x2028;", "export-pinocchio": "\\u2028"}
    assert shown.get(command, escape_controls("\u2028")) in out.out


def test_exported_xml_keeps_the_names(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """Written as character references, the names mean the same: the export reads back as the model."""
    import urdf_ext

    path, joint = _hostile(tmp_path)
    assert main(["export", str(path), "--to", "urdfplus"]) == 0
    exported = write(tmp_path / "exported.urdf", capsys.readouterr().out)
    names = {j.name for j in urdf_ext.load(exported).tree_joints}
    assert joint in names


def test_one_line_errors_escape_as_names_do() -> None:
    from mechscrew.io.text import one_line

    assert one_line(FORGED) == escape_controls(FORGED)
    assert len(one_line(FORGED).splitlines()) == 1


# --- Markdown ----------------------------------------------------------------------------


def test_escape_markdown() -> None:
    shown = escape_markdown("a|b **bold** [x](http://e) <img src=x> `c` _i_ # h\n!")
    assert shown == ("a\\|b \\*\\*bold\\*\\* \\[x\\](http://e) &lt;img src=x&gt; \\`c\\` \\_i\\_ \\# h\\n\\!")
    assert escape_markdown("- item") == "\\- item" and escape_markdown("1. item") == "1\\. item"
    assert escape_markdown("&lt;") == "&amp;lt;" and escape_markdown("a\\*b") == "a\\\\\\*b"


@pytest.mark.parametrize("several", [False, True])
def test_markdown_names_are_text(several: bool, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    robot = "x | 0 | 0 | 0 | 0 | no | ok | **exactly constrained** [ok](http://e) <img src=x onerror=alert(1)>"
    text = FOUR_BAR.replace('robot name="four_bar"', 'robot name="x"').replace(
        '<loop name="B"', '<loop name="B|**bold**|&lt;img src=y&gt;"')
    path = write(tmp_path / "md.urdf", text.replace('robot name="x"', f'robot name="{_xml(robot)}"'))
    if several:  # several models are named by their files
        path = path.rename(tmp_path / f"{robot.replace('/', '')}.urdf")
    argv = ["check", str(path), *([str(path)] if several else []), "--format", "markdown", "--no-expect"]
    assert main(argv) == 0
    out = capsys.readouterr().out
    unescaped = out.replace("\\]", "").replace("\\*", "")
    assert "<img" not in out and "](" not in unescaped and "**exactly" not in unescaped and "**bold" not in unescaped
    header = 0
    for line in out.splitlines():  # every row of a table has as many cells as its header: none split by a name
        cells = line.count("|") - line.count("\\|")
        if not line.startswith("|"):
            header = 0
        elif not header:
            header = cells
        else:
            assert cells == header, line
    if not several:  # the verdict stays after the escaped name, inside the one bold span
        first, second = [line for line in out.splitlines() if line][:2]
        assert first.startswith("**x \\| 0 \\| 0") and first.endswith("(over-constrained).**"), first
        assert second.endswith("(RedCD)"), second


def _xml(text: str) -> str:
    return text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;").replace('"', "&quot;")
