"""urdf_ext._native: what native parsers print on fd 2, captured and turned into one error or remarks."""

from __future__ import annotations

import os

import pytest
from lxml import etree

from urdf_ext._native import captured_stderr, quiet_stderr, urdfdom_error, urdfdom_messages, urdfdom_warnings
from urdf_ext.exceptions import DescriptionError

ROBOT = etree.fromstring('<robot name="r">\n<link name="a"/>\n<joint name="j" type="fixed"/>\n</robot>')


def test_fd_2_is_captured_and_restored(capfd: pytest.CaptureFixture[str]) -> None:
    with captured_stderr() as said:
        os.write(2, b"Error: from C\n")
    assert said() == "Error: from C\n"
    os.write(2, b"after\n")
    assert capfd.readouterr().err == "after\n"  # nothing of the block leaked, fd 2 is back


def test_an_urdfdom_error_names_the_link_or_joint_and_its_line() -> None:
    lines = {"link a": 2, "joint j": 3}
    error = urdfdom_error("Info: parsing\nError: Failed to build tree: child link [a] of joint [j] not found\n",
                          "r.urdf", lines, "<robot>", 1)
    assert error is not None
    assert (error.path, error.element, error.line) == ("r.urdf", '<link name="a">', 2)
    assert error.problem == "urdfdom refuses it: Failed to build tree: child link [a] of joint [j] not found"
    assert error.fix == "fix the element as the URDF specification requires"
    error = urdfdom_error("Error:   joint 'j'  has   no parent\n", "r.urdf", lines, "<robot>", 1)
    assert error is not None and (error.element, error.line, error.problem) == (
        '<joint name="j">', 3, "urdfdom refuses it: joint 'j' has no parent")


def test_without_an_error_the_failure_or_nothing() -> None:
    assert urdfdom_error("Warning: odd\n", "r.urdf", {}, "<robot>", 1) is None
    error = urdfdom_error("", "r.urdf", {}, "<robot>", 1, failure="Segments of the tree")
    assert error is not None and (error.element, error.line) == ("<robot>", 1)
    long = urdfdom_error("Error: " + "x" * 300, "r.urdf", {}, "<robot>", 1)
    assert long is not None and long.problem == "urdfdom refuses it: " + "x" * 200 + "..."


def test_warnings_become_remarks() -> None:
    assert urdfdom_warnings("Warning: a  b\nWarn: c\nError: d\nInfo: e\n", "r.urdf") == [
        "r.urdf: urdfdom: a b", "r.urdf: urdfdom: c"]


def test_urdfdom_messages_raises_the_printed_error_in_place_of_the_builders() -> None:
    warnings: list[str] = []
    with pytest.raises(DescriptionError) as err, urdfdom_messages("r.urdf", ROBOT, warnings):
        os.write(2, b"Error: joint [j] is missing its parent\n")
        raise DescriptionError("r.urdf", "<robot>", "builder failed", "fix it")
    assert err.value.element == '<joint name="j">' and err.value.line == 3
    assert isinstance(err.value.__cause__, DescriptionError)
    with urdfdom_messages("r.urdf", ROBOT, warnings):
        os.write(2, b"Warning: inertia is odd\n")
    assert warnings == ["r.urdf: urdfdom: inertia is odd"]
    with pytest.raises(DescriptionError, match="builder failed"), urdfdom_messages("r.urdf", ROBOT, warnings):
        raise DescriptionError("r.urdf", "<robot>", "builder failed", "fix it")


def test_quiet_stderr_keeps_every_printed_line_as_a_remark() -> None:
    warnings: list[str] = []
    with quiet_stderr("m.xml", warnings):
        os.write(2, b"some   native\n\nchatter\n")
    assert warnings == ["m.xml: native parser: some native", "m.xml: native parser: chatter"]
