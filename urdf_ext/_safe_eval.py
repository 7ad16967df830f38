"""A small, bounded interpreter for xacro expressions (``${...}`` and ``$(eval ...)``).

xacro evaluates expressions with Python's ``eval``; a robot file from a pull request can
then run any code. Safe mode evaluates them here instead: the expression is parsed with
:mod:`ast` and walked node by node. Only arithmetic, comparisons, conditionals, string
and list literals, subscripts, a short list of math functions and the file's own
properties and arguments are accepted; anything else (other calls, attribute access
outside ``math.*`` and property namespaces, lambdas, comprehensions) raises
:class:`Refused`. Every intermediate value is bounded (integer size, string and list
length), so ``9**9**9`` or ``'a' * 10**9`` are refused before they are computed.

This module uses the standard library only: it runs inside the xacro sandbox process.
"""

from __future__ import annotations

import ast
import math
import operator
from collections.abc import Callable, Mapping
from typing import Any

__all__ = [
    "MAX_EXPRESSION_CHARS",
    "MAX_INT_BITS",
    "MAX_WEIGHT",
    "Refused",
    "SafeFunction",
    "SafeNamespace",
    "check_weight",
    "evaluate",
    "safe_functions",
]

#: Longest expression accepted [characters].
MAX_EXPRESSION_CHARS = 10_000
#: Largest integer an expression may build [bits] (about 1,200 decimal digits).
MAX_INT_BITS = 4096
#: Largest value an expression may build: characters of a string, or the summed weight
#: of a container's items (each number counts 24, each string its length).
MAX_WEIGHT = 1_000_000
#: Deepest nesting of an expression's syntax tree.
MAX_DEPTH = 60


class Refused(BaseException):  # noqa: N818 - a refusal, not an error of the program
    """An expression (or a file access) that safe mode refuses.

    Derived from :class:`BaseException` on purpose: xacro wraps and sometimes swallows
    ``Exception``; a refusal must reach the sandbox's top level unchanged.

    Attributes:
        expression: The expression (or file) refused.
        reason: Why, in a few words.
        fix: What to write instead.
        hint: Which fix it is (:attr:`~urdf_ext.DescriptionError.hint`), or ``""``.
        value: The value the front end's wording of the fix names, or ``""``.
    """

    def __init__(self, expression: str, reason: str, fix: str = "", hint: str = "", value: str = "") -> None:
        self.expression = expression
        self.reason = reason
        self.fix = fix or "write plain arithmetic on properties and arguments, or trust the file, for a file you trust"
        self.hint = hint or ("" if fix else "trust_xacro.eval")
        self.value = value
        super().__init__(f"{expression}: {reason}")


class SafeFunction:
    """A function an expression may call (wraps a host callable)."""

    def __init__(self, name: str, function: Callable[..., Any]) -> None:
        self.name = name
        self._function = function

    def __call__(self, *args: Any) -> Any:
        """Call the wrapped function."""
        return self._function(*args)

    def __repr__(self) -> str:
        return f"<function {self.name}>"


class SafeNamespace:
    """A namespace of allowed names reached by attribute access (``math.pi``)."""

    def __init__(self, name: str, members: Mapping[str, Any]) -> None:
        self.name = name
        self.members = dict(members)

    def __repr__(self) -> str:
        return f"<namespace {self.name}>"


def weight(value: Any, budget: int = MAX_WEIGHT) -> int:
    """Size of a value, counted until ``budget`` is exceeded (aliases counted each time).

    A string counts its characters, and at least 1: every element of a container costs
    memory, so ``['']`` and ``[()]`` are not empty (``([''] * 999999) * 999999`` was).
    """
    total = 0
    stack = [value]
    while stack:
        item = stack.pop()
        if isinstance(item, str | bytes):
            total += max(1, len(item))
        elif isinstance(item, Mapping):
            total += 1
            for key in item:
                stack.append(key)
                stack.append(dict.__getitem__(item, key) if isinstance(item, dict) else item[key])
        elif isinstance(item, list | tuple | set | frozenset):
            total += 1
            stack.extend(item)
        else:
            total += 24
        if total > budget:
            return total
    return total


