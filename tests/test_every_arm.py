"""Every question for every arm (issue 21 item 3): Sobol', Morris and allocation of planar
arms under PD, from the library and from ``crosslink sobol/allocate --design``."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from crosslink import allocate as al
from crosslink import gsa
from crosslink.cli import _arm_models, main
from crosslink.designfile import load_design
from crosslink.errors import InvalidParameterError

EXAMPLE = str(Path(__file__).parents[1] / "examples" / "two_link_arm.toml")
# the example's parameters: link 1 a solid circle (r), link 2 a rectangular tube
PARAMETERS = ["link1.r", "link2.b", "link2.h", "link2.tw", "link2.tf", "link1.length",
              "link2.length", "joint1.torque", "joint2.torque"]  # fmt: skip
# 95 % half-width the issue asks of the Sobol' indices at N <= 2^12
CONVERGED = 0.02
# S_i of a linear output against the tangent's closed form: the indices' own noise at N=2^12
LINEAR_INDEX = 0.01


# the example's arm alone: a solid circle on link 1, no comparison (one arm, a fast run)
ONE_ARM = """
[arm]
payload_mass = 5.0
gravity = 9.81

[[arm.links]]
section = "solid_circle"
length = 0.5

[[arm.links]]
section = "tube"
length = 0.4

[sections.tube]
family = "rectangular_tube"
b = 0.04
h = 0.07
tw = 0.004
tf = 0.006

[arm.motion]
targets = [1.0471975511965976, 0.5235987755982988]
motion_time = 0.5

[arm.control]
kind = "pd"
bandwidth = 31.41592653589793
damping = 1.0
"""


#: The name the tables give an arm of no comparison: its links' families
ARM_NAME = "solid_circle+rectangular_tube"


@pytest.fixture
def one_arm(tmp_path):
    path = tmp_path / "arm.toml"
    path.write_text(ONE_ARM)
    return str(path)


def _two_link_pd_arm():
    """The example's arm with a solid circle on link 1: two links, joint PD at 5 Hz."""
    return _arm_models(load_design(EXAMPLE))[0]


def test_the_example_is_a_two_link_arm_under_pd():
    arm = _two_link_pd_arm()
    assert arm.control is not None and arm.control.kind == "pd"
    assert list(arm.names) == PARAMETERS and arm.name == "solid_circle"


def test_the_one_arm_design_is_the_example_with_a_solid_circle_on_link_1(one_arm):
    [alone] = _arm_models(load_design(one_arm))
    arm = _two_link_pd_arm()
    assert alone.names == arm.names and np.array_equal(alone.nominal, arm.nominal)
    mean = arm.distribution()[0][None, :]
    assert np.array_equal(alone.evaluate(mean), arm.evaluate(mean))


def test_crosslink_sobol_ranks_the_parameters_of_a_two_link_pd_arm(one_arm, tmp_path):
    out = tmp_path / "sobol.csv"
    assert main(["sobol", "--design", one_arm, "--samples", "64", "--out", str(out)]) == 0
    frame = pd.read_csv(out)
    assert set(frame["section"]) == {ARM_NAME} and set(frame["case"]) == {"move"}
    assert set(frame["parameter"]) == set(PARAMETERS)
    assert set(frame["output"]) == {"distance", "error_x", "error_y"}
    # under PD the joints hold their angles: the links' lengths drive the tip, not the torque
    tip = frame[frame["output"] == "distance"].set_index("parameter")["ST"]
    assert tip.idxmax() == "link1.length"


def test_crosslink_sobol_screens_a_two_link_pd_arm_by_morris(one_arm, tmp_path):
    out = tmp_path / "morris.csv"
    assert main(["sobol", "--design", one_arm, "--morris", "4", "--out", str(out)]) == 0
    frame = pd.read_csv(out)
    assert set(frame["section"]) == {ARM_NAME} and set(frame["parameter"]) == set(PARAMETERS)


def test_crosslink_allocate_widens_the_tolerances_of_a_two_link_pd_arm(one_arm, tmp_path):
    out = tmp_path / "allocate.csv"
    assert main(["allocate", "--design", one_arm, "--epsilon", "0.0005", "--target", "0.99",
                 "--confirm-samples", "1000", "--weight", "link1.length=2",
                 "--weight", f"{ARM_NAME}.link2.length=3", "--out", str(out)]) == 0  # fmt: skip
    frame = pd.read_csv(out)
    assert (frame["p"] >= frame["target"]).all() and set(frame["parameter"]) == set(PARAMETERS)
    weight = frame.set_index("parameter")["weight"]
    assert weight["link1.length"] == 2 and weight["link2.length"] == 3 and weight["link1.r"] == 1
    # the cost is the formula's, Σ c_i / t_i, over the arm's own tolerances
    assert frame["cost"].iloc[0] == pytest.approx(float(np.sum(frame["weight"]
                                                               / frame["tolerance"])), rel=1e-12)


