"""The ``crosslink`` command: CSV exports, readable output and bad input (exit status 2)."""

import io
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import crosslink
from crosslink.cli import main

STUDY_COLUMNS = (
    "section,case,n_parameters,n_runs,mpp_x,mpp_y,dx,dy,mpd,cov_xx,cov_xy,cov_yy,"
    "semi_major,semi_minor,area,TI,K,L,warning"
).split(",")


def run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "crosslink", *args], capture_output=True, text=True, timeout=120
    )


def test_study_writes_the_csv_and_prints_a_table(tmp_path, capsys):
    out = tmp_path / "study.csv"
    assert main(["study", "--cases", "1", "3", "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "MPD [m]" in printed and "hollow_trapezoid" in printed and "wrote 12 rows" in printed
    df = pd.read_csv(out, keep_default_na=False)
    assert set(STUDY_COLUMNS) <= set(df.columns)
    assert len(df) == 12
    expected = crosslink.run_study(cases=[1, 3]).to_dataframe()
    pd.testing.assert_series_equal(df["mpd"], expected["mpd"], rtol=1e-15)
    assert set(df["section"]) == set(crosslink.PAPER_SECTIONS)


def test_study_options_reach_the_core(tmp_path):
    out = tmp_path / "s.csv"
    args = ["study", "--sections", "solid_circle", "--cases", "3", "--link-length", "0.7",
            "--material", "aluminium", "--torque-band", "0", "0.002", "--dim-tol", "0.002",
            "--sigma-level", "2", "--covariance", "population", "--torque-error", "peak",
            "--in-plane", "width", "--out", str(out)]  # fmt: skip
    assert main(args) == 0
    tol = crosslink.Tolerances(
        dimension=crosslink.Band(-0.002, 0.002), torque=crosslink.Band(0, 0.002), sigma_level=2
    )
    expected = crosslink.run_study(
        ["solid_circle"], [3], link_length=0.7, density=2700.0, tolerances=tol,
        covariance="population", torque_error="peak", in_plane_axis="width",
    ).to_dataframe()  # fmt: skip
    got = pd.read_csv(out, keep_default_na=False)
    assert got["mpd"].iloc[0] == pytest.approx(expected["mpd"].iloc[0], rel=1e-15)
    assert got["area"].iloc[0] == pytest.approx(expected["area"].iloc[0], rel=1e-15)


def test_dimension_overrides_and_equal_area(tmp_path):
    out = tmp_path / "s.csv"
    args = [
        "study",
        "--sections",
        "hollow_circle",
        "--cases",
        "3",
        "--dim",
        "hollow_circle.t=0.008",
        "--equal-area",
        "hollow_circle.r",
        "--out",
        str(out),
    ]
    assert main(args) == 0
    sec = crosslink.solve_equal_area(
        crosslink.HollowCircle(0.015, 0.008), crosslink.PAPER_AREA, "r"
    )
    expected = crosslink.run_study({"hollow_circle": sec}, [3]).to_dataframe()
    assert pd.read_csv(out)["mpd"].iloc[0] == pytest.approx(expected["mpd"].iloc[0], rel=1e-14)


def test_case_overrides(capsys):
    assert (
        main(
            [
                "study",
                "--sections",
                "solid_circle",
                "--cases",
                "1",
                "--motion-time",
                "1.0",
                "--payload",
                "2",
                "--gravity",
                "0",
                "--theta-final",
                "1.0",
                "--out",
                "-",
            ]
        )
        == 0
    )
    df = pd.read_csv(__import__("io").StringIO(capsys.readouterr().out), keep_default_na=False)
    case = crosslink.Case(1.0, 2.0, 0.0, 1.0)
    expected = crosslink.run_study(["solid_circle"], [case]).to_dataframe()
    # an overridden case is no longer the paper's: it is named by its parameters
    assert df["case"].tolist() == ["T=1 m_p=2 g=0 θf=57.2958°"] == expected["case"].tolist()
    assert df["mpd"].iloc[0] == pytest.approx(expected["mpd"].iloc[0], rel=1e-14)


def test_runs_csv(tmp_path):
    out = tmp_path / "runs.csv"
    assert main(["runs", "--cases", "2", "--out", str(out)]) == 0
    df = pd.read_csv(out)
    assert len(df) == 8 + 16 + 16 + 32 + 32 + 64
    assert {"section", "case", "run", "r", "t", "a", "b", "h", "link_length", "torque_error",
            "end_angle", "end_x", "end_y"} <= set(df.columns)  # fmt: skip


def test_sensitivity_csv(tmp_path, capsys):
    out = tmp_path / "sens.csv"
    assert main(["sensitivity", "--cases", "1", "--include-length", "--out", str(out)]) == 0
    df = pd.read_csv(out)
    assert len(df) == 6 and "c_link_length" in df.columns and "L" in df.columns
    assert "NaN" not in capsys.readouterr().out  # absent dimensions print as blanks


def test_paper_prints_each_finding_with_numbers(capsys):
    assert main(["paper"]) == 0
    text = capsys.readouterr().out
    for key in "abcdef":
        assert f"({key}) " in text
    assert "ours:" in text and "findings reproduced under these conventions" in text


def test_console_entry_point_runs():
    proc = run("study", "--sections", "solid_circle", "--cases", "3")
    assert proc.returncode == 0, proc.stderr
    assert "solid_circle" in proc.stdout


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["--dim", "solid_circle.r=-0.02"], "solid_circle.r = -0.02"),
        (["--dim", "solid_circle.r=0"], "solid_circle.r = 0"),
        (["--dim", "solid_circle.r=nan"], "solid_circle.r = nan"),
        (["--dim", "solid_circle.r=inf"], "solid_circle.r = inf"),
        (["--dim", "solid_circle.r=1e300"], "<= 10 m"),
        (["--dim", "solid_circle.r=abc"], "solid_circle.r = 'abc'"),
        (["--dim", "solid_circle.q=0.1"], "solid_circle.q"),
        (["--dim", "solid_circle"], "SECTION.NAME=VALUE"),
        (["--dim", "ellipse.a=0.1"], "--dim"),
        (["--dim", "solid_trapezoid.b=0.07"], "solid_trapezoid.b = 0.07"),
        (["--dim", "hollow_rectangle.t=0.03", "--equal-area", "hollow_rectangle.a"],
         "No hollow_rectangle.a"),
        (["--equal-area", "solid_circle"], "--equal-area"),
        (["--motion-time", "0"], "--motion-time = 0"),
        (["--motion-time", "-2"], "--motion-time = -2"),
        (["--dim-tol", "1.0"], "--dim-tol = 1"),
        (["--torque-tol", "nan"], "argument --torque-tol: must be a finite number, not 'nan'"),
        (["--dim-band", "0.002", "0.001"], "--dim-band"),
        (["--dim-tol", "0.001", "--dim-band", "-0.001", "0.001"], "given alone"),
        (["--length-band", "-1.5", "0.1"], "--length-band"),
        (["--link-length", "0"], "--link-length = 0"),
        (["--link-length", "inf"], "argument --link-length: must be a finite number, not 'inf'"),
        (["--density", "-7850"], "--density = -7850"),
        (["--density", "7850", "--material", "steel"], "given alone"),
        (["--payload", "-1"], "--payload = -1"),
        (["--gravity", "nan"], "argument --gravity: must be a finite number, not 'nan'"),
        (["--sigma-level", "0"], "--sigma-level = 0"),
        (["--rtol", "0"], "--rtol = 0"),
        (["--time-limit", "0"], "--time-limit = 0"),
        (["--ellipse-scale", "-1"], "--ellipse-scale = -1"),
        (["--out", "/nonexistent-dir/x.csv"], "--out"),
        (["--sections", "ellipse"], "invalid choice: 'ellipse'"),
        (["--cases", "7"], "invalid choice: 7"),
        (["--link-length", "long"], "argument --link-length: must be a number, not 'long'"),
    ],
)  # fmt: skip
def test_bad_input_exits_2_with_one_clear_line(args, needle, capsys):
    """In process: an exception escaping main() would fail the test with its traceback."""
    base = (
        []
        if "--sections" in args
        else ["--sections", "solid_circle", "solid_trapezoid", "hollow_rectangle", "--cases", "3"]
    )
    try:
        status = main(["study", *base, *args])
    except SystemExit as exc:  # argparse's own errors
        status = exc.code
    err = capsys.readouterr().err
    assert status == 2, err
    assert needle in err
    assert len(err.strip().splitlines()) == 1


