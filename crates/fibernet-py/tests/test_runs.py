"""Sweeps and reproduce from Python run the command line's runner:
resumable, the same files."""

from __future__ import annotations

import json
import math
import os
import signal
import time

import h5py

import fibernet


TINY = """
name = "tiny"
seeds = [1]
[network]
concentration_mg_ml = 3.0
n_el = 2
[contraction]
max = 0.1
step = 0.05
[domain]
margin_um = 25.0
margin_per_semi_axis = 0.0
[single_cell]
aspect_ratios = [1.0, 4.0]
"""


def test_a_sweep_runs_and_resumes(tmp_path):
    sweep = tmp_path / "tiny.toml"
    sweep.write_text(TINY)
    out = tmp_path / "s.h5"
    first = fibernet.sweep(sweep, out, jobs=2)
    assert first["completed"] == first["total"] > 0 and not first["failed"]
    again = fibernet.sweep(sweep, out, jobs=2)
    assert again["completed"] == 0 and again["skipped"] == first["total"]
    ids = fibernet.scenes(out)
    assert len(ids) == first["total"]
    r = fibernet.open(out, ids[0])
    assert r.complete and r.kind == "cell"


def test_reproduce_smoke_writes_the_report(tmp_path):
    assert "smoke" in fibernet.presets()
    done = fibernet.reproduce("smoke", tmp_path / "smoke", jobs=2)
    folder = tmp_path / "smoke"
    for name in ("report.md", "report.html", "claims.json", "results.h5", "sweep.toml"):
        assert (folder / name).exists(), name
    assert done["figures"] and (folder / "figures" / f"{done['figures'][0]}.png").exists()
    stored = json.loads((folder / "claims.json").read_text())
    claims = stored["claims"] if isinstance(stored, dict) else stored
    assert [c["claim"] for c in done["claims"]] == [c["claim"] for c in claims]
    assert [c["verdict"] for c in done["claims"]] == [c["verdict"] for c in claims]
    with h5py.File(folder / "results.h5") as f:
        assert len(f["scenes"]) == done["total"]


class Stop(Exception):
    """The callable's own exception, told from an interrupt."""


def test_on_scene_reports_each_scene_and_its_exception_stops_the_sweep(tmp_path):
    import pytest

    sweep = tmp_path / "four.toml"
    sweep.write_text(TINY.replace("seeds = [1]", "seeds = [1, 2]"))
    out = tmp_path / "four.h5"
    seen = []
    raised = Stop("after the first scene")

    def stop_after_first(d):
        seen.append(d)
        raise raised

    # The callable runs before the scene's thread takes its next scene: one
    # scene, whatever the scenes' times; its own exception comes back.
    with pytest.raises(Stop) as e:
        fibernet.sweep(sweep, out, jobs=1, on_scene=stop_after_first)
    assert e.value is raised
    assert len(seen) == 1 and fibernet.scenes(out) == [seen[0]["id"]]
    d = seen[0]
    stopped_id = d["id"]
    assert (d["status"], d["finished"], d["to_solve"]) == ("complete", 1, 4)
    assert d["steps"] == d["steps_requested"] == 2 and math.isfinite(d["wall_time_s"])
    seen.clear()
    rest = fibernet.sweep(sweep, out, jobs=1, on_scene=seen.append)
    assert (rest["completed"], rest["skipped"]) == (3, 1)
    assert [(d["finished"], d["to_solve"]) for d in seen] == [(1, 3), (2, 3), (3, 3)]
    assert sorted(fibernet.scenes(out)) == sorted([d["id"] for d in seen] + [stopped_id])


def test_reproduce_stopped_by_on_scene_analyses_nothing(tmp_path):
    import pytest

    sweep = tmp_path / "four.toml"
    sweep.write_text(TINY.replace("seeds = [1]", "seeds = [1, 2]"))
    folder = tmp_path / "r"

    def stop(d):
        raise Stop(d["id"])

    with pytest.raises(Stop):
        fibernet.reproduce(sweep_file=sweep, out=folder, jobs=1, on_scene=stop)
    assert len(fibernet.scenes(folder / "results.h5")) == 1
    assert not (folder / "report.md").exists() and not (folder / "claims.json").exists()


def test_jobs_are_limited_to_4_per_core(tmp_path):
    import pytest

    sweep = tmp_path / "tiny.toml"
    sweep.write_text(TINY)
    with pytest.raises(ValueError, match=r"jobs must be at most \d+ \(4 per core on this machine's \d+\), got 100000"):
        fibernet.sweep(sweep, tmp_path / "t.h5", jobs=100000)
    assert not (tmp_path / "t.h5").exists()


def test_ctrl_c_stops_a_sweep_between_scenes_and_a_rerun_resumes(tmp_path, ctrl_c):
    import pytest

    sweep = tmp_path / "four.toml"
    sweep.write_text(TINY.replace("seeds = [1]", "seeds = [1, 2]"))
    out = tmp_path / "four.h5"

    def interrupt_after_first(d):
        # A Ctrl-C as the first scene ends. The calling thread checks the
        # signals every 50 ms; the callable waits 0.5 s (the GIL released),
        # so the stop is set before this worker takes its next scene, and
        # even a late check leaves the scene after it unfinished at most.
        if d["finished"] == 1:
            os.kill(os.getpid(), signal.SIGINT)
            time.sleep(0.5)

    with pytest.raises(KeyboardInterrupt):
        fibernet.sweep(sweep, out, jobs=1, on_scene=interrupt_after_first)
    done = fibernet.scenes(out)
    assert 1 <= len(done) <= 2, done
    rest = fibernet.sweep(sweep, out, jobs=1)
    assert rest["skipped"] == len(done) and rest["completed"] == 4 - len(done)
