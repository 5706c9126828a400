"""Hostile design files: every wrong type, size, depth or file kind is one DesignFileError.

Issue 24's reproductions (219 probes, 20 failed): ``family = ["x"]``, ``family = {x = 1}``,
``[[arm.links]] section = ["a"]``, ``options = 3``, ``options = [1]``, ``tolerances = 3 /
"x" / [1]``, ``[options] material = 5``, ``material = {a = 1}``, an ``[options.material]``
table and arrays nested about 500 deep gave TypeError, KeyError, ValueError or
RecursionError; ``read_design(None)``, ``read_design(b"…")``, ``load_design(None)`` and
``load_design(5)`` raised AttributeError or TypeError; ``crosslink study --design
/dev/zero`` grew to 6 GB and a FIFO blocked for ever; ``compare_link = 1.0`` named neither
the file nor the key; ``equal_area = "zz"`` was reported as ``free = 'zz'``. Then a fuzz over
every key of the schema (:data:`crosslink.designfile.SCHEMA`).
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import subprocess
import sys
import threading
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from crosslink.cli import main
from crosslink.designfile import (
    MAX_BYTES,
    MAX_DEPTH,
    SCHEMA,
    Design,
    DesignFileError,
    load_design,
    read_design,
    section_schema,
)
from crosslink.sections import SECTION_TYPES

ROOT = Path(__file__).resolve().parent.parent
ONE_LINK = """
paper_sections = true
cases = [1]
[sections.box]
family = "rectangular_tube"
b = 0.04
h = 0.06
tw = 0.003
tf = 0.003
"""
ARM = (ROOT / "examples" / "two_link_arm.toml").read_text()


@pytest.mark.parametrize(("text", "match"), [
    (ONE_LINK + '[sections.x]\nfamily = ["x"]\n', r"\[sections\.x\]: family = \['x'\] is invalid: must be one of"),
    (ONE_LINK + "[sections.x]\nfamily = {x = 1}\n", r"\[sections\.x\]: family = \{'x': 1\} is invalid"),
    (ONE_LINK + "options = 3\n", r"\[sections\.box\]: unknown key 'options'"),  # its key
    ("options = 3\n" + ONE_LINK, r"the top level: options = 3 is invalid: must be a table"),
    ("options = [1]\n" + ONE_LINK, r"the top level: options = \[1\] is invalid: must be a table"),
    ("tolerances = 3\n" + ONE_LINK, r"the top level: tolerances = 3 is invalid: must be a table"),
    ('tolerances = "x"\n' + ONE_LINK, r"tolerances = 'x' is invalid: must be a table"),
    ("tolerances = [1]\n" + ONE_LINK, r"tolerances = \[1\] is invalid: must be a table"),
    (ONE_LINK + "[options]\nmaterial = 5\n", r"\[options\]: material = 5 is invalid: must be a text"),
    (ONE_LINK + "[options]\nmaterial = {a = 1}\n", r"\[options\]: material = \{'a': 1\} is invalid"),
    (ONE_LINK + "[options.material]\nname = 'x'\n", r"\[options\]: material = \{'name': 'x'\} is invalid"),
    ("material = 5\n" + ONE_LINK, r"the top level: material = 5 is invalid: must be a table"),
    (ONE_LINK + "[tolerances]\ndimension = ['a', 'b']\n", r"\[tolerances\]: dimension = \['a', 'b'\] is invalid: must be \[lower, upper\]"),
    (ONE_LINK + "[tolerances]\nsigma_level = 'x'\n", r"\[tolerances\]: sigma_level = 'x' is invalid: must be a number"),
    (ONE_LINK + "[solver]\nmax_steps = 1.5\n", r"\[solver\]: max_steps = 1\.5 is invalid: must be an integer"),
    (ONE_LINK + "[solver]\nrtol = true\n", r"\[solver\]: rtol = True is invalid: must be a number"),
    (ONE_LINK + "[material]\nname = 'x'\n", r"\[material\]: density is missing: \[material\] needs name, density, youngs_modulus, yield_strength"),
    (ONE_LINK + "[[case]]\nname = 3\n", r"\[\[case\]\] #1: name = 3 is invalid: must be a text"),
    ("case = 3\n" + ONE_LINK, r"the top level: case = 3 is invalid: must be an array of tables"),
    ("sections = 3\npaper_sections = true\ncases = [1]\n", r"the top level: sections = 3 is invalid: must be a table"),
    ("paper_sections = true\ncases = [1]\n[sections]\nx = 3\n", r"\[sections\.x\]: must be a table, not 3"),
    (ONE_LINK + "[sections.p]\nfamily = 'polygon'\nouter = [[0, 0], [1, 'a'], [0, 1]]\n", r"\[sections\.p\]: outer = .* is invalid: must be vertices"),
    (ONE_LINK + "[sections.p]\nfamily = 'polygon'\nouter = [[0, 0], [0.1, 0], [0, 0.1]]\nholes = [[0, 0]]\n", r"\[sections\.p\]: holes = .* is invalid: must be holes"),
    (ONE_LINK + "[sections.x]\nfamily = 'solid_circle'\nr = 0.02\nequal_area = 'zz'\n", r"\[sections\.x\]: equal_area = 'zz' is invalid: must be the dimension to re-solve, one of r"),
    (ONE_LINK + "[sections.x]\nfamily = 'solid_circle'\nr = 0.02\nequal_area = 1\n", r"\[sections\.x\]: equal_area = 1 is invalid: must be a text"),
    (ARM.replace('section = "tube"', 'section = ["a"]'), r"\[\[arm\.links\]\] #2: section = \['a'\] is invalid: must be a text"),
    (ARM.replace("compare_link = 1", "compare_link = 1.0"), r"\[arm\]: compare_link = 1\.0 is invalid: must be an integer"),
    (ARM.replace("compare_link = 1", "compare_link = 3"), r"\[arm\]: compare_link = 3 is invalid: must be a link number from 1 to 2"),
    (ARM.replace("damping = 1.0", "damping = 'high'"), r"\[arm\.control\]: damping = 'high' is invalid: must be a number"),
    (ARM.replace("motion_time = 0.5", "motion_time = [0.5]"), r"\[arm\.motion\]: motion_time = \[0\.5\] is invalid: must be a number"),
    (ARM.replace("targets = [", "targets = ['a', "), r"\[arm\.motion\]: targets = .* is invalid: must be a list of numbers"),
    (ARM.replace("[arm.control]", "[arm.control.extra]\nx = 1\n[arm.control]"), r"(\[arm\.control\]: unknown key 'extra'|TOML)"),
    (ARM + "\n[options]\nlink_length = 0.6\n", r"\[options\]: link_length is given per link"),
    ("x = " + "[" * 500 + "]" * 500 + "\n" + ONE_LINK, rf"nested 500 deep, more than a design file's {MAX_DEPTH}"),
    ("x = " + "{a = " * 500 + "1" + "}" * 500 + "\n" + ONE_LINK, r"nested 500 deep"),
])  # fmt: skip
def test_each_wrong_value_is_one_error_naming_the_file_the_table_and_the_key(text, match):
    with pytest.raises(DesignFileError, match=match) as info:
        read_design(text, "bad.toml")
    assert str(info.value).startswith("bad.toml: ")


def test_brackets_inside_strings_and_comments_are_not_nesting():
    text = ONE_LINK.replace('family = "rectangular_tube"',
                            'family = "rectangular_tube" # ' + "[" * 100) + (
        "[[case]]\nname = '" + "[" * 100 + "'\nmotion_time = 1.0\n"
        '[[case]]\nname = """' + "{" * 40 + '\\""" ' + '"""\nmotion_time = 2.0\n')  # fmt: skip
    design = read_design(text)
    assert "[" * 100 in design.cases


