"""A spatial arm from a design file and on the command line.

An ``[arm]`` whose links give DH rows (``a``, ``alpha``, ``d``), or whose gravity is a
vector, is a spatial arm (:class:`crosslink.spatial.SectionArm`); ``crosslink study`` gives
its error ellipsoid through the one model's methods, ``sobol`` its indices of the tip's
distance and its error in x, y and z.
"""

from __future__ import annotations

import io
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from crosslink import spatial as sp
from crosslink.cli import main
from crosslink.control import Control, JointMotion
from crosslink.designfile import DesignFileError, load_design, read_design
from crosslink.model import UncertainArm
from crosslink.presets import PAPER_SECTIONS, six_axis_arm, six_axis_motion
from crosslink.propagation import propagate_model
from crosslink.sections import HollowCircle

ROOT = Path(__file__).resolve().parents[1]

TWO_LINKS = """
[sections.tube]
family = "hollow_circle"
r = 0.02
t = 0.004

[arm]
payload_mass = 1.0
gravity = [0.0, 0.0, -9.81]

[[arm.links]]
section = "tube"
a = 0.0
alpha = 1.5707963267948966
d = 0.2
lumped = [[1.5, 0.0, 0.0, 0.0]]
armature = 0.05

[[arm.links]]
section = "solid_circle"
a = 0.4
alpha = 0.0
d = 0.0
material = "aluminium"
roll = 0.3

[arm.motion]
targets = [0.5, 0.7]
motion_time = 0.5

[arm.control]
kind = "pd"
"""


def two_links() -> sp.SectionArm:
    """TWO_LINKS's arm, written out."""
    return sp.SectionArm((
        sp.SectionLink(0.0, math.pi / 2, 0.2, HollowCircle(r=0.02, t=0.004),
                       lumped=((1.5, (0.0, 0.0, 0.0)),), armature=0.05),
        sp.SectionLink(0.4, 0.0, 0.0, PAPER_SECTIONS["solid_circle"], material="aluminium",
                       roll=0.3),
    ), payload_mass=1.0, gravity=(0.0, 0.0, -9.81))  # fmt: skip


def test_a_design_file_s_spatial_arm_is_the_arm_it_writes_out():
    design = read_design(TWO_LINKS)
    assert design.arm is not None
    assert design.arm.arm == two_links()
    assert design.arm.motion == JointMotion((0.5, 0.7), motion_time=0.5)
    assert design.arm.control == Control("pd")


def test_the_six_axis_example_is_the_preset():
    design = load_design(ROOT / "examples" / "six_axis_arm.toml")
    assert design.arm is not None
    assert design.arm.arm == six_axis_arm()
    assert design.arm.motion == six_axis_motion()
    assert design.arm.control == Control("pd", bandwidth=2 * math.pi * 5.0)
    assert design.options.solver.rtol == 1e-8


def test_study_of_a_spatial_design_is_its_worst_case_ellipsoid(tmp_path, capsys):
    path = tmp_path / "arm.toml"
    path.write_text(TWO_LINKS)
    assert main(["study", "--design", str(path), "--out", "-"]) == 0
    row = pd.read_csv(io.StringIO(capsys.readouterr().out)).iloc[0]
    model = UncertainArm.spatial(two_links(), JointMotion((0.5, 0.7), motion_time=0.5),
                                 control=Control("pd"))  # fmt: skip
    result = propagate_model(model, "worst-case")
    m = result.measures
    assert row["method"] == "worst-case" and row["n_runs"] == 2**model.n_parameters == 128
    for k in range(3):
        assert row[f"semi_axis_{k + 1}"] == pytest.approx(m.semi_axes[k], rel=1e-9)
        assert row[f"mpp_{'xyz'[k]}"] == pytest.approx(m.mpp[k], rel=1e-12)
    assert row["volume"] == pytest.approx(m.volume, rel=1e-9)
    assert row["volume"] == pytest.approx(4 / 3 * math.pi * np.prod(m.semi_axes), rel=1e-12)


