#!/usr/bin/env python3
"""The path-tolerance study: every measure against the run with the finest tolerance.

Reads OUTDIR/<name>.h5 (analysed sweeps of benches/path/study.toml, one per
path tolerance; `inf` is the uncontrolled path) and reports, per tolerance
and per case (single cells of AR 1, 4, 16; the AR 16 pair; the 3 mg/ml shear
box), against the reference (the first name given):
- rings 1-3 E_R along LA (ratio of sums): the largest relative difference
  over every seed and stored step where both are finite;
- the LA zone in rings: the largest difference;
- dS along LA and SA: the largest absolute difference;
- the critical contraction of the pair: the largest difference (percent of
  contraction; "none" on one side only counts as a mismatch);
- the shear stress at 30 % and 50 % (linear in the strain between steps):
  the largest relative difference;
- the cost: scene wall time summed over the case's scenes (one core each),
  iterations and factorisations.
Writes OUTDIR/table.md and the chart OUTDIR/path_tolerance.png (error of
rings 1-3 E_R against the summed scene time, one line per case).

Usage: compare.py OUTDIR REF NAME [NAME ...]
"""
import sys

import h5py
import numpy as np

CASES = ["AR 1", "AR 4", "AR 16", "AR 16 pair", "shear 3 mg/ml"]


def case_of(sid):
    if sid.startswith("single-ar1-"):
        return "AR 1"
    if sid.startswith("single-ar4-"):
        return "AR 4"
    if sid.startswith("single-ar16-"):
        return "AR 16"
    if sid.startswith("two-ar16-"):
        return "AR 16 pair"
    if sid.startswith("shear-"):
        return "shear 3 mg/ml"
    return None


def load(path):
    f = h5py.File(path, "r", locking=False)
    out = {}
    for sid in f["scenes"]:
        g = f["scenes"][sid]
        c = case_of(sid)
        if c is None or g.attrs["status"] != "complete":
            continue
        d = dict(
            case=c,
            time=float(g.attrs["wall_time_s"]),
            it=int(g.attrs["iterations_total"]),
            fact=int(g.attrs["factorizations_total"]),
            lp=int(g.attrs.get("limit_points_total", 0)),
            lf=g["steps/load_factor"][:],
        )
        if c.startswith("shear"):
            d["strain"] = g["steps/strain"][:]
            d["stress"] = g["steps/nominal_stress_pa"][:]
        else:
            a = g["analysis"]
            d["er"] = a["la_er"][:, :3]
            d["sed"] = a["la_sed"][:, 0]
            d["zone"] = a["zone_la_rings"][:].astype(float)
            d["ds"] = np.stack([a["ds_la"][:], a["ds_sa"][:]], axis=1)
            d["crit"] = float(a.attrs.get("critical_contraction", np.nan))
        out[sid] = d
    return out


def common(a, b):
    """Indices of the steps a and b share (by load factor)."""
    ia, ib = [], []
    for i, x in enumerate(a["lf"]):
        j = np.nonzero(np.abs(b["lf"] - x) < 1e-12)[0]
        if len(j):
            ia.append(i)
            ib.append(j[0])
    return ia, ib


def stress_at(d, gamma):
    return float(np.interp(gamma, d["strain"], d["stress"]))


def compare(ref, run):
    rows = {c: dict(er=0.0, sed=0.0, zone=0.0, ds=0.0, crit=0.0, s30=0.0, s50=0.0, time=0.0, it=0, fact=0, lp=0, n=0)
            for c in CASES}
    for sid, d in run.items():
        r = rows[d["case"]]
        r["time"] += d["time"]
        r["it"] += d["it"]
        r["fact"] += d["fact"]
        r["lp"] += d["lp"]
        r["n"] += 1
        if sid not in ref:
            continue
        e = ref[sid]
        if d["case"].startswith("shear"):
            for key, g in (("s30", 0.3), ("s50", 0.5)):
                x, y = stress_at(e, g), stress_at(d, g)
                r[key] = max(r[key], abs(y - x) / abs(x))
            continue
        ia, ib = common(e, d)
        x, y = e["er"][ia], d["er"][ib]
        ok = np.isfinite(x) & np.isfinite(y) & (x != 0)
        if ok.any():
            r["er"] = max(r["er"], float(np.max(np.abs(y[ok] - x[ok]) / np.abs(x[ok]))))
        x, y = e["sed"][ia], d["sed"][ib]
        ok = np.isfinite(x) & np.isfinite(y) & (x != 0)
        if ok.any():
            r["sed"] = max(r["sed"], float(np.max(np.abs(y[ok] - x[ok]) / np.abs(x[ok]))))
        r["zone"] = max(r["zone"], float(np.nanmax(np.abs(e["zone"][ia] - d["zone"][ib]))))
        r["ds"] = max(r["ds"], float(np.nanmax(np.abs(e["ds"][ia] - d["ds"][ib]))))
        ca, cb = e["crit"], d["crit"]
        if np.isfinite(ca) != np.isfinite(cb):
            r["crit"] = np.inf
        elif np.isfinite(ca):
            r["crit"] = max(r["crit"], 100 * abs(ca - cb))
    return rows


