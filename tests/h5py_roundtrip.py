#!/usr/bin/env python3
"""h5py round trip of the result file layout (README, "Result files").

Runs `fibernet run --network` on a verification example and checks, in h5py
alone, that every documented dataset and attribute exists with the stated
shape and dtype, that strings read as `str`, and that values agree with the
input and with each other. Usage:

    python tests/h5py_roundtrip.py [path/to/fibernet]

(default binary: target/release/fibernet). Exits non-zero on any failure and
prints a pytest-style summary line.
"""
import json
import os
import subprocess
import sys
import tempfile

import h5py
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "target", "release", "fibernet")

passed, failed = 0, 0


def check(name, cond, detail=""):
    global passed, failed
    if cond:
        passed += 1
    else:
        failed += 1
        print(f"FAILED {name} {detail}")


def main():
    example = os.path.join(ROOT, "data", "examples", "euler-buckling.json")
    spec = json.load(open(example))
    n, m, s = len(spec["nodes"]), len(spec["elements"]), spec["steps"]
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "buckling.h5")
        subprocess.run([BIN, "run", "--network", example, "-o", out, "-q"], check=True)
        with h5py.File(out, "r") as f:
            for a in ["format", "fibernet_version", "created", "command"]:
                check(f"root attr {a} is str", isinstance(f.attrs[a], str), repr(f.attrs.get(a)))
            check("format", f.attrs["format"] == "fibernet")
            check("format_version", int(f.attrs["format_version"]) == 1)
            cfg = json.loads(f["config"].attrs["json"])
            check("config round trip", cfg["nodes"] == spec["nodes"] and cfg["steps"] == s)
            g = f["scenes/euler-buckling"]
            for a in ["kind", "status", "error", "params"]:
                check(f"scene attr {a} is str", isinstance(g.attrs[a], str))
            check("status", g.attrs["status"] == "complete")
            check("params is JSON", json.loads(g.attrs["params"])["steps"] == s)
            check("steps_completed", int(g.attrs["steps_completed"]) == s)
            layout = {
                "network/nodes": ((n, 2), np.float64),
                "network/elements": ((m, 2), np.uint32),
                "network/prescribed": (None, np.uint32),
                "steps/load_factor": ((s,), np.float64),
                "steps/displacement": ((s, n, 3), np.float64),
                "steps/energy": ((s, m, 3), np.float64),
                "steps/axial_strain": ((s, m), np.float64),
                "steps/reaction": ((s, n, 3), np.float64),
                "steps/converged": ((s,), np.uint8),
                "steps/newton_iterations": ((s,), np.uint32),
                "steps/residual": ((s,), np.float64),
                "steps/energy_change": ((s,), np.float64),
                "steps/cuts": ((s,), np.uint32),
                "steps/negative_pivots": ((s,), np.uint32),
            }
            for name, (shape, dtype) in layout.items():
                ds = g[name]
                if shape is not None:
                    check(f"{name} shape", ds.shape == shape, f"{ds.shape} != {shape}")
                check(f"{name} dtype", ds.dtype == dtype, f"{ds.dtype} != {dtype}")
            check("displacement chunked per step", g["steps/displacement"].chunks == (1, n, 3))
            methods = g["steps/method"].asstr()[:]
            check("method strings", list(methods) == ["newton"] * s, repr(methods[:3]))
            check("units attr", g["steps/energy"].attrs["units"] == "pN um")
            np.testing.assert_allclose(g["network/nodes"][:], np.array(spec["nodes"]), rtol=0, atol=0)
            check("nodes equal input", True)
            lf = g["steps/load_factor"][:]
            check("load factors", np.allclose(lf, np.arange(1, s + 1) / s, rtol=0, atol=1e-15))
            disp = g["steps/displacement"][:]
            # The prescribed tip shortening is reached linearly.
            check("prescribed ux", np.allclose(disp[:, 16, 0], -0.1 * lf, rtol=1e-12, atol=0))
            check("clamped node", np.all(disp[:, 0, :] == 0.0))
            e = g["steps/energy"][:]
            check("energies non-negative", np.all(e >= 0))
            # Reactions balance: base and tip axial forces are equal and opposite.
            r = g["steps/reaction"][:]
            check("equilibrium", np.allclose(r[:, 0, 0] + r[:, 16, 0], 0, atol=1e-9 * np.abs(r[:, 0, 0]).max()))
            check("all converged", np.all(g["steps/converged"][:] == 1))
    scene_checks()
    large_chunk_checks()
    sweep_checks()
    print(f"{passed} passed, {failed} failed")
    return 1 if failed else 0


SCENE = """
name = "small-ar4"
[domain]
width_um = 60.0
height_um = 60.0
[network]
concentration_mg_ml = 3.0
seed = 3
[cells]
aspect_ratio = 4.0
[contraction]
max = 0.2
step = 0.05
"""