@pytest.mark.parametrize(
    "args", [["--dim", "solid_circle.r=-1"], ["--cases", "0"], ["--rtol", "x"]]
)
def test_bad_input_in_a_real_process_has_no_traceback(args):
    proc = run("study", *args)
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr and len(proc.stderr.strip().splitlines()) == 1


def test_overrides_that_make_cases_alike_keep_them_apart(capsys):
    args = ["study", "--sections", "solid_circle", "--cases", "3", "4", "--motion-time", "1",
            "--out", "-"]  # fmt: skip
    assert main(args) == 0
    df = pd.read_csv(__import__("io").StringIO(capsys.readouterr().out))
    assert df["case"].tolist() == ["T=1 m_p=0 g=0 θf=60°-3", "T=1 m_p=0 g=0 θf=60°-4"]


def test_an_override_equal_to_the_paper_keeps_the_paper_case_number(capsys):
    assert main(["study", "--sections", "solid_circle", "--cases", "2", "--motion-time", "2",
                 "--out", "-"]) == 0  # fmt: skip
    df = pd.read_csv(__import__("io").StringIO(capsys.readouterr().out))
    assert df["case"].tolist() == [2]


def test_study_compares_methods_in_one_file(tmp_path, capsys):
    out = tmp_path / "methods.csv"
    args = ["study", "--sections", "solid_circle", "--cases", "1", "3", "--method", "worst-case",
            "--method", "monte-carlo", "--method", "sobol", "--method", "unscented", "--method",
            "linear", "--samples", "512", "--seed", "4", "--out", str(out)]  # fmt: skip
    assert main(args) == 0
    assert "sampling noise" in capsys.readouterr().out
    df = pd.read_csv(out, keep_default_na=False)
    assert len(df) == 2 * 5
    assert set(STUDY_COLUMNS) | {"method", "mpp_std_error", "seconds"} <= set(df.columns)
    mc = df[df["method"] == "monte-carlo"]
    assert (mc["mpp_std_error"] != "").all()
    assert (df[df["method"] == "linear"]["mpp_std_error"] == "").all()
    assert df[df["method"] == "monte-carlo"]["n_runs"].tolist() == [512, 512]
    inside = pd.to_numeric(mc["inside_worst_case"])
    assert (inside > 0.99).all()  # the worst-case ellipse is ~3x the samples' 3σ one
    assert (df[df["method"] == "linear"]["inside_worst_case"] == "").all()
    again = tmp_path / "again.csv"
    assert main([*args[:-1], str(again)]) == 0
    cols = [c for c in df.columns if c != "seconds"]
    pd.testing.assert_frame_equal(pd.read_csv(again, keep_default_na=False)[cols], df[cols])


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["study", "--method", "bootstrap"], "invalid choice: 'bootstrap'"),
        (["study", "--method", "monte-carlo", "--samples", "1"], "samples = 1"),
        (["study", "--method", "monte-carlo", "--seed", "-1"], "seed = -1"),
        (["runs", "--method", "sobol"], "used with `study` only"),
    ],
)
def test_bad_method_input(args, needle, capsys):
    try:
        status = main([*args, "--sections", "solid_circle", "--cases", "3"])
    except SystemExit as exc:
        status = exc.code
    assert status == 2
    assert needle in capsys.readouterr().err


