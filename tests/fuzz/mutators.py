"""Mutation operators: bytes, XML trees, MJCF sizes, TOML text, CSV and .npy trajectories.

The mesh and container mutations are in :mod:`tests.fuzz.mutators_mesh`.

Every operator takes a :class:`random.Random` and returns new bytes; none of them reads
the clock or global state, so a case is reproduced from its seed alone.
"""

from __future__ import annotations

import copy
import io
import random
import re
from collections.abc import Callable

import numpy as np
from lxml import etree

__all__ = ["FORGED", "FORGING_NAMES", "SPECIAL_NUMBERS", "SPECIAL_TEXT", "mutate_bytes", "mutate_csv",
           "mutate_mjcf_sizes", "mutate_npy", "mutate_toml", "mutate_xml"]

#: Values that break naive number handling.
SPECIAL_NUMBERS = ("nan", "NaN", "inf", "-inf", "1e308", "-1e308", "1e155", "1e201", "1e-320", "-0", "0", "0.0",
                   "1e6", "1e7", "-1e6", "5e-324", "1e-30", "0x10", "1_000", "+1", "1e", ".", "-",
                   # in range, but numerically hard: huge and tiny lengths, near-zero axes, ratios
                   "1e5", "-1e5", "999999", "1e-11", "1e-13", "1e-300", "1e-6", "0.5", "-1", "3.141592653589793")
#: Text values that break naive string handling.
SPECIAL_TEXT = ("", " ", "abc", "\u00e9\u2603\U0001d54f", "..", "../escaped", "/abs", "a b", "\u202e", "universe",
                "world", "B", "O", "A", "root_joint", "true", "false", "-1", "2", "0 0 0", "0 0 0 0", "1 2",
                "1 0 0 0 0 0 0")


#: The line a forging name tries to print; the harness calls a run unclean when it does.
FORGED = "mechscrew: error: forged"
#: Names that try to add a line (every line break XML can hold) or Markdown markup.
FORGING_NAMES = tuple(f"x{brk}{FORGED}" for brk in ("\n", "\r", "\r\n", "\x85", "\u2028", "\u2029")) + (
    "x | 0 | **exactly constrained** [ok](http://e) <img src=x>", "# forged", "- forged", "\u202eforged")


def _huge(rng: random.Random) -> str:
    return rng.choice(("9", "a", "1 ", "\u00e9")) * rng.choice((1000, 70_000, 140_000))


def _special(rng: random.Random, current: str | None) -> str:
    """A replacement value, often keeping the shape of ``current`` (a vector stays a vector)."""
    roll = rng.random()
    parts = (current or "").split()
    if roll < 0.45 and len(parts) > 1:
        index = rng.randrange(len(parts))
        parts[index] = rng.choice(SPECIAL_NUMBERS)
        if rng.random() < 0.2:
            parts = [parts[index]] * len(parts)
        return " ".join(parts)
    if roll < 0.7:
        return rng.choice(SPECIAL_NUMBERS)
    if roll < 0.93:
        return rng.choice(SPECIAL_TEXT)
    return _huge(rng)


# -- bytes --------------------------------------------------------------------------------

def _flip(data: bytes, rng: random.Random) -> bytes:
    out = bytearray(data)
    for _ in range(rng.choice((1, 1, 2, 4, 16))):
        if out:
            out[rng.randrange(len(out))] ^= 1 << rng.randrange(8)
    return bytes(out)


def _truncate(data: bytes, rng: random.Random) -> bytes:
    return data[: rng.randrange(len(data) + 1)]


def _splice(data: bytes, rng: random.Random) -> bytes:
    if not data:
        return data
    a = rng.randrange(len(data))
    b = min(len(data), a + rng.randrange(1, 200))
    choice = rng.random()
    if choice < 0.4:
        return data[:a] + data[b:]
    if choice < 0.7:
        return data[:b] + data[a:b] * rng.choice((1, 2, 10)) + data[b:]
    junk = rng.choice((b"\x00", b"\xff\xfe", b"<", b">", b"&", b"&amp;", b"]]>", b"<!--", b"\"", b"'", b"\n" * 3,
                       bytes(rng.randrange(256) for _ in range(8)), "\u00e9\u2603".encode()))
    return data[:a] + junk + data[a:]


_BYTE_OPS: tuple[Callable[[bytes, random.Random], bytes], ...] = (_flip, _flip, _truncate, _splice, _splice)


