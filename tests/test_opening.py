"""The sentence a report opens with: derived from the counts and from what the self-stress states ask of
their joints (never a sentence per model), for each state of constraint."""

from __future__ import annotations

import math
from dataclasses import replace

import pytest

from mechscrew import analyse, load
from mechscrew.analysis.check import Analysis
from mechscrew.davies.result import Redundancy
from mechscrew.davies.screws import ScrewAxis
from mechscrew.report import check as report
from mechscrew.report.opening import counts_phrase, opening, requirements


@pytest.fixture(scope="module")
def four_bar() -> Analysis:
    return analyse(load("four_bar"))


def _couple(joint: str, joints: tuple[str, ...], about: tuple[float, float, float]) -> Redundancy:
    return Redundancy(joint, joints, "couple", ScrewAxis(about, None, math.inf), "", 0)


def _force(joint: str, joints: tuple[str, ...], along: tuple[float, float, float]) -> Redundancy:
    return Redundancy(joint, joints, "force", ScrewAxis(along, (0.0, 0.0, 0.0), 0.0), "", 0)


def test_over_constrained_four_bar_names_its_pins_and_what_they_must_do(four_bar: Analysis) -> None:
    """Couples about x and y and a force along z on the four pins: parallel to z, level along z."""
    assert opening(four_bar) == ("four_bar: 1 independent motion and 3 redundant constraints: D, O, A and B must be "
                                 "parallel to z and agree in position along z, or the mechanism binds "
                                 "(over-constrained).")
    # The report opens with it; the dissertation's verdict follows.
    lines = report.to_text(four_bar).splitlines()
    assert lines[0] == opening(four_bar)
    assert lines[1] == "In Davies' terms: 1 mobility, 3 redundant constraints: over-constrained (RedCD)"
    assert report.to_markdown(four_bar).splitlines()[0] == f"**{opening(four_bar)}**"


def test_the_words_follow_the_states_not_the_model(four_bar: Analysis) -> None:
    """The same four-bar with its states turned (couples about x and z, forces along x and z) asks for pins
    parallel to y, in line along y; a single couple is an angle, three couples the whole orientation."""
    pins = ("D", "O", "A", "B")
    turned = (_couple("B", pins, (1.0, 0.0, 0.0)), _couple("B", pins, (0.0, 0.0, -1.0)),
              _force("B", pins, (1.0, 0.0, 0.0)), _force("B", pins, (0.0, 0.0, 1.0)))
    asks, contacts = requirements(replace(four_bar.local, redundancies=turned))
    assert asks == "D, O, A and B must be parallel to y and be in line along y" and not contacts
    one = (_couple("B", pins[:2], (0.0, -0.6, 0.8)),)
    assert requirements(replace(four_bar.local, redundancies=one))[0] == \
        "D and O must hold their angle about (0, 0.6, -0.8)"
    three = tuple(_couple("B", pins, d) for d in ((1.0, 0, 0), (0, 1.0, 0), (0, 0, 1.0)))
    assert requirements(replace(four_bar.local, redundancies=three))[0] == \
        "D, O, A and B must hold their relative orientation"


def test_groups_asked_alike_are_said_once_and_many_groups_are_counted(four_bar: Analysis) -> None:
    legs = [(f"A{k}", f"B{k}") for k in range(4)]
    alike = tuple(_force(j[0], j, (0.0, 0.0, 1.0)) for j in legs[:2])
    assert requirements(replace(four_bar.local, redundancies=alike))[0] == \
        "A0 and B0 (and likewise A1 and B1) must agree in position along z"
    different = tuple(_force(j[0], j, d) for j, d in zip(legs, ((1.0, 0, 0), (0, 1.0, 0), (0, 0, 1.0), (0.6, 0.8, 0)),
                                                         strict=True))
    asks = requirements(replace(four_bar.local, redundancies=different))[0]
    assert asks.endswith("; 2 more groups of joints must match too") and asks.count("must") == 3


def test_contacts_share_a_load_the_model_cannot_determine(four_bar: Analysis) -> None:
    state = Redundancy("FL", ("FL", "HR"), "force", ScrewAxis((0.0, 0.0, 1.0), (0.0, 0.0, 0.0), 0.0),
                       "contact FL normal force ↔ contact HR normal force + moment", 0)
    counts = replace(four_bar.local.counts, redundant_constraints=1)
    on_feet = replace(four_bar, local=replace(four_bar.local, redundancies=(state,), counts=counts))
    asks, contacts = requirements(on_feet.local)
    assert contacts and asks == "the load shared by contacts FL and HR is not determined by the model " \
                                "(statically indeterminate)"
    assert opening(on_feet).endswith("(statically indeterminate), or a contact lifts (over-constrained).")


def test_exactly_constrained_idle_and_structure() -> None:
    slider = analyse(load("slider_crank_rsrc"))
    assert opening(slider) == ("slider_crank_rsrc: 1 independent motion and no redundant constraint: it assembles and "
                               "moves without forcing, whatever the manufacturing errors (exactly constrained).")
    rssr = analyse(load("rssr"))
    assert opening(rssr).startswith("rssr: 1 independent motion (and 1 idle spin) and no redundant constraint: ")
    assert opening(rssr).endswith("; coupler turns alone about its own axis, moving nothing else "
                                  "(idle, under-constrained there).")
    kelvin = analyse(load("kelvin_lumped"))
    assert opening(kelvin) == ("kelvin_lumped: no motion and no redundant constraint: a rigid structure that "
                               "assembles without stress, whatever the manufacturing errors (exactly constrained).")
    table = analyse(load("table_friction_feet"))
    assert opening(table).startswith("table_friction_feet: no motion and 6 redundant constraints: ")
    assert opening(table).endswith(", or it can only be assembled by force (over-constrained structure).")


def test_an_open_chain_and_a_singular_pose(four_bar: Analysis) -> None:
    tree = replace(four_bar.local.counts, loops=0, redundant_constraints=0, mobility=6, net_freedom=6)
    assert counts_phrase(tree) == "6 independent motions and no redundant constraint"
    arm = replace(four_bar, local=replace(four_bar.local, counts=tree, redundancies=()))
    assert opening(arm) == ("four_bar: 6 independent motions and no redundant constraint: an open chain, "
                            "nothing to align.")
    flat = analyse(load("parallelogram_flat"))
    assert flat.singular
    assert opening(flat).endswith("; at this singular pose only: nearby, 1 independent motion and 3 redundant "
                                  "constraints.")


def test_actuation_clauses(four_bar: Analysis) -> None:
    both = analyse(load("four_bar"), actuated=("O", "D"))
    assert opening(both).endswith("; 1 of the 2 actuators only loads the mechanism internally "
                                  "(redundantly actuated).")
    assert opening(analyse(load("four_bar"), actuated=("O",))) == opening(four_bar)  # determinate: nothing added