@pytest.mark.parametrize("args", [["study", "--cases", "3"], ["runs", "--out", "-"]])
def test_a_closed_pipe_ends_quietly(args):
    """`crosslink study | head -1`: no traceback when the reader has gone."""
    proc = subprocess.Popen([sys.executable, "-m", "crosslink", *args],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)  # fmt: skip
    proc.stdout.close()  # the reader leaves before anything is written
    _, err = proc.communicate(timeout=120)
    assert b"Traceback" not in err
    assert b"Exception ignored" not in err
    assert proc.returncode == 1


def test_probability_within_epsilon_in_the_methods_csv(capsys):
    args = ["study", "--sections", "solid_circle", "--cases", "1", "--method", "monte-carlo",
            "--method", "linear", "--samples", "2048", "--seed", "1", "--epsilon", "0.002",
            "--out", "-"]  # fmt: skip
    assert main(args) == 0
    df = pd.read_csv(__import__("io").StringIO(capsys.readouterr().out), keep_default_na=False)
    mc = df[df["method"] == "monte-carlo"].iloc[0]
    lo, p, hi = (float(mc[c]) for c in ("p_within_low", "p_within", "p_within_high"))
    assert 0 < lo <= p <= hi < 1
    assert df[df["method"] == "linear"].iloc[0]["p_within"] == ""


