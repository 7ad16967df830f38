"""How far apart the two sites of an MJCF loop may be from the rounding of the file's numbers.

A program that writes MJCF (a CAD exporter, a URDF converter) rounds every number it
writes. A loop closed by two sites then closes only to the rounding of the numbers that
place the sites: the sites' own ``pos``, and the ``pos`` and orientation of every body
and ``<frame>`` between each site and the two sites' common ancestor (Toddlerbot's neck
closes to 36 nm, its numbers written to 8 decimals). That bound is taken from the text:

- the loop's numbers are taken as written to the finest decimal place any of them has,
  ``d`` (``0.0169411`` among ``0.00723736`` is ``0.01694110``: a writer drops trailing
  zeros), so each may be off by half a unit there, ``δ = 0.5·10⁻ᵈ``;
- a rounded number is a program's, so at least one number at that finest place has
  :data:`MACHINE_DIGITS` significant digits; numbers written shorter (``2.2``, ``0.25``)
  are a person's design values, taken as exact: no allowance;
- each placement moves the loop point by at most ``√3·δ`` through its ``pos`` and by its
  orientation's rounding ``δθ`` times the distance to the point, bounded by the lengths
  of the ``pos`` below it (the triangle inequality); the sum over both sides is the
  largest gap rounding can make [m], and the sum of the ``δθ`` the largest angle [rad].

Numbers that MuJoCo takes from ``<default>`` classes are not on the elements and count as
exact (the bound is then smaller, never larger). A site that is not found by its name
exactly once, or a path through elements other than ``body`` and ``frame`` (a
``<replicate>``), gives no allowance.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from decimal import Decimal, InvalidOperation

import numpy as np
from lxml import etree

__all__ = ["MACHINE_DIGITS", "Rounding", "site_loop_rounding"]

#: Fewest significant digits of a number a program rounded (printf's ``%g`` writes 6).
MACHINE_DIGITS = 6
_PLACEMENTS = ("site", "body", "frame")
_ORIENTATIONS = ("quat", "axisangle", "euler", "xyaxes", "zaxis")


@dataclass(frozen=True)
class Rounding:
    """The gap a loop's two sites may have from the rounding of the numbers that place them.

    Attributes:
        decimals: Finest decimal place of the loop's numbers as written.
        placements: Sites, bodies and frames whose numbers place the two sites.
        machine: Whether a number at that place has :data:`MACHINE_DIGITS` significant
            digits (a program rounded the numbers); else no allowance.
        distance: Largest distance between the two sites rounding can make [m].
        angle: Largest angle between the two site frames rounding can make [rad].
        size: Sum of the lengths of the placements' ``pos`` (the loop's size) [m].
    """

    decimals: int
    placements: int
    machine: bool
    distance: float
    angle: float
    size: float


def _digits(token: str) -> tuple[int, int]:
    """(decimal places, significant digits) of a number as written (``7.15e-05``: 7, 3)."""
    try:
        parts = Decimal(token).as_tuple()
    except InvalidOperation:
        return 0, 0
    if not isinstance(parts.exponent, int):
        return 0, 0
    significant = len(parts.digits) if any(parts.digits) else 0
    return max(-parts.exponent, 0), significant


def _values(element: etree._Element, attribute: str) -> tuple[list[float], list[str]]:
    text = element.get(attribute)
    if text is None:
        return [], []
    tokens = text.split()
    return [float(t) for t in tokens], tokens


def _turn(element: etree._Element, delta: float, degrees: bool) -> float:
    """Largest rotation [rad] the rounding ``delta`` of the element's orientation numbers makes."""
    angle_unit = math.pi / 180 if degrees else 1.0
    for attribute in _ORIENTATIONS:
        values, _ = _values(element, attribute)
        if not values:
            continue
        v = np.asarray(values, dtype=float)
        if attribute == "quat":  # a unit quaternion off by |δq| turns by at most 2|δq|/|q|
            return 4 * delta / float(np.linalg.norm(v))
        if attribute == "euler":
            return 3 * delta * angle_unit
        if attribute == "axisangle":  # the angle, and the axis tilted by √3δ/|n|
            return delta * angle_unit + 2 * math.sqrt(3) * delta / float(np.linalg.norm(v[:3]))
        if attribute == "zaxis":
            return 2 * math.sqrt(3) * delta / float(np.linalg.norm(v))
        x, y = v[:3], v[3:6]  # xyaxes: x's tilt, and y's tilt once made orthogonal to x
        x_unit = x / float(np.linalg.norm(x))
        y_normal = float(np.linalg.norm(y - (y @ x_unit) * x_unit))
        return 2 * math.sqrt(3) * delta * (1 / float(np.linalg.norm(x)) + 1 / y_normal)
    return 0.0


def _chain(site: etree._Element) -> list[etree._Element]:
    chain = [site]
    parent = site.getparent()
    while parent is not None:
        chain.append(parent)
        parent = parent.getparent()
    return chain


def _find_site(document: etree._Element, name: str) -> etree._Element | None:
    found = [e for e in document.iter("site") if e.get("name") == name]
    return found[0] if len(found) == 1 else None


def site_loop_rounding(document: etree._Element, first: str, second: str) -> Rounding | None:
    """The gap rounding can make between two sites of an (include-expanded) MJCF document.

    Args:
        document: The ``<mujoco>`` element, includes expanded.
        first: Name of the first site.
        second: Name of the second site.

    Returns:
        The bound, or ``None`` when the sites' placements cannot be read from the text
        (a site not found exactly once, a path through a ``<replicate>``).
    """
    sites = [_find_site(document, first), _find_site(document, second)]
    if sites[0] is None or sites[1] is None:
        return None
    chains = [_chain(sites[0]), _chain(sites[1])]
    shared = {id(e) for e in chains[1]}
    ancestor = next((e for e in chains[0] if id(e) in shared), None)
    if ancestor is None:
        return None
    sides = [chain[:next(i for i, e in enumerate(chain) if e is ancestor)] for chain in chains]
    if any(e.tag not in _PLACEMENTS for side in sides for e in side):
        return None
    decimals, machine_at = 0, set()
    for element in (e for side in sides for e in side):
        for attribute in ("pos", *_ORIENTATIONS):
            for token in _values(element, attribute)[1]:
                places, significant = _digits(token)
                decimals = max(decimals, places)
                if significant >= MACHINE_DIGITS:
                    machine_at.add(places)
    compilers = document.findall("compiler")
    degrees = (compilers[-1].get("angle") if compilers else None) != "radian"
    delta = 0.5 * 10.0 ** -decimals
    distance = angle = size = 0.0
    for side in sides:
        lever = 0.0  # the lengths of the pos below the element: its distance to the site, at most
        for element in side:
            turn = 0.0 if element is side[0] else _turn(element, delta, degrees)
            position, _ = _values(element, "pos")
            distance += turn * lever + (math.sqrt(3) * delta if position else 0.0)
            angle += _turn(element, delta, degrees)
            length = float(np.linalg.norm(position)) if position else 0.0
            lever += length
            size += length
    machine = decimals in machine_at
    if not machine:
        distance = angle = 0.0
    return Rounding(decimals, sum(len(s) for s in sides), machine, distance, angle, size)