def check_weight(value: Any, expression: str) -> Any:
    """Return ``value``, or refuse it when it is larger than :data:`MAX_WEIGHT`."""
    if isinstance(value, int) and not isinstance(value, bool) and value.bit_length() > MAX_INT_BITS:
        raise Refused(expression, f"builds an integer of more than {MAX_INT_BITS} bits")
    if weight(value) > MAX_WEIGHT:
        raise Refused(expression, f"builds a value larger than {MAX_WEIGHT:,} characters and elements")
    return value


def _int_bits(x: Any) -> int:
    return abs(x).bit_length() if isinstance(x, int) else 0


def _round(x: Any, digits: Any = None) -> Any:
    if digits is None:
        return round(x)
    if not isinstance(digits, int) or abs(digits) > 100:
        raise ValueError("round: give at most 100 digits")
    return round(x, digits)


def _str(x: Any) -> str:
    if weight(x) > MAX_WEIGHT:
        raise ValueError(f"str: value larger than {MAX_WEIGHT:,} characters")
    return str(x)


def _int(x: Any, *base: Any) -> int:
    if isinstance(x, float) and not math.isfinite(x):
        raise ValueError(f"int: {x} is not finite")
    value = int(x, *base)
    if value.bit_length() > MAX_INT_BITS:
        raise ValueError(f"int: more than {MAX_INT_BITS} bits")
    return value


def safe_functions() -> dict[str, Any]:
    """The names every expression may use: math constants and functions, a few builtins."""
    math_names = ("pi", "e", "tau", "inf", "radians", "degrees", "sin", "cos", "tan", "asin", "acos", "atan",
                  "atan2", "sinh", "cosh", "tanh", "sqrt", "exp", "log", "log10", "hypot", "fabs", "floor",
                  "ceil", "fmod", "copysign", "isnan", "isinf", "isfinite")
    out: dict[str, Any] = {}
    for name in math_names:
        member = getattr(math, name)
        out[name] = SafeFunction(name, member) if callable(member) else member
    out.update({
        "abs": SafeFunction("abs", abs), "min": SafeFunction("min", min), "max": SafeFunction("max", max),
        "float": SafeFunction("float", float), "int": SafeFunction("int", _int), "str": SafeFunction("str", _str),
        "bool": SafeFunction("bool", bool), "round": SafeFunction("round", _round),
        "len": SafeFunction("len", len), "True": True, "False": False, "None": None,
    })
    out["math"] = SafeNamespace("math", {k: v for k, v in out.items() if k in math_names})
    return out


_BINARY: dict[type, Callable[[Any, Any], Any]] = {
    ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul, ast.Div: operator.truediv,
    ast.FloorDiv: operator.floordiv, ast.Mod: operator.mod, ast.Pow: operator.pow,
}
_UNARY: dict[type, Callable[[Any], Any]] = {
    ast.UAdd: operator.pos, ast.USub: operator.neg, ast.Not: operator.not_, ast.Invert: operator.invert,
}
_COMPARE: dict[type, Callable[[Any, Any], Any]] = {
    ast.Eq: operator.eq, ast.NotEq: operator.ne, ast.Lt: operator.lt, ast.LtE: operator.le, ast.Gt: operator.gt,
    ast.GtE: operator.ge, ast.In: lambda a, b: a in b, ast.NotIn: lambda a, b: a not in b,
}


