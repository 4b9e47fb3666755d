# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # optdesign quickstart
#
# Load the article's prototype (Ye et al. 2023), simulate its baseline,
# search a better design, make a cam for it, the loads on that cam, and look at a figure. Open it
# as a notebook with `jupytext --to notebook examples/quickstart.py`, or run
# it as a script. `QUICK=1` (what the tests set) uses fewer starts, nodes and
# Monte Carlo builds, and one trade-off point.

# %%
import os
from pathlib import Path

import numpy as np

import optdesign as od

quick = os.environ.get("QUICK") == "1"
here = Path(__file__).resolve().parent if "__file__" in globals() else Path.cwd()
problem = od.load_problem(here.parent / "problems" / "ye2023.yaml")
if quick:
    problem = od.with_settings(problem, solver={"starts": 2}, cam={"nodes": 72, "harmonics": 3, "march_steps": 90},
                               tolerances={"samples": 4000, "tradeoff_yields": [0.9]})  # one trade-off point

# %% [markdown]
# ## The baseline: the article's Table 2

# %%
k = od.simulate(problem, points=720)
print(f"stroke {np.degrees(k.stroke_left):.2f} deg, peak stuck/slack {1e3 * k.stuck_slack_peak:.1f} um")

# %% [markdown]
# ## The design search (multi-start IPOPT, judged by the exact model)
#
# A Study makes each result once and keeps it: the cam and the loads below
# reuse the optimum found here.

# %%
study = od.Study(problem)
o = study.outcome
best = o.optimum.figures()
print(o.result.message)
print(f"optimum {o.optimum.design}: stroke {best['stroke_deg']:.2f} deg, "
      f"peak stuck/slack {best['stuck_slack_peak_um']:.1f} um")

# %% [markdown]
# ## A cam for the optimum (transcription NLP, judged by the forward simulator)

# %%
cam = study.cam("optimum")  # refused (SolveFailed) when the judged stroke misses its tolerance
peak = {name: 1e3 * getattr(cam.outcome, name).stuck_slack_peak for name in ("circle", "march", "transcription")}
print({name: round(v, 1) for name, v in peak.items()}, "um")

# %% [markdown]
# ## Loads on that cam (periodic collocation, judged by solve_ivp)
#
# The study hands the loads stage the cam it made above: not a second one.

# %%
f = study.loads("optimum", "cam").summary()
print(f"peak tension {f['tension_peak_N']:.2f} N, RMS current {f['current_rms_mA']:.0f} mA at {f['frequency_hz']:g} Hz")

# %% [markdown]
# ## A figure: the optimum's kinematics

# %%
fig = od.plot_kinematics(o.optimum.kinematics, f"{problem.name} optimum")
fig  # noqa: B018 (a notebook shows it)
