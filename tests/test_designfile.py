"""Design files: the examples run, the command line takes them, every mistake is named."""

from __future__ import annotations

import io
import math
from pathlib import Path

import pandas as pd
import pytest

import crosslink
from crosslink.cli import main
from crosslink.designfile import DesignFileError, load_design, read_design
from crosslink.sections import SECTION_TYPES, IBeam, Polygon, RectangularTube

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = sorted((ROOT / "examples").glob("*.toml"))
GOOD = """
paper_sections = false
cases = [1]
[sections.box]
family = "rectangular_tube"
b = 0.04
h = 0.06
tw = 0.003
tf = 0.003
"""


def test_there_are_examples_and_each_one_loads():
    assert len(EXAMPLES) >= 2
    for path in EXAMPLES:
        design = load_design(path)
        assert design.sections and (design.cases or design.arm is not None)


def test_the_catalogue_example_compares_library_shapes_and_a_polygon_with_the_paper(capsys):
    design = load_design(ROOT / "examples" / "catalogue.toml")
    kinds = {type(s) for s in design.sections.values()}
    assert {IBeam, RectangularTube, Polygon} <= kinds
    assert set(crosslink.PAPER_SECTIONS) <= set(design.sections)
    for name in ("i_beam", "tube", "channel", "triangle_with_hole"):
        assert design.sections[name].area == pytest.approx(crosslink.PAPER_AREA, rel=1e-9)
    assert main(["study", "--design", str(ROOT / "examples" / "catalogue.toml"), "--out", "-"]) == 0
    frame = pd.read_csv(io.StringIO(capsys.readouterr().out))
    expected = crosslink.run_study(design.sections, design.cases, design.options).to_dataframe()
    assert frame["section"].tolist() == expected["section"].tolist()
    assert frame["EI"].tolist() == pytest.approx(expected["EI"].tolist(), rel=1e-15)
    assert {"first_frequency", "safety_factor", "mpd"} <= set(frame.columns)


@pytest.mark.parametrize("command", ["runs", "sensitivity"])
def test_runs_and_sensitivity_take_a_design_too(tmp_path, capsys, command):
    path = tmp_path / "d.toml"
    path.write_text(GOOD)
    assert main([command, "--design", str(path), "--out", "-"]) == 0
    assert "box" in capsys.readouterr().out


def test_a_named_material_sets_the_density_unless_it_is_given():
    alu = read_design(GOOD + "[options]\nmaterial = 'aluminium'\n")
    assert alu.options.density == 2700.0 and alu.options.material == "aluminium"
    own = read_design(GOOD + "[options]\nmaterial = 'aluminium'\ndensity = 2800.0\n")
    assert own.options.density == 2800.0
    bronze = read_design(GOOD + "[material]\nname = 'bronze'\ndensity = 8800.0\n"
                         "youngs_modulus = 110e9\nyield_strength = 200e6\n")  # fmt: skip
    assert bronze.options.density == 8800.0 and bronze.options.material.youngs_modulus == 110e9