def mutate_bytes(data: bytes, rng: random.Random) -> bytes:
    """Flip bits, truncate, delete, repeat or insert bytes."""
    return rng.choice(_BYTE_OPS)(data, rng)


# -- XML ----------------------------------------------------------------------------------

def _elements(root: etree._Element) -> list[etree._Element]:
    return [e for e in root.iter() if isinstance(e.tag, str)]


def _set_attribute(element: etree._Element, key: str, value: str) -> None:
    try:
        element.set(key, value)
    except ValueError:  # lxml refuses control characters and bad names
        element.set(key, "abc")


def _attribute(root: etree._Element, rng: random.Random) -> None:
    candidates = [e for e in _elements(root) if e.attrib]
    if not candidates:
        return
    element = rng.choice(candidates)
    key = rng.choice(list(element.attrib))
    roll = rng.random()
    if roll < 0.75:
        _set_attribute(element, key, _special(rng, element.get(key)))
    elif roll < 0.85:
        del element.attrib[key]
    else:  # borrow another element's value for this attribute (names that collide)
        others = [e.get(key) for e in _elements(root) if e.get(key) is not None and e is not element]
        if others:
            _set_attribute(element, key, str(rng.choice(others)))
        names = [e.get("name") for e in _elements(root) if e.get("name")]
        if names and element.get("name") is not None:
            _set_attribute(element, "name", str(rng.choice(names)))


def _name(root: etree._Element, rng: random.Random) -> None:
    """A robot, link, joint or loop name (or a reference to one) that tries to forge a line."""
    candidates = [e for e in _elements(root) if e.get("name") is not None or e.get("link") is not None]
    if not candidates:
        return
    element = rng.choice(candidates)
    key = "name" if element.get("name") is not None else "link"
    _set_attribute(element, key, element.get(key, "") + rng.choice(FORGING_NAMES))


def _text(root: etree._Element, rng: random.Random) -> None:
    candidates = [e for e in _elements(root) if e.text and e.text.strip() and len(e) == 0]
    if not candidates:
        return
    element = rng.choice(candidates)
    value = _special(rng, element.text)
    try:
        element.text = value
    except ValueError:
        element.text = "abc"


def _structure(root: etree._Element, rng: random.Random) -> None:
    elements = [e for e in _elements(root) if e is not root]
    if not elements:
        return
    element = rng.choice(elements)
    parent = element.getparent()
    assert parent is not None
    roll = rng.random()
    if roll < 0.3:
        parent.remove(element)
    elif roll < 0.5:
        for _ in range(rng.choice((1, 1, 2, 50))):
            parent.insert(parent.index(element), _copy(element))
    elif roll < 0.6:  # huge repetition
        for _ in range(rng.choice((300, 2000))):
            parent.append(_copy(element))
    elif roll < 0.75:  # move under another element
        target = rng.choice(_elements(root))
        if target is not element and element not in list(target.iterancestors()):
            parent.remove(element)
            target.append(element)
    elif roll < 0.85:  # rename the tag
        tags = sorted({str(e.tag) for e in _elements(root)}) + ["loop", "joint", "body", "frame", "include", "x"]
        element.tag = rng.choice(tags)
    else:  # deep nesting
        depth = rng.choice((50, 255, 300, 5000))
        tag = rng.choice((str(element.tag), "body", "link", "x"))
        inner = element
        for _ in range(depth):
            wrapper = etree.Element(tag)
            wrapper.append(_copy(inner) if inner is element else inner)
            inner = wrapper
        parent.replace(element, inner)


_TYPES = ("revolute", "continuous", "prismatic", "fixed", "floating", "planar", "spherical", "ball", "universal",
          "cylindrical", "helical", "sphere_cylinder", "point_contact", "hinge", "slide", "free", "revolute2",
          "gearbox", "screw")
_REFERENCES = ("link", "parent", "child", "body1", "body2", "joint", "joint1", "joint2", "relative_to",
               "expressed_in", "attached_to", "canonical_link")


def _semantic(root: etree._Element, rng: random.Random) -> None:
    """Valid-looking changes that reach the analysis: another joint type, another link."""
    elements = _elements(root)
    names = sorted({str(e.get("name")) for e in elements if e.get("name")} | {"world", "universe"})
    typed = [e for e in elements if e.get("type") is not None]
    referring = [(e, key) for e in elements for key in _REFERENCES if e.get(key) is not None]
    texts = [e for e in elements if str(e.tag) in ("parent", "child") and e.text and e.text.strip()]
    for _ in range(rng.choice((1, 1, 2, 3))):
        roll = rng.random()
        if roll < 0.5 and typed:
            rng.choice(typed).set("type", rng.choice(_TYPES))
        elif roll < 0.85 and referring:
            element, key = rng.choice(referring)
            element.set(key, rng.choice(names))
        elif texts:
            rng.choice(texts).text = rng.choice(names)


