"""Design sweeps (issue 14 item 4): serial and Dask give identical tables; the Pareto front."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import crosslink
from crosslink import sweep as sw
from crosslink.cli import main
from crosslink.errors import InvalidParameterError
from crosslink.export import table_csv
from crosslink.sections import SECTION_TYPES
from crosslink.uncertainty import Band, Tolerances

CASE = crosslink.PAPER_CASES[1]
SMALL = {"families": ["hollow_circle", "rectangular_tube"], "designs": 16, "cases": [1, 3],
         "levels": (1.0, 2.0), "chunk": 8}  # fmt: skip


@pytest.fixture(scope="module")
def cluster():
    """Two worker processes, as `--scheduler local` starts on this machine."""
    from dask.distributed import Client

    with sw.local_cluster(2) as c, Client(c) as client:
        yield c, client


@pytest.fixture(scope="module")
def serial():
    return sw.sweep_designs(**SMALL)


@pytest.mark.slow
def test_dask_and_serial_sweeps_give_identical_csvs(cluster, serial):
    """Issue 14: the same CSV from this process, a client, and a scheduler's address."""
    c, client = cluster
    on_client = sw.sweep_designs(**SMALL, scheduler=client)
    on_address = sw.sweep_designs(**SMALL, scheduler=c.scheduler_address)
    assert on_address.scheduler == c.scheduler_address
    assert table_csv(on_client.frame) == table_csv(serial.frame)
    assert table_csv(on_address.frame) == table_csv(serial.frame)
    assert serial.chunks == 2 * 2 * -(-len(serial.frame) // (2 * 2 * 8))


def test_the_local_cluster_the_command_line_starts(tmp_path, capsys):
    args = ["sweep", "--family", "hollow_circle", "--designs", "8", "--cases", "1",
            "--chunk", "4"]  # fmt: skip
    assert main([*args, "--scheduler", "local", "--out", str(tmp_path / "d.csv")]) == 0
    assert main([*args, "--out", str(tmp_path / "s.csv")]) == 0
    assert (tmp_path / "d.csv").read_bytes() == (tmp_path / "s.csv").read_bytes()
    captured = capsys.readouterr()
    assert "2/2 chunks" in captured.err and "on serial" in captured.out


def test_a_row_is_the_study_of_its_own_design(serial):
    """Rebuilt from its dimensions, one design alone gives the row's measures."""
    frame = serial.frame
    for _, row in frame.sample(4, random_state=0).iterrows():
        cls = SECTION_TYPES[row["family"]]
        dims = {n: row[f"dim_{n}"] for n in cls.dimension_names()}
        section = cls(**dims)
        opts = crosslink.StudyOptions()
        if row["level"] == 2.0:
            opts = crosslink.StudyOptions(tolerances=Tolerances(
                dimension=Band(-0.002, 0.002), length=Band(-0.002, 0.002),
                torque=Band(-0.004, 0.004)))  # fmt: skip
        case = crosslink.PAPER_CASES[int(row["case"])]
        result = crosslink.run_study({"x": section}, [case], opts).results[0]
        assert row["mpd"] == pytest.approx(result.measures.mpd, rel=1e-9)
        assert row["deflection"] == pytest.approx(result.beam.worst_static_deflection, rel=1e-12)
        assert row["mass"] == pytest.approx(result.beam.mass, rel=1e-12)
        assert row["area"] == pytest.approx(crosslink.PAPER_AREA, rel=1e-9)


def test_a_free_area_draws_different_areas_and_progress_is_reported():
    calls = []
    r = sw.sweep_designs(["solid_rectangle"], 8, [1], area=None, chunk=3,
                         progress=lambda d, t: calls.append((d, t)))  # fmt: skip
    assert r.frame["area"].nunique() == 8 and r.skipped == {"solid_rectangle": 0}
    assert calls == [(1, 3), (2, 3), (3, 3)]


def test_the_pareto_front_of_a_known_table():
    frame = pd.DataFrame({
        "case": "1", "level": 1.0,
        "mass": [1.0, 2.0, 1.0, 3.0, 2.0],
        "deflection": [3.0, 1.0, 3.0, 3.0, 2.0],
        "mpd": [1.0, 1.0, 1.0, 1.0, 1.0],
    })  # fmt: skip
    # row 2 duplicates row 0 (neither dominates); row 3 is beaten by all; row 4 by row 1
    assert sw.pareto_front(frame).tolist() == [True, True, True, False, False]
    with pytest.raises(InvalidParameterError, match="measures = 'cost'"):
        sw.pareto_front(frame, ["cost"])


@settings(max_examples=40, deadline=None)
@given(st.lists(st.tuples(*[st.integers(0, 5)] * 3), min_size=1, max_size=30))
def test_the_front_is_undominated_and_dominates_the_rest(points):
    frame = pd.DataFrame(points, columns=["mass", "deflection", "mpd"]).astype(float)
    frame["case"], frame["level"] = "1", 1.0
    front = sw.pareto_front(frame)
    v = frame[["mass", "deflection", "mpd"]].to_numpy()

    def dominates(a, b):
        return np.all(v[a] <= v[b]) and np.any(v[a] < v[b])

    for k in range(len(v)):
        beaten = any(dominates(j, k) for j in range(len(v)))
        assert front[k] == (not beaten)


@pytest.mark.parametrize(
    ("kwargs", "needle"),
    [
        ({"families": []}, "families = [] is invalid"),
        ({"families": "hollow_circle"}, "families = 'hollow_circle' is invalid"),
        ({"families": ["blob"]}, "family = 'blob'"),
        ({"families": ["polygon"]}, "not polygon"),
        ({"designs": 0}, "designs = 0 is invalid: must be an integer from 1 to"),
        ({"chunk": 0}, "chunk = 0"),
        ({"levels": []}, "levels = [] is invalid"),
        ({"levels": [-1.0]}, "levels = -1"),
        ({"seed": -1}, "seed = -1"),
        ({"area": -1.0}, "area = -1"),
        ({"scheduler": "nowhere"}, "scheduler = 'nowhere' is invalid"),
    ],
)
def test_bad_input_names_the_parameter(kwargs, needle):
    args = {"families": ["hollow_circle"], "designs": 2, "cases": [1], **kwargs}
    with pytest.raises(InvalidParameterError) as info:
        sw.sweep_designs(**args)
    assert needle in str(info.value)


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["--designs", "0"], "--designs = 0 is invalid"),
        (["--chunk", "0"], "--chunk = 0 is invalid"),
        (["--levels", "0"], "--levels = 0 is invalid"),
        (["--area", "wide"], "--area = 'wide' is invalid"),
        (["--scheduler", "nowhere"], "--scheduler = 'nowhere' is invalid"),
        (["--seed", "-2"], "--seed = -2 is invalid"),
        (["--sections", "solid_circle"], "--sections = ['solid_circle'] is invalid"),
        # a design file gives the sweep its cases and conventions: not beside --cases
        (["--design", "examples/catalogue.toml"], "--cases = [1] is invalid: must be left out "
                                                  "with --design"),
        # review findings: a repeated level swept every design twice, all on the front;
        # an area no design reaches wrote an empty CSV with status 0
        (["--levels", "1", "1"], "--levels = [1.0, 1.0] is invalid: must be distinct"),
        (["--area", "1"], "no drawn design formed a section (hollow_circle: 2 drawn) at the "
                          "area 1 m²: choose an area the families can reach, or --area free"),
    ],
)  # fmt: skip
def test_bad_sweep_input_exits_2_with_one_line(args, needle, capsys):
    assert main(["sweep", "--family", "hollow_circle", "--designs", "2", "--cases", "1",
                 *args]) == 2  # fmt: skip
    err = capsys.readouterr().err
    assert needle in err and err.count("\n") == 1 and "Traceback" not in err


