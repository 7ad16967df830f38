"""urdf_ext._xml: safe parsing, element names, numbers within physical bounds, origins and axes."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from lxml import etree

from urdf_ext import _xml
from urdf_ext.exceptions import DescriptionError, UnsafeXMLError


def _element(text: str) -> etree._Element:
    return etree.fromstring(text)


def test_parse_bytes_refuses_dtds_malformed_xml_and_oversized_documents(monkeypatch: pytest.MonkeyPatch) -> None:
    assert _xml.local_name(_xml.parse_bytes(b"<robot/>", "r.urdf")) == "robot"
    with pytest.raises(UnsafeXMLError) as err:
        _xml.parse_bytes(b'<!DOCTYPE r [<!ENTITY e "x">]>\n<robot name="&e;"/>', "r.urdf")
    assert err.value.path == "r.urdf" and err.value.element == "<!DOCTYPE>"
    assert "remove the DOCTYPE/ENTITY declarations" in err.value.fix
    with pytest.raises(DescriptionError) as err:
        _xml.parse_bytes(b"<robot>\n<link>\n</robot>", "r.urdf")
    assert err.value.problem.startswith("malformed XML (") and err.value.line == 3
    assert not isinstance(err.value, UnsafeXMLError)
    monkeypatch.setattr(_xml, "MAX_DOCUMENT_ELEMENTS", 3)
    with pytest.raises(DescriptionError, match="has about 4 elements, more than the limit of 3"):
        _xml.parse_bytes(b"<a><b/><c/><d></d></a>", "r.urdf")
    _xml.parse_bytes(b"<a><b/><c></c></a>", "r.urdf")  # three elements: end tags are not counted
    monkeypatch.setattr(_xml, "MAX_DOCUMENT_BYTES", 10)
    with pytest.raises(DescriptionError, match="11 bytes is larger than the limit"):
        _xml.parse_bytes(b"<robot  />\n", "r.urdf")


def test_parse_file_refuses_what_is_not_a_regular_file(tmp_path: Path) -> None:
    (tmp_path / "r.urdf").write_text('<robot name="r"/>')
    assert _xml.parse_file(tmp_path / "r.urdf").get("name") == "r"
    with pytest.raises(DescriptionError, match="is not a regular file") as err:
        _xml.parse_file(tmp_path)
    assert (err.value.path, err.value.element) == (str(tmp_path), "file")
    with pytest.raises(DescriptionError, match="cannot be read"):
        _xml.parse_file(tmp_path / "missing.urdf")


def test_names_of_elements() -> None:
    root = _element('<r xmlns:m="urn:m"><m:loop name="B"/><!-- c --><link/></r>')
    loop, comment, link = root
    assert [_xml.local_name(e) for e in root] == ["loop", "", "link"]
    assert (_xml.namespace(loop), _xml.namespace(link), _xml.namespace(comment)) == ("urn:m", None, None)
    assert (_xml.describe(loop), _xml.describe(link)) == ('<loop name="B">', "<link>")
    long = _element(f'<link name="{"x" * 70}"/>')
    assert _xml.describe(long) == f'<link name="{"x" * 60}... (70 characters)">'
    assert _xml.shorten("y" * 70) == repr("y" * 60) + "... (70 characters)" and _xml.shorten("a") == "'a'"
    assert _xml.clip("z" * 61, 60) == "z" * 60 + "... (61 characters)"


@pytest.mark.parametrize(("text", "problem"), [
    ("1 nan 0", "xyz='1 nan 0' contains NaN or inf"),
    ("1 0x10 0", "xyz='1 0x10 0' is not a list of numbers"),
    ("1_000", "xyz='1_000' is not a number"),
    ("1e400 0 0", "xyz='1e400 0 0' contains NaN or inf (overflow)"),
    ("2e6 0 0", "xyz='2e6 0 0': 2e6 is not a physical value"),
])
def test_numbers_are_decimal_finite_and_physical(text: str, problem: str) -> None:
    element = _element('<origin name="o"/>')
    with pytest.raises(DescriptionError) as err:
        _xml.numbers(text, "r.urdf", element, "xyz")
    assert err.value.problem == problem and err.value.element == '<origin name="o">'
    assert _xml.numbers("+1. -.5 2e-3", "r.urdf", element, "xyz") == [1.0, -0.5, 0.002]


def test_floats_count_and_default() -> None:
    element = _element("<origin/>")
    np.testing.assert_array_equal(_xml.floats("1 2 3", 3, "r.urdf", element, "xyz"), (1.0, 2.0, 3.0))
    np.testing.assert_array_equal(_xml.floats(None, 2, "r.urdf", element, "v", (4.0, 5.0)), (4.0, 5.0))
    with pytest.raises(DescriptionError, match="xyz='1 2' has 2 numbers") as err:
        _xml.floats("1 2", 3, "r.urdf", element, "xyz")
    assert err.value.fix == "give xyz exactly 3 numbers"
    with pytest.raises(DescriptionError, match="missing xyz"):
        _xml.floats(None, 3, "r.urdf", element, "xyz")


def test_origin_is_translation_and_fixed_axis_roll_pitch_yaw() -> None:
    transform = _xml.origin(_element(f'<origin xyz="1 2 3" rpy="{math.pi / 2} 0 {math.pi / 2}"/>'), "r.urdf")
    # R = Rz(90°) Rx(90°): x → y, y → z, z → x
    np.testing.assert_allclose(transform[:3, :3], [[0, 0, 1], [1, 0, 0], [0, 1, 0]], atol=1e-12)
    np.testing.assert_array_equal(transform[:3, 3], (1.0, 2.0, 3.0))
    np.testing.assert_array_equal(_xml.origin(None, "r.urdf"), np.eye(4))
    np.testing.assert_allclose(_xml.rpy_matrix(np.array([0.0, math.pi / 2, 0.0])),
                               [[0, 0, 1], [0, 1, 0], [-1, 0, 0]], atol=1e-12)


def test_unit_axis_normalises_and_refuses_zero() -> None:
    np.testing.assert_allclose(_xml.unit_axis(_element('<axis xyz="0 3 4"/>'), "r.urdf"), (0.0, 0.6, 0.8))
    with pytest.raises(DescriptionError, match="axis xyz='0 0 0' has zero length") as err:
        _xml.unit_axis(_element('<axis xyz="0 0 0"/>'), "r.urdf")
    assert err.value.fix == "give a non-zero direction"
