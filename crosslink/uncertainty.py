"""Tolerance bands and the worst-case design of the paper.

A tolerance band is given as two signed fractions of a parameter's nominal value,
``lower <= upper`` (e.g. ``Band(-0.001, 0.001)`` for ±0.1 %, ``Band(0, 0.002)`` for
+0.2 % / -0 %). Its centre is the mean μ of the parameter and its half-width spans
``sigma_level`` standard deviations (default 3: "tolerance = 3σ"). The worst-case
technique puts each parameter at μ ± ``worst_case_level`` σ (default 3, so with the
defaults the corners are the band's edges) and runs every one of the 2^n combinations.
"""

from __future__ import annotations

import dataclasses
import fnmatch
import itertools
import math
import re
from collections.abc import Iterable, Mapping, Sequence

import numpy as np

from .drawing import Spec, format_spec, parse_spec
from .errors import InvalidParameterError, check_number

__all__ = [
    "DRAWING_KEYS",
    "JOINT_ERRORS",
    "MAX_WORST_CASE_PARAMETERS",
    "Band",
    "JointErrors",
    "Tolerances",
    "check_worst_case",
    "drawing_from_text",
    "drawing_keys",
    "drawing_text",
    "is_joint_angle",
    "worst_case_design",
    "worst_case_levels",
]

#: Most parameters a worst-case design accepts (2^n runs).
MAX_WORST_CASE_PARAMETERS = 16


@dataclasses.dataclass(frozen=True)
class Band:
    """A tolerance band as signed fractions of the nominal value.

    Parameters
    ----------
    lower : float
        Lower deviation [fraction of nominal], in (-1, 1).
    upper : float
        Upper deviation [fraction of nominal], in [lower, 1).
    """

    lower: float = -0.001
    upper: float = 0.001

    def __post_init__(self) -> None:
        lower = check_number("band.lower", self.lower, low=-1.0, high=1.0, high_open=True)
        upper = check_number("band.upper", self.upper, low=-1.0, high=1.0, high_open=True)
        if upper < lower:
            raise InvalidParameterError(
                "band.upper",
                upper,
                f">= the lower deviation {lower:g}",
                "Give the band as LOWER UPPER, e.g. -0.001 0.001.",
            )
        object.__setattr__(self, "lower", lower)
        object.__setattr__(self, "upper", upper)

    @classmethod
    def symmetric(cls, tolerance: float) -> Band:
        """±``tolerance`` [fraction], in [0, 1)."""
        tol = check_number(
            "tolerance", tolerance, low=0.0, high=1.0, low_open=False, high_open=True
        )
        return cls(-tol, tol)

    @property
    def centre(self) -> float:
        """Centre of the band, the parameter's mean offset [fraction]."""
        return (self.lower + self.upper) / 2

    @property
    def half_width(self) -> float:
        """Half-width of the band [fraction]."""
        return (self.upper - self.lower) / 2


#: The angle errors of a joint, in the order of its parameters (``joint1.offset``, ...).
JOINT_ERRORS = ("offset", "encoder", "backlash")


def is_joint_angle(name: str) -> bool:
    """Whether a parameter is a joint's own angle error [rad] (``joint1.offset``, …).

    >>> is_joint_angle("joint2.encoder"), is_joint_angle("joint2.torque")
    (True, False)
    """
    head, _, tail = name.partition(".")
    return head.startswith("joint") and tail in JOINT_ERRORS


#: Largest zero offset or backlash a joint takes [rad] (10°).
MAX_JOINT_ANGLE = math.pi / 18
#: Fewest encoder counts per turn a joint takes (0: a perfect encoder).
MIN_COUNTS = 16