class _Interpreter:
    def __init__(self, text: str, lookup: Callable[[str], Any], attribute: Callable[[Any, str], Any],
                 subscript: Callable[[Any, Any], Any]) -> None:
        self.text = text
        self.lookup = lookup
        self.attribute = attribute
        self.subscript = subscript

    def refuse(self, reason: str) -> Refused:
        return Refused(self.text, reason)

    def run(self, node: ast.AST, depth: int = 0) -> Any:
        if depth > MAX_DEPTH:
            raise self.refuse(f"nests deeper than {MAX_DEPTH} levels")
        method = getattr(self, f"_{type(node).__name__}", None)
        if method is None:
            raise self.refuse(f"uses {type(node).__name__} syntax, which safe mode refuses")
        return method(node, depth + 1)

    def _Expression(self, node: ast.Expression, depth: int) -> Any:  # noqa: N802 - ast node names
        return self.run(node.body, depth)

    def _Constant(self, node: ast.Constant, depth: int) -> Any:  # noqa: N802
        if not isinstance(node.value, int | float | str | bool | complex) and node.value is not None:
            raise self.refuse(f"uses a {type(node.value).__name__} literal")
        return check_weight(node.value, self.text)

    def _Name(self, node: ast.Name, depth: int) -> Any:  # noqa: N802
        if node.id.startswith("_"):
            raise self.refuse(f"uses the name {node.id!r}; names starting with '_' are refused")
        return self.lookup(node.id)

    def _Attribute(self, node: ast.Attribute, depth: int) -> Any:  # noqa: N802
        if node.attr.startswith("_"):
            raise self.refuse(f"accesses attribute {node.attr!r}; names starting with '_' are refused")
        value = self.run(node.value, depth)
        if isinstance(value, SafeNamespace):
            if node.attr not in value.members:
                raise self.refuse(f"uses {value.name}.{node.attr}, which safe mode does not allow")
            return value.members[node.attr]
        return self.attribute(value, node.attr)

    def _Subscript(self, node: ast.Subscript, depth: int) -> Any:  # noqa: N802
        value = self.run(node.value, depth)
        index = self.run(node.slice, depth)
        if isinstance(value, Mapping):
            if not isinstance(index, str | int | float | bool):
                raise self.refuse("indexes a dictionary with a non-scalar key")
            return self.subscript(value, index)
        if not isinstance(value, str | list | tuple):
            raise self.refuse(f"subscripts a {type(value).__name__}; only strings, lists and dictionaries")
        if not isinstance(index, int | slice):
            raise self.refuse("indexes a sequence with something other than an integer or a slice")
        return value[index]

    def _Slice(self, node: ast.Slice, depth: int) -> slice:  # noqa: N802
        parts = [None if p is None else self.run(p, depth) for p in (node.lower, node.upper, node.step)]
        if not all(p is None or isinstance(p, int) for p in parts):
            raise self.refuse("slices with something other than integers")
        return slice(*parts)

    def _List(self, node: ast.List, depth: int) -> list[Any]:  # noqa: N802
        return check_weight([self.run(e, depth) for e in node.elts], self.text)

    def _Tuple(self, node: ast.Tuple, depth: int) -> tuple[Any, ...]:  # noqa: N802
        return check_weight(tuple(self.run(e, depth) for e in node.elts), self.text)

    def _Dict(self, node: ast.Dict, depth: int) -> dict[Any, Any]:  # noqa: N802
        if any(k is None for k in node.keys):
            raise self.refuse("unpacks a dictionary (**), which safe mode refuses")
        out = {self.run(k, depth): self.run(v, depth) for k, v in zip(node.keys, node.values, strict=True)
               if k is not None}
        return check_weight(out, self.text)

    def _UnaryOp(self, node: ast.UnaryOp, depth: int) -> Any:  # noqa: N802
        operand = self.run(node.operand, depth)
        if isinstance(node.op, ast.Invert) and not isinstance(operand, int):
            raise self.refuse("inverts (~) something other than an integer")
        return _UNARY[type(node.op)](operand)

    def _BinOp(self, node: ast.BinOp, depth: int) -> Any:  # noqa: N802
        function = _BINARY.get(type(node.op))
        if function is None:
            raise self.refuse(f"uses the operator {type(node.op).__name__}, which safe mode refuses")
        left = self.run(node.left, depth)
        right = self.run(node.right, depth)
        self._bound(node.op, left, right)
        return check_weight(function(left, right), self.text)

    def _bound(self, op: ast.operator, left: Any, right: Any) -> None:
        """Refuse an operation whose result would be too large, before computing it."""
        numbers = (int, float, complex)
        if isinstance(op, ast.Pow):
            if not (isinstance(left, numbers) and isinstance(right, numbers)):
                raise self.refuse("raises a non-number to a power")
            if isinstance(left, int) and isinstance(right, int) and right > 0 and abs(left) > 1 \
                    and _int_bits(left) * right > MAX_INT_BITS:
                raise self.refuse(f"computes a power larger than {MAX_INT_BITS} bits")
        elif isinstance(op, ast.Mult):
            sequence = next((v for v in (left, right) if isinstance(v, str | list | tuple)), None)
            count = right if sequence is left else left
            if sequence is not None:
                if not isinstance(count, int):
                    raise self.refuse("repeats a sequence by a non-integer")
                if count > 0 and weight(sequence) * count > MAX_WEIGHT:
                    raise self.refuse(f"builds a value larger than {MAX_WEIGHT:,} characters and elements")
            elif _int_bits(left) + _int_bits(right) > MAX_INT_BITS:
                raise self.refuse(f"computes a product larger than {MAX_INT_BITS} bits")
        elif isinstance(op, ast.Mod) and isinstance(left, str | bytes):
            raise self.refuse("formats a string with %, which safe mode refuses")
        elif isinstance(op, ast.Add) and isinstance(left, str | list | tuple) \
                and weight(left) + weight(right) > MAX_WEIGHT:
            raise self.refuse(f"builds a value larger than {MAX_WEIGHT:,} characters and elements")

    def _BoolOp(self, node: ast.BoolOp, depth: int) -> Any:  # noqa: N802
        value: Any = None
        for operand in node.values:
            value = self.run(operand, depth)
            if isinstance(node.op, ast.And) and not value:
                return value
            if isinstance(node.op, ast.Or) and value:
                return value
        return value

    def _Compare(self, node: ast.Compare, depth: int) -> bool:  # noqa: N802
        left = self.run(node.left, depth)
        for op, right_node in zip(node.ops, node.comparators, strict=True):
            function = _COMPARE.get(type(op))
            if function is None:
                raise self.refuse(f"uses the comparison {type(op).__name__}, which safe mode refuses")
            right = self.run(right_node, depth)
            if not function(left, right):
                return False
            left = right
        return True

    def _IfExp(self, node: ast.IfExp, depth: int) -> Any:  # noqa: N802
        return self.run(node.body if self.run(node.test, depth) else node.orelse, depth)

    def _Call(self, node: ast.Call, depth: int) -> Any:  # noqa: N802
        function = self.run(node.func, depth)
        name = ast.unparse(node.func)
        if not isinstance(function, SafeFunction):
            raise self.refuse(f"calls {name}, which safe mode refuses")
        if node.keywords or any(isinstance(a, ast.Starred) for a in node.args):
            raise self.refuse(f"calls {name} with keyword or unpacked arguments")
        args = [self.run(a, depth) for a in node.args]
        return check_weight(function(*args), self.text)


