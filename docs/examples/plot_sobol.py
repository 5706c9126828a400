"""
Which tolerance matters: Sobol' indices
=======================================

Sobol' first-order (S₁) and total (S_T) indices of the tip's distance from the target for
the paper's hollow trapezoid in case 1, with the parameters distributed as the propagation
methods take them (normal, centred in their bands, σ = half-width / 3). The intervals are
the spread of eight independent scramblings of the sample, narrowed by the arm's tangent
model as a control variate (the default); ``control="none"`` gives the plain estimates,
whose intervals are two to three times as wide at this N.
"""

import matplotlib.pyplot as plt
import numpy as np

import crosslink
from crosslink import gsa

study = gsa.link_sobol(
    crosslink.PAPER_SECTIONS["hollow_trapezoid"], crosslink.PAPER_CASES[1], samples=4096, seed=0
)
print(study.summary())

# %%
s = study.indices["distance"]
x = np.arange(len(s.names))
fig, ax = plt.subplots(figsize=(7, 3.5))
ax.bar(x - 0.2, s.first, 0.4, yerr=s.first_ci, label="first-order S₁")
ax.bar(x + 0.2, s.total, 0.4, yerr=s.total_ci, label="total S_T")
ax.set_xticks(x, s.names)
ax.set_ylabel("index [–]")
ax.set_title("The tip's distance from the target: the torque and the length drive it")
ax.legend()
fig.tight_layout()

# %%
# The same indices without the control: the same runs of the arm, wider intervals.
plain = gsa.link_sobol(
    crosslink.PAPER_SECTIONS["hollow_trapezoid"],
    crosslink.PAPER_CASES[1],
    samples=4096,
    seed=0,
    control="none",
)
p = plain.indices["distance"]
print("widest half-width, tangent control:", round(max(s.first_ci.max(), s.total_ci.max()), 4))
print("widest half-width, plain:          ", round(max(p.first_ci.max(), p.total_ci.max()), 4))