@dataclasses.dataclass(frozen=True)
class JointErrors:
    """A joint's own angle errors, besides its torque error.

    Each is an error of the joint's angle against the angle the drive believes: the arm's
    true joint angle at the end of the motion is the one the dynamics give plus these
    errors, so the tip is computed there. Open loop, the arm starts where the joint's
    sensor says it is; under PD, the loop brings the sensed angle to its target: either way
    a sensed angle error passes straight to the tip. Their effect on the dynamics (gravity
    at an angle off by the error, second order in it) is left out.

    Parameters
    ----------
    offset : float
        Zero offset (calibration): the band ± [rad] of a normal error, centred, σ =
        offset / σ-level, as every other band (default 0: calibrated). At most 10°.
    counts : int
        Encoder counts per turn (default 0: a perfect encoder). Quantisation: the sensed
        angle is off by a uniform error within ±½ count, ±π/counts [rad]. At least 16.
    backlash : float
        Dead band of the joint's gear [rad] (default 0: none): the output rests anywhere
        within it, a uniform error within ±backlash/2 (which flank the load presses
        against is not modelled). At most 10°.
    scale : float
        Every band above times this [–] (default 1; a sweep's tolerance level), in (0, 100].
    """

    offset: float = 0.0
    counts: int = 0
    backlash: float = 0.0
    scale: float = 1.0

    def __post_init__(self) -> None:
        check_number("joint.scale", self.scale, low=0.0, high=100.0)
        for name in ("offset", "backlash"):
            value = check_number(f"joint.{name}", getattr(self, name), low=0.0,
                                 high=MAX_JOINT_ANGLE, low_open=False, unit="rad")  # fmt: skip
            object.__setattr__(self, name, value)
        counts = self.counts
        if (isinstance(counts, bool) or not isinstance(counts, int)
                or not (counts == 0 or MIN_COUNTS <= counts <= 2**32)):  # fmt: skip
            raise InvalidParameterError(
                "joint.counts", counts, f"0 (a perfect encoder) or an integer from "
                f"{MIN_COUNTS} to 2^32 counts per turn",
            )  # fmt: skip

    def bands(self) -> list[tuple[str, Band, bool]]:
        """(error, band [rad], uniform) of each error the joint has (:data:`JOINT_ERRORS`)."""
        out = []
        k = self.scale
        if self.offset > 0:
            out.append(("offset", Band(-self.offset * k, self.offset * k), False))
        if self.counts:
            q = math.pi / self.counts * k
            out.append(("encoder", Band(-q, q), True))
        if self.backlash > 0:
            half = self.backlash / 2 * k
            out.append(("backlash", Band(-half, half), True))
        return out


