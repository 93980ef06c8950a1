"""Scenes: what a scene file describes, validated by the solver's own
parser (the command line's messages, raised as ``ValueError``)."""

from __future__ import annotations

import json
import os
import pathlib
import tempfile
from typing import Any, Dict, Optional, Union

from . import _fibernet
from .progress import reporter
from .result import Interrupted, Result

PathLike = Union[str, "os.PathLike[str]"]


class Scene:
    """A scene of any kind: ``cell``, ``stretch``, ``shear``, ``fiber``,
    ``neo_hookean`` (from a scene file or a dictionary) or ``network``
    (from the JSON network format). Immutable: :meth:`with_` returns a
    changed copy."""

    __slots__ = ("_s",)

    def __init__(self, inner: "_fibernet.Scene") -> None:
        self._s = inner

    @classmethod
    def from_toml(cls, path: PathLike) -> "Scene":
        """Read a scene file (TOML). Its id is its ``name``, else the
        file's stem."""
        p = pathlib.Path(path)
        try:
            return cls(_fibernet.Scene.from_toml_str(p.read_text(), p.stem))
        except ValueError as e:
            raise ValueError(f"in {p}: {e}") from None

    @classmethod
    def from_toml_str(cls, text: str, id: Optional[str] = None) -> "Scene":
        """A scene from the text of a scene file."""
        return cls(_fibernet.Scene.from_toml_str(text, id))

    @classmethod
    def from_dict(cls, tables: Dict[str, Any]) -> "Scene":
        """A scene from a dictionary of its tables, as a scene file nests
        them: ``{"kind": "shear", "domain": {"width_um": 100.0, ...}, ...}``
        (``kind`` omitted: a cell scene)."""
        return cls(_fibernet.Scene.from_dict(tables))

    @classmethod
    def from_network_json(cls, path: PathLike) -> "Scene":
        """A network in the JSON format (nodes, elements, material, loads,
        steps; docs/guide.md)."""
        p = pathlib.Path(path)
        try:
            return cls(_fibernet.Scene.from_network_json(p.read_text(), p.stem))
        except ValueError as e:
            raise ValueError(f"in {p}: {e}") from None

    def with_(self, changes: Optional[Dict[str, Any]] = None, **kwargs: Any) -> "Scene":
        """A copy with values set by dotted key, as a sweep axis sets them:
        ``scene.with_({"network.n_el": 2, "cells.aspect_ratio": 4.0})`` or
        ``scene.with_(network__n_el=2)`` (``__`` for the dot). Validated
        again: a bad value raises ``ValueError`` naming the field and the
        rule."""
        merged: Dict[str, Any] = dict(changes or {})
        merged.update({k.replace("__", "."): v for k, v in kwargs.items()})
        return Scene(self._s.with_changes(merged))

    def with_mu_from(self, results: PathLike, concentration_mg_ml: float = 3.0) -> "Scene":
        """A copy whose sheet ``mu`` (a ``neo_hookean`` scene) or far-field
        ``mu`` (a cell scene with ``[far_field]``) is the small-strain shear
        modulus ``G0`` of the shear ensemble at ``concentration_mg_ml`` in the
        analysed result file ``results`` (``fibernet run --mu-from``). The
        copy has no dotted keys left to change (:meth:`with_` refuses)."""
        return Scene(self._s.with_mu_from(os.fspath(results), concentration_mg_ml))

    @property
    def kind(self) -> str:
        """The scene kind."""
        return self._s.kind

    @property
    def id(self) -> str:
        """The scene's id (its ``name``, else the file's stem)."""
        return self._s.id

    @property
    def n_steps(self) -> int:
        """The number of output steps."""
        return self._s.n_steps

    @property
    def load(self) -> "tuple[str, str]":
        """What a step's load means: ``(name, unit)``, e.g. ``("contraction", "")``."""
        return self._s.load

    def to_dict(self) -> Dict[str, Any]:
        """The scene with every default filled in (what the result file
        stores as its configuration); unset optional values are left out,
        so ``Scene.from_dict(scene.to_dict())`` is the same scene."""
        d = _without_none(json.loads(self._s.to_json()))
        # The stored configuration spells the kind in kebab case
        # (`neo-hookean`); a scene file, and so from_dict, in the kind's own
        # name (`neo_hookean`).
        d["kind"] = self.kind
        return d

    def to_toml(self) -> Optional[str]:
        """The scene file's tables with the changes made, as TOML (``None``
        for a JSON network)."""
        return self._s.to_toml()

    def solve(
        self,
        path: Optional[PathLike] = None,
        *,
        progress: Any = True,
        max_memory_gb: float = 8.0,
    ) -> Result:
        """Build and solve the scene; the result.

        The fields of every converged step are written as it converges to
        ``<path>.tmp`` (renamed to ``path`` when the solve ends: the HDF5
        file ``fibernet run`` writes, with its XDMF ``.xmf`` beside it), or
        to a temporary file that lives as long as the result (keep it with
        :meth:`Result.save`). ``path`` is checked before solving (a folder,
        or a folder that does not exist, raises ``OSError``). The solver runs with
        the GIL released. ``progress``: ``True`` a progress bar (tqdm where
        installed, Jupyter included, else lines on stderr), ``False`` none,
        or a callable given a dictionary per step.

        Ctrl-C ends the path after the step being solved: the converged
        steps are kept and :class:`Interrupted` (a ``KeyboardInterrupt``)
        is raised with the partial result as its ``result``. A solver
        failure is not an exception: the result holds the converged steps
        and says why in ``result.failure``.
        """
        tmp: Optional[tempfile.TemporaryDirectory] = None
        if path is None:
            tmp = tempfile.TemporaryDirectory(prefix="fibernet-")
            out = pathlib.Path(tmp.name) / f"{self.id}.h5"
        else:
            out = pathlib.Path(path)
        bar = reporter(progress, self.id, self.n_steps)
        try:
            self._s.solve_to(
                os.fspath(out),
                on_step=bar,
                max_memory_gb=max_memory_gb,
                command=f"python: fibernet.Scene.solve ({self.kind} scene {self.id})",
            )
        except KeyboardInterrupt:
            if out.exists():
                partial = Result(out, self.id, _owner=tmp)
                raise Interrupted(partial) from None
            raise
        except BaseException:
            if tmp is not None:
                tmp.cleanup()
            raise
        finally:
            close = getattr(bar, "close", None)
            if close is not None:
                close()
        return Result(out, self.id, _owner=tmp)

    def __reduce__(self) -> Any:
        # Pickled as its source: the scene file's tables (with changes) or
        # the JSON network, and its id; restored through the parser.
        toml_text = self._s.to_toml()
        if toml_text is not None:
            return (_restore, ("toml", toml_text, self.id))
        net = self._s.network_json()
        if net is not None:
            return (_restore, ("network", net, self.id))
        raise TypeError("a scene changed by with_mu_from cannot be pickled; pickle the scene before it")

    def __repr__(self) -> str:
        return repr(self._s)

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Scene) and self._s.to_json() == other._s.to_json()

    def __hash__(self) -> int:
        return hash(self._s.to_json())


def _restore(kind: str, text: str, id: str) -> Scene:
    if kind == "toml":
        return Scene(_fibernet.Scene.from_toml_str(text, id))
    return Scene(_fibernet.Scene.from_network_json(text, id))


def _without_none(v: Any) -> Any:
    if isinstance(v, dict):
        return {k: _without_none(x) for k, x in v.items() if x is not None}
    if isinstance(v, list):
        return [_without_none(x) for x in v]
    return v
