"""A repository's list of models to check: ``[tool.mechscrew]`` in ``pyproject.toml``, or ``mechscrew.toml``.

The pytest plugin (:mod:`mechscrew.ci.pytest_plugin`) turns each model into a test item::

    [tool.mechscrew]
    models = [
        "robots/*.urdf",                                         # each file's <mechscrew:expect>
        { model = "robots/arm.urdf", expect = { redundant_constraints = 0, mobility = 6 } },
        { model = "quadruped.urdf", contacts = "stance.toml", q = { knee = 0.4 } },
        { model = ["models/four_bar.urdf", "models/five_bar.urdf"], lambda = 3 },
        { model = "cassie", expect = { net_freedom = 16, redundant_constraints = 8 } },
    ]
    package_paths = { my_robot_description = "." }   # for $(find ...) and package:// [folders]

``mechscrew.toml`` holds the same keys at its top level and is read first. An entry is a
path, a glob (``**`` recursive) or a bundled model or robot name, relative paths taken
from the configuration file's folder; a table names it with ``model`` (one or a list)
and may add ``expect`` (the names of ``check --expect``; ``generic.net_freedom = 3``),
``no_expect`` (skip the file's ``<mechscrew:expect>``), ``contacts``, ``q`` (joint →
value [rad or m]), ``lambda`` (6 or 3), ``tolerance`` (passed to ``check --tolerance``
when this mechscrew has it), ``close``, ``floating``, ``actuated``, ``args`` (xacro
arguments) and ``name`` (the test item's name, for one model).

The file is input like the models it names (it comes with a pull request): a package
folder must resolve, symbolic links followed, inside the configuration file's folder
unless it lies under a folder allowed on the command line (``allow_packages``, pytest's
``--mechscrew-allow-package-path DIR``), and ``trust_xacro`` is refused in the file: only
the command line (``--mechscrew-trust-xacro``) turns full xacro on.

Every problem is one :class:`~urdf_ext.DescriptionError` line naming the file, the
entry and the fix.
"""

from __future__ import annotations

import os
import tomllib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import TYPE_CHECKING, Any

from mechscrew.exceptions import ExpectationError, PatternError
from mechscrew.io.text import escape_controls

if TYPE_CHECKING:
    from mechscrew.ci.request import CheckRequest, ModelOptions

__all__ = ["FILES", "Entry", "ProjectConfig", "find", "read"]

#: Configuration files, in the order they are looked for in a folder.
FILES = ("mechscrew.toml", "pyproject.toml")
_ENTRY_KEYS = ("model", "name", "expect", "no_expect", "contacts", "q", "lambda", "tolerance", "close", "floating",
               "actuated", "args")
_TOP_KEYS = ("models", "package_paths")