def evaluate(
    text: str,
    lookup: Callable[[str], Any],
    attribute: Callable[[Any, str], Any] | None = None,
    subscript: Callable[[Any, Any], Any] | None = None,
) -> Any:
    """Evaluate one expression under the safe-mode rules.

    Args:
        text: The expression (without ``${}``).
        lookup: Resolves a name (a property, an argument or an allowed function); it
            raises :class:`Refused` for a name outside the allow-list.
        attribute: Resolves ``value.name`` for values other than allowed namespaces
            (property namespaces, YAML dictionaries); refuses by default.
        subscript: Resolves ``mapping[key]`` (default: plain indexing).

    Raises:
        Refused: The expression uses something safe mode refuses, or builds a value
            larger than the bounds.
        SyntaxError, ArithmeticError, TypeError, ValueError, KeyError, IndexError: The
            expression is wrong.
    """
    text = text.strip()
    if len(text) > MAX_EXPRESSION_CHARS:
        raise Refused(text[:60] + "...", f"is longer than {MAX_EXPRESSION_CHARS:,} characters")
    tree = ast.parse(text, "<expression>", mode="eval")

    def no_attribute(value: Any, name: str) -> Any:
        raise Refused(text, f"accesses attribute {name!r} of a {type(value).__name__}, which safe mode refuses")

    return _Interpreter(text, lookup, attribute or no_attribute, subscript or operator.getitem).run(tree)