# -- output that cannot be written (issue 10, items 4 and 6) ---------------------------------
def _limited_write(limit: int):
    """preexec_fn: files larger than ``limit`` bytes fail with EFBIG (a full disk's twin)."""
    import resource
    import signal

    def apply() -> None:
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))

    return apply


def test_a_failed_write_leaves_the_existing_file_as_it_was(tmp_path):
    """It was opened with "w" and written in place: the old file was gone, half a CSV left."""
    out = tmp_path / "study.csv"
    out.write_text("the previous results\n")
    proc = subprocess.run([sys.executable, "-m", "crosslink", "study", "--out", str(out)],
                          capture_output=True, text=True, timeout=120,
                          preexec_fn=_limited_write(4096))  # fmt: skip
    assert proc.returncode == 2
    [line] = proc.stderr.splitlines()
    assert line.startswith(f"crosslink study: error: --out = '{out}' is invalid") and (
        "the file was not changed" in line
    )
    assert out.read_text() == "the previous results\n"
    assert [p.name for p in tmp_path.iterdir()] == ["study.csv"]  # no temporary file left


def test_a_written_file_replaces_the_old_one_whole_and_keeps_its_mode(tmp_path):
    out = tmp_path / "study.csv"
    out.write_text("old\n")
    out.chmod(0o640)
    assert main(["study", "--cases", "3", "--out", str(out)]) == 0
    assert out.read_text().startswith("section,case,") and (out.stat().st_mode & 0o777) == 0o640


