"""
Any section: an I-beam and a polygon beside the paper's hollow circle
=====================================================================

Sections of the library (here an I-beam) and polygons of your own (here a ring drawn as a
32-gon with a 32-gon hole) compete with the paper's sections on the same study and on what
a section is chosen for in practice: the link's deflection, its stress and its first
natural frequency. These two are not at the paper's area (the table gives each one's);
``crosslink.solve_equal_area`` or the optimiser's equal-area constraint would make them so.
"""

import math

import matplotlib.pyplot as plt
import pandas as pd

import crosslink

corner = [(0.02 * math.cos(a), 0.02 * math.sin(a)) for a in (k * math.pi / 16 for k in range(32))]
hole = [(0.012 * x / 0.02, 0.012 * y / 0.02) for x, y in reversed(corner)]
sections = {
    "hollow_circle": crosslink.PAPER_SECTIONS["hollow_circle"],
    "I-beam 100": crosslink.IBeam(b=0.05, h=0.1, tf=0.006, tw=0.004),
    "polygon ring": crosslink.Polygon(outer=tuple(corner), holes=(tuple(hole),)),
}
result = crosslink.run_study(sections, [1])
rows = [
    {
        "section": r.section_name,
        "area [mm²]": r.section.area * 1e6,
        "MPD [mm]": r.measures.mpd * 1e3,
        "deflection [mm]": r.beam.worst_static_deflection * 1e3,
        "safety factor": r.beam.safety_factor,
        "f1 [Hz]": r.beam.first_frequency,
    }
    for r in result.results
]
table = pd.DataFrame(rows)
print(table.round(4).to_string(index=False))

# %%
# The deflection, not the MPD, tells them apart: the I-beam puts its material far from the
# bending axis.
fig, ax = plt.subplots(figsize=(6, 3.5))
ax.bar(table["section"], table["deflection [mm]"])
ax.set_ylabel("static deflection, arm horizontal [mm]")
fig.tight_layout()
