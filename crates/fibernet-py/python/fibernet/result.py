"""Result files: one scene of an HDF5 result file (``fibernet run``,
``sweep`` or ``reproduce`` wrote it, or :meth:`Scene.solve`), read by the
solver's own reader, as numpy arrays."""

from __future__ import annotations

import dataclasses
import os
import pathlib
import shutil
import types
from typing import Any, Dict, List, Mapping, Optional, Union

import numpy as np

from . import _fibernet

PathLike = Union[str, "os.PathLike[str]"]


@dataclasses.dataclass(frozen=True, eq=False)
class Mesh:
    """The mesh of a scene: node positions, um, ``(n_nodes, 2)`` float64;
    element connectivity ``(n_elements, arity)`` uint32; the element type
    (``beam2``, ``tri3``, ``tri6``); the named node and element sets."""

    nodes: np.ndarray
    elements: np.ndarray
    element_type: str
    sets: Dict[str, np.ndarray]

    def __repr__(self) -> str:
        return (
            f"Mesh({self.element_type}: {len(self.nodes)} nodes, "
            f"{len(self.elements)} elements, sets {sorted(self.sets)})"
        )


def _frozen(a: Any) -> Any:
    if isinstance(a, np.ndarray):
        a.flags.writeable = False
    return a


class Result:
    """One scene of a result file.

    ``mesh``, ``steps`` (a dictionary of per-step arrays: the load under
    its name, the solver's statistics, the kind's measures) and
    ``fields(k)`` (displacement, reaction, per-element energies and
    element fields of stored step ``k``) are numpy arrays, read-only;
    ``warnings``, ``failure`` and ``attrs`` say what the run found.
    """

    def __init__(self, path: PathLike, id: Optional[str] = None, *, _owner: Any = None) -> None:
        self._path = pathlib.Path(path)
        ids = _fibernet.scene_ids(os.fspath(self._path))
        if id is None:
            if len(ids) != 1:
                raise ValueError(
                    f"{self._path} holds {len(ids)} scenes; give one with id=...: {ids}"
                )
            id = ids[0]
        self._rec = _fibernet.read(os.fspath(self._path), id)
        # What the file was when read: a result never mixes its record with
        # the fields of a file written over it since.
        self._stamp = self._identity()
        # A temporary folder the result owns (Scene.solve without a path):
        # removed with the result.
        self._owner = _owner
        self._mesh: Optional[Mesh] = None
        self._steps: Optional[Mapping[str, Any]] = None

    def _identity(self) -> Any:
        # fibernet writes a new file under a temporary name and renames it:
        # a file written over is another inode. Adding an analysis
        # (`fibernet analyze`) keeps the inode and the scene.
        st = os.stat(self._path)
        return (st.st_dev, st.st_ino)

    def _check(self) -> None:
        try:
            same = self._identity() == self._stamp
        except FileNotFoundError:
            same = False
        if not same:
            raise OSError(
                f"{self._path} changed since this result read it (written over or removed); "
                "open it again with fibernet.open"
            )

    @property
    def path(self) -> pathlib.Path:
        """The result file."""
        return self._path

    @property
    def id(self) -> str:
        """The scene's id in the file."""
        return self._rec.id

    @property
    def kind(self) -> str:
        """The scene kind."""
        return self._rec.kind

    @property
    def scene(self) -> Dict[str, Any]:
        """The scene's configuration as stored (every default filled in)."""
        import json

        return json.loads(self._rec.spec_json())

    @property
    def mesh(self) -> Mesh:
        """The mesh (read once)."""
        if self._mesh is None:
            self._mesh = Mesh(
                nodes=_frozen(self._rec.nodes()),
                elements=_frozen(self._rec.elements()),
                element_type=self._rec.element_type,
                sets={k: _frozen(v) for k, v in self._rec.sets().items()},
            )
        return self._mesh

    @property
    def steps(self) -> Mapping[str, Any]:
        """Per-step arrays, one entry per stored step: ``load_factor``, the
        load by its name (``contraction``, ``strain``), ``energy_pn_um``,
        ``residual``, ``iterations``, ... and the kind's measures
        (``cell_pressure_pa``, ``nominal_stress_pa``, ...)."""
        if self._steps is None:
            self._steps = types.MappingProxyType(
                {k: _frozen(v) if isinstance(v, np.ndarray) else tuple(v) for k, v in self._rec.steps().items()}
            )
        return self._steps

    @property
    def units(self) -> Dict[str, str]:
        """Units of the load and of the measures in :attr:`steps`."""
        return self._rec.units()

    def fields(self, k: int) -> Dict[str, np.ndarray]:
        """The fields of stored step ``k`` (0-based, negative from the end):
        ``displacement`` and ``reaction`` ``(n_nodes, dofs per node)`` (um,
        rad; pN, pN um), ``energy`` ``(n_elements, parts)`` pN um, and the
        element fields by name (``axial_strain``, ``local_rotation``).
        Steps count from 0 here (the progress callback's ``step`` from 1)."""
        self._check()
        return {name: _frozen(v) for name, v in self._rec.fields(k).items()}

    @property
    def dof_names(self) -> List[str]:
        """The DOFs of a node (``ux``, ``uy``, ``theta`` for beams)."""
        return self._rec.dof_names

    @property
    def energy_parts(self) -> List[str]:
        """The columns of ``fields(k)["energy"]`` (``stretch``, ``bend``, ``shear``)."""
        return self._rec.energy_parts

    @property
    def attrs(self) -> Dict[str, Any]:
        """The scene's attributes (the network's facts, the cells, ...);
        those stored as JSON text (``cells``, ``network_stats``,
        ``prune_report``) as dicts and lists."""
        import json

        out: Dict[str, Any] = {}
        for k, v in self._rec.attrs().items():
            if isinstance(v, str) and v[:1] in "[{":
                try:
                    v = json.loads(v)
                except ValueError:
                    pass
            out[k] = v
        return out

    @property
    def warnings(self) -> List[str]:
        """What the run warns of (the boundary check, saddles, ...)."""
        return self._rec.warnings

    @property
    def failure(self) -> Optional[str]:
        """Why the path stopped early (``None``: every step converged)."""
        return self._rec.failure

    @property
    def failure_causes(self) -> List[str]:
        """The short code of each failed attempt (``interrupted``, ``max_iterations``, ...)."""
        return self._rec.failure_causes

    @property
    def complete(self) -> bool:
        """Every requested step converged."""
        return self._rec.failure is None and len(self._rec) == self._rec.steps_requested

    @property
    def n_free(self) -> int:
        """Free DOFs of the solve."""
        return self._rec.n_free

    @property
    def wall_time_s(self) -> float:
        """Wall time of the build and solve, s."""
        return self._rec.wall_time_s

    def __len__(self) -> int:
        """Stored (converged) steps."""
        return len(self._rec)

    def save(self, path: PathLike) -> pathlib.Path:
        """Copy the result file to ``path`` (the same bytes ``fibernet run``
        writes; the whole file, every scene of a sweep's) with its XDMF
        description (``.xmf``) beside it; returns ``path``."""
        self._check()
        dest = pathlib.Path(path)
        if dest.resolve() != self._path.resolve():
            shutil.copyfile(self._path, dest)
        _fibernet.write_xdmf(os.fspath(dest))
        return dest

    def analyze(self, **options: Any) -> Optional[Dict[str, Any]]:
        """The analysis ``fibernet analyze`` makes of this scene; see
        :func:`fibernet.analyze`."""
        from .measures import analyze

        return analyze(self, **options)

    def __repr__(self) -> str:
        return repr(self._rec).replace("Record(", "Result(", 1)


class Interrupted(KeyboardInterrupt):
    """Ctrl-C during :meth:`Scene.solve`: the path ended after its last
    converged step; ``result`` holds those steps."""

    def __init__(self, result: Result) -> None:
        super().__init__(
            f"interrupted after {len(result)} of {result._rec.steps_requested} steps; "
            "the converged steps are in .result"
        )
        self.result = result


def open(path: PathLike, id: Optional[str] = None) -> Result:  # noqa: A001
    """Open one scene of a result file (``id``: which; needed where the
    file holds several: :func:`scenes` lists them)."""
    return Result(path, id)


def scenes(path: PathLike) -> List[str]:
    """The scene ids of a result file."""
    return _fibernet.scene_ids(os.fspath(path))
