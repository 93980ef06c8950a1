"""Solving from Python: the same file as ``fibernet run``, dataset by
dataset; arrays with the documented dtypes and shapes; Ctrl-C keeps the
converged steps; a solver failure is a result, not an exception."""

from __future__ import annotations

import json
import os
import signal

import h5py
import numpy as np
import pytest

import fibernet
from conftest import SMALL_CELL, run_cli

# Differ between two runs of one scene by design: the command line, the
# clock, the version string is the same.
RUN_DEPENDENT = {"command", "wall_time_s", "created", "time_s"}


def _walk(f: h5py.File):
    items = {}

    def visit(name, obj):
        items[name] = obj

    f.visititems(visit)
    return items


def _timing(name: str) -> bool:
    leaf = name.rsplit("/", 1)[-1]
    return leaf in RUN_DEPENDENT or leaf.startswith("time_") or leaf.endswith("_time_s")


def test_a_python_solve_writes_the_files_of_fibernet_run(tmp_path, cli):
    scene_file = tmp_path / "small.toml"
    scene_file.write_text(SMALL_CELL)
    run_cli(cli, "run", os.fspath(scene_file), "-o", os.fspath(tmp_path / "cli.h5"), "-q")
    result = fibernet.Scene.from_toml(scene_file).solve(tmp_path / "py.h5", progress=False)
    assert result.complete and len(result) == 4
    assert (tmp_path / "py.xmf").exists()
    compared = 0
    with h5py.File(tmp_path / "cli.h5") as a, h5py.File(tmp_path / "py.h5") as b:
        ia, ib = _walk(a), _walk(b)
        assert sorted(ia) == sorted(ib)
        for name, x in ia.items():
            y = ib[name]
            assert sorted(x.attrs) == sorted(y.attrs), name
            for k in x.attrs:
                if not _timing(k):
                    assert np.array_equal(np.asarray(x.attrs[k]), np.asarray(y.attrs[k])), f"{name} @{k}"
            if isinstance(x, h5py.Dataset) and not _timing(name):
                assert x.dtype == y.dtype and x.shape == y.shape, name
                assert np.array_equal(x[()], y[()], equal_nan=x.dtype.kind == "f"), name
                compared += 1
    assert compared > 40, compared


def test_arrays_have_the_documented_dtypes_and_shapes(tmp_path):
    r = fibernet.Scene.from_toml_str(SMALL_CELL).solve(progress=False)
    m = r.mesh
    assert m.nodes.dtype == np.float64 and m.nodes.shape[1] == 2
    assert m.elements.dtype == np.uint32 and m.elements.shape == (len(m.elements), 2)
    assert m.element_type == "beam2" and int(m.elements.max()) < len(m.nodes)
    assert not m.nodes.flags.writeable
    assert r.dof_names == ["ux", "uy", "theta"]
    assert r.energy_parts == ["stretch", "bend", "shear"]
    s = r.steps
    assert s["contraction"].dtype == np.float64 and s["iterations"].dtype == np.int64
    np.testing.assert_allclose(s["contraction"], [0.025, 0.05, 0.075, 0.1], rtol=1e-12)
    assert all(len(v) == 4 for v in s.values())
    f = r.fields(-1)
    assert f["displacement"].shape == (len(m.nodes), 3) and f["displacement"].dtype == np.float64
    assert f["energy"].shape == (len(m.elements), 3)
    assert f["axial_strain"].shape == (len(m.elements),)
    # The stored total energy is the sum of the elements' energies (no
    # nodal loads in a displacement-driven cell).
    np.testing.assert_allclose(f["energy"].sum(), s["energy_pn_um"][-1], rtol=1e-9)
    # Cell nodes move radially inward by the contraction: u = -eps (p - c).
    cells = m.sets["cell_nodes"]
    u = f["displacement"][cells, :2]
    np.testing.assert_allclose(u, -0.1 * m.nodes[cells], atol=1e-12)
    with pytest.raises(IndexError):
        r.fields(4)
    saved = r.save(tmp_path / "kept.h5")
    again = fibernet.open(saved)
    assert again.id == "small" and len(again) == 4
    np.testing.assert_array_equal(again.fields(1)["reaction"], r.fields(1)["reaction"])
    assert fibernet.scenes(saved) == ["small"]


def test_ctrl_c_keeps_the_converged_steps(tmp_path, ctrl_c):
    scene = fibernet.Scene.from_toml_str(SMALL_CELL)
    whole = scene.solve(progress=False)

    def interrupt_after_two(step):
        if step["step"] == 2:
            os.kill(os.getpid(), signal.SIGINT)

    with pytest.raises(fibernet.Interrupted) as e:
        scene.solve(tmp_path / "cut.h5", progress=interrupt_after_two)
    assert isinstance(e.value, KeyboardInterrupt)
    part = e.value.result
    assert len(part) == 2 and not part.complete
    assert part.failure_causes == ["interrupted"] and "interrupted" in part.failure
    np.testing.assert_array_equal(part.steps["energy_pn_um"], whole.steps["energy_pn_um"][:2])
    np.testing.assert_array_equal(part.fields(1)["displacement"], whole.fields(1)["displacement"])
    # The file on disk is complete with those two steps.
    assert len(fibernet.open(tmp_path / "cut.h5")) == 2


