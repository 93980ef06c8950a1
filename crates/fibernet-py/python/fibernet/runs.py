"""Sweeps and ``reproduce``: the command line's own runner, resumable (a
rerun into the same file or folder solves only what is not complete)."""

from __future__ import annotations

import os
import pathlib
from typing import Any, Callable, Dict, List, Optional, Union

from . import _fibernet

PathLike = Union[str, "os.PathLike[str]"]


def presets() -> List[str]:
    """The presets of :func:`reproduce` (``smoke``, ``quick``, ``paper``, ``calibrated``)."""
    return list(_fibernet.presets())


def sweep(
    path: PathLike,
    out: PathLike,
    jobs: Optional[int] = None,
    *,
    quiet: bool = True,
    only: Optional[str] = None,
    shard: Optional[str] = None,
    smallest_first: bool = False,
    max_memory_gb: float = 8.0,
    on_scene: Optional[Callable[[Dict[str, Any]], Any]] = None,
) -> Dict[str, Any]:
    """Run the sweep file ``path`` into the result file ``out`` with
    ``jobs`` scenes at once (default: the cores; at most 4 per core), as
    ``fibernet sweep`` does; ``only``: the scenes whose id contains this
    text; ``shard``: ``"k/n"``, the k-th of n shards; ``smallest_first``:
    the smallest scenes first. Returns what ran (``completed``,
    ``skipped``, ``failed`` with why). Ctrl-C starts no further scene (those
    being solved finish and are written) and raises ``KeyboardInterrupt``;
    a rerun resumes. With ``quiet=False`` the per-scene progress goes to
    the process's stderr (a terminal, not a notebook's cell).

    ``on_scene``, a callable, receives a dictionary as each scene's solve
    ends (``id``, ``status``, ``steps``, ``steps_requested``,
    ``wall_time_s``, ``finished``, ``to_solve``): progress in a notebook
    (a tqdm bar's ``update``). It runs on the scene's thread before that
    thread takes its next scene, and before the scene is written to ``out``;
    with ``jobs > 1`` calls may come out of ``finished`` order. An exception
    it raises starts no further scene (exactly, with ``jobs=1``; with more,
    a worker may already be taking its next one), is raised when the sweep
    ends, and the callable is not called again; the scenes being solved
    finish and are written."""
    text = pathlib.Path(path).read_text()
    return _fibernet.sweep(
        text,
        os.fspath(out),
        jobs,
        quiet=quiet,
        max_memory_gb=max_memory_gb,
        only=only,
        shard=shard,
        smallest_first=smallest_first,
        command=f"python: fibernet.sweep({os.fspath(path)!r})",
        on_scene=on_scene,
    )


def reproduce(
    preset: Optional[str] = "quick",
    out: Optional[PathLike] = None,
    jobs: Optional[int] = None,
    *,
    sweep_file: Optional[PathLike] = None,
    quiet: bool = True,
    include_saddles: bool = False,
    beside: Optional[PathLike] = None,
    max_memory_gb: float = 8.0,
    on_scene: Optional[Callable[[Dict[str, Any]], Any]] = None,
) -> Dict[str, Any]:
    """``fibernet reproduce``: a preset (or ``sweep_file``) swept into
    ``out/results.h5`` (default folder ``reproduce-<name>``), analysed,
    plotted (``out/figures``) and reported (``report.md``,
    ``report.html``, ``claims.json``). Returns the summary with the
    ``claims`` and their verdicts. Ctrl-C and ``on_scene`` as in
    :func:`sweep`."""
    if sweep_file is not None:
        text = pathlib.Path(sweep_file).read_text()
        label = os.fspath(sweep_file)
    else:
        names = presets()
        if preset not in names:
            raise ValueError(f"preset must be one of {names}, got {preset!r}")
        text = _fibernet.preset_text(preset)
        label = preset
    folder = pathlib.Path(out) if out is not None else None
    summary = _fibernet.reproduce(
        text,
        os.fspath(folder) if folder is not None else None,
        jobs,
        quiet=quiet,
        max_memory_gb=max_memory_gb,
        include_saddles=include_saddles,
        beside=os.fspath(beside) if beside is not None else None,
        command=f"python: fibernet.reproduce({label!r})",
        on_scene=on_scene,
    )
    return summary