def fmt(v, pct=False):
    if v == np.inf:
        return "none/value"
    return f"{100 * v:.2g} %" if pct else f"{v:.2g}"


def main():
    outdir, names = sys.argv[1], sys.argv[2:]
    runs = {n: load(f"{outdir}/{n}.h5") for n in names}
    ref = runs[names[0]]
    lines = [
        f"Against `{names[0]}` (largest difference over 4 seeds and every stored step; cost summed over the case's scenes, one core each):",
        "",
        "| tolerance | case | scenes | scene time (s) | iterations | factorisations | limit points | rings 1-3 E_R | first-ring SED (LA) | zone (rings) | dS | critical contraction (pp) | stress 30 % | stress 50 % |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    chart = {c: [] for c in CASES}
    for n in names:
        rows = compare(ref, runs[n])
        for c in CASES:
            r = rows[c]
            if r["n"] == 0:
                continue
            shear = c.startswith("shear")
            lines.append(
                f"| {n} | {c} | {r['n']} | {r['time']:.0f} | {r['it']} | {r['fact']} | {r['lp']} | "
                f"{'-' if shear else fmt(r['er'], True)} | {'-' if shear else fmt(r['sed'], True)} | "
                f"{'-' if shear else fmt(r['zone'])} | "
                f"{'-' if shear else fmt(r['ds'])} | {fmt(r['crit']) if c.endswith('pair') else '-'} | "
                f"{fmt(r['s30'], True) if shear else '-'} | {fmt(r['s50'], True) if shear else '-'} |"
            )
            err = max(r["s30"], r["s50"]) if shear else r["er"]
            if n != names[0]:
                chart[c].append((r["time"], err, n))
    text = "\n".join(lines) + "\n"
    open(f"{outdir}/table.md", "w").write(text)
    print(text)
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return
    fig, ax = plt.subplots(figsize=(8.4, 4.8), dpi=200)
    markers = ["o", "s", "^", "D", "v", "P", "X"]
    tols = [n for n in names if n != names[0]]
    mark = {n: markers[i % len(markers)] for i, n in enumerate(tols)}
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for ci, (c, pts) in enumerate(chart.items()):
        # Differences at round-off (or exactly 0) drawn at the floor 1e-12.
        # In tolerance order (as the names are given), finest first.
        pts = [(t, max(e, 1e-12), n) for t, e, n in pts]
        if not pts:
            continue
        col = colours[ci % len(colours)]
        ax.plot([p[0] for p in pts], [p[1] for p in pts], "-", color=col, lw=1.0, label=c)
        for t, e, n in pts:
            ax.plot([t], [e], mark[n], color=col, ms=6, mec="black", mew=0.4)
    for n in tols:
        ax.plot([], [], mark[n], color="white", mec="black", label=n.replace("tol-", "tolerance "))
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("summed scene time, s (one core each)")
    ax.set_ylabel(f"largest relative difference from the path at {names[0].replace('tol-', 'tolerance ')}\n(cells: rings 1-3 E_R along the long axis;\nshear: stress at 30 and 50 %)")
    ax.axhline(0.02, color="grey", lw=0.8, ls="--")
    ax.text(ax.get_xlim()[1], 0.02, "2 % target (cells) ", va="bottom", ha="right", fontsize=7, color="grey")
    ax.axhline(0.01, color="grey", lw=0.8, ls="-.")
    ax.text(ax.get_xlim()[1], 0.01, "1 % target (shear) ", va="top", ha="right", fontsize=7, color="grey")
    ax.axhline(1e-12, color="grey", lw=0.5, ls=":")
    ax.text(ax.get_xlim()[1], 1e-12, "round-off or none (drawn at 1e-12) ", va="bottom", ha="right", fontsize=7, color="grey")
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False)
    ax.grid(True, which="major", lw=0.3)
    fig.tight_layout()
    fig.savefig(f"{outdir}/path_tolerance.png")


if __name__ == "__main__":
    main()
