#!/usr/bin/env python3
"""h5py round trip of the result file layout (docs/file-layout.md), and
the XDMF description beside every file read by meshio.

Runs `fibernet run --network` on a verification example and checks, in h5py
alone, that every documented dataset and attribute exists with the stated
shape and dtype, that strings read as `str`, and that values agree with the
input and with each other; then a cell scene, a 70 000-element run and a
sweep file; then reads each file's XDMF with meshio and compares its mesh
and fields with h5py. Usage:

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
import meshio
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
        # docs/file-layout.md: superblock version 3 (HDF5 1.10 or newer).
        with open(out, "rb") as raw:
            head = raw.read(9)
        check("superblock v3", head[:8] == b"\x89HDF\r\n\x1a\n" and head[8] == 3, repr(head))
        with h5py.File(out, "r") as f:
            for a in ["format", "fibernet_version", "created", "command"]:
                check(f"root attr {a} is str", isinstance(f.attrs[a], str), repr(f.attrs.get(a)))
            check("format", f.attrs["format"] == "fibernet")
            check("format_version", int(f.attrs["format_version"]) == 3)
            cfg = json.loads(f["config"].attrs["json"])
            check("config round trip", cfg["nodes"] == spec["nodes"] and cfg["steps"] == s)
            g = f["scenes/euler-buckling"]
            for a in ["kind", "status", "error", "params", "warnings", "element_type", "dof_names", "energy_parts", "load_name"]:
                check(f"scene attr {a} is str", isinstance(g.attrs[a], str))
            check("kind", g.attrs["kind"] == "network")
            check("status", g.attrs["status"] == "complete")
            check("element type", g.attrs["element_type"] == "beam2")
            check("dof names", g.attrs["dof_names"] == "ux, uy, theta")
            check("energy parts", g.attrs["energy_parts"] == "stretch, bend, shear")
            params = json.loads(g.attrs["params"])
            check("params is the typed scene", params["kind"] == "network" and params["steps"] == s)
            check("steps_completed", int(g.attrs["steps_completed"]) == s)
            layout = {
                "mesh/nodes": ((n, 2), np.float64),
                "mesh/elements": ((m, 2), np.uint32),
                "mesh/prescribed": (None, np.uint32),
                "steps/load_factor": ((s,), np.float64),
                "steps/load": ((s,), np.float64),
                "steps/total_energy": ((s,), np.float64),
                "steps/residual": ((s,), np.float64),
                "steps/energy_change": ((s,), np.float64),
                "steps/iterations": ((s,), np.uint32),
                "steps/levels": ((s,), np.uint32),
                "steps/cuts": ((s,), np.uint32),
                "steps/factorizations": ((s,), np.uint32),
                "steps/local_solves": ((s,), np.uint32),
                "steps/negative_pivots": ((s,), np.uint32),
                "steps/final_negative_pivots": ((s,), np.uint32),
                "steps/escapes": ((s,), np.uint32),
                "steps/limit_points": ((s,), np.uint32),
                "steps/snap_energy": ((s,), np.float64),
                "steps/path_error": ((s,), np.float64),
                "steps/flow_steps": ((s,), np.uint32),
                "limit_points/step": (None, np.uint32),
                "limit_points/load_factor_before": (None, np.float64),
                "limit_points/load_factor": (None, np.float64),
                "limit_points/energy_released": (None, np.float64),
                "limit_points/largest_move": (None, np.float64),
                "limit_points/flow_steps": (None, np.uint32),
            }
            for k in range(s):
                step = f"fields/{k:04d}"
                layout[f"{step}/displacement"] = ((n, 2), np.float64)
                layout[f"{step}/theta"] = ((n,), np.float64)
                layout[f"{step}/reaction"] = ((n, 3), np.float64)
                layout[f"{step}/energy"] = ((m, 3), np.float64)
                layout[f"{step}/axial_strain"] = ((m,), np.float64)
                layout[f"{step}/local_rotation"] = ((m,), np.float64)
            for name, (shape, dtype) in layout.items():
                ds = g[name]
                if shape is not None:
                    check(f"{name} shape", ds.shape == shape, f"{ds.shape} != {shape}")
                check(f"{name} dtype", ds.dtype == dtype, f"{ds.dtype} != {dtype}")
            check("field groups", sorted(g["fields"].keys()) == [f"{k:04d}" for k in range(s)])
            check("displacement chunked", g["fields/0000/displacement"].chunks == (n, 2))
            check("fields deflated", all(g[f"fields/0000/{k}"].compression == "gzip"
                                         for k in g["fields/0000"].keys()),
                  repr([(k, g[f"fields/0000/{k}"].compression) for k in g["fields/0000"].keys()]))
            methods = g["steps/method"].asstr()[:]
            check("method strings", list(methods) == ["newton"] * s, repr(methods[:3]))
            check("units attr", g["fields/0000/energy"].attrs["units"] == "pN um")
            check("local rotation units", g["fields/0000/local_rotation"].attrs["units"] == "rad")
            check("local rotation >= 0", bool((g["fields/0000/local_rotation"][:] >= 0).all()))
            check("energy columns", g["fields/0000/energy"].attrs["columns"] == "stretch, bend, shear")
            check("nodes equal input", np.array_equal(g["mesh/nodes"][:], np.array(spec["nodes"])))
            lf = g["steps/load_factor"][:]
            check("load factors", np.allclose(lf, np.arange(1, s + 1) / s, rtol=0, atol=1e-15))
            disp = np.stack([g[f"fields/{k:04d}/displacement"][:] for k in range(s)])
            # The prescribed tip shortening is reached linearly.
            check("prescribed ux", np.allclose(disp[:, 16, 0], -0.1 * lf, rtol=1e-12, atol=0))
            theta = np.stack([g[f"fields/{k:04d}/theta"][:] for k in range(s)])
            check("clamped node", np.all(disp[:, 0, :] == 0.0) and np.all(theta[:, 0] == 0.0))
            e = np.stack([g[f"fields/{k:04d}/energy"][:] for k in range(s)])
            check("energies non-negative", np.all(e >= 0))
            check("total energy is the sum of the element energies",
                  np.allclose(e.sum(axis=(1, 2)), g["steps/total_energy"][:], rtol=1e-12))
            # Reactions balance: base and tip axial forces are equal and opposite.
            r = np.stack([g[f"fields/{k:04d}/reaction"][:] for k in range(s)])
            check("equilibrium", np.allclose(r[:, 0, 0] + r[:, 16, 0], 0, atol=1e-9 * np.abs(r[:, 0, 0]).max()))
            # Reactions are zero but at the prescribed DOFs (this example has no loads).
            held = np.zeros((n, 3), dtype=bool)
            for node, dof in g["mesh/prescribed"][:]:
                held[node, dof] = True
            check("reaction zero elsewhere", bool((r[:, ~held] == 0.0).all()) and bool((r[:, held] != 0.0).any()))
            check("no failure group", "failure" not in g)
            lp = g["limit_points"]
            check("limit point count", int(g.attrs["limit_points_total"]) == lp["step"].shape[0]
                  == int(g["steps/limit_points"][:].sum()))
            check("limit point methods are str", all(isinstance(m, str) for m in lp["method"].asstr()[:]))
            check("path error in [0, tolerance]", bool(((g["steps/path_error"][:] >= 0)
                  & (g["steps/path_error"][:] <= json.loads(g.attrs["params"])["solver"]["stepping"]["path_tolerance"])).all()))
        xdmf_checks(out, "euler-buckling")
    limit_point_checks()
    scene_checks()
    large_chunk_checks()
    sweep_checks()
    print(f"{passed} passed, {failed} failed")
    return 1 if failed else 0


def limit_point_checks():
    """The arch snaps once: `limit_points/step` is 1-based, its step counted
    in `steps/limit_points`, and its last stable load factor lies in that
    step's increment."""
    example = os.path.join(ROOT, "data", "examples", "snap-through-arch.json")
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "arch.h5")
        subprocess.run([BIN, "run", "--network", example, "-o", out, "-q"], check=True)
        with h5py.File(out, "r") as f:
            g = f["scenes/snap-through-arch"]
            lf = g["steps/load_factor"][:]
            counted = g["steps/limit_points"][:]
            steps = g["limit_points/step"][:]
            check("arch limit points", len(steps) == 1 == int(counted.sum()), repr(steps))
            for k, before in zip(steps, g["limit_points/load_factor_before"][:]):
                check("limit point step 1-based", 1 <= k <= len(lf) and counted[k - 1] == 1, f"{k}, {counted}")
                low = lf[k - 2] if k >= 2 else 0.0
                check("limit point inside its step", low <= before <= lf[k - 1], f"{low} {before} {lf[k - 1]}")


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
            m = g["mesh/elements"].shape[0]
            n = g["mesh/nodes"].shape[0]
            check("kind cell", g.attrs["kind"] == "cell")
            check("aspect_ratio attr", float(g.attrs["aspect_ratio"]) == 4.0)
            check("seed attr", int(g.attrs["seed"]) == 3)
            report = json.loads(g.attrs["prune_report"])
            check("prune report", report["segments_kept"] > 0)
            stats = json.loads(g.attrs["network_stats"])
            check("network stats", abs(stats["length_over_spacing"] - 7.1) < 0.05)
            cells = json.loads(g.attrs["cells"])
            check("cells attr", len(cells) == 1 and cells[0]["a_um"] > cells[0]["b_um"])
            w = g.attrs["warnings"]
            share = g["steps/boundary_energy_share"][:]
            check("warnings is str", isinstance(w, str))
            check("boundary warning iff a share exceeds 2 %", ("boundary check failed" in w) == bool(share.max() > 0.02), f"{w!r} {share}")
            check("fiber per element", g["mesh/fiber"].shape == (m,) and g["mesh/fiber"].dtype == np.uint32)
            fixed = g["mesh/fixed"][:]
            cell = g["mesh/cell_nodes"][:]
            check("constrained ids in range", fixed.max() < n and cell.max() < n)
            check("cell_of", g["mesh/cell_of"].shape == cell.shape)
            check("load name", g.attrs["load_name"] == "contraction")
            c = g["steps/contraction"][:]
            check("contraction", np.allclose(c, [0.05, 0.1, 0.15, 0.2], atol=1e-15))
            check("boundary share", g["steps/boundary_energy_share"].shape == (4,))
            d = np.stack([g[f"fields/{k:04d}/displacement"][:] for k in range(4)])
            nodes = g["mesh/nodes"][:]
            # Cell nodes move by -eps (p - c), the cell being centred at the origin.
            check("cell nodes follow the cell", np.allclose(d[-1, cell, :], -0.2 * nodes[cell], atol=1e-12))
            check("clamped edge", np.all(d[:, fixed, :] == 0.0))
            e = np.array([g[f"fields/{k:04d}/energy"][:].sum() for k in range(4)])
            check("energy grows", np.all(np.diff(e) > 0))
        xdmf_checks(out, "small-ar4")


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
            for name in ["displacement", "theta", "energy", "axial_strain", "reaction"]:
                try:
                    v = g["fields/0001/" + name][:]
                    check(f"large {name} reads", v.shape[0] >= n)
                except Exception as e:  # noqa: BLE001
                    check(f"large {name} reads", False, str(e))
            strain = g["fields/0001/axial_strain"][:]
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
                check(f"{sid} fields of every step", sorted(g["fields"].keys()) == ["0000", "0001"])
                check(f"{sid} f32 fields", g["fields/0000/energy"].dtype == np.float32 and g["fields/0001/displacement"].dtype == np.float32)
                check(f"{sid} f64 geometry", g["mesh/nodes"].dtype == np.float64)
                check(f"{sid} contraction", np.allclose(g["steps/contraction"][:], [0.05, 0.1]))
                check(f"{sid} iterations attr", int(g.attrs["iterations_total"]) == int(g["steps/iterations"][:].sum()))
            check("two cells", json.loads(f["scenes/two-ar4-d30-seed1"].attrs["cells"])[1]["centre_um"] == [15.0, 0.0])
            check("separation attr", float(f["scenes/two-ar4-d30-seed1"].attrs["separation_um"]) == 30.0)
        nan_checks(out)
        xdmf_checks(out, ids[-1])