@pytest.mark.parametrize("value", [None, b"cases = [1]", 5, ["cases = [1]"]])
def test_read_design_takes_only_text(value):
    with pytest.raises(DesignFileError, match="must be the text of a TOML file"):
        read_design(value)


@pytest.mark.parametrize("value", [None, 5, b"x.toml", ["x.toml"]])
def test_load_design_takes_only_a_path(value):
    with pytest.raises(DesignFileError, match=r"must be a path \(str or os\.PathLike\)"):
        load_design(value)


def test_a_text_longer_than_a_design_file_is_refused_unparsed():
    with pytest.raises(DesignFileError, match=rf"more than a design file's {MAX_BYTES:,}"):
        read_design("#" * (MAX_BYTES + 1))


@pytest.mark.parametrize("device", ["/dev/zero", "/dev/urandom", "/dev/null"])
def test_a_device_is_refused_unread(device):
    with pytest.raises(DesignFileError, match=rf"{device}: cannot be read: not a regular file"):
        load_design(device)


def test_a_directory_is_refused(tmp_path):
    with pytest.raises(DesignFileError, match="cannot be read"):
        load_design(tmp_path)


def test_a_fifo_is_refused_without_waiting_for_a_writer(tmp_path):
    fifo = tmp_path / "design.toml"
    os.mkfifo(fifo)
    outcome: list[BaseException | Design] = []
    thread = threading.Thread(target=lambda: outcome.append(_load(fifo)), daemon=True)
    thread.start()
    thread.join(30)
    assert not thread.is_alive(), "load_design blocked on a FIFO"
    assert isinstance(outcome[0], DesignFileError)
    assert "not a regular file" in str(outcome[0])


def _load(path: Path) -> BaseException | Design:
    try:
        return load_design(path)
    except BaseException as err:  # the thread hands back whatever it raised
        return err