@pytest.mark.slow
def test_crosslink_sobol_and_allocate_answer_for_every_section_of_the_example(tmp_path):
    """Done-when: ``sobol`` and ``allocate --design examples/two_link_arm.toml`` (PD) write
    their CSVs: one arm per section on link 1."""
    sections = {"solid_circle", "hollow_circle", "solid_trapezoid", "hollow_trapezoid",
                "solid_rectangle", "hollow_rectangle", "tube"}  # fmt: skip
    out = tmp_path / "sobol.csv"
    assert main(["sobol", "--design", EXAMPLE, "--samples", "64", "--out", str(out)]) == 0
    assert set(pd.read_csv(out)["section"]) == sections
    out = tmp_path / "allocate.csv"
    assert main(["allocate", "--design", EXAMPLE, "--epsilon", "0.0005", "--target", "0.99",
                 "--confirm-samples", "1000", "--weight", "tube.link2.length=3",
                 "--out", str(out)]) == 0  # fmt: skip
    frame = pd.read_csv(out)
    assert set(frame["section"]) == sections and (frame["p"] >= frame["target"]).all()
    weight = frame.set_index(["section", "parameter"])["weight"]
    assert weight["tube", "link2.length"] == 3 and weight["solid_circle", "link2.length"] == 1


@pytest.mark.slow  # 512 corners at each of about 240 steps of the optimiser: 2 min
def test_crosslink_allocate_meets_a_worst_case_mpd_for_a_two_link_pd_arm(one_arm, tmp_path):
    out = tmp_path / "mpd.csv"
    assert main(["allocate", "--design", one_arm, "--max-mpd", "0.0006",
                 "--out", str(out)]) == 0  # fmt: skip
    frame = pd.read_csv(out)
    assert (frame["mpd"] <= 0.0006 * (1 + 1e-9)).all()


@pytest.mark.parametrize(
    ("item", "needle"),
    [("solid_circle.link9.t=2", "'solid_circle.link9.t=2' is invalid: must be a weight of a "
                                "parameter of solid_circle: joint1.torque, joint2.torque, "
                                "link1.length, link1.r"),
     ("nowhere.t=2", "must be SECTION.PARAMETER=C with one of the sections solid_circle, "),
     ("link1.q=2", "'link1.q=2' is invalid: must be a weight of a parameter of a section: "),
     ("link1.r=-1", "--weight = 'link1.r=-1' is invalid: must be a weight C that is a number"
                    " > 0")],
)  # fmt: skip
def test_a_weight_no_arm_can_take_is_refused_before_any_work(item, needle, capsys):
    assert main(["allocate", "--design", EXAMPLE, "--epsilon", "0.0005",
                 "--weight", item]) == 2  # fmt: skip
    captured = capsys.readouterr()
    assert needle in captured.err and captured.err.count("\n") == 1
    assert captured.out == ""


def test_a_stopped_arm_integration_counts_its_runs_not_its_states():
    """Regression: a two-link batch of 1000 runs was reported as "of 2000 runs" (the
    integrator's positions, two per run)."""
    import dataclasses

    from crosslink import ComputationTimeout, SolverOptions

    arm = _two_link_pd_arm()
    capped = dataclasses.replace(arm, options=dataclasses.replace(
        arm.options, solver=SolverOptions(max_steps=3)))  # fmt: skip
    mean, sigma = arm.distribution()
    values = mean + sigma * np.random.default_rng(0).standard_normal((1000, len(mean)))
    with pytest.raises(ComputationTimeout, match=r"^The forward dynamics of 1000 runs needed"):
        capped.tips(values)


def test_sobol_and_allocate_take_only_an_uncertain_arm():
    for call in (lambda: gsa.sobol("arm"), lambda: gsa.morris(3),
                 lambda: al.allocate(None, 1e-3), lambda: al.allocate_mpd("x", 1e-3)):
        with pytest.raises(InvalidParameterError, match="an UncertainArm"):
            call()


