#!/usr/bin/env python3
"""Write the verification examples of data/examples/ (JSON network format).

Each file is one closed-form verification case of the core solver, small
enough to run in well under a second. Run from this folder:
    python3 make_examples.py
The JSON files are committed; this script documents how they were made.
"""
import json, math, random

MAT = {"young_modulus_pa": 2.0e8, "poisson_ratio": 0.3}


def line(n_el, length, w=lambda s: 0.0):
    nodes = [[round(length * k / n_el, 12), w(k / n_el)] for k in range(n_el + 1)]
    elements = [[k, k + 1] for k in range(n_el)]
    return nodes, elements


def dump(name, spec, note):
    spec = {"description": note, **spec}
    with open(name, "w") as f:
        json.dump(spec, f, indent=1)
        f.write("\n")


def main():
    n, e = line(4, 10.0)
    dump("axial-bar.json", {
        "nodes": n, "elements": e,
        "material": {**MAT, "radius_um": 0.25, "beam": "timoshenko"},
        "fixed": [0], "prescribed": [{"node": 4, "ux": 0.01, "uy": 0.0, "theta": 0.0}],
        "steps": 1}, "Axial bar: reaction E A u / L = 981.7477 pN, energy E A u^2 / (2 L) = 4.908739 pN um")

    r, L = 0.1, 10.0
    EI = 2.0e8 * math.pi * r**4 / 4
    P = 3 * EI / L**3 * 1e-4
    n, e = line(4, L)
    dump("cantilever-euler-bernoulli.json", {
        "nodes": n, "elements": e,
        "material": {**MAT, "radius_um": r, "beam": "euler-bernoulli"},
        "fixed": [0], "forces": [{"node": 4, "fy": P}], "steps": 1},
        "Small-deflection cantilever: tip deflection P L^3 / (3 E I) = 1e-4 um")

    r, L = 0.25, 1.0
    n, e = line(4, L)
    dump("cantilever-timoshenko-thick.json", {
        "nodes": n, "elements": e,
        "material": {**MAT, "radius_um": r, "beam": "timoshenko"},
        "fixed": [0], "forces": [{"node": 4, "fy": 10.0}], "steps": 1},
        "Short thick cantilever: tip deflection P L^3 / (3 E I) + P L / (k_s G A)")

    r, L = 0.01, 10.0
    EI = 2.0e8 * math.pi * r**4 / 4
    n, e = line(16, L)
    dump("elastica.json", {
        "nodes": n, "elements": e,
        "material": {**MAT, "radius_um": r, "beam": "euler-bernoulli"},
        "fixed": [0], "forces": [{"node": 16, "fy": 10.0 * EI / L**2}], "steps": 10},
        "Elastica: dead tip load P L^2 / (E I) = 10; closed form (Bisshopp-Drucker): tip at x/L = 0.4450, y/L = 0.8106, tip angle 1.4303 rad")

    r, L = 0.05, 10.0
    n, e = line(16, L, lambda s: 1e-3 * L * (1 - math.cos(math.pi * s / 2)))
    dump("euler-buckling.json", {
        "nodes": n, "elements": e,
        "material": {**MAT, "radius_um": r, "beam": "timoshenko"},
        "fixed": [0], "prescribed": [{"node": 16, "ux": -0.1}], "steps": 40},
        "Clamped-free column, imperfection 1e-3 L, shortened by 1 %: axial force levels off at pi^2 E I / (4 L^2)")

    a, h, m = 5.0, 0.5, 20
    nodes = [[-a + 2 * a * k / m, h * (1 - ((-a + 2 * a * k / m) / a) ** 2)] for k in range(m + 1)]
    dump("snap-through-arch.json", {
        "nodes": nodes, "elements": [[k, k + 1] for k in range(m)],
        "material": {**MAT, "radius_um": 0.05, "beam": "timoshenko"},
        "prescribed": [{"node": 0, "ux": 0.0, "uy": 0.0}, {"node": m, "ux": 0.0, "uy": 0.0}],
        "forces": [{"node": m // 2, "fy": -133.0}], "steps": 10},
        "Shallow pinned arch under an apex load of 1.49 times its limit load (89.5 pN under displacement control of the apex in 0.01 um steps; 88.7 pN in 0.025 um steps): snaps through to the inverted shape")

    rng = random.Random(21)
    nx = ny = 5
    nodes, elements = [], []
    for j in range(ny):
        for i in range(nx):
            jit = 0.0 if j in (0, ny - 1) else 0.3
            nodes.append([i + jit * (rng.random() - 0.5), j + jit * (rng.random() - 0.5)])
    idx = lambda i, j: j * nx + i
    for j in range(ny):
        for i in range(nx):
            if i + 1 < nx:
                elements.append([idx(i, j), idx(i + 1, j)])
            if j + 1 < ny:
                elements.append([idx(i, j), idx(i, j + 1)])
                if i + 1 < nx and rng.random() < 0.5:
                    elements.append([idx(i, j), idx(i + 1, j + 1)])
    dump("random-frame.json", {
        "nodes": nodes, "elements": elements,
        "material": {**MAT, "radius_um": 0.05, "beam": "timoshenko"},
        "fixed": list(range(nx)),
        "prescribed": [{"node": idx(i, ny - 1), "ux": 0.8, "uy": -0.3, "theta": 0.0} for i in range(nx)],
        "steps": 8, "solver": {"method": "newton"}},
        "A small random frame sheared and compressed far into the nonlinear range; solve with newton or fire")


if __name__ == "__main__":
    main()
