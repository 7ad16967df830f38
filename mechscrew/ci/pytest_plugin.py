"""The pytest plugin: every model of ``[tool.mechscrew]`` is a test item; the ``mechscrew_check`` fixture.

Registered through the ``pytest11`` entry point, so installing mechscrew is enough. The
configuration file (``mechscrew.toml``, else ``pyproject.toml`` with ``[tool.mechscrew]``;
see :mod:`mechscrew.ci.project_config`) is looked for in pytest's ini-file folder and root
folder. It is collected like a test file: ``pytest`` in a repository with no
``testpaths`` finds it while walking the root; when ``testpaths`` is set, a plain
``pytest`` collects it as well; ``pytest pyproject.toml`` runs only the models and
``pytest tests/`` none of them. Every item carries the ``mechscrew`` marker
(``-m "not mechscrew"`` skips them).

The configuration file cannot turn full xacro on, nor point ``package_paths`` outside
its folder: ``pytest --mechscrew-trust-xacro`` runs full xacro on the repository's own
files, and ``--mechscrew-allow-package-path DIR`` (repeatable) allows package folders
under ``DIR``.

A model that does not meet its expectations fails with the check's failure text: the
unmet fields first, then the verdict, the counts and the redundancies. A model that
cannot be read or analysed fails with its one-line error.

Each model is a :class:`~mechscrew.ci.request.CheckRequest` (the one ``mechscrew check``
builds from its arguments), run through the library. The plugin costs nothing where it is
not used: mechscrew's analysis (numpy, Pinocchio) is imported only once a configuration
file is found and its models run.
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path
from typing import TYPE_CHECKING, Any

import pytest

from mechscrew.ci import project_config
from mechscrew.ci.project_config import Entry, ProjectConfig
from mechscrew.exceptions import MechscrewError
from mechscrew.io.text import one_line

if TYPE_CHECKING:
    from mechscrew.testing import Checker

__all__ = ["ModelCheckError", "ConfigFile", "ModelItem", "mechscrew_check"]

_FILE = pytest.StashKey[Path | None]()


class ModelCheckError(Exception):
    """A model that could not be checked; the message is one line."""


def _folders(config: pytest.Config) -> list[Path]:
    folders = [config.inipath.parent] if config.inipath is not None else []
    if config.rootpath not in folders:
        folders.append(config.rootpath)
    return folders


def _worded(err: BaseException) -> str:
    """``err`` worded as the command line words it (its fix with the options' flags): a project's
    [tool.mechscrew] entries take the same options (:mod:`mechscrew.cli.hints`)."""
    from mechscrew.cli.hints import message

    return message(err)


def _description_error() -> type[Exception]:
    from urdf_ext import DescriptionError

    return DescriptionError


def _covers(arg: str, file: Path, base: Path) -> bool:
    path = (base / arg.split("::")[0]).resolve()
    return path == file or path in file.parents


def pytest_addoption(parser: pytest.Parser) -> None:
    """The options the configuration file cannot set: full xacro, package folders outside it."""
    group = parser.getgroup("mechscrew")
    group.addoption("--mechscrew-trust-xacro", action="store_true", default=False,
                    help="run full xacro (code execution) on the models of [tool.mechscrew]: your own files only")
    group.addoption("--mechscrew-allow-package-path", action="append", default=[], metavar="DIR",
                    help="allow package_paths of [tool.mechscrew] under DIR, outside the configuration's folder "
                         "(repeatable)")


def _read(config: pytest.Config, file: Path) -> ProjectConfig | None:
    """``file`` read with the command line's allowances."""
    base = config.invocation_params.dir
    allowed = [base / folder for folder in config.getoption("mechscrew_allow_package_path") or []]
    return project_config.read(file, allow_packages=allowed,
                               trust_xacro=bool(config.getoption("mechscrew_trust_xacro")))


def pytest_configure(config: pytest.Config) -> None:
    """Find the configuration file; with ``testpaths`` and no arguments, collect it too."""
    config.addinivalue_line("markers", "mechscrew: a model of [tool.mechscrew] checked by mechscrew")
    try:
        file = project_config.find(*_folders(config))
    except Exception as err:  # urdf_ext's DescriptionError: imported once a pyproject.toml is not TOML
        if not isinstance(err, _description_error()):
            raise
        raise pytest.UsageError(f"mechscrew: {one_line(_worded(err))}") from err
    file = file.resolve() if file is not None else None
    config.stash[_FILE] = file
    if file is not None and config.args_source == pytest.Config.ArgsSource.TESTPATHS:
        base = config.invocation_params.dir
        if not any(_covers(arg, file, base) for arg in config.args):
            config.args.append(str(file))


def pytest_collect_file(file_path: Path, parent: pytest.Collector) -> ConfigFile | None:
    """The configuration file, collected as the models' test file."""
    file = parent.config.stash.get(_FILE, None)
    if file is not None and file_path.resolve() == file:
        return ConfigFile.from_parent(parent, path=file_path)  # type: ignore[no-any-return]
    return None


class ConfigFile(pytest.File):
    """``pyproject.toml`` or ``mechscrew.toml``: one item per model."""

    def collect(self) -> Iterator[ModelItem]:
        try:
            project = _read(self.config, self.path)
        except _description_error() as err:
            raise self.CollectError(f"mechscrew: {one_line(_worded(err))}") from err
        if project is None:
            return
        for entry in project.entries:
            yield ModelItem.from_parent(self, name=entry.name, entry=entry, project=project)


class ModelItem(pytest.Item):
    """One model checked as ``mechscrew check`` would, with its entry's options."""

    def __init__(self, *, entry: Entry, project: ProjectConfig, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        self.entry = entry
        self.project = project
        self.add_marker("mechscrew")

    def runtest(self) -> None:
        """Check the model; raise :class:`ExpectationNotMetError` or :class:`ModelCheckError`."""
        import urdf_ext
        from mechscrew.ci.request import run
        from mechscrew.testing import ExpectationNotMetError

        if self.entry.problem:
            raise ModelCheckError(self.entry.problem)
        try:
            done = run(self.entry.request(self.project))
        except (MechscrewError, urdf_ext.UrdfExtError) as err:
            raise ModelCheckError(one_line(_worded(err))) from None
        warnings = [*(f"q: {item}" for item in done.outside), *done.model.warnings]
        if warnings:
            self.add_report_section("call", "mechscrew warnings", "\n".join(one_line(str(w)) for w in warnings))
        if not done.result.met:
            raise ExpectationNotMetError(done.result)

    def repr_failure(self, excinfo: pytest.ExceptionInfo[BaseException], style: Any = None) -> Any:
        """The failure text, or the one-line error, instead of a traceback."""
        from mechscrew.testing import ExpectationNotMetError

        if isinstance(excinfo.value, ExpectationNotMetError | ModelCheckError):
            return str(excinfo.value)
        return super().repr_failure(excinfo, style=style)

    def reportinfo(self) -> tuple[Path, int | None, str]:
        """Where the item comes from: the configuration file, and the model."""
        return self.path, None, f"mechscrew check {self.name}"


@pytest.fixture
def mechscrew_check(request: pytest.FixtureRequest) -> Checker:
    """:func:`mechscrew.testing.assert_constraint`, relative paths taken from the configuration's folder.

    ``mechscrew_check("robots/arm.urdf", redundant_constraints=0)`` returns the analysis
    or fails with the check's failure text; the configuration's ``package_paths`` and
    ``trust_xacro`` apply.
    """
    import urdf_ext
    from mechscrew.testing import Checker

    file = request.config.stash.get(_FILE, None)
    if file is None:
        return Checker(request.config.rootpath)
    try:
        project = _read(request.config, file)
    except urdf_ext.DescriptionError as err:
        pytest.fail(f"mechscrew: {one_line(_worded(err))}", pytrace=False)
    policy = None
    if project is not None:
        policy = urdf_ext.InputPolicy(trust_xacro=project.trust_xacro, package_paths=dict(project.package_paths))
    return Checker(file.parent, policy)
