"""Every error ltlcomm raises to its users is an :mod:`ltlcomm.errors` class.

The CLI turns :class:`~ltlcomm.errors.LtlcommError` into one line and exit code 2; a bare
``raise ValueError`` or ``raise TypeError`` would escape that handler as a traceback. This
test reads the package's source (an ``ast`` walk, not a text search) and fails on any
``raise`` of a bare builtin exception outside the documented list below.
"""

from __future__ import annotations

import ast
import builtins
import inspect
from pathlib import Path

import pytest

import ltlcomm
from ltlcomm import errors

PACKAGE = Path(ltlcomm.__file__).parent

# Builtin exceptions whose bare use is a bug: the ones an LtlcommError subclass stands for.
FORBIDDEN = {"ValueError", "TypeError", "KeyError", "IndexError", "RuntimeError", "Exception"}

# (module path relative to ltlcomm/, exception name): why the bare builtin is right there.
ALLOWED: dict[tuple[str, str], str] = {
    ("abstraction/executors.py", "RuntimeError"): "concurrent.futures.Executor.submit after "
    "shutdown raises RuntimeError; SerialExecutor keeps that protocol",
}


def _raised_names(tree: ast.AST) -> list[tuple[int, str]]:
    found = []
    for node in ast.walk(tree):
        if not isinstance(node, ast.Raise) or node.exc is None:
            continue
        exc = node.exc.func if isinstance(node.exc, ast.Call) else node.exc
        if isinstance(exc, ast.Name) and exc.id in FORBIDDEN:
            found.append((node.lineno, exc.id))
    return found


def test_no_bare_builtin_raises_in_the_package():
    bad = []
    for path in sorted(PACKAGE.rglob("*.py")):
        rel = path.relative_to(PACKAGE).as_posix()
        for line, name in _raised_names(ast.parse(path.read_text(), filename=str(path))):
            if (rel, name) not in ALLOWED:
                bad.append(f"ltlcomm/{rel}:{line}: raise {name}")
    assert not bad, (
        "raise an ltlcomm.errors class (each is also a builtin, e.g. ParameterError is a "
        "ValueError) instead of:\n" + "\n".join(bad)
    )


def test_the_walk_finds_a_bare_raise():
    # The oracle of the test above: it must see a planted bare raise (direct and called).
    tree = ast.parse("def f(x):\n    if x:\n        raise ValueError('x')\n    raise TypeError\n")
    assert sorted(_raised_names(tree)) == [(3, "ValueError"), (4, "TypeError")]


@pytest.mark.parametrize("name", errors.__all__)
def test_every_error_is_an_ltlcomm_error_and_a_builtin(name):
    cls = getattr(errors, name)
    assert inspect.isclass(cls) and issubclass(cls, errors.LtlcommError)
    if cls is not errors.LtlcommError:
        builtin_bases = [
            b
            for b in cls.__mro__
            if b is not Exception and getattr(builtins, b.__name__, None) is b
        ]
        assert builtin_bases, f"{name} should also derive from a builtin exception"
    assert cls.__doc__ and cls.__doc__.strip(), f"{name} needs a docstring"