@dataclasses.dataclass(frozen=True)
class Tolerances:
    """Tolerance bands of the uncertain parameters and how to read them.

    Parameters
    ----------
    dimension : Band
        Band of every section dimension (default ±0.1 %).
    length : Band
        Band of the link length (default ±0.1 %).
    torque : Band
        Band of the joint torque error (default ±0.2 %); see ``torque_error`` in
        :class:`crosslink.StudyOptions` for what it is a fraction of.
    youngs_modulus : Band or None
        Band of the link's Young's modulus E (default None: E is certain, the paper's
        parameters and runs). E moves the tip only through the link's deflection, so a band
        needs ``elastic=True`` in :class:`crosslink.StudyOptions`; it then adds one uncertain
        parameter, ``youngs_modulus``, and doubles the worst-case runs.
    sigma_level : float
        How many standard deviations the band's half-width spans (default 3).
    worst_case_level : float
        The worst-case corners sit at μ ± ``worst_case_level`` σ (default 3).
    drawing : mapping or tuple of (key, Spec or str), optional
        Bands as a drawing gives them, overriding the fractions above for the parameters
        their keys name (:data:`DRAWING_KEYS`): e.g. ``{"dimension": "IT9",
        "link1.t": "±0.05 mm", "length": "ISO 2768-m"}``. Text is read by
        :func:`crosslink.drawing.parse_spec`; a band in mm or as a grade becomes a fraction
        of each parameter's own nominal size. The most specific key wins:
        ``link1.t`` over ``link1.dimension`` over ``t`` over ``dimension``, and
        ``link1.length`` over ``length``, ``joint1.torque`` over ``torque``; a torque's band
        is a fraction of the command or ± N·m (``"±0.5 N·m"``: an offset of the command,
        :meth:`torque_offset`). Stored sorted by key, so equal drawings hash alike. Default
        none: the paper's bands.
    worst_case : tuple of str, optional
        The parameters the worst case varies, by name or pattern (``fnmatch``'s ``*`` and
        ``?``: ``("link2.*", "joint*.torque")``); the others stay at their means, so the
        design has 2^k corners for the k parameters named, within the cap of
        2^:data:`MAX_WORST_CASE_PARAMETERS`. Default None: every parameter (the paper's
        technique). The sampling methods sample every parameter whatever it says.
    """

    dimension: Band = Band(-0.001, 0.001)
    length: Band = Band(-0.001, 0.001)
    torque: Band = Band(-0.002, 0.002)
    sigma_level: float = 3.0
    worst_case_level: float = 3.0
    youngs_modulus: Band | None = None
    drawing: tuple[tuple[str, Spec], ...] = ()
    joints: tuple[JointErrors, ...] = ()
    worst_case: tuple[str, ...] | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "drawing", _drawing(self.drawing))
        if self.worst_case is not None:
            chosen = (tuple(self.worst_case) if isinstance(self.worst_case, list | tuple)
                      else self.worst_case)  # fmt: skip
            valid = (isinstance(chosen, tuple) and 1 <= len(chosen) <= 100
                     and all(isinstance(c, str) and 0 < len(c) <= 100 for c in chosen))
            if not valid:
                raise InvalidParameterError(
                    "tolerances.worst_case", self.worst_case, "None (every parameter) or 1 "
                    "to 100 parameter names or patterns, e.g. ('link2.*', 'joint*.torque')")
            object.__setattr__(self, "worst_case", chosen)
        joints = tuple(self.joints) if isinstance(self.joints, list | tuple) else self.joints
        if (not isinstance(joints, tuple) or len(joints) > 6
                or not all(isinstance(j, JointErrors) for j in joints)):  # fmt: skip
            raise InvalidParameterError("tolerances.joints", self.joints, "a tuple of "
                                        "JointErrors: none, one for every joint, or one per "
                                        "joint")  # fmt: skip
        object.__setattr__(self, "joints", joints)
        for name in ("dimension", "length", "torque"):
            if not isinstance(getattr(self, name), Band):
                raise InvalidParameterError(f"tolerances.{name}", getattr(self, name), "a Band")
        if self.youngs_modulus is not None and not isinstance(self.youngs_modulus, Band):
            raise InvalidParameterError(
                "tolerances.youngs_modulus", self.youngs_modulus, "a Band or None (E certain)"
            )
        for name in ("sigma_level", "worst_case_level"):
            value = check_number(name, getattr(self, name), low=0.0, high=10.0)
            object.__setattr__(self, name, value)
        for name in ("dimension", "length", "torque", "youngs_modulus"):
            if getattr(self, name) is None:
                continue
            low, high = self.corner_fractions(getattr(self, name))
            if low <= -1 or high >= 1:
                raise InvalidParameterError(
                    "worst_case_level",
                    self.worst_case_level,
                    f"small enough that the {name} corners stay within ±100 % "
                    f"(they reach {low:+.3g} and {high:+.3g})",
                    "Lower worst_case_level, raise sigma_level or narrow the band.",
                )

    def band_for(self, kind: str, name: str, nominal: float, link: int = 1) -> Band:
        """The band of one parameter: its :attr:`drawing` entry, else the fraction above.

        Parameters
        ----------
        kind : str
            ``"dimension"``, ``"length"`` or ``"torque"``.
        name : str
            The dimension's name (``"t"``); ignored for the others.
        nominal : float
            The parameter's nominal value [m]; for a torque error, the joint's peak nominal
            torque [N·m] where its band is in N·m (:meth:`torque_offset`), else unused.
        link : int
            The link (or joint) it belongs to, 1-based.

        Raises
        ------
        InvalidParameterError
            Naming the drawing's key, when its band leaves ±100 % of the nominal size at
            the worst-case corners, or cannot be read for that size.
        """
        entry = self.drawing_for(kind, name, link)
        if entry is None:
            return getattr(self, kind)
        key, spec = entry
        if kind == "torque" and spec.is_length:
            raise InvalidParameterError(f"tolerance {key}", format_spec(spec), "a fraction of "
                                        "the command (e.g. ±0.2 %) or a torque (±0.5 N·m): a "
                                        "torque error has no length")  # fmt: skip
        if kind != "torque" and spec.kind == "torque":
            raise InvalidParameterError(f"tolerance {key}", format_spec(spec), "a length's "
                                        "band: a fraction, mm or µm, an IT grade or an ISO "
                                        "2768 class (N·m is a torque's)")  # fmt: skip
        if kind == "torque" and spec.kind == "torque":
            where = f"{key} (a peak nominal torque of {nominal:.6g} N·m)"
        else:
            where = f"{key} (a size of {nominal * 1e3:.6g} mm)" if kind != "torque" else key
        try:
            low, high = spec.fractions(nominal)
        except InvalidParameterError as err:
            raise InvalidParameterError(where, format_spec(spec), err.valid,
                                        err.hint) from None  # fmt: skip
        newton = kind == "torque" and spec.kind == "torque"
        if not -1 < low <= high < 1:
            raise InvalidParameterError(
                where, format_spec(spec), f"a torque within ±{nominal:.4g} N·m, the joint's "
                "peak nominal torque" if newton else "a band within ±100 % of the size (it "
                f"spans {low * 100:+.4g} % to {high * 100:+.4g} %)", "Narrow the band.",
            )  # fmt: skip
        band = Band(low, high)
        low, high = self.corner_fractions(band)
        if low <= -1 or high >= 1:
            reach = (f"{low * nominal:+.4g} and {high * nominal:+.4g} N·m, beyond the joint's "
                     f"peak nominal torque ±{nominal:.4g} N·m" if newton else
                     f"{low:+.3g} and {high:+.3g} of the size")  # fmt: skip
            raise InvalidParameterError(
                where, format_spec(spec), "a band whose worst-case corners stay within ±100 % "
                f"of its reference (they reach {reach})", "Narrow the band.",
            )  # fmt: skip
        return band

    def torque_offset(self, joint: int = 1) -> bool:
        """Whether joint ``joint``'s torque error is given in N·m (its drawing entry).

        Such a joint's error is an offset of the command, τ = τ_nom + δ, whatever
        ``torque_error`` says; its band is carried as a fraction of the joint's peak nominal
        torque max|τ_nom| over the motion (the ``"peak"`` model's form, which is exactly that
        offset: δ max|τ_nom| [N·m]).
        """
        entry = self.drawing_for("torque", "torque", joint)
        return entry is not None and entry[1].kind == "torque"

    def joint_bands(self, joints: int) -> list[tuple[str, Band, bool]]:
        """(name, band [rad], uniform) of every joint's angle errors, joint by joint.

        Names ``joint1.offset``, ``joint1.encoder``, ``joint1.backlash``, ``joint2...``:
        only the errors a joint has.

        Raises
        ------
        InvalidParameterError
            If :attr:`joints` holds neither one entry (for every joint) nor ``joints``.
        """
        if not self.joints:
            return []
        if len(self.joints) not in (1, joints):
            raise InvalidParameterError("tolerances.joints", f"{len(self.joints)} entries",
                                        f"1 (for every joint) or {joints} (one per joint) "
                                        f"for an arm of {joints}")  # fmt: skip
        every = self.joints * joints if len(self.joints) == 1 else self.joints
        return [(f"joint{k}.{name}", band, uniform) for k, j in enumerate(every, 1)
                for name, band, uniform in j.bands()]  # fmt: skip

    def corners_of(self, band: Band, uniform: bool) -> tuple[float, float]:
        """The worst-case levels of a band: μ ∓ kσ, or a uniform error's band edges."""
        return (band.lower, band.upper) if uniform else self.corner_fractions(band)

    def drawing_for(self, kind: str, name: str, link: int = 1) -> tuple[str, Spec] | None:
        """The :attr:`drawing` entry (key, spec) that gives one parameter its band, if any."""
        if not self.drawing:
            return None
        given = dict(self.drawing)
        key = next((k for k in drawing_keys(kind, name, link) if k in given), None)
        return None if key is None else (key, given[key])

    def check_drawing(self, parameters: Iterable[tuple[str, str, int]]) -> None:
        """Raise if a :attr:`drawing` key names none of ``parameters`` (kind, name, link).

        Raises
        ------
        InvalidParameterError
            Naming the key and the keys the study's parameters answer to.
        """
        known: dict[str, None] = {}
        for kind, name, link in parameters:
            known.update(dict.fromkeys(drawing_keys(kind, name, link)))
        for key, spec in self.drawing:
            if key not in known:
                raise InvalidParameterError(
                    f"tolerance {key}", format_spec(spec), "given for a parameter of the "
                    "study: one of " + ", ".join(known),
                )  # fmt: skip

    def scaled(self, level: float) -> Tolerances:
        """Every band times ``level`` [–] (a sweep's tolerance level)."""

        def times(b: Band | None) -> Band | None:
            return None if b is None else Band(b.lower * level, b.upper * level)

        bands = {f: times(getattr(self, f)) for f in ("dimension", "length", "torque",
                                                      "youngs_modulus")}  # fmt: skip
        drawing = tuple((k, dataclasses.replace(v, scale=v.scale * level))
                        for k, v in self.drawing)  # fmt: skip
        joints = tuple(dataclasses.replace(j, scale=j.scale * level) for j in self.joints)
        return dataclasses.replace(self, **bands, drawing=drawing, joints=joints)

    def sigma(self, band: Band) -> float:
        """Standard deviation of a parameter with this band [fraction of nominal]."""
        return band.half_width / self.sigma_level

    def corner_fractions(self, band: Band) -> tuple[float, float]:
        """The worst-case levels μ ∓ k σ of a band [fractions of nominal]."""
        spread = self.worst_case_level * self.sigma(band)
        return band.centre - spread, band.centre + spread


