"""A tour of fibernet from Python (docs/python.md): one cell scene and its
ring E_R profile, a scan over the elements per segment, and a shear curve
with its fits. Writes tour.png; takes about 6 s on 2 cores.

    python crates/fibernet-py/examples/tour.py [OUT.png]
"""

import sys
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import fibernet  # noqa: E402

out = sys.argv[1] if len(sys.argv) > 1 else "tour.png"

# 1. One AR 4 cell in a 100 um box of the 3 mg/ml network, contracted to 20 %.
cell = fibernet.Scene.from_dict(
    {
        "name": "ar4",
        "domain": {"width_um": 100.0, "height_um": 100.0},
        "network": {"concentration_mg_ml": 3.0, "seed": 1, "n_el": 4},
        "cells": {"aspect_ratio": 4.0},
        "contraction": {"max": 0.2, "step": 0.05},
    }
)
result = cell.solve(progress=True)
print(result)
for w in result.warnings:
    print("warning:", w)
a = result.analyze()  # the analysis of `fibernet analyze`, once
la = fibernet.er_profile(a, "la", step=-1)
sa = fibernet.er_profile(a, "sa", step=-1)
print("LA zone:", fibernet.zone(a, "la"), " dS along LA:", fibernet.orientation(a).ds_la)

# 2. The same scene with 2, 4 and 8 elements per segment: cost and the
#    first LA ring.
scan = []
for n_el in (2, 4, 8):
    t = time.perf_counter()
    r = cell.with_({"network.n_el": n_el}).solve(progress=False)
    scan.append((n_el, time.perf_counter() - t, fibernet.er_profile(r, "la").er[0], r.n_free))
    print(f"n_el {n_el}: {r.n_free} free DOFs, {scan[-1][1]:.1f} s, LA ring 1 E_R {scan[-1][2]:.3f}")

# 3. Simple shear of a 100 um box to 30 %, with G0 and the knees.
shear = fibernet.Scene.from_dict(
    {
        "kind": "shear",
        "name": "shear",
        "domain": {"width_um": 100.0, "height_um": 100.0},
        "network": {"concentration_mg_ml": 3.0, "seed": 1, "n_el": 2},
        "strain": {"max": 0.3, "first": 0.002, "steps": 12},
    }
)
h = fibernet.rheology(shear.solve(progress=True))
print(f"G0 {h.g0_pa:.0f} Pa, energy knee at {h.knee_energy_strain}, modulus knee at {h.knee_modulus_strain}")

fig, ax = plt.subplots(1, 3, figsize=(13, 4), constrained_layout=True)
for p, label in ((la, "long axis (LA)"), (sa, "short axis (SA)")):
    ax[0].semilogy(p.r_mid_over_r0, p.er, "o-", label=label)
ax[0].axhline(1.0, color="grey", lw=0.8, ls="--")
ax[0].set(xlabel="ring middle, r / r0", ylabel="ring E_R = sum E_stretch / sum E_bend",
          title=f"AR 4 cell at {la.contraction:.0%} contraction")
ax[0].legend()
n, secs, er1, dofs = map(np.array, zip(*scan))
ax[1].plot(n, er1, "o-")
ax[1].margins(x=0.1, y=0.15)
ax[1].set(xlabel="elements per segment (n_el)", ylabel="LA ring 1 E_R", title="discretisation scan", xticks=n)
for k in range(len(n)):
    ax[1].annotate(f"{secs[k]:.1f} s", (n[k], er1[k]), textcoords="offset points", xytext=(6, -12))
ax[2].plot(h.strain * 100, h.stress_pa, "o-", label="stress")
ax[2].plot(h.strain * 100, h.g0_pa * h.strain, "--", label=f"G0 = {h.g0_pa:.0f} Pa")
if h.knee_modulus_strain is not None:
    ax[2].axvline(h.knee_modulus_strain * 100, color="grey", lw=0.8, ls=":", label="modulus knee")
ax[2].set(xlabel="shear strain (%)", ylabel="shear stress (Pa)", title="simple shear, 3 mg/ml")
ax[2].legend()
fig.savefig(out, dpi=120)
print("wrote", out)
