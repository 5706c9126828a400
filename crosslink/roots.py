"""The root of a scalar equation on a bracket: SciPy's ``brentq``, imported when first used.

``scipy.optimize`` takes about 0.3 s to import; a section's equal-area solve and a beam's
frequency need it, ``import crosslink`` (a command's ``--help``, the dashboard's first page)
does not.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

__all__ = ["brentq"]


def brentq(f: Callable[[float], float], a: float, b: float, *, xtol: float, rtol: float
           ) -> float:  # fmt: skip
    """:func:`scipy.optimize.brentq` as called here (``full_output=False``): the root.

    Parameters
    ----------
    f : callable
        Continuous on [a, b], with f(a) and f(b) of opposite signs.
    a, b : float
        The bracket [in f's argument's units].
    xtol, rtol : float
        Absolute [as a, b] and relative [–] tolerances of the root.
    """
    from scipy import optimize

    # SciPy's annotations take numpy float64 tolerances and allow full_output's tuple
    solve: Any = optimize.brentq
    return solve(f, a, b, xtol=xtol, rtol=rtol)
