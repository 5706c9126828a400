"""
Two links: the tip's worst-case runs, open loop and under PD
============================================================

A planar arm of two hollow-circle links, each with its own tolerances, moved along quintic
joint motions. In open loop the tip misses by tens of millimetres; a PD loop at 10 Hz
bandwidth pulls the runs onto the target.
"""

import matplotlib.pyplot as plt
import numpy as np

import crosslink
from crosslink import multilink, planar

link = planar.Link(crosslink.PAPER_SECTIONS["hollow_circle"], length=0.5)
arm = planar.PlanarArm((link, link), payload_mass=2.0, gravity=9.81)
motion = multilink.JointMotion(targets=(np.radians(60), np.radians(30)), motion_time=1.0)
controls = (multilink.Control(), multilink.Control("pd", bandwidth=2 * np.pi * 10))
fig, axes = plt.subplots(1, 2, figsize=(8, 3.8))
for ax, control in zip(axes, controls, strict=True):
    r = multilink.run_arm_study(arm, motion, control=control)
    error = (r.end_positions - np.asarray(r.target)) * 1e3
    ax.plot(error[:, 0], error[:, 1], ".", ms=3)
    ax.set_title(
        f"{'open loop' if control.kind == 'open-loop' else 'PD, 10 Hz'}: MPD "
        f"{r.measures.mpd * 1e3:.3g} mm"
    )
    ax.set_xlabel("x − target [mm]")
    ax.axis("equal")
axes[0].set_ylabel("y − target [mm]")
fig.tight_layout()