def nan_checks(h5):
    """After `analyze`: NaN appears only where the file says what it means.
    Every floating dataset holding a NaN has an attribute (its own, or its
    group's for table columns) that names NaN and its meaning."""
    subprocess.run([BIN, "analyze", h5], check=True, capture_output=True)

    def says_nan(obj):
        for o in (obj, obj.parent):
            for v in o.attrs.values():
                text = v.decode() if isinstance(v, bytes) else str(v)
                if "NaN" in text:
                    return True
        return False

    undocumented = []
    seen = [0]

    def walk(name, obj):
        if isinstance(obj, h5py.Dataset) and obj.dtype.kind == "f":
            seen[0] += 1
            if np.isnan(obj[()]).any() and not says_nan(obj):
                undocumented.append(name)

    with h5py.File(h5, "r") as f:
        f.visititems(walk)
        # docs/file-layout.md: orientation histograms of 18 bins per step.
        for sid in f["scenes"]:
            a = f[f"scenes/{sid}/analysis"]
            steps = f[f"scenes/{sid}/steps/load_factor"].shape[0]
            for p in ("la", "sa"):
                check(f"{sid} histogram_{p} (S, 18)", a[f"histogram_{p}"].shape == (steps, 18), repr(a[f"histogram_{p}"].shape))
                check(f"{sid} histogram_{p}_initial (18)", a[f"histogram_{p}_initial"].shape == (18,))
    check("float datasets read", seen[0] > 50, str(seen[0]))
    check("NaN only where documented", not undocumented, ", ".join(undocumented[:20]))


