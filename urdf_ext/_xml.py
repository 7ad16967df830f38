"""Safe XML parsing: no entity expansion, no DTD, no network."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
from lxml import etree

from .exceptions import DescriptionError, UnsafeXMLError

#: Documents larger than this are refused before parsing [bytes].
MAX_DOCUMENT_BYTES = 64 * 1024 * 1024

_DTD = re.compile(rb"<!DOCTYPE|<!ENTITY", re.IGNORECASE)


def check_safe(data: bytes, path: str) -> None:
    """Refuse documents that declare a DTD or entities, or that are too large.

    Args:
        data: Raw document bytes.
        path: File name used in error messages.

    Raises:
        UnsafeXMLError: The document declares a DTD or entities.
        DescriptionError: The document is larger than :data:`MAX_DOCUMENT_BYTES`.
    """
    if len(data) > MAX_DOCUMENT_BYTES:
        raise DescriptionError(
            path, "document", f"{len(data)} bytes is larger than the limit",
            f"keep descriptions under {MAX_DOCUMENT_BYTES} bytes",
        )
    match = _DTD.search(data)
    if match is not None:
        line = data.count(b"\n", 0, match.start()) + 1
        raise UnsafeXMLError(
            path, "<!DOCTYPE>", "document declares a DTD or entities, which are never expanded",
            "remove the DOCTYPE/ENTITY declarations and write the values out", line,
        )


def _parser() -> etree.XMLParser:
    return etree.XMLParser(
        resolve_entities=False, no_network=True, load_dtd=False, dtd_validation=False,
        huge_tree=False, remove_comments=False, recover=False,
    )


def parse_bytes(data: bytes, path: str) -> etree._Element:
    """Parse a document safely and return its root element.

    Raises:
        UnsafeXMLError: A DTD or entity declaration is present.
        DescriptionError: The document is not well-formed XML.
    """
    check_safe(data, path)
    try:
        return etree.fromstring(data, _parser())
    except etree.XMLSyntaxError as err:
        line = err.lineno if err.lineno else None
        raise DescriptionError(
            path, "document", f"malformed XML ({err.msg})", "fix the XML syntax", line,
        ) from err


def parse_file(path: str | Path) -> etree._Element:
    """Read and parse a file safely.

    Raises:
        DescriptionError: The file cannot be read or is not well-formed XML.
    """
    try:
        data = Path(path).read_bytes()
    except OSError as err:
        raise DescriptionError(
            str(path), "file", f"cannot be read ({err.strerror or err})",
            "check the path and permissions",
        ) from err
    return parse_bytes(data, str(path))


def local_name(element: etree._Element) -> str:
    """Tag of an element without its namespace (``''`` for comments)."""
    tag = element.tag
    if not isinstance(tag, str):
        return ""
    return etree.QName(tag).localname


def namespace(element: etree._Element) -> str | None:
    """Namespace URI of an element, or ``None``."""
    tag = element.tag
    if not isinstance(tag, str):
        return None
    return etree.QName(tag).namespace


def describe(element: etree._Element) -> str:
    """Short description of an element for messages: ``<loop name="B">``."""
    name = element.get("name")
    tag = local_name(element)
    return f'<{tag} name="{name}">' if name else f"<{tag}>"


def floats(
    text: str | None,
    count: int,
    path: str,
    element: etree._Element,
    what: str,
    default: tuple[float, ...] | None = None,
) -> np.ndarray:
    """Parse ``count`` finite floats from an attribute value.

    Raises:
        DescriptionError: Missing (without default), wrong count, not a number, NaN or inf.
    """
    if text is None:
        if default is None:
            raise DescriptionError(
                path, describe(element), f"missing {what}", f"give {what} with {count} numbers",
                element.sourceline,
            )
        return np.array(default, dtype=float)
    parts = text.split()
    try:
        values = [float(p) for p in parts]
    except ValueError as err:
        raise DescriptionError(
            path, describe(element), f"{what}={text!r} is not a list of numbers",
            f"give {what} as {count} numbers separated by spaces", element.sourceline,
        ) from err
    if len(values) != count:
        raise DescriptionError(
            path, describe(element), f"{what}={text!r} has {len(values)} numbers",
            f"give {what} exactly {count} numbers", element.sourceline,
        )
    if not all(math.isfinite(v) for v in values):
        raise DescriptionError(
            path, describe(element), f"{what}={text!r} contains NaN or inf",
            f"give finite numbers in {what}", element.sourceline,
        )
    return np.array(values, dtype=float)


def rpy_matrix(rpy: np.ndarray) -> np.ndarray:
    """Rotation matrix of URDF roll-pitch-yaw angles [rad] (R = Rz(y) Ry(p) Rx(r))."""
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    return np.array([
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ])


def origin(element: etree._Element | None, path: str) -> np.ndarray:
    """Homogeneous 4×4 transform of an ``<origin xyz rpy>`` element (identity when absent)."""
    transform = np.eye(4)
    if element is None:
        return transform
    xyz = floats(element.get("xyz"), 3, path, element, "xyz", (0.0, 0.0, 0.0))
    rpy = floats(element.get("rpy"), 3, path, element, "rpy", (0.0, 0.0, 0.0))
    transform[:3, :3] = rpy_matrix(rpy)
    transform[:3, 3] = xyz
    return transform


def unit_axis(element: etree._Element, path: str, attribute: str = "xyz") -> np.ndarray:
    """Unit vector of an ``<axis xyz>`` element.

    Raises:
        DescriptionError: Missing, malformed or of zero length.
    """
    vector = floats(element.get(attribute), 3, path, element, attribute)
    norm = float(np.linalg.norm(vector))
    if norm < 1e-12:
        raise DescriptionError(
            path, describe(element), f"axis {attribute}={element.get(attribute)!r} has zero length",
            "give a non-zero direction", element.sourceline,
        )
    return vector / norm