def test_without_dask_only_serial_runs(monkeypatch):
    import sys

    monkeypatch.setitem(sys.modules, "dask.distributed", None)  # import fails
    with pytest.raises(InvalidParameterError, match="'serial' without Dask installed"):
        sw.sweep_designs(["hollow_circle"], 2, [1], scheduler="local")
    assert len(sw.sweep_designs(["hollow_circle"], 2, [1]).frame) == 2


def test_a_chunk_gives_the_same_numbers_whatever_the_blas_threads():
    """Regression: the integrator's steps go through OpenBLAS, and its thread count (the
    client's 2 here, a Dask worker's 1) moved the MPD of some batches by up to 1.5e-11
    relative, so the benchmark's serial and Dask CSVs differed in 1,792 of 10,013 rows."""
    from threadpoolctl import threadpool_limits

    designs = sw._draw("hollow_rectangle", 512, None, 2)[0][256:]  # a chunk that moved
    assert len(designs) == 256  # x 32 runs each
    options = crosslink.StudyOptions()
    with threadpool_limits(limits=2, user_api="blas"):
        two = sw.evaluate_chunk(designs, "1", CASE, 1.0, options)
    with threadpool_limits(limits=1, user_api="blas"):
        one = sw.evaluate_chunk(designs, "1", CASE, 1.0, options)
    assert table_csv(two) == table_csv(one)


