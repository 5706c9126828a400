"""An arm of several links (or under feedback) on the dashboard: what the sidebar describes.

No Streamlit here: the worker processes (:mod:`dashboard.workers`) receive these objects.
"""

from __future__ import annotations

import dataclasses

import pandas as pd

import crosslink
import crosslink.cost
from crosslink import multilink, planar
from crosslink.control import Control, JointMotion
from crosslink.model import UncertainArm
from crosslink.presets import case_label
from crosslink.propagation import MethodResult, propagate_model


@dataclasses.dataclass(frozen=True)
class ArmInputs:
    """An arm other than the paper's: the links after the first, the targets, the control.

    Link 1 takes each compared section in turn, with the Conventions' length, material,
    density and orientation (those of the paper's link); the case gives the motion time,
    the payload, gravity and link 1's final angle.
    """

    others: tuple[planar.Link, ...]
    targets: tuple[float, ...]
    control: Control
    #: What the sidebar calls the sections of links 2, … (default their families).
    names: tuple[str, ...] = ()

    def name_of(self, k: int) -> str:
        """What the sidebar calls link ``k``'s section (``k`` ≥ 2)."""
        if len(self.names) == len(self.others):
            return self.names[k - 2]
        return self.others[k - 2].section.kind

    @property
    def n(self) -> int:
        """Number of links."""
        return 1 + len(self.others)

    def arm(
        self, section: crosslink.Section, case: crosslink.Case, options: crosslink.StudyOptions
    ) -> planar.PlanarArm:
        """The arm with ``section`` on link 1."""
        first = planar.Link(section, options.link_length, options.material, options.density,
                            options.in_plane_axis)  # fmt: skip
        return planar.PlanarArm((first, *self.others), case.payload_mass, case.gravity)

    def motion(self, case: crosslink.Case) -> JointMotion:
        """Every joint from 0 to its target in the case's motion time."""
        return JointMotion(self.targets, case.motion_time)

    def model(
        self, section: crosslink.Section, case: crosslink.Case, options: crosslink.StudyOptions,
        name: str = "",
    ) -> UncertainArm:  # fmt: skip
        """The uncertain arm with ``section`` on link 1 (:class:`crosslink.model.UncertainArm`),
        called ``name`` in tables (default the links' families joined by "+").
        """  # noqa: D205
        return UncertainArm.planar(self.arm(section, case, options), self.motion(case), options,
                                   self.control, name=name)  # fmt: skip


def probe(arm: ArmInputs, section: crosslink.Section, case: crosslink.Case,
          options: crosslink.StudyOptions, limit: float) -> int | None:  # fmt: skip
    """The solver evaluations one batch of the arm takes, or None past ``limit`` [s].

    :func:`crosslink.cost.probe_evaluations`, stopped if the probe alone takes longer than
    ``limit`` seconds. What the pages' admission of an arm's computation rests on: the
    probe costs at most ``limit``, and a batch of more runs costs more than its probe.
    """
    capped = dataclasses.replace(options, solver=dataclasses.replace(options.solver,
                                                                     time_limit=limit))
    try:
        return crosslink.cost.probe_evaluations(arm.model(section, case, capped))
    except crosslink.ComputationTimeout:
        return None


def model_of(
    arm: ArmInputs | None, name: str, section: crosslink.Section, case: crosslink.Case,
    options: crosslink.StudyOptions,
) -> UncertainArm:  # fmt: skip
    """The sidebar's arm with section ``name`` on link 1: the paper's (``arm`` None) or any."""
    if arm is None:
        return UncertainArm.link(section, case, options, name, case_label(case))
    return arm.model(section, case, options, name)


def propagate(
    arm: ArmInputs | None, name: str, section: crosslink.Section, case: crosslink.Case,
    options: crosslink.StudyOptions, method: str, samples: int, seed: int,
) -> MethodResult:  # fmt: skip
    """One propagation method for the sidebar's arm with section ``name`` (in a worker)."""
    return propagate_model(model_of(arm, name, section, case, options), method, samples, seed)


def compare(
    arm: ArmInputs,
    sections: dict[str, crosslink.Section],
    case: crosslink.Case,
    options: crosslink.StudyOptions,
) -> dict[str, multilink.ArmResult]:
    """Link 1 with each section, the others fixed, in one batch (section name → result)."""
    first = next(iter(sections.values()))
    return multilink.compare_link_sections(arm.arm(first, case, options), 1, dict(sections),
                                           arm.motion(case), options, arm.control)  # fmt: skip


def sensitivity_table(
    arm: ArmInputs,
    sections: dict[str, crosslink.Section],
    case: crosslink.Case,
    options: crosslink.StudyOptions,
) -> pd.DataFrame:
    """Each link's inertia sensitivity, for the arm with each section on link 1."""
    first = next(iter(sections.values()))
    arms = multilink.compared_arms(arm.arm(first, case, options), 1, dict(sections))
    return multilink.arm_sensitivity_table(arms, options.include_length_sensitivity)
