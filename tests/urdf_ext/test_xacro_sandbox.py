"""urdf_ext._xacro_sandbox (with its siblings _eval, _files, _limits): one request, one answer.

Called in-process (the xacro module's patched functions restored after each test) and
as the script urdf_ext._xacro runs: ``python -I -B _xacro_sandbox.py``, empty environment.
"""

from __future__ import annotations

import json
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from urdf_ext import _xacro_sandbox, _xacro_sandbox_files, _xacro_sandbox_limits

XACRO_NS = 'xmlns:xacro="http://www.ros.org/wiki/xacro"'
SCRIPT = Path(_xacro_sandbox.__file__)


def _robot(body: str) -> str:
    return f'<?xml version="1.0"?>\n<robot name="r" {XACRO_NS}>\n{body}\n</robot>\n'


def _write(path: Path, text: str) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


@pytest.fixture(autouse=True)
def _restored_xacro(monkeypatch: pytest.MonkeyPatch) -> Iterator[None]:
    """Sandbox.install patches the xacro module: every patched name is put back after the test."""
    import xacro
    import xacro.substitution_args as substitution

    for name in ("safe_eval", "eval_text", "eval_all", "check_attrs", "handle_macro_call", "eval_extension",
                 "replace_node", "glob", "parse", "load_yaml"):
        monkeypatch.setattr(xacro, name, getattr(xacro, name))
    for name in ("_eval", "_eval_env", "_eval_optenv", "_eval_find"):
        monkeypatch.setattr(substitution, name, getattr(substitution, name))
    yield


def _request(path: Path, roots: list[Path], **extra: Any) -> dict[str, Any]:
    return {"path": str(path), "roots": [str(r) for r in roots], **extra}


def _script(request: dict[str, Any], cwd: Path) -> subprocess.CompletedProcess[bytes]:
    return subprocess.run([sys.executable, "-I", "-B", str(SCRIPT)], input=json.dumps(request).encode(),
                          capture_output=True, env={}, cwd=str(cwd), timeout=60, check=False)


def test_a_good_request_answers_the_xml_its_files_and_each_elements_origin(tmp_path: Path) -> None:
    part = _write(tmp_path / "part.xacro", _robot('<link name="included"/>'))
    main = _write(tmp_path / "m.urdf.xacro", _robot(
        '<xacro:arg name="w" default="1"/>\n<xacro:property name="k" value="3"/>\n'
        '<link name="a${k*2}_$(arg w)"/>\n<xacro:include filename="part.xacro"/>'))
    answer = _xacro_sandbox.run(_request(main, [tmp_path], mappings={"w": "7"}))
    assert set(answer) == {"xml", "files", "origins"}
    assert '<link name="a6_7"/>' in answer["xml"] and '<link name="included"/>' in answer["xml"]
    assert _xacro_sandbox.ORIGIN not in answer["xml"]
    assert answer["files"] == [str(main), str(part)]
    # document order: <robot> (line 2 of the main file), a6_7 (line 5), included (line 3 of part.xacro)
    assert answer["origins"] == ["0:2", "0:5", "1:3"]


def test_a_refused_expression_names_the_file_line_and_expression(tmp_path: Path) -> None:
    main = _write(tmp_path / "m.urdf.xacro", _robot('<link name="a"/>\n<link name="${__import__(\'os\')}"/>'))
    error = _xacro_sandbox.run(_request(main, [tmp_path]))["error"]
    assert error["kind"] == "refused" and (error["path"], error["line"]) == (str(main), 4)
    assert error["element"] == "${__import__('os')}" and "'__import__'" in error["problem"]


def test_environment_and_working_directory_are_refused_with_a_fix(tmp_path: Path) -> None:
    main = _write(tmp_path / "m.urdf.xacro", _robot('<link name="$(env HOME)"/>'))
    error = _xacro_sandbox.run(_request(main, [tmp_path]))["error"]
    assert error["element"] == "$(env HOME)"
    assert error["fix"] == "pass the value as a xacro argument (HOME:=VALUE)"
    assert error["hint"] == "arg.env" and error["value"] == "HOME"  # the CLI words it: --arg HOME:=VALUE
    main = _write(tmp_path / "c.urdf.xacro", _robot('<link name="$(cwd)"/>'))
    error = _xacro_sandbox.run(_request(main, [tmp_path]))["error"]
    assert error["element"] == "$(cwd)" and "$(dirname)" in error["fix"]


def test_find_knows_the_packages_given_only(tmp_path: Path) -> None:
    package = _write(tmp_path / "pkgs" / "arm" / "parts.xacro", _robot('<link name="from_arm"/>'))
    main = _write(tmp_path / "model" / "m.urdf.xacro", _robot('<xacro:include filename="$(find arm)/parts.xacro"/>'))
    roots = [main.parent, package.parent]
    answer = _xacro_sandbox.run(_request(main, roots, packages={"arm": str(package.parent)}))
    assert '<link name="from_arm"/>' in answer["xml"]
    error = _xacro_sandbox.run(_request(main, roots))["error"]
    assert error["element"] == "$(find arm)"
    assert error["fix"].startswith("give the folder of package arm as a package path")
    assert error["hint"] == "package_path.find" and error["value"] == "arm"


def test_an_include_outside_the_allowed_folders_is_refused_naming_the_including_file(tmp_path: Path) -> None:
    _write(tmp_path / "secret.xacro", _robot('<link name="secret"/>'))
    main = _write(tmp_path / "model" / "m.urdf.xacro", _robot('<xacro:include filename="../secret.xacro"/>'))
    error = _xacro_sandbox.run(_request(main, [main.parent]))["error"]
    assert error["kind"] == "file" and error["path"] == str(main) and error["line"] == 3
    assert error["element"].startswith("<xacro:include> of ") and error["element"].endswith("secret.xacro")
    assert "secret" not in json.dumps(error).replace("secret.xacro", "")  # nothing of the file's content