@dataclass(frozen=True)
class Entry:
    """One model to check, with its options.

    Attributes:
        name: Test item name: the path relative to the configuration's folder (or the
            robot name), ``[lambda=3]`` added for a planar check.
        model: What ``check`` is given: a path (relative to the current folder when it
            can be) or a bundled model or robot name.
        expect: Normalised expectations (field → value).
        no_expect: Skip the file's ``<mechscrew:expect>``.
        contacts: Sidecar file or bundled sidecar name.
        q: Joint → value [rad or m].
        order: λ, 6 or 3.
        tolerance: Design tolerance as ``check --tolerance`` takes it, or ``None``.
        close: Solve closure from the file's pose.
        floating: Free-flyer root (``None``: the file or the robot decides).
        actuated: Actuated joints, or ``None`` for the declared ones.
        args: xacro arguments.
        problem: Why the entry cannot be checked (a glob that matches nothing), or empty.
    """

    name: str
    model: str
    expect: Mapping[str, int | bool] = field(default_factory=dict)
    no_expect: bool = False
    contacts: str | None = None
    q: Mapping[str, float] = field(default_factory=dict)
    order: int = 6
    tolerance: str | None = None
    close: bool = False
    floating: bool | None = None
    actuated: tuple[str, ...] | None = None
    args: Mapping[str, str] = field(default_factory=dict)
    problem: str = ""

    def argv(self, config: ProjectConfig) -> list[str]:
        """The arguments of ``mechscrew check`` for this entry (after ``check``).

        Args:
            config: The configuration the entry comes from (package folders, xacro trust).
        """
        out = [self.model, "--lambda", str(self.order)]
        if self.tolerance is not None:
            out += ["--tolerance", self.tolerance]
        for joint, value in self.q.items():
            out += ["--q", f"{joint}={value!r}"]
        if self.expect:
            out += ["--expect", ",".join(f"{k}={str(v).lower() if isinstance(v, bool) else v}"
                                         for k, v in self.expect.items())]
        if self.no_expect:
            out.append("--no-expect")
        if self.contacts is not None:
            out += ["--contacts", self.contacts]
        if self.close:
            out.append("--close")
        if self.floating is not None:
            out.append("--floating" if self.floating else "--fixed")
        if self.actuated is not None:
            out += ["--actuated", ",".join(self.actuated)]
        for key, text in self.args.items():
            out += ["--arg", f"{key}:={text}"]
        for key, folder in config.package_paths.items():
            out += ["--package-path", f"{key}={folder}"]
        if config.trust_xacro:
            out.append("--trust-xacro")
        return out

    def model_options(self, config: ProjectConfig) -> ModelOptions:
        """How this entry's model is read and posed (with the configuration's package folders)."""
        from mechscrew.ci.request import ModelOptions

        return ModelOptions(xacro_args=self.args, contacts=self.contacts, floating=self.floating,
                            package_paths=config.package_paths, trust_xacro=config.trust_xacro, order=self.order,
                            q=self.q, close=self.close)

    def request(self, config: ProjectConfig) -> CheckRequest:
        """The check of this entry (:func:`mechscrew.ci.request.run` runs it).

        Raises:
            mechscrew.ci.request.ToleranceTextError: A ``tolerance`` that is not ANGLE[,LENGTH].
        """
        from mechscrew.ci.request import CheckRequest, parse_tolerance

        return CheckRequest(self.model, self.model_options(config), expect=self.expect,
                            file_expect=not self.no_expect, actuated=self.actuated,
                            tolerance=None if self.tolerance is None else parse_tolerance(self.tolerance),
                            name=self.name, origin=config.display)


@dataclass(frozen=True)
class ProjectConfig:
    """A repository's ``[tool.mechscrew]``.

    Attributes:
        file: The configuration file.
        display: Its name as messages give it (``pyproject.toml``).
        entries: The models, globs expanded, in the file's order.
        package_paths: Package name → folder (resolved).
        trust_xacro: Run full xacro on the repository's own files (from the command line
            only; the file cannot set it).
    """

    file: Path
    display: str
    entries: tuple[Entry, ...]
    package_paths: Mapping[str, str] = field(default_factory=dict)
    trust_xacro: bool = False

    def model_options(self, file: Path) -> ModelOptions:
        """How ``file`` is read when it is checked on its own (the pre-commit hook): the options of
        the first entry that names it, else the configuration's package folders."""
        from mechscrew.ci.request import ModelOptions

        target = Path(file).resolve()
        for entry in self.entries:
            if not entry.problem and Path(entry.model).exists() and Path(entry.model).resolve() == target:
                return entry.model_options(self)
        return ModelOptions(package_paths=self.package_paths, trust_xacro=self.trust_xacro)


def _description_error(*args: Any) -> Exception:
    from urdf_ext import DescriptionError  # urdf_ext only once a configuration file is read

    return DescriptionError(*args)


def _table(path: Path) -> dict[str, Any] | None:
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError) as err:
        raise _description_error(path.name, "file", f"cannot be read ({err})", "give a UTF-8 TOML file") from err
    except tomllib.TOMLDecodeError as err:
        raise _description_error(path.name, "file", f"is not valid TOML ({err})", "fix the TOML syntax") from err
    if path.name == "mechscrew.toml":
        return data
    tool = data.get("tool")
    table = tool.get("mechscrew") if isinstance(tool, dict) else None
    return table if isinstance(table, dict) else None


def find(*folders: Path) -> Path | None:
    """The first configuration file of ``folders``: ``mechscrew.toml``, else a ``pyproject.toml``
    with a ``[tool.mechscrew]`` table; ``None`` when there is none.

    Raises:
        urdf_ext.DescriptionError: A ``pyproject.toml`` that is not valid TOML.
    """
    for folder in folders:
        for name in FILES:
            path = folder / name
            if path.is_file() and (name == "mechscrew.toml" or _table(path) is not None):
                return path
    return None