@pytest.mark.slow
def test_a_local_cluster_does_not_run_the_parent_s_main_script(tmp_path, monkeypatch):
    """Regression: after Streamlit's AppTest (or in a Streamlit server) ``__main__`` is a page
    script, which each spawned Dask worker imported again and ran; in the full suite the
    workers then failed to start ("Nanny failed to start")."""
    import sys
    import types

    script = tmp_path / "page.py"
    script.write_text("raise RuntimeError('a page script ran in a Dask worker')\n")
    page = types.ModuleType("__main__")
    page.__file__ = str(script)
    monkeypatch.setitem(sys.modules, "__main__", page)
    r = sw.sweep_designs(["hollow_circle"], 4, [1], chunk=2, scheduler="local")
    assert len(r.frame) == 4 and r.chunks == 2
    assert sys.modules["__main__"] is page  # put back


def test_rounding_in_a_constant_measure_does_not_decide_the_front():
    """Regression: at equal area every mass is the same but for ~1e-13, and the front of
    (mass, deflection, mpd) held 7 of 16 hollow circles instead of the 1 that (deflection,
    mpd) alone gives."""
    frame = sw.sweep_designs(["hollow_circle"], 16, [1]).frame
    assert frame["mass"].max() / frame["mass"].min() - 1 < 1e-9
    assert (sw.pareto_front(frame).tolist()
            == sw.pareto_front(frame, ["deflection", "mpd"]).tolist())  # fmt: skip


def test_a_family_s_designs_do_not_depend_on_the_others_swept():
    alone = sw.sweep_designs(["hollow_circle"], 8, [1]).frame
    beside = sw.sweep_designs(["i_beam", "hollow_circle"], 8, [1]).frame
    beside = beside[beside["family"] == "hollow_circle"].reset_index(drop=True)
    assert alone["dim_r"].tolist() == beside["dim_r"].tolist()


@pytest.mark.parametrize(
    ("call", "needle"),
    [
        (lambda: sw.pareto_front([1, 2]), "frame = 'list' is invalid"),
        (lambda: sw.pareto_front(pd.DataFrame({"case": [1], "level": [1]}), []), "measures"),
        (
            lambda: sw.pareto_front(pd.DataFrame({"case": [1], "level": [1], "mass": [1]}), "mass"),
            "measures = 'mass'",
        ),
        (lambda: sw.sweep_designs(["hollow_circle"], 2, [1], progress=5), "progress = 5"),
        (
            lambda: sw.sweep_designs(["hollow_circle"], 2, [1], scheduler="tcp://"),
            "scheduler = 'tcp://'",
        ),
    ],
)
def test_more_bad_input_is_named(call, needle):
    with pytest.raises(InvalidParameterError) as info:
        call()
    assert needle in str(info.value)


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["--epsilon", "0.1"], "--epsilon = 0.1 is invalid: must be left out with sweep"),
        (["--samples", "64"], "--samples = 64 is invalid: must be left out with sweep"),
        (["--dim-tol", "0.05", "--levels", "100"], "--levels = [100.0] is invalid"),
    ],
)
def test_options_a_sweep_would_ignore_are_refused(args, needle, capsys):
    assert main(["sweep", "--family", "hollow_circle", "--designs", "2", *args]) == 2
    assert needle in capsys.readouterr().err


# -- the other batched work on Dask: Sobol' scramblings, optimiser generations ----------------
@pytest.mark.slow
def test_sobol_indices_on_dask_equal_the_serial_ones():
    from crosslink import gsa

    section, case = crosslink.PAPER_SECTIONS["hollow_trapezoid"], crosslink.PAPER_CASES[1]
    serial = gsa.link_sobol(section, case, 256, seed=3)
    dask = gsa.link_sobol(section, case, 256, seed=3, scheduler="local")
    assert dask.frame().equals(serial.frame())


@pytest.mark.slow
def test_an_optimisation_on_dask_finds_the_serial_optimum_to_the_last_digit():
    from crosslink import optimise

    case = crosslink.PAPER_CASES[1]
    kwargs = {"generations": 3, "population": 5, "chunk": 8}
    serial = optimise.optimise_section("hollow_circle", case, "mpd", **kwargs)
    dask = optimise.optimise_section("hollow_circle", case, "mpd", scheduler="local", **kwargs)
    assert dask.section == serial.section
    assert dask.value == serial.value
    assert dask.paper.equals(serial.paper)


@pytest.mark.parametrize("chunk", [0, -1, 2.5, True, np.True_, 70_000])
def test_a_bad_optimiser_chunk_is_named(chunk):
    from crosslink import optimise

    with pytest.raises(crosslink.InvalidParameterError, match=r"chunk = .* integer from 1"):
        optimise.optimise_section("hollow_circle", crosslink.PAPER_CASES[1], chunk=chunk)


