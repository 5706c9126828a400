"""
Quickstart: from a design file to the answer
============================================

The designer's question, end to end: *which section should the link have, which tolerance
matters, and how loose may each one be?* This page asks it of one design file, first on the
command line, then in Python, then in the dashboard. Every number below was printed by the
commands as the documentation was built, so the page and the code cannot disagree.

To run the same on your machine, from the checkout (Python 3.11 or later):

.. code-block:: bash

    python3 -m venv .venv && .venv/bin/pip install -r requirements.txt -e .
    .venv/bin/crosslink answer --design examples/drawing.toml --epsilon 0.002

The second command gives the whole answer at its default sample sizes (Sobol' N = 1024, a
confirming Monte Carlo of 100,000 samples; about 20 s on two idle cores, a minute on busy
ones). This page runs it with smaller samples, so that it builds quickly; the commands are
otherwise the same.
"""

import subprocess
import sys
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

import crosslink
from crosslink.answer import answer
from crosslink.designfile import load_design
from crosslink.model import UncertainArm
from crosslink.verdict import candidates_of_study, verdict


def checkout() -> Path:
    """The folder that holds ``examples/drawing.toml``: the checkout's root.

    The documentation build runs this file from ``docs/examples``; ``python
    docs/examples/plot_quickstart.py`` runs it from wherever you are in the checkout.
    """
    for folder in (Path.cwd(), *Path.cwd().parents):
        if (folder / "examples" / "drawing.toml").is_file():
            return folder
    raise FileNotFoundError("run this from inside the crosslink checkout")


ROOT = checkout()


def crosslink_command(*args: str) -> None:
    """Run ``crosslink ARGS`` from the checkout's root, as you would type it, and print it."""
    print("$ crosslink", " ".join(args))
    done = subprocess.run([sys.executable, "-m", "crosslink", *args], cwd=ROOT, check=True,
                          capture_output=True, text=True)  # fmt: skip
    print(done.stdout.rstrip())
    if done.stderr.strip():
        print(done.stderr.rstrip(), file=sys.stderr)


# %%
# 1. The design file
# ------------------
#
# A design file is TOML, in SI units: the sections to compare, the case (the motion and the
# payload), the link and its material, and the tolerances, here as a drawing gives them.
# ``examples/drawing.toml`` asks about the paper's six sections on a 0.6 m steel link, with
# ±0.05 mm on every dimension of the section, ±0.1 mm on the link's length and the joint's
# own angle errors (a zero offset, an encoder's quantisation and backlash):

print((ROOT / "examples" / "drawing.toml").read_text(encoding="utf-8"))

# %%
# Other design files, and every key they take, are in ``examples/`` and
# :doc:`/guide/drawing`; the dashboard's Explore and Stiffness pages download the design
# file of their own settings.
#
# 2. The worst-case study: every section's numbers
# ------------------------------------------------
#
# ``crosslink study`` runs the paper's worst-case technique for each section: every
# combination of the uncertain parameters at μ ± 3σ (the ``runs``, 2 to the power of the
# number of parameters), each an integration of the arm's motion.

crosslink_command("study", "--design", "examples/drawing.toml")

# %%
# How to read it, one row per section:
#
# - **MPD** (most probable distance): how far the mean of the runs' end points lands from
#   the target [m]. The paper's measure of accuracy.
# - **semi-major, semi-minor**: the axes of the 3σ ellipse that the runs' end points spread
#   over [m], and **area** that ellipse's area [m²] (not the cross section's): the spread.
# - **TI**, **L**: the paper's inertia sensitivities (:doc:`/guide/model`).
# - **deflection**: the link's static tip deflection under its weight and the payload at the
#   worst pose of the move, the horizontal start [m]; **SF** the safety factor against yield;
#   **f1** the first bending frequency [Hz].
#
# This arm is the paper's: one link, driven open loop. Under gravity it amplifies its torque
# error, so its runs spread over tens of millimetres while the sections' MPDs differ by a
# millimetre at most. ``crosslink study`` gives the numbers; which section they favour is
# the verdict's, below.
#
# 3. The answer in one command: the verdict, the ranking, the allowance
# ---------------------------------------------------------------------
#
# ``crosslink answer`` asks the rest of the question for an accuracy radius ε
# (``--epsilon``, in m: here 2 mm) and a probability (``--target``, default 0.9973, the
# share of a normal variable within ±3σ): the tip must land within ε of the target at least
# that often. ``--samples`` is
# Sobol' N (a power of two; the analysis runs the arm N (D + 2) times for D parameters) and
# ``--confirm-samples`` the confirming Monte Carlo's size (here 10,000, the dashboard's
# smallest choice; the default is 100,000).

