"""The checks of the Python API's arguments, before anything reaches the native module: pybind11 answers a
wrong type with "incompatible function arguments ... Invoked with", a dump of every parameter, and the
C++ library names the command line's flags (``--timeout``). Here a wrong type is a ``TypeError`` and a
wrong value an :class:`InputError` (a ``ValueError``), each naming the Python argument and what it expects."""
from __future__ import annotations

import math
import numbers
import operator
import os

from ._certnav import InputError

#: The native library's names for what the Python API calls an argument (the command line's flags).
_ARGUMENT_OF_FIELD = {
    "--robots": "robots",
    "--out": "out",
    "--timeout": "timeout_s",
    "--planning-budget": "planning_budget_s",
    "scene copy": "scene_file",
}


def _shown(value) -> str:
    text = repr(value)
    return f"{type(value).__name__} {text if len(text) <= 60 else text[:57] + '...'}"


def wrong_type(name: str, expected: str, value) -> TypeError:
    return TypeError(f"{name}: expected {expected}, got {_shown(value)}")


def bad_value(name: str, expected: str, got) -> InputError:
    """An InputError of the request (as the native module's for a bad method name), naming the argument."""
    error = InputError(f"(request): {name}: expected {expected}, got {got}")
    error.file, error.field, error.expected = "(request)", name, expected
    return error


def renamed(error: InputError) -> InputError:
    """``error`` with the command line's flag it names replaced by the Python argument (unchanged when it
    names none)."""
    name = _ARGUMENT_OF_FIELD.get(getattr(error, "field", None))
    if name is None:
        return error
    text, prefix = str(error), f"{error.file}: {error.field}: "
    if text.startswith(prefix):
        text = f"{error.file}: {name}: " + text[len(prefix):]
    out = InputError(text)
    out.file, out.field, out.expected = error.file, name, error.expected
    return out


def path(value, name: str) -> str:
    """A path argument (str or os.PathLike) as a str."""
    if isinstance(value, (str, os.PathLike)):
        text = os.fspath(value)
        if isinstance(text, str):
            return text
    raise wrong_type(name, "a path (str or os.PathLike)", value)


def optional_path(value, name: str):
    return None if value is None else path(value, name)


def whole(value, name: str, minimum: int = 0, maximum: int | None = None, what: str = "a whole number") -> int:
    """An int argument (numpy's integers too; not a bool, a float or a str) in [minimum, maximum]."""
    if isinstance(value, bool):
        raise wrong_type(name, what, value)
    try:
        number = operator.index(value)
    except TypeError:
        raise wrong_type(name, what, value) from None
    if number < minimum or (maximum is not None and number > maximum):
        bounds = f">= {minimum}" if maximum is None else f"in [{minimum}, {maximum}]"
        raise bad_value(name, f"{what} {bounds}", number)
    return number


def positive(value, name: str, unit: str) -> float:
    """A real argument (int or float; not a bool or a str), finite and > 0."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise wrong_type(name, f"a number of {unit}", value)
    number = float(value)
    if not (math.isfinite(number) and number > 0.0):
        raise bad_value(name, f"a finite number > 0 {unit}", number)
    return number


def optional_positive(value, name: str, unit: str):
    return None if value is None else positive(value, name, unit)


def text(value, name: str, expected: str) -> str:
    if not isinstance(value, str):
        raise wrong_type(name, expected, value)
    return value


def flag(value, name: str) -> bool:
    if not isinstance(value, bool):
        raise wrong_type(name, "True or False", value)
    return value


def optional_callable(value, name: str, expected: str):
    if value is not None and not callable(value):
        raise wrong_type(name, expected, value)
    return value


def instance(value, name: str, kind: type, expected: str):
    if not isinstance(value, kind):
        raise wrong_type(name, expected, value)
    return value


def indices(value, name: str, count: int | None = None, what: str = "robot indices") -> list:
    """A sequence of distinct whole numbers >= 0 (below ``count`` when given)."""
    if isinstance(value, (str, bytes)) or not hasattr(value, "__iter__"):
        raise wrong_type(name, f"a sequence of {what}", value)
    out = []
    for k, item in enumerate(value):
        out.append(whole(item, f"{name}[{k}]", 0, None if count is None else count - 1, "a robot index"))
    if len(set(out)) != len(out):
        raise bad_value(name, f"distinct {what}", out)
    return out
