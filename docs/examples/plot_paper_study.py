"""
The paper's study: six sections, one case
=========================================

Run the worst-case study of the paper's six equal-area sections (its Table 2) in case 1
(its Table 3: T = 0.5 s, a 5 kg payload, gravity, θf = 60°) and compare their Most Probable
Distance (MPD) and the area of their 3σ performance ellipses.
"""

import matplotlib.pyplot as plt

import crosslink

result = crosslink.run_study(None, [1])
table = result.to_dataframe()
print(table[["section", "n_runs", "mpd", "area", "TI", "L"]].to_string(index=False))

# %%
# The MPDs differ by a few per cent: the sections' dimensions hardly move the tip, the
# torque error and the link length do (see the Sobol' example). Bars from zero cannot show
# a 3 % difference, so these are drawn relative to the best.
mpd = table["mpd"].to_numpy()
fig, ax = plt.subplots(figsize=(7, 3.5))
ax.bar(table["section"].str.replace("_", "\n"), (mpd / mpd.min() - 1) * 100)
ax.set_ylabel("MPD above the best [%]")
ax.set_title(f"Case 1: the least MPD is {mpd.min() * 1e3:.4f} mm")
fig.tight_layout()

# %%
# One section's worst-case runs: the hollow trapezoid has four dimensions, and with the
# link length and the torque that is six uncertain parameters, so 2⁶ = 64 runs, each at
# the corner of the tolerance box. Their mean is the MPP, a few hundredths of a millimetre
# from the target.
import numpy as np  # noqa: E402

r = next(r for r in result.results if r.section_name == "hollow_trapezoid")
error = (r.end_positions - np.asarray(r.target)) * 1e3
fig, ax = plt.subplots(figsize=(5, 4))
ax.plot(error[:, 0], error[:, 1], ".", label=f"{r.n_runs} worst-case runs")
ax.plot(*((np.asarray(r.measures.mpp) - r.target) * 1e3), "x", color="k", label="MPP")
ax.set_xlabel("x − target [mm]")
ax.set_ylabel("y − target [mm]")
ax.axis("equal")
ax.legend()
fig.tight_layout()
