#!/usr/bin/env python3
"""Speed against accuracy of one scene solved under several settings.

Reads the HDF5 files and `fibernet bench` JSON summaries written by
`run.sh` and, against the reference (the first argument), reports per
setting: free DOFs, wall time (solve only and in all), the largest relative
error of the total strain energy over the steps, and the largest error of
`log10 E_R` in the rings 2 um wide from the cell surface out to 10 r0
(ratio of sums per ring, reference midpoints; the quantity the zone of
influence thresholds at 1), over all steps, and the zone (last ring of
the first unbroken run with E_R > 1, in r0). Writes a Markdown table and a
chart of error against time (speed_accuracy.png).

Usage: compare.py OUTDIR REF NAME [NAME ...]   (files OUTDIR/NAME.h5, .json)
"""
import json
import sys

import h5py
import numpy as np


def load(outdir, name):
    f = h5py.File(f"{outdir}/{name}.h5", "r")
    (sid,) = list(f["scenes"].keys())
    s = f["scenes"][sid]
    nodes = s["mesh/nodes"][:]
    el = s["mesh/elements"][:]
    mid = 0.5 * (nodes[el[:, 0], :2] + nodes[el[:, 1], :2])
    r = np.hypot(mid[:, 0], mid[:, 1])
    r0 = float(s.attrs["r0_um"])
    steps = sorted(s["fields"].keys())
    energy = [s["fields"][k]["energy"][:] for k in steps]
    b = json.load(open(f"{outdir}/{name}.json"))
    return dict(r=r, r0=r0, energy=energy, bench=b)


def rings(d, k):
    e = d["energy"][k]
    edges = d["r0"] + np.arange(0.0, 9.0 * d["r0"] + 1e-9, 2.0)
    idx = np.digitize(d["r"], edges) - 1
    n = len(edges) - 1
    st = np.bincount(idx[(idx >= 0) & (idx < n)], e[(idx >= 0) & (idx < n), 0], n)
    be = np.bincount(idx[(idx >= 0) & (idx < n)], e[(idx >= 0) & (idx < n), 1], n)
    with np.errstate(divide="ignore", invalid="ignore"):
        er = st / be
    return edges, er


def zone(edges, er, r0):
    z = 0.0
    for i, v in enumerate(er):
        if not (v > 1.0):
            break
        z = edges[i + 1] / r0
    return z


def main():
    outdir, ref, names = sys.argv[1], sys.argv[2], sys.argv[3:]
    R = load(outdir, ref)
    rows = []
    for name in [ref] + names:
        d = load(outdir, name)
        ns = min(len(d["energy"]), len(R["energy"]))
        e_err, er_err, z_err = 0.0, 0.0, 0.0
        for k in range(ns):
            ue = d["energy"][k].sum()
            ur = R["energy"][k].sum()
            e_err = max(e_err, abs(ue - ur) / abs(ur))
            edges, a = rings(d, k)
            _, b = rings(R, k)
            ok = np.isfinite(a) & np.isfinite(b) & (a > 0) & (b > 0)
            if ok.any():
                er_err = max(er_err, np.max(np.abs(np.log10(a[ok]) - np.log10(b[ok]))))
            z_err = max(z_err, abs(zone(edges, a, d["r0"]) - zone(edges, b, R["r0"])))
        t = d["bench"]["time_s"]
        solve = (t["assembly"] + t["factorization"] + t["solve"] + t["line_search"]
                 + t.get("local_solves", 0.0) + t["stepping"])
        rows.append(
            dict(
                name=name,
                settings=" ".join(d["bench"]["settings"]) or "-",
                dofs=d["bench"]["free_dofs"],
                iters=d["bench"]["newton_iterations"],
                fact=d["bench"]["factorizations"],
                solve=solve,
                total=t["total"],
                e_err=e_err,
                er_err=er_err,
                z_err=z_err,
            )
        )
    print(
        "| setting | free DOFs | iterations | factorisations | solve (s) | wall (s) "
        "| energy error | max error of log10 E_R in rings | zone error (r0) |"
    )
    print("|---|---|---|---|---|---|---|---|---|")
    for w in rows:
        print(
            f"| {w['name']}: `{w['settings']}` | {w['dofs']} | {w['iters']} | {w['fact']} "
            f"| {w['solve']:.2f} | {w['total']:.2f} | {w['e_err']:.2e} | {w['er_err']:.3f} "
            f"| {w['z_err']:.2f} |"
        )
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        from matplotlib.ticker import LogFormatterSciNotation, NullFormatter, ScalarFormatter

        fig, ax = plt.subplots(1, 2, figsize=(11, 4.4))
        markers = "osD^vP*Xh"
        for k, w in enumerate(rows[1:]):
            for a, key in [(ax[0], "e_err"), (ax[1], "er_err")]:
                a.loglog(w["solve"], max(w[key], 1e-16), markers[k % len(markers)], ms=8,
                         color=f"C{k}", label=w["name"] if a is ax[0] else None, alpha=0.85)
        ax[0].set_title(f"total strain energy, against {ref}")
        ax[0].set_ylabel("largest relative error over the steps")
        ax[1].set_title(f"ring E_R (2 um rings to 10 r0), against {ref}")
        ax[1].set_ylabel("largest |log10 E_R - log10 E_R,ref|")
        for a in ax:
            a.set_xlabel("solve time (s, one core)")
            a.grid(True, which="both", alpha=0.3)
            a.xaxis.set_major_formatter(ScalarFormatter())
            a.xaxis.set_minor_formatter(NullFormatter())
            y0, y1 = a.get_ylim()
            if y1 / y0 > 10:
                # Several decades: label the decades only.
                a.yaxis.set_major_formatter(LogFormatterSciNotation())
                a.yaxis.set_minor_formatter(NullFormatter())
            else:
                a.yaxis.set_major_formatter(ScalarFormatter())
                a.yaxis.set_minor_formatter(ScalarFormatter())
            a.tick_params(which="minor", labelsize=7)
            lo, hi = a.get_xlim()
            a.set_xticks([t for t in (0.25, 0.5, 1, 2, 4, 8, 16, 32, 64) if lo <= t <= hi])
        fig.legend(loc="center right", fontsize=9, frameon=False)
        fig.subplots_adjust(right=0.86, wspace=0.3)
        fig.savefig(f"{outdir}/speed_accuracy.png", dpi=120)
    except ImportError:
        print("(matplotlib not installed: no chart)", file=sys.stderr)


if __name__ == "__main__":
    main()
