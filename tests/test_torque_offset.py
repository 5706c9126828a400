"""An actuator's torque error as ± N·m (issue 22 item 2): an offset of the command.

A joint whose torque band is in N·m acts as τ = τ_nom + δ [N·m], whatever ``torque_error``
says; its parameter is carried as a fraction of the joint's peak nominal torque (the "peak"
model's form, τ_nom + δ' max|τ_nom|, which is that offset exactly).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import crosslink
from crosslink import planar
from crosslink.cli import main
from crosslink.control import Control, JointMotion, peak_torques
from crosslink.dynamics import peak_torque
from crosslink.errors import InvalidParameterError
from crosslink.model import UncertainArm, arm_bands
from crosslink.uncertainty import Band, Tolerances

SECTION = crosslink.PAPER_SECTIONS["hollow_circle"]
FLAT = crosslink.Case(motion_time=0.5, payload_mass=5.0, gravity=0.0, theta_final=math.pi / 3)
#: The integrator's tolerance (rtol 1e-12) against a closed form of the angle
ANGLE = 1e-9


def _opts(drawing, **kw):
    return crosslink.StudyOptions(tolerances=Tolerances(drawing=drawing), **kw)


@pytest.mark.parametrize("torque", [0.5, -2.0])
def test_an_offset_without_gravity_moves_the_end_angle_by_its_closed_form(torque):
    """M θ'' = τ_nom + δ from rest: θ(T) = θf + δ T² / (2 M), on both paths (the one
    link's closed form and the planar arm's dynamics).
    """
    opts = _opts({"torque": "±3 N·m"})
    arm = UncertainArm.link(SECTION, FLAT, opts)
    runs = arm.runs
    assert runs is not None
    peak = peak_torque(FLAT.trajectory, runs.inertia, 0.0)
    values = np.array(arm.nominal, dtype=float)[None].copy()
    values[0, arm.names.index("torque_error")] = torque / peak  # its unit: the peak torque
    _, angles = arm.ends(values)
    expected = FLAT.theta_final + torque * FLAT.motion_time**2 / (2 * runs.inertia)
    assert angles[0, 0] == pytest.approx(expected, rel=ANGLE)
    # the planar arm of the same one link
    link = planar.Link(SECTION, opts.link_length, opts.material, opts.density)
    p_arm = planar.PlanarArm((link,), FLAT.payload_mass, 0.0)
    motion = JointMotion((FLAT.theta_final,), FLAT.motion_time)
    flat = UncertainArm.planar(p_arm, motion, opts, Control("open-loop"))
    [p_peak] = peak_torques(p_arm.parameters(), motion)
    v = np.array(flat.nominal, dtype=float)[None].copy()
    v[0, flat.names.index("joint1.torque")] = torque / p_peak
    _, q = flat.ends(v)
    assert q[0, 0] == pytest.approx(expected, rel=ANGLE)


def test_a_band_in_newton_metres_is_the_peak_model_s_band_of_it():
    """The same study as the "peak" model with the band ±δ / max|τ_nom|, to the bit."""
    case = crosslink.PAPER_CASES[1]
    got = crosslink.run_study({"s": SECTION}, {"1": case}, _opts({"torque": "±0.5 N·m"}))
    from crosslink.study import _arm_terms

    opts = crosslink.StudyOptions()
    shape = np.array([[*SECTION.dimensions.values(), opts.link_length]])
    inertia, gravity = (float(x[0]) for x in _arm_terms(SECTION, case, opts, shape))
    peak = peak_torque(case.trajectory, inertia, gravity)
    ref = crosslink.run_study({"s": SECTION}, {"1": case}, crosslink.StudyOptions(
        torque_error="peak", tolerances=Tolerances(torque=Band(-0.5 / peak, 0.5 / peak))))
    a, b = got.to_dataframe(), ref.to_dataframe()
    for column in ("mpp_x", "mpp_y", "mpd", "semi_major", "semi_minor", "area"):
        assert a[column].to_numpy() == pytest.approx(b[column].to_numpy(), rel=1e-12)


def _two_link(drawing, torque_error="relative"):
    opts = _opts(drawing, torque_error=torque_error)
    links = (planar.Link(SECTION, 0.5, "steel", 7850.0),
             planar.Link(crosslink.PAPER_SECTIONS["solid_circle"], 0.4, "steel", 7850.0))
    arm = planar.PlanarArm(links, 2.0, 9.81)
    motion = JointMotion((math.pi / 3, math.pi / 6), 0.6)
    return UncertainArm.planar(arm, motion, opts, Control("pd", 2 * math.pi * 5.0))


def test_a_joint_in_newton_metres_offsets_and_the_other_still_scales():
    mixed = _two_link({"joint1.torque": "±0.5 N·m"})
    relative = _two_link({})
    peak = _two_link({}, "peak")
    j1, j2 = mixed.names.index("joint1.torque"), mixed.names.index("joint2.torque")
    base = np.array(mixed.nominal, dtype=float)
    v2 = base.copy()
    v2[j2] = 0.002  # joint 2 scales its command, as in the all-relative arm
    assert np.array_equal(mixed.tips(v2[None]), relative.tips(v2[None]))
    v1 = base.copy()
    v1[j1] = 0.01  # joint 1 offsets its, as in the all-peak arm
    assert np.array_equal(mixed.tips(v1[None]), peak.tips(v1[None]))
    assert not np.array_equal(mixed.tips(v1[None]), relative.tips(v1[None]))


def test_the_band_in_newton_metres_becomes_a_fraction_of_the_peak_torque():
    arm = _two_link({"joint2.torque": "+0.3/-0.1 N·m"})
    spec = arm._planar()
    p_arm, motion = spec[0], spec[1]
    [_, peak2] = peak_torques(p_arm.parameters(), motion)
    band = arm.bands[arm.names.index("joint2.torque")]
    assert (band.lower, band.upper) == pytest.approx((-0.1 / peak2, 0.3 / peak2), rel=1e-15)
    assert arm.bands[arm.names.index("joint1.torque")] == Band(-0.002, 0.002)
    with pytest.raises(InvalidParameterError, match="the arm's motion"):
        arm_bands(p_arm, arm.options)


@pytest.mark.parametrize(("drawing", "needle"), [
    ({"torque": "±0.5 mm"}, "a torque error has no length"),
    ({"joint1.torque": "IT7"}, "a torque error has no length"),
    ({"t": "±0.5 N·m"}, "N·m is a torque's"),
    ({"length": "±1 Nm"}, "N·m is a torque's"),
])  # fmt: skip
def test_a_unit_that_is_not_the_parameter_s_is_refused(drawing, needle):
    with pytest.raises(InvalidParameterError, match=needle):
        crosslink.run_study({"s": SECTION}, [1], _opts(drawing))


def test_the_cli_takes_a_torque_in_newton_metres(capsys):
    assert main(["study", "--sections", "hollow_circle", "--cases", "1", "--tol",
                 "torque=±0.5 N·m", "--out", "-"]) == 0  # fmt: skip
    capsys.readouterr()
    assert main(["study", "--sections", "hollow_circle", "--cases", "1", "--tol",
                 "torque=±0.5 mm"]) == 2  # fmt: skip
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "a torque error has no length" in err[0]


def test_the_sidebar_says_what_a_torque_in_newton_metres_is():
    from tests.test_app import explore

    at = explore({"drawing": "torque=±0.5 N·m"}, open_groups=("tolerances",))
    assert not at.exception and not at.sidebar.error, [e.value for e in at.sidebar.error]
    shown = " ".join(m.value for m in at.sidebar.markdown).replace("\\", "").replace(
        "\u2060", "")  # markdown's escapes
    assert "joint 1**: torque: ±0.5 N·m (torque), an offset of the command" in shown


def test_an_allocation_gives_a_torque_in_newton_metres_back_in_newton_metres():
    """A review found the N·m band shown back as a % of an unstated peak torque."""
    from crosslink import allocate as al
    from crosslink.answer import answer

    opts = _opts({"torque": "±0.5 N·m"})
    arm = UncertainArm.link(SECTION, crosslink.PAPER_CASES[3], opts)
    runs = arm.runs
    assert runs is not None and runs.torque_peak is not None
    a = al.allocate(arm, 6e-3, samples=1000)
    k = a.names.index("torque_error")
    assert a.drawn()["allowed"][k] == pytest.approx(a.tolerances[k] * runs.torque_peak,
                                                   rel=1e-15)  # fmt: skip
    assert f"torque_error ±{a.drawn()['allowed'][k]:.4g} N·m" in a.summary()
    table = answer(arm, 6e-3, samples=64, confirm_samples=1000).table().set_index("parameter")
    assert table.loc["torque_error", "unit"] == "N·m"
    assert table.loc["torque_error", "today ±"] == pytest.approx(0.5, rel=1e-12)


def test_a_torque_band_past_the_peak_torque_is_refused_in_newton_metres():
    with pytest.raises(InvalidParameterError, match=r"must be a torque within ±\d.* N·m, the "
                       "joint's peak nominal torque"):  # fmt: skip
        crosslink.run_study({"s": SECTION}, [1], _opts({"torque": "±1e300 N·m"}))


def test_the_how_loose_table_gives_a_torque_in_newton_metres_in_newton_metres(one_slot):
    from dashboard import design, views
    from tests.test_design import _design, _wait

    at = _design({"question": "How loose", "drawing": "torque=±0.5 N·m"})
    at.select_slider(key="design_alloc_samples").set_value(10_000)
    at.button(key="FormSubmitter:design_alloc_form-Allocate the tolerances").click().run()
    at = _wait(at, "allocate")
    assert not at.exception and not at.error, [e.value for e in at.error]
    result = at.session_state[design.RESULTS]["allocate"].result
    [table] = [d.value for d in at.dataframe if "allowed ± [N·m]" in d.value.columns]
    row = table.set_index("parameter").loc["torque_error"]
    k = result.names.index("torque_error")
    # a column that applies to some rows only is text: four figures, or a dash (not "None")
    assert row["allowed ± [N·m]"] == f"{result.tolerances[k] * result.newton[k]:.4g}"
    assert row["reference ± [N·m]"] == "0.5"
    assert row["allocated ± [%]"] == views.NOT_APPLICABLE
    others = table.set_index("parameter").drop(index="torque_error")
    assert set(others["allowed ± [N·m]"]) == {views.NOT_APPLICABLE}