crosslink_command("answer", "--design", "examples/drawing.toml", "--epsilon", "0.002",
                  "--samples", "256", "--confirm-samples", "10000")  # fmt: skip

# %%
# How to read it, paragraph by paragraph.
#
# **The verdict** (the paragraph that starts ``Case designer:``) says which section to
# choose and why, by the stated rules of :mod:`crosslink.verdict`, in this order:
#
# 1. only sections of equal cross-section area are compared (within 1 %; another is named
#    with its area and left out);
# 2. a section whose safety factor is below 1 is left out;
# 3. the least MPD is the most accurate, but another section's MPD is told apart from it
#    only when it is more than 1 % of the spread away (the best's 3σ semi-major axis) and
#    more than ten times the nominal run's own end-point error: a smaller difference is
#    immaterial beside where the runs land;
# 4. among the sections accuracy does not separate, the one whose link deflects least
#    (under its weight and the payload, at rest at the final angle; without gravity, the
#    highest first bending frequency) is chosen; if the next is within 10 %, the higher
#    first frequency decides;
# 5. when accuracy does not separate them and all are within 10 % in stiffness, it says
#    that no section stands out and chooses none;
# 6. where the runs do not spread like an ellipse (the study's validity warning), it says
#    that its MPDs and spread are indicative only.
#
# Here the verdict does not choose the section of least MPD: four sections' MPDs differ by
# less than 1 % of a spread of tens of millimetres, so accuracy does not separate them, and
# the stiffest of the four, the hollow circle, is chosen. The rest of the answer is for the
# section the verdict chose (where none stands out, for the least MPD among those it does
# not separate, and it says so).
#
# **The ranking** (the paragraph that starts with the section's name) names the parameters
# that drive the tip's distance from the target most, by their **Sobol' total index**
# S\ :sub:`T`. S\ :sub:`T` of a parameter is the share of that distance's variance that
# involves it, alone or with others: 0 means it could be anywhere within its band without
# changing the spread; the indices add up to more than 1 when parameters interact (a
# distance adds the two directions' squares). Each comes with its 95 % half-width, from
# eight independent scramblings of the Sobol' sample, narrowed by the arm's tangent model as
# a control variate; neighbours whose intervals overlap are named as "not ranked at this N"
# (more samples would rank them). Each parameter is drawn within today's band (the design
# file's) as the study reads it: normal, the band's half-width 3σ (the encoder's and the
# backlash's errors uniform). So the ranking is of today's bands and does not depend on ε.
#
# **The allowance** (the same paragraph, on): the widest bands that still meet
# P(\|e\| ≤ ε) ≥ 0.9973 at least cost, by the stated cost model (here the default
# reciprocal Σ cᵢ/tᵢ, so a band twice as tight costs twice as much). Each band reads as
# ``±fraction (times today's band; ± in mm)``: ``0.07x`` is about fourteen times tighter
# than the design file's band, ``14x`` fourteen times looser. Then the **confirmation**: the
# bands were allocated on the arm's linearised tip, so a Monte Carlo of the full model
# checks them, with its 95 % Wilson interval in brackets, and gives the design file's own
# bands' P on the same samples ("the reference bands"). "Meets the target" is the
# estimate's; when the interval reaches below the target the summary says so (more samples
# would tell). Had the full model missed the target, every band would have been scaled down
# together until it met it, and the summary would say by how much.
#
# **The table**, one row per parameter, the most important first:
#
# - ``total index``: S\ :sub:`T` ± its 95 % half-width;
# - ``unit``: mm for a size, arcsec for a joint's angle error, % (of the command) for the
#   torque error; ``today ±`` the design file's band and ``allowed ±`` the allocated one,
#   both in that unit;
# - ``coarsest IT``: the coarsest ISO 286-1 grade (IT5 to IT14) whose band ±IT/2 stays
#   within the allowed ±, and ``ISO 2768`` the coarsest general-tolerance class (f, m, c, v)
#   within it; empty when even the finest is too wide, and for a size over 500 mm (the
#   0.6 m link's length), which crosslink has no grades for;
# - ``searched grade`` and ``grade's ±``: a discrete search over the grades themselves,
#   which coarsens one size by one grade at a time where it saves most while the target is
#   still met, confirmed on the same samples (a parameter without a grade keeps its
#   allocated band);
# - ``share of the cost``: each parameter's share of the cost of the searched grades'
#   bands (the allocated bands' where no size takes a grade).
#
# At ε = 2 mm this open-loop arm asks for a lot: the sizes' allowed bands come out in
# micrometres, finer than IT5, so no size takes a grade (the summary says so: "no size
# takes a grade from IT5 to IT14"). The allowed bands scale with ε; the Python below asks
# for 20 mm, where they do. ``--out answer.csv`` writes the same table in SI, one row per
# parameter (``crosslink columns`` explains every column).
#
# 4. The same in Python, for a looser requirement
# -----------------------------------------------
#
# The command line is a thin face over the package: the design file's contents, the study,
# the verdict and the answer are each one call.

