#!/usr/bin/env python3
"""fibernet against OpenSeesPy on the same exported network, timed in one run.

    fibernet export-network data/scenes/single-cell-ar1-100um.toml --contraction 0.25 -o net.json
    python3 benches/peer/opensees_compare.py net.json [--fibernet target/release/fibernet]
        [--system Mumps] [--tol 1e-10] [--repeat 1]

OpenSeesPy (`pip install openseespy==3.7.1.2`, Python below 3.12; it needs Debian's libblas3
and liblapack3): 2D corotational transformation; `elasticBeamColumn` for Euler-Bernoulli,
`forceBeamColumn` with an elastic section including shear (`alphaY = k_s`, Cowper's
`6 (1 + nu) / (7 + 6 nu)` as in fibernet) for Timoshenko, since OpenSees's Timoshenko element
ignores the corotational transformation; the sparse solver `--system` (MUMPS by default);
the same load steps, Newton with line search (`NewtonLineSearch`: plain Newton diverges on
these networks in the first step) and a displacement-increment test (`NormDispIncr`).

fibernet runs through `fibernet bench --network` (Newton with its defaults; its element kernels on
the machine's cores and its file written by a thread of its own beside the solve, as `fibernet run`;
`FIBERNET_THREADS=1` keeps it to one core).

Agreement: the strain energy of both final displacement fields, each evaluated with the same
corotational beam energy (numpy, below), and the largest nodal displacement difference.
Timing: each code's solve only (OpenSees: the analysis loop; fibernet: assembly,
factorisation, solves, line search, local solves and stepping from its phase timer), and each whole run.
"""
import argparse
import json
import math
import subprocess
import sys
import tempfile
import time

import h5py
import numpy as np

PRINT = 0
ALGORITHM = ("NewtonLineSearch",)


def section(mat):
    E, nu, r = mat["young_modulus_pa"], mat["poisson_ratio"], mat["radius_um"]
    A = math.pi * r * r
    I = math.pi * r**4 / 4.0
    G = E / (2.0 * (1.0 + nu))
    ks = 6.0 * (1.0 + nu) / (7.0 + 6.0 * nu)
    eb = mat.get("beam", "timoshenko") == "euler-bernoulli"
    return E, A, I, G, ks, eb


def energy(net, u):
    """Total strain energy of displacements u (N x 3) with fibernet's beam (docs/model.md, section 2)."""
    E, A, I, G, ks, eb = section(net["material"])
    X = np.asarray(net["nodes"], float)
    el = np.asarray(net["elements"], int)
    i, j = el[:, 0], el[:, 1]
    d0 = X[j] - X[i]
    l0 = np.hypot(d0[:, 0], d0[:, 1])
    d = d0 + u[j, :2] - u[i, :2]
    l = np.hypot(d[:, 0], d[:, 1])
    c0, s0 = d0[:, 0] / l0, d0[:, 1] / l0
    c, s = d[:, 0] / l, d[:, 1] / l
    alpha = np.arctan2(c0 * s - s0 * c, c0 * c + s0 * s)
    wrap = lambda a: (a + np.pi) % (2 * np.pi) - np.pi
    t1, t2 = wrap(u[i, 2] - alpha), wrap(u[j, 2] - alpha)
    phi = 0.0 if eb else 12.0 * E * I / (ks * G * A * l0**2)
    kb = E * I / (l0 * (1.0 + phi))
    k11, k12 = kb * (4.0 + phi), kb * (2.0 - phi)
    n = E * A / l0 * (l - l0)
    m1, m2 = k11 * t1 + k12 * t2, k12 * t1 + k11 * t2
    return float(np.sum(0.5 * (n * (l - l0) + m1 * t1 + m2 * t2)))


