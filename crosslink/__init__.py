"""crosslink: choose a robot arm link's cross section by how precisely the arm reaches.

A faithful implementation, and extension, of B. Naveen and B. K. Rout, "Performance
Evaluation of Manipulators with Links of Different Cross Sections", Materials Today:
Proceedings 4 (2017) 1778-1787, doi:10.1016/j.matpr.2017.02.020.

All quantities in SI: m, kg, s, rad, N·m.

Map of the package
------------------
``sections``     cross sections: the paper's six, a catalogue library, any polygon
``materials``    density, Young's modulus and yield strength, with sources
``beam``         the link as an elastic beam: EI, deflection, stress, first frequency
``arm``          pseudo-inertia matrix J, joint inertia M11, gravity torque G1
``planar``       planar arms of 1-3 links: M(q), C(q, q̇), G(q), tip, Jacobian (batched)
``multilink``    their worst-case study, open loop or under PD control
``trajectory``   the quintic joint trajectory
``case``         an operating case (motion time, payload, gravity, final angle)
``dynamics``     nominal torque and the batched open-loop forward dynamics
``uncertainty``  tolerance bands and the 2^n worst-case design
``metrics``      MPP, MPD and the performance ellipse
``propagation``  Monte Carlo, Sobol', unscented and first-order propagation
``sensitivity``  TI, K, the normalised sensitivities c_i and their length L
``study``        :func:`run_study`, its options and its result objects
``cost``         what a computation will cost before it runs (runs × solver evaluations)
``presets``      the paper's Table 2 and Table 3, and named materials
``paper``        the paper's stated findings, checked against a study
``figures``      Plotly figure builders (needs the ``app`` extra)
``export``       CSV text shared by the command line and the dashboard
``cli``          the ``crosslink`` command
"""

from . import beam, cost, materials, multilink, planar, propagation
from .beam import BeamMeasures, beam_measures
from .case import Case
from .dynamics import SolverOptions
from .errors import (
    ComputationTimeout,
    CrosslinkError,
    IntegrationError,
    InvalidParameterError,
    NoSolutionError,
)
from .materials import NAMED_MATERIALS, Material
from .metrics import EllipseMeasures, ellipse_measures, ellipse_outline
from .presets import MATERIALS, PAPER_AREA, PAPER_CASES, PAPER_SECTIONS
from .sections import (
    Angle,
    Channel,
    HollowCircle,
    HollowRectangle,
    HollowTrapezoid,
    IBeam,
    Polygon,
    RectangularTube,
    Section,
    SolidCircle,
    SolidRectangle,
    SolidTrapezoid,
    Tee,
    section_from_dimensions,
    solve_equal_area,
)
from .sensitivity import Sensitivity, inertia_sensitivity
from .study import (
    CaseResult,
    RunHistory,
    StudyOptions,
    StudyResult,
    Validity,
    run_history,
    run_study,
    sensitivity_table,
)
from .uncertainty import Band, JointErrors, Tolerances

__version__ = "0.1.0"

__all__ = [
    "MATERIALS",
    "NAMED_MATERIALS",
    "PAPER_AREA",
    "PAPER_CASES",
    "PAPER_SECTIONS",
    "Angle",
    "Band",
    "BeamMeasures",
    "Case",
    "CaseResult",
    "Channel",
    "ComputationTimeout",
    "CrosslinkError",
    "EllipseMeasures",
    "HollowCircle",
    "HollowRectangle",
    "HollowTrapezoid",
    "IBeam",
    "IntegrationError",
    "InvalidParameterError",
    "JointErrors",
    "Material",
    "NoSolutionError",
    "Polygon",
    "RectangularTube",
    "RunHistory",
    "Section",
    "Sensitivity",
    "SolidCircle",
    "SolidRectangle",
    "SolidTrapezoid",
    "SolverOptions",
    "StudyOptions",
    "StudyResult",
    "Tee",
    "Tolerances",
    "Validity",
    "__version__",
    "beam",
    "beam_measures",
    "cost",
    "ellipse_measures",
    "ellipse_outline",
    "inertia_sensitivity",
    "materials",
    "multilink",
    "planar",
    "propagation",
    "run_history",
    "run_study",
    "section_from_dimensions",
    "sensitivity_table",
    "solve_equal_area",
]
