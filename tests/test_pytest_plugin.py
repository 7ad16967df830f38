"""The pytest plugin, run with pytester on small fake description repositories.

Counts by hand (see tests/test_expectations.py): the spatial four-bar has F_N 1, C_N 3;
the five-bar F_N 2, C_N 3. The project's own [tool.mechscrew] also checks example
robots: UR5, a serial arm of 6 revolutes (F_N 6, C_N 0); Cassie (F_N 16 = 6 base + 5
rotors per leg, C_N 8 = 3 in each knee-spring triangle + 1 in each plantar rod, README);
Solo-12 on four ball-jointed feet (30 freedoms − 4 × 6 = 6, C_N 0, tests/test_contacts.py);
TALOS with both soles welded (38 − 12 = 26, C_N 0).
"""

from __future__ import annotations

import tomllib

import pytest

from mechscrew.cli import main as cli

from .conftest import MODELS

# Inner runs load only the plugin under test (not every installed plugin: faster, and the
# plugin is then registered once whether or not mechscrew is installed with its entry point).
PLUGIN = ["-p", "mechscrew.ci.pytest_plugin", "-p", "no:cacheprovider"]
FOUR_BAR = (MODELS / "four_bar.urdf").read_text()
FIVE_BAR = (MODELS / "five_bar.urdf").read_text()