#: The forms of a :attr:`Tolerances.drawing` key, in words.
DRAWING_KEYS = ("dimension, length, torque, a dimension's name (t), linkK.<dimension>, "
                "linkK.dimension, linkK.length or jointK.torque")  # fmt: skip
_KEY = re.compile(r"^(?:dimension|length|torque|[A-Za-z_]\w{0,31}|link[1-9]\.(?:dimension|length|"
                  r"[A-Za-z_]\w{0,31})|joint[1-9]\.torque)$")  # fmt: skip
_MAX_DRAWING = 64


def drawing_keys(kind: str, name: str, link: int) -> tuple[str, ...]:
    """The :attr:`Tolerances.drawing` keys that apply to one parameter, most specific first."""
    if kind == "dimension":
        return (f"link{link}.{name}", f"link{link}.dimension", name, "dimension")
    if kind == "length":
        return (f"link{link}.length", "length")
    return (f"joint{link}.torque", "torque")


def drawing_from_text(text: str) -> tuple[tuple[str, Spec], ...]:
    """A drawing written as ``"dimension=IT9; link1.t=±0.05mm"`` (``;``, ``,`` or new lines
    between entries), checked and sorted as :attr:`Tolerances.drawing` keeps it.

    Raises
    ------
    InvalidParameterError
        Naming the entry that is not ``KEY=TOL``, its key or its tolerance.
    """  # noqa: D205
    if not isinstance(text, str) or len(text) > 2000:
        raise InvalidParameterError("tolerances", text, "text of at most 2000 characters")
    pairs = []
    # a comma separates entries only before the next KEY=, so that 0,05 stays one number
    for item in re.split(r"[;\n]|,(?=\s*[A-Za-z_][\w.]*\s*=)", text):
        if not item.strip():
            continue
        key, sep, tol = item.partition("=")
        if not sep or not key.strip():
            raise InvalidParameterError("tolerance entry", item.strip(), "KEY=TOL, e.g. "
                                        "link1.t=±0.05mm or dimension=IT9")  # fmt: skip
        pairs.append((key.strip(), tol.strip()))
    return _drawing(pairs)


