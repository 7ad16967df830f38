"""Hostile input (issue 11, security): no code runs, no file escapes, nothing forges output.

Each attack is written as the issue gives it; each refusal is one ``mechscrew: error:``
line with exit code 2.
"""

from __future__ import annotations

import json
import os
import threading
import time
from pathlib import Path
from xml.sax.saxutils import quoteattr

import pytest
from lxml import etree

import urdf_ext
from mechscrew.cli.main import main
from mechscrew.io.output import safe_stem
from mechscrew.io.text import escape_controls
from urdf_ext import _safe_eval
from urdf_ext._xacro import _sandbox_environment, expand

from ._hostile import (
    FOUR_BAR,
    MJCF,
    XACRO_NS,
    doubled_property,
    macro_bomb,
    one_error_line,
    run_cli,
    utf16_entity,
    with_loop_name,
    write,
    xacro_robot,
    yaml_anchor_bomb,
)
from .conftest import MODELS, SHARED

ONE_GB = 1 << 30

# --- xacro: code execution, environment, files ------------------------------------------


def test_xacro_code_execution_is_refused(tmp_path: Path) -> None:
    marker = tmp_path / "pwned"
    path = write(tmp_path / "attack.urdf.xacro", xacro_robot(
        f'<xacro:property name="p" value="exec(\'import os; os.system(&quot;touch {marker}&quot;)\', {{}}) '
        "or 'a'\"/>\n"
        '<link name="$(eval ${p})"/>'
    ))
    run = run_cli("check", str(path))
    assert run.code == 2 and run.stdout == ""
    line = one_error_line(run.stderr)
    assert "exec" in line and str(path) in line and "refuse" in line
    assert not marker.exists()


def test_xacro_calls_and_attributes_are_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    for expression in ("${().__class__}", "${open('/etc/passwd').read()}", "${python.len([1])}",
                       "${xacro.abs_filename('x')}", "${[c for c in 'ab']}", "${(lambda: 1)()}",
                       "${'%999999999d' % 1}", "$(eval __import__('os'))", "$(eval env('HOME'))"):
        path = write(tmp_path / "e.urdf.xacro", xacro_robot(f'<link name="{expression}"/>'))
        assert main(["check", str(path)]) == 2, expression
        line = one_error_line(capsys.readouterr().err)
        assert str(path) in line, line


def test_xacro_environment_is_not_read(tmp_path: Path) -> None:
    secret = "s3cr3t-home-value"
    for extension in ("$(env HOME)", "$(optenv HOME fallback)"):
        path = write(tmp_path / "env.urdf.xacro", xacro_robot(f'<link name="{extension}"/>'))
        run = run_cli("check", str(path), env={"HOME": secret})
        assert run.code == 2 and run.stdout == ""
        line = one_error_line(run.stderr)
        assert "environment variable" in line and secret not in line


def test_xacro_load_yaml_outside_the_folder_is_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    hostname = Path("/etc/hostname")
    path = write(tmp_path / "y.urdf.xacro", xacro_robot(
        "<link name=\"${xacro.load_yaml('/etc/hostname')}\"/>"))
    assert main(["check", str(path)]) == 2
    out = capsys.readouterr()
    line = one_error_line(out.err)
    assert "outside the allowed folders" in line and "load_yaml" in line
    if hostname.is_file() and hostname.read_text().strip():
        assert hostname.read_text().strip() not in out.out + line.split("resolves to")[0]


