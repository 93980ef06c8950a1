"""fibernet: discrete fiber networks remodelled by contracting cells.

The Python front end of the fibernet solver (a compiled Rust extension):
scenes of every kind, solved into the HDF5 result file ``fibernet run``
writes, read back as numpy arrays, and measured by the same code as
``fibernet analyze``.

>>> import fibernet
>>> scene = fibernet.Scene.from_toml("data/scenes/single-cell-ar4.toml")
>>> result = scene.with_({"network.n_el": 2}).solve()
>>> profile = fibernet.er_profile(result, axis="la", step=-1)

Units follow the scene files: lengths in um, forces in pN, stresses in Pa,
energies in pN um and energy densities in J/m^3.
"""

from ._fibernet import __version__
from .measures import (
    DisplacementZone,
    Orientation,
    RingProfile,
    Rheology,
    Zone,
    analyze,
    default_options,
    displacement_zone,
    er_profile,
    orientation,
    rheology,
    zone,
)
from .result import Interrupted, Mesh, Result, open, scenes
from .runs import presets, reproduce, sweep
from .scene import Scene

__all__ = [
    "__version__",
    "Scene",
    "Result",
    "Mesh",
    "Interrupted",
    "open",
    "scenes",
    "analyze",
    "default_options",
    "er_profile",
    "zone",
    "orientation",
    "displacement_zone",
    "rheology",
    "RingProfile",
    "Zone",
    "Orientation",
    "DisplacementZone",
    "Rheology",
    "sweep",
    "reproduce",
    "presets",
]