def test_a_file_larger_than_a_design_file_is_refused_unread(tmp_path):
    big = tmp_path / "big.toml"
    with big.open("wb") as f:
        f.truncate(MAX_BYTES + 1)
    with pytest.raises(DesignFileError, match=r"1,000,001 bytes, more than a design file's"):
        load_design(big)


def test_a_file_that_is_not_utf8_is_a_clear_error(tmp_path):
    path = tmp_path / "latin.toml"
    path.write_bytes(b"paper_sections = true\ncases = [1]\n# caf\xe9\n")
    with pytest.raises(DesignFileError, match=r"cannot be read: not UTF-8 text \(.* at byte 39\)"):
        load_design(path)


@pytest.mark.parametrize("device", ["/dev/zero", "/dev/urandom"])
def test_the_command_line_refuses_a_device_in_one_line_with_status_2(device, capsys):
    assert main(["study", "--design", device, "--out", "-"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "not a regular file" in err


def test_the_command_line_refuses_a_fifo_in_bounded_time(tmp_path):
    fifo = tmp_path / "f.toml"
    os.mkfifo(fifo)
    done = subprocess.run([sys.executable, "-m", "crosslink", "study", "--design", str(fifo)],
                          capture_output=True, text=True, timeout=60, cwd=ROOT)  # fmt: skip
    assert done.returncode == 2 and "not a regular file" in done.stderr


# -- a fuzz over every key of the schema ------------------------------------------------------


def _toml(value: object) -> str:
    """A TOML value (inline form) for any JSON-like value."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return "nan" if math.isnan(value) else ("inf" if value > 0 else "-inf") if math.isinf(
            value) else repr(value)  # fmt: skip
    if isinstance(value, int):
        return str(value)
    if isinstance(value, str):
        return json.dumps(value).replace("\x7f", "\\u007f")
    if isinstance(value, list):
        return "[" + ", ".join(_toml(v) for v in value) + "]"
    assert isinstance(value, dict)
    return "{" + ", ".join(f"{json.dumps(str(k))} = {_toml(v)}" for k, v in value.items()) + "}"


HOSTILE_TEXT = st.sampled_from(["", "x", "steel", "[a](https://e.invalid)", "<b>x</b>",
                                "1e999", "nan", "\u202e", "é", "a" * 5000, "pd", "open-loop"])  # fmt: skip
scalar = st.one_of(
    st.integers(-(10**20), 10**20), st.floats(allow_nan=True, allow_infinity=True),
    st.booleans(), HOSTILE_TEXT,
)  # fmt: skip
values = st.recursive(scalar, lambda inner: st.lists(inner, max_size=4)
                      | st.dictionaries(st.sampled_from(["a", "x", "name", "r"]), inner,
                                        max_size=3), max_leaves=12)  # fmt: skip

#: Every (table header, key) a design file can have; a section's keys for every family.
TABLE_KEYS = [(table, key) for table, schema in SCHEMA.items() for key in schema
              if table not in ("the top level",)] + [
    (f"[sections.s_{family}]", key) for family in SECTION_TYPES
    for key in section_schema(family)]  # fmt: skip


def _document(base: str, table: str, key: str, value: object) -> str:
    """``base`` with ``key = value`` set in ``table`` (the table appended if need be)."""
    line = f"{key} = {_toml(value)}"
    if table == "the top level":
        return line + "\n" + base
    header = {"[[case]]": "[[case]]", "[[arm.links]]": "[[arm.links]]"}.get(table, table)
    if header.startswith("[sections.s_"):
        family = header[len("[sections.s_"):-1]
        return base + f"\n{header}\nfamily = {json.dumps(family)}\n{line}\n"
    return base + f"\n{header}\n{line}\n"


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(base=st.sampled_from([ONE_LINK, ARM]), where=st.sampled_from(TABLE_KEYS), value=values)
def test_any_value_of_any_key_is_a_design_or_a_design_file_error(base, where, value):
    text = _document(base, *where, value)
    outcome: Design | DesignFileError
    try:
        outcome = read_design(text, "fuzz.toml")
    except DesignFileError as err:
        outcome = err
    if isinstance(outcome, DesignFileError):
        assert str(outcome).startswith("fuzz.toml: ")
    else:
        assert isinstance(outcome, Design)


@pytest.mark.slow
@settings(max_examples=4000, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(base=st.sampled_from([ONE_LINK, ARM]), where=st.sampled_from(TABLE_KEYS), value=values,
       top=st.sampled_from(list(SCHEMA["the top level"])), other=values)  # fmt: skip
def test_thousands_of_hostile_values_give_no_other_exception(base, where, value, top, other):
    text = _document(_document(base, *where, value), "the top level", top, other)
    with contextlib.suppress(DesignFileError):
        read_design(text, "fuzz.toml")
