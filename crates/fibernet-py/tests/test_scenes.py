"""Scenes from files, dictionaries and JSON networks, validated by the
solver's own parser: the errors name the field and the rule."""

from __future__ import annotations

import pytest

import fibernet
from conftest import SMALL_CELL


def test_every_kind_reads_from_its_file(root):
    kinds = {}
    for path in sorted((root / "data" / "scenes").glob("*.toml")):
        s = fibernet.Scene.from_toml(path)
        kinds.setdefault(s.kind, s)
        assert s.n_steps >= 1
    for path in sorted((root / "data" / "examples").glob("*.json")):
        s = fibernet.Scene.from_network_json(path)
        assert s.kind == "network" and s.id == path.stem
        kinds.setdefault(s.kind, s)
    assert set(kinds) == {"cell", "shear", "fiber", "neo_hookean", "network"}, sorted(kinds)
    # The one kind without a file in data/scenes: a stretched box.
    stretch = fibernet.Scene.from_dict(
        {"kind": "stretch", "domain": {"width_um": 30.0, "height_um": 30.0}, "network": {"concentration_mg_ml": 3.0}, "strain": {"max": 0.01, "step": 0.005}}
    )
    assert stretch.kind == "stretch" and stretch.load[0] == "strain"
    cell = kinds["cell"]
    assert repr(cell).startswith("Scene(kind='cell', id=")
    assert cell.load[0] == "contraction"


def test_a_dict_is_the_same_scene_as_its_file():
    from_file = fibernet.Scene.from_toml_str(SMALL_CELL)
    from_dict = fibernet.Scene.from_dict(
        {
            "name": "small",
            "domain": {"width_um": 60.0, "height_um": 60.0},
            "network": {"concentration_mg_ml": 3.0, "seed": 3, "n_el": 2},
            "cells": {"aspect_ratio": 4.0},
            "contraction": {"max": 0.1, "step": 0.025},
        }
    )
    assert from_file == from_dict
    assert from_dict.to_dict()["cells"]["aspect_ratio"] == 4.0


def test_numpy_values_are_numbers_and_nan_is_judged_by_the_parser():
    import numpy as np

    s = fibernet.Scene.from_toml_str(SMALL_CELL)
    assert s.with_({"network.n_el": np.int64(4), "cells.aspect_ratio": np.float64(2.0)}) == s.with_(
        {"network.n_el": 4, "cells.aspect_ratio": 2.0}
    )
    with pytest.raises(ValueError, match="cells.aspect_ratio"):
        s.with_({"cells.aspect_ratio": float("nan")})
    with pytest.raises(ValueError, match="network.seed: a object is not a value|network.seed: a"):
        s.with_({"network.seed": object()})


def test_scenes_pickle_as_their_source(root):
    import pickle

    s = fibernet.Scene.from_toml_str(SMALL_CELL).with_(network__n_el=4)
    back = pickle.loads(pickle.dumps(s))
    assert back == s and back.id == "small" and back.with_(network__n_el=2) == fibernet.Scene.from_toml_str(SMALL_CELL)
    net = fibernet.Scene.from_network_json(root / "data" / "examples" / "axial-bar.json")
    assert pickle.loads(pickle.dumps(net)) == net


def test_changes_by_dotted_key_match_the_file_changed_by_hand():
    s = fibernet.Scene.from_toml_str(SMALL_CELL)
    changed = s.with_({"network.n_el": 4}, cells__aspect_ratio=2.0)
    by_hand = fibernet.Scene.from_toml_str(
        SMALL_CELL.replace("n_el = 2", "n_el = 4").replace("aspect_ratio = 4.0", "aspect_ratio = 2.0")
    )
    assert changed == by_hand and changed != s
    d = changed.to_dict()
    assert d["network"]["n_el"] == 4 and d["cells"]["aspect_ratio"] == 2.0
    assert s.to_dict()["network"]["n_el"] == 2  # the original is unchanged


@pytest.mark.parametrize(
    "change, field, rule",
    [
        ({"network.n_el": 0}, "network.n_el", ">= 2"),
        ({"cells.aspect_ratio": 0.5}, "aspect_ratio", ">= 1"),
        ({"contraction.max": -0.1}, "contraction", ""),
        ({"network.seed": "one"}, "seed", ""),
        ({"network.no_such_key": 1}, "no_such_key", "unknown field"),
    ],
)
def test_bad_values_raise_value_error_naming_field_and_rule(change, field, rule):
    s = fibernet.Scene.from_toml_str(SMALL_CELL)
    with pytest.raises(ValueError) as e:
        s.with_(change)
    assert field in str(e.value) and rule in str(e.value), str(e.value)


def test_bad_inputs_are_refused(tmp_path, root):
    net = root / "data" / "examples" / "axial-bar.json"
    with pytest.raises(ValueError, match="JSON, not a scene file"):
        fibernet.Scene.from_toml_str(net.read_text())
    with pytest.raises(ValueError, match="no dotted keys"):
        fibernet.Scene.from_network_json(net).with_({"network.n_el": 2})
    with pytest.raises(ValueError, match="None has no value"):
        fibernet.Scene.from_toml_str(SMALL_CELL).with_({"network.seed": None})
    bad = tmp_path / "bad.toml"
    bad.write_text("[domain]\nwidth_um = 'wide'\n")
    with pytest.raises(ValueError, match="bad.toml"):
        fibernet.Scene.from_toml(bad)
    with pytest.raises(ValueError, match="max_memory_gb"):
        fibernet.Scene.from_toml_str(SMALL_CELL).solve(tmp_path / "x.h5", max_memory_gb=0.0)
    # The output is checked before the solve, as the command line checks -o.
    with pytest.raises(OSError, match="is a folder"):
        fibernet.Scene.from_toml_str(SMALL_CELL).solve(tmp_path, progress=False)
    with pytest.raises(OSError, match="does not exist"):
        fibernet.Scene.from_toml_str(SMALL_CELL).solve(tmp_path / "no" / "x.h5", progress=False)


def test_to_dict_round_trips_through_from_dict(root):
    for path in sorted((root / "data" / "scenes").glob("*.toml")):
        s = fibernet.Scene.from_toml(path)
        assert fibernet.Scene.from_dict(s.to_dict()) == s, path.name