def test_an_include_pattern_reaching_out_is_refused_by_its_text(tmp_path: Path) -> None:
    main = _write(tmp_path / "model" / "m.urdf.xacro", _robot('<xacro:include filename="s*/../../*.xacro"/>'))
    error = _xacro_sandbox.run(_request(main, [main.parent]))["error"]
    assert error["kind"] == "file" and error["path"] == str(main)
    assert error["element"] == f"<xacro:include> of {main.parent}/s*/../../*.xacro"
    assert error["problem"] == "include pattern looks outside the allowed folders"


def test_an_included_dtd_is_refused(tmp_path: Path) -> None:
    _write(tmp_path / "dtd.xacro", '<?xml version="1.0"?>\n<!DOCTYPE r [<!ENTITY e "x">]>\n<robot name="r"/>\n')
    main = _write(tmp_path / "m.urdf.xacro", _robot('<xacro:include filename="dtd.xacro"/>'))
    error = _xacro_sandbox.run(_request(main, [tmp_path]))["error"]
    assert error["kind"] == "file" and "DTD or entities" in error["problem"] and "DOCTYPE" in error["fix"]


def test_the_bounds_are_the_modules_limits(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    assert _xacro_sandbox.LIMITS is _xacro_sandbox_limits.LIMITS
    assert _xacro_sandbox.ORIGIN == _xacro_sandbox_files.ORIGIN == "mechscrew-origin"
    main = _write(tmp_path / "m.urdf.xacro", _robot("".join(f'<link name="l{i}"/>' for i in range(8))))
    monkeypatch.setitem(_xacro_sandbox.LIMITS, "elements", 5)
    error = _xacro_sandbox.run(_request(main, [tmp_path]))["error"]
    assert error["kind"] == "refused" and error["problem"] == "expansion evaluates more than 5 elements (a macro bomb?)"
    monkeypatch.setitem(_xacro_sandbox.LIMITS, "elements", 100_000)
    _write(tmp_path / "p.xacro", _robot(""))
    main = _write(tmp_path / "i.urdf.xacro", _robot('<xacro:include filename="p.xacro"/>'))
    monkeypatch.setitem(_xacro_sandbox.LIMITS, "files", 1)
    error = _xacro_sandbox.run(_request(main, [tmp_path]))["error"]
    assert error["problem"] == "is file number 2; at most 1 files are read"


def test_a_missing_include_is_a_xacro_error_naming_the_file(tmp_path: Path) -> None:
    main = _write(tmp_path / "m.urdf.xacro", _robot('<xacro:include filename="gone.xacro"/>'))
    error = _xacro_sandbox.run(_request(main, [tmp_path]))["error"]
    assert error["kind"] == "xacro" and "gone.xacro" in error["problem"] and error["path"] == str(main)


def test_set_limits_limits_the_process(tmp_path: Path) -> None:
    code = ("import resource, sys; sys.path.insert(0, sys.argv[1]); from urdf_ext import _xacro_sandbox as s; "
            "s.set_limits(3, 1 << 30); print([resource.getrlimit(r) for r in (resource.RLIMIT_CPU, "
            "resource.RLIMIT_AS, resource.RLIMIT_CORE, resource.RLIMIT_FSIZE)], flush=True)\n"
            "handle = open(sys.argv[2], 'w')\n"
            "try:\n    handle.write('x' * 10); handle.flush()\nexcept OSError as e:\n    print('refused', e.errno)")
    target = tmp_path / "written.txt"
    result = subprocess.run([sys.executable, "-c", code, str(SCRIPT.parent.parent), str(target)],
                            capture_output=True, text=True, timeout=60, check=False, cwd=str(tmp_path))
    limits, refused = result.stdout.splitlines()[:2]
    assert limits == str([(3, 4), (1 << 30, 1 << 30), (0, 0), (0, 0)])
    assert refused == "refused 27"  # EFBIG: the write fails instead of killing the process
    assert target.stat().st_size == 0


def test_the_script_answers_like_the_function(tmp_path: Path) -> None:
    main = _write(tmp_path / "m.urdf.xacro", _robot('<xacro:property name="k" value="2"/><link name="a${k}"/>'))
    request = _request(main, [tmp_path])
    result = _script(request, tmp_path)
    assert result.returncode == 0
    answer = json.loads(result.stdout)
    assert answer == _xacro_sandbox.run(request)
    assert '<link name="a2"/>' in answer["xml"]


def test_the_script_answers_one_error_and_prints_nothing_else_on_stdout(tmp_path: Path) -> None:
    outside = _write(tmp_path / "out" / "x.xacro", _robot(""))
    main = _write(tmp_path / "model" / "m.urdf.xacro", _robot(
        f'<xacro:include filename="{outside}"/>'))
    result = _script(_request(main, [main.parent]), tmp_path)
    assert result.returncode == 0
    answer = json.loads(result.stdout)  # stdout is the one JSON answer
    assert set(answer) == {"error"} and answer["error"]["kind"] == "file"
    assert answer["error"]["element"] == f"<xacro:include> of {outside}"


def test_the_script_has_no_environment_to_read(tmp_path: Path) -> None:
    main = _write(tmp_path / "m.urdf.xacro", _robot('<link name="$(optenv PATH none)"/>'))
    result = _script(_request(main, [tmp_path]), tmp_path)
    assert json.loads(result.stdout)["error"]["element"] == "$(env PATH)"
