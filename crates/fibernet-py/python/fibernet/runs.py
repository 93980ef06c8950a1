"""Sweeps and ``reproduce``: the command line's own runner, resumable (a
rerun into the same file or folder solves only what is not complete)."""

from __future__ import annotations

import json
import os
import pathlib
from typing import Any, Dict, List, Optional, Union

from . import _fibernet

PathLike = Union[str, "os.PathLike[str]"]


def presets() -> List[str]:
    """The presets of :func:`reproduce` (``smoke``, ``quick``, ``paper``, ``calibrated``)."""
    return list(_fibernet.presets())


def _jobs(jobs: Optional[int]) -> int:
    return jobs if jobs is not None else (os.cpu_count() or 1)


def sweep(
    path: PathLike,
    out: PathLike,
    jobs: Optional[int] = None,
    *,
    quiet: bool = True,
    only: Optional[str] = None,
    max_memory_gb: float = 8.0,
) -> Dict[str, Any]:
    """Run the sweep file ``path`` into the result file ``out`` with
    ``jobs`` scenes at once (default: the cores), as ``fibernet sweep``
    does; ``only``: the scenes whose id contains this text. Returns what
    ran (``completed``, ``skipped``, ``failed`` with why)."""
    text = pathlib.Path(path).read_text()
    return _fibernet.sweep(
        text,
        os.fspath(out),
        _jobs(jobs),
        quiet=quiet,
        max_memory_gb=max_memory_gb,
        only=only,
        command=f"python: fibernet.sweep({os.fspath(path)!r})",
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
) -> Dict[str, Any]:
    """``fibernet reproduce``: a preset (or ``sweep_file``) swept into
    ``out/results.h5`` (default folder ``reproduce-<name>``), analysed,
    plotted (``out/figures``) and reported (``report.md``,
    ``report.html``, ``claims.json``). Returns the summary with the
    ``claims`` and their verdicts."""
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
        _jobs(jobs),
        quiet=quiet,
        max_memory_gb=max_memory_gb,
        include_saddles=include_saddles,
        beside=os.fspath(beside) if beside is not None else None,
        command=f"python: fibernet.reproduce({label!r})",
    )
    summary["claims"] = json.loads(summary.pop("claims_json"))
    return summary
