"""crosslink's own exceptions and the checks that raise them.

Every check at the public boundary raises a subclass of :class:`CrosslinkError`
(itself a :class:`ValueError`) whose message names the parameter, its value and
the valid range, so a command-line user or a dashboard can show it as it is.
"""

from __future__ import annotations

import math
import numbers
import pickle

__all__ = [
    "ComputationTimeout",
    "CrosslinkError",
    "IntegrationError",
    "InvalidParameterError",
    "NoSolutionError",
]


class CrosslinkError(ValueError):
    """Base class of every error crosslink raises on purpose."""


class InvalidParameterError(CrosslinkError):
    """A parameter is of the wrong type or outside its valid range.

    Parameters
    ----------
    parameter : str
        Name of the parameter, as the user gave it (e.g. ``"hollow_circle.t"``).
    value : object
        The offending value.
    valid : str
        The valid range, in words (e.g. ``"a finite number > 0 m"``).
    hint : str, optional
        How to fix it.
    """

    def __init__(self, parameter: str, value: object, valid: str, hint: str = ""):
        self.parameter = parameter
        self.value = value
        self.valid = valid
        self.hint = hint
        if value is None and parameter.startswith("--"):  # a flag not given, not "None"
            message = f"{parameter} is missing: it must be {valid}."
        else:
            message = f"{parameter} = {_show(value)} is invalid: must be {valid}."
        if hint:
            message += f" {hint}"
        super().__init__(message)

    def __reduce__(self) -> tuple[type, tuple[object, ...]]:
        # Rebuilt from the constructor's arguments, so the error crosses a process boundary
        # (the dashboard's worker processes) intact; the default would call it with the
        # message alone. A value that cannot be pickled travels as its repr.
        value = self.value
        try:
            pickle.dumps(value)
        except Exception:  # any failure to pickle: fall back to text
            value = _Shown(_show(value))
        return (type(self), (self.parameter, value, self.valid, self.hint))


class NoSolutionError(CrosslinkError):
    """An equation posed by the user (e.g. equal area) has no valid solution."""


class IntegrationError(CrosslinkError):
    """The forward dynamics failed or produced non-finite values."""


class ComputationTimeout(CrosslinkError):
    """A computation ran past its time limit and was stopped."""


class _Shown(str):
    """Text standing in for an unpicklable value; shown as it was, without quotes."""

    def __repr__(self) -> str:
        return str(self)


#: Longest value shown in a message [characters]; a longer repr is cut (a study result or
#: a 500-vertex polygon would fill a screen, and the message is meant as one line).
SHOWN_LIMIT = 120


def _show(value: object) -> str:
    if isinstance(value, float):
        if not math.isfinite(value):
            return repr(value)
        text = f"{value:.6g}"
        # six digits that round to a whole number (0.9999999999 to "1") would show a value
        # the user did not give, and one inside a range that refuses it
        return repr(value) if float(text).is_integer() and not value.is_integer() else text
    text = repr(value)
    if len(text) > SHOWN_LIMIT:
        text = f"{text[: SHOWN_LIMIT - 20]}… ({type(value).__name__}, cut)"
    return text


def check_number(
    parameter: str,
    value: object,
    *,
    low: float | None = None,
    high: float | None = None,
    low_open: bool = True,
    high_open: bool = False,
    unit: str = "",
) -> float:
    """Return ``value`` as a float, or raise if it is not a finite number in range.

    Parameters
    ----------
    parameter : str
        Name used in the error message.
    value : object
        The value to check; bools and non-numbers are rejected.
    low, high : float, optional
        Bounds of the valid interval.
    low_open, high_open : bool
        Whether each bound is excluded (default: ``low < value <= high``).
    unit : str
        Unit shown in the message, e.g. ``"m"``.

    Returns
    -------
    float
        The value, as a Python float.

    Raises
    ------
    InvalidParameterError
        If the value is not a real finite number inside the interval.
    """
    valid = _describe_range(low, high, low_open, high_open, unit)
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise InvalidParameterError(parameter, value, valid)
    try:
        x = float(value)
    except OverflowError:  # an int too large for a float
        raise InvalidParameterError(parameter, value, valid) from None
    if not math.isfinite(x):
        raise InvalidParameterError(parameter, x, valid)
    if low is not None and (x < low or (low_open and x == low)):
        raise InvalidParameterError(parameter, x, valid)
    if high is not None and (x > high or (high_open and x == high)):
        raise InvalidParameterError(parameter, x, valid)
    return x


def check_progress(progress: object) -> None:
    """Raise unless ``progress`` is None or a callable, called as ``progress(done, total)``.

    Raises
    ------
    InvalidParameterError
        For anything else.
    """
    if progress is not None and not callable(progress):
        raise InvalidParameterError("progress", progress, "None or a callable(done, total)")


def check_choice(parameter: str, value: object, choices: tuple[str, ...]) -> str:
    """Return ``value`` if it is one of ``choices``, else raise naming them.

    Raises
    ------
    InvalidParameterError
        If the value is not one of the choices.
    """
    if not isinstance(value, str) or value not in choices:
        raise InvalidParameterError(parameter, value, "one of " + ", ".join(choices))
    return value


def _describe_range(
    low: float | None, high: float | None, low_open: bool, high_open: bool, unit: str
) -> str:
    u = f" {unit}" if unit else ""
    lo = None if low is None else f"{'>' if low_open else '>='} {low:g}{u}"
    hi = None if high is None else f"{'<' if high_open else '<='} {high:g}{u}"
    if lo and hi:
        return f"a finite number {lo} and {hi}"
    if lo or hi:
        return f"a finite number {lo or hi}"
    return "a finite number"