def test_cases_tolerances_and_solver():
    design = read_design(
        GOOD
        + """
[[case]]
name = "slow"
motion_time = 2.0
payload_mass = 1.0
gravity = 0.0
theta_final = 0.5
[tolerances]
dimension = [-0.002, 0.001]
sigma_level = 2.0
[solver]
method = "RK45"
rtol = 1e-8
atol = 1e-10
"""
    )
    assert list(design.cases) == ["1", "slow"]
    assert design.options.tolerances.dimension == crosslink.Band(-0.002, 0.001)
    assert design.options.tolerances.sigma_level == 2.0
    assert design.options.solver.method == "RK45"


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("paper_sections = true\ncases = [1]\n[sectoins.x]\n", r"the top level: unknown key 'sectoins'"),
        ("cases = [1]\n", r"sections: none given"),
        ("paper_sections = true\n", r"cases: none given"),
        ("paper_sections = 'yes'\ncases = [1]\n", r"the top level: paper_sections = 'yes' is invalid: must be true or false"),
        ("paper_sections = true\ncases = [7]\n", r"the top level: cases = \[7\] is invalid: must be a list of the paper's case numbers \[1, 2, 3, 4\]"),
        ("paper_sections = true\ncases = [1, 1]\n", r"case 1 is listed twice"),
        ("paper_sections = true\ncases = [1]\n[sections.solid_circle]\nfamily = 'solid_circle'\nr = 0.02\n", r"\[sections.solid_circle\]: the name 'solid_circle' is taken"),
        ("cases = [1]\n[sections.x]\nfamily = 'zigzag'\n", r"\[sections.x\]: family = 'zigzag' is invalid: must be one of i_beam"),
        ("cases = [1]\n[sections.x]\nfamily = 'i_beam'\nb = 0.05\nh = 0.1\ntf = 0.008\n", r"\[sections.x\]: tw is missing: i_beam needs b, h, tf, tw \[m\]"),
        ("cases = [1]\n[sections.x]\nfamily = 'i_beam'\nb = 0.05\nh = 0.1\ntf = 0.06\ntw = 0.005\n", r"\[sections.x\]: i_beam.tf = 0.06 is invalid: must be < 0.5 × h = 0.05 m"),
        ("cases = [1]\n[sections.x]\nfamily = 'solid_circle'\nr = 0.02\nradius = 1\n", r"\[sections.x\]: unknown key 'radius'; valid keys: area, equal_area, family, r"),
        ("cases = [1]\n[sections.x]\nfamily = 'solid_circle'\nr = 0.02\narea = 0.001\n", r"area is given without equal_area"),
        ("cases = [1]\n[sections.x]\nfamily = 'solid_circle'\nr = 0.02\nequal_area = 'q'\n", r"\[sections.x\]: equal_area = 'q' is invalid: must be the dimension to re-solve, one of r"),
        ("cases = [1]\n[sections.x]\nfamily = 'polygon'\n", r"\[sections.x\]: outer is missing"),
        ("cases = [1]\n[sections.x]\nfamily = 'polygon'\nouter = [[0, 0], [0.1, 0]]\n", r"\[sections.x\]: polygon.outer .* 3 to 500"),
        ("cases = [1]\n[sections.x]\nfamily = 'solid_circle'\nr = 'big'\n", r"\[sections.x\]: r = 'big' is invalid: must be a number"),
        ("paper_sections = true\n[[case]]\nmotion_time = -1.0\n", r"\[\[case\]\] #1: motion_time = -1 is invalid"),
        ("paper_sections = true\n[[case]]\nduration = 1.0\n", r"\[\[case\]\] #1: unknown key 'duration'"),
        ("paper_sections = true\ncases = [1]\n[[case]]\nmotion_time = 0.5\n", r"it is the same case as '1'; give it a name"),
        ("paper_sections = true\ncases = [1]\n[options]\nlink_lenght = 0.5\n", r"\[options\]: unknown key 'link_lenght'"),
        ("paper_sections = true\ncases = [1]\n[options]\nlink_length = -0.5\n", r"\[options\]: link_length = -0.5 is invalid"),
        ("paper_sections = true\ncases = [1]\n[options]\nmaterial = 'wood'\n", r"\[options\]: material = 'wood' is invalid: must be one of steel"),
        ("paper_sections = true\ncases = [1]\n[options]\nmaterial = 'steel'\n[material]\nname = 'x'\n", r"give either \[material\] or options.material"),
        ("paper_sections = true\ncases = [1]\n[material]\nname = 'x'\ndensity = -1.0\nyoungs_modulus = 1e9\nyield_strength = 1e6\n", r"\[material\]: material.density = -1 is invalid"),
        ("paper_sections = true\ncases = [1]\n[tolerances]\ndimension = 0.001\n", r"\[tolerances\]: dimension = 0.001 is invalid: must be \[lower, upper\]"),
        ("paper_sections = true\ncases = [1]\n[tolerances]\ndimension = [0.002, 0.001]\n", r"\[tolerances\]: .*lower"),
        ("paper_sections = true\ncases = [1]\n[solver]\nmethod = 'Euler'\n", r"\[solver\]: solver.method = 'Euler' is invalid"),
        ("paper_sections = true\ncases = [1]\n[solver]\nsteps = 5\n", r"\[solver\]: unknown key 'steps'"),
        ("paper_sections = true\ncases = [1\n", r"not valid TOML"),
    ],
)  # fmt: skip
def test_every_mistake_names_the_file_the_table_and_the_key(text, match):
    with pytest.raises(DesignFileError, match=match) as info:
        read_design(text, "my.toml")
    assert str(info.value).startswith("my.toml: ")


def test_a_missing_file_is_a_clear_error(tmp_path):
    with pytest.raises(DesignFileError, match=r"missing.toml: cannot be read"):
        load_design(tmp_path / "missing.toml")


