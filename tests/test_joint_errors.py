"""The joints' own angle errors: zero offset, encoder quantisation and backlash.

Closed forms: a joint's angle error e adds to its angle at the end of the motion, so with
every other band at zero the tip of a one-link arm sits at l (cos(θf + e), sin(θf + e)):
|tip − target| = 2 l sin(|e| / 2) ≈ l |e|, open loop and under PD alike (under PD the loop
brings the sensed angle to its target, and the sensed angle is off by e). The encoder's
error is uniform on ±½ count = ±π/N, the backlash's on ±b/2, the offset normal with its band
at 3σ, as every other band.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import crosslink
from crosslink import planar
from crosslink.cli import main
from crosslink.control import Control, JointMotion
from crosslink.designfile import load_design
from crosslink.errors import InvalidParameterError
from crosslink.model import UncertainArm
from crosslink.multilink import propagate_arm, run_arm_study
from crosslink.uncertainty import JointErrors

ZERO = crosslink.Band(0.0, 0.0)
CLOSED_REL = 1e-7  # the solver's end-angle error against the planned target (rtol 1e-12)
ARCSEC = math.pi / 180 / 3600


def only_joint(joint: JointErrors) -> crosslink.StudyOptions:
    tol = crosslink.Tolerances(dimension=ZERO, length=ZERO, torque=ZERO, joints=(joint,))
    return crosslink.StudyOptions(tolerances=tol)


def one_link(length: float = 0.5) -> planar.PlanarArm:
    return planar.PlanarArm((planar.Link(crosslink.PAPER_SECTIONS["solid_circle"], length),),
                            payload_mass=5.0)  # fmt: skip


@pytest.mark.parametrize(("joint", "half"), [
    (JointErrors(counts=4096), math.pi / 4096),
    (JointErrors(backlash=60 * ARCSEC), 30 * ARCSEC),
    (JointErrors(offset=20 * ARCSEC), 20 * ARCSEC),
])  # fmt: skip
@pytest.mark.parametrize("control", ["open-loop", "pd"])
def test_an_angle_error_moves_the_tip_by_l_times_it(joint, half, control):
    arm, opts = one_link(), only_joint(joint)
    motion = JointMotion((math.pi / 3,), 0.5)
    r = run_arm_study(arm, motion, opts, Control(control, 2 * math.pi * 5))
    assert r.parameter_names[-1].startswith("joint1.")
    distances = np.hypot(*(r.end_positions - r.target).T)
    assert distances == pytest.approx(2 * 0.5 * math.sin(half / 2), rel=CLOSED_REL)
    assert distances == pytest.approx(0.5 * half, rel=half)  # l δθ to first order
    np.testing.assert_allclose(r.end_joint_angles[:, 0] - math.pi / 3,
                               r.parameter_values[:, -1], rtol=CLOSED_REL, atol=1e-12)  # fmt: skip


def test_the_paper_s_one_link_study_takes_them_too():
    opts = only_joint(JointErrors(counts=1024))
    r = crosslink.run_study("solid_circle", 1, opts).results[0]
    assert r.parameter_names == ("r", "link_length", "torque_error", "joint1.encoder")
    assert r.n_runs == 16
    np.testing.assert_allclose(np.abs(r.parameter_values[:, -1]), math.pi / 1024, rtol=1e-15)
    distances = np.hypot(*(r.end_positions - np.array(r.target)).T)
    assert distances == pytest.approx(2 * 0.5 * math.sin(math.pi / 1024 / 2), rel=CLOSED_REL)
    frame = crosslink.run_study("solid_circle", 1, opts).runs_dataframe()
    assert list(frame.columns[-4:]) == ["joint1.encoder", "end_angle", "end_x", "end_y"]


def test_every_error_doubles_the_worst_case_runs_and_none_leaves_the_paper_s_study():
    joint = JointErrors(offset=10 * ARCSEC, counts=4096, backlash=60 * ARCSEC)
    tol = crosslink.Tolerances(joints=(joint,))
    r = crosslink.run_study("solid_circle", 1, tolerances=tol).results[0]
    assert r.parameter_names[-3:] == ("joint1.offset", "joint1.encoder", "joint1.backlash")
    assert r.n_runs == 2 ** 6
    plain = crosslink.run_study(cases=[1]).to_dataframe()
    again = crosslink.run_study(cases=[1], tolerances=crosslink.Tolerances(
        joints=(JointErrors(),))).to_dataframe()  # fmt: skip
    assert again.drop(columns="warning").equals(plain.drop(columns="warning"))


def test_each_joint_of_an_arm_has_its_own():
    links = (planar.Link(crosslink.PAPER_SECTIONS["solid_circle"], 0.5),
             planar.Link(crosslink.PAPER_SECTIONS["hollow_rectangle"], 0.4))  # fmt: skip
    arm = planar.PlanarArm(links, payload_mass=2.0)
    tol = crosslink.Tolerances(dimension=ZERO, length=ZERO, torque=ZERO,
                               joints=(JointErrors(offset=10 * ARCSEC),
                                       JointErrors(counts=2048)))  # fmt: skip
    motion = JointMotion((1.0, 0.5), 1.0)
    r = run_arm_study(arm, motion, crosslink.StudyOptions(tolerances=tol),
                      Control("pd", 2 * math.pi * 5))  # fmt: skip
    assert r.parameter_names[-2:] == ("joint1.offset", "joint2.encoder")
    dq = r.end_joint_angles - np.array(motion.targets)
    np.testing.assert_allclose(dq, r.parameter_values[:, -2:], rtol=CLOSED_REL, atol=1e-12)
    # the tip, from the true angles: the arm's forward kinematics at q + e
    tips = planar.tip_position(np.array([0.5, 0.4]), r.end_joint_angles)
    np.testing.assert_allclose(r.end_positions, tips, rtol=1e-12)
    with pytest.raises(InvalidParameterError, match=r"tolerances\.joints = '3 entries'.*1 "
                       r"\(for every joint\) or 2"):  # fmt: skip
        run_arm_study(arm, motion, crosslink.StudyOptions(tolerances=crosslink.Tolerances(
            joints=(JointErrors(),) * 3)))  # fmt: skip


def test_sampled_errors_are_uniform_on_their_band_and_the_offset_normal():
    arm = UncertainArm.planar(one_link(), JointMotion((1.0,), 0.5), crosslink.StudyOptions(
        tolerances=crosslink.Tolerances(joints=(JointErrors(offset=30 * ARCSEC, counts=1000,
                                                            backlash=100 * ARCSEC),))))  # fmt: skip
    z = np.random.default_rng(1).standard_normal((200_000, len(arm.names)))
    values = arm.values_at(z)
    enc, back, off = (values[:, arm.names.index(f"joint1.{n}")]
                      for n in ("encoder", "backlash", "offset"))  # fmt: skip
    q = math.pi / 1000
    assert enc.min() >= -q and enc.max() <= q
    # uniform: 10 equal bins hold a tenth each (binomial 5σ ≈ 0.0034 of 0.1)
    counts = np.histogram(enc, bins=10, range=(-q, q))[0] / len(enc)
    np.testing.assert_allclose(counts, 0.1, atol=0.0035)
    assert np.abs(back).max() <= 50 * ARCSEC
    assert back.std() == pytest.approx(50 * ARCSEC / math.sqrt(3), rel=0.01)
    assert off.std() == pytest.approx(10 * ARCSEC, rel=0.01)  # the band is 3σ
    _, sigma = arm.distribution()
    assert sigma[arm.names.index("joint1.encoder")] == pytest.approx(q / math.sqrt(3))


@pytest.mark.parametrize("arcsec", [200, 600])
def test_under_pd_a_sensed_angle_error_is_ranked_as_its_share_of_the_variance(arcsec):
    from crosslink.gsa import sobol

    arm = UncertainArm.planar(one_link(), JointMotion((1.0,), 0.5), crosslink.StudyOptions(
        tolerances=crosslink.Tolerances(joints=(JointErrors(offset=arcsec * ARCSEC),))),
        Control("pd", 2 * math.pi * 5))  # fmt: skip
    result = sobol(arm, samples=512, seed=2)
    x = result.indices["error_x"]
    first = dict(zip(x.names, x.first, strict=True))
    # the x error, linear: cos θ δl − l sin θ e, with σ_l = 0.5 mm / 3 and σ_e = offset / 3
    length = math.cos(1.0) ** 2 * (0.5e-3 / 3) ** 2
    offset = (0.5 * math.sin(1.0) * arcsec * ARCSEC / 3) ** 2
    assert first["joint1.offset"] == pytest.approx(offset / (offset + length), abs=0.03)
    assert first["link1.length"] == pytest.approx(length / (offset + length), abs=0.03)
    d = result.indices["distance"]
    total = dict(zip(d.names, d.total, strict=True))
    if arcsec == 600:  # three times the length's band at the tip: it leads
        assert max(total, key=lambda k: total[k]) == "joint1.offset"


def test_monte_carlo_of_an_encoder_alone_gives_the_uniform_s_spread():
    arm, opts = one_link(), only_joint(JointErrors(counts=512))
    r = propagate_arm(arm, JointMotion((1.0,), 0.5), "monte-carlo", 20_000, 3, opts,
                      Control("pd", 2 * math.pi * 5))  # fmt: skip
    # the tip moves along the circle: its spread is l σ_e, σ_e = (π/512)/√3
    expected = 0.5 * math.pi / 512 / math.sqrt(3)
    assert math.sqrt(r.measures.semi_major**2 / opts.ellipse_scale**2) == pytest.approx(
        expected, rel=0.02)  # fmt: skip


def test_an_allocation_gives_a_joint_its_arcseconds():
    from crosslink.allocate import allocate_tolerances

    tol = crosslink.Tolerances(joints=(JointErrors(offset=20 * ARCSEC),))
    a = allocate_tolerances(crosslink.PAPER_SECTIONS["solid_circle"], crosslink.PAPER_CASES[3],
                            epsilon=0.002, options=crosslink.StudyOptions(tolerances=tol),
                            samples=4000)  # fmt: skip
    k = a.names.index("joint1.offset")
    assert not a.sizes[k]
    assert f"joint1.offset ±{math.degrees(a.tolerances[k]) * 3600:.4g} arcsec" in a.summary()
    assert a.p >= a.target or a.p_high >= a.target


@pytest.mark.parametrize(("kwargs", "match"), [
    ({"offset": -1e-5}, r"joint\.offset = -1e-05 is invalid"),
    ({"offset": 0.5}, r"joint\.offset = 0\.5 is invalid"),
    ({"backlash": math.inf}, r"joint\.backlash = inf is invalid"),
    ({"counts": 8}, r"joint\.counts = 8 is invalid: must be 0 \(a perfect encoder\) or an "
                    r"integer from 16"),
    ({"counts": True}, r"joint\.counts = True"),
    ({"counts": 4096.0}, r"joint\.counts = 4096 is invalid"),
])  # fmt: skip
def test_bad_joint_errors_are_refused(kwargs, match):
    with pytest.raises(InvalidParameterError, match=match):
        JointErrors(**kwargs)


def test_joints_must_be_joint_errors():
    with pytest.raises(InvalidParameterError, match=r"tolerances\.joints"):
        crosslink.Tolerances(joints=({"offset": 1e-5},))


# --- the designer's question, in the examples -------------------------------------------
EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


@pytest.mark.parametrize("name", ["drawing.toml", "drawing_two_link.toml"])
def test_the_examples_give_the_drawing_s_tolerances(name):
    design = load_design(EXAMPLES / name)
    tol = design.options.tolerances
    assert dict(tol.drawing).keys() >= {"dimension", "length"}
    [joint] = tol.joints
    assert joint.offset == pytest.approx(10 * ARCSEC) and joint.counts == 131072


def test_the_one_link_example_answers_its_study(capsys):
    assert main(["study", "--design", str(EXAMPLES / "drawing.toml")]) == 0
    out = capsys.readouterr().out
    assert "hollow_rectangle designer   256" in out  # 5 parameters + 3 joint errors


@pytest.mark.slow
def test_the_one_link_example_answers_how_loose_in_mm_and_grades(tmp_path):
    out = tmp_path / "allocation.csv"
    assert main(["allocate", "--design", str(EXAMPLES / "drawing.toml"), "--epsilon", "0.002",
                 "--out", str(out)]) == 0  # fmt: skip
    frame = pd.read_csv(out, keep_default_na=False)
    assert set(frame["section"]) == set(crosslink.PAPER_SECTIONS)
    assert {"nominal", "allowed", "it_grade", "iso2768"} <= set(frame.columns)
    assert (frame["p"] >= frame["target"]).all() and (frame["samples"] == 100_000).all()
    rect = frame[frame["section"] == "hollow_rectangle"].set_index("parameter")
    for dim in ("a", "b", "t"):
        assert float(rect.loc[dim, "allowed"]) == pytest.approx(
            float(rect.loc[dim, "tolerance"]) * float(rect.loc[dim, "nominal"]), rel=1e-12)
    assert {"joint1.offset", "joint1.encoder", "joint1.backlash"} <= set(rect.index)


# --- regressions from the review of this change -------------------------------------------


def test_a_dominant_uniform_error_does_not_read_as_non_linear_in_monte_carlo():
    # fitted in z, a uniform error (√3(2Φ(z) − 1)) left up to 4.5 % of the variance
    # unexplained and raised the ellipse warning; fitted in its own deviation it is linear
    from crosslink.propagation import propagate

    tol = crosslink.Tolerances(joints=(JointErrors(backlash=math.radians(1.0)),))
    r = propagate(crosslink.PAPER_SECTIONS["solid_circle"], crosslink.PAPER_CASES[3],
                  "monte-carlo", 4096, 1, crosslink.StudyOptions(tolerances=tol))  # fmt: skip
    assert r.validity.nonlinearity < 1e-3
    assert not r.validity.warning


def test_the_dashboard_counts_the_joints_errors_in_its_runs():
    from dashboard import params as P
    from dashboard.sidebar import build
    from dashboard.views import corners

    query = {"links": ["2"], "j_off": ["10"], "enc": ["4096"], "backlash": ["1"]}
    inputs, _ = build(P.settings_from_url(query)[0])
    section = crosslink.PAPER_SECTIONS["solid_circle"]
    # 1 + 4 dimensions (the default link 2 is a solid circle), 2 lengths, 2 torques, 6
    # joint errors
    assert corners(inputs, section) == 2 ** (1 + 1 + 2 + 2 + 6)


def test_a_sweep_level_scales_the_joints_errors_too():
    joint = JointErrors(offset=1e-4, counts=4096, backlash=3e-4)
    twice = crosslink.Tolerances(joints=(joint,)).scaled(2.0)
    bands = {name: band for name, band, _ in twice.joint_bands(1)}
    assert bands["joint1.offset"].upper == pytest.approx(2e-4)
    assert bands["joint1.encoder"].upper == pytest.approx(2 * math.pi / 4096)
    assert bands["joint1.backlash"].upper == pytest.approx(3e-4)
    with pytest.raises(InvalidParameterError, match=r"joint\.scale = 0 is invalid"):
        JointErrors(scale=0.0)
