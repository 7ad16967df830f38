"""urdf_ext._xacro_dirname: $(dirname) is the folder of the file on top of xacro's file stack."""

from __future__ import annotations

import types
from pathlib import Path

import xacro

from urdf_ext._xacro_dirname import with_dirname


def test_the_wrapper_sets_the_current_file_before_each_evaluation() -> None:
    fake = types.SimpleNamespace(filestack=["/m/main.xacro", "/m/parts/arm.xacro"], substitution_args_context={})
    seen = []
    wrapped = with_dirname(fake, lambda text: seen.append(dict(fake.substitution_args_context)) or text.upper())
    assert wrapped("$(dirname)") == "$(DIRNAME)"
    assert seen == [{"filename": "/m/parts/arm.xacro"}]
    fake.filestack.pop()
    wrapped("x")
    assert seen[-1] == {"filename": "/m/main.xacro"}
    empty = types.SimpleNamespace(filestack=[], substitution_args_context={})
    with_dirname(empty, lambda text: text)("x")
    assert empty.substitution_args_context == {}  # no file known: left as it was


def test_xacro_gives_the_included_files_folder(tmp_path: Path, monkeypatch) -> None:  # type: ignore[no-untyped-def]
    ns = 'xmlns:xacro="http://www.ros.org/wiki/xacro"'
    (tmp_path / "parts").mkdir()
    (tmp_path / "parts" / "arm.xacro").write_text(f'<robot {ns}><link name="$(dirname)"/></robot>')
    main = tmp_path / "m.urdf.xacro"
    main.write_text(f'<robot name="r" {ns}><link name="$(dirname)"/><xacro:include filename="parts/arm.xacro"/>'
                    "</robot>")
    monkeypatch.setattr(xacro, "eval_extension", with_dirname(xacro, xacro.eval_extension))
    document = xacro.process_file(str(main))
    names = [link.getAttribute("name") for link in document.getElementsByTagName("link")]
    assert names == [str(tmp_path), str(tmp_path / "parts")]
