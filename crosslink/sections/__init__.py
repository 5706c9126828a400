"""Link cross sections: the paper's six, a catalogue library and any polygon.

All quantities in SI: m, m², m⁴. The families register themselves in
:data:`SECTION_TYPES` (see :mod:`crosslink.sections.base` for the conventions):

``base``      :class:`Section`, its properties, the registry, the equal-area solver
``paper``     the paper's six (Table 2): solid and hollow circle, rectangle, trapezoid
``library``   I-beam, channel, tee, angle and rectangular tube (catalogue, outer sizes)
``polygon``   any polygon with holes (Green's theorem)
"""

from .base import (
    IN_PLANE_AXES,
    MAX_DIMENSION,
    MIN_DIMENSION,
    SECTION_TYPES,
    Section,
    SectionProperties,
    in_plane_moments,
    section_from_dimensions,
    solve_equal_area,
)
from .library import Angle, Channel, IBeam, RectangularTube, Tee
from .paper import (
    HollowCircle,
    HollowRectangle,
    HollowTrapezoid,
    SolidCircle,
    SolidRectangle,
    SolidTrapezoid,
)
from .polygon import MAX_HOLES, MAX_TOTAL_VERTICES, MAX_VERTICES, Polygon

__all__ = [
    "IN_PLANE_AXES",
    "MAX_DIMENSION",
    "MAX_HOLES",
    "MAX_TOTAL_VERTICES",
    "MAX_VERTICES",
    "MIN_DIMENSION",
    "SECTION_TYPES",
    "Angle",
    "Channel",
    "HollowCircle",
    "HollowRectangle",
    "HollowTrapezoid",
    "IBeam",
    "Polygon",
    "RectangularTube",
    "Section",
    "SectionProperties",
    "SolidCircle",
    "SolidRectangle",
    "SolidTrapezoid",
    "Tee",
    "in_plane_moments",
    "section_from_dimensions",
    "solve_equal_area",
]