def test_ctrl_c_without_a_path_keeps_the_steps_in_the_result(ctrl_c):
    scene = fibernet.Scene.from_toml_str(SMALL_CELL)
    whole = scene.solve(progress=False)

    def interrupt_after_two(step):
        if step["step"] == 2:
            os.kill(os.getpid(), signal.SIGINT)

    with pytest.raises(fibernet.Interrupted) as e:
        scene.solve(progress=interrupt_after_two)
    part = e.value.result
    assert len(part) == 2 and part.path.exists()
    np.testing.assert_array_equal(part.steps["energy_pn_um"], whole.steps["energy_pn_um"][:2])
    for k in range(2):
        for name in ("displacement", "reaction", "energy"):
            np.testing.assert_array_equal(part.fields(k)[name], whole.fields(k)[name])


def test_field_arrays_are_handed_over_without_a_copy():
    # docs/python.md: fields are read into a Rust vector and given to numpy
    # as they are, so numpy owns none of their memory (a copy would): the
    # root of each array's chain of views is a Rust container, not an array.
    r = fibernet.Scene.from_toml_str(SMALL_CELL).solve(progress=False)
    seen = 0
    for name, a in r.fields(0).items():
        if isinstance(a, np.ndarray):
            root = a
            while isinstance(root.base, np.ndarray):
                root = root.base
            assert not root.flags.owndata and root.base is not None, name
            assert not a.flags.writeable, name
            seen += 1
    assert seen >= 5


def test_a_result_refuses_a_file_written_over(tmp_path):
    scene = fibernet.Scene.from_toml_str(SMALL_CELL)
    first = scene.solve(tmp_path / "a.h5", progress=False)
    first.fields(-1)
    scene.with_({"contraction.max": 0.2, "contraction.step": 0.05}).solve(tmp_path / "a.h5", progress=False)
    with pytest.raises(OSError, match="changed since this result read it"):
        first.fields(-1)
    with pytest.raises(OSError, match="changed since"):
        first.analyze()
    assert len(fibernet.open(tmp_path / "a.h5")) == 4


def test_every_random_network_kind_solves(root):
    # A stretched box, a fiber and a neo-Hookean sheet, small: each kind's
    # measures reach Python with its load.
    stretch = fibernet.Scene.from_dict(
        {"kind": "stretch", "domain": {"width_um": 30.0, "height_um": 30.0}, "network": {"concentration_mg_ml": 3.0, "n_el": 2},
         "strain": {"max": 0.01, "step": 0.005}}
    ).solve(progress=False)
    assert stretch.complete and "nominal_stress_pa" in stretch.steps
    assert stretch.steps["nominal_stress_pa"][-1] > stretch.steps["nominal_stress_pa"][0] > 0
    fiber = fibernet.Scene.from_toml(root / "data" / "scenes" / "fiber.toml").solve(progress=False)
    assert fiber.complete and fiber.kind == "fiber"
    sheet = fibernet.Scene.from_toml(root / "data" / "scenes" / "neo-hookean-ar1.toml")
    r = sheet.with_({"contraction.max": 0.1, "contraction.step": 0.05}).solve(progress=False)
    assert r.complete and r.mesh.element_type in ("tri3", "tri6")
    assert r.analyze()["analysis_kind"] == "sheet"


def test_a_solver_failure_is_a_result(root, tmp_path):
    net = json.loads((root / "data" / "examples" / "snap-through-arch.json").read_text())
    net["solver"] = {"method": "plain-newton"}
    path = tmp_path / "arch.json"
    path.write_text(json.dumps(net))
    r = fibernet.Scene.from_network_json(path).solve(progress=False)
    assert r.failure is not None and not r.complete
    assert 0 < len(r) < r._rec.steps_requested
    assert "non_positive_pivot" in r.failure_causes, r.failure_causes


def test_progress_lines_without_tqdm(capsys, monkeypatch):
    import builtins

    real = builtins.__import__

    def no_tqdm(name, *a, **k):
        if name.startswith("tqdm"):
            raise ImportError(name)
        return real(name, *a, **k)

    monkeypatch.setattr(builtins, "__import__", no_tqdm)
    fibernet.Scene.from_toml_str(SMALL_CELL).solve(progress=True)
    err = capsys.readouterr().err
    assert "small: step 4/4" in err and "contraction 0.1000" in err
