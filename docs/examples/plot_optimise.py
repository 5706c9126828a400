"""
Which dimensions are best: an I-beam at the paper's area
========================================================

Differential evolution over an I-beam's four dimensions at the paper's common area (the web
re-solved to keep it), minimising the static deflection, then the optimum beside the best of
the paper's six on the same objective. Few generations here, to build the docs quickly;
the command line's default is 40.
"""

import matplotlib.pyplot as plt

import crosslink
from crosslink import optimise

result = optimise.optimise_section(
    "i_beam", crosslink.PAPER_CASES[1], "deflection", generations=8, population=6
)
print(result.summary())

# %%
paper = result.paper.sort_values("value")
names = [*paper["section"].str.replace("_", "\n"), "optimum\nI-beam"]
values = [*paper["value"] * 1e3, result.value * 1e3]
fig, ax = plt.subplots(figsize=(7, 3.5))
ax.bar(names, values, color=["#999999"] * len(paper) + ["#AA4499"])
ax.set_ylabel("static deflection, arm horizontal [mm]")
fig.tight_layout()