design = load_design(ROOT / "examples" / "drawing.toml")
study = crosslink.run_study(design.sections, design.cases, design.options)
found = verdict(candidates_of_study(study.results))  # one case: every result is its own
print(found.text)

[(case_name, case)] = design.cases.items()
chosen = found.chosen or found.tied[0]  # where none stands out, the least MPD, as the CLI
arm = UncertainArm.link(design.sections[chosen], case, design.options, chosen, case_name)
result = answer(arm, 0.02, samples=256, confirm_samples=10_000)  # ε = 20 mm
print(result.summary())
print(result.table().to_string(index=False, na_rep="", float_format=lambda x: f"{x:.4g}"))
frame = result.frame()  # the CSV of `crosslink answer`, in SI
graded = frame[frame["it_grade"] != ""]
print("sizes with an IT grade:", ", ".join(f"{p} {g}" for p, g in
                                           zip(graded["parameter"], graded["it_grade"],
                                               strict=True)) or "none")  # fmt: skip

# %%
# The verdict is the command line's. ``answer(arm, 0.002, samples=256,
# confirm_samples=10_000)`` would repeat the command line's allowance too: its bands
# exactly (they come from the linearised tip, which draws no samples, unless the
# confirmation scales them down, as its summary would say), its Sobol' indices and Monte
# Carlo P to about their 95 % half-widths, since the command line draws each section's and
# case's samples from a stream of its own (``--seed``, default 0, and the row's names) and
# :func:`~crosslink.answer.answer` from its ``seed`` (default 0). The
# :class:`~crosslink.answer.ToleranceAnswer` holds both analyses whole: ``result.sobol``
# (every output's indices), ``result.allocation`` (the bands, the confirmation, the grade
# search) and ``result.frame()``.
#
# At 20 mm the sizes take grades. Each ``coarsest IT`` is read off the continuous
# allocation, the coarsest grade whose ±IT/2 stays within the allowed ±, so it is at least
# as tight as what the Monte Carlo confirmed; the ``searched grade`` is the discrete search,
# confirmed on the same samples ("On ISO 286-1 grades" in the summary), and may end one
# grade coarser where the others' rounding leaves room. The 0.6 m length has no grade (over
# 500 mm) but takes an ISO 2768-1 class where the ``ISO 2768`` column gives one.
#
# The two halves of the answer side by side: what drives the miss, and how far each band
# may move from today's.

fig, (left, right) = plt.subplots(1, 2, figsize=(9, 3.8), sharey=True)
y = np.arange(len(frame))
left.barh(y, frame["ST"], xerr=frame["ST_conf"], color="#4477AA")
left.set_yticks(y, frame["parameter"])
left.invert_yaxis()
left.set_xlabel("Sobol' total index S_T of the tip's distance [–]")
left.set_title("What drives the miss")
right.barh(y, frame["widening"], color=np.where(frame["widening"] < 1, "#CC6677", "#228833"))
right.axvline(1.0, color="black", lw=0.8)
right.set_xscale("log")
right.set_xlabel("allowed ± / today's ± [–]")
right.set_title(f"How loose, for P(|e| ≤ {result.allocation.epsilon * 1e3:g} mm) ≥ "
                f"{result.allocation.target:g}")  # fmt: skip
