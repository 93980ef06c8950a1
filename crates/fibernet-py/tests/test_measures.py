"""The measures from Python equal what ``fibernet analyze`` stores in the
file, bit for bit: one implementation behind both."""

from __future__ import annotations

import os

import h5py
import numpy as np
import pytest

import fibernet
from conftest import SMALL_CELL, SMALL_SHEAR, run_cli


@pytest.fixture(scope="module")
def analysed_cell(tmp_path_factory, cli):
    d = tmp_path_factory.mktemp("cell")
    fibernet.Scene.from_toml_str(SMALL_CELL).solve(d / "cell.h5", progress=False)
    run_cli(cli, "analyze", os.fspath(d / "cell.h5"))
    return fibernet.open(d / "cell.h5")


def _stored(result, name):
    with h5py.File(result.path) as f:
        g = f[f"scenes/{result.id}/analysis"]
        return g[name][()] if name in g else g.attrs[name]


def test_ring_profiles_equal_the_stored_analysis(analysed_cell):
    r = analysed_cell
    a = fibernet.analyze(r)
    assert a["analysis_kind"] == "cell"
    for axis in ("la", "sa", "la_cone"):
        er = np.array([fibernet.er_profile(a, axis, k).er for k in range(len(r))])
        np.testing.assert_array_equal(er, _stored(r, f"{axis}_er"))
        p = fibernet.er_profile(a, axis, -1)
        np.testing.assert_array_equal(p.r_inner_um, _stored(r, f"{axis}_r_inner"))
        np.testing.assert_array_equal(p.count, _stored(r, f"{axis}_count")[-1])
        np.testing.assert_array_equal(p.er_median, _stored(r, f"{axis}_er_median")[-1])
        # The ring E_R is the ratio of the ring's sums.
        ok = p.count > 0
        np.testing.assert_allclose(p.er[ok], p.stretch_pn_um[ok] / p.bend_pn_um[ok], rtol=1e-15)


def test_zones_orientation_and_displacement_equal_the_stored_analysis(analysed_cell):
    r = analysed_cell
    a = r.analyze()
    for axis in ("la", "sa", "la_cone"):
        stored = _stored(r, f"zone_{axis}_r_over_r0")
        mine = [fibernet.zone(a, axis, k) for k in range(len(r))]
        got = np.array([np.nan if z is None else z.r_over_r0 for z in mine])
        np.testing.assert_array_equal(got, stored)
    o = [fibernet.orientation(a, k) for k in range(len(r))]
    np.testing.assert_array_equal([x.s_la for x in o], _stored(r, "s_la"))
    np.testing.assert_array_equal([x.ds_sa for x in o], _stored(r, "ds_sa"))
    z = [fibernet.displacement_zone(a, k) for k in range(len(r))]
    np.testing.assert_array_equal(
        [x.connected_la_over_r0 for x in z], _stored(r, "displacement_connected_la_r_over_r0")
    )
    np.testing.assert_array_equal([x.joins_cells for x in z], _stored(r, "displacement_joins_cells").astype(bool))


def test_a_zone_rule_reads_the_profile_as_a_study_would(analysed_cell):
    a = analysed_cell.analyze()
    p = fibernet.er_profile(a, "la", -1)
    for threshold in (0.05, 0.2, 1.0):
        z = fibernet.zone(a, "la", -1, rule={"threshold": threshold})
        # First failing: the rings above the threshold from the surface on.
        n = 0
        while n < len(p.er) and p.count[n] > 0 and p.er[n] > threshold:
            n += 1
        if n == 0:
            assert z is None
        else:
            assert z.rings == n and z.r_over_r0 == p.r_outer_um[n - 1] / p.r0_um
    with pytest.raises(ValueError, match="zone rule"):
        fibernet.zone(a, "la", -1, rule={"measure": "largest"})
    with pytest.raises(ValueError, match="zone rule treshold: unknown"):
        fibernet.zone(a, "la", -1, rule={"treshold": 1.0})
    with pytest.raises(ValueError, match="threshold must be a finite number"):
        fibernet.zone(a, "la", -1, rule={"threshold": float("nan")})


def test_options_change_the_analysis_as_they_do_the_command_line(analysed_cell):
    a = fibernet.analyze(analysed_cell, rings={"width_um": 5.0})
    p = fibernet.er_profile(a, "la", -1)
    np.testing.assert_allclose(np.diff(p.r_inner_um), 5.0, rtol=1e-9)
    with pytest.raises(ValueError, match="analysis option"):
        fibernet.analyze(analysed_cell, rings={"width_um": "wide"})
    with pytest.raises(ValueError, match="rings.width_um must be a finite number > 0, got 0"):
        fibernet.analyze(analysed_cell, rings={"width_um": 0.0})
    with pytest.raises(ValueError, match="pixel_um must be"):
        fibernet.analyze(analysed_cell, pixel_um=1e-9)
    with pytest.raises(ValueError, match="analysis option pixle_um: unknown"):
        fibernet.analyze(analysed_cell, pixle_um=0.5)
    with pytest.raises(ValueError, match="options apply when a measure analyses a result"):
        fibernet.er_profile(fibernet.analyze(analysed_cell), "la", rings={"width_um": 5.0})
    assert fibernet.analyze(analysed_cell)["used"] == "pooled"
    with pytest.raises(ValueError, match="needs a box scene"):
        fibernet.rheology(analysed_cell)


def test_rheology_equals_the_stored_fits(tmp_path, cli):
    path = tmp_path / "shear.h5"
    r = fibernet.Scene.from_toml_str(SMALL_SHEAR).solve(path, progress=False)
    run_cli(cli, "analyze", os.fspath(path))
    h = fibernet.rheology(r)
    assert h.kind == "shear" and h.g0_pa > 0
    with h5py.File(path) as f:
        g = f["scenes/shear/analysis"]
        assert h.g0_pa == g.attrs["g0_pa"]
        for mine, stored in (
            (h.w10_j_m3, g.attrs["w10_j_m3"]),
            (h.knee_energy_strain, g.attrs["knee_energy_strain"]),
            (h.knee_modulus_strain, g.attrs["knee_modulus_strain"]),
        ):
            assert (mine is None and np.isnan(stored)) or mine == stored, (mine, stored)
        np.testing.assert_array_equal(h.stress_pa, g["stress_pa"][()])
    # The stress is the measure the solve stored.
    np.testing.assert_array_equal(h.stress_pa, r.steps["nominal_stress_pa"])
