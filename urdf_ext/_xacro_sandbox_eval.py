"""The xacro sandbox's evaluation: ``${...}``, ``$(eval ...)`` and the substitutions safe mode allows.

:class:`SafeEvaluation` holds the replacements of xacro's evaluation that
:class:`urdf_ext._xacro_sandbox.Sandbox` installs: expressions go to the safe
interpreter (:mod:`urdf_ext._safe_eval`), a property namespace gives its properties only,
``$(env ...)``, ``$(optenv ...)`` and ``$(cwd)`` are refused and ``$(find PKG)`` knows the
packages given only. Imported by the sandbox script as a sibling module: only the
standard library and xacro (given by the caller) are used here.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

try:
    from . import _safe_eval
    from ._xacro_find import PackageNotFoundError, find_package
    from ._xacro_sandbox_limits import Refused
except ImportError:  # imported by the sandbox script, which put this folder on sys.path
    import _safe_eval  # type: ignore[no-redef]
    from _xacro_find import PackageNotFoundError, find_package  # type: ignore[no-redef]
    from _xacro_sandbox_limits import Refused  # type: ignore[no-redef]

__all__ = ["SafeEvaluation"]


class SafeEvaluation:
    """Safe replacements of xacro's evaluation (``xacro.safe_eval`` and the substitution args).

    Args:
        xacro: The xacro module.
        substitution: The module ``xacro.substitution_args``.
        packages: Package name → folder, for ``$(find PKG)``.
        package_path: Folders searched for packages (``ROS_PACKAGE_PATH``).
        load_yaml: The confined ``xacro.load_yaml`` offered to expressions.
    """

    def __init__(self, xacro: Any, substitution: Any, packages: Mapping[str, str], package_path: list[str],
                 load_yaml: Callable[[Any], Any]) -> None:
        self.xacro = xacro
        self.substitution = substitution
        self.packages = dict(packages)
        self.package_path = package_path
        self.functions = _safe_eval.safe_functions()
        safe_load_yaml = _safe_eval.SafeFunction("load_yaml", load_yaml)
        # as in xacro: xacro.arg() gives the argument's text, $(eval arg()) its converted value
        raw_arg = _safe_eval.SafeFunction("arg", lambda name: xacro.substitution_args_context["arg"][name])
        arg = _safe_eval.SafeFunction("arg", lambda name: substitution.convert_value(
            xacro.substitution_args_context["arg"][name], "auto"))
        self.functions["load_yaml"] = safe_load_yaml
        self.functions["xacro"] = _safe_eval.SafeNamespace("xacro", {"load_yaml": safe_load_yaml, "arg": raw_arg})
        self.eval_functions = {k: v for k, v in _safe_eval.safe_functions().items() if k != "None"}
        self.eval_functions.update({"true": True, "false": False, "arg": arg})

    def _is_property(self, table: Any, name: str) -> bool:
        while isinstance(table, self.xacro.Table):
            if dict.__contains__(table, name):
                return True
            table = table.parent
        return False

    def safe_eval(self, expression: str, symbols: Any, local: Any = None) -> Any:
        """Replacement of ``xacro.safe_eval`` for ``${...}``."""

        def lookup(name: str) -> Any:
            if self._is_property(symbols, name):
                return symbols[name]
            if name in self.functions:
                return self.functions[name]
            if name == "python":
                raise Refused(expression, "uses python.*, which safe mode refuses")
            raise Refused(expression, f"uses the name {name!r}, which safe mode refuses (neither a property nor an "
                          "allowed function)")

        return self._evaluate(expression, f"${{{expression.strip()}}}", lookup)

    def eval_argument_expression(self, expression: str, context: dict[str, Any]) -> str:
        """Replacement of xacro's ``$(eval ...)`` evaluation."""
        arguments = context.get("arg", {})

        def lookup(name: str) -> Any:
            if name in self.eval_functions:
                return self.eval_functions[name]
            if name in arguments:
                return self.substitution.convert_value(arguments[name], "auto")
            raise Refused(expression, f"uses the name {name!r}, which safe mode refuses (neither an argument nor an "
                          "allowed function)")

        return str(self._evaluate(expression, f"$(eval {expression.strip()})", lookup))

    def _evaluate(self, expression: str, label: str, lookup: Callable[[str], Any]) -> Any:
        try:
            return _safe_eval.evaluate(expression, lookup, self.attribute, self.subscript)
        except Refused as refusal:
            raise Refused(label, refusal.reason, refusal.fix, refusal.hint, refusal.value) from None

    def attribute(self, value: Any, name: str) -> Any:
        """``value.name`` for property namespaces (their properties only) and YAML dictionaries."""
        if isinstance(value, self.xacro.Table | self.xacro.YamlDictWrapper):
            return self.subscript(value, name)
        raise Refused(name, f"accesses attribute {name!r} of a {type(value).__name__}, which safe mode refuses")

    def subscript(self, value: Any, key: Any) -> Any:
        """``value[key]``: a property namespace gives its properties only, never xacro's globals."""
        if isinstance(value, self.xacro.Table):
            if not (isinstance(key, str) and self._is_property(value, key)):
                raise Refused(str(key), f"{key!r} is not a property of this namespace")
            return value[key]
        if isinstance(value, self.xacro.YamlDictWrapper):
            return self.xacro.YamlListWrapper.wrap(dict.__getitem__(value, key))
        return value[key]

    def eval_text(self, original: Callable[[Any, Any], Any]) -> Callable[[Any, Any], Any]:
        """Wrap ``xacro.eval_text``: bound the length of every evaluated value."""

        def wrapper(text: Any, symbols: Any) -> Any:
            result = original(text, symbols)
            if isinstance(result, str) and len(result) > _safe_eval.MAX_WEIGHT:
                shown = str(text)[:60]
                raise Refused(shown, f"expands to more than {_safe_eval.MAX_WEIGHT:,} characters",
                              "do not double properties into huge strings")
            return result

        return wrapper

    def eval_extension(self, original: Callable[[str], Any]) -> Callable[[str], Any]:
        """Wrap ``xacro.eval_extension``: refuse ``$(cwd)``."""

        def wrapper(text: str) -> Any:
            if text.strip() == "$(cwd)":
                raise Refused("$(cwd)", "reads the working directory, which safe mode refuses",
                              "use $(dirname) or a path relative to the file")
            return original(text)

        return wrapper

    @staticmethod
    def refuse_env(name: str, default: str = "") -> str:
        """Replacement of ``$(env NAME)`` and ``$(optenv NAME ...)``."""
        raise Refused(f"$(env {name})", "reads an environment variable, which safe mode refuses",
                      f"pass the value as a xacro argument ({name}:=VALUE)", "arg.env", name)

    def find(self, package: str) -> str:
        """Replacement of ``$(find PKG)``: only the folders the user gave."""
        try:
            return find_package(package, self.packages, self.package_path)
        except PackageNotFoundError as err:
            raise Refused(f"$(find {package})", "names a package mechscrew was not given",
                          f"give the folder of package {package} as a package path (or set ROS_PACKAGE_PATH)",
                          "package_path.find", package) from err
