"""Safe XML parsing: no entity expansion, no DTD, no network."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
from lxml import etree

from . import _guard
from .exceptions import DescriptionError, UnsafeXMLError

#: Documents larger than this are refused before parsing [bytes].
MAX_DOCUMENT_BYTES = 64 * 1024 * 1024
#: Most elements of a document, counted before parsing (lxml takes about 400 bytes an element:
#: 64 MiB of ``<box/>`` would be 2.5 million elements, 1 GB).
MAX_DOCUMENT_ELEMENTS = 500_000


def check_safe(data: bytes, path: str) -> None:
    """Refuse documents that are too large to parse (DTDs are refused on the parsed tree).

    The elements are counted on the bytes, before lxml builds them: every ``<`` that does
    not open an end tag (comments and processing instructions counted too, so an upper
    bound).

    Args:
        data: Raw document bytes.
        path: File name used in error messages.

    Raises:
        DescriptionError: The document is larger than :data:`MAX_DOCUMENT_BYTES` or has more
            than :data:`MAX_DOCUMENT_ELEMENTS` elements.
    """
    if len(data) > MAX_DOCUMENT_BYTES:
        raise DescriptionError(
            path, "document", f"{len(data)} bytes is larger than the limit",
            f"keep descriptions under {MAX_DOCUMENT_BYTES} bytes",
        )
    elements = data.count(b"<") - data.count(b"</")
    if elements > MAX_DOCUMENT_ELEMENTS:
        raise DescriptionError(
            path, "document", f"has about {elements:,} elements, more than the limit of {MAX_DOCUMENT_ELEMENTS:,}",
            "split the description into smaller ones",
        )


def check_tree(root: etree._Element, path: str) -> None:
    """Refuse a parsed document that declares a DTD or holds entity references.

    Decided on the parsed tree (lxml's ``docinfo`` and entity nodes), so the encoding of
    the file (UTF-16 included) does not matter.

    Raises:
        UnsafeXMLError: A DOCTYPE (internal or external subset) or an entity reference.
    """
    try:
        _guard.refuse_dtd(root)
    except _guard.DtdRefused as err:
        raise UnsafeXMLError(
            path, err.what, "document declares a DTD or entities, which are never expanded",
            "remove the DOCTYPE/ENTITY declarations and write the values out", err.line,
        ) from None


def parse_bytes(data: bytes, path: str) -> etree._Element:
    """Parse a document safely and return its root element.

    Raises:
        UnsafeXMLError: A DTD or entity declaration is present.
        DescriptionError: The document is not well-formed XML.
    """
    check_safe(data, path)
    try:
        root = etree.fromstring(data, _guard.safe_parser())
    except etree.XMLSyntaxError as err:
        line = err.lineno if err.lineno else None
        message = str(err.msg)
        if any(word in message.lower() for word in ("entity", "entities", "dtd", "doctype")):
            # libxml2 stops inside the DTD (an entity bomb): refuse it as a DTD
            raise UnsafeXMLError(
                path, "<!DOCTYPE>", f"document declares a DTD or entities, which are never expanded ({message})",
                "remove the DOCTYPE/ENTITY declarations and write the values out", line,
            ) from None
        raise DescriptionError(
            path, "document", f"malformed XML ({message})", "fix the XML syntax", line,
        ) from err
    check_tree(root, path)
    return root


def parse_file(path: str | Path) -> etree._Element:
    """Read and parse a file safely (regular files only: never a FIFO or a device).

    Raises:
        DescriptionError: The file cannot be read, is not a regular file or is not
            well-formed XML.
    """
    try:
        data = _guard.read_confined(path, ["/"], MAX_DOCUMENT_BYTES)
    except _guard.FileRefused as err:
        raise DescriptionError(str(path), "file", err.reason, err.fix, hint=err.hint) from err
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
    if name and len(name) > 60:
        name = f"{name[:60]}... ({len(name)} characters)"
    return f'<{tag} name="{name}">' if name else f"<{tag}>"


#: Largest magnitude accepted for any number of a description: lengths [m], angles [rad],
#: masses [kg], ratios [-], pitches [m/rad]. Larger values are not physical, and squared
#: or multiplied together they overflow the analysis.
MAX_MAGNITUDE = 1e6

# A decimal number as URDF, SDFormat and MJCF parsers read it (no "1_000", "0x10", "infinity").
_NUMBER = re.compile(r"[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?")
_NON_FINITE = {"nan", "+nan", "-nan", "inf", "+inf", "-inf", "infinity", "+infinity", "-infinity"}


def clip(text: str, limit: int = 60) -> str:
    """``text`` cut to about ``limit`` characters, for one-line messages."""
    return text if len(text) <= limit else text[:limit] + f"... ({len(text)} characters)"


def shorten(text: str, limit: int = 60) -> str:
    """``repr`` of ``text`` cut to about ``limit`` characters, for one-line messages."""
    return repr(text) if len(text) <= limit else repr(text[:limit]) + f"... ({len(text)} characters)"


def numbers(text: str, path: str, element: etree._Element, what: str, bound: float = MAX_MAGNITUDE) -> list[float]:
    """Parse whitespace-separated decimal numbers, each finite and within ``±bound``.

    Raises:
        DescriptionError: A part is not a decimal number, is NaN or inf, or exceeds the bound.
    """
    parts = text.split()
    values = []
    for part in parts:
        if _NUMBER.fullmatch(part) is None:
            if part.lower() in _NON_FINITE:
                raise DescriptionError(
                    path, describe(element), f"{what}={shorten(text)} contains NaN or inf",
                    f"give finite numbers in {what}", element.sourceline,
                )
            kind = "a number" if len(parts) == 1 else "a list of numbers"
            raise DescriptionError(
                path, describe(element), f"{what}={shorten(text)} is not {kind}",
                f"give {what} as decimal numbers separated by spaces", element.sourceline,
            )
        value = float(part)
        if not math.isfinite(value):
            raise DescriptionError(
                path, describe(element), f"{what}={shorten(text)} contains NaN or inf (overflow)",
                f"give finite numbers in {what}", element.sourceline,
            )
        if abs(value) > bound:
            raise DescriptionError(
                path, describe(element), f"{what}={shorten(text)}: {part} is not a physical value",
                f"give {what} within ±{bound:g} (SI units: m, rad, kg)", element.sourceline,
            )
        values.append(value)
    return values


def floats(
    text: str | None,
    count: int,
    path: str,
    element: etree._Element,
    what: str,
    default: tuple[float, ...] | None = None,
) -> np.ndarray:
    """Parse ``count`` finite floats, each within ±:data:`MAX_MAGNITUDE`, from an attribute value.

    Raises:
        DescriptionError: Missing (without default), wrong count, not a number, NaN or
            inf, or beyond ±:data:`MAX_MAGNITUDE`.
    """
    if text is None:
        if default is None:
            raise DescriptionError(
                path, describe(element), f"missing {what}", f"give {what} with {count} numbers",
                element.sourceline,
            )
        return np.array(default, dtype=float)
    values = numbers(text, path, element, what)
    if len(values) != count:
        raise DescriptionError(
            path, describe(element), f"{what}={shorten(text)} has {len(values)} numbers",
            f"give {what} exactly {count} numbers", element.sourceline,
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
            path, describe(element), f"axis {attribute}={shorten(str(element.get(attribute)))} has zero length",
            "give a non-zero direction", element.sourceline,
        )
    return vector / norm