def drawing_text(drawing: tuple[tuple[str, Spec], ...]) -> str:
    """:func:`drawing_from_text`'s text of a drawing (``"dimension=IT9; t=±0.05 mm"``)."""
    return "; ".join(f"{key}={format_spec(spec)}" for key, spec in drawing)


def _drawing(given: object) -> tuple[tuple[str, Spec], ...]:
    """A drawing's entries as sorted (key, Spec) pairs, each key and spec checked."""
    if isinstance(given, Mapping):
        items = list(given.items())
    elif isinstance(given, tuple | list):
        items = list(given)
    else:
        raise InvalidParameterError("tolerances.drawing", given, "a mapping of key to tolerance")
    if len(items) > _MAX_DRAWING:
        raise InvalidParameterError("tolerances.drawing", f"{len(items)} entries",
                                    f"at most {_MAX_DRAWING}")  # fmt: skip
    out: dict[str, Spec] = {}
    for item in items:
        if not (isinstance(item, tuple | list) and len(item) == 2):
            raise InvalidParameterError("tolerances.drawing", item, "(key, tolerance) pairs")
        key, spec = item
        if not isinstance(key, str) or not _KEY.match(key) or key == "youngs_modulus":
            raise InvalidParameterError("tolerance key", key, DRAWING_KEYS)
        if key in out:
            shown = format_spec(spec) if isinstance(spec, Spec) else spec
            raise InvalidParameterError(f"tolerance {key}", shown, "given once")
        out[key] = spec if isinstance(spec, Spec) else parse_spec(spec, f"tolerance {key}")
    return tuple(sorted(out.items()))


