"""Reports of an assembly assessment (``mechscrew assemble``): text, JSON (``mechscrew.assemble/1``), plot."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from mechscrew.analysis.assemble import Assembly, Misfits, Spread
from mechscrew.analysis.assemble.first_order import norm_draws
from mechscrew.io.text import join_lines
from mechscrew.report.figure import picture_target, pyplot, save

__all__ = ["ANGLE_UNITS", "LENGTH_UNITS", "PRECISION", "SCHEMA", "ZERO", "angle_text", "is_zero", "length_text", "plot",
           "to_dict", "to_json", "to_text", "unit", "zero_floor"]

SCHEMA = "mechscrew.assemble/1"
#: A misfit below this fraction of the tolerance (length + angle × L) is zero [-] ...
ZERO = 1e-8
#: ... and so is one below this fraction of the characteristic length: the solver's precision [-].
PRECISION = 1e-11
#: Tolerances listed in the text, most important first.
_SHOWN = 6


def zero_floor(result: Assembly) -> float:
    """The translation misfit that counts as zero [m] (a rotation: this / L [rad])."""
    angle, length = result.tolerance
    return max(ZERO * (length + angle * result.length), PRECISION * result.length)


def is_zero(result: Assembly) -> bool:
    """Whether every build's misfit is zero within the solver's precision."""
    floor = zero_floor(result)
    return bool(result.misfit.length_m.max is not None and result.misfit.length_m.max <= floor
                and result.misfit.angle_rad.max is not None and result.misfit.angle_rad.max * result.length <= floor)


#: Units of a length and of an angle, largest first: (name, size [m or rad]).
LENGTH_UNITS = (("m", 1.0), ("mm", 1e-3), ("µm", 1e-6), ("nm", 1e-9))
ANGLE_UNITS = (("rad", 1.0), ("mrad", 1e-3), ("µrad", 1e-6), ("nrad", 1e-9))


def unit(top: float, units: tuple[tuple[str, float], ...]) -> tuple[float, str]:
    """(size, name) of the largest of ``units`` not above ``top`` (the smallest when all are)."""
    return next(((size, name) for name, size in units if top >= size), (units[-1][1], units[-1][0]))


def _text(value: float, floor: float, units: tuple[tuple[str, float], ...]) -> str:
    if value <= floor or value == 0.0:
        return "0"
    for name, size in units:
        if value >= size:
            return f"{value / size:.3g} {name}"
    return f"{value:.3g} {units[0][0]}"


def length_text(value: float, floor: float = 0.0) -> str:
    """``58 µm``, ``1.2 mm``, ``0`` (below ``floor``) [m]."""
    return _text(value, floor, LENGTH_UNITS)


def angle_text(value: float, floor: float = 0.0) -> str:
    """``1.1 mrad``, ``35 µrad``, ``0`` (below ``floor``) [rad]."""
    return _text(value, floor, ANGLE_UNITS)


def _number(value: float | None) -> float | None:
    return None if value is None or math.isnan(value) else float(value)


def _spread(s: Spread) -> dict[str, float | None]:
    return {"rms": _number(s.rms), "p50": _number(s.p50), "p95": _number(s.p95), "max": _number(s.max)}


def _misfits(m: Misfits) -> dict[str, Any]:
    return {"length_m": _spread(m.length_m), "angle_rad": _spread(m.angle_rad)}


def _axis(axis: Any) -> dict[str, Any]:
    pitch = float(axis.pitch)
    return {"direction": list(axis.direction), "point": None if axis.point is None else list(axis.point),
            "pitch": None if math.isinf(pitch) else pitch}


def to_dict(result: Assembly, with_file: str | None = None) -> dict[str, Any]:
    """The assessment as plain data, following the ``mechscrew.assemble/1`` contract."""
    angle, length = result.tolerance
    out: dict[str, Any] = {
        "schema": SCHEMA, "model": result.model, "source": result.source, "samples": result.samples,
        "seed": result.seed, "tolerance": {"angle_rad": angle, "length_m": length},
        "characteristic_length_m": result.length, "redundant_constraints": result.redundant_constraints,
        "reached": result.reached, "zero": is_zero(result),
        "misfit": _misfits(result.misfit), "first_order": _misfits(result.first_order),
        "loops": [{"loop": lp.loop, **_misfits(lp.misfit), "direction": list(lp.direction)} for lp in result.loops],
        "per_redundancy": [{"joint": r.joint, "joints": list(r.joints), "kind": r.kind, "axis": _axis(r.axis),
                            "share": r.share, "p95": {"length_m": r.p95_length_m, "angle_rad": r.p95_angle_rad}}
                           for r in result.per_redundancy],
        "sensitivity": [{"joint": s.joint, "feature": s.feature, "body": s.body, "kind": s.kind, "share": s.share}
                        for s in result.sensitivity],
        "clearance": None if result.clearance is None else {"length_m": result.clearance[0],
                                                            "angle_rad": result.clearance[1]},
        "assembled_fraction": result.assembled_fraction,
        "with": None,
    }
    if result.compared is not None:
        inner = to_dict(result.compared)
        inner.pop("schema")
        inner.pop("with")
        inner["file"] = with_file if with_file is not None else result.compared.source
        out["with"] = inner
    return out


def to_json(result: Assembly, with_file: str | None = None) -> str:
    """The assessment as JSON text."""
    return json.dumps(to_dict(result, with_file), indent=2, allow_nan=False)


def _p95(result: Assembly) -> str:
    floor = zero_floor(result)
    if is_zero(result):
        return "0"
    return (f"{length_text(result.misfit.length_m.p95, floor)} and "
            f"{angle_text(result.misfit.angle_rad.p95, floor / result.length)}")


def _verdict(result: Assembly) -> str:
    angle, length = result.tolerance
    tol = f"{angle:.3g} rad and {length:.3g} m per joint feature (standard deviations)"
    missed = result.samples - result.reached
    where = f" ({missed} of {result.samples} builds did not assemble near the pose and are left out)" if missed else ""
    if is_zero(result):
        return (f"{result.model}: assembles without force. With {tol}, every build closes exactly (misfit 0 "
                f"within the solver's precision){where}: "
                + ("the mechanism is exactly constrained." if result.redundant_constraints == 0 else
                   "its redundant constraints take no misfit from these tolerances."))
    return (f"{result.model}: does not assemble without force. With {tol}, the best assembly leaves a misfit of "
            f"{_p95(result)} (95 % of builds below){where}, which {result.redundant_constraints} redundant "
            f"constraint{'s' if result.redundant_constraints != 1 else ''} make the parts take up by deformation "
            "or clearance.")


def _table(result: Assembly) -> list[str]:
    floor = zero_floor(result)
    rows = [f"  {'misfit':<12} {'rms':>10} {'p50':>10} {'p95':>10} {'max':>10}   first order: "
            f"{'rms':>10} {'p50':>10} {'p95':>10}"]
    for label, sampled, predicted, text, own in (
            ("translation", result.misfit.length_m, result.first_order.length_m, length_text, floor),
            ("rotation", result.misfit.angle_rad, result.first_order.angle_rad, angle_text, floor / result.length)):
        values = [text(v, own) for v in (sampled.rms, sampled.p50, sampled.p95, sampled.max or 0.0)]
        first = [text(v, own) for v in (predicted.rms, predicted.p50, predicted.p95)]
        rows.append(f"  {label:<12} {values[0]:>10} {values[1]:>10} {values[2]:>10} {values[3]:>10}   "
                    f"{'':13}{first[0]:>10} {first[1]:>10} {first[2]:>10}")
    return rows


def to_text(result: Assembly, with_file: str | None = None) -> str:
    """The verdict first, then the misfit beside its first-order prediction, where it goes, which
    tolerances matter, the clearance and the comparison."""
    lines = [_verdict(result), "", f"  {result.samples:,} builds (seed {result.seed}); misfit at each loop joint, "
             "root-sum-square over the loops", *_table(result)]
    floor = zero_floor(result)
    if not is_zero(result):
        if len(result.loops) > 1:
            lines += ["", "  Per loop joint (p95):"]
            lines += [f"    {lp.loop}: {length_text(lp.misfit.length_m.p95, floor)}, "
                      f"{angle_text(lp.misfit.angle_rad.p95, floor / result.length)}" for lp in result.loops]
        taken = [r for r in result.per_redundancy if r.share >= 0.005]
        if taken:
            lines += ["", "  Where it goes (share of the misfit per self-stress state):"]
            for r in taken:
                where = f" through ({_vector(r.axis.point)})" if r.kind != "couple" and r.axis.point is not None else ""
                lines.append(f"    {100 * r.share:5.1f} %  {r.kind} {'about' if r.kind == 'couple' else 'along'} "
                             f"({_vector(r.axis.direction)}){where} at {r.joint}, "
                             f"carried by {', '.join(r.joints)} (p95 {length_text(r.p95_length_m, floor)}, "
                             f"{angle_text(r.p95_angle_rad, floor / result.length)})")
        shown = [s for s in result.sensitivity if s.share >= 0.005][:_SHOWN]
        if shown:
            lines += ["", "  Which tolerances matter (share of the misfit variance, first order):"]
            lines += [f"    {100 * s.share:5.1f} %  {s.joint} {s.kind} ({s.feature} feature, on {s.body})"
                      for s in shown]
    if result.clearance is not None and result.assembled_fraction is not None:
        lines += ["", f"  With a joint clearance of {length_text(result.clearance[0])} and "
                  f"{angle_text(result.clearance[1])}, {100 * result.assembled_fraction:.1f} % of builds assemble "
                  "by hand."]
    if result.compared is not None:
        other = result.compared
        name = with_file if with_file is not None else other.source
        lines += ["", f"  Compared on the same builds with {name}:",
                  f"    {result.model}: p95 misfit {_p95(result)} (C_N {result.redundant_constraints})",
                  f"    {other.model}: p95 misfit {_p95(other)} (C_N {other.redundant_constraints})"]
        if other.clearance is not None and other.assembled_fraction is not None:
            lines.append(f"    assembled by hand: {100 * (result.assembled_fraction or 0.0):.1f} % → "
                         f"{100 * other.assembled_fraction:.1f} %")
    return join_lines(lines)


def _vector(v: Any) -> str:
    return ", ".join(f"{float(x):.3g}" for x in v)


def _density(weights: np.ndarray, edges: np.ndarray) -> np.ndarray:
    """The first-order density of a norm √(Σ wᵢ zᵢ²) on histogram bins (from a fixed draw of it)."""
    if weights.size == 0:
        return np.zeros(edges.size - 1)
    density, _ = np.histogram(norm_draws(weights), bins=edges, density=True)
    return density


def plot(result: Assembly, path: str | Path) -> None:
    """The misfit histograms (translation, and rotation when there is one) with the first-order
    curve, in units; with a comparison, its histogram beside.

    Raises:
        ValueError: The file suffix is not .png or .svg.
    """
    target = picture_target(path)
    plt = pyplot()

    top = result.misfit.length_m.max or 0.0
    size, label = unit(top, LENGTH_UNITS)
    panels = [("translation misfit", result.lengths, result.first_order_weights[0], size, label,
               None if result.compared is None else result.compared.lengths)]
    if result.misfit.angle_rad.max and result.misfit.angle_rad.max * result.length > zero_floor(result):
        top = result.misfit.angle_rad.max
        size, label = unit(top, ANGLE_UNITS)
        panels.append(("rotation misfit", result.angles, result.first_order_weights[1], size, label,
                       None if result.compared is None else result.compared.angles))
    fig, axes = plt.subplots(1, len(panels), figsize=(5.2 * len(panels), 3.8), squeeze=False)
    for ax, (title, values, weights, size, label, other) in zip(axes[0], panels, strict=True):
        shown = values[np.isfinite(values)] / size
        top = float(max(shown.max(initial=0.0), 1e-300))
        edges = np.linspace(0.0, top * 1.02 if top > 0 else 1.0, 41)
        ax.hist(shown, bins=edges, density=True, color="#9ecae1", edgecolor="#4292c6",
                label=f"{result.model} ({shown.size:,} builds)")
        centres = 0.5 * (edges[1:] + edges[:-1])
        ax.plot(centres, _density(np.asarray(weights) / size**2, edges), color="#d94801", lw=1.6, label="first order")
        if other is not None:
            kept = other[np.isfinite(other)] / size
            ax.axvline(float(np.percentile(kept, 95)) if kept.size else 0.0, color="#238b45", lw=2.0,
                       label=f"{result.compared.model if result.compared else ''}: p95")
        ax.set_xlabel(f"{title} [{label}]")
        ax.set_ylabel(f"density [1/{label}]")
        ax.legend(fontsize=8)
    angle, length = result.tolerance
    fig.suptitle(f"{result.model}: misfit of the best assembly, tolerance {angle:.3g} rad, {length:.3g} m "
                 "per feature", fontsize=10)
    fig.tight_layout()
    save(fig, target)