@pytest.mark.parametrize(
    ("out", "needle"),
    [("", "--out = ''"), (".", "--out = '.'"), ("/no/such/folder/x.csv", "folder does not"),
     # review findings: these were found out only after the whole computation
     ("/proc/crosslink.csv", "no file can be made in /proc"),
     ("/sys/crosslink.csv", "no file can be made in /sys"),
     ("/tmp/crosslink-no-such-folder/", "--out = '/tmp/crosslink-no-such-folder/'")],
)  # fmt: skip
def test_an_out_that_cannot_be_a_file_is_refused_before_any_work(out, needle, capsys):
    assert main(["study", "--cases", "3", "--out", out]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""  # nothing was computed or printed first
    assert needle in captured.err and len(captured.err.splitlines()) == 1


def test_a_symbolic_link_is_followed_and_kept(tmp_path):
    """Review finding: --out renamed a file over the link, leaving its target as it was."""
    target, link = tmp_path / "target.csv", tmp_path / "link.csv"
    target.write_text("old\n")
    link.symlink_to(target.name)
    assert main(["study", "--cases", "3", "--out", str(link)]) == 0
    assert link.is_symlink() and target.read_text().startswith("section,case,")


def test_a_named_pipe_is_written_through_not_replaced(tmp_path):
    """Review finding: --out /dev/null made /dev/null a regular file (as root); a pipe too."""
    import os
    import stat
    import threading

    pipe = tmp_path / "pipe"
    os.mkfifo(pipe)
    got: list[str] = []
    reader = threading.Thread(target=lambda: got.append(pipe.read_text()), daemon=True)
    reader.start()
    assert main(["study", "--cases", "3", "--out", str(pipe)]) == 0
    reader.join(30)
    assert stat.S_ISFIFO(os.stat(pipe).st_mode)  # still a pipe
    assert got and got[0].startswith("section,case,")
    assert [p.name for p in tmp_path.iterdir()] == ["pipe"]  # no temporary file left


def test_dev_stdout_is_written_through_to_a_pipe_and_to_a_file_appended_to(tmp_path):
    """Review finding: /dev/stdout to a pipe was refused ('no file can be made in
    /proc/PID/fd'), and to a `>>` redirect it replaced the file the shell had opened."""
    args = [sys.executable, "-m", "crosslink", "study", "--cases", "3", "--out", "/dev/stdout"]
    piped = subprocess.run(args, capture_output=True, text=True, timeout=120)
    assert piped.returncode == 0, piped.stderr
    assert "section,case," in piped.stdout
    kept = tmp_path / "kept.csv"
    kept.write_text("keep\n")
    with kept.open("a") as stream:
        appended = subprocess.run(args, stdout=stream, stderr=subprocess.PIPE, text=True,
                                  timeout=120)  # fmt: skip
    assert appended.returncode == 0, appended.stderr
    text = kept.read_text()
    assert text.startswith("keep\n") and "section,case," in text


def test_only_descriptors_devices_and_pipes_are_written_through(tmp_path):
    """A regular file is replaced whole wherever it is, /dev/shm too (one CSV after two
    writes, not two appended); a descriptor's name or a device is written through."""
    import os
    import tempfile

    from crosslink.cli import _written_through

    for path in ("/dev/stdout", "/dev/stderr", "/dev/fd/1", "/proc/123/fd/1", "/dev/null"):
        assert _written_through(path), path
    folder = "/dev/shm" if os.path.isdir("/dev/shm") else str(tmp_path)
    handle, shm = tempfile.mkstemp(suffix=".csv", dir=folder)
    os.close(handle)
    try:
        assert not _written_through(shm)
        for _ in range(2):
            assert main(["study", "--cases", "3", "--out", shm]) == 0
        with open(shm) as stream:
            assert stream.read().count("section,case,") == 1
    finally:
        os.unlink(shm)


def test_the_design_file_is_not_overwritten_by_out(tmp_path, capsys):
    design = tmp_path / "d.toml"
    design.write_text((Path(__file__).parents[1] / "examples" / "aluminium_arm.toml").read_text())
    before = design.read_text()
    assert main(["study", "--design", str(design), "--out", str(design)]) == 2
    assert "must be another file than --design" in capsys.readouterr().err
    assert design.read_text() == before


@pytest.mark.parametrize(
    "args", [["study", "--cases", "3"], ["study", "--cases", "3", "--out", "-"]]
)
def test_a_full_stdout_is_one_line_and_status_1(args):
    with open("/dev/full", "w") as full:
        proc = subprocess.run([sys.executable, "-m", "crosslink", *args], stdout=full,
                              stderr=subprocess.PIPE, text=True, timeout=120)  # fmt: skip
    assert proc.returncode == 1
    assert proc.stderr.splitlines() == [
        "crosslink study: error: cannot write to standard output (No space left on device)"
    ]


def test_a_closed_stdout_is_one_line_and_status_1():
    """`crosslink study >&-` printed nothing and returned 0."""
    proc = subprocess.run([sys.executable, "-m", "crosslink", "study", "--cases", "3"],
                          stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                          timeout=120, preexec_fn=lambda: __import__("os").close(1))  # fmt: skip
    assert proc.returncode == 1
    assert proc.stderr.splitlines() == ["crosslink study: error: standard output is closed"]


def test_ctrl_c_during_a_long_run_is_one_line_and_status_130(tmp_path):
    import signal
    import time

    out = tmp_path / "slow.csv"
    out.write_text("kept\n")
    proc = subprocess.Popen([sys.executable, "-m", "crosslink", "study", "--motion-time", "60",
                             "--out", str(out)], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)  # fmt: skip
    time.sleep(3.0)  # imports done, deep in the integration (it takes ~40 s)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130
    assert err.splitlines() == ["crosslink: interrupted (Ctrl-C); nothing more was written"]
    assert out.read_text() == "kept\n"


def test_any_family_from_its_start_on_the_command_line(capsys):
    """--sections takes the core's families (not only the paper's six); --dim changes them,
    and each but the paper's six is then re-solved to the paper's area (issue 23: equal area
    unless said), as the dashboard's "Your sections" are."""
    from crosslink.export import study_csv
    from crosslink.presets import example_section
    from crosslink.sections import solve_equal_area

    args = ["study", "--sections", "i_beam", "polygon", "solid_circle", "--dim",
            "i_beam.b=0.06", "--cases", "1", "--out", "-"]  # fmt: skip
    assert main(args) == 0
    out, err = capsys.readouterr()
    sections = {k: example_section(k) for k in ("i_beam", "polygon", "solid_circle")}
    sections["i_beam"] = solve_equal_area(sections["i_beam"].replace(b=0.06),
                                          crosslink.PAPER_AREA, "tw")  # fmt: skip
    sections["polygon"] = solve_equal_area(sections["polygon"], crosslink.PAPER_AREA, "height")
    for section in sections.values():
        assert section.properties.area == pytest.approx(crosslink.PAPER_AREA, rel=1e-9)
    assert out == study_csv(crosslink.run_study(sections, [1]))
    # the paper's solid circle is its own (its Table 2 size); the other two are said
    assert err.splitlines() == [
        f"i_beam: tw = {sections['i_beam'].dimensions['tw'] * 1e3:.4g} mm, re-solved to the "
        "equal area 1256.6 mm² (--area free keeps its own)",
        f"polygon: height = {sections['polygon'].dimensions['height'] * 1e3:.4g} mm, "
        "re-solved to the equal area 1256.6 mm² (--area free keeps its own)"]  # fmt: skip
    frame = pd.read_csv(io.StringIO(out))
    assert frame["section_area"].tolist() == pytest.approx([crosslink.PAPER_AREA] * 3)
    # --quiet: the CSV alone, nothing on standard error
    assert main([*args, "--quiet"]) == 0
    assert capsys.readouterr() == (out, "")


def test_the_papers_six_with_every_default_are_the_papers_own(capsys):
    from crosslink.export import study_csv

    assert main(["study", "--out", "-"]) == 0
    out, err = capsys.readouterr()
    assert out == study_csv(crosslink.run_study()) and err == ""


def test_equal_area_re_solves_a_changed_section_to_the_papers_area(capsys):
    from crosslink.export import study_csv
    from crosslink.sections import solve_equal_area

    assert main(["study", "--sections", "hollow_circle", "--dim", "hollow_circle.t=0.008",
                 "--equal-area", "hollow_circle.r", "--cases", "1", "--out", "-"]) == 0
    section = solve_equal_area(crosslink.HollowCircle(0.015, 0.008), crosslink.PAPER_AREA, "r")
    out, err = capsys.readouterr()
    assert out == study_csv(crosslink.run_study({"hollow_circle": section}, [1]))
    assert err == (f"hollow_circle: r = {section.r * 1e3:.4g} mm, re-solved to the equal area "
                   "1256.6 mm² (--area free keeps its own)\n")  # fmt: skip


def test_area_free_keeps_each_sections_own_size(capsys):
    from crosslink.export import study_csv
    from crosslink.presets import example_section

    args = ["study", "--sections", "i_beam", "solid_circle", "--dim", "i_beam.tw=0.006",
            "--cases", "1", "--area", "free", "--out", "-"]  # fmt: skip
    assert main(args) == 0
    sections = {k: example_section(k) for k in ("i_beam", "solid_circle")}
    sections["i_beam"] = sections["i_beam"].replace(tw=0.006)
    out, err = capsys.readouterr()
    assert out == study_csv(crosslink.run_study(sections, [1])) and err == ""


def test_a_given_area_re_solves_the_papers_six_too(capsys):
    from crosslink.export import study_csv
    from crosslink.sections import solve_equal_area

    assert main(["study", "--sections", "hollow_circle", "--equal-area", "hollow_circle.r",
                 "--area", "0.001", "--cases", "1", "--out", "-", "--quiet"]) == 0
    section = solve_equal_area(crosslink.PAPER_SECTIONS["hollow_circle"], 0.001, "r")
    expected = study_csv(crosslink.run_study({"hollow_circle": section}, [1]))
    assert capsys.readouterr().out == expected


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["--dim", "i_beam.tw=0.006"], "--dim = 'i_beam.tw=0.006' is invalid: must be a "
         "dimension other than i_beam.tw, which is re-solved for the equal area 1256.6 mm²: "
         "name another with --equal-area i_beam.NAME, or keep the section's own area with "
         "--area free"),
        (["--equal-area", "i_beam.h", "--equal-area", "i_beam.b"], "--equal-area = 'i_beam.b' "
         "is invalid: must be one dimension per section (i_beam.h is given already)"),
        (["--dim", "i_beam.h=0.12", "--equal-area", "i_beam.h"], "--equal-area = 'i_beam.h' "
         "is invalid: must be a dimension that --dim does not set (i_beam.h=0.12)"),
        (["--area", "1e300"], "i_beam cannot be re-solved to --area 1e+306 mm² through tw: No "
         "i_beam.tw in"),
        (["--dim", "i_beam.b=2"], "i_beam cannot be re-solved to the equal area (--area) "
         "1256.6 mm² through tw"),
        (["--dim", "i_beam.tw=0.006", "--area", "1e-3"], "--dim = 'i_beam.tw=0.006' is "
         "invalid: must be a dimension other than i_beam.tw, which is re-solved for the equal "
         "area 1000 mm²: name another with --equal-area i_beam.NAME, or keep the section's own "
         "area with --area free"),
        (["--equal-area", "i_beam.b", "--area", "free"], "--equal-area = 'i_beam.b' is "
         "invalid: must be left out with --area free"),
        (["--area", "big"], "--area = 'big' is invalid: must be an area > 0 m² or 'free'"),
        (["--area", "nan"], "--area = nan is invalid: must be a finite area > 0 m² or 'free'"),
        (["--area", "0"], "--area = 0 is invalid"),
        (["--area", "1e-3", "--design", "examples/catalogue.toml"], "--area = '1e-3' is "
         "invalid: must be left out with --design"),
    ],
)  # fmt: skip
def test_bad_area_input_exits_2_with_one_line(args, needle, capsys):
    base = ["study", "--sections", "i_beam", "--out", "-"]
    if "--design" in args:
        base = ["study", "--out", "-"]
    assert main([*base, *args]) == 2
    err = capsys.readouterr().err
    assert needle in err and err.count("\n") == 1


