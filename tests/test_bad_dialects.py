"""Bad input in every dialect: one line naming the file and the element, exit code 2."""

from __future__ import annotations

from pathlib import Path

import pytest

from mechscrew.cli.main import main

from .conftest import MODELS, ROOT

DIALECTS = MODELS / "dialects"
MJCF = (DIALECTS / "four_bar_connect.xml").read_text()
SDF = (DIALECTS / "four_bar.sdf").read_text()
TABLE = ROOT / "tests" / "data" / "table.urdf"
GEARBOX = """<joint name="gear" type="gearbox"><parent>link_AB</parent><child>link_CD</child>
  <gearbox_ratio>2</gearbox_ratio><axis><xyz>0 1 0</xyz></axis><axis2><xyz>1 0 0</xyz></axis2></joint></model>"""

FILES = {
    "mjcf_unknown_body": ("bad.xml", MJCF.replace('body2="rocker"', 'body2="rockr"'), "rockr"),
    "mjcf_unknown_actuator_joint": ("bad.xml", MJCF.replace('joint="crank_pin"', 'joint="crank"'), "crank"),
    "mjcf_unknown_equality_joint": ("bad.xml", MJCF.replace(
        "</equality>", '<joint joint1="rocker_pin" joint2="nothing"/></equality>'), "nothing"),
    "mjcf_locked_joint": ("bad.xml", MJCF.replace("</equality>", '<joint joint1="rocker_pin"/></equality>'),
                          "joint2"),
    # the world on both sides: MuJoCo's compiler refuses it, and its message reaches the user
    "mjcf_world_to_world": ("bad.xml", MJCF.replace('body1="pendulum"', 'body1="world"'), "'world' is repeated"),
    "mjcf_unknown_attribute": ("bad.xml", MJCF.replace('<joint name="crank_pin"', '<joint name="crank_pin" bogus="1"'),
                               "unrecognized attribute: 'bogus'"),
    "mjcf_tendon_equality": ("bad.xml", MJCF.replace("</equality>", '<tendon tendon1="t"/></equality>').replace(
        "</mujoco>", '<tendon><fixed name="t"><joint joint="crank_pin" coef="1"/></fixed></tendon></mujoco>'),
        "tendon equality"),
    "mjcf_flexcomp": ("bad.xml", MJCF.replace("<worldbody>", '<worldbody><flexcomp name="f" type="grid" '
                                              'count="2 2 1" spacing=".1 .1 .1" dim="2"/>'), "flexible"),
    "mjcf_missing_include": ("bad.xml", MJCF.replace("<worldbody>", '<include file="missing.xml"/><worldbody>'),
                             "missing.xml"),
    "mjcf_doctype": ("bad.xml", '<!DOCTYPE m [<!ENTITY x "y">]>' + MJCF.split("-->", 1)[1], "DTD"),
    "sdf_unknown_child": ("bad.sdf", SDF.replace("<child>link_BC</child>", "<child>link_XY</child>"), "link_XY"),
    "sdf_unknown_frame": ("bad.sdf", SDF.replace('relative_to="B_point"', 'relative_to="C_point"'), "C_point"),
    "sdf_gearbox_without_reference": ("bad.sdf", SDF.replace("</model>", GEARBOX), "gearbox_reference_body"),
    "sdf_gearbox_wrong_reference": ("bad.sdf", SDF.replace("</model>", GEARBOX.replace(
        "<gearbox_ratio>", "<gearbox_reference_body>link_BC</gearbox_reference_body><gearbox_ratio>")), "link_BC"),
    "sdf_screw_joint_zero_pitch": ("bad.sdf", SDF.replace(
        '<joint name="joint_B" type="revolute">', '<joint name="joint_B" type="screw"><thread_pitch>0</thread_pitch>'),
        "thread_pitch"),
    "sdf_unknown_joint_type": ("bad.sdf", SDF.replace('name="joint_B" type="revolute"', 'name="joint_B" type="hinge"'),
                               "'hinge'"),
    "sdf_no_axis": ("bad.sdf", SDF.replace("<axis><xyz>1 0 0</xyz></axis>", ""), "axis"),
    "sdf_nested_model_without_link": ("bad.sdf", SDF.replace("</model>", "<model name='inner'/></model>"),
                                      "nested model has no link"),
    "sdf_island": ("bad.sdf", SDF.replace("</model>", "<link name='island'/></model>"), "island"),
    "sdf_two_models": ("bad.sdf", SDF.replace("</sdf>", "<model name='m2'><joint name='j' type='fixed'><parent>"
                       "world</parent><child>l</child></joint><link name='l'/></model></sdf>"),
                       "'four_bar_sdf', 'm2'"),
}


@pytest.mark.parametrize("case", sorted(FILES))
def test_bad_dialect_file(case: str, tmp_path: Path, capsys) -> None:
    name, text, needle = FILES[case]
    path = tmp_path / name
    path.write_text(text)
    assert main(["check", str(path)]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1, captured.err
    assert str(path) in lines[0] and needle in lines[0], lines[0]


SIDECARS = {
    "unknown_link": ('[[contact]]\nlink = "leg_XX"\ntype = "point"\n', "leg_XX"),
    "unknown_type": ('[[contact]]\nlink = "leg_FL"\ntype = "suction"\n', "suction"),
    "unknown_key": ('[[contact]]\nlink = "leg_FL"\nfriction = 0.5\n', "friction"),
    "bad_point": ('[[contact]]\nlink = "leg_FL"\npoint = [0, "a", 0]\n', "point"),
    "line_without_edge": ('[[contact]]\nlink = "leg_FL"\ntype = "line"\n', "edge"),
    "not_toml": ('[[contact]\nlink = "leg_FL"\n', "TOML"),
    "duplicate": ('[[contact]]\nlink = "leg_FL"\n[[contact]]\nlink = "leg_FL"\n', "duplicate"),
    "loop_unknown_type": ('[[loop]]\nname = "x"\ntype = "hinge"\npredecessor = "top"\nsuccessor = "leg_FL"\n',
                          "hinge"),
    "unknown_top_key": ('contacts = []\n', "contacts"),
}


@pytest.mark.parametrize("case", sorted(SIDECARS))
def test_bad_sidecar(case: str, tmp_path: Path, capsys) -> None:
    text, needle = SIDECARS[case]
    sidecar = tmp_path / "contacts.toml"
    sidecar.write_text(text)
    assert main(["check", str(TABLE), "--contacts", str(sidecar)]) == 2
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert captured.out == "" and len(lines) == 1, captured.err
    assert str(sidecar) in lines[0] and needle in lines[0], lines[0]


def test_bad_actuated_joint(capsys) -> None:
    assert main(["check", str(MODELS / "four_bar.urdf"), "--actuated", "O,elbow"]) == 2
    err = capsys.readouterr().err
    assert "--actuated elbow" in err and err.count("\n") == 1