def test_the_command_line_gives_one_line_and_status_2_for_a_bad_file(tmp_path, capsys):
    path = tmp_path / "bad.toml"
    path.write_text("cases = [1]\n[sections.x]\nfamily = 'i_beam'\nb = 0.05\n")
    assert main(["study", "--design", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and f"{path}: [sections.x]: h is missing" in err


@pytest.mark.parametrize(
    "extra", [["--link-length", "0.7"], ["--sections", "solid_circle"], ["--material", "cfrp"],
              ["--dim-tol", "0.01"]],
)  # fmt: skip
def test_options_the_file_replaces_are_refused_beside_it(tmp_path, capsys, extra):
    """What the file describes; not --method, which asks a question of its arms."""
    path = tmp_path / "d.toml"
    path.write_text(GOOD)
    assert main(["study", "--design", str(path), *extra]) == 2
    err = capsys.readouterr().err
    assert f"{extra[0]} = " in err and "left out with --design" in err


def test_paper_refuses_a_design(tmp_path, capsys):
    path = tmp_path / "d.toml"
    path.write_text(GOOD)
    assert main(["paper", "--design", str(path)]) == 2
    assert "--design" in capsys.readouterr().err


def test_crosslink_sections_lists_every_family(capsys):
    assert main(["sections"]) == 0
    out = capsys.readouterr().out
    for kind, cls in SECTION_TYPES.items():
        line = next(x for x in out.splitlines() if x.startswith(kind + " "))
        assert all(f"{n} (" in line for n in cls.dimension_names())


# -- arms ----------------------------------------------------------------------------------
ARM = """
[sections.tube]
family = "rectangular_tube"
b = 0.04
h = 0.07
tw = 0.004
tf = 0.006
[arm]
payload_mass = 2.0
[[arm.links]]
section = "hollow_circle"
length = 0.5
[[arm.links]]
section = "tube"
length = 0.4
material = "aluminium"
[arm.motion]
targets = [1.0, 0.5]
motion_time = 0.5
"""


def test_an_arm_design_is_the_api_study_of_that_arm(capsys, tmp_path):
    from crosslink import multilink, planar

    design = read_design(ARM)
    arm = planar.PlanarArm((planar.Link(crosslink.PAPER_SECTIONS["hollow_circle"], 0.5),
                            planar.Link(design.sections["tube"], 0.4, "aluminium")), 2.0)  # fmt: skip
    assert design.arm.arm == arm and design.arm.compare_link is None
    assert design.arm.arm.links[1].density == 2700.0
    path = tmp_path / "arm.toml"
    path.write_text(ARM)
    assert main(["study", "--design", str(path), "--out", "-"]) == 0
    frame = pd.read_csv(io.StringIO(capsys.readouterr().out), keep_default_na=False)
    expected = multilink.run_arm_study(arm, multilink.JointMotion((1.0, 0.5), 0.5))
    assert frame["section"].tolist() == ["hollow_circle+rectangular_tube"]
    assert frame["case"].tolist() == ["move"]
    assert frame["mpd"].item() == expected.measures.mpd
    assert frame["axis_ratio"].item() == pytest.approx(expected.axis_ratio, rel=1e-15)
    assert {"control", "joint1_kp1", "joint2_kd2", "feedforward", "link2_length",
            "joint2_target"} <= set(frame.columns)
    assert main(["runs", "--design", str(path), "--out", "-"]) == 0
    runs = pd.read_csv(io.StringIO(capsys.readouterr().out))
    assert len(runs) == 2**10 and {"link2.tf", "joint2.torque", "q2", "end_x",
                                      "end_y"} <= set(runs.columns)


def test_the_two_link_example_compares_the_papers_six_on_link_1(capsys):
    path = ROOT / "examples" / "two_link_arm.toml"
    design = load_design(path)
    assert design.arm.compare_link == 1 and design.arm.control.kind == "pd"
    assert list(design.arm.compare) == [*crosslink.PAPER_SECTIONS, "tube"]


def test_the_pd_bandwidth_is_taken_in_hz_or_in_rad_per_s():
    # the sidebar's unit (Hz) and Control's (rad/s) name the same loop: ω = 2π f
    pd_file = ARM.replace("motion_time = 0.5", "motion_time = 0.5\n[arm.control]\nkind = 'pd'")
    in_hz = read_design(pd_file + "bandwidth_hz = 7.5\n").arm.control
    in_rad = read_design(pd_file + f"bandwidth = {2 * math.pi * 7.5!r}\n").arm.control
    assert in_hz == in_rad and in_hz.bandwidth == 2 * math.pi * 7.5


def test_a_tip_target_chooses_the_joint_angles():
    from crosslink import multilink

    text = ARM.replace("targets = [1.0, 0.5]", 'tip = [0.5, 0.5]\nelbow = "down"')
    design = read_design(text)
    q = design.arm.motion.targets
    assert q == multilink.elbow_angles((0.5, 0.4), 0.5, 0.5, "down") and q[1] > 0


@pytest.mark.parametrize(
    ("change", "match"),
    [
        (("[sections.tube]", "cases = [1]\n[sections.tube]"), "cases: is left out with \\[arm\\]"),
        (("[arm]", "[options]\nlink_length = 0.3\n[arm]"), "link_length is given per link"),
        (('section = "tube"', 'section = "box"'), r"#2: section = 'box' is invalid: must be a"),
        (("length = 0.4", "length = 0.0"), r"#2: link.length = 0 is invalid"),
        (("length = 0.4", "colour = 1"), r"#2: unknown key 'colour'"),
        (("targets = [1.0, 0.5]", "targets = [1.0]"), "targets has 1 angles for 2 links"),
        (("targets = [1.0, 0.5]", ""), "targets is missing: give 2 joint angles"),
        (("targets = [1.0, 0.5]", "tip = [3.0, 0.0]"), r"tip target = \(3.0, 0.0\) is invalid"),
        (("targets = [1.0, 0.5]", "tip = [0.5]"), r"tip = \[0.5\] is invalid: must be \[x, y\]"),
        (("targets = [1.0, 0.5]", "targets = [1.0, 0.5]\ntip = [0.5, 0.5]"), "instead of targets"),
        (("targets = [1.0, 0.5]", 'targets = [1.0, 0.5]\nelbow = "up"'), "elbow is given without"),
        (("motion_time = 0.5", "motion_time = 0.5\n[arm.control]\nkind = 'lqr'"),
         "control.kind = 'lqr' is invalid"),
        (("payload_mass = 2.0", "payload_mass = 2.0\ncompare_link = 3"),
         "compare_link = 3 is invalid: must be a link number from 1 to 2"),
        (("payload_mass = 2.0", "payload_mass = -2.0"), "arm.payload_mass = -2"),
        (("motion_time = 0.5", "motion_time = 0.5\n[arm.control]\nbandwidth = 30.0\n"
          "bandwidth_hz = 5.0"), r"give bandwidth \[rad/s\] or bandwidth_hz \[Hz\], not both"),
        (("motion_time = 0.5", "motion_time = 0.5\n[arm.control]\nbandwidth_hz = 0.0"),
         r"bandwidth_hz = 0.0 is invalid: must be in \(0, 1591.5494309189535\] Hz"),
        (("motion_time = 0.5", "motion_time = 0.5\n[arm.control]\nbandwidth_hz = nan"),
         r"bandwidth_hz = nan is invalid"),
        (("motion_time = 0.5", "motion_time = 0.5\n[arm.control]\nbandwidth_hz = 'x'"),
         r"bandwidth_hz = 'x' is invalid"),
    ],
)  # fmt: skip
def test_every_arm_mistake_names_the_table_and_the_key(change, match):
    old, new = change
    assert old in ARM
    with pytest.raises(DesignFileError, match=match):
        read_design(ARM.replace(old, new, 1), "arm.toml")


def test_an_arm_needs_links():
    with pytest.raises(DesignFileError, match=r"\[\[arm.links\]\]: none given: add one"):
        read_design("[arm]\npayload_mass = 1.0\n[arm.motion]\ntargets = [1.0]\n")


def test_compare_link_needs_sections_and_paper_refuses_an_arm(tmp_path, capsys):
    bare = ARM.replace('section = "tube"', 'section = "solid_circle"').split("[arm]")[1]
    with pytest.raises(DesignFileError, match="compare_link needs sections to compare"):
        read_design("[arm]" + bare.replace("payload_mass = 2.0", "compare_link = 1"))
    path = tmp_path / "arm.toml"
    path.write_text(ARM)
    assert main(["paper", "--design", str(path)]) == 2
    assert (
        "must be used with study, runs, sensitivity, sobol or allocate" in capsys.readouterr().err
    )
