"""xacro input that used to end in a traceback or an unexplained failure: lone surrogates,
values of many empty elements, a MemoryError without its reason, and ``$(dirname)``."""

from __future__ import annotations

from pathlib import Path

import pytest

from mechscrew.cli.main import main
from urdf_ext import _safe_eval, _xacro_sandbox

from ._hostile import one_error_line, run_cli, write, xacro_robot

ONE_GB = 1 << 30


def test_a_lone_surrogate_in_an_expression_is_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """JSON carries ``'\\ud800'`` out of the sandbox; encoding xacro's output raised UnicodeEncodeError."""
    path = write(tmp_path / "s.urdf.xacro", xacro_robot("<link name=\"${'\\ud800'}\"/>"))
    for extra in ([], ["--trust-xacro"]):
        assert main(["check", str(path), *extra]) == 2
        captured = capsys.readouterr()
        line = one_error_line(captured.err)
        assert str(path) in line and "\\ud800, a lone surrogate" in line and captured.out == ""


def test_a_lone_surrogate_in_an_argument_is_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """Bytes that are not UTF-8 on the command line reach Python as lone surrogates."""
    path = write(tmp_path / "s.urdf.xacro", xacro_robot('<xacro:arg name="n" default="a"/><link name="$(arg n)"/>'))
    for value in ("\ud800", "\udced\udca0\udc80"):
        assert main(["check", str(path), "--arg", f"n:={value}"]) == 2
        line = one_error_line(capsys.readouterr().err)
        assert "xacro argument n: holds \\ud" in line and "give the argument as UTF-8 text" in line


def test_empty_elements_count_toward_the_size_bound() -> None:
    assert _safe_eval.weight([""] * 10) == 11 and _safe_eval.weight([()] * 10) == 11
    with pytest.raises(_safe_eval.Refused, match="larger than 1,000,000 characters and elements"):
        _safe_eval.evaluate("([''] * 999999) * 999999", lambda name: None)
    with pytest.raises(_safe_eval.Refused, match="larger than 1,000,000"):
        _safe_eval.evaluate("[()] * 999999 * 2", lambda name: None)
    assert len(_safe_eval.evaluate("[''] * 1000", lambda name: None)) == 1000


def test_a_list_of_empty_strings_repeated_is_refused_by_the_bound(tmp_path: Path) -> None:
    """It passed the size check and was stopped only by the memory limit, as 'xacro failed' with no reason."""
    path = write(tmp_path / "m.urdf.xacro", xacro_robot(
        "<xacro:property name=\"p\" value=\"${([''] * 999999) * 999999}\"/><link name=\"${len(p)}\"/>"))
    run = run_cli("check", str(path))
    assert run.code == 2 and run.stdout == ""
    line = one_error_line(run.stderr)
    assert "builds a value larger than 1,000,000 characters and elements" in line
    assert run.seconds < 30 and 0 < run.peak_bytes < ONE_GB


def test_a_memory_error_inside_xacro_says_so(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """xacro wraps a MemoryError in its XacroException, whose message is empty of reasons."""
    import xacro

    path = write(tmp_path / "m.urdf.xacro", xacro_robot('<link name="a"/>'))

    def exhausted(self: object, mappings: object) -> object:
        raise xacro.XacroException("when evaluating expression 'x'", exc=MemoryError())

    monkeypatch.setattr(_xacro_sandbox.Sandbox, "expand", exhausted)
    monkeypatch.setattr(_xacro_sandbox.Sandbox, "install", lambda self: None)
    answer = _xacro_sandbox.run({"path": str(path), "roots": [str(tmp_path)], "memory_bytes": 768 << 20})
    error = answer["error"]
    assert error["kind"] == "limit"
    assert error["problem"].startswith("expansion exceeded the memory limit (768 MiB) when evaluating expression")


def test_dirname_is_the_files_folder_in_both_modes(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """The $(cwd) refusal recommends $(dirname); it failed in both modes ('no file/directory information')."""
    write(tmp_path / "parts" / "link.xacro", xacro_robot(
        '<link name="${\'here\' if \'$(dirname)\'[-5:] == \'parts\' else \'elsewhere\'}"/>'))
    path = write(tmp_path / "d.urdf.xacro", xacro_robot(
        '<xacro:include filename="$(dirname)/parts/link.xacro"/>'
        "<link name=\"${'base' if '$(dirname)' == '" + str(tmp_path.resolve()) + "' else 'wrong'}\"/>"
        '<joint name="j" type="fixed"><parent link="base"/><child link="here"/></joint>'))
    for extra in ([], ["--trust-xacro"]):
        assert main(["check", str(path), "--format", "json", *extra]) == 0, capsys.readouterr().err
        out = capsys.readouterr().out
        assert "wrong" not in out and "elsewhere" not in out and "error" not in out
    cwd = write(tmp_path / "c.urdf.xacro", xacro_robot('<link name="$(cwd)"/>'))
    assert main(["check", str(cwd)]) == 2
    assert "use $(dirname)" in one_error_line(capsys.readouterr().err)