@pytest.fixture(autouse=True)
def _alone(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("PYTEST_DISABLE_PLUGIN_AUTOLOAD", "1")


@pytest.fixture(autouse=True, scope="module")
def _warm() -> None:
    """Run one check here first: pytester's in-process runs drop the modules they import, and
    numpy's C extensions cannot be imported twice, so everything a check imports is imported now."""
    cli.check_result([str(MODELS / "four_bar.urdf"), "--q", "O=0.1"])


def _repository(pytester: pytest.Pytester, table: str, name: str = "pyproject.toml") -> None:
    """A description repository: robots/four_bar.urdf and robots/five_bar.urdf, and ``table``."""
    robots = pytester.mkdir("robots")
    (robots / "four_bar.urdf").write_text(FOUR_BAR)
    (robots / "five_bar.urdf").write_text(FIVE_BAR)
    (pytester.path / name).write_text(table)


def test_one_passing_one_failing_model(pytester: pytest.Pytester) -> None:
    _repository(pytester, """
[tool.mechscrew]
models = [
    "robots/four_bar.urdf",
    { model = "robots/five_bar.urdf", expect = { redundant_constraints = 0, mobility = 2 } },
]
""")
    result = pytester.runpytest(*PLUGIN, "-v")
    result.assert_outcomes(passed=1, failed=1)
    out = result.stdout.str()
    assert "pyproject.toml::robots/four_bar.urdf PASSED" in out
    assert "pyproject.toml::robots/five_bar.urdf FAILED" in out
    # The unmet field first (mobility 2 is met), then the verdict and the redundancies; no traceback.
    first = out.index("robots/five_bar.urdf: expectation not met")
    unmet = out.index("redundant_constraints is 3, expected 0 (pyproject.toml)")
    verdict = out.index("five_bar: 2 independent motions and 3 redundant constraints: ")
    assert first < unmet < verdict < out.index("Redundant constraints (self-stress states):")
    assert "mobility is" not in out
    assert "Traceback" not in out and "pytest_plugin.py" not in out


def test_glob_and_the_files_own_expectation(pytester: pytest.Pytester) -> None:
    _repository(pytester, '[tool.mechscrew]\nmodels = ["robots/*.urdf"]\n')
    broken = FIVE_BAR.replace('net_freedom="2" idle="0" mobility="2" redundant_constraints="3"',
                              'net_freedom="2" idle="0" mobility="2" redundant_constraints="0"', 1)
    assert broken != FIVE_BAR
    (pytester.path / "robots" / "five_bar.urdf").write_text(broken)
    result = pytester.runpytest(*PLUGIN, "-v")
    result.assert_outcomes(passed=1, failed=1)
    result.stdout.fnmatch_lines(["*redundant_constraints is 3, expected 0 (<mechscrew:expect> in the file)*"])
    # -m "not mechscrew" leaves them out; pytest pyproject.toml::NAME runs one.
    pytester.runpytest(*PLUGIN, "-m", "not mechscrew").assert_outcomes()
    pytester.runpytest(*PLUGIN, "pyproject.toml::robots/four_bar.urdf").assert_outcomes(passed=1)


def test_mechscrew_toml_options_and_names(pytester: pytest.Pytester) -> None:
    _repository(pytester, """
models = [
    { model = "robots/four_bar.urdf", lambda = 3, expect = { redundant = 0, generic.net_freedom = 1 } },
    { model = "robots/four_bar.urdf", name = "four-bar pinned", q = { O = 0.3 }, expect = { F_N = 1 } },
    { model = "four_bar", no_expect = true, expect = { singular = false } },
    "robots/none_*.urdf",
    "no_such_robot",
]
""", name="mechscrew.toml")
    result = pytester.runpytest(*PLUGIN, "-v", "mechscrew.toml")
    result.assert_outcomes(passed=3, failed=2)
    out = result.stdout.str()
    assert "mechscrew.toml::robots/four_bar.urdf[lambda=3] PASSED" in out
    assert "mechscrew.toml::four-bar pinned PASSED" in out
    assert "mechscrew.toml::four_bar PASSED" in out
    assert "robots/none_*.urdf: matches no file" in out
    assert "no_such_robot: no such file, bundled model or robot" in out


def test_bad_configuration_is_one_collection_error(pytester: pytest.Pytester) -> None:
    _repository(pytester, '[tool.mechscrew]\nmodels = [{ model = "robots/four_bar.urdf", lamda = 3 }]\n')
    result = pytester.runpytest(*PLUGIN)
    result.assert_outcomes(errors=1)
    result.stdout.fnmatch_lines(
        ["*mechscrew: pyproject.toml: [[]tool.mechscrew[]] models[[]0[]]: unknown key 'lamda'*"])
    assert "Traceback" not in result.stdout.str()


def test_tolerance_passed_through(pytester: pytest.Pytester) -> None:
    _repository(pytester, '[tool.mechscrew]\nmodels = [{ model = "robots/four_bar.urdf", tolerance = "1e-3" }]\n')
    pytester.runpytest(*PLUGIN).assert_outcomes(passed=1)


def test_testpaths_run_collects_the_models_too(pytester: pytest.Pytester) -> None:
    _repository(pytester, """
[tool.pytest.ini_options]
testpaths = ["tests"]

[tool.mechscrew]
models = ["robots/four_bar.urdf"]
""")
    pytester.mkdir("tests")
    (pytester.path / "tests" / "test_nothing.py").write_text("def test_nothing():\n    pass\n")
    pytester.runpytest(*PLUGIN).assert_outcomes(passed=2)  # plain pytest: tests and models
    pytester.runpytest(*PLUGIN, "tests").assert_outcomes(passed=1)  # a path given: only it


def test_fixture_and_assert_constraint_in_hand_written_tests(pytester: pytest.Pytester) -> None:
    _repository(pytester, "[tool.mechscrew]\nmodels = []\n")
    pytester.mkdir("tests")
    (pytester.path / "tests" / "test_robots.py").write_text('''
from mechscrew.testing import assert_constraint

def test_four_bar(mechscrew_check):
    analysis = mechscrew_check("robots/four_bar.urdf", redundant_constraints=3, mobility=1)
    assert analysis.local.counts.net_freedom == 1

def test_five_bar_fails(mechscrew_check):
    mechscrew_check("robots/five_bar.urdf", redundant_constraints=0)

def test_by_hand():
    assert_constraint("four_bar", idle=1)
''')
    # Run from the tests folder: the fixture takes paths from the configuration's folder.
    result = pytester.runpytest(*PLUGIN, str(pytester.path / "tests"),
                                f"--rootdir={pytester.path}", "-c", str(pytester.path / "pyproject.toml"))
    result.assert_outcomes(passed=1, failed=2)
    result.stdout.fnmatch_lines([
        "*robots/five_bar.urdf: expectation not met",
        "*redundant_constraints is 3, expected 0 (assert_constraint)",
    ])
    result.stdout.fnmatch_lines(["*four_bar: expectation not met", "*idle is 0, expected 1 (assert_constraint)"])


def test_project_suite_checks_models_and_robots(pytestconfig: pytest.Config) -> None:
    """The project's own [tool.mechscrew] (pyproject.toml) lists every bundled model and the robots."""
    from mechscrew.ci import project_config

    config = project_config.read(MODELS.parent / "pyproject.toml")
    assert config is not None
    names = [e.name for e in config.entries]
    assert {f"models/{p.name}" for p in MODELS.glob("*.urdf")} <= set(names)
    assert {"ur5", "cassie", "solo12", "talos", "models/four_bar.urdf[lambda=3]"} <= set(names)
    # Registered through the pytest11 entry point, and running in this very suite.
    declared = tomllib.loads((MODELS.parent / "pyproject.toml").read_text())["project"]["entry-points"]["pytest11"]
    assert declared == {"mechscrew": "mechscrew.ci.pytest_plugin"}
    assert any(getattr(p, "__name__", "") == "mechscrew.ci.pytest_plugin"
               for p in pytestconfig.pluginmanager.get_plugins())


_PARTS = """<?xml version="1.0"?>
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:macro name="bar" params="name"><link name="${name}"/></xacro:macro>
</robot>
"""
_ARM = """<?xml version="1.0"?>
<robot name="arm" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:arg name="reach" default="1.0"/>
  <xacro:include filename="$(find arm_description)/urdf/parts.xacro"/>
  <xacro:bar name="base"/><xacro:bar name="upper"/><xacro:bar name="fore"/>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="elbow" type="revolute"><parent link="upper"/><child link="fore"/><origin xyz="$(arg reach) 0 0"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
</robot>
"""


def test_xacro_description_with_package_paths_and_arguments(pytester: pytest.Pytester) -> None:
    """A ROS-style xacro including $(find arm_description): package_paths maps it to the repository.
    A serial arm of two revolutes: F_N 2, C_N 0, mobility 2."""
    pytester.mkdir("urdf")
    (pytester.path / "urdf" / "parts.xacro").write_text(_PARTS)
    (pytester.path / "urdf" / "arm.urdf.xacro").write_text(_ARM)
    (pytester.path / "mechscrew.toml").write_text(
        'package_paths = { arm_description = "." }\n'
        'models = [{ model = "urdf/arm.urdf.xacro", args = { reach = "0.5" }, '
        'expect = { mobility = 2, redundant_constraints = 0, gross_freedom = 2 } }]\n')
    pytester.runpytest(*PLUGIN, "mechscrew.toml").assert_outcomes(passed=1)
    (pytester.path / "mechscrew.toml").write_text('models = ["urdf/arm.urdf.xacro"]\n')
    result = pytester.runpytest(*PLUGIN, "mechscrew.toml")
    result.assert_outcomes(failed=1)
    result.stdout.fnmatch_lines(["*names a package mechscrew was not given; pass --package-path arm_description=DIR*"])


@pytest.mark.slow
def test_configuration_cannot_widen_what_xacro_reads(pytester: pytest.Pytester) -> None:
    """``package_paths = { evil = "/" }`` is a collection error naming the fix; the command line's
    --mechscrew-allow-package-path allows a folder outside, and trust_xacro is the command line's only."""
    pytester.mkdir("urdf")
    (pytester.path / "urdf" / "parts.xacro").write_text(_PARTS)
    (pytester.path / "urdf" / "arm.urdf.xacro").write_text(_ARM)
    outside = pytester.path.parent / f"{pytester.path.name}_outside"
    outside.mkdir()
    (outside / "urdf").symlink_to(pytester.path / "urdf")
    models = ('models = [{ model = "urdf/arm.urdf.xacro", args = { reach = "0.5" }, '
              'expect = { mobility = 2 } }]\n')
    (pytester.path / "mechscrew.toml").write_text(f'package_paths = {{ arm_description = "{outside}" }}\n{models}')
    result = pytester.runpytest(*PLUGIN, "mechscrew.toml")
    result.assert_outcomes(errors=1)
    result.stdout.fnmatch_lines(["*package_paths.arm_description: * is outside the configuration file's folder; "
                                 "*--mechscrew-allow-package-path DIR*"])
    assert "Traceback" not in result.stdout.str()
    pytester.runpytest(*PLUGIN, "mechscrew.toml",
                       f"--mechscrew-allow-package-path={outside}").assert_outcomes(passed=1)
    (pytester.path / "mechscrew.toml").write_text(f'trust_xacro = true\n{models}')
    result = pytester.runpytest(*PLUGIN, "mechscrew.toml")
    result.assert_outcomes(errors=1)
    result.stdout.fnmatch_lines(["*trust_xacro: cannot be set in the configuration file*"])


def test_importing_the_plugin_imports_no_analysis() -> None:
    """Installed, the plugin is imported by every pytest run of the environment: until a
    configuration is found it imports neither numpy nor Pinocchio (nor the rest of mechscrew)."""
    import subprocess
    import sys

    code = ("import sys, mechscrew.ci.pytest_plugin\n"
            "print(' '.join(sorted(m for m in sys.modules if m.split('.')[0] in "
            "('numpy', 'pinocchio', 'scipy', 'networkx', 'urdf_ext') or m.startswith('mechscrew.analysis'))))")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert done.stdout.split() == []


def test_a_model_runs_through_the_library_not_the_command_line(pytester: pytest.Pytester) -> None:
    """The items run their entry's request: a planar entry is analysed at λ = 3 without mechscrew.cli."""
    _repository(pytester, '[tool.mechscrew]\nmodels = [{ model = "robots/four_bar.urdf", lambda = 3, '
                          'expect = { redundant_constraints = 0 } }]\n')
    (pytester.path / "conftest.py").write_text(
        "import sys\n\ndef pytest_sessionfinish(session):\n"
        "    print('CLI IMPORTED' if 'mechscrew.cli.main' in sys.modules else 'NO CLI')\n")
    result = pytester.runpytest_subprocess(*PLUGIN, "-s")
    result.assert_outcomes(passed=1)
    assert "NO CLI" in result.stdout.str()