def check_worst_case(names: Iterable[str]) -> None:
    """Raise unless the worst case of these parameters fits the cap of 2^16 runs.

    Raises
    ------
    InvalidParameterError
        Naming the count, the cap and what to leave out.
    """
    names = list(names)
    if len(names) > MAX_WORST_CASE_PARAMETERS:
        joints = [n for n in names if n.partition(".")[2] in JOINT_ERRORS]
        raise InvalidParameterError(
            "uncertain parameters", f"{len(names)} (2^{len(names)} worst-case runs)",
            f"at most {MAX_WORST_CASE_PARAMETERS} for the worst case",
            ("Leave out some of the joints' errors (" + ", ".join(joints) + "), or "
             if joints else "Fewer links or dimensions, or ")
            + "use a sampling method (Monte Carlo, Sobol', unscented, linear) instead.",
        )  # fmt: skip


def worst_case_design(names: Sequence[str], low: np.ndarray, high: np.ndarray,
                      chosen: Sequence[str] | None = None) -> tuple[np.ndarray, np.ndarray]:
    """The worst-case design: each run's coded levels and band fractions, shape (2^k, p).

    Every parameter at its ``low`` or ``high`` corner fraction (:meth:`Tolerances.corners_of`)
    in every combination; with ``chosen`` (names or ``fnmatch`` patterns,
    :attr:`Tolerances.worst_case`), only the k parameters they name, the others at level 0
    and the middle of their corners, their mean.

    Raises
    ------
    InvalidParameterError
        For a pattern that names no parameter, or more than the cap's parameters.
    """
    names = list(names)
    if chosen is None:
        check_worst_case(names)
        levels = worst_case_levels(len(names))
        return levels, np.where(levels < 0, low, high)
    picked = [k for k, name in enumerate(names) if any(fnmatch.fnmatchcase(name, c)
                                                       for c in chosen)]  # fmt: skip
    for c in chosen:
        if not any(fnmatch.fnmatchcase(name, c) for name in names):
            raise InvalidParameterError(
                "tolerances.worst_case", c, "a name or pattern of this arm's parameters: "
                + ", ".join(names))  # fmt: skip
    check_worst_case([names[k] for k in picked])
    levels = np.zeros((2 ** len(picked), len(names)))
    levels[:, picked] = worst_case_levels(len(picked))
    middle = (np.asarray(low) + np.asarray(high)) / 2
    return levels, np.where(levels < 0, low, np.where(levels > 0, high, middle))


def worst_case_levels(n_parameters: int) -> np.ndarray:
    """All 2^n combinations of the coded levels -1 and +1, shape ``(2**n, n)``.

    The first parameter varies slowest, as in ``itertools.product``.

    Raises
    ------
    InvalidParameterError
        If ``n_parameters`` is not an integer in [1, MAX_WORST_CASE_PARAMETERS].
    """
    if (
        isinstance(n_parameters, bool)
        or not isinstance(n_parameters, int)
        or not 1 <= n_parameters <= MAX_WORST_CASE_PARAMETERS
    ):
        raise InvalidParameterError(
            "n_parameters",
            n_parameters,
            f"an integer from 1 to {MAX_WORST_CASE_PARAMETERS} (2^n runs)",
        )
    return np.array(list(itertools.product((-1.0, 1.0), repeat=n_parameters)))