@pytest.mark.slow
def test_the_sobol_indices_of_a_two_link_pd_arm_converge_at_n_4096():
    """Done-when: 95 % half-widths <= 0.02 with N <= 2^12; error_x's first-order indices
    are the tangent's closed form, S_i = (J_i σ_i)² / Σ_j (J_j σ_j)², the arm being linear
    in its bands to well within the indices' noise."""
    arm = _two_link_pd_arm()
    study = gsa.sobol(arm, 2**12, seed=1)
    for out in ("distance", "error_x", "error_y"):
        s = study.indices[out]
        assert s.first_ci.max() <= CONVERGED and s.total_ci.max() <= CONVERGED, out
    mean, sigma = arm.distribution()
    jac = arm.jacobian(mean)
    for row, out in enumerate(("error_x", "error_y")):
        share = (jac[row] * sigma) ** 2
        s = study.indices[out]
        assert s.first == pytest.approx(share / share.sum(), abs=LINEAR_INDEX), out
        assert s.total == pytest.approx(share / share.sum(), abs=LINEAR_INDEX), out


@pytest.mark.slow
def test_an_allocation_of_a_two_link_pd_arm_meets_its_target_in_100000_samples():
    """Done-when: the allocation's own confirmation (10^5 samples) meets P(|e| <= ε), and an
    independent Monte Carlo of 10^5 other samples agrees with it to its binomial noise."""
    arm = _two_link_pd_arm()
    # 10⁵ two-link PD runs take 32 s in one batch here: room for a busy machine
    roomy = dataclasses.replace(arm.options.solver, time_limit=600.0)
    arm = dataclasses.replace(arm, options=dataclasses.replace(arm.options, solver=roomy))
    eps, target = 5e-4, 0.9973
    a = al.allocate(arm, eps, target, seed=3)
    assert a.samples == 100_000 and a.p >= target
    assert a.p_low <= a.p <= a.p_high
    assert a.p_linear == pytest.approx(target, abs=1e-6)  # the linear constraint is active
    assert a.cost == pytest.approx(float(np.sum(a.weights / a.tolerances)), rel=1e-12)
    mean, sigma_ref = arm.distribution()
    reference = np.array([(b.upper - b.lower) / 2 for b in arm.bands])
    sigma = sigma_ref / reference * a.tolerances
    z = np.random.default_rng(2026).standard_normal((100_000, len(mean)))
    distance = arm.evaluate(mean + z * sigma)[:, 0]
    p = float(np.mean(distance <= eps))
    noise = math.sqrt(2 * target * (1 - target) / 100_000)  # of the two estimates' difference
    assert abs(p - a.p) <= 4 * noise


# -- the optimiser and the sweep on a link of an arm ------------------------------------------
def _slot():
    from crosslink.optimise import ArmSlot

    spec = load_design(EXAMPLE).arm
    return ArmSlot(spec.arm, 1, spec.motion, spec.control)


def test_designs_on_a_link_of_an_arm_are_measured_as_that_arm():
    from crosslink import PAPER_SECTIONS
    from crosslink.linkbeams import arm_beam_measures
    from crosslink.multilink import compare_link_sections, compared_arms
    from crosslink.optimise import evaluate_designs

    slot = _slot()
    sections = {n: PAPER_SECTIONS[n] for n in ("solid_circle", "solid_rectangle")}
    frame = evaluate_designs(sections, None, slot=slot).set_index("section")
    studies = compare_link_sections(slot.arm, 1, sections, slot.motion, None, slot.control)
    for name, arm in compared_arms(slot.arm, 1, sections).items():
        beams = arm_beam_measures(arm, slot.motion)
        assert frame.loc[name, "deflection"] == beams.static_deflection
        assert frame.loc[name, "mass"] == beams.links[0].mass
        assert frame.loc[name, "safety_factor"] == beams.links[0].safety_factor
        assert frame.loc[name, "first_frequency"] == beams.links[0].first_frequency
        assert frame.loc[name, "mpd"] == studies[name].measures.mpd


