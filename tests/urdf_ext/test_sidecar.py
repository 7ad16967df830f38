"""urdf_ext._sidecar: loops, contacts and actuated joints read from a TOML file beside the model."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from urdf_ext._assemble import GROUND
from urdf_ext._sidecar import MAX_SIDECAR_ENTRIES, read_sidecar
from urdf_ext.exceptions import DescriptionError


def _sidecar(tmp_path: Path, text: str):  # type: ignore[no-untyped-def]
    path = tmp_path / "robot.mechscrew.toml"
    path.write_text(text)
    return read_sidecar(path), str(path)


def test_contacts_are_ground_loops_with_unit_normals_and_their_point(tmp_path: Path) -> None:
    sidecar, path = _sidecar(tmp_path, """
floating_base = false
actuated = ["hip", "knee"]

[[contact]]
link = "foot"
point = [0.0, 0.0, -0.25]
normal = [0.0, 0.0, 2.0]

[[contact]]
link = "shin"
name = "edge"
type = "line"
normal = [0.0, 0.0, 1.0]
edge = [0.0, 3.0, 4.0]
""")
    foot, edge = sidecar.loops
    assert (foot.name, foot.kind, foot.predecessor, foot.successor, foot.role, foot.source) == (
        "foot", "spherical", GROUND, "foot", "contact", path)  # the default type: point_friction
    np.testing.assert_array_equal(foot.successor_frame[:3, 3], (0.0, 0.0, -0.25))
    np.testing.assert_array_equal(foot.normal, (0.0, 0.0, 1.0))
    assert foot.predecessor_frame is None and foot.element == "[[contact]] #1 (link 'foot')"
    assert (edge.name, edge.kind) == ("edge", "revolute")
    np.testing.assert_allclose(edge.axis, (0.0, 0.6, 0.8))
    assert sidecar.independent == {"hip": True, "knee": True} and sidecar.floating is False


def test_loops_have_their_frame_in_the_predecessor_and_unit_axes(tmp_path: Path) -> None:
    sidecar, _ = _sidecar(tmp_path, f"""
[[loop]]
name = "rod"
type = "universal"
predecessor = "a"
successor = "b"
xyz = [0.1, 0.0, 0.0]
rpy = [0.0, 0.0, {math.pi / 2}]
axis = [0.0, 0.0, 5.0]
axis2 = [1.0, 0.0, 0.0]

[[loop]]
name = "nut"
type = "helical"
predecessor = "a"
successor = "c"
axis = [1.0, 0.0, 0.0]
pitch = -0.002

[[loop]]
name = "ball"
type = "spherical"
predecessor = "b"
successor = "c"
""")
    rod, nut, ball = sidecar.loops
    np.testing.assert_allclose(rod.predecessor_frame[:3, :3], [[0, -1, 0], [1, 0, 0], [0, 0, 1]], atol=1e-12)
    np.testing.assert_array_equal(rod.predecessor_frame[:3, 3], (0.1, 0.0, 0.0))
    assert rod.successor_frame is None and rod.element == '[[loop]] "rod"'
    np.testing.assert_array_equal(rod.axis, (0.0, 0.0, 1.0))
    np.testing.assert_array_equal(rod.axis2, (1.0, 0.0, 0.0))
    assert (nut.kind, nut.pitch, nut.axis2) == ("helical", -0.002, None)
    np.testing.assert_array_equal(ball.axis, (1.0, 0.0, 0.0))  # no axis needed: a default
    assert sidecar.floating is None and sidecar.independent == {}


@pytest.mark.parametrize(("text", "element", "problem", "fix"), [
    ("colour = 1", "top level", "unknown key 'colour'", "use actuated, contact, floating_base, loop"),
    ('[[contact]]\nlink = "f"\nnormal = [0, 0]', "[[contact]] #1 (link 'f')",
     "normal = [0, 0] is not three finite numbers", "write normal = [x, y, z]"),
    ('[[contact]]\nlink = "f"\nnormal = [0, 0, 0]', "[[contact]] #1 (link 'f')", "normal has zero length",
     "give a non-zero normal"),
    ('[[contact]]\nlink = "f"\ntype = "glue"', "[[contact]] #1 (link 'f')", "contact type 'glue' does not exist",
     "use one of flat_foot, line, plane, point, point_friction"),
    ('[[contact]]\nlink = "f"\ntype = "line"\nedge = [0, 0, 1]', "[[contact]] #1 (link 'f')",
     "edge is along the normal", "give an edge direction in the ground plane"),
    ('[[contact]]\ntype = "point"', "[[contact]] #1", "has no link (a string)", 'add link = "..."'),
    ('[[contact]]\nlink = "f"\npoint = [1e7, 0, 0]', "[[contact]] #1 (link 'f')", "point = [10000000.0, 0, 0] is "
     "not physical", "give point within ±1e+06 (m, rad)"),
    ('[[loop]]\nname = "r"\ntype = "revolute"\npredecessor = "a"\nsuccessor = "b"', '[[loop]] "r"', "has no axis",
     "add axis = [x, y, z]"),
    ('[[loop]]\nname = "r"\ntype = "hinge"', '[[loop]] "r"', "loop type 'hinge' does not exist", "use one of"),
    ('[[loop]]\nname = "u"\ntype = "universal"\naxis = [0, 0, 1]\naxis2 = [0, 0, -1]\npredecessor = "a"\n'
     'successor = "b"', '[[loop]] "u"', "", "give axis2 at an angle to axis"),
    ('[[loop]]\nname = "h"\ntype = "helical"\naxis = [0, 0, 1]\npitch = true', '[[loop]] "h"',
     "pitch = True is not a physical number", "write pitch = NUMBER [m/rad]"),
    ('actuated = "hip"', "actuated", "is not a list of joint names", 'write actuated = ["j1", "j2"]'),
    ('floating_base = "yes"', "floating_base", "is not true or false", "write floating_base = true"),
    ("contact = 3", "contact", "is not an array of tables", "write each as [[contact]]"),
    ("[loop]\nname = 'x'", "loop", "is not an array of tables", "write each as [[loop]]"),
    ("a = [", "document", "is not valid TOML", "fix the TOML syntax"),
])
def test_bad_entries_name_the_table_and_the_fix(tmp_path: Path, text: str, element: str, problem: str,
                                               fix: str) -> None:
    with pytest.raises(DescriptionError) as err:
        _sidecar(tmp_path, text)
    assert err.value.path == str(tmp_path / "robot.mechscrew.toml") and err.value.element == element
    assert err.value.problem.startswith(problem) and err.value.fix.startswith(fix)


def test_the_number_of_entries_and_the_file_are_bounded(tmp_path: Path) -> None:
    contacts = "".join(f'[[contact]]\nlink = "l{i}"\n' for i in range(MAX_SIDECAR_ENTRIES + 1))
    with pytest.raises(DescriptionError, match=f"{MAX_SIDECAR_ENTRIES + 1} entries; at most {MAX_SIDECAR_ENTRIES}"):
        _sidecar(tmp_path, contacts)
    with pytest.raises(DescriptionError, match="sidecar file is not a regular file") as err:
        read_sidecar(tmp_path)
    assert err.value.element == "file"