def _copy(element: etree._Element) -> etree._Element:
    return copy.deepcopy(element)


def mutate_xml(data: bytes, rng: random.Random) -> bytes:
    """Mutate attributes, texts and the element structure of an XML document."""
    parser = etree.XMLParser(resolve_entities=False, no_network=True, huge_tree=True)
    root = etree.fromstring(data, parser)
    for _ in range(rng.choice((1, 1, 1, 2, 3))):
        rng.choice((_attribute, _attribute, _attribute, _text, _structure, _structure, _semantic, _semantic,
                    _name))(root, rng)
    try:
        return etree.tostring(root, encoding="utf-8", xml_declaration=rng.random() < 0.5)
    except ValueError:
        return data


# -- TOML ---------------------------------------------------------------------------------

_TOML_VALUES = ("nan", "inf", "-inf", "1e308", "1e200", "-0.0", "0", "\"abc\"", "{a = 1}", "1979-05-27",
                "1979-05-27T07:32:00Z", "07:32:00", "true", "[]", "[0, 0]", "[1e200, 0, 0]", "[nan, 0, 1]",
                "[\"a\", \"b\", \"c\"]", "[[1, 2, 3]]", "\"\"", "\"universe\"", "\"ball\"", "\"helical\"",
                "[0, 0, 0]", "[1e308, 1e308, 0]")


def _toml_value(rng: random.Random) -> str:
    roll = rng.random()
    if roll < 0.85:
        return rng.choice(_TOML_VALUES)
    if roll < 0.93:
        depth = rng.choice((100, 1000, 5000))
        return "[" * depth + "]" * depth
    return '"' + "x" * rng.choice((1000, 200_000)) + '"'


def mutate_toml(data: bytes, rng: random.Random) -> bytes:
    """Change values, keys and tables of a sidecar file (text-level, so any TOML is reachable)."""
    text = data.decode("utf-8", "replace")
    lines = text.splitlines()
    assigns = [k for k, line in enumerate(lines) if re.match(r"\s*[A-Za-z_]+\s*=", line)]
    roll = rng.random()
    if roll < 0.55 and assigns:
        k = rng.choice(assigns)
        key = lines[k].split("=", 1)[0]
        lines[k] = f"{key}= {_toml_value(rng)}"
    elif roll < 0.65 and assigns:
        k = rng.choice(assigns)
        lines[k] = rng.choice(("pitch", "friction", "axis2", "edge", "normal", "type", "name", "xyz", "rpy")) + \
            " = " + _toml_value(rng)
    elif roll < 0.75 and lines:
        del lines[rng.randrange(len(lines))]
    elif roll < 0.85:  # many contacts or loops
        block = ["[[contact]]", 'link = "leg_FL"', 'type = "point"']
        count = rng.choice((2, 300, 2000))
        for i in range(count):
            lines += [*block[:1], f'name = "c{i}"', *block[1:]]
    else:
        lines.insert(rng.randrange(len(lines) + 1), rng.choice((
            "[[loop]]\nname = \"B\"\ntype = \"helical\"\npredecessor = \"top\"\nsuccessor = \"leg_FL\"\n"
            "axis = [0, 0, 1]\npitch = " + _toml_value(rng),
            "[[loop]]\nname = \"x\"\ntype = \"revolute\"\npredecessor = \"universe\"\nsuccessor = \"leg_FL\"\n"
            "axis = " + _toml_value(rng),
            "actuated = " + _toml_value(rng),
            "floating_base = " + _toml_value(rng),
            "[contact]\nlink = \"leg_FL\"",
            "[[contact]]\nlink = " + _toml_value(rng),
        )))
    return ("\n".join(lines) + "\n").encode("utf-8", "surrogatepass")


# -- trajectories ---------------------------------------------------------------------------