def test_a_numpy_integer_chunk_is_an_integer():
    from crosslink import optimise

    r = optimise.optimise_section("hollow_circle", crosslink.PAPER_CASES[1], "deflection",
                                  generations=1, population=4, chunk=np.int64(4))  # fmt: skip
    assert r.evaluations > 0


def test_run_tasks_keeps_the_order_and_names_a_bad_scheduler():
    from crosslink.tasks import run_tasks

    assert run_tasks(pow, [(2, k) for k in range(5)]) == ([1, 2, 4, 8, 16], "serial")
    with pytest.raises(crosslink.InvalidParameterError, match="scheduler = 'nowhere'"):
        run_tasks(pow, [(2, 1)], "nowhere")
    with pytest.raises(crosslink.InvalidParameterError, match="calls = None is invalid"):
        run_tasks(pow, None)  # type: ignore[arg-type]
    with pytest.raises(crosslink.InvalidParameterError, match="progress = 3 is invalid"):
        run_tasks(pow, [(2, 1)], progress=3)  # type: ignore[arg-type]


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["sobol", "--sections", "hollow_circle", "--cases", "1", "--samples", "64",
          "--scheduler", "nowhere"], "--scheduler = 'nowhere' is invalid"),
        (["sobol", "--sections", "hollow_circle", "--cases", "1", "--morris", "4",
          "--scheduler", "local"], "--scheduler = 'local' is invalid: must be left out with"),
        (["optimise", "--family", "hollow_circle", "--cases", "1", "--chunk", "0"],
         "--chunk = 0 is invalid: must be an integer from 1"),
        (["optimise", "--family", "hollow_circle", "--cases", "1", "--generations", "1",
          "--scheduler", "tcp"], "--scheduler = 'tcp' is invalid"),
    ],
)  # fmt: skip
def test_a_bad_scheduler_or_chunk_on_the_command_line_is_one_line(capsys, argv, needle):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert needle in err, err
    assert err.count("\n") == 1


@pytest.mark.slow
def test_sobol_on_the_command_line_gives_the_same_csv_on_dask(capsys):
    argv = ["sobol", "--sections", "hollow_circle", "--cases", "1", "--samples", "64",
            "--seed", "5", "--out", "-"]  # fmt: skip
    assert main(argv) == 0
    serial = capsys.readouterr().out
    assert main([*argv, "--scheduler", "local"]) == 0
    assert capsys.readouterr().out == serial


@pytest.mark.slow
def test_a_listener_that_is_not_dask_is_refused_in_bounded_time(monkeypatch):
    """Review finding: an HTTP server (or any silent port) at --scheduler hung for ever,
    Dask's own timeout notwithstanding."""
    import socket
    import time

    from crosslink import tasks

    monkeypatch.setattr(tasks, "CONNECT_TIMEOUT", 1.0)
    with socket.socket() as silent:
        silent.bind(("127.0.0.1", 0))
        silent.listen()
        address = f"tcp://127.0.0.1:{silent.getsockname()[1]}"
        start = time.monotonic()
        with pytest.raises(crosslink.InvalidParameterError) as err, tasks.connected(address):
            pass
        assert time.monotonic() - start < 30
    assert f"scheduler = '{address}' is invalid: must be the address of a running Dask " in str(
        err.value
    )


@pytest.mark.parametrize("address", ["tls://127.0.0.1:1", "ucx://127.0.0.1:1"])
def test_other_protocols_are_named_not_a_traceback(capsys, address):
    """Review finding: tls:// and ucx:// raised Dask's TypeError (a traceback, status 1)."""
    argv = ["sobol", "--sections", "solid_circle", "--cases", "1", "--samples", "16",
            "--scheduler", address]  # fmt: skip
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert "must be a tcp:// address of a running Dask scheduler. Other protocols" in err
    assert err.count("\n") == 1


def test_an_error_part_way_is_on_a_line_of_its_own_not_after_the_bar():
    """Review finding: '[####....] 1/4 chunkscrosslink sweep: error: ...' on one line."""
    import subprocess
    import sys

    proc = subprocess.run(
        [sys.executable, "-m", "crosslink", "sweep", "--family", "hollow_circle", "--cases",
         "1", "2", "3", "4", "--designs", "2", "--max-steps", "20", "--out", "-"],
        capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    assert proc.returncode == 2
    last = proc.stderr.rstrip("\n").split("\n")[-1]  # a bar redraws itself with \r
    assert last.startswith("crosslink sweep: error: The forward dynamics"), proc.stderr
    assert "chunks\n" in proc.stderr and proc.stdout == ""