fig.suptitle(f"{chosen.replace('_', ' ')}, case {case_name}")
fig.tight_layout()

# %%
# Left of the line (red), a band must tighten; right of it (green), it may widen. Which
# bars are which is the allocation's trade: the parameters with large total indices cost
# accuracy when they widen, so the cost model widens the others instead (the joint's
# errors, which hardly move this arm's tip, most).
#
# An arm that gets built runs under feedback: ``examples/drawing_two_link.toml`` asks the
# same of a two-link arm under joint PD, where the links' lengths rank first, and at
# ε = 0.2 mm its sizes take grades from IT9 to IT14 (minutes rather than seconds; measured
# in :doc:`/guide/drawing`).
#
# 5. In the dashboard
# -------------------
#
# Start it from the checkout with the README's command (it installs first; once installed,
# ``.venv/bin/streamlit run app.py`` alone), then open http://localhost:8501:
#
# .. code-block:: bash
#
#     python3 -m venv .venv && .venv/bin/pip install -r requirements.txt -e . \
#         && .venv/bin/streamlit run app.py
#
# The dashboard has no design-file upload; its sidebar holds the same settings, and every
# setting is kept in the page's address. This address opens Explore with the design file's
# settings (the other pages keep them as you move between them):
#
# http://localhost:8501/explore?T=0.8&payload=3&l=0.6&drawing=dimension%3D%C2%B10.05mm%3Blength%3D%C2%B10.1mm&j_off=10&enc=131072&backlash=1
#
# or set them by hand in the sidebar: **Case: motion, payload, gravity**: motion time
# 0.8 s, payload 3 kg (gravity 9.81 m/s² and θf 60° are the defaults); **Conventions the
# paper leaves open**: link length 0.6 m (steel is the default material); **Tolerances [%
# of nominal, or as drawn]**: "Bands as on the drawing" ``dimension=±0.05mm;
# length=±0.1mm``, the joints' zero offset 10 arcsec, encoder 131,072 counts per turn and
# backlash 1 arcmin.
#
# - **The verdict** is the first thing on **Explore**, in the same words and numbers as
#   the ``Case designer:`` paragraph above (the same rules on the same study; a test holds
#   the address above to the design file's study). The **Overview** opens with a verdict
#   too, for the paper's own study in its four cases under the sidebar's conventions.
# - **The tolerances as drawn**: under "Bands as on the drawing", the Tolerances group
#   lists what each band becomes in mm and % for each section, and shows a table per link:
#   each dimension, its tolerance as a drawing writes it, the kind of tolerance, what it
#   becomes in mm with its coarsest IT grade, its nominal in mm and the key it comes from.
#   An edit in the table writes that dimension's own key (``link1.t=…``) into the drawing.
# - **The ranking and the allowance**: the **Design** page's **How loose** tab
#   (``/design?question=How+loose`` with the settings above). Choose the verdict's section
#   (the form starts at the hollow trapezoid), ε = 2 mm, the target 0.9973 and the
#   confirming samples, tick **Rank them too** (Sobol' total indices at N = 512 and the
#   grade search), and press **Allocate the tolerances**. The run goes to a process of its
#   own, with a progress bar and a Stop button; then the ranked table comes first (rank,
#   S\ :sub:`T`, unit, today ±, allowed ±, coarsest IT grade, searched grade, grade's ±,
#   share of the cost), with "Download the whole answer (CSV)" in the columns of
#   ``crosslink answer``, then the allocation's summary, its chart and its full table. The
#   page calls :func:`~crosslink.answer.answer` with its default seed, as the Python above
#   does, so its indices and P agree with the command line's to about their 95 %
#   half-widths, not digit for digit.
# - The **Which tolerance matters** tab gives every output's first-order and total indices
#   with their intervals (``crosslink sobol``), and the sidebar's **Report of these
#   settings (HTML)** one file of the study, with its verdict, to hand out.
#
# Where to go next: :doc:`/guide/design` (each question, its options and how to read it),
# :doc:`/guide/drawing` (tolerances as a drawing gives them, the cost models, the grade
# search) and :doc:`/guide/dashboard` (every page).
