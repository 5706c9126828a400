"""Sensitivity of the link's pseudo-inertia matrix to its dimensions (paper Eq. 16-18).

All quantities in SI: m, kg, kg·m².

* TI = J22 + J33, the sum of the section's inertias ρ l (∫y²dA + ∫z²dA) [kg·m²];
* K = trace J = J11 + J22 + J33 + J44 (equal to the sum of J's eigenvalues; the entries
  mix kg·m² and kg, as in the paper);
* c_i = a_i ∂K/∂a_i, the normalised sensitivity of K to dimension a_i [same unit as K];
* L = √(Σ c_i²), the vector length of the sensitivities.

The derivatives are exact: ∂K/∂a_i by the complex step
``Im K(a_i (1 + i h)) / h`` with h = 1e-20, which has no subtractive cancellation
(J. R. R. A. Martins, P. Sturdza and J. J. Alonso, "The complex-step derivative
approximation", ACM TOMS 29 (2003) 245-262, doi:10.1145/838250.838251).
"""

from __future__ import annotations

import dataclasses
import functools

import numpy as np
import numpy.typing as npt

from .arm import pseudo_inertia
from .errors import InvalidParameterError, check_choice, check_number
from .sections import IN_PLANE_AXES, Section, in_plane_moments

__all__ = ["Sensitivity", "inertia_sensitivity"]

_STEP = 1e-20


@dataclasses.dataclass(frozen=True)
class Sensitivity:
    """Sensitivity measures of one section.

    Attributes
    ----------
    total_inertia : float
        TI = J22 + J33 [kg·m²].
    trace : float
        K = trace J [kg·m² + kg, as in the paper].
    eigenvalue_sum : float
        Sum of J's eigenvalues (equal to K up to round-off).
    coefficients : tuple of (str, float)
        ``(name, c_i)`` for each section dimension, then ``("link_length", c_l)``
        if included.
    vector_length : float
        L = √Σ c_i².
    """

    total_inertia: float
    trace: float
    eigenvalue_sum: float
    coefficients: tuple[tuple[str, float], ...]
    vector_length: float


def inertia_sensitivity(
    section: Section,
    link_length: float,
    density: float,
    payload_mass: float,
    in_plane_axis: str = "height",
    include_length: bool = False,
) -> Sensitivity:
    """TI, K, the normalised sensitivities c_i and their vector length L.

    Parameters
    ----------
    section : Section
        The cross section.
    link_length : float
        Link length l [m].
    density : float
        Density ρ [kg/m³].
    payload_mass : float
        Payload m_p [kg] (it enters K through J44 but no derivative).
    in_plane_axis : {"height", "width"}
        Which section direction lies in the plane of motion.
    include_length : bool
        Also give c_l = l ∂K/∂l (default False: dimensions only, as in the paper).

    Returns
    -------
    Sensitivity

    Raises
    ------
    InvalidParameterError
        If an argument is of the wrong type or out of range.

    Notes
    -----
    Results are cached: the cases of a study that share a payload share one computation.
    """
    if not isinstance(section, Section):
        raise InvalidParameterError("section", section, "a Section")
    if not isinstance(include_length, bool):
        raise InvalidParameterError("include_length", include_length, "True or False")
    return _inertia_sensitivity(
        section,
        check_number("link_length", link_length, low=0.0, unit="m"),
        check_number("density", density, low=0.0, unit="kg/m³"),
        check_number("payload_mass", payload_mass, low=0.0, low_open=False, unit="kg"),
        check_choice("in_plane_axis", in_plane_axis, IN_PLANE_AXES),
        include_length,
    )


@functools.lru_cache(maxsize=256)
def _inertia_sensitivity(
    section: Section,
    link_length: float,
    density: float,
    payload_mass: float,
    in_plane_axis: str,
    include_length: bool,
) -> Sensitivity:
    """:func:`inertia_sensitivity` on checked arguments, cached."""
    names = section.dimension_names()
    dims: npt.NDArray[np.complex128] = np.array([getattr(section, n) for n in names], dtype=complex)

    def trace_j(d: np.ndarray, l: complex) -> complex:
        props = section.formula(*d)
        i_y, i_z = in_plane_moments(props, in_plane_axis)
        return np.trace(pseudo_inertia(props[0], i_y, i_z, l, density, payload_mass))

    coefficients = []
    for k, name in enumerate(names):
        d = dims.copy()
        d[k] = d[k] * (1 + 1j * _STEP)
        coefficients.append((name, float(trace_j(d, link_length).imag / _STEP)))
    if include_length:
        c_l = trace_j(dims, link_length * (1 + 1j * _STEP)).imag / _STEP
        coefficients.append(("link_length", float(c_l)))
    props = section.formula(*dims.real)
    i_y, i_z = in_plane_moments(props, in_plane_axis)
    j = pseudo_inertia(props[0], i_y, i_z, link_length, density, payload_mass)
    return Sensitivity(
        total_inertia=float(j[1, 1] + j[2, 2]),
        trace=float(np.trace(j)),
        eigenvalue_sum=float(np.linalg.eigvalsh(j).sum()),
        coefficients=tuple(coefficients),
        vector_length=float(np.sqrt(sum(c * c for _, c in coefficients))),
    )
