"""Files written for the user (issue 25): never through a symbolic link, never half-written.

``view -o``, ``check --html``, ``sweep --plot``, ``map -o`` and ``map --plot`` refuse a link
(even a dangling one) before any work, as ``suggest --write`` does, with one line and exit
code 2; every file is written to a temporary file beside it and moved into place, so an
interrupted run leaves the old file whole and nothing else.
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from mechscrew.cli.main import main
from mechscrew.exceptions import OutputError
from mechscrew.io import output as _output

from ._hostile import one_error_line
from .conftest import MODELS

FOUR_BAR = str(MODELS / "four_bar.urdf")


def _commands(target: Path) -> dict[str, list[str]]:
    return {
        "view": ["view", FOUR_BAR, "-o", str(target.with_suffix(".html"))],
        "check --html": ["check", FOUR_BAR, "--html", str(target.with_suffix(".html"))],
        "sweep --plot": ["sweep", FOUR_BAR, "--drive", "O=0:0.2:3", "--plot", str(target.with_suffix(".png"))],
        "map --plot": ["map", FOUR_BAR, "--grid", "O=0:0.2:3", "-o", str(target.parent / "m.npz"), "--plot",
                       str(target.with_suffix(".svg"))],
        "map -o": ["map", FOUR_BAR, "--grid", "O=0:0.2:3", "-o", str(target.with_suffix(".npz"))],
    }


def _link(tmp_path: Path, suffix: str, dangling: bool) -> tuple[Path, Path]:
    """``out/result.SUFFIX`` linked to ``elsewhere/target.SUFFIX`` (made unless ``dangling``)."""
    (tmp_path / "out").mkdir(exist_ok=True)
    (tmp_path / "elsewhere").mkdir(exist_ok=True)
    outside = tmp_path / "elsewhere" / f"target{suffix}"
    if not dangling:
        outside.write_text("keep")
    link = tmp_path / "out" / f"result{suffix}"
    link.symlink_to(outside)
    return link, outside


@pytest.mark.parametrize("dangling", [True, False])
@pytest.mark.parametrize("command", ["view", "check --html", "sweep --plot", "map --plot", "map -o"])
def test_no_output_is_written_through_a_link(command: str, dangling: bool, tmp_path: Path,
                                             capsys: pytest.CaptureFixture[str]) -> None:
    argv = _commands(tmp_path / "out" / "result")[command]
    suffix = Path(argv[-1]).suffix  # the file named last is the one linked
    link, outside = _link(tmp_path, suffix, dangling)
    assert main(argv) == 2
    out = capsys.readouterr()
    line = one_error_line(out.err)
    assert "symbolic link" in line and str(link) in line and str(outside) not in line
    assert out.out == ""
    assert link.is_symlink() and os.readlink(link) == str(outside)
    assert (not outside.exists()) if dangling else outside.read_text() == "keep"


def test_a_link_made_after_the_check_is_replaced_not_followed(tmp_path: Path) -> None:
    target = tmp_path / "page.html"
    outside = tmp_path / "outside.html"

    def writer(handle: object) -> None:  # the race: a link appears while the file is written
        target.symlink_to(outside)
        handle.write(b"new")  # type: ignore[attr-defined]

    with pytest.raises(OutputError, match="symbolic link"):
        _output.write_with(target, writer)
    assert not outside.exists() and [p.name for p in tmp_path.iterdir()] == ["page.html"]


@pytest.mark.parametrize("interrupt", [SystemExit(143), KeyboardInterrupt(), OSError(28, "No space left on device")])
def test_an_interrupted_write_keeps_the_old_file(interrupt: BaseException, tmp_path: Path,
                                                 monkeypatch: pytest.MonkeyPatch) -> None:
    page = tmp_path / "page.html"
    page.write_text("the old page")

    def fail(fd: int) -> None:  # after the bytes are written, before the file is in place (SIGTERM, full disk)
        raise interrupt

    monkeypatch.setattr(_output.os, "fsync", fail)
    with pytest.raises((SystemExit, KeyboardInterrupt, OutputError)):
        _output.write_text(page, "the new page " * 1000)
    assert page.read_text() == "the old page"
    assert [p.name for p in tmp_path.iterdir()] == ["page.html"]  # no temporary file left


def test_view_interrupted_keeps_the_old_page(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                             capsys: pytest.CaptureFixture[str]) -> None:
    page = tmp_path / "page.html"
    page.write_text("the old page")

    def terminated(fd: int) -> None:
        raise SystemExit(143)  # what main_entry's SIGTERM handler raises

    monkeypatch.setattr(_output.os, "fsync", terminated)
    with pytest.raises(SystemExit):
        main(["view", FOUR_BAR, "-o", str(page)])
    assert page.read_text() == "the old page" and [p.name for p in tmp_path.iterdir()] == ["page.html"]
    monkeypatch.undo()
    assert main(["view", FOUR_BAR, "-o", str(page)]) == 0
    assert page.read_text().lower().startswith("<!doctype html>") and oct(page.stat().st_mode & 0o777) != "0o600"


def test_writable_refuses_folders_and_missing_folders(tmp_path: Path) -> None:
    with pytest.raises(OutputError, match="--plot .*folder does not exist"):
        _output.writable(tmp_path / "no" / "p.png", "--plot")
    with pytest.raises(OutputError, match="a directory"):
        _output.writable(tmp_path, "--output")
    assert _output.writable(tmp_path / "p.png") == tmp_path / "p.png"