def test_xacro_safe_subset_still_works(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """Arithmetic, math, properties, arguments, YAML next to the model and includes keep working."""
    write(tmp_path / "dims.yaml", "length: 2.5\nangle: !degrees 90\n")
    write(tmp_path / "parts" / "link.xacro", f'<robot {XACRO_NS}><xacro:property name="included" value="1"/></robot>')
    text = FOUR_BAR.replace('<robot name="four_bar"', f'<robot name="four_bar" {XACRO_NS}').replace(
        '<link name="ground">',
        '<xacro:property name="dims" value="${xacro.load_yaml(\'dims.yaml\')}"/>'
        '<xacro:property name="half" value="${dims.length / 5 * cos(0) + math.radians(0) + abs(-0)}"/>'
        '<xacro:include filename="parts/link.xacro"/>'
        '<link name="ground">', 1,
    ).replace('<joint name="O" type="revolute">',
              '<joint name="${\'O\' if half == 0.5 and included == 1 else \'X\'}" type="revolute">')
    path = write(tmp_path / "four_bar.urdf.xacro", text)
    assert main(["check", str(path), "--format", "json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["net_freedom"] == 1 and report["redundant_constraints"] == 3


def test_trust_xacro_restores_full_xacro(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    text = FOUR_BAR.replace('<robot name="four_bar"', f'<robot name="four_bar" {XACRO_NS}').replace(
        '<joint name="O" type="revolute">', '<joint name="${\'O\' * python.len([1])}" type="revolute">')
    path = write(tmp_path / "mine.urdf.xacro", text)
    assert main(["check", str(path)]) == 2
    assert "python" in one_error_line(capsys.readouterr().err)
    assert main(["check", str(path), "--trust-xacro"]) == 0


def test_package_path_allows_find_and_includes(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    package = write(tmp_path / "pkgs" / "parts" / "urdf" / "link.xacro",
                    f'<robot {XACRO_NS}><xacro:property name="included" value="O"/></robot>').parents[1]
    text = FOUR_BAR.replace('<robot name="four_bar"', f'<robot name="four_bar" {XACRO_NS}').replace(
        '<link name="ground">', '<xacro:include filename="$(find parts)/urdf/link.xacro"/><link name="ground">', 1,
    ).replace('<joint name="O" type="revolute">', '<joint name="${included}" type="revolute">')
    path = write(tmp_path / "model" / "m.urdf.xacro", text)
    assert main(["check", str(path)]) == 2
    line = one_error_line(capsys.readouterr().err)
    assert "$(find parts)" in line and "--package-path parts=DIR" in line
    assert main(["check", str(path), "--package-path", f"parts={package}"]) == 0
    capsys.readouterr()
    run = run_cli("check", str(path), env={"ROS_PACKAGE_PATH": str(package.parent)})
    assert run.code == 0, run.stderr


BOMBS = {
    "macro_2^30": lambda tmp: write(tmp / "b.urdf.xacro", macro_bomb(30)),
    "power_9**9**9": lambda tmp: write(tmp / "b.urdf.xacro", xacro_robot('<link name="${str(9**9**9)}"/>')),
    "doubled_property": lambda tmp: write(tmp / "b.urdf.xacro", doubled_property(40)),
    "yaml_anchor_bomb": lambda tmp: (write(tmp / "bomb.yaml", yaml_anchor_bomb()), write(
        tmp / "b.urdf.xacro", xacro_robot("<link name=\"${str(xacro.load_yaml('bomb.yaml'))}\"/>")))[1],
    "python.range(10**9)": lambda tmp: write(tmp / "b.urdf.xacro", xacro_robot(
        '<link name="${len(python.range(10**9))}"/>')),
    "string_repeat": lambda tmp: write(tmp / "b.urdf.xacro", xacro_robot("<link name=\"${'a' * 10**9}\"/>")),
}


@pytest.mark.parametrize("name", sorted(BOMBS))
@pytest.mark.slow
def test_xacro_bombs_are_one_line_within_bounds(tmp_path: Path, name: str) -> None:
    path = BOMBS[name](tmp_path)
    run = run_cli("check", str(path))
    assert run.code == 2 and run.stdout == ""
    one_error_line(run.stderr)
    # 10 s of work; the wall clock gets slack for a loaded machine (the sandbox's own wall limit is 6 s)
    assert run.cpu_seconds < 10 and run.seconds < 20, f"{name}: {run.cpu_seconds:.1f} s CPU, {run.seconds:.1f} s"
    assert 0 < run.peak_bytes < ONE_GB, f"{name}: {run.peak_bytes / 2**20:.0f} MiB"


def test_safe_eval_bounds() -> None:
    names = _safe_eval.safe_functions()

    def lookup(name: str) -> object:
        if name in names:
            return names[name]
        raise _safe_eval.Refused(name, "unknown")

    assert _safe_eval.evaluate("2 * pi / 4 + sqrt(4) - max(1, 2) + int('3') + len('ab')", lookup) \
        == pytest.approx(5 + 3.141592653589793 / 2)
    assert _safe_eval.evaluate("'a' + str(1.5) if 1 < 2 <= 2 else 'b'", lookup) == "a1.5"
    assert _safe_eval.evaluate("[1, 2, 3][1:] + [4]", lookup) == [2, 3, 4]
    for bad in ("9**9**9", "2**5000", "10**2000 * 10**2000", "'a' * 10**7", "[0] * 10**7", "getattr", "(1).real",
                "{**{}}", "f'{1}'", "x := 1", "'%s' % 1", "_x", "round(1.5, 10**9)"):
        with pytest.raises((_safe_eval.Refused, SyntaxError, ValueError)):
            _safe_eval.evaluate(bad, lookup)


# --- DTDs, entities and included files --------------------------------------------------


def test_utf16_internal_entity_is_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    data = utf16_entity(FOUR_BAR)
    assert b"<!DOCTYPE" not in data and b"<!ENTITY" not in data  # a byte scan would miss it
    path = write(tmp_path / "four_bar.urdf", data)
    assert main(["check", str(path)]) == 2
    out = capsys.readouterr()
    line = one_error_line(out.err)
    assert "DTD" in line and out.out == ""
    with pytest.raises(urdf_ext.UnsafeXMLError):
        urdf_ext.load(path)


@pytest.mark.parametrize("dialect", ["sdf", "mjcf", "xacro", "xacro_include"])
def test_dtd_refused_in_every_reader(tmp_path: Path, dialect: str, capsys: pytest.CaptureFixture[str]) -> None:
    if dialect == "sdf":
        document = (MODELS / "dialects").glob("*.sdf").__next__().read_text()
        path = write(tmp_path / "m.sdf", utf16_entity(document.replace("<?xml version='1.0'?>", "").replace(
            '<?xml version="1.0"?>', "").lstrip()))
    elif dialect == "mjcf":
        document = (MODELS / "dialects" / "four_bar_connect.xml").read_text()
        document = document[document.index("<mujoco"):]
        path = write(tmp_path / "m.xml", utf16_entity(document))
    elif dialect == "xacro":
        path = write(tmp_path / "m.urdf.xacro", utf16_entity(
            FOUR_BAR.replace('<robot name="four_bar"', f'<robot name="four_bar" {XACRO_NS}')))
    else:
        write(tmp_path / "part.xacro", utf16_entity(f'<robot {XACRO_NS}><link name="ground"/></robot>'))
        path = write(tmp_path / "m.urdf.xacro", xacro_robot('<xacro:include filename="part.xacro"/>'))
    assert main(["check", str(path)]) == 2
    line = one_error_line(capsys.readouterr().err)
    assert "DTD" in line, line


def test_sdf_fixture_has_no_declaration_issue() -> None:
    """The SDF test above needs a bundled SDFormat example."""
    assert any((MODELS / "dialects").glob("*.sdf"))


def test_xacro_include_of_a_fifo_returns_promptly(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    fifo = tmp_path / "hang.xacro"
    os.mkfifo(fifo)
    path = write(tmp_path / "m.urdf.xacro", xacro_robot('<xacro:include filename="hang.xacro"/>'))
    codes: list[int] = []
    worker = threading.Thread(target=lambda: codes.append(main(["check", str(path)])), daemon=True)
    start = time.perf_counter()
    worker.start()
    worker.join(20)
    assert not worker.is_alive(), "the FIFO include hangs"
    assert codes == [2] and time.perf_counter() - start < 10
    assert "not a regular file" in one_error_line(capsys.readouterr().err)


def test_fifo_model_file_is_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    fifo = tmp_path / "model.urdf"
    os.mkfifo(fifo)
    assert main(["check", str(fifo)]) == 2
    one_error_line(capsys.readouterr().err)


@pytest.mark.parametrize("target", ["/etc/passwd", "../../outside.xacro", "link_out.xacro"])
def test_xacro_include_outside_the_folder_is_refused(tmp_path: Path, target: str,
                                                     capsys: pytest.CaptureFixture[str]) -> None:
    outside = write(tmp_path / "outside.xacro", f'<robot {XACRO_NS}><link name="x"/></robot>')
    model_dir = tmp_path / "a" / "b"
    model_dir.mkdir(parents=True)
    (model_dir / "link_out.xacro").symlink_to(outside)
    path = write(model_dir / "m.urdf.xacro", xacro_robot(f'<xacro:include filename="{target}"/>'))
    assert main(["check", str(path)]) == 2
    assert "outside the allowed folders" in one_error_line(capsys.readouterr().err)


# --- MJCF includes ----------------------------------------------------------------------


@pytest.mark.parametrize("target", ["/etc/passwd", "../../x.xml"])
def test_mjcf_include_outside_the_folder_is_refused(tmp_path: Path, target: str,
                                                    capsys: pytest.CaptureFixture[str]) -> None:
    write(tmp_path / "x.xml", "<mujoco/>")
    path = write(tmp_path / "a" / "b" / "m.xml", MJCF.format(include=f'<include file="{target}"/>'))
    assert main(["check", str(path)]) == 2
    line = one_error_line(capsys.readouterr().err)
    assert "outside the allowed folders" in line and "<include" in line


def test_mjcf_include_inside_the_folder_and_package_path(tmp_path: Path,
                                                         capsys: pytest.CaptureFixture[str]) -> None:
    write(tmp_path / "m" / "parts" / "act.xml", '<mujoco><actuator><motor joint="hinge"/></actuator></mujoco>')
    path = write(tmp_path / "m" / "m.xml", MJCF.format(include='<include file="parts/act.xml"/>'))
    assert main(["check", str(path)]) == 0
    write(tmp_path / "shared" / "act.xml", '<mujoco><actuator><motor joint="hinge"/></actuator></mujoco>')
    path = write(tmp_path / "m" / "n.xml", MJCF.format(include='<include file="../shared/act.xml"/>'))
    capsys.readouterr()
    assert main(["check", str(path)]) == 2
    one_error_line(capsys.readouterr().err)
    assert main(["check", str(path), "--package-path", f"shared={tmp_path / 'shared'}"]) == 0


def test_mjcf_twenty_thousand_includes_are_refused_quickly(tmp_path: Path,
                                                           capsys: pytest.CaptureFixture[str]) -> None:
    write(tmp_path / "empty.xml", "<mujoco/>")
    path = write(tmp_path / "m.xml", MJCF.format(include='<include file="empty.xml"/>' * 20_000))
    start = time.perf_counter()
    assert main(["check", str(path)]) == 2
    assert time.perf_counter() - start < 10
    assert "include" in one_error_line(capsys.readouterr().err)


# --- suggest --write --------------------------------------------------------------------


def _slider_crank(tmp_path: Path, robot_name: str) -> Path:
    text = (MODELS / "slider_crank_rrrp.urdf").read_text()
    return write(tmp_path / "model.urdf", text.replace('<robot name="slider_crank_rrrp"',
                                                       f"<robot name={quoteattr(robot_name)}", 1))


def _suggest(model: Path, out: Path, *extra: str) -> int:
    return main(["suggest", str(model), "--limit", "1", "--max-changes", "1", "--write", str(out), *extra])


@pytest.mark.parametrize("robot_name", ["../escaped", "/tmp/mechscrew_abs_escape", "..", ".hidden/../../x"])
def test_suggest_write_stays_inside_the_folder(tmp_path: Path, robot_name: str,
                                               capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "out"
    before = set(tmp_path.parent.iterdir())
    assert _suggest(_slider_crank(tmp_path, robot_name), out) == 0
    capsys.readouterr()
    written = sorted(out.iterdir())
    assert written and all(p.parent == out and not p.name.startswith(".") for p in written)
    assert all(set(p.name) <= set("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_.-") for p in written)
    assert set(tmp_path.parent.iterdir()) == before
    assert not (tmp_path / "escaped_suggestion_1.urdf").exists() and not Path("/tmp/mechscrew_abs_escape").exists()


def test_suggest_write_never_follows_a_symlink(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "out"
    out.mkdir()
    victim = write(tmp_path / "victim.txt", "keep me")
    (out / "slider_crank_rrrp_suggestion_1.urdf").symlink_to(victim)
    assert _suggest(_slider_crank(tmp_path, "slider_crank_rrrp"), out) == 2
    assert "symbolic link" in one_error_line(capsys.readouterr().err)
    assert victim.read_text() == "keep me"
    assert _suggest(_slider_crank(tmp_path, "slider_crank_rrrp"), out, "--force") == 2
    assert victim.read_text() == "keep me"
    assert sorted(p.name for p in out.iterdir()) == ["slider_crank_rrrp_suggestion_1.urdf"]


def test_suggest_write_does_not_overwrite_without_force(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "out"
    model = _slider_crank(tmp_path, "slider_crank_rrrp")
    assert _suggest(model, out) == 0
    capsys.readouterr()
    files = sorted(out.iterdir())
    existing = files[-1]
    existing.write_text("mine")
    for other in files[:-1]:
        other.unlink()
    assert _suggest(model, out) == 2
    assert "--force" in one_error_line(capsys.readouterr().err)
    assert existing.read_text() == "mine" and sorted(out.iterdir()) == [existing]  # nothing half-written
    assert _suggest(model, out, "--force") == 0
    assert existing.read_text() != "mine" and sorted(out.iterdir()) == files


def test_safe_stem() -> None:
    assert safe_stem("../escaped") == "_escaped"
    assert safe_stem("/etc/passwd") == "_etc_passwd"
    assert safe_stem("...") == "model" and safe_stem("") == "model"
    assert safe_stem("a" * 500) == "a" * 64
    assert safe_stem("robot\n\x1b[31m") == "robot___31m"


# --- exports ----------------------------------------------------------------------------


@pytest.mark.parametrize("name", ['B --><weld body1="crank"/><!--', "B--x", "B-", "B\u202e"])
def test_exports_of_hostile_names_parse_with_the_intended_constraints(
        tmp_path: Path, name: str, capsys: pytest.CaptureFixture[str]) -> None:
    path = write(tmp_path / "four_bar.urdf", with_loop_name(quoteattr(name)))
    assert main(["export", str(path), "--to", "mjcf"]) == 0
    equality = etree.fromstring(capsys.readouterr().out.encode())
    elements = [e for e in equality if isinstance(e.tag, str)]
    assert [(e.tag, e.get("name"), e.get("body1"), e.get("body2")) for e in elements] == [
        ("connect", name, "coupler", "rocker")]
    assert all(isinstance(c.text, str) and "--" not in c.text for c in equality.iter(etree.Comment))
    assert main(["export", str(path), "--to", "urdfplus"]) == 0
    exported_urdf = capsys.readouterr().out
    robot = etree.fromstring(exported_urdf.encode())
    assert [e.tag for e in robot if isinstance(e.tag, str) and e.tag not in ("link", "joint")] == [
        f"{{{urdf_ext.MECHSCREW_NS}}}expect", "loop"]
    minimal = write(tmp_path / "minimal.urdf", exported_urdf)
    assert main(["check", str(minimal), "--expect", "redundant=0,mobility=1"]) == 0
    capsys.readouterr()
    assert main(["export", str(path), "--to", "pinocchio"]) == 0
    exported = json.loads(capsys.readouterr().out)
    assert [c["loop"] for c in exported["constraints"]] == [name]


# --- control characters in names --------------------------------------------------------


def test_escape_controls() -> None:
    assert escape_controls("plain Grübler λ → ok\t") == "plain Grübler λ → ok\t"
    assert escape_controls("a\nmechscrew: error: fake") == "a\\nmechscrew: error: fake"
    assert escape_controls("\x1b[31mred\x1b[0m\r") == "\\x1b[31mred\\x1b[0m\\r"
    assert escape_controls("B\u202eevil\u2028") == "B\\u202eevil\\u2028"


@pytest.mark.parametrize("fmt", ["text", "markdown"])
def test_control_characters_in_names_cannot_forge_lines(tmp_path: Path, fmt: str,
                                                        capsys: pytest.CaptureFixture[str]) -> None:
    name = "B&#10;mechscrew: error: forged&#13;&#x202e;"
    path = write(tmp_path / "four_bar.urdf", with_loop_name(f'"{name}"'))
    assert main(["check", str(path), "--format", fmt]) == 0
    out = capsys.readouterr()
    lines = out.out.splitlines()
    assert not any(line.lstrip("*> ").startswith("mechscrew:") for line in lines)
    assert "B\\nmechscrew: error: forged\\r\\u202e" in out.out
    assert "\r" not in out.out and "\u202e" not in out.out


def test_control_characters_in_error_lines(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    text = FOUR_BAR.replace('successor link="rocker"', 'successor link="x&#10;mechscrew: error: forged"')
    path = write(tmp_path / "bad.urdf", text)
    assert main(["check", str(path)]) == 2
    assert "\\n" in one_error_line(capsys.readouterr().err)


def _body(document: bytes) -> str:
    """xacro's output without its banner (which names the file as given)."""
    return document.decode().split("-->")[-1]


@pytest.mark.parametrize("name", ["xacro_idioms", "Strandbeest", "StrandbeestConstraints.urdf"])
def test_safe_mode_expands_like_xacro(name: str) -> None:
    """Usual xacro (macros, blocks, arguments, $(eval), conditionals, includes) expands as xacro does."""
    if name == "xacro_idioms":
        path = Path(__file__).parent / "data" / "xacro_idioms.urdf.xacro"
    else:
        path = SHARED / "data" / "external" / "drake_strandbeest" / f"{name}.xacro"
        if not path.is_file():
            pytest.skip(f"{path} not found")
    safe = expand(path, {"l": "3"})
    assert _body(safe) == _body(expand(path, {"l": "3"}, urdf_ext.InputPolicy(trust_xacro=True)))


def test_xacro_namespaces_and_include_patterns_stay_confined(tmp_path: Path,
                                                             capsys: pytest.CaptureFixture[str]) -> None:
    write(tmp_path / "inc.xacro", f'<robot {XACRO_NS}><xacro:property name="v" value="7"/></robot>')
    for body, needle in (
        ('<xacro:include filename="inc.xacro" ns="n"/><link name="${n.python}"/>', "not a property"),
        ("<xacro:include filename=\"inc.xacro\" ns=\"n\"/><link name=\"${n['load_yaml']}\"/>", "not a property"),
        ('<xacro:include filename="/etc/*"/>', "outside the allowed folders"),
        ('<xacro:include filename="../*/*"/>', "outside the allowed folders"),
    ):
        path = write(tmp_path / "m.urdf.xacro", xacro_robot(body))
        assert main(["check", str(path)]) == 2, body
        assert needle in one_error_line(capsys.readouterr().err), body
    ok = write(tmp_path / "ok.urdf.xacro", xacro_robot(
        '<xacro:include filename="inc.xacro" ns="n"/><xacro:include filename="in*.xacro"/>'
        "<link name=\"l${n.v}${n['v']}${v}\"/>"))
    assert b'<link name="l777"/>' in expand(ok, {})


def test_sandbox_environment_is_empty(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("AWS_SECRET_ACCESS_KEY", "secret")
    monkeypatch.setenv("LD_LIBRARY_PATH", "/opt/lib")
    assert _sandbox_environment() == {"LD_LIBRARY_PATH": "/opt/lib"}
