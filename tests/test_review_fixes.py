"""Regression tests for the findings of a code review (each failed before its fix)."""

import math

import numpy as np
import pandas as pd
import pytest

import crosslink
from crosslink.cli import main
from crosslink.propagation import fraction_inside, propagate


def test_methods_table_with_a_zero_area_worst_case_ellipse(capsys):
    args = [
        "study",
        "--sections",
        "solid_circle",
        "--cases",
        "3",
        "--theta-final",
        "0",
        "--method",
        "worst-case",
        "--method",
        "monte-carlo",
        "--samples",
        "64",
        "--out",
        "-",
    ]
    assert main(args) == 0
    df = pd.read_csv(__import__("io").StringIO(capsys.readouterr().out), keep_default_na=False)
    assert (df["inside_worst_case"] == "").all()


def test_fraction_inside_a_degenerate_ellipse_is_none():
    r = propagate(
        crosslink.PAPER_SECTIONS["solid_circle"], crosslink.Case(0.5, 0, 0, 0.0), "worst-case"
    )
    assert r.measures.area == pytest.approx(0.0, abs=1e-20)
    assert fraction_inside(r.points, r.measures) is None


def test_samples_of_a_too_wide_band_are_an_error_not_negative_lengths():
    tol = crosslink.Tolerances(
        dimension=crosslink.Band(-0.9, 0.9), sigma_level=1.0, worst_case_level=1.0
    )
    with pytest.raises(crosslink.InvalidParameterError, match=r"monte-carlo|model samples"):
        propagate(
            crosslink.PAPER_SECTIONS["solid_circle"],
            crosslink.PAPER_CASES[1],
            "monte-carlo",
            4096,
            seed=1,
            tolerances=tol,
        )


def test_rtol_below_scipy_floor_is_rejected():
    with pytest.raises(crosslink.InvalidParameterError, match=r"solver\.rtol = 1e-15"):
        crosslink.SolverOptions(rtol=1e-15)


def test_a_huge_int_is_a_crosslink_error():
    with pytest.raises(crosslink.InvalidParameterError, match=r"solid_circle\.r"):
        crosslink.SolidCircle(10**400)


def test_an_unhashable_case_is_a_crosslink_error():
    with pytest.raises(crosslink.InvalidParameterError, match="case"):
        crosslink.run_study(cases=[[1]])


@pytest.mark.parametrize(
    ("factory", "match"),
    [
        (lambda: crosslink.HollowCircle(9.0, 2.0), "outer radius"),
        (lambda: crosslink.HollowCircle.from_outer(10.5, 1.0), "outer radius"),
        (lambda: crosslink.HollowRectangle(9.0, 1.0, 1.0), "outer width"),
        (lambda: crosslink.HollowTrapezoid(1.0, 0.5, 9.0, 1.0), "outer height"),
    ],
)
def test_outer_sizes_are_bounded_too(factory, match):
    with pytest.raises(crosslink.InvalidParameterError, match=match):
        factory()


@pytest.mark.parametrize(
    "args", [["--cases", "1", "1"], ["--sections", "solid_circle", "solid_circle"]]
)
def test_repeated_cases_or_sections_are_an_error(args, capsys):
    base = [
        "study",
        *(["--sections", "solid_circle"] if "--sections" not in args else []),
        *(["--cases", "3"] if "--cases" not in args else []),
    ]
    assert main([*base, *args]) == 2
    assert "listed once" in capsys.readouterr().err


def test_a_rows_seeded_numbers_do_not_depend_on_the_other_rows(capsys):
    def mpd(*sections):
        main(
            [
                "study",
                "--sections",
                *sections,
                "--cases",
                "1",
                "--method",
                "monte-carlo",
                "--samples",
                "256",
                "--seed",
                "3",
                "--out",
                "-",
            ]
        )
        df = pd.read_csv(__import__("io").StringIO(capsys.readouterr().out))
        return df.set_index("section").loc["hollow_circle", "mpd"]

    assert mpd("hollow_circle") == mpd("solid_circle", "hollow_circle")


def test_no_gravity_nonlinearity_warning_does_not_blame_gravity():
    tol = crosslink.Tolerances(torque=crosslink.Band.symmetric(0.9), sigma_level=3.0)
    r = crosslink.run_study(
        ["solid_circle"], crosslink.Case(0.5, 0, 0, 3.0), tolerances=tol, nonlinearity_limit=1e-6
    ).results[0]
    assert r.validity.warning
    assert "gravity" not in r.validity.warning
    assert math.isfinite(r.validity.nonlinearity)
    assert np.isfinite(r.end_angles).all()
