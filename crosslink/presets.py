"""The paper's tables as presets, and named materials.

All quantities in SI: m, kg, s, rad, kg/m³.

References
----------
B. Naveen and B. K. Rout, "Performance Evaluation of Manipulators with Links of
Different Cross Sections", Materials Today: Proceedings 4 (2017) 1778-1787,
doi:10.1016/j.matpr.2017.02.020. Table 2 (sections) and Table 3 (cases).
"""

from __future__ import annotations

import math
from types import MappingProxyType
from typing import TYPE_CHECKING

from .case import Case
from .errors import check_choice
from .sections import (
    SECTION_TYPES,
    HollowCircle,
    HollowRectangle,
    HollowTrapezoid,
    Polygon,
    Section,
    SolidCircle,
    SolidRectangle,
    SolidTrapezoid,
)

if TYPE_CHECKING:
    from .control import JointMotion
    from .spatial import SectionArm

__all__ = [
    "MATERIALS",
    "PAPER_AREA",
    "PAPER_CASES",
    "PAPER_SECTIONS",
    "SIX_AXIS_TARGETS",
    "case_label",
    "example_section",
    "six_axis_arm",
    "six_axis_motion",
]

#: The common area of the paper's sections, π (0.02 m)² [m²].
PAPER_AREA = math.pi * 0.02**2

#: Table 2: the six equal-area sections (INNER dimensions for the hollow ones) [m].
PAPER_SECTIONS: MappingProxyType[str, Section] = MappingProxyType(
    {
        "solid_circle": SolidCircle(r=0.02),
        "hollow_circle": HollowCircle(r=0.015, t=0.01),
        "solid_rectangle": SolidRectangle(a=0.04, b=0.03142),
        "hollow_rectangle": HollowRectangle(a=0.04, b=0.0527, t=0.006),
        "solid_trapezoid": SolidTrapezoid(a=0.06, b=0.03, h=0.0279),
        "hollow_trapezoid": HollowTrapezoid(a=0.05, b=0.025, h=0.017, t=0.008),
    }
)

#: Table 3: the four cases, θ from 0 to π/3.
PAPER_CASES: MappingProxyType[int, Case] = MappingProxyType(
    {
        1: Case(motion_time=0.5, payload_mass=5.0, gravity=9.81, theta_final=math.pi / 3),
        2: Case(motion_time=2.0, payload_mass=5.0, gravity=9.81, theta_final=math.pi / 3),
        3: Case(motion_time=0.5, payload_mass=0.0, gravity=0.0, theta_final=math.pi / 3),
        4: Case(motion_time=2.0, payload_mass=0.0, gravity=0.0, theta_final=math.pi / 3),
    }
)

#: Densities of common link materials [kg/m³] (typical handbook values).
MATERIALS: MappingProxyType[str, float] = MappingProxyType(
    {
        "steel": 7850.0,
        "aluminium": 2700.0,
        "titanium": 4430.0,
        "cfrp": 1600.0,
    }
)


def case_label(case: Case) -> str:
    """What tables call a case.

    Its :attr:`~crosslink.Case.name` if it has one; else the paper's case number ("1" to
    "4") if it is one of Table 3; else its parameters in SI, e.g.
    ``"T=3 m_p=5 g=9.81 θf=60°"`` (s, kg, m/s², and the angle in degrees, as a person
    reads it), so a custom case never takes a paper case's number.
    """
    if case.name:
        return case.name
    for number, paper in PAPER_CASES.items():
        if case == paper:
            return str(number)
    return (
        f"T={case.motion_time:g} m_p={case.payload_mass:g} g={case.gravity:g} "
        f"θf={math.degrees(case.theta_final):.6g}°"
    )


#: The polygon to start from: a triangle with a triangular hole [m].
EXAMPLE_POLYGON = Polygon(
    outer=((0.0, 0.0), (0.07, 0.0), (0.035, 0.06)),
    holes=(((0.025, 0.012), (0.045, 0.012), (0.035, 0.03)),),
)


def example_section(kind: str) -> Section:
    """A section of the family ``kind`` to start from.

    The paper's Table 2 section for its six families, the family's
    :attr:`~crosslink.Section.example` for the catalogue ones and
    :data:`EXAMPLE_POLYGON` for a polygon.

    Raises
    ------
    InvalidParameterError
        If ``kind`` is not a registered family.
    """
    check_choice("section", kind, tuple(SECTION_TYPES))
    if kind in PAPER_SECTIONS:
        return PAPER_SECTIONS[kind]
    cls = SECTION_TYPES[kind]
    if cls is Polygon:
        return EXAMPLE_POLYGON
    return cls(**cls.example)


#: The six-axis arm's move (:func:`six_axis_motion`): each joint from 0 to its angle [rad].
SIX_AXIS_TARGETS = (0.6, -0.5, 0.8, -0.4, 0.5, 0.3)


def six_axis_motion() -> JointMotion:
    """:func:`six_axis_arm`'s move: every joint from 0 to :data:`SIX_AXIS_TARGETS` in 1 s."""
    from .control import JointMotion

    return JointMotion(SIX_AXIS_TARGETS, motion_time=1.0, name="six-axis move")


def six_axis_arm() -> SectionArm:
    """A six-axis arm of a collaborative arm's sizes, each link an aluminium tube.

    Its standard DH table has the proportions of a 5 kg-payload collaborative arm (the
    UR5's published kinematics: d₁ = 0.089159, a₂ = −0.425, a₃ = −0.39225, d₄ = 0.10915,
    d₅ = 0.09465, d₆ = 0.0823 m; α = (π/2, 0, 0, π/2, −π/2, 0)); its bodies are crosslink's
    own choice, stated here, not that arm's published masses:

    * links 1 and 2: aluminium tubes of 45 mm outer radius, 5 and 4 mm wall; link 3: 35 mm,
      3 mm; the wrist links 4–6: 30 mm, 3 mm (:class:`~crosslink.sections.HollowCircle`
      takes the inner radius r and the wall t);
    * the motors of joints 2 to 6 as point masses at the end of the link before them
      (3.0, 2.0, 1.0, 0.8 and 0.6 kg), and each joint's reflected rotor inertia G² J_m
      (0.6 kg·m² for joints 1–3, 0.1 for 4–6: a 100:1 gear on a 60 µkg·m² rotor, and on a
      10 µkg·m² one);
    * a 2 kg payload at the tool point, gravity along −z of the base.

    Its move is :func:`six_axis_motion`.
    """
    from .spatial import SectionArm, SectionLink

    tube = {1: HollowCircle(r=0.040, t=0.005), 2: HollowCircle(r=0.041, t=0.004),
            3: HollowCircle(r=0.032, t=0.003), 4: HollowCircle(r=0.027, t=0.003)}  # fmt: skip
    rows = ((0.0, math.pi / 2, 0.089159, 1, 3.0, 0.6), (-0.425, 0.0, 0.0, 2, 2.0, 0.6),
            (-0.39225, 0.0, 0.0, 3, 1.0, 0.6), (0.0, math.pi / 2, 0.10915, 4, 0.8, 0.1),
            (0.0, -math.pi / 2, 0.09465, 4, 0.6, 0.1), (0.0, 0.0, 0.0823, 4, 0.0, 0.1))  # fmt: skip
    links = tuple(SectionLink(a, alpha, d, tube[k], material="aluminium",
                              lumped=((motor, (0.0, 0.0, 0.0)),) if motor else (),
                              armature=armature)
                  for a, alpha, d, k, motor, armature in rows)  # fmt: skip
    return SectionArm(links, payload_mass=2.0, gravity=(0.0, 0.0, -9.81))