def test_a_spatial_design_prints_the_ellipsoid_s_semi_axes(tmp_path, capsys):
    path = tmp_path / "arm.toml"
    path.write_text(TWO_LINKS)
    out = tmp_path / "m.csv"
    assert main(["study", "--design", str(path), "--method", "linear", "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "a1 [m]" in printed and "volume [m³]" in printed and "area" not in printed
    assert "None" not in printed  # regression: a method without a standard error said None
    assert {"cov_xz", "lambda_3", "axis_3_z"} <= set(pd.read_csv(out).columns)


def test_sobol_of_a_spatial_design_ranks_the_tip_s_error_in_z_and_its_turn(tmp_path, capsys):
    path = tmp_path / "arm.toml"
    path.write_text(TWO_LINKS)
    out = tmp_path / "s.csv"
    assert main(["sobol", "--design", str(path), "--samples", "16", "--out", str(out)]) == 0
    assert "error_z:" in capsys.readouterr().out
    frame = pd.read_csv(out)
    assert set(frame["output"]) == {"distance", "error_x", "error_y", "error_z",
                                    "rotation_x", "rotation_y", "rotation_z"}  # fmt: skip


@pytest.mark.parametrize(("change", "message"), [
    (("alpha = 0.0\nd = 0.0\nmaterial", "d = 0.0\nmaterial"),
     "[[arm.links]] #2: alpha is missing: a spatial arm's link gives its DH row"),
    (("lumped = [[1.5, 0.0, 0.0, 0.0]]", "lumped = [[1.5, 0.0, 0.0]]"),
     "lumped = [[1.5, 0.0, 0.0]] is invalid: must be point masses [[mass, x, y, z], ...]"),
    (("gravity = [0.0, 0.0, -9.81]", "gravity = [0.0, -9.81]"),
     "gravity = [0.0, -9.81] is invalid: must be [x, y, z] [m/s²]"),
    (("d = 0.2\n", "d = 0.2\nlength = 0.5\n"), "#1: unknown key 'length'"),
    (("targets = [0.5, 0.7]", "tip = [0.3, 0.2]"), "tip = [x, y] is for a two-link arm"),
    (("roll = 0.3", "roll = 9.0"), "roll = 9 is invalid"),
])  # fmt: skip
def test_a_bad_spatial_design_is_named_in_its_file(change, message):
    old, new = change
    assert old in TWO_LINKS
    with pytest.raises(DesignFileError) as err:
        read_design(TWO_LINKS.replace(old, new, 1))
    assert message in str(err.value)


@pytest.mark.parametrize("command", ["runs", "sensitivity", "answer", "report", "optimise",
                                     "sweep"])  # fmt: skip
def test_the_subcommands_a_spatial_arm_does_not_answer_yet_exit_2(tmp_path, capsys, command):
    path = tmp_path / "arm.toml"
    path.write_text(TWO_LINKS)
    extra = {"answer": ["--epsilon", "1e-3"], "optimise": ["--family", "hollow_circle"],
             "sweep": ["--family", "hollow_circle"]}.get(command, [])  # fmt: skip
    assert main([command, "--design", str(path), *extra]) == 2
    err = capsys.readouterr().err
    assert "spatial arm" in err and "Traceback" not in err


def test_the_six_axis_worst_case_of_every_parameter_names_the_cap(tmp_path, capsys):
    text = (ROOT / "examples" / "six_axis_arm.toml").read_text()
    line = 'worst_case = ["link2.*", "link3.*", "joint*.torque"]\n'
    assert line in text
    path = tmp_path / "all.toml"
    path.write_text(text.replace(line, ""))  # every parameter: 2^24 corners
    assert main(["study", "--design", str(path)]) == 2
    assert "2^24 worst-case runs" in capsys.readouterr().err


def test_a_worst_case_of_some_parameters_holds_the_others_at_their_means():
    """``[tolerances] worst_case`` names the parameters the corners vary: 2^k runs, each
    chosen parameter at μ ± kσ, every other at μ (checked against the distribution)."""
    text = TWO_LINKS + '\n[tolerances]\nworst_case = ["link2.*", "joint?.torque"]\n'
    design = read_design(text)
    assert design.options.tolerances.worst_case == ("link2.*", "joint?.torque")
    spec = design.arm
    assert spec is not None
    model = UncertainArm.spatial(spec.arm, spec.motion, design.options, spec.control)
    levels, values = model.corners()
    chosen = [n.startswith("link2.") or n.endswith(".torque") for n in model.names]
    assert sum(chosen) == 4 and len(values) == 2**4
    np.testing.assert_array_equal(levels[:, ~np.array(chosen)], 0.0)
    mean, sigma = model.distribution()
    k = model.options.tolerances.worst_case_level
    np.testing.assert_allclose(values, mean + levels * k * sigma, rtol=1e-14, atol=1e-18)
    result = propagate_model(model, "worst-case")
    assert result.n_runs == 16 and result.measures.volume > 0


def test_the_paper_s_arm_takes_a_worst_case_of_some_parameters_too():
    import crosslink

    opts = crosslink.StudyOptions(tolerances=crosslink.Tolerances(worst_case=("r", "t")))
    result = crosslink.run_study({"hc": PAPER_SECTIONS["hollow_circle"]}, [1], opts)
    [case] = result.results
    assert len(case.levels) == 4  # r and t at their corners; length and torque at μ
    full = crosslink.run_study({"hc": PAPER_SECTIONS["hollow_circle"]}, [1])
    assert len(full.results[0].levels) == 16


@pytest.mark.parametrize(("chosen", "message"), [
    (("link9.*",), "tolerances.worst_case = 'link9.*' is invalid: must be a name or pattern "
                   "of this arm's parameters: link1.r, link1.t"),
    ((), "must be None (every parameter) or 1 to 100 parameter names or patterns"),
    ((5,), "tolerances.worst_case = (5,) is invalid"),
])  # fmt: skip
def test_a_bad_worst_case_choice_is_named(chosen, message):
    import crosslink

    def corners() -> object:
        options = crosslink.StudyOptions(tolerances=crosslink.Tolerances(worst_case=chosen))
        motion = JointMotion((0.5, 0.7), motion_time=0.5)
        return UncertainArm.spatial(two_links(), motion, options).corners()

    with pytest.raises(crosslink.InvalidParameterError) as err:
        corners()
    assert message in str(err.value)