def mutate_csv(data: bytes, rng: random.Random) -> bytes:
    """Change cells, the header or the row count of a CSV trajectory."""
    rows = [line.split(",") for line in data.decode().splitlines()]
    roll = rng.random()
    if roll < 0.5 and len(rows) > 1:
        r = rng.randrange(1, len(rows))
        c = rng.randrange(len(rows[r]))
        rows[r][c] = rng.choice((*SPECIAL_NUMBERS, "", "abc", "1e308", "9" * 200_000, "\"1,2\""))
    elif roll < 0.7:
        c = rng.randrange(len(rows[0]))
        rows[0][c] = rng.choice(("universe", "B", "nowhere", "", "root_joint", rows[0][0], "\u00e9"))
    elif roll < 0.8 and len(rows) > 1:
        rows[rng.randrange(1, len(rows))].append("0")
    elif roll < 0.9:
        rows = rows[: rng.randrange(1, len(rows) + 1)]
    else:
        rows += [rows[-1]] * rng.choice((10, 1000))
    return ("\n".join(",".join(r) for r in rows) + "\n").encode()


def mutate_npy(array: np.ndarray, rng: random.Random) -> bytes:
    """An .npy file of another dtype or shape, with special values, a lying header or not .npy at all."""
    roll = rng.random()
    buffer = io.BytesIO()
    if roll < 0.15:
        np.save(buffer, array.astype(rng.choice((complex, "U8", "S4", np.float16, np.int64, bool, np.uint8))))
    elif roll < 0.25:
        structured = np.zeros(array.shape[0], dtype=[("a", "f8"), ("b", "f8", (array.shape[1] - 1,))])
        np.save(buffer, structured)
    elif roll < 0.35:
        np.save(buffer, array.reshape(-1) if rng.random() < 0.5 else array[:, :, None])
    elif roll < 0.5:
        out = array.copy()
        out[rng.randrange(out.shape[0]), rng.randrange(out.shape[1])] = rng.choice(
            (np.nan, np.inf, 1e308, -1e308, 1e200, 5e-324))
        np.save(buffer, out)
    elif roll < 0.6:
        np.savez(buffer, a=array)  # an .npz renamed .npy
    elif roll < 0.75:  # a header that claims far more rows than the file holds
        np.save(buffer, array)
        raw = buffer.getvalue()
        claim = rng.choice((10**11, 10**7, 2**62))
        raw = raw.replace(f"({array.shape[0]}, ".encode(), f"({claim}, ".encode(), 1)
        return raw
    else:
        np.save(buffer, array)
        return mutate_bytes(buffer.getvalue(), rng)
    return buffer.getvalue()


# -- MJCF sizes ---------------------------------------------------------------------------

#: Attributes from which MuJoCo sizes its arrays, and values that ask for too much.
_MJCF_SIZES = (("body", "user"), ("joint", "user"), ("geom", "user"), ("site", "user"), ("general", "actdim"),
               ("size", "nuser_body"), ("size", "nuser_jnt"), ("size", "nuserdata"), ("size", "nkey"),
               ("size", "memory"), ("size", "njmax"), ("numeric", "size"), ("replicate", "count"))
_HUGE_SIZES = ("100000000", "1e8", "2147483647", "-1", "65", "999999999999", "1G", "100T", "nan")


def mutate_mjcf_sizes(data: bytes, rng: random.Random) -> bytes:
    """Ask MuJoCo for huge arrays: long ``user`` data, ``actdim``, ``<size>`` fields, custom
    numerics, replicate counts (each where the document has such an element, or added)."""
    parser = etree.XMLParser(resolve_entities=False, no_network=True, huge_tree=True)
    root = etree.fromstring(data, parser)
    for _ in range(rng.choice((1, 2, 3))):
        tag, attribute = rng.choice(_MJCF_SIZES)
        value = " ".join(["1"] * rng.choice((1000, 50_000, 200_000))) if attribute == "user" \
            else rng.choice(_HUGE_SIZES)
        found = list(root.iter(tag))
        if found:
            _set_attribute(rng.choice(found), attribute, value)
            continue
        parent = root
        if tag == "numeric":
            parent = etree.SubElement(root, "custom")
        elif tag == "general":
            parent = etree.SubElement(root, "actuator")
            joint = next(iter(root.iter("joint")), None)
            element = etree.SubElement(parent, "general", joint=joint.get("name", "j") if joint is not None else "j")
            _set_attribute(element, attribute, value)
            continue
        elif tag == "replicate":
            world = next(iter(root.iter("worldbody")), root)
            element = etree.SubElement(world, "replicate", euler="0 0 1")
            etree.SubElement(element, "body", name="copy")
            _set_attribute(element, attribute, value)
            continue
        element = etree.SubElement(parent, tag, name="sized") if tag == "numeric" else etree.SubElement(parent, tag)
        _set_attribute(element, attribute, value)
    return etree.tostring(root, encoding="utf-8")