def solve_opensees(net, system, tol):
    import openseespy.opensees as ops

    t0 = time.perf_counter()
    E, A, I, G, ks, eb = section(net["material"])
    ops.wipe()
    ops.model("basic", "-ndm", 2, "-ndf", 3)
    for k, (x, y) in enumerate(net["nodes"]):
        ops.node(k + 1, x, y)
    for k in net.get("fixed", []):
        ops.fix(k + 1, 1, 1, 1)
    ops.geomTransf("Corotational", 1)
    if not eb:
        ops.section("Elastic", 1, E, A, I, G, ks)
        ops.beamIntegration("Legendre", 1, 1, 2)
    for e, (a, b) in enumerate(net["elements"]):
        if eb:
            ops.element("elasticBeamColumn", e + 1, a + 1, b + 1, A, E, I, 1)
        else:
            ops.element("forceBeamColumn", e + 1, a + 1, b + 1, 1, 1)
    ops.timeSeries("Linear", 1)
    ops.pattern("Plain", 1, 1)
    for p in net.get("prescribed", []):
        for dof, key in ((1, "ux"), (2, "uy"), (3, "theta")):
            if p.get(key) is not None:
                ops.sp(p["node"] + 1, dof, p[key])
    for f in net.get("forces", []):
        ops.load(f["node"] + 1, f.get("fx", 0.0), f.get("fy", 0.0), f.get("moment", 0.0))
    ops.constraints("Transformation")
    ops.numberer("RCM")
    ops.system(system)
    ops.test("NormDispIncr", tol, 100, PRINT)
    ops.algorithm(*ALGORITHM)
    steps = net["steps"]
    ops.integrator("LoadControl", 1.0 / steps)
    ops.analysis("Static")
    t1 = time.perf_counter()
    for k in range(steps):
        if ops.analyze(1) != 0:
            raise SystemExit(f"OpenSees failed at step {k + 1} of {steps}")
    t2 = time.perf_counter()
    u = np.array([ops.nodeDisp(k + 1) for k in range(len(net["nodes"]))])
    return u, t2 - t1, t2 - t0


def solve_fibernet(binary, path):
    with tempfile.TemporaryDirectory() as tmp:
        out, js = f"{tmp}/f.h5", f"{tmp}/f.json"
        t0 = time.perf_counter()
        subprocess.run([binary, "bench", "--network", path, "-o", out, "--json", js],
                       check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        wall = time.perf_counter() - t0
        b = json.load(open(js))
        t = b["time_s"]
        solve = (t["assembly"] + t["factorization"] + t["solve"] + t["line_search"]
                 + t.get("local_solves", 0.0) + t["stepping"])
        f = h5py.File(out, "r")
        (sid,) = list(f["scenes"].keys())
        fields = f["scenes"][sid]["fields"]
        last = sorted(fields.keys())[-1]
        disp = fields[last]["displacement"][:]
        theta = fields[last]["theta"][:]
        u = np.column_stack([disp[:, 0], disp[:, 1], theta])
        return u, solve, wall, b


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("network")
    ap.add_argument("--fibernet", default="target/release/fibernet")
    ap.add_argument("--system", default="Mumps")
    ap.add_argument("--tol", type=float, default=1e-10, help="OpenSees NormDispIncr tolerance, um")
    ap.add_argument("--repeat", type=int, default=1, help="runs of each code; the best is kept")
    ap.add_argument("--algorithm", default="NewtonLineSearch",
                    help="OpenSees algorithm (NewtonLineSearch; plain Newton diverges on networks)")
    a = ap.parse_args()
    global ALGORITHM
    ALGORITHM = (a.algorithm,)
    net = json.load(open(a.network))
    best_o, best_f = None, None
    for _ in range(a.repeat):
        uo, so, wo = solve_opensees(net, a.system, a.tol)
        uf, sf, wf, b = solve_fibernet(a.fibernet, a.network)
        if best_o is None or so < best_o[1]:
            best_o = (uo, so, wo)
        if best_f is None or sf < best_f[1]:
            best_f = (uf, sf, wf, b)
    uo, so, wo = best_o
    uf, sf, wf, b = best_f
    eo, ef = energy(net, uo), energy(net, uf)
    du = np.max(np.abs(uo[:, :2] - uf[:, :2]))
    umax = np.max(np.abs(uf[:, :2]))
    theory = net["material"].get("beam", "timoshenko")
    print(f"network {a.network}: {len(net['elements'])} elements, {b['free_dofs']} free DOFs, "
          f"{net['steps']} steps, {theory}")
    print(f"energy: OpenSees {eo:.12e}, fibernet {ef:.12e} pN um, relative difference "
          f"{abs(eo - ef) / abs(ef):.2e}; largest displacement difference {du:.2e} um "
          f"(of {umax:.3e})")
    print(f"solve: OpenSees ({a.system}) {so:.3f} s, fibernet {sf:.3f} s: {so / sf:.1f}x; "
          f"whole runs {wo:.3f} s and {wf:.3f} s: {wo / wf:.1f}x")
    print(json.dumps(dict(elements=len(net["elements"]), free_dofs=b["free_dofs"], theory=theory,
                          steps=net["steps"], energy_opensees=eo, energy_fibernet=ef,
                          max_displacement_difference_um=du, solve_opensees_s=so,
                          solve_fibernet_s=sf, wall_opensees_s=wo, wall_fibernet_s=wf,
                          speedup_solve=so / sf, system=a.system)))


if __name__ == "__main__":
    sys.exit(main())
