"""Broken and extreme input (issue 11, and every failure the fuzzer found): one line, exit 2.

Each case runs the command line in-process and checks, at the file-descriptor level
(``capfd``: C libraries write there, not to ``sys.stdout``), that nothing reached stdout,
that stderr is exactly one ``mechscrew: error:`` line naming the file and the element,
and that no traceback or native message leaked.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
import pytest

from mechscrew.cli.main import main
from mechscrew.io import validate

from .conftest import MODELS, ROOT

FOUR_BAR = (MODELS / "four_bar.urdf").read_text()
SDF = (MODELS / "dialects" / "four_bar.sdf").read_text()
MJCF = (MODELS / "dialects" / "four_bar_connect.xml").read_text()
TABLE = ROOT / "tests" / "data" / "table.urdf"
O_JOINT_END = '<axis xyz="0 0 1.0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>\n  <joint name="D"'
COUPLING = ('<coupling name="gear"><predecessor link="crank"/><successor link="rocker"/>'
            '<ratio value="{}"/></coupling></robot>')


def _one_line_error(capfd: pytest.CaptureFixture[str], *needles: str) -> str:
    captured = capfd.readouterr()
    assert captured.out == "", captured.out[:500]
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1, captured.err[:2000]
    assert lines[0].startswith("mechscrew: error: "), lines[0]
    for needle in needles:
        assert needle in lines[0], lines[0]
    return lines[0]


def _check(tmp_path: Path, text: str, name: str = "bad.urdf", *extra: str) -> tuple[int, str]:
    path = tmp_path / name
    path.write_text(text)
    return main(["check", str(path), *extra]), str(path)


# -- URDF ---------------------------------------------------------------------------------------

URDF_CASES = {
    "mass_not_a_number": (FOUR_BAR.replace('<mass value="1"/>', '<mass value="abc"/>', 1), ("<mass>", "'abc'")),
    "origin_1e155": (FOUR_BAR.replace('<origin xyz="4.0 0 0"', '<origin xyz="1e155 0 0"'),
                     ("<origin>", "1e155", "not a physical value")),
    "origin_1e201": (FOUR_BAR.replace('<origin xyz="4.0 0 0"', '<origin xyz="1e201 0 0"'), ("1e201",)),
    "origin_overflow": (FOUR_BAR.replace('<origin xyz="4.0 0 0"', '<origin xyz="1e400 0 0"'), ("NaN or inf",)),
    "revolute_without_limit": (FOUR_BAR.replace(O_JOINT_END, '<axis xyz="0 0 1.0"/></joint>\n  <joint name="D"'),
                               ('<joint name="O">', "has no <limit>")),
    "robot_without_name": (FOUR_BAR.replace('<robot name="four_bar"', "<robot"), ("<robot>", "has no name")),
    "coupling_ratio_1e308": (FOUR_BAR.replace("</robot>", COUPLING.format("1e308")), ('<coupling name="gear">',)),
    "mimic_multiplier_1e308": (FOUR_BAR.replace(O_JOINT_END, O_JOINT_END.replace(
        "</joint>", '<mimic joint="D" multiplier="1e308"/></joint>')), ("<mimic>", "multiplier")),
    "helical_pitch_1e308": (FOUR_BAR.replace('<loop name="B" type="revolute">',
                                             '<loop name="B" type="helical" pitch="1e308">'), ('<loop name="B">',)),
    "axis_1e308": (FOUR_BAR.replace('<axis xyz="0 0 1.0"/>', '<axis xyz="1e308 1e308 0"/>', 1), ("<axis>",)),
    "loop_named_like_a_tree_joint": (FOUR_BAR.replace('<loop name="B"', '<loop name="A"'),
                                     ('<loop name="A">', "name of a tree joint")),
    "number_with_underscore": (FOUR_BAR.replace('<origin xyz="4.0 0 0"', '<origin xyz="1_000 0 0"'),
                               ("'1_000 0 0'",)),
    "unicode_digit": (FOUR_BAR.replace('<origin xyz="4.0 0 0"', '<origin xyz="\u0664 0 0"'),
                      ("not a list of numbers",)),
    "hexadecimal_inertia": (FOUR_BAR.replace('ixx="0.01"', 'ixx="0x10"', 1), ("<inertia>", "ixx")),
    "inertial_without_mass": (FOUR_BAR.replace('<mass value="1"/>', "", 1), ("<inertial>", "has no <mass>")),
    "negative_mass": (FOUR_BAR.replace('<mass value="1"/>', '<mass value="-1"/>', 1), ("negative",)),
    "limit_without_effort": (FOUR_BAR.replace('effort="1" ', "", 1), ("<limit> has no effort",)),
    "huge_attribute": (FOUR_BAR.replace('<origin xyz="4.0 0 0"', '<origin xyz="' + "9" * 140_000 + ' 0 0"'),
                       ("characters",)),
    # urdfdom's own refusals (nothing mechscrew checks itself): its C-level stderr, captured
    "urdfdom_empty_geometry": (FOUR_BAR.replace('<link name="crank">',
                                                '<link name="crank"><collision><geometry/></collision>'),
                               ('<link name="crank">', "urdfdom refuses it")),
    "urdfdom_unknown_geometry": (FOUR_BAR.replace('<link name="crank">',
                                                  '<link name="crank"><visual><geometry><torus/></geometry></visual>'),
                                 ("torus",)),
}


@pytest.mark.parametrize("case", sorted(URDF_CASES))
def test_bad_urdf_one_line(case: str, tmp_path: Path, capfd: pytest.CaptureFixture[str]) -> None:
    text, needles = URDF_CASES[case]
    code, path = _check(tmp_path, text)
    assert code == 2
    line = _one_line_error(capfd, path, *needles)
    assert len(line) < 600


def test_a_name_with_a_newline_stays_on_one_line(tmp_path: Path, capfd: pytest.CaptureFixture[str]) -> None:
    code, _ = _check(tmp_path, FOUR_BAR.replace('<loop name="B" type="revolute"',
                                                '<loop name="B&#10;mechscrew: error: fake" type="hinge"'))
    assert code == 2
    assert "\\n" in _one_line_error(capfd)


# -- SDFormat and MJCF ------------------------------------------------------------------------

def test_sdf_thousand_chained_frames(tmp_path: Path, capfd: pytest.CaptureFixture[str]) -> None:
    chain = '<frame name="f0"><pose>0 0 0 0 0 0</pose></frame>' + "".join(
        f'<frame name="f{i}"><pose relative_to="f{i - 1}">0 0 0 0 0 0</pose></frame>' for i in range(1, 1500))
    text = SDF.replace('<frame name="B_point"><pose>', chain + '<frame name="B_point"><pose relative_to="f1499">')
    code, _ = _check(tmp_path, text, "chain.sdf")
    assert code == 0
    captured = capfd.readouterr()
    assert "mobility" in captured.out and "Traceback" not in captured.err


def test_sdf_frame_cycle(tmp_path: Path, capfd: pytest.CaptureFixture[str]) -> None:
    text = SDF.replace('<frame name="B_point"><pose>',
                       '<frame name="c1"><pose relative_to="c2"/></frame><frame name="c2"><pose relative_to="c1"/>'
                       '</frame><frame name="B_point"><pose relative_to="c1">')
    code, path = _check(tmp_path, text, "cycle.sdf")
    assert code == 2
    _one_line_error(capfd, path, "cycle")


def test_sdf_mass_not_a_number(tmp_path: Path, capfd: pytest.CaptureFixture[str]) -> None:
    text = SDF.replace('<link name="link_AB">', '<link name="link_AB"><inertial><mass>nan</mass></inertial>')
    code, path = _check(tmp_path, text, "mass.sdf")
    assert code == 2
    _one_line_error(capfd, path, "<mass>")


MJCF_CASES = {
    "pos_nan": (MJCF.replace('<body name="coupler" pos="0 1 0">', '<body name="coupler" pos="nan 0 0">'),
                ('<body name="coupler">', "NaN")),
    "pos_abc": (MJCF.replace('<body name="coupler" pos="0 1 0">', '<body name="coupler" pos="abc">'),
                ('<body name="coupler">', "'abc'")),
    "pos_1e308": (MJCF.replace('<body name="coupler" pos="0 1 0">', '<body name="coupler" pos="1e308 0 0">'),
                  ("not a physical value",)),
    "axis_zero": (MJCF.replace('axis="', 'axis="0 0 0" data-axis="', 1), ("axis", "zero length")),
    "pos_two_numbers": (MJCF.replace('<body name="coupler" pos="0 1 0">', '<body name="coupler" pos="0 1">'),
                        ("2 numbers",)),
}


@pytest.mark.parametrize("case", sorted(MJCF_CASES))
def test_bad_mjcf_one_line(case: str, tmp_path: Path, capfd: pytest.CaptureFixture[str]) -> None:
    text, needles = MJCF_CASES[case]
    code, path = _check(tmp_path, text, "bad.xml")
    assert code == 2
    _one_line_error(capfd, path, *needles)


# -- sidecar TOML ---------------------------------------------------------------------------------

SIDECARS = {
    "point_string": ('[[contact]]\nlink = "leg_FL"\npoint = "abc"\n', "point"),
    "point_table": ('[[contact]]\nlink = "leg_FL"\npoint = {a = 1}\n', "point"),
    "name_date": ('[[contact]]\nlink = "leg_FL"\nname = 1979-05-27\n', "name"),
    "point_nan": ('[[contact]]\nlink = "leg_FL"\npoint = [nan, 0, 0]\n', "point"),
    "point_inf": ('[[contact]]\nlink = "leg_FL"\npoint = [inf, 0, 0]\n', "point"),
    "point_1e200": ('[[contact]]\nlink = "leg_FL"\npoint = [1e200, 0, 0]\n', "not physical"),
    "deep_nesting": ("x = " + "[" * 5000 + "]" * 5000 + "\n", "deeply"),
    "two_thousand_contacts": ("".join(f'[[contact]]\nname = "c{i}"\nlink = "leg_FL"\ntype = "point"\n'
                                      for i in range(2000)), "at most"),
    "pitch_string": ('[[loop]]\nname = "x"\ntype = "helical"\npredecessor = "top"\nsuccessor = "leg_FL"\n'
                     'axis = [0, 0, 1]\npitch = "abc"\n', "pitch"),
    "pitch_inf": ('[[loop]]\nname = "x"\ntype = "helical"\npredecessor = "top"\nsuccessor = "leg_FL"\n'
                  'axis = [0, 0, 1]\npitch = inf\n', "pitch"),
    "contact_type_list": ('[[contact]]\nlink = "leg_FL"\ntype = [[1, 2, 3]]\n', "contact type"),
    "contact_type_table": ('[[contact]]\nlink = "leg_FL"\ntype = {a = 1}\n', "contact type"),
    "huge_string": ('[[contact]]\nlink = "' + "x" * 200_000 + '"\n', "characters"),
}


@pytest.mark.parametrize("case", sorted(SIDECARS))
def test_bad_sidecar_one_line(case: str, tmp_path: Path, capfd: pytest.CaptureFixture[str]) -> None:
    text, needle = SIDECARS[case]
    sidecar = tmp_path / "contacts.toml"
    sidecar.write_text(text)
    assert main(["check", str(TABLE), "--contacts", str(sidecar)]) == 2
    _one_line_error(capfd, str(sidecar), needle)


# -- trajectories and sweeps ---------------------------------------------------------------------

def _sweep(*args: str) -> int:
    return main(["sweep", str(MODELS / "four_bar.urdf"), *args])


@pytest.mark.parametrize(("case", "needle"), [
    ("strings", "not real numbers"), ("structured", "not real numbers"), ("complex", "not real numbers"),
    ("objects", "not real numbers"), ("npz", "not an .npy file"), ("huge_header", "at most 100000"),
    ("short_file", "shorter than its header"), ("one_dimensional", "shape"), ("value_1e308", "beyond"),
])
def test_bad_npy_one_line(case: str, needle: str, tmp_path: Path, capfd: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "trajectory.npy"
    good = np.zeros((4, 3))
    if case == "strings":
        np.save(path, good.astype("U4"))
    elif case == "structured":
        np.save(path, np.zeros(4, dtype=[("a", "f8"), ("b", "f8", (2,))]))
    elif case == "complex":
        np.save(path, good.astype(complex))
    elif case == "objects":
        np.save(path, np.array([[None] * 3] * 4, dtype=object), allow_pickle=True)
    elif case == "npz":
        with path.open("wb") as handle:
            np.savez(handle, a=good)
    elif case == "huge_header":
        header = b"{'descr': '<f8', 'fortran_order': False, 'shape': (100000000000, 3), }"
        header += b" " * (117 - len(header)) + b"\n"
        path.write_bytes(b"\x93NUMPY\x01\x00" + len(header).to_bytes(2, "little") + header + bytes(64))
    elif case == "short_file":
        header = b"{'descr': '<f8', 'fortran_order': False, 'shape': (1000, 3), }"
        header += b" " * (117 - len(header)) + b"\n"
        path.write_bytes(b"\x93NUMPY\x01\x00" + len(header).to_bytes(2, "little") + header + bytes(64))
    elif case == "one_dimensional":
        np.save(path, np.zeros(12))
    else:
        bad = good.copy()
        bad[2, 1] = 1e308
        np.save(path, bad)
    start = time.perf_counter()
    assert _sweep("--trajectory", str(path)) == 2
    assert time.perf_counter() - start < 10
    _one_line_error(capfd, str(path), needle)


@pytest.mark.parametrize(("text", "needle"), [
    ("O\n0\n" + "1" * 200_000 + "\n", "field limit"),
    ("O\n0\n1e308\n", "1e308"),
    ("O\n0\nnan\n", "nan"),
    ("O\n0\x00\n1\n", "not a number"),
])
def test_bad_csv_one_line(text: str, needle: str, tmp_path: Path, capfd: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "trajectory.csv"
    path.write_text(text)
    assert _sweep("--trajectory", str(path)) == 2
    _one_line_error(capfd, str(path), needle)


def test_csv_row_limit(tmp_path: Path, capfd: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(validate, "MAX_SAMPLES", 50)
    path = tmp_path / "trajectory.csv"
    path.write_text("O\n" + "0.1\n" * 60)
    assert _sweep("--trajectory", str(path)) == 2
    _one_line_error(capfd, str(path), "more than 50 samples")


@pytest.mark.parametrize(("drive", "needle"), [
    ("O=0:1e308:5", "within"), ("O=0:1:1000000000", "at most"), ("O=nan:1:5", "finite"),
])
def test_bad_drive_one_line(drive: str, needle: str, capfd: pytest.CaptureFixture[str]) -> None:
    assert _sweep("--drive", drive) == 2
    _one_line_error(capfd, needle)


@pytest.mark.parametrize("tol", ["1e-30", "5e-324"])
def test_tiny_tolerance_ends(tol: str, capfd: pytest.CaptureFixture[str]) -> None:
    start = time.perf_counter()
    assert main(["sweep", str(MODELS / "parallelogram.urdf"), "--drive", "O=0:6.283:20", "--tol", tol]) == 0
    assert time.perf_counter() - start < 60
    assert "2 transitions" in capfd.readouterr().out


def test_location_tolerance_is_never_below_float_spacing() -> None:
    assert validate.location_tol(1e-300, 1.0) >= np.spacing(2.0)
    assert validate.location_tol(1e-7, float("inf")) > 0
    assert validate.location_tol(1e-7, 0.0) > 0
    assert validate.location_tol(1e300, 1.0) == 1.0
    assert validate.location_tol(1e-7, 1e-3, np.array([1e5])) >= 4 * np.spacing(1e5) / 1e-3


def test_configurations_beyond_the_bound_refused() -> None:
    import urdf_ext
    from mechscrew import sweep
    from mechscrew.exceptions import TrajectoryError

    model = urdf_ext.load(MODELS / "four_bar.urdf")
    qs = np.zeros((3, model.tree.nq))
    qs[1, 0] = 1e308
    with pytest.raises(TrajectoryError, match="sample 2"):
        sweep(model, qs, close=False)


# -- output files -------------------------------------------------------------------------------

def test_write_onto_an_existing_file(tmp_path: Path, capfd: pytest.CaptureFixture[str]) -> None:
    target = tmp_path / "file.txt"
    target.write_text("keep me")
    assert main(["suggest", str(MODELS / "shaft_3r.urdf"), "--write", str(target)]) == 2
    _one_line_error(capfd, str(target))
    assert target.read_text() == "keep me"


def test_write_into_proc(capfd: pytest.CaptureFixture[str]) -> None:
    assert main(["suggest", str(MODELS / "shaft_3r.urdf"), "--write", "/proc/mechscrew-test"]) == 2
    _one_line_error(capfd, "/proc/mechscrew-test")


def test_plot_into_proc(capfd: pytest.CaptureFixture[str]) -> None:
    assert _sweep("--drive", "O=0:0.5:3", "--plot", "/proc/mechscrew-test.svg") == 2
    _one_line_error(capfd, "--plot")


def test_plot_into_a_missing_folder_refused_before_the_sweep(tmp_path: Path, capfd: pytest.CaptureFixture[str]
                                                             ) -> None:
    assert _sweep("--drive", "O=0:0.5:3", "--plot", str(tmp_path / "no" / "such" / "plot.svg")) == 2
    _one_line_error(capfd, "--plot")


# -- command line and other findings of the fuzzer ---------------------------------------------

@pytest.mark.parametrize("argv", [
    ["check", str(MODELS / "four_bar.urdf"), "--lambda", "4"],
    ["sweep", str(MODELS / "four_bar.urdf"), "--drive", "O=0:1:5", "--tol", "abc"],
    ["check", str(MODELS / "four_bar.urdf"), "--no-such-option"],
    ["frobnicate"],
])
def test_argument_errors_are_one_line(argv: list[str], capfd: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exit_info:
        main(argv)
    assert exit_info.value.code == 2
    _one_line_error(capfd, "--help")


@pytest.mark.parametrize("value", ["1e308", "1e7"])
def test_configuration_beyond_the_bound(value: str, capfd: pytest.CaptureFixture[str]) -> None:
    assert main(["check", str(MODELS / "four_bar.urdf"), "--q", f"O={value}"]) == 2
    _one_line_error(capfd, "--q")


def test_export_to_pinocchio_of_unaligned_rows_is_one_line(capfd: pytest.CaptureFixture[str]) -> None:
    assert main(["export", str(MODELS / "kelvin_lumped.urdf"), "--to", "pinocchio"]) == 2
    _one_line_error(capfd, "vee", "--to mjcf")


def test_suggest_on_a_rigid_body_without_joints(tmp_path: Path, capfd: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "rigid.urdf"
    path.write_text(TABLE.read_text())
    assert main(["suggest", str(path), "--max-changes", "1", "--limit", "1"]) == 0
    assert "no redundant constraint" in capfd.readouterr().out


def test_one_freedom_model_whose_loop_needs_closing(tmp_path: Path, capfd: pytest.CaptureFixture[str]) -> None:
    # Pinocchio returns a (6,) Jacobian when nv = 1; closure used it as a row.
    text = (MODELS / "shaft_2r.urdf").read_text().replace('<axis xyz="1.0 0 0"/></loop>',
                                                           '<axis xyz="1.0 0 1"/></loop>')
    path = tmp_path / "skew.urdf"
    path.write_text(text)
    assert main(["check", str(path), "--no-expect"]) == 0  # the skewed copy no longer meets shaft_2r's counts
    assert main(["suggest", str(path), "--max-changes", "1", "--limit", "1"]) == 0
    captured = capfd.readouterr()
    assert "Traceback" not in captured.err and "mechscrew: error" not in captured.err


def test_several_worldbody_sections_are_merged_and_bounded(tmp_path: Path, capfd: pytest.CaptureFixture[str]) -> None:
    # MuJoCo merges <worldbody> sections (a Menagerie scene.xml adds one); 300 copies of the same
    # section repeat its body names, which MuJoCo refuses in one line, quickly (the fuzzer once
    # found Pinocchio's parser running out of memory on them).
    body = MJCF[MJCF.index("<worldbody>"):MJCF.index("</worldbody>") + len("</worldbody>")]
    start = time.perf_counter()
    code, path = _check(tmp_path, MJCF.replace(body, body * 300), "many.xml")
    assert code == 2 and time.perf_counter() - start < 10
    _one_line_error(capfd, path, '<body name="crank">', "MuJoCo cannot compile the model: repeated name 'crank'")
    pendulum = body[body.index('<body name="pendulum"'):body.index("</worldbody>")]
    copies = "".join(f"<worldbody>{pendulum.replace('pendulum', f'p{k}')}</worldbody>" for k in range(50))
    code, path = _check(tmp_path, MJCF.replace(body, body + copies), "merged.xml", "--no-expect",
                        "--format", "json")
    assert code == 0
    out = capfd.readouterr().out
    assert f'"links": {5 + 50}' in out  # the ground, crank, coupler, rocker, pendulum and its copies
    assert f'"gross_freedom": {3 + 6 * 51 + 2 * 3}' in out  # 3 hinges, 51 free joints, 2 connects


@pytest.mark.parametrize("kind", ["fifo", "directory"])
def test_trajectory_and_sidecar_that_are_not_regular_files(kind: str, tmp_path: Path,
                                                          capfd: pytest.CaptureFixture[str]) -> None:
    import os

    for name, argv in (("trajectory.csv", ["sweep", str(MODELS / "four_bar.urdf"), "--trajectory"]),
                       ("contacts.toml", ["check", str(TABLE), "--contacts"])):
        target = tmp_path / name
        if kind == "fifo":
            os.mkfifo(target)
        else:
            target.mkdir()
        start = time.perf_counter()
        assert main([*argv, str(target)]) == 2
        assert time.perf_counter() - start < 10
        _one_line_error(capfd, str(target), "regular file")


def test_npy_header_that_breaks_numpys_tokenizer(tmp_path: Path, capfd: pytest.CaptureFixture[str]) -> None:
    header = b"{'descr': '<f8', 'fortran_order': False, 'shape': (4, 3"
    header += b" " * (117 - len(header)) + b"\n"
    path = tmp_path / "trajectory.npy"
    path.write_bytes(b"\x93NUMPY\x01\x00" + len(header).to_bytes(2, "little") + header + bytes(96))
    assert _sweep("--trajectory", str(path)) == 2
    _one_line_error(capfd, str(path), "malformed .npy header")


def test_folded_cylindrical_pair_listing_its_translation_first(tmp_path: Path, capfd: pytest.CaptureFixture[str]
                                                              ) -> None:
    # Without the origin of A_ry the fold lists a translation first; its axis point was 0/0.
    text = (MODELS / "slider_crank_rsrc.urdf").read_text().replace(
        '<child link="A__1"/><origin xyz="0 0 0" rpy="0 0 0"/>', '<child link="A__1"/>')
    path = tmp_path / "rsrc.urdf"
    path.write_text(text)
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert main(["export", str(path), "--to", "urdfplus"]) == 0
    captured = capfd.readouterr()
    assert captured.err == "" and "nan" not in captured.out.lower()


def test_npy_header_numpy_would_repair_with_a_warning(tmp_path: Path, capfd: pytest.CaptureFixture[str]) -> None:
    import io

    buffer = io.BytesIO()
    np.save(buffer, np.zeros((4, 3)))
    raw = buffer.getvalue()
    path = tmp_path / "trajectory.npy"
    path.write_bytes(raw[:123] + b"\n\n\n" + raw[123:])  # newlines in the header padding
    assert _sweep("--trajectory", str(path)) == 2
    _one_line_error(capfd, str(path), "malformed .npy header")