def test_the_families_list_says_where_each_starts(capsys):
    assert main(["sections"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert len(lines) == len(crosslink.sections.SECTION_TYPES)
    assert any(line.startswith("i_beam") and line.endswith(
        "--sections starts at b=0.05, h=0.1, tf=0.008, tw=0.005 with tw=0.00543616 for the "
        "equal area (--area re-solves tw)") for line in lines)  # fmt: skip
    assert any(line.startswith("hollow_circle") and line.endswith(
        "--sections starts at r=0.015, t=0.01 (--area re-solves t)") for line in lines)


def test_help_prints_percent_signs_once(capsys):
    """Issue 13: an argument group's title is not %-formatted, so it printed '0.1 %%'."""
    with pytest.raises(SystemExit):
        main(["study", "--help"])
    out = capsys.readouterr().out
    assert "0.001 = 0.1 %)" in out and "%%" not in out


@pytest.mark.parametrize(
    "args",
    [["answer"], ["allocate"], ["optimise", "--family", "hollow_circle", "--objective", "miss"]],
)
def test_a_flag_not_given_is_said_missing_not_none(args, capsys):
    """Issue 23: "--epsilon = None is invalid" printed the literal None for a flag not given."""
    assert main([*args, "--cases", "1"]) == 2
    err = capsys.readouterr().err
    assert "--epsilon is missing: it must be" in err and "None" not in err


# -- the propagation methods of a design file: every arm (issue 21) -------------------------
EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


#: A two-link PD arm of few parameters (6: 64 corners), two sections compared on link 1.
SMALL_ARM = """
[sections.rod]
family = "solid_circle"
r = 0.02
[sections.pipe]
family = "hollow_circle"
r = 0.03
t = 0.008
[arm]
payload_mass = 2.0
compare_link = 1
[[arm.links]]
section = "rod"
length = 0.5
[[arm.links]]
section = "rod"
length = 0.4
[arm.motion]
targets = [1.0, 0.5]
motion_time = 0.5
[arm.control]
kind = "pd"
bandwidth = 31.4
"""


def test_a_two_link_pd_design_compares_methods(tmp_path, capsys):
    """`study --design --method` was refused; now every arm of the file, every method. The
    worst-case rows are the design's own study (its corners, integrated on the study's path)."""
    design = tmp_path / "arm.toml"
    design.write_text(SMALL_ARM)
    methods, study = tmp_path / "methods.csv", tmp_path / "study.csv"
    assert main(["study", "--design", str(design), "--method", "worst-case", "--method",
                 "unscented", "--out", str(methods)]) == 0  # fmt: skip
    assert main(["study", "--design", str(design), "--out", str(study)]) == 0
    capsys.readouterr()
    got, own = pd.read_csv(methods), pd.read_csv(study)
    assert got["section"].tolist() == ["rod", "rod", "pipe", "pipe"]
    assert got["n_runs"].tolist() == [2**6, 2 * 6 + 1, 2**7, 2 * 7 + 1]
    worst = got[got["method"] == "worst-case"].reset_index(drop=True)
    assert worst["section"].tolist() == own["section"].tolist()
    assert worst["case"].tolist() == own["case"].tolist() == ["move", "move"]
    # the study integrates the two arms in one batch, the model each alone (BATCH_ABS)
    np.testing.assert_allclose(worst["mpp_x"], own["mpp_x"], rtol=0, atol=1e-9)
    np.testing.assert_allclose(worst["semi_major"], own["semi_major"], rtol=1e-6)
    np.testing.assert_allclose(worst["link2_TI"], own["link2_TI"], rtol=1e-12)
    assert {"link1_K", "link2_L"} <= set(got.columns) and "TI" not in got.columns


def test_a_one_link_design_compares_methods_as_the_flags_do(tmp_path, capsys):
    """The same sections and case from a design file and from flags: the same table."""
    design = tmp_path / "one.toml"
    design.write_text("paper_sections = true\ncases = [2]\n")
    tail = ["--method", "monte-carlo", "--method", "linear", "--samples", "256", "--seed", "3",
            "--out", "-"]  # fmt: skip
    assert main(["study", "--design", str(design), *tail]) == 0
    from_file = pd.read_csv(io.StringIO(capsys.readouterr().out))
    assert main(["study", "--cases", "2", *tail]) == 0
    from_flags = pd.read_csv(io.StringIO(capsys.readouterr().out))
    cols = [c for c in from_flags.columns if c != "seconds"]
    pd.testing.assert_frame_equal(from_file[cols], from_flags[cols])


@pytest.mark.parametrize("command", ["runs", "sensitivity", "sobol", "allocate", "report"])
@pytest.mark.parametrize("design", ["two_link_arm.toml", "catalogue.toml"])
def test_a_design_s_methods_are_for_study_only(command, design, capsys):
    args = [command, "--design", str(EXAMPLES / design), "--method", "linear"]
    if command == "allocate":
        args += ["--epsilon", "0.001"]
    assert main(args) == 2
    assert "--method = ['linear'] is invalid: must be used with `study` only" in (
        capsys.readouterr().err)


def test_a_study_prints_each_case_s_verdict_after_its_table(capsys):
    """The answer first on the dashboard; on the command line after the table it comes from."""
    from crosslink.verdict import candidates_of_study, verdict

    assert main(["study", "--cases", "1", "3"]) == 0
    out = capsys.readouterr().out
    result = crosslink.run_study(cases=[1, 3])
    for case in ("1", "3"):
        found = [r for r in result.results if r.case_name == case]
        assert f"verdict, case {case}: {verdict(candidates_of_study(found)).text}\n" in out
    assert main(["study", "--sections", "solid_circle", "--cases", "1"]) == 0
    assert "verdict" not in capsys.readouterr().out  # one section: nothing to choose


def test_an_arm_comparison_prints_its_wall_time_once_and_its_verdict(tmp_path, capsys,
                                                                     monkeypatch):
    """Regression: the comparison's runs share one batch, whose time each result carries;
    the command line added them (56 s printed for a 9 s run of the two-link example)."""
    import types

    from crosslink import cli
    from crosslink.verdict import candidates_of_arms, verdict

    design = tmp_path / "arm.toml"
    design.write_text(SMALL_ARM)
    clock = iter([100.0, 103.5])
    monkeypatch.setattr(cli, "time", types.SimpleNamespace(perf_counter=lambda: next(clock)))
    assert main(["study", "--design", str(design)]) == 0
    out = capsys.readouterr().out
    assert "(192 runs of a 2-link arm, pd, in 3.50 s)" in out
    spec = cli.load_design(str(design)).arm
    results = cli.compare_link_sections(spec.arm, 1, spec.compare, spec.motion,
                                        cli.load_design(str(design)).options, spec.control)
    assert f"verdict, link 1: {verdict(candidates_of_arms(results)).text}\n" in out