def scene_checks():
    """A small cell scene: the cell-scene datasets and attributes."""
    with tempfile.TemporaryDirectory() as d:
        toml = os.path.join(d, "small.toml")
        open(toml, "w").write(SCENE)
        out = os.path.join(d, "small.h5")
        subprocess.run([BIN, "run", toml, "-o", out, "-q"], check=True)
        with h5py.File(out, "r") as f:
            g = f["scenes/small-ar4"]
            m = g["network/elements"].shape[0]
            n = g["network/nodes"].shape[0]
            check("kind cell", g.attrs["kind"] == "cell")
            check("aspect_ratio attr", float(g.attrs["aspect_ratio"]) == 4.0)
            check("seed attr", int(g.attrs["seed"]) == 3)
            report = json.loads(g.attrs["prune_report"])
            check("prune report", report["segments_kept"] > 0)
            stats = json.loads(g.attrs["network_stats"])
            check("network stats", abs(stats["length_over_spacing"] - 7.1) < 0.05)
            cells = json.loads(g.attrs["cells"])
            check("cells attr", len(cells) == 1 and cells[0]["a_um"] > cells[0]["b_um"])
            check("boundary_warning is str", isinstance(g.attrs["boundary_warning"], str))
            check("fiber per element", g["network/fiber"].shape == (m,) and g["network/fiber"].dtype == np.uint32)
            fixed = g["network/fixed"][:]
            cell = g["network/cell_nodes"][:]
            check("constrained ids in range", fixed.max() < n and cell.max() < n)
            check("cell_of", g["network/cell_of"].shape == cell.shape)
            c = g["steps/contraction"][:]
            check("contraction", np.allclose(c, [0.05, 0.1, 0.15, 0.2], atol=1e-15))
            check("boundary share", g["steps/boundary_energy_share"].shape == (4,))
            d = g["steps/displacement"][:]
            nodes = g["network/nodes"][:]
            # Cell nodes move by -eps (p - c), the cell being centred at the origin.
            check("cell nodes follow the cell", np.allclose(d[-1, cell, :2], -0.2 * nodes[cell], atol=1e-12))
            check("clamped edge", np.all(d[:, fixed, :] == 0.0))
            e = g["steps/energy"][:].sum(axis=(1, 2))
            check("energy grows", np.all(np.diff(e) > 0))


def large_chunk_checks():
    """Datasets whose rows exceed 2^16 (a line of 70 000 elements) open in h5py."""
    n = 70000
    spec = {
        "nodes": [[0.01 * k, 0.0] for k in range(n + 1)],
        "elements": [[k, k + 1] for k in range(n)],
        "material": {"young_modulus_pa": 2.0e8, "poisson_ratio": 0.3, "radius_um": 0.05},
        "fixed": [0],
        "prescribed": [{"node": n, "ux": 0.7, "uy": 0.0, "theta": 0.0}],
        "steps": 2,
    }
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "long-bar.json")
        json.dump(spec, open(path, "w"))
        out = os.path.join(d, "long-bar.h5")
        subprocess.run([BIN, "run", "--network", path, "-o", out, "-q"], check=True)
        with h5py.File(out, "r") as f:
            g = f["scenes/long-bar"]
            for name in ["displacement", "energy", "axial_strain", "reaction"]:
                try:
                    v = g["steps/" + name][:]
                    check(f"large {name} reads", v.shape[1] >= n)
                except Exception as e:  # noqa: BLE001
                    check(f"large {name} reads", False, str(e))
            strain = g["steps/axial_strain"][-1]
            check("uniform bar strain", np.allclose(strain, 0.7 / (0.01 * n), rtol=1e-6))


SWEEP = """
name = "h5py-sweep"
seeds = [1, 2]
[network]
concentration_mg_ml = 3.0
n_el = 2
[contraction]
max = 0.1
step = 0.05
[domain]
margin_um = 16.0
margin_per_semi_axis = 0.0
[single_cell]
aspect_ratios = [2.0]
[two_cell]
aspect_ratios = [4.0]
separations_um = [30.0]
[output]
field_precision = "f32"
"""


def sweep_checks():
    """A sweep file: /sweep identity, one group per scene, f32 fields."""
    with tempfile.TemporaryDirectory() as d:
        toml = os.path.join(d, "sweep.toml")
        open(toml, "w").write(SWEEP)
        out = os.path.join(d, "sweep.h5")
        subprocess.run([BIN, "sweep", toml, "-o", out, "-q"], check=True)
        with h5py.File(out, "r") as f:
            s = f["sweep"].attrs
            check("sweep name", s["name"] == "h5py-sweep")
            check("config hash", isinstance(s["config_hash"], str) and len(s["config_hash"]) == 16)
            check("total scenes", int(s["total_scenes"]) == 4)
            ids = sorted(f["scenes"].keys())
            check("scene ids", ids == ["single-ar2-seed1", "single-ar2-seed2", "two-ar4-d30-seed1", "two-ar4-d30-seed2"], repr(ids))
            cfg = json.loads(f["config"].attrs["json"])
            check("sweep config", cfg["seeds"] == [1, 2] and cfg["output"]["field_precision"] == "f32")
            for sid in ids:
                g = f["scenes/" + sid]
                check(f"{sid} complete", g.attrs["status"] == "complete")
                check(f"{sid} f32 fields", g["steps/energy"].dtype == np.float32 and g["steps/displacement"].dtype == np.float32)
                check(f"{sid} f64 geometry", g["network/nodes"].dtype == np.float64)
                check(f"{sid} contraction", np.allclose(g["steps/contraction"][:], [0.05, 0.1]))
                check(f"{sid} iterations attr", int(g.attrs["iterations_total"]) == int(g["steps/newton_iterations"][:].sum()))
            check("two cells", json.loads(f["scenes/two-ar4-d30-seed1"].attrs["cells"])[1]["centre_um"] == [15.0, 0.0])
            check("separation attr", float(f["scenes/two-ar4-d30-seed1"].attrs["separation_um"]) == 30.0)


if __name__ == "__main__":
    sys.exit(main())