def test_a_one_link_slot_measures_as_the_one_link_designs_do():
    """The paper's arm as a slot: the same beam and, to the two integrations' agreement
    (1e-6 here), the same MPD; its deflection at the final pose, not the horizontal."""
    import math

    import crosslink
    from crosslink import planar
    from crosslink.control import JointMotion
    from crosslink.optimise import ArmSlot, evaluate_designs

    case = crosslink.PAPER_CASES[1]
    sec = crosslink.PAPER_SECTIONS["hollow_trapezoid"]
    arm = planar.PlanarArm((planar.Link(sec, 0.5, "steel", 7850.0),), case.payload_mass,
                           case.gravity)  # fmt: skip
    slot = ArmSlot(arm, 1, JointMotion((case.theta_final,), case.motion_time))
    got = evaluate_designs({"x": sec}, None, slot=slot).iloc[0]
    want = evaluate_designs({"x": sec}, case).iloc[0]
    for key in ("area", "mass", "safety_factor", "first_frequency"):
        assert got[key] == pytest.approx(want[key], rel=1e-10), key
    assert got["deflection"] == pytest.approx(want["deflection"] * math.cos(case.theta_final),
                                              rel=1e-10)  # fmt: skip
    assert got["mpd"] == pytest.approx(want["mpd"], rel=1e-6)


def test_crosslink_optimise_and_sweep_design_link_1_of_a_two_link_pd_arm(tmp_path):
    out = tmp_path / "optimum.csv"
    assert main(["optimise", "--design", EXAMPLE, "--family", "i_beam", "--objective",
                 "deflection", "--generations", "2", "--population", "4",
                 "--out", str(out)]) == 0  # fmt: skip
    row = pd.read_csv(out).iloc[0]
    assert row["case"] == "move" and row["family"] == "i_beam"
    assert row["value"] == row["deflection"] and row["paper_best"] == "hollow_rectangle"
    out = tmp_path / "sweep.csv"
    assert main(["sweep", "--design", EXAMPLE, "--family", "rectangular_tube", "--designs", "4",
                 "--out", str(out)]) == 0  # fmt: skip
    frame = pd.read_csv(out)
    assert set(frame["case"]) == {"move"} and len(frame) >= 1
    assert frame["mpd"].notna().all()


def test_a_slot_is_checked_and_takes_no_case():
    import crosslink
    from crosslink.optimise import ArmSlot, evaluate_designs, optimise_section
    from crosslink.sweep import sweep_designs

    slot = _slot()
    with pytest.raises(InvalidParameterError, match=r"link = 3 is invalid: must be a link of "
                                                    r"the arm, 1 to 2"):
        ArmSlot(slot.arm, 3, slot.motion, slot.control)
    with pytest.raises(InvalidParameterError, match="None with a slot"):
        optimise_section("i_beam", 1, slot=slot)
    with pytest.raises(InvalidParameterError, match="None with a slot"):
        sweep_designs(["i_beam"], 4, [1], slot=slot)
    with pytest.raises(InvalidParameterError, match="an ArmSlot"):
        optimise_section("i_beam", None, slot="link 1")  # type: ignore[arg-type]
    with pytest.raises(InvalidParameterError, match="case = None is invalid: must be a Case"):
        evaluate_designs({"s": crosslink.PAPER_SECTIONS["solid_circle"]}, None)


def test_crosslink_optimise_takes_a_one_link_design_file_s_cases_and_conventions(tmp_path):
    design = str(Path(__file__).parents[1] / "examples" / "aluminium_arm.toml")
    out = tmp_path / "o.csv"
    assert main(["optimise", "--design", design, "--family", "hollow_circle", "--objective",
                 "deflection", "--generations", "2", "--population", "4",
                 "--out", str(out)]) == 0  # fmt: skip
    frame = pd.read_csv(out)
    assert list(frame["case"]) == ["pick"] and list(frame["family"]) == ["hollow_circle"]


def test_an_elastic_arm_s_design_file_gives_its_model_s_mpd(tmp_path):
    """`elastic = true` in a design file of an arm: each run's links bend (it was refused).
    The CSV's MPD is the model's, from its corners' tips; under PD the rigid arm holds its
    angles, so the links' sag is most of the miss."""
    path = tmp_path / "elastic.toml"
    path.write_text("[options]\nelastic = true\n" + ONE_ARM)
    rigid_path = tmp_path / "rigid.toml"
    rigid_path.write_text(ONE_ARM)
    out, rigid_out = tmp_path / "elastic.csv", tmp_path / "rigid.csv"
    assert main(["study", "--design", str(path), "--out", str(out)]) == 0
    assert main(["study", "--design", str(rigid_path), "--out", str(rigid_out)]) == 0
    [model] = _arm_models(load_design(str(path)))
    assert model.options.elastic
    _, corners = model.corners()
    tips = model.tips(corners)
    want = float(np.hypot(*(tips.mean(axis=0) - model.target)))
    got = pd.read_csv(out)["mpd"].iloc[0]
    assert got == pytest.approx(want, rel=1e-9)
    assert got > 100 * pd.read_csv(rigid_out)["mpd"].iloc[0]