def xdmf_checks(h5, last_scene):
    """The XDMF beside `h5` in meshio: the mesh of the last scene and every
    step's fields equal the HDF5 datasets read with h5py."""
    xmf = os.path.splitext(h5)[0] + ".xmf"
    check(f"{os.path.basename(xmf)} exists", os.path.exists(xmf))
    with h5py.File(h5, "r") as f, meshio.xdmf.TimeSeriesReader(xmf) as r:
        g = f["scenes/" + last_scene]
        points, cells = r.read_points_cells()
        check("xdmf points", np.array_equal(points, g["mesh/nodes"][:]))
        check("xdmf cells", len(cells) == 1 and np.array_equal(cells[0].data, g["mesh/elements"][:]))
        steps = sorted(g["fields"].keys())
        check("xdmf time steps", r.num_steps == len(steps), f"{r.num_steps} != {len(steps)}")
        load = g["steps/" + g.attrs["load_name"]][:]
        for k, step in enumerate(steps):
            t, point_data, cell_data = r.read_data(k)
            check(f"xdmf time {k}", abs(t - load[k]) <= 1e-12 * max(1.0, abs(load[k])))
            check(f"xdmf displacement {k}", np.array_equal(point_data["displacement"], g[f"fields/{step}/displacement"][:]))
            check(f"xdmf energy {k}", np.array_equal(cell_data["energy"][0], g[f"fields/{step}/energy"][:]))


if __name__ == "__main__":
    sys.exit(main())