def _relative(path: Path) -> str:
    """``path`` relative to the current folder when it is below it, else as it stands."""
    try:
        text = os.path.relpath(path)
    except ValueError:  # another drive
        return str(path)
    return text if not text.startswith("..") else str(path)


def _inside(path: Path, folders: Sequence[Path]) -> bool:
    """Whether resolved ``path`` is one of ``folders`` (resolved) or below one of them."""
    return any(path == root or root in path.parents for root in (Path(f).resolve() for f in folders))


class _Reader:
    def __init__(self, file: Path, allow_packages: Sequence[Path] = (), trust_xacro: bool = False) -> None:
        self.file = file
        self.root = file.parent
        self.allow = tuple(allow_packages)
        self.trust = trust_xacro
        self.where = "[tool.mechscrew]" if file.name == "pyproject.toml" else "mechscrew.toml"

    def fail(self, element: str, problem: str, fix: str) -> Exception:
        return _description_error(self.file.name, element, problem, fix)

    def kind(self, element: str, value: object, kinds: type | tuple[type, ...], what: str) -> Any:
        allowed = kinds if isinstance(kinds, tuple) else (kinds,)
        if not isinstance(value, allowed) or (isinstance(value, bool) and bool not in allowed):
            raise self.fail(element, f"is {escape_controls(repr(value))[:80]}, not {what}", f"give {what}")
        return value

    def strings(self, element: str, value: object) -> tuple[str, ...]:
        items = [value] if isinstance(value, str) else value
        if not isinstance(items, list) or not items or not all(isinstance(v, str) and v.strip() for v in items):
            raise self.fail(element, "is not a name or a list of names", "give a string or a list of strings")
        return tuple(items)

    def path_or_name(self, text: str) -> str:
        path = self.root / text
        return _relative(path) if path.exists() else text

    def entry(self, index: int, raw: object) -> list[Entry]:
        element = f"{self.where} models[{index}]"
        if isinstance(raw, str):
            raw = {"model": raw}
        if not isinstance(raw, dict):
            raise self.fail(element, "is neither a model nor a table", 'write "path/or/robot" or { model = ... }')
        unknown = sorted(set(raw) - set(_ENTRY_KEYS))
        if unknown:
            raise self.fail(element, f"unknown key {escape_controls(unknown[0])!r}", "use " + ", ".join(_ENTRY_KEYS))
        if "model" not in raw:
            raise self.fail(element, "has no model", 'add model = "path, glob or robot name"')
        from mechscrew.io.registry import expand

        patterns = self.strings(f"{element} model", raw["model"])
        options = self.options(element, raw)
        out: list[Entry] = []
        for pattern in patterns:
            try:
                found = expand(pattern, self.root)
            except PatternError as err:
                raise self.fail(f"{element} model", f"{escape_controls(pattern)} {err.problem}", err.fix) from err
            if not found:
                out.append(Entry(pattern, pattern, problem=f"{self.file.name}: {element}: {pattern}: matches no "
                                 "file; check the pattern (relative to the configuration file's folder)"))
            for match in found:
                name = Path(match).as_posix() if (self.root / match).exists() else match
                out.append(Entry(name, self.path_or_name(match), **options))
        if "name" in raw:
            given = self.kind(f"{element} name", raw["name"], str, "a string")
            if len(out) != 1:
                raise self.fail(f"{element} name", "names one test item but the entry has several models",
                                "drop name, or give the models one entry each")
            out[0] = Entry(given, out[0].model, **options, problem=out[0].problem)
        elif options.get("order", 6) != 6:
            out = [Entry(f"{e.name}[lambda={options['order']}]", e.model, **options, problem=e.problem)
                   for e in out]
        return out

    def options(self, element: str, raw: Mapping[str, Any]) -> dict[str, Any]:
        out: dict[str, Any] = {}
        if "expect" in raw:
            from mechscrew.ci.expectations import normalise

            table = self.kind(f"{element} expect", raw["expect"], dict, "a table of field = value")
            try:
                out["expect"] = MappingProxyType(normalise(table, "expect"))
            except ExpectationError as err:
                raise self.fail(f"{element} expect {err.field}", err.problem, err.fix) from err
        if "no_expect" in raw:
            out["no_expect"] = self.kind(f"{element} no_expect", raw["no_expect"], bool, "true or false")
        if "contacts" in raw:
            out["contacts"] = self.path_or_name(self.kind(f"{element} contacts", raw["contacts"], str, "a file"))
        if "q" in raw:
            table = self.kind(f"{element} q", raw["q"], dict, "a table of joint = value [rad or m]")
            for joint, value in table.items():
                self.kind(f"{element} q.{escape_controls(joint)}", value, (int, float), "a number [rad or m]")
            out["q"] = MappingProxyType({k: float(v) for k, v in table.items()})
        if "lambda" in raw:
            order = self.kind(f"{element} lambda", raw["lambda"], int, "6 or 3")
            if order not in (6, 3):
                raise self.fail(f"{element} lambda", f"is {order}", "give 6 (spatial) or 3 (planar)")
            out["order"] = order
        if "tolerance" in raw:
            value = raw["tolerance"]
            if isinstance(value, list) and value and all(isinstance(v, int | float | str) for v in value):
                out["tolerance"] = ",".join(str(v) for v in value)
            else:
                out["tolerance"] = str(self.kind(f"{element} tolerance", value, (str, int, float),
                                                 "an angle [rad], or angle and length [rad, m]"))
        for key in ("close", "floating"):
            if key in raw:
                out[key] = self.kind(f"{element} {key}", raw[key], bool, "true or false")
        if "actuated" in raw:
            out["actuated"] = self.strings(f"{element} actuated", raw["actuated"])
        if "args" in raw:
            table = self.kind(f"{element} args", raw["args"], dict, "a table of xacro argument = value")
            out["args"] = MappingProxyType({str(k): str(v) for k, v in table.items()})
        return out

    def read(self) -> ProjectConfig | None:
        table = _table(self.file)
        if table is None:
            return None
        if "trust_xacro" in table:
            raise self.fail(f"{self.where} trust_xacro", "cannot be set in the configuration file (it would run "
                            "the repository's xacro as code)",
                            "drop it, and pass --mechscrew-trust-xacro to pytest for your own files")
        unknown = sorted(set(table) - set(_TOP_KEYS))
        if unknown:
            raise self.fail(self.where, f"unknown key {escape_controls(unknown[0])!r}", "use " + ", ".join(_TOP_KEYS))
        models = table.get("models", [])
        if not isinstance(models, list):
            raise self.fail(f"{self.where} models", "is not a list", 'write models = ["robots/*.urdf", ...]')
        packages: dict[str, str] = {}
        raw = self.kind(f"{self.where} package_paths", table.get("package_paths", {}), dict,
                        "a table of package name = folder")
        for name, folder in raw.items():
            self.kind(f"{self.where} package_paths.{escape_controls(name)}", folder, str, "a folder")
            if not (self.root / folder).is_dir():
                raise self.fail(f"{self.where} package_paths.{escape_controls(name)}",
                                f"{escape_controls(folder)} is not a folder",
                                "give a folder relative to the configuration file")
            resolved = (self.root / folder).resolve()
            if not _inside(resolved, (self.root, *self.allow)):
                raise self.fail(f"{self.where} package_paths.{escape_controls(name)}",
                                f"{escape_controls(folder)} is outside the configuration file's folder",
                                "give a folder inside the repository, or allow it on the command line "
                                "(pytest --mechscrew-allow-package-path DIR)")
            packages[name] = str(resolved)
        entries = tuple(e for i, item in enumerate(models) for e in self.entry(i, item))
        return ProjectConfig(self.file, self.file.name, entries, MappingProxyType(packages), self.trust)


def read(file: Path, *, allow_packages: Sequence[Path] = (), trust_xacro: bool = False) -> ProjectConfig | None:
    """The configuration in ``file``, or ``None`` for a ``pyproject.toml`` without ``[tool.mechscrew]``.

    Args:
        file: ``pyproject.toml`` or ``mechscrew.toml``.
        allow_packages: Folders, given on the command line, under which ``package_paths``
            may point outside the configuration file's folder.
        trust_xacro: Run full xacro on every model (given on the command line; the file
            cannot ask for it).

    Raises:
        urdf_ext.DescriptionError: Not TOML, an unknown key, a value of the wrong kind,
            a package folder that does not exist or lies outside the repository, or
            ``trust_xacro`` in the file (one line naming the entry and the fix).
    """
    return _Reader(Path(file), allow_packages, trust_xacro).read()
