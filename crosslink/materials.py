"""Link materials: density, Young's modulus and yield strength, each with its source.

All quantities in SI: kg/m³, Pa. The values are typical handbook values for one common
grade of each material; a design of your own should use its supplier's figures (any
:class:`Material` can be made with custom values).

Sources
-------
* steel -- structural carbon steel ASTM A36: ρ 7850 kg/m³, E 200 GPa, yield 250 MPa
  (ASTM A36/A36M, minimum yield 36 ksi; E and ρ as in MatWeb's "ASTM A36 Steel, bar").
* aluminium -- 6061-T6: ρ 2700 kg/m³, E 68.9 GPa, yield 276 MPa (ASM Aerospace
  Specification Metals, "Aluminum 6061-T6; 6061-T651", after ASM Handbook vol. 2).
* titanium -- Ti-6Al-4V (grade 5), annealed: ρ 4430 kg/m³, E 113.8 GPa, yield 880 MPa
  (ASM Aerospace Specification Metals, "Titanium Ti-6Al-4V (Grade 5), Annealed").
* cfrp -- a quasi-isotropic carbon/epoxy laminate: ρ 1600 kg/m³, E 70 GPa, strength
  600 MPa, at the low end of the ranges M. F. Ashby gives for "CFRP, epoxy matrix
  (isotropic)" (E 69-150 GPa, strength 550-1050 MPa; *Materials Selection in Mechanical
  Design*, 4th ed., data sheets). A laminate does not yield: its "yield strength" here is
  its failure strength, so its safety factor is to failure, and E depends on the lay-up.

The densities are those crosslink has always used for these names
(:data:`crosslink.MATERIALS`), so naming a material changes no rigid-body result.
"""

from __future__ import annotations

import dataclasses
from types import MappingProxyType

from .errors import InvalidParameterError, check_number

__all__ = ["MAX_DENSITY", "MIN_DENSITY", "NAMED_MATERIALS", "Material", "material"]

#: Lightest accepted density [kg/m³] (an aerogel is ~1): below it a link's mass and ρA l⁴
#: underflow in the beam measures.
MIN_DENSITY = 1e-3
#: Densest accepted material [kg/m³] (osmium is 22 590).
MAX_DENSITY = 50_000.0

#: Stiffest accepted Young's modulus [Pa] (diamond is ~1.2e12).
MAX_MODULUS = 2e12
#: Strongest accepted yield strength [Pa].
MAX_STRENGTH = 1e11


@dataclasses.dataclass(frozen=True)
class Material:
    """A link material.

    Parameters
    ----------
    name : str
        What tables call it.
    density : float
        ρ [kg/m³], in (0, 50 000].
    youngs_modulus : float
        E [Pa], in (0, 2e12].
    yield_strength : float
        Yield (or, for a composite, failure) strength [Pa], in (0, 1e11].
    """

    name: str
    density: float
    youngs_modulus: float
    yield_strength: float

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name.strip():
            raise InvalidParameterError("material.name", self.name, "a non-empty name")
        for field, high, unit in (("density", 50_000.0, "kg/m³"),
                                  ("youngs_modulus", MAX_MODULUS, "Pa"),
                                  ("yield_strength", MAX_STRENGTH, "Pa")):  # fmt: skip
            value = check_number(f"material.{field}", getattr(self, field), low=0.0, high=high,
                                 unit=unit)  # fmt: skip
            object.__setattr__(self, field, value)


#: The named materials (see the module's sources).
NAMED_MATERIALS: MappingProxyType[str, Material] = MappingProxyType(
    {
        "steel": Material("steel", 7850.0, 200e9, 250e6),
        "aluminium": Material("aluminium", 2700.0, 68.9e9, 276e6),
        "titanium": Material("titanium", 4430.0, 113.8e9, 880e6),
        "cfrp": Material("cfrp", 1600.0, 70e9, 600e6),
    }
)


def material(name_or_material: str | Material) -> Material:
    """A named material, or a :class:`Material` as it is.

    Raises
    ------
    InvalidParameterError
        For an unknown name.
    """
    if isinstance(name_or_material, Material):
        return name_or_material
    if not isinstance(name_or_material, str) or name_or_material not in NAMED_MATERIALS:
        valid = "one of " + ", ".join(NAMED_MATERIALS) + ", or a Material"
        raise InvalidParameterError("material", name_or_material, valid)
    return NAMED_MATERIALS[name_or_material]
